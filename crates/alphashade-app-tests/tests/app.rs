//! The whole app, headless, on the wgpu renderer (lavapipe in CI): egui_kittest drives it
//! through its accessibility tree, as a person would, and reads back what it drew.

#[path = "../../../tests/support/mod.rs"]
mod support;

use std::time::{Duration, Instant};

use alphashade::{Alpha, Mode};
use alphashade_app::app::{AlphaShapeApp, Gpu};
use alphashade_app::dataset::{Example, Source};
use alphashade_app::script::Script;
use eframe::egui;
use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;

/// The app on the harness' wgpu device (its GPU drawing on, as in the real window).
fn harness(source: Source, radius: Option<f64>) -> Harness<'static, AlphaShapeApp> {
    harness_on(source, radius, true)
}

/// The app with or without a wgpu device (without: the CPU classifies, egui paints).
fn harness_on(source: Source, radius: Option<f64>, wgpu: bool) -> Harness<'static, AlphaShapeApp> {
    let builder = Harness::builder().with_size(egui::vec2(1000.0, 700.0));
    let builder = if wgpu { builder.wgpu() } else { builder };
    builder.build_eframe(move |cc| {
        let gpu = cc
            .wgpu_render_state
            .as_ref()
            .map(|s| Gpu::from_render_state(s).expect("the draw pipelines build"));
        let adapter = gpu.as_ref().map_or("none".into(), |g| g.adapter.clone());
        AlphaShapeApp::new(
            &cc.egui_ctx,
            source,
            radius.map(|r| Alpha::radius(r).unwrap()),
            Mode::Regularized,
            adapter,
            gpu,
            Script::default(),
        )
    })
}

/// Without a GPU the app still works, and says how it draws.
#[test]
fn without_a_gpu_the_cpu_draws_and_the_panel_says_so() {
    let mut h = harness_on(Source::Example(Example::Annulus), Some(0.06), false);
    run_until(&mut h, "the annulus", |a| a.current_shape().is_some());
    assert!(!h.state().draws_on_gpu());
    h.get_by_label("CPU (egui painter)");
    let shape = h.state().current_shape().unwrap();
    assert_eq!(shape.betti, [1, 1], "one ring around the annulus' hole");
}

/// Runs frames until `done` holds (background loads and shapes report by repainting).
fn run_until(
    h: &mut Harness<'static, AlphaShapeApp>,
    what: &str,
    done: impl Fn(&AlphaShapeApp) -> bool,
) {
    let start = Instant::now();
    while !done(h.state()) {
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "timed out waiting for {what}"
        );
        h.step();
        std::thread::sleep(Duration::from_millis(5));
    }
    h.run_steps(2); // and paint it
}

fn area(app: &AlphaShapeApp) -> f64 {
    app.current_shape().expect("a current shape").area
}

#[test]
fn the_slider_moves_alpha_and_the_measures_follow() {
    let mut h = harness(Source::Example(Example::LetterA), Some(0.01));
    run_until(&mut h, "the letter A", |a| a.current_shape().is_some());
    assert!(
        h.state().draws_on_gpu(),
        "the canvas is drawn from the GPU buffers"
    );
    h.get_by_label("GPU (drawn from its buffers)");
    let (small_area, small_triangles) = {
        let s = h.state().current_shape().unwrap();
        (s.area, s.triangles.len())
    };

    // A larger α: the shape can only grow (the filtration is nested).
    h.get_by_role_and_label(egui::accesskit::Role::Slider, "α radius")
        .set_value_accesskit(0.05);
    run_until(&mut h, "the shape at 0.05", |a| {
        (a.slider_value() - 0.05).abs() < 1e-12 && a.current_shape().is_some()
    });
    let larger = h.state().current_shape().unwrap();
    assert!(larger.area > small_area, "{} ≤ {small_area}", larger.area);
    assert!(larger.triangles.len() > small_triangles);
    assert_eq!(larger.regions, 1, "the letter A is one piece at r = 0.05");
    let shown = format!("{:.6}", larger.area);
    h.get_by_label(&shown); // the panel shows the new area

    // The next critical radius is the next spectrum value.
    let r = h.state().slider_value();
    h.get_by_label("next critical >").click();
    run_until(&mut h, "a step to the next critical radius", |a| {
        a.slider_value() > r
    });
    let spectrum = h
        .state()
        .data()
        .unwrap()
        .spectrum(Mode::Regularized)
        .to_vec();
    let next = spectrum.iter().copied().find(|&v| v > r).unwrap();
    assert_eq!(h.state().slider_value(), next);
}

/// What the GPU drew covers as many pixels as the CPU shape's area, seen through the view.
#[test]
fn the_gpu_fill_covers_the_shape_area() {
    let mut h = harness(Source::Example(Example::Annulus), Some(0.06));
    run_until(&mut h, "the annulus", |a| {
        a.current_shape().is_some() && a.view().is_some()
    });
    assert!(h.state().draws_on_gpu());
    let image = h.render().expect("the frame renders");
    // The fill (premultiplied 0.55 of #4a90d9 over the white canvas) and the points and
    // edges drawn over it: every bluish pixel of the canvas.
    let bluish = image
        .pixels()
        .filter(|p| {
            let [r, g, b, _] = p.0;
            b > 200 && r < 190 && r > 120 && g > 170 && g < 220
        })
        .count() as f64;
    let app = h.state();
    let scale = app.view().unwrap().scale; // points (= pixels here) per data unit
    let expected = area(app) * scale * scale;
    let ratio = bluish / expected;
    eprintln!("fill pixels / area pixels = {ratio:.4}");
    // Boundary lines and points replace some fill pixels; pixel-centre sampling adds a
    // little noise at the edges. A missing or double-scaled fill would be far off.
    assert!(
        (0.9..=1.02).contains(&ratio),
        "{bluish} fill pixels against {expected:.0} expected from the area"
    );
}

#[test]
fn a_bad_file_shows_its_error_and_keeps_the_data() {
    let dir = std::env::temp_dir().join(format!("alphashade-kittest-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.txt");
    std::fs::write(&bad, "0 0\n1 1\n2 oops\n").unwrap();
    let mut h = harness(Source::Example(Example::LetterA), None);
    run_until(&mut h, "the letter A", |a| a.current_shape().is_some());
    let points = h.state().data().unwrap().points.len();

    let field = h.get_by_role(egui::accesskit::Role::TextInput);
    field.focus();
    field.type_text(bad.to_str().unwrap());
    h.run_steps(2);
    h.get_by_label("Open").click();
    let start = Instant::now();
    while h.query_by_label_contains("bad.txt:3").is_none() {
        assert!(start.elapsed() < Duration::from_secs(60), "no error shown");
        h.step();
        std::thread::sleep(Duration::from_millis(5));
    }
    assert_eq!(
        h.state().data().unwrap().points.len(),
        points,
        "the data stays"
    );
    assert!(h.state().current_shape().is_some());
    let _ = std::fs::remove_dir_all(&dir);
}

/// The classes the canvas draws from, after slider moves up, down and up again: each time
/// the CPU's classes at the app's α, and the shape in the panel the CPU's shape there.
#[test]
fn the_gpu_classes_follow_the_slider_up_and_down() {
    use alphashade::gpu::compact::{compact_cpu, Compact};
    use alphashade::Class;
    let mut h = harness(Source::Example(Example::LetterA), Some(0.01));
    run_until(&mut h, "the letter A", |a| a.current_shape().is_some());
    assert!(h.state().draws_on_gpu());
    for radius in [0.02, 0.05, 0.015, 0.008, 0.03, 0.06, 0.012, 0.04] {
        h.get_by_role_and_label(egui::accesskit::Role::Slider, "α radius")
            .set_value_accesskit(radius);
        run_until(&mut h, &format!("the shape at {radius}"), |a| {
            (a.slider_value() - radius).abs() < 1e-12 && a.current_shape().is_some()
        });
        h.render().expect("the frame renders");
        let app = h.state();
        let data = app.data().unwrap();
        let alpha = Alpha::radius(app.slider_value()).unwrap();
        assert_eq!(
            *app.current_shape().unwrap(),
            data.family.at(alpha, Mode::Regularized),
            "the panel's shape at {radius}"
        );
        let gpu = data.gpu.as_ref().expect("drawn from the GPU");
        let cpu = data.family.classify(alpha, Mode::Regularized);
        let (ctx, compact, resident) = (gpu.context(), Compact::new(gpu.context()), gpu.resident());
        for (what, buffer, classes, wanted) in [
            (
                "interior triangles",
                &resident.triangle_class,
                &cpu.triangles,
                Class::Interior,
            ),
            (
                "regular edges",
                &resident.edge_class,
                &cpu.edges,
                Class::Regular,
            ),
            (
                "interior edges",
                &resident.edge_class,
                &cpu.edges,
                Class::Interior,
            ),
            (
                "regular vertices",
                &resident.vertex_class,
                &cpu.vertices,
                Class::Regular,
            ),
        ] {
            let codes: Vec<u32> = classes.iter().map(|&c| c as u32).collect();
            let drawn = compact
                .run(ctx, buffer, codes.len() as u32, wanted as u32)
                .unwrap();
            assert_eq!(
                drawn,
                compact_cpu(&codes, wanted as u32),
                "{what} drawn at radius {radius}"
            );
        }
    }
}

/// Weighted data: the slider is A (negative values included), the shape at a golden A is the
/// golden's, the discs are drawn (and leave the canvas when switched off) and the panel's
/// union of discs is the library's.
#[test]
fn weighted_data_slides_in_a_and_draws_the_discs() {
    let (name, a, mode, g) = support::weighted_shape_cases()
        .into_iter()
        .find(|c| c.0.starts_with("mixed_radii_1500") && c.2 == Mode::Regularized)
        .expect("a mixed-radii golden");
    let (points, _) = support::golden_data(&g);
    let file = support::root()
        .join("data")
        .join(g["data_file"].as_str().unwrap());
    let column = alphashade::io::read::WeightColumn::default();
    let mut h = harness(Source::Weighted(file, column), None);
    run_until(&mut h, "the weighted set", |a| a.current_shape().is_some());
    assert!(h.state().data().unwrap().is_weighted());
    assert!(
        h.state().shows_discs(),
        "the discs are on for weighted data"
    );
    let slider = "α: A (added to every weight)";
    h.get_by_role_and_label(egui::accesskit::Role::Slider, slider)
        .set_value_accesskit(a);
    run_until(&mut h, &name, |app| {
        app.slider_value() == a && app.current_shape().is_some()
    });
    let app = h.state();
    let data = app.data().unwrap();
    let shape = app.current_shape().unwrap();
    assert_eq!(shape.mode, mode);
    let d = support::shape_diffs(shape, data.family.triangulation(), &points, &g);
    assert!(d.is_empty(), "{name} in the app: {}", d.join("; "));
    let union = data.family.union_of_disks(Alpha::squared(a).unwrap());
    assert_eq!(app.current_discs(), Some(&union));
    h.get_by_label(&format!("{:.6}", union.area));

    // The discs' teal outlines on the canvas, then none with the toggle off.
    let teal = |h: &mut Harness<'static, AlphaShapeApp>| {
        let image = h.render().expect("the frame renders");
        image
            .pixels()
            .filter(|p| {
                let [r, g, b, _] = p.0;
                r < 90 && g > 130 && g < 175 && b > 115 && b < 160
            })
            .count()
    };
    let with = teal(&mut h);
    h.get_by_label("discs").click();
    h.run_steps(3);
    assert!(!h.state().shows_discs());
    let without = teal(&mut h);
    assert!(
        with > 500 && without < with / 10,
        "teal pixels: {with} with the discs, {without} without"
    );

    // Below every weight's value: no vertex, nothing drawn, A negative on the slider.
    let lowest = data_lowest(&h);
    h.get_by_role_and_label(egui::accesskit::Role::Slider, slider)
        .set_value_accesskit(lowest);
    run_until(&mut h, "A below every value", |app| {
        app.slider_value() == lowest && app.current_shape().is_some()
    });
    let shape = h.state().current_shape().unwrap();
    assert!(shape.triangles.is_empty() && shape.singular_vertices.is_empty());
}

/// Just below the first critical value of the loaded data (negative for this set).
fn data_lowest(h: &Harness<'static, AlphaShapeApp>) -> f64 {
    let first = h.state().data().unwrap().spectrum(Mode::General)[0];
    assert!(
        first < 0.0,
        "the set's first value {first} is a negative −w"
    );
    first * 1.5
}

/// The built-in weighted example and a weighted text file opened from the panel (the third
/// column read as weights).
#[test]
fn weighted_files_open_from_the_panel() {
    let mut h = harness(Source::Example(Example::Antennas), None);
    run_until(&mut h, "the antennas", |a| a.current_discs().is_some());
    assert!(h.state().data().unwrap().is_weighted());
    let dir = std::env::temp_dir().join(format!("alphashade-kittest-w-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("discs.csv");
    std::fs::write(&file, "x,y,w\n0,0,1\n3,0,0.25\n0,3,4\n1,1,-0.5\n").unwrap();
    let field = h.get_by_role(egui::accesskit::Role::TextInput);
    field.focus();
    field.type_text(file.to_str().unwrap());
    h.run_steps(2);
    h.get_by_role(egui::accesskit::Role::ComboBox).click();
    h.run_steps(2);
    h.get_by_label("weights").click();
    h.run_steps(2);
    h.get_by_label("Open").click();
    run_until(&mut h, "the CSV", |a| {
        a.data().is_some_and(|d| d.points.len() == 4) && a.current_shape().is_some()
    });
    let data = h.state().data().unwrap();
    assert_eq!(data.weights.as_deref(), Some(&[1.0, 0.25, 4.0, -0.5][..]));
    let _ = std::fs::remove_dir_all(&dir);
}
