//! Push-out from walls with the exact direction, from the per-pixel nearest-point map.
//!
//! The talk (seed, Episode 3) moves a colliding character along the gradient of 4 distance
//! samples; that gradient vanishes on the medial axis (1-px gaps, the bisector of a V corner)
//! and points wrong in concave corners. Here the surface point is the closest point of the
//! nearest pixel square of the other kind: the candidates are the 3x3 pixels around the query
//! (those of the other kind themselves) and the nearest opposite pixels stored for the others.
//! The push-out direction is then `p - z` (or `z - p` inside a wall), exact for square pixels
//! (checked against a brute force over every pixel square in the tests below).

use glam::Vec2;

use super::signed::{NO_NEAR, SignedField, unpack};
use super::tiles::{FLAT_MARGIN, Flat, Tiles};

/// How to move a disc out of a wall.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PushOut {
    /// Unit vector from the wall into free space.
    pub normal: Vec2,
    /// How far the disc must move along `normal` to just touch the wall (> 0 when it overlaps).
    pub depth: f32,
}

impl PushOut {
    /// How a disc of `radius` whose centre has the nearest wall point `s` moves out; `None`
    /// when it does not overlap.
    fn of_disc(s: Surface, radius: f32) -> Option<PushOut> {
        let depth = radius + s.distance;
        (depth > 0.0).then_some(PushOut { normal: s.normal, depth })
    }
}

/// The nearest point of the wall boundary to a query point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Surface {
    /// Closest point on the boundary between wall and free pixel squares.
    pub point: Vec2,
    /// Unit vector from the wall into free space at that point.
    pub normal: Vec2,
    /// Signed distance from the query to `point`: > 0 inside a wall, <= 0 in free space.
    pub distance: f32,
}

/// `x.floor() as i32` without the call: `floor` is a libm call on baseline x86-64, and the
/// push-out takes several per query (a sixth of its instructions went there). Truncation is the
/// floor except for negative non-integers, which it rounds up by one; saturating like `as`.
#[inline(always)]
fn floor_i32(x: f32) -> i32 {
    let t = x as i32;
    t.saturating_sub(((t as f32) > x) as i32)
}

/// The best candidate so far: squared distance, closest point, its pixel. Before any candidate
/// the distance is infinite (a plain struct, not an `Option`: the candidate loops compare one
/// float instead of matching a tag).
#[derive(Clone, Copy)]
struct Best {
    d2: f32,
    z: Vec2,
    q: (i32, i32),
}

impl Best {
    const NONE: Best = Best { d2: f32::INFINITY, z: Vec2::ZERO, q: (0, 0) };

    fn found(&self) -> bool {
        self.d2 < f32::INFINITY
    }
}

/// A query point prepared for the candidate search.
struct Query {
    /// The point, clamped to a finite box around the map.
    p: Vec2,
    /// Its pixel (may be outside the map).
    c: (i32, i32),
    /// Whether that pixel is a wall (outside counts as wall): then we look for free squares.
    inside: bool,
}

/// Keeps `q`'s square if its closest point to `p` is strictly nearer than the best so far.
fn consider(best: &mut Best, p: Vec2, q: (i32, i32)) {
    let lo = Vec2::new(q.0 as f32, q.1 as f32);
    let z = p.clamp(lo, lo + Vec2::ONE);
    let d2 = (p - z).length_squared();
    if d2 < best.d2 {
        *best = Best { d2, z, q };
    }
}

impl SignedField {
    fn query(&self, p: Vec2) -> Option<Query> {
        if !p.is_finite() {
            return None;
        }
        let limit = (self.width.max(self.height) as f32) * 2.0 + 4.0;
        let p = p.clamp(Vec2::splat(-limit), Vec2::splat(limit));
        let c = (floor_i32(p.x), floor_i32(p.y));
        Some(Query { p, c, inside: self.is_wall_px(c.0, c.1) })
    }

    /// The candidates of the nearest-point map: the 3x3 pixels around the query (its nearest
    /// edge pixel when it lies outside the map) that are of the other kind, and the stored
    /// nearest opposite pixels of the others. This is all a method's nearest-point map says.
    fn candidates(&self, q: &Query) -> Best {
        let cc = (q.c.0.clamp(0, self.width as i32 - 1), q.c.1.clamp(0, self.height as i32 - 1));
        let mut best = Best::NONE;
        for dy in -1..=1 {
            for dx in -1..=1 {
                let n = (cc.0 + dx, cc.1 + dy);
                if self.is_wall_px(n.0, n.1) != q.inside {
                    consider(&mut best, q.p, n);
                } else if n.0 >= 0 && n.1 >= 0 && n.0 < self.width as i32 && n.1 < self.height as i32 {
                    let v = self.near[(n.1 as u32 * self.width + n.0 as u32) as usize];
                    if v != NO_NEAR {
                        consider(&mut best, q.p, unpack(v));
                    }
                }
            }
        }
        best
    }

    /// Makes a candidate exact: scans every square of the other kind that could be nearer
    /// than min(best, limit). Needed because a pixel's nearest square need not be the nearest
    /// centre of any of the 3x3 pixels (thin Voronoi slivers between centres; on random thin
    /// maps the candidates alone were off by up to about 0.013 px at 1 point in 10^4).
    fn verify(&self, q: &Query, mut best: Best, limit: f32) -> Best {
        let r = best.d2.sqrt().min(limit);
        if !r.is_finite() {
            return best;
        }
        // Beyond the clamp the field knows nothing anyway; this also bounds the scan for a
        // huge radius.
        let r = r.min(self.max_dist as f32 + 2.0);
        let (y0, y1) = (floor_i32(q.p.y - r), floor_i32(q.p.y + r));
        for y in y0..=y1 {
            let gy = (y as f32 - q.p.y).max(q.p.y - (y as f32 + 1.0)).max(0.0);
            let half = (r * r - gy * gy).max(0.0).sqrt();
            // The row's distances (none outside the map): a pixel is a wall when its distance
            // is positive or it lies outside, as `is_wall_px` says, in one lookup.
            let w = self.width as usize;
            let row = (y >= 0 && (y as u32) < self.height).then(|| &self.dist[y as usize * w..][..w]);
            for x in floor_i32(q.p.x - half)..=floor_i32(q.p.x + half) {
                // A negative x wraps to a huge index, outside the row.
                let wall = row.and_then(|row| row.get(x as usize)).is_none_or(|&d| d > 0.0);
                if wall != q.inside {
                    consider(&mut best, q.p, (x, y));
                }
            }
        }
        best
    }

    /// Turns the winning square into a surface point with its normal.
    fn surface(&self, q: &Query, best: Best) -> Option<Surface> {
        if !best.found() {
            return None;
        }
        let Best { d2, z, q: sq } = best;
        let dist = d2.sqrt();
        let away = if q.inside { z - q.p } else { q.p - z };
        let normal = if dist > 0.0 {
            away / dist
        } else {
            // On the boundary itself p - z is zero. The field's own slope is well defined on a
            // straight edge; where it vanishes too, take the direction between the two touching
            // pixels' centres. Never NaN.
            let e = 0.25;
            let s = |d: Vec2| self.sample(q.p + d);
            let slope = Vec2::new(
                s(Vec2::new(e, 0.0)) - s(Vec2::new(-e, 0.0)),
                s(Vec2::new(0.0, e)) - s(Vec2::new(0.0, -e)),
            );
            let (from, to) = if q.inside { (q.c, sq) } else { (sq, q.c) };
            let between = Vec2::new((to.0 - from.0) as f32, (to.1 - from.1) as f32).normalize_or(Vec2::NEG_Y);
            if slope.length() > 1e-3 { -slope.normalize() } else { between }
        };
        Some(Surface { point: z, normal, distance: if q.inside { dist } else { -dist } })
    }

    /// Exact nearest boundary point to `p` (for square pixels), or `None` when no pixel of the
    /// other kind lies within the field's clamp distance (deep in rock of a map without free
    /// space, far out in the open) or `p` is not finite. Outside the map counts as wall.
    pub fn nearest_surface(&self, p: Vec2) -> Option<Surface> {
        let q = self.query(p)?;
        let best = self.candidates(&q);
        self.surface(&q, self.verify(&q, best, f32::INFINITY))
    }

    /// The surface point from the nearest-point map's 3x3 candidates alone: how good a
    /// method's nearest points are, without the exact verification.
    pub(crate) fn candidate_surface(&self, p: Vec2) -> Option<Surface> {
        let q = self.query(p)?;
        let best = self.candidates(&q);
        self.surface(&q, best)
    }

    /// `push_out` where the tile of `p` says its walls are one straight face (`Flat`): the
    /// square at the foot of the perpendicular from `p` is then the nearest wall square, its
    /// closest point the foot itself and the normal the face's axis, without the search. The
    /// search finds the same point up to f32 rounding: of two squares whose squared distances
    /// round alike it keeps the first (a normal up to 6e-4 off; a test compares both).
    /// Elsewhere, or for a disc wider than the face's margin, `push_out` itself.
    pub fn push_out_flat(&self, p: Vec2, radius: f32, tiles: &Tiles) -> Option<PushOut> {
        let q = self.query(p)?;
        let foot = match (q.inside, radius <= FLAT_MARGIN as f32) {
            // Outside the map a pixel counts as wall (inside): never here.
            (false, true) => match tiles.flat(q.c.0 as u32, q.c.1 as u32) {
                Flat::Floor(y) => Some((q.c.0, y)),
                Flat::Ceiling(y) => Some((q.c.0, y - 1)),
                Flat::Left(x) => Some((x - 1, q.c.1)),
                Flat::Right(x) => Some((x, q.c.1)),
                Flat::Other => None,
            },
            _ => None,
        };
        let Some(square) = foot else { return self.push_out(p, radius) };
        let mut best = Best::NONE;
        consider(&mut best, q.p, square);
        if best.d2 == 0.0 {
            // On the face's line itself the surface's normal comes from the field's slope and
            // the square the search settles on: leave that case to the search.
            return self.push_out(p, radius);
        }
        PushOut::of_disc(self.surface(&q, best)?, radius)
    }

    /// How to move a disc of `radius` centred at `p` out of the walls; `None` when it is clear
    /// (it does not overlap any wall) or there is nowhere to go (see [`Self::nearest_surface`]).
    /// Exact for radii up to the clamp distance minus 1.5 px; walls farther than the clamp are
    /// not seen.
    pub fn push_out(&self, p: Vec2, radius: f32) -> Option<PushOut> {
        let q = self.query(p)?;
        if !q.inside {
            // Fast reject: every wall square is at least e_c - sqrt(2) away, where e_c is the
            // centre distance of p's pixel (p and any square lie within sqrt(1/2) of a centre).
            let e_c = -self.dist[(q.c.1 as u32 * self.width + q.c.0 as u32) as usize] + 0.5;
            if e_c - std::f32::consts::SQRT_2 >= radius {
                return None;
            }
        }
        let best = self.candidates(&q);
        PushOut::of_disc(self.surface(&q, self.verify(&q, best, radius.max(0.0)))?, radius)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::Rect;
    use crate::field::compare::brute_surface;
    use crate::field::testmaps;
    use crate::rng::SplitMix64;

    /// The talk's 4-sample gradient (central differences one pixel apart).
    fn gradient4(f: &SignedField, p: Vec2) -> Vec2 {
        let s = |d: Vec2| f.sample(p + d);
        Vec2::new(s(Vec2::X) - s(-Vec2::X), s(Vec2::Y) - s(-Vec2::Y)) * 0.5
    }

    fn angle(a: Vec2, b: Vec2) -> f32 {
        libm::atan2f(a.perp_dot(b), a.dot(b)).abs()
    }

    #[test]
    fn floor_i32_is_floor_then_cast() {
        let mut rng = SplitMix64::new(3);
        let mut xs = vec![0.0, -0.0, 0.5, -0.5, 1.0, -1.0, -1.5, 2.999_999_8, -3.000_000_2, f32::NAN];
        xs.extend([f32::INFINITY, f32::NEG_INFINITY, 3e9, -3e9, -2_147_483_648.0, -2_147_483_904.0]);
        xs.extend((0..10_000).map(|_| ((rng.next_u64() >> 40) as f32 / (1u64 << 20) as f32 - 8.0) * 100.0));
        for x in xs {
            assert_eq!(floor_i32(x), x.floor() as i32, "{x}");
        }
    }

    #[test]
    fn l_corner_push_out_follows_the_nearest_face_and_the_corner_point() {
        let f = SignedField::exact(&testmaps::l_corner(32, 10, 10));
        // Free, overlapping both faces, nearer the x = 10 face: straight out along +x.
        let out = f.push_out(Vec2::new(10.3, 10.7), 2.0).unwrap();
        assert!(angle(out.normal, Vec2::X) < 1e-4, "{out:?}");
        assert!((out.depth - 1.7).abs() < 1e-5);
        // The 4-sample gradient there points about 27 degrees off.
        let g = gradient4(&f, Vec2::new(10.3, 10.7));
        assert!(angle(-g, Vec2::X) > 0.4, "gradient {g:?}");
        // Pushed into the corner, centre inside the wall: out through the corner point (10, 10).
        let p = Vec2::new(9.6, 9.8);
        let out = f.push_out(p, 2.0).unwrap();
        let exact = Vec2::new(10.0, 10.0) - p;
        assert!(angle(out.normal, exact) < 1e-4, "{out:?}");
        assert!((out.depth - (2.0 + exact.length())).abs() < 1e-5);
        // On the corner's bisector both faces are equally near: either axis, never NaN.
        let out = f.push_out(Vec2::new(11.0, 11.0), 2.0).unwrap();
        assert!(out.normal == Vec2::X || out.normal == Vec2::Y, "{out:?}");
        assert!((out.depth - 1.0).abs() < 1e-6);
        assert!(f.push_out(Vec2::new(20.0, 20.0), 2.0).is_none());
    }

    #[test]
    fn v_corner_push_out_matches_the_analytic_closest_square_point() {
        let walls = testmaps::v_corner(64, 32.0, 48.0, 0.5);
        let f = SignedField::exact(&walls);
        // Deep in the notch, on its symmetry axis: the 4-sample gradient is vertical (its x
        // part cancels), the true push is sideways and up off one of the staircase walls.
        let p = Vec2::new(32.0, 45.0);
        let g = gradient4(&f, p);
        assert!(g.x.abs() < 1e-6, "gradient {g:?}");
        let out = f.push_out(p, 3.0).unwrap();
        let (z, d) = brute_surface(&walls, p).unwrap();
        assert!(angle(out.normal, p - z) < 1e-4, "{out:?} vs {z}");
        assert!((out.depth - (3.0 - d)).abs() < 1e-5);
        assert!(out.normal.x.abs() > 0.1, "must leave sideways, got {out:?}");
        // Every point in and around the notch tip, free or inside the walls.
        let mut rng = SplitMix64::new(11);
        for _ in 0..2000 {
            let p = Vec2::new(24.0 + 16.0 * rng.unit(), 36.0 + 14.0 * rng.unit());
            let s = f.nearest_surface(p).unwrap();
            let (z, d) = brute_surface(&walls, p).unwrap();
            assert!((s.distance.abs() - d).abs() < 1e-5, "{p}: {s:?} vs {z} at {d}");
            if d > 1e-3 {
                let want = if s.distance > 0.0 { z - p } else { p - z };
                assert!(angle(s.normal, want) < 1e-4, "{p}: {s:?} vs {z}");
            }
        }
    }

    #[test]
    fn one_pixel_gap_medial_axis_gets_a_unit_normal_where_the_gradient_is_zero() {
        let f = SignedField::exact(&testmaps::gap(16, 7));
        let p = Vec2::new(7.5, 8.0);
        assert_eq!(gradient4(&f, p), Vec2::ZERO);
        let out = f.push_out(p, 1.0).unwrap();
        assert!(out.normal.is_finite() && (out.normal.length() - 1.0).abs() < 1e-6);
        assert_eq!(out.normal.x.abs(), 1.0, "{out:?}");
        assert!((out.depth - 0.5).abs() < 1e-6);
        // Exactly on the gap's edge: still a finite unit normal.
        let edge = f.push_out(Vec2::new(7.0, 8.0), 1.0).unwrap();
        assert!((edge.normal - Vec2::X).length() < 1e-6 && (edge.depth - 1.0).abs() < 1e-6, "{edge:?}");
        // Inside the wall next to the gap: out into the gap.
        let inside = f.push_out(Vec2::new(5.5, 8.5), 1.0).unwrap();
        assert_eq!(inside.normal, Vec2::X);
        assert!((inside.depth - 2.5).abs() < 1e-6);
    }

    #[test]
    fn surface_point_and_push_out_are_exact_for_square_pixels_on_random_thin_maps() {
        let mut rng = SplitMix64::new(5);
        let (mut total, mut off, mut worst) = (0, 0, 0.0f32);
        for seed in 0..4 {
            let walls = testmaps::random_thin(48, 40, seed);
            let f = SignedField::exact(&walls);
            for _ in 0..5000 {
                let p = Vec2::new(-1.0 + 50.0 * rng.unit(), -1.0 + 42.0 * rng.unit());
                let (Some(s), Some((_, d))) = (f.nearest_surface(p), brute_surface(&walls, p)) else {
                    panic!("no surface near {p}");
                };
                assert!((s.distance.abs() - d).abs() < 1e-5, "seed {seed} {p}: {s:?} vs {d}");
                // push_out agrees with the exact distance for a particle of radius 2.
                let want = (2.0 + s.distance > 0.0).then_some(2.0 + s.distance);
                assert_eq!(f.push_out(p, 2.0).map(|o| o.depth), want, "seed {seed} {p}");
                // The 3x3 candidates alone are nearly, not always, exact.
                let c = f.candidate_surface(p).map_or(f32::INFINITY, |c| c.distance.abs());
                total += 1;
                off += (c - d > 1e-5) as usize;
                worst = worst.max(c - d);
            }
        }
        println!("3x3 candidates alone: {off} of {total} points off, by at most {worst} px");
        assert!(off * 100 < total && worst < 0.05, "{off} of {total}, worst {worst}");
        let f = SignedField::exact(&testmaps::gap(8, 3));
        assert!(
            f.push_out(Vec2::new(f32::NAN, 0.0), 1.0).is_none()
                && f.nearest_surface(Vec2::INFINITY).is_none()
        );
        // Absurd radii neither hang nor panic: the scan stops at the clamp distance, beyond
        // which the field (and so push_out) sees no walls.
        let open = SignedField::exact(&testmaps::l_corner(64, 1, 1));
        assert!(
            open.push_out(Vec2::new(3.0, 30.0), 1e9).is_some_and(|o| o.depth > 1e8 && o.normal == Vec2::X)
        );
        assert!(open.push_out(Vec2::new(40.0, 40.0), 1e9).is_none());
        assert!(open.push_out(Vec2::new(3.0, 30.0), f32::NAN).is_none());
    }

    #[test]
    fn the_flat_short_cut_is_the_exact_push_out_of_a_straight_face() {
        // A box with a pillar (its corners are not flat), a cave (mostly not), and the box again
        // after a melt changed the walls (the tiles follow).
        let mut boxed = crate::field::WallMap::new(120, 90).unwrap();
        boxed.fill_rect(Rect::new(0, 0, 120, 90), true);
        boxed.fill_rect(Rect::new(4, 4, 116, 86), false);
        boxed.fill_rect(Rect::new(50, 40, 60, 86), true);
        let mut melted = boxed.clone();
        melted.fill_rect(Rect::new(50, 40, 60, 60), false);
        let mut rng = SplitMix64::new(11);
        let (mut flat, mut same) = (0, 0);
        for walls in [boxed, testmaps::cave(160, 120, 5), melted] {
            let f = SignedField::exact(&walls);
            let tiles = Tiles::new(&f);
            let (w, h) = (f.width() as f32, f.height() as f32);
            for _ in 0..60_000 {
                let p = Vec2::new(rng.unit() * w, rng.unit() * h);
                let radius = rng.unit() * 6.0;
                let (a, b) = (f.push_out_flat(p, radius, &tiles), f.push_out(p, radius));
                let c = (p.x as u32, p.y as u32);
                let free = !f.is_wall_px(c.0 as i32, c.1 as i32);
                let face = free
                    && b.is_some()
                    && tiles.flat(c.0, c.1) != Flat::Other
                    && radius <= FLAT_MARGIN as f32;
                match (a, b) {
                    (Some(a), Some(b)) => {
                        // The search's answer is the nearest square up to f32 rounding of the
                        // squared distance (ties keep the first square found); the short cut
                        // takes the foot of the perpendicular.
                        assert!(
                            angle(a.normal, b.normal) < 2e-3 && (a.depth - b.depth).abs() < 1e-5,
                            "{p} {a:?} {b:?}"
                        );
                        if face {
                            assert!(a.normal.x.abs() == 1.0 || a.normal.y.abs() == 1.0, "{p}: {a:?}");
                            let (_, d) = brute_surface(&walls, p).expect("a wall is near");
                            assert!((a.depth - (radius - d)).abs() < 1e-5, "{p}");
                        }
                        same += (a == b) as u32;
                    }
                    (a, b) => assert_eq!(a, b, "{p} radius {radius}"),
                }
                flat += face as u32;
            }
        }
        assert!(flat > 3000, "the short cut was taken {flat} times");
        assert!(same > flat, "off the faces, and mostly on them, the same bits: {same} of {flat}");
    }
}
