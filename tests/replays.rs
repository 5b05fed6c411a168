//! Replays as the regression suite: the corpus in `tests/replays/` verifies at 1 and 2 threads;
//! snapshots continue with the uninterrupted run's hashes; the divergence locator names the tick
//! and the array of a one-ulp change; each shipped level's hash at tick 600 is pinned.

mod common;

use magmaflow::game::Game;
use magmaflow::input::InputFrame;
use magmaflow::level::Level;
use magmaflow::replay::corpus::{cases, run_case};
use magmaflow::replay::{Player, Snapshot, locate};

fn on_threads<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("a thread pool").install(f)
}

#[test]
fn the_regression_corpus_verifies_at_1_and_2_threads() {
    let dir = common::repo_path("tests/replays");
    let cases = cases(&dir).expect("the corpus is there");
    assert!(cases.len() >= 7, "the corpus lost cases: {cases:?}");
    for threads in [1, 2] {
        let results: Vec<_> =
            on_threads(threads, || cases.iter().map(|c| run_case(c, &common::materials())).collect());
        for r in &results {
            assert!(r.passed(), "at {threads} threads: {}", r.line());
            assert!(r.checkpoints >= 5 && r.checks >= 6, "{} checked too little: {}", r.name, r.line());
        }
    }
}

/// A small level with heat, reactions, sleepers and a moving ship: a lake that settles and
/// falls asleep, ice in it exchanging heat, and explosives that detonate where they land.
fn busy_level() -> Game {
    let text = r#"(version: 1, name: "busy", size: (320, 200), base: Solid,
        walls: [Carve(points: [(8, 8), (312, 8), (312, 192), (8, 192)])],
        ship_start: (60, 40),
        pools: [(material: "water", shape: Rect(min: (10, 150), max: (200, 190)), spacing: 4.0),
                (material: "ice", shape: Rect(min: (60, 130), max: (110, 146)), spacing: 4.0),
                (material: "explosive", shape: Rect(min: (250, 40), max: (270, 56)), spacing: 4.0)])"#;
    let level = Level::parse(text, "busy.ron", &common::materials()).expect("the test level is valid");
    Game::new(&level, common::materials())
}

/// The ship circles for the first 600 ticks, rests so the lake can sleep, and flies again from
/// tick 5,000 on (waking what it touches).
fn busy_input(tick: u64) -> InputFrame {
    if !(600..5_000).contains(&tick) { common::scripted_input(tick, 0) } else { InputFrame::NEUTRAL }
}

#[test]
fn a_snapshot_file_continues_with_the_uninterrupted_hashes_at_ticks_0_1_137_and_5000() {
    const AT: [u64; 4] = [0, 1, 137, 5_000];
    const AFTER: u64 = 120;
    let mut game = busy_level();
    let mut saved = Vec::new();
    let mut hashes = Vec::new();
    let (mut detonated, mut max_sleeping, mut heat) = (0, 0, false);
    for tick in 0..=AT[3] + AFTER {
        if AT.contains(&tick) {
            let snap = Snapshot { level_hash: 0, materials_hash: 0, frame: tick, state: game.state() };
            saved.push((tick, snap.to_bytes()));
        }
        game.step(busy_input(tick));
        hashes.push(game.state_hash());
        detonated += game.particles().explosions().len();
        max_sleeping = max_sleeping.max(game.particles().sleepers());
        heat |= game.particles().temperatures().iter().any(|&t| t > -10.0 && t < 19.5);
    }
    assert!(detonated > 10, "the explosives should detonate, {detonated} did");
    assert!(heat, "the ice and the water should exchange heat");
    assert!(max_sleeping > 300, "the lake should fall asleep, at most {max_sleeping} particles slept");
    for (tick, bytes) in saved {
        let snap = Snapshot::from_bytes(&bytes, "snapshot").expect("a snapshot reads back");
        let mut resumed = busy_level();
        resumed.restore(&snap.state).expect("a snapshot of this level restores");
        for t in tick..tick + AFTER {
            resumed.step(busy_input(t));
            assert_eq!(resumed.state_hash(), hashes[t as usize], "resumed at tick {tick}, tick {t} differs");
        }
    }
}

#[test]
fn the_locator_names_the_tick_and_the_array_of_a_one_ulp_change() {
    const T: u64 = 47;
    let inputs: Vec<InputFrame> = (0..120).map(|t| common::scripted_input(t, 0)).collect();
    let mut a = common::shipped_game("01_water_cave.ron");
    let mut b = common::shipped_game("01_water_cave.ron");
    let mut nudge = |frame: u64, g: &mut Game| {
        if frame == T {
            let mut s = g.state();
            let p = &mut s.sim.positions_mut()[100];
            p.x = p.x.next_up();
            g.restore(&s).expect("the nudged state restores");
        }
    };
    let found =
        locate(&mut a, &mut b, &inputs, (0, 120), &mut |g, f| g.step(f), &mut |g, f| g.step(f), &mut nudge)
            .expect("a one-ulp change is found");
    assert_eq!(found.frame, T);
    assert_eq!(found.diffs.len(), 1, "{found}");
    assert_eq!((found.diffs[0].part.as_str(), found.diffs[0].differing), ("particles.pos", 1), "{found}");
}

#[test]
fn each_shipped_level_hashes_as_pinned_and_stays_finite_at_tick_600() {
    // Re-mint after a deliberate change to the simulation or the game (print the new values
    // with `magmaflow play --headless --ticks 600 --stats-json LEVEL`), and say why in the
    // commit: an unexplained change here is a determinism or behaviour regression.
    let pinned = [
        ("01_water_cave.ron", "8087f05e4b782aec"),
        ("02_magma_cave.ron", "047e64b9effc4d8d"),
        ("03_ice_cave.ron", "424cfa7ca298b725"),
        ("04_magnetic_cave.ron", "d97f08a146b4b2f3"),
        ("05_powder_cave.ron", "2bade32c7831dd21"),
        ("06_floodgates.ron", "b7d264696b88859f"),
        ("07_magma_flow.ron", "519fd550932eed2b"),
        ("08_finale.ron", "ea935ebbb38ba783"),
    ];
    let names: Vec<&str> = pinned.iter().map(|(n, _)| *n).collect();
    assert_eq!(names, common::shipped_level_names(), "every shipped level is pinned");
    for (level, hash) in pinned {
        let mut game = common::shipped_game(level);
        for _ in 0..600 {
            game.step(InputFrame::NEUTRAL);
        }
        assert_eq!(format!("{:016x}", game.state_hash()), hash, "{level} at tick 600");
        assert_eq!(game.nonfinite(), 0, "{level} has non-finite values at tick 600");
    }
}

#[test]
fn every_shipped_level_has_a_case_that_rescues_everyone() {
    for name in common::shipped_level_names() {
        let case = format!("tests/replays/{}_rescue_everyone.expect.ron", &name[..2]);
        let text =
            std::fs::read_to_string(common::repo_path(&case)).unwrap_or_else(|_| panic!("{case} for {name}"));
        for check in ["\"result.outcome\", equals: \"Completed\"", "\"result.lost\", equals: \"0\""] {
            assert!(text.contains(check), "{case} checks {check}");
        }
    }
}

#[test]
fn the_replay_player_seeks_back_and_forth_onto_the_states_straight_play_reaches() {
    let inputs: Vec<InputFrame> = (0..1_400).map(busy_input).collect();
    let mut straight = busy_level();
    let mut hashes = vec![straight.state_hash()];
    for f in &inputs {
        straight.step(*f);
        hashes.push(straight.state_hash());
    }
    let mut game = busy_level();
    let mut player = Player::new(inputs.clone(), &mut game);
    for target in [1_300, 250, 700, 1_300, 0, 1_400, 5_000] {
        player.seek(&mut game, target).expect("a seek within the replay works");
        let at = target.min(1_400);
        assert_eq!(player.frame(), at);
        assert_eq!(game.state_hash(), hashes[at as usize], "seeking to frame {target}");
    }
    // Paced play: x2 runs 30 frames in a quarter second; paused runs none; the end stops it.
    player.seek(&mut game, 130).unwrap();
    player.faster();
    assert_eq!((player.speed(), player.advance(&mut game, 0.25)), (2.0, 30));
    assert_eq!(game.state_hash(), hashes[160]);
    player.toggle_pause();
    assert_eq!(player.advance(&mut game, 0.5), 0);
    assert!(
        player.status().contains("frame 160 / 1400") && player.status().ends_with("paused"),
        "{}",
        player.status()
    );
    player.toggle_pause();
    player.seek(&mut game, 1_390).unwrap();
    assert_eq!(player.advance(&mut game, 1.0), 10, "the replay ends at its last frame");
}

#[test]
fn each_shipped_level_runs_only_its_materials_and_the_rules_among_them() {
    let runs = |level: &str| {
        let game = common::shipped_game(level);
        let table = game.particles().table();
        let rules: Vec<String> = table.reactions().iter().map(|r| r.name.clone()).collect();
        (table.names().join(" "), rules.join(" "))
    };
    let want = [
        ("01_water_cave.ron", "water ice steam interactor", ""),
        ("02_magma_cave.ron", "water magma rock ice steam interactor", "sizzle"),
        // The laser melts soft rock into magma, so magma is there whether declared or not.
        ("03_ice_cave.ron", "water magma rock ice steam interactor", "sizzle"),
        ("04_magnetic_cave.ron", "water ice magnetic_liquid toxic_gas steam interactor", "toxic"),
        // A detonation leaves fire.
        ("05_powder_cave.ron", "water ice steam explosive interactor fire", ""),
        ("06_floodgates.ron", "water magma rock ice steam interactor", "sizzle"),
        ("07_magma_flow.ron", "magma rock interactor", ""),
        ("08_finale.ron", "water magma rock ice steam explosive interactor fire", "sizzle"),
    ];
    let names: Vec<&str> = want.iter().map(|(n, ..)| *n).collect();
    assert_eq!(names, common::shipped_level_names(), "every shipped level is listed");
    for (level, materials, rules) in want {
        assert!(!common::shipped_level(level).file.materials.is_empty(), "{level} declares its materials");
        assert_eq!(runs(level), (materials.to_string(), rules.to_string()), "{level}");
    }
}

#[test]
fn a_replay_survives_a_change_to_a_material_its_level_cannot_hold_and_no_other() {
    let shipped = std::fs::read_to_string(common::repo_path("assets/materials.ron")).expect("the table");
    let recolour = |name: &str| {
        let at = shipped.find(&format!("(name: \"{name}\"")).expect("the material is in the table");
        let colour = at + shipped[at..].find("colour: (").expect("a colour") + "colour: (".len();
        let text = format!("{}0.5{}", &shipped[..colour], &shipped[colour + 4..]);
        magmaflow::sim::MaterialTable::from_ron(&text, "recoloured.ron").expect("still a valid table")
    };
    let case = common::repo_path("tests/replays/01_fly_the_cave.replay");
    let result = run_case(&case, &recolour("magnetic_liquid"));
    assert!(result.passed(), "level 1 holds no magnetic liquid: {:?}", result.failures);
    let changed =
        magmaflow::replay::open(&case, &recolour("steam"), None, false).err().map(|e| e.to_string());
    assert!(
        changed.as_deref().is_some_and(|e| e.contains("the level's materials changed since recording")),
        "level 1's water boils to steam: {changed:?}"
    );
}
