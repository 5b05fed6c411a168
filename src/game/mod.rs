//! The game: bevy_ecs components, resources and systems, run as one fixed 60 Hz tick schedule.
//! `Game` owns the `World`; the window loop, headless runs, replays and tests all drive it
//! through `step(InputFrame)`. It never imports rendering, audio or the app.

mod hash;
mod interactors;
mod particles;
mod resources;
mod rules;
mod schedule;
mod ship;

use bevy_ecs::prelude::*;
use glam::Vec2;

pub use hash::{StateHasher, canonical_bits};
pub use interactors::{Interactors, ShipHeated, ShipTouched};
pub use particles::{Emitter, Particles};
pub use resources::{IdAllocator, StableId, TICK_DT, TICK_HZ, TickCount, TickInput};
pub use rules::ShipHeat;
pub use schedule::{Tick, TickSet, new_tick_schedule};
pub use ship::{Body, SHIP_RADIUS, Ship};

use bevy_ecs::message::MessageRegistry;

use crate::input::{InputFrame, button};
use crate::level::Level;
use crate::sim::{MaterialTable, ParticleWorld, SimConfig};

/// Particles a level may hold at once: the talk's 32,768 with room for emitters and reactions.
pub const PARTICLE_CAPACITY: usize = 65_536;
/// Interactors on the ship's hull ring (plus one at its centre).
const SHIP_INTERACTORS: usize = 8;
const SHIP_INTERACTOR_RADIUS: f32 = 3.0;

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
    pub ship_heat: f32,
    pub refused_spawns: u64,
    pub paused: bool,
}

#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct ParticleStats {
    pub total: u64,
    pub by_material: std::collections::BTreeMap<String, u64>,
    /// Settled particles asleep (left out of most of the step).
    pub sleeping: u64,
}

impl Game {
    /// A game on `level` with the material table `materials` (the one the level was validated
    /// against).
    pub fn new(level: &Level, materials: MaterialTable) -> Game {
        let mut world = World::new();
        MessageRegistry::register_message::<ShipTouched>(&mut world);
        MessageRegistry::register_message::<ShipHeated>(&mut world);
        world.insert_resource(TickInput::default());
        world.insert_resource(TickCount::default());

        let mut sim =
            ParticleWorld::new(materials, level.walls.clone(), SimConfig::default(), PARTICLE_CAPACITY);
        particles::fill_pools(&mut sim, level);
        let mut ids = IdAllocator::default();
        for emitter in particles::emitters(level, &sim) {
            world.spawn((ids.allocate(), emitter));
        }
        let (sx, sy) = level.file.ship_start;
        let start = Vec2::new(sx, sy);
        let hull = Interactors::ring(&mut sim, start, SHIP_RADIUS, SHIP_INTERACTORS, SHIP_INTERACTOR_RADIUS);
        world.spawn((
            ids.allocate(),
            Ship::default(),
            ShipHeat::default(),
            hull,
            Body { pos: start, prev_pos: start, vel: Vec2::ZERO },
        ));
        world.insert_resource(ids);
        world.insert_resource(Particles(sim));

        let mut schedule = new_tick_schedule();
        schedule.add_systems((
            ship::ship_intent.in_set(TickSet::Input),
            (ship::ship_motion, interactors::follow_entities, particles::run_emitters)
                .chain()
                .in_set(TickSet::Prepare),
            particles::step_particles.in_set(TickSet::Step),
            interactors::ship_contacts.in_set(TickSet::Writeback),
            rules::ship_heat.in_set(TickSet::Rules),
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
        self.particles().walls()
    }

    /// The particle world, read-only (rendering, audio, stats).
    pub fn particles(&self) -> &ParticleWorld {
        &self.world.resource::<Particles>().0
    }

    /// The first ship's heat gauge (0 = cold, 1 = full).
    pub fn ship_heat(&mut self) -> f32 {
        let mut q = self.world.query::<(&StableId, &ShipHeat)>();
        q.iter(&self.world).min_by_key(|(id, _)| **id).map_or(0.0, |(_, h)| h.gauge)
    }

    /// Hash of every simulation component, entities in stable-id order.
    pub fn state_hash(&mut self) -> u64 {
        let mut h = StateHasher::default();
        h.u64(self.tick());
        h.u64(self.particles().state_hash());
        let mut q = self.world.query::<(&StableId, &Ship, &Body, &ShipHeat)>();
        let mut ships: Vec<_> = q.iter(&self.world).collect();
        ships.sort_by_key(|(id, ..)| **id);
        for (id, ship, body, heat) in ships {
            h.u64(id.0 as u64);
            h.f32(ship.angle);
            h.vec2(ship.intent);
            h.vec2(body.pos);
            h.vec2(body.prev_pos);
            h.vec2(body.vel);
            h.f32(heat.gauge);
        }
        let mut q = self.world.query::<(&StableId, &Emitter)>();
        let mut emitters: Vec<_> = q.iter(&self.world).collect();
        emitters.sort_by_key(|(id, _)| **id);
        for (id, e) in emitters {
            h.u64(id.0 as u64);
            h.f32(e.owed);
            h.u64(e.emitted);
        }
        h.finish()
    }

    /// Count of NaN or infinite values anywhere in the simulated state.
    pub fn nonfinite(&mut self) -> u64 {
        let mut q = self.world.query::<(&Ship, &Body)>();
        let ships = q
            .iter(&self.world)
            .flat_map(|(s, b)| [s.angle, s.intent.x, s.intent.y, b.pos.x, b.pos.y, b.vel.x, b.vel.y])
            .filter(|v| !v.is_finite())
            .count() as u64;
        ships + self.particles().nonfinite_count() as u64
    }

    pub fn stats(&mut self) -> Stats {
        Stats {
            tick: self.tick(),
            state_hash: format!("{:016x}", self.state_hash()),
            particles: self.particle_stats(),
            nonfinite: self.nonfinite(),
            ship: self.ship().map(|s| [s.pos.x, s.pos.y]),
            ship_heat: self.ship_heat(),
            refused_spawns: self.particles().refused_spawns(),
            paused: self.paused,
        }
    }

    fn particle_stats(&self) -> ParticleStats {
        let sim = self.particles();
        let by_material = sim
            .table()
            .iter()
            .zip(sim.count_by_material())
            .filter(|(_, n)| **n > 0)
            .map(|((_, m), n)| (m.name.clone(), *n as u64))
            .collect();
        ParticleStats { total: sim.len() as u64, by_material, sleeping: sim.sleepers() as u64 }
    }
}
