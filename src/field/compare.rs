//! Measuring a distance field against the exact one: the error columns of the benchmark and the
//! bounds the tests assert, computed once here for every method. Also the brute-force reference
//! (every pixel against every pixel of the other kind) that the exact transform is tested with.
//!
//! Distances are compared as Euclidean distances between pixel centres, `e = |signed| + 0.5`,
//! so the +-0.5 boundary offset does not distort relative errors near walls.

use glam::Vec2;

use super::signed::SignedField;

/// Pixels whose exact distance is at most this are "near a wall" (the push-out region).
pub const NEAR_WALL_PX: f32 = 8.0;
/// A pixel counts as wrong when its distance differs from the exact one by more than this.
pub const WRONG_EPS_PX: f32 = 1e-4;

/// Error of one field against the exact field of the same map.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ErrorStats {
    /// Share of pixels whose distance is wrong, in percent.
    pub pct_wrong: f64,
    pub max_abs_err_px: f64,
    /// Largest error among pixels within [`NEAR_WALL_PX`] of the other kind.
    pub max_abs_err_near_wall_px: f64,
    pub mean_abs_err_px: f64,
    /// Largest `e_approx / e_exact - 1` (overestimate) and smallest (underestimate, <= 0).
    pub max_rel_over: f64,
    pub max_rel_under: f64,
    /// Push-out direction error at free pixel centres within [`NEAR_WALL_PX`] of a wall, in
    /// degrees: 0 where the method finds a surface point as near as the exact one (an equally
    /// valid direction on the medial axis), else the angle between the two normals.
    pub dir_err_mean_deg: f64,
    pub dir_err_p95_deg: f64,
}

/// Compares `approx` with `exact` (both for the same map; `exact` should be unclamped, i.e.
/// built with `UNCLAMPED`, so distances far from walls are compared too).
pub fn compare(approx: &SignedField, exact: &SignedField) -> ErrorStats {
    debug_assert_eq!((approx.width, approx.height), (exact.width, exact.height), "fields of different maps");
    let mut stats = ErrorStats::default();
    let (mut wrong, mut sum) = (0usize, 0.0f64);
    for (&a, &e) in approx.dist.iter().zip(&exact.dist) {
        let (ea, ee) = (a.abs() + 0.5, e.abs() + 0.5);
        let err = pixel_error(a, e) as f64;
        wrong += (err > WRONG_EPS_PX as f64) as usize;
        sum += err;
        stats.max_abs_err_px = stats.max_abs_err_px.max(err);
        if ee <= NEAR_WALL_PX {
            stats.max_abs_err_near_wall_px = stats.max_abs_err_near_wall_px.max(err);
        }
        let rel = ea as f64 / ee as f64 - 1.0;
        stats.max_rel_over = stats.max_rel_over.max(rel);
        stats.max_rel_under = stats.max_rel_under.min(rel);
    }
    let n = exact.dist.len().max(1) as f64;
    stats.pct_wrong = 100.0 * wrong as f64 / n;
    stats.mean_abs_err_px = sum / n;
    let mut angles = direction_errors(approx, exact);
    if !angles.is_empty() {
        angles.sort_by(f64::total_cmp);
        stats.dir_err_mean_deg = angles.iter().sum::<f64>() / angles.len() as f64;
        let k = ((angles.len() as f64 * 0.95).ceil() as usize).clamp(1, angles.len()) - 1;
        stats.dir_err_p95_deg = angles[k];
    }
    stats
}

/// One pixel's distance error (px) against the exact signed distance `e`.
fn pixel_error(a: f32, e: f32) -> f32 {
    ((a.abs() + 0.5) - (e.abs() + 0.5)).abs()
}

/// Each pixel's distance error against the exact field, row-major; NaN inside walls (where
/// the exact distance is positive): the error map a chart draws.
pub fn error_map(approx: &SignedField, exact: &SignedField) -> Vec<f32> {
    let err = |(&a, &e): (&f32, &f32)| if e > 0.0 { f32::NAN } else { pixel_error(a, e) };
    approx.dist.iter().zip(&exact.dist).map(err).collect()
}

/// Per free pixel near a wall: the push-out direction error in degrees (see [`ErrorStats`]).
fn direction_errors(approx: &SignedField, exact: &SignedField) -> Vec<f64> {
    let mut out = Vec::new();
    for y in 0..exact.height {
        for x in 0..exact.width {
            let e = exact.dist[(y * exact.width + x) as usize];
            if e > 0.0 || e.abs() + 0.5 > NEAR_WALL_PX {
                continue;
            }
            let p = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
            let Some(se) = exact.nearest_surface(p) else {
                continue;
            };
            let err = match approx.candidate_surface(p) {
                None => 180.0,
                Some(sa) if (sa.distance - se.distance).abs() <= WRONG_EPS_PX => 0.0,
                Some(sa) => {
                    libm::atan2(sa.normal.perp_dot(se.normal) as f64, sa.normal.dot(se.normal) as f64)
                        .abs()
                        .to_degrees()
                }
            };
            out.push(err);
        }
    }
    out
}

/// Pixels of the other kind than a `wall`/free pixel, in (x, y) lexicographic order, with the
/// virtual frame (x or y = -1 / width / height) among the walls.
#[cfg(test)]
fn targets(walls: &super::WallMap, wall_targets: bool) -> Vec<(i32, i32)> {
    let (w, h) = (walls.width() as i32, walls.height() as i32);
    let mut out = Vec::new();
    for x in -1..=w {
        for y in -1..=h {
            let frame = x < 0 || y < 0 || x == w || y == h;
            if (frame && wall_targets) || (!frame && walls.is_wall_i(x, y) == wall_targets) {
                out.push((x, y));
            }
        }
    }
    out
}

/// Brute force: per pixel, the squared centre distance to the nearest pixel of the other kind
/// and the smallest such pixel in (x, y) order; `u32::MAX` and (0, 0) when there is none.
#[cfg(test)]
pub(crate) fn brute_force(walls: &super::WallMap) -> Vec<(u32, (i32, i32))> {
    let (wall_t, free_t) = (targets(walls, true), targets(walls, false));
    let mut out = Vec::new();
    for y in 0..walls.height() as i32 {
        for x in 0..walls.width() as i32 {
            let list = if walls.is_wall_i(x, y) { &free_t } else { &wall_t };
            let mut best = (u32::MAX, (0, 0));
            for &(qx, qy) in list {
                let e2 = ((qx - x) * (qx - x) + (qy - y) * (qy - y)) as u32;
                if e2 < best.0 {
                    best = (e2, (qx, qy));
                }
            }
            out.push(best);
        }
    }
    out
}

/// Brute force closest point to `p` on the union of the other kind's pixel squares (outside
/// the map counts as wall), and its distance.
#[cfg(test)]
pub(crate) fn brute_surface(walls: &super::WallMap, p: Vec2) -> Option<(Vec2, f32)> {
    let inside = walls.is_wall_i(p.x.floor() as i32, p.y.floor() as i32);
    let mut best: Option<(Vec2, f32)> = None;
    for (qx, qy) in targets(walls, !inside) {
        let lo = Vec2::new(qx as f32, qy as f32);
        let z = p.clamp(lo, lo + Vec2::ONE);
        let d = (p - z).length();
        if best.is_none_or(|(_, b)| d < b) {
            best = Some((z, d));
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::{UNCLAMPED, testmaps};

    #[test]
    fn exact_against_itself_has_zero_error_and_a_shifted_field_does_not() {
        let walls = testmaps::cave(96, 80, 2);
        let exact = SignedField::exact_clamped(&walls, UNCLAMPED);
        let s = compare(&exact, &exact);
        assert_eq!((s.pct_wrong, s.max_abs_err_px, s.dir_err_p95_deg), (0.0, 0.0, 0.0));
        let mut off = exact.clone();
        off.dist.iter_mut().for_each(|d| *d *= 1.1);
        let s = compare(&off, &exact);
        assert!(s.pct_wrong > 50.0 && s.max_rel_over > 0.05 && s.max_rel_under == 0.0, "{s:?}");
    }
}
