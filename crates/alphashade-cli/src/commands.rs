//! `shape` and `spectrum`.

use std::io::Write;
use std::path::PathBuf;

use alphashade::area_filter::AreaFilter;
use alphashade::gpu::{ContextOptions, GpuAlphaShape, GpuContext, GpuError};
use alphashade::io::read::{read_points_file, InputFormat};
use alphashade::io::write::{write_file_atomically, write_shape, OutputFormat, ShapeDocument};
use alphashade::{topology, Alpha, AlphaShape, MeshOptions, Mode};
use clap::{ArgGroup, Args, ValueEnum};

use crate::Failure;

/// Which engine computes the shape.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Backend {
    /// The GPU when an adapter is available, else the CPU.
    Auto,
    /// The exact CPU reference.
    Cpu,
    /// The WGSL compute pipeline; exit 3 when no adapter is available.
    Gpu,
}

/// Where the input comes from.
#[derive(Args, Debug)]
pub struct InputArgs {
    /// Point file (text/CSV, GeoJSON, PLY), or `-` for standard input.
    pub input: PathBuf,
    /// Input format (default: from the extension; text otherwise).
    #[arg(long, value_parser = parse_input_format)]
    pub input_format: Option<InputFormat>,
}

fn parse_input_format(s: &str) -> Result<InputFormat, String> {
    s.parse()
}
fn parse_output_format(s: &str) -> Result<OutputFormat, String> {
    s.parse()
}
fn parse_mode(s: &str) -> Result<Mode, String> {
    s.parse()
}

/// `alphashade shape`.
#[derive(Args, Debug)]
#[command(group(ArgGroup::new("alpha_choice").required(true).args(["alpha", "alpha_squared", "alpha_inverse", "alpha_inverse_squared", "auto"])))]
pub struct ShapeArgs {
    #[command(flatten)]
    pub input: InputArgs,
    /// α as the radius r of the empty disk.
    #[arg(long, value_name = "R")]
    pub alpha: Option<f64>,
    /// α as the squared radius r² (CGAL, GUDHI, PostGIS).
    #[arg(long, value_name = "A")]
    pub alpha_squared: Option<f64>,
    /// α as the inverse radius 1/r (Python `alphashape`).
    #[arg(long, value_name = "A")]
    pub alpha_inverse: Option<f64>,
    /// α as the inverse squared radius 1/r² (BurstTriangulator).
    #[arg(long, value_name = "A")]
    pub alpha_inverse_squared: Option<f64>,
    /// Automatic α: one-region, all-points or components=K.
    #[arg(long, value_name = "SPEC")]
    pub auto: Option<String>,
    /// regularized (default) or general.
    #[arg(long, default_value = "regularized", value_parser = parse_mode)]
    pub mode: Mode,
    /// auto (default), cpu or gpu.
    #[arg(long, value_enum, default_value = "auto")]
    pub backend: Backend,
    /// Output file (default: standard output).
    #[arg(short = 'o', long = "output", value_name = "OUT")]
    pub output: Option<PathBuf>,
    /// json, geojson, wkt, svg, png, obj or ply (default: from OUT's extension, else json).
    #[arg(long, value_parser = parse_output_format)]
    pub format: Option<OutputFormat>,
    /// Fill the holes of area below A (regularized mode).
    #[arg(long, value_name = "A")]
    pub fill_holes_below: Option<f64>,
    /// Drop the regions of area below A, after filling holes (regularized mode).
    #[arg(long, value_name = "A")]
    pub drop_regions_below: Option<f64>,
    /// Fill every hole (regularized mode).
    #[arg(long)]
    pub no_holes: bool,
    /// Every point keeps at least one triangle (BurstTriangulator `ProtectPoints`;
    /// regularized mode).
    #[arg(long)]
    pub protect_points: bool,
    /// No vertex whose triangles split into several fans: a manifold mesh
    /// (BurstTriangulator `PreventWindmills`; regularized mode).
    #[arg(long)]
    pub prevent_windmills: bool,
    /// Keep only the region of largest area (regularized mode).
    #[arg(long)]
    pub largest_region: bool,
}

/// `alphashade spectrum`.
#[derive(Args, Debug)]
pub struct SpectrumArgs {
    #[command(flatten)]
    pub input: InputArgs,
    /// general (default) or regularized: which shape's critical radii `values` lists.
    #[arg(long, default_value = "general", value_parser = parse_mode)]
    pub mode: Mode,
    /// auto (default), cpu or gpu.
    #[arg(long, value_enum, default_value = "auto")]
    pub backend: Backend,
    /// Only json is available.
    #[arg(long, default_value = "json")]
    pub format: String,
    /// Print the Betti curve of the general filtration instead: `radius,b0,b1` rows (CSV).
    #[arg(long)]
    pub betti_curve: bool,
    /// Output file (default: standard output).
    #[arg(short = 'o', long = "output", value_name = "OUT")]
    pub output: Option<PathBuf>,
}

/// The filtration on the engine that computed it (one per process: its size does not matter).
#[allow(clippy::large_enum_variant)]
enum Family {
    Cpu(AlphaShape),
    Gpu(GpuAlphaShape),
}

impl Family {
    /// Builds the filtration on the backend asked for. `auto` takes a hardware GPU when there
    /// is one and otherwise the CPU (a software rasterizer such as lavapipe is correct but no
    /// faster than the CPU path: ask for it with `--backend gpu`), saying so in one line.
    fn build(points: &[[f64; 2]], backend: Backend) -> Result<Family, Failure> {
        let triangulation = alphashade::Triangulation::new(points)?;
        if backend == Backend::Cpu {
            return Ok(Family::Cpu(AlphaShape::from_triangulation(triangulation)));
        }
        let ctx = match (GpuContext::new(&ContextOptions::default()), backend) {
            (Ok(ctx), Backend::Gpu) => {
                if ctx.is_software() {
                    eprintln!(
                        "alphashade: note: {} is a software rasterizer: correct, but no faster than --backend cpu",
                        ctx.adapter_name()
                    );
                }
                ctx
            }
            (Ok(ctx), _) if !ctx.is_software() => ctx,
            (Ok(ctx), _) => {
                eprintln!(
                    "alphashade: only a software GPU adapter ({}): using the CPU (--backend gpu uses it anyway)",
                    ctx.adapter_name()
                );
                return Ok(Family::Cpu(AlphaShape::from_triangulation(triangulation)));
            }
            (Err(e), Backend::Gpu) => return Err(Failure::Backend(e.to_string())),
            (Err(e), _) => {
                eprintln!("alphashade: {e}: using the CPU");
                return Ok(Family::Cpu(AlphaShape::from_triangulation(triangulation)));
            }
        };
        match GpuAlphaShape::new(&ctx, triangulation.clone()) {
            Ok(gpu) => Ok(Family::Gpu(gpu)),
            Err(e) if backend == Backend::Gpu => Err(gpu_failure(e)),
            Err(e) => {
                eprintln!("alphashade: the GPU failed ({e}): using the CPU");
                Ok(Family::Cpu(AlphaShape::from_triangulation(triangulation)))
            }
        }
    }

    fn triangulation(&self) -> &alphashade::Triangulation {
        match self {
            Family::Cpu(f) => f.triangulation(),
            Family::Gpu(f) => f.triangulation(),
        }
    }

    fn filtration(&self) -> &alphashade::Filtration {
        match self {
            Family::Cpu(f) => f.filtration(),
            Family::Gpu(f) => f.filtration(),
        }
    }

    fn at(
        &self,
        alpha: Alpha,
        mode: Mode,
        filter: &AreaFilter,
        mesh: &MeshOptions,
    ) -> Result<alphashade::Shape, Failure> {
        let mut c = match self {
            Family::Cpu(f) => f.classify(alpha, mode),
            Family::Gpu(f) => f.classify(alpha, mode).map_err(gpu_failure)?,
        };
        c.filter_areas(self.triangulation(), mode, filter)?;
        c.apply_mesh_options(self.triangulation(), self.filtration(), mode, mesh)?;
        Ok(alphashade::Shape::from_classification(
            self.triangulation(),
            &c,
            alpha,
            mode,
        ))
    }

    fn backend(&self) -> &'static str {
        match self {
            Family::Cpu(_) => "cpu",
            Family::Gpu(_) => "gpu",
        }
    }

    fn adapter(&self) -> Option<String> {
        match self {
            Family::Cpu(_) => None,
            Family::Gpu(f) => Some(f.context().adapter_name()),
        }
    }
}

/// A GPU that is missing or too small is "backend unavailable" (exit 3); anything else it
/// reports is a bug of ours (exit 1).
fn gpu_failure(e: GpuError) -> Failure {
    match e {
        GpuError::NoAdapter(_)
        | GpuError::RequestDevice(_)
        | GpuError::OutOfMemory(_)
        | GpuError::TooLarge(_) => Failure::Backend(e.to_string()),
        GpuError::Validation(_) | GpuError::Wait(_) => Failure::Internal(e.to_string()),
    }
}

fn alpha_of(args: &ShapeArgs, family: &Family) -> Result<Alpha, Failure> {
    let a = if let Some(r) = args.alpha {
        Alpha::radius(r)
    } else if let Some(a) = args.alpha_squared {
        Alpha::squared(a)
    } else if let Some(a) = args.alpha_inverse {
        Alpha::inverse(a)
    } else if let Some(a) = args.alpha_inverse_squared {
        Alpha::inverse_squared(a)
    } else if let Some(spec) = &args.auto {
        return auto_alpha(spec, family);
    } else {
        return Err(Failure::User("an α is required (--alpha R, …)".into()));
    };
    Ok(a?)
}

fn auto_alpha(spec: &str, family: &Family) -> Result<Alpha, Failure> {
    let (t, f) = (family.triangulation(), family.filtration());
    let found = match spec {
        "one-region" => topology::optimal_alpha(t, f).one_region,
        "all-points" => topology::optimal_alpha(t, f).all_points,
        _ => match spec.strip_prefix("components=").map(str::parse::<usize>) {
            Some(Ok(k)) if k >= 1 => topology::optimal_alpha_for_components(t, f, k),
            _ => {
                return Err(Failure::User(format!(
                    "--auto {spec}: expected one-region, all-points or components=K (K ≥ 1)"
                )))
            }
        },
    };
    found.ok_or_else(|| {
        Failure::User(format!(
            "--auto {spec}: no α qualifies (the points have no triangles: fewer than 3 or all collinear)"
        ))
    })
}

fn area_filter(args: &ShapeArgs) -> Result<AreaFilter, Failure> {
    let bound = |name: &str, v: Option<f64>| match v {
        Some(a) if a.is_nan() || a < 0.0 => {
            Err(Failure::User(format!("--{name} {a}: expected an area ≥ 0")))
        }
        Some(a) => Ok(a),
        None => Ok(0.0),
    };
    let mut filter = AreaFilter {
        fill_holes_below: bound("fill-holes-below", args.fill_holes_below)?,
        drop_regions_below: bound("drop-regions-below", args.drop_regions_below)?,
    };
    if args.no_holes {
        filter.fill_holes_below = f64::INFINITY;
    }
    Ok(filter)
}

/// Writes to `-o OUT` atomically, or to standard output.
fn emit(
    output: &Option<PathBuf>,
    input: &PathBuf,
    write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<(), Failure> {
    match output {
        Some(path) if path.as_os_str() != "-" => Ok(write_file_atomically(
            path,
            std::slice::from_ref(input),
            write,
        )?),
        _ => {
            let stdout = std::io::stdout();
            let mut w = std::io::BufWriter::with_capacity(1 << 20, stdout.lock());
            match write(&mut w).and_then(|_| w.flush()) {
                Ok(()) => Ok(()),
                // A closed pipe (`| head`) is the reader's choice, not an error of ours.
                Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
                Err(e) => Err(Failure::User(format!("<stdout>: {e}"))),
            }
        }
    }
}

pub fn shape(args: ShapeArgs) -> Result<(), Failure> {
    let format = match (args.format, &args.output) {
        (Some(f), _) => f,
        (None, Some(path)) => OutputFormat::from_path(path).unwrap_or(OutputFormat::Json),
        (None, None) => OutputFormat::Json,
    };
    let points = read_points_file(&args.input.input, args.input.input_format)?;
    let family = Family::build(&points, args.backend)?;
    let alpha = alpha_of(&args, &family)?;
    let filter = area_filter(&args)?;
    let mesh = MeshOptions {
        protect_points: args.protect_points,
        prevent_windmills: args.prevent_windmills,
        largest_region_only: args.largest_region,
    };
    let shape = family.at(alpha, args.mode, &filter, &mesh)?;
    let adapter = family.adapter();
    let doc = ShapeDocument {
        shape: &shape,
        points: &points,
        unique_points: family.triangulation().unique_points(),
        duplicates: family.triangulation().duplicate_groups(),
        backend: family.backend(),
        adapter: adapter.as_deref(),
    };
    emit(&args.output, &args.input.input, |w| {
        write_shape(&doc, format, w)
    })
}

pub fn spectrum(args: SpectrumArgs) -> Result<(), Failure> {
    if args.format != "json" {
        return Err(Failure::User(format!(
            "--format {}: spectrum is written as json only",
            args.format
        )));
    }
    let points = read_points_file(&args.input.input, args.input.input_format)?;
    let family = Family::build(&points, args.backend)?;
    if let Family::Gpu(gpu) = &family {
        // The filtration order from the GPU radix sort (equal to the CPU's).
        gpu.sort_on_gpu().map_err(gpu_failure)?;
    }
    let (t, f) = (family.triangulation(), family.filtration());
    if args.betti_curve {
        let curve = topology::betti_curve(t, f);
        return emit(&args.output, &args.input.input, |w| {
            writeln!(w, "radius,b0,b1")?;
            for (r, b0, b1) in &curve {
                writeln!(w, "{r:?},{b0},{b1}")?;
            }
            Ok(())
        });
    }
    let values = f.spectrum(args.mode);
    let (pairs, optimal) = topology::persistence_and_optimal(t, f);
    let adapter = family.adapter();
    let doc = SpectrumDocument {
        mode: args.mode.name(),
        backend: family.backend(),
        adapter: adapter.as_deref(),
        values: &values,
        persistence: pairs
            .iter()
            .map(|p| PairDocument {
                dim: p.dimension,
                birth: p.birth,
                death: p.death,
            })
            .collect(),
        optimal: OptimalDocument {
            one_region: optimal.one_region.map(|a| a.radius_value()),
            all_points: optimal.all_points.map(|a| a.radius_value()),
        },
    };
    emit(&args.output, &args.input.input, |w| {
        serde_json::to_writer(&mut *w, &doc)?;
        w.write_all(b"\n")
    })
}

/// The `spectrum` JSON (CLI.md), serialized straight from these structs: millions of values
/// and pairs, no intermediate JSON tree.
#[derive(serde::Serialize)]
struct SpectrumDocument<'a> {
    mode: &'a str,
    backend: &'a str,
    adapter: Option<&'a str>,
    values: &'a [f64],
    persistence: Vec<PairDocument>,
    optimal: OptimalDocument,
}

#[derive(serde::Serialize)]
struct PairDocument {
    dim: usize,
    birth: f64,
    death: Option<f64>,
}

#[derive(serde::Serialize)]
struct OptimalDocument {
    one_region: Option<f64>,
    all_points: Option<f64>,
}

/// `alphashade disks`.
#[derive(Args, Debug)]
#[command(group(ArgGroup::new("radius_choice").required(true).args(["radius", "radius_squared"])))]
pub struct DisksArgs {
    #[command(flatten)]
    pub input: InputArgs,
    /// The disks' radius r.
    #[arg(long, value_name = "R")]
    pub radius: Option<f64>,
    /// The disks' squared radius r².
    #[arg(long, value_name = "A")]
    pub radius_squared: Option<f64>,
    /// Output file (default: standard output).
    #[arg(short = 'o', long = "output", value_name = "OUT")]
    pub output: Option<PathBuf>,
}

/// The `disks` JSON.
#[derive(serde::Serialize)]
struct DisksDocument {
    radius: f64,
    squared: f64,
    area: f64,
    perimeter: f64,
    input_points: usize,
    unique_points: usize,
    /// Edges and triangles of the α-complex at r (the union's nerve).
    edges: usize,
    triangles: usize,
}

pub fn disks(args: DisksArgs) -> Result<(), Failure> {
    let alpha = match (args.radius, args.radius_squared) {
        (Some(r), _) => Alpha::radius(r)?,
        (_, Some(a)) => Alpha::squared(a)?,
        (None, None) => return Err(Failure::User("--radius R is required".into())),
    };
    if !alpha.squared_radius().is_finite() {
        return Err(Failure::User(
            "--radius: expected a finite radius (infinite disks cover the plane)".into(),
        ));
    }
    let points = read_points_file(&args.input.input, args.input.input_format)?;
    let family = AlphaShape::new(&points)?;
    let union = family.union_of_disks(alpha);
    let doc = DisksDocument {
        radius: alpha.radius_value(),
        squared: alpha.squared_radius(),
        area: union.area,
        perimeter: union.perimeter,
        input_points: family.triangulation().input_points(),
        unique_points: union.vertices,
        edges: union.edges,
        triangles: union.triangles,
    };
    emit(&args.output, &args.input.input, |w| {
        serde_json::to_writer(&mut *w, &doc)?;
        w.write_all(b"\n")
    })
}

/// Seeded point sets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Generator {
    /// Uniform in the unit square.
    Uniform,
    /// Uniform in the annulus 0.5 ≤ r ≤ 1.
    Annulus,
    /// Eight blobs.
    Clusters,
    /// Uniform inside a capital "A".
    LetterA,
}

/// `alphashade generate`.
#[derive(Args, Debug)]
pub struct GenerateArgs {
    /// Which point set.
    #[arg(value_enum)]
    pub kind: Generator,
    /// Number of points.
    #[arg(long, default_value_t = 10_000)]
    pub points: usize,
    /// Seed (ChaCha8: the same points everywhere).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Output file (default: standard output).
    #[arg(short = 'o', long = "output", value_name = "OUT")]
    pub output: Option<PathBuf>,
}

pub fn generate(args: GenerateArgs) -> Result<(), Failure> {
    use alphashade::generate;
    if args.points == 0 || args.points > 100_000_000 {
        return Err(Failure::User(format!(
            "--points {}: expected 1 … 100000000",
            args.points
        )));
    }
    let (n, seed) = (args.points, args.seed);
    let points = match args.kind {
        Generator::Uniform => generate::uniform(n, seed),
        Generator::Annulus => generate::annulus(n, 0.5, 1.0, seed),
        Generator::Clusters => generate::clusters(n, 8, 0.12, seed),
        Generator::LetterA => generate::letter_a(n, seed),
    };
    emit(&args.output, &PathBuf::new(), |w| {
        for p in &points {
            // {:?} prints the shortest representation that round-trips.
            writeln!(w, "{:?} {:?}", p[0], p[1])?;
        }
        Ok(())
    })
}
