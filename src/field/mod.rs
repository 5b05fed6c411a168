//! Distance fields (interim): the wall bitmap only. The exact signed field lands with the
//! distance-field work; this keeps the contract's `WallMap` so levels can rasterise into it.

use std::fmt;

/// Largest side a wall map may have; larger maps are refused before anything is allocated.
pub const MAX_SIDE: u32 = 4096;

#[derive(Debug, Clone, PartialEq, Eq)]
pub enum FieldError {
    Empty { width: u32, height: u32 },
    TooLarge { width: u32, height: u32, max: u32 },
}

impl fmt::Display for FieldError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FieldError::Empty { width, height } => write!(f, "map is empty ({width}x{height})"),
            FieldError::TooLarge { width, height, max } => {
                write!(f, "map {width}x{height} is larger than the maximum {max}x{max}")
            }
        }
    }
}

impl std::error::Error for FieldError {}

/// Half-open pixel rectangle [x0, x1) x [y0, y1).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Rect {
    pub x0: u32,
    pub y0: u32,
    pub x1: u32,
    pub y1: u32,
}

/// Wall bitmap: one byte per pixel, 1 = wall.
#[derive(Clone, Debug, PartialEq)]
pub struct WallMap {
    width: u32,
    height: u32,
    cells: Vec<u8>,
}

impl WallMap {
    pub fn new(width: u32, height: u32) -> Result<WallMap, FieldError> {
        if width == 0 || height == 0 {
            return Err(FieldError::Empty { width, height });
        }
        if width > MAX_SIDE || height > MAX_SIDE {
            return Err(FieldError::TooLarge { width, height, max: MAX_SIDE });
        }
        Ok(WallMap { width, height, cells: vec![0; (width * height) as usize] })
    }
    pub fn width(&self) -> u32 {
        self.width
    }
    pub fn height(&self) -> u32 {
        self.height
    }
    pub fn is_wall(&self, x: u32, y: u32) -> bool {
        x >= self.width || y >= self.height || self.cells[(y * self.width + x) as usize] != 0
    }
    pub fn set(&mut self, x: u32, y: u32, wall: bool) {
        if x < self.width && y < self.height {
            self.cells[(y * self.width + x) as usize] = wall as u8;
        }
    }
    pub fn cells(&self) -> &[u8] {
        &self.cells
    }
}
