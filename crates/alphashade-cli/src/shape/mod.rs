//! `alphashade shape`: one input at one α, or a batch — several inputs (paths or quoted
//! glob patterns), several α per input reusing one filtration, files in parallel
//! (`--jobs`), outputs named by a template in a directory, a summary of every (input, α),
//! and a progress bar on a terminal. Every path of the run is checked against every other
//! before anything is written ([`naming`]).

mod args;
mod batch;
mod naming;
mod summary;

use std::path::{Path, PathBuf};
use std::sync::Mutex;

use alphashade::io::OutputFormat;

pub use args::ShapeArgs;
use args::{check_tiled, expand_inputs, shape_options, AlphaChoice};
use batch::{progress_bar, Batch, Destination, Finisher};
use naming::{number, Paths, Role, Template};
use summary::{write_summary, Run};

use crate::engine::Engine;
use crate::Failure;

/// Where the outputs go, and every path of the run checked against the others.
fn plan(
    args: &ShapeArgs,
    choice: &AlphaChoice,
    given: &[String],
    inputs: &[PathBuf],
) -> Result<(Destination, OutputFormat, Paths), Failure> {
    let units = inputs.len() * choice.count();
    let destination = match &args.output {
        Some(p) if p.is_dir() || p.to_string_lossy().ends_with('/') || units > 1 => {
            if p.exists() && !p.is_dir() {
                return Err(Failure::User(format!(
                    "-o {}: {units} outputs need a directory, and this is a file",
                    p.display()
                )));
            }
            let weighted = args.columns.weights || args.columns.radii;
            let default = match weighted {
                true => naming::WEIGHTED_TEMPLATE,
                false => naming::DEFAULT_TEMPLATE,
            };
            let text = args.name_template.as_deref().unwrap_or(default);
            let template = Template::new(text, choice.count() > 1, inputs.len() > 1)?;
            Destination::Directory(p.clone(), template)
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
    // An unknown extension is reported after the paths' checks (an output that is an input
    // says more than its extension).
    let format: Result<OutputFormat, Failure> = match (args.format, &destination) {
        (Some(f), _) => Ok(f),
        // A name without an extension is JSON; an extension that names no format is
        // refused rather than written as JSON under a misleading name.
        (None, Destination::Single(Some(path))) => match path.extension() {
            None => Ok(OutputFormat::Json),
            Some(ext) => ext
                .to_string_lossy()
                .to_ascii_lowercase()
                .parse()
                .map_err(|e| {
                    Failure::User(format!(
                        "{}: {e}; or name the format with --format",
                        path.display()
                    ))
                }),
        },
        _ => Ok(OutputFormat::Json),
    };
    let mut paths = Paths::default();
    for input in inputs.iter().filter(|i| i.as_os_str() != "-") {
        paths.add(Role::Input, input, input.display().to_string())?;
    }
    if let Some(alphas) = &args.alphas_from {
        paths.add(Role::Alphas, alphas, alphas.display().to_string())?;
    }
    // A WKT output may have a .prj beside it (when the input's CRS is known).
    let wkt = matches!(format, Ok(OutputFormat::Wkt));
    let add_output = |paths: &mut Paths, path: &Path, what: String| -> Result<(), Failure> {
        paths.add(Role::Output, path, what.clone())?;
        let prj = path.with_extension("prj");
        if wkt && prj != path {
            paths.add(Role::Output, &prj, format!("the .prj beside {what}"))?;
        }
        Ok(())
    };
    match &destination {
        Destination::Single(Some(path)) if path.as_os_str() != "-" => {
            add_output(&mut paths, path, path.display().to_string())?;
        }
        Destination::Single(_) => {}
        Destination::Directory(dir, template) => {
            // Names that depend on an automatic α are checked when it is known.
            let known = match choice {
                AlphaChoice::Fixed(alphas) => Some(alphas.clone()),
                AlphaChoice::Auto(_) if !template.names_the_alpha() => {
                    Some(vec![alphashade::Alpha::radius(0.0)?])
                }
                AlphaChoice::Auto(_) => None,
            };
            for input in inputs {
                for (index, &alpha) in known.iter().flatten().enumerate() {
                    let given = given.get(index).cloned().unwrap_or_default();
                    // (A directory's format is known: only a single file's name can fail.)
                    let ext = format.as_ref().map_or("json", |f| f.extension());
                    let name = template.render(input, alpha, &given, index, ext);
                    let what = format!(
                        "of {} at radius {}",
                        input.display(),
                        number(alpha.as_radius())
                    );
                    add_output(&mut paths, &dir.join(name), what)?;
                }
            }
        }
    }
    if let Some(summary) = &args.summary {
        if summary.as_os_str() == "-" {
            if matches!(destination, Destination::Single(None)) {
                return Err(Failure::User(
                    "--summary -: standard output already carries the shape; name a file".into(),
                ));
            }
        } else {
            paths.add(Role::Summary, summary, summary.display().to_string())?;
        }
    }
    let format = format?;
    if args.explode && format != OutputFormat::GeoJson {
        return Err(Failure::User(
            "--explode writes one feature per region, in GeoJSON: give a .geojson name or --format geojson".into(),
        ));
    }
    Ok((destination, format, paths))
}

/// What one output holds, in a line: `out.json: radius 0.05, 1 region, 1 hole, area 0.38`
/// (of weighted points: `A -0.07, …`).
fn result_line(r: &Run) -> String {
    use crate::suggest::counted;
    let alpha = match (r.radius, r.squared) {
        (Some(radius), _) => format!("radius {}", number(radius)),
        (None, Some(a)) => format!("A {}", number(a)),
        (None, None) => "α ?".into(),
    };
    format!(
        "{}: {alpha}, {}, {}, area {}",
        r.output.as_deref().unwrap_or("<stdout>"),
        counted(r.regions.unwrap_or(0), "region"),
        counted(r.holes.unwrap_or(0), "hole"),
        r.area.unwrap_or(0.0)
    )
}

pub fn shape(args: ShapeArgs) -> Result<(), Failure> {
    if args.jobs == 0 {
        return Err(Failure::User("--jobs 0: expected at least 1".into()));
    }
    let choice = AlphaChoice::from_args(&args)?;
    let given: Vec<String> = [
        &args.alpha,
        &args.alpha_squared,
        &args.alpha_inverse,
        &args.alpha_inverse_squared,
    ]
    .into_iter()
    .find(|v| !v.is_empty())
    .map(|v| v.iter().map(|&x| number(x)).collect())
    .unwrap_or_default();
    let (filter, mesh) = shape_options(&args)?;
    let inputs = expand_inputs(&args.inputs)?;
    let units = inputs.len() * choice.count();
    let (destination, format, paths) = plan(&args, &choice, &given, &inputs)?;
    if args.tiles.is_some() {
        check_tiled(&args, format)?;
    }
    if let Destination::Directory(dir, _) = &destination {
        std::fs::create_dir_all(dir)
            .map_err(|e| Failure::User(format!("{}: {e}", dir.display())))?;
    }
    // One input at a time per job: more jobs than inputs would only wait.
    let jobs = args.jobs.min(inputs.len()).max(1);
    let engine = Engine::new(args.backend, args.quiet)?;
    let (finisher, sender) = Finisher::start()?;
    let batch = Batch {
        args: &args,
        engine,
        choice,
        given,
        filter,
        mesh,
        format,
        destination,
        paths: Mutex::new(paths),
        progress: progress_bar(units as u64, args.quiet),
        read_options: args.columns.options()?,
        inputs,
        finisher: sender,
    };
    let mut runs: Vec<Run> = if jobs == 1 {
        batch
            .inputs
            .iter()
            .flat_map(|i| batch.run_input(i))
            .collect()
    } else {
        use rayon::prelude::*;
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(jobs)
            .build()
            .map_err(|e| Failure::User(format!("--jobs {jobs}: cannot start the threads: {e}")))?;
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
    if !args.quiet {
        for r in runs.iter().filter(|r| r.failure.is_none()) {
            eprintln!("alphashade: {}", result_line(r));
        }
    }
    // Every failed run is reported, whether or not the summary can be written after.
    let summary = args
        .summary
        .as_ref()
        .map(|path| write_summary(path, &runs, &inputs));
    if units == 1 && runs.len() == 1 {
        let failure = runs.into_iter().next().and_then(|r| r.failure);
        return match (failure, summary) {
            (Some(f), Some(Err(s))) => {
                eprintln!("alphashade: {}", f.message());
                Err(s)
            }
            (Some(f), _) => Err(f),
            (None, Some(Err(s))) => Err(s),
            (None, _) => Ok(()),
        };
    }
    let failed: Vec<&Run> = runs.iter().filter(|r| r.failure.is_some()).collect();
    for r in &failed {
        eprintln!("alphashade: {}", r.error.as_deref().unwrap_or("failed"));
    }
    if let Some(Err(e)) = summary {
        return Err(e);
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
