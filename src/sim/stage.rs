//! The stages of one particle step, after the seed's SPURS job chain (collision and repulsion,
//! force unification, Verlet update, deletion, grid), in pipeline order. One enum is shared by
//! the step, its profiler readout and (later) the ECS system sets (DESIGN.md conventions).
//! Timings use `std::time::Instant` for the readout only; they never feed back into the state.

use serde::Serialize;
use std::time::Duration;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub enum Stage {
    /// Counting sort by cell; arrays reordered every fourth tick.
    Grid,
    /// Gather over neighbour cells: repulsion, bias target, contact masks, interactor contacts.
    Contact,
    /// Pairwise heat exchange (runs only with thermal materials and a temperature spread).
    Heat,
    /// Verlet, wall response, displacement clamp, radius bias.
    Integrate,
    /// Phase changes, mixing reactions, explosions, gas lifetimes.
    React,
    /// Deletions: particles off the end into the holes; handles stay valid.
    Compact,
    /// Foam/splash events, per-tick counters.
    Events,
}

impl Stage {
    pub const ALL: [Stage; 7] = [
        Stage::Grid,
        Stage::Contact,
        Stage::Heat,
        Stage::Integrate,
        Stage::React,
        Stage::Compact,
        Stage::Events,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Stage::Grid => "grid",
            Stage::Contact => "contact",
            Stage::Heat => "heat",
            Stage::Integrate => "integrate",
            Stage::React => "react",
            Stage::Compact => "compact",
            Stage::Events => "events",
        }
    }
}

/// Wall-clock time per stage over the last tick (all substeps).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StageTimes {
    times: [Duration; 7],
}

impl StageTimes {
    pub fn get(&self, stage: Stage) -> Duration {
        self.times[stage as usize]
    }

    pub fn total(&self) -> Duration {
        self.times.iter().sum()
    }

    pub(crate) fn clear(&mut self) {
        self.times = [Duration::ZERO; 7];
    }

    pub(crate) fn add(&mut self, stage: Stage, d: Duration) {
        self.times[stage as usize] += d;
    }
}
