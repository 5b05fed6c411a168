//! The window's camera: the largest view with the window's aspect ratio that fits inside the
//! map, at most `MAX_VIEW_HEIGHT` world px tall, centred on the ship and kept inside the map.
//! The map is never stretched, and one larger than the view scrolls with the ship.

use glam::Vec2;

use crate::render::Camera;

/// World px shown top to bottom at most: a 720 px tall cave fills a window, a taller one
/// scrolls.
pub const MAX_VIEW_HEIGHT: f32 = 720.0;

/// The view of a `map`-sized level in a `target`-sized window, following `focus`.
pub fn follow(map: [u32; 2], target: [u32; 2], focus: Vec2) -> Camera {
    let map = Vec2::new(map[0].max(1) as f32, map[1].max(1) as f32);
    let aspect = target[0].max(1) as f32 / target[1].max(1) as f32;
    let mut size = Vec2::new(0.0, map.y.min(MAX_VIEW_HEIGHT));
    size.x = size.y * aspect;
    if size.x > map.x {
        size = Vec2::new(map.x, map.x / aspect);
    }
    let half = size * 0.5;
    let centre = if focus.is_finite() { focus } else { map * 0.5 };
    let centre = centre.clamp(half, map - half);
    let min = centre - half;
    Camera { min: min.to_array(), max: (min + size).to_array() }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn aspect(c: &Camera) -> f32 {
        c.size()[0] / c.size()[1]
    }

    #[test]
    fn a_map_of_the_windows_shape_is_shown_whole() {
        let c = follow([1280, 720], [1920, 1080], Vec2::new(100.0, 600.0));
        assert_eq!(c, Camera { min: [0.0, 0.0], max: [1280.0, 720.0] });
    }

    #[test]
    fn any_window_keeps_its_aspect_and_stays_inside_the_map() {
        for target in [[800, 800], [2560, 1080], [640, 900], [1, 1]] {
            for focus in [Vec2::ZERO, Vec2::new(1280.0, 720.0), Vec2::new(640.0, 360.0), Vec2::NAN] {
                let c = follow([1280, 720], target, focus);
                let want = target[0] as f32 / target[1] as f32;
                assert!((aspect(&c) - want).abs() < 1e-3 * want, "{target:?}: aspect {}", aspect(&c));
                assert!(c.min[0] >= 0.0 && c.min[1] >= 0.0, "{target:?} {focus}: {c:?}");
                assert!(c.max[0] <= 1280.0 + 1e-3 && c.max[1] <= 720.0 + 1e-3, "{target:?} {focus}: {c:?}");
            }
        }
    }

    #[test]
    fn a_map_twice_the_window_scrolls_with_the_ship() {
        let left = follow([2560, 720], [1280, 720], Vec2::new(100.0, 300.0));
        let middle = follow([2560, 720], [1280, 720], Vec2::new(1500.0, 300.0));
        let right = follow([2560, 720], [1280, 720], Vec2::new(2500.0, 300.0));
        assert_eq!(left.min, [0.0, 0.0]);
        assert_eq!(middle.min, [860.0, 0.0], "centred on the ship");
        assert_eq!(right.max, [2560.0, 720.0]);
        let tall = follow([1280, 1440], [1280, 720], Vec2::new(640.0, 1400.0));
        assert_eq!((tall.min, tall.max), ([0.0, 720.0], [1280.0, 1440.0]));
    }
}
