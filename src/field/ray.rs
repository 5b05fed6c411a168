//! Rays on the distance field (the talk's Shooter 2 lit its caves this way): sphere tracing,
//! each step as long as the distance to the nearest wall, so a clear line of sight across a
//! cave costs a few dozen samples. Sight lines and laser beams use it.

use glam::Vec2;

use super::signed::SignedField;

/// The shortest step, so a ray grazing a wall still advances; under half a pixel, so it cannot
/// step over a 1-px wall.
const MIN_STEP: f32 = 0.4;

impl SignedField {
    /// How far the segment from `from` to `to` runs through free space before it enters a
    /// wall: its whole length when nothing is in the way, 0 when `from` is in a wall or either
    /// end is not finite.
    pub fn march(&self, from: Vec2, to: Vec2) -> f32 {
        let length = from.distance(to);
        if !length.is_finite() {
            return 0.0;
        }
        let dir = (to - from) / length.max(f32::MIN_POSITIVE);
        let mut t = 0.0;
        loop {
            let free = -self.sample(from + dir * t);
            if free <= 0.0 {
                return t;
            }
            let next = t + free.max(MIN_STEP);
            if next >= length {
                // The rest is within the clear disc around this sample, or a sliver shorter
                // than the least step: clear unless the end itself is in a wall.
                return if self.sample(to) > 0.0 { t } else { length };
            }
            t = next;
        }
    }

    /// Whether `to` can be seen from `from` (no wall between them).
    pub fn sees(&self, from: Vec2, to: Vec2) -> bool {
        self.march(from, to) >= from.distance(to)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::{Rect, WallMap};

    /// A 200 x 100 open map with a wall of `width` px from x = 100.
    fn map_with_wall(width: u32) -> SignedField {
        let mut walls = WallMap::new(200, 100).unwrap();
        walls.fill_rect(Rect::new(100, 0, 100 + width, 100), true);
        SignedField::exact(&walls)
    }

    #[test]
    fn a_ray_stops_at_the_first_wall_even_one_pixel_thick() {
        for width in [1, 3, 20] {
            let field = map_with_wall(width);
            let reach = field.march(Vec2::new(10.0, 50.0), Vec2::new(190.0, 50.0));
            assert!((reach - 90.0).abs() < 0.6, "width {width}: stopped after {reach}, wall at 90");
            assert!(!field.sees(Vec2::new(10.0, 50.0), Vec2::new(190.0, 50.0)));
        }
    }

    #[test]
    fn a_clear_line_runs_its_whole_length_and_sees_its_end() {
        let field = map_with_wall(5);
        let (a, b) = (Vec2::new(10.0, 20.0), Vec2::new(95.0, 80.0));
        assert_eq!(field.march(a, b), a.distance(b));
        assert!(field.sees(a, b) && field.sees(b, a));
        assert!(field.sees(a, a), "a point sees itself");
    }

    #[test]
    fn a_ray_from_inside_a_wall_or_from_nowhere_goes_nowhere() {
        let field = map_with_wall(20);
        assert_eq!(field.march(Vec2::new(110.0, 50.0), Vec2::new(10.0, 50.0)), 0.0);
        assert_eq!(field.march(Vec2::new(f32::NAN, 50.0), Vec2::new(10.0, 50.0)), 0.0);
        assert_eq!(field.march(Vec2::new(10.0, 50.0), Vec2::new(f32::INFINITY, 50.0)), 0.0);
    }
}
