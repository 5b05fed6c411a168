//! Half-shell pair traversal shared by the contact and heat stages (the seed's "same algorithm
//! we use for force of repulsion" for heat; Newton's third law as in molecular dynamics'
//! half neighbour lists). The particles are cut into fixed blocks of sorted indices whose size
//! depends on the particle count only (`block_size`). A pair inside a block or across the
//! boundary to the next block is visited once and both sides take their share; the blocks run
//! in two rounds (even, then odd) so that no two running blocks write the same sums (`run`).
//! Because the blocks and rounds never depend on the thread count, neither does any sum.
//! Kernels sum their floats in f64 where the order of arrival would otherwise show in the last
//! bits.

use super::config::Parallelism;
use super::grid::{Cell, Grid, HOT_PAD, Hot, HotView};
use super::near4::{Near4, PairGeometry, Probe};
use super::par::for_blocks;

/// Particles per block: a thirty-second of them, so that each round has sixteen pairs of blocks
/// for the threads to share (measured against a sixteenth: the contact stage 3–7 % faster at 2
/// threads, the same at 1), but at least 1,024, several cell rows, so that few pairs skip a
/// whole block (such a pair is computed from both sides).
fn block_size(n: usize) -> usize {
    (n / 32).clamp(1024, 32_768)
}

/// A pairwise stage: what it reads of one particle, what a pair gives, how it accumulates.
pub trait PairKernel: Sync {
    /// Per-particle accumulator (what the stage sums).
    type Acc: Copy + Default + Send;
    /// What the stage gives per particle once all its pairs are in.
    type Out: Copy + Default + Send;
    /// What the kernel reads of the particle whose pairs are visited.
    type Me;
    /// What one interacting pair gives.
    type Hit;
    /// Candidates are near within the sum of reaches (else of radii).
    const BY_REACH: bool;
    /// The pair law needs the pair's unit direction (else its distance only).
    const NORMALS: bool;
    /// Sorted index `k` as the kernel sees it (`hot`: the grid's lanes, cut once per block).
    fn me(&self, hot: &HotView, k: usize) -> Self::Me;
    /// What the distance test reads of `me`.
    fn hot<'m>(&self, me: &'m Self::Me) -> &'m Hot;
    /// `me` needs no pairs, its sum then staying empty: for the contact stage a sleeper with
    /// nothing awake near (`dormant`: no awake particle in its 3x3 cells; sleep.rs), for the
    /// heat stage a particle in thermal equilibrium with all it reaches (`Grid::quiet`).
    fn rests(&self, me: &Self::Me, dormant: bool) -> bool;
    /// The pair of `me` with the near candidate of sorted index `j` (the pair's geometry
    /// given); `None` if they do not interact.
    ///
    /// # Safety
    ///
    /// `j` is a sorted index of the grid the pairs are run on (`j < grid.len()`), so the
    /// kernel may read the candidate's entries unchecked (`visit` checks no index).
    unsafe fn pair(&self, me: &Self::Me, j: usize, geo: PairGeometry) -> Option<Self::Hit>;
    /// Adds the hit to `me`'s side.
    fn mine(&self, me: &Self::Me, acc: &mut Self::Acc, hit: &Self::Hit);
    /// Adds the hit to the other side (the reaction).
    fn theirs(&self, me: &Self::Me, acc: &mut Self::Acc, hit: &Self::Hit);
    /// Merges `me`'s own sum into what earlier particles of the block gave it.
    fn merge(&self, acc: &mut Self::Acc, mine: Self::Acc);
    /// The output of sorted index `k` from its complete sum.
    fn finish(&self, k: usize, acc: &Self::Acc) -> Self::Out;
}

/// The lanes of a group of four that lie before the range's end, by how many do (at most 4).
const VALID: [u32; 5] = [0b0000, 0b0001, 0b0011, 0b0111, 0b1111];

/// Visits the pairs of `lo..hi` with `me`; with `SYM` the other side (inside the block whose
/// accumulators `out` start at sorted index `s`) gets its share too.
///
/// No index is checked here: per group and per hit, the checks were a tenth of the loops'
/// instructions, and checking each range instead cost more than that (most ranges hold one
/// group). The ranges come from the grid's cells, which lie inside the grid (`Cell`).
///
/// # Safety
///
/// `hi <= g.len()` for the grid `hot` is the view of (its lanes hold `HOT_PAD` entries more),
/// and with `SYM`, `s <= lo` and `hi <= s + out.len()`.
#[inline(always)]
unsafe fn visit<K: PairKernel, const SYM: bool>(
    kernel: &K,
    hot: &HotView,
    (me, probe): (&K::Me, &Probe),
    (lo, hi): (usize, usize),
    mine: &mut K::Acc,
    out: &mut [K::Acc],
    s: usize,
) {
    debug_assert!(lo >= hi || hi + HOT_PAD <= hot.len());
    debug_assert!(!SYM || lo >= hi || (s <= lo && hi <= s + out.len()));
    // Four candidates per distance test (near4.rs); the grid pads `hot` with never-near
    // entries, so a group may run past `hi` and the mask drops what lies beyond.
    let mut j = lo;
    while j < hi {
        // SAFETY: j + 4 <= hi + HOT_PAD <= hot.len() (the contract).
        let near = unsafe { Near4::test(probe, hot, j, K::BY_REACH) };
        let mut bits = near.bits & VALID[(hi - j).min(4)];
        if bits != 0 {
            let geo = near.geometry(K::NORMALS);
            while bits != 0 {
                let lane = bits.trailing_zeros() as usize;
                bits &= bits - 1;
                // The mask keeps only lanes before `hi`.
                let k = j + lane;
                // SAFETY: k < hi <= the grid's length (the contract).
                if let Some(hit) = unsafe { kernel.pair(me, k, geo.lane(lane)) } {
                    kernel.mine(me, mine, &hit);
                    if SYM {
                        // SAFETY: s <= lo <= k < hi <= s + out.len() (the contract).
                        kernel.theirs(me, unsafe { out.get_unchecked_mut(k - s) }, &hit);
                    }
                }
            }
        }
        j += 4;
    }
}

/// Runs `kernel` over every pair within the grid's neighbour rows; `out[k]` ends as the
/// finished sum of sorted index `k`'s pairs (`acc` is the scratch of the sums).
///
/// A pair inside a block, or across the boundary to the next block, is computed once, by the
/// block of its lower index, which writes both sides: so a block's pass writes its own and the
/// next block's sums. The even blocks run first, each with the block after it, then the odd
/// ones: no two blocks of a round touch the same sums, and the order in which sums receive
/// their terms is the same at any thread count. Only a pair that skips a whole block (a cell
/// row longer than a block) is visited from both sides, each taking its own share.
pub fn run<K: PairKernel>(
    g: &Grid,
    par: Parallelism,
    kernel: &K,
    acc: &mut Vec<K::Acc>,
    out: &mut Vec<K::Out>,
) {
    let n = g.len();
    let block = block_size(n);
    acc.resize(n, K::Acc::default());
    out.resize(n, K::Out::default());
    for round in 0..2 {
        let from = (round * block).min(n);
        let data = (&mut acc[from..], &mut out[from..]);
        for_blocks(par, 2 * block, data, |s, (sums, out): (&mut [K::Acc], &mut [K::Out])| {
            let s = from + s;
            if round == 0 {
                // The even round is the first to touch these sums.
                sums.fill(K::Acc::default());
            }
            visit_block(kernel, g, s, block, sums);
            // What is complete now: after the odd round, both blocks (the first of them was
            // given its share by the block before it in the even round); after the even
            // round, the first block only (no block before it).
            let done = if round == 1 {
                sums.len()
            } else if s == 0 {
                block.min(sums.len())
            } else {
                0
            };
            for (k, (o, a)) in (s..).zip(out[..done].iter_mut().zip(&sums[..done])) {
                *o = kernel.finish(k, a);
            }
        });
    }
}

/// The pairs of the block starting at sorted index `s`; `sums` are the sums of it and of the
/// block after it.
fn visit_block<K: PairKernel>(kernel: &K, g: &Grid, s: usize, block: usize, sums: &mut [K::Acc]) {
    #[cfg(target_arch = "x86_64")]
    if avx2() {
        // SAFETY: `visit_block_avx2` needs only AVX2, which the CPU has (`avx2`).
        return unsafe { visit_block_avx2(kernel, g, s, block, sums) };
    }
    visit_block_in(kernel, g, s, block, sums)
}

/// Whether the pair loops run their AVX2 build: where the CPU has AVX2, the same code compiled
/// with three-operand instructions (11 % fewer instructions in the pair stages, cachegrind on
/// `bench sim --quick`). Without FMA, which AVX2 does not include, every float operation is
/// the same IEEE operation, so both builds give the same bits (tests compare them).
#[cfg(target_arch = "x86_64")]
fn avx2() -> bool {
    #[cfg(test)]
    if tests::BASELINE_ONLY.load(std::sync::atomic::Ordering::Relaxed) {
        return false;
    }
    std::arch::is_x86_feature_detected!("avx2")
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn visit_block_avx2<K: PairKernel>(kernel: &K, g: &Grid, s: usize, block: usize, sums: &mut [K::Acc]) {
    visit_block_in(kernel, g, s, block, sums)
}

/// `visit_block` itself (inlined into each build).
#[inline(always)]
fn visit_block_in<K: PairKernel>(kernel: &K, g: &Grid, s: usize, block: usize, sums: &mut [K::Acc]) {
    let e = (s + block).min(g.len());
    // Pairs with the block before are that block's; pairs past the next block are visited
    // from both sides.
    let (before, past) = (s.saturating_sub(block), s + sums.len());
    let hot = g.hot.view();
    // Cell by cell: a cell's rows are looked up once for all its particles.
    let mut k = s;
    while k < e {
        let cell = g.cell_at(k);
        let end = cell.end.min(e);
        // Most cells lie inside the block pair with all three rows: then the pairs before the
        // block and past the next one are empty, and only the own row right of `k` and the
        // row below are visited, both with the other side's share. The two kinds of cell run
        // separate loops, so the inside loop carries none of the edge's clipped ranges.
        // (The rows' ranges follow one another in sorted order, so the whole 3x3 lies inside
        // when the row above starts inside and the row below ends inside.)
        let [up, _, down] = cell.rows;
        let bounds = (before, past);
        if up.0 >= before && down.1 <= past {
            for k in k..end {
                visit_particle::<K, true>(kernel, &hot, &cell, k, (s, bounds), sums);
            }
        } else {
            for k in k..end {
                visit_particle::<K, false>(kernel, &hot, &cell, k, (s, bounds), sums);
            }
        }
        k = end;
    }
}

/// The pairs of sorted index `k` of `cell` into its own sum, which is then merged into the
/// block's (which starts at `s`; `bounds`: the pairs before and past it, `visit_block_in`).
#[inline(always)]
fn visit_particle<K: PairKernel, const INSIDE: bool>(
    kernel: &K,
    hot: &HotView,
    cell: &Cell,
    k: usize,
    (s, (before, past)): (usize, (usize, usize)),
    sums: &mut [K::Acc],
) {
    let me = kernel.me(hot, k);
    if kernel.rests(&me, cell.dormant) {
        // Nothing within reach that its pairs would change.
        return;
    }
    let me = (&me, &Probe::new(kernel.hot(&me), K::BY_REACH));
    let [up, left, right, down] = cell.ranges(k);
    let mut mine = K::Acc::default();
    // SAFETY (every `visit`): the cell's ranges lie inside the grid (`Cell::rows`), and
    // `sums` holds the sums of s..past, with s <= k < e <= past (`visit_block_in`). The own
    // row right of `k` and the row below start after k; inside, they end at or before past
    // (`up.0 >= before && down.1 <= past`, and the rows follow one another); at the edge,
    // the ranges with the other side's share are clipped to past.
    unsafe {
        if INSIDE {
            visit::<K, true>(kernel, hot, me, right, &mut mine, sums, s);
            visit::<K, true>(kernel, hot, me, down, &mut mine, sums, s);
        } else {
            // Lower indices of this block were paired with `k` when they were `me`.
            visit::<K, false>(kernel, hot, me, (up.0, up.1.min(before)), &mut mine, sums, s);
            visit::<K, false>(kernel, hot, me, (left.0, left.1.min(before)), &mut mine, sums, s);
            visit::<K, true>(kernel, hot, me, (right.0, right.1.min(past)), &mut mine, sums, s);
            visit::<K, false>(kernel, hot, me, (right.0.max(past), right.1), &mut mine, sums, s);
            visit::<K, true>(kernel, hot, me, (down.0, down.1.min(past)), &mut mine, sums, s);
            visit::<K, false>(kernel, hot, me, (down.0.max(past), down.1), &mut mine, sums, s);
        }
    }
    kernel.merge(&mut sums[k - s], mine);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::scenes;
    use std::sync::atomic::{AtomicBool, Ordering};

    /// Makes the pair loops run their baseline build (a test running meanwhile still gets the
    /// same bits, only from the other build).
    pub(super) static BASELINE_ONLY: AtomicBool = AtomicBool::new(false);

    #[test]
    fn the_avx2_and_baseline_builds_give_the_same_state() {
        // Without AVX2 both runs would be the baseline build: nothing to compare.
        #[cfg(target_arch = "x86_64")]
        let has_avx2 = std::arch::is_x86_feature_detected!("avx2");
        #[cfg(not(target_arch = "x86_64"))]
        let has_avx2 = false;
        if !has_avx2 {
            eprintln!("skipped: this CPU has no AVX2 build of the pair loops to compare");
            return;
        }
        let run = |baseline: bool| {
            BASELINE_ONLY.store(baseline, Ordering::Relaxed);
            let mut s = scenes::mixing(3000);
            for _ in 0..40 {
                s.world.step();
            }
            BASELINE_ONLY.store(false, Ordering::Relaxed);
            s.world.state_hash()
        };
        assert_eq!(run(true), run(false));
    }

    /// Counts each particle's pairs: every pair must reach both its sides exactly once.
    struct Count;

    impl PairKernel for Count {
        type Acc = u32;
        type Out = u32;
        type Me = Hot;
        type Hit = ();
        const BY_REACH: bool = false;
        const NORMALS: bool = false;
        fn me(&self, hot: &HotView, k: usize) -> Hot {
            hot.get(k)
        }
        fn hot<'m>(&self, me: &'m Hot) -> &'m Hot {
            me
        }
        fn rests(&self, _: &Hot, _: bool) -> bool {
            false
        }
        unsafe fn pair(&self, _: &Hot, _: usize, _: PairGeometry) -> Option<()> {
            Some(())
        }
        fn mine(&self, _: &Hot, acc: &mut u32, _: &()) {
            *acc += 1;
        }
        fn theirs(&self, _: &Hot, acc: &mut u32, _: &()) {
            *acc += 1;
        }
        fn merge(&self, acc: &mut u32, mine: u32) {
            *acc += mine;
        }
        fn finish(&self, _: usize, acc: &u32) -> u32 {
            *acc
        }
    }

    /// Every pair of the grid within the sum of radii, by brute force (per particle).
    fn brute_force(g: &Grid) -> Vec<u32> {
        let hot: Vec<Hot> = (0..g.len()).map(|k| g.hot(k)).collect();
        let near = |a: &Hot, b: &Hot| {
            let (dx, dy) = (a.x - b.x, a.y - b.y);
            dx * dx + dy * dy < (a.radius + b.radius) * (a.radius + b.radius)
        };
        hot.iter()
            .enumerate()
            .map(|(i, a)| hot.iter().enumerate().filter(|&(j, b)| j != i && near(a, b)).count() as u32)
            .collect()
    }

    #[test]
    fn every_pair_reaches_both_sides_once_across_blocks_and_rounds() {
        // A deep column (cell rows much shorter than a block) and a wide sheet (cell rows longer
        // than a block, so pairs also skip whole blocks).
        for (layers, width) in [(60, 100), (10, 1000)] {
            let mut s = scenes::column(layers, width);
            for _ in 0..20 {
                s.world.step();
            }
            // A grid that reorders the store and one that sorts indices only.
            for (substep, reorder) in [(0, true), (1, false)] {
                s.world.grid_pass(substep, 4, reorder, false);
                let g = &s.world.grid;
                assert!(g.len() > 2 * block_size(g.len()), "several blocks");
                let want = brute_force(g);
                let pairs = want.iter().map(|&c| c as u64).sum::<u64>();
                assert!(pairs > 3 * g.len() as u64, "a packed scene: {pairs} pair sides");
                for par in [Parallelism::Serial, Parallelism::Rayon { chunk: 1024 }] {
                    let (mut acc, mut out) = (Vec::new(), Vec::new());
                    run(g, par, &Count, &mut acc, &mut out);
                    assert_eq!(out, want, "{layers}x{width}, substep {substep}, {par:?}");
                }
            }
        }
    }
}
