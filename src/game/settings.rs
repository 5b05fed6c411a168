//! The simulation settings a level runs at: the fewest substeps that hold its content
//! (docs/bench/settings.md gives the rule and the measured table it comes from). Three things
//! need substeps. A resting pile compresses with depth, and too few substeps crush it (pairs
//! closer than 0.4 diameters, or no rest). A particle moves at most `max_step` radii a
//! substep, so too few substeps slow the fastest thing the level throws, pours or drops. And
//! reactions and explosives run per substep, their rates tuned at `REACTIVE_SUBSTEPS`.

use bevy_ecs::prelude::Resource;
use serde::Serialize;

use crate::field::WallMap;
use crate::level::{Emitter, EntitySpec, Level, Pool, Shape};
use crate::sim::{Material, MaterialTable, Phase, SimConfig};

use super::coupling::MAX_PUSH_SPEED;
use super::suits::SPRAY_SPEED;

/// The closest two particles of a pile at rest may come, in diameters, for it to hold.
pub const CLOSEST_PAIR: f32 = 0.4;
/// The deepest pile (in layers of the rest packing) each substep count holds at rest with no
/// pair closer than 0.4 diameters (`bench sim --scenes settling`, docs/bench/settings.md).
pub const HOLDS: [(u32, f32); 6] = [(1, 6.0), (2, 20.0), (3, 50.0), (4, 100.0), (5, 150.0), (6, 200.0)];
/// Beyond the table: the most substeps a level runs at.
pub const MAX_SUBSTEPS: u32 = 8;
/// The substeps a level whose materials react or explode needs: the count their rates and
/// ignition were tuned at. At 2, level 5's missile no longer sets off its powder, and the
/// magma-lit gas fuse case leaves 250 particles of gas where it allows 20 (the corpus).
pub const REACTIVE_SUBSTEPS: u32 = 4;
/// The fastest fall the rule pays for (px/s, what a 310 px drop reaches): the speed cap the
/// levels were made at (4 substeps). A longer fall ends at it, a terminal speed; paying for
/// level 4's 600 px fall in full would take 7 substeps, 75 % more step.
pub const TERMINAL_SPEED: f32 = 432.0;

/// What the level was picked for, reported by `--stats-json`.
#[derive(Clone, Debug, PartialEq, Serialize, Resource)]
pub struct Settings {
    pub substeps: u32,
    /// The deepest pile the level can make, and the substeps it needs.
    pub deepest: Option<Pile>,
    pub depth_substeps: u32,
    /// The fastest a particle must be able to move (px/s), and the substeps that allows it.
    pub fastest_speed: f32,
    pub speed_substeps: u32,
    /// Whether the level's materials react or explode, and the substeps that needs.
    pub reactive: bool,
    pub reactive_substeps: u32,
}

impl Settings {
    /// The fixed default the levels ran at before settings were picked: 4 substeps.
    pub fn default_for(level: &Level, table: &MaterialTable) -> Settings {
        Settings { substeps: SimConfig::default().substeps, ..pick(level, table) }
    }

    /// The particle world's configuration at these settings.
    pub fn config(&self) -> SimConfig {
        SimConfig { substeps: self.substeps, ..SimConfig::default() }
    }
}

/// The fewest substeps that hold `level`'s deepest pile, move its fastest particle and run
/// its reactions as tuned (its materials from `table`, the level's own cut).
pub fn pick(level: &Level, table: &MaterialTable) -> Settings {
    let base = SimConfig::default();
    let deepest = deepest_pile(level, table);
    let fastest_speed = fastest_speed(level, table, &base);
    let radius = table.iter().map(|(_, m)| m.radius).fold(f32::INFINITY, f32::min);
    let depth_substeps = substeps_for_depth(deepest.as_ref().map_or(0.0, |p| p.layers));
    let speed_substeps = substeps_for_speed(fastest_speed, radius, &base);
    let reactive = !table.reactions().is_empty() || table.iter().any(|(_, m)| m.explosive.is_some());
    let reactive_substeps = if reactive { REACTIVE_SUBSTEPS } else { 1 };
    let substeps = depth_substeps.max(speed_substeps).max(reactive_substeps);
    Settings { substeps, deepest, depth_substeps, fastest_speed, speed_substeps, reactive, reactive_substeps }
}

/// The fewest substeps whose resting piles hold `layers` (`HOLDS`).
pub fn substeps_for_depth(layers: f32) -> u32 {
    HOLDS.iter().find(|(_, holds)| layers <= *holds).map_or(MAX_SUBSTEPS, |(s, _)| *s)
}

/// The fewest substeps at which a particle of `radius` may move at `speed`.
pub fn substeps_for_speed(speed: f32, radius: f32, base: &SimConfig) -> u32 {
    let per_substep = base.max_step * radius * base.tick_hz;
    ((speed / per_substep).ceil() as u32).clamp(1, MAX_SUBSTEPS)
}

/// Does `m` settle into a pile under gravity (a liquid, or a solid that is not rigid: powder)?
fn settles(m: &Material) -> bool {
    m.gravity_scale > 0.0 && (m.phase == Phase::Liquid || (m.phase == Phase::Solid && !m.rigid))
}

/// A pile a level can make: how deep (layers, weighted by the material's gravity: pressure
/// scales with it), of what, and how wide (px).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Pile {
    pub layers: f32,
    pub material: String,
    pub width: f32,
}

/// The deepest pile: each pool as laid out, deepened by what the emitters over it pour in, and
/// what each emitter piles up elsewhere; `None` when nothing settles.
fn deepest_pile(level: &Level, table: &MaterialTable) -> Option<Pile> {
    let settling = |name: &str| table.id(name).map(|id| table.get(id)).filter(|m| settles(m));
    let pours = |e: &&Emitter, pool: &Pool| settling(&e.material).is_some() && pours_into(e, pool);
    let pile = |layers: f32, m: &Material, width: f32| Pile {
        layers: layers * m.gravity_scale,
        material: m.name.clone(),
        width,
    };
    let pools = level.file.pools.iter().filter_map(|pool| {
        let m = settling(&pool.material)?;
        let pouring: Vec<&Emitter> = level.file.emitters.iter().filter(|e| pours(e, pool)).collect();
        Some(pile(filled_pool(pool, m, &pouring), m, pool_width(pool)))
    });
    let elsewhere = level.file.emitters.iter().filter_map(|e| {
        let m = settling(&e.material)?;
        let lands_in_pool = level.file.pools.iter().any(|p| pours(&e, p));
        let (layers, width) = emitter_pile(&level.walls, e, m);
        (!lands_in_pool).then(|| pile(layers, m, width))
    });
    pools.chain(elsewhere).fold(None, |deepest: Option<Pile>, p| match deepest {
        Some(d) if d.layers >= p.layers => Some(d),
        _ => Some(p),
    })
}

/// A pool's layers once the emitters over it have poured in: what they make spread over its
/// width, the pile rising at most to the highest nozzle (which then blocks).
fn filled_pool(pool: &Pool, m: &Material, pouring: &[&Emitter]) -> f32 {
    let own = pool_layers(pool, m);
    let bottom = bounds(&pool.shape).1.1;
    let per_layer = pool_width(pool) / (2.0 * m.radius);
    let poured: f32 = pouring.iter().map(|e| emitted(e).map_or(f32::INFINITY, |n| n / per_layer)).sum();
    let to_nozzle = pouring.iter().map(|e| (bottom - e.pos.1) / row(m)).fold(0.0, f32::max);
    own + poured.min((to_nozzle - own).max(0.0))
}

/// The rest packing's row height.
fn row(m: &Material) -> f32 {
    3f32.sqrt() * m.radius
}

/// Layers of the rest packing a pool's particles make: its lattice holds `h / spacing²`
/// particles per pixel of width, a hex layer `1 / diameter`.
fn pool_layers(pool: &Pool, m: &Material) -> f32 {
    let (lo, hi) = bounds(&pool.shape);
    (hi.1 - lo.1) * 2.0 * m.radius / (pool.spacing * pool.spacing)
}

fn pool_width(pool: &Pool) -> f32 {
    let (lo, hi) = bounds(&pool.shape);
    (hi.0 - lo.0).max(1.0)
}

/// Is the emitter's nozzle over the pool (within its width, above its top)?
fn pours_into(e: &Emitter, pool: &Pool) -> bool {
    let (lo, hi) = bounds(&pool.shape);
    (lo.0..=hi.0).contains(&e.pos.0) && e.pos.1 <= lo.1
}

/// Particles an emitter makes over the level; `None` when it never stops.
fn emitted(e: &Emitter) -> Option<f32> {
    let stop = e.stop_tick?;
    Some(e.rate * stop.saturating_sub(e.start_tick) as f32 / 60.0)
}

/// The pile an emitter makes where it lands outside every pool: its particles spread over the
/// free floor under the nozzle, at most up to the nozzle (which then blocks). Layers and width.
fn emitter_pile(walls: &WallMap, e: &Emitter, m: &Material) -> (f32, f32) {
    let (x, floor) = floor_below(walls, e.pos.0, e.pos.1);
    let to_nozzle = (floor as f32 - e.pos.1).max(0.0) / row(m);
    let width = free_run(walls, x, floor.saturating_sub(1)).max(1) as f32;
    (emitted(e).map_or(to_nozzle, |n| (n * 2.0 * m.radius / width).min(to_nozzle)), width)
}

/// The first wall pixel straight down from (x, y) (the map's foot if none): column and row.
fn floor_below(walls: &WallMap, x: f32, y: f32) -> (u32, u32) {
    let (w, h) = (walls.width(), walls.height());
    let col = (x.max(0.0) as u32).min(w.saturating_sub(1));
    let from = (y.max(0.0) as u32).min(h);
    (col, (from..h).find(|&r| walls.is_wall(col, r)).unwrap_or(h))
}

/// How many free pixels run left and right of (x, y) along its row.
fn free_run(walls: &WallMap, x: u32, y: u32) -> u32 {
    if y >= walls.height() {
        return 0;
    }
    let free = |c: &u32| !walls.is_wall(*c, y);
    let right = (x..walls.width()).take_while(free).count() as u32;
    let left = (0..x).rev().take_while(free).count() as u32;
    left + right
}

/// The fastest a particle must move: an emitter's jet plus its fall to the floor, a pool's
/// fall to the floor under it (a gate holding it opens), each fall at most `TERMINAL_SPEED`;
/// the ship pushing fluid; and a suit's spray where the level has one.
fn fastest_speed(level: &Level, table: &MaterialTable, base: &SimConfig) -> f32 {
    let g =
        |name: &str| table.id(name).map_or(0.0, |id| table.get(id).gravity_scale.max(0.0)) * base.gravity.y;
    // Energy: a particle launched at `v0` is at sqrt(v0² + 2 g h) after a drop h.
    let fall =
        |v0: f32, g: f32, drop: f32| v0.max((v0 * v0 + 2.0 * g * drop.max(0.0)).sqrt().min(TERMINAL_SPEED));
    let drop_below = |x: f32, y: f32| floor_below(&level.walls, x, y).1 as f32 - y;
    let jets = level.file.emitters.iter().map(|e| {
        let v0 = e.velocity.0.hypot(e.velocity.1);
        fall(v0, g(&e.material), drop_below(e.pos.0, e.pos.1))
    });
    let pools = level.file.pools.iter().map(|p| {
        let (lo, hi) = bounds(&p.shape);
        fall(0.0, g(&p.material), drop_below((lo.0 + hi.0) / 2.0, hi.1))
    });
    let suits = level.file.entities.iter().any(|e| matches!(e, EntitySpec::Suit { .. }));
    let sprays = suits.then_some(SPRAY_SPEED);
    jets.chain(pools).chain([MAX_PUSH_SPEED]).chain(sprays).fold(0.0, f32::max)
}

/// A shape's bounding box: (min, max).
fn bounds(shape: &Shape) -> ((f32, f32), (f32, f32)) {
    match shape {
        Shape::Rect { min, max } => (*min, *max),
        Shape::Polygon { points } => {
            let lo = points.iter().fold((f32::INFINITY, f32::INFINITY), |a, p| (a.0.min(p.0), a.1.min(p.1)));
            let hi = points
                .iter()
                .fold((f32::NEG_INFINITY, f32::NEG_INFINITY), |a, p| (a.0.max(p.0), a.1.max(p.1)));
            (lo, hi)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_depth_rule_reads_the_table_and_goes_to_the_most_beyond_it() {
        assert_eq!(substeps_for_depth(0.0), 1);
        assert_eq!(substeps_for_depth(6.0), 1);
        assert_eq!(substeps_for_depth(6.5), 2);
        assert_eq!(substeps_for_depth(100.0), 4);
        assert_eq!(substeps_for_depth(100.5), 5);
        assert_eq!(substeps_for_depth(1e6), MAX_SUBSTEPS);
    }

    #[test]
    fn a_pool_fills_with_what_pours_in_up_to_the_nozzle() {
        let table = MaterialTable::shipped().unwrap();
        let water = table.get(table.id("water").unwrap());
        // 40 px deep at spacing 4 with 4 px particles: 10 layers, 100 particles a layer.
        let pool = Pool {
            material: "water".into(),
            shape: Shape::Rect { min: (0.0, 60.0), max: (400.0, 100.0) },
            spacing: 4.0,
        };
        let vent = |stop: Option<u32>| Emitter {
            material: "water".into(),
            pos: (200.0, 0.0),
            velocity: (0.0, 0.0),
            rate: 60.0,
            start_tick: 0,
            stop_tick: stop,
            name: None,
        };
        assert_eq!(filled_pool(&pool, water, &[]), 10.0);
        // 1,000 ticks at 60 a second: 1,000 particles, ten layers more.
        assert_eq!(filled_pool(&pool, water, &[&vent(Some(1_000))]), 20.0);
        // One that never stops fills to its nozzle, 100 px over the pool's foot.
        let to_nozzle = 100.0 / (3f32.sqrt() * 2.0);
        assert!((filled_pool(&pool, water, &[&vent(None)]) - to_nozzle).abs() < 1e-4);
    }
}
