//! Rules set: the ship's heat gauge, its health: magma and hot steam heat it through its
//! interactors, water and ice cool it, and it sheds heat slowly. Held at full for 1.5 s (not
//! cooled below full in time, by water say) the ship explodes and a new one starts at its
//! spawn point (the level's start, or the last checkpoint reached).

use bevy_ecs::prelude::*;

use bevy_ecs::message::MessageRegistry;
use glam::Vec2;

use super::interactors::Heated;
use super::resources::{StableId, TICK_DT};
use super::schedule::TickSet;
use super::ship::{Body, Ship, ShipDestroyed, SpawnPoint};
use super::state::{StateComponent, StateRegistry};

/// Gauge per unit of heat received by the interactors (full gauge = 1).
pub const HEAT_TO_GAUGE: f32 = 0.002;
/// Gauge shed per second with nothing touching.
pub const GAUGE_COOLING: f32 = 0.08;
/// The gauge can read past full so the HUD can show how far over the ship is.
pub const GAUGE_MAX: f32 = 1.5;
/// Ticks at full gauge before the ship explodes.
pub const OVERHEAT_TICKS: u32 = 90;

#[derive(Component, Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ShipHeat {
    pub gauge: f32,
    /// Ticks the gauge has been at full or over.
    pub overheated: u32,
}

impl StateComponent for ShipHeat {
    const NAME: &'static str = "ShipHeat";
    fn floats(&self) -> Vec<f32> {
        vec![self.gauge]
    }
}

/// The heat rule: the gauge and what it reads.
pub fn install(world: &mut World, schedule: &mut Schedule) {
    world.resource_mut::<StateRegistry>().register::<ShipHeat>();
    MessageRegistry::register_message::<ShipDestroyed>(world);
    schedule.add_systems((ship_heat, overheat).chain().in_set(TickSet::Rules));
}

pub fn ship_heat(
    mut heated: MessageReader<Heated>,
    mut ships: Query<(&StableId, &mut ShipHeat), With<Ship>>,
) {
    let received: Vec<Heated> = heated.read().copied().collect();
    for (id, mut heat) in &mut ships {
        let gain: f32 = received.iter().filter(|m| m.owner == *id).map(|m| m.heat).sum();
        heat.gauge = (heat.gauge + gain * HEAT_TO_GAUGE - GAUGE_COOLING * TICK_DT).clamp(0.0, GAUGE_MAX);
        heat.overheated = if heat.gauge >= 1.0 { heat.overheated.saturating_add(1) } else { 0 };
    }
}

/// A ship at full gauge for `OVERHEAT_TICKS` explodes; the next starts cold at the spawn point.
pub(super) fn overheat(
    mut ships: Query<(&StableId, &mut Ship, &mut ShipHeat, &mut Body, &SpawnPoint)>,
    mut destroyed: MessageWriter<ShipDestroyed>,
) {
    let mut list: Vec<_> = ships.iter_mut().filter(|(_, _, h, ..)| h.overheated >= OVERHEAT_TICKS).collect();
    list.sort_by_key(|(id, ..)| **id);
    for (id, mut ship, mut heat, mut body, spawn) in list {
        destroyed.write(ShipDestroyed { ship: *id, at: body.pos });
        ship.destroyed = ship.destroyed.saturating_add(1);
        *heat = ShipHeat::default();
        *body = Body { pos: spawn.0, prev_pos: spawn.0, vel: Vec2::ZERO };
    }
}
