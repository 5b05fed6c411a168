//! Passes "blur_solid", "blur_liquid", "blur_gas": separable Gaussian blur of one phase's
//! low-res buffer (horizontal into a scratch texture, vertical back). The bilinear upscale to
//! full resolution happens when the composite pass samples the blurred buffer.
//!
//! Source: GDC 2010 PixelJunk Shooter talk, Episode 2 "Fluid rendering": "render particles to a
//! low-res offscreen buffer; blur the offscreen buffer; scale up with bi-linear filter". Each
//! phase is its own pass so a level without gas runs no gas blur.

use crate::render::fullscreen::{FullscreenPipeline, Load, params_buffer, target};
use crate::render::graph::{Pass, PassContext, Shared};
use crate::render::passes::names;
use crate::render::resources::PARTICLE_FORMAT;
use crate::render::scene::Phase;
use crate::render::settings::Needs;

const WGSL: &str = include_str!("../shaders/blur.wgsl");

/// Mirrors `Params` in blur.wgsl.
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct BlurParams {
    dir: [f32; 2],
    sigma: f32,
    pad: f32,
}

pub struct Blur {
    phase: Phase,
    pipeline: FullscreenPipeline,
    horizontal: wgpu::Buffer,
    vertical: wgpu::Buffer,
    last_sigma: f32,
}

impl Blur {
    pub fn new(device: &wgpu::Device, shared: &Shared, phase: Phase) -> Blur {
        let params = |dir| {
            let p = BlurParams { dir, sigma: 1.0, pad: 0.0 };
            params_buffer(device, "blur params", bytemuck::bytes_of(&p))
        };
        Blur {
            phase,
            pipeline: FullscreenPipeline::new(
                device,
                shared,
                "blur",
                WGSL,
                "fs_main",
                1,
                &[target(PARTICLE_FORMAT, None)],
            ),
            horizontal: params([1.0, 0.0]),
            vertical: params([0.0, 1.0]),
            last_sigma: f32::NAN,
        }
    }

    fn texture(&self) -> &'static str {
        match self.phase {
            Phase::Solid => names::SOLID,
            Phase::Liquid => names::LIQUID,
            Phase::Gas => names::GAS,
        }
    }

    /// Gas spreads into soft wisps; solids keep crisper outlines than liquid.
    fn sigma(&self, base: f32) -> f32 {
        match self.phase {
            Phase::Solid => base * 0.7,
            Phase::Liquid => base,
            Phase::Gas => base * 2.0,
        }
    }
}

impl Pass for Blur {
    fn name(&self) -> &'static str {
        match self.phase {
            Phase::Solid => "blur_solid",
            Phase::Liquid => "blur_liquid",
            Phase::Gas => "blur_gas",
        }
    }

    fn reads(&self) -> &'static [&'static str] {
        match self.phase {
            Phase::Solid => &[names::SOLID],
            Phase::Liquid => &[names::LIQUID],
            Phase::Gas => &[names::GAS],
        }
    }

    fn writes(&self) -> &'static [&'static str] {
        match self.phase {
            Phase::Solid => &[names::SOLID, names::BLUR_TMP],
            Phase::Liquid => &[names::LIQUID, names::BLUR_TMP],
            Phase::Gas => &[names::GAS, names::BLUR_TMP],
        }
    }

    fn active(&self, needs: &Needs) -> bool {
        !needs.draft && needs.phase(self.phase)
    }

    fn encode(&mut self, ctx: &mut PassContext<'_, '_>) {
        let sigma = self.sigma(ctx.settings.blur_sigma);
        if sigma != self.last_sigma {
            for (buffer, dir) in [(&self.horizontal, [1.0, 0.0]), (&self.vertical, [0.0, 1.0])] {
                let p = BlurParams { dir, sigma, pad: 0.0 };
                ctx.gpu.queue.write_buffer(buffer, 0, bytemuck::bytes_of(&p));
            }
            self.last_sigma = sigma;
        }
        let name = self.texture();
        let src = ctx.res.current(name);
        let tmp = ctx.res.flip(names::BLUR_TMP);
        self.pipeline.draw(ctx, &self.horizontal, &[&src], &[&tmp], Load::Clear);
        let out = ctx.res.flip(name);
        self.pipeline.draw(ctx, &self.vertical, &[&tmp], &[&out], Load::Clear);
    }
}
