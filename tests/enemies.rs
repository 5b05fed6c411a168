//! Enemies, their shots and homing missiles, each driven through `Game::step` with scripted
//! input on the test box, asserting the outcome and that it came through interactor messages:
//! a turret shoots the ship it sees and not one behind rock, its shots heat the ship and kill a
//! survivor in the way, a missile fired off-line homes on an enemy and destroys it, a crawler
//! walks the walls, magma destroys an enemy, an enemy's touch heats the ship, and water drains
//! the heat a shot left.

mod common;

use magmaflow::game::{
    CRAWLER_RADIUS, Cause, Destroyer, EnemyDestroyed, EnemyKind, EntityHit, EntityKind, Game, Lost,
    SHOT_HEAT, ShotFired, ShotPopped,
};
use magmaflow::input::{InputFrame, button};

/// What the interactors and the rules reported over a run.
#[derive(Default)]
struct Log {
    hits: Vec<EntityHit>,
    fired: Vec<ShotFired>,
    popped: Vec<ShotPopped>,
    destroyed: Vec<EnemyDestroyed>,
    lost: Vec<Lost>,
    max_heat: f32,
}

fn run(game: &mut Game, ticks: u32, input: impl Fn(u32) -> InputFrame, log: &mut Log) {
    for t in 0..ticks {
        game.step(input(t));
        log.hits.extend(game.messages::<EntityHit>());
        log.fired.extend(game.messages::<ShotFired>());
        log.popped.extend(game.messages::<ShotPopped>());
        log.destroyed.extend(game.messages::<EnemyDestroyed>());
        log.lost.extend(game.messages::<Lost>());
        log.max_heat = log.max_heat.max(game.ship_heat());
    }
}

fn neutral(_: u32) -> InputFrame {
    InputFrame::NEUTRAL
}

/// Whether an entity of `kind` touched one of `other` (through their interactors).
fn met(log: &Log, kind: EntityKind, other: EntityKind) -> bool {
    log.hits.iter().any(|h| h.with(kind).is_some_and(|(_, _, k)| k == other))
}

/// The ship rests on the floor at the left, the turret stands on it at the right.
const TURRET_ON_FLOOR: &str = "Turret(pos: (200, 182)), Exit(pos: (120, 40))";

#[test]
fn a_turret_shoots_the_ship_it_sees_and_the_shot_heats_it() {
    let mut game = common::box_game((40.0, 150.0), "", TURRET_ON_FLOOR, "");
    let mut log = Log::default();
    run(&mut game, 240, neutral, &mut log);
    assert!(!log.fired.is_empty(), "the turret never fired at a ship in plain sight");
    let hit = log.popped.iter().find(|p| p.hit.is_some()).expect("a shot should reach the ship");
    assert!(met(&log, EntityKind::EnemyShot, EntityKind::Ship), "the hit came through the interactors");
    assert!(log.max_heat >= SHOT_HEAT * 0.9, "one hit should read on the gauge, max {}", log.max_heat);
    assert!(hit.at.x < 80.0, "the shot popped on the ship at {}", hit.at);
}

#[test]
fn a_turret_does_not_see_through_rock() {
    let rock = "Solid(points: [(110, 100), (130, 100), (130, 192), (110, 192)])";
    let mut game = common::box_game((40.0, 150.0), rock, TURRET_ON_FLOOR, "");
    let mut log = Log::default();
    run(&mut game, 300, neutral, &mut log);
    assert!(log.fired.is_empty(), "the turret fired {} shots through rock", log.fired.len());
    assert_eq!(log.max_heat, 0.0);
}

#[test]
fn a_shot_kills_a_survivor_in_its_way() {
    let entities = "Turret(pos: (200, 182)), Survivor(pos: (120, 186)), Exit(pos: (120, 40))";
    let mut game = common::box_game((40.0, 150.0), "", entities, "");
    let mut log = Log::default();
    run(&mut game, 240, neutral, &mut log);
    assert!(met(&log, EntityKind::Survivor, EntityKind::EnemyShot));
    assert_eq!(log.lost.len(), 1);
    assert_eq!(log.lost[0].cause, Cause::Shot);
    assert_eq!(game.view().result.unwrap().lost, 1);
}

#[test]
fn a_missile_fired_off_line_homes_on_the_turret_and_destroys_it() {
    let mut game = common::box_game((40.0, 150.0), "", TURRET_ON_FLOOR, "");
    let mut log = Log::default();
    // Settle on the floor, then one missile aimed 30 degrees above the turret's bearing.
    let fire_up_right = |t: u32| {
        let buttons = if t == 60 { button::FIRE } else { 0 };
        InputFrame { aim_x: 110, aim_y: -64, buttons, ..InputFrame::NEUTRAL }
    };
    run(&mut game, 120, fire_up_right, &mut log);
    assert!(met(&log, EntityKind::Missile, EntityKind::Enemy), "the missile never touched the turret");
    assert_eq!(log.destroyed.len(), 1);
    assert_eq!(log.destroyed[0].by, Destroyer::Missile);
    assert!(game.view().enemies.is_empty(), "a destroyed turret is not drawn");
    let result = game.view().result.unwrap();
    assert_eq!(result.enemies_destroyed, 1);
    assert_eq!(result.score, 200);
    // Without a target the same missile flies on up into the ceiling.
    let mut empty = common::box_game((40.0, 150.0), "", "Exit(pos: (120, 40))", "");
    let mut none = Log::default();
    run(&mut empty, 120, fire_up_right, &mut none);
    assert!(none.destroyed.is_empty());
}

#[test]
fn a_crawler_walks_along_the_floor_and_up_the_wall_at_its_radius() {
    let mut game = common::box_game((40.0, 40.0), "", "Crawler(pos: (120, 186)), Exit(pos: (40, 150))", "");
    let at = |game: &mut Game| {
        let v = game.view();
        assert_eq!(v.enemies.len(), 1, "the crawler is alive");
        assert_eq!(v.enemies[0].0, EnemyKind::Crawler);
        v.enemies[0].1
    };
    for tick in 1..=360 {
        game.step(InputFrame::NEUTRAL);
        let p = at(&mut game);
        let gap = -game.particles().field().nearest_surface(p).expect("a wall within reach").distance;
        assert!((gap - CRAWLER_RADIUS).abs() < 1.0, "tick {tick}: {gap} px from the wall at {p}");
        if tick == 60 {
            assert!((p.x - 160.0).abs() < 3.0 && (p.y - 186.0).abs() < 1.0, "a second along the floor: {p}");
        }
    }
    let p = at(&mut game);
    assert!(p.x > 224.0 && p.y < 120.0, "after six seconds it should be climbing the right wall: {p}");
}

#[test]
fn a_crawler_dropped_in_the_air_falls_and_takes_hold() {
    let mut game = common::box_game((40.0, 40.0), "", "Crawler(pos: (120, 60)), Exit(pos: (40, 150))", "");
    for _ in 0..90 {
        game.step(InputFrame::NEUTRAL);
    }
    let fallen = game.view().enemies[0].1;
    assert!(fallen.y > 180.0, "it should be down on the floor: {fallen}");
    for _ in 0..60 {
        game.step(InputFrame::NEUTRAL);
    }
    let walked = game.view().enemies[0].1;
    assert!(walked.x - fallen.x > 30.0, "and walking along it: {fallen} -> {walked}");
}

#[test]
fn magma_destroys_an_enemy_through_its_interactors() {
    let magma = "(material: \"magma\", shape: Rect(min: (60, 150), max: (180, 190)), spacing: 4.0)";
    let mut game =
        common::box_game((40.0, 40.0), "", "Crawler(pos: (120, 186)), Exit(pos: (40, 150))", magma);
    let mut log = Log::default();
    run(&mut game, 600, neutral, &mut log);
    assert_eq!(log.destroyed.len(), 1, "ten seconds in magma");
    assert_eq!(log.destroyed[0].by, Destroyer::Heat);
    assert_eq!(game.view().result.unwrap().enemies_destroyed, 1);
}

#[test]
fn a_crawler_touching_the_ship_heats_it() {
    let entities = "Crawler(pos: (120, 186)), Exit(pos: (40, 40))";
    let mut game = common::box_game((190.0, 150.0), "", entities, "");
    let mut log = Log::default();
    run(&mut game, 180, neutral, &mut log);
    assert!(met(&log, EntityKind::Enemy, EntityKind::Ship), "the crawler never reached the ship");
    assert!(log.max_heat > 0.3, "walking through the ship heated it only to {}", log.max_heat);
}

#[test]
fn water_drains_the_heat_a_shot_left_much_faster_than_air() {
    let water = "(material: \"water\", shape: Rect(min: (10, 140), max: (90, 190)), spacing: 4.0)";
    let drop_after_hit = |pools: &str| {
        let mut game = common::box_game((40.0, 150.0), "", TURRET_ON_FLOOR, pools);
        let mut before = 0.0;
        for _ in 0..400 {
            game.step(InputFrame::NEUTRAL);
            if game.messages::<ShotPopped>().iter().any(|p| p.hit.is_some()) {
                before = game.ship_heat();
                break;
            }
        }
        assert!(before > 0.1, "the shot should hit the ship, in water or not");
        for _ in 0..20 {
            game.step(InputFrame::NEUTRAL);
        }
        before - game.ship_heat()
    };
    let (air, water) = (drop_after_hit(""), drop_after_hit(water));
    assert!(water > 3.0 * air, "a third of a second: water drained {water}, air {air}");
}

/// The aim stick turned round and round, a full circle every 20 ticks.
fn spinning(t: u32) -> InputFrame {
    let a = t as f32 * std::f32::consts::TAU / 20.0;
    InputFrame {
        aim_x: (libm::cosf(a) * 127.0) as i8,
        aim_y: (libm::sinf(a) * 127.0) as i8,
        ..InputFrame::NEUTRAL
    }
}

#[test]
fn a_spinning_ship_turns_shots_back_and_takes_no_heat() {
    let mut game = common::box_game((40.0, 150.0), "", TURRET_ON_FLOOR, "");
    let mut log = Log::default();
    let mut deflected = Vec::new();
    for t in 0..240 {
        game.step(spinning(t));
        log.fired.extend(game.messages::<ShotFired>());
        log.popped.extend(game.messages::<ShotPopped>());
        deflected.extend(game.messages::<magmaflow::game::ShotDeflected>());
        log.max_heat = log.max_heat.max(game.ship_heat());
    }
    assert!(!log.fired.is_empty(), "the turret fired");
    assert!(!deflected.is_empty(), "the spin turned a shot back");
    assert!(log.popped.iter().all(|p| p.hit.is_none()), "no shot hit the ship: {:?}", log.popped);
    assert_eq!(log.max_heat, 0.0);
}
