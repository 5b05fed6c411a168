//! Sleeping of settled particles (src/sim/sleep.rs): a settled pile sleeps in a valid state
//! and stays exactly put, a hit wakes it where it lands and it settles and sleeps again, the
//! switch turns it off, and all of it is deterministic at any thread count.

use glam::Vec2;
use magmaflow::sim::ParticleWorld;
use magmaflow::sim::scenes::{self, R, Scene, mat};

fn top(w: &ParticleWorld) -> f32 {
    w.positions().iter().map(|p| p.y).fold(f32::INFINITY, f32::min)
}

/// Steps until every particle sleeps; the tick it happened, or `None` within `limit`.
fn settle(w: &mut ParticleWorld, limit: usize) -> Option<usize> {
    (1..=limit).find(|_| {
        w.step();
        w.sleepers() == w.len()
    })
}

fn inside(s: &Scene, p: Vec2) -> bool {
    let r = s.interior;
    p.x >= r.x0 as f32 && p.x <= r.x1 as f32 && p.y >= r.y0 as f32 && p.y <= r.y1 as f32
}

#[test]
fn a_settled_column_sleeps_in_a_valid_state_and_stays_exactly_put() {
    let mut s = scenes::column(100, 20);
    let tick = settle(&mut s.world, 2500).expect("the 100-layer column falls asleep");
    assert!(tick > 100, "asleep after {tick} ticks: too soon to have settled");
    let frozen = s.world.positions().to_vec();
    for _ in 0..120 {
        s.world.step();
    }
    assert_eq!(s.world.positions(), &frozen[..], "a sleeping column moved");
    assert_eq!(s.world.rms_speed(), 0.0);
    // What froze is a valid rest: no collapsed pairs, pressure (bias) growing with depth.
    assert!(s.world.min_pair_distance() >= 0.4, "minimum pair distance {}", s.world.min_pair_distance());
    let mut by_depth: Vec<(f32, f32)> =
        s.world.positions().iter().map(|p| p.y).zip(s.world.biases().iter().copied()).collect();
    by_depth.sort_by(|a, b| a.0.total_cmp(&b.0));
    let n = by_depth.len();
    let mean = |a: usize, b: usize| by_depth[a..b].iter().map(|x| x.1).sum::<f32>() / (b - a) as f32;
    let (upper, lower) = (mean(0, n / 4), mean(3 * n / 4, n));
    assert!(upper < lower && lower > 0.05, "bias by depth: upper {upper}, lower {lower}");
}

/// A settled 40-layer column, then a particle dropped on it at `speed` px/s; with the top of
/// the column before the drop.
fn dropped_on_a_sleeping_column(speed: f32) -> (Scene, magmaflow::sim::Handle, f32) {
    let mut s = scenes::column(40, 20);
    settle(&mut s.world, 2500).expect("the 40-layer column falls asleep");
    let (x, surface) = ((s.interior.x0 + s.interior.x1) as f32 * 0.5, top(&s.world));
    let h = s.world.spawn(mat("water"), Vec2::new(x, surface - 6.0 * R), Vec2::new(0.0, speed)).unwrap();
    (s, h, surface)
}

#[test]
fn a_drop_wakes_the_column_where_it_lands_and_it_sleeps_again() {
    let (mut s, h, surface) = dropped_on_a_sleeping_column(200.0);
    let n = s.world.len();
    let mut woke = 0;
    for _ in 0..30 {
        s.world.step();
        woke = woke.max(n - s.world.sleepers());
    }
    assert!(woke > 20, "the drop woke only {woke} particles");
    assert!(s.world.sleepers() > 0, "the drop woke everything");
    // It lands on the sleepers, which hold it up: it does not sink into the pile.
    let y = s.world.position(h).unwrap().y;
    assert!(y <= surface + 2.0 * R, "the drop sank to {y} (surface {surface})");
    assert!(settle(&mut s.world, 2500).is_some(), "the column did not settle again");
    assert!(s.world.positions().iter().all(|&p| inside(&s, p)));
    assert_eq!(s.world.nonfinite_count(), 0);
}

#[test]
fn sleeping_is_deterministic_at_any_thread_count() {
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| {
            let (mut s, _, _) = dropped_on_a_sleeping_column(300.0);
            let mut sleepers = Vec::new();
            for _ in 0..200 {
                s.world.step();
                sleepers.push(s.world.sleepers());
            }
            (s.world.state_hash(), sleepers)
        })
    };
    let reference = run(1);
    assert!(reference.1.iter().any(|&k| k > 0) && reference.1.iter().any(|&k| k < 801));
    for threads in [2, 3] {
        assert_eq!(run(threads), reference, "sleeping differs on {threads} threads");
    }
}

#[test]
fn sleeping_off_keeps_every_particle_awake() {
    let mut s = scenes::column(40, 20);
    s.world.config_mut().sleep_after = 0;
    for _ in 0..1500 {
        s.world.step();
        assert_eq!(s.world.sleepers(), 0);
    }
}

/// The farthest distance (in diameters) from where a drop at `speed` px/s lands on a sleeping
/// column to a particle it wakes, over the 60 ticks after it is dropped; with how many woke.
fn wake_reach(speed: f32) -> (f32, usize) {
    let (mut s, h, surface) = dropped_on_a_sleeping_column(speed);
    let landing = Vec2::new(s.world.position(h).unwrap().x, surface);
    // Slots move between ticks (the spatial sort): follow each particle by its handle.
    let handles: Vec<_> = (0..s.world.len()).filter_map(|slot| s.world.handle_at(slot)).collect();
    let asleep = |w: &ParticleWorld| -> Vec<bool> {
        let now = w.asleep();
        handles.iter().map(|&k| now[w.slot(k).unwrap()]).collect()
    };
    let (mut before, mut far, mut woken) = (asleep(&s.world), 0.0f32, 0);
    for _ in 0..60 {
        s.world.step();
        let now = asleep(&s.world);
        for (k, (&was, &is)) in handles.iter().zip(before.iter().zip(&now)) {
            if was && !is {
                far = far.max(s.world.position(*k).unwrap().distance(landing));
                woken += 1;
            }
        }
        before = now;
    }
    (far / (2.0 * R), woken)
}

#[test]
fn a_drop_wakes_only_what_lies_within_a_few_diameters_of_where_it_lands() {
    for (speed, reach) in [(50.0, 5.0), (200.0, 7.0)] {
        let (far, woken) = wake_reach(speed);
        assert!(woken > 5, "a drop at {speed} px/s woke only {woken} particles");
        assert!(far <= reach, "a drop at {speed} px/s woke a particle {far} diameters away");
    }
}
