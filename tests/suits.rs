//! Suits, each driven through `Game::step` on the test box: the ship puts one on by touching it
//! (interactors), the water and magma suits spray instead of launching missiles, the inverter
//! makes magma safe and ice deadly, and magnetic liquid rushes to the ship unless the magnetic
//! suit pushes it away.

mod common;

use glam::Vec2;
use magmaflow::game::{Game, Launched, SuitKind, SuitTaken};
use magmaflow::input::{InputFrame, button};

const EXIT: &str = "Exit(pos: (30, 30))";

/// A box with the ship above a suit lying on the floor, and `pools`.
fn wearing(suit: &str, pools: &str) -> Game {
    let entities = format!("{EXIT}, Suit(pos: (120, 180), suit: {suit})");
    common::box_game((120.0, 150.0), "", &entities, pools)
}

/// Steps `ticks` times with `frame`; the suits taken and missiles launched.
fn run(game: &mut Game, ticks: u32, frame: InputFrame) -> (Vec<SuitTaken>, usize) {
    let (mut taken, mut launched) = (Vec::new(), 0);
    for _ in 0..ticks {
        game.step(frame);
        taken.extend(game.messages::<SuitTaken>());
        launched += game.messages::<Launched>().len();
    }
    (taken, launched)
}

fn count(game: &Game, material: &str) -> u32 {
    let id = game.particles().table().id(material).expect("a shipped material");
    game.particles().count_by_material()[id.index()]
}

fn fire_up() -> InputFrame {
    InputFrame { aim_y: -127, buttons: button::FIRE, ..InputFrame::NEUTRAL }
}

#[test]
fn the_ship_puts_on_the_suit_it_touches() {
    let mut game = wearing("Water", "");
    assert_eq!(game.view().suits, vec![(Vec2::new(120.0, 180.0), SuitKind::Water)]);
    let (taken, _) = run(&mut game, 60, InputFrame::NEUTRAL);
    assert_eq!(taken.len(), 1, "one suit taken, once");
    assert_eq!(taken[0].suit, SuitKind::Water);
    assert_eq!(game.view().suit, Some(SuitKind::Water));
    assert!(game.view().suits.is_empty(), "the suit left the cave");
}

#[test]
fn the_water_suit_sprays_water_instead_of_missiles() {
    let mut game = wearing("Water", "");
    run(&mut game, 60, InputFrame::NEUTRAL);
    assert_eq!(count(&game, "water"), 0);
    let (_, launched) = run(&mut game, 60, fire_up());
    let water = count(&game, "water");
    assert_eq!(launched, 0, "fire sprays now, it launches nothing");
    assert!((200..=260).contains(&water), "a second of spray at 240 a second: {water}");
    // Without the suit the same input launches missiles and sprays nothing.
    let mut plain = common::box_game((120.0, 150.0), "", EXIT, "");
    run(&mut plain, 60, InputFrame::NEUTRAL);
    let (_, launched) = run(&mut plain, 60, fire_up());
    assert!(launched > 0);
    assert_eq!(count(&plain, "water"), 0);
}

#[test]
fn the_magma_suit_sprays_magma_that_melts_ice() {
    let ice = "(material: \"ice\", shape: Rect(min: (100, 40), max: (140, 60)), spacing: 4.0)";
    let mut game = wearing("Magma", ice);
    run(&mut game, 60, InputFrame::NEUTRAL);
    let ice_before = count(&game, "ice");
    run(&mut game, 240, fire_up());
    assert!(count(&game, "magma") > 0 || count(&game, "rock") > 0, "magma was sprayed");
    let ice_after = count(&game, "ice");
    assert!(ice_after < ice_before, "the sprayed magma melted ice: {ice_before} -> {ice_after}");
}

/// The ship's gauge a second after it starts down onto a floor of `floor` (before a full gauge
/// could destroy it), wearing `suit`.
fn gauge_on(floor: &str, suit: Option<&str>) -> f32 {
    let pool = format!("(material: \"{floor}\", shape: Rect(min: (10, 176), max: (230, 190)), spacing: 4.0)");
    let mut game = match suit {
        // The suit lies in the air where the ship starts, so it is worn at once.
        Some(s) => {
            let entities = format!("{EXIT}, Suit(pos: (120, 140), suit: {s})");
            common::box_game((120.0, 140.0), "", &entities, &pool)
        }
        None => common::box_game((120.0, 140.0), "", EXIT, &pool),
    };
    run(&mut game, 60, InputFrame { move_y: 60, ..InputFrame::NEUTRAL });
    assert_eq!(game.view().suit.is_some(), suit.is_some());
    game.ship_heat()
}

#[test]
fn the_inverter_makes_magma_safe_and_ice_deadly() {
    let (magma_plain, magma_inverted) = (gauge_on("magma", None), gauge_on("magma", Some("Inverter")));
    assert!(magma_plain > 0.5, "magma heats a plain ship: {magma_plain}");
    assert_eq!(magma_inverted, 0.0, "in the inverter magma only cools");
    let (ice_plain, ice_inverted) = (gauge_on("ice", None), gauge_on("ice", Some("Inverter")));
    assert_eq!(ice_plain, 0.0, "ice cools a plain ship");
    assert!(ice_inverted > 0.5, "in the inverter the gauge measures cold: {ice_inverted}");
}

/// The magnetic liquid within 40 px of the ship after a second, the ship hovering just over a
/// pool of it, wearing `suit`; and how many were that near at the start.
fn magnetic_near_ship(suit: Option<&str>) -> (usize, usize) {
    let pool = "(material: \"magnetic_liquid\", shape: Rect(min: (60, 120), max: (180, 190)), spacing: 4.0)";
    let entities = match suit {
        Some(s) => format!("{EXIT}, Suit(pos: (120, 90), suit: {s})"),
        None => EXIT.to_string(),
    };
    let mut game = common::box_game((120.0, 90.0), "", &entities, pool);
    let near = |game: &mut Game| {
        let id = game.particles().table().id("magnetic_liquid").unwrap();
        let ship = game.ship().unwrap().pos;
        let p = game.particles();
        p.positions()
            .iter()
            .zip(p.material_ids())
            .filter(|(x, m)| **m == id && x.distance(ship) < 40.0)
            .count()
    };
    let before = near(&mut game);
    run(&mut game, 60, InputFrame { move_y: -17, ..InputFrame::NEUTRAL });
    (before, near(&mut game))
}

#[test]
fn magnetic_liquid_rushes_to_the_ship_unless_the_magnetic_suit_pushes_it_away() {
    let (before, pulled) = magnetic_near_ship(None);
    assert!(pulled > before + 30, "pulled to the ship: {before} -> {pulled} within 40 px");
    let (_, pushed) = magnetic_near_ship(Some("Magnetic"));
    assert!(pushed < before, "the magnetic suit keeps it off: {before} -> {pushed} within 40 px");
}

#[test]
fn suits_hash_the_same_on_1_2_and_3_threads() {
    let run_on = |threads: usize| {
        common::on_threads(threads, || {
            let pool =
                "(material: \"magnetic_liquid\", shape: Rect(min: (20, 150), max: (100, 190)), spacing: 4.0)";
            let mut game = wearing("Magma", pool);
            (0..300)
                .map(|t| {
                    let frame = InputFrame { buttons: button::FIRE, ..common::scripted_input(t, 0) };
                    game.step(frame);
                    game.state_hash()
                })
                .collect::<Vec<u64>>()
        })
    };
    let one = run_on(1);
    assert_eq!(one, run_on(2));
    assert_eq!(one, run_on(3));
}
