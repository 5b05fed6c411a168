//! Coarse clearance of a signed field: per `TILE` x `TILE` tile, the largest signed distance in
//! it (the pixel nearest to a wall, or deepest in one). A point whose tile maximum is below
//! `-m` is farther than `m` from every wall, and the answer comes from an array 256 times smaller
//! than the field: small enough to stay in cache while the particle step sweeps the map, where
//! the field's rows are not (perf put about half of the integrate stage's samples on its one
//! field read per particle). Conservative: "clear" here implies clear at the pixel; otherwise
//! ask the pixel.
//!
//! Per tile also the shape of the walls near it where that is one straight face (`Flat`): the
//! floor, ceiling and side walls of a box or a level's straight edges, where most resting
//! particles touch a wall. There the nearest wall point is the foot of the perpendicular, and
//! the push-out needs no search (`SignedField::push_out_flat`).

use super::signed::SignedField;
use super::wallmap::Rect;
use glam::Vec4;

/// Tile side in pixels.
pub const TILE: u32 = 16;

/// How far around a tile (px) its `Flat` holds: a disc of at most this radius centred in the
/// tile meets no wall but that face.
pub const FLAT_MARGIN: u32 = 4;

/// The walls within `FLAT_MARGIN` of a tile, where they are exactly one axis-aligned
/// half-plane (outside the map counts as wall): the pixels of row or column `at` onwards are
/// wall, those before it free (`Floor`, `Right`), or the other way round (`Ceiling`, `Left`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Flat {
    /// Anything else: no wall near, a corner, a slope, rock on both sides.
    #[default]
    Other,
    /// Rows `y >= at` are wall.
    Floor(i32),
    /// Rows `y < at` are wall.
    Ceiling(i32),
    /// Columns `x < at` are wall.
    Left(i32),
    /// Columns `x >= at` are wall.
    Right(i32),
}

#[derive(Clone, Debug, Default)]
pub struct Tiles {
    /// Tiles per row and per column.
    tw: u32,
    th: u32,
    /// Largest signed distance per tile, row-major.
    max: Vec<f32>,
    /// The wall face near each tile, row-major.
    flat: Vec<Flat>,
}

impl Tiles {
    /// The tiles of `field`.
    pub fn new(field: &SignedField) -> Tiles {
        let (tw, th) = (field.width().div_ceil(TILE), field.height().div_ceil(TILE));
        let n = (tw * th) as usize;
        let mut t = Tiles { tw, th, max: vec![f32::NEG_INFINITY; n], flat: vec![Flat::Other; n] };
        t.update(field, Rect::full(field.width(), field.height()));
        t
    }

    /// Recomputes the tiles that overlap `changed` (pixels) after `field` changed there, and
    /// the faces of those within `FLAT_MARGIN` of it; a field of another size rebuilds all.
    pub fn update(&mut self, field: &SignedField, changed: Rect) {
        if (self.tw, self.th) != (field.width().div_ceil(TILE), field.height().div_ceil(TILE)) {
            *self = Tiles::new(field);
            return;
        }
        let (w, h) = (field.width(), field.height());
        let changed = changed.grow_clipped(FLAT_MARGIN, w, h);
        let dist = field.distances();
        for ty in changed.y0 / TILE..changed.y1.div_ceil(TILE) {
            for tx in changed.x0 / TILE..changed.x1.div_ceil(TILE) {
                let (x0, x1) = (tx * TILE, ((tx + 1) * TILE).min(w));
                let rows = ty * TILE..((ty + 1) * TILE).min(h);
                let m = rows
                    .flat_map(|y| &dist[(y * w + x0) as usize..(y * w + x1) as usize])
                    .fold(f32::NEG_INFINITY, |m, &d| m.max(d));
                self.max[(ty * self.tw + tx) as usize] = m;
                self.flat[(ty * self.tw + tx) as usize] = face(field, tx, ty);
            }
        }
    }

    /// The wall face near the tile of pixel (x, y) of the map (`Other` outside it).
    #[inline(always)]
    pub fn flat(&self, x: u32, y: u32) -> Flat {
        let (tx, ty) = (x / TILE, y / TILE);
        if tx < self.tw && ty < self.th { self.flat[(ty * self.tw + tx) as usize] } else { Flat::Other }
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

/// The `Flat` of tile (tx, ty): the walls of the tile grown by `FLAT_MARGIN`, tested against
/// the half-plane whose edge is where the region's first column (then first row) turns from
/// its corner's kind to the other.
fn face(field: &SignedField, tx: u32, ty: u32) -> Flat {
    let m = FLAT_MARGIN as i32;
    let (x0, y0) = ((tx * TILE) as i32 - m, (ty * TILE) as i32 - m);
    let (x1, y1) = (x0 + (TILE as i32) + 2 * m, y0 + (TILE as i32) + 2 * m);
    let wall = |x: i32, y: i32| field.is_wall_px(x, y);
    let corner = wall(x0, y0);
    // Every pixel of the region is wall exactly where `half` says.
    let exactly =
        |half: &dyn Fn(i32, i32) -> bool| (y0..y1).all(|y| (x0..x1).all(|x| wall(x, y) == half(x, y)));
    // The first index past `lo` where `along` differs from the corner, strictly inside.
    let edge = |along: &dyn Fn(i32) -> bool, lo: i32, hi: i32| (lo + 1..hi).find(|&k| along(k) != corner);
    if let Some(at) = edge(&|y| wall(x0, y), y0, y1)
        && exactly(&|_, y| (y < at) == corner)
    {
        return if corner { Flat::Ceiling(at) } else { Flat::Floor(at) };
    }
    if let Some(at) = edge(&|x| wall(x, y0), x0, x1)
        && exactly(&|x, _| (x < at) == corner)
    {
        return if corner { Flat::Left(at) } else { Flat::Right(at) };
    }
    Flat::Other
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
        assert_eq!(fresh.flat, tiles.flat);
    }

    #[test]
    fn a_box_has_flat_faces_along_its_walls_and_none_at_its_corners() {
        let mut walls = crate::field::WallMap::new(96, 64).unwrap();
        walls.fill_rect(Rect::new(0, 0, 96, 64), true);
        walls.fill_rect(Rect::new(4, 4, 92, 60), false);
        let tiles = Tiles::new(&SignedField::exact(&walls));
        // Mid-floor, mid-ceiling and the two sides (tiles 16 px; the box is 6 x 4 tiles).
        assert_eq!(tiles.flat(40, 62), Flat::Floor(60));
        assert_eq!(tiles.flat(40, 1), Flat::Ceiling(4));
        assert_eq!(tiles.flat(2, 30), Flat::Left(4));
        assert_eq!(tiles.flat(94, 30), Flat::Right(92));
        // Corners see two faces; the middle sees none within the margin.
        assert_eq!(tiles.flat(2, 2), Flat::Other);
        assert_eq!(tiles.flat(93, 61), Flat::Other);
        assert_eq!(tiles.flat(40, 30), Flat::Other);
        // A notch in the floor spoils its tile and the neighbours within the margin only.
        walls.fill_rect(Rect::new(40, 59, 41, 60), true);
        let tiles = Tiles::new(&SignedField::exact(&walls));
        assert_eq!(tiles.flat(40, 62), Flat::Other);
        assert_eq!(tiles.flat(70, 62), Flat::Floor(60));
    }
}
