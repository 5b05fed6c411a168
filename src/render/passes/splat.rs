//! Pass "splat": draws every particle from the single typed-sector vertex array into the
//! low-res offscreen buffer of its phase (solid, liquid, gas); the liquid also gets its aux
//! mosaic (fixed UV, heat, refraction strength).
//!
//! Source: GDC 2010 PixelJunk Shooter talk, Episode 2 "Fluid rendering": "render particles in a
//! vertex array", "each is rendered to a different offscreen buffer", "one vertex array can be
//! used for all three types", "render particles to a low-res offscreen buffer". Only phases
//! present in the frame are drawn; their buffers are not touched otherwise.

use crate::render::fullscreen::{Load, target};
use crate::render::graph::{Pass, PassContext, Shared};
use crate::render::instanced::{GrowBuffer, InstancedDesc, InstancedPipeline};
use crate::render::passes::names;
use crate::render::resources::PARTICLE_FORMAT;
use crate::render::scene::Phase;
use crate::render::sectors::{SectorArray, SplatInstance};
use crate::render::settings::Needs;

const WGSL: &str = include_str!("../shaders/splat.wgsl");

/// Premultiplied additive accumulation: colour * w and density w sum over particles.
const ADD: wgpu::BlendState = wgpu::BlendState {
    color: wgpu::BlendComponent {
        src_factor: wgpu::BlendFactor::One,
        dst_factor: wgpu::BlendFactor::One,
        operation: wgpu::BlendOperation::Add,
    },
    alpha: wgpu::BlendComponent {
        src_factor: wgpu::BlendFactor::One,
        dst_factor: wgpu::BlendFactor::One,
        operation: wgpu::BlendOperation::Add,
    },
};

const ATTRIBUTES: [wgpu::VertexAttribute; 4] = wgpu::vertex_attr_array![
    0 => Float32x2, 1 => Float32x2, 2 => Unorm8x4, 3 => Unorm8x4
];

pub struct Splat {
    liquid: InstancedPipeline,
    solid: InstancedPipeline,
    gas: InstancedPipeline,
    array: SectorArray,
    buffer: GrowBuffer,
}

impl Splat {
    pub fn new(device: &wgpu::Device, shared: &Shared) -> Splat {
        let stride = std::mem::size_of::<SplatInstance>() as u64;
        let one = [target(PARTICLE_FORMAT, Some(ADD))];
        let two = [target(PARTICLE_FORMAT, Some(ADD)), target(PARTICLE_FORMAT, None)];
        let make = |label, entries, targets: &[Option<wgpu::ColorTargetState>]| {
            InstancedPipeline::new(
                device,
                shared,
                &InstancedDesc { label, wgsl: WGSL, entries, stride, attributes: &ATTRIBUTES, targets },
            )
        };
        Splat {
            liquid: make("splat liquid", ("vs_main", "fs_liquid"), &two),
            solid: make("splat solid", ("vs_main", "fs_density"), &one),
            gas: make("splat gas", ("vs_gas", "fs_density"), &one),
            array: SectorArray::default(),
            buffer: GrowBuffer::new("particle sectors"),
        }
    }
}

impl Pass for Splat {
    fn name(&self) -> &'static str {
        "splat"
    }

    fn reads(&self) -> &'static [&'static str] {
        &[names::PARTICLES]
    }

    fn writes(&self) -> &'static [&'static str] {
        &[names::SOLID, names::LIQUID, names::LIQUID_AUX, names::GAS]
    }

    fn active(&self, needs: &Needs) -> bool {
        !needs.draft && needs.phases.iter().any(|&p| p)
    }

    fn encode(&mut self, ctx: &mut PassContext<'_, '_>) {
        self.array.build(&ctx.scene.particles, ctx.scene.palette);
        self.buffer.upload(&ctx.gpu.device, &ctx.gpu.queue, bytemuck::cast_slice(&self.array.instances));
        ctx.stats.sectors = self.array.sectors.len();
        for phase in Phase::ALL {
            if !ctx.needs.phase(phase) {
                continue;
            }
            let range = self.array.range(phase);
            match phase {
                Phase::Liquid => {
                    let density = ctx.res.flip(names::LIQUID);
                    let aux = ctx.res.flip(names::LIQUID_AUX);
                    self.liquid.draw(ctx, &self.buffer, range, &[&density, &aux], Load::Clear);
                }
                Phase::Solid => {
                    let density = ctx.res.flip(names::SOLID);
                    self.solid.draw(ctx, &self.buffer, range, &[&density], Load::Clear);
                }
                Phase::Gas => {
                    let density = ctx.res.flip(names::GAS);
                    self.gas.draw(ctx, &self.buffer, range, &[&density], Load::Clear);
                }
            }
        }
    }
}
