//! Errors of the replay readers: one line naming the file (and line, where there is one) and
//! what is wrong, so the command line prints it and exits 2.

use std::fmt;

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ReplayError {
    pub file: String,
    /// 0 when the problem is not on one line (a hash mismatch, a missing file).
    pub line: usize,
    pub reason: String,
}

impl ReplayError {
    pub fn new(file: &str, line: usize, reason: impl Into<String>) -> ReplayError {
        ReplayError { file: file.to_string(), line, reason: reason.into() }
    }

    pub fn whole(file: &str, reason: impl Into<String>) -> ReplayError {
        ReplayError::new(file, 0, reason)
    }
}

impl fmt::Display for ReplayError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.line > 0 {
            write!(f, "{}:{}: {}", self.file, self.line, self.reason)
        } else {
            write!(f, "{}: {}", self.file, self.reason)
        }
    }
}

impl std::error::Error for ReplayError {}
