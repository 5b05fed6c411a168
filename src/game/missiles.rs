//! Missiles: fire launches one along the aim (or the nose) every `FIRE_INTERVAL` ticks while
//! held; each costs the ship a little heat. A missile is an entity with its own interactors; it
//! homes on the nearest enemy it sees (sight ray-marched on the distance field) and explodes on
//! touching a wall (the field, checked in steps shorter than its radius so it cannot pass
//! through a 1-px wall), a solid particle, a survivor or an enemy (their interactors), or at the
//! end of its life; it flies past gems, checkpoints and exits. The blast pushes and heats the
//! particles around it through the particle world's blast and laser hooks (so it detonates
//! explosives). Magma slows missiles; water does not.

use bevy_ecs::message::MessageRegistry;
use bevy_ecs::prelude::*;
use glam::Vec2;

use super::EntityKind;
use super::coupling::Coupled;
use super::enemies::Enemy;
use super::flight::{MAGMA_DRAG, Media, fly_straight, steer};
use super::interactors::{EntityHit, Interactors, Touched};
use super::particles::Particles;
use super::resources::{IdAllocator, StableId, TICK_DT, TickInput};
use super::rules::ShipHeat;
use super::schedule::TickSet;
use super::ship::{Body, MAX_SPEED, SHIP_RADIUS, Ship};
use super::state::{StateComponent, StateRegistry};
use super::suits::Wearing;
use crate::field::SignedField;
use crate::input::button;

pub const MISSILE_SPEED: f32 = 600.0;
pub const MISSILE_RADIUS: f32 = 3.0;
/// A missile's mass in water particles (it is coupled: a current or a blast knocks it off
/// course) and its motor's thrust, px/s², which brings it back to `MISSILE_SPEED` after water
/// has slowed it.
pub const MISSILE_MASS: f32 = 80.0;
pub const MISSILE_THRUST: f32 = 1800.0;
/// Ticks between missiles while fire is held.
pub const FIRE_INTERVAL: u32 = 12;
/// Ticks a missile flies before it explodes on its own.
pub const MISSILE_LIFE: u32 = 120;
/// Heat gauge one missile costs the ship.
pub const FIRE_HEAT: f32 = 0.02;
pub const BLAST_RADIUS: f32 = 40.0;
/// Speed change at the blast's centre, px/s.
pub const BLAST_IMPULSE: f32 = 900.0;
/// Energy the blast deposits in the particles nearest its centre (ignites explosives).
pub const BLAST_HEAT: f32 = 6000.0;
/// How far a missile looks for an enemy to home on, and how fast it turns toward one.
pub const HOMING_RANGE: f32 = 320.0;
pub const HOMING_TURN: f32 = 0.08;

#[derive(Component, Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Missile {
    pub owner: StableId,
    pub age: u32,
}

impl StateComponent for Missile {
    const NAME: &'static str = "Missile";
}

/// A ship's launcher: ticks until it may fire again.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Launcher {
    pub cooldown: u32,
}

impl StateComponent for Launcher {
    const NAME: &'static str = "Launcher";
}

/// A ship launched a missile.
#[derive(Message, Clone, Copy, Debug, PartialEq)]
pub struct Launched {
    pub missile: StableId,
    pub by: StableId,
}

/// A missile went off at `at` (`by` the ship that fired it).
#[derive(Message, Clone, Copy, Debug, PartialEq)]
pub struct Exploded {
    pub missile: StableId,
    pub by: StableId,
    pub at: Vec2,
}

pub fn install(world: &mut World, schedule: &mut Schedule) {
    let mut registry = world.resource_mut::<StateRegistry>();
    registry.register::<Missile>();
    registry.register::<Launcher>();
    MessageRegistry::register_message::<Exploded>(world);
    MessageRegistry::register_message::<Launched>(world);
    Media::install(world);
    let ships: Vec<Entity> = world.query_filtered::<Entity, With<Ship>>().iter(world).collect();
    for ship in ships {
        world.entity_mut(ship).insert(Launcher::default());
    }
    schedule.add_systems((
        launch.in_set(TickSet::Prepare).before(super::ship::ship_motion),
        fly.in_set(TickSet::Prepare)
            .after(super::ship::ship_motion)
            .before(super::interactors::follow_entities),
        (hit, explode)
            .chain()
            .in_set(TickSet::Rules)
            .after(super::rules::overheat)
            .before(super::survivors::rescue_and_loss),
    ));
}

/// What `launch` reads and writes of each ship.
type Launching = (
    &'static StableId,
    &'static Ship,
    &'static Body,
    &'static mut Launcher,
    &'static mut ShipHeat,
    Option<&'static Wearing>,
);

/// Prepare set: a ship holding fire launches a missile from its nose when its launcher is ready.
fn launch(
    mut commands: Commands,
    input: Res<TickInput>,
    mut ids: ResMut<IdAllocator>,
    mut particles: ResMut<Particles>,
    mut ships: Query<Launching>,
    mut launched: MessageWriter<Launched>,
) {
    let mut list: Vec<_> = ships.iter_mut().collect();
    list.sort_by_key(|(id, ..)| **id);
    for (id, ship, body, mut launcher, mut heat, wearing) in list {
        launcher.cooldown = launcher.cooldown.saturating_sub(1);
        let sprays = wearing.is_some_and(|w| !w.fires_missiles());
        if !input.0.pressed(button::FIRE) || launcher.cooldown > 0 || sprays {
            continue;
        }
        launcher.cooldown = FIRE_INTERVAL;
        let dir = Vec2::new(libm::cosf(ship.angle), libm::sinf(ship.angle));
        let pos = body.pos + dir * (SHIP_RADIUS + 2.0 * MISSILE_RADIUS);
        let ring = Interactors::ring(&mut particles.0, pos, 0.0, 0, MISSILE_RADIUS);
        heat.gauge += FIRE_HEAT;
        let missile = ids.allocate();
        launched.write(Launched { missile, by: *id });
        commands.spawn((
            missile,
            EntityKind::Missile,
            Missile { owner: *id, age: 0 },
            Body { pos, prev_pos: pos, vel: body.vel + dir * MISSILE_SPEED },
            ring,
            Coupled { mass: MISSILE_MASS },
        ));
    }
}

/// Prepare set: missiles fly straight, in steps shorter than their radius (one that reaches a
/// wall stops there and explodes in the rules set), turning toward the nearest enemy they see.
pub(super) fn fly(
    particles: Res<Particles>,
    mut missiles: Query<(&mut Missile, &mut Body)>,
    enemies: Query<(&StableId, &Enemy, &Body), Without<Missile>>,
) {
    let field = particles.0.field();
    let mut targets: Vec<(StableId, Vec2)> =
        enemies.iter().filter(|(_, e, _)| e.alive).map(|(id, _, b)| (*id, b.pos)).collect();
    targets.sort_by_key(|(id, _)| *id);
    for (mut missile, mut body) in &mut missiles {
        missile.age = missile.age.saturating_add(1);
        if let Some(target) = nearest_in_sight(field, body.pos, &targets) {
            body.vel = steer(body.vel, body.pos, target, HOMING_TURN);
        }
        // A missile never flies faster than it was launched (blasts and a read-back state
        // cannot make it tunnel or stall the steps).
        fly_straight(field, &mut body, MISSILE_RADIUS, MISSILE_SPEED + MAX_SPEED);
    }
}

/// `vel` after a tick of the motor: a missile slower than `MISSILE_SPEED` speeds up along its
/// heading (one stopped dead stays stopped: it has no heading).
fn motor(vel: Vec2) -> Vec2 {
    let speed = vel.length();
    if speed >= MISSILE_SPEED || speed == 0.0 {
        return vel;
    }
    vel * ((speed + MISSILE_THRUST * TICK_DT).min(MISSILE_SPEED) / speed)
}

/// The nearest target within `HOMING_RANGE` with no wall between it and `from` (sight
/// ray-marched on the distance field); the first in id order of equally near ones.
fn nearest_in_sight(field: &SignedField, from: Vec2, targets: &[(StableId, Vec2)]) -> Option<Vec2> {
    targets
        .iter()
        .map(|(_, p)| (from.distance(*p), *p))
        .filter(|(d, p)| *d <= HOMING_RANGE && field.sees(from, *p))
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, p)| p)
}

/// Rules set: what each missile touched: a wall (it stopped), a solid particle or another
/// entity (its interactors), magma (slows it), or its life ran out; the motor runs.
fn hit(
    particles: Res<Particles>,
    media: Res<Media>,
    mut touched: MessageReader<Touched>,
    mut hits: MessageReader<EntityHit>,
    mut missiles: Query<(&StableId, &Missile, &mut Body)>,
    mut exploded: MessageWriter<Exploded>,
) {
    let touched: Vec<Touched> = touched.read().filter(|t| t.kind == EntityKind::Missile).copied().collect();
    // Missiles burst on what they can harm, and fly past items.
    let hits: Vec<(StableId, StableId)> = hits
        .read()
        .filter_map(|h| h.with(EntityKind::Missile))
        .filter(|(_, _, kind)| matches!(kind, EntityKind::Survivor | EntityKind::Enemy))
        .map(|(m, other, _)| (m, other))
        .collect();
    let field = particles.0.field();
    let mut list: Vec<_> = missiles.iter_mut().collect();
    list.sort_by_key(|(id, ..)| **id);
    for (id, missile, mut body) in list {
        // Magma chokes the motor; anywhere else it makes up what water took.
        if media.slowed(&touched, *id) {
            body.vel *= 1.0 - MAGMA_DRAG;
        } else {
            body.vel = motor(body.vel);
        }
        let wall = field.push_out(body.pos, MISSILE_RADIUS).is_some();
        let entity = hits.iter().any(|(m, other)| m == id && *other != missile.owner);
        if wall || entity || media.stopped(&touched, *id) || missile.age >= MISSILE_LIFE {
            exploded.write(Exploded { missile: *id, by: missile.owner, at: body.pos });
        }
    }
}

/// Rules set: each explosion pushes and heats the particles around it, and the missile and its
/// interactors are removed.
pub(super) fn explode(
    mut commands: Commands,
    mut particles: ResMut<Particles>,
    mut exploded: MessageReader<Exploded>,
    mut missiles: Query<(Entity, &StableId, &mut Interactors), With<Missile>>,
) {
    for e in exploded.read() {
        particles.0.blast(e.at, BLAST_RADIUS, BLAST_IMPULSE);
        particles.0.heat_disc(e.at, BLAST_RADIUS * 0.5, BLAST_HEAT);
        if let Some((entity, _, mut ring)) = missiles.iter_mut().find(|(_, id, _)| **id == e.missile) {
            ring.release(&mut particles.0);
            commands.entity(entity).despawn();
        }
    }
}
