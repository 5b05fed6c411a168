//! Pass "present": copies the finished picture into the output target (window surface view or
//! the headless `Rgba8Unorm` texture); sprites, HUD and egui then draw on top of it there.
//!
//! Source: the talk's fluid passes all work on offscreen buffers (GDC 2010 PixelJunk Shooter,
//! Episode 2); this is the step from the last offscreen buffer to the screen. It decodes sRGB
//! when the output format encodes it (an `*Srgb` surface), so both kinds of target look the same.

use crate::render::fullscreen::{FullscreenPipeline, Load, params_buffer, target};
use crate::render::graph::{Pass, PassContext, Shared};
use crate::render::passes::names;
use crate::render::settings::Needs;

const WGSL: &str = include_str!("../shaders/present.wgsl");

pub struct Present {
    pipeline: FullscreenPipeline,
    params: wgpu::Buffer,
}

impl Present {
    pub fn new(device: &wgpu::Device, shared: &Shared) -> Present {
        Present {
            pipeline: FullscreenPipeline::new(
                device,
                shared,
                "present",
                WGSL,
                "fs_main",
                1,
                &[target(shared.output_format, None)],
            ),
            params: params_buffer(device, "present params", &[0; 16]),
        }
    }
}

impl Pass for Present {
    fn name(&self) -> &'static str {
        "present"
    }

    fn reads(&self) -> &'static [&'static str] {
        &[names::COLOR]
    }

    fn writes(&self) -> &'static [&'static str] {
        &[names::OUTPUT]
    }

    fn active(&self, needs: &Needs) -> bool {
        !needs.draft
    }

    fn encode(&mut self, ctx: &mut PassContext<'_, '_>) {
        let picture = ctx.res.current(names::COLOR);
        let output = ctx.output.clone();
        self.pipeline.draw(ctx, &self.params, &[&picture], &[&output], Load::Clear);
    }
}
