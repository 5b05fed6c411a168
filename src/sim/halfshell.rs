//! Half-shell pair traversal shared by the contact and heat stages (the seed's "same algorithm
//! we use for force of repulsion" for heat; Newton's third law as in molecular dynamics'
//! half neighbour lists). The particles are cut into fixed blocks of sorted indices whose size
//! depends on the particle count only (`block_size`). Inside a block every pair is visited once
//! and both sides take their share; a pair across a block boundary is visited by each block for
//! its own particle. A block writes only its own slots, so between blocks this is a gather, and
//! because the blocks never depend on the thread count, neither does any sum. Kernels sum their
//! floats in f64 where the order of arrival would otherwise show in the last bits.

use super::config::Parallelism;
use super::grid::{Grid, Hot, RowCache};
use super::near4::near_mask;
use super::par::for_blocks;

/// Particles per block: a sixteenth of them, so that threads have blocks to share (small
/// scenes too), but at least 1,024, several cell rows, so that most pairs are inside one block
/// (a pair across a boundary costs twice).
fn block_size(n: usize) -> usize {
    (n / 16).clamp(1024, 32_768)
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
    fn me(&self, k: usize) -> Self::Me;
    /// What the distance test reads of `me`.
    fn hot<'m>(&self, me: &'m Self::Me) -> &'m Hot;
    /// `me` needs no pairs when no awake particle is near (a sleeper, for the contact stage:
    /// sleep.rs); its sum then stays empty.
    fn rests(&self, me: &Self::Me) -> bool;
    /// The pair of `me` with sorted index `j` (its `Hot` given); `None` if they do not interact.
    fn pair(&self, me: &Self::Me, j: usize, h: &Hot) -> Option<Self::Hit>;
    /// Adds the hit to `me`'s side.
    fn mine(&self, me: &Self::Me, acc: &mut Self::Acc, hit: &Self::Hit);
    /// Adds the hit to the other side (the reaction).
    fn theirs(&self, me: &Self::Me, acc: &mut Self::Acc, hit: &Self::Hit);
    /// Merges `me`'s own sum into what earlier particles of the block gave it.
    fn merge(&self, acc: &mut Self::Acc, mine: Self::Acc);
    /// The output of sorted index `k` from its complete sum.
    fn finish(&self, k: usize, acc: &Self::Acc) -> Self::Out;
}

/// Visits the pairs of `lo..hi` with `me`; with `SYM` the other side (inside the block whose
/// accumulators `out` start at sorted index `s`) gets its share too.
#[inline(always)]
fn visit<K: PairKernel, const SYM: bool>(
    kernel: &K,
    g: &Grid,
    me: &K::Me,
    (lo, hi): (usize, usize),
    mine: &mut K::Acc,
    out: &mut [K::Acc],
    s: usize,
) {
    // Four candidates per distance test (near4.rs); the grid pads `hot` with never-near
    // entries, so a group may run past `hi` and the mask drops what lies beyond.
    let mut j = lo;
    while j < hi {
        let group = g.hot[j..j + 4].try_into().expect("four candidates");
        let valid = (1u32 << (hi - j).min(4)) - 1;
        let mut bits = near_mask(kernel.hot(me), group, K::BY_REACH) & valid;
        while bits != 0 {
            let k = j + bits.trailing_zeros() as usize;
            bits &= bits - 1;
            if let Some(hit) = kernel.pair(me, k, &g.hot[k]) {
                kernel.mine(me, mine, &hit);
                if SYM {
                    kernel.theirs(me, &mut out[k - s], &hit);
                }
            }
        }
        j += 4;
    }
}

/// Runs `kernel` over every pair within the grid's neighbour rows; `out[k]` ends as the
/// finished sum of sorted index `k`'s pairs (`acc` is the scratch of the sums). A block's sums
/// are complete when the block ends (it visits its cross-block pairs itself), so each block
/// finishes its own particles: no second pass.
pub fn run<K: PairKernel>(
    g: &Grid,
    par: Parallelism,
    kernel: &K,
    acc: &mut Vec<K::Acc>,
    out: &mut Vec<K::Out>,
) {
    let n = g.len();
    acc.resize(n, K::Acc::default());
    out.resize(n, K::Out::default());
    let data = (acc.as_mut_slice(), out.as_mut_slice());
    for_blocks(par, block_size(n), data, |s, (acc, out): (&mut [K::Acc], &mut [K::Out])| {
        let e = s + acc.len();
        acc.fill(K::Acc::default());
        let mut cache = RowCache::default();
        for k in s..e {
            let me = kernel.me(k);
            let [up, left, right, down] = g.neighbours_cached(k, &mut cache);
            if cache.dormant() && kernel.rests(&me) {
                // Nothing awake within reach: no particle of the block paired with `k` either.
                continue;
            }
            let mut mine = K::Acc::default();
            // Lower indices inside the block were paired with `k` when they were `me`.
            visit::<K, false>(kernel, g, &me, (up.0, up.1.min(s)), &mut mine, acc, s);
            visit::<K, false>(kernel, g, &me, (left.0, left.1.min(s)), &mut mine, acc, s);
            visit::<K, true>(kernel, g, &me, (right.0, right.1.min(e)), &mut mine, acc, s);
            visit::<K, false>(kernel, g, &me, (right.0.max(e), right.1), &mut mine, acc, s);
            visit::<K, true>(kernel, g, &me, (down.0, down.1.min(e)), &mut mine, acc, s);
            visit::<K, false>(kernel, g, &me, (down.0.max(e), down.1), &mut mine, acc, s);
            kernel.merge(&mut acc[k - s], mine);
        }
        for (k, (o, a)) in (s..).zip(out.iter_mut().zip(acc.iter())) {
            *o = kernel.finish(k, a);
        }
    });
}
