//! Rules set: the ship's heat gauge, its health: magma and hot steam heat it through its
//! interactors (enemy shots and contact too, in their features), it sheds heat slowly on its
//! own and fast while water or ice touch it. Held at full for 1.5 s (not cooled below full in
//! time, by water say) the ship explodes and a new one starts at its spawn point (the level's
//! start, or the last checkpoint reached). Enemies keep the same gauge.

use bevy_ecs::prelude::*;

use bevy_ecs::message::MessageRegistry;
use glam::Vec2;

use super::flight::{Media, touches};
use super::interactors::{Heated, Touched};
use super::particles::Particles;
use super::resources::{StableId, TICK_DT};
use super::schedule::TickSet;
use super::ship::{Body, Ship, ShipDestroyed, SpawnPoint};
use super::state::{StateComponent, StateRegistry};
use super::suits::{COLD_GAIN, Wearing};
use crate::sim::MaterialId;

/// Gauge per unit of heat received by the interactors (full gauge = 1).
pub const HEAT_TO_GAUGE: f32 = 0.002;
/// Gauge shed per second with nothing touching.
pub const GAUGE_COOLING: f32 = 0.08;
/// Gauge shed per second more while water or ice touch (the talk: dive into water to cool).
pub const WATER_COOLING: f32 = 0.8;
/// The materials whose touch drains the gauge fast.
const COOLANTS: [&str; 2] = ["water", "ice"];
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
    let coolants = {
        let table = world.resource::<Particles>().0.table();
        COOLANTS.iter().filter_map(|name| table.id(name)).collect()
    };
    world.insert_resource(Coolants(coolants));
    Media::install(world);
    MessageRegistry::register_message::<ShipDestroyed>(world);
    schedule.add_systems((ship_heat, overheat).chain().in_set(TickSet::Rules));
}

/// The materials that drain a heat gauge fast, by id.
#[derive(Resource, Clone, Debug)]
pub(super) struct Coolants(Vec<MaterialId>);

impl Coolants {
    /// Whether `owner`'s interactors touched a coolant this tick.
    pub(super) fn cool(&self, touched: &[Touched], owner: StableId) -> bool {
        touches(touched, owner, &self.0)
    }
}

/// A heat gauge one tick on: plus the heat its interactors received, less the slow loss, less
/// the fast drain while `cooled` (hot water still heats, through `heat`).
pub(super) fn gauge_after(gauge: f32, heat: f32, cooled: bool) -> f32 {
    let loss = GAUGE_COOLING + if cooled { WATER_COOLING } else { 0.0 };
    (gauge + heat * HEAT_TO_GAUGE - loss * TICK_DT).clamp(0.0, GAUGE_MAX)
}

/// The heat all of `owner`'s interactors received this tick.
pub(super) fn heat_of(heated: &[Heated], owner: StableId) -> f32 {
    heated.iter().filter(|m| m.owner == owner).map(|m| m.heat).sum()
}

/// Rules set: each ship's gauge takes the tick's heat and cooling; in the inverter suit it
/// measures cold instead (cold fills it, `COLD_GAIN` times as strongly, and magma drains it).
pub fn ship_heat(
    coolants: Res<Coolants>,
    media: Res<Media>,
    mut heated: MessageReader<Heated>,
    mut touched: MessageReader<Touched>,
    mut ships: Query<(&StableId, &mut ShipHeat, Option<&Wearing>), With<Ship>>,
) {
    let heated: Vec<Heated> = heated.read().copied().collect();
    let touched: Vec<Touched> = touched.read().copied().collect();
    for (id, mut heat, wearing) in &mut ships {
        let received = heat_of(&heated, *id);
        heat.gauge = if wearing.is_some_and(Wearing::inverted) {
            gauge_after(heat.gauge, -received * COLD_GAIN, media.slowed(&touched, *id))
        } else {
            gauge_after(heat.gauge, received, coolants.cool(&touched, *id))
        };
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
