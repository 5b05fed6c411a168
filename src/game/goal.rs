//! The level's goal: the exit opens once every survivor is rescued or lost, and the ship flying
//! into it (its interactors touching the exit's) completes the level; more than `MAX_LOST`
//! survivors lost fails it. The result (rescued, lost, gems, enemies destroyed, time, ships lost,
//! score) is game state on a level entity, so replays and regression tests can assert it.

use bevy_ecs::message::MessageRegistry;
use bevy_ecs::prelude::*;
use bevy_ecs::system::SystemParam;
use glam::Vec2;

use super::EntityKind;
use super::enemies::EnemyDestroyed;
use super::interactors::{EntityHit, Ring, spawn_standing};
use super::items::GemCollected;
use super::resources::{IdAllocator, StableId, TICK_HZ, TickCount};
use super::schedule::TickSet;
use super::ship::ShipDestroyed;
use super::state::{StateComponent, StateRegistry};
use super::survivors::{Lost, Rescued};
use crate::level::{EntitySpec, Level};

/// More survivors lost than this fails the level.
pub const MAX_LOST: u32 = 5;
/// Score per survivor rescued, and what a lost survivor and a lost ship cost.
pub const RESCUE_SCORE: u32 = 1000;
pub const GEM_SCORE: u32 = 500;
pub const LOST_COST: u32 = 250;
pub const SHIP_COST: u32 = 100;
pub const ENEMY_SCORE: u32 = 200;
const EXIT_RING: Ring = Ring { radius: 12.0, count: 8, each: 4.0 };

#[derive(Component, Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Exit {
    pub open: bool,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Outcome {
    Playing,
    /// The ship left through the exit.
    Completed,
    /// Too many survivors were lost.
    Failed,
}

/// The level's result so far (on the level entity).
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Goal {
    pub outcome: Outcome,
    pub survivors: u32,
    pub rescued: u32,
    pub lost: u32,
    pub ships_lost: u32,
    pub gems: u32,
    pub gems_total: u32,
    pub enemies_destroyed: u32,
    /// The tick the outcome was decided.
    pub finished_at: Option<u64>,
}

impl Goal {
    pub fn score(&self) -> u32 {
        (self.rescued * RESCUE_SCORE + self.gems * GEM_SCORE + self.enemies_destroyed * ENEMY_SCORE)
            .saturating_sub(self.lost * LOST_COST + self.ships_lost * SHIP_COST)
    }

    /// Rescued or lost: nobody left waiting.
    pub fn all_accounted_for(&self) -> bool {
        self.rescued.saturating_add(self.lost) >= self.survivors
    }
}

impl StateComponent for Goal {
    const NAME: &'static str = "Goal";
}

impl StateComponent for Exit {
    const NAME: &'static str = "Exit";
}

/// The level ended (completed or failed) this tick.
#[derive(Message, Clone, Copy, Debug, PartialEq)]
pub struct Finished {
    pub outcome: Outcome,
}

/// The result as `--stats-json` reports it and a replay records it.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LevelResult {
    pub outcome: Outcome,
    pub survivors: u32,
    pub rescued: u32,
    pub lost: u32,
    pub ships_lost: u32,
    pub gems: u32,
    pub gems_total: u32,
    /// Absent from replays recorded before there were enemies.
    #[serde(default)]
    pub enemies_destroyed: u32,
    pub score: u32,
    /// Seconds of play until the outcome (or so far).
    pub time: f32,
}

impl LevelResult {
    pub fn of(goal: &Goal, tick: u64) -> LevelResult {
        let ticks = goal.finished_at.unwrap_or(tick);
        LevelResult {
            outcome: goal.outcome,
            survivors: goal.survivors,
            rescued: goal.rescued,
            lost: goal.lost,
            ships_lost: goal.ships_lost,
            gems: goal.gems,
            gems_total: goal.gems_total,
            enemies_destroyed: goal.enemies_destroyed,
            score: goal.score(),
            time: ticks as f32 / TICK_HZ as f32,
        }
    }
}

/// A format-2 level gets its goal and exits; a sandbox (format 1) gets neither.
pub fn install(world: &mut World, schedule: &mut Schedule, level: &Level) {
    let mut registry = world.resource_mut::<StateRegistry>();
    registry.register::<Goal>();
    registry.register::<Exit>();
    MessageRegistry::register_message::<Finished>(world);
    if level.file.is_sandbox() {
        return;
    }
    let count = |f: fn(&EntitySpec) -> bool| level.file.entities.iter().filter(|e| f(e)).count() as u32;
    let survivors = count(|e| matches!(e, EntitySpec::Survivor { .. }));
    let gems_total = count(|e| matches!(e, EntitySpec::Gem { .. }));
    let goal = Goal {
        outcome: Outcome::Playing,
        survivors,
        rescued: 0,
        lost: 0,
        ships_lost: 0,
        gems: 0,
        gems_total,
        enemies_destroyed: 0,
        finished_at: None,
    };
    let id = world.resource_mut::<IdAllocator>().allocate();
    world.spawn((id, EntityKind::Level, goal));
    for spec in &level.file.entities {
        let EntitySpec::Exit { pos } = spec else { continue };
        spawn_standing(
            world,
            Vec2::new(pos.0, pos.1),
            EXIT_RING,
            EntityKind::Exit,
            Exit { open: survivors == 0 },
        );
    }
    schedule.add_systems(
        (tally, leave_through_exit)
            .chain()
            .in_set(TickSet::Rules)
            .after(super::survivors::rescue_and_loss)
            .after(super::items::collect_gems),
    );
}

/// The tick's scored events; each system that counts them reads them once.
#[derive(SystemParam)]
pub(super) struct TickEvents<'w, 's> {
    rescued: MessageReader<'w, 's, Rescued>,
    lost: MessageReader<'w, 's, Lost>,
    ships_lost: MessageReader<'w, 's, ShipDestroyed>,
    gems: MessageReader<'w, 's, GemCollected>,
    enemies_destroyed: MessageReader<'w, 's, EnemyDestroyed>,
}

/// How many of each scored event the tick had.
pub(super) struct EventCounts {
    pub rescued: u32,
    pub lost: u32,
    pub ships_lost: u32,
    pub gems: u32,
    pub enemies_destroyed: u32,
}

impl TickEvents<'_, '_> {
    pub(super) fn count(&mut self) -> EventCounts {
        EventCounts {
            rescued: self.rescued.read().count() as u32,
            lost: self.lost.read().count() as u32,
            ships_lost: self.ships_lost.read().count() as u32,
            gems: self.gems.read().count() as u32,
            enemies_destroyed: self.enemies_destroyed.read().count() as u32,
        }
    }
}

/// Rules set: rescues, losses and lost ships counted; too many lost fails the level; the exits
/// open once nobody is left waiting.
fn tally(
    tick: Res<TickCount>,
    mut events: TickEvents,
    mut goals: Query<&mut Goal>,
    mut exits: Query<&mut Exit>,
    mut finished: MessageWriter<Finished>,
) {
    let n = events.count();
    for mut goal in &mut goals {
        if goal.outcome != Outcome::Playing {
            continue;
        }
        goal.rescued = goal.rescued.saturating_add(n.rescued);
        goal.lost = goal.lost.saturating_add(n.lost);
        goal.ships_lost = goal.ships_lost.saturating_add(n.ships_lost);
        goal.gems = goal.gems.saturating_add(n.gems);
        goal.enemies_destroyed = goal.enemies_destroyed.saturating_add(n.enemies_destroyed);
        if goal.lost > MAX_LOST {
            goal.outcome = Outcome::Failed;
            goal.finished_at = Some(tick.0 + 1);
            finished.write(Finished { outcome: Outcome::Failed });
        }
        let open = goal.all_accounted_for() && goal.outcome == Outcome::Playing;
        for mut exit in &mut exits {
            exit.open = open;
        }
    }
}

/// Rules set: the ship touching an open exit completes the level.
fn leave_through_exit(
    tick: Res<TickCount>,
    mut hits: MessageReader<EntityHit>,
    exits: Query<(&StableId, &Exit)>,
    mut goals: Query<&mut Goal>,
    mut finished: MessageWriter<Finished>,
) {
    let left = hits.read().filter_map(|h| h.with(EntityKind::Exit)).any(|(exit, _, other)| {
        other == EntityKind::Ship && exits.iter().any(|(id, e)| *id == exit && e.open)
    });
    for mut goal in &mut goals {
        if left && goal.outcome == Outcome::Playing {
            goal.outcome = Outcome::Completed;
            goal.finished_at = Some(tick.0 + 1);
            finished.write(Finished { outcome: Outcome::Completed });
        }
    }
}
