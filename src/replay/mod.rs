//! Replays and gameplay regression tests, on the deterministic tick (`Game::step` is a pure
//! function of the level and the inputs at any thread count): recording, the replay file,
//! input scripts, verification with the divergence locator and the sync test, snapshots, the
//! regression corpus and traces. Knows the game; never rendering or audio.

pub mod corpus;
mod error;
pub mod format;
pub mod load;
pub mod player;
pub mod record;
pub mod script;
pub mod snapshot;
pub mod trace;
pub mod verify;

pub use error::ReplayError;
pub use format::{CHECKPOINT_FRAMES, FORMAT_VERSION, Header, Replay};
pub use load::{Loaded, open, read_replay};
pub use player::Player;
pub use record::{Recorder, header_for};
pub use script::parse_script;
pub use snapshot::{Snapshot, dump_text};
pub use trace::Trace;
pub use verify::{Located, Mismatch, Verdict, VerifyOpts, locate, verify};
