//! Wall maps for the tests and the benchmark, defined once: seeded random maps with thin walls
//! and single pixels, a cave-like map with thin walls and debris at any size, a synthetic map of
//! circles and rectangles, and small corner/gap maps for push-out.
//!
//! Everything is a pure function of its arguments (`crate::rng::SplitMix64` as the
//! generator; value noise from a hashed lattice), so a failing test reproduces from its seed.

use super::wallmap::{Rect, WallMap};
use crate::rng::SplitMix64;

/// Clamps requested sizes into the accepted range so generators never fail.
fn clamp_side(s: u32) -> u32 {
    s.clamp(1, super::wallmap::MAX_SIDE)
}

/// `WallMap::from_fn` with the sizes clamped into 1..=MAX_SIDE, so it cannot fail.
fn build(width: u32, height: u32, wall: impl FnMut(u32, u32) -> bool) -> WallMap {
    match WallMap::from_fn(clamp_side(width), clamp_side(height), wall) {
        Ok(map) => map,
        Err(_) => unreachable!("sizes were clamped into 1..=MAX_SIDE"),
    }
}

fn blank(width: u32, height: u32) -> WallMap {
    build(width, height, |_, _| false)
}

/// A 1-px line from (x0, y0) to (x1, y1) (Bresenham), clipped to the map.
pub fn line(map: &mut WallMap, (x0, y0): (i32, i32), (x1, y1): (i32, i32), wall: bool) {
    let (dx, dy) = ((x1 - x0).abs(), -(y1 - y0).abs());
    let (sx, sy) = (if x0 < x1 { 1 } else { -1 }, if y0 < y1 { 1 } else { -1 });
    let (mut x, mut y, mut err) = (x0, y0, dx + dy);
    loop {
        if x >= 0 && y >= 0 {
            map.set(x as u32, y as u32, wall);
        }
        if x == x1 && y == y1 {
            break;
        }
        let e2 = 2 * err;
        if e2 >= dy {
            err += dy;
            x += sx;
        }
        if e2 <= dx {
            err += dx;
            y += sy;
        }
    }
}

/// Random thin structure: 1-px horizontal, vertical and diagonal lines, single pixels and small
/// blocks, on open ground. The hard case for exact transforms (many ties, 1-px walls and gaps).
pub fn random_thin(width: u32, height: u32, seed: u64) -> WallMap {
    let mut map = blank(width, height);
    let (w, h) = (map.width(), map.height());
    let mut rng = SplitMix64::new(seed);
    for _ in 0..(w + h) / 6 + 1 {
        let (x, y) = (rng.below(w) as i32, rng.below(h) as i32);
        let len = rng.below(w.max(h) / 3 + 2) as i32;
        let end = match rng.below(4) {
            0 => (x + len, y),
            1 => (x, y + len),
            2 => (x + len, y + len / 2),
            _ => (x - len / 2, y + len),
        };
        line(&mut map, (x, y), end, true);
    }
    for _ in 0..(w * h) / 40 + 1 {
        map.set(rng.below(w), rng.below(h), true);
    }
    for _ in 0..(w * h) / 800 + 1 {
        let (x, y) = (rng.below(w), rng.below(h));
        map.fill_rect(Rect::new(x, y, x + 1 + rng.below(4), y + 1 + rng.below(4)), true);
    }
    map
}

/// Hashed lattice value in [0, 1).
fn lattice(ix: i64, iy: i64, seed: u64) -> f32 {
    let mut rng = SplitMix64::new(
        seed ^ (ix as u64).wrapping_mul(0x9E37_79B9) ^ (iy as u64).wrapping_mul(0x85EB_CA6B) << 1,
    );
    rng.unit()
}

/// Smoothed value noise with the given cell size in pixels.
fn value_noise(x: f32, y: f32, cell: f32, seed: u64) -> f32 {
    let (u, v) = (x / cell, y / cell);
    let (fx, fy) = (u.floor(), v.floor());
    let (ix, iy) = (fx as i64, fy as i64);
    let s = |t: f32| t * t * (3.0 - 2.0 * t);
    let (tx, ty) = (s(u - fx), s(v - fy));
    let top = lattice(ix, iy, seed) * (1.0 - tx) + lattice(ix + 1, iy, seed) * tx;
    let bottom = lattice(ix, iy + 1, seed) * (1.0 - tx) + lattice(ix + 1, iy + 1, seed) * tx;
    top * (1.0 - ty) + bottom * ty
}

/// A cave-like level at any size: noise caverns with a fixed feature size in pixels (so a
/// bigger map is a bigger level, not a magnified one), 1-px thin walls across the caverns and
/// debris (single pixels, 2x2 chunks) in free space.
pub fn cave(width: u32, height: u32, seed: u64) -> WallMap {
    let mut map = build(width, height, |x, y| {
        let (fx, fy) = (x as f32, y as f32);
        let n = 0.55 * value_noise(fx, fy, 64.0, seed)
            + 0.3 * value_noise(fx, fy, 23.0, seed ^ 1)
            + 0.15 * value_noise(fx, fy, 7.0, seed ^ 2);
        n > 0.55
    });
    let (w, h) = (map.width(), map.height());
    let mut rng = SplitMix64::new(seed ^ 0x00C0_FFEE);
    for _ in 0..(w * h) / 6000 + 1 {
        let (x, y) = (rng.below(w) as i32, rng.below(h) as i32);
        let (dx, dy) = (rng.below(61) as i32 - 30, rng.below(61) as i32 - 30);
        line(&mut map, (x, y), (x + dx, y + dy), true);
    }
    for _ in 0..(w * h) / 300 + 1 {
        let (x, y) = (rng.below(w), rng.below(h));
        let s = 1 + rng.below(2);
        map.fill_rect(Rect::new(x, y, x + s, y + s), true);
    }
    map
}

/// Circles and rectangles placed relative to the size: smooth curved and straight boundaries,
/// large open areas (long distances) and a 1-px gap.
pub fn synthetic(width: u32, height: u32) -> WallMap {
    let (w, h) = (clamp_side(width) as f32, clamp_side(height) as f32);
    let circles = [(0.25, 0.3, 0.12), (0.7, 0.65, 0.18), (0.3, 0.75, 0.06), (0.8, 0.2, 0.03)];
    let rects = [(0.05, 0.9, 0.95, 0.95), (0.45, 0.1, 0.55, 0.45), (0.1, 0.5, 0.2, 0.55)];
    let s = w.min(h);
    let mut map = build(width, height, |x, y| {
        let (px, py) = (x as f32 + 0.5, y as f32 + 0.5);
        let in_circle = circles.iter().any(|&(cx, cy, r)| {
            let (dx, dy) = (px - cx * w, py - cy * h);
            dx * dx + dy * dy <= (r * s) * (r * s)
        });
        let in_rect =
            rects.iter().any(|&(x0, y0, x1, y1)| px >= x0 * w && px < x1 * w && py >= y0 * h && py < y1 * h);
        in_circle || in_rect
    });
    // A 1-px gap through the central bar.
    let gx = (0.5 * w) as u32;
    map.fill_rect(Rect::new(gx, (0.2 * h) as u32, gx + 1, (0.3 * h) as u32), false);
    map
}

/// Free quadrant x >= cx, y >= cy inside an L-shaped wall (walls where x < cx or y < cy):
/// a room's inner corner, concave for the wall.
pub fn l_corner(size: u32, cx: u32, cy: u32) -> WallMap {
    build(size, size, |x, y| x < cx || y < cy)
}

/// A V-shaped notch opening upwards: free where |x + 0.5 - apex_x| < slope * (apex_y - y - 0.5),
/// i.e. two rasterised walls meeting at the apex below.
pub fn v_corner(size: u32, apex_x: f32, apex_y: f32, slope: f32) -> WallMap {
    build(size, size, |x, y| {
        let (px, py) = (x as f32 + 0.5, y as f32 + 0.5);
        (px - apex_x).abs() >= slope * (apex_y - py)
    })
}

/// Solid map with a vertical 1-px free gap at column `gx` (rows 2..size-2).
pub fn gap(size: u32, gx: u32) -> WallMap {
    let mut map = blank(size, size);
    map.fill_rect(Rect::full(size, size), true);
    map.fill_rect(Rect::new(gx, 2, gx + 1, size.saturating_sub(2)), false);
    map
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn generators_are_deterministic_and_have_walls_and_space() {
        assert_eq!(cave(200, 100, 3), cave(200, 100, 3));
        assert_ne!(cave(200, 100, 3), cave(200, 100, 4));
        for map in [cave(256, 256, 1), random_thin(64, 64, 5), synthetic(256, 256)] {
            let frac = map.wall_count() as f64 / (map.width() * map.height()) as f64;
            assert!((0.05..0.7).contains(&frac), "wall fraction {frac}");
        }
        // Odd and tiny sizes work, oversize is clamped rather than failing.
        assert_eq!(cave(1, 1, 0).width(), 1);
        assert_eq!(random_thin(5000, 2, 0).width(), 4096);
        let g = gap(16, 7);
        assert!(!g.is_wall(7, 8) && g.is_wall(6, 8) && g.is_wall(8, 8));
        let l = l_corner(20, 5, 6);
        assert!(l.is_wall(4, 10) && l.is_wall(10, 5) && !l.is_wall(5, 6));
        let v = v_corner(40, 20.0, 30.0, 0.5);
        assert!(!v.is_wall(19, 20) && v.is_wall(5, 20) && v.is_wall(19, 31));
    }
}
