//! Fixed-size chunked loops over one or more output slices, serial or on rayon, chosen by one
//! switch (`Parallelism`). Each chunk gets its start index and its own disjoint slices, so a
//! stage can only write its own particles' slots (gather, DESIGN.md "Determinism"); the chunk
//! boundaries do not depend on the thread count, and no floats are reduced across chunks.
//! `for_blocks` is the same with a block size the stage picks, for stages whose sums depend on
//! where blocks end (contact.rs).

use super::config::Parallelism;

/// Something that can be split at an index into two disjoint halves: a `&mut [T]`, or a tuple
/// of them of equal length.
pub trait Split: Sized + Send {
    fn len(&self) -> usize;
    fn split(self, mid: usize) -> (Self, Self);
}

impl<T: Send> Split for &mut [T] {
    fn len(&self) -> usize {
        <[T]>::len(self)
    }
    fn split(self, mid: usize) -> (Self, Self) {
        self.split_at_mut(mid)
    }
}

/// Read-only inputs split the same way (for passes that only read the particles).
impl<T: Sync> Split for &[T] {
    fn len(&self) -> usize {
        <[T]>::len(self)
    }
    fn split(self, mid: usize) -> (Self, Self) {
        self.split_at(mid)
    }
}

impl<A: Split, B: Split> Split for (A, B) {
    fn len(&self) -> usize {
        debug_assert_eq!(self.0.len(), self.1.len(), "zipped slices differ in length");
        self.0.len()
    }
    fn split(self, mid: usize) -> (Self, Self) {
        let (a0, a1) = self.0.split(mid);
        let (b0, b1) = self.1.split(mid);
        ((a0, b0), (a1, b1))
    }
}

/// Calls `f(start, chunk)` for consecutive chunks of `chunk` elements (the last may be short).
pub fn for_chunks<S: Split, F: Fn(usize, S) + Sync>(par: Parallelism, data: S, f: F) {
    let chunk = match par {
        Parallelism::Serial => Parallelism::DEFAULT_CHUNK,
        Parallelism::Rayon { chunk } => chunk,
    };
    for_blocks(par, chunk, data, f);
}

/// `for_chunks` with a block size the stage chooses (the same in both modes): for stages whose
/// result depends on where the blocks end (contact sums pairs inside a block once), so serial
/// and parallel runs and every thread count see the same blocks.
pub fn for_blocks<S: Split, F: Fn(usize, S) + Sync>(par: Parallelism, block: usize, data: S, f: F) {
    let block = block.max(1);
    match par {
        Parallelism::Serial => {
            let (mut rest, mut start) = (data, 0);
            while rest.len() > block {
                let (head, tail) = rest.split(block);
                f(start, head);
                start += block;
                rest = tail;
            }
            f(start, rest);
        }
        Parallelism::Rayon { .. } => split_join(0, data, block, &f),
    }
}

/// Calls `f` on every item: on rayon, the items shared among the threads. (For a few items of
/// uneven work that each write only their own data, such as the bands of counting_sort.rs.)
pub fn for_each<T: Send, F: Fn(&mut T) + Sync>(par: Parallelism, items: &mut [T], f: F) {
    match par {
        Parallelism::Serial => items.iter_mut().for_each(f),
        Parallelism::Rayon { .. } => {
            use rayon::prelude::*;
            items.par_iter_mut().with_max_len(1).for_each(&f);
        }
    }
}

fn split_join<S: Split, F: Fn(usize, S) + Sync>(start: usize, data: S, chunk: usize, f: &F) {
    let n = data.len();
    if n <= chunk {
        f(start, data);
        return;
    }
    let mid = n.div_ceil(chunk) / 2 * chunk;
    let (a, b) = data.split(mid);
    rayon::join(|| split_join(start, a, chunk, f), || split_join(start + mid, b, chunk, f));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chunks_cover_every_index_once_in_both_modes() {
        for par in [Parallelism::Serial, Parallelism::Rayon { chunk: 7 }] {
            let mut a = vec![0usize; 100];
            let mut b = vec![0usize; 100];
            for_chunks(
                par,
                (a.as_mut_slice(), b.as_mut_slice()),
                |s, (x, y): (&mut [usize], &mut [usize])| {
                    for k in 0..x.len() {
                        x[k] += s + k;
                        y[k] += 1;
                    }
                },
            );
            assert!(a.iter().enumerate().all(|(i, v)| *v == i));
            assert!(b.iter().all(|v| *v == 1));
        }
    }
}
