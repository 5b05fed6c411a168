//! Coarse clearance of a signed field: per `TILE` x `TILE` tile, the largest signed distance in
//! it (the pixel nearest to a wall, or deepest in one). A point whose tile maximum is below
//! `-m` is farther than `m` from every wall, and the answer comes from an array 256 times smaller
//! than the field: small enough to stay in cache while the particle step sweeps the map, where
//! the field's rows are not (perf put about half of the integrate stage's samples on its one
//! field read per particle). Conservative: "clear" here implies clear at the pixel; otherwise
//! ask the pixel.

use super::signed::SignedField;
use super::wallmap::Rect;
use glam::Vec4;

/// Tile side in pixels.
pub const TILE: u32 = 16;

#[derive(Clone, Debug, Default)]
pub struct Tiles {
    /// Tiles per row and per column.
    tw: u32,
    th: u32,
    /// Largest signed distance per tile, row-major.
    max: Vec<f32>,
}

impl Tiles {
    /// The tiles of `field`.
    pub fn new(field: &SignedField) -> Tiles {
        let (tw, th) = (field.width().div_ceil(TILE), field.height().div_ceil(TILE));
        let mut t = Tiles { tw, th, max: vec![f32::NEG_INFINITY; (tw * th) as usize] };
        t.update(field, Rect::full(field.width(), field.height()));
        t
    }

    /// Recomputes the tiles that overlap `changed` (pixels) after `field` changed there; a
    /// field of another size rebuilds all.
    pub fn update(&mut self, field: &SignedField, changed: Rect) {
        if (self.tw, self.th) != (field.width().div_ceil(TILE), field.height().div_ceil(TILE)) {
            *self = Tiles::new(field);
            return;
        }
        let (w, h) = (field.width(), field.height());
        let changed = changed.grow_clipped(0, w, h);
        let dist = field.distances();
        for ty in changed.y0 / TILE..changed.y1.div_ceil(TILE) {
            for tx in changed.x0 / TILE..changed.x1.div_ceil(TILE) {
                let (x0, x1) = (tx * TILE, ((tx + 1) * TILE).min(w));
                let rows = ty * TILE..((ty + 1) * TILE).min(h);
                let m = rows
                    .flat_map(|y| &dist[(y * w + x0) as usize..(y * w + x1) as usize])
                    .fold(f32::NEG_INFINITY, |m, &d| m.max(d));
                self.max[(ty * self.tw + tx) as usize] = m;
            }
        }
    }

    /// True when pixel (x, y) of the map lies in a tile whose every pixel is farther than
    /// `margin` from the walls (free, with signed distance below `-margin`).
    #[inline]
    pub fn clear(&self, x: u32, y: u32, margin: f32) -> bool {
        self.largest(x, y) < -margin
    }

    /// `clear` of the pixels under four positions inside the map (`x`, `y`: their coordinates
    /// in pixels, `0 <= x < width`): true when all four are. The tile indices come from vector
    /// operations: truncating `x / TILE` is the tile column (`x >= 0`; dividing by a power of
    /// two is exact), and the index `row * columns + column` is an exact integer in f32 for any
    /// map under 2^24 tiles.
    #[inline]
    pub fn clear4(&self, x: Vec4, y: Vec4, margin: f32) -> bool {
        let per_tile = Vec4::splat(1.0 / TILE as f32);
        let (tx, ty) = (trunc4(x * per_tile), trunc4(y * per_tile));
        let index = ints4(ty * Vec4::splat(self.tw as f32) + tx);
        let largest = index.map(|i| self.max.get(i as usize).copied().unwrap_or(f32::INFINITY));
        Vec4::from_array(largest).cmplt(Vec4::splat(-margin)).all()
    }

    /// The largest signed distance in the tile of pixel (x, y); infinite outside the map.
    #[inline(always)]
    fn largest(&self, x: u32, y: u32) -> f32 {
        let (tx, ty) = (x / TILE, y / TILE);
        if tx < self.tw && ty < self.th { self.max[(ty * self.tw + tx) as usize] } else { f32::INFINITY }
    }
}

/// The four lanes truncated toward zero, as floats again (`0 <= v < 2^24`: exact).
#[inline(always)]
fn trunc4(v: Vec4) -> Vec4 {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::_mm_cvtepi32_ps;
        // SAFETY: SSE2 is part of every x86-64 CPU (the baseline target).
        unsafe { _mm_cvtepi32_ps(cvtt4(v)) }.into()
    }
    #[cfg(not(target_arch = "x86_64"))]
    v.trunc()
}

/// The four lanes, whole numbers in `0..2^24`, as integers.
#[inline(always)]
fn ints4(v: Vec4) -> [u32; 4] {
    #[cfg(target_arch = "x86_64")]
    return bytemuck::cast(cvtt4(v));
    #[cfg(not(target_arch = "x86_64"))]
    return v.to_array().map(|x| x as u32);
}

/// One truncating conversion of four lanes (a lane out of the i32 range gives i32::MIN, never
/// undefined behaviour).
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn cvtt4(v: Vec4) -> std::arch::x86_64::__m128i {
    // SAFETY: SSE2 is part of every x86-64 CPU (the baseline target).
    unsafe { std::arch::x86_64::_mm_cvttps_epi32(v.into()) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::testmaps;

    #[test]
    fn a_clear_tile_means_every_pixel_in_it_is_clear_and_updates_follow_the_field() {
        let mut walls = testmaps::cave(256, 192, 3);
        let mut field = SignedField::exact(&walls);
        let mut tiles = Tiles::new(&field);
        let check = |field: &SignedField, tiles: &Tiles| {
            let mut clear = 0;
            for y in 0..field.height() {
                for x in 0..field.width() {
                    for margin in [0.5, 3.5, 8.0] {
                        if tiles.clear(x, y, margin) {
                            assert!(field.distance_at(x, y) < -margin, "({x}, {y}) margin {margin}");
                            clear += 1;
                        }
                    }
                }
            }
            clear
        };
        let clear = check(&field, &tiles);
        // Four at a time: the same answers, at fractional positions and tile edges too.
        let (w, h) = (field.width() as f32, field.height() as f32);
        let mut agree = 0;
        for k in 0..20_000u32 {
            // Four positions close together, as a group of particles is: the base spreads
            // over the map, the lanes within 18 px of it (across tile edges).
            let t = k as f32 * 0.618_034;
            let at = |j: u32| ((t * 37.1 + j as f32 * 5.9) % w, (t * 11.3 + j as f32 * 4.3) % h);
            let p = [at(0), at(1), at(2), at(3)];
            let (x, y) = (Vec4::from_array(p.map(|q| q.0)), Vec4::from_array(p.map(|q| q.1)));
            let one = p.iter().all(|&(x, y)| tiles.clear(x as u32, y as u32, 2.5));
            assert_eq!(tiles.clear4(x, y, 2.5), one, "{p:?}");
            agree += one as u32;
        }
        assert!((10..19_990).contains(&agree), "both answers occur: {agree}");
        assert!(clear > 2000, "the test map has open tiles: {clear} clear pixel tests");
        // Melt a block: the tiles it reaches follow the updated field.
        let rect = Rect { x0: 90, y0: 60, x1: 150, y1: 110 };
        walls.fill_rect(rect, false);
        field.update_window(&walls, rect);
        tiles.update(&field, rect.grow_clipped(field.max_dist(), field.width(), field.height()));
        check(&field, &tiles);
        let fresh = Tiles::new(&field);
        assert_eq!(
            fresh.max.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
            tiles.max.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
        );
    }
}
