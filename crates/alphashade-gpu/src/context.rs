//! The GPU context: which adapter, which precision tier, and the device and queue — our own,
//! or the host's (eframe's, a game engine's: *bring your own device*).

use std::time::Duration;

use crate::error::GpuError;

/// How the kernels compute: in f64 where the adapter has `SHADER_F64` (values then agree with
/// the CPU reference bit for bit on adapters that do not contract `a·b + c`, such as
/// lavapipe), else in f32 on coordinates re-centred and scaled to the unit box in f64 before
/// the cast. Either way, ill-conditioned values are flagged and refined on the CPU.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Precision {
    /// `f64` kernels.
    F64,
    /// `f32` kernels on coordinates normalised to [-1, 1]²; flagged values are refined in f64
    /// on the CPU. The others carry the f32 rounding of the coordinates: a relative error of
    /// about 2⁻²⁴ · (extent of the data / size of the triangle) — 1e-6 to 1e-3 in practice —
    /// so classifications agree with f64 at α away from ties closer than that.
    F32,
}

/// How to choose the adapter.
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
}

/// A device and queue with what the kernels need to know about them. Cheap to clone.
#[derive(Debug, Clone)]
pub struct GpuContext {
    pub(crate) device: wgpu::Device,
    pub(crate) queue: wgpu::Queue,
    info: wgpu::AdapterInfo,
    precision: Precision,
    pub(crate) max_workgroups: u32,
    pub(crate) max_binding_bytes: u64,
    pub(crate) timeout: Duration,
    /// Set when our own device is lost (a driver reset, `destroy`): every later call fails
    /// with [`GpuError::Lost`] at once instead of piling errors on a dead device.
    lost: std::sync::Arc<std::sync::atomic::AtomicBool>,
}

impl GpuContext {
    /// Opens our own device: Vulkan first (then Metal, DX12), filtered by
    /// [`ContextOptions::adapter_name`] or `ALPHASHADE_ADAPTER`, with the adapter's full limits
    /// and `SHADER_F64` where it has it. No adapter → [`GpuError::NoAdapter`].
    pub fn new(options: &ContextOptions) -> Result<Self, GpuError> {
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
        Ok(ctx)
    }

    /// Uses the host's device and queue (bring your own device): the f64 tier when the
    /// device was created with `SHADER_F64`, else f32.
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
                .min(limits.max_buffer_size),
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
    pub fn adapter_name(&self) -> String {
        format!("{} / {:?}", self.info.name, self.info.backend)
    }

    /// True for a software rasterizer (lavapipe, WARP): correct, but no faster than the CPU.
    pub fn is_software(&self) -> bool {
        self.info.device_type == wgpu::DeviceType::Cpu
    }

    /// The precision tier the kernels run in.
    pub fn precision(&self) -> Precision {
        self.precision
    }

    /// The device.
    pub fn device(&self) -> &wgpu::Device {
        &self.device
    }

    /// The queue.
    pub fn queue(&self) -> &wgpu::Queue {
        &self.queue
    }

    /// Waits for all submitted work, failing after the context's timeout (a hung dispatch
    /// is an error, not a hang).
    pub(crate) fn wait(&self) -> Result<(), GpuError> {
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

    /// Runs `work` inside validation and out-of-memory error scopes.
    pub(crate) fn scoped<T>(
        &self,
        work: impl FnOnce() -> Result<T, GpuError>,
    ) -> Result<T, GpuError> {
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
