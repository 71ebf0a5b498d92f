//! What every kernel module shares: compiled modules (their sources composed by
//! [`crate::wgsl`]), pipelines, buffers, 2-D dispatch sizes and read-backs.

use std::sync::{Arc, Mutex};

use crate::context::{GpuContext, Precision};
use crate::error::GpuError;

/// Invocations per workgroup of every kernel (no subgroup size is assumed).
pub(crate) const WORKGROUP: u32 = 256;

/// The compiled kernel of `source` for the context's precision (see [`crate::wgsl::compose`]).
pub(crate) fn module(ctx: &GpuContext, label: &str, source: &'static str) -> wgpu::ShaderModule {
    let text = crate::wgsl::compose(source, ctx.precision(), &[]);
    ctx.device
        .create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(label),
            source: wgpu::ShaderSource::Wgsl(text.into()),
        })
}

pub(crate) fn pipeline(
    ctx: &GpuContext,
    module: &wgpu::ShaderModule,
    entry: &str,
) -> wgpu::ComputePipeline {
    pipeline_with(ctx, module, entry, &[])
}

/// [`pipeline`] with values for the shader's `override` constants.
pub(crate) fn pipeline_with(
    ctx: &GpuContext,
    module: &wgpu::ShaderModule,
    entry: &str,
    constants: &[(&str, f64)],
) -> wgpu::ComputePipeline {
    ctx.device
        .create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some(entry),
            layout: None,
            module,
            entry_point: Some(entry),
            compilation_options: wgpu::PipelineCompilationOptions {
                constants,
                // Every kernel writes its workgroup memory before reading it (each one says
                // where), so the zeroing WebGPU does by default is pure cost: on lavapipe it
                // is a loop over the radix sort's 8 KiB of ranks in every workgroup.
                zero_initialize_workgroup_memory: false,
            },
            cache: None,
        })
}

/// Binds `(binding, buffer range)` pairs to group 0 of `pipeline` (see [`whole`] and
/// [`window`]).
pub(crate) fn bind(
    ctx: &GpuContext,
    pipeline: &wgpu::ComputePipeline,
    entries: &[(u32, wgpu::BufferBinding<'_>)],
) -> wgpu::BindGroup {
    let entries: Vec<wgpu::BindGroupEntry> = entries
        .iter()
        .map(|(binding, range)| wgpu::BindGroupEntry {
            binding: *binding,
            resource: wgpu::BindingResource::Buffer(range.clone()),
        })
        .collect();
    ctx.device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: None,
        layout: &pipeline.get_bind_group_layout(0),
        entries: &entries,
    })
}

/// All of `buffer`, for the small bindings (parameters, block and tile sums, the mask); the
/// arrays read at random are bound in [`halves`], every other one in [`windows`].
pub(crate) fn whole(buffer: &wgpu::Buffer) -> wgpu::BufferBinding<'_> {
    buffer.as_entire_buffer_binding()
}

/// Elements `window.first .. window.first + window.len` of an array of `element_bytes`-byte
/// elements in `buffer`: what one dispatch of an elementwise kernel binds.
pub(crate) fn window(
    buffer: &wgpu::Buffer,
    window: Window,
    element_bytes: u64,
) -> wgpu::BufferBinding<'_> {
    wgpu::BufferBinding {
        buffer,
        offset: u64::from(window.first) * element_bytes,
        size: std::num::NonZeroU64::new(u64::from(window.len.max(1)) * element_bytes),
    }
}

/// A range of elements that fits one storage binding.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Window {
    /// The first element.
    pub first: u32,
    /// How many (at least one).
    pub len: u32,
}

/// The elements of an array that elementwise kernels walk, `count` of them, cut into windows
/// of whole `granule`s (a multiple of 64 elements keeps every window's byte offset a
/// multiple of 256, the largest storage-offset alignment WebGPU allows) that each fit one
/// binding of the context when an element takes `element_bytes` (the largest of the arrays
/// the dispatch binds). One window below the limit: the kernels see the whole arrays.
pub(crate) fn windows(
    ctx: &GpuContext,
    count: u32,
    element_bytes: u64,
    granule: u32,
) -> Vec<Window> {
    let fit = (ctx.max_binding_bytes / element_bytes).min(u64::from(u32::MAX)) as u32;
    let per = (fit / granule * granule).max(granule);
    (0..count)
        .step_by(per as usize)
        .map(|first| Window {
            first,
            len: per.min(count - first),
        })
        .collect()
}

/// Elements a window is made of, for the kernels that need no larger unit.
pub(crate) const GRANULE: u32 = 64;

/// How many `element_bytes`-byte elements one binding holds (in whole granules).
fn per_binding(ctx: &GpuContext, element_bytes: u64) -> u32 {
    let fit = (ctx.max_binding_bytes / element_bytes).min(u64::from(u32::MAX)) as u32;
    (fit / GRANULE * GRANULE).max(GRANULE)
}

/// An array the kernels read at random, bound whole in (at most) two bindings: the low and
/// the high window and where the high one starts — `count` when the array fits one binding
/// (both then hold all of it, and the shader never reads the second).
pub(crate) fn halves(ctx: &GpuContext, count: u32, element_bytes: u64) -> (Window, Window, u32) {
    let per = per_binding(ctx, element_bytes);
    if count <= per {
        let all = Window {
            first: 0,
            len: count,
        };
        (all, all, count)
    } else {
        let low = Window { first: 0, len: per };
        (
            low,
            Window {
                first: per,
                len: count - per,
            },
            per,
        )
    }
}

/// An array read at random (by the ids another array holds) is bound whole, in up to two
/// bindings (see [`halves`]); every other array is walked in [`windows`].
pub(crate) fn check_random_access(
    ctx: &GpuContext,
    label: &str,
    count: u64,
    element_bytes: u64,
) -> Result<(), GpuError> {
    let most = 2 * u64::from(per_binding(ctx, element_bytes));
    if count > most {
        return Err(GpuError::TooLarge(format!(
            "{label} holds {count} elements of {element_bytes} bytes, read at random: at most \
             {most} fit the two bindings of {} bytes the kernels give it",
            ctx.max_binding_bytes
        )));
    }
    Ok(())
}

/// A storage buffer holding `bytes` (at least 16 bytes: empty bindings are not allowed).
pub(crate) fn storage(
    ctx: &GpuContext,
    label: &str,
    bytes: &[u8],
) -> Result<wgpu::Buffer, GpuError> {
    check_buffer(ctx, label, bytes.len() as u64)?;
    let mut padded;
    let contents = if bytes.len() < 16 {
        padded = bytes.to_vec();
        padded.resize(16, 0);
        &padded[..]
    } else {
        bytes
    };
    Ok(filled(
        ctx,
        label,
        contents,
        wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC | wgpu::BufferUsages::COPY_DST,
    ))
}

/// A buffer holding `contents` (zero-padded to a multiple of 4 bytes), written through the queue:
/// `create_buffer_init` maps at creation and panics when the device is lost; a queue write
/// just becomes an error in the scope.
fn filled(
    ctx: &GpuContext,
    label: &str,
    contents: &[u8],
    usage: wgpu::BufferUsages,
) -> wgpu::Buffer {
    let buffer = ctx.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: (contents.len() as u64).next_multiple_of(4),
        usage: usage | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    if contents.len().is_multiple_of(4) {
        ctx.queue.write_buffer(&buffer, 0, contents);
    } else {
        let mut padded = contents.to_vec();
        padded.resize(contents.len().next_multiple_of(4), 0);
        ctx.queue.write_buffer(&buffer, 0, &padded);
    }
    buffer
}

/// A zeroed storage buffer of `size` bytes (at least 16).
pub(crate) fn scratch(ctx: &GpuContext, label: &str, size: u64) -> Result<wgpu::Buffer, GpuError> {
    check_buffer(ctx, label, size)?;
    Ok(ctx.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: size.max(16).next_multiple_of(4),
        usage: wgpu::BufferUsages::STORAGE
            | wgpu::BufferUsages::COPY_SRC
            | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    }))
}

pub(crate) fn uniform(ctx: &GpuContext, bytes: &[u8]) -> wgpu::Buffer {
    let mut padded = bytes.to_vec();
    padded.resize(bytes.len().next_multiple_of(16).max(32), 0);
    filled(ctx, "params", &padded, wgpu::BufferUsages::UNIFORM)
}

fn check_buffer(ctx: &GpuContext, label: &str, size: u64) -> Result<(), GpuError> {
    if size > ctx.max_buffer_bytes {
        return Err(GpuError::TooLarge(format!(
            "{label} needs a buffer of {size} bytes, the adapter allows {}",
            ctx.max_buffer_bytes
        )));
    }
    Ok(())
}

/// Workgroups for `count` elements of `per_workgroup`, as a 2-D grid: `(x, y, grid_width)`.
pub(crate) fn grid(ctx: &GpuContext, count: u32, per_workgroup: u32) -> (u32, u32, u32) {
    let groups = count.div_ceil(per_workgroup).max(1);
    let width = groups.min(ctx.max_workgroups.max(1));
    (width, groups.div_ceil(width), width)
}

pub(crate) fn dispatch(
    pass: &mut wgpu::ComputePass<'_>,
    pipeline: &wgpu::ComputePipeline,
    bind_group: &wgpu::BindGroup,
    (x, y, _): (u32, u32, u32),
) {
    pass.set_pipeline(pipeline);
    pass.set_bind_group(0, bind_group, &[]);
    pass.dispatch_workgroups(x, y, 1);
}

/// Copies the first `count` elements of `buffer` back to the CPU.
pub(crate) fn read_back<T: bytemuck::Pod>(
    ctx: &GpuContext,
    buffer: &wgpu::Buffer,
    count: usize,
) -> Result<Vec<T>, GpuError> {
    read_back_at(ctx, buffer, 0, count)
}

/// Copies `count` elements of `buffer` from byte `offset` (a multiple of 4) back to the CPU.
pub(crate) fn read_back_at<T: bytemuck::Pod>(
    ctx: &GpuContext,
    buffer: &wgpu::Buffer,
    offset: u64,
    count: usize,
) -> Result<Vec<T>, GpuError> {
    if count == 0 {
        return Ok(Vec::new());
    }
    let size = (count * std::mem::size_of::<T>()) as u64;
    let staging = ctx.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("read back"),
        size: size.next_multiple_of(4),
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    encoder.copy_buffer_to_buffer(buffer, offset, &staging, 0, size.next_multiple_of(4));
    ctx.queue.submit([encoder.finish()]);
    let status: Arc<Mutex<Option<Result<(), wgpu::BufferAsyncError>>>> = Arc::new(Mutex::new(None));
    let sink = status.clone();
    staging.map_async(wgpu::MapMode::Read, .., move |r| {
        if let Ok(mut s) = sink.lock() {
            *s = Some(r);
        }
    });
    // Another thread's poll may run the callback, or this poll may return before it ran:
    // poll until it has, within the context's timeout.
    let deadline = std::time::Instant::now() + ctx.timeout;
    loop {
        ctx.wait()?;
        match status.lock().ok().and_then(|mut s| s.take()) {
            Some(Ok(())) => break,
            Some(Err(e)) => return Err(GpuError::Wait(format!("mapping the result failed: {e}"))),
            None if std::time::Instant::now() > deadline => {
                return Err(GpuError::Wait("the result was never mapped".into()))
            }
            None => std::thread::sleep(std::time::Duration::from_micros(200)),
        }
    }
    let view = staging
        .get_mapped_range(..)
        .map_err(|e| GpuError::Wait(format!("reading the result failed: {e}")))?;
    let out = bytemuck::cast_slice::<u8, T>(&view[..size as usize]).to_vec();
    drop(view);
    staging.unmap();
    Ok(out)
}

/// Per-element values (squared radii, coordinates) as the tier's `real` bytes, multiplied by
/// `scale` (the f32 tier's normalisation; 1 for f64).
pub(crate) fn real_bytes(
    values: impl Iterator<Item = f64>,
    precision: Precision,
    scale: f64,
) -> Vec<u8> {
    match precision {
        Precision::F64 => values.flat_map(|v| v.to_le_bytes()).collect(),
        Precision::F32 => values
            .flat_map(|v| ((v * scale) as f32).to_le_bytes())
            .collect(),
    }
}

/// Size in bytes of one `real`.
pub(crate) fn real_size(precision: Precision) -> u64 {
    match precision {
        Precision::F64 => 8,
        Precision::F32 => 4,
    }
}

/// Records one compute pass and submits it.
pub(crate) fn submit(ctx: &GpuContext, record: impl FnOnce(&mut wgpu::ComputePass<'_>)) {
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: None,
            timestamp_writes: None,
        });
        record(&mut pass);
    }
    ctx.queue.submit([encoder.finish()]);
}
