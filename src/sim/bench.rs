//! Benchmark of the particle step (DESIGN.md "Benchmarks are named scenes with a thread
//! sweep; results are reported, not asserted"; NUMERICS "Speed reference"): named scenes at
//! 1 and 2 threads, the median time of a 1/60 s frame (all substeps) and per stage, with the
//! hard cases' error figures measured on the same run; plus a sweep of the accuracy knobs
//! (substeps, bias rate) on the 100-layer column: the speed/error table.

use super::scenes::{self, Scene};
use super::stage::Stage;
use serde::Serialize;
use std::time::Instant;

#[derive(Clone, Debug, Serialize)]
pub struct SimBenchRow {
    pub scene: String,
    pub particles: usize,
    pub threads: usize,
    pub substeps: u32,
    /// Median wall time of one tick (ms).
    pub ms_per_frame: f64,
    /// Median per stage (ms), in `Stage::ALL` order.
    pub stage_ms: Vec<(String, f64)>,
    /// Diameters per tick, at the end of the run.
    pub rms_speed: f64,
    /// Diameters.
    pub min_pair_distance: f32,
    /// px.
    pub max_penetration: f32,
    /// (E_end - E_start) / |E_start| over the timed frames.
    pub energy_drift: f64,
    /// What was varied (sweep rows), or when in the run the row was taken.
    pub knob: String,
    /// Fraction of the particles asleep at the end of the row (resting scenes).
    pub asleep: Option<f64>,
    /// (height - rest packing height) / rest packing height of a resting column or lake.
    pub height_error: Option<f64>,
}

#[derive(Clone, Debug)]
pub struct BenchOpts {
    /// Particle counts for dam_break and column.
    pub sizes: Vec<usize>,
    pub threads: Vec<usize>,
    /// Timed frames (median over them); at least 30.
    pub frames: usize,
    /// Frames run before timing (the scene gets moving).
    pub warmup: usize,
    /// Include the accuracy sweep.
    pub sweep: bool,
    /// Run only the scenes of these names (all when empty).
    pub scenes: Vec<String>,
}

impl Default for BenchOpts {
    fn default() -> Self {
        BenchOpts {
            sizes: vec![32_768, 131_072],
            threads: vec![1, 2],
            frames: 30,
            warmup: 30,
            sweep: true,
            scenes: Vec::new(),
        }
    }
}

pub(crate) fn median(mut xs: Vec<f64>) -> f64 {
    xs.sort_by(f64::total_cmp);
    if xs.is_empty() { 0.0 } else { xs[xs.len() / 2] }
}

/// Times `frames` ticks of `s` after `warmup` and measures its errors.
fn measure(mut s: Scene, threads: usize, opts: &BenchOpts, knob: String) -> SimBenchRow {
    for _ in 0..opts.warmup {
        s.step();
    }
    timed(&mut s, threads, opts.frames.max(30), knob)
}

/// Times the next `frames` ticks of `s` and measures its errors at the end.
fn timed(s: &mut Scene, threads: usize, frames: usize, knob: String) -> SimBenchRow {
    let e0 = s.world.mechanical_energy();
    let mut total = Vec::new();
    let mut stages: Vec<Vec<f64>> = vec![Vec::new(); Stage::ALL.len()];
    for _ in 0..frames {
        let t = Instant::now();
        s.step();
        total.push(t.elapsed().as_secs_f64() * 1e3);
        for (k, st) in Stage::ALL.iter().enumerate() {
            stages[k].push(s.world.stage_times().get(*st).as_secs_f64() * 1e3);
        }
    }
    let e1 = s.world.mechanical_energy();
    SimBenchRow {
        scene: s.name.to_string(),
        particles: s.world.len(),
        threads,
        substeps: s.world.config().substeps,
        ms_per_frame: median(total),
        stage_ms: Stage::ALL.iter().zip(stages).map(|(st, v)| (st.name().to_string(), median(v))).collect(),
        rms_speed: s.world.rms_speed(),
        min_pair_distance: s.world.min_pair_distance(),
        max_penetration: s.world.max_wall_penetration(),
        energy_drift: if e0 != 0.0 { (e1 - e0) / e0.abs() } else { 0.0 },
        knob,
        asleep: s.rest_height.map(|_| s.world.sleepers() as f64 / s.world.len().max(1) as f64),
        height_error: s.rest_height.map(|h0| ((s.world.fluid_height(s.interior) - h0) / h0) as f64),
    }
}

pub(crate) fn in_pool<R: Send>(threads: usize, f: impl FnOnce() -> R + Send) -> R {
    match rayon::ThreadPoolBuilder::new().num_threads(threads).build() {
        Ok(pool) => pool.install(f),
        Err(_) => f(),
    }
}

/// A column of about `n` particles, twice as deep as wide.
fn column_of(n: usize) -> Scene {
    let width = ((n as f32 / 2.0).sqrt() as usize).max(1);
    scenes::column(n / width, width)
}

impl BenchOpts {
    fn wants(&self, scene: &str) -> bool {
        self.scenes.is_empty() || self.scenes.iter().any(|s| s == scene)
    }
}

pub fn run(opts: &BenchOpts) -> Vec<SimBenchRow> {
    let mut rows = Vec::new();
    for &threads in &opts.threads {
        for &n in &opts.sizes {
            if opts.wants("dam_break") {
                rows.push(in_pool(threads, || measure(scenes::dam_break(n), threads, opts, String::new())));
            }
            if opts.wants("column") {
                rows.push(in_pool(threads, || measure(column_of(n), threads, opts, String::new())));
            }
        }
        if opts.wants("mixing") {
            rows.push(in_pool(threads, || measure(scenes::mixing(20_000), threads, opts, String::new())));
        }
        rows.extend(level_scale(opts, threads));
    }
    if opts.wants("reacting") {
        let threads = opts.threads.iter().copied().max().unwrap_or(2);
        rows.extend(in_pool(threads, || windows(scenes::reacting(), threads, 6, 300)));
    }
    if opts.wants("lake") {
        let threads = opts.threads.iter().copied().max().unwrap_or(2);
        rows.extend(in_pool(threads, || lake(threads, opts)));
    }
    // Long (a minute of play per row): only when named.
    if opts.scenes.iter().any(|s| s == "settling") {
        rows.extend(in_pool(2, settling));
    }
    if opts.sweep && opts.wants("tanks") {
        rows.extend(settled(opts));
    }
    if opts.sweep && opts.wants("column") {
        rows.extend(sweep(opts));
    }
    rows
}

/// The level-scale scenes (the level-scale issue): a small level with the ship's interactors
/// and a pool heated every tick, timed over 120 frames after a second of play.
fn level_scale(opts: &BenchOpts, threads: usize) -> Vec<SimBenchRow> {
    let level = BenchOpts { warmup: opts.warmup.max(60), frames: opts.frames.max(120), ..opts.clone() };
    let mut rows = Vec::new();
    if opts.wants("small_level") {
        rows.push(in_pool(threads, || measure(scenes::small_level(), threads, &level, String::new())));
    }
    if opts.wants("heat") {
        rows.push(in_pool(threads, || measure(scenes::heat(), threads, &level, String::new())));
    }
    rows
}

/// `count` consecutive windows of `ticks` ticks from the start, one row each.
fn windows(mut s: Scene, threads: usize, count: usize, ticks: usize) -> Vec<SimBenchRow> {
    (0..count)
        .map(|k| timed(&mut s, threads, ticks, format!("ticks {}-{}", k * ticks, (k + 1) * ticks)))
        .collect()
}

/// The lake left alone: its awake cost over the first second, then how much of it sleeps, what
/// it costs and how high it stands at 5, 10, 20 and 30 s.
fn lake(threads: usize, opts: &BenchOpts) -> Vec<SimBenchRow> {
    let mut s = scenes::lake();
    let frames = opts.frames.max(30);
    let mut rows = vec![timed(&mut s, threads, 60, "awake, 0-1 s".into())];
    for at in [5u64, 10, 20, 30] {
        while s.world.tick() + frames as u64 / 2 < at * 60 {
            s.step();
        }
        rows.push(timed(&mut s, threads, frames, format!("at {at} s")));
    }
    rows
}

/// The settled tanks (32,000 particles at rest after 1,500 ticks) at each thread count, and at
/// 2 threads with sleeping off: what a settled region costs, and what sleeping saves.
fn settled(opts: &BenchOpts) -> Vec<SimBenchRow> {
    let settle = BenchOpts { warmup: 1500, ..opts.clone() };
    let mut rows: Vec<SimBenchRow> = (opts.threads.iter())
        .map(|&t| in_pool(t, || measure(scenes::tanks(32_768), t, &settle, "settled, sleeping".into())))
        .collect();
    let mut awake = scenes::tanks(32_768);
    awake.world.config_mut().sleep_after = 0;
    rows.push(in_pool(2, || measure(awake, 2, &settle, "settled, sleeping off".into())));
    rows
}

/// A pile's settling (`settle`): the tick it came to rest, if it did, and its closest pair
/// over the 300 ticks after (diameters).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settled {
    pub rested_at: Option<u64>,
    pub closest: f32,
}

impl Settled {
    /// A pile at rest with no pair closer than `closest` diameters holds (the level settings'
    /// rule, `game::settings`).
    pub fn holds(&self, closest: f32) -> bool {
        self.rested_at.is_some() && self.closest >= closest
    }
}

/// Ticks a pile has to come to rest in (a minute of play), and the share of it asleep that
/// counts as at rest.
pub const REST_WITHIN: u64 = 3_600;
pub const AT_REST: f64 = 0.99;

/// Runs `s` at `substeps` until 99 % of it sleeps (at most `REST_WITHIN` ticks), then 300
/// ticks more, its closest pair taken every tenth.
pub fn settle(s: &mut Scene, substeps: u32) -> Settled {
    s.world.config_mut().substeps = substeps;
    let asleep = |s: &Scene| s.world.sleepers() as f64 >= AT_REST * s.world.len() as f64;
    let mut rested_at = None;
    while rested_at.is_none() && s.world.tick() < REST_WITHIN {
        s.step();
        rested_at = asleep(s).then(|| s.world.tick());
    }
    let mut closest = f32::INFINITY;
    for t in 0..300 {
        s.step();
        if t % 10 == 0 {
            closest = closest.min(s.world.min_pair_distance());
        }
    }
    Settled { rested_at, closest }
}

/// Piles of water and magma, 40 particles wide, at 1 to 5 substeps: whether each comes to rest
/// and how close its closest pair is (the table the level settings' depth rule comes from).
fn settling() -> Vec<SimBenchRow> {
    let cases = [("water", 6), ("water", 10), ("water", 25), ("water", 30), ("water", 50), ("water", 75)];
    let more =
        [("water", 100), ("water", 150), ("water", 200), ("magma", 50), ("magma", 100), ("magma", 150)];
    let mut rows = Vec::new();
    for (material, layers) in cases.into_iter().chain(more) {
        for substeps in 1..=5 {
            let mut s = scenes::pile(material, layers, 40);
            let start = Instant::now();
            let settled = settle(&mut s, substeps);
            let ms = start.elapsed().as_secs_f64() * 1e3 / s.world.tick().max(1) as f64;
            let rest =
                settled.rested_at.map_or("no rest in 60 s".to_string(), |t| format!("at rest by tick {t}"));
            let mut row = timed(&mut s, 2, 1, format!("{layers} layers of {material}, {rest}"));
            (row.ms_per_frame, row.min_pair_distance) = (ms, settled.closest);
            rows.push(row);
        }
    }
    rows
}

/// The 100-layer column settled 600 ticks at each knob setting, 2 threads, sleeping off.
fn sweep(opts: &BenchOpts) -> Vec<SimBenchRow> {
    let settle = BenchOpts { warmup: 600, ..opts.clone() };
    let mut rows = Vec::new();
    for substeps in [2u32, 4, 8] {
        for expand in [0.06f32, 0.12, 0.48] {
            let mut s = scenes::column(100, 20);
            let c = s.world.config_mut();
            c.substeps = substeps;
            c.bias_expand = expand;
            c.bias_contract = 4.0 * expand;
            // The solver's own accuracy: a sleeping column would read as exactly at rest.
            c.sleep_after = 0;
            let knob = format!("substeps {substeps}, bias rate {expand}/s");
            rows.push(in_pool(2, || measure(s, 2, &settle, knob)));
        }
    }
    rows
}

/// What a distance-field method's errors do to the particles.
#[derive(Clone, Debug, Serialize)]
pub struct PenetrationRow {
    pub scene: String,
    pub method: String,
    pub particles: usize,
    pub ticks: usize,
    /// The deepest any particle lay inside a wall, measured on the exact field (px), over the
    /// run's every tenth tick.
    pub max_penetration_px: f32,
}

/// Ticks each scene runs on each method's field.
const PENETRATION_TICKS: usize = 300;

/// The 32,768-particle dam break (straight walls) and the small level (level 1's slanted cave
/// walls, the ship flying) run on each field method's field of their walls: how deep a
/// particle gets into a wall, measured on the exact field (the error a player would see).
pub fn field_penetration(threads: usize) -> Vec<PenetrationRow> {
    type Make = fn() -> Scene;
    let scenes: [(&str, Make); 2] =
        [("dam_break 32768", || scenes::dam_break(32_768)), ("small_level", scenes::small_level)];
    let mut rows = Vec::new();
    for (scene, make) in scenes {
        let walls = make().world.walls().clone();
        let exact = crate::field::SignedField::exact(&walls);
        for (method, field) in crate::field::bench::fields(&walls) {
            let mut s = make();
            s.world.replace_field(field);
            let worst = in_pool(threads, || deepest_over_run(&mut s, &exact));
            let (particles, ticks) = (s.world.len(), PENETRATION_TICKS);
            rows.push(PenetrationRow {
                scene: scene.into(),
                method,
                particles,
                ticks,
                max_penetration_px: worst,
            });
        }
    }
    rows
}

/// Runs `s` for `PENETRATION_TICKS`; the deepest a particle lay in a wall of `exact`, every
/// tenth tick.
fn deepest_over_run(s: &mut Scene, exact: &crate::field::SignedField) -> f32 {
    let mut worst = 0.0f32;
    for tick in 1..=PENETRATION_TICKS {
        s.step();
        if tick % 10 == 0 {
            let (w, pos) = (&s.world, s.world.positions());
            let free = (0..pos.len()).map(|k| (k, w.table().get(w.material_ids()[k])));
            let inside = free.filter(|(_, m)| m.phase != super::Phase::Interactor);
            let depth = inside.filter_map(|(k, m)| exact.push_out(pos[k], m.radius)).map(|po| po.depth);
            worst = depth.fold(worst, f32::max);
        }
    }
    worst
}

pub fn format_penetration_table(rows: &[PenetrationRow]) -> String {
    let mut out = String::from(
        "| scene | method | particles | ticks | deepest in a wall (px, on the exact field) |\n|---|---|---|---|---|\n",
    );
    for r in rows {
        let (scene, method, n, ticks, depth) =
            (&r.scene, &r.method, r.particles, r.ticks, r.max_penetration_px);
        out.push_str(&format!("| {scene} | {method} | {n} | {ticks} | {depth:.3} |\n"));
    }
    out
}

pub fn format_table(rows: &[SimBenchRow]) -> String {
    let mut out = String::from(
        "| scene | knob | particles | threads | substeps | ms/frame | grid | contact | heat | integrate | react | compact | events | rms speed (d/tick) | min pair (d) | wall pen (px) | energy drift | asleep | height vs rest |\n",
    );
    out.push_str("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    let percent = |x: Option<f64>| x.map_or("".to_string(), |x| format!("{:+.1} %", 100.0 * x));
    for r in rows {
        let stages: Vec<String> = r.stage_ms.iter().map(|(_, ms)| format!("{ms:.2}")).collect();
        out.push_str(&format!(
            "| {} | {} | {} | {} | {} | {:.2} | {} | {:.1e} | {:.3} | {:.3} | {:+.1e} | {} | {} |\n",
            r.scene,
            r.knob,
            r.particles,
            r.threads,
            r.substeps,
            r.ms_per_frame,
            stages.join(" | "),
            r.rms_speed,
            r.min_pair_distance,
            r.max_penetration,
            r.energy_drift,
            r.asleep.map_or(String::new(), |a| format!("{:.0} %", 100.0 * a)),
            percent(r.height_error),
        ));
    }
    out
}
