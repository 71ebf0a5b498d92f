//! The GPU context: which adapter, which precision tier, and the device and queue — our own,
//! or the host's (eframe's, a game engine's: *bring your own device*).

use std::time::Duration;

use crate::error::GpuError;

/// How the kernels compute: in f64 where the adapter has `SHADER_F64` (they hold the CPU's
/// values, exact and rounded up, and compare them as the CPU does: the same shape at every
/// α, ties included), else in f32 on coordinates and values re-centred and scaled in f64
/// before the cast.
///
/// ```
/// use alphashade_core::{Alpha, Mode, Triangulation};
/// use alphashade_gpu::{ContextOptions, GpuAlphaShape, GpuContext, Precision};
/// let Some(ctx) = GpuContext::for_examples() else { return };
/// let f32_ctx = GpuContext::new(&ContextOptions { force_f32: true, ..Default::default() }).unwrap();
/// assert_eq!(f32_ctx.precision(), Precision::F32);
/// // A unit square with its centre (four triangles of r² = 0.25) and a far point (r² ≈ 1.13).
/// let points = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.5, 0.5], [3.0, 0.5]];
/// let t = Triangulation::new(&points).unwrap();
/// let at = |ctx: &GpuContext| GpuAlphaShape::new(ctx, t.clone()).unwrap().at(Alpha::radius(1.0).unwrap(), Mode::Regularized).unwrap();
/// assert_eq!(at(&ctx), at(&f32_ctx)); // away from ties, both tiers give the same shape
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Precision {
    /// `f64` kernels.
    F64,
    /// `f32` kernels on coordinates normalised to [-1, 1]² and values scaled alike, each
    /// rounded to f32 (a relative error of 2⁻²⁴): classifications agree with f64 at α away
    /// from every value by more than that.
    F32,
}

/// The smallest binding the windows are cut for: a radix-sort tile of 1024 f64 values.
const MIN_BINDING_BYTES: u64 = 8192;

/// How to choose the adapter.
///
/// ```
/// use alphashade_core::{Alpha, Mode, Triangulation};
/// use alphashade_gpu::{ContextOptions, GpuAlphaShape, GpuContext, GpuError};
/// let nothing = ContextOptions { adapter_name: Some("no such adapter".into()), ..Default::default() };
/// assert!(matches!(GpuContext::new(&nothing), Err(GpuError::NoAdapter(_))));
/// let Some(ctx) = GpuContext::for_examples() else { return };
/// // A 2-D dispatch (at most 2 workgroups a row) gives the same classes as a wide one.
/// let narrow = GpuContext::new(&ContextOptions { max_workgroups_per_dimension: Some(2), ..Default::default() }).unwrap();
/// let t = Triangulation::new(&alphashade_core::generate::uniform(5000, 1)).unwrap();
/// let ids = |ctx: &GpuContext| GpuAlphaShape::new(ctx, t.clone()).unwrap().regular_edge_ids(Alpha::radius(0.02).unwrap(), Mode::Regularized).unwrap();
/// assert_eq!(ids(&narrow), ids(&ctx));
/// ```
#[derive(Debug, Clone, Default)]
pub struct ContextOptions {
    /// Only adapters whose name contains this (case-insensitive). Default: the
    /// `ALPHASHADE_ADAPTER` environment variable, if set.
    pub adapter_name: Option<String>,
    /// Use the f32 kernels even where f64 is available (to test that tier).
    pub force_f32: bool,
    /// Dispatch at most this many workgroups per dimension (to test the 2-D dispatch that
    /// large inputs need, on small ones). Default: the adapter's limit.
    pub max_workgroups_per_dimension: Option<u32>,
    /// Bind at most this many bytes of an array at once (at least 8192; to test, on small
    /// inputs, the windows that arrays larger than one storage binding are walked in).
    /// Default: the `ALPHASHADE_MAX_BINDING_BYTES` environment variable, if set, else the
    /// adapter's `max_storage_buffer_binding_size`. (A host's device, through
    /// [`GpuContext::from_device`], always uses its own limit.)
    pub max_binding_bytes: Option<u64>,
}

/// A device and queue with what the kernels need to know about them. Cheap to clone.
///
/// ```
/// use alphashade_core::{Alpha, AlphaShape, Mode, Triangulation};
/// use alphashade_gpu::{ContextOptions, GpuAlphaShape, GpuContext};
/// let Some(ctx) = GpuContext::for_examples() else { return };
/// let points = alphashade_core::generate::uniform(1000, 1);
/// let gpu = GpuAlphaShape::new(&ctx, Triangulation::new(&points).unwrap()).unwrap();
/// let cpu = AlphaShape::new(&points).unwrap();
/// let alpha = Alpha::radius(0.05).unwrap();
/// assert_eq!(gpu.at(alpha, Mode::Regularized).unwrap(), cpu.at(alpha, Mode::Regularized));
/// ```
#[derive(Debug, Clone)]
pub struct GpuContext {
    pub(crate) device: wgpu::Device,
    pub(crate) queue: wgpu::Queue,
    info: wgpu::AdapterInfo,
    precision: Precision,
    pub(crate) max_workgroups: u32,
    pub(crate) max_binding_bytes: u64,
    pub(crate) max_buffer_bytes: u64,
    pub(crate) timeout: Duration,
    /// Set when our own device is lost (a driver reset, `destroy`): every later call fails
    /// with [`GpuError::Lost`] at once instead of piling errors on a dead device.
    lost: std::sync::Arc<std::sync::atomic::AtomicBool>,
}

impl GpuContext {
    /// Opens our own device: Vulkan first (then Metal, DX12), filtered by
    /// [`ContextOptions::adapter_name`] or `ALPHASHADE_ADAPTER`, with the adapter's full limits
    /// and `SHADER_F64` where it has it. No adapter → [`GpuError::NoAdapter`].
    ///
    /// ```
    /// use alphashade_gpu::{ContextOptions, GpuContext};
    /// let Some(ctx) = GpuContext::for_examples() else { return };
    /// let backend = ctx.adapter_name().rsplit(" / ").next().unwrap().to_string();
    /// assert!(["Vulkan", "Metal", "Dx12"].contains(&backend.as_str()));
    /// ```
    pub fn new(options: &ContextOptions) -> Result<Self, GpuError> {
        Self::open(options)
    }

    /// The default adapter's context for an example or a test, or `None` when there is no
    /// adapter — then the example has nothing to show. Where `ALPHASHADE_REQUIRE_GPU=1` is
    /// set (the project's CI), a missing adapter panics instead: no example passes by
    /// skipping there.
    ///
    /// ```
    /// use alphashade_gpu::GpuContext;
    /// let Some(ctx) = GpuContext::for_examples() else { return };
    /// assert!(!ctx.adapter_name().is_empty());
    /// ```
    pub fn for_examples() -> Option<GpuContext> {
        match Self::open(&ContextOptions::default()) {
            Ok(ctx) => Some(ctx),
            Err(e) if std::env::var("ALPHASHADE_REQUIRE_GPU").is_ok_and(|v| v == "1") => {
                panic!("ALPHASHADE_REQUIRE_GPU=1 but {e}")
            }
            Err(_) => None,
        }
    }

    fn open(options: &ContextOptions) -> Result<Self, GpuError> {
        let wanted = options
            .adapter_name
            .clone()
            .or_else(|| std::env::var("ALPHASHADE_ADAPTER").ok())
            .map(|s| s.to_lowercase());
        let mut descriptor = wgpu::InstanceDescriptor::new_without_display_handle();
        descriptor.backends = wgpu::Backends::VULKAN | wgpu::Backends::METAL | wgpu::Backends::DX12;
        let instance = wgpu::Instance::new(descriptor);
        let mut adapters = pollster::block_on(instance.enumerate_adapters(descriptor_backends()));
        // Vulkan first, then real GPUs before software ones.
        adapters.sort_by_key(|a| {
            let info = a.get_info();
            (
                info.backend != wgpu::Backend::Vulkan,
                rank(info.device_type),
            )
        });
        let adapter = adapters
            .into_iter()
            .find(|a| {
                wanted
                    .as_ref()
                    .is_none_or(|w| a.get_info().name.to_lowercase().contains(w))
            })
            .ok_or_else(|| {
                GpuError::NoAdapter(match &wanted {
                    Some(w) => format!(" whose name contains '{w}'"),
                    None => " (no Vulkan, Metal or DX12 driver found)".into(),
                })
            })?;
        let f64_available = adapter.features().contains(wgpu::Features::SHADER_F64);
        let use_f64 = f64_available && !options.force_f32;
        let required_features = if use_f64 {
            wgpu::Features::SHADER_F64
        } else {
            wgpu::Features::empty()
        };
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("alphashade"),
            required_features,
            required_limits: adapter.limits(),
            ..Default::default()
        }))
        .map_err(|e| GpuError::RequestDevice(e.to_string()))?;
        let mut ctx = Self::with(device, queue, adapter.get_info(), use_f64);
        // Only on our own device: a host's device keeps its own lost-callback.
        let lost = ctx.lost.clone();
        ctx.device.set_device_lost_callback(move |_, _| {
            lost.store(true, std::sync::atomic::Ordering::SeqCst);
        });
        if let Some(m) = options.max_workgroups_per_dimension {
            ctx.max_workgroups = ctx.max_workgroups.min(m.max(1));
        }
        let max_binding = options.max_binding_bytes.or_else(|| {
            std::env::var("ALPHASHADE_MAX_BINDING_BYTES")
                .ok()
                .and_then(|v| v.trim().parse().ok())
        });
        if let Some(m) = max_binding {
            ctx.max_binding_bytes = ctx.max_binding_bytes.min(m.max(MIN_BINDING_BYTES));
        }
        Ok(ctx)
    }

    /// Uses the host's device and queue (bring your own device): the f64 tier when the
    /// device was created with `SHADER_F64`, else f32.
    ///
    /// ```
    /// use alphashade_core::{Alpha, AlphaShape, Mode, Triangulation};
    /// use alphashade_gpu::{GpuAlphaShape, GpuContext, Precision};
    /// // The host's device: no optional features, default limits.
    /// let mut descriptor = wgpu::InstanceDescriptor::new_without_display_handle();
    /// descriptor.backends = wgpu::Backends::PRIMARY;
    /// let instance = wgpu::Instance::new(descriptor);
    /// let Ok(adapter) = pollster::block_on(instance.request_adapter(&Default::default())) else { return };
    /// let Ok((device, queue)) = pollster::block_on(adapter.request_device(&Default::default())) else { return };
    /// let ctx = GpuContext::from_device(&device, &queue, adapter.get_info());
    /// assert_eq!(ctx.precision(), Precision::F32); // created without SHADER_F64
    /// let points = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.5, 0.5], [3.0, 0.5]];
    /// let gpu = GpuAlphaShape::new(&ctx, Triangulation::new(&points).unwrap()).unwrap();
    /// let alpha = Alpha::radius(1.0).unwrap();
    /// assert_eq!(gpu.at(alpha, Mode::Regularized).unwrap(), AlphaShape::new(&points).unwrap().at(alpha, Mode::Regularized));
    /// ```
    pub fn from_device(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        info: wgpu::AdapterInfo,
    ) -> Self {
        let f64_enabled = device.features().contains(wgpu::Features::SHADER_F64);
        Self::with(device.clone(), queue.clone(), info, f64_enabled)
    }

    fn with(
        device: wgpu::Device,
        queue: wgpu::Queue,
        info: wgpu::AdapterInfo,
        use_f64: bool,
    ) -> Self {
        let limits = device.limits();
        GpuContext {
            max_workgroups: limits.max_compute_workgroups_per_dimension,
            max_binding_bytes: limits
                .max_storage_buffer_binding_size
                .min(limits.max_buffer_size)
                .max(MIN_BINDING_BYTES),
            max_buffer_bytes: limits.max_buffer_size,
            device,
            queue,
            info,
            precision: if use_f64 {
                Precision::F64
            } else {
                Precision::F32
            },
            timeout: Duration::from_secs(120),
            lost: Default::default(),
        }
    }

    /// The adapter's name and backend, e.g. `llvmpipe (LLVM 15.0.6, 256 bits) / Vulkan`.
    ///
    /// ```
    /// use alphashade_gpu::{ContextOptions, GpuContext};
    /// let Some(ctx) = GpuContext::for_examples() else { return };
    /// let name = ctx.adapter_name(); // e.g. "llvmpipe (LLVM 15.0.6, 256 bits) / Vulkan"
    /// let adapter = name.rsplit_once(" / ").unwrap().0;
    /// // The name selects the same adapter again.
    /// let again = GpuContext::new(&ContextOptions { adapter_name: Some(adapter.into()), ..Default::default() }).unwrap();
    /// assert_eq!(again.adapter_name(), name);
    /// ```
    pub fn adapter_name(&self) -> String {
        format!("{} / {:?}", self.info.name, self.info.backend)
    }

    /// True for a software rasterizer (lavapipe, WARP): correct, but no faster than the CPU.
    ///
    /// ```
    /// use alphashade_gpu::{ContextOptions, GpuContext};
    /// let Some(ctx) = GpuContext::for_examples() else { return };
    /// if ctx.adapter_name().starts_with("llvmpipe") {
    ///     assert!(ctx.is_software()); // lavapipe
    /// }
    /// ```
    pub fn is_software(&self) -> bool {
        self.info.device_type == wgpu::DeviceType::Cpu
    }

    /// The precision tier the kernels run in.
    ///
    /// ```
    /// use alphashade_gpu::{ContextOptions, GpuContext, Precision};
    /// let Some(ctx) = GpuContext::for_examples() else { return };
    /// // F64 exactly where the device was opened with SHADER_F64.
    /// let f64_device = ctx.device().features().contains(wgpu::Features::SHADER_F64);
    /// assert_eq!(ctx.precision() == Precision::F64, f64_device);
    /// ```
    pub fn precision(&self) -> Precision {
        self.precision
    }

    /// The most bytes of one array a kernel binds at once: arrays larger than this are walked
    /// in windows; the two read at random (coordinates, triangle values) must fit two bindings.
    ///
    /// ```
    /// use alphashade_gpu::{ContextOptions, GpuContext};
    /// let Some(ctx) = GpuContext::for_examples() else { return };
    /// let limit = ctx.device().limits().max_storage_buffer_binding_size;
    /// // (lower when ALPHASHADE_MAX_BINDING_BYTES is set)
    /// assert!(ctx.max_binding_bytes() <= limit.min(ctx.device().limits().max_buffer_size));
    /// let small = ContextOptions { max_binding_bytes: Some(1), ..Default::default() };
    /// assert_eq!(GpuContext::new(&small).unwrap().max_binding_bytes(), 8192); // the floor
    /// ```
    pub fn max_binding_bytes(&self) -> u64 {
        self.max_binding_bytes
    }

    /// The device.
    ///
    /// ```
    /// use alphashade_gpu::{compact::Compact, ContextOptions, GpuContext};
    /// let Some(ctx) = GpuContext::for_examples() else { return };
    /// let usage = wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST;
    /// let classes = ctx.device().create_buffer(&wgpu::BufferDescriptor { label: None, size: 16, usage, mapped_at_creation: false });
    /// // Zero-initialised: all four entries are class 0.
    /// assert_eq!(Compact::new(&ctx).run(&ctx, &classes, 4, 0).unwrap(), vec![0, 1, 2, 3]);
    /// ```
    pub fn device(&self) -> &wgpu::Device {
        &self.device
    }

    /// The queue.
    ///
    /// ```
    /// use alphashade_gpu::{compact::Compact, ContextOptions, GpuContext};
    /// let Some(ctx) = GpuContext::for_examples() else { return };
    /// let usage = wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST;
    /// let classes = ctx.device().create_buffer(&wgpu::BufferDescriptor { label: None, size: 16, usage, mapped_at_creation: false });
    /// let words: Vec<u8> = [3u32, 0, 3, 2].iter().flat_map(|w| w.to_le_bytes()).collect();
    /// ctx.queue().write_buffer(&classes, 0, &words);
    /// assert_eq!(Compact::new(&ctx).run(&ctx, &classes, 4, 3).unwrap(), vec![0, 2]);
    /// ```
    pub fn queue(&self) -> &wgpu::Queue {
        &self.queue
    }

    /// Waits for all submitted work and queued buffer writes, failing after the context's
    /// timeout (a hung dispatch is an error, not a hang).
    ///
    /// ```
    /// use alphashade_core::{internals::filtration::Filtration, Triangulation};
    /// use alphashade_gpu::{ContextOptions, GpuContext, Resident};
    /// let Some(ctx) = GpuContext::for_examples() else { return };
    /// let t = Triangulation::new(&alphashade_core::generate::uniform(1000, 1)).unwrap();
    /// let _buffers = Resident::upload(&ctx, &t, &Filtration::new(&t)).unwrap();
    /// ctx.wait().unwrap(); // the uploads have landed
    /// ```
    pub fn wait(&self) -> Result<(), GpuError> {
        // Buffer writes still queued go out with the next submission: flush them too.
        self.queue.submit([]);
        self.device
            .poll(wgpu::PollType::Wait {
                submission_index: None,
                timeout: Some(self.timeout),
            })
            .map(|_| ())
            .map_err(|e| GpuError::Wait(e.to_string()))
    }

    /// [`GpuError::Lost`] once the device is lost.
    pub(crate) fn check_lost(&self) -> Result<(), GpuError> {
        if self.lost.load(std::sync::atomic::Ordering::SeqCst) {
            return Err(GpuError::Lost(format!(
                "the GPU device ({}) was lost",
                self.adapter_name()
            )));
        }
        Ok(())
    }

    /// Runs `work` (wgpu calls on this context's device) inside validation and
    /// out-of-memory error scopes: an error wgpu reports is an `Err`, never a panic of the
    /// device's error handler; a lost device is [`GpuError::Lost`].
    ///
    /// ```
    /// use alphashade_gpu::{ContextOptions, GpuContext};
    /// let Some(ctx) = GpuContext::for_examples() else { return };
    /// let made = ctx.scoped(|| {
    ///     Ok(ctx.device().create_buffer(&wgpu::BufferDescriptor {
    ///         label: None,
    ///         size: 256,
    ///         usage: wgpu::BufferUsages::STORAGE,
    ///         mapped_at_creation: false,
    ///     }))
    /// });
    /// assert!(made.is_ok());
    /// ```
    pub fn scoped<T>(&self, work: impl FnOnce() -> Result<T, GpuError>) -> Result<T, GpuError> {
        self.check_lost()?;
        let oom = self.device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let validation = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let result = work();
        let validation = pollster::block_on(validation.pop());
        let oom = pollster::block_on(oom.pop());
        // Errors from a device that died under the work are the loss, not bugs.
        self.check_lost()?;
        if let Some(e) = oom {
            return Err(GpuError::OutOfMemory(e.to_string()));
        }
        if let Some(e) = validation {
            return Err(GpuError::Validation(e.to_string()));
        }
        result
    }
}

fn descriptor_backends() -> wgpu::Backends {
    wgpu::Backends::VULKAN | wgpu::Backends::METAL | wgpu::Backends::DX12
}

fn rank(t: wgpu::DeviceType) -> u8 {
    match t {
        wgpu::DeviceType::DiscreteGpu => 0,
        wgpu::DeviceType::IntegratedGpu => 1,
        wgpu::DeviceType::VirtualGpu => 2,
        wgpu::DeviceType::Other => 3,
        wgpu::DeviceType::Cpu => 4,
    }
}
