//! Rasterises the level's vector walls into the wall bitmap, and pools into lattice points.
//!
//! Polygons are filled by `WallMap::fill_polygon` (even-odd, sampled at pixel centres).

use glam::Vec2;

use super::schema::{Base, LevelFile, Shape, WallShape};
use crate::field::wallmap::polygon_row_crossings;
use crate::field::{FieldError, WallMap};

/// Each wall shape's polygons: its own points, or the parts a template laid for it.
pub type WallPolygons = Vec<Vec<Vec<(f32, f32)>>>;

/// The polygons of `level`'s wall shapes, with `laid` holding each template's (in its place).
pub fn wall_polygons(level: &LevelFile, mut laid: WallPolygons) -> WallPolygons {
    for (shape, polygons) in level.walls.iter().zip(laid.iter_mut()) {
        if !matches!(shape, WallShape::Template { .. }) {
            *polygons = vec![shape.points().to_vec()];
        }
    }
    laid
}

/// The level's wall bitmap: `base`, then each wall shape painted in order.
pub fn rasterise_walls(level: &LevelFile, polygons: &WallPolygons) -> Result<WallMap, FieldError> {
    let (w, h) = level.size;
    let mut walls = WallMap::new(w, h)?;
    if level.base == Base::Solid {
        fill_all(&mut walls);
    }
    for (shape, polys) in level.walls.iter().zip(polygons) {
        polys.iter().for_each(|p| walls.fill_polygon(p, shape.is_wall()));
    }
    Ok(walls)
}

/// The soft rock of the map: the pixels a soft shape painted that no later shape painted over.
pub fn rasterise_soft_rock(level: &LevelFile, polygons: &WallPolygons) -> Result<WallMap, FieldError> {
    let (w, h) = level.size;
    let mut soft = WallMap::new(w, h)?;
    for (shape, polys) in level.walls.iter().zip(polygons) {
        polys.iter().for_each(|p| soft.fill_polygon(p, shape.is_soft()));
    }
    Ok(soft)
}

fn fill_all(walls: &mut WallMap) {
    walls.fill_rect(crate::field::Rect::full(walls.width(), walls.height()), true);
}

/// Points of a square lattice of `spacing` inside `shape` and in open space, row by row.
pub fn lattice_points(shape: &Shape, spacing: f32, walls: &WallMap) -> Vec<Vec2> {
    let (lo, hi) = shape_bounds(shape);
    let mut out = Vec::new();
    let mut crossings = Vec::new();
    let mut y = lo.y + spacing * 0.5;
    while y < hi.y {
        let mut x = lo.x + spacing * 0.5;
        if let Shape::Polygon { points } = shape {
            polygon_row_crossings(points, y, &mut crossings);
        }
        while x < hi.x {
            let inside = match shape {
                Shape::Rect { .. } => true,
                Shape::Polygon { .. } => crossings.iter().filter(|&&cx| cx <= x).count() % 2 == 1,
            };
            if inside && !walls.is_wall(x as u32, y as u32) {
                out.push(Vec2::new(x, y));
            }
            x += spacing;
        }
        y += spacing;
    }
    out
}

fn shape_bounds(shape: &Shape) -> (Vec2, Vec2) {
    match shape {
        Shape::Rect { min, max } => (Vec2::new(min.0, min.1), Vec2::new(max.0, max.1)),
        Shape::Polygon { points } => points
            .iter()
            .fold((Vec2::splat(f32::INFINITY), Vec2::splat(f32::NEG_INFINITY)), |(lo, hi), &(x, y)| {
                (lo.min(Vec2::new(x, y)), hi.max(Vec2::new(x, y)))
            }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn count_walls(walls: &WallMap) -> usize {
        walls.bits().iter().filter(|&&wall| wall).count()
    }

    #[test]
    fn a_square_fills_exactly_its_pixels() {
        let mut walls = WallMap::new(32, 32).unwrap();
        walls.fill_polygon(&[(4.0, 4.0), (12.0, 4.0), (12.0, 10.0), (4.0, 10.0)], true);
        assert_eq!(count_walls(&walls), 8 * 6);
        assert!(walls.is_wall(4, 4) && walls.is_wall(11, 9));
        assert!(!walls.is_wall(12, 9) && !walls.is_wall(3, 4) && !walls.is_wall(4, 10));
    }

    #[test]
    fn adjacent_polygons_leave_no_gap_and_no_overlap() {
        let mut walls = WallMap::new(32, 32).unwrap();
        walls.fill_polygon(&[(0.0, 0.0), (16.3, 0.0), (9.7, 32.0), (0.0, 32.0)], true);
        let left = count_walls(&walls);
        walls.fill_polygon(&[(16.3, 0.0), (32.0, 0.0), (32.0, 32.0), (9.7, 32.0)], true);
        assert_eq!(count_walls(&walls), 32 * 32);
        let mut right = WallMap::new(32, 32).unwrap();
        right.fill_polygon(&[(16.3, 0.0), (32.0, 0.0), (32.0, 32.0), (9.7, 32.0)], true);
        assert_eq!(left + count_walls(&right), 32 * 32);
    }

    #[test]
    fn a_triangle_has_the_area_of_a_triangle() {
        let mut walls = WallMap::new(200, 200).unwrap();
        walls.fill_polygon(&[(10.0, 10.0), (190.0, 10.0), (10.0, 190.0)], true);
        let area = 0.5 * 180.0 * 180.0;
        assert!((count_walls(&walls) as f32 - area).abs() < 180.0 * 1.5);
    }

    #[test]
    fn lattice_points_skip_walls_and_respect_spacing() {
        let mut walls = WallMap::new(64, 64).unwrap();
        walls.fill_polygon(&[(0.0, 0.0), (64.0, 0.0), (64.0, 8.0), (0.0, 8.0)], true);
        let shape = Shape::Rect { min: (0.0, 0.0), max: (40.0, 40.0) };
        let pts = lattice_points(&shape, 4.0, &walls);
        // 10 columns x 10 rows, minus the two rows (y = 2, 6) inside the wall band.
        assert_eq!(pts.len(), 10 * 8);
        assert!(pts.iter().all(|p| p.y > 8.0 && p.x < 40.0));
    }
}
