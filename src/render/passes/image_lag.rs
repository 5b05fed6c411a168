//! Pass "image_lag": the low-res liquid buffer is not fully cleared each frame; last frame's
//! picture, decayed, survives wherever it is denser than the new splat.
//!
//! Source: GDC 2010 PixelJunk Shooter talk, Episode 2 "Cohesiveness": "free falling liquid causes
//! particle distances to increase; liquid mass loses cohesiveness ... Solution: don't fully clear
//! the buffer. Image lag effect maintains cohesiveness, even in motion." The history is a
//! ping-pong pair so the pass reads last frame's picture while writing this frame's.

use crate::render::fullscreen::{FullscreenPipeline, Load, params_buffer, target};
use crate::render::graph::{Pass, PassContext, Shared};
use crate::render::passes::names;
use crate::render::resources::PARTICLE_FORMAT;
use crate::render::settings::Needs;

const WGSL: &str = include_str!("../shaders/image_lag.wgsl");

pub struct ImageLag {
    pipeline: FullscreenPipeline,
    params: wgpu::Buffer,
}

impl ImageLag {
    pub fn new(device: &wgpu::Device, shared: &Shared) -> ImageLag {
        ImageLag {
            pipeline: FullscreenPipeline::new(
                device,
                shared,
                "image_lag",
                WGSL,
                "fs_main",
                2,
                &[target(PARTICLE_FORMAT, None), target(PARTICLE_FORMAT, None)],
            ),
            params: params_buffer(device, "image_lag params", &[0; 16]),
        }
    }
}

impl Pass for ImageLag {
    fn name(&self) -> &'static str {
        "image_lag"
    }

    fn reads(&self) -> &'static [&'static str] {
        &[names::LIQUID, names::LAG_HISTORY]
    }

    fn writes(&self) -> &'static [&'static str] {
        &[names::LIQUID, names::LAG_HISTORY]
    }

    fn active(&self, needs: &Needs) -> bool {
        needs.image_lag
    }

    fn encode(&mut self, ctx: &mut PassContext<'_, '_>) {
        let current = ctx.res.current(names::LIQUID);
        let history = ctx.res.current(names::LAG_HISTORY);
        let out = ctx.res.flip(names::LIQUID);
        let next_history = ctx.res.flip(names::LAG_HISTORY);
        self.pipeline.draw(ctx, &self.params, &[&current, &history], &[&out, &next_history], Load::Clear);
    }
}
