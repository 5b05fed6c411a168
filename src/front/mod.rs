//! The game around the levels: the campaign and what opens each level, the player's progress
//! and settings in their data folder, and the menus (title, level select, settings, pause, end
//! of level) as a state machine driven by the game's `InputFrame`s, so it runs and is tested
//! without a window. The window draws its plain `ShellView`.

mod campaign;
mod menu;
mod progress;
mod settings;
mod shell;
mod store;

pub use campaign::{Campaign, DEFAULT_CAMPAIGN, Stage, key_of};
pub use menu::{Nav, NavReader};
pub use progress::{Best, Progress};
pub use settings::{Settings, decibels};
pub use shell::{Screen, Shell, ShellOptions, ShellView};
pub use store::{DATA_DIR_ENV, DataDir, load_or_default, save};
