//! The egui layer of the window: the shell's screens (title, level select, settings, pause, end
//! of level) drawn from its plain `ShellView`, and a replay's status line. egui runs once per
//! frame; its shapes are tessellated here and drawn by the render graph's egui pass.

use crate::front::{Screen, ShellView};
use crate::render::EguiLayer;

/// Controls as the pause menu lists them (gamepad, default keyboard).
const CONTROLS: [(&str, &str, &str); 7] = [
    ("fly", "left stick", "WASD / arrows"),
    ("aim", "right stick", "IJKL"),
    ("fire", "A / right bumper", "Space"),
    ("laser", "right trigger / B", "E"),
    ("grab", "X / left bumper", "Q"),
    ("pause", "Start", "Escape"),
    ("restart", "Select", "R"),
];

/// The window height, px, at which the overlay is drawn at one pixel per point; taller windows
/// (and HiDPI screens) draw it larger.
const BASE_HEIGHT: f32 = 720.0;

/// Points: wide enough for a level-select line on one row.
const MIN_WIDTH: f32 = 620.0;

const FOCUS: egui::Color32 = egui::Color32::from_rgb(255, 200, 80);

#[derive(Default)]
pub struct Overlay {
    ctx: egui::Context,
    primitives: Vec<egui::ClippedPrimitive>,
    /// Texture uploads not yet drawn: egui must see every delta exactly once, in order.
    textures: egui::TexturesDelta,
    pixels_per_point: f32,
}

/// Pixels per point for a `height` px window on a screen of `scale_factor`.
pub fn pixels_per_point(height: u32, scale_factor: f32) -> f32 {
    let scale = if scale_factor.is_finite() && scale_factor > 0.0 { scale_factor } else { 1.0 };
    scale.max(height as f32 / BASE_HEIGHT)
}

impl Overlay {
    /// Lays out this frame's overlay for a target of `size` pixels: the shell's screen (none
    /// while playing), and `status`, a line along the top (a replay's position and controls).
    pub fn update(&mut self, shell: Option<&ShellView>, status: Option<&str>, size: [u32; 2], ppp: f32) {
        let points = egui::vec2(size[0] as f32, size[1] as f32) / ppp;
        let mut input = egui::RawInput {
            screen_rect: Some(egui::Rect::from_min_size(egui::Pos2::ZERO, points)),
            ..Default::default()
        };
        input.viewports.entry(egui::ViewportId::ROOT).or_default().native_pixels_per_point = Some(ppp);
        self.run(input, |ui| {
            if let Some(view) = shell.filter(|v| v.screen != Screen::Playing) {
                screen_window(ui.ctx(), view);
            }
            if let Some(line) = status {
                egui::Window::new("status")
                    .anchor(egui::Align2::LEFT_TOP, egui::vec2(8.0, 8.0))
                    .title_bar(false)
                    .resizable(false)
                    .show(ui.ctx(), |ui| ui.label(line));
            }
        });
    }

    /// Runs `ui` on `input` (the editor's, from the window's events) and tessellates what it
    /// drew; what egui asks of the platform (cursor, clipboard) is returned.
    pub fn run(&mut self, input: egui::RawInput, ui: impl FnMut(&mut egui::Ui)) -> egui::PlatformOutput {
        let mut out = self.ctx.run_ui(input, ui);
        self.textures.append(std::mem::take(&mut out.textures_delta));
        self.pixels_per_point = out.pixels_per_point;
        self.primitives = self.ctx.tessellate(out.shapes, out.pixels_per_point);
        out.platform_output
    }

    pub fn context(&self) -> &egui::Context {
        &self.ctx
    }

    /// The layer for the renderer, or `None` when there is nothing to draw or upload.
    pub fn layer(&self) -> Option<EguiLayer<'_>> {
        let empty =
            self.primitives.is_empty() && self.textures.set.is_empty() && self.textures.free.is_empty();
        (!empty).then_some(EguiLayer {
            primitives: &self.primitives,
            textures_delta: &self.textures,
            pixels_per_point: self.pixels_per_point,
            retained: None,
        })
    }

    /// Call after the frame was rendered: its texture deltas have been applied.
    pub fn rendered(&mut self) {
        self.textures.clear();
    }
}

/// One screen: its title, lines, items (the focused one marked) and the last notice, in a
/// window in the middle.
fn screen_window(ctx: &egui::Context, view: &ShellView) {
    egui::Window::new("shell")
        .title_bar(false)
        .anchor(egui::Align2::CENTER_CENTER, egui::Vec2::ZERO)
        .min_width(MIN_WIDTH)
        .resizable(false)
        .show(ctx, |ui| {
            ui.vertical_centered(|ui| ui.label(egui::RichText::new(&view.title).size(32.0).strong()));
            for line in &view.lines {
                ui.label(line);
            }
            ui.separator();
            for (i, (label, enabled)) in view.items.iter().enumerate() {
                let focused = i == view.focus;
                let marker = if focused { ">  " } else { "    " };
                let mut text = egui::RichText::new(format!("{marker}{label}")).size(18.0);
                if focused {
                    text = text.color(FOCUS).strong();
                } else if !enabled {
                    text = text.weak();
                }
                ui.label(text);
            }
            if view.screen == Screen::Paused {
                ui.separator();
                controls(ui);
            }
            if let Some(notice) = &view.notice {
                ui.separator();
                ui.label(egui::RichText::new(notice).italics());
            }
        });
}

fn controls(ui: &mut egui::Ui) {
    egui::Grid::new("controls").striped(true).show(ui, |ui| {
        for (action, pad, keys) in CONTROLS {
            ui.label(action);
            ui.label(pad);
            ui.label(keys);
            ui.end_row();
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    fn vertices(layer: &EguiLayer<'_>) -> usize {
        layer
            .primitives
            .iter()
            .map(|p| match &p.primitive {
                egui::epaint::Primitive::Mesh(m) => m.vertices.len(),
                egui::epaint::Primitive::Callback(_) => 0,
            })
            .sum()
    }

    fn view(screen: Screen) -> ShellView {
        ShellView {
            screen,
            title: "Paused".into(),
            lines: vec!["Water cave".into()],
            items: vec![("Resume".into(), true), ("Quit".into(), true)],
            focus: 0,
            notice: None,
        }
    }

    #[test]
    fn a_menu_draws_except_while_playing() {
        let mut overlay = Overlay::default();
        overlay.update(Some(&view(Screen::Playing)), None, [640, 360], 1.0);
        assert!(overlay.primitives.is_empty(), "nothing to draw while playing");
        overlay.rendered();
        // egui lays a new window out invisibly on its first frame.
        overlay.update(Some(&view(Screen::Paused)), None, [640, 360], 1.0);
        overlay.update(Some(&view(Screen::Paused)), None, [640, 360], 1.0);
        let layer = overlay.layer().expect("paused: the menu is drawn");
        assert!(vertices(&layer) > 100, "the pause menu has only {} vertices", vertices(&layer));
        assert!(!layer.textures_delta.set.is_empty(), "the font atlas is uploaded with the first menu");
        overlay.rendered();
        overlay.update(Some(&view(Screen::Playing)), None, [640, 360], 1.0);
        assert!(overlay.layer().is_none(), "playing and uploaded: no layer");
    }

    #[test]
    fn the_overlay_scales_with_the_window_and_the_screen() {
        assert_eq!(pixels_per_point(720, 1.0), 1.0);
        assert_eq!(pixels_per_point(1440, 1.0), 2.0);
        assert_eq!(pixels_per_point(720, 2.0), 2.0, "HiDPI");
        assert_eq!(pixels_per_point(360, f32::NAN), 1.0);
        let mut overlay = Overlay::default();
        for _ in 0..2 {
            overlay.update(Some(&view(Screen::Paused)), None, [1280, 1440], 2.0);
        }
        assert_eq!(overlay.layer().unwrap().pixels_per_point, 2.0);
        overlay.rendered();
    }
}
