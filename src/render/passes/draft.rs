//! Pass "draft": the editor's quick look, in place of the fluid passes when the scene asks for
//! it ([`crate::render::FrameScene::draft`]). The walls are drawn flat from the wall bitmap and
//! each particle as a square of its material's colour, straight into the output: two passes
//! where the fluid look takes ten, which a software adapter draws at an editor's frame rate.
//! Sprites, HUD and egui then draw over it as they do over `present`.

use crate::render::fullscreen::{FullscreenPipeline, Load, params_buffer, target};
use crate::render::graph::{Pass, PassContext, Shared};
use crate::render::instanced::{ALPHA_OVER, GrowBuffer, InstancedDesc, InstancedPipeline};
use crate::render::passes::names;
use crate::render::passes::walls::WallMask;
use crate::render::sectors::{SectorArray, SplatInstance};
use crate::render::settings::Needs;

const WGSL: &str = include_str!("../shaders/draft.wgsl");

pub struct Draft {
    walls: FullscreenPipeline,
    params: wgpu::Buffer,
    mask: WallMask,
    particles: InstancedPipeline,
    array: SectorArray,
    buffer: GrowBuffer,
}

impl Draft {
    pub fn new(device: &wgpu::Device, shared: &Shared) -> Draft {
        let output = [target(shared.output_format, Some(ALPHA_OVER))];
        let particles = InstancedDesc {
            label: "draft particles",
            wgsl: WGSL,
            entries: ("vs_particle", "fs_particle"),
            stride: std::mem::size_of::<SplatInstance>() as u64,
            attributes: &SplatInstance::ATTRIBUTES,
            targets: &output,
        };
        Draft {
            walls: FullscreenPipeline::new(
                device,
                shared,
                "draft walls",
                WGSL,
                "fs_walls",
                1,
                &[target(shared.output_format, None)],
            ),
            params: params_buffer(device, "draft params", &[0; 16]),
            mask: WallMask::default(),
            particles: InstancedPipeline::new(device, shared, &particles),
            array: SectorArray::default(),
            buffer: GrowBuffer::new("draft particles"),
        }
    }
}

impl Pass for Draft {
    fn name(&self) -> &'static str {
        "draft"
    }

    fn reads(&self) -> &'static [&'static str] {
        &[names::WALL_MASK, names::PARTICLES]
    }

    fn writes(&self) -> &'static [&'static str] {
        &[names::OUTPUT]
    }

    fn active(&self, needs: &Needs) -> bool {
        needs.draft
    }

    fn encode(&mut self, ctx: &mut PassContext<'_, '_>) {
        self.mask.refresh(ctx);
        let Some(mask) = self.mask.view() else {
            return;
        };
        let output = ctx.output.clone();
        self.walls.draw(ctx, &self.params, &[&mask], &[&output], Load::Clear);
        self.array.build(&ctx.scene.particles, ctx.scene.palette);
        self.buffer.upload(&ctx.gpu.device, &ctx.gpu.queue, bytemuck::cast_slice(&self.array.instances));
        let count = self.array.instances.len() as u32;
        self.particles.draw(ctx, &self.buffer, 0..count, &[&output], Load::Keep);
    }
}
