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
    let on = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("a thread pool");
        pool.install(|| run("02_magma_cave.ron", 300, 0))
    };
    assert_eq!(on(1), on(3), "the tick depends on the thread count");
}
