//! Two-way coupling: an entity feels the particles it touches through its interactors. The
//! contact stage already pushes the particles away from them; the sum of those pushes, reversed
//! (the momentum the particles were given), changes the entity's velocity in proportion to its
//! mass. Buoyancy, drag in water, and being carried along by a flood or a blast all come from
//! that one sum; magma, as heavy as it is viscous, also takes a share of the speed each tick it
//! touches (as it does from projectiles, more gently). The ship, pods, survivors and missiles
//! are coupled; turrets and crawlers grip the rock, and enemy shots only feel magma (`Media`).

use bevy_ecs::prelude::*;
use glam::Vec2;

use super::flight::Media;
use super::interactors::{Interactors, Touched};
use super::particles::Particles;
use super::resources::StableId;
use super::schedule::TickSet;
use super::ship::Body;
use super::state::{StateComponent, StateRegistry};

/// Most speed (px/s) the particles may add to an entity in one tick: a wall of water closing
/// on the ship shoves it hard, but never by more than a tick's worth of full thrust times ten.
pub const MAX_PUSH_SPEED: f32 = 150.0;
/// Fraction of a coupled entity's speed magma takes away per tick it touches it.
pub const MAGMA_VISCOSITY: f32 = 0.08;

/// An entity the particles move: its mass in particle masses (a water particle weighs 1).
#[derive(Component, Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Coupled {
    pub mass: f32,
}

impl StateComponent for Coupled {
    const NAME: &'static str = "Coupled";
    fn floats(&self) -> Vec<f32> {
        vec![self.mass]
    }
}

/// The coupling feature: after the step, the particles' push moves every coupled entity.
pub fn install(world: &mut World, schedule: &mut Schedule) {
    world.resource_mut::<StateRegistry>().register::<Coupled>();
    Media::install(world);
    schedule.add_systems(feel_particles.in_set(TickSet::Writeback).after(super::interactors::contacts));
}

/// The speed the particles gave an entity this tick: its interactors' pushes (in handle order,
/// so the sum never depends on the thread count) over its mass, at most `MAX_PUSH_SPEED`.
fn pushed(particles: &Particles, interactors: &Interactors, coupled: Coupled) -> Vec2 {
    let push: Vec2 = interactors.handles.iter().map(|h| particles.0.contacts(*h).push).sum();
    (push / coupled.mass).clamp_length_max(MAX_PUSH_SPEED)
}

/// Writeback set: each coupled entity's velocity takes the particles' push, and magma's drag.
pub fn feel_particles(
    particles: Res<Particles>,
    media: Res<Media>,
    mut touched: MessageReader<Touched>,
    mut entities: Query<(&StableId, &Coupled, &Interactors, &mut Body)>,
) {
    let touched: Vec<Touched> = touched.read().copied().collect();
    for (id, coupled, interactors, mut body) in &mut entities {
        body.vel += pushed(&particles, interactors, *coupled);
        if media.slowed(&touched, *id) {
            body.vel *= 1.0 - MAGMA_VISCOSITY;
        }
    }
}
