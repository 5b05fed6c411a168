//! Grid stage: stable counting sort of the particles by cell, cell size = the largest interaction
//! diameter of the substep (NUMERICS "Speed reference": one diameter, not the seed's coarse 44x28
//! grid, which costs about 5x): the largest contact diameter present, or on the heat substep the
//! largest reach. A ring of cells that stays empty surrounds the map, so a cell's three
//! neighbour rows need no clamping. At the first substep of every fourth tick the particle
//! arrays themselves are reordered by cell (and the handles repointed); other substeps sort an
//! index permutation only (step.rs, `REORDER_TICKS`), and the contact stages read a compact,
//! cell-ordered copy of what they need (`Hot` for the distance test of every candidate, `Cold`
//! for touching pairs), so the three neighbour rows of a particle are contiguous ranges. All of
//! it is deterministic: a stable sort of integer keys (the keys in parallel chunks, the sort in
//! bands of cells that each place only their own cells' particles, counting_sort.rs), then the
//! bodies gathered into cell order in parallel chunks. The reaches and temperatures, which only
//! the heat pass reads, are gathered only on the substeps that run it (`GridInput::heat_terms`).
//! The grid covers the cells from the first to the last that holds a particle, not the whole
//! map: the empty rest of a level's map is not counted and summed on every substep.

use super::config::Parallelism;
use super::counting_sort::{self, CellOrder};
use super::material::{MAX_MATERIALS, MaterialId, MaterialTable, Phase};
use super::par::for_chunks;
use super::sleep;
use super::store::Particles;
use glam::Vec2;
use std::sync::atomic::{AtomicU32, AtomicUsize, Ordering};

/// What the contact test reads of a particle for every candidate pair (one entry of
/// `HotLanes`).
#[derive(Clone, Copy, Debug, Default)]
pub struct Hot {
    pub x: f32,
    pub y: f32,
    /// Contact radius: material radius + bias.
    pub radius: f32,
    /// Largest radius this particle can have (with the largest bias): heat kernel and search.
    pub reach: f32,
}

/// What the contact and interactor passes read of a touching neighbour only (kept apart from
/// `Hot` so the distance test streams 16 bytes per candidate, not 32).
#[derive(Clone, Copy, Debug, Default)]
pub struct Cold {
    /// Displacement over the last substep.
    pub vel: Vec2,
    /// Geometric radius (material radius; an interactor's own radius).
    pub core: f32,
    pub mat: u8,
    /// Asleep (sleep.rs): stays put this substep.
    pub asleep: bool,
}

/// `Hot` of every particle by sorted index, one array per field, so the three neighbour rows
/// are contiguous runs of each and four consecutive candidates load as one vector per field
/// (near4.rs: no transposition per group). Each array ends in `HOT_PAD` never-near entries, so
/// the distance test can read four candidates from any index.
#[derive(Debug, Default)]
pub struct HotLanes {
    pub x: Vec<f32>,
    pub y: Vec<f32>,
    pub radius: Vec<f32>,
    pub reach: Vec<f32>,
}

impl HotLanes {
    /// The four lanes cut to one length (checked once here): an index checked against one of
    /// them is then known to be inside all four.
    #[inline(always)]
    pub fn view(&self) -> HotView<'_> {
        let n = self.x.len();
        HotView { x: &self.x, y: &self.y[..n], radius: &self.radius[..n], reach: &self.reach[..n] }
    }
}

/// `HotLanes` as the pair loops read them (`HotLanes::view`): four lanes of one length, which
/// the distance test relies on (near4.rs reads them unchecked), so only `view` makes one.
#[derive(Clone, Copy)]
pub struct HotView<'g> {
    x: &'g [f32],
    y: &'g [f32],
    radius: &'g [f32],
    reach: &'g [f32],
}

impl<'g> HotView<'g> {
    /// The `Hot` of sorted index `k`.
    #[inline(always)]
    pub fn get(&self, k: usize) -> Hot {
        Hot { x: self.x[k], y: self.y[k], radius: self.radius[k], reach: self.reach[k] }
    }

    /// The length of every lane (the particles and the padding after them).
    #[inline(always)]
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// The x, y and radius (or, `by_reach`, reach) lanes, all `len()` long.
    #[inline(always)]
    pub fn lanes(&self, by_reach: bool) -> [&'g [f32]; 3] {
        [self.x, self.y, if by_reach { self.reach } else { self.radius }]
    }
}

/// Per-substep inputs of the grid build.
pub struct GridInput<'a> {
    pub table: &'a MaterialTable,
    pub width: f32,
    pub height: f32,
    /// Half the cell size: the largest cut radius of this substep's pair tests (the largest
    /// `reach` on a heat substep, else the largest contact radius, `contact_extent`).
    pub cut_radius: f32,
    /// Where the particles lie (`bounds`, `contact_extent`).
    pub bounds: Bounds,
    pub bias_max: f32,
    /// Where interactors are within their per-tick move (0..1].
    pub interactor_t: f32,
    pub substeps: u32,
    pub reorder: bool,
    /// Still ticks before sleeping (0: never); `sleepers`: how many sleep now.
    pub sleep_after: u8,
    pub sleepers: usize,
    /// A pass of this substep reads the reaches and temperatures (heat): else the
    /// grid leaves them out (`Grid::heat_terms`).
    pub heat_terms: bool,
    pub par: Parallelism,
}

#[derive(Default)]
pub struct Grid {
    pub(crate) cell: f32,
    /// The map's cell (in cells) at the grid's first column and row: the grid covers the
    /// cells that hold particles, not the whole map.
    origin: (f32, f32),
    pub(crate) gw: usize,
    pub(crate) gh: usize,
    /// `start[c]..start[c + 1]`: the sorted indices in cell c.
    pub(crate) start: Vec<u32>,
    /// Sorted index -> slot.
    pub(crate) perm: Vec<u32>,
    /// Slot -> sorted index.
    pub(crate) inv: Vec<u32>,
    /// Cell of each sorted index.
    pub(crate) skey: Vec<u32>,
    pub(crate) hot: HotLanes,
    pub(crate) cold: Vec<Cold>,
    /// Temperature by sorted index (heat pass).
    pub(crate) temp: Vec<f32>,
    /// Bodies of this build with a position, displacement or temperature that is not finite
    /// (kept out of every pair; the compact stage removes them).
    pub(crate) nonfinite: usize,
    /// Whether this build filled the reaches and temperatures (`GridInput::heat_terms`); else
    /// `temp` is empty and every reach NaN.
    pub(crate) heat_terms: bool,
    /// Per cell, whether it holds an awake particle; empty while nothing sleeps.
    awake: Vec<bool>,
    /// Per cell, on heat substeps: whether every particle in the 5x5 cells around it has one
    /// and the same temperature (`Grid::quiet`).
    quiet: Vec<bool>,
    /// Per cell, the coldest and hottest temperature in it, then over the rows of five cells
    /// around it (scratch of `mark_quiet_cells`).
    span: Vec<(f32, f32)>,
    span5: Vec<(f32, f32)>,
    keys: Vec<u32>,
    scratch: Reorder,
}

/// What the grid gathers of one particle (the reach follows from the material, and the
/// temperature is gathered only where a pass reads it, `fill_sorted`).
#[derive(Clone, Copy)]
struct Body {
    cold: Cold,
    pos: Vec2,
    /// Contact radius.
    radius: f32,
    key: u32,
    /// Position, displacement and temperature finite.
    finite: bool,
}

/// The cell of a run of consecutive sorted indices: where its particles end, its three
/// neighbour rows and whether anything in its 3x3 cells is awake (`Grid::cell_at`).
#[derive(Clone, Copy)]
pub struct Cell {
    /// One past the cell's last sorted index.
    pub end: usize,
    /// The row above, its own row and the row below: three cells each, as sorted-index ranges.
    /// They follow one another and lie inside the grid, `rows[0].0 <= rows[0].1 <= rows[1].0 <=
    /// ... <= rows[2].1 <= len()` (the cell starts are a prefix sum of counts ending at the
    /// particle count, `Grid::build`): the pair loops index by them unchecked (halfshell.rs).
    pub rows: [(usize, usize); 3],
    /// No awake particle in the 3x3 cells (false while nothing sleeps).
    pub dormant: bool,
}

impl Cell {
    /// The candidate ranges of sorted index `k` of this cell: the row above, its own row left
    /// of `k`, its own row right of `k`, and the row below. Splitting the own row around `k`
    /// keeps the self-pair out without a test per candidate.
    #[inline(always)]
    pub fn ranges(&self, k: usize) -> [(usize, usize); 4] {
        let [up, (a, b), down] = self.rows;
        [up, (a, k), (k + 1, b), down]
    }
}

/// Spare arrays for reordering the store, one per element type (kept between ticks).
#[derive(Default)]
struct Reorder {
    v2: Vec<Vec2>,
    f: Vec<f32>,
    u8s: Vec<u8>,
    u32s: Vec<u32>,
    mats: Vec<MaterialId>,
}

/// Per-material constants of the body copy, looked up by material id (a fixed array: no
/// `Material` struct walk per particle).
#[derive(Clone, Copy, Default)]
struct MatBody {
    radius: f32,
    reach: f32,
    interactor: bool,
    rigid: bool,
}

fn permute<T: Copy + Send + Sync + Default>(
    par: Parallelism,
    data: &mut Vec<T>,
    perm: &[u32],
    spare: &mut Vec<T>,
) {
    // Every entry is written below: a spare of the right length (as it usually is, from the
    // last reorder) is not cleared first, which was one more pass over memory per array.
    spare.resize(data.len(), T::default());
    let src: &[T] = data;
    for_chunks(par, spare.as_mut_slice(), |s, out: &mut [T]| {
        for (o, &i) in out.iter_mut().zip(&perm[s..]) {
            *o = src[i as usize];
        }
    });
    std::mem::swap(data, spare);
}

/// Degrees within which a block of cells counts as at one temperature (`Grid::quiet`). Exact
/// equality left the tail of every diffusion front, differences of a millionth of a degree,
/// exchanging: three quarters of a 46,800-particle pool 180 ticks after ice met it.
pub const QUIET_SPAN: f32 = 0.01;

/// Entries past the last particle in `Grid::hot`: NaN everywhere, so never within any cut.
pub(super) const HOT_PAD: usize = 3;

/// Where the particles lie (px): the smallest and largest x and y of their positions (NaN
/// ones left out; `lo > hi` when there are none).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    pub lo: Vec2,
    pub hi: Vec2,
}

/// A float's bits in an order that is the float order (for the atomic minima and maxima of
/// `Extent`).
fn ordered(x: f32) -> u32 {
    let b = x.to_bits();
    if b >> 31 == 1 { !b } else { b | 1 << 31 }
}

fn unordered(b: u32) -> f32 {
    f32::from_bits(if b >> 31 == 1 { b & !(1 << 31) } else { !b })
}

/// The bounds and largest contact radius as they are gathered: per chunk, then met in atomics
/// (minima and maxima are exact in any order, so the result does not depend on the thread
/// count).
struct Extent {
    lo: [AtomicU32; 2],
    hi: [AtomicU32; 2],
    radius: AtomicU32,
}

impl Extent {
    fn new() -> Extent {
        let (lo, hi) = (ordered(f32::INFINITY), ordered(f32::NEG_INFINITY));
        Extent {
            lo: [AtomicU32::new(lo), AtomicU32::new(lo)],
            hi: [AtomicU32::new(hi), AtomicU32::new(hi)],
            radius: AtomicU32::new(0),
        }
    }

    /// Meets one chunk's positions (plain comparisons: a NaN is never kept).
    fn add(&self, pos: &[Vec2]) {
        let (mut lo, mut hi) = (Vec2::INFINITY, Vec2::NEG_INFINITY);
        for q in pos {
            lo = Vec2::new(if q.x < lo.x { q.x } else { lo.x }, if q.y < lo.y { q.y } else { lo.y });
            hi = Vec2::new(if q.x > hi.x { q.x } else { hi.x }, if q.y > hi.y { q.y } else { hi.y });
        }
        for (a, (l, h)) in [(lo.x, hi.x), (lo.y, hi.y)].into_iter().enumerate() {
            self.lo[a].fetch_min(ordered(l), Ordering::Relaxed);
            self.hi[a].fetch_max(ordered(h), Ordering::Relaxed);
        }
    }

    fn bounds(&self) -> Bounds {
        let get = |a: &[AtomicU32; 2]| {
            Vec2::new(unordered(a[0].load(Ordering::Relaxed)), unordered(a[1].load(Ordering::Relaxed)))
        };
        Bounds { lo: get(&self.lo), hi: get(&self.hi) }
    }
}

/// The particles' bounds (for the grid's cells, on substeps whose cell size is known).
pub fn bounds(p: &Particles, par: Parallelism) -> Bounds {
    let extent = Extent::new();
    for_chunks(par, p.pos.as_slice(), |_, pos: &[Vec2]| extent.add(pos));
    extent.bounds()
}

/// The largest contact radius (material radius + bias) of any particle that is not an
/// interactor (those have a pass of their own), and the particles' bounds, in one pass. On a
/// substep without heat the pair tests cut at the sum of contact radii, and the bias of a
/// liquid rarely nears its cap, so cells sized by this instead of the largest possible reach
/// hold fewer candidates that cannot touch.
pub fn contact_extent(p: &Particles, table: &MaterialTable, par: Parallelism) -> (f32, Bounds) {
    // Interactors' radius is minus infinity here: with any bias they never count.
    let mut radius = [f32::NEG_INFINITY; MAX_MATERIALS];
    for (id, m) in table.iter() {
        if m.phase != Phase::Interactor {
            radius[id.index()] = m.radius;
        }
    }
    let extent = Extent::new();
    let data = (p.material.as_slice(), (p.bias.as_slice(), p.pos.as_slice()));
    for_chunks(par, data, |_, (mats, (bias, pos)): (&[_], (&[f32], &[Vec2]))| {
        let mut top = 0.0f32;
        for (m, &b) in mats.iter().zip(&bias[..mats.len()]) {
            let r = radius[m.index() % MAX_MATERIALS] + b;
            // A plain comparison: no NaN rules needed (a NaN bias is never the largest).
            top = if r > top { r } else { top };
        }
        // (Positive floats order as their bits do.)
        extent.radius.fetch_max(top.to_bits(), Ordering::Relaxed);
        extent.add(pos);
    });
    (f32::from_bits(extent.radius.load(Ordering::Relaxed)), extent.bounds())
}

impl Grid {
    /// Particles in the grid.
    pub fn len(&self) -> usize {
        self.cold.len()
    }

    /// The `Hot` of sorted index `k`.
    pub fn hot(&self, k: usize) -> Hot {
        self.hot.view().get(k)
    }

    /// The cell of sorted index `k` (`Cell::ranges` gives `k`'s candidates).
    #[inline(always)]
    pub fn cell_at(&self, k: usize) -> Cell {
        let key = self.skey[k] as usize;
        let (end, rows) = self.cell_rows(key);
        Cell { end, rows, dormant: self.dormant_around(key) }
    }

    /// The sorted-index ranges of the cells within `reach` of `p`, a row of cells each: the
    /// candidates of an interactor, whose reach may span more than one cell.
    pub fn rows_around(&self, p: Vec2, reach: f32) -> impl Iterator<Item = (usize, usize)> + '_ {
        let (inv_cell, (ox, oy)) = (1.0 / self.cell, self.origin);
        let (xmax, ymax) = ((self.gw - 3) as f32, (self.gh - 3) as f32);
        let x0 = onto_grid((p.x - reach) * inv_cell - ox, xmax) as usize + 1;
        let x1 = onto_grid((p.x + reach) * inv_cell - ox, xmax) as usize + 1;
        let y0 = onto_grid((p.y - reach) * inv_cell - oy, ymax) as usize + 1;
        let y1 = onto_grid((p.y + reach) * inv_cell - oy, ymax) as usize + 1;
        (y0..=y1).map(move |y| {
            let row = y * self.gw;
            (self.start[row + x0] as usize, self.start[row + x1 + 1] as usize)
        })
    }

    /// Half the cell size: the largest contact radius (or reach) of a particle that is not an
    /// interactor.
    pub fn cut_radius(&self) -> f32 {
        self.cell * 0.5
    }

    /// True when no cell of the 3x3 around `key` holds an awake particle.
    fn dormant_around(&self, key: usize) -> bool {
        if self.awake.is_empty() {
            return false;
        }
        [key - self.gw, key, key + self.gw].iter().all(|&c| !self.awake[c - 1..=c + 1].iter().any(|&a| a))
    }

    /// Where cell `key` ends, and its three rows of three cells: no clamping and no division,
    /// because the cells of particles lie inside a ring of cells that stay empty (`build`).
    #[inline(always)]
    fn cell_rows(&self, key: usize) -> (usize, [(usize, usize); 3]) {
        let gw = self.gw;
        // The nine cells run from key - gw - 1 to key + gw + 1, and the last one ends at
        // key + gw + 2; the ring puts every particle's key in [gw + 1, cells - gw - 2], and
        // `start` has cells + 1 entries.
        debug_assert!(key > gw && key + gw + 2 < self.start.len());
        let start = |c: usize| {
            // SAFETY: `c` lies in key - gw - 1 ..= key + gw + 2, inside `start` for every key
            // of the ring's interior (above; `build` makes every key such a key, and a test
            // checks it).
            unsafe { *self.start.get_unchecked(c) as usize }
        };
        let row = |first: usize| (start(first), start(first + 3));
        (start(key + 1), [row(key - gw - 1), row(key - 1), row(key + gw - 1)])
    }

    /// Sorts `p` by cell; with `reorder`, moves the particle arrays into cell order.
    pub fn build(&mut self, p: &mut Particles, input: &GridInput) {
        let n = p.len();
        self.cell = (2.0 * input.cut_radius).max(1.0);
        let inv_cell = 1.0 / self.cell;
        // The map's cells, of which the grid covers those from the first to the last that
        // holds a particle: the same cells, in the same order, as a grid over the whole map,
        // without the empty rest of a level's map to count and sum on every substep.
        let map = (
            ((input.width * inv_cell).ceil().max(1.0) - 1.0),
            ((input.height * inv_cell).ceil().max(1.0) - 1.0),
        );
        let (lo, hi) = cell_bounds(input.bounds, inv_cell, map);
        self.origin = (lo.0 as f32, lo.1 as f32);
        // A ring of cells that no particle is put in surrounds them, so every particle's cell
        // has all eight neighbours (`cell_rows`).
        self.gw = (hi.0 - lo.0) as usize + 3;
        self.gh = (hi.1 - lo.1) as usize + 3;
        self.keys.resize(n, 0);
        let (gw, gh, pos, (ox, oy)) = (self.gw, self.gh, &p.pos, self.origin);
        let (xmax, ymax) = ((gw - 3) as f32, (gh - 3) as f32);
        for_chunks(input.par, self.keys.as_mut_slice(), |s, out: &mut [u32]| {
            for (o, q) in out.iter_mut().zip(&pos[s..]) {
                // (c - o is exact: o is a whole number of cells below c.)
                let (cx, cy) = (onto_grid(q.x * inv_cell - ox, xmax), onto_grid(q.y * inv_cell - oy, ymax));
                *o = (cy + 1) * gw as u32 + cx + 1;
            }
        });
        let cells = self.gw * self.gh;
        let order = CellOrder { start: &mut self.start, perm: &mut self.perm, inv: &mut self.inv };
        counting_sort::sort(&self.keys, cells, order, input.par);
        debug_assert!(self.start.windows(2).all(|w| w[0] <= w[1]) && self.start[cells] as usize == n);
        let bodies = Bodies::new(p, input, &self.keys);
        let out = (&mut self.hot, &mut self.cold, &mut self.skey, &mut self.temp);
        self.nonfinite = fill_sorted(input, &self.perm, out, &bodies);
        self.heat_terms = input.heat_terms;
        if input.reorder {
            self.reorder(p, input.par);
        }
        self.mark_awake_cells(input);
        self.mark_quiet_cells(input);
    }

    /// Whether the particles of cell `key` are in thermal equilibrium with everything their
    /// heat pairs reach and everything those reach (the 5x5 cells around it within
    /// `QUIET_SPAN` of one temperature): the heat pass need not visit their pairs (heat.rs).
    /// False off heat substeps.
    pub fn quiet(&self, key: usize) -> bool {
        self.quiet.get(key).copied().unwrap_or(false)
    }

    /// `quiet` of every cell, on heat substeps: each cell's temperature span, then the span of
    /// the rows of five cells around it, then of the columns of five of those (a gather per
    /// cell each, in parallel chunks; minima and maxima, exact in any order).
    fn mark_quiet_cells(&mut self, input: &GridInput) {
        if !input.heat_terms {
            self.quiet.clear();
            return;
        }
        let (gw, cells) = (self.gw, self.gw * self.gh);
        let (start, temp) = (&self.start, &self.temp);
        self.span.resize(cells, (0.0, 0.0));
        for_chunks(input.par, self.span.as_mut_slice(), |s, out: &mut [(f32, f32)]| {
            for (c, o) in (s..).zip(out.iter_mut()) {
                let ts = &temp[start[c] as usize..start[c + 1] as usize];
                *o =
                    ts.iter().fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), &t| (lo.min(t), hi.max(t)));
            }
        });
        let widen = |spans: &[(f32, f32)], c: usize, step: usize, len: usize, at: usize| {
            let (a, b) = (at.saturating_sub(2), (at + 2).min(len - 1));
            (a..=b)
                .map(|i| spans[c - at * step + i * step])
                .fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), (l, h)| (lo.min(l), hi.max(h)))
        };
        let span = &self.span;
        self.span5.resize(cells, (0.0, 0.0));
        for_chunks(input.par, self.span5.as_mut_slice(), |s, out: &mut [(f32, f32)]| {
            for (c, o) in (s..).zip(out.iter_mut()) {
                *o = widen(span, c, 1, gw, c % gw);
            }
        });
        let (span5, gh) = (&self.span5, self.gh);
        self.quiet.resize(cells, false);
        for_chunks(input.par, self.quiet.as_mut_slice(), |s, out: &mut [bool]| {
            for (c, o) in (s..).zip(out.iter_mut()) {
                let (lo, hi) = widen(span5, c, gw, gh, c / gw);
                // An empty block (lo infinite) has no pairs.
                *o = lo > hi || hi - lo <= QUIET_SPAN;
            }
        });
    }

    /// Which cells hold an awake particle (a gather over each cell's sorted range), while any
    /// particle sleeps.
    fn mark_awake_cells(&mut self, input: &GridInput) {
        if input.sleepers == 0 {
            self.awake.clear();
            return;
        }
        // (Every entry is written below: no clearing first.)
        self.awake.resize(self.gw * self.gh, false);
        let (start, cold) = (&self.start, &self.cold);
        for_chunks(input.par, self.awake.as_mut_slice(), |s, out: &mut [bool]| {
            for (c, a) in (s..).zip(out.iter_mut()) {
                *a = cold[start[c] as usize..start[c + 1] as usize].iter().any(|b| !b.asleep);
            }
        });
    }

    /// Applies `perm` to every particle array; afterwards slot == sorted index.
    fn reorder(&mut self, p: &mut Particles, par: Parallelism) {
        let (perm, s) = (&self.perm, &mut self.scratch);
        permute(par, &mut p.pos, perm, &mut s.v2);
        permute(par, &mut p.vel, perm, &mut s.v2);
        permute(par, &mut p.uv, perm, &mut s.v2);
        permute(par, &mut p.bias, perm, &mut s.f);
        permute(par, &mut p.enthalpy, perm, &mut s.f);
        permute(par, &mut p.temperature, perm, &mut s.f);
        permute(par, &mut p.life, perm, &mut s.f);
        permute(par, &mut p.impact, perm, &mut s.f);
        permute(par, &mut p.flags, perm, &mut s.u8s);
        permute(par, &mut p.handle, perm, &mut s.u32s);
        // The cells move with the particles (`fill_sorted` gathers them by slot).
        permute(par, &mut self.keys, perm, &mut s.u32s);
        permute(par, &mut p.material, perm, &mut s.mats);
        // Slot i moved to sorted index inv[i].
        p.handles.remap(&self.inv, par);
        for_chunks(
            par,
            (self.perm.as_mut_slice(), self.inv.as_mut_slice()),
            |s, (a, b): (&mut [u32], &mut [u32])| {
                for (i, (a, b)) in (s as u32..).zip(a.iter_mut().zip(b.iter_mut())) {
                    (*a, *b) = (i, i);
                }
            },
        );
    }
}

/// A coordinate in cells, clamped onto `0..=max` and truncated: clamped as floats first (the
/// same cell as truncating first, in fewer instructions), a NaN to 0 (it fails the first
/// comparison), and then truncated with no saturation code, as it is in range.
#[inline(always)]
fn onto_grid(c: f32, max: f32) -> u32 {
    let c = if c > 0.0 { c } else { 0.0 };
    let c = if c < max { c } else { max };
    // SAFETY: 0 <= c <= max, a cell count far below 2^32.
    unsafe { c.to_int_unchecked::<u32>() }
}

/// The first and last map cell (column, row) that hold a particle of `b`, each clamped onto
/// `0..=max` as `onto_grid` clamps a particle's cell (which is monotonic: the cells of the
/// bounds bound the cells); (0, 0) for both when there are none.
fn cell_bounds(b: Bounds, inv_cell: f32, max: (f32, f32)) -> ((u32, u32), (u32, u32)) {
    if !(b.lo.x <= b.hi.x && b.lo.y <= b.hi.y) {
        return ((0, 0), (0, 0));
    }
    let cell = |q: Vec2| (onto_grid(q.x * inv_cell, max.0), onto_grid(q.y * inv_cell, max.1));
    (cell(b.lo), cell(b.hi))
}

/// The grid's arrays by sorted index: `hot`, `cold`, `skey` and `temp`.
type SortedOut<'a> = (&'a mut HotLanes, &'a mut Vec<Cold>, &'a mut Vec<u32>, &'a mut Vec<f32>);

/// One chunk of the sorted arrays: x, y, radius, reach, cold, cell.
type SortedChunk<'c> =
    ((&'c mut [f32], (&'c mut [f32], (&'c mut [f32], &'c mut [f32]))), (&'c mut [Cold], &'c mut [u32]));

/// Fills the bodies in cell order: sorted index k from slot `perm[k]` (with the reach, and the
/// temperature where the substep reads it); returns how many bodies had a value that is not
/// finite.
fn fill_sorted(input: &GridInput, perm: &[u32], out: SortedOut, bodies: &Bodies) -> usize {
    let (hot, cold, skey, temp) = out;
    let n = perm.len();
    for lane in [&mut hot.x, &mut hot.y, &mut hot.radius, &mut hot.reach] {
        lane.resize(n + HOT_PAD, f32::NAN);
        // (After a shrink the tail still holds old particles.)
        lane[n..].fill(f32::NAN);
    }
    cold.resize(n, Cold::default());
    skey.resize(n, 0);
    let lanes = (&mut hot.x[..n], (&mut hot.y[..n], (&mut hot.radius[..n], &mut hot.reach[..n])));
    let out = (lanes, (cold.as_mut_slice(), skey.as_mut_slice()));
    // Reaches only where a pass reads them (else never-near NaN).
    let nonfinite = if input.heat_terms {
        gather_sorted::<true>(input.par, perm, out, bodies)
    } else {
        gather_sorted::<false>(input.par, perm, out, bodies)
    };
    temp.clear();
    if input.heat_terms {
        temp.resize(n, 0.0);
        let temperature = bodies.temperature;
        for_chunks(input.par, temp.as_mut_slice(), |s, out: &mut [f32]| {
            for (o, &i) in out.iter_mut().zip(&perm[s..]) {
                *o = temperature[i as usize];
            }
        });
    }
    nonfinite
}

/// The gather of `fill_sorted` into the chunks of `out`, with or without the reaches.
/// Returns how many bodies had a value that is not finite.
fn gather_sorted<const REACH: bool>(
    par: Parallelism,
    perm: &[u32],
    out: SortedChunk,
    bodies: &Bodies,
) -> usize {
    let nonfinite = AtomicUsize::new(0);
    for_chunks(par, out, |s, ((x, (y, (radius, reach))), (cold, skey)): SortedChunk| {
        // Every slice cut to the chunk's length: one bounds check on `k` covers them all.
        let n = x.len();
        let (perm, y, radius, reach) = (&perm[s..s + n], &mut y[..n], &mut radius[..n], &mut reach[..n]);
        let (cold, skey) = (&mut cold[..n], &mut skey[..n]);
        // A copy of `bodies` of the chunk's own: its slices can stay in registers (through the
        // shared reference, every slice's pointer and length were reloaded per particle).
        let bodies = *bodies;
        let mut bad = 0;
        for k in 0..n {
            let b = bodies.at(perm[k] as usize);
            // (No reach where the radius is NaN: interactors and non-finite bodies.)
            let r = if REACH && !b.radius.is_nan() { bodies.reach(&b.cold) } else { f32::NAN };
            (x[k], y[k], radius[k], reach[k]) = (b.pos.x, b.pos.y, b.radius, r);
            (cold[k], skey[k]) = (b.cold, b.key);
            bad += !b.finite as usize;
        }
        if bad > 0 {
            nonfinite.fetch_add(bad, Ordering::Relaxed);
        }
    });
    nonfinite.into_inner()
}

/// What the contact stages read of each particle, computed by slot.
#[derive(Clone, Copy)]
struct Bodies<'a> {
    mats: [MatBody; MAX_MATERIALS],
    pos: &'a [Vec2],
    vel: &'a [Vec2],
    bias: &'a [f32],
    flags: &'a [u8],
    material: &'a [MaterialId],
    temperature: &'a [f32],
    keys: &'a [u32],
    /// Where interactors are within their per-tick move, and 1 / substeps.
    t: f32,
    inv_substeps: f32,
    sleep_after: u8,
}

impl<'a> Bodies<'a> {
    fn new(p: &'a Particles, input: &GridInput, keys: &'a [u32]) -> Bodies<'a> {
        let mut mats = [MatBody::default(); MAX_MATERIALS];
        for (id, m) in input.table.iter() {
            mats[id.index()] = MatBody {
                radius: m.radius,
                reach: m.radius * (1.0 + input.bias_max),
                interactor: m.phase == Phase::Interactor,
                rigid: m.rigid,
            };
        }
        let n = p.len();
        Bodies {
            mats,
            pos: &p.pos[..n],
            vel: &p.vel[..n],
            bias: &p.bias[..n],
            flags: &p.flags[..n],
            material: &p.material[..n],
            temperature: &p.temperature[..n],
            keys: &keys[..n],
            t: input.interactor_t,
            inv_substeps: 1.0 / input.substeps as f32,
            sleep_after: input.sleep_after,
        }
    }

    /// The largest radius a body can have: its material's radius with the largest bias (NaN,
    /// never near, for an interactor: its pairs have a pass of their own, `Grid::rows_around`).
    #[inline(always)]
    fn reach(&self, c: &Cold) -> f32 {
        let m = self.mats[c.mat as usize % MAX_MATERIALS];
        if m.interactor { f32::NAN } else { m.reach }
    }

    /// The body of slot `i`.
    #[inline(always)]
    fn at(&self, i: usize) -> Body {
        // Every input cut to one length (the same cuts every call, hoisted out of the loops):
        // then one check of `i` covers them all, instead of seven.
        let n = self.keys.len();
        let (pos, vel, bias, flags) = (&self.pos[..n], &self.vel[..n], &self.bias[..n], &self.flags[..n]);
        let (mut pos, mut vel, bias, mat) = (pos[i], vel[i], bias[i], self.material[..n][i].0);
        let m = self.mats[mat as usize % MAX_MATERIALS];
        if m.interactor {
            // Interactors sweep this tick's move (`vel`) over the substeps.
            pos -= vel * (1.0 - self.t);
            vel *= self.inv_substeps;
        } else if m.rigid {
            vel = Vec2::ZERO;
        }
        let core = m.radius + if m.interactor { bias } else { 0.0 };
        let asleep = sleep::asleep(flags[i], self.sleep_after);
        // An interactor is never near in the pair stages (its size is its core): its pairs run
        // in a pass of their own, so the cells need not be sized for it. Nor is a particle with
        // a value that is not finite, which would spread to every neighbour (compact.rs
        // removes it at the end of the tick).
        let finite = pos.is_finite() && vel.is_finite() && self.temperature[..n][i].is_finite();
        let radius = if m.interactor || !finite { f32::NAN } else { m.radius + bias };
        Body { pos, radius, cold: Cold { vel, core, mat, asleep }, key: self.keys[i], finite }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::scenes;

    #[test]
    fn contact_extent_is_the_largest_radius_and_the_bounds_at_any_chunking() {
        let mut s = scenes::mixing(3000);
        // An interactor far larger than any particle (its size is its bias): not counted.
        s.world.spawn_interactor(glam::vec2(40.0, 40.0), 12.0).expect("room for the interactor");
        for _ in 0..30 {
            s.world.step();
        }
        let (p, table) = (&s.world.state.particles, s.world.table());
        assert!(p.bias.iter().any(|&b| b >= 10.0), "the interactor's size is in the bias store");
        let want = p
            .material
            .iter()
            .zip(&p.bias)
            .filter(|(m, _)| table.get(**m).phase != Phase::Interactor)
            .map(|(m, b)| table.get(*m).radius + b)
            .fold(0.0, f32::max);
        assert!(want > 0.0);
        for par in [Parallelism::Serial, Parallelism::Rayon { chunk: 7 }, Parallelism::Rayon { chunk: 1024 }]
        {
            let (radius, b) = contact_extent(p, table, par);
            assert_eq!(radius.to_bits(), want.to_bits(), "{par:?}");
            let lo = p.pos.iter().fold(Vec2::INFINITY, |m, q| m.min(*q));
            let hi = p.pos.iter().fold(Vec2::NEG_INFINITY, |m, q| m.max(*q));
            assert_eq!(b, Bounds { lo, hi }, "{par:?}");
            assert_eq!(bounds(p, par), b, "{par:?}");
        }
    }

    /// The sort runs in one band of cells per thread (counting_sort.rs), and the bodies are
    /// gathered in chunks: every thread count must fill the same grid.
    #[test]
    fn every_thread_count_fills_the_same_grid() {
        // Enough particles for two bands (counting_sort.rs) at two threads and more.
        let mut s = scenes::mixing(20_000);
        s.world.spawn_interactor(glam::vec2(60.0, 40.0), 6.0).expect("room for the interactor");
        for _ in 0..10 {
            s.world.step();
        }
        let mut grids = Vec::new();
        for threads in [1, 2, 3] {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build();
            pool.unwrap_or_else(|e| panic!("thread pool: {e}"))
                .install(|| s.world.grid_pass(2, 4, false, false));
            let g = &s.world.grid;
            // Debug prints every float so that it reads back the same: equal text, equal grid.
            grids.push(format!("{:?}", (&g.hot, &g.cold, &g.skey, &g.temp, &g.perm, &g.inv, &g.start)));
        }
        let g = &s.world.grid;
        assert!(g.len() > 16_384 && g.cold.iter().any(|c| c.mat != g.cold[0].mat), "a mixed grid");
        assert!(g.perm.iter().enumerate().any(|(k, &i)| k != i as usize), "a sort that moves particles");
        assert!(grids[0] == grids[1], "2 threads fill another grid than 1");
        assert!(grids[0] == grids[2], "3 threads fill another grid than 1");
    }

    #[test]
    fn every_particle_lies_inside_the_ring_of_empty_cells() {
        let mut s = scenes::dam_break(2000);
        // Some particles pushed off the map on every side (clamped onto its edge cells).
        let n = s.world.state.particles.len();
        for (k, q) in s.world.state.particles.pos.iter_mut().enumerate().take(8) {
            *q = [
                glam::vec2(-50.0, 10.0),
                glam::vec2(1e6, 10.0),
                glam::vec2(10.0, -3.0),
                glam::vec2(10.0, 1e9),
            ][k % 4];
        }
        s.world.grid_pass(1, 4, false, false);
        let g = &s.world.grid;
        assert_eq!(g.len(), n);
        let (gw, gh) = (g.gw, g.gh);
        for k in 0..n {
            let key = g.skey[k] as usize;
            let (cx, cy) = (key % gw, key / gw);
            assert!(cx >= 1 && cx + 1 < gw && cy >= 1 && cy + 1 < gh, "cell ({cx}, {cy}) of {gw}x{gh}");
            let [up, own, down] = g.cell_rows(key).1;
            assert!(up.0 <= up.1 && own.0 <= k && k < own.1 && down.0 <= down.1);
        }
    }

    /// Heat runs only where temperatures differ: two blocks at 20 and 80 degrees side by side
    /// are quiet away from where they meet and not within two cells of it, and a grid built
    /// off a heat substep marks nothing.
    #[test]
    fn quiet_cells_lie_away_from_a_temperature_step() {
        let mut s = scenes::heat_block();
        s.world.step();
        let (w, g) = (&s.world, &s.world.grid);
        assert!(!g.quiet.is_empty(), "heat runs in this scene: its last substep marks cells");
        // The blocks meet at x = 4 + 2 + 23 * 4 (scenes::heat_block); the rock under them is at 50.
        let step = (s.interior.x0 as f32) + scenes::R + 23.0 * 4.0;
        let floor = s.interior.y1 as f32 - 2.0 * scenes::ROW - scenes::R;
        let (mut far, mut near) = ((0, 0), (0, 0));
        for k in 0..g.len() {
            let p = w.state.particles.pos[g.perm[k] as usize];
            if p.y > floor - 2.0 * g.cell {
                continue;
            }
            let quiet = g.quiet(g.skey[k] as usize) as usize;
            if (p.x - step).abs() > 3.0 * g.cell && (p.x - step).abs() < 60.0 {
                far = (far.0 + quiet, far.1 + 1);
            } else if (p.x - step).abs() < g.cell {
                near = (near.0 + quiet, near.1 + 1);
            }
        }
        assert!(far.1 > 50 && far.0 == far.1, "quiet away from the step: {far:?}");
        assert!(near.1 > 10 && near.0 == 0, "none quiet at the step: {near:?}");
        let mut cold = scenes::dam_break(2000);
        cold.world.step();
        assert!(cold.world.grid.quiet.is_empty() && !cold.world.grid.quiet(0));
    }
}
