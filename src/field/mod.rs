//! STAND-IN for `crate::field` (the real module is written in parallel to CONTRACT.md); it has
//! exactly the contract's API so the simulation can be built and tested against it. Exact
//! signed EDT with nearest points by Felzenszwalb–Huttenlocher (2012, "Distance Transforms of
//! Sampled Functions"): a column pass, then the lower envelope of parabolas per row. The map is
//! padded with one ring of wall because outside the map counts as wall (CONTRACT.md).

use glam::Vec2;
use std::fmt;

pub const MAX_SIDE: u32 = 4096;

#[derive(Clone, Debug, PartialEq, Eq)]
pub enum FieldError {
    Empty,
    TooLarge { width: u32, height: u32 },
}

impl fmt::Display for FieldError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FieldError::Empty => write!(f, "wall map has zero width or height"),
            FieldError::TooLarge { width, height } => {
                write!(f, "wall map {width}x{height} exceeds {MAX_SIDE} px per side")
            }
        }
    }
}

impl std::error::Error for FieldError {}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Rect {
    pub x0: u32,
    pub y0: u32,
    pub x1: u32,
    pub y1: u32,
}

#[derive(Clone, Debug, PartialEq)]
pub struct WallMap {
    width: u32,
    height: u32,
    bits: Vec<bool>,
}

impl WallMap {
    pub fn new(width: u32, height: u32) -> Result<WallMap, FieldError> {
        if width == 0 || height == 0 {
            return Err(FieldError::Empty);
        }
        if width > MAX_SIDE || height > MAX_SIDE {
            return Err(FieldError::TooLarge { width, height });
        }
        Ok(WallMap { width, height, bits: vec![false; (width * height) as usize] })
    }
    pub fn bits(&self) -> &[bool] {
        &self.bits
    }
    pub fn width(&self) -> u32 {
        self.width
    }
    pub fn height(&self) -> u32 {
        self.height
    }
    pub fn is_wall(&self, x: u32, y: u32) -> bool {
        x >= self.width || y >= self.height || self.bits[(y * self.width + x) as usize]
    }
    pub fn set(&mut self, x: u32, y: u32, wall: bool) {
        if x < self.width && y < self.height {
            self.bits[(y * self.width + x) as usize] = wall;
        }
    }
    pub fn fill_rect(&mut self, rect: Rect, wall: bool) {
        for y in rect.y0..rect.y1.min(self.height) {
            for x in rect.x0..rect.x1.min(self.width) {
                self.set(x, y, wall);
            }
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PushOut {
    pub normal: Vec2,
    pub depth: f32,
}

/// Padded grid: (width + 2) x (height + 2), map pixel (x, y) at padded (x + 1, y + 1).
#[derive(Clone, Debug)]
pub struct SignedField {
    width: u32,
    height: u32,
    wall: Vec<bool>,
    signed: Vec<f32>,
    nearest: Vec<u32>,
}

const NONE: u32 = u32::MAX;

/// 1D squared-distance transform of `f` (FH lower envelope); returns (d², arg site).
fn envelope(f: &[f32], out: &mut [f32], arg: &mut [u32], v: &mut [usize], z: &mut [f32]) {
    let n = f.len();
    let mut k = 0usize;
    let first = f.iter().position(|x| x.is_finite());
    let Some(first) = first else {
        out.fill(f32::INFINITY);
        arg.fill(NONE);
        return;
    };
    v[0] = first;
    z[0] = f32::NEG_INFINITY;
    z[1] = f32::INFINITY;
    for q in first + 1..n {
        if !f[q].is_finite() {
            continue;
        }
        let meet = |p: usize| ((f[q] + (q * q) as f32) - (f[p] + (p * p) as f32)) / (2.0 * (q - p) as f32);
        // z[0] is -inf, so the pop loop always stops at k = 0.
        let mut s = meet(v[k]);
        while s <= z[k] {
            k -= 1;
            s = meet(v[k]);
        }
        k += 1;
        v[k] = q;
        z[k] = s;
        z[k + 1] = f32::INFINITY;
    }
    let mut k = 0usize;
    for q in 0..n {
        while z[k + 1] < q as f32 {
            k += 1;
        }
        let p = v[k];
        let dq = q as f32 - p as f32;
        out[q] = dq * dq + f[p];
        arg[q] = p as u32;
    }
}

/// Exact EDT to the pixels where `site` is true; nearest site index per pixel.
fn edt(site: &[bool], w: usize, h: usize) -> (Vec<f32>, Vec<u32>) {
    // Column pass: nearest site row per pixel.
    let mut col_row = vec![NONE; w * h];
    for x in 0..w {
        let mut last = NONE;
        for y in 0..h {
            if site[y * w + x] {
                last = y as u32;
            }
            col_row[y * w + x] = last;
        }
        let mut last = NONE;
        for y in (0..h).rev() {
            if site[y * w + x] {
                last = y as u32;
            }
            let cur = col_row[y * w + x];
            let better = cur == NONE || (last != NONE && last.abs_diff(y as u32) < cur.abs_diff(y as u32));
            if better && last != NONE {
                col_row[y * w + x] = last;
            }
        }
    }
    let mut dist = vec![f32::INFINITY; w * h];
    let mut nearest = vec![NONE; w * h];
    let (mut f, mut out, mut arg) = (vec![0.0; w], vec![0.0; w], vec![0u32; w]);
    let (mut v, mut z) = (vec![0usize; w], vec![0.0f32; w + 1]);
    for y in 0..h {
        for x in 0..w {
            let r = col_row[y * w + x];
            f[x] = if r == NONE { f32::INFINITY } else { (r as f32 - y as f32).powi(2) };
        }
        envelope(&f, &mut out, &mut arg, &mut v, &mut z);
        for x in 0..w {
            if arg[x] != NONE {
                let sx = arg[x] as usize;
                dist[y * w + x] = out[x].sqrt();
                nearest[y * w + x] = col_row[y * w + sx] * w as u32 + sx as u32;
            }
        }
    }
    (dist, nearest)
}

impl SignedField {
    pub fn exact(walls: &WallMap) -> SignedField {
        let (w, h) = (walls.width as usize + 2, walls.height as usize + 2);
        let mut wall = vec![true; w * h];
        for y in 0..walls.height {
            for x in 0..walls.width {
                wall[(y as usize + 1) * w + x as usize + 1] = walls.is_wall(x, y);
            }
        }
        let free: Vec<bool> = wall.iter().map(|b| !b).collect();
        let (to_wall, near_wall) = edt(&wall, w, h);
        let (to_free, near_free) = edt(&free, w, h);
        let mut signed = vec![0.0; w * h];
        let mut nearest = vec![NONE; w * h];
        for i in 0..w * h {
            if wall[i] {
                signed[i] = if to_free[i].is_finite() { to_free[i] - 0.5 } else { f32::MAX };
                nearest[i] = near_free[i];
            } else {
                signed[i] = -(to_wall[i] - 0.5);
                nearest[i] = near_wall[i];
            }
        }
        SignedField { width: walls.width, height: walls.height, wall, signed, nearest }
    }
    pub fn width(&self) -> u32 {
        self.width
    }
    pub fn height(&self) -> u32 {
        self.height
    }
    fn pw(&self) -> usize {
        self.width as usize + 2
    }
    /// Padded index of the pixel holding `p` (clamped onto the padding ring).
    fn cell_of(&self, p: Vec2) -> (i64, i64) {
        let x = (libm::floorf(p.x) as i64 + 1).clamp(0, self.width as i64 + 1);
        let y = (libm::floorf(p.y) as i64 + 1).clamp(0, self.height as i64 + 1);
        (x, y)
    }
    fn padded(&self, x: i64, y: i64) -> usize {
        let x = x.clamp(0, self.width as i64 + 1) as usize;
        let y = y.clamp(0, self.height as i64 + 1) as usize;
        y * self.pw() + x
    }
    pub fn distance_at(&self, x: u32, y: u32) -> f32 {
        self.signed[self.padded(x as i64 + 1, y as i64 + 1)]
    }
    pub fn sample(&self, p: Vec2) -> f32 {
        let (fx, fy) = (p.x - 0.5 + 1.0, p.y - 0.5 + 1.0);
        let (x0, y0) = (libm::floorf(fx), libm::floorf(fy));
        let (tx, ty) = (fx - x0, fy - y0);
        let (x0, y0) = (x0 as i64, y0 as i64);
        let s = |x: i64, y: i64| self.signed[self.padded(x, y)];
        let top = s(x0, y0) * (1.0 - tx) + s(x0 + 1, y0) * tx;
        let bottom = s(x0, y0 + 1) * (1.0 - tx) + s(x0 + 1, y0 + 1) * tx;
        top * (1.0 - ty) + bottom * ty
    }
    pub fn brightness(&self, p: Vec2) -> f32 {
        (0.5 + self.sample(p) / 16.0).clamp(0.0, 1.0)
    }
    pub fn collides(&self, p: Vec2) -> bool {
        self.brightness(p) > 0.5
    }
    /// Closest point of the unit square of padded pixel `idx` to `p` (map coordinates).
    fn closest_on(&self, idx: u32, p: Vec2) -> Vec2 {
        let pw = self.pw() as u32;
        let (x, y) = ((idx % pw) as f32 - 1.0, (idx / pw) as f32 - 1.0);
        Vec2::new(p.x.clamp(x, x + 1.0), p.y.clamp(y, y + 1.0))
    }
    pub fn push_out(&self, p: Vec2, radius: f32) -> Option<PushOut> {
        let (cx, cy) = self.cell_of(p);
        let here = self.padded(cx, cy);
        if self.wall[here] {
            let free = self.nearest[here];
            if free == NONE {
                return None;
            }
            let q = self.closest_on(free, p);
            let d = q - p;
            let len = d.length();
            let normal = if len > 0.0 { d / len } else { Vec2::Y * -1.0 };
            return Some(PushOut { normal, depth: len + radius });
        }
        let mut best: Option<(f32, Vec2, u32)> = None;
        for dy in -1..=1 {
            for dx in -1..=1 {
                let cand = self.nearest[self.padded(cx + dx, cy + dy)];
                if cand == NONE || !self.wall[cand as usize] {
                    continue;
                }
                let q = self.closest_on(cand, p);
                let d2 = (p - q).length_squared();
                if best.is_none_or(|(b, _, _)| d2 < b) {
                    best = Some((d2, q, cand));
                }
            }
        }
        let (d2, q, cand) = best?;
        let dist = d2.sqrt();
        if dist >= radius {
            return None;
        }
        let normal = if dist > 1e-6 {
            (p - q) / dist
        } else {
            let pw = self.pw() as u32;
            let wc = Vec2::new((cand % pw) as f32 - 0.5, (cand / pw) as f32 - 0.5);
            let pc = Vec2::new(cx as f32 - 0.5, cy as f32 - 0.5);
            (pc - wc).normalize_or(Vec2::NEG_Y)
        };
        Some(PushOut { normal, depth: radius - dist })
    }
    pub fn update_window(&mut self, walls: &WallMap, _changed: Rect) {
        *self = SignedField::exact(walls);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thin_wall_pushes_each_side_outward() {
        let mut m = WallMap::new(20, 10).unwrap();
        m.fill_rect(Rect { x0: 10, y0: 0, x1: 11, y1: 10 }, true);
        let f = SignedField::exact(&m);
        let left = f.push_out(Vec2::new(9.0, 5.0), 2.0).unwrap();
        assert_eq!(left.normal, Vec2::new(-1.0, 0.0));
        assert!((left.depth - 1.0).abs() < 1e-6);
        let right = f.push_out(Vec2::new(12.5, 5.0), 2.0).unwrap();
        assert_eq!(right.normal, Vec2::new(1.0, 0.0));
        assert!((right.depth - 0.5).abs() < 1e-6);
        assert!(f.push_out(Vec2::new(5.0, 5.0), 2.0).is_none());
        assert!((f.sample(Vec2::new(10.0, 5.5))).abs() < 1e-6);
        assert!(f.distance_at(10, 5) > 0.0 && f.distance_at(5, 5) < 0.0);
    }
}
