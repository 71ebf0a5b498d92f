//! GeoPackage and FlatGeobuf, read back with readers of their own (SQLite and geozero's
//! GeoPackage WKB; the flatgeobuf crate's reader): on every golden case, a feature per
//! region whose polygon is the region's, exactly, with its measures and the α as attributes;
//! the singular parts in GENERAL mode; the CRS, by EPSG code or by WKT alone.
//! (`crates/alphashade-cli/tests/real_files.rs` reads the CLI's files with GDAL.)

mod support;

use alphashade::io::crs::Crs;
use alphashade::io::{write_shape, OutputFormat, ShapeDocument};
use alphashade::{Alpha, AlphaShape, Mode, Shape};
use flatgeobuf::{FallibleStreamingIterator, FeatureProperties, FgbReader};
use geo_types::{Coord, Geometry, LineString, Polygon};
use geozero::ToGeo;

/// A feature as read back: its geometry and its attributes.
struct Feature {
    geometry: Geometry<f64>,
    part: String,
    region: Option<i64>,
    alpha_radius: Option<f64>,
    mode: String,
    area: Option<f64>,
    perimeter: Option<f64>,
    holes: Option<i64>,
}

/// The region's polygon from the shape's index rings, closed as OGC rings are.
fn expected_polygon(shape: &Shape, points: &[[f64; 2]], region: usize) -> Polygon<f64> {
    let ring = |r: &[u32]| {
        let mut c: Vec<Coord<f64>> = r
            .iter()
            .map(|&i| {
                let [x, y] = points[i as usize];
                Coord { x, y }
            })
            .collect();
        c.push(c[0]);
        LineString(c)
    };
    let p = &shape.polygons[region];
    Polygon::new(ring(&p.exterior), p.holes.iter().map(|h| ring(h)).collect())
}

fn bytes(doc: &ShapeDocument<'_>, format: OutputFormat) -> Vec<u8> {
    let mut out = Vec::new();
    write_shape(doc, format, &mut out).unwrap();
    out
}

/// A GeoPackage layer as read back: its name, features and CRS (srs_id, organization,
/// definition).
struct Layer {
    name: String,
    features: Vec<Feature>,
    crs: (i64, String, String),
}

/// The GeoPackage's layers, in the order of its contents.
fn read_gpkg(bytes: &[u8]) -> Vec<Layer> {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("shape.gpkg");
    std::fs::write(&path, bytes).unwrap();
    let db = rusqlite::Connection::open(&path).unwrap();
    let application_id: u32 = db
        .query_row("PRAGMA application_id", [], |r| r.get(0))
        .unwrap();
    assert_eq!(application_id, 0x4750_4B47, "not a GeoPackage");
    let ok: String = db
        .query_row("PRAGMA integrity_check", [], |r| r.get(0))
        .unwrap();
    assert_eq!(ok, "ok");
    let mut layers = Vec::new();
    let names: Vec<(String, i64, String, String)> = db
        .prepare(
            "SELECT c.table_name, c.srs_id, s.organization, s.definition FROM gpkg_contents c \
             JOIN gpkg_geometry_columns g USING (table_name) \
             JOIN gpkg_spatial_ref_sys s ON s.srs_id = c.srs_id ORDER BY c.rowid",
        )
        .unwrap()
        .query_map([], |r| Ok((r.get(0)?, r.get(1)?, r.get(2)?, r.get(3)?)))
        .unwrap()
        .map(Result::unwrap)
        .collect();
    for (name, srs_id, organization, definition) in names {
        let geometries: Vec<Vec<u8>> = db
            .prepare(&format!("SELECT geom FROM {name} ORDER BY fid"))
            .unwrap()
            .query_map([], |r| r.get(0))
            .unwrap()
            .map(Result::unwrap)
            .collect();
        let features = if name == "regions" {
            db.prepare(
                "SELECT region, alpha_radius, mode, area, perimeter, holes FROM regions ORDER BY fid",
            )
            .unwrap()
            .query_map([], |r| {
                Ok((
                    r.get::<_, i64>(0)?,
                    r.get::<_, Option<f64>>(1)?,
                    r.get::<_, String>(2)?,
                    r.get::<_, f64>(3)?,
                    r.get::<_, f64>(4)?,
                    r.get::<_, i64>(5)?,
                ))
            })
            .unwrap()
            .map(Result::unwrap)
            .zip(&geometries)
            .map(|((region, alpha_radius, mode, area, perimeter, holes), g)| Feature {
                geometry: geozero::wkb::GpkgWkb(g.clone()).to_geo().unwrap(),
                part: "region".into(),
                region: Some(region),
                alpha_radius,
                mode,
                area: Some(area),
                perimeter: Some(perimeter),
                holes: Some(holes),
            })
            .collect()
        } else {
            geometries
                .iter()
                .map(|g| Feature {
                    geometry: geozero::wkb::GpkgWkb(g.clone()).to_geo().unwrap(),
                    part: name.clone(),
                    region: None,
                    alpha_radius: None,
                    mode: String::new(),
                    area: None,
                    perimeter: None,
                    holes: None,
                })
                .collect()
        };
        layers.push(Layer {
            name,
            features,
            crs: (srs_id, organization, definition),
        });
    }
    layers
}

/// The FlatGeobuf's features (in its index's order) and its CRS's code and WKT.
fn read_fgb(bytes: &[u8]) -> (Vec<Feature>, (i32, Option<String>)) {
    let mut cursor = std::io::Cursor::new(bytes);
    let reader = FgbReader::open(&mut cursor).unwrap();
    let header = reader.header();
    assert_eq!(header.name(), Some("regions"));
    let crs = header
        .crs()
        .map_or((0, None), |c| (c.code(), c.wkt().map(str::to_string)));
    let mut features = Vec::new();
    let mut it = reader.select_all().unwrap();
    while let Some(f) = it.next().unwrap() {
        features.push(Feature {
            geometry: f.to_geo().unwrap(),
            part: f.property("part").unwrap(),
            region: f.property("region").ok(),
            alpha_radius: f.property("alpha_radius").ok(),
            mode: f.property("mode").unwrap(),
            area: f.property("area").ok(),
            perimeter: f.property("perimeter").ok(),
            holes: f.property("holes").ok(),
        });
    }
    (features, crs)
}

/// The region features say what the shape says: one per region, its exact polygon, its
/// measures adding up to the shape's, the α's radius (none for a weighted family).
fn check_regions(what: &str, doc: &ShapeDocument<'_>, features: &[&Feature]) {
    let (shape, points) = (doc.shape, doc.points.all().expect("every point"));
    assert_eq!(
        features.len(),
        shape.polygons.len(),
        "{what}: feature count"
    );
    let mut seen = vec![false; features.len()];
    let (mut area, mut holes) = (0.0, 0);
    for f in features {
        let region = f.region.expect("a region's number") as usize;
        assert!(
            !std::mem::replace(&mut seen[region], true),
            "{what}: region {region} twice"
        );
        assert_eq!(
            f.geometry,
            Geometry::Polygon(expected_polygon(shape, points, region)),
            "{what}: region {region}"
        );
        assert_eq!(f.alpha_radius, doc.alpha_radius(), "{what}");
        assert_eq!(f.mode, shape.mode.name(), "{what}");
        assert_eq!(f.holes, Some(shape.polygons[region].holes.len() as i64));
        assert!(f.perimeter.unwrap() > 0.0, "{what}");
        area += f.area.unwrap();
        holes += f.holes.unwrap();
    }
    assert!(
        (area - shape.area).abs() <= 1e-9 * shape.area.max(1e-300),
        "{what}: {area} vs {}",
        shape.area
    );
    assert_eq!(holes as usize, shape.holes, "{what}");
}

fn singular_parts(shape: &Shape, points: &[[f64; 2]]) -> (Vec<[f64; 4]>, Vec<[f64; 2]>) {
    let edges = shape
        .singular_edges
        .iter()
        .map(|&[a, b]| {
            let (a, b) = (points[a as usize], points[b as usize]);
            [a[0], a[1], b[0], b[1]]
        })
        .collect();
    let vertices = shape
        .singular_vertices
        .iter()
        .map(|&v| points[v as usize])
        .collect();
    (edges, vertices)
}

fn line_coords(l: &LineString<f64>) -> [f64; 4] {
    assert_eq!(l.0.len(), 2);
    [l.0[0].x, l.0[0].y, l.0[1].x, l.0[1].y]
}

#[test]
fn every_golden_shape_reads_back_from_geopackage_and_flatgeobuf() {
    let mut general = 0;
    for case in support::shape_cases() {
        let (points, family, shape) = support::golden_shape(&case);
        let doc = ShapeDocument::cpu(&shape, &points, &family);
        let (edges, vertices) = singular_parts(&shape, &points);

        let layers = read_gpkg(&bytes(&doc, OutputFormat::Gpkg));
        assert!(
            layers.iter().all(|l| l.crs.0 == -1),
            "{}: no CRS is srs_id -1",
            case.name
        );
        let names: Vec<&str> = layers.iter().map(|l| l.name.as_str()).collect();
        if case.mode == Mode::General {
            assert_eq!(names, ["regions", "singular_edges", "singular_vertices"]);
            let e: Vec<[f64; 4]> = layers[1]
                .features
                .iter()
                .map(|f| match &f.geometry {
                    Geometry::LineString(l) => line_coords(l),
                    g => panic!("{}: {g:?}", case.name),
                })
                .collect();
            assert_eq!(e, edges, "{}", case.name);
            let v: Vec<[f64; 2]> = layers[2]
                .features
                .iter()
                .map(|f| match &f.geometry {
                    Geometry::Point(p) => [p.x(), p.y()],
                    g => panic!("{}: {g:?}", case.name),
                })
                .collect();
            assert_eq!(v, vertices, "{}", case.name);
        } else {
            assert_eq!(names, ["regions"]);
        }
        let regions: Vec<&Feature> = layers[0].features.iter().collect();
        assert_eq!(doc.alpha_radius(), Some(shape.alpha.as_radius()));
        check_regions(&format!("{} (gpkg)", case.name), &doc, &regions);

        let (features, (code, wkt)) = read_fgb(&bytes(&doc, OutputFormat::Fgb));
        assert_eq!((code, wkt), (0, None), "{}", case.name);
        let regions: Vec<&Feature> = features.iter().filter(|f| f.part == "region").collect();
        check_regions(&format!("{} (fgb)", case.name), &doc, &regions);
        let mut others: Vec<&Feature> = features.iter().filter(|f| f.part != "region").collect();
        others.sort_by(|a, b| a.part.cmp(&b.part));
        let mut expected_parts = Vec::new();
        if !edges.is_empty() {
            expected_parts.push("singular_edges");
        }
        if !vertices.is_empty() {
            expected_parts.push("singular_vertices");
        }
        let parts: Vec<&str> = others.iter().map(|f| f.part.as_str()).collect();
        assert_eq!(parts, expected_parts, "{}", case.name);
        for f in others {
            assert!(f.region.is_none() && f.area.is_none() && f.holes.is_none());
            match &f.geometry {
                Geometry::LineString(l) => assert_eq!(vec![line_coords(l)], edges),
                Geometry::MultiLineString(m) => {
                    assert!(m.0.len() > 1, "{}: one line is a LineString", case.name);
                    let e: Vec<[f64; 4]> = m.0.iter().map(line_coords).collect();
                    assert_eq!(e, edges, "{}", case.name);
                }
                Geometry::MultiPoint(m) => {
                    let v: Vec<[f64; 2]> = m.0.iter().map(|p| [p.x(), p.y()]).collect();
                    assert_eq!(v, vertices, "{}", case.name);
                }
                g => panic!("{}: {g:?}", case.name),
            }
        }
        general += usize::from(case.mode == Mode::General && !edges.is_empty());
    }
    assert!(general >= 3, "GENERAL cases with singular edges: {general}");
}

/// The CRS: an EPSG code with its WKT, or a WKT alone under an id of its own; and an empty
/// shape is an empty layer.
#[test]
fn the_crs_and_the_empty_shape() {
    let points = support::load_points("cgal_fin");
    let family = AlphaShape::new(&points).unwrap();
    let shape = family.at(Alpha::radius(30.0).unwrap(), Mode::Regularized);
    assert!(shape.regions > 0);
    let epsg = Crs::Epsg(25832);
    let own = Crs::Wkt(r#"LOCAL_CS["site grid",UNIT["metre",1]]"#.into());
    for (crs, srs_id, organization) in [(&epsg, 25832, "EPSG"), (&own, 100_000, "NONE")] {
        let doc = ShapeDocument::cpu(&shape, &points, &family).with_crs(Some(crs));
        let layers = read_gpkg(&bytes(&doc, OutputFormat::Gpkg));
        assert_eq!(layers[0].features.len(), shape.regions);
        let (id, org, definition) = &layers[0].crs;
        assert_eq!((*id, org.as_str()), (srs_id, organization));
        let wkt = crs.wkt().unwrap();
        assert_eq!(definition, &wkt);
        let (features, (code, fgb_wkt)) = read_fgb(&bytes(&doc, OutputFormat::Fgb));
        assert_eq!(features.len(), shape.regions);
        assert_eq!(code, crs.epsg().map_or(0, |c| c as i32));
        assert_eq!(fgb_wkt.as_deref(), Some(&*wkt));
    }
    // Below the shortest edge's radius: no region, written as an empty layer (in GENERAL
    // mode every point is then a singular vertex).
    let empty = family.at(Alpha::radius(1e-9).unwrap(), Mode::Regularized);
    assert_eq!(empty.triangles.len(), 0);
    let doc = ShapeDocument::cpu(&empty, &points, &family);
    let layers = read_gpkg(&bytes(&doc, OutputFormat::Gpkg));
    assert_eq!(layers.len(), 1);
    assert!(layers[0].features.is_empty());
    let (features, _) = read_fgb(&bytes(&doc, OutputFormat::Fgb));
    assert!(features.is_empty());
    let dust = family.at(Alpha::radius(1e-9).unwrap(), Mode::General);
    let doc = ShapeDocument::cpu(&dust, &points, &family);
    let layers = read_gpkg(&bytes(&doc, OutputFormat::Gpkg));
    let counts: Vec<usize> = layers.iter().map(|l| l.features.len()).collect();
    let unique = family.triangulation().unique_points();
    assert_eq!(counts, [0, 0, unique]);
    let (features, _) = read_fgb(&bytes(&doc, OutputFormat::Fgb));
    assert_eq!(features.len(), 1);
    assert_eq!(features[0].part, "singular_vertices");
}

/// Weighted shapes: every weighted golden case reads back region by region, its α a squared
/// amount with no radius (a null `alpha_radius`); the SVG's and the descriptions' words say A.
#[test]
fn weighted_shapes_read_back_with_no_radius() {
    let mut families = std::collections::HashMap::new();
    let cases = support::weighted_shape_cases();
    assert!(cases.len() >= 90);
    for (name, a, mode, g) in &cases {
        let file = g["data_file"].as_str().unwrap().to_string();
        let (points, family) = families.entry(file).or_insert_with(|| {
            let (points, weights) = support::golden_data(g);
            let family = AlphaShape::weighted(&points, &weights).unwrap();
            (points, family)
        });
        let shape = family.at(Alpha::squared(*a).unwrap(), *mode);
        let doc = ShapeDocument::cpu(&shape, points, family);
        assert_eq!(doc.alpha_radius(), None);
        let layers = read_gpkg(&bytes(&doc, OutputFormat::Gpkg));
        let regions: Vec<&Feature> = layers[0].features.iter().collect();
        check_regions(&format!("{name} (gpkg)"), &doc, &regions);
        let (features, _) = read_fgb(&bytes(&doc, OutputFormat::Fgb));
        let regions: Vec<&Feature> = features.iter().filter(|f| f.part == "region").collect();
        check_regions(&format!("{name} (fgb)"), &doc, &regions);
        let svg = String::from_utf8(bytes(&doc, OutputFormat::Svg)).unwrap();
        let title = format!("<title>alpha-shape, A = {a} (weighted) ({})", mode.name());
        assert!(
            svg.contains(&title),
            "{name}: {}",
            &svg[..300.min(svg.len())]
        );
    }
}
