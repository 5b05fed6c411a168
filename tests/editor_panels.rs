//! The editor's egui panels driven by egui's test harness (egui_kittest), as an author clicks
//! them: run, step and cancel bring the level and the state hash back to the layout's; a switch
//! hides the fluid; a marker dragged in the level moves the thing, snapped, and undo takes it
//! back; a kind placed with Add is selected and deleted from its property panel, and a template
//! wall placed gains a point; closing with
//! unsaved work asks, and "Keep editing" keeps the window.

mod common;

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use magmaflow::app::EditorFrame;
use magmaflow::editor::{Quit, Session, Target, Viewport, editor_ui};
use magmaflow::level::{EntitySpec, WallShape};

const SIZE: (f32, f32) = (1280.0, 720.0);

/// Where the window puts the level, at one pixel per point.
fn viewport(s: &Session) -> Viewport {
    EditorFrame { size: [SIZE.0 as u32, SIZE.1 as u32], ppp: 1.0 }.viewport(s)
}

fn harness(level: &str) -> Harness<'static, Session> {
    let path = common::repo_path(&format!("levels/{level}"));
    let session = Session::open(&path, common::materials()).expect("a shipped level opens");
    let mut h = Harness::builder().with_size(SIZE).build_ui_state(
        |ui, s: &mut Session| {
            let vp = viewport(s);
            editor_ui(ui, s, &vp);
        },
        session,
    );
    h.run_steps(2);
    h
}

fn click(h: &mut Harness<'_, Session>, label: &str) {
    h.get_by_label(label).click();
    h.run_steps(2);
}

#[test]
fn run_step_and_cancel_bring_the_level_and_the_state_hash_back_to_the_layout() {
    let mut h = harness("02_magma_cave.ron");
    let layout = h.state().level().clone();
    let (start, _) = h.state_mut().hashes().unwrap();
    click(&mut h, "Step");
    click(&mut h, "Step");
    assert_eq!(h.state_mut().game().unwrap().tick(), 2);
    click(&mut h, "Run");
    assert!(h.state().running());
    let s = h.state_mut();
    let mut ticks = 0;
    while ticks < 120 {
        ticks += s.advance(1.0 / 60.0);
    }
    assert_ne!(s.hashes().unwrap().1, start);
    h.run_steps(1);
    click(&mut h, "Pause");
    assert!(!h.state().running());
    click(&mut h, "Cancel");
    let s = h.state_mut();
    assert_eq!(s.game().unwrap().tick(), 0);
    assert_eq!(s.hashes().unwrap(), (start, start));
    assert_eq!(s.level(), &layout);
    assert!(!s.is_dirty());
    // The panel shows the same hash for the state and the layout.
    h.get_by_label(&format!("layout {start:016x}"));
    h.get_by_label(&format!("tick 0   state {start:016x}"));
}

#[test]
fn the_fluid_look_box_switches_the_level_between_the_draft_and_the_game_look() {
    let mut h = harness("01_water_cave.ron");
    assert!(!h.state().full_render, "the editor starts in the draft look");
    click(&mut h, "fluid look");
    assert!(h.state().full_render);
    click(&mut h, "fluid look");
    assert!(!h.state().full_render);
}

#[test]
fn the_fluid_switch_hides_the_fluid_and_shows_it_again() {
    let mut h = harness("01_water_cave.ron");
    let water = |h: &mut Harness<'_, Session>| h.state_mut().game().unwrap().particles().len();
    let all = water(&mut h);
    assert!(all > 1000);
    click(&mut h, "fluid");
    assert!(!h.state().layers().fluid);
    assert!(water(&mut h) < 100, "only the interactors are left");
    click(&mut h, "fluid");
    assert_eq!(water(&mut h), all);
}

#[test]
fn a_marker_dragged_in_the_level_moves_its_thing_snapped_and_undo_takes_it_back() {
    let mut h = harness("01_water_cave.ron");
    let gem = h.state().level().entities.iter().position(|e| matches!(e, EntitySpec::Gem { .. })).unwrap();
    let before = h.state().level().entities[gem].pos();
    let vp = viewport(h.state());
    let from = vp.to_screen(glam::Vec2::new(before.0, before.1));
    let to = vp.to_screen(glam::Vec2::new(before.0 + 101.0, before.1 + 37.0));
    h.hover_at(from);
    h.run_steps(1);
    h.drag_at(from);
    h.run_steps(1);
    for k in 1..=4 {
        h.hover_at(from + (to - from) * (k as f32 / 4.0));
        h.run_steps(1);
    }
    h.drop_at(to);
    h.run_steps(2);
    assert_eq!(h.state().selected, Some(Target::Entity(gem)));
    let after = h.state().level().entities[gem].pos();
    assert_eq!(
        after,
        ((after.0 / 8.0).round() * 8.0, (after.1 / 8.0).round() * 8.0),
        "snapped to the 8 px grid"
    );
    assert!(
        (after.0 - before.0 - 101.0).abs() <= 4.0 && (after.1 - before.1 - 37.0).abs() <= 4.0,
        "{before:?} -> {after:?}"
    );
    click(&mut h, "Undo");
    assert_eq!(h.state().level().entities[gem].pos(), before);
}

#[test]
fn add_places_the_chosen_kind_selected_and_its_panel_deletes_it() {
    let mut h = harness("01_water_cave.ron");
    let n = h.state().level().entities.len();
    click(&mut h, "place");
    click(&mut h, "gem");
    click(&mut h, "Add");
    let s = h.state();
    assert_eq!(s.level().entities.len(), n + 1);
    assert!(matches!(s.level().entities[n], EntitySpec::Gem { .. }));
    assert_eq!(s.selected, Some(Target::Entity(n)));
    h.get_by_label(&format!("entity {n}: Gem"));
    click(&mut h, "Delete");
    assert_eq!(h.state().level().entities.len(), n);
    assert!(h.state().selected.is_none());
    // A template's wall, laid along a path the panel lengthens.
    let walls = h.state().level().walls.len();
    click(&mut h, "place");
    click(&mut h, "template boulders");
    click(&mut h, "Add");
    let path = |h: &Harness<'_, Session>| match &h.state().level().walls[walls] {
        WallShape::Template { template, path, .. } => (template.clone(), path.len()),
        other => panic!("not a template wall: {other:?}"),
    };
    assert_eq!(path(&h), ("boulders".to_string(), 2));
    assert!(h.state().problem.is_none(), "the wall lays: {:?}", h.state().problem);
    click(&mut h, "Add point");
    assert_eq!(path(&h).1, 3);
    let added = h.state().level().walls[walls].points()[2];
    let moved = added.0 + 50.0;
    // Each point is placed by its coordinates.
    let x = h
        .get_all_by_role_and_label(egui::accesskit::Role::SpinButton, "point 2")
        .next()
        .expect("point 2's x");
    x.set_value_accesskit(moved as f64);
    h.run_steps(2);
    let point = |h: &Harness<'_, Session>| h.state().level().walls[walls].points()[2];
    assert_eq!(point(&h).0, moved);
    click(&mut h, "Undo");
    assert_eq!(point(&h).0, added.0, "back where Add point put it");
    click(&mut h, "Undo");
    assert_eq!(path(&h).1, 2);
}

#[test]
fn a_switch_is_wired_to_a_gate_by_typing_its_name() {
    let mut h = harness("01_water_cave.ron");
    let (walls, entities) = (h.state().level().walls.len(), h.state().level().entities.len());
    for kind in ["gate", "switch"] {
        click(&mut h, "place");
        click(&mut h, kind);
        click(&mut h, "Add");
    }
    assert!(matches!(&h.state().level().walls[walls], WallShape::Gate { name, .. } if name == "gate 1"));
    assert_eq!(h.state().selected, Some(Target::Entity(entities)));
    let field = h.get_by_role_and_label(egui::accesskit::Role::TextInput, "opens gates");
    field.focus();
    field.type_text("gate 1");
    h.run_steps(2);
    let gates = |h: &Harness<'_, Session>| match &h.state().level().entities[entities] {
        EntitySpec::Switch { gates, .. } => gates.clone(),
        other => panic!("not a switch: {other:?}"),
    };
    assert_eq!(gates(&h), vec!["gate 1".to_string()]);
    // The typing was one edit: one undo takes the name back.
    h.state_mut().apply(&magmaflow::editor::Command::Undo).unwrap();
    assert!(gates(&h).is_empty());
}

#[test]
fn closing_with_unsaved_work_asks_and_keep_editing_keeps_the_window() {
    let mut h = harness("01_water_cave.ron");
    let to = (210.0, 150.0);
    h.state_mut()
        .apply(&magmaflow::editor::Command::Move { target: Target::ShipStart, to, snap: None })
        .unwrap();
    assert!(h.state().is_dirty());
    h.state_mut().request_quit();
    h.run_steps(2);
    click(&mut h, "Keep editing");
    assert_eq!(h.state().quit, Quit::No);
    h.state_mut().request_quit();
    h.run_steps(2);
    click(&mut h, "Quit without saving");
    assert_eq!(h.state().quit, Quit::Yes);
}
