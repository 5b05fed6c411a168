//! Opening a replay for playing: the file read within its size limit, its level found (the
//! path it names, as given or beside the replay, or `--level`), and the level's, the material
//! table's and the settings' hashes checked against the recording's, so a replay never runs
//! silently on the wrong level. `--force` plays it anyway, without verifying.

use std::path::{Path, PathBuf};

use super::error::ReplayError;
use super::format::{MAX_FILE_BYTES, Replay};
use super::record::{materials_hash, settings_hash};
use crate::game::TICK_HZ;
use crate::level::Level;
use crate::sim::MaterialTable;

pub struct Loaded {
    pub replay: Replay,
    pub level: Level,
    /// The level's own materials (`game::level_materials`).
    pub materials: MaterialTable,
    /// The replay file, for messages.
    pub file: String,
    /// What `--force` let through (empty when the recording matches).
    pub forced: Vec<String>,
}

/// Reads a replay file (at most `MAX_FILE_BYTES`).
pub fn read_replay(path: &Path) -> Result<Replay, ReplayError> {
    let file = path.display().to_string();
    let size =
        std::fs::metadata(path).map_err(|e| ReplayError::whole(&file, format!("cannot read: {e}")))?.len();
    if size > MAX_FILE_BYTES {
        return Err(ReplayError::whole(
            &file,
            format!("{size} bytes is over the replay limit of {MAX_FILE_BYTES}"),
        ));
    }
    let bytes = std::fs::read(path).map_err(|e| ReplayError::whole(&file, format!("cannot read: {e}")))?;
    let text = String::from_utf8(bytes)
        .map_err(|_| ReplayError::whole(&file, "not a magmaflow replay (not text)"))?;
    Replay::parse(&text, &file)
}

/// Reads `path` and its level and checks that both are what was recorded.
pub fn open(
    path: &Path,
    materials: &MaterialTable,
    level_override: Option<&Path>,
    force: bool,
) -> Result<Loaded, ReplayError> {
    let replay = read_replay(path)?;
    let file = path.display().to_string();
    let level_path = match level_override {
        Some(p) => p.to_path_buf(),
        None => find_level(path, &replay.header.level_file).ok_or_else(|| {
            ReplayError::whole(
                &file,
                format!("its level {:?} is not found (give it with --level)", replay.header.level_file),
            )
        })?,
    };
    let level = Level::load(&level_path, materials)
        .map_err(|e| ReplayError::whole(&file, format!("its level does not load:\n{e}")))?;
    let mut problems = Vec::new();
    let h = &replay.header;
    if level.content_hash != h.level_hash {
        problems.push(format!(
            "the level {} changed since recording (content hash {:016x}, recorded {:016x})",
            level_path.display(),
            level.content_hash,
            h.level_hash
        ));
    }
    // The level's own materials: a change to one it cannot contain does not matter.
    let materials = crate::game::level_materials(&level, materials);
    if materials_hash(&materials) != h.materials_hash {
        problems.push(format!(
            "the level's materials changed since recording (hash {:016x}, recorded {:016x})",
            materials_hash(&materials),
            h.materials_hash
        ));
    }
    let config = crate::game::pick_settings(&level, &materials).config();
    if settings_hash(&config) != h.settings_hash || config.substeps != h.substeps || h.tick_hz != TICK_HZ {
        problems.push(format!(
            "the simulation settings changed since recording ({} substeps at {TICK_HZ} Hz, recorded {} at {} Hz, settings hash {:016x}, recorded {:016x})",
            config.substeps,
            h.substeps,
            h.tick_hz,
            settings_hash(&config),
            h.settings_hash
        ));
    }
    if !problems.is_empty() && !force {
        return Err(ReplayError::whole(
            &file,
            format!("{}; --force plays it anyway, without verifying", problems.join("; ")),
        ));
    }
    Ok(Loaded { replay, level, materials, file, forced: problems })
}

/// The level a replay names: as given (relative to the working directory), else beside the
/// replay, else up from it (a corpus under `tests/replays/` names `levels/…` from the root).
fn find_level(replay: &Path, named: &str) -> Option<PathBuf> {
    let named = Path::new(named);
    if named.is_file() {
        return Some(named.to_path_buf());
    }
    replay.ancestors().skip(1).map(|dir| dir.join(named)).find(|p| p.is_file())
}
