//! Level errors: `file:line:col: field.path: reason`, the form editors and terminals link to.

use std::fmt;

use super::locate::{Locations, TextPos};

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LevelError {
    pub file: String,
    pub line: usize,
    pub col: usize,
    /// serde-style path of the offending value (`walls[2].points[0]`); empty for the whole file.
    pub path: String,
    pub reason: String,
}

impl fmt::Display for LevelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let path = if self.path.is_empty() { "(file)" } else { &self.path };
        write!(f, "{}:{}:{}: {}: {}", self.file, self.line, self.col, path, self.reason)
    }
}

/// Every problem found in one file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LevelErrors(pub Vec<LevelError>);

impl fmt::Display for LevelErrors {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, e) in self.0.iter().enumerate() {
            if i > 0 {
                writeln!(f)?;
            }
            write!(f, "{e}")?;
        }
        Ok(())
    }
}

impl std::error::Error for LevelErrors {}

impl LevelErrors {
    /// The one problem of a file that cannot be read, placed at its start.
    pub fn unreadable(file: &str, e: &std::io::Error) -> LevelErrors {
        let reason = format!("cannot read: {e}");
        LevelErrors::whole(file, reason)
    }

    /// A file over `MAX_LEVEL_BYTES`, refused before it is read.
    pub fn too_large(file: &str, bytes: u64) -> LevelErrors {
        LevelErrors::whole(
            file,
            format!("{bytes} bytes, larger than the {} a level may be", super::MAX_LEVEL_BYTES),
        )
    }

    fn whole(file: &str, reason: String) -> LevelErrors {
        LevelErrors(vec![LevelError { file: file.to_string(), line: 1, col: 1, path: String::new(), reason }])
    }
}

/// Collects problems for one file, placing each by its field path.
pub struct Problems<'a> {
    file: &'a str,
    locations: &'a Locations,
    found: Vec<LevelError>,
}

impl<'a> Problems<'a> {
    pub fn new(file: &'a str, locations: &'a Locations) -> Self {
        Problems { file, locations, found: Vec::new() }
    }

    pub fn push(&mut self, path: &str, reason: String) {
        let TextPos { line, col } = self.locations.position(path);
        self.found.push(LevelError {
            file: self.file.to_string(),
            line,
            col,
            path: path.to_string(),
            reason,
        });
    }

    /// A problem that has a position but no path yet (ron's own parse errors).
    pub fn push_at(&mut self, pos: TextPos, reason: String) {
        let path = self.locations.path_at(pos).to_string();
        self.found.push(LevelError {
            file: self.file.to_string(),
            line: pos.line,
            col: pos.col,
            path,
            reason,
        });
    }

    pub fn is_empty(&self) -> bool {
        self.found.is_empty()
    }

    /// Ends collection after a problem that stops further checks.
    pub fn fail(self) -> LevelErrors {
        debug_assert!(!self.found.is_empty(), "fail() without a problem");
        LevelErrors(self.found)
    }

    pub fn into_result(self) -> Result<(), LevelErrors> {
        if self.found.is_empty() { Ok(()) } else { Err(LevelErrors(self.found)) }
    }
}
