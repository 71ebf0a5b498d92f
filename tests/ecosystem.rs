//! The Rust ecosystem's types: geo-types in and out on the goldens (the same polygons as the
//! shape's, at every golden radius), serde round trips of the result types, and `[f32; 3]`
//! mesh positions.

mod support;

use alphashade::geo::{to_multi_polygon, ToAlphaShape};
use alphashade::{
    Alpha, AlphaShape, Mesh, MeshOptions, Mode, OptimalAlpha, PersistencePair, Shape,
};
use geo_types::{Coord, MultiPoint, Point};

#[test]
fn geo_types_give_the_golden_polygons() {
    let mut checked = 0;
    for case in support::shape_cases()
        .into_iter()
        .filter(|c| c.mode == Mode::Regularized)
    {
        let points = support::load_points(&case.dataset);
        let alpha = Alpha::radius(case.radius).unwrap();
        let shape = AlphaShape::new(&points)
            .unwrap()
            .at(alpha, Mode::Regularized);
        let d = support::polygon_diffs(&shape, &points, &case.golden);
        assert!(d.is_empty(), "{}: {}", case.name, d.join("; "));
        let expected = to_multi_polygon(&shape, &points);
        let multi = MultiPoint::from(points.clone());
        assert_eq!(multi.alpha_shape(alpha).unwrap(), expected, "{}", case.name);
        let coords: Vec<Coord<f64>> = points.iter().map(|p| Coord { x: p[0], y: p[1] }).collect();
        assert_eq!(
            coords.alpha_shape(alpha).unwrap(),
            expected,
            "{}",
            case.name
        );
        checked += 1;
    }
    assert!(checked >= 10, "{checked} cases");
    // Refused points are an error, not a panic.
    let bad = MultiPoint::from(vec![Point::new(0.0, 0.0), Point::new(f64::NAN, 1.0)]);
    assert!(bad.alpha_shape(Alpha::radius(1.0).unwrap()).is_err());
}

#[test]
fn result_types_round_trip_through_serde() {
    let points = alphashade::generate::annulus(1500, 0.5, 1.0, 7);
    let family = AlphaShape::new(&points).unwrap();
    for alpha in [
        Alpha::radius(0.07).unwrap(),
        Alpha::squared(0.0049).unwrap(),
        Alpha::inverse(14.0).unwrap(),
        Alpha::inverse_squared(200.0).unwrap(),
    ] {
        let text = serde_json::to_string(&alpha).unwrap();
        let back: Alpha = serde_json::from_str(&text).unwrap();
        assert_eq!(
            (back, back.as_radius()),
            (alpha, alpha.as_radius()),
            "{text}"
        );
        for mode in [Mode::General, Mode::Regularized] {
            let shape = family.at(alpha, mode);
            let back: Shape =
                serde_json::from_str(&serde_json::to_string(&shape).unwrap()).unwrap();
            assert_eq!(back, shape);
        }
    }
    assert_eq!(
        serde_json::to_string(&Alpha::radius(0.5).unwrap()).unwrap(),
        r#"{"radius":0.5}"#
    );
    assert_eq!(
        serde_json::to_string(&Mode::Regularized).unwrap(),
        r#""regularized""#
    );
    // What the constructors refuse, deserializing refuses.
    assert!(serde_json::from_str::<Alpha>(r#"{"radius":-1.0}"#).is_err());
    let mesh = family
        .mesh(Alpha::radius(0.07).unwrap(), &MeshOptions::default())
        .unwrap();
    let back: Mesh = serde_json::from_str(&serde_json::to_string(&mesh).unwrap()).unwrap();
    assert_eq!(back, mesh);
    let pairs = family.persistence();
    let back: Vec<PersistencePair> =
        serde_json::from_str(&serde_json::to_string(&pairs).unwrap()).unwrap();
    assert_eq!(back, pairs);
    let optimal = family.optimal_alpha();
    let back: OptimalAlpha =
        serde_json::from_str(&serde_json::to_string(&optimal).unwrap()).unwrap();
    assert_eq!(back, optimal);
    // Positions for engines: the 2D ones with z = 0.
    let origin = mesh.vertices[0];
    let flat = mesh.vertices_f32(origin);
    let positions = mesh.positions_f32(origin);
    assert!(positions
        .iter()
        .zip(&flat)
        .all(|(p, f)| p[..2] == f[..] && p[2] == 0.0));
}
