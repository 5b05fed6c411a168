//! The window in editor mode: winit events go to egui (`egui_winit`), the editor's panels run
//! on them, and the level drawn is the session's flow as it stands, under the panels.

use std::time::Instant;

use winit::window::Window;

use super::overlay::Overlay;
use super::scene::SceneBuilder;
use crate::editor::{Quit, Session, Viewport, canvas, debug, editor_ui};
use crate::render::{EguiLayer, FrameScene, ParticleSlices, Renderer};

pub struct Editing {
    pub session: Session,
    /// Made with the window (it needs the display).
    pub egui: Option<egui_winit::State>,
    /// The session's flow generation last drawn: a new flow re-sends its walls.
    drawn_generation: u64,
}

impl Editing {
    pub fn new(session: Session) -> Editing {
        Editing { session, egui: None, drawn_generation: u64::MAX }
    }

    pub fn window_opened(&mut self, overlay: &Overlay, window: &Window) {
        let ctx = overlay.context().clone();
        let ppp = Some(window.scale_factor() as f32);
        self.egui = Some(egui_winit::State::new(ctx, egui::ViewportId::ROOT, window, ppp, None, None));
    }

    /// Runs the flow for `seconds` of real time and writes the autosave when it is due.
    pub fn advance(&mut self, seconds: f32) {
        self.session.advance(seconds);
        self.session.autosave(Instant::now());
    }

    /// The window asked to close: whether it may.
    pub fn close_requested(&mut self) -> bool {
        self.session.request_quit();
        self.session.quit == Quit::Yes
    }

    pub fn wants_exit(&self) -> bool {
        self.session.quit == Quit::Yes
    }

    /// Lays out the panels on this frame's input and renders the level with them.
    pub fn draw(
        &mut self,
        window: &Window,
        renderer: &mut Renderer,
        overlay: &mut Overlay,
        scene: &mut SceneBuilder,
        target: &wgpu::TextureView,
        size: [u32; 2],
    ) {
        let Some(egui) = self.egui.as_mut() else { return };
        let input = egui.take_egui_input(window);
        let frame = EditorFrame { size, ppp: window.scale_factor() as f32 };
        let output = frame.draw(&mut self.session, input, overlay, scene, &mut self.drawn_generation, |f| {
            renderer.render(f, target)
        });
        egui.handle_platform_output(window, output);
    }
}

/// One frame of the editor: a window of `size` px at `ppp` pixels per point.
pub struct EditorFrame {
    pub size: [u32; 2],
    pub ppp: f32,
}

impl EditorFrame {
    /// Where the level lies in the window.
    pub fn viewport(&self, session: &Session) -> Viewport {
        let map = session.level().size;
        let camera = canvas::camera([map.0, map.1], self.size, self.ppp, session.focus, session.zoom);
        let points = egui::vec2(self.size[0] as f32, self.size[1] as f32) / self.ppp;
        Viewport { camera, screen: egui::Rect::from_min_size(egui::Pos2::ZERO, points) }
    }

    /// Runs the panels on `input`, then hands the frame (the session's flow under the panels)
    /// to `render`; `drawn` is the flow generation whose walls were sent last.
    pub fn draw(
        &self,
        session: &mut Session,
        input: egui::RawInput,
        overlay: &mut Overlay,
        scene: &mut SceneBuilder,
        drawn: &mut u64,
        render: impl FnOnce(&FrameScene<'_>),
    ) -> egui::PlatformOutput {
        let vp = self.viewport(session);
        let output = overlay.run(input, |ui| editor_ui(ui, session, &vp));
        if session.generation() != *drawn {
            *drawn = session.generation();
            scene.walls_dirty();
        }
        let (particles, view, draft) = (session.layers().particles, session.view, !session.full_render);
        if let Some(game) = session.game() {
            let quads = debug::overlay(game, view, &vp, self.ppp);
            let mut frame = scene.build(game, 1.0);
            frame.camera = vp.camera;
            frame.hud.visible = false;
            frame.draft = draft;
            frame.overlay = &quads;
            if !particles {
                frame.particles = ParticleSlices::default();
            }
            let panel = canvas::panel_rect(vp.screen);
            frame.egui = overlay.layer().map(|layer| EguiLayer { retained: Some(panel), ..layer });
            render(&frame);
            overlay.rendered();
        }
        output
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::MaterialTable;

    /// Whether the frame the editor hands the renderer asks for the draft look.
    fn drafted(session: &mut Session) -> bool {
        let frame = EditorFrame { size: [640, 360], ppp: 1.0 };
        let (mut overlay, mut scene, mut drawn) = (Overlay::default(), SceneBuilder::default(), u64::MAX);
        let mut draft = None;
        frame.draw(session, egui::RawInput::default(), &mut overlay, &mut scene, &mut drawn, |f| {
            draft = Some(f.draft)
        });
        draft.expect("the level is drawn")
    }

    #[test]
    fn the_level_is_drawn_as_a_draft_until_the_fluid_look_is_asked_for() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("levels/01_water_cave.ron");
        let materials = MaterialTable::shipped().expect("the shipped materials load");
        let mut session = Session::open(&path, materials).expect("level 1 opens");
        assert!(drafted(&mut session));
        session.full_render = true;
        assert!(!drafted(&mut session));
    }
}
