//! Pass "foam": white froth where the particle step reported sudden changes in liquid speed and
//! direction. Each event lives [`FOAM_LIFE`] seconds of game time, fading, so a one-tick event
//! does not flicker; foam is blended into the low-res liquid buffer in proportion to its
//! density, so it whitens liquid but never paints foam in the air.
//!
//! Source: GDC 2010 PixelJunk Shooter talk, Episode 2 "Water surface AA" slide: "SPU update job
//! detects sudden changes in liquid speed and direction, and notifies the PPU to add foam
//! effects".

use crate::render::fullscreen::{Load, target};
use crate::render::graph::{Pass, PassContext, Shared};
use crate::render::instanced::{GrowBuffer, InstancedDesc, InstancedPipeline};
use crate::render::passes::names;
use crate::render::resources::PARTICLE_FORMAT;
use crate::render::scene::FoamEvent;
use crate::render::settings::Needs;

const WGSL: &str = include_str!("../shaders/foam.wgsl");

/// Seconds a foam blob stays visible.
pub const FOAM_LIFE: f32 = 0.5;
/// Foam blobs kept at most (oldest dropped first).
pub const MAX_FOAM: usize = 4096;

/// rgb += foam * dst.a (the buffer holds colour premultiplied by density); density unchanged.
const FOAM_BLEND: wgpu::BlendState = wgpu::BlendState {
    color: wgpu::BlendComponent {
        src_factor: wgpu::BlendFactor::DstAlpha,
        dst_factor: wgpu::BlendFactor::One,
        operation: wgpu::BlendOperation::Add,
    },
    alpha: wgpu::BlendComponent {
        src_factor: wgpu::BlendFactor::Zero,
        dst_factor: wgpu::BlendFactor::One,
        operation: wgpu::BlendOperation::Add,
    },
};

#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
struct FoamInstance {
    pos: [f32; 2],
    /// (strength, fade).
    strength: [f32; 2],
}

#[derive(Clone, Copy, Debug)]
struct Blob {
    event: FoamEvent,
    born: f32,
}

pub struct Foam {
    pipeline: InstancedPipeline,
    buffer: GrowBuffer,
    blobs: Vec<Blob>,
    last_time: Option<f32>,
}

impl Foam {
    pub fn new(device: &wgpu::Device, shared: &Shared) -> Foam {
        let attributes = wgpu::vertex_attr_array![0 => Float32x2, 1 => Float32x2];
        Foam {
            pipeline: InstancedPipeline::new(
                device,
                shared,
                &InstancedDesc {
                    label: "foam",
                    wgsl: WGSL,
                    entries: ("vs_main", "fs_main"),
                    stride: std::mem::size_of::<FoamInstance>() as u64,
                    attributes: &attributes,
                    targets: &[target(PARTICLE_FORMAT, Some(FOAM_BLEND))],
                },
            ),
            buffer: GrowBuffer::new("foam blobs"),
            blobs: Vec::new(),
            last_time: None,
        }
    }

    /// Adds this frame's events (once per game time, so rendering a tick twice adds nothing),
    /// drops expired blobs, and returns the instances to draw.
    fn update(&mut self, events: &[FoamEvent], time: f32) -> Vec<FoamInstance> {
        // Time going backwards means a new scene or a replay jump: start over.
        if self.last_time.is_some_and(|t| time < t) {
            self.blobs.clear();
        }
        if self.last_time != Some(time) {
            self.blobs.extend(events.iter().map(|&event| Blob { event, born: time }));
            self.last_time = Some(time);
        }
        self.blobs.retain(|b| time - b.born < FOAM_LIFE);
        if self.blobs.len() > MAX_FOAM {
            let excess = self.blobs.len() - MAX_FOAM;
            self.blobs.drain(..excess);
        }
        self.blobs
            .iter()
            .map(|b| FoamInstance {
                pos: b.event.pos,
                strength: [b.event.strength.clamp(0.0, 1.0), 1.0 - (time - b.born) / FOAM_LIFE],
            })
            .collect()
    }
}

impl Pass for Foam {
    fn name(&self) -> &'static str {
        "foam"
    }

    fn reads(&self) -> &'static [&'static str] {
        &[names::FOAM_EVENTS, names::LIQUID]
    }

    fn writes(&self) -> &'static [&'static str] {
        &[names::LIQUID]
    }

    fn active(&self, needs: &Needs) -> bool {
        // Blobs from earlier ticks keep the pass alive until they fade.
        needs.foam && (needs.foam_events || !self.blobs.is_empty())
    }

    fn encode(&mut self, ctx: &mut PassContext<'_, '_>) {
        let instances = self.update(ctx.scene.foam, ctx.scene.time);
        self.buffer.upload(&ctx.gpu.device, &ctx.gpu.queue, bytemuck::cast_slice(&instances));
        // In place: blending onto the current liquid picture.
        let liquid = ctx.res.current(names::LIQUID);
        self.pipeline.draw(ctx, &self.buffer, 0..instances.len() as u32, &[&liquid], Load::Keep);
    }
}
