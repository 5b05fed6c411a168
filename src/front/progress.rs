//! The player's progress: each campaign level's bests (rescued, gems, fastest time, score) once
//! completed. Which levels are open follows from it (`Campaign::unlocked`). Saved in the data
//! folder as `progress.ron` when a level ends.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::game::{LevelResult, Outcome};

/// The best of every completed run of one level, each column on its own.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Best {
    pub rescued: u32,
    pub survivors: u32,
    pub gems: u32,
    pub gems_total: u32,
    /// Seconds.
    pub time: f32,
    pub score: u32,
}

#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Progress {
    /// By level key (the level file's name without `.ron`).
    pub levels: BTreeMap<String, Best>,
}

impl Progress {
    /// Takes a finished run into the bests; only a completed level counts. True when anything
    /// changed.
    pub fn record(&mut self, key: &str, r: &LevelResult) -> bool {
        if r.outcome != Outcome::Completed {
            return false;
        }
        let run = Best {
            rescued: r.rescued,
            survivors: r.survivors,
            gems: r.gems,
            gems_total: r.gems_total,
            time: r.time,
            score: r.score,
        };
        let Some(best) = self.levels.get_mut(key) else {
            self.levels.insert(key.to_string(), run);
            return true;
        };
        let before = *best;
        best.rescued = best.rescued.max(run.rescued);
        best.gems = best.gems.max(run.gems);
        best.time = best.time.min(run.time);
        best.score = best.score.max(run.score);
        (best.survivors, best.gems_total) = (run.survivors, run.gems_total);
        before != *best
    }

    pub fn completed(&self, key: &str) -> bool {
        self.levels.contains_key(key)
    }

    pub fn best(&self, key: &str) -> Option<&Best> {
        self.levels.get(key)
    }

    /// Gems collected over the campaign (each level's best).
    pub fn gems(&self) -> u32 {
        self.levels.values().map(|b| b.gems).sum()
    }

    /// Rejects numbers no run can have.
    pub fn check(&self) -> Result<(), String> {
        for (key, b) in &self.levels {
            if !b.time.is_finite() || b.time < 0.0 {
                return Err(format!("levels.{key}.time: {} is not a time", b.time));
            }
            if b.rescued > b.survivors || b.gems > b.gems_total {
                return Err(format!("levels.{key}: more rescued or gems than the level has"));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(outcome: Outcome, rescued: u32, gems: u32, time: f32, score: u32) -> LevelResult {
        LevelResult {
            outcome,
            survivors: 3,
            rescued,
            lost: 3 - rescued,
            ships_lost: 0,
            gems,
            gems_total: 2,
            enemies_destroyed: 0,
            score,
            time,
        }
    }

    #[test]
    fn bests_keep_each_column_and_only_completed_runs_count() {
        let mut p = Progress::default();
        assert!(!p.record("01", &run(Outcome::Failed, 3, 2, 5.0, 9000)));
        assert!(!p.completed("01"));
        assert!(p.record("01", &run(Outcome::Completed, 2, 1, 30.0, 2500)));
        assert!(p.record("01", &run(Outcome::Completed, 3, 0, 40.0, 3000)));
        assert!(!p.record("01", &run(Outcome::Completed, 1, 0, 50.0, 100)), "a worse run changes nothing");
        let b = p.best("01").unwrap();
        assert_eq!((b.rescued, b.gems, b.time, b.score), (3, 1, 30.0, 3000));
        assert_eq!(p.gems(), 1);
        assert_eq!(p.check(), Ok(()));
    }
}
