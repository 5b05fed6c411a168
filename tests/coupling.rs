//! Two-way coupling: the ship feels the particles through its interactors. A lake holds it up,
//! a jet carries it off, water slows it and magma slows it more; each compared with the same
//! run where the particles are absent or different, so the push is what made the difference.

mod common;

use glam::Vec2;
use magmaflow::game::{Game, ShipDestroyed, Touched};
use magmaflow::input::InputFrame;

const EXIT: &str = "Exit(pos: (30, 30))";
/// A lake over the lower half of the test box, left of x = 180.
const LAKE: &str = "(material: \"water\", shape: Rect(min: (10, 100), max: (180, 190)), spacing: 4.0)";
const MAGMA_LAKE: &str = "(material: \"magma\", shape: Rect(min: (10, 100), max: (180, 190)), spacing: 4.0)";
/// Where the ship rests on the box's floor (192 less its radius).
const FLOOR_Y: f32 = 183.0;

fn thrust(x: i8, y: i8) -> InputFrame {
    InputFrame { move_x: x, move_y: y, ..InputFrame::NEUTRAL }
}

/// Steps `ticks` times with `frame`; the ship's move over them and the water particles its
/// interactors touched (most at once). The ship must come through: a restart is no move.
fn fly(game: &mut Game, ticks: u32, frame: InputFrame) -> (Vec2, u32) {
    let start = game.ship().expect("a ship").pos;
    let water = game.particles().table().id("water").expect("water");
    let mut most = 0;
    for _ in 0..ticks {
        game.step(frame);
        assert!(game.messages::<ShipDestroyed>().is_empty(), "the ship was lost");
        let touched = game.messages::<Touched>();
        most = touched.iter().filter(|t| t.material == water).map(|t| t.count).fold(most, u32::max);
    }
    (game.ship().expect("a ship").pos - start, most)
}

#[test]
fn a_lake_holds_up_an_idle_ship_that_would_fall_through_air() {
    let mut dry = common::box_game((120.0, 150.0), "", EXIT, "");
    fly(&mut dry, 600, InputFrame::NEUTRAL);
    assert_eq!(dry.ship().unwrap().pos.y, FLOOR_Y, "in air the idle ship sinks to the floor");

    let mut wet = common::box_game((120.0, 150.0), "", EXIT, LAKE);
    let (_, touching) = fly(&mut wet, 600, InputFrame::NEUTRAL);
    let y = wet.ship().unwrap().pos.y;
    assert!(touching > 0, "the lake's water touched the ship's interactors");
    assert!(y < FLOOR_Y - 8.0, "the lake holds the ship up off the floor: y {y}");
}

#[test]
fn a_jet_of_water_carries_the_ship_along() {
    let jet = "(material: \"water\", pos: (30, 100), velocity: (300, 0), rate: 600)";
    let mut game = common::box_game_with_emitters((120.0, 100.0), "", EXIT, "", jet);
    let (moved, touching) = fly(&mut game, 60, InputFrame::NEUTRAL);
    assert!(touching > 0, "the jet touched the ship's interactors");
    assert!(moved.x > 30.0, "the jet pushed the idle ship downstream: moved {moved}");
    // Nothing else moves an idle ship sideways: without the jet it only sinks.
    let mut still = common::box_game((120.0, 100.0), "", EXIT, "");
    assert_eq!(fly(&mut still, 60, InputFrame::NEUTRAL).0.x, 0.0);
}

/// How far full thrust to the right carries the ship in 45 ticks from (40, 150), after the
/// pools have settled for a third of a second (magma would overheat it in much more).
fn thrust_through(pools: &str) -> f32 {
    let mut game = common::box_game((40.0, 150.0), "", EXIT, pools);
    fly(&mut game, 20, InputFrame::NEUTRAL);
    fly(&mut game, 45, thrust(127, 0)).0.x
}

#[test]
fn water_slows_the_ship_and_magma_slows_it_more() {
    let air = thrust_through("");
    let water = thrust_through(LAKE);
    let magma = thrust_through(MAGMA_LAKE);
    assert!(air > 150.0, "in air full thrust crosses the box: {air}");
    assert!(water < 0.7 * air && water > 20.0, "water drags but the ship still flies: {water} of {air}");
    assert!(magma < 0.8 * water, "magma is heavier and drags more: {magma} of {water}");
}

#[test]
fn the_ship_climbs_out_of_a_lake_at_full_thrust() {
    let mut game = common::box_game((90.0, 160.0), "", EXIT, LAKE);
    fly(&mut game, 60, InputFrame::NEUTRAL);
    fly(&mut game, 90, thrust(0, -127));
    let y = game.ship().unwrap().pos.y;
    assert!(y < 80.0, "out above the lake's surface: y {y}");
}

#[test]
fn full_thrust_dives_the_ship_to_the_floor_of_a_deep_lake() {
    // 190 px of water (about 47 layers) in a box 400 px tall: the floor is at 392.
    let text = "(version: 2, name: \"deep\", size: (240, 400), base: Solid,
        walls: [Carve(points: [(8, 8), (232, 8), (232, 392), (8, 392)])], ship_start: (120, 100),
        pools: [(material: \"water\", shape: Rect(min: (10, 200), max: (230, 390)), spacing: 4.0)],
        entities: [Exit(pos: (30, 30))])";
    let level = magmaflow::level::Level::parse(text, "deep.ron", &common::materials()).expect("valid");
    let mut game = Game::new(&level, common::materials());
    fly(&mut game, 120, thrust(0, -20));
    let (_, touching) = fly(&mut game, 150, thrust(0, 127));
    let y = game.ship().unwrap().pos.y;
    assert!(touching > 0);
    assert!(y > 392.0 - 9.0 - 4.0, "the ship reached the lake's floor: y {y}");
}
