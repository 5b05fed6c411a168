//! Menu navigation from the game's own input: a stick pushed past half way (or a key) moves
//! the focus, fire confirms, pause or the laser button goes back, restart restarts. Each is an
//! edge, read from consecutive `InputFrame`s, so holding a button does one thing.

use crate::input::{AXIS_MAX, InputFrame, button};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Nav {
    Up,
    Down,
    Left,
    Right,
    Confirm,
    Back,
    Restart,
}

/// A stick past this (of 127) reads as a push.
const PUSH: i8 = AXIS_MAX / 2;

#[derive(Clone, Copy, Debug, Default)]
pub struct NavReader {
    last: InputFrame,
}

impl NavReader {
    /// The menu moves `frame` makes, given the frame before it.
    pub fn read(&mut self, frame: InputFrame) -> Vec<Nav> {
        let last = std::mem::replace(&mut self.last, frame);
        let pushed = |now: i8, before: i8, sign: i8| now * sign > PUSH && before * sign <= PUSH;
        let rose = |bit: u16| frame.pressed(bit) && !last.pressed(bit);
        let stick = |f: &InputFrame| (f.move_x, f.move_y);
        let ((x, y), (lx, ly)) = (stick(&frame), stick(&last));
        [
            (pushed(y, ly, -1), Nav::Up),
            (pushed(y, ly, 1), Nav::Down),
            (pushed(x, lx, -1), Nav::Left),
            (pushed(x, lx, 1), Nav::Right),
            (rose(button::FIRE), Nav::Confirm),
            (rose(button::PAUSE) || rose(button::LASER), Nav::Back),
            (rose(button::RESTART), Nav::Restart),
        ]
        .into_iter()
        .filter_map(|(on, nav)| on.then_some(nav))
        .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_held_stick_or_button_moves_once() {
        let mut r = NavReader::default();
        let down = InputFrame { move_y: 127, ..InputFrame::NEUTRAL };
        assert_eq!(r.read(down), vec![Nav::Down]);
        assert_eq!(r.read(down), vec![]);
        let fire = InputFrame { buttons: button::FIRE, ..InputFrame::NEUTRAL };
        assert_eq!(r.read(fire), vec![Nav::Confirm]);
        assert_eq!(r.read(fire), vec![]);
        assert_eq!(r.read(InputFrame { move_x: -100, ..InputFrame::NEUTRAL }), vec![Nav::Left]);
        assert_eq!(r.read(InputFrame { buttons: button::PAUSE, ..InputFrame::NEUTRAL }), vec![Nav::Back]);
        assert_eq!(
            r.read(InputFrame { move_y: -40, ..InputFrame::NEUTRAL }),
            vec![],
            "a nudge is not a push"
        );
    }
}
