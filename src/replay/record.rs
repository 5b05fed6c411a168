//! Recording: the header of the game being played, then a run line whenever the input changes,
//! into `FILE.part`; a checkpoint hash every 60 frames (each one flushed, so a crash or Ctrl-C
//! leaves a readable replay of all but the last second in `FILE.part`); `finish` writes the end
//! and renames `FILE.part` to `FILE`.

use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

use super::format::{CHECKPOINT_FRAMES, Header, checkpoint_line, header_text, run_line};
use crate::game::Game;
use crate::input::InputFrame;
use crate::level::Level;
use crate::sim::{MaterialTable, SimConfig};

pub struct Recorder {
    out: BufWriter<File>,
    part: PathBuf,
    path: PathBuf,
    /// The input of the run being recorded.
    last: Option<InputFrame>,
    frames: u64,
}

/// The header of a recording of `game` on `level` with `materials` (the table the level was
/// validated against; the header hashes the level's own cut of it, which is what it runs).
pub fn header_for(level: &Level, materials: &MaterialTable, config: &SimConfig) -> Header {
    Header {
        game_version: env!("CARGO_PKG_VERSION").to_string(),
        level_name: level.file.name.clone(),
        level_file: level.source.clone(),
        level_hash: level.content_hash,
        materials_hash: materials_hash(&crate::game::level_materials(level, materials)),
        tick_hz: crate::game::TICK_HZ,
        substeps: config.substeps,
        settings_hash: settings_hash(config),
    }
}

/// xxh3 of every field of the material table (its `Debug` text prints each float exactly).
pub fn materials_hash(materials: &MaterialTable) -> u64 {
    xxhash_rust::xxh3::xxh3_64(format!("{materials:?}").as_bytes())
}

/// xxh3 of every setting that changes results (everything but the thread policy, which never
/// does).
pub fn settings_hash(config: &SimConfig) -> u64 {
    let mut c = config.clone();
    c.parallelism = crate::sim::Parallelism::Serial;
    xxhash_rust::xxh3::xxh3_64(format!("{c:?}").as_bytes())
}

impl Recorder {
    /// Starts a recording to `path` (written to `path.part` until `finish`).
    pub fn create(path: &Path, header: &Header) -> io::Result<Recorder> {
        let mut part = path.as_os_str().to_owned();
        part.push(".part");
        let part = PathBuf::from(part);
        let mut out = BufWriter::new(File::create(&part)?);
        out.write_all(header_text(header).as_bytes())?;
        out.flush()?;
        Ok(Recorder { out, part, path: path.to_path_buf(), last: None, frames: 0 })
    }

    /// Where the recording is written until it is finished.
    pub fn part_path(&self) -> &Path {
        &self.part
    }

    /// Records `frame`, just given to `game.step`: a run line when it differs from the last,
    /// and every 60 frames the state hash, flushed.
    pub fn record(&mut self, frame: InputFrame, game: &mut Game) -> io::Result<()> {
        if self.last != Some(frame) {
            self.out.write_all(run_line(&frame, self.frames).as_bytes())?;
            self.last = Some(frame);
        }
        self.frames += 1;
        if self.frames.is_multiple_of(CHECKPOINT_FRAMES) {
            self.out.write_all(checkpoint_line(game.state_hash()).as_bytes())?;
            self.out.flush()?;
        }
        Ok(())
    }

    /// Writes the end (frames, final hash and the level's result), syncs and renames the file
    /// into place.
    pub fn finish(mut self, game: &mut Game) -> io::Result<PathBuf> {
        writeln!(self.out, "end {} {:016x}", self.frames, game.state_hash())?;
        if let Some(r) = game.view().result {
            self.out.write_all(super::format::result_line(&r).as_bytes())?;
        }
        self.out.flush()?;
        self.out.get_ref().sync_all()?;
        std::fs::rename(&self.part, &self.path)?;
        Ok(self.path)
    }
}
