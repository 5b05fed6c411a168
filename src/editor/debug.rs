//! The flow editor's debug views, drawn over the level as egui shapes from the game's public
//! read-outs: the grid's cells and how full they are, the distance field and the direction to
//! the nearest wall, velocities, temperature, radius bias, sleepers, interactor contacts and
//! each stage's time. Per-particle views are averaged over map cells, so a view costs what the
//! screen shows, not what the level holds. Cells, dots and ticks are flat quads the renderer
//! draws as its overlay ([`overlay`]), which a software adapter draws several times faster
//! than egui's shapes; the contacts' rings are egui shapes ([`shapes`]).

use glam::Vec2;

use super::viewport::Viewport;
use crate::game::Game;
use crate::render::OverlayVertex;
use crate::sim::{ParticleWorld, Stage};

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum DebugView {
    #[default]
    Off,
    Grid,
    Field,
    Velocity,
    Temperature,
    Bias,
    Sleepers,
    Contacts,
    StageTimes,
}

impl DebugView {
    pub const ALL: [DebugView; 9] = [
        DebugView::Off,
        DebugView::Grid,
        DebugView::Field,
        DebugView::Velocity,
        DebugView::Temperature,
        DebugView::Bias,
        DebugView::Sleepers,
        DebugView::Contacts,
        DebugView::StageTimes,
    ];

    pub fn label(self) -> &'static str {
        match self {
            DebugView::Off => "none",
            DebugView::Grid => "grid cells",
            DebugView::Field => "distance field",
            DebugView::Velocity => "velocities",
            DebugView::Temperature => "temperature",
            DebugView::Bias => "radius bias",
            DebugView::Sleepers => "sleepers",
            DebugView::Contacts => "interactor contacts",
            DebugView::StageTimes => "stage times",
        }
    }
}

/// Map px per cell of the averaged views.
const CELL: f32 = 8.0;
/// Points between neighbouring cells' squares.
const CELL_GAP: f32 = 1.5;
/// Screen points between the distance field's samples (so a zoomed-out view is not
/// crowded), at least 4 map px.
const FIELD_STEP_POINTS: f32 = 16.0;
/// Temperatures, °C, drawn blue to red.
const COLD: f32 = -20.0;
const HOT: f32 = 1200.0;

/// The egui shapes of `view` over `game` in `vp` (the contacts' rings).
pub fn shapes(game: &Game, view: DebugView, vp: &Viewport) -> Vec<egui::Shape> {
    match view {
        DebugView::Contacts => contacts(game.particles(), vp),
        _ => Vec::new(),
    }
}

/// The overlay triangles of `view` over `game` in `vp`, in pixels at `ppp` pixels per point.
pub fn overlay(game: &Game, view: DebugView, vp: &Viewport, ppp: f32) -> Vec<OverlayVertex> {
    let world = game.particles();
    let mut quads = Quads { ppp, out: Vec::new() };
    match view {
        DebugView::Off | DebugView::Contacts | DebugView::StageTimes => {}
        DebugView::Grid => grid(world, vp, &mut quads),
        DebugView::Field => field(world, vp, &mut quads),
        DebugView::Velocity => velocities(world, vp, &mut quads),
        DebugView::Temperature => {
            let t = world.temperatures();
            let colour = |v: f32| ramp(((v - COLD) / (HOT - COLD)).clamp(0.0, 1.0));
            averaged(world, vp, |i| t[i], colour, &mut quads)
        }
        DebugView::Bias => {
            let b = world.biases();
            let max = world.config().bias_max.max(1e-6);
            averaged(world, vp, |i| b[i], move |v| ramp((v / max).clamp(0.0, 1.0)), &mut quads)
        }
        DebugView::Sleepers => {
            let asleep = world.asleep();
            let colour = |v: f32| [80, 140, 255, (v * 200.0) as u8];
            averaged(world, vp, |i| if asleep[i] { 1.0 } else { 0.0 }, colour, &mut quads)
        }
    }
    quads.out
}

/// Blue (0) through green to red (1), translucent.
fn ramp(t: f32) -> [u8; 4] {
    let (r, g, b) =
        if t < 0.5 { (0.0, t * 2.0, 1.0 - t * 2.0) } else { ((t - 0.5) * 2.0, 1.0 - (t - 0.5) * 2.0, 0.0) };
    [(r * 255.0) as u8, (g * 255.0) as u8, (b * 255.0) as u8, 170]
}

/// Cells of `size` px over the map: per cell the sum of `value` and the count of visible
/// particles in it (interactors not counted), row by row.
struct Cells {
    size: f32,
    cols: usize,
    sums: Vec<(f32, u32)>,
}

impl Cells {
    fn gather(world: &ParticleWorld, size: f32, value: impl Fn(usize) -> f32) -> Cells {
        let (w, h) = (world.walls().width() as f32, world.walls().height() as f32);
        let (cols, rows) = ((w / size).ceil() as usize, (h / size).ceil() as usize);
        let mut sums = vec![(0.0, 0u32); cols * rows];
        let interactor = world.table().interactor();
        for (i, (p, m)) in world.positions().iter().zip(world.material_ids()).enumerate() {
            if Some(*m) == interactor || !(p.x >= 0.0 && p.y >= 0.0 && p.x < w && p.y < h) {
                continue;
            }
            let k = (p.y / size) as usize * cols + (p.x / size) as usize;
            sums[k].0 += value(i);
            sums[k].1 += 1;
        }
        Cells { size, cols, sums }
    }

    /// Each occupied cell: its map rectangle's corner, its mean value and its count.
    fn occupied(&self) -> impl Iterator<Item = (Vec2, f32, u32)> + '_ {
        self.sums.iter().enumerate().filter(|(_, s)| s.1 > 0).map(|(k, &(sum, n))| {
            let corner = Vec2::new((k % self.cols) as f32, (k / self.cols) as f32) * self.size;
            (corner, sum / n as f32, n)
        })
    }
}

/// A cell's square on screen, a point short of the next cell on each axis so the cells read as
/// a mosaic (and a software adapter shades a third fewer pixels).
fn cell_rect(vp: &Viewport, corner: Vec2, size: f32) -> egui::Rect {
    let max = vp.to_screen(corner + Vec2::splat(size)) - egui::vec2(CELL_GAP, CELL_GAP);
    egui::Rect::from_min_max(vp.to_screen(corner), max)
}

/// Overlay quads (two triangles each), placed in points and stored in pixels.
struct Quads {
    ppp: f32,
    out: Vec<OverlayVertex>,
}

impl Quads {
    /// The quad with corners `a`, `b`, `c`, `d` in turn, in `colour` (sRGB, straight alpha).
    fn quad(&mut self, [a, b, c, d]: [egui::Pos2; 4], colour: [u8; 4]) {
        let v = |p: egui::Pos2| OverlayVertex { pos: [p.x * self.ppp, p.y * self.ppp], color: colour };
        self.out.extend([v(a), v(b), v(c), v(a), v(c), v(d)]);
    }

    fn rect(&mut self, r: egui::Rect, colour: [u8; 4]) {
        self.quad([r.left_top(), r.right_top(), r.right_bottom(), r.left_bottom()], colour);
    }

    /// A segment `width` points wide from `a` to `b`.
    fn line(&mut self, a: egui::Pos2, b: egui::Pos2, width: f32, colour: [u8; 4]) {
        self.wedge(a, b, [width, width], colour);
    }

    /// A segment from `a` to `b`, `widths[0]` points wide at `a` narrowing to `widths[1]`.
    fn wedge(&mut self, a: egui::Pos2, b: egui::Pos2, widths: [f32; 2], colour: [u8; 4]) {
        let along = b - a;
        let side = egui::vec2(-along.y, along.x).normalized() * 0.5;
        if side.x.is_finite() && side.y.is_finite() {
            let (s0, s1) = (side * widths[0], side * widths[1]);
            self.quad([a - s0, a + s0, b + s1, b - s1], colour);
        }
    }
}

/// A square per occupied cell, coloured by the mean of `value`.
fn averaged(
    world: &ParticleWorld,
    vp: &Viewport,
    value: impl Fn(usize) -> f32,
    colour: impl Fn(f32) -> [u8; 4],
    quads: &mut Quads,
) {
    let cells = Cells::gather(world, CELL, value);
    for (c, v, _) in cells.occupied() {
        quads.rect(cell_rect(vp, c, CELL), colour(v));
    }
}

/// The grid's cells (the last substep's size), shaded by how many particles each holds, apart
/// so the grid shows between them.
fn grid(world: &ParticleWorld, vp: &Viewport, quads: &mut Quads) {
    let size = world.grid_cell().max(1.0);
    let cells = Cells::gather(world, size, |_| 0.0);
    let full = cells.occupied().map(|(_, _, n)| n).max().unwrap_or(1) as f32;
    for (c, _, n) in cells.occupied() {
        let shade = [255, 220, 60, (40.0 + 160.0 * n as f32 / full) as u8];
        quads.rect(cell_rect(vp, c, size), shade);
    }
}

const INSIDE_WALL: [u8; 4] = [220, 60, 60, 255];

/// Samples of the distance field, shaded by distance (red inside walls, paler blue the farther
/// from one): a wedge from the sample toward the nearest pixel of the other kind, or a dot
/// where that is the sample itself.
fn field(world: &ParticleWorld, vp: &Viewport, quads: &mut Quads) {
    let field = world.field();
    let (w, h) = (field.width(), field.height());
    let step = (FIELD_STEP_POINTS / vp.scale()).round().max(4.0) as u32;
    for y in (step / 2..h).step_by(step as usize) {
        for x in (step / 2..w).step_by(step as usize) {
            let d = field.distance_at(x, y);
            let at = Vec2::new(x as f32, y as f32);
            let colour = if d > 0.0 {
                INSIDE_WALL
            } else {
                let t = (-d / 64.0).min(1.0);
                [(40.0 + 200.0 * t) as u8, (40.0 + 200.0 * t) as u8, 255, 255]
            };
            let to =
                field.nearest_at(x, y).map_or(Vec2::ZERO, |(nx, ny)| Vec2::new(nx as f32, ny as f32) - at);
            if to.length() >= 1.0 {
                let tip = at + to.clamp_length_max(step as f32 * 0.45);
                quads.wedge(vp.to_screen(at), vp.to_screen(tip), [4.0, 1.0], colour);
            } else {
                quads.rect(egui::Rect::from_center_size(vp.to_screen(at), egui::vec2(4.0, 4.0)), colour);
            }
        }
    }
}

/// Each cell's mean velocity as a line from its centre (a 16th of a second of travel).
fn velocities(world: &ParticleWorld, vp: &Viewport, quads: &mut Quads) {
    let per_second = world.config().tick_hz * world.config().substeps as f32;
    let d = world.displacements();
    let vx = Cells::gather(world, CELL * 2.0, |i| d[i].x * per_second);
    let vy = Cells::gather(world, CELL * 2.0, |i| d[i].y * per_second);
    let colour = [120, 255, 160, 255];
    for ((c, x, _), (_, y, _)) in vx.occupied().zip(vy.occupied()) {
        let v = Vec2::new(x, y);
        let centre = c + Vec2::splat(CELL);
        if v.length() > 1.0 {
            quads.line(vp.to_screen(centre), vp.to_screen(centre + v / 16.0), 1.5, colour);
        }
    }
}

/// The interactor particles (ships, missiles, survivors, enemies) as rings, red where a
/// visible particle lies within their reach.
fn contacts(world: &ParticleWorld, vp: &Viewport) -> Vec<egui::Shape> {
    let Some(interactor) = world.table().interactor() else { return Vec::new() };
    let reach = 2.0 * world.table().get(interactor).radius;
    let ids = world.material_ids();
    let others = Cells::gather(world, reach.max(1.0), |_| 0.0);
    let touching = |p: Vec2| {
        let c = ((p / others.size).floor()).as_ivec2();
        (-1..=1).any(|dy| {
            (-1..=1).any(|dx| {
                let (x, y) = (c.x + dx, c.y + dy);
                x >= 0 && y >= 0 && (x as usize) < others.cols && {
                    let k = y as usize * others.cols + x as usize;
                    others.sums.get(k).is_some_and(|s| s.1 > 0)
                }
            })
        })
    };
    world
        .positions()
        .iter()
        .zip(ids)
        .filter(|(_, m)| **m == interactor)
        .map(|(p, _)| {
            let colour = if touching(*p) { egui::Color32::RED } else { egui::Color32::WHITE };
            egui::Shape::circle_stroke(
                vp.to_screen(*p),
                reach * 0.5 * vp.scale(),
                egui::Stroke::new(1.5, colour),
            )
        })
        .collect()
}

/// The last tick's time per stage, a line each (the panel shows them as text).
pub fn stage_lines(game: &Game) -> Vec<String> {
    let times = game.particles().stage_times();
    let ms = |d: std::time::Duration| d.as_secs_f64() * 1e3;
    let mut lines = vec![format!("particle step {:.3} ms", ms(times.total()))];
    lines.extend(Stage::ALL.iter().map(|s| format!("{} {:.3} ms", s.name(), ms(times.get(*s)))));
    lines
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::input::InputFrame;
    use crate::level::Level;
    use crate::render::Camera;
    use crate::sim::MaterialTable;

    /// A box with a pool of hot magma beside a pool of water, stepped a few ticks.
    fn game() -> Game {
        let text = "(version: 2, name: \"t\", size: (256, 128), walls: [Carve(points: [(20, 20), (236, 20), (236, 108), (20, 108)])],
            ship_start: (200, 30), materials: [\"water\", \"magma\"], entities: [Exit(pos: (230, 30))],
            pools: [(material: \"magma\", shape: Rect(min: (22, 70), max: (60, 106)), spacing: 4.0),
                    (material: \"water\", shape: Rect(min: (140, 70), max: (190, 106)), spacing: 4.0)])";
        let level = Level::parse(text, "t.ron", &MaterialTable::shipped().unwrap()).unwrap();
        let mut game = Game::new(&level, MaterialTable::shipped().unwrap());
        (0..3).for_each(|_| game.step(InputFrame::default()));
        game
    }

    fn vp() -> Viewport {
        Viewport {
            camera: Camera::whole_map(256, 128),
            screen: egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(512.0, 256.0)),
        }
    }

    /// The overlay of `view` at one pixel per point, as quads: each one's bounding rectangle
    /// and colour.
    fn quads(game: &Game, view: DebugView) -> Vec<(egui::Rect, [u8; 4])> {
        let vertices = overlay(game, view, &vp(), 1.0);
        assert_eq!(vertices.len() % 6, 0, "two triangles per quad");
        let corners =
            |q: &[OverlayVertex]| q.iter().map(|v| egui::pos2(v.pos[0], v.pos[1])).collect::<Vec<_>>();
        vertices.chunks_exact(6).map(|q| (egui::Rect::from_points(&corners(q)), q[0].color)).collect()
    }

    /// The colour of the quad covering screen point `p`.
    fn fill_at(quads: &[(egui::Rect, [u8; 4])], p: egui::Pos2) -> Option<[u8; 4]> {
        quads.iter().find(|(r, _)| r.contains(p)).map(|(_, c)| *c)
    }

    #[test]
    fn temperature_shows_magma_hot_and_water_cold() {
        let game = game();
        let cells = quads(&game, DebugView::Temperature);
        let magma = fill_at(&cells, vp().to_screen(Vec2::new(34.0, 100.0))).expect("a cell over the magma");
        let water = fill_at(&cells, vp().to_screen(Vec2::new(164.0, 100.0))).expect("a cell over the water");
        assert!(magma[0] > 150 && magma[2] < 50, "magma {magma:?}");
        assert!(water[2] > 150 && water[0] < 50, "water {water:?}");
        assert!(fill_at(&cells, vp().to_screen(Vec2::new(100.0, 40.0))).is_none(), "nothing over empty cave");
        // At two pixels per point the same view covers twice the pixels.
        let wide = overlay(&game, DebugView::Temperature, &vp(), 2.0);
        let narrow = overlay(&game, DebugView::Temperature, &vp(), 1.0);
        assert_eq!(wide[0].pos, [narrow[0].pos[0] * 2.0, narrow[0].pos[1] * 2.0]);
    }

    #[test]
    fn the_grid_view_shades_every_occupied_cell_and_the_field_view_samples_the_map() {
        let game = game();
        // A quad per occupied cell, short of the next cell so the grid shows.
        let cells = quads(&game, DebugView::Grid);
        assert!(cells.len() >= 10, "{} cells", cells.len());
        let size = game.particles().grid_cell() * vp().scale();
        assert!(cells.iter().all(|(r, _)| (r.width() - (size - CELL_GAP)).abs() < 1e-3), "cells {size} wide");
        // One quad per sample: a wedge from it toward the nearest wall (or open) pixel.
        let field = quads(&game, DebugView::Field);
        // At 2 points per map px the samples are 8 map px apart.
        assert_eq!(field.len(), (256 / 8) * (128 / 8));
        let fill_at = |p: Vec2| fill_at(&field, vp().to_screen(p));
        assert_eq!(fill_at(Vec2::new(4.0, 4.0)), Some(INSIDE_WALL), "in the rock around the cave");
        assert_eq!(fill_at(Vec2::new(116.0, 4.0)), Some(INSIDE_WALL));
        let open = fill_at(Vec2::new(116.0, 60.0)).expect("a sample in the cave");
        assert!(open[2] == 255 && open[0] > 40, "open space is blue, paler away from walls: {open:?}");
    }

    #[test]
    fn contacts_ring_every_interactor_and_text_views_draw_no_shapes() {
        let game = game();
        let world = game.particles();
        let interactor = world.table().interactor().unwrap();
        let rings = world.material_ids().iter().filter(|m| **m == interactor).count();
        assert!(rings > 0, "the ship has interactors");
        assert_eq!(shapes(&game, DebugView::Contacts, &vp()).len(), rings);
        assert!(overlay(&game, DebugView::Contacts, &vp(), 1.0).is_empty());
        for view in [DebugView::Off, DebugView::StageTimes] {
            assert!(shapes(&game, view, &vp()).is_empty() && overlay(&game, view, &vp(), 1.0).is_empty());
        }
        for view in [DebugView::Grid, DebugView::Velocity, DebugView::Bias, DebugView::Sleepers] {
            assert!(shapes(&game, view, &vp()).is_empty(), "{view:?} is all overlay");
        }
        assert_eq!(stage_lines(&game).len(), 1 + Stage::ALL.len());
    }
}
