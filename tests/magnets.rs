//! Electromagnets, driven through `Game::step`: magnetic liquid gathers at a magnet that is on
//! and stays where it lies at one that is off; a switch the ship touches (interactors) turns a
//! magnet on; the same hashes on 1, 2 and 3 threads.

mod common;

use glam::Vec2;
use magmaflow::game::{Game, SwitchThrown};
use magmaflow::input::InputFrame;
use magmaflow::level::Level;

const MAGNET: Vec2 = Vec2::new(250.0, 178.0);

/// A long box: a pool of magnetic liquid at the left end of the floor, a magnet on the floor
/// 130 px to its right, the ship at the far right, beyond the liquid's reach; `switch` goes on
/// the entity list (placed at the ship to throw at once).
fn magnet_cave(on: bool, switch: &str) -> Game {
    let text = format!(
        "(version: 2, name: \"magnets\", size: (480, 200), base: Solid,
          walls: [Carve(points: [(8, 8), (472, 8), (472, 192), (8, 192)])],
          ship_start: (440, 170),
          pools: [(material: \"magnetic_liquid\", shape: Rect(min: (10, 150), max: (120, 190)), spacing: 4.0)],
          entities: [Exit(pos: (440, 30)), Magnet(pos: ({}, {}), name: Some(\"coil\"), on: {on}), {switch}])",
        MAGNET.x, MAGNET.y
    );
    let level = Level::parse(&text, "magnets.ron", &common::materials()).expect("the test level is valid");
    Game::new(&level, common::materials())
}

/// Magnetic liquid within 40 px of the magnet.
fn gathered(game: &Game) -> usize {
    let p = game.particles();
    let id = p.table().id("magnetic_liquid").expect("a shipped material");
    p.positions().iter().zip(p.material_ids()).filter(|(x, m)| **m == id && x.distance(MAGNET) < 40.0).count()
}

/// Steps `ticks` idle ticks; the switches thrown and the state hash after each tick.
fn run(game: &mut Game, ticks: u32) -> (Vec<SwitchThrown>, Vec<u64>) {
    let (mut thrown, mut hashes) = (Vec::new(), Vec::new());
    for _ in 0..ticks {
        game.step(InputFrame::NEUTRAL);
        thrown.extend(game.messages::<SwitchThrown>());
        hashes.push(game.state_hash());
    }
    (thrown, hashes)
}

#[test]
fn magnetic_liquid_gathers_at_a_magnet_that_is_on_and_stays_there() {
    let mut on = magnet_cave(true, "");
    assert_eq!(gathered(&on), 0, "the pool starts out of the magnet's way");
    run(&mut on, 180);
    let after_3s = gathered(&on);
    run(&mut on, 180);
    let after_6s = gathered(&on);
    let mut off = magnet_cave(false, "");
    run(&mut off, 360);
    let idle = gathered(&off);
    assert!(after_3s > 60, "the liquid ran along the floor to the magnet: {after_3s} within 40 px");
    assert!(idle * 10 < after_3s, "an idle magnet draws nothing: {idle} spread that far on their own");
    assert!(after_6s >= after_3s * 9 / 10, "and is held there: {after_3s} -> {after_6s}");
    assert_eq!(on.view().magnets, vec![(MAGNET, true)]);
}

#[test]
fn a_switch_the_ship_touches_turns_a_magnet_on() {
    let mut game = magnet_cave(false, "Switch(pos: (440, 178), magnets: [\"coil\"])");
    assert_eq!(game.view().magnets, vec![(MAGNET, false)]);
    let (thrown, _) = run(&mut game, 240);
    assert_eq!(thrown.len(), 1, "the ship threw the switch, once");
    assert_eq!(game.view().magnets, vec![(MAGNET, true)]);
    assert!(gathered(&game) > 40, "and the magnet drew the liquid in: {}", gathered(&game));
}

#[test]
fn magnets_hash_the_same_on_1_2_and_3_threads() {
    let hashes = |threads: usize| {
        common::on_threads(threads, || {
            let mut game = magnet_cave(false, "Switch(pos: (440, 178), magnets: [\"coil\"])");
            run(&mut game, 240).1
        })
    };
    let one = hashes(1);
    assert_eq!(one, hashes(2));
    assert_eq!(one, hashes(3));
}
