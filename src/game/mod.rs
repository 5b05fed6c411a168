//! The game: bevy_ecs components, resources and systems, run as one fixed 60 Hz tick schedule.
//! `Game` owns the `World`; the window loop, headless runs, replays and tests all drive it
//! through `step(InputFrame)`. It never imports rendering, audio or the app.

mod hash;
mod resources;
mod schedule;
mod ship;

use bevy_ecs::prelude::*;
use glam::Vec2;

pub use hash::{StateHasher, canonical_bits};
pub use resources::{IdAllocator, StableId, TICK_DT, TICK_HZ, TickCount, TickInput, Walls};
pub use schedule::{Tick, TickSet, new_tick_schedule};
pub use ship::{Body, SHIP_RADIUS, Ship};

use crate::input::{InputFrame, button};
use crate::level::Level;

pub struct Game {
    world: World,
    schedule: Schedule,
    paused: bool,
}

/// What rendering needs of the ship, interpolated by the caller.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShipView {
    pub pos: Vec2,
    pub prev_pos: Vec2,
    pub angle: f32,
}

/// A summary of the state for `--stats-json` and tests.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Stats {
    pub tick: u64,
    pub state_hash: String,
    pub particles: ParticleStats,
    pub nonfinite: u64,
    pub ship: Option<[f32; 2]>,
    pub paused: bool,
}

#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct ParticleStats {
    pub total: u64,
    pub by_material: std::collections::BTreeMap<String, u64>,
}

impl Game {
    pub fn new(level: &Level) -> Game {
        let mut world = World::new();
        world.insert_resource(TickInput::default());
        world.insert_resource(TickCount::default());
        world.insert_resource(Walls(level.walls.clone()));
        let mut ids = IdAllocator::default();
        let (sx, sy) = level.file.ship_start;
        let start = Vec2::new(sx, sy);
        world.spawn((ids.allocate(), Ship::default(), Body { pos: start, prev_pos: start, vel: Vec2::ZERO }));
        world.insert_resource(ids);

        let mut schedule = new_tick_schedule();
        schedule.add_systems((
            ship::ship_intent.in_set(TickSet::Input),
            ship::ship_motion.in_set(TickSet::Prepare),
        ));
        Game { world, schedule, paused: false }
    }

    /// Runs one 60 Hz tick with `input`. The PAUSE button toggles pause; a paused tick changes
    /// nothing but the pause flag.
    pub fn step(&mut self, input: InputFrame) {
        if input.pressed(button::PAUSE) {
            self.paused = !self.paused;
        }
        if self.paused {
            return;
        }
        self.world.resource_mut::<TickInput>().0 = input;
        self.schedule.run(&mut self.world);
        self.world.resource_mut::<TickCount>().0 += 1;
        self.world.clear_trackers();
    }

    pub fn paused(&self) -> bool {
        self.paused
    }

    pub fn tick(&self) -> u64 {
        self.world.resource::<TickCount>().0
    }

    pub fn ship(&mut self) -> Option<ShipView> {
        let mut q = self.world.query::<(&StableId, &Ship, &Body)>();
        q.iter(&self.world).min_by_key(|(id, _, _)| **id).map(|(_, ship, body)| ShipView {
            pos: body.pos,
            prev_pos: body.prev_pos,
            angle: ship.angle,
        })
    }

    pub fn walls(&self) -> &crate::field::WallMap {
        &self.world.resource::<Walls>().0
    }

    /// Hash of every simulation component, entities in stable-id order.
    pub fn state_hash(&mut self) -> u64 {
        let mut h = StateHasher::default();
        h.u64(self.tick());
        let mut q = self.world.query::<(&StableId, &Ship, &Body)>();
        let mut ships: Vec<_> = q.iter(&self.world).collect();
        ships.sort_by_key(|(id, _, _)| **id);
        for (id, ship, body) in ships {
            h.u64(id.0 as u64);
            h.f32(ship.angle);
            h.vec2(ship.intent);
            h.vec2(body.pos);
            h.vec2(body.prev_pos);
            h.vec2(body.vel);
        }
        h.finish()
    }

    /// Count of NaN or infinite values anywhere in the simulated state.
    pub fn nonfinite(&mut self) -> u64 {
        let mut q = self.world.query::<(&Ship, &Body)>();
        q.iter(&self.world)
            .flat_map(|(s, b)| [s.angle, s.intent.x, s.intent.y, b.pos.x, b.pos.y, b.vel.x, b.vel.y])
            .filter(|v| !v.is_finite())
            .count() as u64
    }

    pub fn stats(&mut self) -> Stats {
        Stats {
            tick: self.tick(),
            state_hash: format!("{:016x}", self.state_hash()),
            particles: ParticleStats::default(),
            nonfinite: self.nonfinite(),
            ship: self.ship().map(|s| [s.pos.x, s.pos.y]),
            paused: self.paused,
        }
    }
}
