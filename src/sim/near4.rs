//! The distance test of the pair stages, four candidates at a time: which of four consecutive
//! candidates lie within the cut of a particle (the sum of radii, or of reaches for heat), and
//! for a group with any near candidate, the pair geometry of all four lanes at once. Most
//! candidates of the three neighbour rows do not touch, and whether one does is close to a coin
//! toss, so a compare-and-branch per candidate was often mispredicted. Here the four squared
//! distances come from one set of vector operations and the answer is a bit mask: the loop
//! branches once per near candidate. Measured on the `bench sim --quick` scenes (cachegrind's
//! branch model): 31 % fewer mispredicted branches in the pair stages, the same instruction
//! count, and the contact stage 5–15 % faster.
//!
//! The distance and the unit direction of a near pair were a square root and two divisions per
//! pair, each waiting on the one before; one vector square root and two vector divisions give
//! them for the whole group (`Near4::geometry`). The particle's side of the test is splat
//! once per particle (`Probe`), and the group's cuts go with its geometry, so the pair laws
//! never read the candidate's `Hot` again.
//!
//! Bit-identical to the scalar forms `dx * dx + dy * dy < cut * cut`, `d2.sqrt()` and
//! `(dx / d, dy / d)`: the same IEEE operations in the same order, lane by lane, no fused
//! multiply-add (glam's `Vec4` is SSE2 on x86-64 and scalar elsewhere; IEEE square roots are
//! correctly rounded in every form).

use super::grid::{Hot, HotView};
use super::lanes::{Xy, sqrt4};
use glam::{Vec2, Vec4};

/// Four candidates against one particle, a lane per candidate.
#[derive(Clone, Copy)]
pub struct Near4 {
    /// Bit `k` set: candidate `k` is within the cut.
    pub bits: u32,
    dx: Vec4,
    dy: Vec4,
    d2: Vec4,
    cut: Vec4,
}

/// The geometry of the four pairs of a group (meaningless in lanes that are not near).
pub struct Geometry {
    d: [f32; 4],
    /// The unit directions as 2D vectors (a pair law loads its direction in one read).
    n: [Vec2; 4],
    cut: [f32; 4],
}

/// One pair's geometry: distance, the direction from the candidate to the particle, and the
/// cut the pair was tested against (so the pair laws need not read the candidate again).
#[derive(Clone, Copy, Debug)]
pub struct PairGeometry {
    pub d: f32,
    /// `(dx, dy) / d`: not finite for coincident particles (the pair law tie-breaks those).
    pub n: Vec2,
    /// The sum of the two radii, or of the two reaches (`by_reach`).
    pub cut: f32,
}

/// One particle's side of the distance test, splat across the four lanes: made once per
/// particle, not once per range of candidates.
#[derive(Clone, Copy)]
pub struct Probe {
    x: Vec4,
    y: Vec4,
    size: Vec4,
}

impl Probe {
    /// `me` as the test sees it (its radius, or its reach with `by_reach`).
    #[inline(always)]
    pub fn new(me: &Hot, by_reach: bool) -> Self {
        let size = if by_reach { me.reach } else { me.radius };
        Probe { x: Vec4::splat(me.x), y: Vec4::splat(me.y), size: Vec4::splat(size) }
    }
}

impl Near4 {
    /// Tests the four candidates from index `j` against `me` (radii, or reaches with
    /// `by_reach`, as `me` was made). Unchecked: the pair loops' candidates lie inside the grid
    /// by construction (halfshell.rs, `visit`), and a bounds check per group was three of its
    /// instructions.
    ///
    /// # Safety
    ///
    /// `j + 4 <= c.len()`.
    #[inline(always)]
    pub unsafe fn test(me: &Probe, c: &HotView, j: usize, by_reach: bool) -> Self {
        debug_assert!(j + 4 <= c.len());
        let [x, y, size] = c.lanes(by_reach);
        // SAFETY: j + 4 <= c.len() (the caller's contract), the length of every lane (`lanes`).
        let lanes = |a: &[f32]| Vec4::from_slice(unsafe { a.get_unchecked(j..j + 4) });
        let dx = me.x - lanes(x);
        let dy = me.y - lanes(y);
        let d2 = dx * dx + dy * dy;
        let cut = me.size + lanes(size);
        Self { bits: d2.cmplt(cut * cut).bitmask(), dx, dy, d2, cut }
    }

    /// Distances of the four lanes, and with `normals` their unit directions.
    #[inline(always)]
    pub fn geometry(&self, normals: bool) -> Geometry {
        let d = sqrt4(self.d2);
        let n = if normals { Xy { x: self.dx / d, y: self.dy / d }.pairs() } else { [Vec2::ZERO; 4] };
        Geometry { d: d.to_array(), n, cut: self.cut.to_array() }
    }
}

impl Geometry {
    #[inline(always)]
    pub fn lane(&self, k: usize) -> PairGeometry {
        PairGeometry { d: self.d[k], n: self.n[k], cut: self.cut[k] }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SplitMix64;
    use crate::sim::grid::HotLanes;

    /// The lanes of four candidates, padded like the grid's.
    fn lanes(group: &[Hot; 4]) -> HotLanes {
        let lane = |f: fn(&Hot) -> f32| group.iter().map(f).chain([f32::NAN; 3]).collect();
        HotLanes { x: lane(|h| h.x), y: lane(|h| h.y), radius: lane(|h| h.radius), reach: lane(|h| h.reach) }
    }

    /// `Near4::test` of `group` against `me`.
    fn test(me: &Hot, group: &[Hot; 4], by_reach: bool) -> Near4 {
        let lanes = lanes(group);
        let view = lanes.view();
        assert_eq!(view.len(), 7);
        // SAFETY: 0 + 4 <= 7, the length of every lane.
        unsafe { Near4::test(&Probe::new(me, by_reach), &view, 0, by_reach) }
    }

    /// The scalar forms the pair laws used before (the reference).
    fn scalar(me: &Hot, group: &[Hot; 4], by_reach: bool) -> (u32, [PairGeometry; 4]) {
        let mut bits = 0;
        let geo = std::array::from_fn(|k| {
            let h = &group[k];
            let (dx, dy) = (me.x - h.x, me.y - h.y);
            let cut = if by_reach { me.reach + h.reach } else { me.radius + h.radius };
            let d2 = dx * dx + dy * dy;
            bits |= ((d2 < cut * cut) as u32) << k;
            let d = d2.sqrt();
            PairGeometry { d, n: Vec2::new(dx, dy) / d, cut }
        });
        (bits, geo)
    }

    #[test]
    fn matches_the_scalar_forms_bit_for_bit() {
        let mut rng = SplitMix64::new(7);
        let mut f = |scale: f32| (rng.next_u64() >> 40) as f32 / (1u64 << 24) as f32 * scale;
        let mut near = 0;
        for _ in 0..20_000 {
            let mut hot = || Hot { x: f(12.0), y: f(12.0), radius: 1.0 + f(2.0), reach: 1.5 + f(3.0) };
            let me = hot();
            let group = [hot(), hot(), hot(), hot()];
            for by_reach in [false, true] {
                let test = test(&me, &group, by_reach);
                let (bits, want) = scalar(&me, &group, by_reach);
                assert_eq!(test.bits, bits);
                let geo = test.geometry(true);
                for (k, w) in want.iter().enumerate() {
                    let g = geo.lane(k);
                    let bits = |g: PairGeometry| [g.d, g.n.x, g.n.y, g.cut].map(f32::to_bits);
                    assert_eq!(bits(g), bits(*w));
                }
                near += bits.count_ones();
            }
        }
        // Both outcomes occur often (the test is not vacuous).
        assert!(near > 20_000 && near < 140_000, "{near} near of 160000");
    }

    #[test]
    fn nan_candidates_are_never_near() {
        let me = Hot { x: 1.0, y: 1.0, radius: 2.0, reach: 3.0 };
        let pad = Hot { x: f32::NAN, y: f32::NAN, radius: f32::NAN, reach: f32::NAN };
        let group = [me, pad, me, pad];
        assert_eq!(test(&me, &group, false).bits, 0b0101);
        assert_eq!(test(&me, &group, true).bits, 0b0101);
    }
}
