//! Row stage of the exact signed EDT within a small reach (R <= 30): a brute-force minimum
//! over the columns within R, in 16-bit SIMD lanes, instead of Meijster's lower envelope.
//!
//! Source: T. Saito, J.-I. Toriwaki, "New algorithms for Euclidean distance transformation of
//! an n-dimensional digitized picture with applications" (Pattern Recognition 27(11), 1994):
//! after a column pass giving each pixel's vertical distance g to the nearest seed, the squared
//! distance is `min over x' of (x - x')^2 + g(x')^2`. Saito and Toriwaki bound that search by
//! the distances found so far; here the reach bounds it: a seed within R lies in a column
//! within R, so only 2R + 1 columns matter, and with R <= 30 every candidate fits a u16 key
//! `(dx^2 + g^2) << 6 | (column offset)` (saturating at u16::MAX, still "beyond R"). The keys
//! are stored biased by 2^15 in i16 lanes, where SSE2's signed min and signed saturating add
//! act as the unsigned ones on the unbiased keys. One `min` per candidate then finds the
//! smallest squared distance and, among ties, the smallest column, i.e. the canonical nearest
//! point (the column pass already prefers the upper row). Columns are visited by growing |dx|,
//! and a block of pixels stops as soon as every pixel's best is below the next dx^2
//! (Saito–Toriwaki's pruning, by block so it stays SIMD): near walls that is after a few
//! columns. No per-run hull and no divisions. On the 1024^2 cave map, whose rows split into
//! many short runs, the unclamped transform with this stage first took 91.8 M instructions and
//! 0.13 M mispredicted branches, against 145.8 M and 1.18 M with the envelope alone (cachegrind,
//! one transform), and about half the time (README, "Distance fields").
//!
//! The reach is the field's clamp where that is at most 30 (the default, 16). A larger clamp
//! (the unclamped field) runs this stage at R = 30 first: it settles every pixel within 30 of
//! the other kind (on the 1024^2 cave map, 99 % of them), and `meijster.rs` runs its envelope
//! only over the runs that hold a pixel left beyond R.
//!
//! Signed in one go, like `meijster.rs`: the column pass stores per pixel its nearest opposite
//! pixel in the column. For the distance to the walls, a wall column contributes g = 0 (the
//! pixel itself) and a free column its stored g; for the distance to free space the other way
//! round. With `base` the first and `opp` the stored g (their xor), a pixel's candidate is
//! `base ^ (opp & kind mask)`: one array pair serves both kinds. Columns outside the window
//! contribute nothing, except the virtual wall frame where the window touches a map edge.

use super::meijster::{NONE16, RowInput, STRIP};
use super::signed::{NO_NEAR, pack, signed_value};

/// Largest reach this stage handles: keys of squared distances up to (R + 1)^2 = 961 and
/// offsets up to 2R = 60 fit 16 bits, and larger sums saturate at u16::MAX, which still reads
/// as beyond R^2.
pub(super) const MAX_REACH: u32 = 30;
/// Bits of the key below the squared distance: the column offset 0..=2R (< OFFSETS).
const SHIFT: u32 = 6;
const OFFSETS: usize = 1 << SHIFT;
/// Key for "no opposite pixel within R" (g^2 = 31^2 > R^2 for every R <= 30): `FAR` as it is,
/// `FAR_KEY` biased.
const FAR: u16 = (((MAX_REACH + 1) * (MAX_REACH + 1)) << SHIFT) as u16;
const FAR_KEY: i16 = biased(FAR as u32);

/// A u16 key (given as u32 < 2^16) in its biased i16 lane form.
const fn biased(key: u32) -> i16 {
    (key as u16 ^ 0x8000) as i16
}

/// The squared distance of a biased key.
#[inline(always)]
fn squared(key: i16) -> u16 {
    (key as u16 ^ 0x8000) >> SHIFT
}
/// Pixels per block: four vectors of i16 (SSE2: 32 pixels; AVX2: 64), kept in registers across
/// all the candidates (fewer pay more loop overhead per pixel, more stop later and spill).
const SSE2_LANES: usize = 32;
const AVX2_LANES: usize = 64;

/// Per-block scratch (window-local columns; the candidate arrays are padded by D each side and
/// the row is rounded up to whole blocks).
#[derive(Debug, Default)]
pub(super) struct BoundedScratch {
    /// A column's key term for a free pixel (its distance to walls).
    base: Vec<i16>,
    /// Xor of that with the term for a wall pixel: the column's stored g^2 key.
    opp: Vec<i16>,
    /// Each column's kind as a mask (-1 wall, 0 free; the frame is wall).
    kind: Vec<i16>,
    /// The packed seed a column offers a free pixel ([0]) and a wall pixel ([1]): to a pixel of
    /// its own kind its nearest opposite pixel, to one of the other kind its own pixel in this
    /// row. (Padding offers nothing: a pixel whose best column is padding ends without a
    /// nearest point, whatever its entry holds.)
    seeds: Vec<[u32; 2]>,
}

impl BoundedScratch {
    pub(super) fn reserve(&mut self, ww: usize) {
        let padded = ww.next_multiple_of(AVX2_LANES) + 2 * MAX_REACH as usize;
        self.base.resize(padded, FAR_KEY);
        self.opp.resize(padded, 0);
        self.kind.resize(padded, 0);
        // A block reads its seeds through a window of L + OFFSETS entries.
        self.seeds.resize(ww.next_multiple_of(AVX2_LANES) + OFFSETS, [NO_NEAR; 2]);
    }
}

/// Row stage for window row `ly` within the reach min(clamp, MAX_REACH), from the strip-major
/// column pass `cols` of `meijster.rs`: in AVX2 where the CPU has it (integer lanes, so the
/// result is the same bit for bit; measured at 1024^2 on the cave map, the clamped transform
/// about 20 % faster), else in the baseline's SSE2. Returns how many pixels have no opposite
/// pixel within the reach: they hold the reach's far value and no nearest point, which is their
/// answer where the reach is the clamp and a placeholder for `meijster.rs` where it is not.
pub(super) fn row(input: RowInput, dist: &mut [f32], near: &mut [u32], sc: &mut BoundedScratch) -> usize {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: `row_avx2` needs only AVX2, which the CPU has (detected just above).
        return unsafe { row_avx2(input, dist, near, sc) };
    }
    row_in::<SSE2_LANES>(input, dist, near, sc)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn row_avx2(input: RowInput, dist: &mut [f32], near: &mut [u32], sc: &mut BoundedScratch) -> usize {
    row_in::<AVX2_LANES>(input, dist, near, sc)
}

/// The row stage in blocks of `L` pixels (inlined into each instruction set's entry).
#[inline(always)]
fn row_in<const L: usize>(
    input: RowInput,
    dist: &mut [f32],
    near: &mut [u32],
    sc: &mut BoundedScratch,
) -> usize {
    let RowInput { walls, win, clamp, cols, ly } = input;
    let d = clamp.min(MAX_REACH) as usize;
    let (ww, wh) = (win.width() as usize, win.height() as usize);
    let y = win.y0 as i32 + ly as i32;
    let row = &walls.bits()[y as usize * walls.width() as usize + win.x0 as usize..][..ww];
    let padded = ww.next_multiple_of(L) + 2 * d;
    let (base, opp) = (&mut sc.base[..padded], &mut sc.opp[..padded]);
    let kind = &mut sc.kind[..padded];
    let seeds = &mut sc.seeds[..];
    let y16 = y as i16;

    // Candidates: the window's columns (at d + x), then the padding (nothing, or the frame).
    // Plain 16-bit lane arithmetic, so the loop vectorises.
    for x0 in (0..ww).step_by(STRIP) {
        let n = STRIP.min(ww - x0);
        // Strip-major: the strip starting at column x0 holds wh rows of STRIP entries.
        let src = &cols[x0 * wh + ly * STRIP..][..n];
        let (b, o) = (&mut base[d + x0..][..n], &mut opp[d + x0..][..n]);
        let (k, s) = (&mut kind[d + x0..][..n], &mut seeds[d + x0..][..n]);
        let row = &row[x0..][..n];
        for i in 0..n {
            let ny = src[i].wrapping_sub(1) as i16;
            let m = -(row[i] as i16);
            // A column's seed counts if it is within the reach (its square cannot wrap then).
            let g = ny.wrapping_sub(y16).wrapping_abs() as u16;
            let within = src[i] != NONE16 && g <= d as u16;
            let key = if within { g.wrapping_mul(g) << SHIFT } else { FAR };
            o[i] = key as i16;
            b[i] = biased((key & !(m as u16)) as u32);
            k[i] = m;
            let x = win.x0 as i32 + (x0 + i) as i32;
            let (own, other) = (pack(x, ny as i32), pack(x, y));
            s[i] = if m == 0 { [own, other] } else { [other, own] };
        }
    }
    for pad in [0..d, d + ww..padded] {
        base[pad.clone()].fill(FAR_KEY);
        opp[pad.clone()].fill(0);
        kind[pad].fill(0);
    }
    // The frame is a wall column: distance 0 for free pixels, nothing for wall pixels.
    for (edge, x) in [(win.x0 == 0, d.wrapping_sub(1)), (win.x1 == walls.width(), d + ww)] {
        if edge && d > 0 {
            let frame = pack(win.x0 as i32 + x as i32 - d as i32, y);
            (base[x], opp[x], kind[x], seeds[x]) = (biased(0), FAR as i16, -1, [frame; 2]);
        }
    }

    let reach2 = (d * d) as u16;
    let far = d as f32;
    let mut beyond = 0;
    for x0 in (0..ww).step_by(L) {
        let n = L.min(ww - x0);
        let mask: &[i16; L] = kind[d + x0..][..L].try_into().unwrap_or(&[0; L]);
        let best = block_minimum(base, opp, x0, d, mask);
        // Distances branch-free (sqrtps), through a block-sized buffer for the last block.
        let mut e = [0f32; L];
        for ((e, &key), &m) in e.iter_mut().zip(&best).zip(mask) {
            let e2 = squared(key);
            let v = (e2.min(reach2) as f32).sqrt();
            *e = signed_value(m != 0, if e2 <= reach2 { v } else { far });
        }
        dist[x0..x0 + n].copy_from_slice(&e[..n]);
        // The seed the winning column (padded index) offers this pixel's kind.
        // (A window of constant length, so the index needs no bounds test.)
        let offered = &seeds[x0..][..L + OFFSETS];
        for ((out, &key), (i, &m)) in near[x0..x0 + n].iter_mut().zip(&best).zip(mask.iter().enumerate()) {
            let seed = offered[i + (key as usize & (OFFSETS - 1))][(m & 1) as usize];
            // NO_NEAR is all ones: or-ing a mask is a select without a branch.
            *out = seed | ((squared(key) > reach2) as u32).wrapping_neg();
        }
        beyond += best[..n].iter().filter(|&&key| squared(key) > reach2).count();
    }
    beyond
}

/// Best key for each pixel x0..x0 + L (kind masks in `mask`) over the columns within d,
/// visited by growing |dx| until no farther column can win.
#[inline(always)]
fn block_minimum<const L: usize>(
    base: &[i16],
    opp: &[i16],
    x0: usize,
    d: usize,
    mask: &[i16; L],
) -> [i16; L] {
    // Deep inside a wall or a cavern nothing within d can win: no column of the window has an
    // opposite pixel within d (opp is FAR, the largest opp, only then; padding has 0) and all
    // are of one kind (base is biased 0 for wall columns, FAR_KEY for free ones then), so every
    // candidate is FAR_KEY.
    let span = x0..x0 + L + 2 * d;
    let opp_min = opp[span.clone()].iter().fold(u16::MAX, |m, &o| m.min(o as u16));
    let (base_min, base_max) =
        base[span].iter().fold((i16::MAX, i16::MIN), |(lo, hi), &b| (lo.min(b), hi.max(b)));
    if opp_min == FAR && base_min == base_max {
        return [FAR_KEY; L];
    }
    // Above every key; the column at dx = 0 replaces it (its key never saturates: <= FAR + R).
    let mut best = [i16::MAX; L];
    for j in 0..=d {
        // The offset c = dx^2 << SHIFT | k of a column exceeds i16::MAX beyond |dx| = 22: it is
        // then added in two halves (saturating adds of non-negative terms compose).
        if j <= 22 {
            relax::<L, false>(&mut best, base, opp, x0, d - j, j * j, mask);
            if j > 0 {
                relax::<L, false>(&mut best, base, opp, x0, d + j, j * j, mask);
            }
        } else {
            relax::<L, true>(&mut best, base, opp, x0, d - j, j * j, mask);
            relax::<L, true>(&mut best, base, opp, x0, d + j, j * j, mask);
        }
        // Columns at |dx| > j give at least (j + 1)^2: strictly worse than every best below.
        let next = biased((((j + 1) * (j + 1)) << SHIFT) as u32);
        if best.iter().fold(i16::MIN, |m, &b| m.max(b)) < next {
            break;
        }
    }
    best
}

/// Offers column offset `k` (|dx|^2 = `dx2`) to every pixel of the block; `WIDE` where the
/// key's offset term needs two adds.
#[inline(always)]
fn relax<const L: usize, const WIDE: bool>(
    best: &mut [i16; L],
    base: &[i16],
    opp: &[i16],
    x0: usize,
    k: usize,
    dx2: usize,
    mask: &[i16; L],
) {
    let c = (dx2 << SHIFT) | k;
    let (c0, c1) = if WIDE { ((c / 2) as i16, (c - c / 2) as i16) } else { (c as i16, 0) };
    let a: &[i16; L] = base[x0 + k..][..L].try_into().unwrap_or(&[0; L]);
    let o: &[i16; L] = opp[x0 + k..][..L].try_into().unwrap_or(&[0; L]);
    for i in 0..L {
        let key = (a[i] ^ (o[i] & mask[i])).saturating_add(c0);
        best[i] = best[i].min(if WIDE { key.saturating_add(c1) } else { key });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::meijster::column_strip;
    use crate::field::wallmap::Rect;
    use crate::field::{UNCLAMPED, testmaps};

    /// The row stage as `row` runs it (AVX2 where the CPU has it) against the baseline's
    /// 32-pixel SSE2 blocks, bit for bit, on whole maps and inner windows (their padding and
    /// frame differ), at several clamps and widths that are not a multiple of either block.
    #[test]
    fn both_instruction_sets_give_the_same_rows() {
        // Without AVX2 `row` is the baseline build: nothing to compare.
        #[cfg(target_arch = "x86_64")]
        let has_avx2 = std::arch::is_x86_feature_detected!("avx2");
        #[cfg(not(target_arch = "x86_64"))]
        let has_avx2 = false;
        if !has_avx2 {
            eprintln!("skipped: this CPU has no AVX2 build of the row stage to compare");
            return;
        }
        let mut pixels = 0;
        // Unclamped, the stage runs at its full reach (the WIDE offsets included) and leaves
        // some pixels beyond it; both builds must leave the same ones.
        for (seed, clamp, w, h) in
            [(1, MAX_REACH, 203, 77), (2, 5, 130, 40), (3, 1, 97, 33), (4, UNCLAMPED, 230, 90)]
        {
            let walls =
                if clamp == UNCLAMPED { testmaps::synthetic(w, h) } else { testmaps::cave(w, h, seed) };
            for win in [Rect::new(0, 0, w, h), Rect::new(7, 3, w - 11, h - 5)] {
                let (ww, wh) = (win.width() as usize, win.height() as usize);
                let mut cols = vec![NONE16; ww.div_ceil(STRIP) * wh * STRIP];
                for (strip, out) in cols.chunks_mut(wh * STRIP).enumerate() {
                    column_strip(&walls, win, clamp, strip, out);
                }
                let mut sc = BoundedScratch::default();
                sc.reserve(ww);
                for ly in 0..wh {
                    let (mut dist, mut near) = (vec![0f32; ww], vec![0u32; ww]);
                    let input = RowInput { walls: &walls, win, clamp, cols: &cols, ly };
                    let beyond = row(input, &mut dist, &mut near, &mut sc);
                    let (mut dist32, mut near32) = (vec![0f32; ww], vec![0u32; ww]);
                    assert_eq!(beyond, row_in::<SSE2_LANES>(input, &mut dist32, &mut near32, &mut sc));
                    assert_eq!(beyond, near.iter().filter(|&&n| n == NO_NEAR).count());
                    assert_eq!(
                        dist.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                        dist32.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
                    );
                    assert_eq!(near, near32, "seed {seed}, clamp {clamp}, window {win:?}, row {ly}");
                    pixels += near.iter().filter(|&&n| n != NO_NEAR).count();
                }
            }
        }
        // Most pixels have a seed within the clamp (the comparison is not of empty rows).
        assert!(pixels > 20_000, "{pixels} pixels with a nearest point");
    }
}
