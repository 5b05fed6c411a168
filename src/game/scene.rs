//! Scenes: a lost ship restarts the current scene, the game as it stood when the ship reached
//! the level's last checkpoint (or at the level's start), with the score it had there and one
//! more ship lost. The scene is saved whole (particles, walls and every registered component)
//! at the end of the first tick and of each tick a checkpoint is reached; the tick count and the
//! stable ids run on, so replays and new entities never see time go back.

use bevy_ecs::message::Messages;
use bevy_ecs::prelude::*;
use glam::Vec2;

use super::goal::Goal;
use super::hash::StateHasher;
use super::items::CheckpointReached;
use super::particles::Particles;
use super::resources::{IdAllocator, StableId};
use super::rules::ShipHeat;
use super::schedule::TickSet;
use super::ship::{Body, Ship, ShipDestroyed, SpawnPoint};
use super::state::{ColumnSnapshot, StateRegistry, hash_world};
use crate::sim::SimState;

/// The game as a checkpoint left it.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct Scene {
    pub sim: SimState,
    pub columns: Vec<ColumnSnapshot>,
    /// The scene's own state hash, which the game's state hash covers in its place.
    pub hash: u64,
}

/// The scene a lost ship restarts (none before the first tick has run).
#[derive(Resource, Clone, Debug, Default)]
pub struct SceneSave(pub Option<Box<Scene>>);

impl SceneSave {
    pub fn hash(&self) -> u64 {
        self.0.as_ref().map_or(0, |s| s.hash)
    }
}

/// Scenes run on format-2 levels (a sandbox has no goal and keeps its one scene going).
pub fn install(world: &mut World, schedule: &mut Schedule) {
    world.insert_resource(SceneSave::default());
    schedule.add_systems(scenes.after(TickSet::Field));
}

/// Last in the tick, after the field updates (so rock a blast breaks in the tick a ship is
/// lost is broken in the scene left behind, not in the one put back): a ship lost this tick
/// restarts the saved scene; otherwise the first tick and a checkpoint reached save it.
fn scenes(world: &mut World) {
    let lost = world.resource::<Messages<ShipDestroyed>>().iter_current_update_messages().count() > 0;
    let reached = world.resource::<Messages<CheckpointReached>>().iter_current_update_messages().count() > 0;
    let playing = goal(world).is_some_and(|g| g.outcome == super::Outcome::Playing);
    let saved = world.resource::<SceneSave>().0.is_some();
    if lost && saved && playing {
        restart(world);
    } else if reached || !saved {
        let scene = capture(world);
        world.resource_mut::<SceneSave>().0 = Some(Box::new(scene));
    }
}

fn goal(world: &mut World) -> Option<Goal> {
    world.query::<&Goal>().iter(world).next().copied()
}

/// The whole game but its counters, hashed as `Game::state_hash` hashes it.
pub(super) fn capture(world: &mut World) -> Scene {
    let registry = world.resource::<StateRegistry>().clone();
    let sim = world.resource::<Particles>().0.state().clone();
    let columns = registry.save(world);
    let mut h = StateHasher::default();
    hash_world(&mut h, world.resource::<Particles>().0.state_hash(), &columns);
    Scene { sim, columns, hash: h.finish() }
}

/// Puts `scene`'s particles and entities in place (the ids handed out so far stay so).
pub(super) fn apply(world: &mut World, scene: &Scene) -> Result<(), String> {
    let last_id = world.resource::<IdAllocator>().last();
    let registry = world.resource::<StateRegistry>().clone();
    world.resource_mut::<Particles>().0.restore(scene.sim.clone()).map_err(|e| format!("scene: {e}"))?;
    registry.load(world, &scene.columns, last_id).map_err(|e| format!("scene: {e}"))
}

/// Puts the saved scene back; what the loss changed (ships lost) carries over, and each ship
/// starts cold and still at its spawn point.
fn restart(world: &mut World) {
    let ships_lost = goal(world).map_or(0, |g| g.ships_lost);
    let destroyed: Vec<(StableId, u32)> =
        world.query::<(&StableId, &Ship)>().iter(world).map(|(id, s)| (*id, s.destroyed)).collect();
    let scene = world.resource::<SceneSave>().0.clone().expect("restart needs a saved scene");
    // The scene was taken from this game or checked as a snapshot loaded (`Game::restore`),
    // so it fits: a failure is a programming error.
    apply(world, &scene).expect("the saved scene fits the game");
    for mut g in world.query::<&mut Goal>().iter_mut(world) {
        g.ships_lost = ships_lost;
    }
    for (id, mut ship, mut heat, mut body, spawn) in
        world.query::<(&StableId, &mut Ship, &mut ShipHeat, &mut Body, &SpawnPoint)>().iter_mut(world)
    {
        ship.destroyed = destroyed.iter().find(|(i, _)| i == id).map_or(ship.destroyed, |(_, d)| *d);
        *heat = ShipHeat::default();
        *body = Body { pos: spawn.0, prev_pos: spawn.0, vel: Vec2::ZERO };
    }
}
