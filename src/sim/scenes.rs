//! Named scenes, defined once and used by the hard-case tests, the benchmark and (later) the
//! editor (DESIGN.md "Layout": scenes are never copied). Each builds a walled box, fills it
//! with hex-packed blocks of particles (spacing one diameter, rows sqrt(3) r apart) and returns
//! the world with the interior it lives in. All use the shipped `assets/materials.ron`.

use super::config::SimConfig;
use super::emitter::Emitter;
use super::material::{MaterialId, MaterialTable};
use super::store::Handle;
use super::world::ParticleWorld;
use crate::field::{Rect, WallMap};
use glam::Vec2;

/// Wall thickness of the scene boxes (px).
pub const WALL: u32 = 4;
/// Particle radius of every shipped material (px).
pub const R: f32 = 2.0;
/// Hex row spacing.
pub const ROW: f32 = 1.732_050_8 * R;

pub struct Scene {
    pub name: &'static str,
    pub world: ParticleWorld,
    /// The free inside of the box.
    pub interior: Rect,
    /// Sources run before each tick (a level's vents).
    pub emitters: Vec<Emitter>,
    /// Interactor rings flown along a loop (a ship), moved before each tick.
    pub flyers: Vec<Flyer>,
    /// The height of a resting column's rest packing (`rest_height`), where the scene is one.
    pub rest_height: Option<f32>,
}

impl Scene {
    fn new(name: &'static str, world: ParticleWorld, interior: Rect) -> Scene {
        Scene { name, world, interior, emitters: Vec::new(), flyers: Vec::new(), rest_height: None }
    }

    /// One tick as a level runs it: the emitters spawn, the flyers move, the world steps.
    pub fn step(&mut self) {
        let (tick, dt) = (self.world.tick(), self.world.config().tick_dt());
        let mut emitters: Vec<&mut Emitter> = self.emitters.iter_mut().collect();
        super::emitter::emit_all(&mut emitters, &mut self.world, tick, dt);
        for f in &self.flyers {
            f.fly(&mut self.world, tick + 1);
        }
        self.world.step();
    }
}

/// A ring of interactors flown round a figure of eight, one lap every `period` ticks.
pub struct Flyer {
    pub handles: Vec<Handle>,
    offsets: Vec<Vec2>,
    centre: Vec2,
    /// Half-width and half-height of the figure.
    axes: Vec2,
    period: u64,
}

impl Flyer {
    /// A ship-sized ring (a centre and 8 on a 9 px circle, 3 px each) starting at the figure's
    /// right end.
    pub fn ship(world: &mut ParticleWorld, centre: Vec2, axes: Vec2, period: u64) -> Flyer {
        let (offsets, handles) = world.spawn_ring(centre + Vec2::new(axes.x, 0.0), 9.0, 8, 3.0);
        Flyer { handles, offsets, centre, axes, period: period.max(1) }
    }

    /// Where the ring's centre is at `tick`.
    pub fn at(&self, tick: u64) -> Vec2 {
        let a = std::f32::consts::TAU * (tick % self.period) as f32 / self.period as f32;
        self.centre + Vec2::new(self.axes.x * libm::cosf(a), self.axes.y * libm::sinf(2.0 * a))
    }

    fn fly(&self, world: &mut ParticleWorld, tick: u64) {
        let c = self.at(tick);
        for (h, o) in self.handles.iter().zip(&self.offsets[..self.handles.len()]) {
            world.move_interactor(*h, c + *o);
        }
    }
}

/// The shipped material table (validated by a unit test, so a failure here is a build bug).
pub fn table() -> MaterialTable {
    MaterialTable::shipped().expect("assets/materials.ron is valid (material_load tests)")
}

/// Looks up a shipped material by name.
pub fn mat(name: &str) -> MaterialId {
    table().id(name).unwrap_or_else(|| panic!("shipped material {name} exists"))
}

/// A `width` x `height` box with `WALL`-thick walls all round.
pub fn boxed(width: u32, height: u32) -> (WallMap, Rect) {
    let mut walls = WallMap::new(width, height).expect("scene sizes are within MAX_SIDE");
    walls.fill_rect(Rect { x0: 0, y0: 0, x1: width, y1: height }, true);
    let interior = Rect { x0: WALL, y0: WALL, x1: width - WALL, y1: height - WALL };
    walls.fill_rect(interior, false);
    (walls, interior)
}

/// An empty box (tests spawn into it).
pub fn empty(name: &'static str, width: u32, height: u32, config: SimConfig, capacity: usize) -> Scene {
    let (walls, interior) = boxed(width, height);
    Scene::new(name, ParticleWorld::new(table(), walls, config, capacity), interior)
}

/// Spawns a hex-packed block: `cols` per row, `rows` rows, bottom-left particle centre at
/// (`x0`, `y_bottom`), rows going up; odd rows shifted by a radius. Returns how many.
pub fn hex_block(
    w: &mut ParticleWorld,
    m: MaterialId,
    x0: f32,
    y_bottom: f32,
    cols: usize,
    rows: usize,
    temperature: Option<f32>,
) -> usize {
    let t = temperature.unwrap_or(w.table().get(m).temperature);
    let mut n = 0;
    for row in 0..rows {
        let shift = if row % 2 == 1 { R } else { 0.0 };
        for col in 0..cols {
            let p = Vec2::new(x0 + shift + col as f32 * 2.0 * R, y_bottom - row as f32 * ROW);
            n += w.spawn_hot(m, p, Vec2::ZERO, t).is_ok() as usize;
        }
    }
    n
}

/// Inner width that fits `cols` hex-packed particles (with the shifted rows).
pub fn hex_width(cols: usize) -> f32 {
    cols as f32 * 2.0 * R + R
}

fn floor_y(interior: Rect) -> f32 {
    interior.y1 as f32 - R
}

/// A water block of about `n` particles against the left wall of a box 2.5x its width.
pub fn dam_break(n: usize) -> Scene {
    let cols = (n as f32).sqrt().ceil() as usize;
    let rows = n.div_ceil(cols);
    let bw = hex_width(cols);
    let bh = rows as f32 * ROW;
    let (width, height) = ((bw * 2.5) as u32 + 2 * WALL, (bh * 1.25) as u32 + 2 * WALL + 8);
    let mut s = empty("dam_break", width, height, SimConfig::default(), cols * rows);
    let (x0, fy) = (s.interior.x0 as f32 + R, floor_y(s.interior));
    hex_block(&mut s.world, mat("water"), x0, fy, cols, rows, None);
    s
}

/// Tanks: resting columns 100 layers deep and 20 wide, side by side in boxes of their own,
/// about `n` particles in all. They settle as the 100-layer hard case does, then sleep: the
/// scene that shows what a settled region costs.
pub fn tanks(n: usize) -> Scene {
    let (layers, width) = (100, 20);
    let count = n.div_ceil(layers * width).max(1);
    let inner_w = hex_width(width).ceil() as u32;
    let inner_h = (layers as f32 * ROW * 1.1 + 8.0) as u32;
    let pitch = inner_w + WALL;
    let mut s = empty(
        "tanks",
        count as u32 * pitch + WALL,
        inner_h + 2 * WALL,
        SimConfig::default(),
        count * layers * width,
    );
    let mut walls = s.world.walls().clone();
    for t in 1..count as u32 {
        walls.fill_rect(Rect { x0: t * pitch, y0: 0, x1: t * pitch + WALL, y1: inner_h + 2 * WALL }, true);
    }
    s.world.set_walls(walls);
    let fy = floor_y(s.interior);
    for t in 0..count as u32 {
        let x0 = (WALL + t * pitch) as f32 + R;
        hex_block(&mut s.world, mat("water"), x0, fy, width, layers, None);
    }
    s
}

/// Two hex-packed water blocks mirrored about the box's centre line, `cols` x `rows` each
/// (hex, not square, stacking: a square-stacked column buckles, an instability that amplifies
/// rounding-level differences between the sides into a sideways collapse).
pub fn dam_break_mirror(cols: usize, rows: usize) -> Scene {
    let bw = hex_width(cols);
    let width = (bw * 5.0) as u32 + 2 * WALL;
    let height = (rows as f32 * ROW * 1.25) as u32 + 2 * WALL + 8;
    let mut s = empty("dam_break_mirror", width, height, SimConfig::default(), 2 * cols * rows);
    let (lx, rx) = (s.interior.x0 as f32, s.interior.x1 as f32);
    let fy = floor_y(s.interior);
    let water = mat("water");
    for row in 0..rows {
        let shift = if row % 2 == 1 { R } else { 0.0 };
        for col in 0..cols {
            // Exactly mirrored x (distances from each wall), so the setup is symmetric.
            let y = fy - row as f32 * ROW;
            let dx = R + shift + col as f32 * 2.0 * R;
            let _ = s.world.spawn(water, Vec2::new(lx + dx, y), Vec2::ZERO);
            let _ = s.world.spawn(water, Vec2::new(rx - dx, y), Vec2::ZERO);
        }
    }
    s
}

/// A resting column `layers` deep and `width` particles wide in a box that fits it exactly
/// (with room for a few more particles: tests drop some onto it).
pub fn column(layers: usize, width: usize) -> Scene {
    Scene { name: "column", ..pile("water", layers, width) }
}

/// `column` of any shipped material: a hex-packed pile `layers` deep, `width` wide, in a box
/// that fits it.
pub fn pile(material: &str, layers: usize, width: usize) -> Scene {
    let inner_w = hex_width(width).ceil() as u32;
    let inner_h = (layers as f32 * ROW * 1.1 + 8.0) as u32;
    let capacity = layers * width + 64;
    let mut s = empty("pile", inner_w + 2 * WALL, inner_h + 2 * WALL, SimConfig::default(), capacity);
    let (x0, fy) = (s.interior.x0 as f32 + R, floor_y(s.interior));
    hex_block(&mut s.world, mat(material), x0, fy, width, layers, None);
    s.rest_height = Some(rest_height(layers));
    s
}

/// Every material in one cave: water beside magnetic liquid, magma, a rigid ice wall and rock
/// shelf, steam and toxic gas, an explosive heap, and interactors. About `n` particles.
pub fn mixing(n: usize) -> Scene {
    let side = ((n as f32 * 40.0).sqrt() as u32).max(200);
    let (width, height) = ((side as f32 * 1.6) as u32, (side as f32 / 1.6) as u32 + 40);
    let mut s = empty("mixing", width, height, SimConfig::default(), 2 * n + 64);
    let iw = (s.interior.x1 - s.interior.x0) as f32;
    let (x0, fy) = (s.interior.x0 as f32 + R, floor_y(s.interior));
    // Shares of n by material: liquids first, then solids, gases, explosive.
    let parts = [
        ("water", 0.28),
        ("magnetic_liquid", 0.10),
        ("magma", 0.20),
        ("ice", 0.10),
        ("rock", 0.10),
        ("steam", 0.08),
        ("toxic_gas", 0.06),
        ("fire", 0.02),
        ("explosive", 0.06),
    ];
    let slot_w = iw / parts.len() as f32;
    for (k, (name, share)) in parts.iter().enumerate() {
        let count = (n as f32 * share) as usize;
        let cols = ((slot_w - 4.0 * R) / (2.0 * R)).floor().max(1.0) as usize;
        let rows = count.div_ceil(cols);
        let bx = x0 + k as f32 * slot_w;
        let gas = name.ends_with("gas") || ["steam", "fire"].contains(name);
        let by = if gas { fy - 0.35 * (height as f32) } else { fy };
        hex_block(&mut s.world, mat(name), bx, by, cols, rows, None);
    }
    for k in 0..8 {
        let p = Vec2::new(x0 + (k as f32 + 0.5) * slot_w, s.interior.y0 as f32 + 12.0);
        let _ = s.world.spawn_interactor(p, 3.0);
    }
    s
}

/// `n` particles packed 25x too dense (spacing 0.2 diameters) in the middle of a box, every
/// tenth one duplicated exactly onto its neighbour (coincident pairs).
pub fn dense_spawn(n: usize) -> Scene {
    let mut s = empty("dense_spawn", 240, 240, SimConfig::default(), n);
    let water = mat("water");
    let side = (n as f32).sqrt().ceil() as usize;
    let spacing = 0.2 * 2.0 * R;
    let mut last = Vec2::ZERO;
    for i in 0..n {
        let p = if i % 10 == 9 {
            last
        } else {
            Vec2::new(100.0 + (i % side) as f32 * spacing, 100.0 + (i / side) as f32 * spacing)
        };
        let _ = s.world.spawn(water, p, Vec2::ZERO);
        last = p;
    }
    s
}

/// A box split by a 1-px wall at x = 200 (particles are fired at it by the test).
pub fn thin_walls() -> Scene {
    let mut s = empty("thin_walls", 400, 120, SimConfig::default(), 256);
    let mut walls = s.world.walls().clone();
    walls.fill_rect(Rect { x0: 200, y0: 0, x1: 201, y1: 120 }, true);
    // A second, horizontal 1-px wall (a thin floor) for vertical shots.
    walls.fill_rect(Rect { x0: 0, y0: 60, x1: 200, y1: 61 }, true);
    s.world.set_walls(walls);
    s
}

/// A V-shaped floor (left) and a slot one grid cell wide (right), with particles above both.
pub fn v_corner_and_slot() -> Scene {
    let (width, height) = (320u32, 200u32);
    let mut s = empty("v_corner_and_slot", width, height, SimConfig::default(), 600);
    let mut walls = s.world.walls().clone();
    // V: walls below the lines from (4, 100) down to (80, 190) and up to (156, 100).
    for y in 100..height {
        let half = 190i32.saturating_sub(y as i32).max(0) * 76 / 90;
        for x in 0..160i32 {
            if (x - 80).abs() > half {
                walls.set(x as u32, y, true);
            }
        }
    }
    walls.fill_rect(Rect { x0: 156, y0: 40, x1: 164, y1: height }, true);
    // Slot: a floor at y = 150 with a 6-px wide, 40-px deep slot at x = 237..243.
    walls.fill_rect(Rect { x0: 164, y0: 150, x1: 237, y1: height }, true);
    walls.fill_rect(Rect { x0: 243, y0: 150, x1: width, y1: height }, true);
    s.world.set_walls(walls);
    let water = mat("water");
    for (cx, top) in [(80.0, 20.0), (240.0, 40.0)] {
        for i in 0..200 {
            let p = Vec2::new(cx - 28.0 + (i % 15) as f32 * 4.0, top + (i / 15) as f32 * 5.0);
            let _ = s.world.spawn(water, p, Vec2::ZERO);
        }
    }
    s
}

/// Two water blocks side by side at 20 and 80 degrees on a rigid rock floor at 50.
pub fn heat_block() -> Scene {
    let mut s = empty("heat_block", 200, 100, SimConfig::default(), 1200);
    let (x0, fy) = (s.interior.x0 as f32 + R, floor_y(s.interior));
    let water = mat("water");
    hex_block(&mut s.world, mat("rock"), x0, fy, 47, 2, Some(50.0));
    hex_block(&mut s.world, water, x0, fy - 2.0 * ROW, 23, 10, Some(20.0));
    hex_block(&mut s.world, water, x0 + 23.0 * 2.0 * R, fy - 2.0 * ROW, 23, 10, Some(80.0));
    s
}

/// A rigid ice block at exactly its melting point (0 degrees, start of the latent band).
pub fn melt_block() -> Scene {
    let mut s = empty("melt_block", 120, 100, SimConfig::default(), 600);
    let (x0, fy) = (s.interior.x0 as f32 + R, floor_y(s.interior));
    hex_block(&mut s.world, mat("ice"), x0 + 20.0, fy, 16, 12, Some(0.0));
    s
}

/// Spawns a hex lattice `spacing` apart over `rect` (px), every point at least a radius clear of
/// the walls and a diameter clear of the particles already there (a level's pool poured around
/// what stands in it). Returns how many.
pub fn pool(
    w: &mut ParticleWorld,
    m: MaterialId,
    rect: Rect,
    spacing: f32,
    temperature: Option<f32>,
) -> usize {
    let t = temperature.unwrap_or(w.table().get(m).temperature);
    let taken = Taken::of(w);
    let row = spacing * 0.866_025_4;
    let mut n = 0;
    let mut y = rect.y1 as f32 - spacing / 2.0;
    let mut odd = false;
    while y >= rect.y0 as f32 {
        let mut x = rect.x0 as f32 + spacing / 2.0 + if odd { spacing / 2.0 } else { 0.0 };
        while x < rect.x1 as f32 {
            let p = Vec2::new(x, y);
            if w.field().sample(p) < -R && !taken.near(p) {
                n += w.spawn_hot(m, p, Vec2::ZERO, t).is_ok() as usize;
            }
            x += spacing;
        }
        y -= row;
        odd = !odd;
    }
    n
}

/// The particles already in a world in cells a diameter wide, for `pool`.
struct Taken {
    cols: usize,
    rows: usize,
    cells: Vec<Vec<Vec2>>,
}

impl Taken {
    const CELL: f32 = 2.0 * R;

    fn of(w: &ParticleWorld) -> Taken {
        let cols = (w.walls().width() as f32 / Self::CELL).ceil() as usize;
        let rows = (w.walls().height() as f32 / Self::CELL).ceil() as usize;
        let mut cells = vec![Vec::new(); cols * rows];
        for p in w.positions() {
            if let Some(c) = Self::cell(p.x, cols).zip(Self::cell(p.y, rows)) {
                cells[c.1 * cols + c.0].push(*p);
            }
        }
        Taken { cols, rows, cells }
    }

    fn cell(v: f32, n: usize) -> Option<usize> {
        let c = (v / Self::CELL).floor();
        (c >= 0.0 && (c as usize) < n).then_some(c as usize)
    }

    /// Whether a particle lies within a diameter of `p` (the 3x3 cells around it).
    fn near(&self, p: Vec2) -> bool {
        let (Some(cx), Some(cy)) = (Self::cell(p.x, self.cols), Self::cell(p.y, self.rows)) else {
            return false;
        };
        let (xs, ys) = (
            cx.saturating_sub(1)..=(cx + 1).min(self.cols - 1),
            cy.saturating_sub(1)..=(cy + 1).min(self.rows - 1),
        );
        ys.flat_map(|y| xs.clone().map(move |x| (x, y)))
            .any(|(x, y)| self.cells[y * self.cols + x].iter().any(|q| q.distance(p) < Self::CELL))
    }
}

/// The cave of `small_level` (after levels/01_water_cave.ron): a chamber carved out of rock, a
/// pillar, a shelf and two stalactites.
const CAVE: [(f32, f32); 12] = [
    (60.0, 60.0),
    (420.0, 40.0),
    (700.0, 90.0),
    (980.0, 50.0),
    (1220.0, 110.0),
    (1230.0, 380.0),
    (1200.0, 670.0),
    (860.0, 690.0),
    (520.0, 660.0),
    (300.0, 690.0),
    (70.0, 640.0),
    (40.0, 360.0),
];
const ROCKS: [&[(f32, f32)]; 4] = [
    &[(560.0, 260.0), (640.0, 230.0), (690.0, 330.0), (650.0, 470.0), (580.0, 440.0)],
    &[(800.0, 430.0), (1000.0, 420.0), (1010.0, 440.0), (810.0, 452.0)],
    &[(240.0, 50.0), (270.0, 50.0), (258.0, 170.0)],
    &[(880.0, 60.0), (910.0, 60.0), (900.0, 200.0)],
];

/// A 1280 x 720 cave like level 1, about 9,000 particles: a lake in the lower right basin
/// topped up by a spring, the ship's interactors flying a loop through the air and over the
/// lake, and the standing rings of three survivors, a gem, a checkpoint and the exit.
pub fn small_level() -> Scene {
    let mut walls = WallMap::new(1280, 720).expect("scene sizes are within MAX_SIDE");
    walls.fill_rect(Rect::full(1280, 720), true);
    walls.fill_polygon(&CAVE, false);
    for rock in ROCKS {
        walls.fill_polygon(rock, true);
    }
    let world = ParticleWorld::new(table(), walls, SimConfig::default(), 12_000);
    let mut s = Scene::new("small_level", world, Rect { x0: 40, y0: 40, x1: 1230, y1: 690 });
    let water = mat("water");
    pool(&mut s.world, water, Rect { x0: 720, y0: 410, x1: 1200, y1: 690 }, 4.0, None);
    s.emitters.push(Emitter::new(water, Vec2::new(1150.0, 160.0), Vec2::new(-40.0, 0.0), 120.0, Some(3600)));
    s.flyers.push(Flyer::ship(&mut s.world, Vec2::new(560.0, 400.0), Vec2::new(420.0, 130.0), 720));
    for (centre, ring, count, each) in [
        ((400.0, 668.0), 6.0, 6, 2.5),
        ((636.0, 222.0), 6.0, 6, 2.5),
        ((900.0, 414.0), 6.0, 6, 2.5),
        ((520.0, 190.0), 4.0, 4, 2.5),
        ((760.0, 220.0), 10.0, 6, 3.0),
        ((110.0, 110.0), 12.0, 8, 4.0),
    ] {
        s.world.spawn_ring(Vec2::from(centre), ring, count, each);
    }
    s
}

/// Rigid ice pillars standing from the floor of a 1280 x 720 cave, 24 px wide and 440 tall,
/// every 320 px: what melts in the reacting and heat scenes. (An ice emitter, as the
/// level-scale issue first had it, piles its rigid particles onto the nozzle, where they never
/// move: 1,600 ice particles had some 700 neighbours each within a diameter by tick 1,600, a
/// pair cost that grows with the square of the pile.)
fn cave_with_ice(name: &'static str, capacity: usize) -> Scene {
    let mut s = empty(name, 1280, 720, SimConfig::default(), capacity);
    let ice = mat("ice");
    for k in 0..4 {
        let x0 = 148 + 320 * k;
        pool(&mut s.world, ice, Rect { x0, y0: 276, x1: x0 + 24, y1: 716 }, 4.0, None);
    }
    s
}

/// Magma over water in a 1280 x 720 cave with ice pillars, about 45,000 particles at
/// spacing 4: rock and steam form where magma meets water, the pillars melt in the magma.
pub fn reacting() -> Scene {
    let mut s = cave_with_ice("reacting", 60_000);
    let x = (s.interior.x0, s.interior.x1);
    pool(&mut s.world, mat("water"), Rect { x0: x.0, y0: 470, x1: x.1, y1: 716 }, 4.0, None);
    pool(&mut s.world, mat("magma"), Rect { x0: x.0, y0: 230, x1: x.1, y1: 468 }, 4.0, None);
    s
}

/// A water pool 140 layers deep in a 1280 x 720 cave with ice pillars (heat runs every tick),
/// about 46,000 particles.
pub fn heat() -> Scene {
    let mut s = cave_with_ice("heat", 60_000);
    let x = (s.interior.x0, s.interior.x1);
    pool(&mut s.world, mat("water"), Rect { x0: x.0, y0: 230, x1: x.1, y1: 716 }, 4.0, None);
    s
}

/// A lake 150 layers deep and 1236 px wide at the rest packing, left alone, in a box with room
/// above it for a ship (the level-scale issue asks it to rest within 3 % of the packing's height
/// and fall asleep; docs/bench/README.md says how far it is from that).
pub fn lake() -> Scene {
    let (layers, width) = (150, 308);
    let inner_w = hex_width(width).ceil() as u32;
    let inner_h = (layers as f32 * ROW) as u32 + 80;
    let mut s =
        empty("lake", inner_w + 2 * WALL, inner_h + 2 * WALL, SimConfig::default(), layers * width + 64);
    let (x0, fy) = (s.interior.x0 as f32 + R, floor_y(s.interior));
    hex_block(&mut s.world, mat("water"), x0, fy, width, layers, None);
    s.rest_height = Some(rest_height(layers));
    s
}

/// The height of the resting hex packing of `layers` layers (px, floor to the top layer's top).
pub fn rest_height(layers: usize) -> f32 {
    (layers.max(1) - 1) as f32 * ROW + 2.0 * R
}
