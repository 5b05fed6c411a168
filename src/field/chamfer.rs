//! Chamfer distance transforms with nearest points: the talk's city-block 3x3 mask, the 3-4
//! mask and the 5-7-11 mask, each signed (a transform to the walls and one to free space).
//!
//! Sources: the seed talk (Episode 3: "two passes (forward and back) ... forward pass looks at
//! upper and left neighbours ... we went with a 3x3 window", Manhattan distance); G. Borgefors,
//! "Distance transformations in digital images" (1986) for the 3-4 and 5-7-11 weights. The
//! pixel a minimum came from is carried along, so every chamfer field also has nearest points
//! (an actual seed, not necessarily the Euclidean-nearest one). Distances are the chamfer
//! values divided by the mask's scale. Known bounds against the Euclidean distance `e`:
//! city-block in [e, sqrt(2) e]; 3-4 in about [0.943 e, 1.054 e]; 5-7-11 within about 2 %.

use super::seeds::{Grid, HalfMask, Target, signed_from, sweep};
use super::signed::{NO_NEAR, SignedField};
use super::wallmap::WallMap;

/// A chamfer mask: half of its offsets with integer weights, and the weight of one pixel step.
#[derive(Clone, Copy, Debug)]
pub struct ChamferMask {
    pub name: &'static str,
    half: HalfMask,
    scale: u32,
}

/// The talk's 3x3 window with Manhattan distance: edge neighbours 1, corner neighbours 2.
pub const CITY_BLOCK: ChamferMask =
    ChamferMask { name: "city-block", half: &[(-1, -1, 2), (0, -1, 1), (1, -1, 2), (-1, 0, 1)], scale: 1 };

/// Borgefors' 3-4 mask (3x3).
pub const CHAMFER_3_4: ChamferMask =
    ChamferMask { name: "chamfer-3-4", half: &[(-1, -1, 4), (0, -1, 3), (1, -1, 4), (-1, 0, 3)], scale: 3 };

/// Borgefors' 5-7-11 mask (5x5: the 3x3 neighbours plus the knight moves).
pub const CHAMFER_5_7_11: ChamferMask = ChamferMask {
    name: "chamfer-5-7-11",
    half: &[
        (-1, -2, 11),
        (1, -2, 11),
        (-2, -1, 11),
        (-1, -1, 7),
        (0, -1, 5),
        (1, -1, 7),
        (2, -1, 11),
        (-1, 0, 5),
    ],
    scale: 5,
};

/// Chamfer value of "no seed reached yet" (adding a weight cannot overflow).
const INF: u32 = u32::MAX / 2;

/// Signed chamfer field of `walls` with `mask`, with nearest points; clamped at width + height.
pub fn chamfer(walls: &WallMap, mask: &ChamferMask) -> SignedField {
    // Two rings of padding: the 5x5 mask reads two pixels beyond the map.
    let grid = Grid::new(walls, 2);
    signed_from(walls, &grid, |target| unsigned(walls, &grid, mask, target))
}

/// One unsigned chamfer transform to the seeds of `target`, on the padded grid.
fn unsigned(walls: &WallMap, grid: &Grid, mask: &ChamferMask, target: Target) -> (Vec<f32>, Vec<u32>) {
    let mut near = grid.seed_points(walls, target);
    let mut d: Vec<u32> = near.iter().map(|&s| if s == NO_NEAR { INF } else { 0 }).collect();
    sweep(grid, mask.half, |p, n, wt| {
        let c = d[n] + wt;
        if c < d[p] {
            d[p] = c;
            near[p] = near[n];
        }
    });
    let scale = mask.scale as f32;
    let dist = d.iter().map(|&v| if v >= INF { f32::INFINITY } else { v as f32 / scale }).collect();
    (dist, near)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::compare::compare;
    use crate::field::{UNCLAMPED, testmaps};

    fn maps() -> Vec<WallMap> {
        vec![testmaps::cave(160, 128, 3), testmaps::random_thin(64, 64, 1), testmaps::synthetic(128, 96)]
    }

    #[test]
    fn city_block_never_underestimates_and_overestimates_by_at_most_sqrt2() {
        for walls in maps() {
            let exact = SignedField::exact_clamped(&walls, UNCLAMPED);
            let s = compare(&chamfer(&walls, &CITY_BLOCK), &exact);
            assert!(s.max_rel_under > -1e-6, "underestimates: {s:?}");
            assert!(s.max_rel_over <= std::f64::consts::SQRT_2 - 1.0 + 1e-6, "{s:?}");
            // It is a real approximation: diagonals are off by tens of percent.
            assert!(s.max_rel_over > 0.2 && s.pct_wrong > 20.0, "{s:?}");
        }
    }

    #[test]
    fn chamfer_3_4_stays_within_6_percent_and_5_7_11_within_2_percent() {
        for walls in maps() {
            let exact = SignedField::exact_clamped(&walls, UNCLAMPED);
            let s34 = compare(&chamfer(&walls, &CHAMFER_3_4), &exact);
            assert!(s34.max_rel_over <= 0.06 && s34.max_rel_under >= -0.06, "3-4: {s34:?}");
            let s5 = compare(&chamfer(&walls, &CHAMFER_5_7_11), &exact);
            assert!(s5.max_rel_over <= 0.02 && s5.max_rel_under >= -0.02, "5-7-11: {s5:?}");
            // Bigger masks are better near walls, where push-out reads the field.
            assert!(s5.max_abs_err_near_wall_px <= s34.max_abs_err_near_wall_px, "{s5:?} vs {s34:?}");
        }
    }

    #[test]
    fn chamfer_nearest_points_are_real_seeds_of_the_other_kind() {
        let walls = testmaps::cave(96, 64, 8);
        let f = chamfer(&walls, &CHAMFER_5_7_11);
        for y in 0..walls.height() {
            for x in 0..walls.width() {
                let Some((nx, ny)) = f.nearest_at(x, y) else { panic!("({x}, {y}) has no seed") };
                assert_ne!(walls.is_wall_i(nx, ny), walls.is_wall(x, y), "({x}, {y}) -> ({nx}, {ny})");
            }
        }
    }
}
