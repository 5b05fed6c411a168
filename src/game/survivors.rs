//! Survivors (the talk's "Shooter overview": a cave-rescue shooter): they stand where the level
//! puts them until the ship's claw takes them (the grab button held while the ship's
//! interactors touch theirs), or magma, toxic gas, fire, a missile or an enemy's shot reaches their
//! own interactors.
//! Every rescue and loss is a message, and both come from interactor contacts only.

use bevy_ecs::message::MessageRegistry;
use bevy_ecs::prelude::*;
use glam::Vec2;

use super::EntityKind;
use super::interactors::{EntityHit, Interactors, Ring, Touched, spawn_standing};
use super::particles::Particles;
use super::resources::{StableId, TickInput};
use super::schedule::TickSet;
use super::state::{StateComponent, StateRegistry};
use crate::input::button;
use crate::level::{EntitySpec, Level};
use crate::sim::MaterialId;

/// A survivor's body: a ring of interactors this wide around its centre.
pub const SURVIVOR_RADIUS: f32 = 5.0;
const SURVIVOR_RING: Ring = Ring { radius: SURVIVOR_RADIUS, count: 6, each: 2.5 };
/// What kills a survivor on touch.
const LETHAL: [&str; 3] = ["magma", "toxic_gas", "fire"];

#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum SurvivorState {
    Waiting,
    Rescued,
    Lost,
}

#[derive(Component, Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Survivor {
    pub state: SurvivorState,
}

impl StateComponent for Survivor {
    const NAME: &'static str = "Survivor";
}

/// The claw took a survivor aboard.
#[derive(Message, Clone, Copy, Debug, PartialEq)]
pub struct Rescued {
    pub survivor: StableId,
    pub by: StableId,
}

/// What killed a survivor.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Cause {
    /// Particles of this material touched them.
    Material(MaterialId),
    /// A missile hit them.
    Missile,
    /// An enemy's shot hit them.
    Shot,
}

/// A survivor died.
#[derive(Message, Clone, Copy, Debug, PartialEq)]
pub struct Lost {
    pub survivor: StableId,
    pub cause: Cause,
}

/// The materials that kill survivors, by id (resolved from the table once).
#[derive(Resource, Clone, Debug)]
pub(super) struct Lethal(Vec<MaterialId>);

pub fn install(world: &mut World, schedule: &mut Schedule, level: &Level) {
    world.resource_mut::<StateRegistry>().register::<Survivor>();
    MessageRegistry::register_message::<Rescued>(world);
    MessageRegistry::register_message::<Lost>(world);
    let lethal = {
        let table = world.resource::<Particles>().0.table();
        LETHAL.iter().filter_map(|name| table.id(name)).collect()
    };
    world.insert_resource(Lethal(lethal));
    for spec in &level.file.entities {
        let EntitySpec::Survivor { pos } = spec else { continue };
        let survivor = Survivor { state: SurvivorState::Waiting };
        spawn_standing(world, Vec2::new(pos.0, pos.1), SURVIVOR_RING, EntityKind::Survivor, survivor);
    }
    schedule.add_systems(rescue_and_loss.in_set(TickSet::Rules).after(super::rules::overheat));
}

/// Rules set: a waiting survivor touched by a grabbing ship is rescued; one touched by a lethal
/// material is lost. Either way their interactors leave the particle world.
#[allow(clippy::too_many_arguments)]
pub(super) fn rescue_and_loss(
    input: Res<TickInput>,
    lethal: Res<Lethal>,
    mut particles: ResMut<Particles>,
    mut hits: MessageReader<EntityHit>,
    mut touched: MessageReader<Touched>,
    mut survivors: Query<(&StableId, &mut Survivor, &mut Interactors)>,
    mut rescued: MessageWriter<Rescued>,
    mut lost: MessageWriter<Lost>,
) {
    let grabbing = input.0.pressed(button::GRAB);
    let met: Vec<(StableId, StableId, EntityKind)> =
        hits.read().filter_map(|h| h.with(EntityKind::Survivor)).collect();
    let claws: Vec<(StableId, StableId)> = met
        .iter()
        .filter(|(_, _, k)| *k == EntityKind::Ship && grabbing)
        .map(|(s, ship, _)| (*s, *ship))
        .collect();
    let mut harms: Vec<(StableId, Cause)> = touched
        .read()
        .filter(|t| t.kind == EntityKind::Survivor && t.count > 0 && lethal.0.contains(&t.material))
        .map(|t| (t.owner, Cause::Material(t.material)))
        .collect();
    harms.extend(met.iter().filter_map(|(s, _, k)| match k {
        EntityKind::Missile => Some((*s, Cause::Missile)),
        EntityKind::EnemyShot => Some((*s, Cause::Shot)),
        _ => None,
    }));
    let mut list: Vec<_> =
        survivors.iter_mut().filter(|(_, s, _)| s.state == SurvivorState::Waiting).collect();
    list.sort_by_key(|(id, ..)| **id);
    for (id, mut survivor, mut ring) in list {
        let outcome = match (harms.iter().find(|(s, _)| s == id), claws.iter().find(|(s, _)| s == id)) {
            (Some(&(_, cause)), _) => {
                lost.write(Lost { survivor: *id, cause });
                SurvivorState::Lost
            }
            (None, Some(&(_, by))) => {
                rescued.write(Rescued { survivor: *id, by });
                SurvivorState::Rescued
            }
            (None, None) => continue,
        };
        survivor.state = outcome;
        ring.release(&mut particles.0);
    }
}
