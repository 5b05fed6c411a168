//! Input scripts (`play --headless --inputs SCRIPT`): a RON list of held inputs, each for a
//! number of frames, so a regression case can be written by hand and recorded.
//!
//! ```ron
//! [
//!     (frames: 60),                                    // a second of neutral input
//!     (frames: 120, move: (127, 0)),                   // full right stick
//!     (frames: 30, move: (0, -127), aim: (127, 0), buttons: [Fire, Grab]),
//! ]
//! ```

use serde::Deserialize;

use super::error::ReplayError;
use super::format::MAX_FRAMES;
use crate::input::{AXIS_MAX, InputFrame, button};

#[derive(Clone, Copy, Debug, Deserialize)]
pub enum Button {
    Fire,
    Laser,
    Pause,
    Grab,
}

impl Button {
    fn bit(self) -> u16 {
        match self {
            Button::Fire => button::FIRE,
            Button::Laser => button::LASER,
            Button::Pause => button::PAUSE,
            Button::Grab => button::GRAB,
        }
    }
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Step {
    frames: u64,
    #[serde(default)]
    r#move: (i8, i8),
    #[serde(default)]
    aim: (i8, i8),
    #[serde(default)]
    buttons: Vec<Button>,
}

/// Reads a script into its frames; `file` names it in errors (`file:line:col: reason`).
pub fn parse_script(text: &str, file: &str) -> Result<Vec<InputFrame>, ReplayError> {
    let steps: Vec<Step> = ron::Options::default().from_str(text).map_err(|e| ReplayError {
        file: file.to_string(),
        line: e.span.start.line.max(1),
        reason: format!("column {}: {}", e.span.start.col.max(1), e.code),
    })?;
    let total: u64 = steps.iter().map(|s| s.frames).fold(0, u64::saturating_add);
    if total > MAX_FRAMES {
        return Err(ReplayError::whole(
            file,
            format!("{total} frames is more than {MAX_FRAMES} (ten hours)"),
        ));
    }
    let mut frames = Vec::with_capacity(total as usize);
    for (i, s) in steps.iter().enumerate() {
        let axes = [s.r#move.0, s.r#move.1, s.aim.0, s.aim.1];
        if axes.iter().any(|&a| a < -AXIS_MAX) {
            return Err(ReplayError::whole(file, format!("[{i}]: stick values are -127..=127")));
        }
        let buttons = s.buttons.iter().fold(0, |b, x| b | x.bit());
        let f = InputFrame { move_x: axes[0], move_y: axes[1], aim_x: axes[2], aim_y: axes[3], buttons };
        frames.extend(std::iter::repeat_n(f, s.frames as usize));
    }
    Ok(frames)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_script_expands_into_frames() {
        let f =
            parse_script("[(frames: 2), (frames: 1, move: (127, -5), buttons: [Fire, Grab])]", "s").unwrap();
        assert_eq!(f.len(), 3);
        assert_eq!(f[0], InputFrame::NEUTRAL);
        assert_eq!(
            f[2],
            InputFrame {
                move_x: 127,
                move_y: -5,
                buttons: button::FIRE | button::GRAB,
                ..InputFrame::NEUTRAL
            }
        );
    }

    #[test]
    fn a_bad_script_names_line_and_column() {
        let e = parse_script("[\n  (frames: 2),\n  (frames: 1, mvoe: (1, 1)),\n]", "s.ron").unwrap_err();
        assert_eq!((e.line, e.file.as_str()), (3, "s.ron"));
        assert!(e.reason.contains("mvoe"), "{e}");
        let e = parse_script("[(frames: 1, move: (-128, 0))]", "s.ron").unwrap_err();
        assert!(e.reason.contains("-127..=127"), "{e}");
        assert!(parse_script("[(frames: 99999999999)]", "s.ron").unwrap_err().reason.contains("ten hours"));
    }
}
