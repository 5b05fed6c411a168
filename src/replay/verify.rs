//! Playing a replay headless: every checkpoint hash and the end compared with the recording, an
//! optional sync test (after GGRS's `SyncTestSession`: every frame, roll back N frames and run
//! them again; any difference is a divergence), and the divergence locator, which steps two
//! games in lockstep from the same state and names the first frame and the parts that differ.

use std::collections::VecDeque;

use crate::game::{Game, GameState, LevelResult, StateDiff};
use crate::input::InputFrame;

/// What `verify` is asked to do beside playing.
pub struct VerifyOpts<'a> {
    /// Stop after this frame (counted from the replay's start; checkpoints past it are not
    /// checked).
    pub until: Option<u64>,
    /// Roll back this many frames every frame and compare the re-run.
    pub synctest: Option<u32>,
    /// Called after each frame with the frames played (traces, frames, progress, checks).
    pub after_frame: &'a mut dyn FnMut(u64, &mut Game),
    /// The level's result the recording ended with, checked at its end.
    pub result: Option<LevelResult>,
}

/// A checkpoint whose hash differs from the recording's.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Mismatch {
    pub frame: u64,
    pub recorded: u64,
    pub got: u64,
    /// The last checkpoint that matched (or the frame playing started from).
    pub last_good: u64,
}

/// The first frame at which two runs differ, and what differs.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Located {
    pub frame: u64,
    pub diffs: Vec<StateDiff>,
}

impl std::fmt::Display for Located {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let parts: Vec<String> = self.diffs.iter().map(|d| d.to_string()).collect();
        write!(f, "first differs at frame {}: {}", self.frame, parts.join(", "))
    }
}

/// The outcome of playing a replay.
#[derive(Clone, Debug)]
pub struct Verdict {
    pub frames: u64,
    pub checkpoints_checked: usize,
    /// The first checkpoint (or the end) that differs; the replay was played to its end all
    /// the same.
    pub mismatch: Option<Mismatch>,
    /// The state the sync test's re-run disagreed with.
    pub sync: Option<Located>,
    /// The result at the end when it differs from the recorded one: (recorded, got).
    pub result_mismatch: Option<(LevelResult, Option<LevelResult>)>,
    /// The snapshot at the last good checkpoint (for the locator), frame and state.
    pub last_good_state: Option<(u64, GameState)>,
}

impl Verdict {
    pub fn ok(&self) -> bool {
        self.mismatch.is_none() && self.sync.is_none() && self.result_mismatch.is_none()
    }
}

/// Plays `inputs` on `game` (at frame `start`), checking `checkpoints` (frame, hash) and `end`.
pub fn verify(
    game: &mut Game,
    inputs: &[InputFrame],
    start: u64,
    checkpoints: &[(u64, u64)],
    end: Option<(u64, u64)>,
    opts: VerifyOpts,
) -> Verdict {
    let stop = opts.until.unwrap_or(u64::MAX).min(inputs.len() as u64);
    // A checkpoint and the end can fall on one frame: both are checked.
    let expected: Vec<(u64, u64)> =
        checkpoints.iter().copied().chain(end).filter(|(f, _)| *f > start && *f <= stop).collect();
    let mut expected = expected.into_iter().peekable();
    let mut verdict = Verdict {
        frames: start,
        checkpoints_checked: 0,
        mismatch: None,
        sync: None,
        result_mismatch: None,
        last_good_state: None,
    };
    let mut sync = opts.synctest.filter(|n| *n > 0).map(|n| SyncTest::new(n as usize, game));
    if let Some(n) = opts.synctest.filter(|&n| n > 0 && u64::from(n) > stop.saturating_sub(start)) {
        // A window longer than what is played would roll back nothing: say so as a failure.
        let part =
            format!("the sync test's {n} frames are more than the {} played", stop.saturating_sub(start));
        verdict.sync = Some(Located { frame: start, diffs: vec![StateDiff { part, differing: 0 }] });
        return verdict;
    }
    let mut last_good = (start, game.state());
    for frame in start..stop {
        let input = inputs[frame as usize];
        game.step(input);
        if let Some(s) = sync.as_mut()
            && let Some(located) = s.check(game, input, frame + 1)
        {
            verdict.sync = Some(located);
            verdict.frames = frame + 1;
            return verdict;
        }
        verdict.frames = frame + 1;
        (opts.after_frame)(frame + 1, game);
        // After the first mismatch the replay plays on (so outcome checks still see its end),
        // but checks no more hashes.
        while let Some((at, recorded)) = expected.next_if(|(f, _)| *f == frame + 1) {
            if verdict.mismatch.is_some() {
                continue;
            }
            let got = game.state_hash();
            if got != recorded {
                verdict.mismatch = Some(Mismatch { frame: at, recorded, got, last_good: last_good.0 });
                verdict.last_good_state = Some(last_good.clone());
                continue;
            }
            verdict.checkpoints_checked += 1;
            last_good = (at, game.state());
        }
    }
    let at_end = end.is_some_and(|(f, _)| f == verdict.frames);
    if let Some(recorded) = opts.result.filter(|_| at_end)
        && game.view().result != Some(recorded)
    {
        verdict.result_mismatch = Some((recorded, game.view().result));
    }
    verdict
}

/// Rolls back `n` frames after every frame and runs them again, comparing each re-run state
/// with the first run's.
struct SyncTest {
    n: usize,
    /// The first run's states after each of the last n frames, oldest first, and the one
    /// before them.
    states: VecDeque<GameState>,
    inputs: VecDeque<InputFrame>,
}

impl SyncTest {
    fn new(n: usize, game: &mut Game) -> SyncTest {
        SyncTest { n, states: VecDeque::from([game.state()]), inputs: VecDeque::new() }
    }

    /// After `frame`: `game` holds the first run's state; on return it holds the re-run's.
    fn check(&mut self, game: &mut Game, input: InputFrame, frame: u64) -> Option<Located> {
        self.states.push_back(game.state());
        self.inputs.push_back(input);
        if self.inputs.len() > self.n {
            self.states.pop_front();
            self.inputs.pop_front();
        }
        if self.inputs.len() < self.n {
            return None;
        }
        if let Err(e) = game.restore(&self.states[0]) {
            let part = format!("restore failed: {e}");
            return Some(Located {
                frame: frame - self.n as u64,
                diffs: vec![StateDiff { part, differing: 1 }],
            });
        }
        for (k, input) in self.inputs.iter().enumerate() {
            game.step(*input);
            let diffs = game.state().diff(&self.states[k + 1]);
            if !diffs.is_empty() {
                return Some(Located { frame: frame - self.n as u64 + k as u64 + 1, diffs });
            }
        }
        None
    }
}

/// Steps `a` and `b` (both at frame `start`, in the same state) through `inputs[start..end]`
/// in lockstep, each by its own stepper, and returns the first frame after which their states
/// differ. `perturb_b` runs on `b` after each frame, before the comparison (fault injection).
pub fn locate(
    a: &mut Game,
    b: &mut Game,
    inputs: &[InputFrame],
    (start, end): (u64, u64),
    step_a: &mut dyn FnMut(&mut Game, InputFrame),
    step_b: &mut dyn FnMut(&mut Game, InputFrame),
    perturb_b: &mut dyn FnMut(u64, &mut Game),
) -> Option<Located> {
    for frame in start..end.min(inputs.len() as u64) {
        step_a(a, inputs[frame as usize]);
        step_b(b, inputs[frame as usize]);
        perturb_b(frame + 1, b);
        if a.state_hash() != b.state_hash() {
            return Some(Located { frame: frame + 1, diffs: a.state().diff(&b.state()) });
        }
    }
    None
}
