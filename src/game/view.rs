//! A plain view of the game for rendering, sound and the HUD: where the waiting survivors, the
//! exits, the missiles, the gems, the checkpoints, the switches, the enemies and their shots,
//! the suits, pods and magnets are, the level's result so far, and what
//! happened this tick. Read once a tick; never the game's internals.

use bevy_ecs::prelude::*;
use glam::Vec2;

use super::Game;
use super::enemies::{Enemy, EnemyKind};
use super::gates::{Switch, SwitchThrown};
use super::goal::{Exit, Finished, Goal, LevelResult, Outcome, TickEvents};
use super::items::{Checkpoint, CheckpointReached, Gem, GemCollected};
use super::laser::Beam;
use super::magnets::Electromagnet;
use super::missiles::{Exploded, Launched, Missile};
use super::pods::{POD_CAPACITY, Pod, PodBurst};
use super::resources::StableId;
use super::schedule::TickSet;
use super::ship::Body;
use super::shots::Shot;
use super::suits::{SuitKind, SuitPickup, SuitTaken, Wearing};
use super::survivors::{Survivor, SurvivorState};

#[derive(Clone, Debug, Default, PartialEq)]
pub struct GameView {
    /// Survivors still waiting to be rescued.
    pub survivors: Vec<Vec2>,
    /// Exits and whether each is open.
    pub exits: Vec<(Vec2, bool)>,
    /// Missiles in flight: position and heading (radians).
    pub missiles: Vec<(Vec2, f32)>,
    /// Gems not yet collected.
    pub gems: Vec<Vec2>,
    /// Checkpoints and whether the ship has reached each.
    pub checkpoints: Vec<(Vec2, bool)>,
    /// Switches and whether each has been thrown.
    pub switches: Vec<(Vec2, bool)>,
    /// Live enemies: kind, position and facing (radians; a turret faces the ship).
    pub enemies: Vec<(EnemyKind, Vec2, f32)>,
    /// Enemy shots in flight.
    pub shots: Vec<Vec2>,
    /// Laser beams firing: from the nose to where each ends.
    pub lasers: Vec<(Vec2, Vec2)>,
    /// Suits lying in the cave.
    pub suits: Vec<(Vec2, SuitKind)>,
    /// The suit the ship wears.
    pub suit: Option<SuitKind>,
    /// Pods: position and how full (0..=1).
    pub pods: Vec<(Vec2, f32)>,
    /// Electromagnets and whether each is on.
    pub magnets: Vec<(Vec2, bool)>,
    /// `None` on a sandbox level (format 1).
    pub result: Option<LevelResult>,
    /// What happened this tick (for sound).
    pub report: TickReport,
}

/// What happened in the last tick, from its messages: output for sound and effects, rebuilt
/// every tick, not game state.
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq)]
pub struct TickReport {
    pub rescued: u32,
    pub lost: u32,
    pub ships_destroyed: u32,
    pub missiles_launched: u32,
    pub missiles_exploded: u32,
    pub enemies_destroyed: u32,
    /// Gems, suits and checkpoints taken.
    pub pickups: u32,
    pub switches_thrown: u32,
    pub pods_burst: u32,
    pub finished: Option<Outcome>,
}

/// The report feature: one system after every rule.
pub fn install(world: &mut World, schedule: &mut Schedule) {
    world.insert_resource(TickReport::default());
    schedule.add_systems(report.in_set(TickSet::Field));
}

pub(super) fn report(
    mut out: ResMut<TickReport>,
    mut events: TickEvents,
    mut finished: MessageReader<Finished>,
    (mut launched, mut exploded): (MessageReader<Launched>, MessageReader<Exploded>),
    taken: (MessageReader<GemCollected>, MessageReader<SuitTaken>, MessageReader<CheckpointReached>),
    (mut thrown, mut burst): (MessageReader<SwitchThrown>, MessageReader<PodBurst>),
) {
    let n = events.count();
    let (mut gems, mut suits, mut checkpoints) = taken;
    let pickups = gems.read().count() + suits.read().count() + checkpoints.read().count();
    *out = TickReport {
        rescued: n.rescued,
        lost: n.lost,
        ships_destroyed: n.ships_lost,
        missiles_launched: launched.read().count() as u32,
        missiles_exploded: exploded.read().count() as u32,
        enemies_destroyed: n.enemies_destroyed,
        pickups: pickups as u32,
        switches_thrown: thrown.read().count() as u32,
        pods_burst: burst.read().count() as u32,
        finished: finished.read().last().map(|f| f.outcome),
    };
}

impl Game {
    /// The level's result so far; `None` on a sandbox level (format 1).
    pub fn result(&mut self) -> Option<LevelResult> {
        let tick = self.tick();
        level_result(self.world_mut(), tick)
    }

    /// What is drawn and heard this tick, entities in stable-id order.
    pub fn view(&mut self) -> GameView {
        let tick = self.tick();
        let world = self.world_mut();
        let mut q = world.query::<(&StableId, &Survivor, &Body)>();
        let survivors = by_id(
            q.iter(world).filter(|(_, s, _)| s.state == SurvivorState::Waiting).map(|(id, _, b)| (id, b.pos)),
        );
        let mut q = world.query::<(&StableId, &Exit, &Body)>();
        let exits = by_id(q.iter(world).map(|(id, e, b)| (id, (b.pos, e.open))));
        let mut q = world.query::<(&StableId, &Missile, &Body)>();
        let missiles = by_id(q.iter(world).map(|(id, _, b)| (id, (b.pos, libm::atan2f(b.vel.y, b.vel.x)))));
        let mut q = world.query::<(&StableId, &Gem, &Body)>();
        let gems = by_id(q.iter(world).filter(|(_, g, _)| !g.collected).map(|(id, _, b)| (id, b.pos)));
        let mut q = world.query::<(&StableId, &Checkpoint, &Body)>();
        let checkpoints = by_id(q.iter(world).map(|(id, c, b)| (id, (b.pos, c.reached))));
        let mut q = world.query::<(&StableId, &Switch, &Body)>();
        let switches = by_id(q.iter(world).map(|(id, s, b)| (id, (b.pos, s.thrown))));
        let ship = {
            let mut q = world.query::<(&StableId, &Body, &super::Ship)>();
            q.iter(world).min_by_key(|(id, ..)| **id).map(|(_, b, _)| b.pos)
        };
        let mut q = world.query::<(&StableId, &Enemy, &Body)>();
        let enemies = by_id(
            q.iter(world)
                .filter(|(_, e, _)| e.alive)
                .map(|(id, e, b)| (id, (e.kind, b.pos, facing(e, b, ship)))),
        );
        let mut q = world.query::<(&StableId, &Shot, &Body)>();
        let shots = by_id(q.iter(world).map(|(id, _, b)| (id, b.pos)));
        let mut q = world.query::<(&StableId, &Beam)>();
        let lasers = by_id(q.iter(world).filter(|(_, b)| b.on).map(|(id, b)| (id, (b.from, b.to))));
        let mut q = world.query::<(&StableId, &SuitPickup, &Body)>();
        let suits = by_id(q.iter(world).map(|(id, s, b)| (id, (b.pos, s.suit))));
        let suit = {
            let mut q = world.query::<(&StableId, &Wearing)>();
            q.iter(world).min_by_key(|(id, _)| **id).and_then(|(_, w)| w.suit)
        };
        let mut q = world.query::<(&StableId, &Pod, &Body)>();
        let full = |p: &Pod| p.amount as f32 / POD_CAPACITY as f32;
        let pods = by_id(q.iter(world).map(|(id, p, b)| (id, (b.pos, full(p)))));
        let mut q = world.query::<(&StableId, &Electromagnet, &Body)>();
        let magnets = by_id(q.iter(world).map(|(id, m, b)| (id, (b.pos, m.on))));
        let result = level_result(world, tick);
        GameView {
            survivors,
            exits,
            missiles,
            gems,
            checkpoints,
            switches,
            enemies,
            shots,
            lasers,
            suits,
            suit,
            pods,
            magnets,
            result,
            report: *world.resource::<TickReport>(),
        }
    }
}

fn level_result(world: &mut World, tick: u64) -> Option<LevelResult> {
    let mut q = world.query::<&Goal>();
    q.iter(world).next().map(|g| LevelResult::of(g, tick))
}

/// The items in stable-id order (queries iterate in archetype order).
fn by_id<'a, T>(items: impl Iterator<Item = (&'a StableId, T)>) -> Vec<T> {
    let mut list: Vec<(StableId, T)> = items.map(|(id, t)| (*id, t)).collect();
    list.sort_by_key(|(id, _)| *id);
    list.into_iter().map(|(_, t)| t).collect()
}

/// Which way an enemy is drawn facing: a turret toward the ship, a crawler along its walk.
fn facing(enemy: &Enemy, body: &Body, ship: Option<Vec2>) -> f32 {
    let look = match enemy.kind {
        EnemyKind::Turret => ship.map_or(Vec2::ZERO, |s| s - body.pos),
        EnemyKind::Crawler => body.vel,
    };
    libm::atan2f(look.y, look.x)
}
