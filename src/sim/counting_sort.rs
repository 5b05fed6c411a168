//! The grid stage's stable counting sort of the particles by cell key (grid.rs), in parallel by
//! bands of cells. Every band scans all the keys in slot order but counts, sums and places only
//! the particles whose keys fall in its own cells: so a cell's particles keep their slot order,
//! and a band writes only its cells' starts and its own run of sorted indices (and the inverse
//! entries of its particles, which no other band has). Each particle lands where a serial
//! counting sort would put it, wherever the bands are cut: the cuts only balance the work, and
//! the result is the same at any thread count.
//!
//! The store is kept nearly in cell order (grid.rs reorders it every few ticks), so the key of
//! slot i has about i particles below it: the cuts are found by bisection over the slots
//! (`cut`), and each band's keys come mostly in one run of slots, which keeps the band test's
//! branch predictable.

use super::config::Parallelism;
use super::par;
use std::sync::atomic::{AtomicU32, Ordering};

/// A band needs this many particles to be worth its own scan of every key.
const BAND_PARTICLES: usize = 4096;

/// The sort's output: `start[c]..start[c + 1]` are the sorted indices of cell c, `perm` maps a
/// sorted index to its slot and `inv` a slot to its sorted index.
pub struct CellOrder<'a> {
    pub start: &'a mut Vec<u32>,
    pub perm: &'a mut Vec<u32>,
    pub inv: &'a mut Vec<u32>,
}

/// Sorts the slots by `keys` (each below `cells`), stably, in one band per thread (one band
/// when serial or when there are few particles).
pub fn sort(keys: &[u32], cells: usize, out: CellOrder, p: Parallelism) {
    let bands = match p {
        Parallelism::Serial => 1,
        Parallelism::Rayon { .. } => rayon::current_num_threads().min(keys.len() / BAND_PARTICLES),
    };
    sort_in_bands(keys, cells, bands.max(1), out, p);
}

/// `sort` with a given number of bands.
fn sort_in_bands(keys: &[u32], cells: usize, bands: usize, out: CellOrder, p: Parallelism) {
    let n = keys.len();
    out.start.resize(cells + 1, 0);
    out.perm.resize(n, 0);
    out.inv.resize(n, 0);
    // Cell c's count, then its start, then (as its cursor) the start of cell c + 1, is kept in
    // `start[c + 1]`: when the band is placed, `start` is the table of cell starts.
    let (first, counts) = out.start.split_at_mut(1);
    first[0] = 0;
    let mut bands = cut(keys, cells, bands, counts);
    par::for_each(p, &mut bands, |b| b.count(keys));
    let mut perm: &mut [u32] = out.perm;
    let mut placing = Vec::with_capacity(bands.len());
    let mut offset = 0;
    for band in bands {
        let (mine, rest) = perm.split_at_mut(band.total as usize);
        perm = rest;
        let len = mine.len() as u32;
        placing.push((band, mine, offset));
        offset += len;
    }
    let inv = atomic(out.inv);
    par::for_each(p, &mut placing, |(band, perm, offset)| band.place(keys, *offset, perm, inv));
}

/// `inv` as atomics, so that the bands can each store their own particles' entries (relaxed
/// stores, plain moves on x86_64 and aarch64; no band stores an entry another band stores).
fn atomic(inv: &mut [u32]) -> &[AtomicU32] {
    const _: () = assert!(align_of::<AtomicU32>() == align_of::<u32>());
    // SAFETY: AtomicU32 has the size and bit validity of u32, and the alignment (checked
    // above); the exclusive borrow of `inv` lasts as long as the atomic view.
    unsafe { &*(inv as *mut [u32] as *const [AtomicU32]) }
}

/// The cells of one band, `first..end`, and their entries of `start` (shifted by one).
struct Band<'a> {
    first: u32,
    counts: &'a mut [u32],
    /// Particles in the band, once counted.
    total: u32,
}

/// Cuts the cells into `bands` bands of about equal work, at the keys of slots found by
/// bisection. Up to a key, the work is its cells' (zeroed and summed) and its particles'
/// (counted and placed), a particle's work taken as `PARTICLE_WORK` cells'; as the keys are
/// nearly sorted, the particles below the key of slot i are about i.
fn cut<'a>(keys: &[u32], cells: usize, bands: usize, mut counts: &'a mut [u32]) -> Vec<Band<'a>> {
    const PARTICLE_WORK: u64 = 8;
    let n = keys.len();
    let work = |i: usize| PARTICLE_WORK * i as u64 + keys[i] as u64;
    let total = PARTICLE_WORK * n as u64 + cells as u64;
    let mut out = Vec::with_capacity(bands);
    let mut first = 0;
    for b in 1..=bands {
        let target = total * b as u64 / bands as u64;
        let (mut lo, mut hi) = (0, n);
        while lo < hi {
            let mid = (lo + hi) / 2;
            if work(mid) < target { lo = mid + 1 } else { hi = mid }
        }
        let end = if b == bands || lo == n { cells } else { (keys[lo] as usize).clamp(first, cells) };
        let (mine, rest) = counts.split_at_mut(end - first);
        counts = rest;
        out.push(Band { first: first as u32, counts: mine, total: 0 });
        first = end;
    }
    out
}

impl Band<'_> {
    /// Counts the band's particles per cell.
    fn count(&mut self, keys: &[u32]) {
        let counts = &mut *self.counts;
        counts.fill(0);
        let mut total = 0;
        for &k in keys {
            // Keys below the band wrap around to far above it: one comparison.
            let c = k.wrapping_sub(self.first) as usize;
            if c < counts.len() {
                counts[c] += 1;
                total += 1;
            }
        }
        self.total = total;
    }

    /// Turns the counts into cell starts, the band's run of sorted indices `perm` beginning at
    /// sorted index `offset`, and places the band's particles there in slot order.
    fn place(&mut self, keys: &[u32], offset: u32, perm: &mut [u32], inv: &[AtomicU32]) {
        let counts = &mut *self.counts;
        // The running sum stays in a register (adding each entry to the one before it waited on
        // that store, cell after cell).
        let mut sum = offset;
        for x in counts.iter_mut() {
            (*x, sum) = (sum, sum + *x);
        }
        // Each cell's cursor ends at the start of the next cell.
        for (i, &k) in keys.iter().enumerate() {
            let c = k.wrapping_sub(self.first) as usize;
            if c < counts.len() {
                let at = counts[c];
                counts[c] += 1;
                perm[(at - offset) as usize] = i as u32;
                inv[i].store(at, Ordering::Relaxed);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The stable sort by key, done plainly.
    fn reference(keys: &[u32], cells: usize) -> (Vec<u32>, Vec<u32>, Vec<u32>) {
        let mut perm: Vec<u32> = (0..keys.len() as u32).collect();
        perm.sort_by_key(|&i| keys[i as usize]);
        let mut inv = vec![0; keys.len()];
        for (k, &i) in perm.iter().enumerate() {
            inv[i as usize] = k as u32;
        }
        let start = (0..=cells as u32).map(|c| keys.iter().filter(|&&k| k < c).count() as u32).collect();
        (start, perm, inv)
    }

    fn sorted(keys: &[u32], cells: usize, bands: usize, p: Parallelism) -> (Vec<u32>, Vec<u32>, Vec<u32>) {
        // Stale contents from a larger sort must not show.
        let (mut start, mut perm, mut inv) = (vec![7; cells + 9], vec![7; keys.len() + 5], vec![7; 3]);
        start.truncate(cells / 2);
        perm.truncate(keys.len());
        sort_in_bands(keys, cells, bands, CellOrder { start: &mut start, perm: &mut perm, inv: &mut inv }, p);
        (start, perm, inv)
    }

    #[test]
    fn every_band_count_gives_the_stable_sort() {
        let cells = 500;
        // Nearly sorted keys with runs of equal ones and strays, as the grid sees them, plus keys
        // in the first and the last cell; and keys that all fall in one cell.
        let mut near: Vec<u32> =
            (0..3000u32).map(|i| (i / 7 + (i.wrapping_mul(2_654_435_761) >> 29) % 5) % 499).collect();
        near.extend([0, 499, 0, 499, 250]);
        let one = vec![123u32; 700];
        for keys in [near, one, Vec::new()] {
            let want = reference(&keys, cells);
            for bands in [1, 2, 3, 5, 16] {
                for p in [Parallelism::Serial, Parallelism::Rayon { chunk: 64 }] {
                    assert!(
                        sorted(&keys, cells, bands, p) == want,
                        "{} keys, {bands} bands, {p:?}",
                        keys.len()
                    );
                }
            }
        }
    }

    #[test]
    fn the_sort_is_the_same_at_any_thread_count() {
        let keys: Vec<u32> =
            (0..40_000u32).map(|i| (i / 3 + (i.wrapping_mul(2_654_435_761) >> 27) % 40) % 20_000).collect();
        let want = reference(&keys, 20_000);
        for threads in [1, 2, 3, 8] {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build();
            let got = pool.unwrap_or_else(|e| panic!("thread pool: {e}")).install(|| {
                let (mut start, mut perm, mut inv) = (Vec::new(), Vec::new(), Vec::new());
                let out = CellOrder { start: &mut start, perm: &mut perm, inv: &mut inv };
                sort(&keys, 20_000, out, Parallelism::Rayon { chunk: 1024 });
                (start, perm, inv)
            });
            assert!(got == want, "{threads} threads");
        }
    }
}
