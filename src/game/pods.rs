//! Pods: loose items the claw carries (the talk's "Materials in play"). A pod lying in the cave
//! falls and rests like any loose thing: gravity, the particles' push on its interactors
//! (coupling.rs) and the walls through the field. The ship holding grab as its interactors
//! touch a pod's picks it up, and it hangs under the ship until grab is let go. A pod touching
//! water or magma soaks it up (particles its interactors reach leave the world into it, one
//! material, up to `POD_CAPACITY`); dropped, it bursts, and what it soaked spills out there.

use bevy_ecs::message::MessageRegistry;
use bevy_ecs::prelude::*;
use glam::Vec2;

use super::EntityKind;
use super::coupling::Coupled;
use super::flight::fall;
use super::interactors::{EntityHit, Interactors, Ring, Touched, spawn_standing};
use super::items::ship_touches;
use super::particles::Particles;
use super::resources::{StableId, TickInput};
use super::schedule::TickSet;
use super::ship::{Body, SHIP_RADIUS, Ship};
use super::state::{StateComponent, StateRegistry};
use crate::input::button;
use crate::level::{EntitySpec, Level};
use crate::sim::{MaterialId, ParticleWorld};

pub const POD_RADIUS: f32 = 6.0;
/// Particles a pod holds.
pub const POD_CAPACITY: u32 = 120;
/// Particles a pod soaks up per tick while touching them.
const SOAK_PER_TICK: u32 = 6;
const POD_RING: Ring = Ring { radius: POD_RADIUS, count: 6, each: 2.5 };
/// In water particles: a pod floats in a lake and a current moves it.
const POD_MASS: f32 = 20.0;
/// Linear drag per second of a loose pod.
const POD_DRAG: f32 = 1.0;
/// How far under the ship's centre a carried pod hangs.
const HANG: f32 = SHIP_RADIUS + POD_RADIUS + 4.0;
/// The materials a pod soaks up.
const SOAKS: [&str; 2] = ["water", "magma"];
/// Outward speed of what a bursting pod spills, px/s.
const SPILL_SPEED: f32 = 40.0;

#[derive(Component, Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Pod {
    /// The ship carrying it.
    pub carried_by: Option<StableId>,
    /// What it soaked up, and how many particles of it.
    pub soaked: Option<MaterialId>,
    pub amount: u32,
}

impl StateComponent for Pod {
    const NAME: &'static str = "Pod";
    fn check(&self, sim: &ParticleWorld) -> Result<(), String> {
        match self.soaked {
            Some(m) if m.index() >= sim.table().len() => {
                Err(format!("material id {} is not in the table", m.0))
            }
            _ if self.amount > POD_CAPACITY => {
                Err(format!("holds {} of at most {POD_CAPACITY}", self.amount))
            }
            _ => Ok(()),
        }
    }
}

/// A dropped pod burst at `at`, spilling `spilled` particles of what it held.
#[derive(Message, Clone, Copy, Debug, PartialEq)]
pub struct PodBurst {
    pub pod: StableId,
    pub at: Vec2,
    pub material: Option<MaterialId>,
    pub spilled: u32,
}

/// The materials pods soak up, by id.
#[derive(Resource, Clone, Debug)]
struct Soaks(Vec<MaterialId>);

pub fn install(world: &mut World, schedule: &mut Schedule, level: &Level) {
    world.resource_mut::<StateRegistry>().register::<Pod>();
    MessageRegistry::register_message::<PodBurst>(world);
    let soaks = {
        let table = world.resource::<Particles>().0.table();
        SOAKS.iter().filter_map(|name| table.id(name)).collect()
    };
    world.insert_resource(Soaks(soaks));
    for spec in &level.file.entities {
        let EntitySpec::Pod { pos } = spec else { continue };
        let extra = (Pod::default(), Coupled { mass: POD_MASS });
        spawn_standing(world, Vec2::new(pos.0, pos.1), POD_RING, EntityKind::Pod, extra);
    }
    schedule.add_systems((
        pod_motion
            .in_set(TickSet::Prepare)
            .after(super::laser::fire_mounted)
            .before(super::interactors::follow_entities),
        (grab_and_drop, soak).chain().in_set(TickSet::Rules).after(super::suits::take_suits),
    ));
}

/// The ships' bodies, apart from the pods' (which `pod_motion` writes).
type ShipsNotPods = (With<Ship>, Without<Pod>);

/// Prepare set: a carried pod hangs under its ship; a loose one falls and slides on walls.
pub(super) fn pod_motion(
    particles: Res<Particles>,
    ships: Query<(&StableId, &Body), ShipsNotPods>,
    mut pods: Query<(&Pod, &mut Body)>,
) {
    let field = particles.0.field();
    for (pod, mut body) in &mut pods {
        let carrier = pod.carried_by.and_then(|c| ships.iter().find(|(id, _)| **id == c));
        if let Some((_, ship)) = carrier {
            // It hangs under the ship, but never in rock: the field pushes it out.
            let mut at = ship.pos + Vec2::new(0.0, HANG);
            if let Some(push) = field.push_out(at, POD_RADIUS) {
                at += push.normal * push.depth;
            }
            *body = Body { pos: at, prev_pos: body.pos, vel: ship.vel };
            continue;
        }
        fall(field, &mut body, POD_RADIUS, POD_DRAG);
    }
}

/// Rules set: a ship holding grab picks up a pod it touches (one at a time); a carried pod
/// whose ship lets go bursts where it is.
fn grab_and_drop(
    mut commands: Commands,
    input: Res<TickInput>,
    mut hits: MessageReader<EntityHit>,
    mut particles: ResMut<Particles>,
    mut pods: Query<(Entity, &StableId, &mut Pod, &Body, &mut Interactors)>,
    mut burst: MessageWriter<PodBurst>,
) {
    let grabbing = input.0.pressed(button::GRAB);
    let mut touches = ship_touches(&mut hits, EntityKind::Pod);
    touches.sort();
    let mut list: Vec<_> = pods.iter_mut().collect();
    list.sort_by_key(|(_, id, ..)| **id);
    let mut carrying: Vec<StableId> = list.iter().filter_map(|(_, _, p, ..)| p.carried_by).collect();
    for (entity, id, mut pod, body, mut ring) in list {
        if pod.carried_by.is_some() && !grabbing {
            let spilled = spill(&mut particles.0, *pod, body.pos);
            burst.write(PodBurst { pod: *id, at: body.pos, material: pod.soaked, spilled });
            ring.release(&mut particles.0);
            commands.entity(entity).despawn();
            continue;
        }
        let by = touches.iter().find(|(p, ship)| p == id && !carrying.contains(ship));
        if let (true, None, Some(&(_, ship))) = (grabbing, pod.carried_by, by) {
            pod.carried_by = Some(ship);
            carrying.push(ship);
        }
    }
}

/// Rules set: a pod touching a material it soaks takes in what its interactors reach.
fn soak(
    soaks: Res<Soaks>,
    mut touched: MessageReader<Touched>,
    mut particles: ResMut<Particles>,
    mut pods: Query<(&StableId, &mut Pod, &Body)>,
) {
    let touched: Vec<Touched> = touched.read().copied().collect();
    let mut list: Vec<_> = pods.iter_mut().collect();
    list.sort_by_key(|(id, ..)| **id);
    for (id, mut pod, body) in list {
        let room = POD_CAPACITY - pod.amount;
        let wet = touched.iter().find(|t| {
            t.owner == *id && soaks.0.contains(&t.material) && pod.soaked.is_none_or(|m| m == t.material)
        });
        let Some(wet) = wet.filter(|_| room > 0) else { continue };
        let reach = POD_RADIUS + 2.0 * POD_RING.each + 2.0;
        let took = particles.0.absorb(wet.material, body.pos, reach, room.min(SOAK_PER_TICK));
        if took > 0 {
            pod.soaked = Some(wet.material);
            pod.amount += took;
        }
    }
}

/// Spawns what `pod` holds around `at` in a sunflower spiral (about one particle per 14 px²,
/// a water particle's share at rest), pointing outward; returns how many were placed.
fn spill(sim: &mut ParticleWorld, pod: Pod, at: Vec2) -> u32 {
    let Some(material) = pod.soaked else { return 0 };
    let mut placed = 0;
    for k in 0..pod.amount {
        let (r, a) = (2.1 * (k as f32 + 0.5).sqrt(), k as f32 * 2.399_963);
        let dir = Vec2::new(libm::cosf(a), libm::sinf(a));
        let p = at + dir * r;
        if sim.walls().is_wall(p.x.max(0.0) as u32, p.y.max(0.0) as u32) {
            continue;
        }
        if sim.spawn(material, p, dir * SPILL_SPEED).is_ok() {
            placed += 1;
        }
    }
    placed
}
