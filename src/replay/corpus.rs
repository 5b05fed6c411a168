//! Gameplay regression cases: `NAME.replay` with `NAME.expect.ron` beside it. The replay's
//! checkpoint hashes pin the bits; the expectations are outcome assertions on the `--stats-json`
//! object at given frames, which hold even when the hashes are re-recorded, so re-recording can
//! never hide a gameplay change.
//!
//! ```ron
//! (
//!     synctest: 2,                       // roll back 2 frames every frame (0: no sync test)
//!     checks: [
//!         (at: 600, stat: "particles.by_material.water.count", min: 6000, max: 6700),
//!         (stat: "nonfinite", max: 0),   // no `at`: at the last frame
//!         (at: 300, stat: "paused", equals: "false"),
//!     ],
//! )
//! ```

use std::path::{Path, PathBuf};
use std::time::Instant;

use serde::Deserialize;

use super::error::ReplayError;
use super::format::{CHECKPOINT_FRAMES, Replay};
use super::load::open;
use super::record::header_for;
use super::verify::{VerifyOpts, verify};
use crate::files::write_atomically;
use crate::game::Game;
use crate::sim::MaterialTable;

#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Expectations {
    #[serde(default)]
    pub synctest: u32,
    #[serde(default)]
    pub checks: Vec<Check>,
}

/// One assertion on a value of the stats object, by its dotted path (array items by index).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Check {
    /// Frames played when it is checked; none: at the last frame.
    #[serde(default)]
    pub at: Option<u64>,
    pub stat: String,
    #[serde(default)]
    pub min: Option<f64>,
    #[serde(default)]
    pub max: Option<f64>,
    /// The value's text (a string as it is, anything else as JSON).
    #[serde(default)]
    pub equals: Option<String>,
}

impl Check {
    /// `None` when it holds, else why not.
    pub fn failure(&self, stats: &serde_json::Value) -> Option<String> {
        let at = self.at.map_or("the end".to_string(), |t| format!("frame {t}"));
        let Some(v) = self.stat.split('.').try_fold(stats, |v, key| match v {
            serde_json::Value::Array(items) => key.parse::<usize>().ok().and_then(|i| items.get(i)),
            _ => v.get(key),
        }) else {
            return Some(format!("{} is absent at {at}", self.stat));
        };
        let text = v.as_str().map_or(v.to_string(), str::to_string);
        if let Some(want) = &self.equals
            && *want != text
        {
            return Some(format!("{} is {text} at {at}, expected {want}", self.stat));
        }
        if self.min.is_some() || self.max.is_some() {
            let Some(x) = v.as_f64() else {
                return Some(format!("{} is {text} at {at}, not a number", self.stat));
            };
            if self.min.is_some_and(|m| x < m) || self.max.is_some_and(|m| x > m) {
                let range = format!(
                    "{}..={}",
                    self.min.map_or("".into(), |m| m.to_string()),
                    self.max.map_or("".into(), |m| m.to_string())
                );
                return Some(format!("{} is {x} at {at}, expected {range}", self.stat));
            }
        }
        None
    }
}

pub fn read_expectations(path: &Path) -> Result<Expectations, ReplayError> {
    let file = path.display().to_string();
    let text =
        std::fs::read_to_string(path).map_err(|e| ReplayError::whole(&file, format!("cannot read: {e}")))?;
    ron_options().from_str(&text).map_err(|e| ReplayError {
        file,
        line: e.span.start.line.max(1),
        reason: format!("column {}: {}", e.span.start.col.max(1), e.code),
    })
}

/// Expectations read `min: 3` for `min: Some(3)`.
fn ron_options() -> ron::Options {
    ron::Options::default().with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
}

/// The outcome of one case.
#[derive(Clone, Debug)]
pub struct CaseResult {
    pub name: String,
    pub frames: u64,
    pub checkpoints: usize,
    pub checks: usize,
    pub failures: Vec<String>,
    pub seconds: f64,
}

impl CaseResult {
    pub fn passed(&self) -> bool {
        self.failures.is_empty()
    }

    /// One line: `ok   NAME (…)` or `FAIL NAME: why; why`.
    pub fn line(&self) -> String {
        if self.passed() {
            format!(
                "ok   {} ({} frames, {} checkpoints, {} checks, {:.1} s)",
                self.name, self.frames, self.checkpoints, self.checks, self.seconds
            )
        } else {
            format!("FAIL {}: {}", self.name, self.failures.join("; "))
        }
    }
}

/// The cases of `path`: a `.replay` file, or every `*.replay` in a folder, sorted by name.
pub fn cases(path: &Path) -> Result<Vec<PathBuf>, ReplayError> {
    if !path.is_dir() {
        return Ok(vec![path.to_path_buf()]);
    }
    let file = path.display().to_string();
    let entries =
        std::fs::read_dir(path).map_err(|e| ReplayError::whole(&file, format!("cannot list: {e}")))?;
    let mut found: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "replay"))
        .collect();
    found.sort();
    if found.is_empty() {
        return Err(ReplayError::whole(&file, "holds no .replay files"));
    }
    Ok(found)
}

fn expect_path(replay: &Path) -> PathBuf {
    replay.with_extension("expect.ron")
}

/// Verifies one case: its checkpoint hashes, its end, its sync test and its checks.
pub fn run_case(path: &Path, materials: &MaterialTable) -> CaseResult {
    let name = path.file_stem().map_or("?".into(), |s| s.to_string_lossy().into_owned());
    let started = Instant::now();
    let mut result =
        CaseResult { name, frames: 0, checkpoints: 0, checks: 0, failures: Vec::new(), seconds: 0.0 };
    match run_case_checked(path, materials, &mut result) {
        Ok(()) => {}
        Err(e) => result.failures.push(e.to_string()),
    }
    result.seconds = started.elapsed().as_secs_f64();
    result
}

fn run_case_checked(
    path: &Path,
    materials: &MaterialTable,
    result: &mut CaseResult,
) -> Result<(), ReplayError> {
    let expect = expectations_beside(path)?;
    let loaded = open(path, materials, None, false)?;
    let mut game = Game::new(&loaded.level, loaded.materials.clone());
    let inputs = loaded.replay.inputs();
    let mut failures = Vec::new();
    let mut after = checks_at(&expect.checks, &mut failures);
    let recorded = loaded.replay.result;
    let opts = VerifyOpts {
        until: None,
        synctest: Some(expect.synctest),
        after_frame: &mut after,
        result: recorded,
    };
    let verdict = verify(&mut game, &inputs, 0, &loaded.replay.checkpoints, loaded.replay.end, opts);
    drop(after);
    failures.extend(end_failures(&expect.checks, &mut game));
    for c in expect.checks.iter().filter(|c| c.at.is_some_and(|t| t == 0 || t > verdict.frames)) {
        failures.push(format!(
            "{} at frame {} was never checked ({} frames played)",
            c.stat,
            c.at.unwrap_or(0),
            verdict.frames
        ));
    }
    if let Some(m) = &verdict.mismatch {
        failures.push(format!(
            "hash at frame {} is {:016x}, recorded {:016x} (last good: frame {})",
            m.frame, m.got, m.recorded, m.last_good
        ));
    }
    if let Some(s) = &verdict.sync {
        failures.push(format!("sync test: the re-run {s}"));
    }
    if let Some((recorded, got)) = &verdict.result_mismatch {
        failures.push(format!("the result differs: recorded {recorded:?}, got {got:?}"));
    }
    *result = CaseResult {
        frames: verdict.frames,
        checkpoints: verdict.checkpoints_checked,
        checks: expect.checks.len(),
        failures,
        ..result.clone()
    };
    Ok(())
}

/// An after-frame hook that evaluates the checks due at each frame into `failures`.
fn checks_at<'a>(checks: &'a [Check], failures: &'a mut Vec<String>) -> impl FnMut(u64, &mut Game) + 'a {
    move |frame, game| {
        let due: Vec<&Check> = checks.iter().filter(|c| c.at == Some(frame)).collect();
        if !due.is_empty() {
            let stats = stats_value(game);
            failures.extend(due.iter().filter_map(|c| c.failure(&stats)));
        }
    }
}

/// The expectations beside a case's replay (none: no checks, no sync test).
fn expectations_beside(replay: &Path) -> Result<Expectations, ReplayError> {
    match expect_path(replay) {
        p if p.is_file() => read_expectations(&p),
        _ => Ok(Expectations::default()),
    }
}

/// The failures of the checks due at the last frame (those without `at`).
fn end_failures(checks: &[Check], game: &mut Game) -> Vec<String> {
    let stats = stats_value(game);
    checks.iter().filter(|c| c.at.is_none()).filter_map(|c| c.failure(&stats)).collect()
}

fn stats_value(game: &mut Game) -> serde_json::Value {
    serde_json::to_value(game.stats()).unwrap_or(serde_json::Value::Null)
}

/// Re-records a case's hashes from its inputs on this build, after checking its expectations
/// hold; the file is left alone when they do not.
pub fn rehash_case(path: &Path, materials: &MaterialTable) -> Result<String, ReplayError> {
    let file = path.display().to_string();
    let expect = expectations_beside(path)?;
    let loaded = open(path, materials, None, true)?;
    let mut game = Game::new(&loaded.level, loaded.materials.clone());
    let inputs = loaded.replay.inputs();
    let mut failures = Vec::new();
    let mut checkpoints = Vec::new();
    {
        // Played as a verification with nothing to compare, recording the hashes as it goes.
        let mut checks = checks_at(&expect.checks, &mut failures);
        let mut after = |frame: u64, game: &mut Game| {
            checks(frame, game);
            if frame.is_multiple_of(CHECKPOINT_FRAMES) {
                checkpoints.push((frame, game.state_hash()));
            }
        };
        let opts = VerifyOpts { until: None, synctest: None, after_frame: &mut after, result: None };
        verify(&mut game, &inputs, 0, &[], None, opts);
    }
    failures.extend(end_failures(&expect.checks, &mut game));
    if !failures.is_empty() {
        return Err(ReplayError::whole(
            &file,
            format!("not re-recorded, its expectations fail: {}", failures.join("; ")),
        ));
    }
    let mut header = header_for(&loaded.level, materials, game.particles().config());
    header.level_file = loaded.replay.header.level_file.clone();
    let replay = Replay {
        header,
        runs: loaded.replay.runs.clone(),
        checkpoints,
        end: Some((inputs.len() as u64, game.state_hash())),
        result: game.view().result,
    };
    let changed = replay != loaded.replay;
    write_atomically(path, replay.to_text().as_bytes())
        .map_err(|e| ReplayError::whole(&file, format!("cannot write: {e}")))?;
    Ok(format!("{file}: {}", if changed { "re-recorded" } else { "unchanged" }))
}

/// JUnit XML for CI systems.
pub fn junit(results: &[CaseResult]) -> String {
    let failed = results.iter().filter(|r| !r.passed()).count();
    let time: f64 = results.iter().map(|r| r.seconds).sum();
    let mut s = format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuite name=\"magmaflow replays\" tests=\"{}\" failures=\"{failed}\" time=\"{time:.3}\">\n",
        results.len()
    );
    for r in results {
        s +=
            &format!("  <testcase classname=\"replays\" name=\"{}\" time=\"{:.3}\"", xml(&r.name), r.seconds);
        if r.passed() {
            s += "/>\n";
        } else {
            s += &format!(">\n    <failure message=\"{}\"/>\n  </testcase>\n", xml(&r.failures.join("; ")));
        }
    }
    s + "</testsuite>\n"
}

fn xml(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn checks_read_dotted_paths_and_say_why_they_fail() {
        let stats = serde_json::json!({"particles": {"by_material": {"water": {"count": 10}}}, "ship": [3.0, 4.0], "paused": false});
        let check = |text: &str| ron_options().from_str::<Check>(text).unwrap().failure(&stats);
        assert_eq!(check("(stat: \"particles.by_material.water.count\", min: 5, max: 10)"), None);
        assert_eq!(
            check("(at: 60, stat: \"particles.by_material.water.count\", min: 11)").as_deref(),
            Some("particles.by_material.water.count is 10 at frame 60, expected 11..=")
        );
        assert_eq!(check("(stat: \"ship.1\", max: 4.0)"), None);
        assert_eq!(check("(stat: \"paused\", equals: \"false\")"), None);
        assert!(check("(stat: \"particles.by_material.rock.count\", min: 1)").unwrap().contains("absent"));
    }

    #[test]
    fn junit_names_each_case_and_escapes_the_failure() {
        let r = |name: &str, failures: Vec<String>| CaseResult {
            name: name.into(),
            frames: 1,
            checkpoints: 0,
            checks: 0,
            failures,
            seconds: 0.5,
        };
        let xml = junit(&[r("a", vec![]), r("b", vec!["x < y & \"z\"".into()])]);
        assert!(xml.contains("tests=\"2\" failures=\"1\""), "{xml}");
        assert!(xml.contains("<testcase classname=\"replays\" name=\"a\" time=\"0.500\"/>"));
        assert!(xml.contains("message=\"x &lt; y &amp; &quot;z&quot;\""));
    }
}
