//! The spin: turning the aim stick a full circle (pushed at least `PUSHED` of the way out, in
//! one direction) spins the ship for `SPIN_TICKS`. A spinning ship turns enemy shots back
//! (`shots.rs` reads [`Spin`]) and bores through the soft rock it presses against.

use bevy_ecs::prelude::*;
use glam::Vec2;

use super::particles::Particles;
use super::resources::{StableId, TickInput};
use super::schedule::TickSet;
use super::ship::{Body, SHIP_RADIUS, Ship};
use super::soft_rock::{SoftRock, break_around};
use super::state::{StateComponent, StateRegistry};

/// How long one full turn of the stick spins the ship, ticks.
pub const SPIN_TICKS: u32 = 30;
/// How far out the aim stick must be for its turning to count (0..1).
pub const PUSHED: f32 = 0.7;
/// How far beyond the ship's radius a spin bores soft rock, px.
pub const BORE_REACH: f32 = 3.0;

/// A ship's spin: how far the aim stick has turned in one direction, where it pointed last
/// tick, and the ticks of spinning left.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Spin {
    pub turned: f32,
    pub last: Option<f32>,
    pub ticks: u32,
}

impl Spin {
    pub fn spinning(&self) -> bool {
        self.ticks > 0
    }
}

impl StateComponent for Spin {
    const NAME: &'static str = "Spin";
    fn floats(&self) -> Vec<f32> {
        vec![self.turned, self.last.unwrap_or(0.0)]
    }
}

pub fn install(world: &mut World, schedule: &mut Schedule) {
    world.resource_mut::<StateRegistry>().register::<Spin>();
    let ships: Vec<Entity> = world.query_filtered::<Entity, With<Ship>>().iter(world).collect();
    for ship in ships {
        world.entity_mut(ship).insert(Spin::default());
    }
    schedule.add_systems((
        track.in_set(TickSet::Input).after(super::ship::ship_intent),
        bore.in_set(TickSet::Field).after(super::laser::melt_soft_rock).before(super::view::report),
    ));
}

/// Input set: the aim stick's turning adds up; a full circle starts a spin.
fn track(input: Res<TickInput>, mut spins: Query<&mut Spin, With<Ship>>) {
    let aim = input.0.aim_vec();
    for mut spin in &mut spins {
        *spin = turned(*spin, aim);
    }
}

/// The spin after one tick of the aim stick at `aim`.
pub fn turned(spin: Spin, aim: Vec2) -> Spin {
    let ticks = spin.ticks.saturating_sub(1);
    if aim.length() < PUSHED {
        return Spin { turned: 0.0, last: None, ticks };
    }
    let angle = libm::atan2f(aim.y, aim.x);
    let step = spin.last.map_or(0.0, |last| wrap(angle - last));
    // Turning back starts the count again.
    let turned = if step * spin.turned < 0.0 { step } else { spin.turned + step };
    if turned.abs() >= std::f32::consts::TAU {
        return Spin { turned: 0.0, last: Some(angle), ticks: SPIN_TICKS };
    }
    Spin { turned, last: Some(angle), ticks }
}

/// `a` wrapped into -pi..=pi.
fn wrap(a: f32) -> f32 {
    let tau = std::f32::consts::TAU;
    a - tau * libm::floorf((a + std::f32::consts::PI) / tau)
}

/// Field set: a spinning ship breaks the soft rock within its reach.
fn bore(
    mut particles: ResMut<Particles>,
    soft: Res<SoftRock>,
    ships: Query<(&StableId, &Spin, &Body), With<Ship>>,
) {
    let mut list: Vec<_> =
        ships.iter().filter(|(_, s, _)| s.spinning()).map(|(id, _, b)| (*id, b.pos)).collect();
    list.sort_by_key(|(id, _)| *id);
    for (_, at) in list {
        break_around(&mut particles.0, &soft.0, at, SHIP_RADIUS + BORE_REACH, None);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn stick(angle: f32) -> Vec2 {
        Vec2::new(libm::cosf(angle), libm::sinf(angle))
    }

    fn turn(steps: u32, by: f32) -> Spin {
        (0..=steps).fold(Spin::default(), |s, i| turned(s, stick(i as f32 * by)))
    }

    #[test]
    fn a_full_circle_of_the_stick_spins_the_ship_and_less_does_not() {
        let step = std::f32::consts::TAU / 20.0;
        assert!(turn(19, step).ticks == 0, "19/20 of a turn is not a spin");
        assert_eq!(turn(21, step).ticks, SPIN_TICKS - 1, "a full turn is, either way round");
        assert_eq!(turn(21, -step).ticks, SPIN_TICKS - 1);
        let back_and_forth = (0..60).fold(Spin::default(), |s, i| {
            let a = if (i / 10) % 2 == 0 { (i % 10) as f32 } else { (10 - i % 10) as f32 };
            turned(s, stick(a * step))
        });
        assert_eq!(back_and_forth.ticks, 0, "waggling the stick is not a spin");
        let released = turned(turn(15, step), Vec2::ZERO);
        assert_eq!((released.turned, released.last), (0.0, None), "letting go starts the count again");
    }
}
