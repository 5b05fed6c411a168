//! Walls that change in play, driven through `Game::step` on the test box: soft rock that a
//! missile's blast or a chain of explosives breaks (and solid rock that no blast breaks), and
//! switches, thrown through their interactors by the ship or a missile, that open their gates
//! and turn their vents on or off; and the laser, whose beam the distance field stops, which
//! melts soft rock into magma and the ice in its path into water.

mod common;

use magmaflow::game::{EntityHit, EntityKind, Exploded, Game, RockBroken, SwitchThrown};
use magmaflow::input::{InputFrame, button};

/// A wall from the roof to the floor, x 110 to 130, of the given kind.
fn dividing_wall(kind: &str) -> String {
    format!("{kind}(points: [(110, 8), (130, 8), (130, 192), (110, 192)])")
}

const EXIT: &str = "Exit(pos: (200, 40))";

fn fire_right() -> InputFrame {
    InputFrame { aim_x: 127, buttons: button::FIRE, ..InputFrame::NEUTRAL }
}

/// Wall pixels inside and outside the rectangle x0..x1 x y0..y1.
fn walls_split(game: &Game, (x0, x1, y0, y1): (u32, u32, u32, u32)) -> (usize, usize) {
    let map = game.walls();
    let inside =
        (y0..y1).flat_map(|y| (x0..x1).map(move |x| (x, y))).filter(|&(x, y)| map.is_wall(x, y)).count();
    (inside, map.wall_count() - inside)
}

const DIVIDER: (u32, u32, u32, u32) = (110, 130, 8, 192);

/// Whether some row within `rows` is open all the way through the divider.
fn breached(game: &Game, rows: std::ops::Range<u32>) -> bool {
    rows.into_iter().any(|y| (110..130).all(|x| !game.walls().is_wall(x, y)))
}

#[derive(Default)]
struct Log {
    broken: Vec<RockBroken>,
    exploded: Vec<Exploded>,
    thrown: Vec<SwitchThrown>,
    hits: Vec<EntityHit>,
}

fn run(game: &mut Game, ticks: u32, input: impl Fn(u32) -> InputFrame, log: &mut Log) {
    for t in 0..ticks {
        game.step(input(t));
        log.broken.extend(game.messages::<RockBroken>());
        log.exploded.extend(game.messages::<Exploded>());
        log.thrown.extend(game.messages::<SwitchThrown>());
        log.hits.extend(game.messages::<EntityHit>());
    }
}

#[test]
fn missiles_break_a_way_through_soft_rock_and_nothing_else() {
    let mut game = common::box_game((40.0, 180.0), &dividing_wall("Soft"), EXIT, "");
    let (soft_before, other_before) = walls_split(&game, DIVIDER);
    assert_eq!(soft_before, 20 * 184, "the soft rock is wall until a blast breaks it");
    let mut log = Log::default();
    run(&mut game, 150, |_| fire_right(), &mut log);
    let (soft_after, other_after) = walls_split(&game, DIVIDER);
    assert!(!log.broken.is_empty() && log.broken.iter().all(|b| b.at.x < 135.0), "{:?}", log.broken);
    let pixels: usize = log.broken.iter().map(|b| b.pixels).sum();
    assert_eq!(soft_before - soft_after, pixels, "every broken pixel is reported once");
    assert!(breached(&game, 170..192), "successive blasts dig through the 20-px wall at the ship's height");
    assert!(!breached(&game, 8..140), "the rock far from every blast still stands");
    assert_eq!(other_after, other_before, "no blast breaks the solid rock of the box");
}

#[test]
fn the_same_blasts_leave_solid_rock_whole() {
    let mut game = common::box_game((40.0, 180.0), &dividing_wall("Solid"), EXIT, "");
    let before = game.walls().wall_count();
    let mut log = Log::default();
    run(&mut game, 150, |_| fire_right(), &mut log);
    assert!(log.exploded.len() >= 10, "the missiles burst on the wall, {} did", log.exploded.len());
    assert!(log.broken.is_empty());
    assert_eq!(game.walls().wall_count(), before);
}

#[test]
fn a_chain_of_explosives_breaks_soft_rock_the_missile_never_reached() {
    let pools = "(material: \"explosive\", shape: Rect(min: (70, 150), max: (108, 190)), spacing: 4.0)";
    let mut game = common::box_game((30.0, 180.0), &dividing_wall("Soft"), EXIT, pools);
    let mut log = Log::default();
    let mut detonated = 0;
    for t in 0..120 {
        game.step(if t == 0 { fire_right() } else { InputFrame::NEUTRAL });
        detonated += game.particles().explosions().len();
        log.broken.extend(game.messages::<RockBroken>());
        log.exploded.extend(game.messages::<Exploded>());
    }
    assert_eq!(log.exploded.len(), 1, "one missile, fired once");
    let missile_at = log.exploded[0].at;
    assert!(missile_at.x < 80.0, "it burst on the near side of the explosives, at {missile_at}");
    assert!(detonated > 5, "its blast should set off the explosives, {detonated} went off");
    assert!(
        log.broken.iter().any(|b| b.at.distance(missile_at) > 30.0),
        "the explosives' own blasts broke the soft rock beyond the missile's reach: {:?}",
        log.broken
    );
}

/// The ship on the floor at the left; a switch beside it; a gate from roof to floor at x 150.
const GATE: &str = "Gate(name: \"east\", points: [(150, 8), (158, 8), (158, 192), (150, 192)])";
const GATE_RECT: (u32, u32, u32, u32) = (150, 158, 8, 192);

fn switch_level(switch: &str, emitters: &str) -> Game {
    let entities = format!("{switch}, {EXIT}");
    common::box_game_with_emitters((30.0, 180.0), GATE, &entities, "", emitters)
}

fn water(game: &Game) -> u32 {
    let table = game.particles().table();
    game.particles().count_by_material()[table.id("water").expect("water").index()]
}

fn fly_right(_: u32) -> InputFrame {
    InputFrame { move_x: 70, ..InputFrame::NEUTRAL }
}

#[test]
fn a_switch_the_ship_touches_opens_its_gate_and_starts_its_vent_once() {
    let spring =
        "(material: \"water\", pos: (200, 30), velocity: (0, 40), rate: 120.0, name: Some(\"spring\"),
                   start_tick: 4294967295)";
    let mut game = switch_level("Switch(pos: (80, 186), gates: [\"east\"], vents: [\"spring\"])", spring);
    assert_eq!(walls_split(&game, GATE_RECT).0, 8 * 184, "the gate is wall until thrown");
    let mut log = Log::default();
    run(&mut game, 20, |_| InputFrame::NEUTRAL, &mut log);
    assert!(log.thrown.is_empty());
    assert_eq!(water(&game), 0, "the spring is off until its switch is thrown");
    run(&mut game, 180, fly_right, &mut log);
    assert_eq!(log.thrown.len(), 1, "the switch is thrown once however long the ship leans on it");
    assert!(
        log.hits.iter().any(|h| h.with(EntityKind::Switch).is_some_and(|(_, _, k)| k == EntityKind::Ship))
    );
    assert_eq!(walls_split(&game, GATE_RECT).0, 0, "the whole gate opened");
    assert!(water(&game) > 100, "the spring runs once switched on, {} water", water(&game));
    assert_eq!(game.view().switches, vec![(glam::Vec2::new(80.0, 186.0), true)]);
}

#[test]
fn a_gate_holds_back_its_pool_until_the_switch_opens_it() {
    let pool = "(material: \"water\", shape: Rect(min: (162, 110), max: (230, 190)), spacing: 4.0)";
    let entities = format!("Switch(pos: (80, 186), gates: [\"east\"]), {EXIT}");
    let mut game = common::box_game_with_emitters((30.0, 180.0), GATE, &entities, pool, "");
    let water_left = |game: &mut Game| game.stats().particles.by_material["water"].bbox.expect("water")[0];
    let mut log = Log::default();
    run(&mut game, 120, |_| InputFrame::NEUTRAL, &mut log);
    assert!(
        water_left(&mut game) >= 158.0,
        "the shut gate holds the pool, left edge {}",
        water_left(&mut game)
    );
    run(&mut game, 240, fly_right, &mut log);
    assert_eq!(log.thrown.len(), 1);
    assert!(
        water_left(&mut game) < 100.0,
        "the pool drained through the open gate, left edge {}",
        water_left(&mut game)
    );
}

#[test]
fn a_missile_throws_a_switch_and_a_running_vent_stops() {
    let tap = "(material: \"water\", pos: (200, 30), velocity: (0, 40), rate: 120.0, name: Some(\"tap\"))";
    let mut game = switch_level("Switch(pos: (120, 186), vents: [\"tap\"])", tap);
    let mut log = Log::default();
    run(&mut game, 60, |t| if t == 0 { fire_right() } else { InputFrame::NEUTRAL }, &mut log);
    assert_eq!(log.thrown.len(), 1, "the missile threw the switch");
    assert!(
        log.hits.iter().any(|h| h.with(EntityKind::Switch).is_some_and(|(_, _, k)| k == EntityKind::Missile))
    );
    assert!(
        !log.hits.iter().any(|h| h.with(EntityKind::Switch).is_some_and(|(_, _, k)| k == EntityKind::Ship))
    );
    let stopped_at = water(&game);
    assert!(stopped_at > 0, "the tap ran until then");
    run(&mut game, 60, |_| InputFrame::NEUTRAL, &mut log);
    assert_eq!(water(&game), stopped_at, "the tap emits nothing once its switch is thrown");
    assert_eq!(walls_split(&game, GATE_RECT).0, 8 * 184, "a gate no switch names stays shut");
}

fn laser_right(_: u32) -> InputFrame {
    InputFrame { aim_x: 127, buttons: button::LASER, ..InputFrame::NEUTRAL }
}

fn count(game: &Game, material: &str) -> u32 {
    let table = game.particles().table();
    game.particles().count_by_material()[table.id(material).expect("a known material").index()]
}

#[test]
fn the_laser_stops_at_the_wall_and_melts_soft_rock_into_magma() {
    let mut game = common::box_game((40.0, 100.0), &dividing_wall("Soft"), EXIT, "");
    let (soft_before, other_before) = walls_split(&game, DIVIDER);
    let mut log = Log::default();
    run(&mut game, 8, laser_right, &mut log);
    let beam = game.view().lasers;
    assert_eq!(beam.len(), 1, "one beam while the laser is held");
    let (from, to) = beam[0];
    assert!(
        (from.y - to.y).abs() < 1.0 && (100.0..125.0).contains(&to.x),
        "it ends on the wall: {from} -> {to}"
    );
    run(&mut game, 112, laser_right, &mut log);
    let (soft_after, other_after) = walls_split(&game, DIVIDER);
    assert!(soft_after < soft_before, "the beam melted soft rock ({soft_before} -> {soft_after})");
    assert!(count(&game, "magma") > 0, "into magma");
    assert_eq!(other_after, other_before, "and nothing but soft rock");
    assert!(game.ship_heat() > 0.0, "firing the laser heats the ship");
    run(&mut game, 1, |_| InputFrame::NEUTRAL, &mut log);
    assert!(game.view().lasers.is_empty(), "the beam is gone once the button is released");
}

#[test]
fn the_laser_leaves_solid_rock_whole() {
    let mut game = common::box_game((40.0, 100.0), &dividing_wall("Solid"), EXIT, "");
    let before = game.walls().wall_count();
    let mut log = Log::default();
    run(&mut game, 120, laser_right, &mut log);
    assert_eq!(game.walls().wall_count(), before);
    assert_eq!(count(&game, "magma"), 0);
}

#[test]
fn the_laser_melts_the_ice_in_its_path_and_only_there() {
    let ice = "(material: \"ice\", shape: Rect(min: (80, 92), max: (96, 108)), spacing: 4.0)";
    let mut game = common::box_game((40.0, 100.0), "", EXIT, ice);
    let ice_before = count(&game, "ice");
    let mut log = Log::default();
    run(&mut game, 20, |_| InputFrame::NEUTRAL, &mut log);
    assert_eq!(count(&game, "ice"), ice_before, "ice left alone stays ice");
    run(&mut game, 180, laser_right, &mut log);
    let left = count(&game, "ice");
    assert!(left <= ice_before * 3 / 4, "the beam melted the ice in its path: {left} of {ice_before} left");
    assert!(left >= ice_before / 4, "and only there: {left} of {ice_before} left");
    let melt = count(&game, "water") + count(&game, "steam");
    assert!(melt > 0, "into water, which the beam goes on to boil");
}

#[test]
fn a_mounted_laser_fires_on_its_own_and_melts_the_ice_in_its_beam() {
    let ice = "(material: \"ice\", shape: Rect(min: (120, 140), max: (136, 190)), spacing: 4.0)";
    let laser = format!("Laser(pos: (200, 160), aim: (-3, 0)), {EXIT}");
    let mut game = common::box_game((40.0, 60.0), "", &laser, ice);
    let ice_before = count(&game, "ice");
    let mut log = Log::default();
    run(&mut game, 1, |_| InputFrame::NEUTRAL, &mut log);
    let beams = game.view().lasers;
    assert_eq!(beams.len(), 1, "the mounted laser fires with no input");
    assert!(beams[0].1.x < 12.0 && (beams[0].1.y - 160.0).abs() < 0.01, "to the far wall: {:?}", beams[0]);
    run(&mut game, 240, |_| InputFrame::NEUTRAL, &mut log);
    let left = count(&game, "ice");
    assert!(left < ice_before, "the beam melted the ice: {left} of {ice_before} left");
    assert!(count(&game, "water") + count(&game, "steam") > 0, "into water");
    assert_eq!(game.ship_heat(), 0.0, "a mounted laser costs the ship nothing");
}

#[test]
fn a_spinning_ship_bores_through_soft_rock_it_presses_against() {
    let press = |t: u32, spin: bool| {
        let a = t as f32 * std::f32::consts::TAU / 20.0;
        let (aim_x, aim_y) =
            if spin { ((libm::cosf(a) * 127.0) as i8, (libm::sinf(a) * 127.0) as i8) } else { (0, 0) };
        InputFrame { move_x: 100, aim_x, aim_y, ..InputFrame::NEUTRAL }
    };
    let mut pressed = common::box_game((80.0, 100.0), &dividing_wall("Soft"), EXIT, "");
    let before = walls_split(&pressed, DIVIDER).0;
    let mut log = Log::default();
    run(&mut pressed, 120, |t| press(t, false), &mut log);
    assert_eq!(walls_split(&pressed, DIVIDER).0, before, "pressing alone breaks nothing");
    let mut spun = common::box_game((80.0, 100.0), &dividing_wall("Soft"), EXIT, "");
    run(&mut spun, 240, |t| press(t, true), &mut log);
    let ship = spun.ship().expect("a ship").pos;
    assert!(walls_split(&spun, DIVIDER).0 < before, "the spin bored into the rock");
    assert!(ship.x > 130.0, "and the ship came out the far side at {ship}");
}

/// The test box with a soft divider, toxic gas filling the left of it and, with `lit`, a little
/// magma under the gas; the ship parked at the right.
fn gas_against_soft_rock(lit: bool) -> Game {
    let gas = "(material: \"toxic_gas\", shape: Rect(min: (12, 60), max: (108, 190)), spacing: 4.0)";
    let magma = ", (material: \"magma\", shape: Rect(min: (12, 182), max: (40, 190)), spacing: 4.0)";
    let pools = format!("{gas}{}", if lit { magma } else { "" });
    common::box_game((200.0, 100.0), &dividing_wall("Soft"), EXIT, &pools)
}

#[test]
fn magma_lights_gas_and_the_fire_runs_through_it_to_break_soft_rock() {
    let mut game = gas_against_soft_rock(true);
    let gas = count(&game, "toxic_gas");
    let (mut log, mut most_fire) = (Log::default(), 0);
    for _ in 0..90 {
        run(&mut game, 1, |_| InputFrame::NEUTRAL, &mut log);
        most_fire = most_fire.max(count(&game, "fire"));
    }
    let burnt = gas - count(&game, "toxic_gas");
    assert!(most_fire > 100, "the fire spread through the gas: {most_fire} burning at once");
    assert!(burnt > gas * 9 / 10, "the fuse burnt the gas up: {burnt} of {gas}");
    assert!(!log.broken.is_empty(), "the flames reached the soft rock and broke it");
    let (inside, _) = walls_split(&game, DIVIDER);
    assert!(inside < 20 * 184, "soft rock was eaten away: {inside} px left");
    // Unlit, the same gas only drifts, and the wall stands whole.
    let mut dark = gas_against_soft_rock(false);
    let mut log = Log::default();
    run(&mut dark, 90, |_| InputFrame::NEUTRAL, &mut log);
    assert!(log.broken.is_empty() && count(&dark, "fire") == 0);
    assert_eq!(walls_split(&dark, DIVIDER).0, 20 * 184);
}
