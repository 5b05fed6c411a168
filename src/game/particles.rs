//! The particle world inside the ECS: a resource, the Step system that advances it, and the
//! level's pools and emitters that fill it. The step itself lives in `crate::sim`.

use bevy_ecs::prelude::*;
use glam::Vec2;

use super::EntityKind;
use super::resources::{IdAllocator, StableId, TICK_DT, TickCount};
use super::schedule::TickSet;
use super::state::{StateComponent, StateRegistry};
use crate::level::{Level, lattice_points};
use crate::sim::{self, ParticleWorld};

/// The simulation, owned by the ECS world so systems reach it in a defined order.
#[derive(Resource)]
pub struct Particles(pub ParticleWorld);

/// A level's vent: the sim's emitter as a component.
#[derive(Component, Clone, Debug, serde::Serialize, serde::Deserialize)]
#[serde(transparent)]
pub struct Emitter(pub sim::Emitter);

impl StateComponent for Emitter {
    const NAME: &'static str = "Emitter";
    fn floats(&self) -> Vec<f32> {
        let e = &self.0;
        vec![e.pos.x, e.pos.y, e.vel.x, e.vel.y, e.rate, e.owed]
    }

    fn check(&self, sim: &ParticleWorld) -> Result<(), String> {
        if self.0.material.index() >= sim.table().len() {
            return Err(format!("material id {} is not in the table", self.0.material.0));
        }
        Ok(())
    }
}

/// The particle feature: the level's pools fill the world, its emitters become vents, and the
/// world steps once a tick.
pub fn install(world: &mut World, schedule: &mut Schedule, level: &Level) {
    world.resource_mut::<StateRegistry>().register::<Emitter>();
    world.insert_resource(Frozen::default());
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

/// The editor's "Verlet update" switch: while set, the particle world holds still and the
/// rest of the game runs. Never set in play, so not game state.
#[derive(Resource, Default)]
pub struct Frozen(pub bool);

/// Step set: one 60 Hz tick of the particle world (all its substeps).
pub fn step_particles(mut particles: ResMut<Particles>, frozen: Res<Frozen>) {
    if !frozen.0 {
        particles.0.step();
    }
}

/// Prepare set: each active emitter spawns what it owes this tick, emitters in stable-id order.
pub fn run_emitters(
    tick: Res<TickCount>,
    mut particles: ResMut<Particles>,
    mut emitters: Query<(&StableId, &mut Emitter)>,
) {
    let mut list: Vec<_> = emitters.iter_mut().collect();
    list.sort_by_key(|(id, _)| **id);
    let mut vents: Vec<&mut sim::Emitter> = list.iter_mut().map(|(_, e)| &mut e.0).collect();
    sim::emit_all(&mut vents, &mut particles.0, tick.0, TICK_DT);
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
            Some(Emitter(sim::Emitter {
                start_tick: e.start_tick as u64,
                ..sim::Emitter::new(
                    world.table().id(&e.material)?,
                    Vec2::new(e.pos.0, e.pos.1),
                    Vec2::new(e.velocity.0, e.velocity.1),
                    e.rate,
                    e.stop_tick.map(u64::from),
                )
            }))
        })
        .collect()
}
