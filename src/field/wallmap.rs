//! The input of every distance transform: a wall bitmap (`true` = wall), the half-open
//! rectangles that name a changed region, and the errors for bad input.
//!
//! Coordinates, as everywhere in the project: x right, y down,
//! pixel (x, y) covers [x, x+1) x [y, y+1). Outside the map counts as wall (levels are closed
//! caves); the transforms model that as a one-pixel virtual wall frame around the map.

use std::fmt;

/// Largest accepted width or height. Bounds every allocation in `crate::field` to
/// about 16.8 M pixels (8 bytes each for a `SignedField`).
pub const MAX_SIDE: u32 = 4096;

/// Bad input to the distance-field module. Every constructor that takes sizes or data from
/// outside returns one of these instead of panicking.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum FieldError {
    /// Width or height is zero: there is no pixel to compute a distance for.
    Empty { width: u32, height: u32 },
    /// Width or height exceeds [`MAX_SIDE`].
    TooLarge { width: u32, height: u32, max: u32 },
    /// A bitmap's length does not match width x height.
    SizeMismatch { width: u32, height: u32, len: usize },
    /// No GPU adapter (not even a software one such as lavapipe) was found.
    NoGpuAdapter,
    /// The GPU device failed (device request, buffer mapping, ...); the text says where.
    Gpu(String),
}

impl fmt::Display for FieldError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FieldError::Empty { width, height } => {
                write!(f, "wall map is empty ({width} x {height}); both sides must be at least 1")
            }
            FieldError::TooLarge { width, height, max } => {
                write!(f, "wall map {width} x {height} is too large; each side must be at most {max}")
            }
            FieldError::SizeMismatch { width, height, len } => write!(
                f,
                "wall bitmap has {len} entries but {width} x {height} = {} were expected",
                *width as u64 * *height as u64
            ),
            FieldError::NoGpuAdapter => write!(f, "no GPU adapter found (not even a software one)"),
            FieldError::Gpu(what) => write!(f, "GPU error: {what}"),
        }
    }
}

impl std::error::Error for FieldError {}

/// Checks a map size against the contract: both sides in 1..=MAX_SIDE.
pub(crate) fn check_size(width: u32, height: u32) -> Result<(), FieldError> {
    if width == 0 || height == 0 {
        return Err(FieldError::Empty { width, height });
    }
    if width > MAX_SIDE || height > MAX_SIDE {
        return Err(FieldError::TooLarge { width, height, max: MAX_SIDE });
    }
    Ok(())
}

/// Half-open pixel rectangle [x0, x1) x [y0, y1).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Rect {
    pub x0: u32,
    pub y0: u32,
    pub x1: u32,
    pub y1: u32,
}

impl Rect {
    pub fn new(x0: u32, y0: u32, x1: u32, y1: u32) -> Rect {
        Rect { x0, y0, x1, y1 }
    }

    /// The whole of a `width` x `height` map.
    pub fn full(width: u32, height: u32) -> Rect {
        Rect { x0: 0, y0: 0, x1: width, y1: height }
    }

    pub fn width(&self) -> u32 {
        self.x1.saturating_sub(self.x0)
    }

    pub fn height(&self) -> u32 {
        self.y1.saturating_sub(self.y0)
    }

    pub fn is_empty(&self) -> bool {
        self.x1 <= self.x0 || self.y1 <= self.y0
    }

    /// The smallest rectangle holding both.
    pub fn union(&self, other: Rect) -> Rect {
        Rect {
            x0: self.x0.min(other.x0),
            y0: self.y0.min(other.y0),
            x1: self.x1.max(other.x1),
            y1: self.y1.max(other.y1),
        }
    }

    /// This rectangle grown by `by` pixels on every side, clipped to a `width` x `height` map.
    pub fn grow_clipped(&self, by: u32, width: u32, height: u32) -> Rect {
        Rect {
            x0: self.x0.saturating_sub(by).min(width),
            y0: self.y0.saturating_sub(by).min(height),
            x1: self.x1.saturating_add(by).min(width),
            y1: self.y1.saturating_add(by).min(height),
        }
    }
}

/// Wall bitmap, row-major, `true` = wall.
#[derive(Clone, Debug, PartialEq)]
pub struct WallMap {
    width: u32,
    height: u32,
    bits: Vec<bool>,
}

impl WallMap {
    /// An all-free map. Errors for a zero side or a side above [`MAX_SIDE`], before allocating.
    pub fn new(width: u32, height: u32) -> Result<WallMap, FieldError> {
        check_size(width, height)?;
        Ok(WallMap { width, height, bits: vec![false; width as usize * height as usize] })
    }

    /// A map from row-major bits; errors when the length is not width x height.
    pub fn from_bits(width: u32, height: u32, bits: Vec<bool>) -> Result<WallMap, FieldError> {
        check_size(width, height)?;
        if bits.len() != width as usize * height as usize {
            return Err(FieldError::SizeMismatch { width, height, len: bits.len() });
        }
        Ok(WallMap { width, height, bits })
    }

    /// A map whose pixel (x, y) is `wall(x, y)`.
    pub fn from_fn(
        width: u32,
        height: u32,
        mut wall: impl FnMut(u32, u32) -> bool,
    ) -> Result<WallMap, FieldError> {
        let mut map = WallMap::new(width, height)?;
        for y in 0..height {
            for x in 0..width {
                map.bits[(y * width + x) as usize] = wall(x, y);
            }
        }
        Ok(map)
    }

    pub fn width(&self) -> u32 {
        self.width
    }

    pub fn height(&self) -> u32 {
        self.height
    }

    /// Wall test for an in-map pixel. Out-of-range coordinates count as wall (closed caves).
    pub fn is_wall(&self, x: u32, y: u32) -> bool {
        if x >= self.width || y >= self.height {
            return true;
        }
        self.bits[(y * self.width + x) as usize]
    }

    /// Like [`WallMap::is_wall`] for signed coordinates (the virtual frame is at -1 and width).
    pub fn is_wall_i(&self, x: i32, y: i32) -> bool {
        x < 0 || y < 0 || self.is_wall(x as u32, y as u32)
    }

    /// Sets one pixel; out-of-range coordinates are ignored (there is nothing to set).
    pub fn set(&mut self, x: u32, y: u32, wall: bool) {
        if x < self.width && y < self.height {
            self.bits[(y * self.width + x) as usize] = wall;
        }
    }

    /// Sets every pixel of `rect`, clipped to the map.
    pub fn fill_rect(&mut self, rect: Rect, wall: bool) {
        let r = rect.grow_clipped(0, self.width, self.height);
        for y in r.y0..r.y1 {
            let row = (y * self.width) as usize;
            self.bits[row + r.x0 as usize..row + r.x1 as usize].fill(wall);
        }
    }

    /// Sets every pixel whose centre lies inside `points` (even-odd rule, sampled at pixel
    /// centres: shared edges of adjacent polygons never leave a gap or a double row) to `wall`.
    pub fn fill_polygon(&mut self, points: &[(f32, f32)], wall: bool) {
        let (width, height) = (self.width, self.height);
        for_polygon_pixels(points, width, height, |x, y| self.set(x, y, wall));
    }

    /// Row-major bits, `width * height` long.
    pub fn bits(&self) -> &[bool] {
        &self.bits
    }

    /// Number of wall pixels in the map (the virtual frame not counted).
    pub fn wall_count(&self) -> usize {
        self.bits.iter().filter(|&&b| b).count()
    }
}

/// Calls `pixel(x, y)` for every pixel of a `width` x `height` map whose centre lies inside
/// `points` (the even-odd rule of [`WallMap::fill_polygon`]), row by row.
pub fn for_polygon_pixels(points: &[(f32, f32)], width: u32, height: u32, mut pixel: impl FnMut(u32, u32)) {
    let mut crossings = Vec::new();
    for y in 0..height {
        polygon_row_crossings(points, y as f32 + 0.5, &mut crossings);
        for pair in crossings.chunks_exact(2) {
            // Pixel x is inside when x + 0.5 lies in [a, b).
            let x0 = (pair[0] - 0.5).ceil().max(0.0) as u32;
            let x1 = ((pair[1] - 0.5).ceil().max(0.0) as u32).min(width);
            for x in x0..x1 {
                pixel(x, y);
            }
        }
    }
}

/// The x positions where the horizontal line at `y` crosses the polygon's edges, sorted.
pub fn polygon_row_crossings(points: &[(f32, f32)], y: f32, out: &mut Vec<f32>) {
    out.clear();
    for (i, &(ax, ay)) in points.iter().enumerate() {
        let (bx, by) = points[(i + 1) % points.len()];
        // Half-open in y so a vertex on the scanline counts once.
        if (ay <= y) != (by <= y) {
            out.push(ax + (y - ay) / (by - ay) * (bx - ax));
        }
    }
    out.sort_by(f32::total_cmp);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn empty_and_oversized_maps_are_errors_not_panics() {
        assert_eq!(WallMap::new(0, 10), Err(FieldError::Empty { width: 0, height: 10 }));
        assert_eq!(WallMap::new(10, 0), Err(FieldError::Empty { width: 10, height: 0 }));
        // u32::MAX per side would be an 18-exabyte allocation; it must be refused first.
        let big = WallMap::new(u32::MAX, u32::MAX);
        assert_eq!(big, Err(FieldError::TooLarge { width: u32::MAX, height: u32::MAX, max: 4096 }));
        assert!(WallMap::new(MAX_SIDE + 1, 1).is_err());
        assert!(WallMap::new(MAX_SIDE, 1).is_ok());
        let mismatch = WallMap::from_bits(4, 4, vec![false; 15]);
        assert_eq!(mismatch, Err(FieldError::SizeMismatch { width: 4, height: 4, len: 15 }));
        let text = FieldError::TooLarge { width: 5000, height: 2, max: 4096 }.to_string();
        assert!(text.contains("5000 x 2") && text.contains("4096"), "{text}");
    }

    #[test]
    fn fill_rect_clips_and_outside_counts_as_wall() {
        let mut map = WallMap::new(8, 4).unwrap();
        map.fill_rect(Rect::new(6, 2, 100, 100), true);
        assert_eq!(map.wall_count(), 4); // (6..8) x (2..4)
        assert!(map.is_wall(7, 3) && !map.is_wall(5, 3));
        assert!(map.is_wall(8, 0) && map.is_wall_i(-1, 0) && map.is_wall_i(0, -1));
        map.set(100, 100, false); // ignored, no panic
        let r = Rect::new(1, 1, 3, 3).grow_clipped(5, 8, 4);
        assert_eq!(r, Rect::new(0, 0, 8, 4));
        assert!(Rect::new(3, 0, 3, 5).is_empty());
    }
}
