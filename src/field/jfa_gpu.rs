//! Jump flooding as a wgpu compute pass: the passes of `jfa.rs` in `jfa.wgsl`, one dispatch per
//! step over the padded grid, ping-ponging two storage buffers, then a read-back. The seed talk
//! ran JFA on the PC's GPU in 5-6 ms for 256x256 (8 passes) and split it over frames.
//!
//! Source: G. Rong, T.-S. Tan, "Jump flooding in GPU with applications to Voronoi diagram and
//! distance transform" (I3D 2006); wgpu 30 API as in `../shared/notes/STACK.md`. Device
//! creation never panics: a missing adapter is [`FieldError::NoGpuAdapter`], anything else a
//! [`FieldError::Gpu`] naming the step that failed.

use std::time::Instant;

use wgpu::util::DeviceExt;

use super::jfa::{self, JfaState};
use super::signed::SignedField;
use super::wallmap::{FieldError, WallMap};

/// Pixels per workgroup side (matches `@workgroup_size(8, 8)` in jfa.wgsl).
const GROUP: u32 = 8;

/// A device with the jump-flooding pipeline.
pub struct GpuJfa {
    device: wgpu::Device,
    queue: wgpu::Queue,
    pipeline: wgpu::ComputePipeline,
    adapter: String,
}

/// Uniforms of one pass (16 bytes, as `Params` in jfa.wgsl).
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Params {
    width: u32,
    height: u32,
    step: u32,
    pad: u32,
}

impl GpuJfa {
    /// Creates the device and pipeline. `force_fallback`: only a CPU adapter (lavapipe), as the
    /// tests use; else the default adapter, falling back to a CPU one.
    pub fn new(force_fallback: bool) -> Result<GpuJfa, FieldError> {
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        let ask = |fallback: bool| {
            pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
                power_preference: wgpu::PowerPreference::HighPerformance,
                force_fallback_adapter: fallback,
                compatible_surface: None,
                apply_limit_buckets: false,
            }))
        };
        let adapter = if force_fallback { ask(true) } else { ask(false).or_else(|_| ask(true)) }
            .map_err(|_| FieldError::NoGpuAdapter)?;
        let info = adapter.get_info();
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("magmaflow jfa"),
            required_features: wgpu::Features::empty(),
            required_limits: adapter.limits(),
            experimental_features: wgpu::ExperimentalFeatures::disabled(),
            memory_hints: wgpu::MemoryHints::Performance,
            trace: wgpu::Trace::Off,
        }))
        .map_err(|e| FieldError::Gpu(format!("device request: {e}")))?;
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("jfa.wgsl"),
            source: wgpu::ShaderSource::Wgsl(include_str!("jfa.wgsl").into()),
        });
        let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some("jfa pass"),
            layout: None,
            module: &module,
            entry_point: Some("main"),
            compilation_options: Default::default(),
            cache: None,
        });
        Ok(GpuJfa { device, queue, pipeline, adapter: format!("{} ({:?})", info.name, info.backend) })
    }

    /// Adapter name and backend, for reports.
    pub fn adapter_name(&self) -> &str {
        &self.adapter
    }

    /// Runs the flood; returns the final state (as `jfa::flood` would) and the milliseconds
    /// between submitting the passes and the device reporting them done (CPU clock; upload and
    /// read-back not included).
    pub fn flood(&self, walls: &WallMap, plus_one: bool) -> Result<(JfaState, f64), FieldError> {
        let grid = jfa::grid(walls);
        let state = jfa::initial_state(walls, &grid);
        let bytes = (state.len() * std::mem::size_of::<[u32; 2]>()) as u64;
        let limits = self.device.limits();
        if bytes > limits.max_storage_buffer_binding_size || bytes > limits.max_buffer_size {
            return Err(FieldError::Gpu(format!(
                "{bytes}-byte flood state exceeds this device's buffer limits"
            )));
        }
        let usage = wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC | wgpu::BufferUsages::COPY_DST;
        let bufs = [
            self.device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("jfa a"),
                contents: bytemuck::cast_slice(&state),
                usage,
            }),
            self.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("jfa b"),
                size: bytes,
                usage,
                mapped_at_creation: false,
            }),
        ];
        let layout = self.pipeline.get_bind_group_layout(0);
        let steps = jfa::steps(walls, plus_one);
        let groups: Vec<wgpu::BindGroup> = steps
            .iter()
            .enumerate()
            .map(|(i, &step)| {
                let params = Params { width: grid.pw as u32, height: grid.ph as u32, step, pad: 0 };
                let uniform = self.device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some("jfa params"),
                    contents: bytemuck::bytes_of(&params),
                    usage: wgpu::BufferUsages::UNIFORM,
                });
                let (src, dst) = (&bufs[i % 2], &bufs[(i + 1) % 2]);
                self.device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("jfa pass"),
                    layout: &layout,
                    entries: &[
                        wgpu::BindGroupEntry { binding: 0, resource: uniform.as_entire_binding() },
                        wgpu::BindGroupEntry { binding: 1, resource: src.as_entire_binding() },
                        wgpu::BindGroupEntry { binding: 2, resource: dst.as_entire_binding() },
                    ],
                })
            })
            .collect();
        let mut encoder =
            self.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("jfa") });
        for group in &groups {
            // One pass per step: the next step must see this one's writes.
            let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("jfa step"),
                timestamp_writes: None,
            });
            pass.set_pipeline(&self.pipeline);
            pass.set_bind_group(0, group, &[]);
            pass.dispatch_workgroups((grid.pw as u32).div_ceil(GROUP), (grid.ph as u32).div_ceil(GROUP), 1);
        }
        let started = Instant::now();
        self.queue.submit([encoder.finish()]);
        self.wait("flood")?;
        let ms = started.elapsed().as_secs_f64() * 1e3;
        let result = self.read_back(&bufs[steps.len() % 2], bytes)?;
        Ok((result, ms))
    }

    /// Signed JFA (or JFA+1) field computed on the GPU.
    pub fn jfa(&self, walls: &WallMap, plus_one: bool) -> Result<SignedField, FieldError> {
        let (state, _) = self.flood(walls, plus_one)?;
        Ok(jfa::field_from_state(walls, &state))
    }

    fn wait(&self, what: &str) -> Result<(), FieldError> {
        self.device
            .poll(wgpu::PollType::wait_indefinitely())
            .map(|_| ())
            .map_err(|e| FieldError::Gpu(format!("waiting for {what}: {e}")))
    }

    /// Copies a storage buffer into a mappable one and reads it.
    fn read_back(&self, buf: &wgpu::Buffer, bytes: u64) -> Result<JfaState, FieldError> {
        let staging = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("jfa read-back"),
            size: bytes,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let mut encoder =
            self.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("jfa copy") });
        encoder.copy_buffer_to_buffer(buf, 0, &staging, 0, bytes);
        self.queue.submit([encoder.finish()]);
        let (tx, rx) = std::sync::mpsc::channel();
        staging.slice(..).map_async(wgpu::MapMode::Read, move |r| {
            // The receiver lives until after the wait below; a failed send only means it is gone.
            let _ = tx.send(r);
        });
        self.wait("read-back")?;
        match rx.recv() {
            Ok(Ok(())) => {}
            Ok(Err(e)) => {
                return Err(FieldError::Gpu(format!("mapping the read-back buffer: {e}")));
            }
            Err(_) => return Err(FieldError::Gpu("read-back mapping never completed".into())),
        }
        let view = staging
            .slice(..)
            .get_mapped_range()
            .map_err(|e| FieldError::Gpu(format!("mapped range: {e}")))?;
        let state: JfaState = bytemuck::cast_slice::<u8, [u32; 2]>(&view).to_vec();
        drop(view);
        staging.unmap();
        Ok(state)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::testmaps;

    /// The GPU device, or `None` (with a message) when there is none and CI is not "true";
    /// under CI=true a missing adapter fails the test.
    fn device() -> Option<GpuJfa> {
        match GpuJfa::new(true) {
            Ok(gpu) => Some(gpu),
            Err(e) if std::env::var("CI").as_deref() != Ok("true") => {
                println!("skipping GPU JFA test: {e} (set CI=true to make this a failure)");
                None
            }
            Err(e) => panic!("CI=true but no GPU adapter: {e}"),
        }
    }

    #[test]
    fn gpu_jfa_equals_cpu_jfa_bit_for_bit() {
        let Some(gpu) = device() else { return };
        for (walls, plus_one) in [
            (testmaps::cave(200, 136, 4), false),
            (testmaps::cave(129, 67, 9), true),
            (testmaps::synthetic(96, 96), true),
            (testmaps::random_thin(64, 64, 2), false),
        ] {
            let cpu = jfa::flood(&walls, plus_one);
            let (gpu_state, ms) = gpu.flood(&walls, plus_one).unwrap_or_else(|e| panic!("GPU flood: {e}"));
            let differ = cpu.iter().zip(&gpu_state).filter(|(a, b)| a != b).count();
            assert_eq!(differ, 0, "{}: {differ} pixels differ ({ms:.2} ms)", gpu.adapter_name());
            assert_eq!(cpu.len(), gpu_state.len());
            assert!(jfa::field_from_state(&walls, &gpu_state) == jfa::jfa(&walls, plus_one));
        }
    }
}
