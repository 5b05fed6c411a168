//! The render graph: an ordered list of named passes with declared input and output textures,
//! the frame uniforms every pass shares, per-frame pass selection and per-pass timing.
//!
//! Source: GDC 2010 PixelJunk Shooter talk, Episode 2 "Fluid rendering" (the pass chain: splat
//! per phase -> blur -> bilinear upscale -> threshold composite -> image lag, foam, flow pattern,
//! refraction). Adding or removing a pass is one line in [`super::passes::standard_passes`]; a
//! pass whose [`Pass::active`] is false for the frame's [`Needs`] is skipped entirely.

use std::time::Instant;

use super::gpu::Gpu;
use super::resources::Resources;
use super::scene::FrameScene;
use super::settings::{Needs, RenderSettings};

/// WGSL shared by every pass (frame uniforms, fullscreen vertex stage, noise).
pub const COMMON_WGSL: &str = include_str!("shaders/common.wgsl");

/// Compiles a pass shader with [`COMMON_WGSL`] prepended.
pub fn shader_module(device: &wgpu::Device, label: &str, body: &str) -> wgpu::ShaderModule {
    device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(label),
        source: wgpu::ShaderSource::Wgsl(format!("{COMMON_WGSL}\n{body}").into()),
    })
}

/// Mirrors `struct Frame` in common.wgsl (16-byte multiple, no padding between fields).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, bytemuck::Pod, bytemuck::Zeroable)]
pub struct FrameUniforms {
    pub view_min: [f32; 2],
    pub view_size: [f32; 2],
    pub prev_view_min: [f32; 2],
    pub map_size: [f32; 2],
    pub target_size: [f32; 2],
    pub low_size: [f32; 2],
    pub alpha: f32,
    pub time: f32,
    pub splat_radius: f32,
    pub output_srgb: f32,
    pub surface: f32,
    pub tint: f32,
    pub lag_decay: f32,
    pub ui_scale: f32,
    /// 1 when the ping-pong history textures hold last frame's picture, 0 on a first frame.
    pub history: f32,
    pub _pad: [f32; 3],
}

/// GPU objects every pass binds as group 0: the frame uniforms and a bilinear clamp sampler
/// (the talk's "scale up with bi-linear filter" is this sampler reading low-res buffers).
pub struct Shared {
    pub frame_buffer: wgpu::Buffer,
    pub frame_layout: wgpu::BindGroupLayout,
    pub frame_group: wgpu::BindGroup,
    pub output_format: wgpu::TextureFormat,
}

impl Shared {
    pub fn new(device: &wgpu::Device, output_format: wgpu::TextureFormat) -> Shared {
        let frame_buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("frame uniforms"),
            size: std::mem::size_of::<FrameUniforms>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let frame_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("frame layout"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                    count: None,
                },
            ],
        });
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("bilinear clamp"),
            address_mode_u: wgpu::AddressMode::ClampToEdge,
            address_mode_v: wgpu::AddressMode::ClampToEdge,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let frame_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("frame group"),
            layout: &frame_layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: frame_buffer.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::Sampler(&sampler) },
            ],
        });
        Shared { frame_buffer, frame_layout, frame_group, output_format }
    }
}

/// What a pass sees while encoding.
pub struct PassContext<'a, 's> {
    pub gpu: &'a Gpu,
    pub encoder: &'a mut wgpu::CommandEncoder,
    pub res: &'a mut Resources,
    pub shared: &'a Shared,
    pub scene: &'a FrameScene<'s>,
    pub needs: &'a Needs,
    pub settings: &'a RenderSettings,
    /// The final target (window surface or headless texture), `shared.output_format`.
    pub output: &'a wgpu::TextureView,
    pub output_size: [u32; 2],
    pub stats: &'a mut GraphStats,
}

/// Counters the passes keep (tests use them to prove work was or was not done).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct GraphStats {
    pub frames: u64,
    /// Wall texture uploads (only on the first frame, size changes and `walls_changed`).
    pub wall_uploads: u64,
    /// Typed sectors in last frame's particle vertex array.
    pub sectors: usize,
    /// Times the draft look drew its walls (not copied from the last frame's picture).
    pub draft_wall_draws: u64,
    /// Times egui's retained region was drawn (not copied from the last frame's picture).
    pub retained_draws: u64,
}

/// One node of the graph.
pub trait Pass {
    fn name(&self) -> &'static str;
    /// Textures read (names from `passes::names`; `OUTPUT` is the final target).
    fn reads(&self) -> &'static [&'static str];
    /// Textures written.
    fn writes(&self) -> &'static [&'static str];
    /// Whether the pass runs for this frame's contents.
    fn active(&self, needs: &Needs) -> bool;
    /// Uploads its data and records its GPU work.
    fn encode(&mut self, ctx: &mut PassContext<'_, '_>);
}

/// How pass times were measured.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum TimingMode {
    /// GPU timestamp queries written between passes.
    GpuTimestamps,
    /// Each pass submitted alone and waited for; CPU wall time around submit + poll.
    CpuSubmitPoll,
}

/// Milliseconds per active pass for one frame.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct FrameTimings {
    pub mode: TimingMode,
    pub passes: Vec<(&'static str, f64)>,
}

/// The ordered passes plus their textures.
pub struct RenderGraph {
    pub(crate) passes: Vec<Box<dyn Pass>>,
    pub(crate) res: Resources,
    pub(crate) shared: Shared,
    pub settings: RenderSettings,
    last_view_min: Option<[f32; 2]>,
    divisor: u32,
    pub stats: GraphStats,
}

impl RenderGraph {
    pub fn new(
        device: &wgpu::Device,
        output_format: wgpu::TextureFormat,
        size: [u32; 2],
        settings: RenderSettings,
    ) -> RenderGraph {
        let shared = Shared::new(device, output_format);
        let passes = super::passes::standard_passes(device, &shared);
        debug_assert_eq!(super::passes::validate(&passes), Ok(()));
        RenderGraph {
            passes,
            res: Resources::new(device, size, settings.divisor()),
            shared,
            settings,
            last_view_min: None,
            divisor: settings.divisor(),
            stats: GraphStats::default(),
        }
    }

    /// Every pass in order.
    pub fn pass_names(&self) -> Vec<&'static str> {
        self.passes.iter().map(|p| p.name()).collect()
    }

    /// The passes that run for this scene, in order.
    pub fn active_passes(&self, scene: &FrameScene<'_>) -> Vec<&'static str> {
        let needs = Needs::of(scene, &self.settings);
        self.passes.iter().filter(|p| p.active(&needs)).map(|p| p.name()).collect()
    }

    /// Forgets last frame's picture: the next frame starts without image lag or refraction
    /// feedback (use when jumping to an unrelated scene).
    pub fn reset_history(&mut self) {
        self.last_view_min = None;
    }

    /// Reallocates the textures when the target size or low-res divisor changed (history is
    /// lost, which only shortens one frame of image lag).
    pub fn ensure_size(&mut self, device: &wgpu::Device, size: [u32; 2]) {
        if self.res.full_size() != size || self.divisor != self.settings.divisor() {
            self.divisor = self.settings.divisor();
            self.res = Resources::new(device, size, self.divisor);
            self.last_view_min = None;
        }
    }

    fn write_frame_uniforms(&mut self, gpu: &Gpu, scene: &FrameScene<'_>, size: [u32; 2]) {
        let view_size = scene.camera.size();
        let low = self.res.low_size();
        let s = &self.settings;
        let u = FrameUniforms {
            view_min: scene.camera.min,
            view_size,
            prev_view_min: self.last_view_min.unwrap_or(scene.camera.min),
            map_size: [scene.map_size[0].max(1) as f32, scene.map_size[1].max(1) as f32],
            target_size: [size[0] as f32, size[1] as f32],
            low_size: [low[0] as f32, low[1] as f32],
            alpha: scene.alpha.clamp(0.0, 1.0),
            time: scene.time,
            splat_radius: s.splat_radius,
            output_srgb: if self.shared.output_format.is_srgb() { 1.0 } else { 0.0 },
            surface: s.surface_threshold,
            tint: s.tint_threshold,
            // No history on the first frame: lag would read an uninitialised picture.
            lag_decay: if self.last_view_min.is_some() { s.lag_decay.clamp(0.0, 0.99) } else { 0.0 },
            ui_scale: (size[1] as f32 / 360.0).floor().max(1.0),
            history: if self.last_view_min.is_some() { 1.0 } else { 0.0 },
            _pad: [0.0; 3],
        };
        gpu.queue.write_buffer(&self.shared.frame_buffer, 0, bytemuck::bytes_of(&u));
        self.last_view_min = Some(scene.camera.min);
    }

    /// Records and submits one frame into `output` (of `shared.output_format` and `size`).
    /// With `timing` set, returns per-pass times (this stalls the CPU; benchmarks only).
    pub fn render(
        &mut self,
        gpu: &Gpu,
        scene: &FrameScene<'_>,
        output: &wgpu::TextureView,
        size: [u32; 2],
        timing: bool,
    ) -> Option<FrameTimings> {
        self.ensure_size(&gpu.device, size);
        self.write_frame_uniforms(gpu, scene, size);
        self.stats.frames += 1;
        let needs = Needs::of(scene, &self.settings);
        let active: Vec<usize> = (0..self.passes.len()).filter(|&i| self.passes[i].active(&needs)).collect();
        if timing && gpu.timestamps {
            return Some(self.render_gpu_timed(gpu, scene, &needs, &active, output, size));
        }
        let mut times = Vec::new();
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        for &i in &active {
            let start = Instant::now();
            self.encode_pass(i, gpu, &mut encoder, scene, &needs, output, size);
            if timing {
                // CPU timing: submit this pass alone and wait until the GPU finished it.
                let done =
                    std::mem::replace(&mut encoder, gpu.device.create_command_encoder(&Default::default()));
                gpu.queue.submit([done.finish()]);
                let _ = gpu.device.poll(wgpu::PollType::wait_indefinitely());
                times.push((self.passes[i].name(), start.elapsed().as_secs_f64() * 1e3));
            }
        }
        gpu.queue.submit([encoder.finish()]);
        timing.then_some(FrameTimings { mode: TimingMode::CpuSubmitPoll, passes: times })
    }

    #[allow(clippy::too_many_arguments)]
    fn encode_pass(
        &mut self,
        i: usize,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        scene: &FrameScene<'_>,
        needs: &Needs,
        output: &wgpu::TextureView,
        size: [u32; 2],
    ) {
        let settings = self.settings;
        let mut ctx = PassContext {
            gpu,
            encoder,
            res: &mut self.res,
            shared: &self.shared,
            scene,
            needs,
            settings: &settings,
            output,
            output_size: size,
            stats: &mut self.stats,
        };
        self.passes[i].encode(&mut ctx);
    }

    fn render_gpu_timed(
        &mut self,
        gpu: &Gpu,
        scene: &FrameScene<'_>,
        needs: &Needs,
        active: &[usize],
        output: &wgpu::TextureView,
        size: [u32; 2],
    ) -> FrameTimings {
        let count = (active.len() as u32 + 1).max(2);
        let set = gpu.device.create_query_set(&wgpu::QuerySetDescriptor {
            label: Some("pass timestamps"),
            ty: wgpu::QueryType::Timestamp,
            count,
        });
        let bytes = u64::from(count) * 8;
        let resolve = gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("timestamp resolve"),
            size: bytes,
            usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let readback = gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("timestamp readback"),
            size: bytes,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        encoder.write_timestamp(&set, 0);
        for (k, &i) in active.iter().enumerate() {
            self.encode_pass(i, gpu, &mut encoder, scene, needs, output, size);
            encoder.write_timestamp(&set, k as u32 + 1);
        }
        encoder.resolve_query_set(&set, 0..count, &resolve, 0);
        encoder.copy_buffer_to_buffer(&resolve, 0, &readback, 0, bytes);
        gpu.queue.submit([encoder.finish()]);
        readback.map_async(wgpu::MapMode::Read, .., |_| {});
        let _ = gpu.device.poll(wgpu::PollType::wait_indefinitely());
        let period_ms = f64::from(gpu.queue.get_timestamp_period()) * 1e-6;
        let mut passes = Vec::new();
        if let Ok(view) = readback.get_mapped_range(..) {
            let stamps: &[u64] = bytemuck::cast_slice(&view);
            for (k, &i) in active.iter().enumerate() {
                let dt = stamps[k + 1].saturating_sub(stamps[k]) as f64 * period_ms;
                passes.push((self.passes[i].name(), dt));
            }
        }
        readback.unmap();
        FrameTimings { mode: TimingMode::GpuTimestamps, passes }
    }
}
