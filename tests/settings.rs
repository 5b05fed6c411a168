//! The settings picked for each level (`game/settings.rs`): the deepest pile a shipped level
//! can make comes to rest uncrushed at the substeps picked for it, and is crushed or never
//! rests at one substep fewer (the rule is tight, not generous); a jet keeps its speed at the
//! substeps picked for it and is slowed at one fewer; reactive levels keep the substeps their
//! reactions were tuned at; `--stats-json` reports the pick.

use glam::Vec2;
use magmaflow::game::{CLOSEST_PAIR, Game, Pile, level_materials, pick_settings, substeps_for_speed};
use magmaflow::level::Level;
use magmaflow::sim::bench::{Settled, settle};
use magmaflow::sim::{MaterialTable, SimConfig, scenes};

/// Piles wider than this many particles are tested this wide (the hydrostatics are the same;
/// the run is shorter).
const MOST_WIDE: usize = 64;

fn shipped() -> Vec<(String, Level, MaterialTable)> {
    let table = MaterialTable::shipped().unwrap();
    let mut paths: Vec<_> = std::fs::read_dir("levels").unwrap().map(|e| e.unwrap().path()).collect();
    paths.retain(|p| p.extension().is_some_and(|x| x == "ron"));
    paths.sort();
    let load = |p: &std::path::Path| Level::load(p, &table).unwrap();
    paths.iter().map(|p| (p.display().to_string(), load(p), level_materials(&load(p), &table))).collect()
}

/// Whether the pile comes to rest at `substeps` with no pair closer than `CLOSEST`.
fn holds(pile: &Pile, substeps: u32) -> (bool, Settled) {
    let width = ((pile.width / 4.0) as usize).clamp(8, MOST_WIDE);
    let mut s = scenes::pile(&pile.material, pile.layers.ceil() as usize, width);
    let settled = settle(&mut s, substeps);
    (settled.holds(CLOSEST_PAIR), settled)
}

#[test]
fn each_levels_deepest_pile_rests_at_its_pick_and_not_at_one_fewer() {
    for (name, level, table) in shipped() {
        let picked = pick_settings(&level, &table);
        let Some(pile) = picked.deepest.clone() else { continue };
        let need = picked.depth_substeps;
        let (ok, settled) = holds(&pile, need);
        assert!(ok, "{name}: {pile:?} at {need} substeps: {settled:?}");
        if need > 1 {
            let (ok, settled) = holds(&pile, need - 1);
            assert!(
                !ok,
                "{name}: {pile:?} holds at {} substeps too ({settled:?}): the rule is generous",
                need - 1
            );
        }
        assert!(picked.substeps >= need, "{name}: the pick is at least what the pile needs");
    }
}

/// The speed a particle thrown at `speed` has after one tick at `substeps` (no gravity).
fn thrown(speed: f32, substeps: u32) -> f32 {
    let config = SimConfig { substeps, gravity: Vec2::ZERO, ..SimConfig::default() };
    let mut s = scenes::empty("throw", 400, 100, config, 4);
    let water = scenes::mat("water");
    s.world.spawn(water, Vec2::new(20.0, 50.0), Vec2::new(speed, 0.0)).unwrap();
    let x0 = s.world.positions()[0].x;
    s.step();
    (s.world.positions()[0].x - x0) * 60.0
}

#[test]
fn a_jet_keeps_its_speed_at_the_substeps_picked_for_it_and_not_at_one_fewer() {
    let base = SimConfig::default();
    for speed in [150.0f32, 260.0, 432.0, 600.0] {
        let need = substeps_for_speed(speed, scenes::R, &base);
        let kept = thrown(speed, need);
        assert!((kept - speed).abs() < 0.01 * speed, "{speed} px/s at {need} substeps moves at {kept}");
        let slowed = thrown(speed, need - 1);
        assert!(slowed < 0.95 * speed, "{speed} px/s at {} substeps still moves at {slowed}", need - 1);
    }
}

#[test]
fn reactive_levels_keep_the_substeps_their_reactions_were_tuned_at() {
    let levels = shipped();
    let powder = levels.iter().find(|(n, ..)| n.contains("05_powder_cave")).unwrap();
    let picked = pick_settings(&powder.1, &powder.2);
    assert!(picked.reactive, "level 5's explosive powder reacts");
    assert!(
        picked.depth_substeps < 4 && picked.speed_substeps < 4,
        "depth and speed alone would take fewer: {picked:?}"
    );
    assert_eq!(picked.substeps, 4);
    for (name, level, table) in &levels {
        let p = pick_settings(level, table);
        assert_eq!(
            p.substeps,
            p.depth_substeps.max(p.speed_substeps).max(p.reactive_substeps),
            "{name}: {p:?}"
        );
    }
}

#[test]
fn a_calm_shallow_level_runs_at_fewer_substeps_and_reports_them() {
    let table = MaterialTable::shipped().unwrap();
    let text = "(version: 2, name: \"pond\", size: (320, 200), base: Solid,
        walls: [Carve(points: [(8, 8), (312, 8), (312, 180), (8, 180)])], ship_start: (160, 60),
        materials: [\"water\"],
        pools: [(material: \"water\", shape: Rect(min: (40, 144), max: (280, 178)), spacing: 4.0)],
        entities: [Exit(pos: (30, 30))])";
    let level = Level::parse(text, "pond.ron", &table).unwrap();
    let mut game = Game::new(&level, table);
    let stats = serde_json::to_value(game.stats()).unwrap();
    let settings = &stats["settings"];
    // 34 px of water at spacing 4 is 8.5 layers (2 substeps hold 25); the ship pushes at 150 px/s (2).
    assert_eq!(settings["depth_substeps"], 2, "{settings}");
    assert_eq!(settings["substeps"], 2, "{settings}");
    assert_eq!(game.particles().config().substeps, 2);
}
