//! Gamepad input through gilrs: hot-plug (pads come and go between ticks), the first connected
//! pad drives the ship. A machine where gilrs cannot start simply has no gamepads.

use gilrs::{Axis, Button, EventType, Gilrs};

use super::frame::{InputFrame, button, quantise_axis};

/// Sticks inside this radius read as centred (worn sticks rest a little off zero).
const DEAD_ZONE: f32 = 0.15;

pub struct Gamepads {
    gilrs: Option<Gilrs>,
    /// Start and Select (Back) are edges: pressed since the last frame.
    pressed: u16,
}

impl Gamepads {
    /// Starts gilrs; any start-up error means "no gamepads", logged once.
    pub fn new() -> Gamepads {
        let gilrs = match Gilrs::new() {
            Ok(g) => Some(g),
            Err(e) => {
                log::warn!("gamepads unavailable ({e}); keyboard only");
                None
            }
        };
        Gamepads { gilrs, pressed: 0 }
    }

    /// Drains gilrs' event queue: connections, disconnections, and the Start and Select edges.
    pub fn poll(&mut self) {
        let Some(gilrs) = self.gilrs.as_mut() else { return };
        while let Some(event) = gilrs.next_event() {
            match event.event {
                EventType::Connected => log::info!("gamepad connected: {}", gilrs.gamepad(event.id).name()),
                EventType::Disconnected => log::info!("gamepad disconnected"),
                EventType::ButtonPressed(Button::Start, _) => self.pressed |= button::PAUSE,
                EventType::ButtonPressed(Button::Select, _) => self.pressed |= button::RESTART,
                _ => {}
            }
        }
    }

    pub fn connected(&self) -> usize {
        self.gilrs.as_ref().map_or(0, |g| g.gamepads().count())
    }

    /// This tick's frame from the first connected pad, or `None` without one.
    pub fn frame(&mut self) -> Option<InputFrame> {
        let gilrs = self.gilrs.as_ref()?;
        let (_, pad) = gilrs.gamepads().next()?;
        let mut buttons = std::mem::take(&mut self.pressed);
        let held = |b: Button| pad.is_pressed(b);
        if held(Button::South) || held(Button::RightTrigger) {
            buttons |= button::FIRE;
        }
        if held(Button::RightTrigger2) || held(Button::East) {
            buttons |= button::LASER;
        }
        if held(Button::West) || held(Button::LeftTrigger) {
            buttons |= button::GRAB;
        }
        // gilrs reports stick y up-positive; the game is y-down.
        Some(InputFrame {
            move_x: quantise_axis(pad.value(Axis::LeftStickX), DEAD_ZONE),
            move_y: quantise_axis(-pad.value(Axis::LeftStickY), DEAD_ZONE),
            aim_x: quantise_axis(pad.value(Axis::RightStickX), DEAD_ZONE),
            aim_y: quantise_axis(-pad.value(Axis::RightStickY), DEAD_ZONE),
            buttons,
        })
    }
}

impl Default for Gamepads {
    fn default() -> Self {
        Gamepads::new()
    }
}

/// Combines the pad and the keyboard: a pad's stick wins where it is deflected, buttons add up.
pub fn merge(pad: Option<InputFrame>, keys: InputFrame) -> InputFrame {
    let Some(pad) = pad else { return keys };
    let pick = |p: i8, k: i8| if p != 0 { p } else { k };
    InputFrame {
        move_x: pick(pad.move_x, keys.move_x),
        move_y: pick(pad.move_y, keys.move_y),
        aim_x: pick(pad.aim_x, keys.aim_x),
        aim_y: pick(pad.aim_y, keys.aim_y),
        buttons: pad.buttons | keys.buttons,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_deflected_pad_wins_and_buttons_combine() {
        let pad = InputFrame { move_x: 50, buttons: button::FIRE, ..InputFrame::NEUTRAL };
        let keys = InputFrame { move_x: -127, move_y: 127, buttons: button::PAUSE, ..InputFrame::NEUTRAL };
        let m = merge(Some(pad), keys);
        assert_eq!((m.move_x, m.move_y), (50, 127));
        assert_eq!(m.buttons, button::FIRE | button::PAUSE);
        assert_eq!(merge(None, keys), keys);
    }
}
