//! The level under the editor's panel: the debug view and a marker for everything placed,
//! drawn over the rendered level; the left button selects and drags, the right button pans.

use glam::Vec2;

use super::command::{Command, Target, anchor, corners};
use super::debug;
use super::session::Session;
use super::viewport::Viewport;
use crate::level::{EntitySpec, LevelFile};
use crate::render::Camera;

/// The tool panel's width, points; the level fills the rest of the window.
pub const PANEL_WIDTH: f32 = 300.0;
/// The tool panel's place in a window whose whole is `screen`.
pub fn panel_rect(screen: egui::Rect) -> egui::Rect {
    egui::Rect::from_min_max(egui::pos2(screen.max.x - PANEL_WIDTH, screen.min.y), screen.max)
}

/// How near (screen points) a click must be to a marker to pick it.
const PICK_POINTS: f32 = 12.0;
const MARKER: f32 = 6.0;
const SELECTED: egui::Color32 = egui::Color32::from_rgb(255, 220, 60);

/// The camera for a `size` px window at `ppp` pixels per point: `zoom` map px per point
/// (`None`: the whole map fits left of the panel), centred on `focus` there; the map runs on
/// under the panel.
pub fn camera(map: [u32; 2], size: [u32; 2], ppp: f32, focus: Vec2, zoom: Option<f32>) -> Camera {
    let left = Vec2::new((size[0] as f32 - PANEL_WIDTH * ppp).max(1.0), size[1].max(1) as f32);
    let map = Vec2::new(map[0].max(1) as f32, map[1].max(1) as f32);
    let fit = (map.x / left.x).max(map.y / left.y);
    let zoom = zoom.map_or(fit, |z| z / ppp);
    let centre = if zoom >= fit { map * 0.5 } else { focus };
    let min = centre - left * 0.5 * zoom;
    Camera { min: min.to_array(), max: (min + Vec2::new(size[0] as f32, size[1] as f32) * zoom).to_array() }
}

/// Draws the view and the markers over `vp` and handles the mouse.
pub fn canvas(ui: &mut egui::Ui, session: &mut Session, vp: &Viewport) {
    let rect = ui.max_rect();
    let response = ui.interact(rect, ui.scope_id().with("level"), egui::Sense::click_and_drag());
    mouse(session, &response, vp);
    let painter = ui.painter_at(rect);
    let view = session.view;
    if let Some(game) = session.game() {
        painter.extend(debug::shapes(game, view, vp));
    }
    markers(&painter, session, vp);
}

fn mouse(session: &mut Session, response: &egui::Response, vp: &Viewport) {
    let at = |p: egui::Pos2| vp.to_map(p);
    let radius = PICK_POINTS / vp.scale();
    let press = response.interact_pointer_pos();
    if response.clicked()
        && let Some(p) = press
    {
        let m = at(p);
        session.selected = session.pick((m.x, m.y), radius);
    }
    if response.drag_started_by(egui::PointerButton::Primary)
        && let Some(p) = press
    {
        let m = at(p - response.drag_delta());
        session.selected = session.pick((m.x, m.y), radius);
        session.drag = session.selected.map(|t| (t, m, m));
    }
    if response.dragged_by(egui::PointerButton::Primary)
        && let (Some((_, _, to)), Some(p)) = (session.drag.as_mut(), press)
    {
        *to = at(p);
    }
    if response.drag_stopped_by(egui::PointerButton::Primary)
        && let Some((target, from, to)) = session.drag.take()
        && let Some(a) = anchor(session.level(), target)
    {
        let snap = (session.snap > 0.0).then_some(session.snap);
        let to = (a.0 + to.x - from.x, a.1 + to.y - from.y);
        let _ = session.apply(&Command::Move { target, to, snap });
    }
    if response.dragged_by(egui::PointerButton::Secondary) {
        session.focus -= Vec2::new(response.drag_delta().x, response.drag_delta().y) / vp.scale();
    }
    let scroll = response.ctx.input(|i| i.smooth_scroll_delta.y);
    if response.hovered() && scroll != 0.0 {
        // Zooms about the pointer: the map point under it stays there.
        let zoom = (1.0 / vp.scale()) * (-scroll * 0.002).exp();
        if let Some(p) = response.hover_pos() {
            let under = at(p);
            let centre =
                at(vp.screen.min
                    + egui::vec2((vp.screen.width() - PANEL_WIDTH) * 0.5, vp.screen.height() * 0.5));
            session.focus = under + (centre - under) * (zoom * vp.scale());
        }
        session.zoom = Some(zoom);
    }
}

/// A marker for each thing placed; the selection ringed, and moved with the drag.
fn markers(painter: &egui::Painter, session: &Session, vp: &Viewport) {
    let level = session.level();
    let shift = session.drag.map_or(Vec2::ZERO, |(_, from, to)| to - from);
    let dragged = session.drag.map(|d| d.0);
    let place = |t: Target, p: (f32, f32)| {
        let p = Vec2::new(p.0, p.1) + if dragged == Some(t) { shift } else { Vec2::ZERO };
        vp.to_screen(p)
    };
    for (i, p) in level.pools.iter().enumerate() {
        let points: Vec<egui::Pos2> =
            corners(&p.shape).into_iter().map(|q| place(Target::Pool(i), q)).collect();
        let stroke = egui::Stroke::new(1.5, egui::Color32::from_rgb(90, 160, 255));
        painter.add(egui::Shape::closed_line(points, stroke));
    }
    if let Some(Target::Wall(i)) = session.selected
        && let Some(w) = level.walls.get(i)
    {
        let points: Vec<egui::Pos2> = w.points().iter().map(|q| place(Target::Wall(i), *q)).collect();
        painter.add(egui::Shape::line(points.clone(), egui::Stroke::new(2.0, SELECTED)));
        for p in &points {
            painter.circle_filled(*p, 3.0, SELECTED);
        }
    }
    for (i, e) in level.emitters.iter().enumerate() {
        let at = place(Target::Emitter(i), e.pos);
        let r = egui::Rect::from_center_size(at, egui::vec2(2.0 * MARKER, 2.0 * MARKER));
        painter.rect_filled(r, 0.0, egui::Color32::from_rgb(90, 200, 255));
    }
    for (i, e) in level.entities.iter().enumerate() {
        painter.circle_filled(place(Target::Entity(i), e.pos()), MARKER, colour(e));
    }
    let ship = place(Target::ShipStart, level.ship_start);
    painter.circle_stroke(ship, MARKER + 2.0, egui::Stroke::new(2.0, egui::Color32::WHITE));
    if let Some(t) = session.selected
        && let Some(a) = anchor(level, t)
    {
        painter.circle_stroke(place(t, a), MARKER + 5.0, egui::Stroke::new(2.5, SELECTED));
        painter.text(
            place(t, a) + egui::vec2(MARKER + 8.0, -MARKER),
            egui::Align2::LEFT_BOTTOM,
            describe(level, t),
            egui::FontId::proportional(13.0),
            SELECTED,
        );
    }
}

fn colour(e: &EntitySpec) -> egui::Color32 {
    match e {
        EntitySpec::Survivor { .. } => egui::Color32::from_rgb(120, 255, 120),
        EntitySpec::Exit { .. } => egui::Color32::from_rgb(60, 220, 220),
        EntitySpec::Gem { .. } | EntitySpec::Checkpoint { .. } => egui::Color32::from_rgb(255, 160, 255),
        EntitySpec::Turret { .. } | EntitySpec::Crawler { .. } => egui::Color32::from_rgb(255, 80, 80),
        _ => egui::Color32::from_rgb(255, 170, 60),
    }
}

/// What a target is, for labels: "entity 3: Survivor".
pub fn describe(level: &LevelFile, t: Target) -> String {
    let kind = |debug: String| debug.split([' ', '{', '(']).next().unwrap_or_default().to_string();
    match t {
        Target::ShipStart => "ship start".to_string(),
        Target::Wall(i) => {
            format!("wall {i}: {}", level.walls.get(i).map_or(String::new(), |w| kind(format!("{w:?}"))))
        }
        Target::Pool(i) => format!("pool {i}: {}", level.pools.get(i).map_or("", |p| p.material.as_str())),
        Target::Emitter(i) => {
            format!("vent {i}: {}", level.emitters.get(i).map_or("", |e| e.material.as_str()))
        }
        Target::Entity(i) => {
            format!("entity {i}: {}", level.entities.get(i).map_or(String::new(), |e| kind(format!("{e:?}"))))
        }
    }
}
