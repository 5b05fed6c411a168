//! Keyboard mapping for players without a gamepad: by default WASD or arrows fly, IJKL aims,
//! Space (or Enter) fires, E fires the laser, Q grabs, Escape pauses and R restarts. The keys
//! are the player's settings (`KeyBindings`), rebound from the settings screen.

use serde::{Deserialize, Serialize};
use winit::keyboard::KeyCode;

use super::frame::{AXIS_MAX, InputFrame, button};

/// What a key can be bound to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KeyAction {
    Up,
    Down,
    Left,
    Right,
    AimUp,
    AimDown,
    AimLeft,
    AimRight,
    Fire,
    Laser,
    Grab,
    Pause,
    Restart,
}

impl KeyAction {
    pub const ALL: [KeyAction; 13] = [
        KeyAction::Up,
        KeyAction::Down,
        KeyAction::Left,
        KeyAction::Right,
        KeyAction::AimUp,
        KeyAction::AimDown,
        KeyAction::AimLeft,
        KeyAction::AimRight,
        KeyAction::Fire,
        KeyAction::Laser,
        KeyAction::Grab,
        KeyAction::Pause,
        KeyAction::Restart,
    ];

    /// The action as the settings screen names it.
    pub fn label(self) -> &'static str {
        match self {
            KeyAction::Up => "fly up",
            KeyAction::Down => "fly down",
            KeyAction::Left => "fly left",
            KeyAction::Right => "fly right",
            KeyAction::AimUp => "aim up",
            KeyAction::AimDown => "aim down",
            KeyAction::AimLeft => "aim left",
            KeyAction::AimRight => "aim right",
            KeyAction::Fire => "fire",
            KeyAction::Laser => "laser",
            KeyAction::Grab => "grab",
            KeyAction::Pause => "pause",
            KeyAction::Restart => "restart",
        }
    }
}

/// The keys bound to each action (any of them does it).
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct KeyBindings {
    pub up: Vec<KeyCode>,
    pub down: Vec<KeyCode>,
    pub left: Vec<KeyCode>,
    pub right: Vec<KeyCode>,
    pub aim_up: Vec<KeyCode>,
    pub aim_down: Vec<KeyCode>,
    pub aim_left: Vec<KeyCode>,
    pub aim_right: Vec<KeyCode>,
    pub fire: Vec<KeyCode>,
    pub laser: Vec<KeyCode>,
    pub grab: Vec<KeyCode>,
    pub pause: Vec<KeyCode>,
    pub restart: Vec<KeyCode>,
}

impl Default for KeyBindings {
    fn default() -> Self {
        use KeyCode::*;
        KeyBindings {
            up: vec![KeyW, ArrowUp],
            down: vec![KeyS, ArrowDown],
            left: vec![KeyA, ArrowLeft],
            right: vec![KeyD, ArrowRight],
            aim_up: vec![KeyI],
            aim_down: vec![KeyK],
            aim_left: vec![KeyJ],
            aim_right: vec![KeyL],
            fire: vec![Space, Enter],
            laser: vec![KeyE],
            grab: vec![KeyQ],
            pause: vec![Escape],
            restart: vec![KeyR],
        }
    }
}

impl KeyBindings {
    pub fn keys(&self, action: KeyAction) -> &[KeyCode] {
        match action {
            KeyAction::Up => &self.up,
            KeyAction::Down => &self.down,
            KeyAction::Left => &self.left,
            KeyAction::Right => &self.right,
            KeyAction::AimUp => &self.aim_up,
            KeyAction::AimDown => &self.aim_down,
            KeyAction::AimLeft => &self.aim_left,
            KeyAction::AimRight => &self.aim_right,
            KeyAction::Fire => &self.fire,
            KeyAction::Laser => &self.laser,
            KeyAction::Grab => &self.grab,
            KeyAction::Pause => &self.pause,
            KeyAction::Restart => &self.restart,
        }
    }

    fn keys_mut(&mut self, action: KeyAction) -> &mut Vec<KeyCode> {
        match action {
            KeyAction::Up => &mut self.up,
            KeyAction::Down => &mut self.down,
            KeyAction::Left => &mut self.left,
            KeyAction::Right => &mut self.right,
            KeyAction::AimUp => &mut self.aim_up,
            KeyAction::AimDown => &mut self.aim_down,
            KeyAction::AimLeft => &mut self.aim_left,
            KeyAction::AimRight => &mut self.aim_right,
            KeyAction::Fire => &mut self.fire,
            KeyAction::Laser => &mut self.laser,
            KeyAction::Grab => &mut self.grab,
            KeyAction::Pause => &mut self.pause,
            KeyAction::Restart => &mut self.restart,
        }
    }

    /// Binds `key` to `action` alone, taking it from any other action it was bound to.
    pub fn bind(&mut self, action: KeyAction, key: KeyCode) {
        for other in KeyAction::ALL {
            self.keys_mut(other).retain(|k| *k != key);
        }
        *self.keys_mut(action) = vec![key];
    }

    /// The keys of `action` as the settings screen lists them ("W, ArrowUp").
    pub fn describe(&self, action: KeyAction) -> String {
        let names: Vec<String> = self.keys(action).iter().map(|k| format!("{k:?}")).collect();
        if names.is_empty() { "(none)".to_string() } else { names.join(", ") }
    }
}

/// Which keys are held; turned into an `InputFrame` once per tick.
#[derive(Clone, Debug, Default)]
pub struct KeyboardState {
    bindings: KeyBindings,
    held: Vec<KeyCode>,
    /// Pause and restart are edges: pressed since the last frame.
    pressed: u16,
}

impl KeyboardState {
    pub fn new(bindings: KeyBindings) -> KeyboardState {
        KeyboardState { bindings, ..KeyboardState::default() }
    }

    pub fn set_bindings(&mut self, bindings: KeyBindings) {
        self.bindings = bindings;
    }

    pub fn key_down(&mut self, key: KeyCode) {
        if self.held.contains(&key) {
            return;
        }
        if self.bindings.pause.contains(&key) {
            self.pressed |= button::PAUSE;
        }
        if self.bindings.restart.contains(&key) {
            self.pressed |= button::RESTART;
        }
        self.held.push(key);
    }

    pub fn key_up(&mut self, key: KeyCode) {
        self.held.retain(|k| *k != key);
    }

    /// Lets go of every key (the window lost focus and will not see them released).
    pub fn release_all(&mut self) {
        self.held.clear();
    }

    fn any(&self, action: KeyAction) -> bool {
        self.bindings.keys(action).iter().any(|k| self.held.contains(k))
    }

    fn axis(&self, negative: KeyAction, positive: KeyAction) -> i8 {
        (self.any(positive) as i8 - self.any(negative) as i8) * AXIS_MAX
    }

    /// The frame for this tick. Pause and restart are edges, the rest levels.
    pub fn frame(&mut self) -> InputFrame {
        let mut buttons = std::mem::take(&mut self.pressed);
        for (action, bit) in [
            (KeyAction::Fire, button::FIRE),
            (KeyAction::Laser, button::LASER),
            (KeyAction::Grab, button::GRAB),
        ] {
            if self.any(action) {
                buttons |= bit;
            }
        }
        InputFrame {
            move_x: self.axis(KeyAction::Left, KeyAction::Right),
            move_y: self.axis(KeyAction::Up, KeyAction::Down),
            aim_x: self.axis(KeyAction::AimLeft, KeyAction::AimRight),
            aim_y: self.axis(KeyAction::AimUp, KeyAction::AimDown),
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

    #[test]
    fn a_rebound_key_does_its_new_action_only() {
        let mut bindings = KeyBindings::default();
        bindings.bind(KeyAction::Fire, KeyCode::KeyW);
        assert_eq!(bindings.up, vec![KeyCode::ArrowUp], "W is taken from fly up");
        assert_eq!(bindings.describe(KeyAction::Fire), "KeyW");
        let mut kb = KeyboardState::new(bindings);
        kb.key_down(KeyCode::KeyW);
        let f = kb.frame();
        assert!(f.pressed(button::FIRE));
        assert_eq!(f.move_y, 0);
        kb.key_down(KeyCode::Space);
        kb.key_up(KeyCode::KeyW);
        assert!(!kb.frame().pressed(button::FIRE), "Space no longer fires");
    }

    #[test]
    fn bindings_round_trip_through_ron() {
        let mut bindings = KeyBindings::default();
        bindings.bind(KeyAction::Restart, KeyCode::F5);
        let text = ron::to_string(&bindings).unwrap();
        assert_eq!(ron::from_str::<KeyBindings>(&text).unwrap(), bindings);
    }
}
