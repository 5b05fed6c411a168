//! Playing a replay at a chosen pace, as the window does: pause, single steps, ×0.25 to ×8, and
//! seeking to any frame. Seeking back restores the nearest in-memory snapshot (one every ten
//! seconds of play, taken as the frames are first played) and runs forward from it, so a seek
//! lands on exactly the state straight play reaches.

use std::collections::BTreeMap;

use crate::game::{Game, GameState, TICK_HZ};
use crate::input::InputFrame;

/// The playback speeds, slowest first.
pub const SPEEDS: [f32; 6] = [0.25, 0.5, 1.0, 2.0, 4.0, 8.0];
/// Frames between the snapshots a seek starts from.
pub const SNAPSHOT_FRAMES: u64 = 600;
/// Snapshots kept for seeking at most; past it every second one is dropped, so a long replay
/// seeks from fewer, farther apart.
const MAX_SNAPSHOTS: usize = 64;
/// Frames one `advance` runs at most (after a stall the replay slows instead of freezing).
const MAX_FRAMES_PER_ADVANCE: u32 = 40;

pub struct Player {
    inputs: Vec<InputFrame>,
    frame: u64,
    snapshots: BTreeMap<u64, GameState>,
    paused: bool,
    speed: usize,
    /// Frames owed by real time at the current speed.
    owed: f32,
}

impl Player {
    /// A player of `inputs` on `game`, which is at frame 0.
    pub fn new(inputs: Vec<InputFrame>, game: &mut Game) -> Player {
        let snapshots = BTreeMap::from([(0, game.state())]);
        Player { inputs, frame: 0, snapshots, paused: false, speed: 2, owed: 0.0 }
    }

    pub fn frame(&self) -> u64 {
        self.frame
    }

    pub fn len(&self) -> u64 {
        self.inputs.len() as u64
    }

    pub fn is_empty(&self) -> bool {
        self.inputs.is_empty()
    }

    pub fn paused(&self) -> bool {
        self.paused
    }

    pub fn speed(&self) -> f32 {
        SPEEDS[self.speed]
    }

    pub fn toggle_pause(&mut self) {
        self.paused = !self.paused;
        self.owed = 0.0;
    }

    pub fn faster(&mut self) {
        self.speed = (self.speed + 1).min(SPEEDS.len() - 1);
    }

    pub fn slower(&mut self) {
        self.speed = self.speed.saturating_sub(1);
    }

    /// Plays the next frame; false at the end.
    pub fn step(&mut self, game: &mut Game) -> bool {
        let Some(input) = self.inputs.get(self.frame as usize) else { return false };
        game.step(*input);
        self.frame += 1;
        if self.frame.is_multiple_of(SNAPSHOT_FRAMES) && !self.snapshots.contains_key(&self.frame) {
            self.snapshots.insert(self.frame, game.state());
            if self.snapshots.len() > MAX_SNAPSHOTS {
                let keep: Vec<u64> = self.snapshots.keys().copied().step_by(2).collect();
                self.snapshots.retain(|f, _| keep.contains(f));
            }
        }
        true
    }

    /// Runs the frames `seconds` of real time owe at the current speed (none while paused or
    /// at the end); returns how many ran.
    pub fn advance(&mut self, game: &mut Game, seconds: f32) -> u32 {
        if self.paused || self.frame >= self.len() {
            return 0;
        }
        self.owed = (self.owed + seconds * TICK_HZ as f32 * self.speed()).min(MAX_FRAMES_PER_ADVANCE as f32);
        let mut ran = 0;
        while self.owed >= 1.0 && self.step(game) {
            self.owed -= 1.0;
            ran += 1;
        }
        ran
    }

    /// The fraction of a frame owed (for interpolating the picture).
    pub fn alpha(&self) -> f32 {
        if self.paused { 1.0 } else { self.owed.fract() }
    }

    /// Puts `game` at frame `target` (clamped to the replay): from the nearest snapshot at or
    /// before it when that is ahead of the current frame or the target is behind it.
    pub fn seek(&mut self, game: &mut Game, target: u64) -> Result<(), String> {
        let target = target.min(self.len());
        let (&at, state) = self.snapshots.range(..=target).next_back().ok_or("no snapshot to seek from")?;
        if target < self.frame || at > self.frame {
            game.restore(state)?;
            self.frame = at;
        }
        while self.frame < target && self.step(game) {}
        self.owed = 0.0;
        Ok(())
    }

    /// `frame 1234 / 3600 (0:20.6) ×2 paused`, for the window's status line.
    pub fn status(&self) -> String {
        let t = self.frame as f32 / TICK_HZ as f32;
        let clock = format!("{}:{:04.1}", (t / 60.0) as u32, t % 60.0);
        let state = if self.frame >= self.len() {
            " end"
        } else if self.paused {
            " paused"
        } else {
            ""
        };
        format!("frame {} / {} ({clock}) x{}{state}", self.frame, self.len(), self.speed())
    }
}
