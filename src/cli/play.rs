//! `magmaflow play --headless`: a level stepped for a number of frames (neutral input, or an
//! input script), optionally recorded as a replay and traced; a summary or the stats JSON on
//! stdout, and the real-time factor on stderr.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use magmaflow::game::{Game, TICK_HZ};
use magmaflow::input::InputFrame;
use magmaflow::level::Level;
use magmaflow::replay::format::MAX_FRAMES;
use magmaflow::replay::{Recorder, Trace, header_for, parse_script};
use magmaflow::sim::MaterialTable;

pub struct HeadlessOpts {
    pub ticks: Option<u64>,
    pub inputs: Option<PathBuf>,
    pub record: Option<PathBuf>,
    pub stats_json: bool,
    pub trace: Option<PathBuf>,
    pub every: u64,
    pub validate: bool,
}

/// Frames played headless when neither `--ticks` nor a script says.
const DEFAULT_TICKS: u64 = 600;

/// Reads an input script, printing what is wrong with it; `None` when it is bad.
pub fn read_script(path: &std::path::Path) -> Option<Vec<InputFrame>> {
    let parsed = std::fs::read_to_string(path)
        .map_err(|e| format!("{}: cannot read: {e}", path.display()))
        .and_then(|text| parse_script(&text, &path.display().to_string()).map_err(|e| e.to_string()));
    parsed.map_err(|e| eprintln!("{e}")).ok()
}

pub fn run(level: &Level, table: MaterialTable, opts: HeadlessOpts) -> ExitCode {
    let mut frames = match opts.inputs.as_deref().map_or(Some(Vec::new()), read_script) {
        Some(frames) => frames,
        None => return ExitCode::from(2),
    };
    let ticks = opts.ticks.unwrap_or(if opts.inputs.is_some() { frames.len() as u64 } else { DEFAULT_TICKS });
    if ticks > MAX_FRAMES {
        eprintln!("magmaflow play: --ticks {ticks} is more than {MAX_FRAMES} (ten hours)");
        return ExitCode::from(2);
    }
    frames.resize(ticks as usize, InputFrame::NEUTRAL);

    let mut game = Game::new(level, table.clone());
    let mut recorder = match &opts.record {
        Some(path) => match Recorder::create(path, &header_for(level, &table, game.particles().config())) {
            Ok(r) => Some(r),
            Err(e) => {
                eprintln!("{}: cannot record: {e}", path.display());
                return ExitCode::FAILURE;
            }
        },
        None => None,
    };
    let mut trace = match opts.trace.as_deref().map(|p| Trace::create(p, opts.every)).transpose() {
        Ok(t) => t,
        Err(e) => {
            eprintln!("magmaflow play: cannot write the trace: {e}");
            return ExitCode::FAILURE;
        }
    };
    let bar = super::replay::progress(ticks);
    let started = Instant::now();
    game.set_validation(opts.validate);
    for (i, frame) in frames.iter().enumerate() {
        game.step(*frame);
        bar.inc(1);
        if let Some(v) = game.violation() {
            bar.finish_and_clear();
            eprintln!("magmaflow play: {}: {v}", level.source);
            return ExitCode::FAILURE;
        }
        if let Some(r) = recorder.as_mut()
            && let Err(e) = r.record(*frame, &mut game)
        {
            eprintln!("magmaflow play: recording failed: {e}");
            return ExitCode::FAILURE;
        }
        if let Some(t) = trace.as_mut() {
            t.after_frame(i as u64 + 1, &mut game);
        }
    }
    let seconds = started.elapsed().as_secs_f64();
    bar.finish_and_clear();
    let rate = ticks as f64 / seconds.max(1e-9);
    eprintln!(
        "{ticks} ticks in {seconds:.2} s: {rate:.0} ticks per second, {:.1}x real time",
        rate / TICK_HZ as f64
    );
    if let Some(r) = recorder {
        match r.finish(&mut game) {
            Ok(path) => eprintln!("recorded {}", path.display()),
            Err(e) => {
                eprintln!("magmaflow play: cannot finish the recording: {e}");
                return ExitCode::FAILURE;
            }
        }
    }
    if let Some(Err(e)) = trace.map(Trace::finish) {
        eprintln!("magmaflow play: trace: {e}");
        return ExitCode::FAILURE;
    }
    print_summary(level, &mut game, opts.stats_json)
}

fn print_summary(level: &Level, game: &mut Game, json: bool) -> ExitCode {
    let stats = game.stats();
    if json {
        match serde_json::to_string(&stats) {
            Ok(json) => println!("{json}"),
            Err(e) => {
                eprintln!("cannot encode stats: {e}");
                return ExitCode::FAILURE;
            }
        }
    } else {
        println!(
            "{}: {} ticks, state hash {}, {} particles, {} non-finite values",
            level.source, stats.tick, stats.state_hash, stats.particles.total, stats.nonfinite
        );
    }
    ExitCode::SUCCESS
}
