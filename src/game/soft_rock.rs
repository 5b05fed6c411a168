//! Soft rock: wall that a blast breaks. A missile's explosion or an explosive's blast clears the
//! level's soft-rock pixels within `BREAK_RADIUS` of it, and the distance field is recomputed
//! around the hole, so fluid flows in and the ship flies through.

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
    schedule.add_systems(
        break_soft_rock.in_set(TickSet::Field).after(super::gates::open_gates).before(super::view::report),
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
