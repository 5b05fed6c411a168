//! Suits: pickups that change what the ship does. The magma and water suits make fire spray
//! their fluid from the nose (an emitter the ship carries) instead of launching missiles; the
//! inverter makes the gauge measure cold, so magma cools the ship and ice is deadly; the
//! magnetic suit turns the ship's pull on magnetic liquid into a push (`magnets.rs`). The ship
//! wears one suit at a time, the last it touched.

use bevy_ecs::message::MessageRegistry;
use bevy_ecs::prelude::*;
use glam::Vec2;

use super::EntityKind;
use super::interactors::{EntityHit, Interactors, Ring, spawn_standing};
use super::items::ship_touches;
use super::particles::{Emitter, Particles};
use super::resources::{StableId, TickInput};
use super::schedule::TickSet;
use super::ship::{Body, SHIP_RADIUS, Ship};
use super::state::{StateComponent, StateRegistry};
use crate::input::button;
pub use crate::level::SuitKind;
use crate::level::{EntitySpec, Level};
use crate::sim::{self, MaterialId};

const SUIT_RING: Ring = Ring { radius: 6.0, count: 5, each: 2.5 };
/// Particles a spray suit sprays per second while fire is held.
pub const SPRAY_RATE: f32 = 240.0;
/// Their speed out of the nose, px/s (the ship's own velocity is added).
pub const SPRAY_SPEED: f32 = 260.0;
/// Where they leave, from the ship's centre: clear of its interactors.
const SPRAY_OFFSET: f32 = SHIP_RADIUS + 8.0;
/// How much harder cold counts on the inverter's gauge than heat on the plain one: ice 30°
/// under the hull fills it about as fast as magma 1,180° over it heats a plain ship.
pub const COLD_GAIN: f32 = 40.0;

/// A suit lying in the cave until the ship touches it.
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct SuitPickup {
    pub suit: SuitKind,
}

impl StateComponent for SuitPickup {
    const NAME: &'static str = "SuitPickup";
}

/// The suit a ship wears (none at the level's start).
#[derive(Component, Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Wearing {
    pub suit: Option<SuitKind>,
}

impl Wearing {
    /// Whether fire still launches missiles (no spray suit on).
    pub fn fires_missiles(&self) -> bool {
        !matches!(self.suit, Some(SuitKind::Magma | SuitKind::Water))
    }

    pub fn inverted(&self) -> bool {
        self.suit == Some(SuitKind::Inverter)
    }
}

impl StateComponent for Wearing {
    const NAME: &'static str = "Wearing";
}

/// A ship put a suit on.
#[derive(Message, Clone, Copy, Debug, PartialEq)]
pub struct SuitTaken {
    pub ship: StableId,
    pub suit: SuitKind,
}

/// The materials the spray suits spray, by id (absent from a table without them).
#[derive(Resource, Clone, Copy, Debug)]
struct SuitMaterials {
    magma: Option<MaterialId>,
    water: Option<MaterialId>,
}

pub fn install(world: &mut World, schedule: &mut Schedule, level: &Level) {
    let mut registry = world.resource_mut::<StateRegistry>();
    registry.register::<SuitPickup>();
    registry.register::<Wearing>();
    MessageRegistry::register_message::<SuitTaken>(world);
    let table = world.resource::<Particles>().0.table();
    let materials = SuitMaterials { magma: table.id("magma"), water: table.id("water") };
    world.insert_resource(materials);
    let ships: Vec<Entity> = world.query_filtered::<Entity, With<Ship>>().iter(world).collect();
    for ship in ships {
        world.entity_mut(ship).insert(Wearing::default());
    }
    for spec in &level.file.entities {
        let EntitySpec::Suit { pos, suit } = spec else { continue };
        let at = Vec2::new(pos.0, pos.1);
        spawn_standing(world, at, SUIT_RING, EntityKind::Suit, SuitPickup { suit: *suit });
    }
    schedule.add_systems((
        spray
            .in_set(TickSet::Prepare)
            .after(super::interactors::follow_entities)
            .before(super::particles::run_emitters),
        take_suits.in_set(TickSet::Rules).after(super::items::collect_gems),
    ));
}

/// Rules set: a suit the ship touches is put on (replacing the one worn) and leaves the cave.
pub(super) fn take_suits(
    mut commands: Commands,
    mut hits: MessageReader<EntityHit>,
    mut particles: ResMut<Particles>,
    mut pickups: Query<(Entity, &StableId, &SuitPickup, &mut Interactors)>,
    mut ships: Query<(&StableId, &mut Wearing)>,
    mut taken: MessageWriter<SuitTaken>,
) {
    let mut touches = ship_touches(&mut hits, EntityKind::Suit);
    touches.sort();
    touches.dedup_by_key(|(suit, _)| *suit);
    for (suit_id, ship_id) in touches {
        let Some((entity, _, pickup, mut ring)) = pickups.iter_mut().find(|(_, id, ..)| **id == suit_id)
        else {
            continue;
        };
        let Some((_, mut wearing)) = ships.iter_mut().find(|(id, _)| **id == ship_id) else { continue };
        wearing.suit = Some(pickup.suit);
        taken.write(SuitTaken { ship: ship_id, suit: pickup.suit });
        ring.release(&mut particles.0);
        commands.entity(entity).despawn();
    }
}

/// Prepare set: a ship in a spray suit carries an emitter at its nose, spraying along the aim
/// while fire is held; out of one, it carries none.
fn spray(
    mut commands: Commands,
    input: Res<TickInput>,
    materials: Res<SuitMaterials>,
    mut ships: Query<(Entity, &Ship, &Body, &Wearing, Option<&mut Emitter>)>,
) {
    for (entity, ship, body, wearing, emitter) in &mut ships {
        let material = match wearing.suit {
            Some(SuitKind::Magma) => materials.magma,
            Some(SuitKind::Water) => materials.water,
            _ => None,
        };
        let Some(material) = material else {
            if emitter.is_some() {
                commands.entity(entity).remove::<Emitter>();
            }
            continue;
        };
        let dir = Vec2::new(libm::cosf(ship.angle), libm::sinf(ship.angle));
        let (pos, vel) = (body.pos + dir * SPRAY_OFFSET, body.vel + dir * SPRAY_SPEED);
        let rate = if input.0.pressed(button::FIRE) { SPRAY_RATE } else { 0.0 };
        match emitter {
            Some(mut e) if e.0.material == material => {
                (e.0.pos, e.0.vel, e.0.rate) = (pos, vel, rate);
            }
            _ => {
                commands.entity(entity).insert(Emitter(sim::Emitter::new(material, pos, vel, rate, None)));
            }
        }
    }
}
