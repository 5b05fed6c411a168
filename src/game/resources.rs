//! Resources every system may read: the tick's input, the tick counter, the level's walls.

use bevy_ecs::prelude::*;

use crate::field::WallMap;
use crate::input::InputFrame;

/// Fixed simulation rate.
pub const TICK_HZ: u32 = 60;
pub const TICK_DT: f32 = 1.0 / TICK_HZ as f32;

/// The input for the tick being run.
#[derive(Resource, Clone, Copy, Debug, Default)]
pub struct TickInput(pub InputFrame);

/// Ticks simulated so far (paused ticks do not count).
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct TickCount(pub u64);

/// The level's wall bitmap, as the ship and the field see it.
#[derive(Resource, Clone, Debug)]
pub struct Walls(pub WallMap);

/// Stable ids for entities: bevy's entity ids depend on spawn and despawn history, so anything
/// order-dependent (hashing, iteration that writes) sorts by this instead.
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct StableId(pub u32);

/// Hands out `StableId`s in spawn order.
#[derive(Resource, Debug, Default)]
pub struct IdAllocator(u32);

impl IdAllocator {
    pub fn allocate(&mut self) -> StableId {
        self.0 += 1;
        StableId(self.0)
    }
}

impl Walls {
    /// Nearest-wall push-out for a disc: the unit normal from the wall into free space and how
    /// far the disc overlaps. Interim: scans the pixels under the disc; the exact distance field
    /// replaces it.
    pub fn push_out(&self, pos: glam::Vec2, radius: f32) -> Option<(glam::Vec2, f32)> {
        let map = &self.0;
        let reach = radius.ceil() as i64 + 1;
        let (cx, cy) = (pos.x.floor() as i64, pos.y.floor() as i64);
        let mut best: Option<(f32, glam::Vec2)> = None;
        for y in cy - reach..=cy + reach {
            for x in cx - reach..=cx + reach {
                let wall = x < 0 || y < 0 || map.is_wall(x as u32, y as u32);
                if !wall {
                    continue;
                }
                let lo = glam::Vec2::new(x as f32, y as f32);
                let closest = pos.clamp(lo, lo + glam::Vec2::ONE);
                let d = pos.distance(closest);
                if best.is_none_or(|(bd, _)| d < bd) {
                    best = Some((d, closest));
                }
            }
        }
        let (d, closest) = best?;
        if d >= radius {
            return None;
        }
        let normal = if d > 1e-6 { (pos - closest) / d } else { glam::Vec2::NEG_Y };
        Some((normal, radius - d))
    }
}
