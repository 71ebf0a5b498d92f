//! Exact at ties: a simplex is in the complex exactly when its exact value is at most α²,
//! on integer and dyadic point sets whose values are often exact doubles. The reference
//! is independent of the library: every value as an integer fraction (i128), the Gabriel
//! test on integers. Checked at every value and at the double just below it, through every
//! path that classifies — one α on the CPU, a batch, the GPU's f64 tier — and the spectrum's
//! radii given back as α.

#[cfg(feature = "gpu")]
#[path = "support/gpu.rs"]
mod gpu_support;
mod support;

use std::cmp::Ordering;

use alphashade::{Alpha, AlphaShape, Class, Classification, Mode};

/// `num / den` with `den > 0`.
#[derive(Clone, Copy, Debug)]
struct Fraction {
    num: i128,
    den: i128,
}

impl Fraction {
    /// The order of `self` and the double `x` (non-negative), exactly.
    fn cmp_double(self, x: f64) -> Ordering {
        // x = m · 2^e exactly.
        let bits = x.to_bits();
        let (m, e) = if x == 0.0 {
            (0i128, 0i32)
        } else {
            let exp = ((bits >> 52) & 0x7ff) as i32;
            ((bits & ((1 << 52) - 1) | (1 << 52)) as i128, exp - 1075)
        };
        // num/den vs m·2^e  ⇔  num·2^-e vs m·den (e < 0 here: small values).
        if e >= 0 {
            self.num.cmp(&((m * self.den) << e))
        } else {
            (self.num << -e).cmp(&(m * self.den))
        }
    }

    fn min(self, o: Fraction) -> Fraction {
        if self.num * o.den <= o.num * self.den {
            self
        } else {
            o
        }
    }
}

/// Points on the integer lattice scaled by `unit` (a power of two): values are exact
/// fractions of integers times unit².
struct Lattice {
    integer: Vec<[i64; 2]>,
    unit: f64,
}

impl Lattice {
    fn points(&self) -> Vec<[f64; 2]> {
        self.integer
            .iter()
            .map(|p| [p[0] as f64 * self.unit, p[1] as f64 * self.unit])
            .collect()
    }

    /// unit² as a fraction (unit = 2^k, |k| small).
    fn unit_squared(&self) -> Fraction {
        let k = self.unit.log2().round() as i32;
        if k >= 0 {
            Fraction {
                num: 1 << (2 * k),
                den: 1,
            }
        } else {
            Fraction {
                num: 1,
                den: 1 << (-2 * k),
            }
        }
    }
}

fn lattices() -> Vec<(&'static str, Lattice)> {
    let mut rng = 0x2545f4914f6cdd1du64;
    let mut next = |n: u64| {
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        (rng % n) as i64
    };
    let grid: Vec<[i64; 2]> = (0..7).flat_map(|x| (0..6).map(move |y| [x, y])).collect();
    let scattered: Vec<[i64; 2]> = (0..120).map(|_| [next(40), next(40)]).collect();
    let mut hexagonal: Vec<[i64; 2]> = (0..8)
        .flat_map(|x| (0..8).map(move |y| [2 * x + (y % 2), 2 * y]))
        .collect();
    hexagonal.push([5, 5]);
    vec![
        (
            "the issue's triangle",
            Lattice {
                integer: vec![[0, 0], [7, 0], [5, 2]],
                unit: 1.0,
            },
        ),
        (
            "a 7×6 integer grid",
            Lattice {
                integer: grid.clone(),
                unit: 1.0,
            },
        ),
        (
            "a 7×6 grid of eighths",
            Lattice {
                integer: grid,
                unit: 0.125,
            },
        ),
        (
            "120 integer points",
            Lattice {
                integer: scattered.clone(),
                unit: 1.0,
            },
        ),
        (
            "120 points in 1/4 steps",
            Lattice {
                integer: scattered,
                unit: 0.25,
            },
        ),
        (
            "a staggered lattice",
            Lattice {
                integer: hexagonal,
                unit: 2.0,
            },
        ),
    ]
}

/// The exact values of the family's triangles and edges, from the integer coordinates.
fn exact_values(lattice: &Lattice, family: &AlphaShape) -> (Vec<Fraction>, Vec<Fraction>) {
    let t = family.triangulation();
    let point = |v: u32| {
        let p = t.vertex(v);
        [(p[0] / lattice.unit) as i128, (p[1] / lattice.unit) as i128]
    };
    let squared = |a: [i128; 2], b: [i128; 2]| (a[0] - b[0]).pow(2) + (a[1] - b[1]).pow(2);
    let u2 = lattice.unit_squared();
    let scaled = |f: Fraction| Fraction {
        num: f.num * u2.num,
        den: f.den * u2.den,
    };
    let triangles: Vec<Fraction> = t
        .triangles()
        .iter()
        .map(|&[a, b, c]| {
            let (a, b, c) = (point(a), point(b), point(c));
            let d = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
            scaled(Fraction {
                num: squared(a, b) * squared(b, c) * squared(c, a),
                den: 4 * d * d,
            })
        })
        .collect();
    let edges = t
        .edges()
        .iter()
        .zip(t.edge_triangles())
        .map(|(&[a, b], sides)| {
            let (pa, pb) = (point(a), point(b));
            let mut value = scaled(Fraction {
                num: squared(pa, pb),
                den: 4,
            });
            let mut attached: Option<Fraction> = None;
            for &tri in sides.iter().filter(|&&s| s != u32::MAX) {
                let c = *t.triangles()[tri as usize]
                    .iter()
                    .find(|&&v| v != a && v != b)
                    .unwrap();
                let pc = point(c);
                let dot = (pa[0] - pc[0]) * (pb[0] - pc[0]) + (pa[1] - pc[1]) * (pb[1] - pc[1]);
                if dot < 0 {
                    let v = triangles[tri as usize];
                    attached = Some(attached.map_or(v, |w| w.min(v)));
                }
            }
            if let Some(v) = attached {
                value = v;
            }
            value
        })
        .collect();
    (triangles, edges)
}

/// Every distinct value of the family, as stored (the doubles the tests ask at).
fn asked(family: &AlphaShape) -> Vec<f64> {
    let f = family.filtration();
    let mut values: Vec<f64> = f
        .triangle_squared()
        .iter()
        .chain(f.edge_squared())
        .copied()
        .collect();
    values.sort_by(f64::total_cmp);
    values.dedup();
    values
}

/// Which triangles and edges `c` has in the (general) complex, against the exact rule.
fn check(
    name: &str,
    path: &str,
    c: &Classification,
    exact: &(Vec<Fraction>, Vec<Fraction>),
    a2: f64,
) {
    for (i, (class, v)) in c.triangles.iter().zip(&exact.0).enumerate() {
        let inside = v.cmp_double(a2) != Ordering::Greater;
        assert_eq!(
            *class == Class::Interior,
            inside,
            "{name}, {path}: triangle {i} of exact value {}/{} at α² = {a2:e}",
            v.num,
            v.den
        );
    }
    for (i, (class, v)) in c.edges.iter().zip(&exact.1).enumerate() {
        let inside = v.cmp_double(a2) != Ordering::Greater;
        assert_eq!(
            *class != Class::Exterior,
            inside,
            "{name}, {path}: edge {i} of exact value {}/{} at α² = {a2:e}",
            v.num,
            v.den
        );
    }
}

#[test]
fn stored_values_are_the_exact_values_rounded_up() {
    for (name, lattice) in lattices() {
        let family = AlphaShape::new(&lattice.points()).unwrap();
        let (triangles, edges) = exact_values(&lattice, &family);
        let f = family.filtration();
        for (stored, exact) in f
            .triangle_squared()
            .iter()
            .zip(&triangles)
            .chain(f.edge_squared().iter().zip(&edges))
        {
            assert_ne!(
                exact.cmp_double(*stored),
                Ordering::Greater,
                "{name}: {stored:e} below {exact:?}"
            );
            assert_eq!(
                exact.cmp_double(stored.next_down()),
                Ordering::Greater,
                "{name}: {stored:e} not the smallest"
            );
        }
    }
}

#[test]
fn at_each_value_its_simplices_are_in_and_just_below_they_are_out() {
    for (name, lattice) in lattices() {
        let family = AlphaShape::new(&lattice.points()).unwrap();
        let exact = exact_values(&lattice, &family);
        let mut alphas = Vec::new();
        for v in asked(&family) {
            for a2 in [v, v.next_down()] {
                let alpha = Alpha::squared(a2).unwrap();
                check(
                    name,
                    "one α",
                    &family.classify(alpha, Mode::General),
                    &exact,
                    a2,
                );
                alphas.push(alpha);
            }
        }
        // A batch of them all, against one α at a time (the batch's own steps and forest).
        let batch = family.batch(&alphas);
        for &alpha in &alphas {
            for mode in [Mode::General, Mode::Regularized] {
                assert_eq!(
                    batch.at(alpha, mode),
                    family.at(alpha, mode),
                    "{name}: the batch at α² = {:e}",
                    alpha.as_squared()
                );
            }
        }
    }
}

#[test]
fn a_radius_read_off_the_spectrum_selects_its_step() {
    for (name, lattice) in lattices() {
        let family = AlphaShape::new(&lattice.points()).unwrap();
        let exact = exact_values(&lattice, &family);
        for r in family.spectrum(Mode::General) {
            let alpha = Alpha::radius(r).unwrap();
            let a2 = alpha.as_squared();
            check(
                name,
                "the spectrum's radius",
                &family.classify(alpha, Mode::General),
                &exact,
                a2,
            );
            // The radius is the smallest that reaches its value: one double less loses it.
            let below = Alpha::radius(r.next_down()).unwrap();
            assert_ne!(
                family.classify(below, Mode::General),
                family.classify(alpha, Mode::General),
                "{name}: radius {r:e} is not where a step is"
            );
        }
    }
}

#[cfg(feature = "gpu")]
#[test]
fn the_gpu_decides_ties_as_the_cpu() {
    use alphashade::gpu::{GpuAlphaShape, Precision};
    let Some(ctx) = gpu_support::gpu_context() else {
        return;
    };
    assert_eq!(
        ctx.precision(),
        Precision::F64,
        "the f64 tier is the exact one"
    );
    for (name, lattice) in lattices() {
        let points = lattice.points();
        let family = AlphaShape::new(&points).unwrap();
        let exact = exact_values(&lattice, &family);
        let gpu = GpuAlphaShape::new(&ctx, family.triangulation().clone()).unwrap();
        for v in asked(&family) {
            for a2 in [v, v.next_down()] {
                let c = gpu
                    .classify(Alpha::squared(a2).unwrap(), Mode::General)
                    .unwrap();
                check(name, "the GPU", &c, &exact, a2);
            }
        }
    }
}
