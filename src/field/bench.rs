//! Benchmark of the distance-field methods: speed against error on the named maps of
//! `testmaps.rs` with a thread sweep, and the windowed update against a full recompute.
//! Reports, never asserts (DESIGN.md conventions); `examples/field_bench.rs` prints the tables.
//!
//! Times are medians of `runs` wall-clock runs in a rayon pool of the given size (the machine
//! may be shared: compare rows of one run). Errors are measured once per method and map
//! against the unclamped exact field with `compare.rs`. The GPU row times submit + poll of the
//! passes only (CPU clock; upload, read-back and assembly excluded).

use std::time::Instant;

use serde::Serialize;

use super::compare::{ErrorStats, compare, error_map};
use super::jfa_gpu::GpuJfa;
use super::meijster::Meijster;
use super::signed::{DEFAULT_MAX_DIST, SignedField, UNCLAMPED};
use super::testmaps;
use super::wallmap::{Rect, WallMap};
use super::{Method, chamfer, dead_reckoning, jfa};
use crate::rng::SplitMix64;

/// One method on one map at one size and thread count.
#[derive(Clone, Debug, Serialize)]
pub struct FieldBenchRow {
    pub method: String,
    /// "cave" or "synthetic".
    pub map: String,
    pub size: u32,
    /// Rayon threads (0 for the GPU row).
    pub threads: usize,
    /// Median milliseconds per transform.
    pub ms: f64,
    pub pct_wrong: f64,
    pub max_abs_err_px: f64,
    /// Within 8 px of the other kind.
    pub max_abs_err_near_wall_px: f64,
    pub mean_abs_err_px: f64,
    /// Largest relative error of the centre distance, percent.
    pub max_rel_err_pct: f64,
    /// Push-out direction error against exact (from the method's own nearest points).
    pub dir_err_mean_deg: f64,
    pub dir_err_p95_deg: f64,
}

/// The windowed update of one melt size against the full recompute.
#[derive(Clone, Debug, Serialize)]
pub struct WindowBenchRow {
    pub size: u32,
    /// Side of the melted square.
    pub melt: u32,
    pub threads: usize,
    /// Side of the recomputed window (melt + 4 D).
    pub window: u32,
    pub window_ms: f64,
    pub full_ms: f64,
    /// window_ms / full_ms, percent.
    pub ratio_pct: f64,
    /// Whether the updated field equalled a full recompute bit for bit.
    pub identical: bool,
}

/// A method to time: its name and a closure computing its field; with `true` it also returns
/// the field (the timed calls pass `false`, so the exact runs reuse their buffers uncopied).
type Runner<'a> = (String, Box<dyn FnMut(bool) -> Option<SignedField> + Send + 'a>);

fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn time(runs: usize, mut f: impl FnMut()) -> f64 {
    median(
        (0..runs.max(1))
            .map(|_| {
                let t = Instant::now();
                f();
                t.elapsed().as_secs_f64() * 1e3
            })
            .collect(),
    )
}

fn pool(threads: usize) -> Option<rayon::ThreadPool> {
    match rayon::ThreadPoolBuilder::new().num_threads(threads).build() {
        Ok(p) => Some(p),
        Err(e) => {
            eprintln!("field bench: no pool of {threads} threads ({e}); skipped");
            None
        }
    }
}

fn row(method: &str, map: &str, size: u32, threads: usize, ms: f64, s: &ErrorStats) -> FieldBenchRow {
    FieldBenchRow {
        method: method.to_string(),
        map: map.to_string(),
        size,
        threads,
        ms,
        pct_wrong: s.pct_wrong,
        max_abs_err_px: s.max_abs_err_px,
        max_abs_err_near_wall_px: s.max_abs_err_near_wall_px,
        mean_abs_err_px: s.mean_abs_err_px,
        max_rel_err_pct: 100.0 * s.max_rel_over.max(-s.max_rel_under),
        dir_err_mean_deg: s.dir_err_mean_deg,
        dir_err_p95_deg: s.dir_err_p95_deg,
    }
}

/// The exact transform with reused scratch and output, clamped at `clamp`.
fn exact_runner(walls: &WallMap, name: String, clamp: u32) -> Runner<'_> {
    let mut scratch = Meijster::new();
    let mut field = scratch.compute(walls, clamp);
    (
        name,
        Box::new(move |keep| {
            scratch.compute_into(walls, &mut field);
            keep.then(|| field.clone())
        }),
    )
}

/// A method that builds a new field per call.
fn plain_runner<'a>(name: &str, f: impl Fn() -> SignedField + Send + 'a) -> Runner<'a> {
    (
        name.to_string(),
        Box::new(move |keep| {
            let field = f();
            keep.then_some(field)
        }),
    )
}

/// The methods, in table order.
fn runners(walls: &WallMap) -> Vec<Runner<'_>> {
    let mut out = vec![
        exact_runner(walls, Method::Exact.name().to_string(), UNCLAMPED),
        exact_runner(walls, format!("exact, clamped d={DEFAULT_MAX_DIST} (default)"), DEFAULT_MAX_DIST),
    ];
    for mask in [chamfer::CITY_BLOCK, chamfer::CHAMFER_3_4, chamfer::CHAMFER_5_7_11] {
        out.push(plain_runner(mask.name, move || chamfer::chamfer(walls, &mask)));
    }
    out.push(plain_runner(Method::DeadReckoning.name(), || dead_reckoning::dead_reckoning(walls)));
    out.push(plain_runner(Method::Jfa.name(), || jfa::jfa(walls, false)));
    out.push(plain_runner(Method::JfaPlusOne.name(), || jfa::jfa(walls, true)));
    out
}

/// Each method's field of `walls` (the GPU's aside), in table order: for measuring what its
/// errors do to the particles (`sim::bench::field_penetration`).
pub fn fields(walls: &WallMap) -> Vec<(String, SignedField)> {
    runners(walls).into_iter().filter_map(|(name, mut compute)| compute(true).map(|f| (name, f))).collect()
}

/// Each method's per-pixel error against the exact field on the `size` cave map (NaN in
/// walls), in table order: the error maps of `bench field --plot`.
pub fn error_maps(size: u32) -> Vec<(String, Vec<f32>)> {
    let walls = testmaps::cave(size, size, 1);
    let exact = SignedField::exact_clamped(&walls, UNCLAMPED);
    fields(&walls).into_iter().map(|(name, field)| (name, error_map(&field, &exact))).collect()
}

/// Every method on the cave and synthetic maps at each size and thread count.
pub fn run(sizes: &[u32], threads: &[usize], runs: usize) -> Vec<FieldBenchRow> {
    let gpu = GpuJfa::new(false).map_err(|e| eprintln!("field bench: no GPU row ({e})")).ok();
    let pools: Vec<(usize, rayon::ThreadPool)> =
        threads.iter().filter_map(|&t| pool(t).map(|p| (t, p))).collect();
    let mut rows = Vec::new();
    for &size in sizes {
        let maps = [("cave", testmaps::cave(size, size, 1)), ("synthetic", testmaps::synthetic(size, size))];
        for (map, walls) in &maps {
            let exact = SignedField::exact_clamped(walls, UNCLAMPED);
            for (name, mut compute) in runners(walls) {
                // Errors from one untimed call; the method's output is deterministic.
                let Some(field) = compute(true) else { continue };
                let stats = compare(&field, &exact);
                drop(field);
                for (t, p) in &pools {
                    let ms = p.install(|| {
                        time(runs, || {
                            std::hint::black_box(compute(false));
                        })
                    });
                    rows.push(row(&name, map, size, *t, ms, &stats));
                }
            }
            if let Some(r) = gpu.as_ref().and_then(|g| gpu_row(g, walls, map, size, runs, &exact)) {
                rows.push(r);
            }
        }
    }
    rows
}

/// The GPU JFA row (median of the submit + poll times), or `None` if the GPU failed.
fn gpu_row(
    gpu: &GpuJfa,
    walls: &WallMap,
    map: &str,
    size: u32,
    runs: usize,
    exact: &SignedField,
) -> Option<FieldBenchRow> {
    let mut times = Vec::new();
    let mut last = None;
    for _ in 0..runs.max(1) {
        match gpu.flood(walls, false) {
            Ok((state, ms)) => {
                times.push(ms);
                last = Some(state);
            }
            Err(e) => {
                eprintln!("field bench: GPU JFA failed at {size}: {e}");
                return None;
            }
        }
    }
    let field = jfa::field_from_state(walls, &last?);
    let name = format!("jfa-gpu (submit+poll, {})", gpu.adapter_name());
    Some(row(&name, map, size, 0, median(times), &compare(&field, exact)))
}

/// Windowed updates of `melts`-sized squares on the `size` cave map (default clamp), against
/// the full recompute, in the caller's rayon pool. Each run melts a square (removes its walls)
/// at a seeded random place, times `update_window`, then restores it.
pub fn run_windowed(size: u32, melts: &[u32], runs: usize) -> Vec<WindowBenchRow> {
    let original = testmaps::cave(size, size, 1);
    let (w, h) = (original.width(), original.height());
    let mut scratch = Meijster::new();
    let mut full = scratch.compute(&original, DEFAULT_MAX_DIST);
    let full_ms = time(runs, || scratch.compute_into(&original, &mut full));
    let mut rng = SplitMix64::new(42);
    let mut rows = Vec::new();
    for &melt in melts {
        let mut walls = original.clone();
        let mut field = SignedField::exact(&walls);
        let mut times = Vec::new();
        let mut identical = true;
        for run in 0..runs.max(1) {
            let (x0, y0) =
                (rng.below(w.saturating_sub(melt).max(1)), rng.below(h.saturating_sub(melt).max(1)));
            let rect = Rect::new(x0, y0, x0 + melt, y0 + melt);
            walls.fill_rect(rect, false);
            let t = Instant::now();
            field.update_window(&walls, rect);
            times.push(t.elapsed().as_secs_f64() * 1e3);
            if run == 0 {
                identical &= field == SignedField::exact(&walls);
            }
            walls = original.clone();
            field.update_window(&walls, rect);
        }
        identical &= field == full;
        let window_ms = median(times);
        let window = (melt + 4 * DEFAULT_MAX_DIST).min(w.max(h));
        let threads = rayon::current_num_threads();
        rows.push(WindowBenchRow {
            size,
            melt,
            threads,
            window,
            window_ms,
            full_ms,
            ratio_pct: 100.0 * window_ms / full_ms,
            identical,
        });
    }
    rows
}

/// Markdown table of method rows, for the README.
pub fn format_table(rows: &[FieldBenchRow]) -> String {
    let mut s = String::from(
        "| method | map | size | threads | ms | px wrong % | max err px | max err near walls px | mean err px | max rel err % | dir err mean / p95 deg |\n|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        let threads = if r.threads == 0 { "gpu".to_string() } else { r.threads.to_string() };
        s.push_str(&format!(
            "| {} | {} | {} | {} | {:.2} | {:.3} | {:.2} | {:.2} | {:.4} | {:.1} | {:.2} / {:.2} |\n",
            r.method,
            r.map,
            r.size,
            threads,
            r.ms,
            r.pct_wrong,
            r.max_abs_err_px,
            r.max_abs_err_near_wall_px,
            r.mean_abs_err_px,
            r.max_rel_err_pct,
            r.dir_err_mean_deg,
            r.dir_err_p95_deg
        ));
    }
    s
}

/// Markdown table of windowed-update rows.
pub fn format_window_table(rows: &[WindowBenchRow]) -> String {
    let mut s = String::from(
        "| map size | melt | threads | window | window ms | full ms | window / full % | bit-identical |\n|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        s.push_str(&format!(
            "| {} | {}x{} | {} | {}x{} | {:.4} | {:.2} | {:.2} | {} |\n",
            r.size,
            r.melt,
            r.melt,
            r.threads,
            r.window,
            r.window,
            r.window_ms,
            r.full_ms,
            r.ratio_pct,
            r.identical
        ));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bench_rows_cover_every_method_and_format_as_markdown() {
        let rows = run(&[32], &[1], 1);
        // 8 CPU methods x 2 maps (+ GPU rows when an adapter exists).
        assert!(rows.len() >= 16, "{} rows", rows.len());
        let exact = rows.iter().find(|r| r.method.starts_with("exact (") && r.map == "cave");
        assert_eq!(exact.map(|r| r.pct_wrong), Some(0.0));
        let table = format_table(&rows);
        assert_eq!(table.lines().count(), rows.len() + 2);
        assert!(table.contains("| city-block | cave | 32 | 1 |"), "{table}");
        let w = run_windowed(96, &[8], 2);
        assert_eq!(w.len(), 1);
        assert!(w[0].identical, "{w:?}");
        assert!(format_window_table(&w).contains("| 96 | 8x8 |"));
    }
}
