//! The player's ship: stick input becomes thrust; the ship flies with light gravity and drag and
//! slides along walls. Its collisions with particles come from its interactors, not from here.

use bevy_ecs::prelude::*;
use glam::Vec2;

use super::EntityKind;
use super::coupling::Coupled;
use super::flight::slide;
use super::interactors::Interactors;
use super::particles::Particles;
use super::resources::{IdAllocator, StableId, TICK_DT, TickInput};
use super::rules::ShipHeat;
use super::schedule::TickSet;
use super::state::{StateComponent, StateRegistry};
use crate::level::Level;

/// Thrust at full stick deflection, px/s².
pub const THRUST: f32 = 900.0;
/// The cave pulls the ship down gently so letting go of the stick means sinking.
pub const GRAVITY: f32 = 120.0;
/// Linear drag per second: terminal speed at full thrust is about THRUST / DRAG.
pub const DRAG: f32 = 2.2;
pub const MAX_SPEED: f32 = 480.0;
pub const SHIP_RADIUS: f32 = 9.0;
/// The ship's mass in water particles (coupling.rs): heavy enough that full thrust dives it to
/// the floor of a deep lake and drives it through packed water, light enough that a shallow
/// lake holds it up and a jet of water carries it off.
pub const SHIP_MASS: f32 = 200.0;
/// Interactors on the ship's hull ring (plus one at its centre).
const SHIP_INTERACTORS: usize = 8;
const SHIP_INTERACTOR_RADIUS: f32 = 3.0;

#[derive(Component, Clone, Copy, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct Ship {
    /// Where the nose points, radians, 0 = +x; turns toward the aim (or flight) direction.
    pub angle: f32,
    /// Desired acceleration for this tick, from input.
    pub intent: Vec2,
    /// Ships lost so far (each one overheated and exploded).
    pub destroyed: u32,
}

/// Where a new ship starts after one is destroyed.
#[derive(Component, Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SpawnPoint(pub Vec2);

impl StateComponent for SpawnPoint {
    const NAME: &'static str = "SpawnPoint";
    fn floats(&self) -> Vec<f32> {
        vec![self.0.x, self.0.y]
    }
}

/// A ship exploded (overheated) at `at`.
#[derive(Message, Clone, Copy, Debug, PartialEq)]
pub struct ShipDestroyed {
    pub ship: StableId,
    pub at: Vec2,
}

/// Position with its previous value, so rendering can interpolate between ticks.
#[derive(Component, Clone, Copy, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct Body {
    pub pos: Vec2,
    pub prev_pos: Vec2,
    pub vel: Vec2,
}

impl StateComponent for Ship {
    const NAME: &'static str = "Ship";
    fn floats(&self) -> Vec<f32> {
        vec![self.angle, self.intent.x, self.intent.y]
    }
}

impl StateComponent for Body {
    const NAME: &'static str = "Body";
    fn floats(&self) -> Vec<f32> {
        vec![self.pos.x, self.pos.y, self.prev_pos.x, self.prev_pos.y, self.vel.x, self.vel.y]
    }
}

/// The ship feature: its components, its spawn at the level's start, and its flight systems.
pub fn install(world: &mut World, schedule: &mut Schedule, level: &Level) {
    let mut registry = world.resource_mut::<StateRegistry>();
    registry.register::<Ship>();
    registry.register::<Body>();
    registry.register::<SpawnPoint>();
    let (sx, sy) = level.file.ship_start;
    let start = Vec2::new(sx, sy);
    let hull = {
        let sim = &mut world.resource_mut::<Particles>().0;
        Interactors::ring(sim, start, SHIP_RADIUS, SHIP_INTERACTORS, SHIP_INTERACTOR_RADIUS)
    };
    let id = world.resource_mut::<IdAllocator>().allocate();
    world.spawn((
        id,
        EntityKind::Ship,
        Ship::default(),
        ShipHeat::default(),
        hull,
        Coupled { mass: SHIP_MASS },
        Body { pos: start, prev_pos: start, vel: Vec2::ZERO },
        SpawnPoint(start),
    ));
    schedule.add_systems((ship_intent.in_set(TickSet::Input), ship_motion.in_set(TickSet::Prepare)));
}

/// Input set: the stick sets the intent; the aim stick (or the flight direction) turns the nose.
pub fn ship_intent(input: Res<TickInput>, mut ships: Query<(&mut Ship, &Body)>) {
    let frame = input.0;
    for (mut ship, body) in &mut ships {
        ship.intent = frame.move_vec() * THRUST;
        let look = if frame.aim_vec() != Vec2::ZERO { frame.aim_vec() } else { body.vel };
        if look.length_squared() > 1e-3 {
            ship.angle = libm::atan2f(look.y, look.x);
        }
    }
}

/// Prepare set: semi-implicit Euler at the fixed tick, then slide along walls.
pub fn ship_motion(particles: Res<Particles>, mut ships: Query<(&Ship, &mut Body)>) {
    let field = particles.0.field();
    for (ship, mut body) in &mut ships {
        body.prev_pos = body.pos;
        let accel = ship.intent + Vec2::new(0.0, GRAVITY) - body.vel * DRAG;
        body.vel = (body.vel + accel * TICK_DT).clamp_length_max(MAX_SPEED);
        slide(field, &mut body, SHIP_RADIUS);
    }
}
