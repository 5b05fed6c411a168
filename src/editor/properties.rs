//! The property panel: the selected item's position and the fields of its kind. A value
//! dragged is one undo step however long the drag; typed values are a step each.

use super::canvas::describe;
use super::command::{Command, Item, Target, anchor};
use super::session::Session;
use crate::level::{EntitySpec, SuitKind, WallShape};

const SUITS: [SuitKind; 4] = [SuitKind::Magma, SuitKind::Water, SuitKind::Inverter, SuitKind::Magnetic];

pub fn properties(ui: &mut egui::Ui, session: &mut Session) {
    let Some(target) = session.selected else {
        ui.label("Nothing selected: click a marker in the level.");
        return;
    };
    ui.label(egui::RichText::new(describe(session.level(), target)).strong());
    let mut dragging = false;
    if let Some((mut x, mut y)) = anchor(session.level(), target) {
        let (changed, dragged) = pair(ui, "position", &mut x, &mut y, 1.0);
        dragging |= dragged;
        if changed {
            let cmd = Command::Move { target, to: (x, y), snap: None };
            let _ = if dragged { session.amend(target, &cmd) } else { session.apply(&cmd) };
        }
    }
    if let Some(mut item) = session.selected_item() {
        let before = item.clone();
        dragging |= fields(ui, &mut item, &session.materials().names());
        if item != before {
            let cmd = Command::Replace { target, item };
            let _ = if dragging { session.amend(target, &cmd) } else { session.apply(&cmd) };
        }
    }
    if !dragging {
        session.end_amend();
    }
    actions(ui, session, target);
}

fn actions(ui: &mut egui::Ui, session: &mut Session, target: Target) {
    ui.horizontal(|ui| {
        let removable = target != Target::ShipStart;
        if ui.add_enabled(removable, egui::Button::new("Delete")).clicked() {
            let _ = session.apply(&Command::Delete(target));
        }
        if ui.add_enabled(removable, egui::Button::new("Duplicate")).clicked() {
            let by = session.snap.max(16.0);
            let _ = session.apply(&Command::Duplicate { target, by: (by, by) });
        }
        if ui.button("Rotate 15°").clicked() {
            let _ = session.apply(&Command::Rotate { target, degrees: 15.0 });
        }
    });
}

/// Two values side by side: whether either changed, and whether one is being dragged.
fn pair(ui: &mut egui::Ui, label: &str, a: &mut f32, b: &mut f32, speed: f32) -> (bool, bool) {
    ui.horizontal(|ui| {
        let name = ui.label(label);
        let ra = ui.add(egui::DragValue::new(a).speed(speed)).labelled_by(name.id);
        let rb = ui.add(egui::DragValue::new(b).speed(speed)).labelled_by(name.id);
        (ra.changed() || rb.changed(), ra.dragged() || rb.dragged())
    })
    .inner
}

fn number(
    ui: &mut egui::Ui,
    label: &str,
    v: &mut f32,
    range: std::ops::RangeInclusive<f32>,
    speed: f32,
) -> bool {
    ui.horizontal(|ui| {
        ui.label(label);
        ui.add(egui::DragValue::new(v).range(range).speed(speed)).dragged()
    })
    .inner
}

fn material(ui: &mut egui::Ui, current: &mut String, names: &[String]) {
    egui::ComboBox::from_label("material").selected_text(current.as_str()).show_ui(ui, |ui| {
        for n in names {
            ui.selectable_value(current, n.clone(), n);
        }
    });
}

/// A line of text kept as typed while it has focus (the level's copy may read differently, as
/// a name list drops empty names); whether it has focus, so its edits are one undo step.
fn text(ui: &mut egui::Ui, label: &str, value: &mut String) -> bool {
    let id = egui::Id::unique(("draft", label));
    let mut draft = ui.data(|d| d.get_temp::<String>(id)).unwrap_or_else(|| value.clone());
    let response = ui.horizontal(|ui| {
        let name = ui.label(label);
        ui.text_edit_singleline(&mut draft).labelled_by(name.id)
    });
    let response = response.inner;
    if response.changed() {
        value.clone_from(&draft);
    }
    let focused = response.has_focus();
    ui.data_mut(|d| {
        if focused {
            d.insert_temp(id, draft);
        } else {
            d.remove::<String>(id);
        }
    });
    focused
}

/// A name a switch can refer to; empty is none.
fn optional_name(ui: &mut egui::Ui, label: &str, name: &mut Option<String>) -> bool {
    let mut value = name.clone().unwrap_or_default();
    let focused = text(ui, label, &mut value);
    *name = Some(value.trim().to_string()).filter(|n| !n.is_empty());
    focused
}

/// Names separated by commas.
fn names(ui: &mut egui::Ui, label: &str, list: &mut Vec<String>) -> bool {
    let mut value = list.join(", ");
    let focused = text(ui, label, &mut value);
    *list = value.split(',').map(str::trim).filter(|n| !n.is_empty()).map(String::from).collect();
    focused
}

/// Points listed one a row up to this many (a long polygon is moved whole).
const LISTED_POINTS: usize = 16;

/// A wall's points: each placed by its coordinates (up to `LISTED_POINTS`), a point added past
/// the last or the last taken away (a template's path keeps two, a polygon three); whether one
/// is being dragged.
fn points(ui: &mut egui::Ui, w: &mut WallShape) -> bool {
    let fewest = if matches!(w, WallShape::Template { .. }) { 2 } else { 3 };
    let points = w.points_mut();
    let mut dragged = false;
    if points.len() <= LISTED_POINTS {
        for (i, p) in points.iter_mut().enumerate() {
            dragged |= pair(ui, &format!("point {i}"), &mut p.0, &mut p.1, 1.0).1;
        }
    }
    ui.horizontal(|ui| {
        ui.label(format!("{} points", points.len()));
        if ui.button("Add point").clicked()
            && let Some(&(x, y)) = points.last()
        {
            points.push((x + 32.0, y));
        }
        if ui.add_enabled(points.len() > fewest, egui::Button::new("Remove point")).clicked() {
            points.pop();
        }
    });
    dragged
}

/// The item's own fields; whether one is being dragged.
fn fields(ui: &mut egui::Ui, item: &mut Item, materials: &[String]) -> bool {
    match item {
        Item::Pool(p) => {
            material(ui, &mut p.material, materials);
            number(ui, "spacing", &mut p.spacing, 1.0..=64.0, 0.05)
        }
        Item::Emitter(e) => {
            material(ui, &mut e.material, materials);
            let rate = number(ui, "rate /s", &mut e.rate, 0.0..=2000.0, 0.5);
            let (_, velocity) = pair(ui, "velocity", &mut e.velocity.0, &mut e.velocity.1, 1.0);
            rate || velocity || optional_name(ui, "vent name", &mut e.name)
        }
        Item::Entity(EntitySpec::Laser { aim, .. }) => pair(ui, "aim", &mut aim.0, &mut aim.1, 0.02).1,
        Item::Entity(EntitySpec::Magnet { on, name, .. }) => {
            ui.checkbox(on, "on at the start");
            optional_name(ui, "magnet name", name)
        }
        Item::Entity(EntitySpec::Suit { suit, .. }) => {
            egui::ComboBox::from_label("suit").selected_text(format!("{suit:?}")).show_ui(ui, |ui| {
                for s in SUITS {
                    ui.selectable_value(suit, s, format!("{s:?}"));
                }
            });
            false
        }
        Item::Entity(EntitySpec::Switch { gates, vents, magnets, .. }) => {
            let typing = names(ui, "opens gates", gates);
            names(ui, "turns vents", vents) || names(ui, "turns magnets", magnets) || typing
        }
        Item::Wall(w) => {
            let dragged = match w {
                WallShape::Gate { name, .. } => text(ui, "gate name", name),
                WallShape::Template { seed, scale, .. } => {
                    ui.horizontal(|ui| {
                        ui.label("seed");
                        ui.add(egui::DragValue::new(seed));
                    });
                    number(ui, "scale", scale, 0.1..=8.0, 0.01)
                }
                _ => false,
            };
            points(ui, w) || dragged
        }
        Item::Entity(_) => false,
    }
}
