//! The GPU pipeline against the CPU reference, kernel by kernel and end to end, on whatever
//! adapter is present (lavapipe in CI). A missing adapter is a visible state: the tests say
//! so and pass, unless `ALPHASHADE_REQUIRE_GPU=1` (CI sets it), where it is a failure.
#![cfg(feature = "gpu")]

#[cfg(feature = "gpu")]
#[path = "support/gpu.rs"]
mod gpu_support;
mod support;

use alphashade::gpu::{ContextOptions, GpuAlphaShape, GpuContext, Precision};
use alphashade::{Alpha, AlphaShape, Class, Mode, Triangulation};
use serde_json::Value;

fn context(force_f32: bool) -> Option<GpuContext> {
    gpu_support::gpu_context_of(force_f32)
}

/// Point sets of odd sizes and degenerate kinds.
fn inputs() -> Vec<(String, Vec<[f64; 2]>)> {
    let mut out: Vec<(String, Vec<[f64; 2]>)> = [1usize, 2, 3, 4, 255, 257, 1000, 15_071]
        .iter()
        .map(|&n| {
            (
                format!("uniform_{n}"),
                alphashade::generate::uniform(n, n as u64),
            )
        })
        .collect();
    out.push(("grid".into(), alphashade::generate::grid(30)));
    out.push((
        "collinear".into(),
        (0..50).map(|i| [i as f64, 2.0 * i as f64 + 1.0]).collect(),
    ));
    let mut dups = alphashade::generate::uniform(300, 2);
    dups.extend_from_within(0..100);
    out.push(("duplicates".into(), dups));
    // Hull slivers: points on a slightly bulging arc (near-collinear triangles).
    out.push((
        "slivers".into(),
        (0..3000)
            .map(|i| {
                let x = i as f64 / 3000.0;
                [x, 1e-9 * x * (1.0 - x)]
            })
            .chain([[0.5, 0.3]])
            .collect(),
    ));
    out.push((
        "offset_1e6".into(),
        alphashade::generate::uniform(2000, 7)
            .iter()
            .map(|p| [p[0] + 1e6, p[1] + 1e6])
            .collect(),
    ));
    out
}

fn exact_adapter(ctx: &GpuContext) -> bool {
    // lavapipe does not contract a·b + c: its f64 values are the CPU's bit for bit.
    ctx.precision() == Precision::F64 && ctx.adapter_name().contains("llvmpipe")
}

fn assert_values_equal(name: &str, ctx: &GpuContext, cpu: &[f64], gpu: &[f64]) {
    assert_eq!(cpu.len(), gpu.len(), "{name}");
    for (i, (a, b)) in cpu.iter().zip(gpu).enumerate() {
        if exact_adapter(ctx) {
            assert_eq!(a.to_bits(), b.to_bits(), "{name}[{i}]: cpu {a:e} gpu {b:e}");
        } else {
            assert!(
                (a - b).abs() <= 8.0 * f64::EPSILON * a.abs(),
                "{name}[{i}]: cpu {a:e} gpu {b:e}"
            );
        }
    }
}

#[test]
fn every_shader_validates_with_the_capabilities_requested() {
    for kernel in alphashade::gpu::KERNELS {
        let (name, source) = (kernel.file, kernel.source);
        for (precision, caps) in [
            (Precision::F64, naga::valid::Capabilities::FLOAT64),
            (Precision::F32, naga::valid::Capabilities::empty()),
        ] {
            let text = alphashade::gpu::wgsl::compose(source, precision, &[]);
            let module = naga::front::wgsl::parse_str(&text)
                .unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(&text)));
            naga::valid::Validator::new(naga::valid::ValidationFlags::all(), caps)
                .validate(&module)
                .unwrap_or_else(|e| panic!("{name} ({precision:?}): {}", e.emit_to_string(&text)));
        }
    }
}

#[test]
fn classify_and_compact_equal_the_cpu() {
    let Some(ctx) = context(false) else { return };
    for (name, points) in inputs() {
        let cpu = AlphaShape::new(&points).unwrap();
        let gpu = GpuAlphaShape::new(&ctx, Triangulation::new(&points).unwrap()).unwrap();
        let spectrum = cpu.spectrum(Mode::General);
        let mut radii: Vec<f64> = spectrum
            .iter()
            .step_by((spectrum.len() / 5).max(1))
            .copied()
            .collect();
        radii.extend([0.0, f64::INFINITY]);
        for r in radii {
            for mode in [Mode::General, Mode::Regularized] {
                let alpha = Alpha::radius(r).unwrap();
                let c = cpu.classify(alpha, mode);
                assert_eq!(
                    c,
                    gpu.classify(alpha, mode).unwrap(),
                    "{name} r={r} {mode:?}"
                );
                let want: Vec<u32> = (0..c.edges.len() as u32)
                    .filter(|&e| c.edges[e as usize] == Class::Regular)
                    .collect();
                assert_eq!(
                    want,
                    gpu.regular_edge_ids(alpha, mode).unwrap(),
                    "{name} r={r} compact"
                );
            }
        }
    }
}

/// Weighted families on the GPU: the classes of every weighted golden case (hidden points,
/// negative A, vertices not yet born, values exactly −1 and −2) are the CPU's, bit for bit,
/// the shape the golden's; and an unweighted family at a negative A has no vertex, as on
/// the CPU.
#[test]
fn weighted_classes_equal_the_cpu_on_every_weighted_golden() {
    let Some(ctx) = context(false) else { return };
    let cases = support::weighted_shape_cases();
    assert!(cases.len() >= 90);
    let mut families: std::collections::HashMap<String, (AlphaShape, GpuAlphaShape)> =
        Default::default();
    for (name, a, mode, g) in &cases {
        let file = g["data_file"].as_str().unwrap().to_string();
        let (points, weights) = support::golden_data(g);
        let (cpu, gpu) = families.entry(file).or_insert_with(|| {
            let t = Triangulation::weighted(&points, &weights).unwrap();
            let gpu = GpuAlphaShape::new(&ctx, t.clone()).unwrap();
            (AlphaShape::from_triangulation(t).unwrap(), gpu)
        });
        let alpha = Alpha::squared(*a).unwrap();
        assert_eq!(
            cpu.classify(alpha, *mode),
            gpu.classify(alpha, *mode).unwrap(),
            "{name}"
        );
        let shape = gpu.at(alpha, *mode).unwrap();
        let d = support::shape_diffs(&shape, cpu.triangulation(), &points, g);
        assert!(d.is_empty(), "{name} on the GPU: {}", d.join("; "));
    }
    // The radix sort orders weighted families (vertices, negative values, −0 beside +0) as
    // the CPU does.
    for (file, (cpu, gpu)) in &families {
        gpu.sort_on_gpu().unwrap();
        assert_orders_equal(file, cpu.filtration().order(), gpu.filtration().order());
    }
    let points = alphashade::generate::uniform(500, 3);
    let plain = GpuAlphaShape::new(&ctx, Triangulation::new(&points).unwrap()).unwrap();
    let below = Alpha::squared(-1e-3).unwrap();
    let classes = plain.classify(below, Mode::General).unwrap();
    assert!(classes.vertices.iter().all(|&c| c == Class::Exterior));
    assert_eq!(
        classes,
        AlphaShape::new(&points)
            .unwrap()
            .classify(below, Mode::General)
    );
}

#[test]
fn f32_tier_agrees_with_f64_away_from_ties() {
    let Some(ctx) = context(true) else { return };
    assert_eq!(ctx.precision(), Precision::F32);
    for (name, points) in inputs() {
        let cpu = AlphaShape::new(&points).unwrap();
        let gpu = GpuAlphaShape::new(&ctx, Triangulation::new(&points).unwrap()).unwrap();
        // The f32 tier's documented tolerance (see `Precision::F32`): 1e-3 relative here.
        let f = (cpu.filtration(), gpu.filtration());
        for (a, b) in
            f.0.triangle_squared()
                .iter()
                .zip(f.1.triangle_squared())
                .chain(f.0.edge_squared().iter().zip(f.1.edge_squared()))
        {
            assert!((a - b).abs() <= 1e-3 * a.abs(), "{name}: {a:e} vs {b:e}");
        }
        // Classification is identical at radii in the middle of wide gaps of the spectrum.
        let s = cpu.spectrum(Mode::General);
        for w in s
            .windows(2)
            .filter(|w| w[1] > w[0] * 1.01)
            .step_by(3)
            .take(6)
        {
            let alpha = Alpha::radius(0.5 * (w[0] + w[1])).unwrap();
            for mode in [Mode::General, Mode::Regularized] {
                assert_eq!(
                    cpu.classify(alpha, mode),
                    gpu.classify(alpha, mode).unwrap(),
                    "{name} {mode:?}"
                );
            }
        }
    }
}

/// The f32 tier on every weighted golden set: the order is the CPU's (the values are the
/// CPU's, uploaded), and the classes are the CPU's at A in the middle of wide gaps of the
/// spectrum, negative A included.
#[test]
fn f32_tier_classifies_weighted_families_away_from_ties() {
    let Some(ctx) = context(true) else { return };
    let mut files: Vec<(String, Value)> = support::weighted_shape_cases()
        .into_iter()
        .map(|(_, _, _, g)| (g["data_file"].as_str().unwrap().to_string(), g))
        .collect();
    files.sort_by(|a, b| a.0.cmp(&b.0));
    files.dedup_by(|a, b| a.0 == b.0);
    assert!(files.len() >= 9);
    let mut compared = 0;
    for (file, g) in &files {
        let (points, weights) = support::golden_data(g);
        let t = Triangulation::weighted(&points, &weights).unwrap();
        let cpu = AlphaShape::from_triangulation(t.clone()).unwrap();
        let gpu = GpuAlphaShape::new(&ctx, t).unwrap();
        gpu.sort_on_gpu().unwrap();
        assert_orders_equal(file, cpu.filtration().order(), gpu.filtration().order());
        let values = cpu.spectrum_squared(Mode::General);
        let wide = values
            .windows(2)
            .filter(|w| w[1] - w[0] > 0.01 * w[0].abs().max(w[1].abs()));
        for w in wide.step_by(3).take(6) {
            let alpha = Alpha::squared(0.5 * (w[0] + w[1])).unwrap();
            for mode in [Mode::General, Mode::Regularized] {
                assert_eq!(
                    cpu.classify(alpha, mode),
                    gpu.classify(alpha, mode).unwrap(),
                    "{file} A={} {mode:?}",
                    alpha.as_squared()
                );
                compared += 1;
            }
        }
    }
    assert!(compared >= 40, "{compared} classifications compared");
}

#[test]
fn radix_sort_is_a_stable_sort_on_odd_sizes() {
    use alphashade::gpu::compact::Compact;
    use alphashade::gpu::radix_sort::{sort_cpu, RadixSort};
    use rand::{Rng, SeedableRng};
    let Some(ctx) = context(false) else { return };
    let (sort, scan) = (RadixSort::new(&ctx), Compact::new(&ctx));
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    // 300 007 pairs: 16 × 294 tile counts, more than one 4096-tile of the block scan.
    for n in [1usize, 2, 3, 255, 257, 1023, 1024, 1025, 15_071, 300_007] {
        for key_range in [4u32, 1 << 12, u32::MAX] {
            let pairs: Vec<(u32, u32)> = (0..n as u32)
                .map(|i| (rng.random_range(0..=key_range), i))
                .collect();
            let mut want = pairs.clone();
            sort_cpu(&mut want);
            assert_eq!(
                sort.sort_pairs(&ctx, &scan, &pairs).unwrap(),
                want,
                "n={n} keys<={key_range}"
            );
        }
    }
}

fn assert_orders_equal(
    name: &str,
    cpu: &[(f64, alphashade::internals::filtration::Simplex)],
    gpu: &[(f64, alphashade::internals::filtration::Simplex)],
) {
    assert_eq!(cpu.len(), gpu.len(), "{name}");
    if let Some(i) =
        (0..cpu.len()).find(|&i| cpu[i].0.to_bits() != gpu[i].0.to_bits() || cpu[i].1 != gpu[i].1)
    {
        panic!(
            "{name}: orders differ at {i}: cpu {:?} gpu {:?}",
            cpu[i], gpu[i]
        );
    }
}

/// Weighted orders of odd sizes: weights that make many values negative, signed zero
/// weights, equal weights (runs of equal values of all
/// three kinds) and f32-equal values of different f64 values.
#[test]
fn gpu_weighted_order_equals_the_cpu_order() {
    let Some(ctx) = context(false) else { return };
    for n in [3usize, 4, 257, 1025, 15_071] {
        let points = alphashade::generate::uniform(n, n as u64 + 1);
        let spacing = 1.0 / n as f64;
        let families = [
            (
                "random",
                (0..n)
                    .map(|i| ((i * 7919) % 13) as f64 * spacing / 4.0)
                    .collect(),
            ),
            // Signed zero weights: every vertex value is +0 (0 − w), ordered by index.
            (
                "signed_zeros",
                (0..n)
                    .map(|i| if i % 2 == 0 { 0.0 } else { -0.0 })
                    .collect(),
            ),
            ("equal", vec![0.5; n]),
            (
                "tiny",
                (0..n)
                    .map(|i| (i % 3) as f64 * 1e-300 - 1e-300)
                    .collect::<Vec<f64>>(),
            ),
        ];
        for (kind, weights) in families {
            let t = Triangulation::weighted(&points, &weights).unwrap();
            let cpu = AlphaShape::from_triangulation(t.clone()).unwrap();
            let gpu = GpuAlphaShape::new(&ctx, t).unwrap();
            gpu.sort_on_gpu().unwrap();
            let name = format!("{kind}_{n}");
            assert_orders_equal(&name, cpu.filtration().order(), gpu.filtration().order());
        }
    }
}

#[test]
fn gpu_filtration_order_equals_the_cpu_order() {
    let Some(ctx) = context(false) else { return };
    for (name, points) in inputs() {
        let cpu = AlphaShape::new(&points).unwrap();
        let gpu = GpuAlphaShape::new(&ctx, Triangulation::new(&points).unwrap()).unwrap();
        gpu.sort_on_gpu().unwrap();
        assert_orders_equal(&name, cpu.filtration().order(), gpu.filtration().order());
        assert_eq!(
            cpu.spectrum(Mode::General),
            gpu.filtration().spectrum(Mode::General),
            "{name}"
        );
    }
}

#[test]
fn meshes_are_bit_identical_on_the_gpu() {
    let Some(ctx) = context(false) else { return };
    let every = alphashade::MeshOptions {
        protect_points: true,
        prevent_windmills: true,
        largest_region_only: false,
    };
    for (name, points) in inputs() {
        let cpu = AlphaShape::new(&points).unwrap();
        let gpu = GpuAlphaShape::new(&ctx, Triangulation::new(&points).unwrap()).unwrap();
        let spectrum = cpu.spectrum(Mode::Regularized);
        for r in [spectrum.first(), spectrum.get(spectrum.len() / 2)]
            .into_iter()
            .flatten()
        {
            let alpha = Alpha::radius(*r).unwrap();
            for options in [alphashade::MeshOptions::default(), every] {
                let (a, b) = (
                    cpu.mesh(alpha, &options).unwrap(),
                    gpu.mesh(alpha, &options).unwrap(),
                );
                assert_eq!(a, b, "{name} r={r} {options:?}");
            }
        }
    }
}

#[test]
fn a_lost_device_is_an_error_never_a_panic_or_a_hang() {
    if context(false).is_none() {
        return;
    }
    // A context of its own: losing it must not break the other tests' shared one.
    let ctx = GpuContext::new(&ContextOptions::default()).unwrap();
    let points = alphashade::generate::uniform(5000, 8);
    let gpu = GpuAlphaShape::new(&ctx, Triangulation::new(&points).unwrap()).unwrap();
    ctx.device().destroy();
    let alpha = Alpha::radius(0.02).unwrap();
    let lost = |r: Result<(), alphashade::gpu::GpuError>| match r {
        Err(alphashade::gpu::GpuError::Lost(m)) => assert!(m.contains("lost"), "{m}"),
        other => panic!("expected Lost, got {other:?}"),
    };
    lost(gpu.classify(alpha, Mode::Regularized).map(|_| ()));
    lost(gpu.regular_edge_ids(alpha, Mode::General).map(|_| ()));
    lost(gpu.sort_on_gpu());
    lost(GpuAlphaShape::new(&ctx, Triangulation::new(&points).unwrap()).map(|_| ()));
}

#[test]
fn bring_your_own_device() {
    // A host (a game engine, eframe) creates the device itself, with its own limits; the
    // library only borrows it.
    let Some(ours) = context(false) else { return };
    let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle());
    let adapters = pollster::block_on(instance.enumerate_adapters(wgpu::Backends::VULKAN));
    let Some(adapter) = adapters
        .into_iter()
        .find(|a| ours.adapter_name().starts_with(&a.get_info().name))
    else {
        panic!("the adapter of the test context is not enumerable");
    };
    let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
        label: Some("host"),
        required_features: wgpu::Features::empty(), // the host did not ask for f64
        required_limits: wgpu::Limits::default(),
        ..Default::default()
    }))
    .unwrap();
    let ctx = GpuContext::from_device(&device, &queue, adapter.get_info());
    assert_eq!(ctx.precision(), Precision::F32);
    let points = alphashade::generate::annulus(3000, 0.5, 1.0, 4);
    let cpu = AlphaShape::new(&points).unwrap();
    let gpu = GpuAlphaShape::new(&ctx, Triangulation::new(&points).unwrap()).unwrap();
    let alpha = Alpha::radius(0.06).unwrap();
    let (a, b) = (
        cpu.at(alpha, Mode::Regularized),
        gpu.at(alpha, Mode::Regularized).unwrap(),
    );
    assert_eq!((a.regions, a.holes, a.betti), (b.regions, b.holes, b.betti));
    assert_eq!(a.triangles, b.triangles);
    // The classes stay in the host's buffers for drawing: no read-back needed.
    gpu.classify_on_gpu(alpha, Mode::Regularized).unwrap();
    gpu.wait().unwrap();
    assert!(
        gpu.resident().triangle_class.size() >= 4 * cpu.triangulation().triangles().len() as u64
    );
}

#[test]
fn two_dimensional_dispatch_covers_every_element() {
    // At most 3 workgroups per dimension: every kernel runs on a 2-D grid with a ragged end.
    if context(false).is_none() {
        return;
    }
    let options = ContextOptions {
        max_workgroups_per_dimension: Some(3),
        ..Default::default()
    };
    let ctx = GpuContext::new(&options).unwrap();
    let points = alphashade::generate::uniform(15_071, 3);
    let cpu = AlphaShape::new(&points).unwrap();
    let gpu = GpuAlphaShape::new(&ctx, Triangulation::new(&points).unwrap()).unwrap();
    assert_values_equal(
        "2-D",
        &ctx,
        cpu.filtration().triangle_squared(),
        gpu.filtration().triangle_squared(),
    );
    assert_values_equal(
        "2-D",
        &ctx,
        cpu.filtration().edge_squared(),
        gpu.filtration().edge_squared(),
    );
    let alpha = Alpha::radius(0.006).unwrap();
    let c = cpu.classify(alpha, Mode::General);
    assert_eq!(c, gpu.classify(alpha, Mode::General).unwrap());
    let want: Vec<u32> = (0..c.edges.len() as u32)
        .filter(|&e| c.edges[e as usize] == Class::Regular)
        .collect();
    assert_eq!(want, gpu.regular_edge_ids(alpha, Mode::General).unwrap());
    gpu.sort_on_gpu().unwrap();
    assert!(cpu
        .filtration()
        .order()
        .iter()
        .zip(gpu.filtration().order())
        .all(|(a, b)| a.0.to_bits() == b.0.to_bits() && a.1 == b.1));
}

#[test]
fn arrays_larger_than_one_binding_are_walked_in_windows() {
    use alphashade::gpu::compact::{compact_cpu, Compact};
    use alphashade::gpu::radix_sort::{sort_cpu, RadixSort};
    if context(false).is_none() {
        return;
    }
    // (tier, binding, points): the coordinates and the triangle values (read at random,
    // bound whole in up to two bindings) fit, every other array spans several windows — the
    // edges' classes too in the f32 tier (4-byte values), which the compaction walks.
    // The last two: the coordinates and the triangle values too take two bindings each.
    for (force_f32, binding, n) in [
        (false, 8192, 480),
        (false, 65_536, 3900),
        (true, 8192, 900),
        (true, 20_000, 2000),
        (false, 8192, 900),
        (true, 8192, 1800),
    ] {
        let options = |max_binding_bytes| ContextOptions {
            force_f32,
            max_binding_bytes,
            ..Default::default()
        };
        let whole = GpuContext::new(&options(None)).unwrap();
        let small = GpuContext::new(&options(Some(binding))).unwrap();
        let name = format!(
            "{:?} tier, {binding}-byte bindings, {n} points",
            small.precision()
        );
        let points = alphashade::generate::uniform(n, n as u64);
        let t = Triangulation::new(&points).unwrap();
        let (a, b) = (
            GpuAlphaShape::new(&whole, t.clone()).unwrap(),
            GpuAlphaShape::new(&small, t.clone()).unwrap(),
        );
        assert!(a.resident().fits_one_binding(&whole), "{name}");
        assert!(
            !b.resident().fits_one_binding(&small),
            "{name}: not windowed"
        );
        assert!(8 * t.edges().len() as u64 > binding, "{name}: one window");
        let point_bytes = if small.precision() == Precision::F64 {
            16
        } else {
            8
        };
        let halves = t.unique_points() as u64 * point_bytes > binding;
        assert_eq!(
            halves,
            n == 1800 || n == 900 && point_bytes == 16,
            "{name}: halves"
        );
        let (fa, fb) = (a.filtration(), b.filtration());
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(
            bits(fa.triangle_squared()),
            bits(fb.triangle_squared()),
            "{name}"
        );
        assert_eq!(bits(fa.edge_squared()), bits(fb.edge_squared()), "{name}");
        let cpu = AlphaShape::new(&points).unwrap();
        let spectrum = cpu.spectrum(Mode::General);
        for r in spectrum
            .iter()
            .step_by(spectrum.len() / 6 + 1)
            .chain(&[0.0, f64::INFINITY])
        {
            for mode in [Mode::General, Mode::Regularized] {
                let alpha = Alpha::radius(*r).unwrap();
                let c = b.classify(alpha, mode).unwrap();
                assert_eq!(c, a.classify(alpha, mode).unwrap(), "{name} r={r} {mode:?}");
                assert_eq!(
                    b.regular_edge_ids(alpha, mode).unwrap(),
                    a.regular_edge_ids(alpha, mode).unwrap(),
                    "{name} r={r} {mode:?}: compaction"
                );
                if exact_adapter(&small) {
                    assert_eq!(c, cpu.classify(alpha, mode), "{name} r={r} {mode:?}");
                    assert_eq!(b.at(alpha, mode).unwrap(), cpu.at(alpha, mode), "{name}");
                }
            }
        }
        a.sort_on_gpu().unwrap();
        b.sort_on_gpu().unwrap();
        let (oa, ob) = (a.filtration().order(), b.filtration().order());
        assert!(
            oa.len() == ob.len()
                && oa
                    .iter()
                    .zip(ob)
                    .all(|(x, y)| x.0.to_bits() == y.0.to_bits() && x.1 == y.1),
            "{name}: orders differ"
        );
        if exact_adapter(&small) {
            assert_eq!(cpu.filtration().order().len(), ob.len(), "{name}");
            assert!(
                cpu.filtration()
                    .order()
                    .iter()
                    .zip(ob)
                    .all(|(x, y)| x.1 == y.1),
                "{name}"
            );
        }
    }
    // A weighted family in 8 KiB bindings: its keys (vertices, edges, triangles) span windows.
    let small = GpuContext::new(&ContextOptions {
        max_binding_bytes: Some(8192),
        ..Default::default()
    })
    .unwrap();
    let points = alphashade::generate::uniform(900, 4);
    let weights: Vec<f64> = (0..900).map(|i| (i % 7) as f64 * 2e-5 - 4e-5).collect();
    let t = Triangulation::weighted(&points, &weights).unwrap();
    assert!(4 * (t.edges().len() + t.triangles().len()) > 2 * 8192);
    let cpu = AlphaShape::from_triangulation(t.clone()).unwrap();
    let gpu = GpuAlphaShape::new(&small, t).unwrap();
    gpu.sort_on_gpu().unwrap();
    assert_orders_equal(
        "weighted, 8 KiB bindings",
        cpu.filtration().order(),
        gpu.filtration().order(),
    );
    if exact_adapter(&small) {
        let values = cpu.spectrum_squared(Mode::General);
        for a in values
            .iter()
            .step_by(values.len() / 6 + 1)
            .chain(&[-1.0, f64::INFINITY])
        {
            let alpha = Alpha::squared(*a).unwrap();
            assert_eq!(
                gpu.classify(alpha, Mode::General).unwrap(),
                cpu.classify(alpha, Mode::General),
                "weighted, 8 KiB bindings, A={a}"
            );
        }
    }
    // Beyond two bindings of coordinates (two of 8 KiB: 1 024 points in f64): refused.
    let small = GpuContext::new(&ContextOptions {
        max_binding_bytes: Some(8192),
        ..Default::default()
    })
    .unwrap();
    let point_bytes = if small.precision() == Precision::F64 {
        16
    } else {
        8
    };
    let n = 2 * 8192 / point_bytes + 100;
    let t = Triangulation::new(&alphashade::generate::uniform(n, 1)).unwrap();
    match GpuAlphaShape::new(&small, t) {
        Err(alphashade::gpu::GpuError::TooLarge(m)) => assert!(m.contains("coordinate"), "{m}"),
        other => panic!("expected TooLarge, got {other:?}"),
    }
    // The kernels on their own: 5 000 pairs (3 windows of 2 048 keys: 9 scatters a pass),
    // 10 000 classes (5 windows of 2 048).
    let small = GpuContext::new(&ContextOptions {
        max_binding_bytes: Some(8192),
        ..Default::default()
    })
    .unwrap();
    let pairs: Vec<(u32, u32)> = (0..5000u32)
        .map(|i| (i.wrapping_mul(2_654_435_761) % 977, i))
        .collect();
    let mut want = pairs.clone();
    sort_cpu(&mut want);
    let scan = Compact::new(&small);
    assert_eq!(
        RadixSort::new(&small)
            .sort_pairs(&small, &scan, &pairs)
            .unwrap(),
        want
    );
    let classes: Vec<u32> = (0..10_000u32)
        .map(|i| i.wrapping_mul(2_654_435_761) >> 30)
        .collect();
    let usage = wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST;
    let buffer = small.device().create_buffer(&wgpu::BufferDescriptor {
        label: None,
        size: 40_000,
        usage,
        mapped_at_creation: false,
    });
    let bytes: Vec<u8> = classes.iter().flat_map(|w| w.to_le_bytes()).collect();
    small.queue().write_buffer(&buffer, 0, &bytes);
    for wanted in 0..4 {
        let want = compact_cpu(&classes, wanted);
        assert_eq!(scan.run(&small, &buffer, 10_000, wanted).unwrap(), want);
        assert_eq!(scan.marked(&small, &buffer, 10_000, wanted).unwrap(), want);
    }
}

/// The kernel table names, for every kernel, a test of this file that exists.
#[test]
fn every_kernel_names_the_test_that_holds_it_to_its_cpu_mirror() {
    let this = include_str!("gpu.rs");
    for kernel in alphashade::gpu::KERNELS {
        assert!(
            this.contains(&format!("fn {}(", kernel.test)),
            "{}: no test {}",
            kernel.file,
            kernel.test
        );
        assert!(!kernel.mirror.is_empty());
    }
}
