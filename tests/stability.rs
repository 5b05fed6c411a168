//! Hard cases of the particle step (NUMERICS.md): each asserts the numbers that would fail if
//! the feature broke. Scenes come from `magmaflow::sim::scenes` (defined once).

use glam::Vec2;
use magmaflow::sim::scenes::{self, R, Scene, mat};
use magmaflow::sim::{MaterialId, ParticleWorld, Phase, SimConfig};

fn inside(s: &Scene, p: Vec2) -> bool {
    let r = s.interior;
    p.x >= r.x0 as f32 && p.x <= r.x1 as f32 && p.y >= r.y0 as f32 && p.y <= r.y1 as f32
}

fn count(w: &ParticleWorld, m: MaterialId) -> usize {
    w.material_ids().iter().filter(|&&x| x == m).count()
}

/// Free fall from `x0` with `v0` over the tick lengths `ticks`: relative position error.
fn free_fall_error(ticks: &[f32]) -> f64 {
    let mut s = scenes::empty("free_fall", 200, 400, SimConfig::serial(), 1);
    let (x0, v0) = (Vec2::new(60.0, 20.0), Vec2::new(0.0, -30.0));
    let h = s.world.spawn(mat("water"), x0, v0).unwrap();
    for &dt in ticks {
        s.world.step_dt(dt);
    }
    let t: f64 = ticks.iter().map(|&d| d as f64).sum();
    let g = s.world.config().gravity.as_dvec2();
    let exact = x0.as_dvec2() + v0.as_dvec2() * t + g * (0.5 * t * t);
    let got = s.world.position(h).unwrap().as_dvec2();
    (got - exact).length() / exact.length()
}

#[test]
fn free_fall_for_one_second_matches_the_exact_parabola() {
    let err = free_fall_error(&[1.0 / 60.0; 60]);
    assert!(err <= 1e-6, "relative position error {err:e} after 1 s at 60 Hz");
}

#[test]
fn varying_time_steps_reproduce_constant_acceleration() {
    // Tick lengths 0.5..1.5 x 1/60 s for 0.6 s (fast enough to stay below the speed clamp).
    let ticks: Vec<f32> = (0..40).map(|k| [1.0, 0.5, 1.5, 0.75, 1.25, 0.6][k % 6] / 60.0).collect();
    let err = free_fall_error(&ticks);
    assert!(err <= 1e-6, "relative position error {err:e} with varying steps");
}

#[test]
fn a_velocity_given_after_the_substeps_change_is_kept() {
    // Stored displacements are per the last substep, so a spawn between a change of substeps
    // and the next step must be measured in that substep's length too.
    for substeps in [2, 4, 8] {
        let mut s = scenes::empty("throw", 400, 300, SimConfig::serial(), 1);
        let c = s.world.config_mut();
        (c.substeps, c.gravity) = (substeps, Vec2::ZERO);
        let h = s.world.spawn(mat("water"), Vec2::new(40.0, 150.0), Vec2::new(60.0, 0.0)).unwrap();
        for _ in 0..60 {
            s.world.step();
        }
        let x = s.world.position(h).unwrap().x;
        assert!((x - 100.0).abs() < 1e-3, "{substeps} substeps: at x = {x} after 1 s at 60 px/s from 40");
    }
}

/// Mean bias of the particles whose height rank falls in [lo, hi) of the column (0 = top).
fn band_bias(w: &ParticleWorld, lo: f32, hi: f32) -> f32 {
    let mut ys: Vec<(f32, f32)> = w.positions().iter().zip(w.biases()).map(|(p, b)| (p.y, *b)).collect();
    ys.sort_by(|a, b| a.0.total_cmp(&b.0));
    let n = ys.len() as f32;
    let band = &ys[(lo * n) as usize..(hi * n) as usize];
    band.iter().map(|x| x.1).sum::<f32>() / band.len() as f32
}

/// The 100-layer column of `width` settled 3000 ticks: the hard case's assertions.
fn column_holds_still(width: usize) {
    let mut s = scenes::column(100, width);
    // The solver itself holds the column: sleeping (which would freeze it once still, and is
    // tested in tests/sleep.rs) is off here.
    s.world.config_mut().sleep_after = 0;
    let top = |w: &ParticleWorld| w.positions().iter().map(|p| p.y).fold(f32::INFINITY, f32::min);
    // Judged over windows of ticks, not at single ticks: a settling column still slips now
    // and then (a short rise of the rms speed), and a single-tick reading says more about the
    // phase of that cycle than about the column.
    let mut rms = Vec::with_capacity(3000);
    let mut top_mid = 0.0;
    for t in 1..=3000 {
        s.world.step();
        rms.push(s.world.rms_speed());
        if t == 2500 {
            top_mid = top(&s.world);
        }
    }
    let mean = |ticks: std::ops::Range<usize>| rms[ticks.clone()].iter().sum::<f64>() / ticks.len() as f64;
    let min_d = s.world.min_pair_distance();
    // At rest at the end: the mean over the last 100 ticks.
    let at_rest = mean(2900..3000);
    assert!(at_rest <= 1e-3, "{width} wide: rms speed {at_rest:e} diameters/tick over the last 100 ticks");
    // Not growing: the last 500 ticks at most 1.5x the 500 before (floor 2e-4, a fifth of
    // the limit, where the settled column's residual motion fluctuates).
    let (earlier, later) = (mean(2000..2500), mean(2500..3000));
    assert!(
        later <= earlier.max(2e-4) * 1.5,
        "{width} wide: rms growing: {earlier:e} over ticks 2000-2500 -> {later:e} over 2500-3000"
    );
    assert!(min_d >= 0.4, "{width} wide: minimum pair distance {min_d} diameters");
    // The bias (rate 0.12/s) is still converging; growth over the last 500 ticks stays
    // under a tenth of a diameter.
    assert!(top(&s.world) >= top_mid - 0.4, "{width} wide: column grew: top {top_mid} -> {}", top(&s.world));
    let (upper, middle, lower) =
        (band_bias(&s.world, 0.0, 0.25), band_bias(&s.world, 0.375, 0.625), band_bias(&s.world, 0.75, 1.0));
    assert!(
        upper < middle && middle < lower && lower > 0.05,
        "{width} wide: bias (pressure) by depth: {upper} {middle} {lower}"
    );
    assert_eq!(s.world.nonfinite_count(), 0);
}

#[test]
fn column_of_100_layers_holds_still() {
    column_holds_still(20);
}

/// The same column one and two particles narrower and wider: whether a column comes to rest
/// by tick 3000 must not hinge on one sequence of roundings (before the bias dead band and the
/// lower pair damping, the 20-wide column passed while 18, 19 and 22 kept slipping).
#[test]
fn columns_of_neighbouring_widths_hold_still_too() {
    for width in [18, 19, 21, 22] {
        column_holds_still(width);
    }
}

#[test]
fn dense_spawn_and_coincident_pairs_stay_finite_and_boxed() {
    let mut s = scenes::dense_spawn(1600);
    assert_eq!(s.world.len(), 1600);
    let clamp = s.world.config().max_step * R * (1.0 + 1e-5);
    for _ in 0..300 {
        s.world.step();
        assert_eq!(s.world.nonfinite_count(), 0);
        let fastest = s.world.max_step_length();
        assert!(fastest <= clamp, "step {fastest} px above the clamp {clamp}");
        assert!(s.world.positions().iter().all(|&p| inside(&s, p)), "a particle left the box");
    }
}

#[test]
fn nothing_tunnels_through_one_pixel_walls_at_any_speed() {
    let water = mat("water");
    let mut fired = 0;
    let mut tunnelled = 0;
    for (k, speed) in (0..24).map(|k| (k, 20.0 * 1.25f32.powi(k))) {
        let mut s = scenes::thin_walls();
        // Horizontal shots at the wall x = 200 (from the right half's far side too), and
        // downward shots at the thin floor y = 60, at several starting phases.
        let mut shots = Vec::new();
        for i in 0..8 {
            let phase = i as f32 * 0.37 + k as f32 * 0.11;
            shots.push((Vec2::new(170.0 + phase, 20.0 + 10.0 * i as f32), Vec2::new(speed, 0.0), 0));
            shots.push((Vec2::new(230.0 - phase, 20.0 + 10.0 * i as f32), Vec2::new(-speed, 0.0), 1));
            shots.push((Vec2::new(20.0 + 20.0 * i as f32, 30.0 + phase), Vec2::new(0.3 * speed, speed), 2));
        }
        let handles: Vec<_> =
            shots.iter().map(|(p, v, side)| (s.world.spawn(water, *p, *v).unwrap(), *side)).collect();
        for _ in 0..40 {
            s.world.step();
            for &(h, side) in &handles {
                let p = s.world.position(h).unwrap();
                let crossed = match side {
                    0 => p.x > 200.5,
                    1 => p.x < 200.5,
                    _ => p.y > 60.5 && p.x < 200.0,
                };
                tunnelled += crossed as usize;
            }
        }
        fired += handles.len();
    }
    assert!(fired > 500);
    assert_eq!(tunnelled, 0, "particle-ticks on the wrong side of a 1-px wall");
}

#[test]
fn v_corner_and_slot_settle_without_jitter_or_ejection() {
    let mut s = scenes::v_corner_and_slot();
    let n = s.world.len();
    let highest_start = s.world.positions().iter().map(|p| p.y).fold(f32::INFINITY, f32::min);
    let (mut worst, mut settled) = (0.0f64, s.world.snapshot());
    for t in 0..900 {
        let before = s.world.snapshot();
        s.world.step();
        assert!(
            s.world.positions().iter().all(|&p| inside(&s, p) && p.y >= highest_start - 1.0),
            "ejected at tick {t}"
        );
        if t == 799 {
            settled = s.world.snapshot();
        }
        if t >= 800 {
            worst = worst.max(s.world.rms_motion_since(&before, 1));
        }
    }
    assert_eq!(s.world.len(), n);
    // Motion actually made per tick (a particle pressed into a wall keeps a stored velocity
    // that the push-out cancels every substep; what jitters on screen is the position).
    assert!(worst <= 2e-3, "jitter: positions move {worst:e} diameters/tick (rms) over the last 100 ticks");
    let wander = s.world.rms_motion_since(&settled, 100) * 100.0;
    assert!(wander <= 0.05, "positions wandered {wander} diameters (rms) over the last 100 ticks");
    let pen = s.world.max_wall_penetration();
    assert!(pen <= 0.05, "penetration into walls {pen} px");
    assert_eq!(s.world.nonfinite_count(), 0);
}

#[test]
fn heat_is_conserved_and_makes_no_new_extremes() {
    let mut s = scenes::heat_block();
    let q0 = s.world.total_heat();
    let (lo0, hi0) = s.world.temperature_range();
    for _ in 0..2000 {
        s.world.step();
        let (lo, hi) = s.world.temperature_range();
        assert!(lo >= lo0 - 1e-3 && hi <= hi0 + 1e-3, "new extreme: {lo}..{hi} outside {lo0}..{hi0}");
    }
    let drift = (s.world.total_heat() - q0).abs() / q0.abs();
    assert!(drift <= 1e-5, "relative heat drift {drift:e}");
    let (lo, hi) = s.world.temperature_range();
    assert!(lo > lo0 + 1.0 && hi < hi0 - 1.0, "heat did not flow: {lo}..{hi}");
}

#[test]
fn block_at_melting_point_melts_q_over_l_within_one_particle() {
    let mut s = scenes::melt_block();
    let (ice, water) = (mat("ice"), mat("water"));
    let table = s.world.table().clone();
    let (m, latent) = (table.get(ice).mass, table.get(ice).melt.unwrap().latent);
    let q = 10.5 * m * latent;
    let absorbed = s.world.heat_disc(Vec2::new(60.0, 60.0), 40.0, q);
    assert!((absorbed - q).abs() < 1e-3);
    for _ in 0..5 {
        s.world.step();
    }
    let melted = count(&s.world, water) as f32 * m;
    assert!((melted - q / latent).abs() <= m, "melted {melted}, expected {} within one particle", q / latent);
}

/// x of the water front (the rightmost particle).
fn front(w: &ParticleWorld) -> f32 {
    w.positions().iter().map(|p| p.x).fold(f32::NEG_INFINITY, f32::max)
}

#[test]
fn dam_break_front_is_subcritical_and_energy_does_not_grow() {
    let mut s = scenes::dam_break(2000);
    let g = s.world.config().gravity.y;
    let ys: Vec<f32> = s.world.positions().iter().map(|p| p.y).collect();
    let floor = s.interior.y1 as f32 - R;
    let height = floor - ys.iter().cloned().fold(f32::INFINITY, f32::min) + 2.0 * R;
    let limit = 2.0 * (g * height).sqrt();
    let e_ref: f64 = ys.iter().map(|&y| (g * (floor - y)) as f64).sum();
    let e0 = s.world.mechanical_energy();
    let mut last = front(&s.world);
    let (mut fastest, mut gain) = (0.0f32, 0.0f64);
    for t in 1..=120 {
        s.world.step();
        gain = gain.max(s.world.mechanical_energy() - e0);
        if t % 6 == 0 {
            let f = front(&s.world);
            fastest = fastest.max((f - last) / (6.0 / 60.0));
            last = f;
        }
    }
    assert!(fastest < limit, "front {fastest} px/s, shallow-water limit 2 sqrt(gH) = {limit}");
    assert!(fastest > 0.25 * limit, "front hardly moved: {fastest} px/s");
    assert!(gain <= 0.01 * e_ref, "energy gain {gain} (reference {e_ref})");
}

#[test]
fn mirrored_dam_break_stays_symmetric() {
    // Four mirrored setups, checked every 30 ticks for 360 ticks. Rounding differs between the
    // sides (x and its mirror round differently), and the splash amplifies it (chaos), so each
    // run may wander a little; a systematic bias (like the sideways drift f32 contact sums in
    // a fixed scan order once gave) shows as the same sign in every run.
    let mut last_offsets = Vec::new();
    for (cols, rows) in [(12, 40), (10, 40), (14, 36), (12, 30)] {
        let mut s = scenes::dam_break_mirror(cols, rows);
        let centre = (s.interior.x0 + s.interior.x1) as f32 * 0.5;
        let width = (s.interior.x1 - s.interior.x0) as f32;
        let mut offset = 0.0;
        for t in 1..=360 {
            s.world.step();
            if t % 30 != 0 {
                continue;
            }
            let n = s.world.len() as f32;
            let com = s.world.positions().iter().map(|p| p.x).sum::<f32>() / n;
            let left = s.world.positions().iter().filter(|p| p.x < centre).count() as f32;
            offset = (com - centre) / width;
            assert!(offset.abs() <= 0.01, "{cols}x{rows}, tick {t}: centre of mass {com} vs {centre}");
            assert!((left / n - 0.5).abs() <= 0.02, "{cols}x{rows}, tick {t}: left share {}", left / n);
        }
        last_offsets.push(offset);
    }
    let mean = last_offsets.iter().sum::<f32>() / last_offsets.len() as f32;
    assert!(mean.abs() <= 0.004, "systematic drift: mean offset {mean} of the width ({last_offsets:?})");
}

fn mixing_hash(threads: usize, ticks: usize) -> (u64, usize) {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    pool.install(|| {
        let mut s = scenes::mixing(20_000);
        for _ in 0..ticks {
            s.world.step();
        }
        assert_eq!(s.world.nonfinite_count(), 0);
        (s.world.state_hash(), s.world.len())
    })
}

#[test]
fn mixed_materials_hash_the_same_on_1_2_3_and_8_threads() {
    // 20,000 particles of every material for 2,000 ticks on four pool sizes: the slowest test
    // (about 2.5 minutes in the dev profile on a 2-core machine), and the one that proves the
    // gather-only design.
    let ticks = 2000;
    let (reference, n) = mixing_hash(1, ticks);
    assert!(n > 10_000);
    for threads in [2, 3, 8] {
        assert_eq!(mixing_hash(threads, ticks).0, reference, "hash differs on {threads} threads");
    }
}

#[test]
fn every_shipped_phase_is_present_in_the_mixing_scene() {
    let s = scenes::mixing(4000);
    let phases = s.world.phases();
    for ph in [Phase::Solid, Phase::Liquid, Phase::Gas, Phase::Interactor] {
        assert!(s.world.material_ids().iter().any(|m| phases[m.index()] == ph), "{ph:?} missing");
    }
    assert!(s.world.count_by_material().iter().all(|&c| c > 0), "every material present");
}

/// A particle whose temperature stops being finite (set from outside), where two blocks at 20
/// and 80 degrees meet and heat flows, is removed and counted at the end of the next tick;
/// nothing of it reaches a neighbour.
#[test]
fn a_non_finite_particle_is_removed_and_counted_without_spreading() {
    let mut s = scenes::heat_block();
    for _ in 0..30 {
        s.world.step();
    }
    let n = s.world.len();
    // The water particle nearest the middle of the boundary between the blocks.
    let at = Vec2::new(s.interior.x0 as f32 + R + 23.0 * 4.0, s.interior.y1 as f32 - 30.0);
    let water = mat("water");
    let slot = (0..n)
        .filter(|&i| s.world.material_ids()[i] == water)
        .min_by(|&a, &b| s.world.positions()[a].distance(at).total_cmp(&s.world.positions()[b].distance(at)))
        .expect("water in the scene");
    let h = s.world.handle_at(slot).expect("a live slot");
    assert!(s.world.set_temperature(h, f32::NAN));
    assert_eq!(s.world.nonfinite_count(), 2, "one particle poisoned: its enthalpy and temperature");
    for _ in 0..60 {
        s.world.step();
        assert_eq!(
            s.world.nonfinite_count(),
            0,
            "tick {}: a non-finite value spread or stayed",
            s.world.tick()
        );
    }
    assert_eq!(s.world.removed_nonfinite(), 1);
    assert_eq!(s.world.len(), n - 1);
    let (lo, hi) = s.world.temperature_range();
    assert!(lo.is_finite() && hi.is_finite() && hi <= 80.0 + 1e-3, "temperatures {lo}..{hi}");
}
