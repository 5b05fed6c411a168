//! What the approximate methods share: padded seed grids (the pixels a transform measures the
//! distance to, walls with the virtual frame or free pixels), the two-pass raster sweep of
//! chamfer and dead reckoning, and assembling a [`SignedField`] from the two unsigned results.
//!
//! A signed field needs two transforms: to the walls (read at free pixels) and to free space
//! (read at wall pixels). Each method runs both, then [`assemble`] picks per pixel, so every
//! method produces exactly the shape of the exact field and `compare.rs` can measure it.
//! Sources: the two-pass sweep is Rosenfeld & Pfaltz (1966) / Borgefors (1986); see
//! `chamfer.rs` and `dead_reckoning.rs`.

use super::signed::{NO_NEAR, SignedField, effective_clamp, pack, signed_value, unpack};
use super::wallmap::WallMap;

/// Which pixels are seeds of a transform.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Target {
    /// Wall pixels and the one-pixel virtual frame around the map (outside counts as wall).
    Walls,
    /// Free pixels (there are none outside the map).
    Free,
}

/// A map-sized grid with `pad` extra pixels on each side, row-major.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Grid {
    pub w: usize,
    pub h: usize,
    pub pad: usize,
    /// Padded width (row stride).
    pub pw: usize,
    pub ph: usize,
}

impl Grid {
    pub fn new(walls: &WallMap, pad: usize) -> Grid {
        let (w, h) = (walls.width() as usize, walls.height() as usize);
        Grid { w, h, pad, pw: w + 2 * pad, ph: h + 2 * pad }
    }

    /// Index of map pixel (x, y); x, y may be down to -pad.
    #[inline]
    pub fn idx(&self, x: i32, y: i32) -> usize {
        (y + self.pad as i32) as usize * self.pw + (x + self.pad as i32) as usize
    }

    /// Map coordinates of a padded index.
    #[inline]
    pub fn xy(&self, i: usize) -> (i32, i32) {
        ((i % self.pw) as i32 - self.pad as i32, (i / self.pw) as i32 - self.pad as i32)
    }

    /// Whether padded pixel (x, y) in map coordinates is a seed of `target`. Only the first
    /// ring outside the map is the virtual frame; rings beyond it are nothing (no pixel of the
    /// map is nearer to them than to the frame, so they never matter).
    pub fn is_seed(&self, walls: &WallMap, target: Target, x: i32, y: i32) -> bool {
        let (w, h) = (self.w as i32, self.h as i32);
        let inside = x >= 0 && y >= 0 && x < w && y < h;
        match target {
            Target::Walls => {
                if inside {
                    walls.is_wall_i(x, y)
                } else {
                    x >= -1 && y >= -1 && x <= w && y <= h
                }
            }
            Target::Free => inside && !walls.is_wall_i(x, y),
        }
    }

    /// Per padded pixel: itself (packed) if it is a seed of `target`, else [`NO_NEAR`].
    pub fn seed_points(&self, walls: &WallMap, target: Target) -> Vec<u32> {
        let pad = self.pad as i32;
        let mut out = Vec::with_capacity(self.pw * self.ph);
        for y in -pad..self.ph as i32 - pad {
            for x in -pad..self.pw as i32 - pad {
                out.push(if self.is_seed(walls, target, x, y) { pack(x, y) } else { NO_NEAR });
            }
        }
        out
    }
}

/// Euclidean distance between pixel centres of (x, y) and a packed point.
#[inline]
pub(crate) fn euclid(x: i32, y: i32, near: u32) -> f32 {
    let (nx, ny) = unpack(near);
    let (dx, dy) = (nx - x, ny - y);
    ((dx * dx + dy * dy) as f32).sqrt()
}

/// Offsets of one half of a raster-sweep mask (neighbours visited before the centre in
/// raster order: dy < 0, or dy == 0 and dx < 0) with their integer weights.
pub(crate) type HalfMask = &'static [(i32, i32, u32)];

/// The two-pass raster sweep over the map's pixels of a padded grid: forward (top-left to
/// bottom-right) with `half`, then backward with the mirrored offsets. `relax(p, n, weight)`
/// offers neighbour `n`'s value to pixel `p` (padded indices). Sequential by nature: each pixel
/// reads what the same pass has just written (the talk: "parallel versions exist, but...").
pub(crate) fn sweep(grid: &Grid, half: HalfMask, mut relax: impl FnMut(usize, usize, u32)) {
    let pw = grid.pw as isize;
    let offsets: Vec<(isize, u32)> =
        half.iter().map(|&(dx, dy, wt)| (dy as isize * pw + dx as isize, wt)).collect();
    for y in 0..grid.h as i32 {
        let row = grid.idx(0, y);
        for p in row..row + grid.w {
            for &(off, wt) in &offsets {
                relax(p, (p as isize + off) as usize, wt);
            }
        }
    }
    for y in (0..grid.h as i32).rev() {
        let row = grid.idx(0, y);
        for p in (row..row + grid.w).rev() {
            for &(off, wt) in &offsets {
                relax(p, (p as isize - off) as usize, wt);
            }
        }
    }
}

/// Builds the signed field from per-pixel unsigned results: `pick(map index, is_wall)` returns
/// the distance between centres to the nearest pixel of the other kind and that pixel packed
/// (from the transform to the walls for a free pixel, to free space for a wall pixel), or
/// (infinity, NO_NEAR) when there is none. The field is clamped only at width + height.
pub(crate) fn assemble(walls: &WallMap, mut pick: impl FnMut(usize, bool) -> (f32, u32)) -> SignedField {
    let clamp = effective_clamp(super::UNCLAMPED, walls.width(), walls.height());
    let far = clamp as f32;
    let (dist, near): (Vec<f32>, Vec<u32>) = walls
        .bits()
        .iter()
        .enumerate()
        .map(|(i, &wall)| {
            let (e, n) = pick(i, wall);
            if n == NO_NEAR || e >= far {
                (signed_value(wall, far), NO_NEAR)
            } else {
                (signed_value(wall, e), n)
            }
        })
        .unzip();
    SignedField::from_raw(walls.width(), walls.height(), clamp, dist, near)
}

/// Runs an unsigned transform for both targets (in parallel: they are independent) and
/// assembles the signed field. `run(target)` returns padded (distance, nearest) grids.
pub(crate) fn signed_from<F>(walls: &WallMap, grid: &Grid, run: F) -> SignedField
where
    F: Fn(Target) -> (Vec<f32>, Vec<u32>) + Sync,
{
    let ((dw, nw), (df, nf)) = rayon::join(|| run(Target::Walls), || run(Target::Free));
    // Pixels come in row-major order: walk the padded index along (skipping the padding at
    // each row end) instead of dividing.
    let (w, skip) = (grid.w, 2 * grid.pad);
    let (mut p, mut col) = (grid.idx(0, 0), 0);
    assemble(walls, |_, wall| {
        let at = p;
        col += 1;
        p += 1;
        if col == w {
            (col, p) = (0, p + skip);
        }
        if wall { (df[at], nf[at]) } else { (dw[at], nw[at]) }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_is_one_ring_of_wall_seeds_and_free_seeds_stay_inside() {
        let walls = WallMap::new(4, 3).unwrap_or_else(|e| panic!("{e}"));
        let g = Grid::new(&walls, 2);
        let seeds = g.seed_points(&walls, Target::Walls);
        let count = seeds.iter().filter(|&&s| s != NO_NEAR).count();
        assert_eq!(count, 6 * 5 - 4 * 3); // the 1-px ring only
        assert_eq!(seeds[g.idx(-1, -1)], pack(-1, -1));
        assert_eq!(seeds[g.idx(-2, 0)], NO_NEAR);
        let free = g.seed_points(&walls, Target::Free);
        assert_eq!(free.iter().filter(|&&s| s != NO_NEAR).count(), 12);
        assert_eq!(g.xy(g.idx(3, 2)), (3, 2));
        assert_eq!(euclid(0, 0, pack(3, 4)), 5.0);
    }
}
