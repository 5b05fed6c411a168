//! Pass "composite": turns the blurred low-res phase buffers into fluid over the walls. The
//! bilinear sampler upscales; the brightness (density) colours the liquid; a one-pixel smoothstep
//! at the first threshold anti-aliases the surface and a second threshold switches from the
//! lighter surface band to the deep body tint. Hot liquid glows; gas is translucent; dynamic
//! solids are rock-textured.
//!
//! Source: GDC 2010 PixelJunk Shooter talk, Episode 2 "Fluid rendering" ("scale up with bi-linear
//! filter; use the resulting brightness to color the liquid") and "Water surface AA" ("use a
//! smooth step function; two thresholds used for water surface and for tinting").

use crate::render::fullscreen::{FullscreenPipeline, Load, params_buffer, target};
use crate::render::graph::{Pass, PassContext, Shared};
use crate::render::passes::names;
use crate::render::resources::COLOR_FORMAT;
use crate::render::scene::Phase;
use crate::render::settings::Needs;

const WGSL: &str = include_str!("../shaders/composite.wgsl");

pub struct Composite {
    pipeline: FullscreenPipeline,
    params: wgpu::Buffer,
    last_has: [f32; 4],
}

impl Composite {
    pub fn new(device: &wgpu::Device, shared: &Shared) -> Composite {
        Composite {
            pipeline: FullscreenPipeline::new(
                device,
                shared,
                "composite",
                WGSL,
                "fs_main",
                5,
                &[target(COLOR_FORMAT, None)],
            ),
            params: params_buffer(device, "composite params", &[0; 16]),
            last_has: [0.0; 4],
        }
    }
}

impl Pass for Composite {
    fn name(&self) -> &'static str {
        "composite"
    }

    fn reads(&self) -> &'static [&'static str] {
        &[names::COLOR, names::SOLID, names::LIQUID, names::LIQUID_AUX, names::GAS]
    }

    fn writes(&self) -> &'static [&'static str] {
        &[names::COLOR]
    }

    fn active(&self, needs: &Needs) -> bool {
        !needs.draft && needs.phases.iter().any(|&p| p)
    }

    fn encode(&mut self, ctx: &mut PassContext<'_, '_>) {
        // Buffers of absent phases hold stale pictures: the shader multiplies them by 0.
        let flag = |p: Phase| if ctx.needs.phase(p) { 1.0 } else { 0.0 };
        let has = [flag(Phase::Solid), flag(Phase::Liquid), flag(Phase::Gas), 0.0];
        if has != self.last_has {
            ctx.gpu.queue.write_buffer(&self.params, 0, bytemuck::bytes_of(&has));
            self.last_has = has;
        }
        let inputs = [
            ctx.res.current(names::COLOR),
            ctx.res.current(names::SOLID),
            ctx.res.current(names::LIQUID),
            ctx.res.current(names::LIQUID_AUX),
            ctx.res.current(names::GAS),
        ];
        let out = ctx.res.flip(names::COLOR);
        let refs: Vec<&wgpu::TextureView> = inputs.iter().collect();
        self.pipeline.draw(ctx, &self.params, &refs, &[&out], Load::Clear);
    }
}
