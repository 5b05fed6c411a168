//! The `magmaflow` command line: play (windowed or headless), replay, render-frame, bench,
//! edit and check-level.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod cli;

use magmaflow::app::{SceneBuilder, WindowOptions};
use magmaflow::front::{Campaign, DataDir, Shell, ShellOptions};
use magmaflow::game::Game;
use magmaflow::input::InputFrame;
use magmaflow::level::Level;
use magmaflow::render::{Renderer, write_png};
use magmaflow::sim::MaterialTable;

/// The level `play` opens when none is named.
const DEFAULT_LEVEL: &str = "levels/01_water_cave.ron";

#[derive(Parser)]
#[command(name = "magmaflow", version, about = "A cave-rescue shooter whose world is particles")]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// The material table to use (validated like a level); default `assets/materials.ron` where
    /// it is, else the copy built in.
    #[arg(long, global = true, value_name = "FILE")]
    materials: Option<PathBuf>,
}

#[derive(Subcommand)]
enum Command {
    /// Play a level in a window (gamepad or keyboard), or headless for a number of ticks.
    Play {
        /// Level file (RON). Without one the window opens on the title screen, and headless
        /// plays levels/01_water_cave.ron.
        level: Option<PathBuf>,
        /// Run without a window or GPU and print a summary.
        #[arg(long)]
        headless: bool,
        /// Ticks to run headless (60 per second; default 600, or the input script's length).
        #[arg(long, requires = "headless")]
        ticks: Option<u64>,
        /// Play this input script (RON; see `src/replay/script.rs`): headless, the frames of the
        /// run; in a window, the first frames the menus and the game take.
        #[arg(long, value_name = "SCRIPT")]
        inputs: Option<PathBuf>,
        /// Record what is played as a replay (written to FILE.part as it goes).
        #[arg(long, value_name = "FILE")]
        record: Option<PathBuf>,
        /// Headless: print the final state as one JSON object.
        #[arg(long, requires = "headless")]
        stats_json: bool,
        /// Headless: write the stats object as a JSON line every `--every` ticks.
        #[arg(long, value_name = "FILE", requires = "headless")]
        trace: Option<PathBuf>,
        /// Ticks between `--trace` lines.
        #[arg(long, default_value_t = 60)]
        every: u64,
        /// Headless: check the particle state's invariants after every stage of every tick;
        /// the first broken one is named and the run exits 1.
        #[arg(long, requires = "headless")]
        validate: bool,
        /// Windowed: exit after this many frames (for smoke tests).
        #[arg(long, conflicts_with = "headless")]
        frames: Option<u64>,
        /// Windowed: write the last of `--frames` frames to this PNG.
        #[arg(long, value_name = "FILE", requires = "frames")]
        screenshot: Option<PathBuf>,
        /// Windowed: the campaign the level select offers.
        #[arg(long, value_name = "FILE", default_value = magmaflow::front::DEFAULT_CAMPAIGN, conflicts_with = "headless")]
        campaign: PathBuf,
    },
    /// Replay recorded inputs headless: verify, sync-test, trace, render, snapshot; or run a
    /// folder of regression cases.
    Replay(cli::replay::ReplayArgs),
    /// Step a level headless and render one frame to a PNG.
    RenderFrame {
        level: PathBuf,
        #[arg(long, default_value_t = 60)]
        ticks: u64,
        #[arg(long)]
        out: PathBuf,
        #[arg(long, default_value = "1280x720")]
        size: String,
    },
    /// Run the named benchmark scenes and print speed against error (reported, never asserted).
    Bench(cli::bench::BenchArgs),
    /// The stage editor: a window on LEVEL, or `--apply` editor commands headless and `--save`.
    Edit(cli::edit::EditArgs),
    /// Validate a level file; prints `file:line:col: field.path: reason` and exits 2 when bad.
    CheckLevel { file: PathBuf },
}

fn main() -> ExitCode {
    init_logging();
    let cli = Cli::parse();
    let materials = Materials(cli.materials);
    match cli.command {
        Command::Play {
            level,
            headless,
            ticks,
            inputs,
            record,
            stats_json,
            trace,
            every,
            validate,
            frames,
            screenshot,
            campaign,
        } => {
            if !headless {
                let Some(inputs) = inputs.as_deref().map_or(Some(Vec::new()), cli::play::read_script) else {
                    return ExitCode::from(2);
                };
                let opts = WindowOptions { max_frames: frames, screenshot, inputs };
                return play_window(level.as_deref(), &campaign, opts, record, &materials);
            }
            let path = level.unwrap_or_else(|| PathBuf::from(DEFAULT_LEVEL));
            let Some((level, table)) = materials.level(&path) else { return ExitCode::from(2) };
            let opts = cli::play::HeadlessOpts { ticks, inputs, record, stats_json, trace, every, validate };
            cli::play::run(&level, table, opts)
        }
        Command::CheckLevel { file } => match materials.level(&file) {
            Some((level, table)) => {
                let goal = if level.file.is_sandbox() { "; format 1: a sandbox with no goal" } else { "" };
                let runs = magmaflow::game::level_materials(&level, &table).names().join(", ");
                println!(
                    "{}: ok ({}, {}x{}{goal}; materials: {runs})",
                    file.display(),
                    level.file.name,
                    level.file.size.0,
                    level.file.size.1
                );
                ExitCode::SUCCESS
            }
            None => ExitCode::from(2),
        },
        Command::Replay(args) => match materials.load() {
            Some(table) => cli::replay::run(args, table),
            None => ExitCode::from(2),
        },
        Command::RenderFrame { level, ticks, out, size } => {
            let Some((level, table)) = materials.level(&level) else { return ExitCode::from(2) };
            render_frame(&level, table, ticks, &out, &size)
        }
        Command::Bench(args) => cli::bench::run(args, || materials.load()),
        Command::Edit(args) => match materials.load() {
            Some(table) => cli::edit::run(args, &table),
            None => ExitCode::from(2),
        },
    }
}

/// Logging to stderr through `env_logger`: the project's information and every library's
/// warnings (wgpu, winit, gilrs, kira) by default; `RUST_LOG` chooses otherwise.
fn init_logging() {
    use std::io::Write;
    let env = env_logger::Env::default().default_filter_or("warn,magmaflow=info");
    env_logger::Builder::from_env(env)
        .format(|buf, r| match r.target().starts_with("magmaflow") {
            true => writeln!(buf, "[{}] {}", r.level(), r.args()),
            false => writeln!(buf, "[{} {}] {}", r.level(), r.target(), r.args()),
        })
        .init();
}

/// Where the material table comes from: `--materials FILE`, else `assets/materials.ron` in
/// the working folder (a player tunes a material there without a rebuild), else the copy built
/// in (the same file, validated by a test).
struct Materials(Option<PathBuf>);

impl Materials {
    const FILE: &str = "assets/materials.ron";

    /// The table, or `None` after printing why it does not load.
    fn load(&self) -> Option<MaterialTable> {
        let file =
            self.0.clone().or_else(|| Path::new(Self::FILE).is_file().then(|| PathBuf::from(Self::FILE)));
        let table = match file {
            Some(path) => MaterialTable::load(path),
            None => MaterialTable::shipped(),
        };
        table.map_err(|e| eprintln!("{e}")).ok()
    }

    /// Loads and validates a level against the table, printing every problem; `None` when
    /// either is bad.
    fn level(&self, path: &Path) -> Option<(Level, MaterialTable)> {
        let table = self.load()?;
        match Level::load(path, &table) {
            Ok(level) => Some((level, table)),
            Err(errors) => {
                eprintln!("{errors}");
                None
            }
        }
    }
}

/// Frames drawn before the one `render-frame` writes (the window has had them too).
const RENDER_FRAME_HISTORY: u64 = 8;

/// Steps `level` headless for `ticks` ticks and writes one rendered frame to `out`.
fn render_frame(level: &Level, table: MaterialTable, ticks: u64, out: &Path, size: &str) -> ExitCode {
    let Some(size) = parse_size(size) else {
        eprintln!("magmaflow render-frame: --size {size:?} is not WIDTHxHEIGHT (for example 1280x720)");
        return ExitCode::from(2);
    };
    let mut renderer = match Renderer::new_headless(size) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("magmaflow render-frame: {e}");
            return ExitCode::FAILURE;
        }
    };
    let mut game = Game::new(level, table);
    let mut scenes = SceneBuilder::default();
    // The last few ticks are drawn too, so image lag and refraction feedback have the history
    // they have in the window; only the final frame is read back.
    let warm_from = ticks.saturating_sub(RENDER_FRAME_HISTORY);
    for tick in 0..ticks {
        game.step(InputFrame::NEUTRAL);
        if tick >= warm_from && tick + 1 < ticks {
            match renderer.headless_view() {
                Ok(view) => renderer.render(&scenes.build(&mut game, 1.0), &view),
                Err(e) => {
                    eprintln!("magmaflow render-frame: {e}");
                    return ExitCode::FAILURE;
                }
            }
        }
    }
    let rgba = renderer.render_to_rgba(&scenes.build(&mut game, 1.0));
    match rgba.and_then(|rgba| write_png(out, size[0], size[1], &rgba)) {
        Ok(()) => {
            println!(
                "{}: tick {} rendered to {} ({}x{})",
                level.source,
                game.tick(),
                out.display(),
                size[0],
                size[1]
            );
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("magmaflow render-frame: {e}");
            ExitCode::FAILURE
        }
    }
}

fn parse_size(text: &str) -> Option<[u32; 2]> {
    let (w, h) = text.split_once(['x', 'X'])?;
    Some([w.trim().parse().ok()?, h.trim().parse().ok()?])
}

/// Opens the window on the title screen, or straight into `level` when one is named (the
/// campaign may then be missing: the level is played on its own).
fn play_window(
    level: Option<&Path>,
    campaign: &Path,
    opts: WindowOptions,
    record: Option<PathBuf>,
    materials: &Materials,
) -> ExitCode {
    let Some(materials) = materials.load() else { return ExitCode::from(2) };
    let campaign = match Campaign::load(campaign, &materials) {
        Ok(c) => c,
        Err(_) if level.is_some() && !campaign.exists() => Campaign { stages: Vec::new() },
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::from(2);
        }
    };
    let level = match level.map(|p| Level::load(p, &materials).map(|l| (l, p))).transpose() {
        Ok(level) => level,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::from(2);
        }
    };
    let data = DataDir::locate();
    let (mut shell, warnings) = Shell::new(ShellOptions { materials, campaign, data, record });
    for w in warnings {
        eprintln!("magmaflow: {w}");
    }
    if let Some((level, path)) = level {
        let stage = shell.campaign().find(path);
        shell.play(level, stage);
    }
    match magmaflow::app::play(shell, opts) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("magmaflow play: {e}");
            ExitCode::FAILURE
        }
    }
}
