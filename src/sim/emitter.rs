//! Emitters (a level's vents, a scene's sources): spawn `rate` particles per second between a
//! start and a stop tick, spread across a nozzle whose width keeps them about a diameter apart.
//! Owned by whoever drives the world (the game's vent entities, the bench scenes); all state is
//! here, so the game hashes and snapshots it.

use super::material::MaterialId;
use super::world::{ParticleWorld, SpawnError};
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

    /// Whether it emits on `tick`.
    pub fn active(&self, tick: u64) -> bool {
        tick >= self.start_tick && self.stop_tick.is_none_or(|stop| tick < stop)
    }

    /// Spawns what it owes on `tick` (a tick of `dt` seconds) into `world`.
    pub fn emit(&mut self, world: &mut ParticleWorld, tick: u64, dt: f32) {
        if !self.active(tick) {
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
    use super::nozzle_width;

    #[test]
    fn the_nozzle_widens_so_a_fast_rate_keeps_particles_a_diameter_apart() {
        // 120 particles/s at 60 px/s, 4 px apart: 120 * 16 / 60 = 32 px wide.
        assert_eq!(nozzle_width(120.0, 60.0, 4.0), 32.0);
        assert_eq!(nozzle_width(10.0, 300.0, 4.0), 6.0);
        assert_eq!(nozzle_width(5000.0, 0.0, 4.0), 96.0);
    }
}
