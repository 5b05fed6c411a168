//! The window's replay controls: keys become `Player` commands, and the status line the
//! overlay shows.

use winit::keyboard::KeyCode;

use crate::game::{Game, TICK_HZ};
use crate::replay::Player;

/// Seconds one arrow-key seek moves.
const SEEK_SECONDS: u64 = 5;

/// The controls, as the status line lists them.
pub const HELP: &str = "Space pause · . step · +/- speed · Left/Right 5 s · Home/End";

/// Applies a pressed key to the player; false when the key is not a replay control.
pub fn key(player: &mut Player, game: &mut Game, key: KeyCode) -> bool {
    let jump = SEEK_SECONDS * TICK_HZ as u64;
    let seek = match key {
        KeyCode::Space => {
            player.toggle_pause();
            None
        }
        KeyCode::Period if player.paused() => {
            player.step(game);
            None
        }
        KeyCode::Equal | KeyCode::NumpadAdd => {
            player.faster();
            None
        }
        KeyCode::Minus | KeyCode::NumpadSubtract => {
            player.slower();
            None
        }
        KeyCode::ArrowLeft => Some(player.frame().saturating_sub(jump)),
        KeyCode::ArrowRight => Some(player.frame() + jump),
        KeyCode::Home => Some(0),
        KeyCode::End => Some(player.len()),
        _ => return false,
    };
    if let Some(target) = seek
        && let Err(e) = player.seek(game, target)
    {
        log::warn!("cannot seek to frame {target}: {e}");
    }
    true
}
