//! Two-way coupling: entities feel the particles through their interactors. A lake holds the
//! ship up, a jet carries it off, water slows it and magma slows it more; a flood carries a
//! survivor off (still water and a slope do not); a falling current knocks a missile off
//! course. Each is compared with the same run where the particles are absent or different, so
//! the push is what made the difference.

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

/// Where the box's one survivor stands after `ticks` idle ticks (the ship parked in the far
/// corner), from `at`, with `walls`, `pools` and `emitters` in the box.
fn survivor_after(at: (f32, f32), walls: &str, pools: &str, emitters: &str, ticks: u32) -> Vec2 {
    let entities = format!("{EXIT}, Survivor(pos: ({}, {}))", at.0, at.1);
    let mut game = common::box_game_with_emitters((215.0, 20.0), walls, &entities, pools, emitters);
    for _ in 0..ticks {
        game.step(InputFrame::NEUTRAL);
    }
    *game.view().survivors.first().expect("the survivor is still waiting")
}

#[test]
fn a_flood_carries_a_survivor_off_but_a_slope_and_still_water_do_not() {
    let start = Vec2::new(60.0, 184.5);
    let jet = "(material: \"water\", pos: (20, 180), velocity: (300, 0), rate: 600)";
    let flooded = survivor_after((start.x, start.y), "", "", jet, 60);
    assert!(flooded.x > start.x + 20.0, "the flood carried the survivor along the floor: {flooded}");
    // The lake sloshes as it settles; after that, still water leaves them standing.
    let settled = survivor_after((start.x, start.y), "", LAKE, "", 120);
    let lake = survivor_after((start.x, start.y), "", LAKE, "", 600);
    assert!(settled.distance(start) < 10.0, "the settling lake barely moved them: {start} -> {settled}");
    assert!(lake.distance(settled) < 1.0, "still water leaves them standing: {settled} -> {lake}");
    // A slope falling to the right: the survivor lands on it and stands there.
    let slope = "Solid(points: [(8, 100), (232, 192), (8, 192)])";
    let on_slope = survivor_after((120.0, 130.0), slope, "", "", 600);
    assert!((on_slope.x - 120.0).abs() < 2.0, "they keep their footing on the slope: x {}", on_slope.x);
    assert!(on_slope.y > 136.0, "after landing on it: y {}", on_slope.y);
}

/// Where a missile fired right from the box's west end explodes, with `emitters` in the box.
fn missile_burst(emitters: &str) -> Vec2 {
    let mut game = common::box_game_with_emitters((40.0, 100.0), "", EXIT, "", emitters);
    let aim = InputFrame { aim_x: 127, move_y: -17, ..InputFrame::NEUTRAL };
    let fire = InputFrame { buttons: magmaflow::input::button::FIRE, ..aim };
    for _ in 0..30 {
        game.step(aim);
    }
    game.step(fire);
    for _ in 0..60 {
        game.step(aim);
        if let Some(boom) = game.messages::<magmaflow::game::Exploded>().first() {
            return boom.at;
        }
    }
    panic!("the missile never exploded");
}

#[test]
fn a_falling_current_knocks_a_missile_off_course() {
    let dry = missile_burst("");
    let curtain = "(material: \"water\", pos: (130, 12), velocity: (0, 400), rate: 900)";
    let wet = missile_burst(curtain);
    assert!(dry.x > 220.0 && wet.x > 220.0, "both reach the far wall: {dry}, {wet}");
    assert!(wet.y > dry.y + 4.0, "the curtain of water pushed the missile down: {dry} -> {wet}");
}
