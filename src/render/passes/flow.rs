//! Pass "flow": the flow pattern. Each particle's fixed random UV, splatted as RG into the aux
//! mosaic, becomes a lighter streak colour wherever RG is near (0.5, 0.5), so moving liquid shows
//! its flow.
//!
//! Source: GDC 2010 PixelJunk Shooter talk, Episode 2 "Depicting movement": "create a flow pattern
//! to show movement; each particle gets a fixed random UV value [0..1]; UV value converts to RG
//! value; use a different color where RG is 0.5f, 0.5f".

use crate::render::fullscreen::{FullscreenPipeline, Load, params_buffer, target};
use crate::render::graph::{Pass, PassContext, Shared};
use crate::render::passes::names;
use crate::render::resources::PARTICLE_FORMAT;
use crate::render::settings::Needs;

const WGSL: &str = include_str!("../shaders/flow.wgsl");

/// Spot radii in UV space and strength: about 10% of particles carry a visible streak.
pub const SPOT: [f32; 4] = [0.1, 0.2, 0.9, 0.0];

pub struct Flow {
    pipeline: FullscreenPipeline,
    params: wgpu::Buffer,
}

impl Flow {
    pub fn new(device: &wgpu::Device, shared: &Shared) -> Flow {
        Flow {
            pipeline: FullscreenPipeline::new(
                device,
                shared,
                "flow",
                WGSL,
                "fs_main",
                2,
                &[target(PARTICLE_FORMAT, None)],
            ),
            params: params_buffer(device, "flow params", bytemuck::bytes_of(&SPOT)),
        }
    }
}

impl Pass for Flow {
    fn name(&self) -> &'static str {
        "flow"
    }

    fn reads(&self) -> &'static [&'static str] {
        &[names::LIQUID, names::LIQUID_AUX]
    }

    fn writes(&self) -> &'static [&'static str] {
        &[names::LIQUID]
    }

    fn active(&self, needs: &Needs) -> bool {
        needs.flow
    }

    fn encode(&mut self, ctx: &mut PassContext<'_, '_>) {
        let liquid = ctx.res.current(names::LIQUID);
        let aux = ctx.res.current(names::LIQUID_AUX);
        let out = ctx.res.flip(names::LIQUID);
        self.pipeline.draw(ctx, &self.params, &[&liquid, &aux], &[&out], Load::Clear);
    }
}
