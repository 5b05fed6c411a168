//! What the editor places: each kind a level holds, made at a point with sensible defaults
//! the property panel then changes, and a wall of each template laid along a short path whose
//! points the panel then adds to and moves.

use super::command::Item;
use crate::level::{Emitter, EntitySpec, LevelFile, Pool, Shape, SuitKind, WallShape};

/// The kinds, as the panel lists them.
pub const PLACEABLE: [&str; 15] = [
    "survivor",
    "exit",
    "gem",
    "checkpoint",
    "turret",
    "crawler",
    "laser",
    "switch",
    "magnet",
    "suit",
    "pod",
    "vent",
    "pool",
    "rock",
    "gate",
];

/// Half the side of a new rock, and of a new pool's height, px.
const HALF: f32 = 16.0;
/// Half the length of a new template wall's path, px.
const HALF_PATH: f32 = 64.0;
/// How a template wall is named in the list of kinds.
const TEMPLATE: &str = "template ";

/// Every kind, the templates' walls (`template NAME`) last.
pub fn kinds(templates: &[String]) -> Vec<String> {
    let fixed = PLACEABLE.iter().map(|k| k.to_string());
    fixed.chain(templates.iter().map(|t| format!("{TEMPLATE}{t}"))).collect()
}

/// A new `kind` at `at`; fluids are of the level's first material (water if it names none).
pub fn new_item(kind: &str, at: (f32, f32), level: &LevelFile) -> Option<Item> {
    let material = level.materials.first().cloned().unwrap_or_else(|| "water".to_string());
    let entity = |e: EntitySpec| Some(Item::Entity(e));
    match kind {
        "survivor" => entity(EntitySpec::Survivor { pos: at }),
        "exit" => entity(EntitySpec::Exit { pos: at }),
        "gem" => entity(EntitySpec::Gem { pos: at }),
        "checkpoint" => entity(EntitySpec::Checkpoint { pos: at }),
        "turret" => entity(EntitySpec::Turret { pos: at }),
        "crawler" => entity(EntitySpec::Crawler { pos: at }),
        "laser" => entity(EntitySpec::Laser { pos: at, aim: (0.0, 1.0) }),
        "switch" => entity(EntitySpec::Switch { pos: at, gates: vec![], vents: vec![], magnets: vec![] }),
        "magnet" => entity(EntitySpec::Magnet { pos: at, name: None, on: true }),
        "suit" => entity(EntitySpec::Suit { pos: at, suit: SuitKind::Water }),
        "pod" => entity(EntitySpec::Pod { pos: at }),
        "vent" => Some(Item::Emitter(Emitter {
            material,
            pos: at,
            velocity: (0.0, 60.0),
            rate: 20.0,
            start_tick: 0,
            stop_tick: None,
            name: None,
        })),
        "pool" => Some(Item::Pool(Pool {
            material,
            shape: Shape::Rect {
                min: (at.0 - 2.0 * HALF, at.1 - HALF),
                max: (at.0 + 2.0 * HALF, at.1 + HALF),
            },
            spacing: 4.0,
        })),
        _ if kind.starts_with(TEMPLATE) => Some(Item::Wall(WallShape::Template {
            template: kind[TEMPLATE.len()..].to_string(),
            path: vec![(at.0 - HALF_PATH, at.1), (at.0 + HALF_PATH, at.1)],
            paint: Default::default(),
            seed: 0,
            scale: 1.0,
        })),
        "rock" => Some(Item::Wall(WallShape::Solid { points: square(at) })),
        "gate" => Some(Item::Wall(WallShape::Gate { name: gate_name(level), points: square(at) })),
        _ => None,
    }
}

fn square(at: (f32, f32)) -> Vec<(f32, f32)> {
    vec![
        (at.0 - HALF, at.1 - HALF),
        (at.0 + HALF, at.1 - HALF),
        (at.0 + HALF, at.1 + HALF),
        (at.0 - HALF, at.1 + HALF),
    ]
}

/// `gate N`, the first N the level's gates do not use.
fn gate_name(level: &LevelFile) -> String {
    let taken =
        |name: &str| level.walls.iter().any(|w| matches!(w, WallShape::Gate { name: n, .. } if n == name));
    (1..).map(|n| format!("gate {n}")).find(|n| !taken(n)).expect("some number is free")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_listed_kind_is_made() {
        let level: LevelFile = ron::from_str(
            "(version: 2, name: \"t\", size: (64, 64), walls: [], ship_start: (8, 8), materials: [\"magma\"])",
        )
        .unwrap();
        for kind in PLACEABLE {
            assert!(new_item(kind, (10.0, 20.0), &level).is_some(), "{kind}");
        }
        let Some(Item::Pool(p)) = new_item("pool", (100.0, 100.0), &level) else { panic!("a pool") };
        assert_eq!(p.material, "magma");
        assert!(new_item("dragon", (0.0, 0.0), &level).is_none());
        let mut gated = level.clone();
        let Some(Item::Wall(gate)) = new_item("gate", (30.0, 30.0), &gated) else { panic!("a gate") };
        gated.walls.push(gate);
        let Some(Item::Wall(WallShape::Gate { name, .. })) = new_item("gate", (30.0, 30.0), &gated) else {
            panic!("a gate")
        };
        assert_eq!(name, "gate 2", "a name no gate has");
        let kinds = kinds(&["ice".to_string()]);
        assert_eq!(kinds.last().map(String::as_str), Some("template ice"));
        let Some(Item::Wall(WallShape::Template { template, path, .. })) =
            new_item("template ice", (100.0, 50.0), &level)
        else {
            panic!("a template wall")
        };
        assert_eq!((template.as_str(), path), ("ice", vec![(36.0, 50.0), (164.0, 50.0)]));
    }
}
