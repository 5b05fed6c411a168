//! The stage editor's commands, without a window: each command and its undo restore the level
//! exactly and redo makes it again; a saved level loads and saves to the same bytes and holds
//! everything the file did; `edit --apply --save` runs a command list headless, and bad command
//! files, missing targets and invalid layouts exit 2 with nothing written.

mod common;

use magmaflow::editor::{Command, Editor, Item, Target, to_ron};
use magmaflow::level::{EntitySpec, Level, LevelFile};
use std::process::Command as Process;

fn parse(text: &str) -> LevelFile {
    Level::parse(text, "saved.ron", &common::materials()).expect("a saved level loads").file
}

/// Commands touching every kind of target of `level` (those it has).
fn commands_for(level: &LevelFile) -> Vec<Command> {
    let mut targets = vec![Target::ShipStart, Target::Wall(0), Target::Entity(0)];
    targets.extend((!level.pools.is_empty()).then_some(Target::Pool(0)));
    targets.extend((!level.emitters.is_empty()).then_some(Target::Emitter(0)));
    let mut out = vec![Command::Add(Item::Entity(EntitySpec::Gem { pos: (33.0, 44.0) }))];
    for target in targets {
        out.push(Command::Move { target, to: (101.5, 203.25), snap: None });
        out.push(Command::Move { target, to: (101.5, 203.25), snap: Some(8.0) });
        // Only shapes and directions turn (a point turns about itself).
        if matches!(target, Target::Wall(_) | Target::Pool(_) | Target::Emitter(_)) {
            out.push(Command::Rotate { target, degrees: 37.0 });
        }
        if target != Target::ShipStart {
            out.push(Command::Duplicate { target, by: (12.0, -7.0) });
            out.push(Command::Delete(target));
        }
    }
    out
}

#[test]
fn each_command_and_its_undo_restore_every_shipped_level_exactly() {
    for name in common::shipped_level_names() {
        let original = common::shipped_level(&name).file;
        for cmd in commands_for(&original) {
            let mut editor = Editor::new(original.clone());
            editor.run(&cmd).unwrap_or_else(|e| panic!("{name}: {cmd:?}: {e}"));
            let changed = editor.level().clone();
            assert_ne!(changed, original, "{name}: {cmd:?} changed nothing");
            assert!(editor.is_dirty());
            editor.run(&Command::Undo).unwrap();
            assert_eq!(editor.level(), &original, "{name}: undo of {cmd:?}");
            assert_eq!(to_ron(editor.level()), to_ron(&original));
            assert!(!editor.is_dirty());
            editor.run(&Command::Redo).unwrap();
            assert_eq!(editor.level(), &changed, "{name}: redo of {cmd:?}");
        }
    }
}

#[test]
fn a_long_edit_undoes_step_by_step_back_to_the_layout() {
    let original = common::shipped_level("08_finale.ron").file;
    let commands = commands_for(&original);
    let mut editor = Editor::new(original.clone());
    let mut states = vec![original.clone()];
    for cmd in &commands {
        editor.run(cmd).unwrap();
        states.push(editor.level().clone());
    }
    for state in states.iter().rev().skip(1) {
        editor.run(&Command::Undo).unwrap();
        assert_eq!(editor.level(), state);
    }
    assert!(editor.run(&Command::Undo).is_err(), "nothing left to undo");
    // A new edit after undoing drops what could have been redone.
    editor.run(&Command::Redo).unwrap();
    editor.run(&Command::Delete(Target::Wall(1))).unwrap();
    assert!(editor.run(&Command::Redo).is_err());
}

#[test]
fn move_snaps_rotate_turns_and_a_failed_command_changes_nothing() {
    let mut level = common::shipped_level("03_ice_cave.ron").file;
    let laser = level.entities.iter().position(|e| matches!(e, EntitySpec::Laser { .. })).expect("a laser");
    level.entities[laser] = EntitySpec::Laser { pos: (300.0, 300.0), aim: (0.0, 1.0) };
    let mut editor = Editor::new(level.clone());
    editor
        .run(&Command::Move { target: Target::Entity(laser), to: (203.0, 97.0), snap: Some(10.0) })
        .unwrap();
    editor.run(&Command::Rotate { target: Target::Entity(laser), degrees: 90.0 }).unwrap();
    let EntitySpec::Laser { pos, aim } = editor.level().entities[laser].clone() else { unreachable!() };
    assert_eq!(pos, (200.0, 100.0));
    assert!((aim.0 + 1.0).abs() < 1e-6 && aim.1.abs() < 1e-6, "aim {aim:?}: down turned clockwise is left");
    let before = editor.level().clone();
    let n = before.entities.len();
    let err = editor.run(&Command::Delete(Target::Entity(n))).unwrap_err();
    assert!(err.contains(&format!("the level has {n} entities")), "{err}");
    let wrong =
        Command::Replace { target: Target::Pool(0), item: Item::Entity(EntitySpec::Gem { pos: (1.0, 1.0) }) };
    assert!(editor.run(&wrong).is_err());
    assert_eq!(editor.level(), &before);
}

#[test]
fn a_saved_level_loads_and_saves_to_the_same_bytes_and_holds_the_whole_file() {
    for name in common::shipped_level_names() {
        let file = common::shipped_level(&name).file;
        let saved = to_ron(&file);
        let loaded = parse(&saved);
        assert_eq!(loaded, file, "{name}: the saved file lost something");
        assert_eq!(to_ron(&loaded), saved, "{name}: load then save changed bytes");
    }
}

fn edit(args: &[&str]) -> (Option<i32>, String) {
    let out = Process::new(env!("CARGO_BIN_EXE_magmaflow"))
        .current_dir(common::repo_path(""))
        .env("RUST_LOG", "off")
        .arg("edit")
        .args(args)
        .output()
        .unwrap();
    (out.status.code(), String::from_utf8_lossy(&out.stderr).into_owned())
}

#[test]
fn edit_apply_save_runs_a_command_list_headless_and_refuses_bad_ones_writing_nothing() {
    let dir = common::scratch("edit");
    let write = |name: &str, text: &str| {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p.display().to_string()
    };
    let out = dir.join("out.ron").display().to_string();
    let level = "levels/01_water_cave.ron";
    // The first survivor moves along the cave floor; a gem is added, then taken back.
    let good = write(
        "good.ron",
        "[\n  Move(target: Entity(0), to: (450, 668)),\n  Add(Entity(Gem(pos: (300, 300)))),\n  Undo,\n]\n",
    );
    assert_eq!(edit(&[level, "--apply", &good, "--save", &out]).0, Some(0));
    let saved = parse(&std::fs::read_to_string(&out).unwrap());
    let shipped = common::shipped_level("01_water_cave.ron").file;
    assert_eq!(saved.entities[0], EntitySpec::Survivor { pos: (450.0, 668.0) });
    assert_eq!(saved.entities.len(), shipped.entities.len());

    let missing = write("missing.ron", "[\n  Undo,\n  Delete(Entity(99)),\n]\n");
    let (code, err) = edit(&[level, "--apply", &missing, "--save", &out]);
    assert_eq!(code, Some(2));
    assert!(err.contains("missing.ron:2:3: [0]: nothing to undo"), "{err}");
    let syntax = write("syntax.ron", "[\n  Move(target: Nowhere, to: (1, 2)),\n]\n");
    let (code, err) = edit(&[level, "--apply", &syntax, "--save", &out]);
    assert_eq!(code, Some(2));
    assert!(err.starts_with(&format!("{}:2:", dir.join("syntax.ron").display())), "{err}");
    // A survivor moved into the rock: check-level's error, and the file on disk untouched.
    let before = std::fs::read_to_string(&out).unwrap();
    let rock = write("rock.ron", "[Move(target: Entity(0), to: (10, 10))]");
    let (code, err) = edit(&[level, "--apply", &rock, "--save", &out]);
    assert_eq!(code, Some(2));
    assert!(err.contains("entities[0]"), "{err}");
    assert_eq!(std::fs::read_to_string(&out).unwrap(), before);
    // The window editor refuses a level that does not load before it opens a window.
    let broken = write(
        "broken.ron",
        "(version: 2, name: \"b\", size: (64, 64), walls: [], ship_start: (8, 8), pools: [(material: \"lava\", shape: Rect(min: (1, 1), max: (9, 9)), spacing: 4.0)], entities: [Exit(pos: (50, 50))])",
    );
    let (code, err) = edit(&[&broken]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("broken.ron:1:") && err.contains("lava"), "{err}");
}
