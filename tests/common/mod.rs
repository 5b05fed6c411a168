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

/// The shipped levels' file names (`levels/*.ron`), sorted.
pub fn shipped_level_names() -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(repo_path("levels"))
        .expect("levels/ exists")
        .map(|e| e.expect("a readable entry").file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".ron"))
        .collect();
    names.sort();
    names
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

/// A game on a closed 240 x 200 box of format 2: `walls` added after the carved box, `entities`
/// and `pools` as the insides of their RON lists.
pub fn box_game(ship: (f32, f32), walls: &str, entities: &str, pools: &str) -> Game {
    box_game_with_emitters(ship, walls, entities, pools, "")
}

/// [`box_game`] with `emitters` as the inside of the level's emitter list.
pub fn box_game_with_emitters(
    ship: (f32, f32),
    walls: &str,
    entities: &str,
    pools: &str,
    emitters: &str,
) -> Game {
    let text = format!(
        "(version: 2, name: \"box\", size: (240, 200), base: Solid,
          walls: [Carve(points: [(8, 8), (232, 8), (232, 192), (8, 192)]), {walls}],
          ship_start: ({}, {}), pools: [{pools}], emitters: [{emitters}], entities: [{entities}])",
        ship.0, ship.1
    );
    let level = Level::parse(&text, "box.ron", &materials()).expect("the test level is valid");
    Game::new(&level, materials())
}

/// `f` run on a pool of `threads` threads.
pub fn on_threads<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("a thread pool").install(f)
}

/// A level of the regression corpus (`tests/replays/levels/NAME`).
pub fn corpus_level(name: &str) -> Level {
    Level::load(&repo_path(&format!("tests/replays/levels/{name}")), &materials())
        .expect("the corpus level loads")
}
