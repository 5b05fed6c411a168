//! Pass "overlay": the scene's overlay triangles (the editor's debug views: grid cells,
//! temperatures, field samples, velocities) in flat colours over the level, sprites and HUD and
//! under egui. A trivial shader, so a software adapter draws a view over the whole level in a
//! millisecond or two, where egui's shader takes several times as long for the same pixels.

use crate::render::fullscreen::{Load, target};
use crate::render::graph::{Pass, PassContext, Shared};
use crate::render::instanced::{ALPHA_OVER, GrowBuffer, InstancedDesc, InstancedPipeline};
use crate::render::passes::names;
use crate::render::scene::OverlayVertex;
use crate::render::settings::Needs;

const WGSL: &str = include_str!("../shaders/overlay.wgsl");

pub struct Overlay {
    pipeline: InstancedPipeline,
    buffer: GrowBuffer,
}

impl Overlay {
    pub fn new(device: &wgpu::Device, shared: &Shared) -> Overlay {
        let attributes = wgpu::vertex_attr_array![0 => Float32x2, 1 => Unorm8x4];
        Overlay {
            pipeline: InstancedPipeline::triangles(
                device,
                shared,
                &InstancedDesc {
                    label: "overlay",
                    wgsl: WGSL,
                    entries: ("vs_overlay", "fs_overlay"),
                    stride: std::mem::size_of::<OverlayVertex>() as u64,
                    attributes: &attributes,
                    targets: &[target(shared.output_format, Some(ALPHA_OVER))],
                },
            ),
            buffer: GrowBuffer::new("overlay"),
        }
    }
}

impl Pass for Overlay {
    fn name(&self) -> &'static str {
        "overlay"
    }

    fn reads(&self) -> &'static [&'static str] {
        &[names::OVERLAY]
    }

    fn writes(&self) -> &'static [&'static str] {
        &[names::OUTPUT]
    }

    fn active(&self, needs: &Needs) -> bool {
        needs.overlay
    }

    fn encode(&mut self, ctx: &mut PassContext<'_, '_>) {
        let vertices = ctx.scene.overlay;
        self.buffer.upload(&ctx.gpu.device, &ctx.gpu.queue, bytemuck::cast_slice(vertices));
        let count = (vertices.len() - vertices.len() % 3) as u32;
        let output = ctx.output.clone();
        self.pipeline.draw(ctx, &self.buffer, 0..count, &[&output], Load::Keep);
    }
}
