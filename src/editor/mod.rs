//! The stage editor (the talk's episode 4): a level's layout edited by commands that are data
//! (`command.rs`), with undo and redo (`history.rs`), saved as RON that `check-level` accepts
//! (`save.rs`). A `Session` (`session.rs`) adds the switches (`layers.rs`), the flow
//! simulation run from the layout and cancelled back to it by a snapshot, baking the settled
//! fluid into pools (`bake.rs`), and autosave; the egui window (`panels.rs`, `canvas.rs`,
//! `properties.rs`) draws it with the debug views (`debug.rs`). `magmaflow edit LEVEL
//! --apply COMMANDS.ron --save OUT.ron` runs a command list headless.

pub mod bake;
pub mod canvas;
pub mod command;
pub mod debug;
pub mod history;
pub mod layers;
pub mod panels;
pub mod place;
pub mod properties;
pub mod save;
pub mod session;
pub mod viewport;

pub use command::{Command, EditError, Item, Target};
pub use debug::DebugView;
pub use history::Editor;
pub use layers::Layers;
pub use panels::editor_ui;
pub use save::{save, to_ron};
pub use session::{Quit, Session};
pub use viewport::Viewport;
