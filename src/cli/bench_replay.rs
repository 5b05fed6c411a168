//! `magmaflow bench replay`: each shipped level recorded for 1,200 frames (a pilot that circles
//! and fires, and one that does nothing), then replayed headless with `--verify`: ticks per
//! second at each thread count, and the replay's size per minute of play.

use std::path::{Path, PathBuf};
use std::time::Instant;

use serde::Serialize;

use magmaflow::game::{Game, TICK_HZ};
use magmaflow::input::{InputFrame, button};
use magmaflow::level::Level;
use magmaflow::replay::{Recorder, VerifyOpts, header_for, read_replay, verify};
use magmaflow::sim::MaterialTable;

const FRAMES: u64 = 1_200;

#[derive(Serialize)]
pub struct ReplayBenchRow {
    pub level: String,
    pub particles: usize,
    pub threads: usize,
    pub ticks_per_second: f64,
    pub real_time_factor: f64,
    /// Bytes per minute of the circling, firing pilot's replay.
    pub active_bytes_per_minute: f64,
    /// Bytes per minute of a replay of no input at all.
    pub quiet_bytes_per_minute: f64,
}

/// The circling pilot: the stick sweeps round, fire pulses every half second.
pub fn pilot(frame: u64) -> InputFrame {
    let t = frame as f32 / 45.0;
    InputFrame {
        move_x: (libm::cosf(t) * 127.0) as i8,
        move_y: (libm::sinf(t) * 127.0) as i8,
        aim_x: (libm::cosf(t * 0.5) * 127.0) as i8,
        aim_y: 0,
        buttons: if (frame / 30).is_multiple_of(2) { button::FIRE } else { 0 },
    }
}

pub fn run(
    levels: &[PathBuf],
    table: &MaterialTable,
    threads: &[usize],
) -> Result<Vec<ReplayBenchRow>, String> {
    let dir = std::env::temp_dir().join(format!("magmaflow-bench-replay-{}", std::process::id()));
    std::fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
    let mut rows = Vec::new();
    for path in levels {
        let level = Level::load(path, table).map_err(|e| e.to_string())?;
        let active = record(&level, table, &dir.join("active.replay"), pilot)?;
        let quiet = record(&level, table, &dir.join("quiet.replay"), |_| InputFrame::NEUTRAL)?;
        let per_minute = |bytes: u64| bytes as f64 / (FRAMES as f64 / TICK_HZ as f64 / 60.0);
        for &t in threads {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(t).build().map_err(|e| e.to_string())?;
            let (seconds, particles) = pool.install(|| replay(&level, table, &dir.join("active.replay")))?;
            let tps = FRAMES as f64 / seconds;
            rows.push(ReplayBenchRow {
                level: level.file.name.clone(),
                particles,
                threads: t,
                ticks_per_second: tps,
                real_time_factor: tps / TICK_HZ as f64,
                active_bytes_per_minute: per_minute(active),
                quiet_bytes_per_minute: per_minute(quiet),
            });
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    Ok(rows)
}

/// Records `FRAMES` frames of `input` on `level` to `path`; returns the file's size.
fn record(
    level: &Level,
    table: &MaterialTable,
    path: &Path,
    input: impl Fn(u64) -> InputFrame,
) -> Result<u64, String> {
    let mut game = Game::new(level, table.clone());
    let mut rec = Recorder::create(path, &header_for(level, table, game.particles().config()))
        .map_err(|e| e.to_string())?;
    for f in 0..FRAMES {
        game.step(input(f));
        rec.record(input(f), &mut game).map_err(|e| e.to_string())?;
    }
    rec.finish(&mut game).map_err(|e| e.to_string())?;
    std::fs::metadata(path).map(|m| m.len()).map_err(|e| e.to_string())
}

/// Replays and verifies `path`; returns the seconds it took and the particles at the end.
fn replay(level: &Level, table: &MaterialTable, path: &Path) -> Result<(f64, usize), String> {
    let replay = read_replay(path).map_err(|e| e.to_string())?;
    let mut game = Game::new(level, table.clone());
    let started = Instant::now();
    let opts = VerifyOpts { until: None, synctest: None, after_frame: &mut |_, _| {}, result: replay.result };
    let verdict = verify(&mut game, &replay.inputs(), 0, &replay.checkpoints, replay.end, opts);
    let seconds = started.elapsed().as_secs_f64();
    if !verdict.ok() {
        return Err(format!("{}: the replay did not verify", level.source));
    }
    Ok((seconds, game.particles().len()))
}

pub fn markdown(rows: &[ReplayBenchRow]) -> String {
    let mut s = String::from(
        "| level | particles | threads | ticks/s | x real time | replay bytes/min (active) | (quiet) |\n|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        s += &format!(
            "| {} | {} | {} | {:.0} | {:.1} | {:.0} | {:.0} |\n",
            r.level,
            r.particles,
            r.threads,
            r.ticks_per_second,
            r.real_time_factor,
            r.active_bytes_per_minute,
            r.quiet_bytes_per_minute
        );
    }
    s
}
