//! `--render-out DIR --every N`: a PNG of every N-th frame, through the same render graph the
//! window uses, offscreen.

use std::path::{Path, PathBuf};

use magmaflow::app::SceneBuilder;
use magmaflow::game::Game;
use magmaflow::render::{Renderer, write_png};

const SIZE: [u32; 2] = [1280, 720];

pub struct FrameWriter {
    renderer: Renderer,
    scenes: SceneBuilder,
    dir: PathBuf,
    every: u64,
    error: Option<String>,
}

impl FrameWriter {
    pub fn new(dir: &Path, every: u64) -> Result<FrameWriter, String> {
        std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
        let renderer = Renderer::new_headless(SIZE).map_err(|e| e.to_string())?;
        Ok(FrameWriter {
            renderer,
            scenes: SceneBuilder::default(),
            dir: dir.to_path_buf(),
            every: every.max(1),
            error: None,
        })
    }

    /// Renders and writes `frame_NNNNNN.png` when `frame` is a multiple of the interval.
    pub fn after_frame(&mut self, frame: u64, game: &mut Game) {
        if self.error.is_some() || !frame.is_multiple_of(self.every) {
            return;
        }
        let path = self.dir.join(format!("frame_{frame:06}.png"));
        let rgba = self.renderer.render_to_rgba(&self.scenes.build(game, 1.0));
        if let Err(e) = rgba.and_then(|rgba| write_png(&path, SIZE[0], SIZE[1], &rgba)) {
            self.error = Some(format!("{}: {e}", path.display()));
        }
    }

    /// The first error, if any.
    pub fn finish(self) -> Option<String> {
        self.error
    }
}
