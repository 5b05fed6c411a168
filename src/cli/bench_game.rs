//! `magmaflow bench game`: each shipped level stepped headless for 1,200 ticks by a pilot that
//! circles and fires, at each thread count: ms per tick (median and 95th percentile), split
//! into the particle step, the field updates (walls broken, melted or opened) and the game's
//! other systems (interactor writeback, rules, missiles). Then each level's busiest stretch:
//! the longest corpus replay of it (`tests/replays/`) is played to find the tick with the most
//! particles awake, and the 120 ticks around it are timed.

use std::path::{Path, PathBuf};
use std::time::Instant;

use serde::Serialize;

use magmaflow::game::{Game, Settings, level_materials, pick_settings};
use magmaflow::input::InputFrame;
use magmaflow::level::Level;
use magmaflow::replay::read_replay;
use magmaflow::sim::MaterialTable;

use super::bench_replay::pilot;

const TICKS: u64 = 1_200;
/// Ticks timed around the busiest one.
const STRETCH: usize = 120;
/// Where the corpus replays are.
const CORPUS: &str = "tests/replays";

#[derive(Serialize)]
pub struct GameBenchRow {
    pub level: String,
    pub threads: usize,
    /// The substeps picked for the level, and the fixed default's.
    pub substeps: u32,
    pub default_substeps: u32,
    /// Ms per tick (median) at the default, and the share of it the pick saves, %; timed only
    /// where the pick differs from the default (else the same run).
    pub default_tick_ms_median: f64,
    pub saved_percent: f64,
    pub tick_ms_median: f64,
    pub tick_ms_p95: f64,
    pub step_ms_median: f64,
    /// The field updates per tick: median, mean and share of the summed tick time, %.
    pub field_ms_median: f64,
    pub field_ms_mean: f64,
    pub field_percent: f64,
    /// Everything but the particle step and the field updates, per tick.
    pub systems_ms_median: f64,
    /// The systems' share of the summed tick time, %.
    pub systems_percent: f64,
    pub particles_at_end: usize,
    /// The busiest stretch of the level's longest corpus replay, if it has one.
    pub busiest: Option<Busiest>,
}

#[derive(Clone, Serialize)]
pub struct Busiest {
    pub replay: String,
    /// The tick with the most particles awake, and how many.
    pub tick: usize,
    pub awake: usize,
    /// Ms per tick over the stretch around it.
    pub tick_ms_median: f64,
    pub tick_ms_p95: f64,
}

pub fn run(
    levels: &[PathBuf],
    table: &MaterialTable,
    threads: &[usize],
) -> Result<Vec<GameBenchRow>, String> {
    let mut rows = Vec::new();
    for path in levels {
        let level = Level::load(path, table).map_err(|e| e.to_string())?;
        let replay = longest_replay(&level)?;
        for &t in threads {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(t).build().map_err(|e| e.to_string())?;
            let mut row = pool.install(|| measure(&level, table, t));
            if row.substeps != row.default_substeps {
                let default = pool.install(|| measure_at(&level, table, t, true));
                row.default_tick_ms_median = default.tick_ms_median;
                row.saved_percent = 100.0 * (1.0 - row.tick_ms_median / default.tick_ms_median.max(1e-9));
            }
            row.busiest =
                replay.as_ref().map(|(name, inputs)| pool.install(|| busiest(&level, table, name, inputs)));
            rows.push(row);
        }
    }
    Ok(rows)
}

fn measure(level: &Level, table: &MaterialTable, threads: usize) -> GameBenchRow {
    measure_at(level, table, threads, false)
}

/// The pilot's ticks on `level` at its picked settings, or at the fixed default.
fn measure_at(level: &Level, table: &MaterialTable, threads: usize, default: bool) -> GameBenchRow {
    let cut = level_materials(level, table);
    let (picked, fixed) = (pick_settings(level, &cut), Settings::default_for(level, &cut));
    let settings = if default { fixed.clone() } else { picked.clone() };
    let mut game = Game::with_settings(level, table.clone(), settings);
    let (mut ticks, mut steps, mut fields) = (Vec::new(), Vec::new(), Vec::new());
    for f in 0..TICKS {
        let start = Instant::now();
        game.step(pilot(f));
        ticks.push(start.elapsed().as_secs_f64() * 1e3);
        let sim = game.particles();
        steps.push(sim.stage_times().total().as_secs_f64() * 1e3);
        fields.push(sim.field_update_time().as_secs_f64() * 1e3);
    }
    let systems: Vec<f64> =
        ticks.iter().zip(&steps).zip(&fields).map(|((t, s), f)| (t - s - f).max(0.0)).collect();
    let total = ticks.iter().sum::<f64>().max(1e-9);
    let share = |xs: &[f64]| 100.0 * xs.iter().sum::<f64>() / total;
    let tick_ms_median = quantile(&ticks, 0.5);
    GameBenchRow {
        level: level.file.name.clone(),
        threads,
        substeps: picked.substeps,
        default_substeps: fixed.substeps,
        default_tick_ms_median: tick_ms_median,
        saved_percent: 0.0,
        tick_ms_median,
        tick_ms_p95: quantile(&ticks, 0.95),
        step_ms_median: quantile(&steps, 0.5),
        field_ms_median: quantile(&fields, 0.5),
        field_ms_mean: fields.iter().sum::<f64>() / fields.len().max(1) as f64,
        field_percent: share(&fields),
        systems_ms_median: quantile(&systems, 0.5),
        systems_percent: share(&systems),
        particles_at_end: game.particles().len(),
        busiest: None,
    }
}

/// The longest corpus replay recorded on `level`: its name and inputs.
fn longest_replay(level: &Level) -> Result<Option<(String, Vec<InputFrame>)>, String> {
    let Ok(dir) = std::fs::read_dir(CORPUS) else { return Ok(None) };
    let mut best: Option<(String, Vec<InputFrame>)> = None;
    let mut paths: Vec<PathBuf> = dir.filter_map(|e| Some(e.ok()?.path())).collect();
    paths.sort();
    for path in paths.iter().filter(|p| p.extension().is_some_and(|x| x == "replay")) {
        let replay = read_replay(path).map_err(|e| e.to_string())?;
        if Path::new(&replay.header.level_file) != Path::new(&level.source) {
            continue;
        }
        let inputs = replay.inputs();
        if best.as_ref().is_none_or(|(_, b)| inputs.len() > b.len()) {
            best = Some((path.display().to_string(), inputs));
        }
    }
    Ok(best)
}

/// Plays `inputs` once to find the tick with the most particles awake, then again timing the
/// ticks around it.
fn busiest(level: &Level, table: &MaterialTable, replay: &str, inputs: &[InputFrame]) -> Busiest {
    let mut game = Game::new(level, table.clone());
    let mut awake = Vec::with_capacity(inputs.len());
    for &input in inputs {
        game.step(input);
        awake.push(game.particles().len() - game.particles().sleepers());
    }
    let (tick, most) =
        awake.iter().enumerate().max_by_key(|(i, a)| (**a, usize::MAX - i)).map_or((0, 0), |(i, a)| (i, *a));
    let from = (tick + 1).saturating_sub(STRETCH / 2).min(inputs.len().saturating_sub(STRETCH));
    let mut game = Game::new(level, table.clone());
    let mut times = Vec::with_capacity(STRETCH);
    for (f, &input) in inputs.iter().enumerate().take(from + STRETCH) {
        let start = Instant::now();
        game.step(input);
        if f >= from {
            times.push(start.elapsed().as_secs_f64() * 1e3);
        }
    }
    Busiest {
        replay: replay.to_string(),
        tick: tick + 1,
        awake: most,
        tick_ms_median: quantile(&times, 0.5),
        tick_ms_p95: quantile(&times, 0.95),
    }
}

fn quantile(xs: &[f64], q: f64) -> f64 {
    let mut v = xs.to_vec();
    v.sort_by(f64::total_cmp);
    v.get(((v.len() as f64 - 1.0) * q).round() as usize).copied().unwrap_or(0.0)
}

pub fn markdown(rows: &[GameBenchRow]) -> String {
    let mut s = String::from(
        "| level | threads | substeps (default) | saved vs default % | tick ms (median) | tick ms (p95) | particle step ms | field ms (mean) | field % | other systems ms | other systems % | particles | busiest tick (awake) | busiest ms (median) | busiest ms (p95) |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        s += &format!(
            "| {} | {} | {} ({}) | {:.1} | {:.2} | {:.2} | {:.2} | {:.3} | {:.1} | {:.3} | {:.1} | {} | {} |\n",
            r.level,
            r.threads,
            r.substeps,
            r.default_substeps,
            r.saved_percent,
            r.tick_ms_median,
            r.tick_ms_p95,
            r.step_ms_median,
            r.field_ms_mean,
            r.field_percent,
            r.systems_ms_median,
            r.systems_percent,
            r.particles_at_end,
            r.busiest.as_ref().map_or("- | - | -".to_string(), |b| format!(
                "{} ({}) | {:.2} | {:.2}",
                b.tick, b.awake, b.tick_ms_median, b.tick_ms_p95
            ))
        );
    }
    s
}
