//! `alphashade bench`: per-stage wall times on seeded uniform points (or a pathological
//! case: an integer grid, points on one circle, collinear points, copies of three points, a
//! cluster with a far outlier), the numbers the performance targets are checked against
//! (never timed asserts in tests).

use std::io::Write;
use std::time::Instant;

use alphashade::io::read::{read_points_file_with, InputFormat};
use alphashade::io::{write_shape, OutputFormat, ShapeDocument};
use alphashade::{Alpha, AlphaShape, Classification, Mode, Shape, Triangulation};
use clap::{Args, ValueEnum};

use crate::Failure;

/// `alphashade bench`.
#[derive(Args, Debug)]
pub struct BenchArgs {
    /// Point counts, comma-separated (1e4 style accepted).
    #[arg(long, default_value = "1e4,1e5,1e6", value_delimiter = ',')]
    pub points: Vec<String>,
    /// Seed of the uniform generator.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// α radius as a multiple of 1/√n.
    #[arg(long, default_value_t = 1.0)]
    pub alpha_factor: f64,
    /// regularized (default) or general.
    #[arg(long, default_value = "regularized", value_parser = |s: &str| s.parse::<Mode>())]
    pub mode: Mode,
    /// Repetitions of the per-α query (classify + shape), reporting the median.
    #[arg(long, default_value_t = 5)]
    pub queries: usize,
    /// Also print the table as JSON lines.
    #[arg(long)]
    pub json: bool,
    /// Also time the GPU pipeline's stages (needs an adapter; exit 3 without).
    #[arg(long)]
    pub gpu: bool,
    /// Which point set: uniform (default) or a pathological case.
    #[arg(long, value_enum, default_value = "uniform")]
    pub case: Case,
    /// Triangulate in this many strips side by side (1: one bulk load; default: chosen
    /// from the size and the threads, as every other command does).
    #[arg(long)]
    pub strips: Option<usize>,
    /// Weighted points: seeded weights uniform in [−1, 3]/n (the squared spacing), the
    /// regular triangulation and the weighted filtration; α is then A = (factor/√n)².
    #[arg(long, conflicts_with = "strips")]
    pub weighted: bool,
}

/// Point sets for the benchmark; α is `--alpha-factor` times the case's typical spacing.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Case {
    /// Seeded uniform points in the unit square.
    Uniform,
    /// A √n × √n integer grid: every square cocircular.
    Grid,
    /// n points on the unit circle: all (nearly) cocircular.
    Circle,
    /// n points on one line.
    Collinear,
    /// n copies of three points.
    Copies,
    /// Uniform points with one outlier a million units away.
    Outlier,
}

impl Case {
    /// The points (`alphashade::generate`'s) and their typical spacing.
    fn points(self, n: usize, seed: u64) -> (Vec<[f64; 2]>, f64) {
        use alphashade::generate;
        let uniform_spacing = 1.0 / (n as f64).sqrt();
        match self {
            Case::Uniform => (generate::uniform(n, seed), uniform_spacing),
            Case::Grid => (
                generate::grid(((n as f64).sqrt().round() as usize).max(1)),
                1.0,
            ),
            Case::Circle => (generate::circle(n), std::f64::consts::TAU / n as f64),
            Case::Collinear => (generate::collinear(n), 2.3),
            Case::Copies => (generate::copies(n), 1.0),
            Case::Outlier => (generate::outlier(n, seed), uniform_spacing),
        }
    }
}

fn parse_count(s: &str) -> Result<usize, Failure> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| Failure::User(format!("--points: '{s}' is not a number")))?;
    if !(1.0..=1e9).contains(&v) {
        return Err(Failure::User(format!(
            "--points: {s} is out of range (1 … 1e9)"
        )));
    }
    Ok(v as usize)
}

fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Peak resident memory of this process so far (Linux), in MiB.
fn peak_rss_mib() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib / 1024.0)
}

pub fn run(args: BenchArgs) -> Result<(), Failure> {
    let sizes = args
        .points
        .iter()
        .map(|s| parse_count(s))
        .collect::<Result<Vec<_>, _>>()?;
    let dir = std::env::temp_dir().join(format!("alphashade-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).map_err(|e| Failure::User(format!("{}: {e}", dir.display())))?;
    println!(
        "{:>9} {:>8} {:>8} {:>9} {:>9} {:>9} {:>9} {:>8} {:>9} {:>8} {:>9} {:>9} {:>9}",
        "points",
        "read",
        "triang",
        "filtr",
        "classify",
        "shape",
        "write",
        "total",
        "new-α",
        "forest",
        "new-α-f",
        "MiB-heap",
        "MiB-peak"
    );
    let mut gpu_stages: Vec<GpuRow> = Vec::new();
    let result = (|| -> Result<(), Failure> {
        for &n in &sizes {
            let (points, spacing) = args.case.points(n, args.seed);
            let path = dir.join(format!("uniform_{n}.txt"));
            {
                let mut w = std::io::BufWriter::new(
                    std::fs::File::create(&path).map_err(|e| Failure::User(e.to_string()))?,
                );
                for p in &points {
                    writeln!(w, "{:?} {:?}", p[0], p[1])
                        .map_err(|e| Failure::User(e.to_string()))?;
                }
            }
            drop(points);
            let alpha = Alpha::radius(args.alpha_factor * spacing)?;

            let t_all = Instant::now();
            let t = Instant::now();
            let points =
                read_points_file_with(&path, Some(InputFormat::Text), &Default::default())?;
            let read = ms(t);
            // Weights from a second seeded stream, drawn before the clock starts.
            let weights: Option<Vec<f64>> = args.weighted.then(|| {
                alphashade::generate::uniform(points.len(), args.seed.wrapping_add(1))
                    .iter()
                    .map(|u| (4.0 * u[0] - 1.0) / n as f64)
                    .collect()
            });
            let t = Instant::now();
            let tri = match (args.strips, &weights) {
                (_, Some(w)) => Triangulation::weighted(&points, w)?,
                (Some(k), None) => Triangulation::with_strips(&points, k)?,
                (None, None) => Triangulation::new(&points)?,
            };
            let triang = ms(t);
            let t = Instant::now();
            let family = AlphaShape::from_triangulation(tri)?;
            let filtr = ms(t);
            let t = Instant::now();
            let c = Classification::new(
                family.triangulation(),
                family.filtration(),
                alpha,
                args.mode,
            );
            let classify = ms(t);
            let t = Instant::now();
            let shape = Shape::from_classification(family.triangulation(), &c, alpha, args.mode);
            let shape_ms = ms(t);
            let t = Instant::now();
            let out = dir.join("shape.json");
            {
                let mut w = std::io::BufWriter::with_capacity(
                    1 << 20,
                    std::fs::File::create(&out).map_err(|e| Failure::User(e.to_string()))?,
                );
                let doc = ShapeDocument::cpu(&shape, &points, &family);
                write_shape(&doc, OutputFormat::Json, &mut w)
                    .map_err(|e| Failure::User(e.to_string()))?;
                w.flush().map_err(|e| Failure::User(e.to_string()))?;
            }
            let write = ms(t);
            let total = ms(t_all);
            // A new α on the built filtration: classification + shape, median of runs; first
            // with the regions labelled, then with the whole filtration's region forest,
            // built in between.
            let queries = args.queries.max(1);
            let sweep = |family: &AlphaShape| -> f64 {
                median(
                    (0..queries)
                        .map(|i| {
                            let radius =
                                args.alpha_factor * (1.0 + 0.01 * (i + 1) as f64) * spacing;
                            let a = Alpha::radius(radius).unwrap_or(alpha);
                            let t = Instant::now();
                            let s = family.at(a, args.mode);
                            std::hint::black_box(&s);
                            ms(t)
                        })
                        .collect(),
                )
            };
            let new_alpha = sweep(&family);
            let t = Instant::now();
            let family = family.with_region_forest();
            let forest = ms(t);
            let new_alpha_forest = sweep(&family);
            let heap = family.heap_bytes() as f64 / (1024.0 * 1024.0);
            let peak = peak_rss_mib().unwrap_or(f64::NAN);
            println!(
                "{n:>9} {read:>8.1} {triang:>8.1} {filtr:>9.1} {classify:>9.1} {shape_ms:>9.1} {write:>9.1} {total:>8.1} {new_alpha:>9.1} {forest:>8.1} {new_alpha_forest:>9.1} {heap:>9.1} {peak:>9.1}"
            );
            if args.json {
                println!(
                    "{}",
                    serde_json::json!({"points": n, "read_ms": read, "triangulate_ms": triang, "filtration_ms": filtr,
                        "classify_ms": classify, "shape_ms": shape_ms, "write_ms": write, "total_ms": total,
                        "new_alpha_ms": new_alpha, "forest_ms": forest, "new_alpha_forest_ms": new_alpha_forest, "heap_mib": heap, "peak_rss_mib": peak,
                        "triangles": shape.triangles.len(), "regions": shape.regions})
                );
            }
            let _ = std::fs::remove_file(&path);
            if args.gpu {
                gpu_stages.push(gpu_row(
                    &family,
                    alpha,
                    args.mode,
                    args.queries,
                    classify,
                    new_alpha,
                )?);
            }
        }
        Ok(())
    })();
    if result.is_ok() && args.gpu {
        print_gpu_table(&sizes, &gpu_stages);
    }
    let _ = std::fs::remove_dir_all(&dir);
    println!("(milliseconds; shape = lists + regions + polygons + Betti; new-α = classify + shape at another α, median, regions labelled; forest = building the region forest; new-α-f = new-α with it; MiB-peak = process peak RSS so far)");
    result
}

/// GPU stage times for one size (milliseconds, wall clock around each stage with a wait for
/// the device: no timestamp queries, so a stage includes its submit and read-back).
struct GpuRow {
    adapter: String,
    build: f64,
    sort: f64,
    classify: f64,
    read_classes: f64,
    classify_boundary: f64,
    shape: f64,
    cpu_classify: f64,
    cpu_new_alpha: f64,
}

fn gpu_row(
    family: &AlphaShape,
    alpha: Alpha,
    mode: Mode,
    queries: usize,
    cpu_classify: f64,
    cpu_new_alpha: f64,
) -> Result<GpuRow, Failure> {
    use alphashade::gpu::{ContextOptions, GpuAlphaShape, GpuContext};
    let ctx =
        GpuContext::new(&ContextOptions::default()).map_err(|e| Failure::Backend(e.to_string()))?;
    let fail = |e: alphashade::gpu::GpuError| Failure::Internal(e.to_string());
    let triangulation = family.triangulation();
    // The build: the filtration on the CPU and the upload of both.
    let t = Instant::now();
    let gpu = GpuAlphaShape::new(&ctx, triangulation.clone()).map_err(fail)?;
    ctx.wait().map_err(fail)?;
    let build = ms(t);
    let t = Instant::now();
    gpu.sort_on_gpu().map_err(fail)?;
    let sort = ms(t);
    let (mut c, mut read, mut boundary, mut sh) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    // The first dispatch compiles the pipelines: warm up once.
    gpu.regular_edge_ids(alpha, mode).map_err(fail)?;
    for _ in 0..queries.max(1) {
        let t = Instant::now();
        gpu.classify_on_gpu(alpha, mode).map_err(fail)?;
        gpu.wait().map_err(fail)?;
        let classify = ms(t);
        c.push(classify);
        let t = Instant::now();
        std::hint::black_box(gpu.classify(alpha, mode).map_err(fail)?);
        read.push((ms(t) - classify).max(0.0));
        let t = Instant::now();
        std::hint::black_box(gpu.regular_edge_ids(alpha, mode).map_err(fail)?);
        boundary.push(ms(t));
        let t = Instant::now();
        std::hint::black_box(gpu.at(alpha, mode).map_err(fail)?);
        sh.push(ms(t));
    }
    Ok(GpuRow {
        adapter: ctx.adapter_name(),
        build,
        sort,
        classify: median(c),
        read_classes: median(read),
        classify_boundary: median(boundary),
        shape: median(sh),
        cpu_classify,
        cpu_new_alpha,
    })
}

fn print_gpu_table(sizes: &[usize], rows: &[GpuRow]) {
    if let Some(first) = rows.first() {
        println!(
            "\nGPU pipeline on {} (milliseconds, medians)",
            first.adapter
        );
    }
    println!(
        "{:>9} {:>8} {:>8} {:>9} {:>11} {:>13} {:>9} {:>12} {:>11}",
        "points",
        "build",
        "sort",
        "classify",
        "read-class",
        "class+edges",
        "shape",
        "cpu-classify",
        "cpu-new-α"
    );
    for (n, r) in sizes.iter().zip(rows) {
        println!(
            "{n:>9} {:>8.1} {:>8.1} {:>9.2} {:>11.2} {:>13.2} {:>9.1} {:>12.2} {:>11.1}",
            r.build,
            r.sort,
            r.classify,
            r.read_classes,
            r.classify_boundary,
            r.shape,
            r.cpu_classify,
            r.cpu_new_alpha
        );
    }
    println!("(build = the filtration on the CPU and the upload of the triangulation and its values; sort = the GPU radix sort of the filtration; classify = one α's classification on the GPU; read-class = a classification with every class read back, less classify (so noisier); class+edges = the edges classified and their regular ones read back as a bitmask: a new α for a host that needs the boundary; shape = the whole shape, assembled on the CPU)");
}
