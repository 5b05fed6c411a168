//! `magmaflow bench game`: each shipped level stepped headless for 1,200 ticks by a pilot that
//! circles and fires, at each thread count: ms per tick (median and 95th percentile), split
//! into the particle step, the field updates (walls broken, melted or opened) and the game's
//! other systems (interactor writeback, rules, missiles).

use std::path::PathBuf;
use std::time::Instant;

use serde::Serialize;

use magmaflow::game::Game;
use magmaflow::level::Level;
use magmaflow::sim::MaterialTable;

use super::bench_replay::pilot;

const TICKS: u64 = 1_200;

#[derive(Serialize)]
pub struct GameBenchRow {
    pub level: String,
    pub threads: usize,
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
}

pub fn run(
    levels: &[PathBuf],
    table: &MaterialTable,
    threads: &[usize],
) -> Result<Vec<GameBenchRow>, String> {
    let mut rows = Vec::new();
    for path in levels {
        let level = Level::load(path, table).map_err(|e| e.to_string())?;
        for &t in threads {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(t).build().map_err(|e| e.to_string())?;
            rows.push(pool.install(|| measure(&level, table, t)));
        }
    }
    Ok(rows)
}

fn measure(level: &Level, table: &MaterialTable, threads: usize) -> GameBenchRow {
    let mut game = Game::new(level, table.clone());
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
    GameBenchRow {
        level: level.file.name.clone(),
        threads,
        tick_ms_median: quantile(&ticks, 0.5),
        tick_ms_p95: quantile(&ticks, 0.95),
        step_ms_median: quantile(&steps, 0.5),
        field_ms_median: quantile(&fields, 0.5),
        field_ms_mean: fields.iter().sum::<f64>() / fields.len().max(1) as f64,
        field_percent: share(&fields),
        systems_ms_median: quantile(&systems, 0.5),
        systems_percent: share(&systems),
        particles_at_end: game.particles().len(),
    }
}

fn quantile(xs: &[f64], q: f64) -> f64 {
    let mut v = xs.to_vec();
    v.sort_by(f64::total_cmp);
    v.get(((v.len() as f64 - 1.0) * q).round() as usize).copied().unwrap_or(0.0)
}

pub fn markdown(rows: &[GameBenchRow]) -> String {
    let mut s = String::from(
        "| level | threads | tick ms (median) | tick ms (p95) | particle step ms | field ms (mean) | field % | other systems ms | other systems % | particles |\n|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        s += &format!(
            "| {} | {} | {:.2} | {:.2} | {:.2} | {:.3} | {:.1} | {:.3} | {:.1} | {} |\n",
            r.level,
            r.threads,
            r.tick_ms_median,
            r.tick_ms_p95,
            r.step_ms_median,
            r.field_ms_mean,
            r.field_percent,
            r.systems_ms_median,
            r.systems_percent,
            r.particles_at_end
        );
    }
    s
}
