//! Pass "egui": draws the app's tessellated egui output (menus, debug panels) over everything,
//! through `egui_wgpu::Renderer` with dithering off so screenshots are reproducible.
//!
//! A layer may name a retained region (the editor's tool panel): its primitives are drawn into
//! a picture of their own only when they change, and copied into the output otherwise, so a
//! software adapter does not shade the same panel every frame. Where the output cannot be
//! copied into, everything is drawn every frame.
//!
//! Source: egui-wgpu 0.37 (`Renderer::update_texture`, `update_buffers`, `render` on a
//! `RenderPass<'static>` via `forget_lifetime`, `free_texture`); the UI sits above the PixelJunk
//! Shooter style fluid of GDC 2010 talk Episode 2 like the game's menus do.

use crate::render::fullscreen::{Load, begin};
use crate::render::graph::{Pass, PassContext, Shared};
use crate::render::passes::names;
use crate::render::retained::Retained;
use crate::render::scene::EguiLayer;
use crate::render::settings::Needs;

pub struct EguiPass {
    renderer: egui_wgpu::Renderer,
    /// Draws the retained region's primitives, with buffers of its own.
    region_renderer: egui_wgpu::Renderer,
    region: Retained,
}

fn egui_renderer(device: &wgpu::Device, shared: &Shared) -> egui_wgpu::Renderer {
    egui_wgpu::Renderer::new(
        device,
        shared.output_format,
        egui_wgpu::RendererOptions { dithering: false, ..Default::default() },
    )
}

impl EguiPass {
    pub fn new(device: &wgpu::Device, shared: &Shared) -> EguiPass {
        EguiPass {
            renderer: egui_renderer(device, shared),
            region_renderer: egui_renderer(device, shared),
            region: Retained::new("egui.retained"),
        }
    }

    /// Draws `primitives` with `renderer` onto `target`.
    fn draw(
        renderer: &mut egui_wgpu::Renderer,
        ctx: &mut PassContext<'_, '_>,
        primitives: &[egui::ClippedPrimitive],
        target: &wgpu::TextureView,
        load: Load,
        screen: &egui_wgpu::ScreenDescriptor,
    ) {
        let (device, queue) = (&ctx.gpu.device, &ctx.gpu.queue);
        let callbacks = renderer.update_buffers(device, queue, ctx.encoder, primitives, screen);
        if !callbacks.is_empty() {
            // Paint-callback command buffers must run before the egui draw that uses them.
            queue.submit(callbacks);
        }
        let mut pass = begin(ctx.encoder, "egui", &[target], load).forget_lifetime();
        renderer.render(&mut pass, primitives, screen);
    }

    /// The layer's primitives split into those inside its retained region, in pixels, and
    /// the rest; `None` when it has no region or the output cannot be copied into.
    fn split(
        layer: &EguiLayer<'_>,
        ctx: &PassContext<'_, '_>,
    ) -> Option<([u32; 4], Vec<egui::ClippedPrimitive>, Vec<egui::ClippedPrimitive>)> {
        let region = layer.retained?;
        if !Retained::can_copy(ctx) {
            return None;
        }
        let ppp = if layer.pixels_per_point > 0.0 { layer.pixels_per_point } else { 1.0 };
        let [w, h] = ctx.output_size;
        let px = |v: f32, most: u32| ((v * ppp).round().max(0.0) as u32).min(most);
        let rect = [px(region.min.x, w), px(region.min.y, h), px(region.max.x, w), px(region.max.y, h)];
        let (inside, rest) =
            layer.primitives.iter().cloned().partition(|p| region.contains_rect(p.clip_rect));
        Some((rect, inside, rest))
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
        // Deltas of one texture must apply in order; different textures are independent.
        for (id, deltas) in &layer.textures_delta.set {
            for delta in deltas {
                self.renderer.update_texture(&ctx.gpu.device, &ctx.gpu.queue, *id, delta);
                self.region_renderer.update_texture(&ctx.gpu.device, &ctx.gpu.queue, *id, delta);
            }
        }
        let screen = egui_wgpu::ScreenDescriptor {
            size_in_pixels: ctx.output_size,
            pixels_per_point: if layer.pixels_per_point > 0.0 { layer.pixels_per_point } else { 1.0 },
        };
        let output = ctx.output.clone();
        match Self::split(&layer, ctx) {
            Some((rect, inside, rest)) => {
                // A changed texture (a new glyph) can change the same meshes' picture.
                let key = Retained::key(&inside, ctx.stats.frames);
                let textures = !layer.textures_delta.set.is_empty();
                if let Some(picture) = self.region.stale(ctx, key, textures) {
                    Self::draw(&mut self.region_renderer, ctx, &inside, &picture, Load::Clear, &screen);
                    ctx.stats.retained_draws += 1;
                }
                self.region.copy(ctx, rect);
                Self::draw(&mut self.renderer, ctx, &rest, &output, Load::Keep, &screen);
            }
            None => Self::draw(&mut self.renderer, ctx, layer.primitives, &output, Load::Keep, &screen),
        }
        for id in &layer.textures_delta.free {
            self.renderer.free_texture(id);
            self.region_renderer.free_texture(id);
        }
    }
}
