//! The distance test of the pair stages, four candidates at a time: which of four consecutive
//! candidates lie within the cut of a particle (the sum of radii, or of reaches for heat). Most
//! candidates of the three neighbour rows do not touch, and whether one does is close to a coin
//! toss, so a compare-and-branch per candidate was often mispredicted. Here the four squared
//! distances come from one set of SSE2 operations and the answer is a bit mask: the loop
//! branches once per near candidate. Measured on the `bench sim --quick` scenes (cachegrind's
//! branch model): 31 % fewer mispredicted branches in the pair stages, the same instruction
//! count, and the contact stage 5–15 % faster.
//!
//! Bit-identical to the scalar test `dx * dx + dy * dy < cut * cut` (the pair law repeats it):
//! the same IEEE operations in the same order, no fused multiply-add. Other targets run the
//! scalar form.

use super::grid::Hot;

/// Bit `k` set: `group[k]` is within the cut of `me` (radii, or reaches with `by_reach`).
#[inline(always)]
pub fn near_mask(me: &Hot, group: &[Hot; 4], by_reach: bool) -> u32 {
    imp::near_mask(me, group, by_reach)
}

#[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
mod imp {
    use super::Hot;
    use std::arch::x86_64::{
        __m128, _mm_add_ps, _mm_cmplt_ps, _mm_load_ps, _mm_movehl_ps, _mm_movelh_ps, _mm_movemask_ps,
        _mm_mul_ps, _mm_set1_ps, _mm_sub_ps, _mm_unpackhi_ps, _mm_unpacklo_ps,
    };

    // A `Hot` is exactly one aligned vector: (x, y, radius, reach).
    const _: () = assert!(size_of::<Hot>() == 16 && align_of::<Hot>() == 16);

    #[inline(always)]
    pub fn near_mask(me: &Hot, group: &[Hot; 4], by_reach: bool) -> u32 {
        let p = group.as_ptr() as *const f32;
        // SAFETY: `group` is four `Hot`s, each 16 bytes of four f32 at a 16-byte boundary (the
        // const assertion above; `Hot` is `repr(C, align(16))`), so the four aligned loads
        // read exactly `group`. The other intrinsics need only SSE and SSE2, which this module
        // is compiled for (`target_feature = "sse2"`, part of every x86-64 target).
        unsafe {
            let [a, b, c, d]: [__m128; 4] = [0, 4, 8, 12].map(|k| _mm_load_ps(p.add(k)));
            // Transposed: a vector per field across the four candidates.
            let (ab_lo, cd_lo) = (_mm_unpacklo_ps(a, b), _mm_unpacklo_ps(c, d));
            let (ab_hi, cd_hi) = (_mm_unpackhi_ps(a, b), _mm_unpackhi_ps(c, d));
            let xs = _mm_movelh_ps(ab_lo, cd_lo);
            let ys = _mm_movehl_ps(cd_lo, ab_lo);
            let sizes = if by_reach { _mm_movehl_ps(cd_hi, ab_hi) } else { _mm_movelh_ps(ab_hi, cd_hi) };
            let dx = _mm_sub_ps(_mm_set1_ps(me.x), xs);
            let dy = _mm_sub_ps(_mm_set1_ps(me.y), ys);
            let d2 = _mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy));
            let cut = _mm_add_ps(_mm_set1_ps(if by_reach { me.reach } else { me.radius }), sizes);
            _mm_movemask_ps(_mm_cmplt_ps(d2, _mm_mul_ps(cut, cut))) as u32
        }
    }
}

#[cfg(not(all(target_arch = "x86_64", target_feature = "sse2")))]
mod imp {
    pub use super::scalar::near_mask;
}

/// The scalar form (other targets, and the reference the tests compare with).
#[cfg_attr(all(target_arch = "x86_64", target_feature = "sse2"), allow(dead_code))]
mod scalar {
    use super::Hot;

    #[inline(always)]
    pub fn near_mask(me: &Hot, group: &[Hot; 4], by_reach: bool) -> u32 {
        let mut bits = 0;
        for (k, h) in group.iter().enumerate() {
            let (dx, dy) = (me.x - h.x, me.y - h.y);
            let cut = if by_reach { me.reach + h.reach } else { me.radius + h.radius };
            bits |= ((dx * dx + dy * dy < cut * cut) as u32) << k;
        }
        bits
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::testmaps::SplitMix64;

    #[test]
    fn matches_the_scalar_test_bit_for_bit() {
        let mut rng = SplitMix64::new(7);
        let mut f = |scale: f32| (rng.next_u64() >> 40) as f32 / (1u64 << 24) as f32 * scale;
        let mut near = 0;
        for _ in 0..20_000 {
            let mut hot = || Hot { x: f(12.0), y: f(12.0), radius: 1.0 + f(2.0), reach: 1.5 + f(3.0) };
            let me = hot();
            let group = [hot(), hot(), hot(), hot()];
            for by_reach in [false, true] {
                let bits = near_mask(&me, &group, by_reach);
                assert_eq!(bits, scalar::near_mask(&me, &group, by_reach));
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
        assert_eq!(near_mask(&me, &group, false), 0b0101);
        assert_eq!(near_mask(&me, &group, true), 0b0101);
    }
}
