//! Emitters (a level's vents, a scene's sources): spawn `rate` particles per second between a
//! start and a stop tick, spread across a nozzle whose width keeps them about a diameter apart.
//! A nozzle packed to twice the fluid's rest density is blocked: it spawns nothing that tick
//! (a vent into a closed chamber stops pouring instead of crushing it ever denser).
//! Owned by whoever drives the world (the game's vent entities, the bench scenes); all state is
//! here, so the game hashes and snapshots it.

use super::material::MaterialId;
use super::world::{ParticleWorld, SpawnError};
use crate::field::WallMap;
use glam::Vec2;

#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Emitter {
    pub material: MaterialId,
    pub pos: Vec2,
    pub vel: Vec2,
    pub rate: f32,
    pub start_tick: u64,
    pub stop_tick: Option<u64>,
    /// Fractional particles owed from earlier ticks.
    pub owed: f32,
    /// Particles emitted so far; spreads them across the nozzle deterministically.
    pub emitted: u64,
}

/// Narrowest nozzle, px.
const NOZZLE_MIN: f32 = 6.0;
/// Widest nozzle, px: a high rate at a low speed makes a wide curtain, not a crush of particles.
const NOZZLE_MAX: f32 = 96.0;
/// Slowest speed the nozzle is sized for, px/s (a still emitter would stack particles).
const NOZZLE_SPEED_MIN: f32 = 30.0;

/// How far past the nozzle's ends, in diameters, the region whose crowding blocks it reaches.
const BLOCK_MARGIN: f32 = 2.0;
/// How many times the rest packing's particles in that region block the nozzle.
const BLOCK_DENSITY: f32 = 2.0;

/// Each emitter in `emitters`, in order, spawns what it owes on `tick` (a tick of `dt` seconds),
/// unless its nozzle is blocked (counted on the world before any of them spawns).
pub fn emit_all(emitters: &mut [&mut Emitter], world: &mut ParticleWorld, tick: u64, dt: f32) {
    let active: Vec<usize> = (0..emitters.len()).filter(|&i| emitters[i].active(tick)).collect();
    if active.is_empty() {
        return;
    }
    let regions: Vec<(Vec2, f32, f32)> = active.iter().map(|&i| emitters[i].region(world)).collect();
    let crowds = world.crowding(&regions.iter().map(|&(c, r, _)| (c, r)).collect::<Vec<_>>());
    for ((&i, crowd), (_, _, limit)) in active.iter().zip(crowds).zip(regions) {
        emitters[i].emit(world, tick, dt, crowd as f32 > limit);
    }
}

/// The free area (px²) of the disc of radius `r` at `centre`, sampled every other pixel each way.
fn free_area(walls: &WallMap, centre: Vec2, r: f32) -> f32 {
    let (x0, y0) = ((centre.x - r).floor() as i32, (centre.y - r).floor() as i32);
    let side = (2.0 * r).ceil() as i32 + 1;
    let mut free = 0;
    for y in (y0..y0 + side).step_by(2) {
        for x in (x0..x0 + side).step_by(2) {
            let inside = Vec2::new(x as f32 + 0.5, y as f32 + 0.5).distance_squared(centre) <= r * r;
            free += (inside && !walls.is_wall_i(x, y)) as u32;
        }
    }
    4.0 * free as f32
}

/// The nozzle width at which `rate` particles per second leaving at `speed` are spaced one
/// diameter apart: a stream of width w carries speed · w / d² particles per second.
fn nozzle_width(rate: f32, speed: f32, diameter: f32) -> f32 {
    (rate * diameter * diameter / speed.max(NOZZLE_SPEED_MIN)).clamp(NOZZLE_MIN, NOZZLE_MAX)
}

impl Emitter {
    /// An emitter running from tick 0 until `stop_tick`.
    pub fn new(material: MaterialId, pos: Vec2, vel: Vec2, rate: f32, stop_tick: Option<u64>) -> Emitter {
        Emitter { material, pos, vel, rate, start_tick: 0, stop_tick, owed: 0.0, emitted: 0 }
    }

    /// The disc around the nozzle whose crowding blocks it (centre, radius) and how many
    /// particles in it do: `BLOCK_DENSITY` times a hexagonal packing one diameter apart over
    /// the disc's free pixels.
    fn region(&self, world: &ParticleWorld) -> (Vec2, f32, f32) {
        let d = 2.0 * world.table().get(self.material).radius;
        let r = 0.5 * nozzle_width(self.rate, self.vel.length(), d) + BLOCK_MARGIN * d;
        let rest = free_area(world.walls(), self.pos, r) / (0.866_025_4 * d * d);
        (self.pos, r, BLOCK_DENSITY * rest)
    }

    /// Whether it emits on `tick`.
    pub fn active(&self, tick: u64) -> bool {
        tick >= self.start_tick && self.stop_tick.is_none_or(|stop| tick < stop)
    }

    /// Spawns what it owes on `tick` (a tick of `dt` seconds) into `world`; blocked, it owes
    /// nothing for the tick (no burst once the nozzle clears).
    fn emit(&mut self, world: &mut ParticleWorld, tick: u64, dt: f32, blocked: bool) {
        if !self.active(tick) || blocked {
            return;
        }
        self.owed += self.rate * dt;
        let count = self.owed.floor();
        self.owed -= count;
        let diameter = 2.0 * world.table().get(self.material).radius;
        let speed = self.vel.length();
        let along = self.vel.try_normalize().unwrap_or(Vec2::Y);
        let width = nozzle_width(self.rate, speed, diameter);
        for i in 0..count as u32 {
            // Golden-ratio spacing fills the nozzle evenly without a random number; particles
            // of one tick are staggered along the flow by where they would have been emitted.
            let across = (self.emitted as f32 * 0.618_034).fract() - 0.5;
            let back = speed.max(NOZZLE_SPEED_MIN) * dt * (i as f32 / count);
            self.emitted = self.emitted.wrapping_add(1);
            let pos = self.pos + along.perp() * (across * width) - along * back;
            if let Err(SpawnError::Full { .. }) = world.spawn(self.material, pos, self.vel) {
                // Refusals are counted by the world; stop trying for this tick.
                break;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::SimConfig;
    use crate::sim::scenes::{self, R, mat};

    /// Particles a hexagonal packing one diameter apart puts in `rect`.
    fn rest_count(rect: crate::field::Rect) -> f32 {
        ((rect.x1 - rect.x0) * (rect.y1 - rect.y0)) as f32 / (0.866_025_4 * 4.0 * R * R)
    }

    #[test]
    fn a_nozzle_in_a_closed_box_stops_pouring_once_it_is_packed_twice_over() {
        let mut s = scenes::empty("closed", 80, 80, SimConfig::default(), 20_000);
        let centre = Vec2::new(40.0, 40.0);
        s.emitters.push(Emitter::new(mat("water"), centre, Vec2::new(0.0, 300.0), 10_000.0, None));
        for _ in 0..600 {
            s.step();
        }
        // Unblocked it would have spawned 100,000 (the world holds 20,000).
        let (n, rest) = (s.world.len() as f32, rest_count(s.interior));
        assert!(n > 1.5 * rest && n < 3.0 * rest, "{n} particles in a box that holds {rest} at rest");
        assert_eq!(s.world.refused_spawns(), 0);
        assert_eq!(s.world.nonfinite_count(), 0);
    }

    #[test]
    fn a_nozzle_under_a_pool_at_rest_keeps_pouring() {
        let mut s = scenes::empty("submerged", 200, 200, SimConfig::default(), 10_000);
        let (x0, floor) = (s.interior.x0 as f32 + R, s.interior.y1 as f32 - R);
        scenes::hex_block(&mut s.world, mat("water"), x0, floor, 45, 20, None);
        let x = (s.interior.x0 + s.interior.x1) as f32 * 0.5;
        s.emitters.push(Emitter::new(
            mat("water"),
            Vec2::new(x, floor - R),
            Vec2::new(0.0, -60.0),
            120.0,
            None,
        ));
        let before = s.world.len();
        for _ in 0..300 {
            s.step();
        }
        assert!(s.world.len() - before >= 590, "it poured {} of 600", s.world.len() - before);
    }

    #[test]
    fn the_free_area_of_a_disc_leaves_out_the_walls() {
        let (walls, _) = scenes::boxed(100, 100);
        let open = free_area(&walls, Vec2::new(50.0, 50.0), 20.0);
        let pi_r2 = std::f32::consts::PI * 400.0;
        assert!((open - pi_r2).abs() < 0.05 * pi_r2, "{open} against {pi_r2}");
        // At the floor's surface, half the disc is rock.
        let floor = free_area(&walls, Vec2::new(50.0, (100 - scenes::WALL) as f32), 20.0);
        assert!((floor - 0.5 * pi_r2).abs() < 0.08 * pi_r2, "{floor} against half of {pi_r2}");
    }

    #[test]
    fn the_nozzle_widens_so_a_fast_rate_keeps_particles_a_diameter_apart() {
        // 120 particles/s at 60 px/s, 4 px apart: 120 * 16 / 60 = 32 px wide.
        assert_eq!(nozzle_width(120.0, 60.0, 4.0), 32.0);
        assert_eq!(nozzle_width(10.0, 300.0, 4.0), 6.0);
        assert_eq!(nozzle_width(5000.0, 0.0, 4.0), 96.0);
    }
}
