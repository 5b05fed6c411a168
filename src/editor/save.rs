//! Levels saved as RON that `check-level` accepts: one canonical layout, so a saved file loaded
//! and saved again is the same bytes, checked against the level rules before it is written by
//! temp file and rename (an invalid layout is refused and nothing on disk changes).

use crate::level::{Level, LevelFile};
use crate::sim::MaterialTable;
use std::path::Path;

/// The level as the editor writes it: each list entry on a line of its own, the points of a
/// shape on its line.
pub fn to_ron(level: &LevelFile) -> String {
    let config = ron::ser::PrettyConfig::new().depth_limit(2).indentor("    ");
    let mut text = ron::ser::to_string_pretty(level, config).expect("a level file always serialises");
    text.push('\n');
    text
}

/// Validates `level` as `check-level` would and writes it to `path`; every problem otherwise,
/// as `file:line:col: field.path: reason` lines.
pub fn save(path: &Path, level: &LevelFile, materials: &MaterialTable) -> Result<(), String> {
    let text = to_ron(level);
    Level::parse(&text, &path.display().to_string(), materials).map_err(|e| e.to_string())?;
    crate::files::write_atomically(path, text.as_bytes())
        .map_err(|e| format!("{}: cannot write: {e}", path.display()))
}
