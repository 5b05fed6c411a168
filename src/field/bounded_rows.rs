//! Row stage of the exact signed EDT for small clamps (D <= 16): a brute-force minimum over the
//! columns within D, in i16 SIMD lanes, instead of Meijster's lower envelope.
//!
//! Source: T. Saito, J.-I. Toriwaki, "New algorithms for Euclidean distance transformation of
//! an n-dimensional digitized picture with applications" (Pattern Recognition 27(11), 1994):
//! after a column pass giving each pixel's vertical distance g to the nearest seed, the squared
//! distance is `min over x' of (x - x')^2 + g(x')^2`. Saito and Toriwaki bound that search by
//! the distances found so far; here the clamp bounds it: a seed within D lies in a column
//! within D, so only 2D + 1 columns matter, and with D = 16 every candidate fits an i16 key
//! `(dx^2 + g^2) << 6 | (column offset)` (saturating at i16::MAX, still "beyond D"; SSE2 has
//! signed 16-bit min and saturating add). One `min` per candidate then finds the smallest squared distance and, among ties, the
//! smallest column, i.e. the canonical nearest point (the column pass already prefers the upper
//! row). Columns are visited by growing |dx|, and a block of pixels stops as soon as every
//! pixel's best is below the next dx^2 (Saito–Toriwaki's pruning, by block so it stays SIMD):
//! near walls that is after a few columns. No per-run hull and no divisions. Measured at 1024^2
//! (BENCH.txt): on the cave map, whose rows split into many short runs, about 7 % fewer
//! instructions and about 40 % less time than the envelope (fewer mispredicted branches); on
//! the synthetic map (long runs, big open areas) the envelope is cheaper.
//!
//! Signed in one go, like `meijster.rs`: the column pass stores per pixel its nearest opposite
//! pixel in the column. For the distance to the walls, a wall column contributes g = 0 (the
//! pixel itself) and a free column its stored g; for the distance to free space the other way
//! round. With `base` the first and `opp` the stored g (their xor), a pixel's candidate is
//! `base ^ (opp & kind mask)`: one array pair serves both kinds. Columns outside the window
//! contribute nothing, except the virtual wall frame where the window touches a map edge.

use super::meijster::{NONE16, RowInput, STRIP};
use super::signed::{NO_NEAR, pack, signed_value};

/// Largest clamp this stage handles: (D + 1)^2 + D^2 = 545 keys saturate at i16::MAX, which
/// still reads as beyond D^2 = 256.
pub(super) const MAX_CLAMP: u32 = 16;
/// Bits of the key below the squared distance: the column offset 0..=2D (< 64).
const SHIFT: u32 = 6;
/// Key for "no opposite pixel within D" (g^2 = 17^2 > D^2 for every D <= 16).
const FAR_KEY: i16 = (((MAX_CLAMP + 1) * (MAX_CLAMP + 1)) << SHIFT) as i16;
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
    /// The row of the column's nearest opposite pixel (this row for the padding and the frame):
    /// the seed the column offers a pixel of its own kind; to a pixel of the other kind it
    /// offers its own pixel, in this row.
    opp_row: Vec<i16>,
}

impl BoundedScratch {
    pub(super) fn reserve(&mut self, ww: usize) {
        let padded = ww.next_multiple_of(AVX2_LANES) + 2 * MAX_CLAMP as usize;
        self.base.resize(padded, FAR_KEY);
        self.opp.resize(padded, 0);
        self.kind.resize(padded, 0);
        self.opp_row.resize(padded, 0);
    }
}

/// Row stage for window row `ly` with clamp `clamp` (<= MAX_CLAMP), from the strip-major column
/// pass `cols` of `meijster.rs`: in AVX2 where the CPU has it (integer lanes, so the result is
/// the same bit for bit; measured at 1024^2 on the cave map, the clamped transform about 20 %
/// faster), else in the baseline's SSE2.
pub(super) fn row(input: RowInput, dist: &mut [f32], near: &mut [u32], sc: &mut BoundedScratch) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: `row_avx2` needs only AVX2, which the CPU has (detected just above).
        return unsafe { row_avx2(input, dist, near, sc) };
    }
    row_in::<SSE2_LANES>(input, dist, near, sc)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn row_avx2(input: RowInput, dist: &mut [f32], near: &mut [u32], sc: &mut BoundedScratch) {
    row_in::<AVX2_LANES>(input, dist, near, sc)
}

/// The row stage in blocks of `L` pixels (inlined into each instruction set's entry).
#[inline(always)]
fn row_in<const L: usize>(input: RowInput, dist: &mut [f32], near: &mut [u32], sc: &mut BoundedScratch) {
    let RowInput { walls, win, clamp, cols, ly } = input;
    debug_assert!(clamp <= MAX_CLAMP);
    let (ww, wh, d) = (win.width() as usize, win.height() as usize, clamp as usize);
    let y = win.y0 as i32 + ly as i32;
    let row = &walls.bits()[y as usize * walls.width() as usize + win.x0 as usize..][..ww];
    let padded = ww.next_multiple_of(L) + 2 * d;
    let (base, opp) = (&mut sc.base[..padded], &mut sc.opp[..padded]);
    let kind = &mut sc.kind[..padded];
    let opp_row = &mut sc.opp_row[..padded];
    let y16 = y as i16;

    // Candidates: the window's columns (at d + x), then the padding (nothing, or the frame).
    // Plain i16 lane arithmetic, so the loop vectorises.
    for x0 in (0..ww).step_by(STRIP) {
        let n = STRIP.min(ww - x0);
        // Strip-major: the strip starting at column x0 holds wh rows of STRIP entries.
        let src = &cols[x0 * wh + ly * STRIP..][..n];
        let (b, o) = (&mut base[d + x0..][..n], &mut opp[d + x0..][..n]);
        let (k, r) = (&mut kind[d + x0..][..n], &mut opp_row[d + x0..][..n]);
        for i in 0..n {
            let ny = src[i].wrapping_sub(1) as i16;
            let m = -(row[x0 + i] as i16);
            // g <= D where there is an opposite pixel; its square cannot wrap then.
            let g = ny.wrapping_sub(y16).wrapping_abs();
            o[i] = if src[i] == NONE16 { FAR_KEY } else { g.wrapping_mul(g) << SHIFT };
            b[i] = o[i] & !m;
            k[i] = m;
            r[i] = ny;
        }
    }
    for pad in [0..d, d + ww..padded] {
        base[pad.clone()].fill(FAR_KEY);
        opp[pad.clone()].fill(0);
        kind[pad.clone()].fill(0);
        opp_row[pad].fill(y16);
    }
    // The frame is a wall column: distance 0 for free pixels, nothing for wall pixels.
    for (edge, x) in [(win.x0 == 0, d.wrapping_sub(1)), (win.x1 == walls.width(), d + ww)] {
        if edge && d > 0 {
            (base[x], opp[x], kind[x], opp_row[x]) = (0, FAR_KEY, -1, y16);
        }
    }

    let clamp2 = (d * d) as i16;
    let far = clamp as f32;
    for x0 in (0..ww).step_by(L) {
        let n = L.min(ww - x0);
        let mask: &[i16; L] = kind[d + x0..][..L].try_into().unwrap_or(&[0; L]);
        let best = block_minimum(base, opp, x0, d, mask);
        // Distances branch-free (sqrtps), through a block-sized buffer for the last block.
        let mut e = [0f32; L];
        for ((e, &key), &m) in e.iter_mut().zip(&best).zip(mask) {
            let e2 = key >> SHIFT;
            let v = (e2.min(clamp2) as f32).sqrt();
            *e = signed_value(m != 0, if e2 <= clamp2 { v } else { far });
        }
        dist[x0..x0 + n].copy_from_slice(&e[..n]);
        // The winning column (padded index) and the row of the seed it offers this pixel's
        // kind: its opposite pixel's if it is of the pixel's kind, else its own, in this row
        // (a select, as a kind comparison would be a data-dependent branch).
        for ((out, &key), (i, &m)) in near[x0..x0 + n].iter_mut().zip(&best).zip(mask.iter().enumerate()) {
            let xs = x0 + i + (key & ((1 << SHIFT) - 1)) as usize;
            let same = !(kind[xs] ^ m);
            let yy = (opp_row[xs] & same) | (y16 & !same);
            let seed = pack(win.x0 as i32 + xs as i32 - d as i32, yy as i32);
            *out = if key >> SHIFT > clamp2 { NO_NEAR } else { seed };
        }
    }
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
    // opposite pixel within d (opp is FAR_KEY only then; padding has 0) and all are of one kind
    // (base is 0 for wall columns, FAR_KEY for free ones then), so every candidate is FAR_KEY.
    let span = x0..x0 + L + 2 * d;
    let opp_min = opp[span.clone()].iter().fold(i16::MAX, |m, &o| m.min(o));
    let (base_min, base_max) =
        base[span].iter().fold((i16::MAX, i16::MIN), |(lo, hi), &b| (lo.min(b), hi.max(b)));
    if opp_min == FAR_KEY && base_min == base_max {
        return [FAR_KEY; L];
    }
    // Above every key; the column at dx = 0 replaces it (its key never saturates: <= 18512).
    let mut best = [i16::MAX; L];
    for j in 0..=d {
        relax(&mut best, base, opp, x0, d - j, j * j, mask);
        if j > 0 {
            relax(&mut best, base, opp, x0, d + j, j * j, mask);
        }
        // Columns at |dx| > j give at least (j + 1)^2: strictly worse than every best below.
        let next = (((j + 1) * (j + 1)) << SHIFT) as i16;
        if best.iter().fold(i16::MIN, |m, &b| m.max(b)) < next {
            break;
        }
    }
    best
}

/// Offers column offset `k` (|dx|^2 = `dx2`) to every pixel of the block.
#[inline(always)]
fn relax<const L: usize>(
    best: &mut [i16; L],
    base: &[i16],
    opp: &[i16],
    x0: usize,
    k: usize,
    dx2: usize,
    mask: &[i16; L],
) {
    let c = ((dx2 << SHIFT) | k) as i16;
    let a: &[i16; L] = base[x0 + k..][..L].try_into().unwrap_or(&[0; L]);
    let o: &[i16; L] = opp[x0 + k..][..L].try_into().unwrap_or(&[0; L]);
    for i in 0..L {
        best[i] = best[i].min((a[i] ^ (o[i] & mask[i])).saturating_add(c));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::meijster::column_strip;
    use crate::field::testmaps;
    use crate::field::wallmap::Rect;

    /// The row stage as `row` runs it (AVX2 where the CPU has it) against the baseline's
    /// 32-pixel SSE2 blocks, bit for bit, on whole maps and inner windows (their padding and
    /// frame differ), at several clamps and widths that are not a multiple of either block.
    #[test]
    fn both_instruction_sets_give_the_same_rows() {
        let mut pixels = 0;
        for (seed, clamp, w, h) in [(1, MAX_CLAMP, 203, 77), (2, 5, 130, 40), (3, 1, 97, 33)] {
            let walls = testmaps::cave(w, h, seed);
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
                    row(input, &mut dist, &mut near, &mut sc);
                    let (mut dist32, mut near32) = (vec![0f32; ww], vec![0u32; ww]);
                    row_in::<SSE2_LANES>(input, &mut dist32, &mut near32, &mut sc);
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
