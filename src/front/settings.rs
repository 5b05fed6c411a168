//! The player's settings: music and effects volume, fullscreen, key bindings. Saved in the data
//! folder as `settings.ron` whenever the settings screen changes one.

use serde::{Deserialize, Serialize};

use crate::input::KeyBindings;

/// Volumes are percent, changed in steps of this many.
pub const VOLUME_STEP: u8 = 10;

#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Settings {
    /// 0..=100 %.
    pub music_volume: u8,
    pub effects_volume: u8,
    pub fullscreen: bool,
    pub keys: KeyBindings,
}

impl Default for Settings {
    fn default() -> Self {
        Settings { music_volume: 70, effects_volume: 100, fullscreen: false, keys: KeyBindings::default() }
    }
}

impl Settings {
    /// Rejects values the file format allows but the game does not.
    pub fn check(&self) -> Result<(), String> {
        for (field, v) in [("music_volume", self.music_volume), ("effects_volume", self.effects_volume)] {
            if v > 100 {
                return Err(format!("{field}: {v} is over 100 %"));
            }
        }
        Ok(())
    }
}

/// A volume moved one step up (`up`) or down, within 0..=100.
pub fn step_volume(v: u8, up: bool) -> u8 {
    if up { v.saturating_add(VOLUME_STEP).min(100) } else { v.saturating_sub(VOLUME_STEP) }
}

/// Percent as the decibels the mixer takes: 100 % is 0 dB, 0 % silence.
pub fn decibels(percent: u8) -> f32 {
    if percent == 0 { -60.0 } else { (20.0 * (percent.min(100) as f32 / 100.0).log10()).max(-60.0) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn volumes_step_within_range_and_map_to_decibels() {
        assert_eq!(step_volume(95, true), 100);
        assert_eq!(step_volume(5, false), 0);
        assert_eq!(step_volume(70, true), 80);
        assert_eq!(decibels(100), 0.0);
        assert_eq!(decibels(0), -60.0);
        assert!((decibels(50) + 6.02).abs() < 0.01);
    }

    #[test]
    fn a_volume_over_100_is_rejected_at_its_field() {
        let s = Settings { effects_volume: 140, ..Settings::default() };
        assert_eq!(s.check(), Err("effects_volume: 140 is over 100 %".to_string()));
        assert_eq!(Settings::default().check(), Ok(()));
    }
}
