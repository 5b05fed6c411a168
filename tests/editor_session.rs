//! The editor's session without a window: the flow simulation runs from the layout and cancel
//! restores it exactly (state hash and layout), the switches hide what they name and restore
//! it, the Verlet switch holds the particles still while the game runs, settled fluid bakes into
//! pools that undo takes back, saving and the minute's autosave write where they should, and an
//! author with unsaved work is asked before the window closes.

mod common;

use std::time::{Duration, Instant};

use magmaflow::editor::{Command, Layers, Quit, Session, Target};
use magmaflow::level::{EntitySpec, Level};

fn session(level: &str) -> Session {
    Session::open(&common::repo_path(&format!("levels/{level}")), common::materials())
        .expect("a shipped level opens")
}

fn count(session: &mut Session, material: &str) -> u32 {
    let world = session.game().expect("the layout runs").particles();
    let id = world.table().id(material).expect("the level has it");
    world.count_by_material()[id.index()]
}

#[test]
fn running_the_flow_never_changes_the_layout_and_cancel_restores_its_state_exactly() {
    // Magma over water with ice: heat, reactions, sleepers and the level's moving entities.
    let mut s = session("02_magma_cave.ron");
    let layout = s.level().clone();
    let (start, now) = s.hashes().unwrap();
    assert_eq!(start, now, "tick 0 is the layout");
    s.step();
    assert_eq!(s.game().unwrap().tick(), 1);
    assert_ne!(s.hashes().unwrap().1, start, "a tick changes the state");
    s.play();
    let mut ticks = 0;
    while ticks < 240 {
        ticks += s.advance(1.0 / 60.0);
    }
    assert_eq!(s.game().unwrap().tick(), 241);
    s.cancel();
    assert!(!s.running());
    assert_eq!(s.game().unwrap().tick(), 0);
    assert_eq!(s.hashes().unwrap(), (start, start), "cancel is the layout's state again");
    assert_eq!(s.level(), &layout, "running never edits the layout");
    assert!(!s.is_dirty());
    // The restored game runs on exactly as a fresh one does.
    s.step();
    let mut fresh = session("02_magma_cave.ron");
    fresh.step();
    assert_eq!(s.hashes().unwrap().1, fresh.hashes().unwrap().1);
}

#[test]
fn the_flow_runs_at_its_speed_and_a_stall_does_not_make_it_catch_up() {
    let mut s = session("01_water_cave.ron");
    s.speed = 0; // x0.25
    s.play();
    let ticks: u32 = (0..60).map(|_| s.advance(1.0 / 60.0)).sum();
    assert_eq!(ticks, 15, "a second at a quarter speed is 15 ticks");
    s.speed = 5; // x8
    assert_eq!(s.advance(10.0), 8, "after a stall, at most 8 ticks a frame");
    s.pause();
    assert_eq!(s.advance(1.0), 0);
}

#[test]
fn each_switch_hides_its_kind_and_turning_it_back_on_is_the_layout_again() {
    let mut s = session("02_magma_cave.ron");
    let (layout_hash, _) = s.hashes().unwrap();
    assert!(count(&mut s, "water") > 0);
    let entities = s.level().entities.len();
    s.set_layers(Layers { fluid: false, ..Layers::default() });
    assert_eq!(count(&mut s, "water"), 0, "no fluid with fluid off");
    assert_eq!(count(&mut s, "magma"), 0);
    assert_ne!(s.hashes().unwrap().0, layout_hash);
    s.set_layers(Layers {
        survivors: false,
        enemies: false,
        gimmicks: false,
        items: false,
        ..Layers::default()
    });
    let view = s.game().unwrap().view();
    assert!(view.survivors.is_empty() && view.gems.is_empty() && view.enemies.is_empty());
    assert_eq!(view.exits.len(), 1, "the exit always stays");
    assert_eq!(s.level().entities.len(), entities, "switches never edit the layout");
    s.set_layers(Layers { walls: false, ..Layers::default() });
    assert_eq!(s.game().unwrap().walls().wall_count(), 0);
    s.set_layers(Layers::default());
    assert_eq!(s.hashes().unwrap(), (layout_hash, layout_hash));
}

#[test]
fn with_the_verlet_update_off_the_particles_hold_still_while_the_game_runs() {
    let mut s = session("01_water_cave.ron");
    for _ in 0..10 {
        s.step();
    }
    // The particles of the level's materials; interactors go where their entities go.
    let fluid = |s: &mut Session| {
        let world = s.game().unwrap().particles();
        let interactor = world.table().interactor();
        let all = world.positions().iter().zip(world.material_ids());
        all.filter(|(_, m)| Some(**m) != interactor).map(|(p, _)| *p).collect::<Vec<_>>()
    };
    let before = fluid(&mut s);
    assert!(before.len() > 1000);
    s.set_layers(Layers { verlet: false, ..Layers::default() });
    for _ in 0..30 {
        s.step();
    }
    assert_eq!(s.game().unwrap().tick(), 40, "the game ran");
    let frozen = fluid(&mut s);
    assert!(frozen.len() > before.len(), "the spring still pours");
    assert!(frozen[..before.len()] == before[..], "no particle moved");
    s.set_layers(Layers::default());
    s.step();
    assert!(fluid(&mut s)[..before.len()] != before[..], "they move again");
}

/// A closed box with a block of water against its left wall, to slump and settle.
const TANK: &str = "(version: 2, name: \"Tank\", size: (320, 200), base: Solid, materials: [\"water\"],
    walls: [Carve(points: [(10, 10), (310, 10), (310, 190), (10, 190)])], ship_start: (280, 30),
    pools: [(material: \"water\", shape: Rect(min: (12, 110), max: (92, 188)), spacing: 4.0)],
    entities: [Exit(pos: (250, 30))])";

#[test]
fn settled_fluid_bakes_into_pools_that_hold_it_and_undo_takes_the_bake_back() {
    let dir = common::scratch("editor-session-bake");
    let path = dir.join("tank.ron");
    std::fs::write(&path, TANK).unwrap();
    let mut s = Session::open(&path, common::materials()).unwrap();
    let layout = s.level().clone();
    for _ in 0..600 {
        s.step();
    }
    let settled = count(&mut s, "water");
    let world = s.game().unwrap().particles();
    let water = world.table().id("water").unwrap();
    let mean = |ps: Vec<glam::Vec2>| ps.iter().sum::<glam::Vec2>() / ps.len() as f32;
    let of_water = |w: &magmaflow::sim::ParticleWorld| {
        w.positions().iter().zip(w.material_ids()).filter(|(_, m)| **m == water).map(|(p, _)| *p).collect()
    };
    let centre = mean(of_water(world));
    assert!(centre.x > 80.0, "the block has slumped across the floor: centre {centre}");
    s.bake().expect("the settled water bakes");
    assert!(s.is_dirty());
    let pools = &s.level().pools;
    assert!(pools.len() > 1 && pools.len() < 60, "{} pools", pools.len());
    assert!(pools.iter().all(|p| p.material == "water" && p.spacing == 4.0));
    // The baked layout starts with the water where it had settled, about as much of it.
    let baked = count(&mut s, "water");
    let ratio = baked as f32 / settled as f32;
    assert!((0.8..=1.2).contains(&ratio), "{baked} baked particles for {settled} settled");
    let baked_centre = mean(of_water(s.game().unwrap().particles()));
    assert!((baked_centre - centre).length() < 6.0, "settled about {centre}, baked about {baked_centre}");
    s.apply(&Command::Undo).unwrap();
    assert_eq!(s.level(), &layout);
    assert!(!s.is_dirty());
}

#[test]
fn save_writes_a_level_check_level_accepts_and_autosave_writes_unsaved_work_once_a_minute() {
    let dir = common::scratch("editor-session-save");
    let path = dir.join("cave.ron");
    std::fs::copy(common::repo_path("levels/01_water_cave.ron"), &path).unwrap();
    let mut s = Session::open(&path, common::materials()).unwrap();
    let t0 = Instant::now();
    assert!(!s.autosave(t0), "nothing unsaved");
    s.apply(&Command::Move { target: Target::Entity(0), to: (300.0, 200.0), snap: None }).unwrap();
    assert!(!s.autosave(t0 + Duration::from_secs(59)), "not before a minute");
    assert!(s.autosave(t0 + Duration::from_secs(60)));
    let autosave = s.autosave_path();
    assert_eq!(autosave, dir.join("cave.autosave.ron"));
    let kept = Level::load(&autosave, &common::materials()).expect("the autosave is a level");
    assert_eq!(&kept.file, s.level());
    assert_eq!(
        std::fs::read_to_string(&path).unwrap(),
        std::fs::read_to_string(common::repo_path("levels/01_water_cave.ron")).unwrap(),
        "the level itself is untouched until saved"
    );
    s.save().unwrap();
    assert!(!s.is_dirty());
    assert!(!autosave.exists(), "saving removes the autosave");
    assert_eq!(Level::load(&path, &common::materials()).unwrap().file.entities[0].pos(), (300.0, 200.0));
}

#[test]
fn an_invalid_layout_is_not_saved_and_the_flow_says_why() {
    let dir = common::scratch("editor-session-invalid");
    let path = dir.join("cave.ron");
    std::fs::copy(common::repo_path("levels/01_water_cave.ron"), &path).unwrap();
    let before = std::fs::read(&path).unwrap();
    let mut s = Session::open(&path, common::materials()).unwrap();
    let exit = s.level().entities.iter().position(|e| matches!(e, EntitySpec::Exit { .. })).unwrap();
    s.apply(&Command::Delete(Target::Entity(exit))).unwrap();
    let problem = s.problem.clone().expect("a level without an exit cannot run");
    assert!(problem.contains("needs an Exit"), "{problem}");
    assert!(s.game().is_some(), "the last flow stays to look at");
    let err = s.save().unwrap_err();
    assert!(err.contains("needs an Exit"), "{err}");
    assert_eq!(std::fs::read(&path).unwrap(), before, "nothing written");
    // With the survivors hidden the rule is still named at the layout's own index.
    s.apply(&Command::Undo).unwrap();
    s.set_layers(Layers { survivors: false, ..Layers::default() });
    let gem = s.level().entities.iter().position(|e| matches!(e, EntitySpec::Gem { .. })).unwrap();
    assert!(gem > 0, "survivors come before the gem");
    s.apply(&Command::Move { target: Target::Entity(gem), to: (2.0, 2.0), snap: None }).unwrap();
    let problem = s.problem.clone().expect("a gem in the rock");
    assert!(problem.contains(&format!("entities[{gem}].pos")), "{problem}");
}

#[test]
fn a_new_level_runs_and_saves_where_it_was_named() {
    let dir = common::scratch("editor-session-blank");
    let path = dir.join("new.ron");
    let mut s = Session::blank(&path, common::materials());
    assert!(s.problem.is_none(), "{:?}", s.problem);
    assert_eq!(s.game().unwrap().view().exits.len(), 1);
    s.save().unwrap();
    assert_eq!(&Level::load(&path, &common::materials()).unwrap().file, s.level());
}

#[test]
fn closing_with_unsaved_changes_asks_first() {
    let mut s = session("01_water_cave.ron");
    s.request_quit();
    assert_eq!(s.quit, Quit::Yes, "nothing to lose");
    s.quit = Quit::No;
    s.apply(&Command::Move { target: Target::ShipStart, to: (210.0, 150.0), snap: None }).unwrap();
    s.request_quit();
    assert_eq!(s.quit, Quit::Confirming);
}

#[test]
fn a_point_in_rock_moves_to_the_open_space_nearest_it() {
    let mut s = session("01_water_cave.ron");
    let open = s.level().ship_start;
    assert_eq!(s.open_point(open), open, "an open point stays");
    let (x, y) = s.open_point((640.0, 5.0));
    let walls = s.game().unwrap().walls();
    assert!(!walls.is_wall(x as u32, y as u32), "({x}, {y}) is open");
    assert!(y > 5.0 && y < 200.0, "the cave's ceiling is just below: ({x}, {y})");
}

#[test]
fn a_click_picks_the_nearest_thing_within_reach() {
    let s = session("01_water_cave.ron");
    let start = s.level().ship_start;
    assert_eq!(s.pick((start.0 + 3.0, start.1 - 2.0), 10.0), Some(Target::ShipStart));
    let gem = s.level().entities.iter().position(|e| matches!(e, EntitySpec::Gem { .. })).unwrap();
    let p = s.level().entities[gem].pos();
    assert_eq!(s.pick((p.0 + 4.0, p.1), 10.0), Some(Target::Entity(gem)));
    assert_eq!(s.pick((-500.0, -500.0), 10.0), None);
}
