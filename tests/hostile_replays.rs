//! The replay readers on hostile input (property tests, bounded case counts): arbitrary bytes
//! and mutations of the shipped corpus (byte flips, truncations, duplicated and deleted lines,
//! numbers replaced by extremes) give a replay or a clean error, never a panic; so do input
//! scripts, expectation files and snapshots, and a snapshot that reads back and restores can
//! be stepped.

mod common;

use proptest::prelude::*;

use magmaflow::game::Game;
use magmaflow::input::InputFrame;
use magmaflow::replay::corpus::read_expectations;
use magmaflow::replay::{Replay, Snapshot, parse_script};

fn shipped_replay() -> String {
    std::fs::read_to_string(common::repo_path("tests/replays/01_fly_the_cave.replay"))
        .expect("the corpus is there")
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn arbitrary_bytes_are_a_replay_or_a_clean_error(bytes in proptest::collection::vec(any::<u8>(), 0..600)) {
        let text = String::from_utf8_lossy(&bytes);
        let _ = Replay::parse(&text, "fuzz.replay");
        let _ = parse_script(&text, "fuzz.ron");
    }

    #[test]
    fn a_mutated_replay_is_a_replay_or_an_error_naming_the_file(kind in 0u8..5, at in 0usize..4000, extreme in 0usize..100) {
        let text = common::mutate(&shipped_replay(), kind, at, extreme);
        match Replay::parse(&text, "m.replay") {
            Ok(r) => prop_assert!(r.frames() <= magmaflow::replay::format::MAX_FRAMES),
            Err(e) => prop_assert!(e.to_string().starts_with("m.replay"), "{e}"),
        }
    }

    #[test]
    fn mutated_scripts_and_expectations_are_read_or_refused(kind in 0u8..5, at in 0usize..2000, extreme in 0usize..100) {
        let script = std::fs::read_to_string(common::repo_path("tests/replays/01_fly_the_cave.inputs.ron")).unwrap();
        if let Ok(frames) = parse_script(&common::mutate(&script, kind, at, extreme), "m.ron") {
            prop_assert!(frames.len() as u64 <= magmaflow::replay::format::MAX_FRAMES);
        }
        let expect = std::fs::read_to_string(common::repo_path("tests/replays/01_fly_the_cave.expect.ron")).unwrap();
        let path = std::env::temp_dir().join(format!("magmaflow-hostile-{}.expect.ron", std::process::id()));
        std::fs::write(&path, common::mutate(&expect, kind, at, extreme)).unwrap();
        let _ = read_expectations(&path);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    #[test]
    fn a_mutated_snapshot_is_refused_or_restores_and_steps(flips in proptest::collection::vec((any::<usize>(), 0u8..8), 1..4), cut in any::<bool>()) {
        let (mut game, bytes) = snapshot_bytes();
        let mut bytes = bytes.clone();
        for (at, bit) in &flips {
            let i = at % bytes.len();
            if cut { bytes.truncate(i.max(1)); } else { bytes[i] ^= 1 << bit; }
        }
        if let Ok(snap) = Snapshot::from_bytes(&bytes, "m.snap")
            && game.restore(&snap.state).is_ok()
        {
            // A damaged state may be nonsense physically (a wall pixel appearing under a
            // particle): stepping it must not crash, and the validation records what it finds
            // instead of stopping the test.
            game.set_validation(true);
            for _ in 0..3 {
                game.step(InputFrame::NEUTRAL);
            }
        }
    }
}

/// A small format-2 game a few ticks in (a survivor, a gem, a checkpoint, an exit and missiles
/// in flight), and its snapshot's bytes (made once).
fn snapshot_bytes() -> (Game, &'static Vec<u8>) {
    static BYTES: std::sync::OnceLock<Vec<u8>> = std::sync::OnceLock::new();
    let text = r#"(version: 2, name: "small", size: (96, 64), base: Solid,
        walls: [Carve(points: [(4, 4), (92, 4), (92, 60), (4, 60)])], ship_start: (20, 20),
        pools: [(material: "water", shape: Rect(min: (40, 40), max: (90, 58)), spacing: 4.0),
                (material: "magma", shape: Rect(min: (6, 48), max: (30, 58)), spacing: 4.0)],
        emitters: [(material: "water", pos: (70, 10), velocity: (0, 30), rate: 30.0)],
        entities: [Survivor(pos: (60, 56)), Gem(pos: (86, 48)), Checkpoint(pos: (20, 44)),
                   Exit(pos: (10, 10))])"#;
    let level = magmaflow::level::Level::parse(text, "small.ron", &common::materials()).unwrap();
    let game = Game::new(&level, common::materials());
    let bytes = BYTES.get_or_init(|| {
        let mut g = Game::new(&level, common::materials());
        let fire = InputFrame { aim_x: 127, buttons: magmaflow::input::button::FIRE, ..InputFrame::NEUTRAL };
        for t in 0..20 {
            g.step(if t >= 18 { fire } else { InputFrame::NEUTRAL });
        }
        assert!(!g.view().missiles.is_empty(), "the snapshot should hold missiles in flight");
        Snapshot { level_hash: 0, materials_hash: 0, frame: 20, state: g.state() }.to_bytes()
    });
    (game, bytes)
}
