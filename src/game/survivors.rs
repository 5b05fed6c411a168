//! Survivors (the talk's "Shooter overview": a cave-rescue shooter): they stand where the level
//! puts them (on the floor below, if it puts them in the air) until the ship's claw takes them
//! (the grab button held while the ship's interactors touch theirs), or magma, toxic gas, fire,
//! a missile or an enemy's shot reaches their own interactors. They are coupled: a flood or a
//! blast carries them off; a slope, still water or a trickle does not.
//! Every rescue and loss is a message, and both come from interactor contacts only.

use bevy_ecs::message::MessageRegistry;
use bevy_ecs::prelude::*;
use glam::Vec2;

use super::EntityKind;
use super::coupling::Coupled;
use super::flight::{fall, slide};
use super::interactors::{EntityHit, Interactors, Ring, Touched, spawn_standing};
use super::particles::Particles;
use super::resources::{StableId, TICK_DT, TickInput};
use super::schedule::TickSet;
use super::ship::Body;
use super::state::{StateComponent, StateRegistry};
use crate::input::button;
use crate::level::{EntitySpec, Level};
use crate::sim::MaterialId;

/// A survivor's body: a ring of interactors this wide around its centre.
pub const SURVIVOR_RADIUS: f32 = 5.0;
const SURVIVOR_RING: Ring = Ring { radius: SURVIVOR_RADIUS, count: 6, each: 2.5 };
/// How far a survivor's centre stands off the floor: its ring and the ring's particles.
const STANDING: f32 = SURVIVOR_RADIUS + 2.5;
/// A survivor's mass in water particles: half the ship's.
const SURVIVOR_MASS: f32 = 100.0;
/// Fraction of a falling survivor's speed lost per second to the air.
const SURVIVOR_DRAG: f32 = 0.5;
/// The deceleration (px/s²) friction gives a survivor on the ground. On level 1's basin floor,
/// where the spring's water runs, the water pushed one at up to about 500 px/s², and a jet
/// pushes at 800 and more: the first leaves them standing, a jet, a flood or a blast does not.
const GRIP: f32 = 540.0;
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
        let survivor = (Survivor { state: SurvivorState::Waiting }, Coupled { mass: SURVIVOR_MASS });
        spawn_standing(world, Vec2::new(pos.0, pos.1), SURVIVOR_RING, EntityKind::Survivor, survivor);
    }
    schedule.add_systems((
        stand
            .in_set(TickSet::Prepare)
            .after(super::pods::pod_motion)
            .before(super::interactors::follow_entities),
        rescue_and_loss.in_set(TickSet::Rules).after(super::rules::overheat),
    ));
}

/// Prepare set: a waiting survivor in the air falls; one on the ground stands upright (gravity
/// does not slide them down a slope) and friction takes `GRIP` px/s² off what the particles
/// push into them, so only a push harder than that (a flood, a blast) moves them.
fn stand(particles: Res<Particles>, mut survivors: Query<(&Survivor, &mut Body)>) {
    let field = particles.0.field();
    for (_, mut body) in survivors.iter_mut().filter(|(s, _)| s.state == SurvivorState::Waiting) {
        if field.push_out(body.pos, STANDING + 1.0).is_none() {
            fall(field, &mut body, STANDING, SURVIVOR_DRAG);
            continue;
        }
        body.prev_pos = body.pos;
        let speed = body.vel.length();
        body.vel = body.vel.normalize_or_zero() * (speed - GRIP * TICK_DT).max(0.0);
        slide(field, &mut body, STANDING);
    }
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
