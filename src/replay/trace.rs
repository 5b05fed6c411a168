//! `--trace FILE --every N`: the `--stats-json` object as one JSON line every N frames, for
//! plots and for tests that check a history (the water front reached x by frame t).

use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::Path;

use crate::game::Game;

pub struct Trace {
    out: BufWriter<File>,
    every: u64,
    error: Option<io::Error>,
}

impl Trace {
    pub fn create(path: &Path, every: u64) -> io::Result<Trace> {
        Ok(Trace { out: BufWriter::new(File::create(path)?), every: every.max(1), error: None })
    }

    /// Writes a line when `frame` is a multiple of the interval; the first write error is kept
    /// for `finish`.
    pub fn after_frame(&mut self, frame: u64, game: &mut Game) {
        if self.error.is_some() || !frame.is_multiple_of(self.every) {
            return;
        }
        let line = serde_json::to_string(&game.stats()).map_err(io::Error::other);
        if let Err(e) = line.and_then(|l| writeln!(self.out, "{l}")) {
            self.error = Some(e);
        }
    }

    pub fn finish(mut self) -> io::Result<()> {
        match self.error.take() {
            Some(e) => Err(e),
            None => self.out.flush(),
        }
    }
}
