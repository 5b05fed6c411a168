//! The level being edited with its undo and redo history. Each change keeps the whole layout
//! it replaced (a level is a few kilobytes), so undo restores it exactly, bit for bit.

use super::command::{self, Command, EditError, Target};
use crate::level::LevelFile;

pub struct Editor {
    level: LevelFile,
    undo: Vec<LevelFile>,
    redo: Vec<LevelFile>,
    /// The layout as loaded: anything else is unsaved work.
    saved: LevelFile,
    /// The target the last change amended (a property dragged): its next amendment joins
    /// the same undo step.
    amending: Option<Target>,
}

impl Editor {
    pub fn new(level: LevelFile) -> Editor {
        Editor { saved: level.clone(), level, undo: Vec::new(), redo: Vec::new(), amending: None }
    }

    pub fn level(&self) -> &LevelFile {
        &self.level
    }

    /// Runs one command; on an error the level is as it was.
    pub fn run(&mut self, cmd: &Command) -> Result<(), EditError> {
        self.amending = None;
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

    /// Runs `cmd` on `target` as part of one continuing change (a value being dragged): the
    /// first amendment is an undo step of its own, the ones after it join that step.
    pub fn amend(&mut self, target: Target, cmd: &Command) -> Result<(), EditError> {
        if self.amending != Some(target) {
            self.run(cmd)?;
            self.amending = Some(target);
            return Ok(());
        }
        let mut next = self.level.clone();
        command::apply(&mut next, cmd)?;
        self.level = next;
        Ok(())
    }

    /// The continuing change is over: the next amendment starts a new undo step.
    pub fn end_amend(&mut self) {
        self.amending = None;
    }

    /// Undoes (`back`) or redoes the last change.
    fn step(&mut self, back: bool) -> Result<(), EditError> {
        self.amending = None;
        let (from, to) =
            if back { (&mut self.undo, &mut self.redo) } else { (&mut self.redo, &mut self.undo) };
        let Some(level) = from.pop() else {
            return Err(format!("nothing to {}", if back { "undo" } else { "redo" }));
        };
        to.push(std::mem::replace(&mut self.level, level));
        Ok(())
    }

    /// The level as it stands is what is on disk now.
    pub fn mark_saved(&mut self) {
        self.saved = self.level.clone();
    }

    /// Whether the level differs from the one loaded or last saved.
    pub fn is_dirty(&self) -> bool {
        self.level != self.saved
    }
}
