//! GPU context: instance, adapter and device creation for a window surface or without a window
//! (headless, lavapipe is fine), and the renderer's error type.
//!
//! Source: wgpu 30 API (`InstanceDescriptor::new_without_display_handle_from_env`, async
//! `request_adapter` / `request_device` driven by pollster); the talk's renderer needs nothing
//! beyond core WebGPU features, so any adapter works. Device creation never panics: every failure
//! becomes a [`RenderError`].

use std::fmt;

/// Everything that can go wrong at the renderer's boundary.
#[derive(Debug)]
pub enum RenderError {
    /// No adapter on any enabled backend (no GPU driver and no software Vulkan/GL).
    NoAdapter(String),
    /// The adapter refused to create a device.
    DeviceCreation(String),
    /// A requested size was zero or above the device's texture limit.
    BadSize { width: u32, height: u32, max: u32 },
    /// Reading the rendered image back failed.
    Readback(String),
    /// The RGBA buffer handed to [`crate::render::write_png`] has the wrong length.
    BadImage { width: u32, height: u32, len: usize },
    /// Writing a PNG failed.
    Png { path: String, reason: String },
    /// The operation needs a renderer made with `new_headless`.
    NotHeadless,
}

impl fmt::Display for RenderError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RenderError::NoAdapter(why) => write!(f, "no GPU adapter found: {why}"),
            RenderError::DeviceCreation(why) => write!(f, "GPU device creation failed: {why}"),
            RenderError::BadSize { width, height, max } => {
                write!(f, "render size {width}x{height} is invalid (each side must be 1..={max})")
            }
            RenderError::Readback(why) => {
                write!(f, "reading the rendered image back failed: {why}")
            }
            RenderError::BadImage { width, height, len } => write!(
                f,
                "RGBA buffer of {len} bytes does not match {width}x{height} (needs {})",
                u64::from(*width) * u64::from(*height) * 4
            ),
            RenderError::Png { path, reason } => write!(f, "writing PNG {path}: {reason}"),
            RenderError::NotHeadless => {
                write!(f, "render_to_rgba needs a renderer made with new_headless")
            }
        }
    }
}

impl std::error::Error for RenderError {}

/// The device the renderer draws with, plus what the adapter offers.
#[derive(Clone)]
pub struct Gpu {
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    /// Adapter name and backend, for reports ("llvmpipe (LLVM 15.0.6, 256 bits)", Vulkan).
    pub adapter_name: String,
    pub backend: String,
    /// True when the device was created with `TIMESTAMP_QUERY` and
    /// `TIMESTAMP_QUERY_INSIDE_ENCODERS`, so passes can be timed on the GPU.
    pub timestamps: bool,
}

impl Gpu {
    /// Creates a device with no window. Tries a normal adapter first, then the fallback (CPU)
    /// adapter, so it works on lavapipe; `WGPU_BACKEND` etc. are honoured.
    pub fn headless() -> Result<Gpu, RenderError> {
        let instance = Gpu::instance();
        let adapter =
            pollster::block_on(instance.request_adapter(&adapter_options(None, false))).or_else(|first| {
                pollster::block_on(instance.request_adapter(&adapter_options(None, true)))
                    .map_err(|second| RenderError::NoAdapter(format!("{first}; fallback: {second}")))
            })?;
        Gpu::open(&adapter)
    }

    /// Creates a device that can present to `surface`; the adapter comes back too, for the
    /// surface's configuration.
    pub fn for_surface(
        instance: &wgpu::Instance,
        surface: &wgpu::Surface<'_>,
    ) -> Result<(Gpu, wgpu::Adapter), RenderError> {
        let adapter = pollster::block_on(instance.request_adapter(&adapter_options(Some(surface), false)))
            .map_err(|e| RenderError::NoAdapter(e.to_string()))?;
        Ok((Gpu::open(&adapter)?, adapter))
    }

    /// An instance configured from the environment (`WGPU_BACKEND`, ...).
    pub fn instance() -> wgpu::Instance {
        wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env())
    }

    fn open(adapter: &wgpu::Adapter) -> Result<Gpu, RenderError> {
        let info = adapter.get_info();
        // Timestamps are optional: only ask for them when the adapter has both features, so the
        // device request itself cannot fail because of them.
        let timestamps = adapter.features().contains(TIMESTAMP_FEATURES);
        let required_features = if timestamps { TIMESTAMP_FEATURES } else { wgpu::Features::empty() };
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("magmaflow render"),
            required_features,
            required_limits: adapter.limits(),
            experimental_features: wgpu::ExperimentalFeatures::disabled(),
            memory_hints: wgpu::MemoryHints::Performance,
            trace: wgpu::Trace::Off,
        }))
        .map_err(|e| RenderError::DeviceCreation(e.to_string()))?;
        log::info!("graphics adapter: {} ({:?})", info.name, info.backend);
        Ok(Gpu { device, queue, adapter_name: info.name, backend: format!("{:?}", info.backend), timestamps })
    }

    /// Largest texture side this device accepts.
    pub fn max_side(&self) -> u32 {
        self.device.limits().max_texture_dimension_2d
    }

    /// Checks a render size against the device limits.
    pub fn check_size(&self, size: [u32; 2]) -> Result<(), RenderError> {
        let max = self.max_side();
        if size[0] == 0 || size[1] == 0 || size[0] > max || size[1] > max {
            return Err(RenderError::BadSize { width: size[0], height: size[1], max });
        }
        Ok(())
    }
}

fn adapter_options<'a, 'w>(
    surface: Option<&'a wgpu::Surface<'w>>,
    fallback: bool,
) -> wgpu::RequestAdapterOptions<'a, 'w> {
    wgpu::RequestAdapterOptions {
        power_preference: if fallback {
            wgpu::PowerPreference::None
        } else {
            wgpu::PowerPreference::HighPerformance
        },
        force_fallback_adapter: fallback,
        compatible_surface: surface,
        apply_limit_buckets: false,
    }
}

/// Both features are needed to write timestamps between passes from the command encoder.
pub const TIMESTAMP_FEATURES: wgpu::Features =
    wgpu::Features::TIMESTAMP_QUERY.union(wgpu::Features::TIMESTAMP_QUERY_INSIDE_ENCODERS);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn errors_say_what_failed() {
        let e = RenderError::BadSize { width: 0, height: 10, max: 8192 };
        assert_eq!(e.to_string(), "render size 0x10 is invalid (each side must be 1..=8192)");
        let e = RenderError::BadImage { width: 2, height: 2, len: 3 };
        assert!(e.to_string().contains("needs 16"));
        assert!(RenderError::NoAdapter("x".into()).to_string().starts_with("no GPU adapter"));
    }
}
