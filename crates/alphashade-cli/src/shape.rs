//! `alphashade shape`: one input at one α (the CLI.md contract), or a batch — several inputs
//! (paths or quoted glob patterns), several α per input reusing one filtration, files in
//! parallel (`--jobs`), outputs named by a template in a directory, a summary of every
//! (input, α), and a progress bar on a terminal.

use std::collections::HashSet;
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::sync::{mpsc, Mutex};
use std::time::{Duration, Instant};

use alphashade::area_filter::AreaFilter;
use alphashade::io::read::{read_points_file, InputFormat};
use alphashade::io::write::{
    stage_file, write_file_atomically, write_json_sharing, write_shape, OutputFormat,
    ShapeDocument, StagedFile, TriangleText,
};
use alphashade::{topology, Alpha, MeshOptions, Mode};
use clap::{ArgGroup, Args};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use crate::commands::{emit, parse_input_format, parse_mode, parse_output_format};
use crate::engine::{Backend, Engine, Family};
use crate::Failure;

/// `alphashade shape`.
#[derive(Args, Debug)]
#[command(group(ArgGroup::new("alpha_choice").required(true).args(["alpha", "alpha_squared", "alpha_inverse", "alpha_inverse_squared", "alphas_from", "auto"])))]
pub struct ShapeArgs {
    /// Point files (text/CSV, GeoJSON, PLY), `-` for standard input, or quoted glob
    /// patterns (`'data/*.csv'`).
    #[arg(required = true, value_name = "INPUT")]
    pub inputs: Vec<PathBuf>,
    /// Input format (default: from the extension; text otherwise).
    #[arg(long, value_parser = parse_input_format)]
    pub input_format: Option<InputFormat>,
    /// α as the radius r of the empty disk; several: `--alpha 0.1,0.2,0.5`.
    #[arg(long, value_name = "R", value_delimiter = ',')]
    pub alpha: Vec<f64>,
    /// α as the squared radius r² (CGAL, GUDHI, PostGIS).
    #[arg(long, value_name = "A", value_delimiter = ',')]
    pub alpha_squared: Vec<f64>,
    /// α as the inverse radius 1/r (Python `alphashape`).
    #[arg(long, value_name = "A", value_delimiter = ',')]
    pub alpha_inverse: Vec<f64>,
    /// α as the inverse squared radius 1/r² (BurstTriangulator).
    #[arg(long, value_name = "A", value_delimiter = ',')]
    pub alpha_inverse_squared: Vec<f64>,
    /// Radii read from a file: numbers separated by spaces, commas or lines (`#` comments).
    #[arg(long, value_name = "FILE")]
    pub alphas_from: Option<PathBuf>,
    /// Automatic α: one-region, all-points or components=K.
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
    /// `--name-template`.
    #[arg(short = 'o', long = "output", value_name = "OUT")]
    pub output: Option<PathBuf>,
    /// json, geojson, wkt, svg, png, obj or ply (default: from OUT's extension, else json).
    #[arg(long, value_parser = parse_output_format)]
    pub format: Option<OutputFormat>,
    /// Output names in a directory: {stem} (the input's file stem), {radius}, {index}
    /// (of the α, from 0) and {ext} (of the format).
    #[arg(long, default_value = "{stem}_r{radius}.{ext}")]
    pub name_template: String,
    /// Write a summary of every (input, α) — area, regions, b0, b1, timings, errors — as
    /// JSON, or CSV for a `.csv` path (`-`: standard output).
    #[arg(long, value_name = "PATH")]
    pub summary: Option<PathBuf>,
    /// Inputs processed in parallel.
    #[arg(long, default_value_t = 1, value_name = "N")]
    pub jobs: usize,
    /// No progress bar and no notes on standard error (errors are still reported).
    #[arg(short, long)]
    pub quiet: bool,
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

/// The α values asked for: fixed, or computed per input.
enum AlphaChoice {
    Fixed(Vec<Alpha>),
    Auto(String),
}

impl AlphaChoice {
    fn from_args(args: &ShapeArgs) -> Result<AlphaChoice, Failure> {
        if let Some(spec) = &args.auto {
            return Ok(AlphaChoice::Auto(spec.clone()));
        }
        let convert = |values: &[f64], make: fn(f64) -> alphashade::Result<Alpha>| {
            values
                .iter()
                .map(|&v| make(v).map_err(Failure::from))
                .collect::<Result<Vec<_>, _>>()
        };
        let alphas = if !args.alpha.is_empty() {
            convert(&args.alpha, Alpha::radius)?
        } else if !args.alpha_squared.is_empty() {
            convert(&args.alpha_squared, Alpha::squared)?
        } else if !args.alpha_inverse.is_empty() {
            convert(&args.alpha_inverse, Alpha::inverse)?
        } else if !args.alpha_inverse_squared.is_empty() {
            convert(&args.alpha_inverse_squared, Alpha::inverse_squared)?
        } else if let Some(path) = &args.alphas_from {
            read_radii(path)?
        } else {
            return Err(Failure::User("an α is required (--alpha R, …)".into()));
        };
        Ok(AlphaChoice::Fixed(alphas))
    }

    /// How many outputs each input gives.
    fn count(&self) -> usize {
        match self {
            AlphaChoice::Fixed(a) => a.len(),
            AlphaChoice::Auto(_) => 1,
        }
    }

    fn resolve(&self, family: &Family<'_>) -> Result<Vec<Alpha>, Failure> {
        match self {
            AlphaChoice::Fixed(a) => Ok(a.clone()),
            AlphaChoice::Auto(spec) => Ok(vec![auto_alpha(spec, family)?]),
        }
    }
}

/// Radii from a file: numbers separated by whitespace or commas, `#` to the end of a line.
fn read_radii(path: &Path) -> Result<Vec<Alpha>, Failure> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| Failure::User(format!("{}: {e}", path.display())))?;
    let mut radii = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let data = line.split('#').next().unwrap_or("");
        for word in data.split(|c: char| c.is_whitespace() || c == ',') {
            if word.is_empty() {
                continue;
            }
            let at = || format!("{}:{}", path.display(), n + 1);
            let r: f64 = word
                .parse()
                .map_err(|_| Failure::User(format!("{}: '{word}' is not a number", at())))?;
            radii.push(Alpha::radius(r).map_err(|e| Failure::User(format!("{}: {e}", at())))?);
        }
    }
    if radii.is_empty() {
        return Err(Failure::User(format!(
            "{}: no radius in the file",
            path.display()
        )));
    }
    Ok(radii)
}

fn auto_alpha(spec: &str, family: &Family<'_>) -> Result<Alpha, Failure> {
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

/// Paths as given, with glob patterns expanded (sorted); a pattern that matches nothing is
/// an error, a plain path that does not exist is left for the reader to report.
fn expand_inputs(inputs: &[PathBuf]) -> Result<Vec<PathBuf>, Failure> {
    let mut out = Vec::new();
    for input in inputs {
        let text = input.to_string_lossy();
        let is_pattern = text.contains(['*', '?', '[']);
        if input.as_os_str() == "-" || input.exists() || !is_pattern {
            out.push(input.clone());
            continue;
        }
        let paths = glob::glob(&text)
            .map_err(|e| Failure::User(format!("{text}: not a valid pattern: {e}")))?;
        let mut matched: Vec<PathBuf> = paths.filter_map(|p| p.ok()).collect();
        if matched.is_empty() {
            return Err(Failure::User(format!(
                "{text}: the pattern matches no file"
            )));
        }
        matched.sort();
        out.extend(matched);
    }
    if out.iter().filter(|p| p.as_os_str() == "-").count() > 1 {
        return Err(Failure::User(
            "standard input (-) can be read only once".into(),
        ));
    }
    Ok(out)
}

fn extension(format: OutputFormat) -> &'static str {
    match format {
        OutputFormat::Json => "json",
        OutputFormat::GeoJson => "geojson",
        OutputFormat::Wkt => "wkt",
        OutputFormat::Svg => "svg",
        OutputFormat::Obj => "obj",
        OutputFormat::Ply => "ply",
        OutputFormat::Png => "png",
    }
}

/// An output name from the template.
fn render_name(template: &str, stem: &str, alpha: Alpha, index: usize, ext: &str) -> String {
    template
        .replace("{stem}", stem)
        .replace("{radius}", &alpha.radius_value().to_string())
        .replace("{index}", &index.to_string())
        .replace("{ext}", ext)
}

fn check_template(
    template: &str,
    several_alphas: bool,
    several_inputs: bool,
) -> Result<(), Failure> {
    let bad = |why: &str| {
        Err(Failure::User(format!(
            "--name-template '{template}': {why}"
        )))
    };
    let mut rest = template;
    while let Some(open) = rest.find('{') {
        let Some(close) = rest[open..].find('}') else {
            return bad("an unclosed '{'");
        };
        let name = &rest[open + 1..open + close];
        if !["stem", "radius", "index", "ext"].contains(&name) {
            return bad(&format!(
                "unknown placeholder {{{name}}} (stem, radius, index, ext)"
            ));
        }
        rest = &rest[open + close + 1..];
    }
    if template.contains('/') || template.contains('\\') || template.contains("..") {
        return bad("a name, not a path");
    }
    if several_alphas && !(template.contains("{radius}") || template.contains("{index}")) {
        return bad("several α need {radius} or {index} in the name");
    }
    if several_inputs && !template.contains("{stem}") {
        return bad("several inputs need {stem} in the name");
    }
    Ok(())
}

/// Where the outputs go.
enum Destination {
    /// One output: standard output or one file.
    Single(Option<PathBuf>),
    /// Named by the template in a directory.
    Directory(PathBuf),
}

/// One row of the summary: one (input, α), or one input that failed before any α.
#[derive(serde::Serialize, Default)]
struct Run {
    input: String,
    radius: Option<f64>,
    squared: Option<f64>,
    mode: &'static str,
    backend: Option<&'static str>,
    output: Option<String>,
    triangles: Option<usize>,
    area: Option<f64>,
    perimeter: Option<f64>,
    regions: Option<usize>,
    holes: Option<usize>,
    b0: Option<usize>,
    b1: Option<usize>,
    /// Reading and building the filtration: once per input, the same on each of its rows.
    read_ms: Option<f64>,
    build_ms: Option<f64>,
    shape_ms: Option<f64>,
    /// Formatting and writing the output; a directory's outputs are made durable and
    /// renamed into place after that, by the finisher.
    write_ms: Option<f64>,
    error: Option<String>,
    #[serde(skip)]
    failure: Option<Failure>,
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

/// The number of α of one input from which a run prepares for them
/// (`AlphaShape::prepare_regions_beside`: every simplex's step among them and a region
/// forest for exactly them, built beside the first shapes; with JSON output, the triangles'
/// text formatted once, beside the triangulation's last pass). At 1M points that is
/// ~110 ms of one core for the forest, ~40 ms of CPU for the steps, ~60 for the edges that
/// are on a boundary at some step and ~90 for the text, and each shape then skips most of
/// its classification, its edge scan, its region labelling and its triangles' formatting:
/// it pays from a handful of α.
const PREPARE_FROM_ALPHAS: usize = 5;

/// What every input's work shares.
struct Batch<'a> {
    args: &'a ShapeArgs,
    engine: Engine,
    choice: AlphaChoice,
    filter: AreaFilter,
    mesh: MeshOptions,
    format: OutputFormat,
    destination: Destination,
    inputs: Vec<PathBuf>,
    written: Mutex<HashSet<PathBuf>>,
    progress: ProgressBar,
    /// Where the outputs of a directory go to be committed (see [`Finisher`]).
    finisher: mpsc::SyncSender<StagedFile>,
}

/// Commits the staged outputs of a batch — each one's fsync, then its rename over an
/// earlier run's file — on a thread of its own, so the threads making shapes do not wait
/// for each output to reach the disk (at 1M points an output's fsync waits ~20 ms, and the
/// rename frees the old file's blocks). [`Finisher::failures`] waits for the last one and
/// names those that failed. At most [`Finisher::BEHIND`] outputs wait (each holds an open
/// file); a shape finished beyond that waits for room. Dropped without `failures` (a
/// panic unwinding), it still waits for the outputs sent, so none is left half-done.
struct Finisher {
    thread: Option<std::thread::JoinHandle<Vec<(PathBuf, alphashade::Error)>>>,
}

impl Finisher {
    const BEHIND: usize = 32;

    fn start() -> (Finisher, mpsc::SyncSender<StagedFile>) {
        let (sender, staged) = mpsc::sync_channel::<StagedFile>(Self::BEHIND);
        let thread = std::thread::spawn(move || {
            staged
                .into_iter()
                .filter_map(|file| {
                    let path = file.path().to_path_buf();
                    file.commit().err().map(|e| (path, e))
                })
                .collect()
        });
        let thread = Some(thread);
        (Finisher { thread }, sender)
    }

    /// Once every sender is gone: the outputs that could not be committed.
    fn failures(mut self) -> Result<Vec<(PathBuf, alphashade::Error)>, Failure> {
        match self.thread.take().map(|t| t.join()) {
            Some(Ok(failures)) => Ok(failures),
            _ => Err(Failure::Internal(
                "the thread committing the outputs failed".into(),
            )),
        }
    }
}

impl Drop for Finisher {
    fn drop(&mut self) {
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}

impl Batch<'_> {
    fn run_input(&self, input: &Path) -> Vec<Run> {
        let name = input.display().to_string();
        let failed = |failure: Failure, read_ms: Option<f64>| {
            vec![Run {
                input: name.clone(),
                mode: self.args.mode.name(),
                read_ms,
                error: Some(failure.message().to_string()),
                failure: Some(failure),
                ..Default::default()
            }]
        };
        self.progress.set_message(format!("{name}: reading"));
        let start = Instant::now();
        let points = match read_points_file(input, self.args.input_format) {
            Ok(p) => p,
            Err(e) => {
                self.progress.inc(self.choice.count() as u64);
                return failed(e.into(), None);
            }
        };
        let read_ms = ms(start.elapsed());
        self.progress
            .set_message(format!("{name}: {} points: triangulating", points.len()));
        let start = Instant::now();
        // A run that will prepare its α (see below) formats the triangles' text while the
        // triangulation finds its edges on one core.
        let sharing_text = self.shares_text(self.choice.count());
        let built = self.engine.build_beside(&points, |triangles| {
            sharing_text.then(|| TriangleText::of_input_triangles(triangles))
        });
        let (family, text) = match built {
            Ok(f) => f,
            Err(e) => {
                self.progress.inc(self.choice.count() as u64);
                return failed(e, Some(read_ms));
            }
        };
        let build_ms = ms(start.elapsed());
        let alphas = match self.choice.resolve(&family) {
            Ok(a) => a,
            Err(e) => {
                self.progress.inc(self.choice.count() as u64);
                return failed(e, Some(read_ms));
            }
        };
        let stem = if input.as_os_str() == "-" {
            "stdin".to_string()
        } else {
            input
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "points".into())
        };
        let one = |(index, &alpha): (usize, &Alpha), shared: Option<&TriangleText>| {
            self.progress
                .set_message(format!("{name}: radius {}", alpha.radius_value()));
            let mut run = Run {
                input: name.clone(),
                radius: Some(alpha.radius_value()),
                squared: Some(alpha.squared_radius()),
                mode: self.args.mode.name(),
                backend: Some(family.backend()),
                read_ms: Some(read_ms),
                build_ms: Some(build_ms),
                ..Default::default()
            };
            if let Err(failure) = self.one_alpha(
                &family,
                &points,
                input,
                &stem,
                (alpha, index),
                shared,
                &mut run,
            ) {
                run.error = Some(failure.message().to_string());
                run.failure = Some(failure);
            }
            self.progress.inc(1);
            run
        };
        // Several α of one filtration run side by side: the shape assembly is only partly
        // parallel and the writers not at all, so this keeps both cores busy. (In input
        // order in the summary, whatever finishes first.)
        use rayon::prelude::*;
        let shapes = |shared: Option<&TriangleText>| {
            alphas
                .par_iter()
                .enumerate()
                .map(|item| one(item, shared))
                .collect()
        };
        // Several α known up front share their simplices' steps and one region forest for
        // exactly them (about three labellings' cost; then each α looks up only its
        // boundary's regions), the forest built beside the first shapes, and the
        // triangles' JSON, formatted once — the shapes the area filter or the mesh options
        // change are labelled and written anyway.
        match &family {
            Family::Cpu(cpu) if self.prepares(alphas.len()) => {
                cpu.prepare_regions_beside(&alphas, || {
                    let prepared = alphas
                        .first()
                        .is_some_and(|&a| cpu.prepared_interior(a).is_some());
                    // (Made here when the build did not make it: a GPU that failed.)
                    let text = (prepared && self.format == OutputFormat::Json)
                        .then(|| text.unwrap_or_else(|| TriangleText::new(cpu.triangulation())));
                    shapes(text.as_ref())
                })
            }
            _ => shapes(None),
        }
    }

    /// Whether a run of `alphas` α on the CPU prepares for them.
    fn prepares(&self, alphas: usize) -> bool {
        alphas >= PREPARE_FROM_ALPHAS && self.filter.is_identity() && self.mesh.is_identity()
    }

    /// Whether a run of `alphas` α shares one text of the triangles between its outputs.
    fn shares_text(&self, alphas: usize) -> bool {
        self.engine.is_cpu() && self.prepares(alphas) && self.format == OutputFormat::Json
    }

    #[allow(clippy::too_many_arguments)]
    fn one_alpha(
        &self,
        family: &Family<'_>,
        points: &[[f64; 2]],
        input: &Path,
        stem: &str,
        (alpha, index): (Alpha, usize),
        shared: Option<&TriangleText>,
        run: &mut Run,
    ) -> Result<(), Failure> {
        let start = Instant::now();
        let shape = family.at(alpha, self.args.mode, &self.filter, &self.mesh)?;
        run.shape_ms = Some(ms(start.elapsed()));
        run.triangles = Some(shape.triangles.len());
        run.area = Some(shape.area);
        run.perimeter = Some(shape.perimeter);
        run.regions = Some(shape.regions);
        run.holes = Some(shape.holes());
        run.b0 = Some(shape.betti[0]);
        run.b1 = Some(shape.betti[1]);
        let adapter = family.adapter();
        let doc = ShapeDocument {
            shape: &shape,
            points,
            unique_points: family.triangulation().unique_points(),
            duplicates: family.triangulation().duplicate_groups(),
            backend: family.backend(),
            adapter: adapter.as_deref(),
        };
        // The triangles copied from the run's shared text where there is one for this α.
        let sharing = match (shared, family) {
            (Some(text), Family::Cpu(cpu)) => cpu.prepared_interior(alpha).map(|f| (text, f)),
            _ => None,
        };
        let write = |w: &mut dyn Write| match &sharing {
            Some((text, in_shape)) => write_json_sharing(&doc, text, in_shape, w),
            None => write_shape(&doc, self.format, w),
        };
        let start = Instant::now();
        match &self.destination {
            Destination::Single(output) => {
                emit(output, &input.to_path_buf(), write)?;
                run.output = output.as_ref().map(|p| p.display().to_string());
            }
            Destination::Directory(dir) => {
                let ext = extension(self.format);
                let path = dir.join(render_name(
                    &self.args.name_template,
                    stem,
                    alpha,
                    index,
                    ext,
                ));
                // Two runs never write one file: the second would lose the first.
                let fresh = self
                    .written
                    .lock()
                    .map(|mut w| w.insert(path.clone()))
                    .unwrap_or(false);
                if !fresh {
                    return Err(Failure::User(format!(
                        "{}: written already in this run (two inputs with the same stem? use --name-template)",
                        path.display()
                    )));
                }
                let staged = stage_file(&path, &self.inputs, write)?;
                // Committed by the finisher; a failure there is put on this run at the end.
                if let Err(mpsc::SendError(staged)) = self.finisher.send(staged) {
                    staged.commit()?;
                }
                run.output = Some(path.display().to_string());
            }
        }
        run.write_ms = Some(ms(start.elapsed()));
        Ok(())
    }
}

fn progress_bar(total: u64, quiet: bool) -> ProgressBar {
    if quiet || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
    if let Ok(style) =
        ProgressStyle::with_template("{spinner} [{elapsed_precise}] {wide_bar} {pos}/{len} {msg}")
    {
        bar.set_style(style);
    }
    bar.enable_steady_tick(Duration::from_millis(120));
    bar
}

pub fn shape(args: ShapeArgs) -> Result<(), Failure> {
    if args.jobs == 0 {
        return Err(Failure::User("--jobs 0: expected at least 1".into()));
    }
    let choice = AlphaChoice::from_args(&args)?;
    let filter = area_filter(&args)?;
    let mesh = MeshOptions {
        protect_points: args.protect_points,
        prevent_windmills: args.prevent_windmills,
        largest_region_only: args.largest_region,
    };
    let inputs = expand_inputs(&args.inputs)?;
    let units = inputs.len() * choice.count();
    let destination = match &args.output {
        Some(p) if p.is_dir() || p.to_string_lossy().ends_with('/') || units > 1 => {
            check_template(&args.name_template, choice.count() > 1, inputs.len() > 1)?;
            std::fs::create_dir_all(p)
                .map_err(|e| Failure::User(format!("{}: {e}", p.display())))?;
            Destination::Directory(p.clone())
        }
        None if units > 1 => {
            return Err(Failure::User(format!(
                "{units} outputs ({} input(s) × {} α): name a directory with -o DIR",
                inputs.len(),
                choice.count()
            )))
        }
        output => Destination::Single(output.clone()),
    };
    let format = match (args.format, &destination) {
        (Some(f), _) => f,
        (None, Destination::Single(Some(path))) => {
            OutputFormat::from_path(path).unwrap_or(OutputFormat::Json)
        }
        _ => OutputFormat::Json,
    };
    if let Some(summary) = &args.summary {
        let to_stdout = summary.as_os_str() == "-";
        if to_stdout && matches!(destination, Destination::Single(None)) {
            return Err(Failure::User(
                "--summary -: standard output already carries the shape; name a file".into(),
            ));
        }
    }
    let engine = Engine::new(args.backend, args.quiet)?;
    let (finisher, sender) = Finisher::start();
    let batch = Batch {
        args: &args,
        engine,
        choice,
        filter,
        mesh,
        format,
        destination,
        written: Mutex::new(HashSet::new()),
        progress: progress_bar(units as u64, args.quiet),
        inputs,
        finisher: sender,
    };
    let mut runs: Vec<Run> = if args.jobs == 1 || batch.inputs.len() == 1 {
        batch
            .inputs
            .iter()
            .flat_map(|i| batch.run_input(i))
            .collect()
    } else {
        use rayon::prelude::*;
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(args.jobs)
            .build()
            .map_err(|e| Failure::Internal(format!("--jobs {}: {e}", args.jobs)))?;
        pool.install(|| {
            batch
                .inputs
                .par_iter()
                .map(|i| batch.run_input(i))
                .collect::<Vec<_>>()
        })
        .into_iter()
        .flatten()
        .collect()
    };
    let Batch {
        progress,
        inputs,
        finisher: sender,
        ..
    } = batch;
    drop(sender);
    for (path, error) in finisher.failures()? {
        let shown = path.display().to_string();
        let failure = Failure::from(error);
        match runs
            .iter_mut()
            .find(|r| r.output.as_deref() == Some(shown.as_str()))
        {
            Some(run) => {
                run.error = Some(failure.message().to_string());
                run.failure = Some(failure);
                run.output = None;
            }
            None => runs.push(Run {
                input: shown,
                mode: args.mode.name(),
                error: Some(failure.message().to_string()),
                failure: Some(failure),
                ..Default::default()
            }),
        }
    }
    progress.finish_and_clear();
    if let Some(summary) = &args.summary {
        write_summary(summary, &runs, &inputs)?;
    }
    let failed: Vec<&Run> = runs.iter().filter(|r| r.failure.is_some()).collect();
    if units == 1 && runs.len() == 1 {
        return match runs.into_iter().next().and_then(|r| r.failure) {
            Some(f) => Err(f),
            None => Ok(()),
        };
    }
    for r in &failed {
        eprintln!("alphashade: {}", r.error.as_deref().unwrap_or("failed"));
    }
    match failed.first().and_then(|r| r.failure.as_ref()) {
        None => Ok(()),
        Some(first) => Err(first.with_message(format!(
            "{} of {} runs failed (see above{})",
            failed.len(),
            runs.len(),
            if args.summary.is_some() {
                " and the summary"
            } else {
                ""
            }
        ))),
    }
}

fn write_summary(path: &Path, runs: &[Run], inputs: &[PathBuf]) -> Result<(), Failure> {
    let csv = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("csv"));
    let failed = runs.iter().filter(|r| r.error.is_some()).count();
    let write = |w: &mut dyn Write| -> std::io::Result<()> {
        if csv {
            writeln!(w, "input,radius,squared,mode,backend,output,triangles,area,perimeter,regions,holes,b0,b1,read_ms,build_ms,shape_ms,write_ms,error")?;
            for r in runs {
                let o = |v: Option<String>| v.unwrap_or_default();
                let f = |v: Option<f64>| o(v.map(|x| format!("{x:?}")));
                let n = |v: Option<usize>| o(v.map(|x| x.to_string()));
                writeln!(
                    w,
                    "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                    csv_field(&r.input),
                    f(r.radius),
                    f(r.squared),
                    r.mode,
                    r.backend.unwrap_or(""),
                    csv_field(&o(r.output.clone())),
                    n(r.triangles),
                    f(r.area),
                    f(r.perimeter),
                    n(r.regions),
                    n(r.holes),
                    n(r.b0),
                    n(r.b1),
                    f(r.read_ms),
                    f(r.build_ms),
                    f(r.shape_ms),
                    f(r.write_ms),
                    csv_field(r.error.as_deref().unwrap_or(""))
                )?;
            }
            Ok(())
        } else {
            #[derive(serde::Serialize)]
            struct Summary<'a> {
                inputs: usize,
                runs: &'a [Run],
                failed: usize,
            }
            let doc = Summary {
                inputs: inputs.len(),
                runs,
                failed,
            };
            serde_json::to_writer_pretty(&mut *w, &doc)?;
            w.write_all(b"\n")
        }
    };
    if path.as_os_str() == "-" {
        return emit(&None, &PathBuf::new(), write);
    }
    Ok(write_file_atomically(path, inputs, write)?)
}

/// A CSV field, quoted when it holds a comma, a quote or a line break.
fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn templates_are_checked() {
        assert!(check_template("{stem}_r{radius}.{ext}", true, true).is_ok());
        assert!(check_template("{stem}.{ext}", true, false).is_err());
        assert!(check_template("{radius}.{ext}", false, true).is_err());
        assert!(check_template("../{stem}", false, false).is_err());
        assert!(check_template("{stem}_{alpha}", false, false).is_err());
        assert!(check_template("{stem", false, false).is_err());
        let a = Alpha::radius(0.25).unwrap();
        assert_eq!(
            render_name("{stem}_r{radius}_{index}.{ext}", "pts", a, 3, "svg"),
            "pts_r0.25_3.svg"
        );
    }

    /// The finisher commits what it is sent, and names what it could not commit (here: the
    /// directory is gone by then, so the rename fails) without losing the others.
    #[test]
    fn finisher_commits_and_names_failures() {
        let root = std::env::temp_dir().join(format!("alphashade-finisher-{}", std::process::id()));
        let (kept, gone) = (root.join("kept"), root.join("gone"));
        std::fs::create_dir_all(&kept).unwrap();
        std::fs::create_dir_all(&gone).unwrap();
        let (finisher, sender) = Finisher::start();
        let lost = stage_file(&gone.join("b.json"), &[], |w| w.write_all(b"b")).unwrap();
        std::fs::remove_dir_all(&gone).unwrap();
        sender.send(lost).unwrap();
        let fine = stage_file(&kept.join("a.json"), &[], |w| w.write_all(b"a")).unwrap();
        sender.send(fine).unwrap();
        drop(sender);
        let failures = finisher.failures().unwrap();
        assert_eq!(failures.len(), 1);
        assert_eq!(failures[0].0, gone.join("b.json"));
        assert!(failures[0].1.to_string().contains("b.json"));
        assert_eq!(std::fs::read_to_string(kept.join("a.json")).unwrap(), "a");
        assert_eq!(std::fs::read_dir(&kept).unwrap().count(), 1); // no temporary file left
        std::fs::remove_dir_all(&root).unwrap();
    }

    #[test]
    fn csv_fields_are_quoted_when_needed() {
        assert_eq!(csv_field("a.txt"), "a.txt");
        assert_eq!(csv_field("a,b"), "\"a,b\"");
        assert_eq!(csv_field("say \"x\""), "\"say \"\"x\"\"\"");
    }
}
