//! Where the level lies on screen: the camera's rectangle of the map drawn over a rectangle of
//! the window (egui points), and the mapping both ways.

use glam::Vec2;

use crate::render::Camera;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Viewport {
    pub camera: Camera,
    /// The window's rectangle in egui points that the camera fills.
    pub screen: egui::Rect,
}

impl Viewport {
    pub fn to_screen(&self, p: Vec2) -> egui::Pos2 {
        let size = self.camera.size();
        let u = (p.x - self.camera.min[0]) / size[0];
        let v = (p.y - self.camera.min[1]) / size[1];
        self.screen.min + egui::vec2(u * self.screen.width(), v * self.screen.height())
    }

    pub fn to_map(&self, p: egui::Pos2) -> Vec2 {
        let size = self.camera.size();
        let d = p - self.screen.min;
        Vec2::new(
            self.camera.min[0] + d.x / self.screen.width().max(1e-3) * size[0],
            self.camera.min[1] + d.y / self.screen.height().max(1e-3) * size[1],
        )
    }

    /// Screen points per map px.
    pub fn scale(&self) -> f32 {
        self.screen.width() / self.camera.size()[0]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn map_and_screen_are_inverse() {
        let vp = Viewport {
            camera: Camera { min: [100.0, 50.0], max: [740.0, 410.0] },
            screen: egui::Rect::from_min_size(egui::pos2(0.0, 0.0), egui::vec2(1280.0, 720.0)),
        };
        let p = Vec2::new(300.0, 200.0);
        let s = vp.to_screen(p);
        assert_eq!(s, egui::pos2(400.0, 300.0));
        assert!((vp.to_map(s) - p).length() < 1e-4);
        assert_eq!(vp.scale(), 2.0);
    }
}
