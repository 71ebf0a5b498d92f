//! `spectrum`, `disks` and `generate`, and what the commands share (input arguments,
//! parsers, writing to a file or standard output).

use std::io::Write;
use std::path::PathBuf;

use alphashade::internals::topology;
use alphashade::io::json::JsonObject;
use alphashade::io::output::write_file_atomically;
use alphashade::io::read::{read_file, InputFormat, PointFile, ReadOptions, WeightColumn};
use alphashade::io::table::{write_betti_curve, write_betti_curve_squared};
use alphashade::io::{Crs, OutputFormat};
use alphashade::{Alpha, AlphaShape, Mode};
use clap::{ArgGroup, Args, ValueEnum};

use crate::engine::{Backend, Engine};
use crate::Failure;

/// Where the input comes from.
#[derive(Args, Debug)]
pub struct InputArgs {
    /// Point file (text/CSV, GeoJSON, PLY, LAS/LAZ), or `-` for standard input.
    pub input: PathBuf,
    /// Input format: text (or csv), geojson, ply or las (LAS and LAZ) (default: from the
    /// extension; on standard input, from the first bytes; text otherwise).
    #[arg(long, value_parser = parse_input_format)]
    pub input_format: Option<InputFormat>,
    #[command(flatten)]
    pub columns: ColumnArgs,
}

impl InputArgs {
    /// The points of the input, and their weights with `--weights`/`--radii` (`--crs` is
    /// for `shape`, whose outputs carry it).
    pub fn read(&self) -> Result<PointFile, Failure> {
        if self.columns.crs.is_some() {
            return Err(Failure::User(
                "--crs: only shape writes a CRS (JSON, GeoJSON, a .prj beside WKT); this command writes none".into(),
            ));
        }
        Ok(read_file(
            &self.input,
            self.input_format,
            &self.columns.options()?,
        )?)
    }
}

/// How the input is read: columns of delimited text, LAS classes, thinning, the CRS.
#[derive(Args, Debug, Clone, Default)]
pub struct ColumnArgs {
    /// The header's name of the x column (default: x, lon, long, lng, longitude or easting).
    #[arg(long = "x", value_name = "NAME")]
    pub x_column: Option<String>,
    /// The header's name of the y column (default: y, lat, latitude or northing).
    #[arg(long = "y", value_name = "NAME")]
    pub y_column: Option<String>,
    /// Numbers are written with a decimal comma (`0,5`; fields separated by `;` or tabs).
    #[arg(long)]
    pub decimal_comma: bool,
    /// LAS/LAZ: only points of these classification codes, e.g. `--class 2,6` (ground and
    /// buildings).
    #[arg(long = "class", value_name = "CODES", value_delimiter = ',')]
    pub classes: Vec<u8>,
    /// Only every N-th point (the 1st, the N+1-th, …; after --class).
    #[arg(long, value_name = "N")]
    pub every: Option<std::num::NonZeroUsize>,
    /// The points' CRS, `EPSG:N` or a WKT definition: replaces what the file says (a GeoJSON
    /// `crs` member, a LAS header's). Written to JSON and GeoJSON, and as a `.prj` beside WKT.
    #[arg(long, value_name = "CRS", value_parser = parse_crs)]
    pub crs: Option<Crs>,
    /// Weighted points (delimited text): each point's weight w — the squared radius of its
    /// disk, any real number — from the column named w or weight, else the third. The α is
    /// then CGAL's and GUDHI's squared value A (`--alpha-squared A`, negative allowed): at A
    /// point i's disk has squared radius w + A.
    #[arg(long, conflicts_with = "radii")]
    pub weights: bool,
    /// Weighted points given by radius r ≥ 0 (w = r²), from the column named r or radius,
    /// else the third.
    #[arg(long)]
    pub radii: bool,
    /// The header's name of the weight (or radius) column.
    #[arg(long, value_name = "NAME")]
    pub weight_column: Option<String>,
}

impl ColumnArgs {
    pub fn options(&self) -> Result<ReadOptions, Failure> {
        if self.weight_column.is_some() && !self.weights && !self.radii {
            return Err(Failure::User(
                "--weight-column names the column of --weights or --radii: pass one of them".into(),
            ));
        }
        Ok(ReadOptions {
            x_column: self.x_column.clone(),
            y_column: self.y_column.clone(),
            decimal_comma: self.decimal_comma,
            classes: (!self.classes.is_empty()).then(|| self.classes.clone()),
            every: self.every,
            crs: self.crs.clone(),
            weights: (self.weights || self.radii).then(|| WeightColumn {
                name: self.weight_column.clone(),
                radius: self.radii,
            }),
        })
    }
}

fn parse_crs(s: &str) -> Result<Crs, String> {
    Crs::parse(s).map_err(|e| e.to_string())
}

pub(crate) fn parse_input_format(s: &str) -> Result<InputFormat, String> {
    s.parse()
}
pub(crate) fn parse_output_format(s: &str) -> Result<OutputFormat, String> {
    s.parse()
}
pub(crate) fn parse_mode(s: &str) -> Result<Mode, String> {
    s.parse()
}

/// A number as typed (`inf` allowed): one whose decimal would round to 0 or to ∞ is refused
/// (the double would silently be another number than the one written), as is NaN.
pub(crate) fn parse_number(s: &str) -> Result<f64, String> {
    let text = s.trim();
    let value: f64 = text
        .parse()
        .map_err(|_| format!("'{}' is not a number", alphashade::io::read::shown(text)))?;
    let unsigned = text.trim_start_matches(['+', '-']);
    let mantissa = unsigned.split(['e', 'E']).next().unwrap_or("");
    let is_digits = mantissa.bytes().all(|b| b.is_ascii_digit() || b == b'.');
    if value.is_nan() {
        return Err(format!("{text} is not a number"));
    }
    if is_digits && value == 0.0 && mantissa.bytes().any(|b| (b'1'..=b'9').contains(&b)) {
        return Err(format!(
            "{text} is below the smallest positive double (about 4.9e-324)"
        ));
    }
    if is_digits && value.is_infinite() {
        return Err(format!(
            "{text} is beyond the largest double (about 1.8e308); write inf for an infinite value"
        ));
    }
    Ok(value)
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

/// Writes `write`'s text to `output` (standard output for `None` or `-`), whole or not at
/// all, never over `input`.
pub(crate) fn emit(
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

pub fn spectrum(args: SpectrumArgs) -> Result<(), Failure> {
    if args.format != "json" {
        return Err(Failure::User(format!(
            "--format {}: spectrum is written as json only",
            args.format
        )));
    }
    let input = args.input.read()?;
    let engine = Engine::new(args.backend, false)?;
    let family = engine.build(&input.points, input.weights.as_deref())?;
    let weighted = input.weights.is_some();
    // The filtration order from the GPU radix sort when there is one (equal to the CPU's).
    family.sort()?;
    let (t, f) = (family.triangulation(), family.filtration());
    if args.betti_curve {
        // Weighted: in A units (`A,b0,b1`), as the spectrum's values.
        if weighted {
            let curve = family.family().betti_curve_squared();
            return emit(&args.output, &args.input.input, |w| {
                write_betti_curve_squared(&curve, w)
            });
        }
        let curve = family.family().betti_curve();
        return emit(&args.output, &args.input.input, |w| {
            write_betti_curve(&curve, w)
        });
    }
    let adapter = family.adapter();
    // The document of docs/CLI.md, field by field: millions of values and pairs, formatted on
    // every core, no intermediate JSON tree. The values are found and go out while the
    // persistence sweeps run (they leave a core idle part of the time).
    emit(&args.output, &args.input.input, |w| {
        std::thread::scope(|scope| {
            let sweeps = scope.spawn(|| match weighted {
                true => (
                    topology::persistence_squared(t, f),
                    topology::optimal_alpha(t, f),
                ),
                false => topology::persistence_and_optimal(t, f),
            });
            let mut json = JsonObject::new(&mut *w)?;
            json.field("mode", args.mode.name())?;
            json.field("backend", family.backend())?;
            json.field("adapter", &adapter.as_deref())?;
            // Weighted: every value in A units, signed; else the critical radii.
            if weighted {
                json.field("weighted", &true)?;
                json.numbers("values_squared", &f.spectrum_squared(args.mode))?;
            } else {
                json.numbers("values", &f.spectrum(args.mode))?;
            }
            let (pairs, optimal) = sweeps
                .join()
                .map_err(|_| std::io::Error::other("the persistence sweep failed"))?;
            let unit = |a: Alpha| match weighted {
                true => a.as_squared(),
                false => a.as_radius(),
            };
            json.persistence("persistence", &pairs)?;
            json.field(
                "optimal",
                &OptimalDocument {
                    one_region: optimal.one_region.map(unit),
                    all_points: optimal.all_points.map(unit),
                },
            )?;
            json.end()?;
            w.write_all(b"\n")
        })
    })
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
    /// The disks' squared radius r²; for weighted points (`--weights`, `--radii`) the A of
    /// every disk's squared radius w + A (negative allowed).
    #[arg(
        long,
        value_name = "A",
        visible_alias = "alpha-squared",
        allow_negative_numbers = true
    )]
    pub radius_squared: Option<f64>,
    /// Only json is available.
    #[arg(long, default_value = "json")]
    pub format: String,
    /// Output file (default: standard output).
    #[arg(short = 'o', long = "output", value_name = "OUT")]
    pub output: Option<PathBuf>,
}

/// The `disks` JSON.
#[derive(serde::Serialize)]
struct DisksDocument {
    /// None for weighted points: their disks' radii differ.
    #[serde(skip_serializing_if = "Option::is_none")]
    radius: Option<f64>,
    squared: f64,
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    weighted: bool,
    area: f64,
    perimeter: f64,
    input_points: usize,
    unique_points: usize,
    /// Edges and triangles of the α-complex at r (the union's nerve).
    edges: usize,
    triangles: usize,
}

pub fn disks(args: DisksArgs) -> Result<(), Failure> {
    if args.format != "json" {
        return Err(Failure::User(format!(
            "--format {}: disks is written as json only",
            args.format
        )));
    }
    let alpha = match (args.radius, args.radius_squared) {
        (Some(r), _) => Alpha::radius(r)?,
        (_, Some(a)) => Alpha::squared(a)?,
        (None, None) => return Err(Failure::User("--radius R is required".into())),
    };
    if !alpha.as_squared().is_finite() {
        return Err(Failure::User(
            "--radius: expected a finite radius (infinite disks cover the plane)".into(),
        ));
    }
    let input = args.input.read()?;
    let (family, weighted) = match &input.weights {
        Some(w) => (AlphaShape::weighted(&input.points, w)?, true),
        None if args.radius.is_none() && alpha.as_squared() < 0.0 => {
            return Err(Failure::User(format!(
                "--radius-squared {}: a squared radius is ≥ 0 (a negative A is for weighted points: --weights)",
                alpha.as_squared()
            )))
        }
        None => (AlphaShape::new(&input.points)?, false),
    };
    if weighted && args.radius.is_some() {
        return Err(Failure::User(
            "--radius: weighted disks have radii √(w + A) of their own: give --alpha-squared A"
                .into(),
        ));
    }
    let union = family.union_of_disks(alpha);
    let doc = DisksDocument {
        radius: (!weighted).then_some(alpha.as_radius()),
        squared: alpha.as_squared(),
        weighted,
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
