//! Helpers shared by the integration tests: the shipped levels and scripted input.

#![allow(dead_code)]

use std::path::PathBuf;

use magmaflow::game::Game;
use magmaflow::input::InputFrame;
use magmaflow::level::Level;
use magmaflow::sim::MaterialTable;

pub fn repo_path(rel: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(rel)
}

pub fn materials() -> MaterialTable {
    MaterialTable::shipped().expect("assets/materials.ron is valid")
}

pub fn shipped_level(name: &str) -> Level {
    let path = repo_path(&format!("levels/{name}"));
    match Level::load(&path, &materials()) {
        Ok(level) => level,
        Err(e) => panic!("shipped level {name} does not load:\n{e}"),
    }
}

/// A game on a shipped level with the shipped materials.
pub fn shipped_game(name: &str) -> Game {
    Game::new(&shipped_level(name), materials())
}

/// A fixed input script: the stick sweeps round a circle, fire pulses every half second.
pub fn scripted_input(tick: u64, phase: u64) -> InputFrame {
    let t = (tick + phase) as f32 / 45.0;
    InputFrame {
        move_x: (libm::cosf(t) * 127.0) as i8,
        move_y: (libm::sinf(t) * 127.0) as i8,
        aim_x: 0,
        aim_y: 0,
        buttons: if (tick / 30).is_multiple_of(2) { magmaflow::input::button::FIRE } else { 0 },
    }
}
