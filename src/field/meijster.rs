//! Exact signed Euclidean distance transform with nearest points, integer arithmetic.
//!
//! Source: A. Meijster, J. B. T. M. Roerdink, W. H. Hesselink, "A general algorithm for
//! computing distance transforms in linear time" (2000): a column pass finds, per pixel, the
//! nearest seed in its column; a row pass takes the lower envelope of the parabolas
//! `f_i(x) = (x - i)^2 + g(i)^2`. Here the envelope is built in its dual form, the lower convex
//! hull of the points (i, i^2 + g(i)^2) (Felzenszwalb & Huttenlocher's stack, as a monotone
//! chain), with exact i64 cross products instead of Meijster's `Sep` divisions.
//!
//! Signed in one go: the column pass stores, per pixel, only the nearest pixel of the *other*
//! kind in its column (a wall pixel for a free one and vice versa). In the row pass a row splits
//! into maximal runs of one kind; the nearest opposite pixel of a pixel in a run [a, b] lies in
//! columns a-1..=b+1, because any column i < a-1 is strictly farther than pixel (a-1, y) itself.
//! So each run needs an envelope over its own columns plus the two bounding pixels, and the two
//! transforms (to walls, to free space) together cost about one.
//!
//! Ties are canonical: the column pass prefers the upper row; the hull drops points on a hull
//! edge (collinear), and a parabola owns x only from where it is strictly lower than the one
//! before. So the result is the nearest opposite pixel with the smallest (x, y) among those at
//! minimal distance (the tests check exactly that against a brute force), and a pixel's answer
//! depends only on the map within its (clamped) distance: that is what makes the windowed
//! update in `signed.rs` bit-identical to a full transform.
//!
//! Two row stages, one answer: `bounded_rows.rs` (a SIMD brute force over the columns within a
//! reach of 30 px) settles every pixel that close to the other kind (99 % of the 1024^2 cave
//! test map's pixels) without the envelope's unpredictable branches; the envelope here
//! takes the clamps beyond that reach, and then only the runs (or the parts of runs) that hold
//! a pixel the bounded stage left, or whole rows where the row before had many such pixels.
//! Both give the canonical nearest point, so which stage computes a pixel changes no bit.
//!
//! Parallel and deterministic: the column pass runs over strips of `STRIP` columns (stored
//! strip-major so each rayon task owns one contiguous chunk), the row pass over blocks of rows;
//! every output is computed by exactly one task from shared read-only input.

use rayon::prelude::*;

use super::bounded_rows::{self, BoundedScratch};
use super::signed::{NO_NEAR, SignedField, effective_clamp, pack, signed_value};
use super::wallmap::{Rect, WallMap};

/// Columns per column-pass task (and per contiguous chunk of the column buffer).
pub(super) const STRIP: usize = 64;
/// Rows per row-pass task.
const BLOCK_ROWS: usize = 8;
/// Column-pass entry for "no opposite pixel in this column within the clamp".
pub(super) const NONE16: u16 = u16::MAX;
/// Row sentinels for "none above/below": farther than any distance and any clamp (<= 8192)
/// on a MAX_SIDE map, and still inside i16 after subtracting a row.
const FAR_ABOVE: i16 = -20000;
const FAR_BELOW: i16 = 28000;

/// The exact transform with its scratch buffers, reused between calls.
#[derive(Debug, Default)]
pub struct Meijster {
    /// Column pass: nearest opposite row + 1 (0 = the virtual row -1), or NONE16; strip-major.
    cols: Vec<u16>,
    /// One row-pass scratch per block of rows.
    rows: Vec<RowScratch>,
    /// Output buffers of a windowed transform.
    win_dist: Vec<f32>,
    win_near: Vec<u32>,
}

/// Per-block scratch of the row pass (window-local column indices).
#[derive(Debug, Default)]
struct RowScratch {
    /// Squared vertical distance to the column's nearest opposite pixel, -1 when none.
    g2: Vec<i32>,
    /// Row of that pixel.
    ny: Vec<i32>,
    /// Squared distance per pixel of the row (i32::MAX where there is none).
    e2: Vec<i32>,
    /// The current run's hull, a stack of points [s, key = s^2 + g2] above a sentinel; then, for
    /// the parabolas kept by `emit`, [s, first owned x] with their g2 and packed nearest point.
    pts: Vec<[i64; 2]>,
    hg: Vec<i32>,
    hn: Vec<u32>,
    /// The row stage for small clamps (`bounded_rows.rs`).
    bounded: BoundedScratch,
}

impl Meijster {
    pub fn new() -> Meijster {
        Meijster::default()
    }

    /// Full transform of `walls` clamped at `max_dist` into a new field.
    pub fn compute(&mut self, walls: &WallMap, max_dist: u32) -> SignedField {
        let n = walls.width() as usize * walls.height() as usize;
        let clamp = effective_clamp(max_dist, walls.width(), walls.height());
        let mut field =
            SignedField::from_raw(walls.width(), walls.height(), clamp, vec![0.0; n], vec![NO_NEAR; n]);
        self.compute_into(walls, &mut field);
        field
    }

    /// Full transform into an existing field of the same size, keeping its clamp (no allocation
    /// after the first call of this size).
    pub fn compute_into(&mut self, walls: &WallMap, field: &mut SignedField) {
        if field.width != walls.width() || field.height != walls.height() {
            *field = self.compute(walls, field.max_dist);
            return;
        }
        let win = Rect::full(walls.width(), walls.height());
        transform(
            &mut self.cols,
            &mut self.rows,
            walls,
            field.max_dist,
            win,
            &mut field.dist,
            &mut field.near,
        );
    }

    /// Transform of the window `win` only (inner window edges see nothing beyond them); returns
    /// row-major distances and nearest points of the window.
    pub(crate) fn compute_window(&mut self, walls: &WallMap, clamp: u32, win: Rect) -> (&[f32], &[u32]) {
        let n = win.width() as usize * win.height() as usize;
        self.win_dist.resize(n, 0.0);
        self.win_near.resize(n, NO_NEAR);
        let (d, nn) = (&mut self.win_dist[..n], &mut self.win_near[..n]);
        transform(&mut self.cols, &mut self.rows, walls, clamp, win, d, nn);
        (&self.win_dist[..n], &self.win_near[..n])
    }
}

/// Both passes over `win`, writing `win`-sized row-major outputs.
fn transform(
    cols: &mut Vec<u16>,
    rows: &mut Vec<RowScratch>,
    walls: &WallMap,
    clamp: u32,
    win: Rect,
    out_dist: &mut [f32],
    out_near: &mut [u32],
) {
    let (ww, wh) = (win.width() as usize, win.height() as usize);
    if ww == 0 || wh == 0 {
        return;
    }
    let strips = ww.div_ceil(STRIP);
    cols.resize(strips * wh * STRIP, NONE16);
    cols.par_chunks_mut(wh * STRIP)
        .enumerate()
        .for_each(|(strip, out)| column_strip(walls, win, clamp, strip, out));

    let blocks = wh.div_ceil(BLOCK_ROWS);
    if rows.len() < blocks {
        rows.resize_with(blocks, RowScratch::default);
    }
    let cols = &cols[..];
    out_dist
        .par_chunks_mut(BLOCK_ROWS * ww)
        .zip(out_near.par_chunks_mut(BLOCK_ROWS * ww))
        .zip(rows[..blocks].par_iter_mut())
        .enumerate()
        .for_each(|(block, ((dist, near), sc))| {
            // Small clamps: a bounded brute-force row stage beats the envelope on the cave map
            // (its many short runs per row cost the envelope a hull each); both are exact and
            // canonical. Larger clamps combine the two (`beyond_reach_row`).
            let bounded = clamp <= bounded_rows::MAX_REACH;
            sc.bounded.reserve(ww);
            if !bounded {
                sc.reserve(ww);
            }
            let mut envelope_only = false;
            for (r, (dist, near)) in dist.chunks_exact_mut(ww).zip(near.chunks_exact_mut(ww)).enumerate() {
                let ly = block * BLOCK_ROWS + r;
                let input = RowInput { walls, win, clamp, cols, ly };
                if bounded {
                    bounded_rows::row(input, dist, near, &mut sc.bounded);
                } else {
                    envelope_only = beyond_reach_row(input, dist, near, sc, envelope_only);
                }
            }
        });
}

/// Row stage for a clamp beyond the bounded stage's reach: that stage settles every pixel
/// within its reach of the other kind, and the envelope then takes only the runs that hold a
/// pixel it left. Where most of a row lies beyond the reach (open areas, which the block's
/// previous row shows: `envelope_only`), the envelope alone is cheaper and takes the whole row.
/// Both give the same bits, so the choice changes the time only. Returns the choice for the
/// next row.
fn beyond_reach_row(
    input: RowInput,
    dist: &mut [f32],
    near: &mut [u32],
    sc: &mut RowScratch,
    envelope_only: bool,
) -> bool {
    let ww = input.win.width() as usize;
    let beyond = if envelope_only {
        row_pass(input, dist, near, sc, false)
    } else {
        let beyond = bounded_rows::row(input, dist, near, &mut sc.bounded);
        if beyond > 0 {
            row_pass(input, dist, near, sc, true);
        }
        beyond
    };
    beyond * ENVELOPE_ONLY_SHARE > ww
}

/// A row with more than 1 / ENVELOPE_ONLY_SHARE of its pixels beyond the bounded stage's reach
/// makes the next row run the envelope alone.
const ENVELOPE_ONLY_SHARE: usize = 4;

/// Column pass for one strip: per pixel, the nearest row of the other kind in its column
/// (ties to the upper row), limited to the window and to the clamp. Branch-free lanes of i16
/// so the compiler vectorises across the strip.
pub(super) fn column_strip(walls: &WallMap, win: Rect, clamp: u32, strip: usize, out: &mut [u16]) {
    let w = walls.width() as usize;
    let sx0 = win.x0 as usize + strip * STRIP;
    let lanes = STRIP.min(win.x1 as usize - sx0);
    let bits = walls.bits();
    let clamp = clamp.min(8192) as i16;
    // The virtual wall frame exists only where the window touches the map's edge.
    let top = if win.y0 == 0 { -1 } else { FAR_ABOVE };
    let bottom = if win.y1 == walls.height() { walls.height() as i16 } else { FAR_BELOW };
    let mut last_wall = [top; STRIP];
    let mut last_free = [FAR_ABOVE; STRIP];
    // Downward: distance to the nearest opposite pixel above.
    for (ly, y) in (win.y0..win.y1).enumerate() {
        let row = &bits[y as usize * w + sx0..][..lanes];
        let o = &mut out[ly * STRIP..][..lanes];
        let y = y as i16;
        for (((o, &wall), lw), lf) in o.iter_mut().zip(row).zip(&mut last_wall).zip(&mut last_free) {
            // m = all ones for a wall pixel: plain arithmetic, so the lanes vectorise.
            let m = -(wall as i16);
            *lw = (y & m) | (*lw & !m);
            *lf = (*lf & m) | (y & !m);
            *o = (y - ((*lf & m) | (*lw & !m))) as u16;
        }
    }
    // Upward: compare with the nearest opposite pixel below; encode the winner's row + 1.
    let mut next_wall = [bottom; STRIP];
    let mut next_free = [FAR_BELOW; STRIP];
    for (ly, y) in (win.y0..win.y1).enumerate().rev() {
        let row = &bits[y as usize * w + sx0..][..lanes];
        let o = &mut out[ly * STRIP..][..lanes];
        let y = y as i16;
        for (((o, &wall), nw), nf) in o.iter_mut().zip(row).zip(&mut next_wall).zip(&mut next_free) {
            let m = -(wall as i16);
            *nw = (y & m) | (*nw & !m);
            *nf = (*nf & m) | (y & !m);
            let down = ((*nf & m) | (*nw & !m)) - y;
            let up = *o as i16;
            let g = down.min(up);
            let row_of = if down < up { y + down } else { y - up };
            *o = if g > clamp { NONE16 } else { (row_of + 1) as u16 };
        }
    }
}

impl RowScratch {
    fn reserve(&mut self, ww: usize) {
        self.g2.resize(ww, 0);
        self.ny.resize(ww, 0);
        self.e2.resize(ww, 0);
        self.pts.resize(ww + 4, [0; 2]);
        self.hg.resize(ww + 4, 0);
        self.hn.resize(ww + 4, 0);
    }
}

/// What a row stage reads for one window row: the map, the window, the clamp, the strip-major
/// column pass and the row's index `ly` in the window.
#[derive(Clone, Copy)]
pub(super) struct RowInput<'a> {
    pub walls: &'a WallMap,
    pub win: Rect,
    pub clamp: u32,
    pub cols: &'a [u16],
    pub ly: usize,
}

/// Row pass for window row `ly`: runs of one kind, each with the envelope of its columns'
/// parabolas plus the two bounding opposite pixels. With `unsettled_only`, only the runs that
/// hold a pixel without a nearest point (one the bounded stage left) are computed. Returns how
/// many of the computed pixels lie beyond the bounded stage's reach.
fn row_pass(
    input: RowInput,
    dist: &mut [f32],
    near: &mut [u32],
    sc: &mut RowScratch,
    unsettled_only: bool,
) -> usize {
    let RowInput { walls, win, clamp, ly, .. } = input;
    let ww = win.width() as usize;
    let y = win.y0 as i32 + ly as i32;
    let row = &walls.bits()[y as usize * walls.width() as usize + win.x0 as usize..][..ww];
    let (g2, ny, e2) = (&mut sc.g2[..ww], &mut sc.ny[..ww], &mut sc.e2[..ww]);
    let (dist, near) = (&mut dist[..ww], &mut near[..ww]);
    if !unsettled_only {
        gather_columns(input, 0, ww - 1, g2, ny);
    }
    let left_edge = win.x0 == 0;
    let right_edge = win.x1 == walls.width();
    let mut hull = Hull { pts: &mut sc.pts, hg: &mut sc.hg, hn: &mut sc.hn };
    let reach2 = (bounded_rows::MAX_REACH * bounded_rows::MAX_REACH) as i32;
    let mut beyond = 0;
    let mut a = 0usize;
    while a < ww {
        let wall = row[a];
        let b = a + row[a..].iter().position(|&v| v != wall).unwrap_or(ww - a) - 1;
        // The bounding opposite pixels; past a map edge only the virtual frame of walls exists.
        let left = a > 0 || (left_edge && !wall);
        let right = b + 1 < ww || (right_edge && !wall);
        let whole = Run { a, b, left, right, from: a, to: b, y, x0: win.x0 as i32 };
        let run = if unsettled_only {
            let Some(from) = near[a..=b].iter().position(|&n| n == NO_NEAR) else {
                a = b + 1;
                continue;
            };
            gather_columns(input, a, b, g2, ny);
            unsettled_part(whole, a + from, near, ny)
        } else {
            whole
        };
        let q = hull.build(g2, run.a, run.b, run.left, run.right);
        let (e2, near) = (&mut e2[run.from..=run.to], &mut near[run.from..=run.to]);
        hull.emit(q, &run, g2, ny, e2, near);
        finish(e2, clamp, &mut dist[run.from..=run.to], near, wall);
        beyond += e2.iter().filter(|&&e2| e2 > reach2).count();
        a = b + 1;
    }
    beyond
}

/// Gathers columns a..=b of the input's window row from the strip-major column pass: squared
/// vertical distance to the column's nearest opposite pixel (-1 for none) and its row.
fn gather_columns(input: RowInput, a: usize, b: usize, g2: &mut [i32], ny: &mut [i32]) {
    let RowInput { win, cols, ly, .. } = input;
    let (wh, y) = (win.height() as usize, win.y0 as i32 + ly as i32);
    let mut x = a;
    while x <= b {
        let end = (x / STRIP * STRIP + STRIP - 1).min(b);
        let src = &cols[x / STRIP * wh * STRIP + ly * STRIP + x % STRIP..][..=end - x];
        for ((g2, ny), &r) in g2[x..=end].iter_mut().zip(&mut ny[x..=end]).zip(src) {
            let row_of = r as i32 - 1;
            *g2 = if r == NONE16 { -1 } else { (row_of - y) * (row_of - y) };
            *ny = row_of;
        }
        x = end + 1;
    }
}

/// The part of `run` the envelope must compute after the bounded stage: the pixels from the
/// first to the last it left without a nearest point (the first is `from`). A pixel x has an
/// opposite pixel within u(x), the nearest of its own column's and the run's bounding pixels,
/// so its nearest lies in the columns within u(x) of it: the hull needs only those (and the
/// bounding pixels only where they are among them). Pixels in between that the bounded stage
/// settled lie within its reach, closer than any of these u(x), and come out the same.
fn unsettled_part(run: Run, from: usize, near: &[u32], ny: &[i32]) -> Run {
    let to = run.a + near[run.a..=run.b].iter().rposition(|&n| n == NO_NEAR).unwrap_or(from - run.a);
    let mut reach = 0usize;
    for x in from..=to {
        if near[x] != NO_NEAR {
            continue;
        }
        let mut u = usize::MAX;
        if ny[x] != NONE16 as i32 - 1 {
            u = u.min(ny[x].abs_diff(run.y) as usize);
        }
        if run.left {
            u = u.min(x - run.a + 1);
        }
        if run.right {
            u = u.min(run.b + 1 - x);
        }
        reach = reach.max(u);
    }
    let (a, b) = (from.saturating_sub(reach).max(run.a), to.saturating_add(reach).min(run.b));
    Run { a, b, left: run.left && a == run.a, right: run.right && b == run.b, from, to, ..run }
}

/// Distances of a run of one kind from its squared distances, and no nearest point beyond the
/// clamp `clamp`; branch-free so it vectorises (sqrtps).
fn finish(e2: &[i32], clamp: u32, dist: &mut [f32], near: &mut [u32], wall: bool) {
    let clamp2 = (clamp as i64 * clamp as i64).min(i32::MAX as i64) as i32;
    let far = clamp as f32;
    // (Two loops: LLVM does not vectorise them fused.)
    for (d, &e2) in dist.iter_mut().zip(e2) {
        let e = (e2.min(clamp2) as f32).sqrt();
        *d = signed_value(wall, if e2 <= clamp2 { e } else { far });
    }
    for (n, &e2) in near.iter_mut().zip(e2) {
        *n = if e2 <= clamp2 { *n } else { NO_NEAR };
    }
}

/// The hull's bottom sentinel (see `Hull::build`): left of every column, above every key.
const SENTINEL_S: i64 = -(1 << 14);
const SENTINEL_KEY: i64 = 1 << 44;

/// Columns [a, b] of a run of one kind in window row `y` of a window starting at column `x0`,
/// with its bounding opposite pixels a - 1 (`left`) and b + 1 (`right`) where they exist and
/// count, and the pixels [from, to] to compute (all of [a, b], or a part: `unsettled_part`).
#[derive(Clone, Copy)]
struct Run {
    a: usize,
    b: usize,
    left: bool,
    right: bool,
    from: usize,
    to: usize,
    y: i32,
    x0: i32,
}

/// Lower envelope of the parabolas `(x - s)^2 + g2` of one run, built as the lower convex hull
/// of the points (s, s^2 + g2) by a monotone chain: Meijster's and Felzenszwalb–Huttenlocher's
/// stack in its dual form, with exact integer cross products instead of divisions.
struct Hull<'a> {
    pts: &'a mut [[i64; 2]],
    hg: &'a mut [i32],
    hn: &'a mut [u32],
}

impl Hull<'_> {
    /// Builds the hull of the run's points (the bounding pixels with g2 = 0 and every column
    /// with an opposite pixel); returns its size. A top is popped when its point is on or above
    /// the segment from the one below it to the new point: it is then never strictly lowest,
    /// and where it ties, the smaller column below it wins the tie anyway (canonical choice).
    #[inline(always)]
    fn build(&mut self, g2: &[i32], a: usize, b: usize, left: bool, right: bool) -> usize {
        let pts = &mut *self.pts;
        // The stack's bottom holds a sentinel point far left of and far above every real
        // point: each real point is then strictly below the segment from the sentinel to any
        // later point, so the first real point (smallest column: always a hull vertex) is never
        // popped and the pop loop needs no bounds test. Magnitudes: columns and keys stay below
        // 2^15 and 2^26, so the cross products stay below 2^59. The top two points live in
        // registers: (ps, pk) below (ts, tk).
        pts[0] = [SENTINEL_S, SENTINEL_KEY];
        let mut q = 1usize;
        let (mut ps, mut pk, mut ts, mut tk) = (SENTINEL_S, SENTINEL_KEY, 0i64, 0i64);
        let mut push = |s: i64, key: i64| {
            if q >= 2 {
                while (ts - ps) * (key - pk) <= (tk - pk) * (s - ps) {
                    q -= 1;
                    (ts, tk) = (ps, pk);
                    [ps, pk] = pts[q - 2];
                }
                (ps, pk) = (ts, tk);
            }
            pts[q] = [s, key];
            q += 1;
            (ts, tk) = (s, key);
        };
        if left {
            let s = a as i64 - 1;
            push(s, s * s);
        }
        for (s, &g) in (a as i64..).zip(&g2[a..=b]) {
            if g >= 0 {
                push(s, s * s + g as i64);
            }
        }
        if right {
            let s = b as i64 + 1;
            push(s, s * s);
        }
        q - 1
    }

    /// Writes squared distance and packed nearest point for the run's pixels `from..=to` from
    /// the hull of size `q`. On an exact tie the smaller column wins: the scan moves on only
    /// when strictly beaten.
    #[inline(always)]
    fn emit(&mut self, q: usize, run: &Run, g2: &[i32], ny: &[i32], e2: &mut [i32], near: &mut [u32]) {
        if q == 0 {
            e2.fill(i32::MAX);
            return;
        }
        // First integer x each parabola owns: floor(dkey / (2 ds)) + 1 after the previous one,
        // clamped to `from`. The f64 quotient's floor is exact: |dkey| < 2^27 and ds < 2^14, so a
        // non-integer quotient is at least 1/(2 ds) from an integer, far beyond f64 rounding.
        // Parabolas that own no integer x of the run are dropped, so the scan below moves on by
        // at most one parabola per x; the slot after the last kept one holds the end, to + 1.
        let (a, b) = (run.a as i64, run.b as i64);
        let (lo, hi) = (run.from as i64, run.to as i64);
        let (pts, hg, hn) = (&mut *self.pts, &mut *self.hg, &mut *self.hn);
        let [mut prev_s, mut prev_k] = pts[1];
        let mut kept = 0usize;
        for k in 1..=q {
            let [s, key] = pts[k];
            let t = if k == 1 {
                lo
            } else {
                let z = (key - prev_k) as f64 / (2 * (s - prev_s)) as f64;
                // floor without SSE4.1 (f64::floor would be a libm call): truncate, then step
                // down where truncation went up (negative non-integers).
                let tz = z as i64;
                (tz - ((tz as f64) > z) as i64 + 1).max(lo)
            };
            (prev_s, prev_k) = (s, key);
            if t > hi {
                break;
            }
            // The one kept before starts at the same x, so it owns nothing: replace it.
            kept -= (kept > 0 && pts[kept - 1][1] == t) as usize;
            // Bounding pixels are the opposite pixels of this row; columns have their own.
            let bound = s < a || s > b;
            let row_of = if bound { run.y } else { ny[s as usize] };
            pts[kept] = [s, t];
            hg[kept] = if bound { 0 } else { g2[s as usize] };
            hn[kept] = pack(run.x0 + s as i32, row_of);
            kept += 1;
        }
        pts[kept][1] = hi + 1;
        // Fill each kept parabola's pixels: plain loops over slices (no per-pixel search).
        for k in 0..kept {
            let ([s, t], end) = (pts[k], pts[k + 1][1]);
            let (from, to) = ((t - lo) as usize, (end - lo) as usize);
            let (g, n) = (hg[k], hn[k]);
            for (x, e) in (t..).zip(&mut e2[from..to]) {
                let dx = (x - s) as i32;
                *e = dx * dx + g;
            }
            near[from..to].fill(n);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::compare::brute_force;
    use crate::field::signed::unpack;
    use crate::field::{UNCLAMPED, testmaps};

    /// Asserts the field equals the brute force: every distance bit for bit, and every nearest
    /// point is the canonical one (at the minimal distance, smallest (x, y) among ties).
    fn assert_matches_brute_force(walls: &WallMap, clamp: u32, what: &str) {
        let field = Meijster::new().compute(walls, clamp);
        let brute = brute_force(walls);
        let d = field.max_dist() as u64;
        let mut checked = 0;
        for (i, &(e2, q)) in brute.iter().enumerate() {
            let wall = walls.bits()[i];
            let (want_d, want_n) = if e2 as u64 > d * d {
                (signed_value(wall, d as f32), NO_NEAR)
            } else {
                (signed_value(wall, (e2 as f32).sqrt()), pack(q.0, q.1))
            };
            let (x, y) = (i as u32 % walls.width(), i as u32 / walls.width());
            assert_eq!(field.dist[i].to_bits(), want_d.to_bits(), "{what}: distance at ({x}, {y})");
            assert_eq!(
                field.near[i],
                want_n,
                "{what}: nearest at ({x}, {y}): {:?} vs {q:?}",
                unpack(field.near[i])
            );
            checked += (want_n != NO_NEAR) as usize;
        }
        let any = brute.iter().any(|&(e2, _)| e2 != u32::MAX);
        assert!(checked > 0 || !any, "{what}: nothing within the clamp");
    }

    #[test]
    fn exact_edt_equals_brute_force_on_random_thin_maps() {
        for seed in 0..6 {
            assert_matches_brute_force(
                &testmaps::random_thin(64, 64, seed),
                UNCLAMPED,
                &format!("thin {seed}"),
            );
        }
        assert_matches_brute_force(&testmaps::cave(64, 64, 9), UNCLAMPED, "cave");
        assert_matches_brute_force(&testmaps::synthetic(70, 50), UNCLAMPED, "synthetic");
    }

    #[test]
    fn clamped_edt_equals_brute_force_clamped() {
        for (seed, clamp) in [(1, 1), (2, 3), (3, 7)] {
            assert_matches_brute_force(
                &testmaps::random_thin(64, 48, seed),
                clamp,
                &format!("clamp {clamp}"),
            );
        }
        // The default clamp, the largest that `bounded_rows.rs` handles alone, and the smallest
        // that adds the envelope; thin walls, caves and widths that are not a multiple of a strip.
        for clamp in [16, 30, 31] {
            assert_matches_brute_force(&testmaps::random_thin(67, 45, 4), clamp, "thin");
            assert_matches_brute_force(&testmaps::cave(96, 80, 5), clamp, "cave");
            assert_matches_brute_force(&testmaps::synthetic(70, 50), clamp, "synthetic");
            assert_matches_brute_force(&testmaps::random_thin(1, 9, 6), clamp, "one column");
            assert_matches_brute_force(&testmaps::random_thin(40, 1, 7), clamp, "one row");
        }
    }

    /// Pixels beyond the bounded stage's reach: rows with a few of them (the envelope takes
    /// only their runs) and rows with many (the next row runs the envelope alone).
    #[test]
    fn unclamped_edt_equals_brute_force_beyond_the_bounded_reach() {
        let mut sparse = WallMap::new(150, 120).unwrap_or_else(|e| panic!("{e}"));
        for (x, y) in [(40, 30), (41, 30), (100, 70), (20, 100)] {
            sparse.set(x, y, true);
        }
        sparse.fill_rect(Rect::new(60, 90, 130, 92), true);
        // Thin diagonal walls (seeds off every axis) and a wall block with a hole.
        let mut lines = WallMap::new(170, 140).unwrap_or_else(|e| panic!("{e}"));
        testmaps::line(&mut lines, (0, 20), (169, 110), true);
        testmaps::line(&mut lines, (120, 0), (60, 139), true);
        lines.fill_rect(Rect::new(10, 80, 50, 130), true);
        lines.fill_rect(Rect::new(25, 100, 30, 104), false);
        let (mut many, mut few) = (0, 0);
        for (walls, what) in [(sparse, "sparse"), (lines, "lines")] {
            let reach2 = bounded_rows::MAX_REACH * bounded_rows::MAX_REACH;
            let brute = brute_force(&walls);
            let w = walls.width() as usize;
            let beyond: Vec<usize> =
                brute.chunks(w).map(|row| row.iter().filter(|&&(e2, _)| e2 > reach2).count()).collect();
            many += beyond.iter().filter(|&&n| n * ENVELOPE_ONLY_SHARE > w).count();
            few += beyond.iter().filter(|&&n| n > 0 && n * ENVELOPE_ONLY_SHARE <= w).count();
            assert_matches_brute_force(&walls, UNCLAMPED, what);
        }
        assert!(many >= 8 && few >= 8, "{many} rows with many, {few} with few beyond the reach");
    }

    #[test]
    fn degenerate_shapes_equal_brute_force() {
        // One pixel, one row, one column, widths that are not a multiple of the strip width.
        // 4096 x 2: the widest map, long runs (the hull's sentinel and i64 magnitudes).
        let cases = [(1, 1, 0), (1, 1, 1), (37, 1, 2), (1, 41, 3), (33, 9, 4), (65, 17, 5), (4096, 2, 6)];
        for (w, h, seed) in cases {
            assert_matches_brute_force(&testmaps::random_thin(w, h, seed), UNCLAMPED, &format!("{w}x{h}"));
        }
        let mut one_wall = WallMap::new(5, 5).unwrap_or_else(|e| panic!("{e}"));
        one_wall.set(2, 2, true);
        assert_matches_brute_force(&one_wall, UNCLAMPED, "one wall");
    }

    #[test]
    fn identical_output_at_one_two_and_three_threads() {
        let walls = testmaps::cave(301, 203, 4);
        let run = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build();
            let pool = pool.unwrap_or_else(|e| panic!("thread pool: {e}"));
            pool.install(|| {
                let full = Meijster::new().compute(&walls, UNCLAMPED);
                let mut windowed = Meijster::new().compute(&walls, 16);
                let mut changed = walls.clone();
                changed.fill_rect(Rect::new(100, 50, 140, 90), false);
                windowed.update_window(&changed, Rect::new(100, 50, 140, 90));
                (full, windowed)
            })
        };
        let one = run(1);
        assert!(one == run(2), "2 threads differ from 1");
        assert!(one == run(3), "3 threads differ from 1");
    }
}
