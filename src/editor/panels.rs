//! The editor's window: the tool panel on the right (file, flow simulation, switches, debug
//! view, placement, the selection's properties) and the level left of it (`canvas.rs`). The
//! same function runs in the game window and in the panel tests' harness.

use super::canvas::{PANEL_WIDTH, canvas};
use super::command::Command;
use super::debug::{DebugView, stage_lines};
use super::place::new_item;
use super::properties::properties;
use super::session::{Quit, SPEEDS, Session};
use super::viewport::Viewport;

/// The whole editor over `vp`, the level's place in the window.
pub fn editor_ui(ui: &mut egui::Ui, session: &mut Session, vp: &Viewport) {
    shortcuts(ui, session);
    egui::Panel::right("editor").exact_size(PANEL_WIDTH).resizable(false).show(ui, |ui| {
        egui::ScrollArea::vertical().show(ui, |ui| tools(ui, session, vp));
    });
    egui::CentralPanel::no_frame().show(ui, |ui| canvas(ui, session, vp));
    readout(ui.ctx(), session);
    if session.quit == Quit::Confirming {
        confirm_quit(ui.ctx(), session);
    }
}

fn tools(ui: &mut egui::Ui, session: &mut Session, vp: &Viewport) {
    file(ui, session);
    ui.separator();
    flow(ui, session);
    ui.separator();
    ui.label(egui::RichText::new("Show").strong());
    let mut layers = session.layers();
    ui.horizontal_wrapped(|ui| {
        for (name, on) in layers.switches() {
            ui.checkbox(on, name);
        }
    });
    if layers != session.layers() {
        session.set_layers(layers);
    }
    debug_view(ui, session);
    ui.separator();
    place(ui, session, vp);
    ui.separator();
    properties(ui, session);
    if let Some(problem) = &session.problem {
        ui.separator();
        ui.colored_label(egui::Color32::from_rgb(255, 120, 90), problem.trim_end());
    }
    if !session.notice.is_empty() {
        ui.label(egui::RichText::new(&session.notice).italics());
    }
}

fn file(ui: &mut egui::Ui, session: &mut Session) {
    let dirty = if session.is_dirty() { " (unsaved)" } else { "" };
    ui.label(egui::RichText::new(format!("{}{dirty}", session.level().name)).heading());
    ui.label(session.path().display().to_string());
    ui.horizontal(|ui| {
        if ui.button("Save").clicked() {
            let _ = session.save();
        }
        if ui.button("Undo").clicked() {
            let _ = session.apply(&Command::Undo);
        }
        if ui.button("Redo").clicked() {
            let _ = session.apply(&Command::Redo);
        }
    });
}

fn flow(ui: &mut egui::Ui, session: &mut Session) {
    ui.label(egui::RichText::new("Flow simulation").strong());
    ui.horizontal(|ui| {
        if session.running() {
            if ui.button("Pause").clicked() {
                session.pause();
            }
        } else if ui.button("Run").clicked() {
            session.play();
        }
        if ui.button("Step").clicked() {
            session.step();
        }
        if ui.button("Cancel").clicked() {
            session.cancel();
        }
        if ui.button("Bake").on_hover_text("make the settled liquids the level's starting pools").clicked() {
            let _ = session.bake();
        }
    });
    let mut speed = session.speed;
    egui::ComboBox::from_label("speed").selected_text(format!("×{}", SPEEDS[speed])).show_ui(ui, |ui| {
        for (i, s) in SPEEDS.iter().enumerate() {
            ui.selectable_value(&mut speed, i, format!("×{s}"));
        }
    });
    session.speed = speed;
}

/// The flow's tick and hashes (and the stage times, in that debug view) over the level's bottom
/// left corner, outside the tool panel, so the panel stays the same picture while the flow runs.
fn readout(ctx: &egui::Context, session: &mut Session) {
    let Some((tick, layout, now)) = session.readout() else { return };
    let state = now.map_or("running".to_string(), |h| format!("state {h:016x}"));
    let stages = match (session.view, session.game()) {
        (DebugView::StageTimes, Some(game)) => stage_lines(game),
        _ => Vec::new(),
    };
    egui::Area::new(egui::Id::unique("flow readout"))
        .anchor(egui::Align2::LEFT_BOTTOM, egui::vec2(8.0, -8.0))
        .interactable(false)
        .show(ctx, |ui| {
            let back = egui::Color32::from_black_alpha(170);
            egui::Frame::new().fill(back).inner_margin(6.0).corner_radius(4.0).show(ui, |ui| {
                ui.label(format!("tick {tick}   {state}"));
                ui.label(format!("layout {layout:016x}"));
                for line in &stages {
                    ui.monospace(line);
                }
            });
        });
}

fn debug_view(ui: &mut egui::Ui, session: &mut Session) {
    ui.checkbox(&mut session.full_render, "fluid look")
        .on_hover_text("draw the level as the game does (off: the draft, flat and quick)");
    egui::ComboBox::from_label("debug view").selected_text(session.view.label()).show_ui(ui, |ui| {
        for v in DebugView::ALL {
            ui.selectable_value(&mut session.view, v, v.label());
        }
    });
}

fn place(ui: &mut egui::Ui, session: &mut Session, vp: &Viewport) {
    let id = egui::Id::unique("place kind");
    let mut kind: usize = ui.data(|d| d.get_temp(id)).unwrap_or(0).min(session.kinds.len().saturating_sub(1));
    let chosen = session.kinds.get(kind).cloned().unwrap_or_default();
    ui.horizontal(|ui| {
        // Tall enough to list every kind without scrolling.
        let combo = egui::ComboBox::from_label("place").height(600.0);
        combo.selected_text(chosen.as_str()).show_ui(ui, |ui| {
            for (i, k) in session.kinds.iter().enumerate() {
                ui.selectable_value(&mut kind, i, k.as_str());
            }
        });
        if ui.button("Add").on_hover_text("in the middle of the view, or the open space nearest it").clicked()
        {
            let left = egui::Rect::from_min_max(
                vp.screen.min,
                egui::pos2(vp.screen.max.x - PANEL_WIDTH, vp.screen.max.y),
            );
            let at = vp.to_map(left.center());
            let at = session.open_point((at.x.round(), at.y.round()));
            if let Some(item) = new_item(&chosen, at, session.level()) {
                let _ = session.add(item);
            }
        }
    });
    ui.data_mut(|d| d.insert_temp(id, kind));
    ui.horizontal(|ui| {
        ui.label("snap");
        ui.add(egui::DragValue::new(&mut session.snap).range(0.0..=64.0).suffix(" px"));
    });
}

/// Ctrl+S saves, Ctrl+Z and Ctrl+Y (or Ctrl+Shift+Z) undo and redo, Delete removes the
/// selection, Space runs or pauses the flow and Escape cancels it; not while typing.
fn shortcuts(ui: &mut egui::Ui, session: &mut Session) {
    if ui.ctx().egui_wants_keyboard_input() {
        return;
    }
    let (save, undo, redo, delete, toggle, cancel) = ui.input(|i| {
        let cmd = i.modifiers.command;
        (
            cmd && i.key_pressed(egui::Key::S),
            cmd && !i.modifiers.shift && i.key_pressed(egui::Key::Z),
            cmd && (i.key_pressed(egui::Key::Y) || (i.modifiers.shift && i.key_pressed(egui::Key::Z))),
            i.key_pressed(egui::Key::Delete),
            i.key_pressed(egui::Key::Space),
            i.key_pressed(egui::Key::Escape),
        )
    });
    if save {
        let _ = session.save();
    }
    if undo {
        let _ = session.apply(&Command::Undo);
    }
    if redo {
        let _ = session.apply(&Command::Redo);
    }
    if delete && let Some(t) = session.selected {
        let _ = session.apply(&Command::Delete(t));
    }
    if toggle {
        if session.running() { session.pause() } else { session.play() }
    }
    if cancel {
        session.cancel();
    }
}

fn confirm_quit(ctx: &egui::Context, session: &mut Session) {
    egui::Modal::new(egui::Id::unique("confirm quit")).show(ctx, |ui| {
        ui.label(format!("{} has unsaved changes.", session.level().name));
        ui.horizontal(|ui| {
            if ui.button("Save and quit").clicked() && session.save().is_ok() {
                session.quit = Quit::Yes;
            }
            if ui.button("Quit without saving").clicked() {
                session.quit = Quit::Yes;
            }
            if ui.button("Keep editing").clicked() {
                session.quit = Quit::No;
            }
        });
    });
}
