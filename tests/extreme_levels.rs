//! Extreme but legal levels (`tests/levels/extreme/`): a pool at the smallest spacing, the
//! fastest emitter at the highest rate into a one-pixel slot of a closed chamber, magma over
//! water at the particle limit, and the largest map. Each runs 10,000 ticks in the validation
//! mode (on in debug builds: after every stage, every particle inside the map and out of the
//! walls, every value finite, the counts right), and ends with nothing non-finite and nothing
//! removed for it.

mod common;

use magmaflow::game::Game;
use magmaflow::input::InputFrame;
use magmaflow::level::Level;

fn load(name: &str) -> Level {
    let path = common::repo_path(&format!("tests/levels/extreme/{name}.ron"));
    Level::load(&path, &common::materials()).unwrap_or_else(|e| panic!("{name} is a legal level: {e}"))
}

/// Plays `name` for `ticks` with neutral input (the validation mode stops it at the first
/// broken invariant) and checks how it ends.
fn survives(name: &str, ticks: u64) -> Game {
    let level = load(name);
    let mut game = Game::new(&level, common::materials());
    for _ in 0..ticks {
        game.step(InputFrame::NEUTRAL);
    }
    let (w, h) = level.file.size;
    let world = game.particles();
    assert!(
        world.positions().iter().all(|p| p.x >= 0.0 && p.y >= 0.0 && p.x <= w as f32 && p.y <= h as f32),
        "{name}: a particle left the map"
    );
    assert_eq!(world.removed_nonfinite(), 0, "{name}: particles turned non-finite");
    assert_eq!(game.nonfinite(), 0, "{name}: non-finite values at tick {ticks}");
    game
}

#[test]
fn a_pool_at_the_smallest_spacing_spreads_over_the_floor_and_stays_valid() {
    let mut game = survives("dense_pool", 10_000);
    // Ten thousand particles started in a 100 px square, sixteen to each particle's area at
    // rest; they spread over the floor of the 304 px wide cave.
    assert_eq!(game.particles().len(), 10_009, "the pool's 10,000 and the ship's interactors");
    let water = &game.stats().particles.by_material["water"];
    let bbox = water.bbox.expect("water is there");
    assert!(bbox[2] - bbox[0] > 280.0, "the pool spread over {} px", bbox[2] - bbox[0]);
}

#[test]
fn the_fastest_emitter_into_a_closed_chamber_fills_it_and_blocks() {
    let game = survives("slot_emitter", 10_000);
    // The 224 x 184 px chamber holds about 2,970 particles at rest; a nozzle that never blocked
    // would go on packing it until the world's 65,536 were spawned.
    let n = game.particles().len();
    assert!((3_000..9_000).contains(&n), "{n} particles in the chamber");
    assert_eq!(game.particles().refused_spawns(), 0);
}

#[test]
fn magma_over_water_at_the_particle_limit_stays_valid() {
    survives("particle_limit", 10_000);
}

#[test]
fn the_largest_map_stays_valid() {
    survives("largest_map", 10_000);
}
