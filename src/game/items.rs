//! Items: gems, collected for score when the ship's interactors touch theirs, and checkpoints,
//! which once touched are where a lost ship restarts.

use bevy_ecs::message::MessageRegistry;
use bevy_ecs::prelude::*;
use glam::Vec2;

use super::EntityKind;
use super::interactors::{EntityHit, Interactors, Ring, spawn_standing};
use super::particles::Particles;
use super::resources::StableId;
use super::schedule::TickSet;
use super::ship::{Body, SpawnPoint};
use super::state::{StateComponent, StateRegistry};
use crate::level::{EntitySpec, Level};

const GEM_RING: Ring = Ring { radius: 4.0, count: 4, each: 2.5 };
const CHECKPOINT_RING: Ring = Ring { radius: 10.0, count: 6, each: 3.0 };

#[derive(Component, Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Gem {
    pub collected: bool,
}

impl StateComponent for Gem {
    const NAME: &'static str = "Gem";
}

#[derive(Component, Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Checkpoint {
    pub reached: bool,
}

impl StateComponent for Checkpoint {
    const NAME: &'static str = "Checkpoint";
}

/// The ship took a gem.
#[derive(Message, Clone, Copy, Debug, PartialEq)]
pub struct GemCollected {
    pub gem: StableId,
    pub by: StableId,
}

/// The ship touched a checkpoint: it restarts there from now on.
#[derive(Message, Clone, Copy, Debug, PartialEq)]
pub struct CheckpointReached {
    pub checkpoint: StableId,
    pub by: StableId,
}

pub fn install(world: &mut World, schedule: &mut Schedule, level: &Level) {
    let mut registry = world.resource_mut::<StateRegistry>();
    registry.register::<Gem>();
    registry.register::<Checkpoint>();
    MessageRegistry::register_message::<GemCollected>(world);
    MessageRegistry::register_message::<CheckpointReached>(world);
    for spec in &level.file.entities {
        match spec {
            EntitySpec::Gem { pos } => {
                spawn_standing(
                    world,
                    Vec2::new(pos.0, pos.1),
                    GEM_RING,
                    EntityKind::Gem,
                    Gem { collected: false },
                );
            }
            EntitySpec::Checkpoint { pos } => {
                let checkpoint = Checkpoint { reached: false };
                spawn_standing(
                    world,
                    Vec2::new(pos.0, pos.1),
                    CHECKPOINT_RING,
                    EntityKind::Checkpoint,
                    checkpoint,
                );
            }
            _ => {}
        }
    }
    schedule.add_systems(
        (collect_gems, reach_checkpoints)
            .chain()
            .in_set(TickSet::Rules)
            .after(super::survivors::rescue_and_loss),
    );
}

/// The ship entities touching an entity of `kind` this tick: (that entity, the ship).
pub(super) fn ship_touches(
    hits: &mut MessageReader<EntityHit>,
    kind: EntityKind,
) -> Vec<(StableId, StableId)> {
    hits.read()
        .filter_map(|h| h.with(kind))
        .filter(|(_, _, other)| *other == EntityKind::Ship)
        .map(|(item, ship, _)| (item, ship))
        .collect()
}

/// Rules set: a gem the ship touches is collected, and its interactors leave the world.
pub(super) fn collect_gems(
    mut hits: MessageReader<EntityHit>,
    mut particles: ResMut<Particles>,
    mut gems: Query<(&StableId, &mut Gem, &mut Interactors)>,
    mut collected: MessageWriter<GemCollected>,
) {
    let touches = ship_touches(&mut hits, EntityKind::Gem);
    let mut list: Vec<_> = gems.iter_mut().filter(|(_, g, _)| !g.collected).collect();
    list.sort_by_key(|(id, ..)| **id);
    for (id, mut gem, mut ring) in list {
        if let Some(&(_, by)) = touches.iter().find(|(g, _)| g == id) {
            gem.collected = true;
            collected.write(GemCollected { gem: *id, by });
            ring.release(&mut particles.0);
        }
    }
}

/// Rules set: a checkpoint the ship touches becomes its spawn point.
fn reach_checkpoints(
    mut hits: MessageReader<EntityHit>,
    checkpoints: Query<(&StableId, &Body), With<Checkpoint>>,
    mut marks: Query<(&StableId, &mut Checkpoint)>,
    mut ships: Query<(&StableId, &mut SpawnPoint)>,
    mut reached: MessageWriter<CheckpointReached>,
) {
    let mut touches = ship_touches(&mut hits, EntityKind::Checkpoint);
    touches.sort();
    for (cp, ship) in touches {
        let Some((_, body)) = checkpoints.iter().find(|(id, _)| **id == cp) else { continue };
        if let Some((_, mut spawn)) = ships.iter_mut().find(|(id, _)| **id == ship)
            && spawn.0 != body.pos
        {
            spawn.0 = body.pos;
            reached.write(CheckpointReached { checkpoint: cp, by: ship });
        }
        if let Some((_, mut mark)) = marks.iter_mut().find(|(id, _)| **id == cp) {
            mark.reached = true;
        }
    }
}
