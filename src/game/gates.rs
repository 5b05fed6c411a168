//! Gates and switches. A switch the ship or a missile touches (through their interactors) is
//! thrown, once: the gates it names open (their polygons of wall vanish and the field is
//! recomputed around them) and the vents and electromagnets it names turn on, or off if they
//! were running.

use bevy_ecs::message::MessageRegistry;
use bevy_ecs::prelude::*;
use glam::Vec2;

use super::EntityKind;
use super::interactors::{EntityHit, Ring, spawn_standing};
use super::magnets::Electromagnet;
use super::particles::{Emitter, Particles};
use super::resources::{StableId, TickCount};
use super::schedule::TickSet;
use super::state::{StateComponent, StateRegistry};
use crate::field::{Rect, for_polygon_pixels};
use crate::level::{EntitySpec, Level, WallShape};

const SWITCH_RING: Ring = Ring { radius: 6.0, count: 6, each: 2.5 };

#[derive(Component, Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Switch {
    pub thrown: bool,
}

impl StateComponent for Switch {
    const NAME: &'static str = "Switch";
}

/// What a switch is wired to, from the level: gates by their index in [`Gates`], vents and
/// magnets by id. State, so a snapshot restores it with the switch.
#[derive(Component, Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub(super) struct Wiring {
    gates: Vec<usize>,
    vents: Vec<StableId>,
    magnets: Vec<StableId>,
}

impl StateComponent for Wiring {
    const NAME: &'static str = "Wiring";
}

/// The level's gates, in the order of its wall list.
#[derive(Resource)]
pub(super) struct Gates(Vec<GateShape>);

/// A gate's pixels: its polygon rasterised within its bounding box.
struct GateShape {
    rect: Rect,
    inside: Vec<bool>,
}

impl GateShape {
    fn new(points: &[(f32, f32)], width: u32, height: u32) -> GateShape {
        let mut pixels = Vec::new();
        for_polygon_pixels(points, width, height, |x, y| pixels.push((x, y)));
        let span = |pick: fn(&(u32, u32)) -> u32| {
            (pixels.iter().map(pick).min().unwrap_or(0), pixels.iter().map(pick).max().map_or(0, |m| m + 1))
        };
        let ((x0, x1), (y0, y1)) = (span(|p| p.0), span(|p| p.1));
        let rect = Rect::new(x0, y0, x1, y1);
        let mut inside = vec![false; rect.width() as usize * rect.height() as usize];
        for (x, y) in pixels {
            inside[((y - y0) * rect.width() + (x - x0)) as usize] = true;
        }
        GateShape { rect, inside }
    }

    fn contains(&self, x: u32, y: u32) -> bool {
        let r = self.rect;
        (r.x0..r.x1).contains(&x)
            && (r.y0..r.y1).contains(&y)
            && self.inside[((y - r.y0) * r.width() + (x - r.x0)) as usize]
    }
}

/// The ship or a missile threw a switch.
#[derive(Message, Clone, Copy, Debug, PartialEq)]
pub struct SwitchThrown {
    pub switch: StableId,
    pub by: StableId,
}

pub fn install(world: &mut World, schedule: &mut Schedule, level: &Level) {
    let mut registry = world.resource_mut::<StateRegistry>();
    registry.register::<Switch>();
    registry.register::<Wiring>();
    MessageRegistry::register_message::<SwitchThrown>(world);
    let (w, h) = level.file.size;
    let gates: Vec<(&str, GateShape)> = level
        .file
        .walls
        .iter()
        .filter_map(|shape| match shape {
            WallShape::Gate { name, points } => Some((name.as_str(), GateShape::new(points, w, h))),
            _ => None,
        })
        .collect();
    let vents = named_ids(world, EntityKind::Vent, level.file.emitters.iter().map(|e| e.name.clone()));
    let magnets = named_ids(world, EntityKind::Magnet, level.file.entities.iter().filter_map(magnet_name));
    for spec in &level.file.entities {
        let EntitySpec::Switch { pos, gates: to_open, vents: to_turn, magnets: to_flip } = spec else {
            continue;
        };
        let wiring = Wiring {
            gates: to_open.iter().filter_map(|n| gates.iter().position(|(g, _)| g == n)).collect(),
            vents: look_up(to_turn, &vents),
            magnets: look_up(to_flip, &magnets),
        };
        let switch = (Switch { thrown: false }, wiring);
        spawn_standing(world, Vec2::new(pos.0, pos.1), SWITCH_RING, EntityKind::Switch, switch);
    }
    world.insert_resource(Gates(gates.into_iter().map(|(_, shape)| shape).collect()));
    schedule.add_systems((
        throw_switches.in_set(TickSet::Rules),
        open_gates.in_set(TickSet::Field).before(super::view::report),
    ));
}

/// Marks the gates still shut as 3 in `looks` (one byte a pixel, row by row).
pub(super) fn paint(world: &World, looks: &mut [u8]) {
    let walls = world.resource::<Particles>().0.walls();
    for gate in &world.resource::<Gates>().0 {
        let r = gate.rect;
        for (x, y) in (r.y0..r.y1).flat_map(|y| (r.x0..r.x1).map(move |x| (x, y))) {
            if gate.contains(x, y) && walls.is_wall(x, y) {
                looks[(y * walls.width() + x) as usize] = 3;
            }
        }
    }
}

/// The named entities of `kind` by id: their features spawned one entity of that kind per
/// entry of the level's list, in order, so the n-th id is the n-th entry's.
fn named_ids(
    world: &mut World,
    kind: EntityKind,
    names: impl Iterator<Item = Option<String>>,
) -> Vec<(String, StableId)> {
    let mut q = world.query::<(&StableId, &EntityKind)>();
    let mut ids: Vec<StableId> = q.iter(world).filter(|(_, k)| **k == kind).map(|(id, _)| *id).collect();
    ids.sort();
    names.zip(ids).filter_map(|(name, id)| Some((name?, id))).collect()
}

/// A magnet entry's name (`None` for an unnamed magnet; other entries are skipped).
fn magnet_name(spec: &EntitySpec) -> Option<Option<String>> {
    match spec {
        EntitySpec::Magnet { name, .. } => Some(name.clone()),
        _ => None,
    }
}

/// The ids of the `names` in `known` (validation has already refused a name not there).
fn look_up(names: &[String], known: &[(String, StableId)]) -> Vec<StableId> {
    names.iter().filter_map(|n| known.iter().find(|(k, _)| k == n).map(|(_, id)| *id)).collect()
}

type Vents<'w, 's> = Query<'w, 's, (&'static StableId, &'static mut Emitter)>;
type Magnets<'w, 's> = Query<'w, 's, (&'static StableId, &'static mut Electromagnet)>;

/// Rules set: a switch the ship or a missile touches is thrown; its vents turn over from the
/// next tick on, its magnets at once.
fn throw_switches(
    tick: Res<TickCount>,
    mut hits: MessageReader<EntityHit>,
    mut switches: Query<(&StableId, &mut Switch, &Wiring)>,
    (mut vents, mut magnets): (Vents, Magnets),
    mut thrown: MessageWriter<SwitchThrown>,
) {
    let touches: Vec<(StableId, StableId)> = hits
        .read()
        .filter_map(|h| h.with(EntityKind::Switch))
        .filter(|(_, _, other)| matches!(other, EntityKind::Ship | EntityKind::Missile))
        .map(|(switch, by, _)| (switch, by))
        .collect();
    let mut list: Vec<_> = switches.iter_mut().filter(|(_, s, ..)| !s.thrown).collect();
    list.sort_by_key(|(id, ..)| **id);
    for (id, mut switch, wiring) in list {
        let Some(&(_, by)) = touches.iter().find(|(s, _)| s == id) else { continue };
        switch.thrown = true;
        thrown.write(SwitchThrown { switch: *id, by });
        for (_, mut vent) in vents.iter_mut().filter(|(v, _)| wiring.vents.contains(v)) {
            turn_over(&mut vent.0, tick.0 + 1);
        }
        for (_, mut magnet) in magnets.iter_mut().filter(|(m, _)| wiring.magnets.contains(m)) {
            magnet.on = !magnet.on;
        }
    }
}

/// A running vent stops at `from`; a stopped one (or one not started yet) runs from `from` on.
fn turn_over(vent: &mut crate::sim::Emitter, from: u64) {
    if vent.active(from) {
        vent.stop_tick = Some(from);
    } else {
        vent.start_tick = from;
        vent.stop_tick = None;
    }
}

/// Field set: the gates of each switch thrown this tick open.
pub(super) fn open_gates(
    mut particles: ResMut<Particles>,
    gates: Res<Gates>,
    mut thrown: MessageReader<SwitchThrown>,
    wiring: Query<(&StableId, &Wiring)>,
) {
    for t in thrown.read() {
        let Some((_, wiring)) = wiring.iter().find(|(id, _)| **id == t.switch) else { continue };
        for gate in wiring.gates.iter().filter_map(|&g| gates.0.get(g)) {
            particles.0.melt_walls_where(gate.rect, None, |x, y| gate.contains(x, y));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::WallMap;

    #[test]
    fn a_gate_holds_exactly_the_pixels_its_polygon_paints() {
        let points = [(10.5, 4.0), (30.0, 12.25), (14.0, 27.5)];
        let gate = GateShape::new(&points, 40, 32);
        let mut painted = WallMap::new(40, 32).expect("a small map");
        painted.fill_polygon(&points, true);
        for y in 0..32 {
            for x in 0..40 {
                assert_eq!(gate.contains(x, y), painted.is_wall(x, y), "pixel ({x}, {y})");
            }
        }
        assert!(painted.wall_count() > 100);
    }
}
