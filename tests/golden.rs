//! The CPU reference against every golden case of the CGAL/GUDHI oracle: spectra,
//! persistence and optimal α to 1e-9. (The shapes — identical lists, area and perimeter to
//! 1e-9, valid polygons, Betti numbers — on every path that makes one: `paths.rs`.)

mod support;

use alphashade::{AlphaShape, Mode};

#[test]
fn every_golden_spectrum_matches() {
    let mut failures = Vec::new();
    for (dataset, g) in support::spectrum_cases() {
        let family = AlphaShape::new(&support::load_points(&dataset)).unwrap();
        for mode in [Mode::General, Mode::Regularized] {
            let gold: Vec<f64> = g[mode.name()]["values"]
                .as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_f64().unwrap())
                .collect();
            if let Some(d) = support::values_diff(&family.spectrum(mode), &gold) {
                failures.push(format!("{dataset} {}: {d}", mode.name()));
            }
        }
        let pairs = family.persistence();
        for dim in 0..2usize {
            let ours: Vec<(f64, f64)> = pairs
                .iter()
                .filter(|p| p.dimension == dim)
                .map(|p| (p.birth, p.death.unwrap_or(f64::INFINITY)))
                .collect();
            let gold = support::golden_pairs(&g, dim);
            if let Some(d) = support::pairs_diff(&ours, &gold) {
                failures.push(format!("{dataset} persistence dim {dim}: {d}"));
            }
        }
        let optimal = family.optimal_alpha();
        for (name, ours) in [
            ("one_region", optimal.one_region),
            ("all_points", optimal.all_points),
        ] {
            let ours = ours.map(|a| a.as_radius());
            let gold = g["optimal"][name].as_f64();
            let same = match (ours, gold) {
                (Some(a), Some(b)) => (a - b).abs() <= 1e-9 * b.abs(),
                (None, None) => true,
                _ => false,
            };
            if !same {
                failures.push(format!("{dataset} optimal.{name}: {ours:?} vs {gold:?}"));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
