//! Snapshot files: the whole game state at a frame of a replay, binary (postcard) behind a
//! magic line and a format version, with the level's and the material table's hashes so a
//! snapshot is never loaded onto another level. Continuing from a loaded snapshot gives exactly
//! the uninterrupted run's hashes. Also the text dump `--dump-at` writes for a diff.

use std::fmt::Write as _;
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::error::ReplayError;
use crate::files::write_atomically;
use crate::game::{Game, GameState};

const MAGIC: &[u8] = b"magmaflow-snapshot\n";
pub const SNAPSHOT_VERSION: u32 = 3;
/// The largest snapshot file read, bytes.
pub const MAX_SNAPSHOT_BYTES: u64 = 512 << 20;

#[derive(Debug, Serialize, Deserialize)]
pub struct Snapshot {
    pub level_hash: u64,
    pub materials_hash: u64,
    /// Frames of the replay played before it (paused frames included).
    pub frame: u64,
    pub state: GameState,
}

impl Snapshot {
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut out = MAGIC.to_vec();
        out.extend_from_slice(&SNAPSHOT_VERSION.to_le_bytes());
        out.extend(postcard::to_stdvec(self).expect("a snapshot serialises to memory"));
        out
    }

    pub fn from_bytes(bytes: &[u8], file: &str) -> Result<Snapshot, ReplayError> {
        let body =
            bytes.strip_prefix(MAGIC).ok_or_else(|| ReplayError::whole(file, "not a magmaflow snapshot"))?;
        let (version, body) =
            body.split_at_checked(4).ok_or_else(|| ReplayError::whole(file, "truncated header"))?;
        let version = u32::from_le_bytes(version.try_into().expect("four bytes"));
        if version != SNAPSHOT_VERSION {
            let why = if version > SNAPSHOT_VERSION { "newer than this build reads" } else { "unknown" };
            return Err(ReplayError::whole(
                file,
                format!("snapshot format {version} is {why} ({SNAPSHOT_VERSION})"),
            ));
        }
        postcard::from_bytes(body).map_err(|e| ReplayError::whole(file, format!("damaged or truncated: {e}")))
    }

    /// Writes by temp file and rename, so a crash never leaves half a snapshot.
    pub fn save(&self, path: &Path) -> std::io::Result<()> {
        write_atomically(path, &self.to_bytes())
    }

    pub fn load(path: &Path) -> Result<Snapshot, ReplayError> {
        let file = path.display().to_string();
        let size = std::fs::metadata(path)
            .map_err(|e| ReplayError::whole(&file, format!("cannot read: {e}")))?
            .len();
        if size > MAX_SNAPSHOT_BYTES {
            return Err(ReplayError::whole(
                &file,
                format!("{size} bytes is over the limit of {MAX_SNAPSHOT_BYTES}"),
            ));
        }
        let bytes =
            std::fs::read(path).map_err(|e| ReplayError::whole(&file, format!("cannot read: {e}")))?;
        Snapshot::from_bytes(&bytes, &file)
    }
}

/// The state as text, one line per entity and per particle slot, every float exactly (`{:?}`
/// round-trips), so two dumps diff line by line.
pub fn dump_text(game: &mut Game) -> String {
    let state = game.state();
    let mut s = format!("tick {} paused {} last_id {}\n", state.tick, state.paused, state.last_id);
    for e in game.entities() {
        let components = serde_json::to_string(&e.components).unwrap_or_default();
        let _ = writeln!(s, "entity {} {} {components}", e.id, e.kind);
    }
    s + &state.sim.dump()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn foreign_newer_and_damaged_snapshots_are_refused() {
        assert!(
            Snapshot::from_bytes(b"PNG....", "s").unwrap_err().reason.contains("not a magmaflow snapshot")
        );
        let mut newer = MAGIC.to_vec();
        newer.extend_from_slice(&7u32.to_le_bytes());
        assert!(Snapshot::from_bytes(&newer, "s").unwrap_err().reason.contains("newer"));
        let mut cut = MAGIC.to_vec();
        cut.extend_from_slice(&SNAPSHOT_VERSION.to_le_bytes());
        cut.extend_from_slice(&[1, 2, 3]);
        assert!(Snapshot::from_bytes(&cut, "s").unwrap_err().reason.contains("damaged or truncated"));
    }
}
