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

/// One mutation of a text: a byte flipped, the text cut, a line duplicated or deleted, or a
/// number replaced by an extreme.
pub fn mutate(text: &str, kind: u8, at: usize, extreme: usize) -> String {
    let mut bytes = text.as_bytes().to_vec();
    let lines: Vec<&str> = text.lines().collect();
    let line = at % lines.len().max(1);
    let extremes = [
        "0",
        "-1",
        "-129",
        "128",
        "65536",
        "18446744073709551616",
        "99999999999999999999",
        "NaN",
        "1e40",
        "",
    ];
    match kind % 5 {
        0 if !bytes.is_empty() => {
            let i = at % bytes.len();
            bytes[i] ^= 1 << (extreme % 8);
            String::from_utf8_lossy(&bytes).into_owned()
        }
        1 => String::from_utf8_lossy(&bytes[..at % (bytes.len() + 1)]).into_owned(),
        2 => lines
            .iter()
            .enumerate()
            .flat_map(|(i, l)| if i == line { vec![*l, *l] } else { vec![*l] })
            .collect::<Vec<_>>()
            .join("\n"),
        3 => lines
            .iter()
            .enumerate()
            .filter(|(i, _)| *i != line)
            .map(|(_, l)| *l)
            .collect::<Vec<_>>()
            .join("\n"),
        _ => {
            let mut out: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
            if let Some(l) = out.get_mut(line)
                && let Some(range) = numbers(l).into_iter().nth_back(extreme % 3)
            {
                l.replace_range(range, extremes[extreme % extremes.len()]);
            }
            out.join("\n")
        }
    }
}

/// The byte ranges of the numbers in `line` (digits, with a sign and a point).
fn numbers(line: &str) -> Vec<std::ops::Range<usize>> {
    let b = line.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let starts = b[i].is_ascii_digit() || (b[i] == b'-' && b.get(i + 1).is_some_and(u8::is_ascii_digit));
        if !starts {
            i += 1;
            continue;
        }
        let from = i;
        i += 1;
        while i < b.len() && (b[i].is_ascii_digit() || b[i] == b'.') {
            i += 1;
        }
        out.push(from..i);
    }
    out
}

/// A scratch folder for one test (emptied if it is there from an earlier run).
pub fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("magmaflow-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}
