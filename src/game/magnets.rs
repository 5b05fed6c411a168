//! Magnetism. Magnetic liquid "rushes toward the ship" and "gathers at switchable
//! electromagnets" (the talk): every ship pulls what is within its reach (the magnetic suit
//! pushes it away instead), and each electromagnet that is on, fixed in the cave, pulls it to
//! itself, harder the closer, so the liquid collects round the coil and stays there. A switch
//! wired to a magnet turns it over (`gates.rs`); the magnet's interactor ring keeps the liquid
//! off the coil itself.

use bevy_ecs::prelude::*;
use glam::Vec2;

use super::EntityKind;
use super::interactors::{Ring, spawn_standing};
use super::particles::Particles;
use super::resources::{StableId, TICK_DT};
use super::schedule::TickSet;
use super::ship::Body;
use super::state::{StateComponent, StateRegistry};
use super::suits::{SuitKind, Wearing};
use crate::level::{EntitySpec, Level};
use crate::sim::MaterialId;

/// A magnet's coil: a ring of interactors this wide around its centre.
pub const MAGNET_RADIUS: f32 = 7.0;
const MAGNET_RING: Ring = Ring { radius: MAGNET_RADIUS, count: 8, each: 2.5 };
/// The ship's pull on magnetic liquid: reach (px) and acceleration at the ship (px/s²),
/// falling linearly to nothing at the reach; the magnetic suit pushes as hard.
pub const MAGNET_REACH: f32 = 120.0;
pub const MAGNET_PULL: f32 = 900.0;
/// An electromagnet's pull, likewise: stronger and wider than the ship's, so liquid a magnet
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
        magnetism
            .in_set(TickSet::Prepare)
            .after(super::interactors::follow_entities)
            .before(super::particles::run_emitters),
    );
}

/// Prepare set: the ships and the magnets that are on, in stable-id order, push or pull the
/// magnetic liquid near them, in one pass over the particles.
fn magnetism(
    magnetic: Res<Magnetic>,
    mut particles: ResMut<Particles>,
    ships: Query<(&StableId, &Body, &Wearing)>,
    magnets: Query<(&StableId, &Electromagnet, &Body)>,
) {
    let Some(magnetic) = magnetic.0 else { return };
    if particles.0.count_by_material()[magnetic.index()] == 0 {
        return;
    }
    let ship_pull = |w: &Wearing| if w.suit == Some(SuitKind::Magnetic) { MAGNET_PULL } else { -MAGNET_PULL };
    let mut sources: Vec<(StableId, (Vec2, f32, f32))> = ships
        .iter()
        .map(|(id, body, wearing)| (*id, (body.pos, MAGNET_REACH, ship_pull(wearing) * TICK_DT)))
        .chain(
            magnets
                .iter()
                .filter(|(_, m, _)| m.on)
                .map(|(id, _, body)| (*id, (body.pos, ELECTROMAGNET_REACH, -ELECTROMAGNET_PULL * TICK_DT))),
        )
        .collect();
    sources.sort_by_key(|(id, _)| *id);
    let pushes: Vec<(Vec2, f32, f32)> = sources.into_iter().map(|(_, push)| push).collect();
    particles.0.push_material(magnetic, &pushes);
}
