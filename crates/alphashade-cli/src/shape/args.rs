//! The arguments of `alphashade shape` and what is made of them before any input is read:
//! the α (fixed, or chosen per input), the area filter and mesh options (in the order they
//! act, refusing those that contradict), and the inputs with their patterns expanded.

use std::path::{Path, PathBuf};

use alphashade::io::read::InputFormat;
use alphashade::io::OutputFormat;
use alphashade::tiles::file::TileSize;
use alphashade::AreaFilter;
use alphashade::{Alpha, MeshOptions, Mode};
use clap::{ArgGroup, Args};

use crate::commands::{
    parse_input_format, parse_mode, parse_number, parse_output_format, ColumnArgs,
};
use crate::engine::{Backend, Family};
use crate::Failure;

/// `alphashade shape`.
#[derive(Args, Debug)]
#[command(group(ArgGroup::new("alpha_choice").required(true).args(["alpha", "alpha_squared", "alpha_inverse", "alpha_inverse_squared", "alphas_from", "auto"])))]
pub struct ShapeArgs {
    /// Point files (text/CSV, GeoJSON, PLY), `-` for standard input, or quoted glob
    /// patterns (`'data/*.csv'`).
    #[arg(required = true, value_name = "INPUT")]
    pub inputs: Vec<PathBuf>,
    /// Input format: text (or csv), geojson, ply or las (LAS and LAZ) (default: from the
    /// extension; on standard input, from the first bytes; text otherwise).
    #[arg(long, value_parser = parse_input_format)]
    pub input_format: Option<InputFormat>,
    #[command(flatten)]
    pub columns: ColumnArgs,
    /// α as the radius r of the empty disk; several: `--alpha 0.1,0.2,0.5`.
    #[arg(long, value_name = "R", value_delimiter = ',', value_parser = parse_number)]
    pub alpha: Vec<f64>,
    /// α as the squared radius r² (CGAL, GUDHI, PostGIS); for weighted points (`--weights`,
    /// `--radii`) the A of every disk's squared radius w + A, negative allowed.
    #[arg(long, value_name = "A", value_delimiter = ',', value_parser = parse_number, allow_negative_numbers = true)]
    pub alpha_squared: Vec<f64>,
    /// α as the inverse radius 1/r (Python `alphashape`).
    #[arg(long, value_name = "A", value_delimiter = ',', value_parser = parse_number)]
    pub alpha_inverse: Vec<f64>,
    /// α as the inverse squared radius 1/r² (BurstTriangulator).
    #[arg(long, value_name = "A", value_delimiter = ',', value_parser = parse_number)]
    pub alpha_inverse_squared: Vec<f64>,
    /// Radii read from a file: numbers separated by spaces, commas or lines (`#` comments).
    #[arg(long, value_name = "FILE")]
    pub alphas_from: Option<PathBuf>,
    /// Automatic α, said on standard error in the four conventions: `outline` (the middle of
    /// the longest plateau with one region that takes in half the points or more: what
    /// `alphashade suggest` recommends), `one-region` (the smallest α whose shape covers
    /// every point in one region), `all-points` (the smallest α whose shape covers every
    /// point), `components=K` (the smallest α that covers every point in at most K regions,
    /// 1 ≤ K ≤ the number of points). Not sure which α? Run `alphashade suggest INPUT`.
    #[arg(long, value_name = "SPEC")]
    pub auto: Option<String>,
    /// regularized (default) or general.
    #[arg(long, default_value = "regularized", value_parser = parse_mode)]
    pub mode: Mode,
    /// auto (default), cpu or gpu.
    #[arg(long, value_enum, default_value = "auto")]
    pub backend: Backend,
    /// Output file (default: standard output), or a directory (an existing one, a path
    /// ending in `/`, or any path when there are several outputs) for names from
    /// `--name-template`. A link is followed; a device or FIFO is written into.
    #[arg(short = 'o', long = "output", value_name = "OUT")]
    pub output: Option<PathBuf>,
    /// json, geojson, wkt, svg, png, obj, ply, gpkg (GeoPackage) or fgb (FlatGeobuf)
    /// (default: from OUT's extension, else json).
    #[arg(long, value_parser = parse_output_format)]
    pub format: Option<OutputFormat>,
    /// Output names in a directory: {stem} (the input's file name without extension),
    /// {input} (the input's path, separators as `_`), {parent} (its folder's name),
    /// {radius}, {squared} (r², or A for weighted points), {alpha} (as given, in its
    /// convention), {index} (of the α, from 0) and {ext} (of the format). Default:
    /// `{stem}_r{radius}.{ext}`, for weighted points `{stem}_A{squared}.{ext}`.
    #[arg(long)]
    pub name_template: Option<String>,
    /// Write a summary of every (input, α) — area, regions, holes, b0, b1, timings, errors —
    /// as JSON, or CSV for a `.csv` path (`-`: standard output). Regions are the shape's
    /// edge-connected parts and holes its polygons' holes; b0 and b1 count parts that touch
    /// at a single vertex as one and the cycles such a touch closes as holes.
    #[arg(long, value_name = "PATH")]
    pub summary: Option<PathBuf>,
    /// Inputs processed in parallel (at most one per input).
    #[arg(long, default_value_t = 1, value_name = "N")]
    pub jobs: usize,
    /// GeoJSON: one feature per region (a Polygon with its area, perimeter, holes and the
    /// α), instead of one MultiPolygon with the shape's measures.
    #[arg(long)]
    pub explode: bool,
    /// No progress bar and no notes on standard error (errors are still reported).
    #[arg(short, long)]
    pub quiet: bool,
    /// Fill the holes of area below A (regularized mode).
    #[arg(long, value_name = "A", value_parser = parse_number)]
    pub fill_holes_below: Option<f64>,
    /// Drop the regions of area below A, after filling holes (regularized mode).
    #[arg(long, value_name = "A", value_parser = parse_number)]
    pub drop_regions_below: Option<f64>,
    /// Fill every hole (regularized mode).
    #[arg(long)]
    pub no_holes: bool,
    /// Every point keeps at least one triangle (BurstTriangulator `ProtectPoints`;
    /// regularized mode; not with --drop-regions-below or --largest-region).
    #[arg(long)]
    pub protect_points: bool,
    /// No vertex whose triangles split into several fans: a manifold mesh
    /// (BurstTriangulator `PreventWindmills`; regularized mode).
    #[arg(long)]
    pub prevent_windmills: bool,
    /// Keep only the region of largest area (regularized mode).
    #[arg(long)]
    pub largest_region: bool,
    /// Compute tile by tile, out of core, for files larger than memory: `auto` (about 10⁶
    /// points a tile, at least 8 radii) or the tiles' side. The file is read twice, each point
    /// spilled to the tiles that need it; the same polygons, regions, holes and Betti numbers
    /// as without (text/CSV and LAS/LAZ are streamed; json, geojson, wkt, gpkg and fgb
    /// outputs; no weights, --auto, GPU or area and mesh options).
    #[arg(long, value_name = "auto|SIZE", value_parser = parse_tiles)]
    pub tiles: Option<TileSize>,
    /// Where --tiles spills the tiles (default: the system's temporary directory): a
    /// directory of the run's own is made there and removed at the end.
    #[arg(long, value_name = "DIR", requires = "tiles")]
    pub spill_dir: Option<PathBuf>,
}

/// `--tiles auto|SIZE`.
fn parse_tiles(s: &str) -> Result<TileSize, String> {
    if s == "auto" {
        return Ok(TileSize::Auto);
    }
    match parse_number(s) {
        Ok(side) if side > 0.0 && side.is_finite() => Ok(TileSize::Side(side)),
        _ => Err(format!(
            "'{s}': expected auto or a tile side (a positive number)"
        )),
    }
}

/// What `--tiles` cannot do, refused before anything is read.
pub fn check_tiled(args: &ShapeArgs, format: OutputFormat) -> Result<(), Failure> {
    let refused = |what: &str| Err(Failure::User(format!("--tiles with {what}")));
    if args.columns.weights || args.columns.radii {
        return refused("weights: tiles are of unweighted points");
    }
    if args.auto.is_some() {
        return refused("--auto: the α comes from the whole spectrum; give --alpha R");
    }
    if args.backend == Backend::Gpu {
        return refused("--backend gpu: the tiles are computed on the CPU");
    }
    if args.inputs.iter().any(|i| i.as_os_str() == "-") {
        return refused("standard input: a tiled file is read twice; give a file");
    }
    if matches!(
        format,
        OutputFormat::Svg | OutputFormat::Png | OutputFormat::Obj | OutputFormat::Ply
    ) {
        return refused(&format!(
            "{}: it needs every point or triangle in memory; write json, geojson, wkt, gpkg or fgb",
            format.name()
        ));
    }
    let options = [
        (args.fill_holes_below.is_some(), "--fill-holes-below"),
        (args.drop_regions_below.is_some(), "--drop-regions-below"),
        (args.no_holes, "--no-holes"),
        (args.protect_points, "--protect-points"),
        (args.prevent_windmills, "--prevent-windmills"),
        (args.largest_region, "--largest-region"),
    ];
    if let Some((_, flag)) = options.iter().find(|(given, _)| *given) {
        return refused(&format!("{flag}: it acts on the whole shape's triangles"));
    }
    Ok(())
}

/// The α values asked for: fixed, or computed per input.
pub enum AlphaChoice {
    Fixed(Vec<Alpha>),
    Auto(String),
}

impl AlphaChoice {
    /// The α of the arguments (a repeated one is refused: its two outputs would be one).
    pub fn from_args(args: &ShapeArgs) -> Result<AlphaChoice, Failure> {
        if let Some(spec) = &args.auto {
            return Ok(AlphaChoice::Auto(spec.clone()));
        }
        let convert = |flag: &str, values: &[f64], make: fn(f64) -> alphashade::Result<Alpha>| {
            let alphas = values
                .iter()
                .map(|&v| make(v).map_err(|e| Failure::User(format!("--{flag} {v}: {e}"))))
                .collect::<Result<Vec<_>, _>>()?;
            refuse_repeats(&alphas, |i| format!("--{flag} {}", values[i]))?;
            Ok::<_, Failure>(alphas)
        };
        let weighted = args.columns.weights || args.columns.radii;
        if let Some(a) = args.alpha_squared.iter().find(|&&a| a < 0.0 && !weighted) {
            return Err(Failure::User(format!(
                "--alpha-squared {a}: a squared radius is ≥ 0 (a negative A is for weighted \
                 points: --weights or --radii)"
            )));
        }
        let alphas = if !args.alpha.is_empty() {
            convert("alpha", &args.alpha, Alpha::radius)?
        } else if !args.alpha_squared.is_empty() {
            convert("alpha-squared", &args.alpha_squared, Alpha::squared)?
        } else if !args.alpha_inverse.is_empty() {
            convert("alpha-inverse", &args.alpha_inverse, Alpha::inverse)?
        } else if !args.alpha_inverse_squared.is_empty() {
            convert(
                "alpha-inverse-squared",
                &args.alpha_inverse_squared,
                Alpha::inverse_squared,
            )?
        } else if let Some(path) = &args.alphas_from {
            read_radii(path)?
        } else {
            return Err(Failure::User("an α is required (--alpha R, …)".into()));
        };
        Ok(AlphaChoice::Fixed(alphas))
    }

    /// How many outputs each input gives.
    pub fn count(&self) -> usize {
        match self {
            AlphaChoice::Fixed(a) => a.len(),
            AlphaChoice::Auto(_) => 1,
        }
    }

    pub fn resolve(&self, family: &Family<'_>) -> Result<Vec<Alpha>, Failure> {
        match self {
            AlphaChoice::Fixed(a) => Ok(a.clone()),
            AlphaChoice::Auto(spec) => Ok(vec![auto_alpha(spec, family)?]),
        }
    }
}

/// An α given twice is an error naming it (`what(i)` says where the `i`th came from).
fn refuse_repeats(alphas: &[Alpha], what: impl Fn(usize) -> String) -> Result<(), Failure> {
    for (i, a) in alphas.iter().enumerate() {
        if let Some(j) = alphas[..i].iter().position(|b| b == a) {
            let (this, that) = (what(i), what(j));
            let repeated = match this == that {
                true => format!("{this} is given twice"),
                false => format!("{this} is the same α as {that}"),
            };
            return Err(Failure::User(format!(
                "{repeated}: each α is asked once (its outputs would be one)"
            )));
        }
    }
    Ok(())
}

/// Radii from a file: numbers separated by whitespace or commas, `#` to the end of a line.
fn read_radii(path: &Path) -> Result<Vec<Alpha>, Failure> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| Failure::User(format!("{}: {e}", path.display())))?;
    let mut radii = Vec::new();
    let mut places = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let data = line.split('#').next().unwrap_or("");
        for word in data.split(|c: char| c.is_whitespace() || c == ',') {
            if word.is_empty() {
                continue;
            }
            let at = format!("{}:{}", path.display(), n + 1);
            let r = parse_number(word).map_err(|e| Failure::User(format!("{at}: {e}")))?;
            radii.push(Alpha::radius(r).map_err(|e| Failure::User(format!("{at}: {e}")))?);
            places.push(format!("{at}: {word}"));
        }
    }
    if radii.is_empty() {
        return Err(Failure::User(format!(
            "{}: no radius in the file",
            path.display()
        )));
    }
    refuse_repeats(&radii, |i| places[i].clone())?;
    Ok(radii)
}

fn auto_alpha(spec: &str, family: &Family<'_>) -> Result<Alpha, Failure> {
    let family = family.family();
    let found =
        match spec {
            // Plateaus are intervals of one radius: weighted discs have radii of their own.
            "outline" if family.is_weighted() => return Err(Failure::User(
                "--auto outline: its plateaus are intervals of one radius; for weighted points \
                 take one-region, all-points or components=K"
                    .into(),
            )),
            "outline" => family.outline_alpha(),
            "one-region" => family.optimal_alpha().one_region,
            "all-points" => family.optimal_alpha().all_points,
            _ => match spec.strip_prefix("components=").map(str::parse::<usize>) {
                Some(Ok(k)) if (1..=family.triangulation().unique_points()).contains(&k) => {
                    family.optimal_alpha_for_components(k)
                }
                Some(Ok(k)) if k >= 1 => {
                    return Err(Failure::User(format!(
                        "--auto {spec}: {k} regions cannot be asked of {} points",
                        family.triangulation().unique_points()
                    )))
                }
                _ => {
                    return Err(Failure::User(format!(
                "--auto {spec}: expected outline, one-region, all-points or components=K (K ≥ 1)"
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

/// The area filter and the mesh options. They act in one order — the mesh options add
/// triangles (protected points, then windmill gaps), the area filter then fills small
/// holes (which only merges fans: no windmill comes back) and drops small regions, and the
/// largest region is kept last — so the result satisfies each of them; the pairs no order
/// can satisfy (a protected point's triangle may be a small region, or off the largest) are
/// refused.
pub fn shape_options(args: &ShapeArgs) -> Result<(AreaFilter, MeshOptions), Failure> {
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
    let mesh = MeshOptions {
        protect_points: args.protect_points,
        prevent_windmills: args.prevent_windmills,
        largest_region_only: args.largest_region,
    };
    if args.protect_points {
        for (given, flag) in [
            (filter.drop_regions_below > 0.0, "--drop-regions-below"),
            (args.largest_region, "--largest-region"),
        ] {
            if given {
                return Err(Failure::User(format!(
                    "--protect-points with {flag}: a protected point's triangle can be a \
                     region that {flag} removes; choose one"
                )));
            }
        }
    }
    Ok((filter, mesh))
}

/// Paths as given, with glob patterns expanded (in byte order of the paths; names that are
/// not UTF-8 included); a pattern that matches nothing is an error, a plain path that does
/// not exist is left for the reader to report. Wildcards match within one path component,
/// and a leading `.` only literally, as in a shell.
pub fn expand_inputs(inputs: &[PathBuf]) -> Result<Vec<PathBuf>, Failure> {
    let mut out = Vec::new();
    for input in inputs {
        let is_pattern = input
            .as_os_str()
            .as_encoded_bytes()
            .iter()
            .any(|b| b"*?[".contains(b));
        if input.as_os_str() == "-" || input.exists() || !is_pattern {
            out.push(input.clone());
            continue;
        }
        let mut matched = expand_pattern(input)?;
        if matched.is_empty() {
            return Err(Failure::User(format!(
                "{}: the pattern matches no file",
                input.display()
            )));
        }
        matched.sort_by(|a, b| a.as_os_str().cmp(b.as_os_str()));
        out.extend(matched);
    }
    if out.iter().filter(|p| p.as_os_str() == "-").count() > 1 {
        return Err(Failure::User(
            "standard input (-) can be read only once".into(),
        ));
    }
    Ok(out)
}

/// The existing paths `pattern` matches, component by component: a component without
/// wildcards is taken as it is, one with them is matched against the entries of the
/// directories so far (their names compared as text, any bytes that are not UTF-8 as one
/// replacement character, so such files are found too).
fn expand_pattern(pattern: &Path) -> Result<Vec<PathBuf>, Failure> {
    let options = glob::MatchOptions {
        case_sensitive: true,
        require_literal_separator: true,
        require_literal_leading_dot: true,
    };
    let mut found = vec![PathBuf::new()];
    for component in pattern.components() {
        let text = component.as_os_str().to_string_lossy();
        if !text.contains(['*', '?', '[']) {
            found.iter_mut().for_each(|p| p.push(component));
            continue;
        }
        let wanted = glob::Pattern::new(&text).map_err(|e| {
            Failure::User(format!("{}: not a valid pattern: {e}", pattern.display()))
        })?;
        let mut next = Vec::new();
        for dir in &found {
            let listed = if dir.as_os_str().is_empty() {
                Path::new(".")
            } else {
                dir.as_path()
            };
            let Ok(entries) = std::fs::read_dir(listed) else {
                continue;
            };
            for entry in entries.flatten() {
                let name = entry.file_name();
                if wanted.matches_with(&name.to_string_lossy(), options) {
                    next.push(dir.join(name));
                }
            }
        }
        found = next;
    }
    Ok(found.into_iter().filter(|p| p.exists()).collect())
}
