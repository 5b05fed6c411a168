//! `bench render`'s editor rows: the editor's frame on the busiest shipped level with the flow
//! simulation running, drawn as the window draws it (one flow tick, the panels, tessellation,
//! the render graph on the headless adapter), once per debug view in the draft look and once in
//! the fluid look; and each view's own cost (its shapes and their tessellation) apart.

use std::path::Path;
use std::time::Instant;

use serde::Serialize;

use super::editing::EditorFrame;
use super::overlay::Overlay;
use super::scene::SceneBuilder;
use crate::editor::{DebugView, Session, debug};
use crate::game::{Game, TICK_DT};
use crate::input::InputFrame;
use crate::level::Level;
use crate::render::Renderer;
use crate::render::bench::stats;
use crate::sim::MaterialTable;

/// The window the editor is timed in.
pub const SIZE: [u32; 2] = [1280, 720];
/// Flow ticks run before timing, so the vents and pools have made their fluid.
pub const WARM_TICKS: u64 = 600;

#[derive(Clone, Debug, Serialize)]
pub struct EditorBenchRow {
    pub level: String,
    pub particles: usize,
    pub view: &'static str,
    /// "draft" or "fluid" ([`Session::full_render`]).
    pub look: &'static str,
    pub frames: u32,
    /// The whole frame: a flow tick, the panels, tessellation and the render graph.
    pub frame_ms_median: f64,
    pub frame_ms_max: f64,
    /// The frame before the render graph: the flow tick, the panels and their tessellation,
    /// the scene handed to the renderer.
    pub cpu_ms_median: f64,
    /// The view's overlay, shapes and their tessellation alone.
    pub view_ms_median: f64,
    /// The adapter's time for the overlay pass (the view's cells, dots and lines) and for egui
    /// (the panel, copied while it stays the same, the markers and the view's rings).
    pub overlay_pass_ms_median: f64,
    pub egui_pass_ms_median: f64,
    pub adapter: String,
}

/// Of `levels`, the one with the most particles after `WARM_TICKS`.
pub fn busiest(
    levels: &[std::path::PathBuf],
    materials: &MaterialTable,
) -> Result<std::path::PathBuf, String> {
    let mut best: Option<(usize, std::path::PathBuf)> = None;
    for path in levels {
        let level = Level::load(path, materials).map_err(|e| e.to_string())?;
        let mut game = Game::new(&level, materials.clone());
        (0..WARM_TICKS).for_each(|_| game.step(InputFrame::default()));
        let n = game.particles().len();
        if best.as_ref().is_none_or(|(b, _)| n > *b) {
            best = Some((n, path.clone()));
        }
    }
    best.map(|(_, p)| p).ok_or_else(|| "no levels to time".to_string())
}

/// The looks and views timed: every debug view over the draft, and the fluid look alone.
fn cases() -> impl Iterator<Item = (DebugView, bool)> {
    DebugView::ALL.into_iter().map(|v| (v, false)).chain([(DebugView::Off, true)])
}

/// `frames` timed frames of the editor on `level` for every case of [`cases`].
pub fn run(level: &Path, materials: &MaterialTable, frames: u32) -> Result<Vec<EditorBenchRow>, String> {
    let mut renderer = Renderer::new_headless(SIZE).map_err(|e| e.to_string())?;
    let target = renderer.headless_view().map_err(|e| e.to_string())?;
    let adapter = format!("{} ({})", renderer.gpu().adapter_name, renderer.gpu().backend);
    let mut session = Session::open(level, materials.clone())?;
    (0..WARM_TICKS).for_each(|_| session.step());
    session.play();
    let frame = EditorFrame { size: SIZE, ppp: 1.0 };
    let (mut overlay, mut scene, mut drawn) = (Overlay::default(), SceneBuilder::default(), u64::MAX);
    let mut rows = Vec::new();
    for (view, full) in cases() {
        session.view = view;
        session.full_render = full;
        let (mut frame_ms, mut cpu_ms, mut view_ms) = (Vec::new(), Vec::new(), Vec::new());
        let (mut overlay_ms, mut egui_ms) = (Vec::new(), Vec::new());
        for k in 0..=frames {
            let input = raw_input(&frame);
            let start = Instant::now();
            let (mut cpu, mut passes) = (0.0, Vec::new());
            session.advance(TICK_DT);
            frame.draw(&mut session, input, &mut overlay, &mut scene, &mut drawn, |f| {
                cpu = start.elapsed().as_secs_f64() * 1e3;
                // Timed: waits for the adapter, so the frame's time includes the drawing.
                passes = renderer.render_timed(f, &target).map_or(Vec::new(), |t| t.passes);
            });
            // The first frame of each view lays egui out and uploads its fonts: not timed.
            if k > 0 {
                frame_ms.push(start.elapsed().as_secs_f64() * 1e3);
                cpu_ms.push(cpu);
                view_ms.push(view_alone(&mut session, &frame, &overlay));
                let pass = |name| passes.iter().find(|(n, _)| *n == name).map_or(0.0, |(_, ms)| *ms);
                overlay_ms.push(pass("overlay"));
                egui_ms.push(pass("egui"));
            }
        }
        let particles = session.game().map_or(0, |g| g.particles().len());
        rows.push(EditorBenchRow {
            level: session.level().name.clone(),
            particles,
            view: view.label(),
            look: if full { "fluid" } else { "draft" },
            frames,
            frame_ms_median: stats(&frame_ms).0,
            frame_ms_max: stats(&frame_ms).2,
            cpu_ms_median: stats(&cpu_ms).0,
            view_ms_median: stats(&view_ms).0,
            overlay_pass_ms_median: stats(&overlay_ms).0,
            egui_pass_ms_median: stats(&egui_ms).0,
            adapter: adapter.clone(),
        });
    }
    Ok(rows)
}

fn raw_input(frame: &EditorFrame) -> egui::RawInput {
    let points = egui::vec2(frame.size[0] as f32, frame.size[1] as f32) / frame.ppp;
    let mut input = egui::RawInput {
        screen_rect: Some(egui::Rect::from_min_size(egui::Pos2::ZERO, points)),
        ..Default::default()
    };
    input.viewports.entry(egui::ViewportId::ROOT).or_default().native_pixels_per_point = Some(frame.ppp);
    input
}

/// Milliseconds the session's debug view takes to make its overlay and its shapes and to
/// tessellate them.
fn view_alone(session: &mut Session, frame: &EditorFrame, overlay: &Overlay) -> f64 {
    let vp = frame.viewport(session);
    let view = session.view;
    let Some(game) = session.game() else { return 0.0 };
    let start = Instant::now();
    let quads = debug::overlay(game, view, &vp, frame.ppp);
    let shapes: Vec<egui::epaint::ClippedShape> = debug::shapes(game, view, &vp)
        .into_iter()
        .map(|shape| egui::epaint::ClippedShape {
            clip_rect: vp.screen,
            shape,
            transform_after_tessellation: egui::emath::TSTransform::IDENTITY,
        })
        .collect();
    let _ = overlay.context().tessellate(shapes, frame.ppp);
    std::hint::black_box(quads);
    start.elapsed().as_secs_f64() * 1e3
}

/// The rows as a markdown table.
pub fn markdown(rows: &[EditorBenchRow]) -> String {
    let mut out = String::from(
        "| level | particles | look | debug view | frames | frame ms (median) | frame ms (max) | before rendering ms (median) | view ms (median) | overlay pass ms | egui pass ms |\n|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        out.push_str(&format!(
            "| {} | {} | {} | {} | {} | {:.2} | {:.2} | {:.2} | {:.3} | {:.2} | {:.2} |\n",
            r.level,
            r.particles,
            r.look,
            r.view,
            r.frames,
            r.frame_ms_median,
            r.frame_ms_max,
            r.cpu_ms_median,
            r.view_ms_median,
            r.overlay_pass_ms_median,
            r.egui_pass_ms_median
        ));
    }
    out
}
