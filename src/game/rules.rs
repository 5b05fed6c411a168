//! Rules set: what collision messages do to the game. For now the ship's heat gauge: magma and
//! hot steam heat it through its interactors, water and ice cool it, and it sheds heat slowly.

use bevy_ecs::prelude::*;

use super::interactors::ShipHeated;
use super::resources::{StableId, TICK_DT};
use super::schedule::TickSet;
use super::ship::Ship;
use super::state::{StateComponent, StateRegistry};

/// Gauge per unit of heat received by the interactors (full gauge = 1).
pub const HEAT_TO_GAUGE: f32 = 0.002;
/// Gauge shed per second with nothing touching.
pub const GAUGE_COOLING: f32 = 0.08;
/// The gauge can read past full so the HUD can show how far over the ship is.
pub const GAUGE_MAX: f32 = 1.5;

#[derive(Component, Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ShipHeat {
    pub gauge: f32,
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
    schedule.add_systems(ship_heat.in_set(TickSet::Rules));
}

pub fn ship_heat(
    mut heated: MessageReader<ShipHeated>,
    mut ships: Query<(&StableId, &mut ShipHeat), With<Ship>>,
) {
    let received: Vec<ShipHeated> = heated.read().copied().collect();
    for (id, mut heat) in &mut ships {
        let gain: f32 = received.iter().filter(|m| m.ship == *id).map(|m| m.heat).sum();
        heat.gauge = (heat.gauge + gain * HEAT_TO_GAUGE - GAUGE_COOLING * TICK_DT).clamp(0.0, GAUGE_MAX);
    }
}
