//! The player's data folder (progress, settings, saved replays) and how files in it are read
//! and written: every save is a temp file and a rename, so a crash never leaves half a file;
//! a damaged file is reported in one line and replaced by defaults.

use std::io;
use std::path::{Path, PathBuf};

use serde::Serialize;
use serde::de::DeserializeOwned;

/// Overrides the platform's data folder (tests, portable installs).
pub const DATA_DIR_ENV: &str = "MAGMAFLOW_DATA_DIR";

/// Files this large are not the game's: reported as damaged, never read into memory.
const MAX_FILE_BYTES: u64 = 1 << 20;

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DataDir {
    root: PathBuf,
}

impl DataDir {
    /// `$MAGMAFLOW_DATA_DIR`, else the platform's convention (`~/.local/share/magmaflow` on
    /// Linux); `None` where the platform has no home folder.
    pub fn locate() -> Option<DataDir> {
        if let Some(dir) = std::env::var_os(DATA_DIR_ENV).filter(|d| !d.is_empty()) {
            return Some(DataDir::at(PathBuf::from(dir)));
        }
        directories::ProjectDirs::from("", "", "magmaflow").map(|p| DataDir::at(p.data_dir().to_path_buf()))
    }

    pub fn at(root: PathBuf) -> DataDir {
        DataDir { root }
    }

    pub fn root(&self) -> &Path {
        &self.root
    }

    pub fn progress(&self) -> PathBuf {
        self.root.join("progress.ron")
    }

    pub fn settings(&self) -> PathBuf {
        self.root.join("settings.ron")
    }

    pub fn replays(&self) -> PathBuf {
        self.root.join("replays")
    }
}

/// Saves `value` as RON.
pub fn save<T: Serialize>(path: &Path, value: &T) -> io::Result<()> {
    let text = ron::ser::to_string_pretty(value, ron::ser::PrettyConfig::default())
        .map_err(|e| io::Error::other(e.to_string()))?;
    crate::files::write_atomically(path, text.as_bytes())
}

/// Reads a RON file that `check` accepts. A missing file is the default, silently; an
/// unreadable, damaged or rejected one is the default and a one-line warning
/// (`file:line:col: reason; using defaults`), and is moved aside to `FILE.damaged` so the next
/// save does not lose what the player may want back.
pub fn load_or_default<T, F>(path: &Path, check: F) -> (T, Option<String>)
where
    T: DeserializeOwned + Default,
    F: Fn(&T) -> Result<(), String>,
{
    let (value, warning) = read_checked(path, check);
    let Some(warning) = warning else { return (value, None) };
    let mut aside = path.as_os_str().to_owned();
    aside.push(".damaged");
    let aside = PathBuf::from(aside);
    let kept = match std::fs::rename(path, &aside) {
        Ok(()) => format!(" (kept as {})", aside.display()),
        Err(_) => String::new(),
    };
    (value, Some(format!("{warning}{kept}")))
}

fn read_checked<T, F>(path: &Path, check: F) -> (T, Option<String>)
where
    T: DeserializeOwned + Default,
    F: Fn(&T) -> Result<(), String>,
{
    let warn = |reason: String| (T::default(), Some(format!("{}: {reason}; using defaults", path.display())));
    match std::fs::metadata(path) {
        Err(e) if e.kind() == io::ErrorKind::NotFound => return (T::default(), None),
        Err(e) => return warn(format!("cannot read: {e}")),
        Ok(m) if m.len() > MAX_FILE_BYTES => {
            return warn(format!("{} bytes is not a settings file", m.len()));
        }
        Ok(_) => {}
    }
    let text = match std::fs::read_to_string(path) {
        Ok(text) => text,
        Err(e) => return warn(format!("cannot read: {e}")),
    };
    let value: T = match ron::Options::default().from_str(&text) {
        Ok(v) => v,
        Err(e) => {
            let (line, col) = (e.span.start.line.max(1), e.span.start.col.max(1));
            return (
                T::default(),
                Some(format!("{}:{line}:{col}: {}; using defaults", path.display(), e.code)),
            );
        }
    };
    match check(&value) {
        Ok(()) => (value, None),
        Err(reason) => warn(reason),
    }
}
