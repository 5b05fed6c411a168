//! Soft rock: wall that a blast breaks. A missile's explosion or an explosive's blast clears the
//! level's soft-rock pixels within `BREAK_RADIUS` of it, and fire (burning gas) eats the soft
//! rock it licks, `FIRE_BREAK_RADIUS` around each flame touching it; the distance field is
//! recomputed around the hole, so fluid flows in and the ship flies through.

use bevy_ecs::message::MessageRegistry;
use bevy_ecs::prelude::*;
use glam::Vec2;

use super::missiles::Exploded;
use super::particles::Particles;
use super::schedule::TickSet;
use crate::field::{Rect, WallMap};
use crate::level::Level;
use crate::sim::{MaterialId, Melted, ParticleWorld};

/// How far from a blast's centre soft rock breaks, px.
pub const BREAK_RADIUS: f32 = 18.0;
/// How far around a flame touching soft rock it breaks, px.
pub const FIRE_BREAK_RADIUS: f32 = 4.0;
/// Flames that break rock in one tick, at most (the first in slot order): a fire front against
/// a wall is a few dozen, and each pixel of the update is tested against every one.
const FLAMES_PER_TICK: usize = 32;

/// The level's soft rock as painted; what still stands of it is what is still wall.
#[derive(Resource)]
pub(super) struct SoftRock(pub(super) WallMap);

/// A blast broke soft rock: how many pixels, around where.
#[derive(Message, Clone, Copy, Debug, PartialEq)]
pub struct RockBroken {
    pub at: Vec2,
    pub pixels: usize,
}

pub fn install(world: &mut World, schedule: &mut Schedule, level: &Level) {
    MessageRegistry::register_message::<RockBroken>(world);
    world.insert_resource(SoftRock(level.soft.clone()));
    let fire = world.resource::<Particles>().0.table().id("fire");
    world.insert_resource(Flame(fire));
    schedule.add_systems(
        (break_soft_rock, burn_soft_rock)
            .chain()
            .in_set(TickSet::Field)
            .after(super::gates::open_gates)
            .before(super::view::report),
    );
}

/// Marks the soft rock still standing as 2 in `looks` (one byte a pixel, row by row).
pub(super) fn paint(world: &World, looks: &mut [u8]) {
    let soft = world.resource::<SoftRock>().0.bits();
    let walls = world.resource::<Particles>().0.walls().bits();
    for ((look, &soft), &wall) in looks.iter_mut().zip(soft).zip(walls) {
        if soft && wall {
            *look = 2;
        }
    }
}

/// Field set: every blast of this tick (missiles in id order, then the particle world's
/// explosions) breaks the soft rock around it.
pub(super) fn break_soft_rock(
    mut particles: ResMut<Particles>,
    soft: Res<SoftRock>,
    mut exploded: MessageReader<Exploded>,
    mut broken: MessageWriter<RockBroken>,
) {
    let mut blasts: Vec<Vec2> = exploded.read().map(|e| e.at).collect();
    blasts.extend(particles.0.explosions().iter().map(|e| e.pos));
    for at in blasts {
        let pixels = break_around(&mut particles.0, &soft.0, at, BREAK_RADIUS, None).pixels;
        if pixels > 0 {
            broken.write(RockBroken { at, pixels });
        }
    }
}

/// The burning material, if the table has one.
#[derive(Resource, Clone, Copy)]
pub(super) struct Flame(Option<MaterialId>);

/// Field set: flames touching soft rock break it around them (one update over all of them).
pub(super) fn burn_soft_rock(
    mut particles: ResMut<Particles>,
    soft: Res<SoftRock>,
    flame: Res<Flame>,
    mut broken: MessageWriter<RockBroken>,
) {
    let Some(fire) = flame.0 else { return };
    let sim = &particles.0;
    if sim.count_by_material()[fire.index()] == 0 {
        return;
    }
    let reach = FIRE_BREAK_RADIUS + sim.table().get(fire).radius;
    let (w, h) = (soft.0.width() as f32, soft.0.height() as f32);
    let standing = |q: Vec2| {
        let inside = q.x >= 0.0 && q.y >= 0.0 && q.x < w && q.y < h;
        inside && soft.0.is_wall(q.x as u32, q.y as u32) && sim.walls().is_wall(q.x as u32, q.y as u32)
    };
    let touching = |p: &Vec2| {
        [Vec2::ZERO, Vec2::X, -Vec2::X, Vec2::Y, -Vec2::Y].iter().any(|d| standing(*p + *d * reach))
    };
    let flames: Vec<Vec2> = sim
        .positions()
        .iter()
        .zip(sim.material_ids())
        .filter(|(p, m)| **m == fire && touching(p))
        .map(|(p, _)| *p)
        .take(FLAMES_PER_TICK)
        .collect();
    let Some(&first) = flames.first() else { return };
    let rect =
        flames.iter().fold(disc_rect(first, reach, &soft.0), |r, p| r.union(disc_rect(*p, reach, &soft.0)));
    let r2 = reach * reach;
    let within = |x: u32, y: u32| {
        let c = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
        flames.iter().any(|f| f.distance_squared(c) <= r2)
    };
    let pixels = particles.0.melt_walls_where(rect, None, |x, y| soft.0.is_wall(x, y) && within(x, y)).pixels;
    if pixels > 0 {
        broken.write(RockBroken { at: first, pixels });
    }
}

/// Clears the soft-rock pixels whose centres lie within `radius` of `at`, into particles of
/// `into` if given.
pub(super) fn break_around(
    sim: &mut ParticleWorld,
    soft: &WallMap,
    at: Vec2,
    radius: f32,
    into: Option<MaterialId>,
) -> Melted {
    let r2 = radius * radius;
    let within = |x: u32, y: u32| Vec2::new(x as f32 + 0.5, y as f32 + 0.5).distance_squared(at) <= r2;
    sim.melt_walls_where(disc_rect(at, radius, soft), into, |x, y| soft.is_wall(x, y) && within(x, y))
}

/// The pixels of `map` a disc can cover, clipped to the map.
fn disc_rect(at: Vec2, radius: f32, map: &WallMap) -> Rect {
    let low = |v: f32| (v - radius).floor().max(0.0) as u32;
    let high = |v: f32, side: u32| ((v + radius).ceil().max(0.0) as u32).saturating_add(1).min(side);
    Rect::new(low(at.x), low(at.y), high(at.x, map.width()), high(at.y, map.height()))
}
