//! Jump flooding (JFA) and JFA+1 on the CPU, signed: both floods (nearest wall seed, nearest
//! free seed) run together in one state per pixel. The wgpu version (`jfa_gpu.rs`, `jfa.wgsl`)
//! runs the very same passes, and its test checks the two agree bit for bit.
//!
//! Source: G. Rong, T.-S. Tan, "Jump flooding in GPU with applications to Voronoi diagram and
//! distance transform" (I3D 2006); the seed talk used it on the PC ("log2(n) passes", 8 passes
//! for 256x256). A pass with step k looks at the 9 pixels p + k (dx, dy), dx, dy in {-1, 0, 1},
//! and keeps the nearest seed seen; k halves from n/2 to 1. JFA+1 adds one more pass with
//! k = 1, which repairs most of JFA's few errors.
//!
//! Ties go to the smaller packed seed, so the result does not depend on the order in which the
//! 9 neighbours are read (or on threads, or on the GPU's scheduling). The grid has a one-pixel
//! ring: the virtual wall frame. Each pass is a gather (every pixel writes only itself), split
//! over rows with rayon.

use rayon::prelude::*;

use super::seeds::{Grid, Target, assemble, euclid};
use super::signed::{NO_NEAR, SignedField};
use super::wallmap::WallMap;

/// Nearest seed per padded pixel: [to walls, to free space], packed ([`NO_NEAR`] for none).
pub type JfaState = Vec<[u32; 2]>;

/// The padded grid of the flood (one ring: the virtual frame).
pub(crate) fn grid(walls: &WallMap) -> Grid {
    Grid::new(walls, 1)
}

/// Initial state: every seed knows itself.
pub(crate) fn initial_state(walls: &WallMap, grid: &Grid) -> JfaState {
    let to_walls = grid.seed_points(walls, Target::Walls);
    let to_free = grid.seed_points(walls, Target::Free);
    to_walls.into_iter().zip(to_free).map(|(w, f)| [w, f]).collect()
}

/// Step lengths: n/2, n/4, ..., 1 with n the map's larger side rounded up to a power of two
/// (8 passes for 256 x 256, as in the talk), and one more 1 for JFA+1.
pub fn steps(walls: &WallMap, plus_one: bool) -> Vec<u32> {
    let n = walls.width().max(walls.height()).next_power_of_two();
    let mut out: Vec<u32> =
        std::iter::successors(Some((n / 2).max(1)), |&k| (k > 1).then_some(k / 2)).collect();
    if plus_one {
        out.push(1);
    }
    out
}

/// Whether seed `cand` at squared distance `d2` beats the best so far (ties: smaller seed).
#[inline]
fn better(d2: u32, cand: u32, best_d2: u32, best: u32) -> bool {
    d2 < best_d2 || (d2 == best_d2 && cand < best)
}

/// One pass with step `k` from `src` into `dst` (padded grids of the same size).
pub(crate) fn pass(grid: &Grid, src: &[[u32; 2]], dst: &mut [[u32; 2]], k: u32) {
    let (pw, ph, k) = (grid.pw as i32, grid.ph as i32, k as i32);
    dst.par_chunks_mut(grid.pw).enumerate().for_each(|(py, row)| {
        let py = py as i32;
        for (px, out) in row.iter_mut().enumerate() {
            let px = px as i32;
            let mut best = [NO_NEAR; 2];
            let mut best_d2 = [u32::MAX; 2];
            for dy in -1..=1 {
                let qy = py + dy * k;
                if qy < 0 || qy >= ph {
                    continue;
                }
                for dx in -1..=1 {
                    let qx = px + dx * k;
                    if qx < 0 || qx >= pw {
                        continue;
                    }
                    let seeds = src[(qy * pw + qx) as usize];
                    for t in 0..2 {
                        let cand = seeds[t];
                        if cand == NO_NEAR {
                            continue;
                        }
                        // Packed points are (x + 1, y + 1): exactly padded coordinates.
                        let (cx, cy) = ((cand & 0xFFFF) as i32, (cand >> 16) as i32);
                        let d2 = ((cx - px) * (cx - px) + (cy - py) * (cy - py)) as u32;
                        if better(d2, cand, best_d2[t], best[t]) {
                            best_d2[t] = d2;
                            best[t] = cand;
                        }
                    }
                }
            }
            *out = best;
        }
    });
}

/// Runs all passes on the CPU and returns the final state.
pub fn flood(walls: &WallMap, plus_one: bool) -> JfaState {
    let g = grid(walls);
    let mut a = initial_state(walls, &g);
    let mut b = a.clone();
    for k in steps(walls, plus_one) {
        pass(&g, &a, &mut b, k);
        std::mem::swap(&mut a, &mut b);
    }
    a
}

/// The signed field of a final flood state (from the CPU or the GPU).
pub fn field_from_state(walls: &WallMap, state: &[[u32; 2]]) -> SignedField {
    let g = grid(walls);
    let w = g.w;
    assemble(walls, |i, wall| {
        let (x, y) = ((i % w) as i32, (i / w) as i32);
        let n = state[g.idx(x, y)][if wall { 1 } else { 0 }];
        if n == NO_NEAR { (f32::INFINITY, NO_NEAR) } else { (euclid(x, y, n), n) }
    })
}

/// Signed JFA (or JFA+1) field of `walls` on the CPU; clamped at width + height.
pub fn jfa(walls: &WallMap, plus_one: bool) -> SignedField {
    field_from_state(walls, &flood(walls, plus_one))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::compare::compare;
    use crate::field::{UNCLAMPED, testmaps};

    #[test]
    fn step_schedule_halves_down_to_one_and_plus_one_repeats_it() {
        let w = |s| WallMap::new(s, s).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(steps(&w(256), false), vec![128, 64, 32, 16, 8, 4, 2, 1]);
        assert_eq!(steps(&w(300), true), vec![256, 128, 64, 32, 16, 8, 4, 2, 1, 1]);
        assert_eq!(steps(&w(1), false), vec![1]);
    }

    #[test]
    fn jfa_error_rates_are_small_and_jfa_plus_one_is_no_worse() {
        for walls in
            [testmaps::cave(256, 192, 2), testmaps::synthetic(256, 256), testmaps::random_thin(64, 64, 3)]
        {
            let exact = SignedField::exact_clamped(&walls, UNCLAMPED);
            let j = compare(&jfa(&walls, false), &exact);
            let j1 = compare(&jfa(&walls, true), &exact);
            assert!(j.pct_wrong < 0.5, "JFA: {j:?}");
            assert!(
                j1.pct_wrong <= j.pct_wrong && j1.mean_abs_err_px <= j.mean_abs_err_px,
                "{j1:?} vs {j:?}"
            );
            // Distances are to real seeds: never below the exact ones.
            assert!(j.max_rel_under > -1e-6 && j1.max_rel_under > -1e-6, "{j:?}");
        }
    }

    #[test]
    fn jfa_is_identical_at_one_two_and_three_threads() {
        let walls = testmaps::cave(200, 150, 6);
        let run = |t: usize| {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(t).build();
            pool.unwrap_or_else(|e| panic!("pool: {e}")).install(|| flood(&walls, true))
        };
        let one = run(1);
        assert_eq!(one, run(2));
        assert_eq!(one, run(3));
    }
}
