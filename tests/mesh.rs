//! Meshes for games and procedural maps: the mesh agrees with the shape, is deterministic,
//! and each BurstTriangulator-style option does what it says on a case that fails without
//! it.

use std::collections::BTreeSet;

use alphashade::{Alpha, AlphaShape, Mesh, MeshOptions, Mode};

/// Sparse uniform points at a radius that leaves isolated points, pinches and several
/// regions in the plain regularized shape.
fn ragged() -> (AlphaShape, Alpha) {
    let points = alphashade::generate::uniform(3000, 17);
    (
        AlphaShape::new(&points).unwrap(),
        Alpha::radius(0.0135).unwrap(),
    )
}

fn triangle_set(mesh: &Mesh) -> BTreeSet<[u32; 3]> {
    mesh.triangles()
        .map(|t| t.map(|i| mesh.input_indices[i as usize]))
        .collect()
}

fn options(
    protect_points: bool,
    prevent_windmills: bool,
    largest_region_only: bool,
) -> MeshOptions {
    MeshOptions {
        protect_points,
        prevent_windmills,
        largest_region_only,
    }
}

#[test]
fn the_plain_mesh_is_the_regularized_shape() {
    for (points, r) in [
        (alphashade::generate::letter_a(3000, 1), 0.03),
        (alphashade::generate::annulus(2000, 0.5, 1.0, 2), 0.06),
        (alphashade::generate::clusters(2500, 6, 0.1, 3), 0.02),
    ] {
        let family = AlphaShape::new(&points).unwrap();
        let alpha = Alpha::radius(r).unwrap();
        let shape = family.at(alpha, Mode::Regularized);
        let mesh = family.mesh(alpha, &MeshOptions::default()).unwrap();
        let as_input: Vec<[u32; 3]> = mesh
            .triangles()
            .map(|t| t.map(|i| mesh.input_indices[i as usize]))
            .collect();
        assert_eq!(as_input, shape.triangles, "same triangles, same order");
        assert!(mesh.input_indices.windows(2).all(|w| w[0] < w[1]));
        for (v, p) in mesh.vertices.iter().enumerate() {
            assert_eq!(*p, points[mesh.input_indices[v] as usize]);
        }
        assert!((mesh.area() - shape.area).abs() <= 1e-12 * shape.area);
        assert_eq!(mesh.regions, shape.regions);
        assert_eq!(mesh.triangle_regions.len(), mesh.triangle_count());
        // Boundary vertices are exactly the ends of the regular edges.
        let ends: BTreeSet<u32> = shape.regular_edges.iter().flatten().copied().collect();
        let flagged: BTreeSet<u32> = (0..mesh.vertices.len())
            .filter(|&v| mesh.boundary_vertices[v])
            .map(|v| mesh.input_indices[v])
            .collect();
        assert_eq!(flagged, ends);
        // Triangles sharing an edge share a region.
        let mut region_of_edge = std::collections::HashMap::new();
        for (k, t) in mesh.triangles().enumerate() {
            for j in 0..3 {
                let e = (t[j].min(t[(j + 1) % 3]), t[j].max(t[(j + 1) % 3]));
                if let Some(&r) = region_of_edge.get(&e) {
                    assert_eq!(r, mesh.triangle_regions[k]);
                }
                region_of_edge.insert(e, mesh.triangle_regions[k]);
            }
        }
    }
}

#[test]
fn protect_points_gives_every_point_a_triangle() {
    let (family, alpha) = ragged();
    let plain = family.mesh(alpha, &MeshOptions::default()).unwrap();
    let unique = family.triangulation().unique_points();
    assert!(
        plain.vertices.len() < unique,
        "the case must leave points out"
    );
    let protected = family.mesh(alpha, &options(true, false, false)).unwrap();
    assert_eq!(protected.vertices.len(), unique);
    // Only added: the plain triangles are all still there.
    assert!(triangle_set(&plain).is_subset(&triangle_set(&protected)));
    // Each added triangle is the smallest-circumradius triangle of a point left out.
    let t = family.triangulation();
    let values = family.filtration().triangle_squared();
    let plain_vertices: BTreeSet<u32> = plain.input_indices.iter().copied().collect();
    let added = triangle_set(&protected).len() - triangle_set(&plain).len();
    let orphans = (0..unique)
        .filter(|&v| !plain_vertices.contains(&t.vertex_input()[v]))
        .count();
    assert!(added <= orphans && added > 0);
    for v in 0..unique as u32 {
        if plain_vertices.contains(&t.vertex_input()[v as usize]) {
            continue;
        }
        let cheapest = (0..t.triangles().len())
            .filter(|&k| t.triangles()[k].contains(&v))
            .min_by(|&a, &b| values[a].total_cmp(&values[b]))
            .unwrap();
        let mut ids = t.triangles()[cheapest].map(|c| t.vertex_input()[c as usize]);
        let start = (0..3).min_by_key(|&k| ids[k]).unwrap();
        ids.rotate_left(start);
        assert!(triangle_set(&protected).contains(&ids));
    }
}

#[test]
fn prevent_windmills_leaves_a_manifold_mesh() {
    let (family, alpha) = ragged();
    let plain = family.mesh(alpha, &MeshOptions::default()).unwrap();
    assert!(
        !plain.windmill_vertices().is_empty(),
        "the case must have pinches"
    );
    for protect in [false, true] {
        let mesh = family.mesh(alpha, &options(protect, true, false)).unwrap();
        assert!(mesh.windmill_vertices().is_empty(), "protect={protect}");
        assert!(triangle_set(&plain).is_subset(&triangle_set(&mesh)));
        if protect {
            assert_eq!(mesh.vertices.len(), family.triangulation().unique_points());
        }
        // A manifold mesh: every edge has at most two triangles and every vertex one fan,
        // so each region's boundary rings are simple.
        let shape = shape_of(&family, alpha, &options(protect, true, false));
        assert_eq!(shape.regions, mesh.regions);
        for p in &shape.polygons {
            for ring in std::iter::once(&p.exterior).chain(&p.holes) {
                let distinct: BTreeSet<u32> = ring.iter().copied().collect();
                assert_eq!(
                    distinct.len(),
                    ring.len(),
                    "a vertex twice on a ring: a pinch"
                );
            }
        }
    }
}

#[test]
fn largest_region_only_keeps_the_region_of_largest_area() {
    let points = alphashade::generate::clusters(3000, 6, 0.08, 5);
    let family = AlphaShape::new(&points).unwrap();
    let alpha = Alpha::radius(0.02).unwrap();
    let plain = family.mesh(alpha, &MeshOptions::default()).unwrap();
    assert!(plain.regions > 1, "the case must have several regions");
    let mut areas = vec![0.0; plain.regions];
    for (k, t) in plain.triangles().enumerate() {
        let p = |i: u32| plain.vertices[i as usize];
        let [a, b, c] = [p(t[0]), p(t[1]), p(t[2])];
        areas[plain.triangle_regions[k] as usize] +=
            0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
    }
    let largest = areas.iter().copied().fold(0.0, f64::max);
    let only = family.mesh(alpha, &options(false, false, true)).unwrap();
    assert_eq!(only.regions, 1);
    assert!((only.area() - largest).abs() <= 1e-12 * largest);
    assert!(triangle_set(&only).is_subset(&triangle_set(&plain)));
    // With every option: one manifold region.
    let all = family.mesh(alpha, &options(true, true, true)).unwrap();
    assert_eq!(all.regions, 1);
    assert!(all.windmill_vertices().is_empty());
}

#[test]
fn meshes_are_deterministic_bit_for_bit() {
    let points = alphashade::generate::uniform(5000, 23);
    let alpha = Alpha::radius(0.012).unwrap();
    let every = options(true, true, false);
    let a = AlphaShape::new(&points)
        .unwrap()
        .mesh(alpha, &every)
        .unwrap();
    let b = AlphaShape::new(&points)
        .unwrap()
        .mesh(alpha, &every)
        .unwrap();
    assert_eq!(a, b);
    let bits = |m: &Mesh| {
        m.vertices
            .iter()
            .flat_map(|p| p.map(f64::to_bits))
            .collect::<Vec<_>>()
    };
    assert_eq!(bits(&a), bits(&b));
}

#[test]
fn options_are_refused_in_general_mode_and_change_nothing_by_default() {
    let (family, alpha) = ragged();
    let t = family.triangulation();
    let mut c = family.classify(alpha, Mode::General);
    let before = c.clone();
    let err = c
        .apply_mesh_options(
            t,
            family.filtration(),
            Mode::General,
            &options(true, false, false),
        )
        .unwrap_err();
    assert!(err.to_string().contains("regularized"), "{err}");
    c.apply_mesh_options(
        t,
        family.filtration(),
        Mode::General,
        &MeshOptions::default(),
    )
    .unwrap();
    assert_eq!(c, before);
}

#[test]
fn degenerate_inputs_give_empty_or_whole_meshes() {
    let collinear: Vec<[f64; 2]> = (0..10).map(|i| [i as f64, 2.0 * i as f64]).collect();
    let family = AlphaShape::new(&collinear).unwrap();
    let mesh = family
        .mesh(Alpha::radius(100.0).unwrap(), &options(true, true, true))
        .unwrap();
    assert_eq!(
        (mesh.vertices.len(), mesh.indices.len(), mesh.regions),
        (0, 0, 0)
    );
    let one = AlphaShape::new(&[[1.0, 1.0]]).unwrap();
    let mesh = one
        .mesh(Alpha::radius(1.0).unwrap(), &options(true, true, true))
        .unwrap();
    assert!(mesh.vertices.is_empty());
    let grid = alphashade::generate::grid(10);
    let family = AlphaShape::new(&grid).unwrap();
    let mesh = family
        .mesh(Alpha::radius(0.75).unwrap(), &options(true, true, true))
        .unwrap();
    assert_eq!(
        (mesh.vertices.len(), mesh.triangle_count(), mesh.regions),
        (100, 162, 1)
    );
}

fn shape_of(family: &AlphaShape, alpha: Alpha, o: &MeshOptions) -> alphashade::Shape {
    let t = family.triangulation();
    let mut c = family.classify(alpha, Mode::Regularized);
    c.apply_mesh_options(t, family.filtration(), Mode::Regularized, o)
        .unwrap();
    alphashade::Shape::from_classification(t, &c, alpha, Mode::Regularized)
}
