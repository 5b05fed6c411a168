//! Collision events come from interactors: a ship flown into magma heats up through its
//! interactor particles, and the tick's sounds report the sizzle where magma meets water.

mod common;

use magmaflow::app::tick_sounds;
use magmaflow::audio::SoundEvent;
use magmaflow::game::Game;
use magmaflow::input::InputFrame;
use magmaflow::level::Level;

/// A closed 240 x 200 box; `pools` is RON for the pools list.
fn box_level(pools: &str, ship: (f32, f32)) -> Game {
    let text = format!(
        "(version: 1, name: \"box\", size: (240, 200), base: Solid,
          walls: [Carve(points: [(8, 8), (232, 8), (232, 192), (8, 192)])],
          ship_start: ({}, {}), pools: [{pools}])",
        ship.0, ship.1
    );
    let level = Level::parse(&text, "box.ron", &common::materials()).expect("test level is valid");
    Game::new(&level, common::materials())
}

#[test]
fn a_ship_held_in_magma_heats_up_through_its_interactors() {
    let mut game = box_level(
        "(material: \"magma\", shape: Rect(min: (10, 120), max: (230, 190)), spacing: 4.0)",
        (120.0, 60.0),
    );
    let down = InputFrame { move_y: 127, ..Default::default() };
    let (mut warned, mut exploded, mut heat) = (false, false, 0.0f32);
    let mut sounds = Vec::new();
    for _ in 0..240 {
        game.step(down);
        sounds.clear();
        tick_sounds(&mut game, &mut sounds);
        warned |= sounds.contains(&SoundEvent::OverheatWarning);
        exploded |= sounds.contains(&SoundEvent::ShipDestroyed);
        heat = heat.max(game.ship_heat());
    }
    assert!(heat > 0.8, "four seconds in magma only heated the ship to {heat}");
    assert!(warned, "the overheat warning never sounded");
    assert!(exploded, "held at full heat, the ship should explode (with its sound)");
}

#[test]
fn a_ship_in_open_air_stays_cold() {
    let mut game = box_level("", (120.0, 60.0));
    for _ in 0..240 {
        game.step(InputFrame::NEUTRAL);
    }
    assert_eq!(game.ship_heat(), 0.0);
}

#[test]
fn magma_poured_on_water_sizzles() {
    let pools = "(material: \"water\", shape: Rect(min: (10, 150), max: (230, 190)), spacing: 4.0),
                 (material: \"magma\", shape: Rect(min: (80, 40), max: (160, 80)), spacing: 4.0)";
    let mut game = box_level(pools, (30.0, 30.0));
    let (mut sizzles, mut splashes) = (0, 0);
    let mut sounds = Vec::new();
    for _ in 0..120 {
        game.step(InputFrame::NEUTRAL);
        sounds.clear();
        tick_sounds(&mut game, &mut sounds);
        for s in &sounds {
            match s {
                SoundEvent::Sizzle { count } => sizzles += count,
                SoundEvent::Splash { .. } => splashes += 1,
                _ => {}
            }
        }
    }
    assert!(sizzles > 20, "only {sizzles} magma-water reactions in two seconds");
    assert!(splashes > 0, "magma falling into water made no splash");
    let rock = game.stats().particles.count("rock");
    assert!(rock > 20, "the reaction left only {rock} rock particles");
}

#[test]
fn pickups_switches_and_bursting_pods_are_heard() {
    // The ship falls through a gem onto a switch; a pod it then drops bursts.
    let entities = "Exit(pos: (200, 40)), Gem(pos: (120, 120)), Switch(pos: (120, 184)), Pod(pos: (60, 184))";
    let mut game = common::box_game((120.0, 80.0), "", entities, "");
    let mut heard = listen(&mut game, InputFrame { move_y: 127, ..InputFrame::NEUTRAL }, 60);
    assert!(heard.contains(&SoundEvent::Pickup), "the gem was heard taken");
    assert!(heard.contains(&SoundEvent::SwitchThrown), "the switch was heard thrown");
    let grab = magmaflow::input::button::GRAB;
    listen(&mut game, InputFrame { move_x: -127, buttons: grab, ..InputFrame::NEUTRAL }, 40);
    assert!(!game.view().pods.is_empty() && game.view().pods[0].0.x < 40.0, "the claw carried the pod off");
    heard = listen(&mut game, InputFrame::NEUTRAL, 1);
    assert!(game.view().pods.is_empty(), "let go, it burst");
    assert!(heard.contains(&SoundEvent::Splash { strength: 1.0 }), "with a splash");
}

/// Steps `ticks` times with `frame`; every sound event of those ticks.
fn listen(game: &mut Game, frame: InputFrame, ticks: u32) -> Vec<SoundEvent> {
    let mut heard = Vec::new();
    for _ in 0..ticks {
        game.step(frame);
        tick_sounds(game, &mut heard);
    }
    heard
}
