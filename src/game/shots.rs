//! Enemy shots: a turret (`enemies.rs`) fires one at the ship every `SHOT_INTERVAL` ticks while
//! it sees it. A shot is a slow entity with one interactor: it pops on a wall (the distance
//! field), a solid particle, the ship (heating it; a spinning ship turns it back instead) or a
//! survivor (killing them, in `survivors.rs`), or at the end of its life. It flies through water
//! and barely through magma, and through other enemies and items.

use bevy_ecs::message::MessageRegistry;
use bevy_ecs::prelude::*;
use glam::Vec2;

use super::EntityKind;
use super::enemies::{Enemy, EnemyKind, SHOT_INTERVAL, TURRET_RADIUS, TURRET_RANGE};
use super::flight::{MAGMA_DRAG, Media, fly_straight};
use super::interactors::{EntityHit, Interactors, Touched};
use super::particles::Particles;
use super::resources::{IdAllocator, StableId};
use super::rules::{GAUGE_MAX, ShipHeat};
use super::schedule::TickSet;
use super::ship::{Body, Ship};
use super::spin::Spin;
use super::state::{StateComponent, StateRegistry};

pub const SHOT_SPEED: f32 = 150.0;
pub const SHOT_RADIUS: f32 = 3.0;
/// Ticks a shot flies before it fades.
pub const SHOT_LIFE: u32 = 240;
/// Gauge a shot adds to the ship it hits.
pub const SHOT_HEAT: f32 = 0.2;

#[derive(Component, Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Shot {
    /// The turret that fired it.
    pub by: StableId,
    pub age: u32,
}

impl StateComponent for Shot {
    const NAME: &'static str = "Shot";
}

/// A turret fired a shot.
#[derive(Message, Clone, Copy, Debug, PartialEq)]
pub struct ShotFired {
    pub shot: StableId,
    pub by: StableId,
}

/// A shot popped at `at`, on the ship `hit` if it hit one.
#[derive(Message, Clone, Copy, Debug, PartialEq)]
pub struct ShotPopped {
    pub shot: StableId,
    pub hit: Option<StableId>,
    pub at: Vec2,
}

/// What a shot needs of the ships it may hit.
type ShotTargets = (&'static StableId, &'static mut ShipHeat, &'static Body, &'static Spin);

/// A spinning ship turned a shot back.
#[derive(Message, Clone, Copy, Debug, PartialEq)]
pub struct ShotDeflected {
    pub shot: StableId,
    pub by: StableId,
}

pub fn install(world: &mut World, schedule: &mut Schedule) {
    world.resource_mut::<StateRegistry>().register::<Shot>();
    MessageRegistry::register_message::<ShotFired>(world);
    MessageRegistry::register_message::<ShotPopped>(world);
    MessageRegistry::register_message::<ShotDeflected>(world);
    schedule.add_systems((
        fire.in_set(TickSet::Prepare).after(super::enemies::crawl).before(super::missiles::fly),
        fly.in_set(TickSet::Prepare).after(super::missiles::fly).before(super::interactors::follow_entities),
        shot_hits.in_set(TickSet::Rules).after(super::rules::ship_heat).before(super::rules::overheat),
    ));
}

/// Prepare set: each live turret with its gun ready fires at the nearest ship it sees within
/// range.
fn fire(
    mut commands: Commands,
    mut ids: ResMut<IdAllocator>,
    mut particles: ResMut<Particles>,
    ships: Query<(&StableId, &Body), With<Ship>>,
    mut turrets: Query<(&StableId, &mut Enemy, &Body)>,
    mut fired: MessageWriter<ShotFired>,
) {
    let mut ships: Vec<(StableId, Vec2)> = ships.iter().map(|(id, b)| (*id, b.pos)).collect();
    ships.sort_by_key(|(id, _)| *id);
    let mut list: Vec<_> =
        turrets.iter_mut().filter(|(_, e, _)| e.kind == EnemyKind::Turret && e.alive).collect();
    list.sort_by_key(|(id, ..)| **id);
    for (id, mut turret, body) in list {
        turret.cooldown = turret.cooldown.saturating_sub(1);
        if turret.cooldown > 0 {
            continue;
        }
        let field = particles.0.field();
        let seen = ships
            .iter()
            .map(|(_, p)| (body.pos.distance(*p), *p))
            .filter(|(d, p)| *d <= TURRET_RANGE && field.sees(body.pos, *p))
            .min_by(|a, b| a.0.total_cmp(&b.0));
        let Some((_, target)) = seen else { continue };
        turret.cooldown = SHOT_INTERVAL;
        let dir = (target - body.pos).normalize_or_zero();
        let pos = body.pos + dir * (TURRET_RADIUS + 2.0 * SHOT_RADIUS);
        let ring = Interactors::ring(&mut particles.0, pos, 0.0, 0, SHOT_RADIUS);
        let shot = ids.allocate();
        fired.write(ShotFired { shot, by: *id });
        commands.spawn((
            shot,
            EntityKind::EnemyShot,
            Shot { by: *id, age: 0 },
            Body { pos, prev_pos: pos, vel: dir * SHOT_SPEED },
            ring,
        ));
    }
}

/// Prepare set: shots fly straight; one that reaches a wall stops there (and pops in the rules
/// set).
pub(super) fn fly(particles: Res<Particles>, mut shots: Query<(&mut Shot, &mut Body)>) {
    let field = particles.0.field();
    for (mut shot, mut body) in &mut shots {
        shot.age = shot.age.saturating_add(1);
        fly_straight(field, &mut body, SHOT_RADIUS, SHOT_SPEED);
    }
}

/// Rules set: what each shot touched. A shot on a ship heats it; a shot on a wall, a solid, a
/// ship or a survivor, or at the end of its life, pops and leaves the world.
#[allow(clippy::too_many_arguments)]
pub(super) fn shot_hits(
    mut commands: Commands,
    mut particles: ResMut<Particles>,
    media: Res<Media>,
    mut touched: MessageReader<Touched>,
    mut hits: MessageReader<EntityHit>,
    mut shots: Query<(Entity, &StableId, &Shot, &mut Body, &mut Interactors)>,
    mut ships: Query<ShotTargets, (With<Ship>, Without<Shot>)>,
    (mut popped, mut deflected): (MessageWriter<ShotPopped>, MessageWriter<ShotDeflected>),
) {
    let touched: Vec<Touched> = touched.read().copied().collect();
    let met: Vec<(StableId, StableId, EntityKind)> =
        hits.read().filter_map(|h| h.with(EntityKind::EnemyShot)).collect();
    let mut list: Vec<_> = shots.iter_mut().collect();
    list.sort_by_key(|(_, id, ..)| **id);
    for (entity, id, shot, mut body, mut ring) in list {
        if media.slowed(&touched, *id) {
            body.vel *= 1.0 - MAGMA_DRAG;
        }
        let on = |kind: EntityKind| met.iter().find(|(s, _, k)| s == id && *k == kind).map(|(_, o, _)| *o);
        let ship = on(EntityKind::Ship);
        if let Some((ship_id, _, ship_body, _)) =
            ships.iter().find(|(s, _, _, spin)| Some(**s) == ship && spin.spinning())
        {
            // A spinning ship turns the shot straight back out.
            let out = (body.pos - ship_body.pos).normalize_or(-body.vel.normalize_or(Vec2::X));
            body.vel = out * body.vel.length();
            deflected.write(ShotDeflected { shot: *id, by: *ship_id });
            continue;
        }
        let field = particles.0.field();
        let wall = field.push_out(body.pos, SHOT_RADIUS).is_some();
        let ends = wall
            || ship.is_some()
            || on(EntityKind::Survivor).is_some()
            || media.stopped(&touched, *id)
            || shot.age >= SHOT_LIFE;
        if !ends {
            continue;
        }
        if let Some((_, mut heat, ..)) = ships.iter_mut().find(|(s, ..)| Some(**s) == ship) {
            heat.gauge = (heat.gauge + SHOT_HEAT).min(GAUGE_MAX);
        }
        popped.write(ShotPopped { shot: *id, hit: ship, at: body.pos });
        ring.release(&mut particles.0);
        commands.entity(entity).despawn();
    }
}
