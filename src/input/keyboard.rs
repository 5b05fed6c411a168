//! Keyboard mapping for players without a gamepad: WASD or arrows fly, IJKL aims, Space fires,
//! E fires the laser, Q grabs, Escape pauses.

use winit::keyboard::KeyCode;

use super::frame::{AXIS_MAX, InputFrame, button};

/// Which keys are held; turned into an `InputFrame` once per tick.
#[derive(Clone, Debug, Default)]
pub struct KeyboardState {
    held: Vec<KeyCode>,
    pause_pressed: bool,
}

impl KeyboardState {
    pub fn key_down(&mut self, key: KeyCode) {
        if key == KeyCode::Escape && !self.held.contains(&key) {
            self.pause_pressed = true;
        }
        if !self.held.contains(&key) {
            self.held.push(key);
        }
    }

    pub fn key_up(&mut self, key: KeyCode) {
        self.held.retain(|k| *k != key);
    }

    fn any(&self, keys: &[KeyCode]) -> bool {
        keys.iter().any(|k| self.held.contains(k))
    }

    fn axis(&self, negative: &[KeyCode], positive: &[KeyCode]) -> i8 {
        (self.any(positive) as i8 - self.any(negative) as i8) * AXIS_MAX
    }

    /// The frame for this tick. Pause is an edge (pressed since the last frame), the rest levels.
    pub fn frame(&mut self) -> InputFrame {
        use KeyCode::*;
        let mut buttons = 0;
        if self.any(&[Space]) {
            buttons |= button::FIRE;
        }
        if self.any(&[KeyE]) {
            buttons |= button::LASER;
        }
        if self.any(&[KeyQ]) {
            buttons |= button::GRAB;
        }
        if std::mem::take(&mut self.pause_pressed) {
            buttons |= button::PAUSE;
        }
        InputFrame {
            move_x: self.axis(&[KeyA, ArrowLeft], &[KeyD, ArrowRight]),
            move_y: self.axis(&[KeyW, ArrowUp], &[KeyS, ArrowDown]),
            aim_x: self.axis(&[KeyJ], &[KeyL]),
            aim_y: self.axis(&[KeyI], &[KeyK]),
            buttons,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn held_keys_become_full_axes_and_pause_is_an_edge() {
        let mut kb = KeyboardState::default();
        kb.key_down(KeyCode::KeyD);
        kb.key_down(KeyCode::ArrowUp);
        kb.key_down(KeyCode::Escape);
        let f = kb.frame();
        assert_eq!((f.move_x, f.move_y), (127, -127));
        assert!(f.pressed(button::PAUSE));
        assert!(!kb.frame().pressed(button::PAUSE), "holding Escape must not pause every tick");
        kb.key_up(KeyCode::KeyD);
        kb.key_down(KeyCode::KeyA);
        assert_eq!(kb.frame().move_x, -127);
    }
}
