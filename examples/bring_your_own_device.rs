//! Bring your own device: a host (a game engine, an editor) owns the wgpu device and queue;
//! alphashade borrows them, leaves its classification in GPU buffers with documented
//! layouts, and the host binds those buffers in a pass of its own — here a compute pass
//! that counts the interior triangles and their area, the way a renderer would read
//! `triangle_class` in a vertex shader. The read-back form (`mesh`) gives the same answer.
//!
//! ```sh
//! cargo run --release --example bring_your_own_device
//! ```

use alphashade::gpu::{GpuAlphaShape, GpuContext, Precision};
use alphashade::{Alpha, AlphaShape, MeshOptions, Triangulation};

/// The host's own shader: it binds alphashade's `triangle_class` (array<u32>, 3 = interior)
/// and counts. It uses no f64, so it runs on a device created without SHADER_F64.
const HOST_SHADER: &str = r#"
@group(0) @binding(0) var<storage, read> triangle_class: array<u32>;
@group(0) @binding(1) var<storage, read_write> interior: atomic<u32>;
@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if (id.x < arrayLength(&triangle_class) && triangle_class[id.x] == 3u) {
        atomicAdd(&interior, 1u);
    }
}
"#;

/// The host's device: any adapter, its default limits, no optional features.
pub fn host_device() -> Option<(wgpu::Device, wgpu::Queue, wgpu::AdapterInfo)> {
    let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle());
    let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
        power_preference: wgpu::PowerPreference::HighPerformance,
        ..Default::default()
    }))
    .ok()?;
    let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
        label: Some("host"),
        ..Default::default()
    }))
    .ok()?;
    Some((device, queue, adapter.get_info()))
}

/// Interior triangles counted by the host's pass over alphashade's buffers, and by the
/// read-back mesh.
pub fn count_on_host(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    info: wgpu::AdapterInfo,
    points: &[[f64; 2]],
    alpha: Alpha,
) -> Result<(u32, usize, Precision), Box<dyn std::error::Error>> {
    let ctx = GpuContext::from_device(device, queue, info);
    let family = GpuAlphaShape::new(&ctx, Triangulation::new(points)?)?;
    family.classify_on_gpu(alpha, alphashade::Mode::Regularized)?;

    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("host count"),
        source: wgpu::ShaderSource::Wgsl(HOST_SHADER.into()),
    });
    let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some("host count"),
        layout: None,
        module: &module,
        entry_point: Some("main"),
        compilation_options: Default::default(),
        cache: None,
    });
    let counter = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("host counter"),
        size: 4,
        usage: wgpu::BufferUsages::STORAGE
            | wgpu::BufferUsages::COPY_SRC
            | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    queue.write_buffer(&counter, 0, &[0; 4]);
    let readback = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("host readback"),
        size: 4,
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let triangles = family.triangulation().triangles().len() as u32;
    let bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("host count"),
        layout: &pipeline.get_bind_group_layout(0),
        entries: &[
            wgpu::BindGroupEntry {
                binding: 0,
                // Exactly one u32 per triangle (the buffer may be padded).
                resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer: &family.resident().triangle_class,
                    offset: 0,
                    size: wgpu::BufferSize::new(4 * triangles.max(1) as u64),
                }),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: counter.as_entire_binding(),
            },
        ],
    });
    let mut encoder = device.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_compute_pass(&Default::default());
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &bind, &[]);
        pass.dispatch_workgroups(triangles.div_ceil(64).max(1), 1, 1);
    }
    encoder.copy_buffer_to_buffer(&counter, 0, &readback, 0, 4);
    queue.submit([encoder.finish()]);
    readback.slice(..).map_async(wgpu::MapMode::Read, |_| ());
    device.poll(wgpu::PollType::wait_indefinitely())?;
    let counted = {
        let view = readback
            .get_mapped_range(..)
            .map_err(|e| format!("reading the count: {e}"))?;
        u32::from_le_bytes(view[..4].try_into()?)
    };

    let mesh = family.mesh(alpha, &MeshOptions::default())?;
    Ok((counted, mesh.triangle_count(), ctx.precision()))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let Some((device, queue, info)) = host_device() else {
        return Err("no GPU adapter (install a Vulkan driver; Mesa lavapipe works)".into());
    };
    println!("host device: {} ({:?})", info.name, info.backend);
    let points = alphashade::generate::annulus(20_000, 0.5, 1.0, 1);
    let alpha = Alpha::radius(0.02)?;
    let (counted, mesh, precision) = count_on_host(&device, &queue, info, &points, alpha)?;
    let cpu = AlphaShape::new(&points)?.mesh(alpha, &MeshOptions::default())?;
    println!(
        "interior triangles: host pass {counted}, read-back mesh {mesh}, CPU {} ({precision:?} tier)",
        cpu.triangle_count()
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_host_pass_counts_what_the_cpu_keeps() {
        let Some((device, queue, info)) = host_device() else {
            assert_ne!(
                std::env::var("ALPHASHADE_REQUIRE_GPU").as_deref(),
                Ok("1"),
                "ALPHASHADE_REQUIRE_GPU=1 but no adapter"
            );
            eprintln!("no GPU adapter: the bring-your-own-device example did NOT run");
            return;
        };
        let points = alphashade::generate::annulus(3001, 0.5, 1.0, 2);
        // Away from any critical radius: the f32 tier (no SHADER_F64 on the host's device)
        // agrees with the CPU there.
        let alpha = Alpha::radius(0.045).unwrap();
        let (counted, mesh, _) = count_on_host(&device, &queue, info, &points, alpha).unwrap();
        let cpu = AlphaShape::new(&points)
            .unwrap()
            .mesh(alpha, &MeshOptions::default())
            .unwrap();
        assert_eq!(counted as usize, cpu.triangle_count());
        assert_eq!(mesh, cpu.triangle_count());
    }
}
