//! Every library path that makes a shape, against every golden case: one α and several in
//! one run (2, 5, 11 and 20 α, unsorted, with a repeat, α = 0 and ∞), both modes, with and
//! without the whole filtration's region forest, batches, meshes, and the GPU family (its α
//! side by side, as a run asks them; in a batch of its family). Each
//! path's shape at a golden α is checked against the oracle, and at every α it is the
//! reference's bit for bit: the shape assembled from that α's classification alone.
//! A failure names the path and the case.

#[cfg(feature = "gpu")]
#[path = "support/gpu.rs"]
mod gpu_support;
mod support;

use std::collections::{BTreeMap, HashMap};
use std::sync::Arc;

use alphashade::{Alpha, AlphaShape, Classification, Mesh, MeshOptions, Mode, Shape};
use serde_json::Value;

/// What a path makes at one α.
#[derive(Debug, PartialEq)]
enum Made {
    Shape(Shape),
    Mesh(Mesh),
}

/// Reference shapes (`Some(mode)`) and meshes (`None`) by radius bits.
type References = HashMap<(u64, Option<Mode>), Arc<Made>>;

/// One point set of the goldens, with its families.
struct Input {
    dataset: String,
    points: Vec<[f64; 2]>,
    family: AlphaShape,
    /// The golden cases of this data set by (radius bits, mode).
    goldens: BTreeMap<(u64, &'static str), Value>,
    #[cfg(feature = "gpu")]
    gpu: Option<alphashade::gpu::GpuAlphaShape>,
    /// The references made so far, by (radius bits, mode); `None` for the mesh.
    references: std::sync::Mutex<References>,
}

impl Input {
    /// The reference at `alpha`: the shape assembled from its classification, nothing
    /// shared with any other α.
    fn reference(&self, alpha: Alpha, mode: Mode) -> Shape {
        let t = self.family.triangulation();
        let c = Classification::new(t, self.family.filtration(), alpha, mode);
        Shape::from_classification(t, &c, alpha, mode)
    }

    /// The reference shape (`Some(mode)`) or mesh (`None`) at `radius`, made once.
    fn reference_of(&self, radius: f64, mode: Option<Mode>) -> Arc<Made> {
        let key = (radius.to_bits(), mode);
        if let Some(made) = self.references.lock().unwrap().get(&key) {
            return Arc::clone(made);
        }
        let alpha = Alpha::radius(radius).unwrap();
        let made = Arc::new(match mode {
            Some(mode) => Made::Shape(self.reference(alpha, mode)),
            None => {
                let t = self.family.triangulation();
                let c = Classification::new(t, self.family.filtration(), alpha, Mode::Regularized);
                Made::Mesh(Mesh::from_classification(t, &c))
            }
        });
        self.references
            .lock()
            .unwrap()
            .insert(key, Arc::clone(&made));
        made
    }

    /// The golden radii of this data set, ascending.
    fn golden_radii(&self) -> Vec<f64> {
        let mut radii: Vec<f64> = self
            .goldens
            .keys()
            .map(|&(bits, _)| f64::from_bits(bits))
            .collect();
        radii.sort_by(f64::total_cmp);
        radii.dedup();
        radii
    }
}

/// A path: its name, whether it needs the GPU, and what it makes at `alphas` in `mode`
/// (in the order given). `None`: the path does not apply (meshes are REGULARIZED).
type PathFn = fn(&Input, &[Alpha], Mode) -> Option<Vec<Made>>;

/// Runs `f` at every α side by side (one thread each), the results in the order given.
fn side_by_side<T: Send>(alphas: &[Alpha], f: impl Fn(Alpha) -> T + Sync) -> Vec<T> {
    let f = &f;
    std::thread::scope(|s| {
        let handles: Vec<_> = alphas.iter().map(|&a| s.spawn(move || f(a))).collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    })
}

fn shapes(v: Vec<Shape>) -> Option<Vec<Made>> {
    Some(v.into_iter().map(Made::Shape).collect())
}

/// A fresh family of the input's points (paths that build forests or prepare α must not
/// leave them to the next path).
fn fresh(input: &Input) -> AlphaShape {
    AlphaShape::new(&input.points).unwrap()
}

fn cpu_paths() -> Vec<(&'static str, PathFn)> {
    vec![
        ("cpu: at, α by α", |i, a, m| {
            let f = fresh(i);
            shapes(a.iter().map(|&a| f.at(a, m)).collect())
        }),
        ("cpu: at, α side by side", |i, a, m| {
            let f = fresh(i);
            shapes(side_by_side(a, |a| f.at(a, m)))
        }),
        ("cpu: at with the whole filtration's forest", |i, a, m| {
            let f = fresh(i).with_region_forest();
            shapes(side_by_side(a, |a| f.at(a, m)))
        }),
        ("cpu: a batch, its α side by side", |i, a, m| {
            let f = fresh(i);
            let batch = f.batch(a);
            shapes(side_by_side(a, |a| batch.at(a, m)))
        }),
        ("cpu: a batch beside the whole forest", |i, a, m| {
            let f = fresh(i).with_region_forest();
            let batch = f.batch(a);
            shapes(side_by_side(a, |a| batch.at(a, m)))
        }),
        ("cpu: a batch of other α asked at these", |i, a, m| {
            // Every other α (and a few new ones): the batch answers as the family.
            let f = fresh(i);
            let others: Vec<Alpha> = a
                .iter()
                .step_by(2)
                .copied()
                .chain([Alpha::radius(1e-3).unwrap()])
                .collect();
            let batch = f.batch(&others);
            shapes(a.iter().map(|&a| batch.at(a, m)).collect())
        }),
        ("cpu: classify, then the shape from it", |i, a, m| {
            let f = &i.family;
            let t = f.triangulation();
            shapes(
                a.iter()
                    .map(|&a| Shape::from_classification(t, &f.classify(a, m), a, m))
                    .collect(),
            )
        }),
        ("cpu: mesh", |i, a, m| {
            (m == Mode::Regularized).then(|| {
                let f = fresh(i);
                let o = MeshOptions::default();
                side_by_side(a, |a| Made::Mesh(f.mesh(a, &o).unwrap()))
            })
        }),
    ]
}

#[cfg(feature = "gpu")]
fn gpu_paths() -> Vec<(&'static str, PathFn)> {
    fn gpu(i: &Input) -> &alphashade::gpu::GpuAlphaShape {
        i.gpu.as_ref().unwrap()
    }
    vec![
        ("gpu: at, α by α", |i, a, m| {
            shapes(a.iter().map(|&a| gpu(i).at(a, m).unwrap()).collect())
        }),
        ("gpu: at, α side by side", |i, a, m| {
            shapes(side_by_side(a, |a| gpu(i).at(a, m).unwrap()))
        }),
        (
            "gpu: classify side by side, then the shape from it",
            |i, a, m| {
                let t = gpu(i).triangulation();
                shapes(side_by_side(a, |a| {
                    Shape::from_classification(t, &gpu(i).classify(a, m).unwrap(), a, m)
                }))
            },
        ),
        (
            "gpu: regular edges side by side, beside the shapes",
            |i, a, m| {
                // The boundary's ids and whole classifications interleaved: each reads its own α.
                let t = gpu(i).triangulation();
                shapes(side_by_side(a, |a| {
                    let ids = gpu(i).regular_edge_ids(a, m).unwrap();
                    let shape = gpu(i).at(a, m).unwrap();
                    let c = gpu(i).classify(a, m).unwrap();
                    let regular: Vec<u32> = (0..)
                        .zip(&c.edges)
                        .filter(|(_, &k)| k == alphashade::Class::Regular)
                        .map(|(e, _)| e)
                        .collect();
                    assert_eq!(ids, regular, "regular edge ids at {a:?}");
                    assert_eq!(shape, Shape::from_classification(t, &c, a, m));
                    shape
                }))
            },
        ),
        ("gpu: mesh side by side", |i, a, m| {
            (m == Mode::Regularized).then(|| {
                let o = MeshOptions::default();
                side_by_side(a, |a| Made::Mesh(gpu(i).mesh(a, &o).unwrap()))
            })
        }),
    ]
}

/// The α lists of a data set: each golden radius alone, then 2, 5, 11 and 20 α in one run
/// (see [`support::several_radii`]), the last a repeat of the first.
fn alpha_lists(input: &Input) -> Vec<Vec<f64>> {
    let golden = input.golden_radii();
    let spectrum = input.family.spectrum(Mode::General);
    let mut lists: Vec<Vec<f64>> = golden.iter().map(|&r| vec![r]).collect();
    for n in support::SEVERAL {
        let mut radii = support::several_radii(&golden, &spectrum, n - 1);
        radii.push(radii[0]);
        lists.push(radii);
    }
    lists
}

fn inputs() -> Vec<Input> {
    let mut goldens: BTreeMap<String, BTreeMap<(u64, &'static str), Value>> = BTreeMap::new();
    for case in support::shape_cases() {
        goldens
            .entry(case.dataset.clone())
            .or_default()
            .insert((case.radius.to_bits(), case.mode.name()), case.golden);
    }
    #[cfg(feature = "gpu")]
    let ctx = gpu_support::gpu_context();
    goldens
        .into_iter()
        .map(|(dataset, goldens)| {
            let points = support::load_points(&dataset);
            let family = AlphaShape::new(&points).unwrap();
            Input {
                #[cfg(feature = "gpu")]
                gpu: ctx.as_ref().map(|ctx| {
                    alphashade::gpu::GpuAlphaShape::new(ctx, family.triangulation().clone())
                        .unwrap()
                }),
                dataset,
                points,
                family,
                goldens,
                references: Default::default(),
            }
        })
        .collect()
}

/// What differs between `made` at `radius` and the reference there (with, at a golden α,
/// what differs from the golden case).
fn diffs(input: &Input, made: &Made, radius: f64, mode: Mode) -> Vec<String> {
    let kind = match made {
        Made::Shape(_) => Some(mode),
        Made::Mesh(_) => None,
    };
    if *made == *input.reference_of(radius, kind) {
        return Vec::new();
    }
    let mut d = vec!["differs from the reference".to_string()];
    if let (Made::Shape(shape), Some(g)) =
        (made, input.goldens.get(&(radius.to_bits(), mode.name())))
    {
        let t = input.family.triangulation();
        d.extend(support::shape_diffs(shape, t, &input.points, g));
    }
    d
}

#[test]
fn every_path_matches_every_golden() {
    let inputs = inputs();
    let mut paths = cpu_paths();
    #[cfg(feature = "gpu")]
    if inputs.iter().all(|i| i.gpu.is_some()) {
        paths.extend(gpu_paths());
    }
    let mut failures = Vec::new();
    let mut checked = 0;
    for (name, path) in &paths {
        for input in &inputs {
            for radii in alpha_lists(input) {
                let alphas: Vec<Alpha> = radii.iter().map(|&r| Alpha::radius(r).unwrap()).collect();
                for mode in [Mode::General, Mode::Regularized] {
                    let Some(made) = path(input, &alphas, mode) else {
                        continue;
                    };
                    assert_eq!(made.len(), alphas.len(), "{name}");
                    for (k, (made, &radius)) in made.iter().zip(&radii).enumerate() {
                        checked += 1;
                        let d = diffs(input, made, radius, mode);
                        if !d.is_empty() {
                            failures.push(format!(
                                "{name} × {} at radius {radius} ({} of {} α), {}: {}",
                                input.dataset,
                                k + 1,
                                radii.len(),
                                mode.name(),
                                d.join("; ")
                            ));
                        }
                    }
                }
            }
        }
    }
    eprintln!("{checked} shapes checked over {} paths", paths.len());
    assert!(
        failures.is_empty(),
        "{} failures:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// The reference itself is the oracle's at every golden case: so a path that agrees with
/// it agrees with CGAL/GUDHI at the golden α, and with the direct path everywhere.
#[test]
fn the_reference_matches_every_golden() {
    let mut failures = Vec::new();
    for input in inputs() {
        for ((bits, mode), g) in &input.goldens {
            let alpha = Alpha::radius(f64::from_bits(*bits)).unwrap();
            let shape = input.reference(alpha, mode.parse().unwrap());
            let t = input.family.triangulation();
            let d = support::shape_diffs(&shape, t, &input.points, g);
            if !d.is_empty() {
                failures.push(format!("{} {bits} {mode}: {d:?}", input.dataset));
            }
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

// ---------------------------------------------------------------------------------------
// Every α of one run is its own single-α run, on generated input
// ---------------------------------------------------------------------------------------

mod one_run {
    use super::*;
    use proptest::prelude::*;
    use proptest::test_runner::{Config, RngAlgorithm, RngSeed};

    /// Uniform, clustered, a grid (cocircular squares everywhere) or any of them with copies.
    fn points() -> impl Strategy<Value = Vec<[f64; 2]>> {
        let kind = 0..4u8;
        (kind, 3..1500usize, any::<u64>(), any::<bool>()).prop_map(|(kind, n, seed, copies)| {
            let mut p = match kind {
                0 => alphashade::generate::uniform(n, seed),
                1 => alphashade::generate::clusters(n, 1 + (seed % 5) as usize, 0.05, seed),
                2 => {
                    let side = (n as f64).sqrt().ceil() as usize;
                    (0..n)
                        .map(|i| [(i % side) as f64, (i / side) as f64])
                        .collect()
                }
                _ => alphashade::generate::annulus(n, 0.4, 1.0, seed),
            };
            if copies {
                let k = p.len() / 3;
                p.extend_from_within(..k);
            }
            p
        })
    }

    /// Radii for one run: critical radii of the set itself (exact ties), between them, 0
    /// and ∞, unsorted, some repeated.
    fn radii(spectrum: &[f64], picks: &[(u8, u16)]) -> Vec<f64> {
        picks
            .iter()
            .map(|&(kind, i)| {
                let at = |i: u16| {
                    spectrum
                        .get(usize::from(i) % spectrum.len().max(1))
                        .copied()
                };
                match kind % 5 {
                    0 => 0.0,
                    1 => f64::INFINITY,
                    2 => at(i).map_or(1.0, |v| v * 1.0001),
                    _ => at(i).unwrap_or(0.5),
                }
            })
            .collect()
    }

    fn config() -> Config {
        Config {
            cases: 24,
            failure_persistence: None,
            rng_algorithm: RngAlgorithm::ChaCha,
            rng_seed: RngSeed::Fixed(21),
            max_shrink_iters: 256,
            ..Config::default()
        }
    }

    proptest! {
        #![proptest_config(config())]

        #[test]
        fn every_alpha_of_a_run_is_its_own_single_alpha_run(
            points in points(),
            picks in proptest::collection::vec((any::<u8>(), any::<u16>()), 1..24),
            general in any::<bool>(),
        ) {
            let mode = if general { Mode::General } else { Mode::Regularized };
            let single = |alpha: Alpha| AlphaShape::new(&points).unwrap().at(alpha, mode);
            let family = AlphaShape::new(&points).unwrap();
            let radii = radii(&family.spectrum(Mode::General), &picks);
            let alphas: Vec<Alpha> = radii.iter().map(|&r| Alpha::radius(r).unwrap()).collect();
            // As a run of several α on the CPU: one batch, the α side by side.
            let prepared = family.batch(&alphas);
            let batch = side_by_side(&alphas, |a| prepared.at(a, mode));
            for (shape, &alpha) in batch.iter().zip(&alphas) {
                prop_assert!(*shape == single(alpha), "cpu, radius {}", alpha.as_radius());
            }
            #[cfg(feature = "gpu")]
            if let Some(ctx) = gpu_support::gpu_context() {
                let t = || alphashade::Triangulation::new(&points).unwrap();
                let gpu = alphashade::gpu::GpuAlphaShape::new(&ctx, t()).unwrap();
                let batch = side_by_side(&alphas, |a| gpu.at(a, mode).unwrap());
                for (shape, &alpha) in batch.iter().zip(&alphas) {
                    let alone = alphashade::gpu::GpuAlphaShape::new(&ctx, t()).unwrap();
                    prop_assert!(*shape == alone.at(alpha, mode).unwrap(), "gpu, radius {}", alpha.as_radius());
                }
            }
        }
    }
}
