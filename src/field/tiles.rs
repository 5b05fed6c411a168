//! Coarse clearance of a signed field: per `TILE` x `TILE` tile, the largest signed distance in
//! it (the pixel nearest to a wall, or deepest in one). A point whose tile maximum is below
//! `-m` is farther than `m` from every wall, and the answer comes from an array 256 times smaller
//! than the field: small enough to stay in cache while the particle step sweeps the map, where
//! the field's rows are not (perf put about half of the integrate stage's samples on its one
//! field read per particle). Conservative: "clear" here implies clear at the pixel; otherwise
//! ask the pixel.

use super::signed::SignedField;
use super::wallmap::Rect;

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
        let (tx, ty) = (x / TILE, y / TILE);
        tx < self.tw && ty < self.th && self.max[(ty * self.tw + tx) as usize] < -margin
    }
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
