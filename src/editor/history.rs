//! The level being edited with its undo and redo history. Each change keeps the whole layout
//! it replaced (a level is a few kilobytes), so undo restores it exactly, bit for bit.

use super::command::{self, Command, EditError};
use crate::level::LevelFile;

pub struct Editor {
    level: LevelFile,
    undo: Vec<LevelFile>,
    redo: Vec<LevelFile>,
    /// The layout as loaded: anything else is unsaved work.
    saved: LevelFile,
}

impl Editor {
    pub fn new(level: LevelFile) -> Editor {
        Editor { saved: level.clone(), level, undo: Vec::new(), redo: Vec::new() }
    }

    pub fn level(&self) -> &LevelFile {
        &self.level
    }

    /// Runs one command; on an error the level is as it was.
    pub fn run(&mut self, cmd: &Command) -> Result<(), EditError> {
        match cmd {
            Command::Undo => self.step(true),
            Command::Redo => self.step(false),
            _ => {
                let mut next = self.level.clone();
                command::apply(&mut next, cmd)?;
                self.undo.push(std::mem::replace(&mut self.level, next));
                self.redo.clear();
                Ok(())
            }
        }
    }

    /// Undoes (`back`) or redoes the last change.
    fn step(&mut self, back: bool) -> Result<(), EditError> {
        let (from, to) =
            if back { (&mut self.undo, &mut self.redo) } else { (&mut self.redo, &mut self.undo) };
        let Some(level) = from.pop() else {
            return Err(format!("nothing to {}", if back { "undo" } else { "redo" }));
        };
        to.push(std::mem::replace(&mut self.level, level));
        Ok(())
    }

    /// Whether the level differs from the one loaded.
    pub fn is_dirty(&self) -> bool {
        self.level != self.saved
    }
}
