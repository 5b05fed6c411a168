//! Flight on the distance field. Projectiles (missiles, enemy shots) fly straight along the
//! velocity in steps shorter than their radius, stopping where they first touch a wall, so no
//! speed carries one through a 1-px wall; homing turns the velocity toward a target a little
//! each tick. Bodies (the ship, pods, survivors) slide along the walls they meet; loose ones
//! fall. What slows and stops them in the particles is `Media`.

use bevy_ecs::prelude::*;
use glam::Vec2;

use super::interactors::Touched;
use super::resources::{StableId, TICK_DT};
use super::ship::{Body, GRAVITY};
use crate::field::SignedField;
use crate::sim::{MaterialId, MaterialTable, Phase};

/// Fraction of a projectile's speed magma takes away per tick it touches it (shots and
/// missiles pass through water but barely through magma).
pub const MAGMA_DRAG: f32 = 0.25;

/// Moves `body` one tick along its velocity (at most `max_speed`); a step that starts touching
/// a wall stops the projectile there.
pub(super) fn fly_straight(field: &SignedField, body: &mut Body, radius: f32, max_speed: f32) {
    body.prev_pos = body.pos;
    body.vel = body.vel.clamp_length_max(max_speed);
    let travel = body.vel * TICK_DT;
    let steps = (travel.length() / radius).ceil().max(1.0) as u32;
    for _ in 0..steps {
        if field.push_out(body.pos, radius).is_some() {
            body.vel = Vec2::ZERO;
            break;
        }
        body.pos += travel / steps as f32;
    }
}

/// Fraction of the into-wall speed a sliding body keeps after a bump (the rest is absorbed).
const WALL_BOUNCE: f32 = 0.2;

/// Moves `body` one tick along its velocity, sliding along the walls it meets (the ship, loose
/// items): sub-steps keep each move under half the radius, so it cannot pass through thin rock.
pub(super) fn slide(field: &SignedField, body: &mut Body, radius: f32) {
    let travel = body.vel * TICK_DT;
    let steps = (travel.length() / (radius * 0.5)).ceil().max(1.0) as u32;
    for _ in 0..steps {
        body.pos += travel / steps as f32;
        if let Some(push) = field.push_out(body.pos, radius) {
            body.pos += push.normal * push.depth;
            let into = body.vel.dot(push.normal);
            if into < 0.0 {
                body.vel -= push.normal * into * (1.0 + WALL_BOUNCE);
            }
        }
    }
}

/// One tick of a loose body (a pod, a survivor): gravity, `drag` (the fraction of its speed
/// lost per second), then a slide along the walls.
pub(super) fn fall(field: &SignedField, body: &mut Body, radius: f32, drag: f32) {
    body.prev_pos = body.pos;
    body.vel = (body.vel + Vec2::new(0.0, GRAVITY) * TICK_DT) * (1.0 - drag * TICK_DT);
    slide(field, body, radius);
}

/// `vel` turned toward `target` (seen from `pos`) by at most `max_turn` radians, its speed
/// kept.
pub(super) fn steer(vel: Vec2, pos: Vec2, target: Vec2, max_turn: f32) -> Vec2 {
    let want = target - pos;
    if vel == Vec2::ZERO || want == Vec2::ZERO {
        return vel;
    }
    let turn = libm::atan2f(vel.perp_dot(want), vel.dot(want)).clamp(-max_turn, max_turn);
    Vec2::new(libm::cosf(turn), libm::sinf(turn)).rotate(vel)
}

/// The materials that slow projectiles (magma) and those that stop them (solids), by id.
#[derive(Resource, Clone, Debug)]
pub(super) struct Media {
    slow: Vec<MaterialId>,
    solid: Vec<MaterialId>,
}

impl Media {
    /// Inserts the level's media, once, for every feature that reads them.
    pub(super) fn install(world: &mut World) {
        if !world.contains_resource::<Media>() {
            let media = Media::of(world.resource::<super::particles::Particles>().0.table());
            world.insert_resource(media);
        }
    }

    fn of(table: &MaterialTable) -> Media {
        let solid = table.iter().filter(|(_, m)| m.phase == Phase::Solid).map(|(id, _)| id).collect();
        Media { slow: table.id("magma").into_iter().collect(), solid }
    }

    /// Whether `owner` touched a slowing material this tick.
    pub(super) fn slowed(&self, touched: &[Touched], owner: StableId) -> bool {
        touches(touched, owner, &self.slow)
    }

    /// Whether `owner` touched a solid particle this tick.
    pub(super) fn stopped(&self, touched: &[Touched], owner: StableId) -> bool {
        touches(touched, owner, &self.solid)
    }
}

/// Whether `owner`'s interactors touched any particle of `materials` this tick.
pub(super) fn touches(touched: &[Touched], owner: StableId, materials: &[MaterialId]) -> bool {
    touched.iter().any(|t| t.owner == owner && t.count > 0 && materials.contains(&t.material))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steering_turns_at_most_the_limit_and_keeps_the_speed() {
        let vel = Vec2::new(100.0, 0.0);
        let turned = steer(vel, Vec2::ZERO, Vec2::new(0.0, 50.0), 0.1);
        assert!((libm::atan2f(turned.y, turned.x) - 0.1).abs() < 1e-5);
        assert!((turned.length() - 100.0).abs() < 1e-3);
        let aimed = steer(vel, Vec2::ZERO, Vec2::new(50.0, 1.0), 0.1);
        assert!(
            (libm::atan2f(aimed.y, aimed.x) - libm::atan2f(1.0, 50.0)).abs() < 1e-5,
            "a small turn is made whole"
        );
    }
}
