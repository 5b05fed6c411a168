//! Electromagnets (the talk: magnetic liquid "gathers at switchable electromagnets"): fixed in
//! the cave, each one that is on pulls the magnetic liquid within its reach toward it, harder
//! the closer, so the liquid collects round it and stays there. A switch wired to a magnet turns
//! it over (`gates.rs`). Their interactor ring keeps the liquid off the coil itself.

use bevy_ecs::prelude::*;
use glam::Vec2;

use super::EntityKind;
use super::interactors::{Ring, spawn_standing};
use super::particles::Particles;
use super::resources::{StableId, TICK_DT};
use super::schedule::TickSet;
use super::ship::Body;
use super::state::{StateComponent, StateRegistry};
use crate::level::{EntitySpec, Level};
use crate::sim::MaterialId;

/// A magnet's coil: a ring of interactors this wide around its centre.
pub const MAGNET_RADIUS: f32 = 7.0;
const MAGNET_RING: Ring = Ring { radius: MAGNET_RADIUS, count: 8, each: 2.5 };
/// A magnet's pull on magnetic liquid: reach (px) and acceleration at the coil (px/s²), falling
/// linearly to nothing at the reach. Stronger and wider than the ship's, so liquid a magnet
/// holds is not simply flown away with.
pub const ELECTROMAGNET_REACH: f32 = 160.0;
pub const ELECTROMAGNET_PULL: f32 = 1400.0;

/// An electromagnet and whether it is on.
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Electromagnet {
    pub on: bool,
}

impl StateComponent for Electromagnet {
    const NAME: &'static str = "Electromagnet";
}

/// The magnetic liquid's id, if the level's table has it.
#[derive(Resource, Clone, Copy, Debug)]
struct Magnetic(Option<MaterialId>);

pub fn install(world: &mut World, schedule: &mut Schedule, level: &Level) {
    world.resource_mut::<StateRegistry>().register::<Electromagnet>();
    let magnetic = world.resource::<Particles>().0.table().id("magnetic_liquid");
    world.insert_resource(Magnetic(magnetic));
    for spec in &level.file.entities {
        let EntitySpec::Magnet { pos, on, .. } = spec else { continue };
        let at = Vec2::new(pos.0, pos.1);
        spawn_standing(world, at, MAGNET_RING, EntityKind::Magnet, Electromagnet { on: *on });
    }
    schedule.add_systems(
        attract
            .in_set(TickSet::Prepare)
            .after(super::suits::magnetism)
            .before(super::particles::run_emitters),
    );
}

/// Prepare set: every magnet that is on pulls the magnetic liquid near it, in stable-id order.
fn attract(
    magnetic: Res<Magnetic>,
    mut particles: ResMut<Particles>,
    magnets: Query<(&StableId, &Electromagnet, &Body)>,
) {
    let Some(magnetic) = magnetic.0 else { return };
    let mut list: Vec<_> = magnets.iter().filter(|(_, m, _)| m.on).collect();
    if list.is_empty() || particles.0.count_by_material()[magnetic.index()] == 0 {
        return;
    }
    list.sort_by_key(|(id, ..)| **id);
    for (_, _, body) in list {
        particles.0.push_material(magnetic, body.pos, ELECTROMAGNET_REACH, -ELECTROMAGNET_PULL * TICK_DT);
    }
}
