//! Interactors (the talk: "characters, missiles, etc. are surrounded by special dummy
//! particles"): each entity owns a ring of interactor particles in the particle world that
//! follows it, and whatever touches them becomes the entity's collision messages. This is the
//! game's only collision mechanism with particles.

use bevy_ecs::prelude::*;
use glam::Vec2;

use super::particles::Particles;
use super::resources::StableId;
use super::schedule::TickSet;
use super::ship::{Body, Ship};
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
    /// one at the centre, so particles cannot slip between them into the hull.
    pub fn ring(
        world: &mut ParticleWorld,
        centre: Vec2,
        ring: f32,
        count: usize,
        radius: f32,
    ) -> Interactors {
        let mut offsets = vec![Vec2::ZERO];
        offsets.extend((0..count).map(|i| {
            let a = i as f32 / count as f32 * std::f32::consts::TAU;
            Vec2::new(libm::cosf(a), libm::sinf(a)) * ring
        }));
        let handles =
            offsets.iter().filter_map(|o| world.spawn_interactor(centre + *o, radius).ok()).collect();
        Interactors { offsets, handles }
    }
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
    MessageRegistry::register_message::<ShipTouched>(world);
    MessageRegistry::register_message::<ShipHeated>(world);
    schedule.add_systems((
        follow_entities.in_set(TickSet::Prepare).after(super::ship::ship_motion),
        ship_contacts.in_set(TickSet::Writeback),
    ));
}

/// A ship touched particles of `material` this tick.
#[derive(Message, Clone, Copy, Debug, PartialEq)]
pub struct ShipTouched {
    pub ship: StableId,
    pub material: MaterialId,
    /// Most particles of that material touching any one interactor at once.
    pub count: u32,
}

/// Heat a ship's interactors received this tick, all materials together (negative: cooled).
#[derive(Message, Clone, Copy, Debug, PartialEq)]
pub struct ShipHeated {
    pub ship: StableId,
    pub heat: f32,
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

/// Writeback set: contacts on each ship's interactors become `ShipTouched` messages, one per
/// material plus one `ShipHeated`, ships in stable-id order.
pub fn ship_contacts(
    particles: Res<Particles>,
    ships: Query<(&StableId, &Interactors), With<Ship>>,
    mut touched: MessageWriter<ShipTouched>,
    mut heated: MessageWriter<ShipHeated>,
) {
    let mut list: Vec<_> = ships.iter().collect();
    list.sort_by_key(|(id, _)| **id);
    for (id, inter) in list {
        let mut heat = 0.0;
        let mut counts: Vec<(MaterialId, u32)> = Vec::new();
        for h in &inter.handles {
            let c = particles.0.contacts(*h);
            heat += c.heat;
            for t in &c.touched {
                match counts.iter_mut().find(|(m, _)| *m == t.material) {
                    Some((_, n)) => *n = (*n).max(t.count),
                    None => counts.push((t.material, t.count)),
                }
            }
        }
        counts.sort_by_key(|(m, _)| m.0);
        for (material, count) in counts {
            touched.write(ShipTouched { ship: *id, material, count });
        }
        if heat != 0.0 {
            heated.write(ShipHeated { ship: *id, heat });
        }
    }
}
