//! Pass "egui": draws the app's tessellated egui output (menus, debug panels) over everything,
//! through `egui_wgpu::Renderer` with dithering off so screenshots are reproducible.
//!
//! Source: egui-wgpu 0.37 (`Renderer::update_texture`, `update_buffers`, `render` on a
//! `RenderPass<'static>` via `forget_lifetime`, `free_texture`); the UI sits above the PixelJunk
//! Shooter style fluid of GDC 2010 talk Episode 2 like the game's menus do.

use crate::render::fullscreen::{Load, begin};
use crate::render::graph::{Pass, PassContext, Shared};
use crate::render::passes::names;
use crate::render::settings::Needs;

pub struct EguiPass {
    renderer: egui_wgpu::Renderer,
}

impl EguiPass {
    pub fn new(device: &wgpu::Device, shared: &Shared) -> EguiPass {
        EguiPass {
            renderer: egui_wgpu::Renderer::new(
                device,
                shared.output_format,
                egui_wgpu::RendererOptions { dithering: false, ..Default::default() },
            ),
        }
    }
}

impl Pass for EguiPass {
    fn name(&self) -> &'static str {
        "egui"
    }

    fn reads(&self) -> &'static [&'static str] {
        &[names::EGUI_PRIMITIVES, names::OUTPUT]
    }

    fn writes(&self) -> &'static [&'static str] {
        &[names::OUTPUT]
    }

    fn active(&self, needs: &Needs) -> bool {
        needs.egui
    }

    fn encode(&mut self, ctx: &mut PassContext<'_, '_>) {
        let Some(layer) = ctx.scene.egui else {
            return;
        };
        let device = &ctx.gpu.device;
        let queue = &ctx.gpu.queue;
        // Deltas of one texture must apply in order; different textures are independent.
        for (id, deltas) in &layer.textures_delta.set {
            for delta in deltas {
                self.renderer.update_texture(device, queue, *id, delta);
            }
        }
        let screen = egui_wgpu::ScreenDescriptor {
            size_in_pixels: ctx.output_size,
            pixels_per_point: if layer.pixels_per_point > 0.0 { layer.pixels_per_point } else { 1.0 },
        };
        let callbacks = self.renderer.update_buffers(device, queue, ctx.encoder, layer.primitives, &screen);
        if !callbacks.is_empty() {
            // Paint-callback command buffers must run before the egui draw that uses them.
            queue.submit(callbacks);
        }
        {
            let mut pass = begin(ctx.encoder, "egui", &[ctx.output], Load::Keep).forget_lifetime();
            self.renderer.render(&mut pass, layer.primitives, &screen);
        }
        for id in &layer.textures_delta.free {
            self.renderer.free_texture(id);
        }
    }
}
