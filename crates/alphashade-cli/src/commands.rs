//! `shape` and `spectrum`.

use std::io::Write;
use std::path::PathBuf;

use alphashade::io::read::{read_points_file, InputFormat};
use alphashade::io::write::{write_file_atomically, write_shape, OutputFormat, ShapeDocument};
use alphashade::{Alpha, AlphaShape, Mode};
use clap::{ArgGroup, Args, ValueEnum};
use serde_json::json;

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
    /// json, geojson, wkt, svg, obj or ply (default: from OUT's extension, else json).
    #[arg(long, value_parser = parse_output_format)]
    pub format: Option<OutputFormat>,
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
    /// Output file (default: standard output).
    #[arg(short = 'o', long = "output", value_name = "OUT")]
    pub output: Option<PathBuf>,
}

/// The backend that will run: the GPU pipeline is not part of this build yet, so `gpu`
/// is unavailable and `auto` is the CPU.
fn resolve_backend(b: Backend) -> Result<&'static str, Failure> {
    match b {
        Backend::Gpu => Err(Failure::Backend(
            "the gpu backend is unavailable: this build has no GPU pipeline (use --backend cpu or auto)".into(),
        )),
        Backend::Auto | Backend::Cpu => Ok("cpu"),
    }
}

fn alpha_of(args: &ShapeArgs, family: &AlphaShape) -> Result<Alpha, Failure> {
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

fn auto_alpha(spec: &str, family: &AlphaShape) -> Result<Alpha, Failure> {
    let found = match spec {
        "one-region" => family.optimal_alpha().one_region,
        "all-points" => family.optimal_alpha().all_points,
        _ => match spec.strip_prefix("components=").map(str::parse::<usize>) {
            Some(Ok(k)) if k >= 1 => family.optimal_alpha_for_components(k),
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
    let backend = resolve_backend(args.backend)?;
    let points = read_points_file(&args.input.input, args.input.input_format)?;
    let family = AlphaShape::new(&points)?;
    let alpha = alpha_of(&args, &family)?;
    let shape = family.at(alpha, args.mode);
    let doc = ShapeDocument {
        shape: &shape,
        points: &points,
        unique_points: family.triangulation().unique_points(),
        duplicates: family.triangulation().duplicate_groups(),
        backend,
        adapter: None,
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
    let _backend = resolve_backend(args.backend)?;
    let points = read_points_file(&args.input.input, args.input.input_format)?;
    let family = AlphaShape::new(&points)?;
    let values = family.spectrum(args.mode);
    let persistence: Vec<_> = family
        .persistence()
        .iter()
        .map(|p| json!({"dim": p.dimension, "birth": p.birth, "death": p.death}))
        .collect();
    let optimal = family.optimal_alpha();
    let doc = json!({
        "mode": args.mode.name(),
        "values": values,
        "persistence": persistence,
        "optimal": {
            "one_region": optimal.one_region.map(|a| a.radius_value()),
            "all_points": optimal.all_points.map(|a| a.radius_value()),
        },
    });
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
