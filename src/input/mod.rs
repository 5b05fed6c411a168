//! Player input as plain data: `InputFrame` per tick, from a gamepad (gilrs) or the keyboard.
//! Recording and replay files build on the same frames.

mod frame;
mod gamepad;
mod keyboard;

pub use frame::{AXIS_MAX, InputFrame, button, quantise_axis};
pub use gamepad::{Gamepads, merge};
pub use keyboard::{KeyAction, KeyBindings, KeyboardState};
