//! `InputFrame`: one tick of player input as plain data. Sticks are quantised to integers so a
//! recorded frame replays bit for bit, whatever the device reported.

use serde::{Deserialize, Serialize};

/// Full deflection of a quantised stick axis.
pub const AXIS_MAX: i8 = 127;

/// Button bits of `InputFrame::buttons`.
pub mod button {
    pub const FIRE: u16 = 1 << 0;
    pub const LASER: u16 = 1 << 1;
    pub const PAUSE: u16 = 1 << 2;
    pub const GRAB: u16 = 1 << 3;
    /// Restart the level: read by the menus, never given to the game.
    pub const RESTART: u16 = 1 << 4;
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct InputFrame {
    /// Left stick: flight direction, -127..=127, +y down (screen convention).
    pub move_x: i8,
    pub move_y: i8,
    /// Right stick: aim.
    pub aim_x: i8,
    pub aim_y: i8,
    pub buttons: u16,
}

impl InputFrame {
    pub const NEUTRAL: InputFrame = InputFrame { move_x: 0, move_y: 0, aim_x: 0, aim_y: 0, buttons: 0 };

    pub fn pressed(&self, bit: u16) -> bool {
        self.buttons & bit != 0
    }

    /// The left stick as a vector with length at most 1.
    pub fn move_vec(&self) -> glam::Vec2 {
        axis_pair(self.move_x, self.move_y)
    }

    pub fn aim_vec(&self) -> glam::Vec2 {
        axis_pair(self.aim_x, self.aim_y)
    }
}

fn axis_pair(x: i8, y: i8) -> glam::Vec2 {
    let v = glam::Vec2::new(x as f32, y as f32) / AXIS_MAX as f32;
    // Keyboard diagonals are (127, 127): keep them at full speed, not 1.41 x.
    if v.length_squared() > 1.0 { v.normalize() } else { v }
}

/// Quantises an analogue axis in -1..=1 to -127..=127, with a dead zone around centre so a
/// resting stick's noise does not drift the ship.
pub fn quantise_axis(value: f32, dead_zone: f32) -> i8 {
    if !value.is_finite() || value.abs() < dead_zone {
        return 0;
    }
    let scaled = (value.clamp(-1.0, 1.0) * AXIS_MAX as f32).round();
    scaled as i8
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantised_axes_cover_the_range_and_ignore_noise() {
        assert_eq!(quantise_axis(1.0, 0.1), 127);
        assert_eq!(quantise_axis(-1.5, 0.1), -127);
        assert_eq!(quantise_axis(0.05, 0.1), 0);
        assert_eq!(quantise_axis(0.5, 0.1), 64);
        assert_eq!(quantise_axis(f32::NAN, 0.1), 0);
    }

    #[test]
    fn diagonal_keys_are_not_faster_than_one_axis() {
        let f = InputFrame { move_x: 127, move_y: 127, ..InputFrame::NEUTRAL };
        assert!((f.move_vec().length() - 1.0).abs() < 1e-6);
        let g = InputFrame { move_x: 64, ..InputFrame::NEUTRAL };
        assert!((g.move_vec().x - 64.0 / 127.0).abs() < 1e-6);
    }

    #[test]
    fn frames_round_trip_through_ron() {
        let f = InputFrame {
            move_x: -3,
            move_y: 127,
            aim_x: 1,
            aim_y: -127,
            buttons: button::FIRE | button::PAUSE,
        };
        let text = ron::to_string(&f).unwrap();
        assert_eq!(ron::from_str::<InputFrame>(&text).unwrap(), f);
    }
}
