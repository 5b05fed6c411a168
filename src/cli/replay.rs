//! `magmaflow replay`: a replay file or a folder of regression cases, played headless:
//! verified, sync-tested, traced, rendered, snapshotted, dumped or re-recorded.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use magmaflow::files::write_atomically;
use magmaflow::game::Game;
use magmaflow::replay::corpus::{self, CaseResult};
use magmaflow::replay::record::materials_hash;
use magmaflow::replay::{Loaded, Snapshot, Trace, VerifyOpts, dump_text, locate, open, verify};
use magmaflow::sim::MaterialTable;

use super::frames::FrameWriter;

#[derive(clap::Args)]
pub struct ReplayArgs {
    /// A replay file, or a folder of regression cases (`NAME.replay` + `NAME.expect.ron`).
    pub path: PathBuf,
    /// Play without a window; without it the replay plays in a window (Space pauses, `.`
    /// steps, +/- change the speed from x0.25 to x8, arrows seek 5 s, Home/End).
    #[arg(long)]
    pub headless: bool,
    /// Window: start at this frame.
    #[arg(long, value_name = "TICK", conflicts_with = "headless")]
    pub seek: Option<u64>,
    /// Window: exit after this many rendered frames (smoke tests).
    #[arg(long, conflicts_with = "headless")]
    pub frames: Option<u64>,
    /// Check every checkpoint hash and the end; exit 1 on a mismatch, naming where.
    #[arg(long)]
    pub verify: bool,
    /// Stop after this many frames.
    #[arg(long)]
    pub until: Option<u64>,
    /// Every frame, roll back N frames, run them again and compare every state (GGRS-style).
    #[arg(long, value_name = "N")]
    pub synctest: Option<u32>,
    /// Write a PNG of every `--every`-th frame into DIR.
    #[arg(long, value_name = "DIR")]
    pub render_out: Option<PathBuf>,
    /// Frames between `--render-out` images and `--trace` lines.
    #[arg(long, default_value_t = 60)]
    pub every: u64,
    /// Write the stats object as a JSON line every `--every` frames.
    #[arg(long, value_name = "FILE")]
    pub trace: Option<PathBuf>,
    /// Print the final state as one JSON object.
    #[arg(long)]
    pub stats_json: bool,
    /// Write the state at frame TICK of this build and of a one-thread run into DIR, as text.
    #[arg(long, num_args = 2, value_names = ["TICK", "DIR"])]
    pub dump_at: Option<Vec<String>>,
    /// Save the whole game state after frame TICK to FILE.
    #[arg(long, num_args = 2, value_names = ["TICK", "FILE"])]
    pub snapshot_at: Option<Vec<String>>,
    /// Start from a snapshot saved with `--snapshot-at` (its frame of this replay).
    #[arg(long, value_name = "FILE")]
    pub from_snapshot: Option<PathBuf>,
    /// Play on this level file instead of the one the replay names.
    #[arg(long, value_name = "FILE")]
    pub level: Option<PathBuf>,
    /// Play even if the level, materials or settings changed since recording (no verifying).
    #[arg(long)]
    pub force: bool,
    /// Folder or case: write the results as JUnit XML.
    #[arg(long, value_name = "FILE")]
    pub junit: Option<PathBuf>,
    /// Re-record the checkpoint hashes from the inputs on this build, where the expectations
    /// still hold (after a deliberate change to the simulation).
    #[arg(long)]
    pub rehash: bool,
    /// Check the particle state's invariants after every stage of every frame; the first
    /// broken one is named and the replay exits 1.
    #[arg(long, requires = "headless")]
    pub validate: bool,
}

pub fn run(args: ReplayArgs, materials: MaterialTable) -> ExitCode {
    if args.rehash {
        return rehash(&args.path, &materials);
    }
    if args.path.is_dir() || args.junit.is_some() {
        return run_corpus(&args, &materials);
    }
    match open(&args.path, &materials, args.level.as_deref(), args.force) {
        Ok(loaded) if !args.headless => play_window(&args, loaded),
        Ok(loaded) => play(&args, loaded),
        Err(e) => {
            eprintln!("{e}");
            ExitCode::from(2)
        }
    }
}

/// The options of playing one replay headless, and whether each is given.
fn one_headless_replay(args: &ReplayArgs) -> [(bool, &'static str); 8] {
    [
        (args.until.is_some(), "--until"),
        (args.synctest.is_some(), "--synctest"),
        (args.render_out.is_some(), "--render-out"),
        (args.trace.is_some(), "--trace"),
        (args.stats_json, "--stats-json"),
        (args.dump_at.is_some(), "--dump-at"),
        (args.snapshot_at.is_some(), "--snapshot-at"),
        (args.from_snapshot.is_some(), "--from-snapshot"),
    ]
}

/// The first of `options` that is given.
fn first_given(options: &[(bool, &'static str)]) -> Option<&'static str> {
    options.iter().find(|(set, _)| *set).map(|(_, name)| *name)
}

/// Options that only headless playing uses, refused in a window.
fn window_refuses(args: &ReplayArgs) -> Option<&'static str> {
    let mut options = one_headless_replay(args).to_vec();
    options.push((args.verify, "--verify"));
    first_given(&options)
}

fn play_window(args: &ReplayArgs, loaded: Loaded) -> ExitCode {
    if let Some(opt) = window_refuses(args) {
        eprintln!("magmaflow replay: {opt} needs --headless");
        return ExitCode::from(2);
    }
    for f in &loaded.forced {
        eprintln!("{}: warning: {f} (playing anyway)", loaded.file);
    }
    let inputs = loaded.replay.inputs();
    let opts = magmaflow::app::WindowOptions { max_frames: args.frames, ..Default::default() };
    match magmaflow::app::replay(&loaded.level, loaded.materials, inputs, args.seek.unwrap_or(0), opts) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("magmaflow replay: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run_corpus(args: &ReplayArgs, materials: &MaterialTable) -> ExitCode {
    let mut options = one_headless_replay(args).to_vec();
    options.extend([(args.force, "--force"), (args.level.is_some(), "--level")]);
    if let Some(opt) = first_given(&options) {
        eprintln!(
            "magmaflow replay: {opt} plays one replay, not regression cases (drop --junit or name a file)"
        );
        return ExitCode::from(2);
    }
    let cases = match corpus::cases(&args.path) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::from(2);
        }
    };
    let results: Vec<CaseResult> = cases
        .iter()
        .map(|c| {
            let r = corpus::run_case(c, materials);
            println!("{}", r.line());
            r
        })
        .collect();
    let failed = results.iter().filter(|r| !r.passed()).count();
    println!("replays: {} passed, {failed} failed", results.len() - failed);
    if let Some(path) = &args.junit
        && let Err(e) = write_atomically(path, corpus::junit(&results).as_bytes())
    {
        eprintln!("magmaflow replay: cannot write {}: {e}", path.display());
        return ExitCode::FAILURE;
    }
    if failed == 0 { ExitCode::SUCCESS } else { ExitCode::FAILURE }
}

fn rehash(path: &Path, materials: &MaterialTable) -> ExitCode {
    let cases = match corpus::cases(path) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::from(2);
        }
    };
    let mut ok = true;
    for case in cases {
        match corpus::rehash_case(&case, materials) {
            Ok(line) => println!("{line}"),
            Err(e) => {
                println!("{e}");
                ok = false;
            }
        }
    }
    if ok { ExitCode::SUCCESS } else { ExitCode::FAILURE }
}

/// A number-and-path option pair (`--dump-at TICK DIR`), checked as usage.
fn tick_and_path(opt: &str, v: &Option<Vec<String>>) -> Result<Option<(u64, PathBuf)>, String> {
    let Some(v) = v else { return Ok(None) };
    let tick = v[0].parse().map_err(|_| format!("{opt}: {:?} is not a frame count", v[0]))?;
    Ok(Some((tick, PathBuf::from(&v[1]))))
}

fn play(args: &ReplayArgs, loaded: Loaded) -> ExitCode {
    for f in &loaded.forced {
        eprintln!("{}: warning: {f} (playing anyway, not verifying)", loaded.file);
    }
    let (dump_at, snapshot_at) = match (
        tick_and_path("--dump-at", &args.dump_at),
        tick_and_path("--snapshot-at", &args.snapshot_at),
    ) {
        (Ok(d), Ok(s)) => (d, s),
        (Err(e), _) | (_, Err(e)) => {
            eprintln!("magmaflow replay: {e}");
            return ExitCode::from(2);
        }
    };
    let inputs = loaded.replay.inputs();
    let mut game = Game::new(&loaded.level, loaded.materials.clone());
    game.set_validation(args.validate);
    let start = match &args.from_snapshot {
        Some(path) => match load_snapshot(path, &loaded, &mut game) {
            Ok(frame) => frame,
            Err(e) => {
                eprintln!("{e}");
                return ExitCode::from(2);
            }
        },
        None => 0,
    };
    let mut trace = match args.trace.as_deref().map(|p| Trace::create(p, args.every)).transpose() {
        Ok(t) => t,
        Err(e) => {
            eprintln!("magmaflow replay: cannot write the trace: {e}");
            return ExitCode::FAILURE;
        }
    };
    let mut frames_out =
        match args.render_out.as_deref().map(|dir| FrameWriter::new(dir, args.every)).transpose() {
            Ok(f) => f,
            Err(e) => {
                eprintln!("magmaflow replay: {e}");
                return ExitCode::FAILURE;
            }
        };
    let stop = args.until.unwrap_or(u64::MAX).min(inputs.len() as u64);
    let bar = progress(stop.saturating_sub(start));
    let mut snapshot_error = None;
    let mut after = |frame: u64, game: &mut Game| {
        bar.inc(1);
        if let Some(t) = trace.as_mut() {
            t.after_frame(frame, game);
        }
        if let Some(f) = frames_out.as_mut() {
            f.after_frame(frame, game);
        }
        if let Some((at, path)) = &snapshot_at
            && *at == frame
        {
            let snap = Snapshot {
                level_hash: loaded.level.content_hash,
                materials_hash: materials_hash(&loaded.materials),
                frame,
                state: game.state(),
            };
            snapshot_error = snap.save(path).err().map(|e| format!("cannot write {}: {e}", path.display()));
        }
    };
    let (checkpoints, end) = if args.verify && loaded.forced.is_empty() {
        (loaded.replay.checkpoints.as_slice(), loaded.replay.end)
    } else {
        (&[][..], None)
    };
    let result = if end.is_some() { loaded.replay.result } else { None };
    let opts = VerifyOpts { until: args.until, synctest: args.synctest, after_frame: &mut after, result };
    let verdict = verify(&mut game, &inputs, start, checkpoints, end, opts);
    bar.finish_and_clear();
    if let Some((at, path)) = &snapshot_at
        && snapshot_error.is_none()
        && !(start < *at && *at <= verdict.frames)
    {
        snapshot_error = Some(format!(
            "--snapshot-at {at}: frame {at} was not played (frames {start} to {})",
            verdict.frames
        ));
        let _ = path;
    }
    let write_errors = [
        snapshot_error,
        trace.map(Trace::finish).and_then(|r| r.err()).map(|e| format!("trace: {e}")),
        frames_out.and_then(FrameWriter::finish),
    ];
    for e in write_errors.iter().flatten() {
        eprintln!("magmaflow replay: {e}");
    }
    if let Some((at, dir)) = &dump_at
        && let Err(e) = dump_both(&loaded, &inputs, *at, dir)
    {
        eprintln!("magmaflow replay: --dump-at: {e}");
        return ExitCode::FAILURE;
    }
    let mut ok = report(&loaded, &verdict, &inputs, &mut game, args);
    if let Some(v) = game.violation() {
        println!("{}: the particle state is invalid: {v}", loaded.file);
        ok = false;
    }
    if args.stats_json {
        match serde_json::to_string(&game.stats()) {
            Ok(json) => println!("{json}"),
            Err(e) => eprintln!("cannot encode stats: {e}"),
        }
    }
    if ok && write_errors.iter().all(Option::is_none) { ExitCode::SUCCESS } else { ExitCode::FAILURE }
}

/// Prints the verdict; on a checkpoint mismatch, locates it by re-running from the last good
/// checkpoint on this build and on one thread in lockstep.
fn report(
    loaded: &Loaded,
    verdict: &magmaflow::replay::Verdict,
    inputs: &[magmaflow::input::InputFrame],
    game: &mut Game,
    args: &ReplayArgs,
) -> bool {
    if let Some(s) = &verdict.sync {
        println!("{}: sync test failed: the re-run {s}", loaded.file);
        return false;
    }
    if let Some((recorded, got)) = &verdict.result_mismatch {
        println!("{}: the result differs: recorded {recorded:?}, got {got:?}", loaded.file);
    }
    let Some(m) = &verdict.mismatch else {
        let what = if args.verify && loaded.forced.is_empty() {
            format!("verified {} checkpoints", verdict.checkpoints_checked)
        } else {
            "played".to_string()
        };
        let cut = if loaded.replay.end.is_none() { " (the recording was cut short)" } else { "" };
        println!(
            "{}: {what} over {} frames{cut}, state hash {:016x}",
            loaded.file,
            verdict.frames,
            game.state_hash()
        );
        return verdict.result_mismatch.is_none();
    };
    println!(
        "{}: checkpoint at frame {} differs: {:016x}, recorded {:016x}; the last good checkpoint is frame {}",
        loaded.file, m.frame, m.got, m.recorded, m.last_good
    );
    if let Some((frame, state)) = &verdict.last_good_state {
        match locate_against_other_threads(loaded, state, inputs, (*frame, m.frame)) {
            Some(l) => {
                println!(
                    "  this build at {} threads and at {}: {l}",
                    rayon::current_num_threads(),
                    other_threads()
                )
            }
            None => println!(
                "  this build gives the same states at {} threads and at {} from frame {frame} to {}: the recording comes from another build, level or settings (`replay --rehash` re-records on purpose)",
                rayon::current_num_threads(),
                other_threads(),
                m.frame
            ),
        }
    }
    false
}

/// The thread count the locator compares this build's with.
fn other_threads() -> &'static str {
    if rayon::current_num_threads() == 1 { "2 threads" } else { "1 thread" }
}

fn locate_against_other_threads(
    loaded: &Loaded,
    state: &magmaflow::game::GameState,
    inputs: &[magmaflow::input::InputFrame],
    span: (u64, u64),
) -> Option<magmaflow::replay::Located> {
    // Against one thread, or two when this build itself runs on one.
    let other = if rayon::current_num_threads() == 1 { 2 } else { 1 };
    let pool = rayon::ThreadPoolBuilder::new().num_threads(other).build().ok()?;
    let mut a = Game::new(&loaded.level, loaded.materials.clone());
    let mut b = Game::new(&loaded.level, loaded.materials.clone());
    a.restore(state).ok()?;
    b.restore(state).ok()?;
    locate(
        &mut a,
        &mut b,
        inputs,
        span,
        &mut |g, f| g.step(f),
        &mut |g, f| pool.install(|| g.step(f)),
        &mut |_, _| {},
    )
}

/// Writes the state after frame `at` of this build and of a one-thread run into `dir`.
fn dump_both(
    loaded: &Loaded,
    inputs: &[magmaflow::input::InputFrame],
    at: u64,
    dir: &Path,
) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().map_err(|e| e.to_string())?;
    let threads = rayon::current_num_threads();
    type Step<'a> = &'a dyn Fn(&mut Game, magmaflow::input::InputFrame);
    let runs: [(String, Step); 2] = [
        (format!("threads-{threads}.txt"), &|g, f| g.step(f)),
        ("threads-1.txt".to_string(), &|g, f| pool.install(|| g.step(f))),
    ];
    for (name, step) in runs {
        let mut game = Game::new(&loaded.level, loaded.materials.clone());
        inputs.iter().take(at as usize).for_each(|f| step(&mut game, *f));
        let path = dir.join(name);
        write_atomically(&path, dump_text(&mut game).as_bytes())
            .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        eprintln!("wrote {}", path.display());
    }
    Ok(())
}

fn load_snapshot(path: &Path, loaded: &Loaded, game: &mut Game) -> Result<u64, String> {
    let snap = Snapshot::load(path).map_err(|e| e.to_string())?;
    let file = path.display();
    if snap.level_hash != loaded.level.content_hash
        || snap.materials_hash != loaded.replay.header.materials_hash
    {
        return Err(format!(
            "{file}: the snapshot was taken on another level or material table than this replay's"
        ));
    }
    if snap.frame > loaded.replay.frames() {
        return Err(format!(
            "{file}: the snapshot is at frame {}, past the replay's {}",
            snap.frame,
            loaded.replay.frames()
        ));
    }
    game.restore(&snap.state).map_err(|e| format!("{file}: {e}"))?;
    Ok(snap.frame)
}

/// A progress bar on stderr (ticks, ticks per second, ETA), drawn only on a terminal.
pub fn progress(len: u64) -> ProgressBar {
    let bar = ProgressBar::with_draw_target(Some(len), ProgressDrawTarget::stderr());
    if let Ok(style) = ProgressStyle::with_template("{bar:40} {pos}/{len} ticks, {per_sec}, ETA {eta}") {
        bar.set_style(style);
    }
    bar
}
