//! The game: bevy_ecs components, resources and systems, run as one fixed 60 Hz tick schedule.
//! `Game` owns the `World`; the window loop, headless runs, replays and tests all drive it
//! through `step(InputFrame)`. It never imports rendering, audio or the app.

mod coupling;
mod enemies;
mod fireballs;
mod flight;
mod gates;
mod goal;
mod hash;
mod interactors;
mod items;
mod laser;
mod magnets;
mod materials;
mod missiles;
mod particles;
mod pods;
mod resources;
mod rules;
mod scene;
mod schedule;
mod settings;
mod ship;
mod shots;
mod soft_rock;
mod spin;
mod state;
mod stats;
mod suits;
mod survivors;
mod view;

use bevy_ecs::prelude::*;
use glam::Vec2;

pub use coupling::{Coupled, MAX_PUSH_SPEED};
pub use enemies::{CRAWLER_RADIUS, Destroyer, Enemy, EnemyDestroyed, EnemyKind, TURRET_RADIUS};
pub use gates::{Switch, SwitchThrown};
pub use goal::{Exit, Finished, Goal, LevelResult, MAX_LOST, Outcome};
pub use hash::{StateHasher, canonical_bits};
pub use interactors::{EntityHit, Heated, Interactors, Touched};
pub use items::{Checkpoint, CheckpointReached, Gem, GemCollected};
pub use laser::{Beam, LASER_RANGE, MountedLaser};
pub use magnets::{
    ELECTROMAGNET_PULL, ELECTROMAGNET_REACH, Electromagnet, MAGNET_PULL, MAGNET_RADIUS, MAGNET_REACH,
};
pub use materials::level_materials;
pub use missiles::{Exploded, Launched, Launcher, MISSILE_SPEED, Missile};
pub use particles::{Emitter, Particles};
pub use pods::{POD_CAPACITY, POD_RADIUS, Pod, PodBurst};
pub use resources::{IdAllocator, StableId, TICK_DT, TICK_HZ, TickCount, TickInput};
pub use rules::ShipHeat;
pub use scene::Scene;
pub use schedule::{Tick, TickSet, new_tick_schedule};
pub use settings::{
    CLOSEST_PAIR, HOLDS, Pile, Settings, pick as pick_settings, substeps_for_depth, substeps_for_speed,
};
pub use ship::{Body, SHIP_RADIUS, Ship, ShipDestroyed, SpawnPoint};
pub use shots::{SHOT_HEAT, Shot, ShotDeflected, ShotFired, ShotPopped};
pub use soft_rock::{BREAK_RADIUS, RockBroken};
pub use spin::{SPIN_TICKS, Spin};
pub use state::{ColumnSnapshot, GameState, StateComponent, StateDiff, StateRegistry};
pub use stats::{EntityStats, MaterialStats, ParticleStats, Stats};
pub use suits::{COLD_GAIN, SPRAY_RATE, SuitKind, SuitPickup, SuitTaken, Wearing};
pub use survivors::{Cause, Lost, Rescued, SURVIVOR_RADIUS, Survivor, SurvivorState};
pub use view::{GameView, TickReport};

use crate::input::{InputFrame, button};
use crate::level::Level;
use crate::sim::{MaterialTable, ParticleWorld};
use state::GameState as Snapshot;

/// Particles a level may hold at once: the talk's 32,768 with room for emitters and reactions.
pub const PARTICLE_CAPACITY: usize = 65_536;
// A level's pools always fit.
const _: () = assert!(crate::level::MAX_POOL_PARTICLES <= PARTICLE_CAPACITY);
pub struct Game {
    world: World,
    schedule: Schedule,
    paused: bool,
}

/// What kind of thing an entity is (stats, the divergence locator, and the rules that filter by
/// owner kind).
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum EntityKind {
    Ship,
    /// A level emitter.
    Vent,
    Survivor,
    Exit,
    /// The level itself (its goal and result).
    Level,
    Missile,
    Gem,
    Checkpoint,
    Enemy,
    /// A shot an enemy fired.
    EnemyShot,
    Switch,
    /// A laser the level mounts.
    Laser,
    /// A suit waiting to be put on.
    Suit,
    /// A pod for the claw to carry.
    Pod,
    /// An electromagnet the level mounts.
    Magnet,
}

impl StateComponent for EntityKind {
    const NAME: &'static str = "EntityKind";
}

/// What rendering needs of the ship, interpolated by the caller.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShipView {
    pub pos: Vec2,
    pub prev_pos: Vec2,
    pub angle: f32,
}

impl Game {
    /// A game on `level`, validated against the material table `materials`; it runs with the
    /// level's own cut of it (`level_materials`) at the settings picked for it
    /// (`pick_settings`). Each feature installs its components, messages and systems.
    pub fn new(level: &Level, materials: MaterialTable) -> Game {
        let table = level_materials(level, &materials);
        let settings = settings::pick(level, &table);
        Game::build(level, table, settings)
    }

    /// A game at `settings` instead of the ones picked for the level (`bench game` times the
    /// fixed default against the pick).
    pub fn with_settings(level: &Level, materials: MaterialTable, settings: Settings) -> Game {
        Game::build(level, level_materials(level, &materials), settings)
    }

    fn build(level: &Level, table: MaterialTable, settings: Settings) -> Game {
        let mut world = World::new();
        world.insert_resource(TickInput::default());
        world.insert_resource(TickCount::default());
        world.insert_resource(IdAllocator::default());
        let mut registry = StateRegistry::default();
        registry.register::<EntityKind>();
        world.insert_resource(registry);
        let sim = ParticleWorld::new(table, level.walls.clone(), settings.config(), PARTICLE_CAPACITY);
        world.insert_resource(settings);
        world.insert_resource(Particles(sim));
        let mut schedule = new_tick_schedule();

        particles::install(&mut world, &mut schedule, level);
        ship::install(&mut world, &mut schedule, level);
        interactors::install(&mut world, &mut schedule);
        coupling::install(&mut world, &mut schedule);
        rules::install(&mut world, &mut schedule);
        missiles::install(&mut world, &mut schedule);
        fireballs::install(&mut world, &mut schedule);
        laser::install(&mut world, &mut schedule, level);
        spin::install(&mut world, &mut schedule);
        enemies::install(&mut world, &mut schedule, level);
        shots::install(&mut world, &mut schedule);
        survivors::install(&mut world, &mut schedule, level);
        items::install(&mut world, &mut schedule, level);
        suits::install(&mut world, &mut schedule, level);
        pods::install(&mut world, &mut schedule, level);
        magnets::install(&mut world, &mut schedule, level);
        gates::install(&mut world, &mut schedule, level);
        soft_rock::install(&mut world, &mut schedule, level);
        goal::install(&mut world, &mut schedule, level);
        if !level.file.is_sandbox() {
            scene::install(&mut world, &mut schedule);
        }
        view::install(&mut world, &mut schedule);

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

    fn world_mut(&mut self) -> &mut World {
        &mut self.world
    }

    /// The messages of type `T` written in the last tick (tests and debugging: what the
    /// interactors reported).
    pub fn messages<T: Message + Clone>(&self) -> Vec<T> {
        self.world
            .get_resource::<bevy_ecs::message::Messages<T>>()
            .map_or(Vec::new(), |m| m.iter_current_update_messages().cloned().collect())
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

    /// Each wall pixel as the renderer shows it, row by row: 0 open, 1 rock, 2 soft rock (a
    /// blast breaks it), 3 a gate (a switch opens it).
    pub fn wall_looks(&self, looks: &mut Vec<u8>) {
        looks.clear();
        looks.extend(self.walls().bits().iter().map(|&wall| wall as u8));
        soft_rock::paint(&self.world, looks);
        gates::paint(&self.world, looks);
    }

    /// The particle world, read-only (rendering, audio, stats).
    pub fn particles(&self) -> &ParticleWorld {
        &self.world.resource::<Particles>().0
    }

    /// Checks the particle state's invariants after every stage (`--validate`); the first
    /// broken one is `violation`.
    pub fn set_validation(&mut self, on: bool) {
        self.world.resource_mut::<Particles>().0.set_validation(on);
    }

    /// Holds the particles still while the rest of the game runs (the editor's Verlet switch).
    pub fn set_particles_frozen(&mut self, on: bool) {
        self.world.resource_mut::<particles::Frozen>().0 = on;
    }

    pub fn violation(&self) -> Option<crate::sim::Violation> {
        self.particles().violation().cloned()
    }

    /// The first ship's heat gauge (0 = cold, 1 = full).
    pub fn ship_heat(&mut self) -> f32 {
        let mut q = self.world.query::<(&StableId, &ShipHeat)>();
        q.iter(&self.world).min_by_key(|(id, _)| **id).map_or(0.0, |(_, h)| h.gauge)
    }

    /// The whole state at this tick boundary (snapshots, sync tests, the divergence locator).
    pub fn state(&mut self) -> Snapshot {
        let registry = self.world.resource::<StateRegistry>().clone();
        Snapshot {
            tick: self.tick(),
            paused: self.paused,
            last_id: self.world.resource::<IdAllocator>().last(),
            sim: self.particles().state().clone(),
            columns: registry.save(&mut self.world),
            scene: self.world.get_resource::<scene::SceneSave>().and_then(|s| s.0.clone()),
        }
    }

    /// Puts the game in `state` (taken from a game on the same level and materials): every
    /// entity is replaced, the particle world restored. Continuing gives the hashes the
    /// original run gave. On error the game is unchanged where the particle state was refused,
    /// and must not be stepped where an entity was.
    pub fn restore(&mut self, state: &Snapshot) -> Result<(), String> {
        self.restore_world(state)?;
        self.world.resource_mut::<TickCount>().0 = state.tick;
        *self.world.resource_mut::<IdAllocator>() = IdAllocator::starting_after(state.last_id);
        self.paused = state.paused;
        let scene = match &state.scene {
            Some(saved) => Some(self.checked_scene(saved, state)?),
            None => None,
        };
        if let Some(mut save) = self.world.get_resource_mut::<scene::SceneSave>() {
            save.0 = scene;
        }
        Ok(())
    }

    fn restore_world(&mut self, state: &Snapshot) -> Result<(), String> {
        self.world.resource_mut::<Particles>().0.restore(state.sim.clone()).map_err(|e| e.to_string())?;
        let registry = self.world.resource::<StateRegistry>().clone();
        registry.load(&mut self.world, &state.columns, state.last_id)
    }

    /// A snapshot's saved scene, put in place once to prove a restart can use it and hashed
    /// from what it holds; then `state` is put back.
    fn checked_scene(&mut self, saved: &scene::Scene, state: &Snapshot) -> Result<Box<scene::Scene>, String> {
        if !self.world.contains_resource::<scene::SceneSave>() {
            return Err("a saved scene, on a level without scenes".into());
        }
        scene::apply(&mut self.world, saved)?;
        let checked = scene::capture(&mut self.world);
        self.restore_world(state)?;
        Ok(Box::new(checked))
    }

    /// Hash of the whole state: the tick, the particle world, every registered component column
    /// (entities in stable-id order, each component by its serialised bytes), the saved scene.
    pub fn state_hash(&mut self) -> u64 {
        let registry = self.world.resource::<StateRegistry>().clone();
        let mut h = StateHasher::default();
        h.u64(self.tick());
        h.u64(self.paused as u64);
        h.u64(self.world.resource::<IdAllocator>().last() as u64);
        let columns = registry.save(&mut self.world);
        state::hash_world(&mut h, self.particles().state_hash(), &columns);
        h.u64(self.world.get_resource::<scene::SceneSave>().map_or(0, |s| s.hash()));
        h.finish()
    }

    /// Count of NaN or infinite values anywhere in the simulated state.
    pub fn nonfinite(&mut self) -> u64 {
        let registry = self.world.resource::<StateRegistry>().clone();
        registry.nonfinite(&mut self.world) + self.particles().nonfinite_count() as u64
    }

    /// Every entity's registered components as JSON, by stable id.
    pub fn entities(&mut self) -> Vec<EntityStats> {
        let registry = self.world.resource::<StateRegistry>().clone();
        let columns = registry.save(&mut self.world);
        registry.json(&columns).into_iter().map(|(id, components)| EntityStats::new(id, components)).collect()
    }

    pub fn stats(&mut self) -> Stats {
        Stats {
            tick: self.tick(),
            state_hash: format!("{:016x}", self.state_hash()),
            particles: ParticleStats::of(self.particles()),
            nonfinite: self.nonfinite(),
            removed_nonfinite: self.particles().removed_nonfinite(),
            ship: self.ship().map(|s| [s.pos.x, s.pos.y]),
            ship_heat: self.ship_heat(),
            refused_spawns: self.particles().refused_spawns(),
            wall_pixels: self.walls().wall_count() as u64,
            paused: self.paused,
            result: self.view().result,
            settings: self.world.resource::<Settings>().clone(),
            entities: self.entities(),
        }
    }
}
