//! The stage editor (the talk's episode 4): a level's layout edited by commands that are data
//! (`command.rs`), with undo and redo (`history.rs`), saved as RON that `check-level` accepts
//! (`save.rs`). The window's panels are to come; `magmaflow edit LEVEL --apply COMMANDS.ron
//! --save OUT.ron` runs a command list headless.

pub mod command;
pub mod history;
pub mod save;

pub use command::{Command, EditError, Item, Target};
pub use history::Editor;
pub use save::{save, to_ron};
