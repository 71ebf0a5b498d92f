//! LAS and LAZ input, from files another tool made (laspy, `tests/data/lidar/make.py`): the
//! same points as the text of them, the goldens' shapes (one α and many) from a LAZ of a
//! golden set, classes and thinning, the header's CRS (a WKT VLR, GeoTIFF keys), and broken
//! files refused with a message.

mod support;

use std::num::NonZeroUsize;
use std::path::PathBuf;

use alphashade::io::read::{read_file, read_points_with, InputFormat, ReadOptions};
use alphashade::io::Crs;
use alphashade::{Alpha, AlphaShape};

fn lidar(name: &str) -> PathBuf {
    support::root().join("data/lidar").join(name)
}

/// `x y classification` rows of the text twin.
fn text_rows() -> Vec<([f64; 2], u8)> {
    std::fs::read_to_string(lidar("letter_a_utm.txt"))
        .unwrap()
        .lines()
        .map(|l| {
            let f: Vec<&str> = l.split(' ').collect();
            (
                [f[0].parse().unwrap(), f[1].parse().unwrap()],
                f[2].parse().unwrap(),
            )
        })
        .collect()
}

fn read(name: &str, options: &ReadOptions) -> alphashade::Result<alphashade::io::read::PointFile> {
    read_file(&lidar(name), None, options)
}

#[test]
fn las_and_laz_are_their_points_with_their_crs() {
    let rows = text_rows();
    let all: Vec<[f64; 2]> = rows.iter().map(|r| r.0).collect();
    for name in ["letter_a_utm.laz", "letter_a_utm.las"] {
        let file = read(name, &ReadOptions::default()).unwrap();
        assert_eq!(file.points, all, "{name}");
        // A WKT VLR (the LAZ) or GeoTIFF keys (the LAS): EPSG 25832 either way.
        assert_eq!(file.crs.as_ref().and_then(Crs::epsg), Some(25832), "{name}");
    }
    assert!(matches!(
        read("letter_a_utm.laz", &ReadOptions::default()).unwrap().crs,
        Some(Crs::Wkt(w)) if w.contains("UTM zone 32N")
    ));
    // Classes, thinning, both (thinning counts the points the classes keep).
    let classes = ReadOptions {
        classes: Some(vec![2, 6]),
        ..Default::default()
    };
    let kept: Vec<[f64; 2]> = rows.iter().filter(|r| r.1 != 1).map(|r| r.0).collect();
    assert_eq!(read("letter_a_utm.laz", &classes).unwrap().points, kept);
    let every = |n: usize| Some(NonZeroUsize::new(n).unwrap());
    let thinned = ReadOptions {
        every: every(7),
        ..Default::default()
    };
    let seventh: Vec<[f64; 2]> = all.iter().copied().step_by(7).collect();
    assert_eq!(read("letter_a_utm.las", &thinned).unwrap().points, seventh);
    let both = ReadOptions {
        classes: Some(vec![6]),
        every: every(3),
        ..Default::default()
    };
    let buildings: Vec<[f64; 2]> = rows
        .iter()
        .filter(|r| r.1 == 6)
        .map(|r| r.0)
        .step_by(3)
        .collect();
    assert_eq!(read("letter_a_utm.laz", &both).unwrap().points, buildings);
    // A class no point has: no points, said so.
    let none = ReadOptions {
        classes: Some(vec![9]),
        ..Default::default()
    };
    let e = read("letter_a_utm.laz", &none).unwrap_err().to_string();
    assert!(e.contains("none of its 3000 points"), "{e}");
    // A stated CRS replaces the file's.
    let stated = ReadOptions {
        crs: Some(Crs::Epsg(3857)),
        ..Default::default()
    };
    assert_eq!(
        read("letter_a_utm.las", &stated).unwrap().crs,
        Some(Crs::Epsg(3857))
    );
    // The same shape as from the text.
    let alpha = Alpha::radius(30.0).unwrap();
    let from_laz = AlphaShape::new(
        &read("letter_a_utm.laz", &ReadOptions::default())
            .unwrap()
            .points,
    )
    .unwrap()
    .at(alpha, alphashade::Mode::Regularized);
    let from_text = AlphaShape::new(&all)
        .unwrap()
        .at(alpha, alphashade::Mode::Regularized);
    assert_eq!(from_laz, from_text);
    assert_eq!((from_laz.regions, from_laz.holes), (1, 1));
}

/// A LAZ of a golden set gives the goldens' shapes, at one α and at all of them together.
#[test]
fn a_laz_of_a_golden_set_gives_the_golden_shapes() {
    let points = read("cgal_fin.laz", &ReadOptions::default())
        .unwrap()
        .points;
    assert_eq!(points, support::load_points("cgal_fin"));
    let family = AlphaShape::new(&points).unwrap();
    let t = family.triangulation();
    let cases: Vec<_> = support::shape_cases()
        .into_iter()
        .filter(|c| c.dataset == "cgal_fin")
        .collect();
    assert!(cases.len() >= 6);
    let alphas: Vec<Alpha> = cases
        .iter()
        .map(|c| Alpha::radius(c.radius).unwrap())
        .collect();
    let batch = family.batch(&alphas);
    let mut failures = Vec::new();
    for (case, &alpha) in cases.iter().zip(&alphas) {
        for (how, shape) in [
            ("one α", family.at(alpha, case.mode)),
            ("a batch", batch.at(alpha, case.mode)),
        ] {
            let d = support::shape_diffs(&shape, t, &points, &case.golden);
            if !d.is_empty() {
                failures.push(format!(
                    "R{} {} ({how}): {}",
                    case.radius,
                    case.mode.name(),
                    d.join("; ")
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Broken files are refused with the file's name, never a panic; a LAS stream is read too.
#[test]
fn broken_las_is_refused_and_streams_are_read() {
    let bytes = std::fs::read(lidar("letter_a_utm.laz")).unwrap();
    for cut in [0, 3, 100, 227, 400, 1000, bytes.len() / 2, bytes.len() - 1] {
        let e = read_points_with(
            &bytes[..cut],
            "cut.laz",
            InputFormat::Las,
            &ReadOptions::default(),
        );
        assert!(e.is_err(), "cut at {cut} read");
        assert!(e.unwrap_err().to_string().contains("cut.laz"));
    }
    let mut flipped = bytes.clone();
    for i in (400..flipped.len()).step_by(97) {
        flipped[i] ^= 0x5a;
    }
    // Corrupt compressed data: an error or some points, never a panic.
    let _ = read_points_with(
        &flipped[..],
        "flipped.laz",
        InputFormat::Las,
        &ReadOptions::default(),
    );
    let streamed =
        read_points_with(&bytes[..], "s", InputFormat::Las, &ReadOptions::default()).unwrap();
    assert_eq!(streamed.len(), text_rows().len());
    // Classes belong to LAS.
    let text = ReadOptions {
        classes: Some(vec![2]),
        ..Default::default()
    };
    let e =
        read_points_with(&b"0 0\n1 0\n0 1\n"[..], "t.txt", InputFormat::Text, &text).unwrap_err();
    assert!(e.to_string().contains("--class"), "{e}");
}
