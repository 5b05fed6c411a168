//! Lasers: the ship's, a beam from its nose along where it points while the button is held, and
//! the level's mounted ones, always on along their aim. A beam runs until the distance field
//! says rock (the talk's Shooter 2 lit its caves with rays marched on the field), heats the
//! particles along it, so ice in its path melts into water and rock into magma, and slowly
//! melts the soft rock where it ends into magma. The ship's heats the ship as it fires.

use bevy_ecs::prelude::*;
use glam::Vec2;

use super::EntityKind;
use super::particles::Particles;
use super::resources::{IdAllocator, StableId, TickCount, TickInput};
use super::rules::ShipHeat;
use super::schedule::TickSet;
use super::ship::{Body, SHIP_RADIUS, Ship};
use super::soft_rock::{SoftRock, break_around};
use super::state::{StateComponent, StateRegistry};
use crate::input::button;
use crate::level::{EntitySpec, Level};

/// How far the beam reaches, px.
pub const LASER_RANGE: f32 = 320.0;
/// Energy the beam deposits per tick per px of its length, J (spread over spots `SPOT_STEP`
/// apart).
pub const LASER_POWER: f32 = 40.0;
/// Heat gauge the laser costs the ship per tick held (a full gauge in about eight seconds).
pub const LASER_SHIP_HEAT: f32 = 0.002;
/// Radius of each heated spot, and of the soft rock melted where the beam ends, px.
pub const SPOT_RADIUS: f32 = 4.0;
/// Ticks between melts of the soft rock where the beam ends (it bores about 4 px each).
pub const MELT_EVERY: u64 = 10;
const SPOT_STEP: f32 = 6.0;

/// A laser this tick (a ship's or a mounted one): on or off, and its beam from where it starts
/// to where it ends.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Beam {
    pub on: bool,
    pub from: Vec2,
    pub to: Vec2,
    /// Whether it ended on rock (not at its full range).
    pub blocked: bool,
}

impl StateComponent for Beam {
    const NAME: &'static str = "Beam";
    fn floats(&self) -> Vec<f32> {
        vec![self.from.x, self.from.y, self.to.x, self.to.y]
    }
}

/// A laser the level mounts: it fires along `aim` (a unit vector) from where it stands.
#[derive(Component, Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MountedLaser {
    pub aim: Vec2,
}

impl StateComponent for MountedLaser {
    const NAME: &'static str = "MountedLaser";
    fn floats(&self) -> Vec<f32> {
        vec![self.aim.x, self.aim.y]
    }
}

pub fn install(world: &mut World, schedule: &mut Schedule, level: &Level) {
    let mut registry = world.resource_mut::<StateRegistry>();
    registry.register::<Beam>();
    registry.register::<MountedLaser>();
    let ships: Vec<Entity> = world.query_filtered::<Entity, With<Ship>>().iter(world).collect();
    for ship in ships {
        world.entity_mut(ship).insert(Beam::default());
    }
    for spec in &level.file.entities {
        let EntitySpec::Laser { pos, aim } = spec else { continue };
        let pos = Vec2::new(pos.0, pos.1);
        let laser = MountedLaser { aim: Vec2::new(aim.0, aim.1).normalize_or(Vec2::X) };
        let id = world.resource_mut::<IdAllocator>().allocate();
        let body = Body { pos, prev_pos: pos, vel: Vec2::ZERO };
        world.spawn((id, EntityKind::Laser, body, laser, Beam::default()));
    }
    schedule.add_systems((
        (aim_and_heat, fire_mounted)
            .chain()
            .in_set(TickSet::Prepare)
            .after(super::shots::fly)
            .before(super::interactors::follow_entities),
        melt_soft_rock
            .in_set(TickSet::Field)
            .after(super::soft_rock::burn_soft_rock)
            .before(super::view::report),
    ));
}

/// Prepare set: a ship holding the laser casts its beam on the field and heats what lies on it.
fn aim_and_heat(
    input: Res<TickInput>,
    mut particles: ResMut<Particles>,
    mut ships: Query<(&StableId, &Ship, &Body, &mut Beam, &mut ShipHeat)>,
) {
    let on = input.0.pressed(button::LASER);
    let mut list: Vec<_> = ships.iter_mut().collect();
    list.sort_by_key(|(id, ..)| **id);
    for (_, ship, body, mut beam, mut heat) in list {
        let dir = Vec2::new(libm::cosf(ship.angle), libm::sinf(ship.angle));
        *beam = if on { cast(&particles.0, body.pos + dir * SHIP_RADIUS, dir) } else { Beam::default() };
        if on {
            heat.gauge += LASER_SHIP_HEAT;
            heat_along(&mut particles.0, &beam);
        }
    }
}

/// Prepare set: each mounted laser casts its beam and heats what lies on it, in id order.
pub(super) fn fire_mounted(
    mut particles: ResMut<Particles>,
    mut lasers: Query<(&StableId, &MountedLaser, &Body, &mut Beam)>,
) {
    let mut list: Vec<_> = lasers.iter_mut().collect();
    list.sort_by_key(|(id, ..)| **id);
    for (_, laser, body, mut beam) in list {
        *beam = cast(&particles.0, body.pos, laser.aim);
        heat_along(&mut particles.0, &beam);
    }
}

/// The beam from `from` along the unit `dir`, stopped by rock.
fn cast(sim: &crate::sim::ParticleWorld, from: Vec2, dir: Vec2) -> Beam {
    let reach = sim.field().march(from, from + dir * LASER_RANGE);
    Beam { on: true, from, to: from + dir * reach, blocked: reach < LASER_RANGE }
}

/// Heats spots `SPOT_STEP` apart from the beam's start to its end, nearest the start first.
fn heat_along(sim: &mut crate::sim::ParticleWorld, beam: &Beam) {
    let spots = (beam.from.distance(beam.to) / SPOT_STEP).ceil().max(1.0) as u32;
    sim.heat_spots(beam.from, beam.to, spots, SPOT_RADIUS, LASER_POWER * SPOT_STEP);
}

/// Field set: every `MELT_EVERY` ticks, the soft rock where a beam ends melts into magma.
pub(super) fn melt_soft_rock(
    tick: Res<TickCount>,
    mut particles: ResMut<Particles>,
    soft: Res<SoftRock>,
    beams: Query<(&StableId, &Beam)>,
) {
    if !tick.0.is_multiple_of(MELT_EVERY) {
        return;
    }
    let mut ends: Vec<_> =
        beams.iter().filter(|(_, b)| b.on && b.blocked).map(|(id, b)| (*id, b.to)).collect();
    ends.sort_by_key(|(id, _)| *id);
    let magma = particles.0.table().id("magma");
    for (_, at) in ends {
        break_around(&mut particles.0, &soft.0, at, SPOT_RADIUS + 2.0, magma);
    }
}
