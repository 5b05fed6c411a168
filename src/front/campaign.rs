//! The campaign (`assets/campaign.ron`): the levels in the order they open, and the gems each
//! needs. Every level is loaded and validated with it, so a bad one is reported at start-up.

use std::path::{Path, PathBuf};

use serde::Deserialize;

use super::progress::Progress;
use crate::level::{Level, LevelErrors, Problems, TextPos, locate};
use crate::sim::MaterialTable;

pub const DEFAULT_CAMPAIGN: &str = "assets/campaign.ron";

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CampaignFile {
    levels: Vec<Entry>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Entry {
    file: String,
    #[serde(default)]
    gems: u32,
}

/// One level of the campaign.
pub struct Stage {
    /// The file name without `.ron`: progress is kept under it.
    pub key: String,
    pub path: PathBuf,
    pub level: Level,
    /// Gems the player must hold for it to open.
    pub gems: u32,
}

pub struct Campaign {
    pub stages: Vec<Stage>,
}

impl Campaign {
    /// Reads the campaign and every level it lists.
    pub fn load(path: &Path, materials: &MaterialTable) -> Result<Campaign, LevelErrors> {
        let source = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| LevelErrors::unreadable(&source, &e))?;
        let locations = locate(&text);
        let mut problems = Problems::new(&source, &locations);
        let file: CampaignFile = match ron::Options::default().from_str(&text) {
            Ok(f) => f,
            Err(e) => {
                let pos = TextPos { line: e.span.start.line.max(1), col: e.span.start.col.max(1) };
                problems.push_at(pos, e.code.to_string());
                return Err(problems.fail());
            }
        };
        if file.levels.is_empty() {
            problems.push("levels", "a campaign needs at least one level".into());
        }
        let dir = path.parent().unwrap_or(Path::new("."));
        let mut stages = Vec::new();
        let mut level_errors = Vec::new();
        for (i, entry) in file.levels.iter().enumerate() {
            let level_path = dir.join(&entry.file);
            if !level_path.is_file() {
                problems
                    .push(&format!("levels[{i}].file"), format!("no level file at {}", level_path.display()));
                continue;
            }
            match Level::load(&level_path, materials) {
                Ok(level) => {
                    stages.push(Stage { key: key_of(&level_path), path: level_path, level, gems: entry.gems })
                }
                Err(e) => level_errors.extend(e.0),
            }
        }
        let mut errors = problems.into_result().err().map_or_else(Vec::new, |e| e.0);
        errors.append(&mut level_errors);
        if !errors.is_empty() {
            return Err(LevelErrors(errors));
        }
        Ok(Campaign { stages })
    }

    /// Whether stage `i` is open: the first always, the others once the one before is completed
    /// and the player holds its gems.
    pub fn unlocked(&self, i: usize, progress: &Progress) -> bool {
        match i {
            0 => true,
            _ => {
                i < self.stages.len()
                    && progress.completed(&self.stages[i - 1].key)
                    && progress.gems() >= self.stages[i].gems
            }
        }
    }

    /// The stage playing the level file at `path`, if the campaign has it.
    pub fn find(&self, path: &Path) -> Option<usize> {
        let wanted = std::fs::canonicalize(path).ok()?;
        self.stages.iter().position(|s| std::fs::canonicalize(&s.path).ok().as_ref() == Some(&wanted))
    }
}

/// A level's key: its file name without the extension.
pub fn key_of(path: &Path) -> String {
    path.file_stem().map_or_else(|| path.display().to_string(), |s| s.to_string_lossy().into_owned())
}
