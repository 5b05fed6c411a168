//! Explosives burn: every explosive particle that went off in the step leaves a particle of
//! fire where it was, so a chain reaction ends in a fireball. The fire kills the survivors it
//! reaches, heats the ship and the enemies it touches (all through their interactors), and
//! burns out in a fraction of a second: a blast kills what stands too close.

use bevy_ecs::prelude::*;
use glam::Vec2;

use super::particles::Particles;
use super::schedule::TickSet;
use crate::sim::MaterialId;

/// The material an explosion leaves, if the table has one.
#[derive(Resource, Clone, Copy)]
struct Fireball(Option<MaterialId>);

pub fn install(world: &mut World, schedule: &mut Schedule) {
    let fire = world.resource::<Particles>().0.table().id("fire");
    world.insert_resource(Fireball(fire));
    schedule.add_systems(
        burn.in_set(TickSet::Rules).after(super::enemies::damage).before(super::survivors::rescue_and_loss),
    );
}

/// Rules set: a fire particle, at rest, where each of the step's explosions went off (in the
/// particle world's slot order, so the same at any thread count). Past capacity the rest are
/// refused and counted like any spawn.
fn burn(mut particles: ResMut<Particles>, fireball: Res<Fireball>) {
    let Some(fire) = fireball.0 else { return };
    let sites: Vec<Vec2> = particles.0.explosions().iter().map(|e| e.pos).collect();
    for pos in sites {
        if particles.0.spawn(fire, pos, Vec2::ZERO).is_err() {
            break;
        }
    }
}
