//! Dead reckoning: the chamfer sweep, but each pixel carries its nearest seed and stores the
//! Euclidean distance to it, signed (a transform to the walls and one to free space).
//!
//! Source: G. J. Grevera, "The 'dead reckoning' signed distance transform", Computer Vision
//! and Image Understanding 95 (2004); the seed talk lists it as "a little more accurate" than
//! the chamfer it used. For neighbour n of p with local step l (1 or sqrt 2): if
//! d(n) + l < d(p), then p takes n's seed and d(p) = |p - seed|. The stored distance is always
//! the true distance to an actual seed, so it never underestimates; it is wrong only where the
//! propagated seed is not the nearest one.

use std::f32::consts::SQRT_2;

use super::seeds::{Grid, HalfMask, Target, euclid, signed_from, sweep};
use super::signed::{NO_NEAR, SignedField};
use super::wallmap::WallMap;

/// The 3x3 half mask; the weight only tells edge (1) from corner (2) neighbours.
const HALF: HalfMask = &[(-1, -1, 2), (0, -1, 1), (1, -1, 2), (-1, 0, 1)];

/// Signed dead-reckoning field of `walls` with nearest points; clamped at width + height.
pub fn dead_reckoning(walls: &WallMap) -> SignedField {
    let grid = Grid::new(walls, 1);
    signed_from(walls, &grid, |target| unsigned(walls, &grid, target))
}

/// One unsigned dead-reckoning transform to the seeds of `target`, on the padded grid.
fn unsigned(walls: &WallMap, grid: &Grid, target: Target) -> (Vec<f32>, Vec<u32>) {
    let mut near = grid.seed_points(walls, target);
    let mut d: Vec<f32> = near.iter().map(|&s| if s == NO_NEAR { f32::INFINITY } else { 0.0 }).collect();
    sweep(grid, HALF, |p, n, kind| {
        let step = if kind == 1 { 1.0 } else { SQRT_2 };
        if d[n] + step < d[p] {
            near[p] = near[n];
            let (x, y) = grid.xy(p);
            d[p] = euclid(x, y, near[p]);
        }
    });
    (d, near)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::chamfer::{CHAMFER_3_4, chamfer};
    use crate::field::compare::compare;
    use crate::field::{UNCLAMPED, testmaps};

    #[test]
    fn dead_reckoning_never_underestimates_and_is_rarely_wrong() {
        for walls in
            [testmaps::cave(192, 128, 5), testmaps::synthetic(128, 128), testmaps::random_thin(64, 64, 2)]
        {
            let exact = SignedField::exact_clamped(&walls, UNCLAMPED);
            let s = compare(&dead_reckoning(&walls), &exact);
            assert!(s.max_rel_under > -1e-6, "underestimates: {s:?}");
            assert!(s.pct_wrong < 5.0, "{s:?}");
            assert!(s.max_abs_err_near_wall_px < 1.0, "{s:?}");
            // Better than the chamfer of the same 3x3 neighbourhood.
            let c = compare(&chamfer(&walls, &CHAMFER_3_4), &exact);
            assert!(s.mean_abs_err_px < c.mean_abs_err_px, "{s:?} vs {c:?}");
        }
    }

    #[test]
    fn dead_reckoning_distances_are_those_of_its_nearest_points() {
        let walls = testmaps::cave(80, 60, 1);
        let f = dead_reckoning(&walls);
        for y in 0..60 {
            for x in 0..80 {
                let Some((nx, ny)) = f.nearest_at(x, y) else { panic!("no seed at ({x}, {y})") };
                let e = (((nx - x as i32).pow(2) + (ny - y as i32).pow(2)) as f32).sqrt();
                assert!((f.distance_at(x, y).abs() + 0.5 - e).abs() < 1e-5, "({x}, {y})");
            }
        }
    }
}

#[cfg(test)]
mod hard_cases {
    use super::*;
    use crate::field::UNCLAMPED;
    use crate::field::compare::compare;

    /// Grevera's own observation: the 3x3 propagation can hand a pixel a seed that is not its
    /// nearest when two seeds compete across a diagonal. A lone wall pixel and a thin line make
    /// such competitions, far out in the open; measured: 16 % of pixels wrong, by at most 7 %
    /// (1.6 px at 25 px), 0.45 px within 8 px of a wall, never an underestimate.
    #[test]
    fn dead_reckoning_errors_on_competing_seeds_stay_within_8_percent() {
        let mut walls = WallMap::new(120, 120).unwrap_or_else(|e| panic!("{e}"));
        walls.set(30, 40, true);
        crate::field::testmaps::line(&mut walls, (60, 10), (110, 100), true);
        crate::field::testmaps::line(&mut walls, (10, 90), (70, 115), true);
        let exact = SignedField::exact_clamped(&walls, UNCLAMPED);
        let s = compare(&dead_reckoning(&walls), &exact);
        assert!(s.max_rel_under > -1e-6, "{s:?}");
        assert!(s.max_rel_over < 0.08 && s.max_abs_err_near_wall_px < 0.5, "{s:?}");
        assert!(s.pct_wrong > 1.0 && s.pct_wrong < 20.0, "{s:?}");
    }
}
