//! Pods, driven through `Game::step` on the test box: the claw picks one up through the
//! interactors, it soaks up the water it is dipped in, and dropped over magma it bursts and
//! the water it spills turns the magma's surface to rock.

mod common;

use glam::Vec2;
use magmaflow::game::{Game, PodBurst};
use magmaflow::input::{InputFrame, button};

const ENTITIES: &str = "Exit(pos: (30, 30)), Pod(pos: (40, 184))";
/// A basin for the water and one for the magma, so neither floods the floor.
const BASINS: &str = "Solid(points: [(76, 120), (80, 120), (80, 192), (76, 192)]),
    Solid(points: [(150, 120), (154, 120), (154, 192), (150, 192)]),
    Solid(points: [(166, 150), (170, 150), (170, 192), (166, 192)])";
const POOLS: &str = "(material: \"water\", shape: Rect(min: (80, 130), max: (150, 190)), spacing: 4.0),
    (material: \"magma\", shape: Rect(min: (170, 166), max: (230, 190)), spacing: 4.0)";

fn count(game: &Game, material: &str) -> u32 {
    let id = game.particles().table().id(material).expect("a shipped material");
    game.particles().count_by_material()[id.index()]
}

/// Flies the ship toward `target` for `ticks` (a velocity-seeking stick), holding grab or not;
/// the pod bursts seen.
fn steer(game: &mut Game, target: Vec2, grab: bool, ticks: u32) -> Vec<PodBurst> {
    let mut bursts = Vec::new();
    for _ in 0..ticks {
        let ship = game.ship().expect("a ship");
        let vel = (ship.pos - ship.prev_pos) * 60.0;
        let want = ((target - ship.pos) * 4.0).clamp_length_max(250.0);
        let stick = (((want - vel) * 4.0 + Vec2::new(0.0, -120.0)) / 900.0).clamp_length_max(1.0) * 127.0;
        let buttons = if grab { button::GRAB } else { 0 };
        game.step(InputFrame {
            move_x: stick.x as i8,
            move_y: stick.y as i8,
            buttons,
            ..InputFrame::NEUTRAL
        });
        bursts.extend(game.messages::<PodBurst>());
    }
    bursts
}

fn pod(game: &mut Game) -> Option<(Vec2, f32)> {
    game.view().pods.first().copied()
}

#[test]
fn the_claw_carries_a_pod_that_soaks_up_water_and_bursts_where_it_is_dropped() {
    let mut game = common::box_game((40.0, 150.0), BASINS, ENTITIES, POOLS);
    steer(&mut game, Vec2::new(40.0, 100.0), false, 30);
    assert!(pod(&mut game).unwrap().0.y > 175.0, "without the claw the pod stays on the floor");
    // Down onto it with the claw, then up: it hangs under the ship.
    steer(&mut game, Vec2::new(40.0, 180.0), true, 60);
    steer(&mut game, Vec2::new(40.0, 90.0), true, 40);
    let (at, full) = pod(&mut game).unwrap();
    let ship = game.ship().unwrap().pos;
    assert!((at - ship - Vec2::new(0.0, 19.0)).length() < 1.0, "carried under the ship: {at} {ship}");
    assert_eq!(full, 0.0);
    // Dipped into the lake it soaks water up, particle by particle.
    let water = count(&game, "water");
    steer(&mut game, Vec2::new(115.0, 100.0), true, 60);
    steer(&mut game, Vec2::new(115.0, 135.0), true, 90);
    let (_, full) = pod(&mut game).unwrap();
    let taken = water - count(&game, "water");
    assert!(full > 0.25, "the pod filled: {full}");
    assert_eq!(
        taken as f32,
        (full * magmaflow::game::POD_CAPACITY as f32).round(),
        "what left the lake is in the pod"
    );
    // Over the magma, the claw lets go: the pod bursts there, and its water meets the magma.
    steer(&mut game, Vec2::new(115.0, 90.0), true, 45);
    steer(&mut game, Vec2::new(200.0, 110.0), true, 90);
    let rock = count(&game, "rock");
    let bursts = steer(&mut game, Vec2::new(200.0, 110.0), false, 1);
    assert_eq!(bursts.len(), 1, "dropped, it bursts");
    assert!(bursts[0].at.x > 170.0 && bursts[0].spilled as f32 >= taken as f32 * 0.9, "{:?}", bursts[0]);
    assert!(pod(&mut game).is_none(), "a burst pod is gone");
    steer(&mut game, Vec2::new(200.0, 60.0), false, 90);
    assert!(count(&game, "rock") > rock + 4, "the spilled water turned magma to rock");
    assert!(count(&game, "steam") > 0, "and boiled off it");
}

#[test]
fn a_loose_pod_left_in_a_lake_soaks_it_up_until_full() {
    let lake = "(material: \"water\", shape: Rect(min: (10, 120), max: (230, 190)), spacing: 4.0)";
    let entities = "Exit(pos: (30, 30)), Pod(pos: (120, 100))";
    let mut game = common::box_game((40.0, 40.0), "", entities, lake);
    let water = count(&game, "water");
    steer(&mut game, Vec2::new(40.0, 40.0), false, 240);
    let (_, full) = pod(&mut game).unwrap();
    assert_eq!(full, 1.0, "full, and no fuller");
    assert_eq!(water - count(&game, "water"), magmaflow::game::POD_CAPACITY);
}

#[test]
fn pods_hash_the_same_on_1_2_and_3_threads() {
    let run_on = |threads: usize| {
        common::on_threads(threads, || {
            let mut game = common::box_game((40.0, 150.0), BASINS, ENTITIES, POOLS);
            (0..400)
                .map(|t| {
                    // The claw held for two seconds in three, so pods are taken and dropped.
                    let grab = if t % 180 < 120 { button::GRAB } else { 0 };
                    game.step(InputFrame { buttons: grab, ..common::scripted_input(t, 0) });
                    game.state_hash()
                })
                .collect::<Vec<u64>>()
        })
    };
    let one = run_on(1);
    assert_eq!(one, run_on(2));
    assert_eq!(one, run_on(3));
}
