//! Enemies (the original has turrets, bats, spiders and magma-spitters): a **turret** standing
//! where the level puts it, firing slow shots (`shots.rs`) at the ship whenever it sees it
//! (sight ray-marched on the distance field), and a **crawler** that walks along the walls on
//! the distance field. Either heats the ship its interactors touch. Each keeps a heat gauge like
//! the ship's: magma and hot gas fill it through its interactors, water and ice drain it. A full
//! gauge, or a missile's interactors touching its own, destroys it.

use bevy_ecs::message::MessageRegistry;
use bevy_ecs::prelude::*;
use glam::Vec2;

use super::EntityKind;
use super::interactors::{EntityHit, Heated, Interactors, Ring, Touched, spawn_standing};
use super::particles::Particles;
use super::resources::{StableId, TICK_DT};
use super::rules::{Coolants, GAUGE_MAX, ShipHeat, gauge_after, heat_of};
use super::schedule::TickSet;
use super::ship::{Body, Ship};
use super::state::{StateComponent, StateRegistry};
use crate::field::SignedField;
use crate::level::{EntitySpec, Level};

pub const TURRET_RADIUS: f32 = 8.0;
const TURRET_RING: Ring = Ring { radius: TURRET_RADIUS, count: 8, each: 3.0 };
pub const CRAWLER_RADIUS: f32 = 6.0;
const CRAWLER_RING: Ring = Ring { radius: CRAWLER_RADIUS, count: 6, each: 3.0 };
/// How far a turret sees the ship, and the ticks between its shots.
pub const TURRET_RANGE: f32 = 360.0;
pub const SHOT_INTERVAL: u32 = 90;
/// A crawler's walking speed along its wall, px/s.
pub const CRAWL_SPEED: f32 = 40.0;
/// Farther than this from every wall (beyond its radius) a crawler loses its grip and falls.
const GRIP: f32 = 4.0;
const FALL_GRAVITY: f32 = 400.0;
const FALL_SPEED: f32 = 300.0;
/// Gauge an enemy's touch adds to the ship per tick.
pub const CONTACT_HEAT: f32 = 0.01;

#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum EnemyKind {
    Turret,
    Crawler,
}

#[derive(Component, Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Enemy {
    pub kind: EnemyKind,
    pub alive: bool,
    /// Heat gauge: destroyed at 1.
    pub heat: f32,
    /// Ticks until a turret may fire again.
    pub cooldown: u32,
    /// Which way a crawler walks along its wall (+1: with the wall on its right).
    pub heading: f32,
}

impl StateComponent for Enemy {
    const NAME: &'static str = "Enemy";
    fn floats(&self) -> Vec<f32> {
        vec![self.heat, self.heading]
    }
}

/// What destroyed an enemy.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Destroyer {
    Missile,
    /// Its heat gauge filled (magma, hot gas).
    Heat,
}

/// An enemy was destroyed at `at`.
#[derive(Message, Clone, Copy, Debug, PartialEq)]
pub struct EnemyDestroyed {
    pub enemy: StableId,
    pub by: Destroyer,
    pub at: Vec2,
}

pub fn install(world: &mut World, schedule: &mut Schedule, level: &Level) {
    world.resource_mut::<StateRegistry>().register::<Enemy>();
    MessageRegistry::register_message::<EnemyDestroyed>(world);
    for spec in &level.file.entities {
        let (kind, ring, pos) = match spec {
            EntitySpec::Turret { pos } => (EnemyKind::Turret, TURRET_RING, pos),
            EntitySpec::Crawler { pos } => (EnemyKind::Crawler, CRAWLER_RING, pos),
            _ => continue,
        };
        let enemy = Enemy { kind, alive: true, heat: 0.0, cooldown: SHOT_INTERVAL, heading: 1.0 };
        spawn_standing(world, Vec2::new(pos.0, pos.1), ring, EntityKind::Enemy, enemy);
    }
    schedule.add_systems((
        crawl.in_set(TickSet::Prepare).after(super::ship::ship_motion).before(super::missiles::fly),
        contact_heat.in_set(TickSet::Rules).after(super::shots::shot_hits).before(super::rules::overheat),
        damage
            .in_set(TickSet::Rules)
            .after(super::missiles::explode)
            .before(super::survivors::rescue_and_loss),
    ));
}

/// Prepare set: crawlers walk along their wall, holding one radius from it; one that has lost
/// the wall falls until it lands on another.
pub(super) fn crawl(particles: Res<Particles>, mut enemies: Query<(&Enemy, &mut Body)>) {
    let field = particles.0.field();
    for (enemy, mut body) in &mut enemies {
        if enemy.kind == EnemyKind::Crawler && enemy.alive {
            step_crawler(field, &mut body, enemy.heading);
        }
    }
}

fn step_crawler(field: &SignedField, body: &mut Body, heading: f32) {
    body.prev_pos = body.pos;
    let wall = field.nearest_surface(body.pos).filter(|s| -s.distance <= CRAWLER_RADIUS + GRIP);
    let Some(wall) = wall else {
        fall(field, body);
        return;
    };
    let stride = CRAWL_SPEED * TICK_DT;
    let step = body.pos + along(wall.normal, heading) * stride;
    let mut pos = hold(field, step);
    if pos.distance(body.pos) < 0.5 * stride
        && let Some(ahead) = field.nearest_surface(step)
    {
        // Walked into an inside corner: the wall ahead held it back; turn onto that wall.
        pos = hold(field, pos + along(ahead.normal, heading) * stride);
    }
    body.pos = pos;
    body.vel = (body.pos - body.prev_pos) / TICK_DT;
}

/// The direction along a wall with `normal` that a crawler of `heading` walks.
fn along(normal: Vec2, heading: f32) -> Vec2 {
    Vec2::new(-normal.y, normal.x) * heading
}

/// `p` moved to one crawler radius from its nearest wall (round a corner, up a slope).
fn hold(field: &SignedField, p: Vec2) -> Vec2 {
    match field.nearest_surface(p) {
        Some(s) => p + s.normal * (CRAWLER_RADIUS + s.distance),
        None => p,
    }
}

/// Falls under gravity in steps under its radius; stops on the wall it lands on.
fn fall(field: &SignedField, body: &mut Body) {
    body.vel = (body.vel + Vec2::new(0.0, FALL_GRAVITY * TICK_DT)).clamp_length_max(FALL_SPEED);
    let travel = body.vel * TICK_DT;
    let steps = (travel.length() / (CRAWLER_RADIUS * 0.5)).ceil().max(1.0) as u32;
    for _ in 0..steps {
        body.pos += travel / steps as f32;
        if let Some(push) = field.push_out(body.pos, CRAWLER_RADIUS) {
            body.pos += push.normal * push.depth;
            body.vel = Vec2::ZERO;
            return;
        }
    }
}

/// Rules set: a ship whose interactors touch a live enemy's heats up.
fn contact_heat(
    mut hits: MessageReader<EntityHit>,
    enemies: Query<(&StableId, &Enemy)>,
    mut ships: Query<(&StableId, &mut ShipHeat), With<Ship>>,
) {
    let alive = |id: StableId| enemies.iter().any(|(e, enemy)| *e == id && enemy.alive);
    let mut touching: Vec<StableId> = hits
        .read()
        .filter_map(|h| h.with(EntityKind::Enemy))
        .filter(|(enemy, _, kind)| *kind == EntityKind::Ship && alive(*enemy))
        .map(|(_, ship, _)| ship)
        .collect();
    touching.sort();
    for (id, mut heat) in &mut ships {
        let n = touching.iter().filter(|s| *s == id).count();
        heat.gauge = (heat.gauge + CONTACT_HEAT * n as f32).min(GAUGE_MAX);
    }
}

/// Rules set: each live enemy's gauge takes the heat its interactors received; a full gauge
/// or a missile's touch destroys it, and its interactors leave the world.
pub(super) fn damage(
    coolants: Res<Coolants>,
    mut particles: ResMut<Particles>,
    mut heated: MessageReader<Heated>,
    mut touched: MessageReader<Touched>,
    mut hits: MessageReader<EntityHit>,
    mut enemies: Query<(&StableId, &mut Enemy, &Body, &mut Interactors)>,
    mut destroyed: MessageWriter<EnemyDestroyed>,
) {
    let heated: Vec<Heated> = heated.read().copied().collect();
    let touched: Vec<Touched> = touched.read().copied().collect();
    let struck: Vec<StableId> = hits
        .read()
        .filter_map(|h| h.with(EntityKind::Enemy))
        .filter(|(_, _, kind)| *kind == EntityKind::Missile)
        .map(|(enemy, _, _)| enemy)
        .collect();
    let mut list: Vec<_> = enemies.iter_mut().filter(|(_, e, ..)| e.alive).collect();
    list.sort_by_key(|(id, ..)| **id);
    for (id, mut enemy, body, mut ring) in list {
        enemy.heat = gauge_after(enemy.heat, heat_of(&heated, *id), coolants.cool(&touched, *id));
        let by = if struck.contains(id) {
            Destroyer::Missile
        } else if enemy.heat >= 1.0 {
            Destroyer::Heat
        } else {
            continue;
        };
        enemy.alive = false;
        ring.release(&mut particles.0);
        destroyed.write(EnemyDestroyed { enemy: *id, by, at: body.pos });
    }
}
