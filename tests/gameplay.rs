//! The rules of a format-2 level, each driven through `Game::step` with scripted input on a
//! small test level, asserting the outcome and that it came through interactor messages:
//! rescue by the claw, survivors lost to magma, the exit and the level's result, failure after
//! too many losses, and a ship that overheats, explodes and restarts.

mod common;

use magmaflow::game::{EntityHit, EntityKind, Game, Outcome, ShipDestroyed, Touched};
use magmaflow::input::{InputFrame, button};
use magmaflow::level::Level;

/// The test box of format 2 with `entities` and `pools` (RON lists' insides).
fn level(ship: (f32, f32), entities: &str, pools: &str) -> Game {
    common::box_game(ship, "", entities, pools)
}

fn input(move_x: i8, move_y: i8, grab: bool) -> InputFrame {
    InputFrame { move_x, move_y, buttons: if grab { button::GRAB } else { 0 }, ..InputFrame::NEUTRAL }
}

/// Steps `ticks` times with `frame`, collecting what the interactors reported.
fn run(game: &mut Game, ticks: u32, frame: InputFrame) -> (Vec<EntityHit>, Vec<Touched>) {
    let (mut hits, mut touched) = (Vec::new(), Vec::new());
    for _ in 0..ticks {
        game.step(frame);
        hits.extend(game.messages::<EntityHit>());
        touched.extend(game.messages::<Touched>());
    }
    (hits, touched)
}

fn result(game: &mut Game) -> magmaflow::game::LevelResult {
    game.view().result.expect("a format-2 level has a result")
}

const SURVIVOR_ON_FLOOR: &str = "Survivor(pos: (120, 186)), Exit(pos: (200, 40))";

#[test]
fn a_survivor_touched_by_the_grabbing_ship_is_rescued() {
    // Landing on the survivor without the claw rescues nobody, though the interactors touch.
    let mut game = level((120.0, 150.0), SURVIVOR_ON_FLOOR, "");
    let (hits, _) = run(&mut game, 90, input(0, 127, false));
    let met = |h: &EntityHit| h.with(EntityKind::Survivor).is_some_and(|(_, _, k)| k == EntityKind::Ship);
    assert!(hits.iter().any(met), "the ship's interactors should touch the survivor's");
    assert_eq!(result(&mut game).rescued, 0, "without the claw nobody is taken");
    // With the claw held, the next touch takes them aboard.
    run(&mut game, 10, input(0, 127, true));
    let r = result(&mut game);
    assert_eq!((r.rescued, r.lost), (1, 0));
    assert!(game.view().survivors.is_empty(), "a rescued survivor no longer stands in the cave");
    assert!(game.view().exits[0].1, "nobody left waiting: the exit opens");
    assert_eq!(
        game.particles().count_by_material()[game.particles().table().interactor().unwrap().index()],
        9 + 9,
        "the ship's and the exit's"
    );
}

#[test]
fn a_survivor_the_claw_cannot_reach_is_not_rescued() {
    let mut game = level((120.0, 40.0), SURVIVOR_ON_FLOOR, "");
    let (hits, _) = run(&mut game, 60, input(0, 0, true));
    assert!(hits.iter().all(|h| h.with(EntityKind::Survivor).is_none()), "nothing touched the survivor");
    assert_eq!(result(&mut game).rescued, 0);
}

#[test]
fn magma_poured_on_a_survivor_kills_them_through_their_interactors() {
    let pools = "(material: \"magma\", shape: Rect(min: (100, 120), max: (140, 150)), spacing: 4.0)";
    let mut game = level((40.0, 40.0), SURVIVOR_ON_FLOOR, pools);
    let (_, touched) = run(&mut game, 120, InputFrame::NEUTRAL);
    let magma = game.particles().table().id("magma").unwrap();
    assert!(
        touched.iter().any(|t| t.kind == EntityKind::Survivor && t.material == magma),
        "magma never touched them"
    );
    let r = result(&mut game);
    assert_eq!((r.rescued, r.lost, r.outcome), (0, 1, Outcome::Playing));
    assert!(game.view().exits[0].1, "a lost survivor is accounted for: the exit opens");
}

#[test]
fn the_exit_completes_the_level_only_once_it_is_open() {
    // The exit sits above the survivor; flying through it first does nothing.
    let mut game = level((120.0, 100.0), "Survivor(pos: (120, 186)), Exit(pos: (120, 60))", "");
    let (hits, _) = run(&mut game, 60, input(0, -127, false));
    assert!(hits.iter().any(|h| h.with(EntityKind::Exit).is_some_and(|(_, _, k)| k == EntityKind::Ship)));
    assert_eq!(result(&mut game).outcome, Outcome::Playing, "a closed exit does not end the level");
    run(&mut game, 120, input(0, 127, true));
    assert_eq!(result(&mut game).rescued, 1);
    let mut ticks = 0;
    while result(&mut game).outcome == Outcome::Playing && ticks < 240 {
        game.step(input(0, -127, false));
        ticks += 1;
    }
    let r = result(&mut game);
    assert_eq!((r.outcome, r.rescued, r.lost, r.score), (Outcome::Completed, 1, 0, 1000));
    assert!(r.time > 2.0 && r.time < 8.0, "finished at {} s", r.time);
    assert_eq!(game.stats().result.map(|r| r.outcome), Some(Outcome::Completed));
}

#[test]
fn more_than_five_survivors_lost_fails_the_level() {
    let six: Vec<String> = (0..6).map(|i| format!("Survivor(pos: ({}, 186))", 70 + i * 20)).collect();
    let entities = six.join(", ") + ", Exit(pos: (200, 40))";
    let pools = "(material: \"magma\", shape: Rect(min: (60, 130), max: (190, 160)), spacing: 4.0)";
    let mut game = level((40.0, 40.0), &entities, pools);
    run(&mut game, 180, InputFrame::NEUTRAL);
    let r = result(&mut game);
    assert_eq!((r.lost, r.outcome), (6, Outcome::Failed));
}

#[test]
fn an_overheated_ship_explodes_and_restarts_at_its_spawn_point() {
    let pools = "(material: \"magma\", shape: Rect(min: (10, 120), max: (230, 190)), spacing: 4.0)";
    let mut game = level((120.0, 60.0), "Exit(pos: (40, 40))", pools);
    let mut destroyed = Vec::new();
    for _ in 0..600 {
        game.step(input(0, 127, false));
        destroyed.extend(game.messages::<ShipDestroyed>());
        if !destroyed.is_empty() {
            break;
        }
    }
    let boom = destroyed.first().expect("ten seconds in magma should destroy the ship");
    assert!(boom.at.y > 110.0, "it exploded in the magma, at {}", boom.at);
    let ship = game.ship().unwrap();
    assert_eq!((ship.pos.x, ship.pos.y), (120.0, 60.0), "the next ship starts at the spawn point");
    assert_eq!(game.ship_heat(), 0.0);
    assert_eq!(result(&mut game).ships_lost, 1);
}

#[test]
fn the_game_with_survivors_and_an_exit_hashes_the_same_on_1_2_and_3_threads() {
    let run_on = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| {
            let pools = "(material: \"magma\", shape: Rect(min: (150, 150), max: (200, 190)), spacing: 4.0),
                         (material: \"water\", shape: Rect(min: (12, 160), max: (100, 190)), spacing: 4.0)";
            let entities = "Survivor(pos: (120, 186)), Survivor(pos: (190, 140)), Exit(pos: (40, 40))";
            let mut game = level((120.0, 100.0), entities, pools);
            let hashes: Vec<u64> = (0..400)
                .map(|t| {
                    game.step(InputFrame { buttons: button::GRAB, ..common::scripted_input(t, 0) });
                    game.state_hash()
                })
                .collect();
            (hashes, result(&mut game))
        })
    };
    let one = run_on(1);
    assert_eq!(one, run_on(2));
    assert_eq!(one, run_on(3));
}

fn fire_right() -> InputFrame {
    InputFrame { aim_x: 127, buttons: button::FIRE, ..InputFrame::NEUTRAL }
}

/// Steps with `frame` and returns every missile explosion and the furthest x a missile reached.
fn shoot(game: &mut Game, ticks: u32, frame: InputFrame) -> (Vec<magmaflow::game::Exploded>, f32) {
    let (mut booms, mut furthest) = (Vec::new(), 0.0f32);
    for _ in 0..ticks {
        game.step(frame);
        booms.extend(game.messages::<magmaflow::game::Exploded>());
        furthest = game.view().missiles.iter().map(|(p, _)| p.x).fold(furthest, f32::max);
    }
    (booms, furthest)
}

#[test]
fn a_missile_fired_at_a_1px_wall_explodes_on_it_and_does_not_pass_through() {
    let text = "(version: 2, name: \"wall\", size: (240, 200), base: Solid,
        walls: [Carve(points: [(8, 8), (232, 8), (232, 192), (8, 192)]),
                Solid(points: [(150, 8), (151, 8), (151, 192), (150, 192)])],
        ship_start: (60, 100), entities: [Exit(pos: (200, 40))])";
    let level = Level::parse(text, "wall.ron", &common::materials()).unwrap();
    assert!(level.walls.is_wall(150, 100) && !level.walls.is_wall(151, 100), "the wall is one pixel wide");
    let mut game = Game::new(&level, common::materials());
    let (booms, furthest) = shoot(&mut game, 60, fire_right());
    assert!(booms.len() >= 4, "a missile every 12 ticks, each exploding on the wall: {}", booms.len());
    for b in &booms {
        assert!((140.0..150.0).contains(&b.at.x), "exploded at {} (the wall is at x = 150)", b.at);
    }
    assert!(furthest < 150.0, "a missile got to x = {furthest}, through the wall");
    assert!(game.ship_heat() > 0.0, "firing heats the ship");
}

#[test]
fn missiles_pass_through_water_but_magma_slows_them_to_a_stop() {
    let with = |material: &str| {
        let pools =
            format!("(material: \"{material}\", shape: Rect(min: (100, 80), max: (200, 120)), spacing: 4.0)");
        let text = format!(
            "(version: 2, name: \"pool\", size: (400, 200), base: Solid,
              walls: [Carve(points: [(8, 8), (392, 8), (392, 192), (8, 192)]),
                      Solid(points: [(90, 121), (210, 121), (210, 192), (90, 192)])],
              ship_start: (60, 100), pools: [{pools}], entities: [Exit(pos: (40, 40))])"
        );
        let level = Level::parse(&text, "pool.ron", &common::materials()).unwrap();
        let mut game = Game::new(&level, common::materials());
        let fire_once = [fire_right()]
            .into_iter()
            .chain(std::iter::repeat_n(InputFrame { aim_x: 127, ..InputFrame::NEUTRAL }, 150));
        let mut booms = Vec::new();
        for f in fire_once {
            game.step(f);
            booms.extend(game.messages::<magmaflow::game::Exploded>());
        }
        booms.first().map(|b| b.at.x).expect("the missile explodes")
    };
    let (through_water, in_magma) = (with("water"), with("magma"));
    assert!(
        through_water > 380.0,
        "through water the missile reaches the far wall, exploded at x = {through_water}"
    );
    assert!(in_magma < 220.0, "magma should stop the missile, it exploded at x = {in_magma}");
}

#[test]
fn a_missile_blast_detonates_explosives_and_kills_a_survivor_it_hits() {
    let pools = "(material: \"explosive\", shape: Rect(min: (150, 170), max: (180, 190)), spacing: 4.0)";
    let mut game = level((40.0, 180.0), "Survivor(pos: (110, 186)), Exit(pos: (200, 40))", pools);
    let mut detonated = 0;
    let mut lost = Vec::new();
    for _ in 0..90 {
        game.step(fire_right());
        detonated += game.particles().explosions().len();
        lost.extend(game.messages::<magmaflow::game::Lost>());
    }
    assert_eq!(lost.len(), 1, "the first missile hits the survivor in its way");
    assert_eq!(lost[0].cause, magmaflow::game::Cause::Missile);
    assert!(detonated > 5, "the next missiles' blasts should set off the explosives, {detonated} went off");
}

#[test]
fn an_explosive_stores_fire_kills_the_survivor_beside_it_and_not_one_further_off() {
    let pools = "(material: \"explosive\", shape: Rect(min: (120, 150), max: (150, 190)), spacing: 4.0)";
    let people = "Survivor(pos: (160, 186)), Survivor(pos: (222, 186)), Exit(pos: (200, 40))";
    let mut game = level((40.0, 60.0), people, pools);
    let fire = game.particles().table().id("fire").expect("the table has fire");
    let once = InputFrame { aim_x: 110, aim_y: 127, buttons: button::FIRE, ..InputFrame::NEUTRAL };
    let frames = std::iter::once(once).chain(std::iter::repeat_n(InputFrame::NEUTRAL, 120));
    let (mut detonated, mut most_fire, mut lost) = (0, 0, Vec::new());
    for f in frames {
        game.step(f);
        detonated += game.particles().explosions().len();
        most_fire = most_fire.max(game.particles().count_by_material()[fire.index()]);
        lost.extend(game.messages::<magmaflow::game::Lost>());
    }
    assert!(detonated > 50, "the missile sets the store off: {detonated} went off");
    assert_eq!(most_fire as usize, detonated, "each explosive that went off left one particle of fire");
    assert_eq!(lost.len(), 1, "only the survivor beside the store dies: {lost:?}");
    assert_eq!(lost[0].cause, magmaflow::game::Cause::Material(fire), "killed by the fire");
    assert_eq!(game.particles().count_by_material()[fire.index()], 0, "the fire burns out");
    assert_eq!(result(&mut game).rescued + result(&mut game).lost, 1, "the far survivor still waits");
}

#[test]
fn a_gem_the_ship_touches_is_collected_for_score() {
    let mut game =
        level((120.0, 150.0), "Gem(pos: (120, 186)), Gem(pos: (200, 60)), Exit(pos: (40, 40))", "");
    let (hits, _) = run(&mut game, 90, input(0, 127, false));
    assert!(hits.iter().any(|h| h.with(EntityKind::Gem).is_some_and(|(_, _, k)| k == EntityKind::Ship)));
    let r = result(&mut game);
    assert_eq!((r.gems, r.gems_total, r.score), (1, 2, 500), "one of two gems taken");
    assert_eq!(game.view().gems.len(), 1, "the collected gem is gone from the cave");
}

#[test]
fn a_ship_lost_after_a_checkpoint_restarts_at_the_checkpoint() {
    let pools = "(material: \"magma\", shape: Rect(min: (10, 150), max: (230, 190)), spacing: 4.0)";
    let mut game = level((40.0, 60.0), "Checkpoint(pos: (120, 60)), Exit(pos: (200, 30))", pools);
    run(&mut game, 40, input(127, -20, false));
    assert!(game.view().checkpoints[0].1, "the ship flew through the checkpoint");
    let mut destroyed = 0;
    for _ in 0..600 {
        game.step(input(0, 127, false));
        destroyed += game.messages::<ShipDestroyed>().len();
        if destroyed > 0 {
            break;
        }
    }
    assert_eq!(destroyed, 1, "held in the magma the ship explodes");
    let ship = game.ship().unwrap();
    assert_eq!(
        (ship.pos.x, ship.pos.y),
        (120.0, 60.0),
        "and the next starts at the checkpoint, not the level's start"
    );
}

/// The ship hovers in the magma beside a block of soft rock, firing into it from tick `from`
/// on until it is lost; whether a missile burst in the tick it was lost, and the wall pixels
/// at the start and right after the loss.
fn lost_while_blasting(from: u32) -> (bool, usize, usize) {
    let soft = "Soft(points: [(72, 40), (232, 40), (232, 192), (72, 192)])";
    let magma = "(material: \"magma\", shape: Rect(min: (10, 130), max: (70, 190)), spacing: 4.0)";
    let mut game = common::box_game((58.0, 150.0), soft, "Exit(pos: (30, 30))", magma);
    let walls = game.walls().wall_count();
    for t in 0..1200 {
        let fire = if t >= from { button::FIRE } else { 0 };
        game.step(InputFrame { aim_x: 127, move_y: 40, buttons: fire, ..InputFrame::NEUTRAL });
        if !game.messages::<ShipDestroyed>().is_empty() {
            let burst = !game.messages::<magmaflow::game::Exploded>().is_empty();
            return (burst, walls, game.walls().wall_count());
        }
    }
    panic!("held in the magma the ship should be lost");
}

#[test]
fn rock_a_blast_breaks_in_the_tick_the_ship_is_lost_stays_whole_in_the_scene_put_back() {
    // Missiles go every 12 ticks, and take longer to burst as their tunnel deepens: some
    // starting tick puts a burst in the very tick the ship is lost.
    let (_, walls, after) = (0..48)
        .map(lost_while_blasting)
        .find(|(burst, ..)| *burst)
        .expect("some starting tick has a missile burst as the ship is lost");
    assert_eq!(after, walls, "the scene put back is the first tick's, its soft rock whole");
}

#[test]
fn a_lost_ship_restarts_the_scene_as_the_checkpoint_left_it_with_its_score() {
    // Checkpoint, then a gem and a survivor taken after it, then the ship dies in the magma.
    let pools = "(material: \"magma\", shape: Rect(min: (150, 150), max: (230, 190)), spacing: 4.0)";
    let entities = "Checkpoint(pos: (60, 60)), Gem(pos: (92, 120)), Survivor(pos: (115, 186)), \
                    Survivor(pos: (30, 186)), Exit(pos: (200, 30))";
    let mut game = level((30.0, 60.0), entities, pools);
    run(&mut game, 14, input(127, 0, false));
    assert!(game.view().checkpoints[0].1, "the ship flew through the checkpoint");
    let at_checkpoint = (result(&mut game).score, game.particles().count_by_material().to_vec());
    assert_eq!(at_checkpoint.0, 0);
    run(&mut game, 90, input(0, 127, true));
    let r = result(&mut game);
    assert_eq!((r.gems, r.rescued), (1, 1), "the gem and the survivor under it were taken");
    assert_eq!(game.view().survivors.len(), 1);
    // Into the magma until the ship is lost.
    let mut destroyed = 0;
    for _ in 0..900 {
        game.step(input(127, 60, false));
        destroyed += game.messages::<ShipDestroyed>().len();
        if destroyed > 0 {
            break;
        }
    }
    assert_eq!(destroyed, 1, "held in the magma the ship explodes");
    // The scene is back as the checkpoint left it: the gem and the survivor wait again, the
    // particles are those of that tick, and the score is the checkpoint's less the ship.
    let r = result(&mut game);
    assert_eq!((r.gems, r.rescued, r.ships_lost, r.score), (0, 0, 1, 0));
    assert_eq!(game.view().gems.len(), 1, "the gem is back");
    assert_eq!(game.view().survivors.len(), 2, "the survivor is back");
    assert_eq!(game.particles().count_by_material().to_vec(), at_checkpoint.1);
    let ship = game.ship().unwrap();
    assert_eq!((ship.pos.x, ship.pos.y), (60.0, 60.0), "the next ship starts at the checkpoint");
    assert_eq!(game.ship_heat(), 0.0);
    // Time runs on and the scene plays again: the gem can be taken a second time.
    assert!(game.tick() > 120);
    for _ in 0..120 {
        let to_gem = glam::Vec2::new(92.0, 120.0) - game.ship().unwrap().pos;
        let stick = to_gem.normalize_or_zero() * 127.0;
        game.step(input(stick.x as i8, stick.y as i8, false));
    }
    assert_eq!(result(&mut game).gems, 1);
}
