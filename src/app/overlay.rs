//! The egui layer of the window: a pause panel with the controls. egui runs once per frame;
//! its shapes are tessellated here and drawn by the render graph's egui pass.

use crate::render::EguiLayer;

/// Controls as the pause panel lists them (gamepad, keyboard).
const CONTROLS: [(&str, &str, &str); 5] = [
    ("fly", "left stick", "WASD / arrows"),
    ("aim", "right stick", "IJKL"),
    ("fire", "A / right bumper", "Space"),
    ("laser", "right trigger / B", "E"),
    ("pause", "Start", "Escape"),
];

#[derive(Default)]
pub struct Overlay {
    ctx: egui::Context,
    primitives: Vec<egui::ClippedPrimitive>,
    /// Texture uploads not yet drawn: egui must see every delta exactly once, in order.
    textures: egui::TexturesDelta,
    pixels_per_point: f32,
}

impl Overlay {
    /// Lays out this frame's overlay for a target of `size` pixels; `status` is a line shown
    /// along the top (the replay's position and controls).
    pub fn update(&mut self, paused: bool, level_name: &str, size: [u32; 2], status: Option<&str>) {
        let input = egui::RawInput {
            screen_rect: Some(egui::Rect::from_min_size(
                egui::Pos2::ZERO,
                egui::vec2(size[0] as f32, size[1] as f32),
            )),
            ..Default::default()
        };
        let mut out = self.ctx.run_ui(input, |ui| {
            if paused {
                pause_panel(ui.ctx(), level_name, size[1] as f32);
            }
            if let Some(line) = status {
                egui::Window::new("status")
                    .anchor(egui::Align2::LEFT_TOP, egui::vec2(8.0, 8.0))
                    .title_bar(false)
                    .resizable(false)
                    .show(ui.ctx(), |ui| ui.label(line));
            }
        });
        self.textures.append(std::mem::take(&mut out.textures_delta));
        self.pixels_per_point = out.pixels_per_point;
        self.primitives = self.ctx.tessellate(out.shapes, out.pixels_per_point);
    }

    /// The layer for the renderer, or `None` when there is nothing to draw or upload.
    pub fn layer(&self) -> Option<EguiLayer<'_>> {
        let empty =
            self.primitives.is_empty() && self.textures.set.is_empty() && self.textures.free.is_empty();
        (!empty).then_some(EguiLayer {
            primitives: &self.primitives,
            textures_delta: &self.textures,
            pixels_per_point: self.pixels_per_point,
        })
    }

    /// Call after the frame was rendered: its texture deltas have been applied.
    pub fn rendered(&mut self) {
        self.textures.clear();
    }
}

/// The panel sits below the HUD's big "PAUSED" label in the middle of the screen.
fn pause_panel(ctx: &egui::Context, level_name: &str, height: f32) {
    egui::Window::new("Controls")
        .anchor(egui::Align2::CENTER_TOP, egui::vec2(0.0, height * 0.5 + 40.0))
        .collapsible(false)
        .resizable(false)
        .show(ctx, |ui| {
            ui.label(level_name);
            ui.separator();
            egui::Grid::new("controls").striped(true).show(ui, |ui| {
                for (action, pad, keys) in CONTROLS {
                    ui.label(action);
                    ui.label(pad);
                    ui.label(keys);
                    ui.end_row();
                }
            });
            ui.separator();
            ui.label("Escape or Start resumes; closing the window quits.");
        });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_pause_panel_draws_only_while_paused() {
        let mut overlay = Overlay::default();
        overlay.update(false, "Water cave", [640, 360], None);
        assert!(overlay.primitives.is_empty(), "nothing to draw while playing");
        overlay.rendered();
        // egui lays a new window out invisibly on its first frame.
        overlay.update(true, "Water cave", [640, 360], None);
        overlay.update(true, "Water cave", [640, 360], None);
        let layer = overlay.layer().expect("paused: the panel is drawn");
        let vertices: usize = layer
            .primitives
            .iter()
            .map(|p| match &p.primitive {
                egui::epaint::Primitive::Mesh(m) => m.vertices.len(),
                egui::epaint::Primitive::Callback(_) => 0,
            })
            .sum();
        assert!(vertices > 100, "the pause panel has only {vertices} vertices");
        assert!(!layer.textures_delta.set.is_empty(), "the font atlas is uploaded with the first panel");
        overlay.rendered();
        overlay.update(false, "Water cave", [640, 360], None);
        assert!(overlay.layer().is_none(), "unpaused and uploaded: no layer");
    }
}
