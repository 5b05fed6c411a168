//! Pass "refraction": builds a low-res offset field from water and magma particles (direction
//! and degree from each particle's fixed UV, plus a heat shimmer over hot liquid), feeds back
//! half of last frame's field, and displaces the picture behind the liquid by it. It runs before
//! the composite so the liquid's own surface stays crisp while what is seen through it bends.
//!
//! Source: GDC 2010 PixelJunk Shooter talk, Episode 2 "Refraction": "from water and from magma
//! heat; ping-pong between offscreen buffers (tex feedback processing); degree and direction
//! depends on particles fixed UV". Both the field and the picture are ping-pong pairs.

use crate::render::fullscreen::{FullscreenPipeline, Load, params_buffer, target};
use crate::render::graph::{Pass, PassContext, Shared};
use crate::render::passes::names;
use crate::render::resources::{COLOR_FORMAT, PARTICLE_FORMAT};
use crate::render::settings::Needs;

const WGSL: &str = include_str!("../shaders/refraction.wgsl");

/// Share of last frame's field kept (the feedback).
pub const FEEDBACK: f32 = 0.5;
/// Shimmer amplitude over fully hot liquid, relative to a full UV offset.
pub const HEAT_SHIMMER: f32 = 0.35;

pub struct Refraction {
    field: FullscreenPipeline,
    apply: FullscreenPipeline,
    params: wgpu::Buffer,
    last_px: f32,
}

impl Refraction {
    pub fn new(device: &wgpu::Device, shared: &Shared) -> Refraction {
        Refraction {
            field: FullscreenPipeline::new(
                device,
                shared,
                "refraction field",
                WGSL,
                "fs_field",
                3,
                &[target(PARTICLE_FORMAT, None)],
            ),
            apply: FullscreenPipeline::new(
                device,
                shared,
                "refraction apply",
                WGSL,
                "fs_apply",
                3,
                &[target(COLOR_FORMAT, None)],
            ),
            params: params_buffer(device, "refraction params", &[0; 16]),
            last_px: f32::NAN,
        }
    }
}

impl Pass for Refraction {
    fn name(&self) -> &'static str {
        "refraction"
    }

    fn reads(&self) -> &'static [&'static str] {
        &[names::COLOR, names::LIQUID, names::LIQUID_AUX, names::REFRACTION_FIELD]
    }

    fn writes(&self) -> &'static [&'static str] {
        &[names::COLOR, names::REFRACTION_FIELD]
    }

    fn active(&self, needs: &Needs) -> bool {
        needs.refraction
    }

    fn encode(&mut self, ctx: &mut PassContext<'_, '_>) {
        let px = ctx.settings.refraction_px;
        if px != self.last_px {
            let p = [px, FEEDBACK, HEAT_SHIMMER, 0.0];
            ctx.gpu.queue.write_buffer(&self.params, 0, bytemuck::bytes_of(&p));
            self.last_px = px;
        }
        let liquid = ctx.res.current(names::LIQUID);
        let aux = ctx.res.current(names::LIQUID_AUX);
        let prev_field = ctx.res.current(names::REFRACTION_FIELD);
        let field = ctx.res.flip(names::REFRACTION_FIELD);
        self.field.draw(ctx, &self.params, &[&liquid, &aux, &prev_field], &[&field], Load::Clear);
        let picture = ctx.res.current(names::COLOR);
        let out = ctx.res.flip(names::COLOR);
        self.apply.draw(ctx, &self.params, &[&picture, &field, &field], &[&out], Load::Clear);
    }
}
