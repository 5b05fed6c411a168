//! `magmaflow bench`: the named benchmarks, printed as tables or one JSON array, and with
//! `--plot DIR` drawn as SVG charts (`bench_plot.rs`). Results are reported, never asserted.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use magmaflow::field::bench as field_bench;
use magmaflow::sim::MaterialTable;
use magmaflow::sim::bench as sim_bench;
use magmaflow::sim::bench_physics;

use super::bench_plot;

/// `magmaflow bench`'s arguments.
#[derive(clap::Args)]
pub struct BenchArgs {
    what: BenchTarget,
    /// Print one JSON array of row objects instead of the tables.
    #[arg(long)]
    json: bool,
    /// Frames (render) to time per scene after a warm-up.
    #[arg(long, default_value_t = 10)]
    frames: u32,
    /// A short run: the smallest size, two threads, no accuracy sweep.
    #[arg(long)]
    quick: bool,
    /// Thread counts to run (sim and field), e.g. `--threads 1` or `--threads 1,2`;
    /// default 1,2 (`--quick`: 2).
    #[arg(long, value_delimiter = ',')]
    threads: Option<Vec<usize>>,
    /// Particle counts of the dam break and the column (sim), e.g. `--particles 131072`;
    /// default 32768,131072 (`--quick`: 32768).
    #[arg(long, value_delimiter = ',')]
    particles: Option<Vec<usize>>,
    /// Only these scenes (sim), e.g. `--scenes small_level,lake`: dam_break, column,
    /// mixing, small_level, heat, reacting, lake, tanks, and against physics hydrostatic,
    /// torricelli, conduction, ballistic (default all; `--quick`: all but reacting, lake and tanks, and
    /// those against physics at the default setting only).
    #[arg(long, value_delimiter = ',')]
    scenes: Option<Vec<String>>,
    /// Also draw the results as SVG charts into this folder (sim and field): speed against
    /// error with the Pareto front, speed against particle count, the fields' error maps.
    #[arg(long, value_name = "DIR")]
    plot: Option<PathBuf>,
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum BenchTarget {
    /// The particle step: named scenes, thread sweep, accuracy knobs, error figures.
    Sim,
    /// Distance fields: every method against exact, and the windowed update.
    Field,
    /// The render graph: time per pass at 1280x720 and 1920x1080.
    Render,
    /// Headless replay of each shipped level: ticks per second, replay size per minute.
    Replay,
    /// Each shipped level played by a pilot that flies and fires: ms per tick, split into the
    /// particle step, the field updates and the game's other systems.
    Game,
}

/// Runs the benchmark `args` names and prints its report; `materials` loads the material
/// table for the benchmarks that play levels.
pub fn run(args: BenchArgs, materials: impl FnOnce() -> Option<MaterialTable>) -> ExitCode {
    let threads = args.threads.clone().unwrap_or(if args.quick { vec![2] } else { vec![1, 2] });
    let printed = match args.what {
        BenchTarget::Sim => sim(&args, threads),
        BenchTarget::Field => field(&args, &threads),
        BenchTarget::Game | BenchTarget::Replay => {
            let Some(table) = materials() else { return ExitCode::from(2) };
            levels(&args, &table, &threads)
        }
        BenchTarget::Render => {
            let Some(table) = materials() else { return ExitCode::from(2) };
            render(&args, &table)
        }
    };
    match printed {
        Ok(text) => {
            print!("{text}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("magmaflow bench: {e}");
            ExitCode::FAILURE
        }
    }
}

/// `bench sim`: the particle step's scenes and the scenes against physics.
fn sim(args: &BenchArgs, threads: Vec<usize>) -> Result<String, String> {
    let defaults = sim_bench::BenchOpts { threads, ..Default::default() };
    let mut opts = if args.quick {
        sim_bench::BenchOpts { sizes: vec![32_768], sweep: false, ..defaults }
    } else {
        defaults
    };
    if let Some(sizes) = &args.particles {
        opts.sizes = sizes.clone();
    }
    // `--quick` leaves out the long runs (the reacting scene's 1,800 ticks, the lake's 30 s)
    // unless they are named.
    let quick_scenes =
        ["dam_break", "column", "mixing", "small_level", "heat", "hydrostatic", "torricelli", "ballistic"];
    let default_scenes = if args.quick { quick_scenes.map(String::from).to_vec() } else { Vec::new() };
    opts.scenes = args.scenes.clone().unwrap_or(default_scenes);
    let rows = sim_bench::run(&opts);
    let physics = physics_bench(&opts.scenes, args.quick, opts.threads.iter().copied().max().unwrap_or(2));
    if let Some(dir) = &args.plot {
        bench_plot::sim(dir, &rows, &physics)?;
    }
    let all = [json_rows(&rows), json_rows(&physics)].concat();
    report(&all, args.json, || {
        let step =
            (!rows.is_empty()).then(|| format!("## The particle step\n\n{}", sim_bench::format_table(&rows)));
        let against = (!physics.is_empty())
            .then(|| format!("## Error against physics\n\n{}", bench_physics::format_table(&physics)));
        [step, against].into_iter().flatten().collect::<Vec<_>>().join("\n")
    })
}

/// `bench field`: every method against exact, the windowed update, the wall penetration.
fn field(args: &BenchArgs, threads: &[usize]) -> Result<String, String> {
    let (sizes, runs) = if args.quick { (vec![256, 1024], 5) } else { (vec![256, 512, 1024], 20) };
    let rows = field_bench::run(&sizes, threads, runs);
    let window = field_window_bench(threads, runs);
    let threads_most = threads.iter().copied().max().unwrap_or(2);
    let penetration = sim_bench::field_penetration(threads_most);
    if let Some(dir) = &args.plot {
        bench_plot::field(dir, &rows, &field_bench::error_maps(bench_plot::ERROR_MAP_SIZE))?;
    }
    let all = [json_rows(&rows), json_rows(&window), json_rows(&penetration)].concat();
    report(&all, args.json, || {
        format!(
            "## Distance-field methods (median of {runs} runs; errors against the unclamped exact field)\n\n{}\n## Windowed update on the 1024² cave map against a full recompute\n\n{}\n## Wall penetration on each method's field, {threads_most} threads\n\n{}",
            field_bench::format_table(&rows),
            field_bench::format_window_table(&window),
            sim_bench::format_penetration_table(&penetration)
        )
    })
}

/// `bench game` and `bench replay`: every shipped level.
fn levels(args: &BenchArgs, table: &MaterialTable, threads: &[usize]) -> Result<String, String> {
    let levels = shipped_levels()?;
    if let BenchTarget::Game = args.what {
        let rows = super::bench_game::run(&levels, table, threads)?;
        report(&rows, args.json, || super::bench_game::markdown(&rows))
    } else {
        let rows = super::bench_replay::run(&levels, table, threads)?;
        report(&rows, args.json, || super::bench_replay::markdown(&rows))
    }
}

/// `bench render`: the render graph's passes, then the editor's frame with each debug view
/// on the busiest shipped level.
fn render(args: &BenchArgs, materials: &MaterialTable) -> Result<String, String> {
    use magmaflow::app::edit_bench;
    use magmaflow::render::bench;
    let frames = args.frames;
    let rows = bench::run(frames, &bench::SIZES).map_err(|e| e.to_string())?;
    let level = edit_bench::busiest(&shipped_levels()?, materials)?;
    let editor = edit_bench::run(&level, materials, frames.max(30))?;
    let all = [json_rows(&rows), json_rows(&editor)].concat();
    let head =
        rows.first().map(|r| format!("adapter: {}, {frames} timed frames after one warm-up\n\n", r.adapter));
    let editor_head = format!(
        "\nThe editor at {}x{}, the flow running ({} ticks in), one frame per debug view:\n\n",
        edit_bench::SIZE[0],
        edit_bench::SIZE[1],
        edit_bench::WARM_TICKS
    );
    report(&all, args.json, || {
        head.unwrap_or_default() + &bench::markdown(&rows) + &editor_head + &edit_bench::markdown(&editor)
    })
}

/// The 8x8, 16x16 and 64x64 melt windows on 1024² at each thread count.
fn field_window_bench(threads: &[usize], runs: usize) -> Vec<field_bench::WindowBenchRow> {
    let mut rows = Vec::new();
    for &t in threads {
        match rayon::ThreadPoolBuilder::new().num_threads(t).build() {
            Ok(pool) => rows.extend(pool.install(|| field_bench::run_windowed(1024, &[8, 16, 64], runs))),
            Err(e) => eprintln!("magmaflow bench: no pool of {t} threads: {e}"),
        }
    }
    rows
}

/// Rows as one JSON array, or the human table.
fn report<T: serde::Serialize>(
    rows: &[T],
    json: bool,
    table: impl FnOnce() -> String,
) -> Result<String, String> {
    if json {
        serde_json::to_string_pretty(rows).map(|s| s + "\n").map_err(|e| e.to_string())
    } else {
        Ok(table())
    }
}

/// Rows as JSON values, to print several kinds as one array.
fn json_rows<T: serde::Serialize>(rows: &[T]) -> Vec<serde_json::Value> {
    rows.iter().filter_map(|r| serde_json::to_value(r).ok()).collect()
}

/// The scenes measured against physics among `scenes` (all when it is empty): at the default
/// setting with `--quick`, else at every setting of the sweep; on the most threads asked for
/// (the throw runs on one).
fn physics_bench(scenes: &[String], quick: bool, threads: usize) -> Vec<bench_physics::PhysicsRow> {
    let names = ["hydrostatic", "torricelli", "conduction", "ballistic"];
    let wanted: Vec<String> = scenes.iter().filter(|s| names.contains(&s.as_str())).cloned().collect();
    if !scenes.is_empty() && wanted.is_empty() {
        return Vec::new();
    }
    let knobs = if quick { vec![bench_physics::Knob::DEFAULT] } else { bench_physics::Knob::sweep() };
    bench_physics::run(&wanted, &knobs, threads)
}

/// `levels/*.ron`, sorted.
fn shipped_levels() -> Result<Vec<PathBuf>, String> {
    let entries =
        std::fs::read_dir("levels").map_err(|e| format!("levels/: {e} (run from the repository root)"))?;
    let mut levels: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "ron"))
        .collect();
    levels.sort();
    Ok(levels)
}

/// A folder for charts, made if missing.
pub fn chart_dir(dir: &Path) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))
}
