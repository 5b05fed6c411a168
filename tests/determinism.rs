//! `Game::step` is a pure function of the level and the input sequence.

mod common;

fn run(level_name: &str, ticks: u64, phase: u64) -> (u64, Vec<u64>) {
    let mut game = common::shipped_game(level_name);
    let mut checkpoints = Vec::new();
    for tick in 0..ticks {
        game.step(common::scripted_input(tick, phase));
        if tick % 100 == 99 {
            checkpoints.push(game.state_hash());
        }
    }
    (game.state_hash(), checkpoints)
}

#[test]
fn same_inputs_give_the_same_state_hash_over_600_ticks() {
    for level in ["01_water_cave.ron", "02_magma_cave.ron"] {
        let a = run(level, 600, 0);
        let b = run(level, 600, 0);
        assert_eq!(a, b, "{level}: two runs with the same inputs diverged");
    }
}

#[test]
fn a_different_input_gives_a_different_state_hash() {
    let a = run("01_water_cave.ron", 600, 0);
    let b = run("01_water_cave.ron", 600, 7);
    assert_ne!(a.0, b.0, "the state hash ignores the input");
    assert_ne!(a.1[0], b.1[0], "the first checkpoint already should differ");
}

#[test]
fn the_ship_flies_where_the_stick_points_and_stays_in_the_cave() {
    let mut game = common::shipped_game("01_water_cave.ron");
    let start = game.ship().expect("the level spawns a ship").pos;
    let right = magmaflow::input::InputFrame { move_x: 127, ..Default::default() };
    for _ in 0..30 {
        game.step(right);
    }
    let after = game.ship().unwrap().pos;
    assert!(after.x - start.x > 60.0, "half a second of full right stick moved only {}", after.x - start.x);
    // Hold the stick into the floor for ten seconds: the ship must still be in open space.
    let down = magmaflow::input::InputFrame { move_y: 127, ..Default::default() };
    for _ in 0..600 {
        game.step(down);
    }
    let p = game.ship().unwrap().pos;
    assert!(!game.walls().is_wall(p.x as u32, p.y as u32), "ship ended inside rock at {p}");
    assert_eq!(game.nonfinite(), 0);
}

#[test]
fn pause_freezes_the_state_until_pressed_again() {
    let mut game = common::shipped_game("01_water_cave.ron");
    for t in 0..20 {
        game.step(common::scripted_input(t, 0));
    }
    let pause =
        magmaflow::input::InputFrame { buttons: magmaflow::input::button::PAUSE, ..Default::default() };
    game.step(pause);
    let frozen = game.state_hash();
    for t in 0..50 {
        game.step(common::scripted_input(t, 3));
    }
    assert!(game.paused());
    assert_eq!(game.state_hash(), frozen);
    game.step(pause);
    game.step(common::scripted_input(0, 0));
    assert_ne!(game.state_hash(), frozen);
}

#[test]
fn the_game_hash_is_the_same_on_1_and_3_threads() {
    let on = |threads: usize| common::on_threads(threads, || run("02_magma_cave.ron", 300, 0));
    assert_eq!(on(1), on(3), "the tick depends on the thread count");
}

#[test]
fn the_hash_is_the_same_on_1_2_and_3_threads_with_enemies_missiles_lasers_spins_and_explosions() {
    let level = common::corpus_level("turret_cave.ron");
    let on = |threads: usize| {
        common::on_threads(threads, || {
            let mut game = magmaflow::game::Game::new(&level, common::materials());
            let (mut shots, mut blasts, mut hashes) = (0, 0, Vec::new());
            for tick in 0..3_000 {
                game.step(into_range_then_circle(tick));
                shots += game.messages::<magmaflow::game::ShotFired>().len() as u32;
                blasts += game.view().report.missiles_exploded;
                if tick % 500 == 499 {
                    hashes.push(game.state_hash());
                }
            }
            (hashes, shots, blasts)
        })
    };
    let one = on(1);
    assert!(one.1 > 0 && one.2 > 0, "the run should have shots and explosions in play: {one:?}");
    assert_eq!(one, on(2), "2 threads differ from 1");
    assert_eq!(one, on(3), "3 threads differ from 1");
}

#[test]
fn the_hash_is_the_same_on_1_2_and_3_threads_as_soft_rock_breaks_and_a_gate_opens() {
    let level = common::corpus_level("gate_cave.ron");
    let script =
        std::fs::read_to_string(common::repo_path("tests/replays/08_soft_rock_and_a_gate.inputs.ron"))
            .expect("the corpus script");
    let frames = magmaflow::replay::parse_script(&script, "08.inputs.ron").expect("a valid script");
    let on = |threads: usize| {
        common::on_threads(threads, || {
            let mut game = magmaflow::game::Game::new(&level, common::materials());
            let mut hashes = Vec::new();
            for (tick, frame) in frames.iter().enumerate() {
                game.step(*frame);
                if tick % 50 == 49 {
                    hashes.push(game.state_hash());
                }
            }
            (hashes, game.walls().wall_count(), game.view().switches)
        })
    };
    let one = on(1);
    assert!(one.1 < 20_600 - 2_200 && one.2.iter().all(|(_, thrown)| *thrown), "rock broke, the gate opened");
    assert_eq!(one, on(2), "2 threads differ from 1");
    assert_eq!(one, on(3), "3 threads differ from 1");
}

/// The corpus case's approach (drift into the turret's range, hover while it shoots), then
/// circling with the laser on for three seconds, then spinning for three, then circling and
/// firing.
fn into_range_then_circle(tick: u64) -> magmaflow::input::InputFrame {
    let hover = |move_x| magmaflow::input::InputFrame { move_x, move_y: -17, ..Default::default() };
    match tick {
        0..30 => hover(80),
        30..240 => hover(0),
        240..420 => magmaflow::input::InputFrame {
            buttons: magmaflow::input::button::LASER,
            ..common::scripted_input(tick, 0)
        },
        420..600 => {
            let a = tick as f32 * std::f32::consts::TAU / 20.0;
            let (aim_x, aim_y) = ((libm::cosf(a) * 127.0) as i8, (libm::sinf(a) * 127.0) as i8);
            magmaflow::input::InputFrame { aim_x, aim_y, ..common::scripted_input(tick, 0) }
        }
        _ => common::scripted_input(tick, 0),
    }
}
