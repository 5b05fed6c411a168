//! Missiles: fire launches one along the aim (or the nose) every `FIRE_INTERVAL` ticks while
//! held; each costs the ship a little heat. A missile is an entity with its own interactors: it
//! explodes on touching a wall (the distance field, checked in steps shorter than its radius so
//! it cannot pass through a 1-px wall), a solid particle or a survivor (its interactors), or at
//! the end of its life; it flies past gems, checkpoints and exits. The blast pushes and heats the particles around it through the
//! particle world's blast and laser hooks (so it detonates explosives), and kills survivors it
//! touched. Magma slows missiles; water does not.

use bevy_ecs::message::MessageRegistry;
use bevy_ecs::prelude::*;
use glam::Vec2;

use super::EntityKind;
use super::interactors::{EntityHit, Interactors, Touched};
use super::particles::Particles;
use super::resources::{IdAllocator, StableId, TICK_DT, TickInput};
use super::rules::ShipHeat;
use super::schedule::TickSet;
use super::ship::{Body, MAX_SPEED, SHIP_RADIUS, Ship};
use super::state::{StateComponent, StateRegistry};
use crate::input::button;
use crate::sim::{MaterialId, Phase};

pub const MISSILE_SPEED: f32 = 600.0;
pub const MISSILE_RADIUS: f32 = 3.0;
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
/// Fraction of a missile's speed magma takes away per tick it touches it.
const MAGMA_DRAG: f32 = 0.25;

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

/// The material ids that slow missiles and those that stop them (solids).
#[derive(Resource, Clone, Debug)]
pub(super) struct MissileMedia {
    slow: Vec<MaterialId>,
    solid: Vec<MaterialId>,
}

pub fn install(world: &mut World, schedule: &mut Schedule) {
    let mut registry = world.resource_mut::<StateRegistry>();
    registry.register::<Missile>();
    registry.register::<Launcher>();
    MessageRegistry::register_message::<Exploded>(world);
    MessageRegistry::register_message::<Launched>(world);
    let media = {
        let table = world.resource::<Particles>().0.table();
        let solid = table.iter().filter(|(_, m)| m.phase == Phase::Solid).map(|(id, _)| id).collect();
        MissileMedia { slow: table.id("magma").into_iter().collect(), solid }
    };
    world.insert_resource(media);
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

/// Prepare set: a ship holding fire launches a missile from its nose when its launcher is ready.
fn launch(
    mut commands: Commands,
    input: Res<TickInput>,
    mut ids: ResMut<IdAllocator>,
    mut particles: ResMut<Particles>,
    mut ships: Query<(&StableId, &Ship, &Body, &mut Launcher, &mut ShipHeat)>,
    mut launched: MessageWriter<Launched>,
) {
    let mut list: Vec<_> = ships.iter_mut().collect();
    list.sort_by_key(|(id, ..)| **id);
    for (id, ship, body, mut launcher, mut heat) in list {
        launcher.cooldown = launcher.cooldown.saturating_sub(1);
        if !input.0.pressed(button::FIRE) || launcher.cooldown > 0 {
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
        ));
    }
}

/// Prepare set: missiles fly straight, in steps shorter than their radius; one that reaches a
/// wall stops there (and explodes in the rules set).
fn fly(particles: Res<Particles>, mut missiles: Query<(&mut Missile, &mut Body)>) {
    let field = particles.0.field();
    for (mut missile, mut body) in &mut missiles {
        missile.age = missile.age.saturating_add(1);
        body.prev_pos = body.pos;
        // A missile never flies faster than it was launched (blasts and a read-back state
        // cannot make it tunnel or stall the steps).
        body.vel = body.vel.clamp_length_max(MISSILE_SPEED + MAX_SPEED);
        let travel = body.vel * TICK_DT;
        let steps = (travel.length() / MISSILE_RADIUS).ceil().max(1.0) as u32;
        for _ in 0..steps {
            if field.push_out(body.pos, MISSILE_RADIUS).is_some() {
                body.vel = Vec2::ZERO;
                break;
            }
            body.pos += travel / steps as f32;
        }
    }
}

/// Rules set: what each missile touched: a wall (it stopped), a solid particle or another
/// entity (its interactors), magma (slows it), or its life ran out.
fn hit(
    particles: Res<Particles>,
    media: Res<MissileMedia>,
    mut touched: MessageReader<Touched>,
    mut hits: MessageReader<EntityHit>,
    mut missiles: Query<(&StableId, &Missile, &mut Body)>,
    mut exploded: MessageWriter<Exploded>,
) {
    let touched: Vec<Touched> = touched.read().filter(|t| t.kind == EntityKind::Missile).copied().collect();
    // Missiles burst on what they can harm (survivors, for now), and fly past items.
    let hits: Vec<(StableId, StableId)> = hits
        .read()
        .filter_map(|h| h.with(EntityKind::Missile))
        .filter(|(_, _, kind)| *kind == EntityKind::Survivor)
        .map(|(m, other, _)| (m, other))
        .collect();
    let field = particles.0.field();
    let mut list: Vec<_> = missiles.iter_mut().collect();
    list.sort_by_key(|(id, ..)| **id);
    for (id, missile, mut body) in list {
        let mine = |m: &[MaterialId]| {
            touched.iter().any(|t| t.owner == *id && t.count > 0 && m.contains(&t.material))
        };
        if mine(&media.slow) {
            body.vel *= 1.0 - MAGMA_DRAG;
        }
        let wall = field.push_out(body.pos, MISSILE_RADIUS).is_some();
        let entity = hits.iter().any(|(m, other)| m == id && *other != missile.owner);
        if wall || entity || mine(&media.solid) || missile.age >= MISSILE_LIFE {
            exploded.write(Exploded { missile: *id, by: missile.owner, at: body.pos });
        }
    }
}

/// Rules set: each explosion pushes and heats the particles around it, and the missile and its
/// interactors are removed.
fn explode(
    mut commands: Commands,
    mut particles: ResMut<Particles>,
    mut exploded: MessageReader<Exploded>,
    missiles: Query<(Entity, &StableId, &Interactors), With<Missile>>,
) {
    for e in exploded.read() {
        particles.0.blast(e.at, BLAST_RADIUS, BLAST_IMPULSE);
        particles.0.heat_disc(e.at, BLAST_RADIUS * 0.5, BLAST_HEAT);
        if let Some((entity, _, ring)) = missiles.iter().find(|(_, id, _)| **id == e.missile) {
            for h in &ring.handles {
                particles.0.despawn(*h);
            }
            commands.entity(entity).despawn();
        }
    }
}
