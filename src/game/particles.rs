//! The particle world inside the ECS: a resource, the Step system that advances it, and the
//! level's pools and emitters that fill it. The step itself lives in `crate::sim`.

use bevy_ecs::prelude::*;
use glam::Vec2;

use super::EntityKind;
use super::resources::{IdAllocator, StableId, TICK_DT, TickCount};
use super::schedule::TickSet;
use super::state::{StateComponent, StateRegistry};
use crate::level::{Level, lattice_points};
use crate::sim::{MaterialId, ParticleWorld, SpawnError};

/// The simulation, owned by the ECS world so systems reach it in a defined order.
#[derive(Resource)]
pub struct Particles(pub ParticleWorld);

/// A level emitter: spawns `rate` particles per second between its start and stop ticks.
#[derive(Component, Clone, Debug, serde::Serialize, serde::Deserialize)]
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

impl StateComponent for Emitter {
    const NAME: &'static str = "Emitter";
    fn floats(&self) -> Vec<f32> {
        vec![self.pos.x, self.pos.y, self.vel.x, self.vel.y, self.rate, self.owed]
    }

    fn check(&self, sim: &ParticleWorld) -> Result<(), String> {
        if self.material.index() >= sim.table().len() {
            return Err(format!("material id {} is not in the table", self.material.0));
        }
        Ok(())
    }
}

/// The particle feature: the level's pools fill the world, its emitters become vents, and the
/// world steps once a tick.
pub fn install(world: &mut World, schedule: &mut Schedule, level: &Level) {
    world.resource_mut::<StateRegistry>().register::<Emitter>();
    let emitters = {
        let sim = &mut world.resource_mut::<Particles>().0;
        fill_pools(sim, level);
        emitters(level, sim)
    };
    for emitter in emitters {
        let id = world.resource_mut::<IdAllocator>().allocate();
        world.spawn((id, EntityKind::Vent, emitter));
    }
    schedule.add_systems((
        run_emitters.in_set(TickSet::Prepare).after(super::interactors::follow_entities),
        step_particles.in_set(TickSet::Step),
    ));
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

/// Step set: one 60 Hz tick of the particle world (all its substeps).
pub fn step_particles(mut particles: ResMut<Particles>) {
    particles.0.step();
}

/// Prepare set: each active emitter spawns what it owes this tick, emitters in stable-id order.
pub fn run_emitters(
    tick: Res<TickCount>,
    mut particles: ResMut<Particles>,
    mut emitters: Query<(&StableId, &mut Emitter)>,
) {
    let mut list: Vec<_> = emitters.iter_mut().collect();
    list.sort_by_key(|(id, _)| **id);
    for (_, mut e) in list {
        let active = tick.0 >= e.start_tick && e.stop_tick.is_none_or(|stop| tick.0 < stop);
        if !active {
            continue;
        }
        e.owed += e.rate * TICK_DT;
        let count = e.owed.floor();
        e.owed -= count;
        let diameter = 2.0 * particles.0.table().get(e.material).radius;
        let speed = e.vel.length();
        let along = e.vel.try_normalize().unwrap_or(Vec2::Y);
        let width = nozzle_width(e.rate, speed, diameter);
        for i in 0..count as u32 {
            // Golden-ratio spacing fills the nozzle evenly without a random number; particles
            // of one tick are staggered along the flow by where they would have been emitted.
            let across = (e.emitted as f32 * 0.618_034).fract() - 0.5;
            let back = speed.max(NOZZLE_SPEED_MIN) * TICK_DT * (i as f32 / count);
            e.emitted = e.emitted.wrapping_add(1);
            let pos = e.pos + along.perp() * (across * width) - along * back;
            if let Err(SpawnError::Full { .. }) = particles.0.spawn(e.material, pos, e.vel) {
                // Refusals are counted by the world; stop trying for this tick.
                break;
            }
        }
    }
}

/// Fills the level's pools; returns how many particles were refused for want of capacity.
pub fn fill_pools(world: &mut ParticleWorld, level: &Level) -> u64 {
    let before = world.refused_spawns();
    for pool in &level.file.pools {
        let Some(material) = world.table().id(&pool.material) else { continue };
        for p in lattice_points(&pool.shape, pool.spacing, &level.walls) {
            if world.spawn(material, p, Vec2::ZERO).is_err() {
                break;
            }
        }
    }
    world.refused_spawns() - before
}

/// The level's emitters as components (validation has checked their materials).
pub fn emitters(level: &Level, world: &ParticleWorld) -> Vec<Emitter> {
    level
        .file
        .emitters
        .iter()
        .filter_map(|e| {
            Some(Emitter {
                material: world.table().id(&e.material)?,
                pos: Vec2::new(e.pos.0, e.pos.1),
                vel: Vec2::new(e.velocity.0, e.velocity.1),
                rate: e.rate,
                start_tick: e.start_tick as u64,
                stop_tick: e.stop_tick.map(u64::from),
                owed: 0.0,
                emitted: 0,
            })
        })
        .collect()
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
