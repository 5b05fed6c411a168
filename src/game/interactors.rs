//! Interactors (the talk: "characters, missiles, etc. are surrounded by special dummy
//! particles"): each entity owns a ring of interactor particles in the particle world that
//! follows it, and whatever touches them becomes the entity's collision messages. This is the
//! game's only collision mechanism with particles.

use bevy_ecs::prelude::*;
use glam::Vec2;

use super::EntityKind;
use super::particles::Particles;
use super::resources::{IdAllocator, StableId};
use super::schedule::TickSet;
use super::ship::Body;
use super::state::{StateComponent, StateRegistry};
use crate::sim::{Handle, MaterialId, ParticleWorld};
use bevy_ecs::message::MessageRegistry;

/// The interactor particles an entity owns, with their offsets from its centre.
#[derive(Component, Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct Interactors {
    pub offsets: Vec<Vec2>,
    pub handles: Vec<Handle>,
}

impl Interactors {
    /// A ring of `count` interactors of `radius` on a circle of `ring` around the centre, plus
    /// one at the centre (`ParticleWorld::spawn_ring`).
    pub fn ring(
        world: &mut ParticleWorld,
        centre: Vec2,
        ring: f32,
        count: usize,
        radius: f32,
    ) -> Interactors {
        let (offsets, handles) = world.spawn_ring(centre, ring, count, radius);
        Interactors { offsets, handles }
    }

    /// Takes the interactors out of the particle world: the entity stays (its state is still
    /// reported) but touches nothing from now on.
    pub fn release(&mut self, world: &mut ParticleWorld) {
        for h in self.handles.drain(..) {
            world.despawn(h);
        }
        self.offsets.clear();
    }
}

/// The size of an interactor ring: the circle's radius, the interactors on it (plus one at the
/// centre) and each one's radius.
#[derive(Clone, Copy, Debug)]
pub struct Ring {
    pub radius: f32,
    pub count: usize,
    pub each: f32,
}

/// Spawns an entity of `kind` standing at `pos`, with a ring of interactors and `extra`, under
/// the next stable id (survivors, exits).
pub fn spawn_standing(
    world: &mut World,
    pos: Vec2,
    ring: Ring,
    kind: EntityKind,
    extra: impl Bundle,
) -> StableId {
    let interactors = {
        let sim = &mut world.resource_mut::<Particles>().0;
        Interactors::ring(sim, pos, ring.radius, ring.count, ring.each)
    };
    let id = world.resource_mut::<IdAllocator>().allocate();
    world.spawn((id, kind, Body { pos, prev_pos: pos, vel: Vec2::ZERO }, interactors, extra));
    id
}

impl StateComponent for Interactors {
    const NAME: &'static str = "Interactors";
    fn floats(&self) -> Vec<f32> {
        self.offsets.iter().flat_map(|o| [o.x, o.y]).collect()
    }
}

/// The interactor feature: interactors follow their entities before the step, and their
/// contacts become messages after it.
pub fn install(world: &mut World, schedule: &mut Schedule) {
    world.resource_mut::<StateRegistry>().register::<Interactors>();
    MessageRegistry::register_message::<Touched>(world);
    MessageRegistry::register_message::<Heated>(world);
    MessageRegistry::register_message::<EntityHit>(world);
    schedule.add_systems((
        follow_entities.in_set(TickSet::Prepare).after(super::ship::ship_motion),
        contacts.in_set(TickSet::Writeback),
    ));
}

/// An entity's interactors touched particles of `material` this tick.
#[derive(Message, Clone, Copy, Debug, PartialEq)]
pub struct Touched {
    pub owner: StableId,
    pub kind: EntityKind,
    pub material: MaterialId,
    /// Most particles of that material touching any one interactor at once.
    pub count: u32,
}

/// Heat an entity's interactors received this tick, all materials together (negative: cooled).
#[derive(Message, Clone, Copy, Debug, PartialEq)]
pub struct Heated {
    pub owner: StableId,
    pub kind: EntityKind,
    pub heat: f32,
}

/// Two entities' interactors touched this tick (one message per pair, `a` the lower id).
#[derive(Message, Clone, Copy, Debug, PartialEq)]
pub struct EntityHit {
    pub a: StableId,
    pub a_kind: EntityKind,
    pub b: StableId,
    pub b_kind: EntityKind,
}

impl EntityHit {
    /// The pair as (the one of `kind`, the other), if one of them is of `kind`.
    pub fn with(&self, kind: EntityKind) -> Option<(StableId, StableId, EntityKind)> {
        if self.a_kind == kind {
            Some((self.a, self.b, self.b_kind))
        } else if self.b_kind == kind {
            Some((self.b, self.a, self.a_kind))
        } else {
            None
        }
    }
}

/// Prepare set: interactors move with their entity before the step.
pub fn follow_entities(mut particles: ResMut<Particles>, owners: Query<(&StableId, &Body, &Interactors)>) {
    let mut list: Vec<_> = owners.iter().collect();
    list.sort_by_key(|(id, _, _)| **id);
    for (_, body, inter) in list {
        for (h, o) in inter.handles.iter().zip(&inter.offsets) {
            particles.0.move_interactor(*h, body.pos + *o);
        }
    }
}

/// Writeback set: each entity's interactor contacts become messages, entities in stable-id
/// order: one `Touched` per material, one `Heated`, and one `EntityHit` per pair of entities
/// whose interactors touched.
pub fn contacts(
    particles: Res<Particles>,
    owners: Query<(&StableId, &EntityKind, &Interactors)>,
    mut touched: MessageWriter<Touched>,
    mut heated: MessageWriter<Heated>,
    mut hits: MessageWriter<EntityHit>,
) {
    let mut list: Vec<_> = owners.iter().collect();
    list.sort_by_key(|(id, _, _)| **id);
    let owner_of: std::collections::BTreeMap<u32, (StableId, EntityKind)> = list
        .iter()
        .flat_map(|(id, kind, inter)| inter.handles.iter().map(|h| (h.index(), (**id, **kind))))
        .collect();
    for (id, kind, inter) in &list {
        let (id, kind) = (**id, **kind);
        let mut heat = 0.0;
        let mut counts: Vec<(MaterialId, u32)> = Vec::new();
        let mut met: Vec<(StableId, EntityKind)> = Vec::new();
        for h in &inter.handles {
            let c = particles.0.contacts(*h);
            heat += c.heat;
            for t in &c.touched {
                match counts.iter_mut().find(|(m, _)| *m == t.material) {
                    Some((_, n)) => *n = (*n).max(t.count),
                    None => counts.push((t.material, t.count)),
                }
            }
            met.extend(c.interactors.iter().filter_map(|i| owner_of.get(i)).filter(|(other, _)| *other > id));
        }
        counts.sort_by_key(|(m, _)| m.0);
        for (material, count) in counts {
            touched.write(Touched { owner: id, kind, material, count });
        }
        if heat != 0.0 {
            heated.write(Heated { owner: id, kind, heat });
        }
        met.sort_by_key(|(other, _)| *other);
        met.dedup();
        for (b, b_kind) in met {
            hits.write(EntityHit { a: id, a_kind: kind, b, b_kind });
        }
    }
}
