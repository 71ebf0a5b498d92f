//! The work of a run: each input read and built once, its α made side by side, every
//! output written whole to a temporary file and committed by a thread of its own.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::{mpsc, Mutex};
use std::time::{Duration, Instant};

use alphashade::io::output::{stage_file, StagedFile};
use alphashade::io::read::{read_file, ReadOptions};
use alphashade::io::{write_shape, Crs, DocumentPoints, OutputFormat, ShapeDocument};
use alphashade::tiles::file::{shapes_of_file, FileTiling, TileSize};
use alphashade::AreaFilter;
use alphashade::{Alpha, Batch as Prepared, MeshOptions};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;

use super::args::{AlphaChoice, ShapeArgs};
use super::naming::{number, Paths, Role, Template};
use super::summary::{ms, Run};
use crate::commands::emit;
use crate::engine::{Engine, Family};
use crate::Failure;

/// The number of α of one input from which a run makes them as one batch
/// (`AlphaShape::batch`: every simplex's step among them, the edges on a boundary at some
/// step, a region forest for exactly them — about three labellings' time — after which each
/// shape skips most of its classification, its edge scan and its region labelling): it
/// pays from a handful of α.
const BATCH_FROM_ALPHAS: usize = 5;

/// Where the outputs go.
pub enum Destination {
    /// One output: standard output or one file.
    Single(Option<PathBuf>),
    /// Named by the template in a directory.
    Directory(PathBuf, Template),
}

/// What every input's work shares.
pub struct Batch<'a> {
    pub args: &'a ShapeArgs,
    pub engine: Engine,
    pub choice: AlphaChoice,
    /// The α as given (the shortest form of the number typed), for `{alpha}`.
    pub given: Vec<String>,
    pub filter: AreaFilter,
    pub mesh: MeshOptions,
    pub format: OutputFormat,
    pub destination: Destination,
    pub inputs: Vec<PathBuf>,
    pub read_options: ReadOptions,
    /// Every path of the run; the names an automatic α gives are added as they are known.
    pub paths: Mutex<Paths>,
    pub progress: ProgressBar,
    /// Where the outputs of a directory go to be committed (see [`Finisher`]).
    pub finisher: mpsc::SyncSender<StagedFile>,
}

/// Commits the staged outputs of a batch — each one's fsync, then its rename over an
/// earlier run's file — on a thread of its own, so the threads making shapes do not wait
/// for each output to reach the disk. [`Finisher::failures`] waits for the last one and
/// names those that failed. At most [`Finisher::BEHIND`] outputs wait (each holds an open
/// file); a shape finished beyond that waits for room. Dropped without `failures` (a
/// panic unwinding), it still waits for the outputs sent, so none is left half-done.
pub struct Finisher {
    thread: Option<std::thread::JoinHandle<Vec<(PathBuf, alphashade::Error)>>>,
}

impl Finisher {
    const BEHIND: usize = 32;

    /// The finisher's thread and where to send it the outputs (a thread the system will not
    /// start is the user's to fix: exit 2).
    pub fn start() -> Result<(Finisher, mpsc::SyncSender<StagedFile>), Failure> {
        let (sender, staged) = mpsc::sync_channel::<StagedFile>(Self::BEHIND);
        let thread = std::thread::Builder::new()
            .name("finisher".into())
            .spawn(move || {
                staged
                    .into_iter()
                    .filter_map(|file| {
                        let path = file.path().to_path_buf();
                        file.commit().err().map(|e| (path, e))
                    })
                    .collect()
            })
            .map_err(|e| Failure::User(format!("cannot start a thread: {e}")))?;
        Ok((
            Finisher {
                thread: Some(thread),
            },
            sender,
        ))
    }

    /// Once every sender is gone: the outputs that could not be committed.
    pub fn failures(mut self) -> Result<Vec<(PathBuf, alphashade::Error)>, Failure> {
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

/// The progress bar: on a terminal only, never in a pipe or with `--quiet`.
pub fn progress_bar(total: u64, quiet: bool) -> ProgressBar {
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

impl Batch<'_> {
    pub fn run_input(&self, input: &Path) -> Vec<Run> {
        if let Some(size) = self.args.tiles {
            return self.run_tiled(input, size);
        }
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
        let (points, crs, weights) =
            match read_file(input, self.args.input_format, &self.read_options) {
                Ok(file) => (file.points, file.crs, file.weights),
                Err(e) => {
                    self.progress.inc(self.choice.count() as u64);
                    return failed(e.into(), None);
                }
            };
        let read_ms = ms(start.elapsed());
        self.progress
            .set_message(format!("{name}: {} points: triangulating", points.len()));
        let start = Instant::now();
        let family = match self.engine.build(&points, weights.as_deref()) {
            Ok(f) => f,
            Err(e) => {
                self.progress.inc(self.choice.count() as u64);
                return failed(e, Some(read_ms));
            }
        };
        let build_ms = ms(start.elapsed());
        let alphas = match self.choice.resolve(&family) {
            Ok(a) => {
                if let (AlphaChoice::Auto(spec), false) = (&self.choice, self.args.quiet) {
                    self.progress.suspend(|| {
                        eprintln!(
                            "alphashade: {name}: --auto {spec} chose {}",
                            match family.family().is_weighted() {
                                true => format!("--alpha-squared {}", a[0].as_squared()),
                                false => crate::suggest::conventions(a[0]),
                            }
                        )
                    });
                }
                a
            }
            Err(e) => {
                self.progress.inc(self.choice.count() as u64);
                return failed(e, Some(read_ms));
            }
        };
        // Several α known up front, shapes the options do not change: one batch.
        let batched = alphas.len() >= BATCH_FROM_ALPHAS
            && self.filter.is_identity()
            && self.mesh.is_identity();
        let batch = batched.then(|| family.family().batch(&alphas));
        let one = |(index, &alpha): (usize, &Alpha)| {
            self.progress
                .set_message(format!("{name}: radius {}", number(alpha.as_radius())));
            let mut run = Run {
                input: name.clone(),
                alpha: Some(self.given_text(alpha, index)),
                // Weighted disks have radii of their own: the row says A.
                radius: (!family.family().is_weighted()).then(|| alpha.as_radius()),
                squared: Some(alpha.as_squared()),
                mode: self.args.mode.name(),
                backend: Some(family.backend()),
                read_ms: Some(read_ms),
                build_ms: Some(build_ms),
                ..Default::default()
            };
            if let Err(failure) = self.one_alpha(
                &family,
                batch.as_ref(),
                (&points, crs.as_ref()),
                input,
                (alpha, index),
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
        alphas.par_iter().enumerate().map(one).collect()
    }

    /// Where the output of `input` at the `index`th α goes in a directory, checked against
    /// the run's other paths when its name was not known before the run (an automatic α).
    /// The `index`th α as the user wrote it, or (from a file, or automatic) its radius.
    fn given_text(&self, alpha: Alpha, index: usize) -> String {
        match self.given.get(index) {
            Some(g) => g.clone(),
            None => number(alpha.as_radius()),
        }
    }

    fn output_path(
        &self,
        dir: &Path,
        template: &Template,
        input: &Path,
        (alpha, index): (Alpha, usize),
    ) -> Result<PathBuf, Failure> {
        let given = self.given_text(alpha, index);
        let path = dir.join(template.render(input, alpha, &given, index, self.format.extension()));
        if matches!(self.choice, AlphaChoice::Auto(_)) && template.names_the_alpha() {
            let what = format!(
                "of {} at radius {}",
                input.display(),
                number(alpha.as_radius())
            );
            self.paths
                .lock()
                .map_err(|_| Failure::Internal("the run's paths are poisoned".into()))?
                .add(Role::Output, &path, what)?;
        }
        Ok(path)
    }

    /// Commits a staged output on the finisher's thread (a failure there is put on this
    /// run at the end), or here when the finisher is gone.
    fn commit(&self, staged: StagedFile) -> Result<(), Failure> {
        if let Err(mpsc::SendError(staged)) = self.finisher.send(staged) {
            staged.commit()?;
        }
        Ok(())
    }

    fn one_alpha(
        &self,
        family: &Family<'_>,
        batch: Option<&Prepared<'_>>,
        (points, crs): (&[[f64; 2]], Option<&Crs>),
        input: &Path,
        (alpha, index): (Alpha, usize),
        run: &mut Run,
    ) -> Result<(), Failure> {
        let start = Instant::now();
        let (mode, filter, options) = (self.args.mode, &self.filter, &self.mesh);
        let shape = family.at(batch, alpha, mode, filter, options)?;
        // The mesh formats are written from the mesh of the same triangles.
        let mesh = match self.format {
            OutputFormat::Obj | OutputFormat::Ply => {
                Some(family.mesh(alpha, mode, filter, options)?)
            }
            _ => None,
        };
        run.shape_ms = Some(ms(start.elapsed()));
        run.triangles = Some(shape.triangles.len());
        let adapter = family.adapter();
        let doc = ShapeDocument {
            shape: &shape,
            points: points.into(),
            unique_points: family.triangulation().unique_points()
                + family.triangulation().hidden_vertices().len(),
            duplicates: family.triangulation().duplicate_groups(),
            backend: family.backend(),
            adapter: adapter.as_deref(),
            mesh: mesh.as_ref(),
            crs,
            per_region: self.args.explode,
            hidden_vertices: family
                .family()
                .is_weighted()
                .then(|| family.triangulation().hidden_vertices()),
        };
        self.write(&doc, input, (alpha, index), run)
    }

    /// The shape of `input` at `alphas`, tile by tile (`--tiles`), each α written as without.
    fn run_tiled(&self, input: &Path, size: TileSize) -> Vec<Run> {
        let name = input.display().to_string();
        let base = || Run {
            input: name.clone(),
            mode: self.args.mode.name(),
            backend: Some("cpu"),
            ..Default::default()
        };
        let mut run = base();
        let AlphaChoice::Fixed(alphas) = &self.choice else {
            run.failure = Some(Failure::User("--tiles needs the α given".into()));
            return vec![run];
        };
        let tiling = FileTiling {
            format: self.args.input_format,
            options: &self.read_options,
            size,
            spill_dir: self.args.spill_dir.as_deref(),
            keep_triangles: self.format == OutputFormat::Json,
        };
        let start = Instant::now();
        let progress = &mut |message: String| self.progress.set_message(message);
        let tiled = shapes_of_file(input, alphas, self.args.mode, &tiling, progress);
        let build_ms = ms(start.elapsed());
        let tiled = match tiled {
            Ok(t) => t,
            Err(e) => {
                self.progress.inc(alphas.len() as u64);
                let failure = Failure::from(e);
                run.error = Some(failure.message().to_string());
                run.failure = Some(failure);
                return vec![run];
            }
        };
        if !self.args.quiet {
            self.progress.suspend(|| {
                eprintln!(
                    "alphashade: {name}: {} points in {} × {} tiles of side {}",
                    tiled.input_points,
                    tiled.grid.columns(),
                    tiled.grid.rows(),
                    number(tiled.grid.size())
                )
            });
        }
        let runs = alphas
            .iter()
            .zip(&tiled.shapes)
            .enumerate()
            .map(|(index, (&alpha, merged))| {
                let mut run = Run {
                    alpha: Some(self.given_text(alpha, index)),
                    radius: Some(alpha.as_radius()),
                    squared: Some(alpha.as_squared()),
                    build_ms: Some(build_ms),
                    ..base()
                };
                let shape = &merged.shape;
                run.triangles = Some(merged.counts[2] as usize);
                let doc = ShapeDocument {
                    shape,
                    points: DocumentPoints::Used {
                        input_points: tiled.input_points,
                        by_index: &merged.points,
                    },
                    unique_points: merged.unique_points as usize,
                    duplicates: &merged.duplicates,
                    backend: "cpu",
                    adapter: None,
                    mesh: None,
                    crs: tiled.crs.as_ref(),
                    per_region: self.args.explode,
                    hidden_vertices: None,
                };
                if let Err(failure) = self.write(&doc, input, (alpha, index), &mut run) {
                    run.error = Some(failure.message().to_string());
                    run.failure = Some(failure);
                }
                self.progress.inc(1);
                run
            });
        runs.collect()
    }

    /// Writes a shape's document where the run's outputs go.
    fn write(
        &self,
        doc: &ShapeDocument<'_>,
        input: &Path,
        (alpha, index): (Alpha, usize),
        run: &mut Run,
    ) -> Result<(), Failure> {
        let shape = doc.shape;
        run.area = Some(shape.area);
        run.perimeter = Some(shape.perimeter);
        run.regions = Some(shape.regions);
        run.holes = Some(shape.holes);
        run.b0 = Some(shape.betti[0]);
        run.b1 = Some(shape.betti[1]);
        let write = |w: &mut dyn Write| write_shape(doc, self.format, w);
        let start = Instant::now();
        let path = match &self.destination {
            Destination::Single(output) => output.clone().filter(|p| p.as_os_str() != "-"),
            Destination::Directory(dir, template) => {
                Some(self.output_path(dir, template, input, (alpha, index))?)
            }
        };
        // A WKT file's CRS goes in a .prj beside it, checked before anything is written.
        let prj = path.as_ref().and_then(|p| doc.prj_beside(p, self.format));
        if let Some((prj, text)) = &prj {
            prj_replaceable(prj, text)?;
        }
        match (&self.destination, &path) {
            (Destination::Single(output), _) => {
                emit(output, &input.to_path_buf(), write)?;
                run.output = output.as_ref().map(|p| p.display().to_string());
            }
            (Destination::Directory(..), Some(path)) => {
                self.commit(stage_file(path, &self.inputs, write)?)?;
                run.output = Some(path.display().to_string());
            }
            (Destination::Directory(..), None) => unreachable!("a directory's output has a path"),
        }
        if let Some((prj, text)) = prj {
            self.commit(stage_file(&prj, &self.inputs, |w| {
                w.write_all(text.as_bytes())
            })?)?;
        }
        run.write_ms = Some(ms(start.elapsed()));
        Ok(())
    }
}

/// A `.prj` may replace one with the same text (an earlier run's), never another CRS's:
/// beside `roads.shp`, `roads.prj` is the shapefile's.
fn prj_replaceable(prj: &Path, text: &str) -> Result<(), Failure> {
    match std::fs::read(prj) {
        Ok(old) if old != text.as_bytes() => Err(Failure::User(format!(
            "{}: exists with another CRS's text: it is not replaced (remove it, or write the WKT elsewhere)",
            prj.display()
        ))),
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The finisher commits what it is sent, and names what it could not commit (here: the
    /// directory is gone by then, so the rename fails) without losing the others.
    #[test]
    fn finisher_commits_and_names_failures() {
        let root = tempfile::tempdir().unwrap();
        let (kept, gone) = (root.path().join("kept"), root.path().join("gone"));
        std::fs::create_dir_all(&kept).unwrap();
        std::fs::create_dir_all(&gone).unwrap();
        let (finisher, sender) = Finisher::start().unwrap();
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
    }
}
