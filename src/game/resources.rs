//! Resources every system may read: the tick's input and the tick counter; stable ids.

use bevy_ecs::prelude::*;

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

/// Stable ids for entities: bevy's entity ids depend on spawn and despawn history, so anything
/// order-dependent (hashing, iteration that writes) sorts by this instead.
#[derive(
    Component, Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize, serde::Deserialize,
)]
pub struct StableId(pub u32);

/// Hands out `StableId`s in spawn order.
#[derive(Resource, Debug, Default)]
pub struct IdAllocator(u32);

impl IdAllocator {
    pub fn allocate(&mut self) -> StableId {
        self.0 += 1;
        StableId(self.0)
    }

    /// The last id handed out (0: none yet).
    pub fn last(&self) -> u32 {
        self.0
    }

    /// An allocator that continues after `last` (a restored state).
    pub fn starting_after(last: u32) -> IdAllocator {
        IdAllocator(last)
    }
}
