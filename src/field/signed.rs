//! The signed distance field that the simulation collides against, in the shape every method
//! of this module produces, so approximations can be measured against the exact one.
//!
//! After the GDC 2010 PixelJunk Shooter talk (seed, Episode 3): "wall core is bright, wall
//! boundary is 0.5, gets darker as you move away from the wall"; "> 0.5 => collision". Here the
//! field stores signed pixel distances (the picture is [`SignedField::brightness`]) and, per
//! pixel, the nearest pixel of the other kind, so that push-out can use the exact direction
//! where a 4-sample gradient vanishes (design notes: `../shared/DESIGN.md`, "Distance fields").
//!
//! Convention: with `e` the Euclidean distance between pixel centres, a free pixel stores
//! `-(e(nearest wall pixel) - 0.5)` and a wall pixel `+(e(nearest free pixel) - 0.5)`, so the
//! bilinear interpolation between a wall and a free neighbour is 0 on their shared edge.
//! Outside the map counts as wall: the transforms see a one-pixel virtual wall frame, so a
//! nearest wall can sit at x = -1, y = -1, x = width or y = height.
//!
//! Clamping: every field has a maximum distance `D` ([`SignedField::max_dist`]). Pixels whose
//! nearest opposite pixel is farther than `D` (or that have none at all, e.g. every wall pixel of
//! a map without free space) store `±(D - 0.5)` and no nearest point. [`SignedField::exact`] uses
//! [`DEFAULT_MAX_DIST`]; pass [`UNCLAMPED`] to [`SignedField::exact_clamped`] for a field clamped
//! only at width + height, larger than any in-map distance: that is the "infinite" value.

use glam::Vec2;

use super::meijster::Meijster;
use super::wallmap::{Rect, WallMap};

/// Default clamp distance `D` in pixels: push-out with particle radii of a few pixels and
/// ray-marching (steps of up to D) need no more, and the windowed update then recomputes a
/// window of (changed + 4D)^2 pixels: 80 x 80 for a 16 x 16 melt.
pub const DEFAULT_MAX_DIST: u32 = 16;

/// Ask for no practical clamp: the effective clamp becomes width + height.
pub const UNCLAMPED: u32 = u32::MAX;

/// Signed distances over this many pixels map to the ends of the brightness ramp.
pub const BRIGHTNESS_RANGE_PX: f32 = 16.0;

/// No nearest point (none exists within the clamp distance).
pub(crate) const NO_NEAR: u32 = u32::MAX;

/// Packs a pixel coordinate in -1..=MAX_SIDE (the virtual frame included) into a u32.
#[inline]
pub(crate) fn pack(x: i32, y: i32) -> u32 {
    (((y + 1) as u32) << 16) | (x + 1) as u32
}

/// Inverse of [`pack`].
#[inline]
pub(crate) fn unpack(v: u32) -> (i32, i32) {
    ((v & 0xFFFF) as i32 - 1, (v >> 16) as i32 - 1)
}

/// The clamp a field of this size really uses: `max_dist` limited to 1..=width+height.
pub(crate) fn effective_clamp(max_dist: u32, width: u32, height: u32) -> u32 {
    max_dist.clamp(1, width + height)
}

/// Signed value of a pixel from its unsigned centre distance `e` (>= 1, already <= clamp):
/// `e - 0.5` for a wall, its negation (bit for bit `0.5 - e`) for a free pixel. A select, not a
/// branch, so loops over it vectorise.
#[inline]
pub(crate) fn signed_value(wall: bool, e: f32) -> f32 {
    let v = e - 0.5;
    if wall { v } else { -v }
}

/// Exact signed EDT with nearest points (or an approximation of it in the same shape).
#[derive(Debug)]
pub struct SignedField {
    pub(crate) width: u32,
    pub(crate) height: u32,
    /// Effective clamp distance D in pixels.
    pub(crate) max_dist: u32,
    /// Signed distance per pixel, row-major.
    pub(crate) dist: Vec<f32>,
    /// Packed nearest opposite pixel per pixel ([`pack`]), or [`NO_NEAR`].
    pub(crate) near: Vec<u32>,
    /// Scratch reused by [`SignedField::update_window`]; not part of the field's value.
    scratch: Meijster,
}

impl Clone for SignedField {
    fn clone(&self) -> SignedField {
        SignedField::from_raw(self.width, self.height, self.max_dist, self.dist.clone(), self.near.clone())
    }
}

/// Equality is bit equality of every stored value (distances compared with `to_bits`).
impl PartialEq for SignedField {
    fn eq(&self, other: &SignedField) -> bool {
        self.width == other.width
            && self.height == other.height
            && self.max_dist == other.max_dist
            && self.near == other.near
            && self.dist.iter().zip(&other.dist).all(|(a, b)| a.to_bits() == b.to_bits())
    }
}

impl SignedField {
    /// Exact signed EDT (Meijster) clamped at [`DEFAULT_MAX_DIST`], rayon-parallel.
    pub fn exact(walls: &WallMap) -> SignedField {
        SignedField::exact_clamped(walls, DEFAULT_MAX_DIST)
    }

    /// Exact signed EDT clamped at `max_dist` pixels ([`UNCLAMPED`] for width + height).
    pub fn exact_clamped(walls: &WallMap, max_dist: u32) -> SignedField {
        Meijster::new().compute(walls, max_dist)
    }

    /// Assembles a field from parts; `dist` and `near` are row-major, width x height long.
    pub(crate) fn from_raw(
        width: u32,
        height: u32,
        max_dist: u32,
        dist: Vec<f32>,
        near: Vec<u32>,
    ) -> SignedField {
        debug_assert_eq!(dist.len(), width as usize * height as usize);
        debug_assert_eq!(near.len(), dist.len());
        SignedField { width, height, max_dist, dist, near, scratch: Meijster::default() }
    }

    pub fn width(&self) -> u32 {
        self.width
    }

    pub fn height(&self) -> u32 {
        self.height
    }

    /// The clamp distance D in pixels (width + height for an unclamped field).
    pub fn max_dist(&self) -> u32 {
        self.max_dist
    }

    /// Signed px distance of a pixel: > 0 inside walls, < 0 in free space. Outside the map the
    /// value continues the nearest edge pixel's with slope 1 (outside counts as wall).
    #[inline]
    pub fn distance_at(&self, x: u32, y: u32) -> f32 {
        // In the map (the integrate stage's one read per particle): a plain look-up.
        if x < self.width && y < self.height {
            return self.dist[(y * self.width + x) as usize];
        }
        self.value(x as i64, y as i64)
    }

    /// Nearest pixel of the other kind (a wall pixel for a free pixel, possibly on the virtual
    /// frame at -1 or width/height; a free pixel for a wall pixel), if one lies within the clamp.
    pub fn nearest_at(&self, x: u32, y: u32) -> Option<(i32, i32)> {
        if x >= self.width || y >= self.height {
            return None;
        }
        let v = self.near[(y * self.width + x) as usize];
        (v != NO_NEAR).then(|| unpack(v))
    }

    /// True when the pixel is a wall (its stored distance is positive).
    pub(crate) fn is_wall_px(&self, x: i32, y: i32) -> bool {
        if x < 0 || y < 0 || x >= self.width as i32 || y >= self.height as i32 {
            return true;
        }
        self.dist[(y as u32 * self.width + x as u32) as usize] > 0.0
    }

    /// Row-major signed distances.
    pub fn distances(&self) -> &[f32] {
        &self.dist
    }

    /// Pixel value with the outside extension used by [`SignedField::sample`].
    #[inline]
    fn value(&self, x: i64, y: i64) -> f32 {
        let (w, h) = (self.width as i64, self.height as i64);
        let cx = x.clamp(0, w - 1);
        let cy = y.clamp(0, h - 1);
        let v = self.dist[(cy * w + cx) as usize];
        let outside = (x - cx).abs().max((y - cy).abs());
        if outside == 0 {
            return v;
        }
        // An edge free pixel is always -0.5 (the frame is 1 px away), so this gives +0.5 one
        // pixel out and a zero crossing exactly on the map edge.
        (v + outside as f32).min(self.max_dist as f32 - 0.5)
    }

    /// Bilinear signed distance over pixel centres; 0 on the wall boundary.
    pub fn sample(&self, p: Vec2) -> f32 {
        let u = p - Vec2::splat(0.5);
        if !u.is_finite() {
            // A NaN position has no place in the map: report it as deep inside a wall, so
            // collides() is true and the caller notices.
            return self.max_dist as f32 - 0.5;
        }
        let limit = (self.width.max(self.height) as f32) * 2.0 + 4.0;
        let u = u.clamp(Vec2::splat(-limit), Vec2::splat(limit));
        let (fx, fy) = (u.x.floor(), u.y.floor());
        let (tx, ty) = (u.x - fx, u.y - fy);
        let (x, y) = (fx as i64, fy as i64);
        let top = self.value(x, y) * (1.0 - tx) + self.value(x + 1, y) * tx;
        let bottom = self.value(x, y + 1) * (1.0 - tx) + self.value(x + 1, y + 1) * tx;
        top * (1.0 - ty) + bottom * ty
    }

    /// The talk's picture: 0.5 on the wall boundary, brighter (up to 1) inside walls, darker
    /// (down to 0) away from them; saturates at [`BRIGHTNESS_RANGE_PX`].
    pub fn brightness(&self, p: Vec2) -> f32 {
        0.5 + 0.5 * (self.sample(p) / BRIGHTNESS_RANGE_PX).clamp(-1.0, 1.0)
    }

    /// The talk's collision test: brightness > 0.5.
    pub fn collides(&self, p: Vec2) -> bool {
        self.brightness(p) > 0.5
    }

    /// Recomputes the field after `walls` changed inside `changed` only (precondition: `walls`
    /// differs from the map this field was computed from nowhere outside `changed`); the result
    /// is bit-identical to `SignedField::exact_clamped(walls, self.max_dist())`.
    ///
    /// Why that holds: a clamped pixel's answer (its nearest opposite pixel if that is within
    /// D, else "far") depends only on the map inside the disc of radius D around it, and ties
    /// are broken canonically (smallest column, then smallest row; see `meijster.rs`), so it
    /// does not depend on which other, farther pixels the transform saw. A change inside
    /// `changed` can therefore only alter pixels within D of it (`changed` grown by D), and
    /// those pixels' discs lie inside `changed` grown by 2D. The transform is rerun on that
    /// window, with the window's inner edges treated as "nothing beyond" and its map edges as
    /// the virtual wall frame, and the `changed + D` part is written back. An unclamped field
    /// (D = width + height) thus recomputes the whole map. A `walls` of another size falls back
    /// to a full recompute.
    pub fn update_window(&mut self, walls: &WallMap, changed: Rect) {
        let (w, h) = (walls.width(), walls.height());
        if w != self.width || h != self.height {
            *self = Meijster::new().compute(walls, self.max_dist);
            return;
        }
        let changed = changed.grow_clipped(0, w, h);
        if changed.is_empty() {
            return;
        }
        let d = self.max_dist;
        let write = changed.grow_clipped(d, w, h);
        let win = changed.grow_clipped(d.saturating_mul(2), w, h);
        let (win_dist, win_near) = self.scratch.compute_window(walls, d, win);
        let ww = win.width() as usize;
        for y in write.y0..write.y1 {
            let src = (y - win.y0) as usize * ww + (write.x0 - win.x0) as usize;
            let dst = (y * w + write.x0) as usize;
            let n = write.width() as usize;
            self.dist[dst..dst + n].copy_from_slice(&win_dist[src..src + n]);
            self.near[dst..dst + n].copy_from_slice(&win_near[src..src + n]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::testmaps;

    #[test]
    fn pack_round_trips_the_virtual_frame_and_max_side() {
        for &(x, y) in &[(-1, -1), (0, 0), (4096, 4096), (17, -1), (-1, 4095)] {
            assert_eq!(unpack(pack(x, y)), (x, y));
            assert_ne!(pack(x, y), NO_NEAR);
        }
    }

    #[test]
    fn boundary_samples_zero_and_brightness_is_half_there() {
        // Wall on the left half of a 16 x 8 map: boundary at x = 8.
        let walls = WallMap::from_fn(16, 8, |x, _| x < 8).unwrap();
        let f = SignedField::exact(&walls);
        assert_eq!(f.distance_at(7, 3), 0.5);
        assert_eq!(f.distance_at(8, 3), -0.5);
        assert_eq!(f.distance_at(11, 4), -3.5); // 4 px from the wall column 7, minus 0.5
        assert!(f.sample(Vec2::new(8.0, 4.0)).abs() < 1e-6);
        assert!((f.brightness(Vec2::new(8.0, 4.0)) - 0.5).abs() < 1e-6);
        assert!(f.collides(Vec2::new(7.9, 4.0)) && !f.collides(Vec2::new(8.1, 4.0)));
        // Outside counts as wall; the map edge is a boundary too.
        assert!(f.sample(Vec2::new(16.0, 4.0)).abs() < 1e-6);
        assert!(f.collides(Vec2::new(16.2, 4.0)) && f.collides(Vec2::new(-3.0, -3.0)));
        assert!(f.collides(Vec2::new(f32::NAN, 1.0)));
    }

    #[test]
    fn no_walls_means_only_the_frame_and_no_free_space_means_clamped_far() {
        // No wall pixel: the nearest wall is the virtual frame.
        let open = WallMap::new(40, 20).unwrap();
        let f = SignedField::exact_clamped(&open, UNCLAMPED);
        assert_eq!(f.max_dist(), 60);
        assert_eq!(f.distance_at(0, 0), -0.5);
        assert_eq!(f.distance_at(20, 10), -9.5); // 10 px to the frame row y = 20
        assert_eq!(f.nearest_at(0, 5), Some((-1, 5)));
        // No free pixel: nothing to push out to, distances are the clamp ("infinite").
        let mut solid = WallMap::new(30, 10).unwrap();
        solid.fill_rect(Rect::full(30, 10), true);
        let f = SignedField::exact_clamped(&solid, UNCLAMPED);
        assert!(f.distances().iter().all(|&d| d == 39.5));
        assert_eq!(f.nearest_at(3, 3), None);
        let f = SignedField::exact(&solid);
        assert!(f.distances().iter().all(|&d| d == DEFAULT_MAX_DIST as f32 - 0.5));
    }

    #[test]
    fn windowed_update_equals_full_recompute_bit_for_bit() {
        let mut walls = testmaps::cave(160, 120, 7);
        let mut field = SignedField::exact(&walls);
        let mut rng = crate::rng::SplitMix64::new(99);
        for step in 0..40 {
            let (w, h) = (rng.below(40) + 1, rng.below(40) + 1);
            let (x0, y0) = (rng.below(170), rng.below(130)); // may stick out of the map
            let rect = Rect::new(x0, y0, x0 + w, y0 + h);
            // Melt (remove walls), add walls, or scatter single pixels, in turn.
            match step % 3 {
                0 => walls.fill_rect(rect, false),
                1 => walls.fill_rect(rect, true),
                _ => {
                    for _ in 0..20 {
                        let (x, y) = (x0 + rng.below(w), y0 + rng.below(h));
                        walls.set(x, y, rng.below(2) == 0);
                    }
                }
            }
            field.update_window(&walls, rect);
            let full = SignedField::exact(&walls);
            assert!(field == full, "step {step}: windowed update differs after {rect:?}");
        }
        // A map of another size is not an error: the update falls back to a full recompute.
        let other = testmaps::cave(50, 40, 1);
        let mut small = field.clone();
        small.update_window(&other, Rect::new(0, 0, 5, 5));
        assert!(small == SignedField::exact(&other));
        // An empty or off-map rectangle changes nothing.
        let before = field.clone();
        field.update_window(&walls, Rect::new(500, 500, 600, 600));
        field.update_window(&walls, Rect::new(10, 10, 10, 20));
        assert!(field == before);
        // The same for a clamp of 3 px, where the window is small relative to the map.
        let mut field = SignedField::exact_clamped(&walls, 3);
        for step in 0..20 {
            let (x0, y0) = (rng.below(150), rng.below(110));
            let rect = Rect::new(x0, y0, x0 + 8, y0 + 8);
            walls.fill_rect(rect, step % 2 == 1);
            field.update_window(&walls, rect);
            assert!(field == SignedField::exact_clamped(&walls, 3), "clamp 3, step {step}");
        }
    }
}
