//! `magmaflow edit LEVEL`: the stage editor in a window (a file that does not exist yet starts
//! a blank level saved there), or its commands run headless (`--apply COMMANDS.ron`, `--save
//! OUT.ron`).

use magmaflow::app::WindowOptions;
use magmaflow::editor::{self, Command, Editor, Session};
use magmaflow::level::{Level, Problems, locate};
use magmaflow::sim::MaterialTable;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct EditArgs {
    /// The level to edit.
    level: Option<PathBuf>,
    /// Apply this RON list of editor commands headless, in order, e.g.
    /// `[Move(target: Entity(0), to: (400, 660)), Delete(Pool(1)), Undo]`.
    #[arg(long, value_name = "COMMANDS", requires = "level")]
    apply: Option<PathBuf>,
    /// Save the level (after `--apply`) to this file, as RON that `check-level` accepts; an
    /// invalid layout is refused and nothing is written.
    #[arg(long, value_name = "FILE", requires = "level")]
    save: Option<PathBuf>,
    /// Windowed: exit after this many frames (smoke tests).
    #[arg(long)]
    frames: Option<u64>,
    /// Windowed: write the last of `--frames` frames to this PNG.
    #[arg(long, value_name = "FILE", requires = "frames")]
    screenshot: Option<PathBuf>,
}

pub fn run(args: EditArgs, materials: &MaterialTable) -> ExitCode {
    let Some(path) = args.level.as_deref() else {
        eprintln!("magmaflow edit: name the level file to edit (one that does not exist starts a new level)");
        return ExitCode::from(2);
    };
    if args.apply.is_none() && args.save.is_none() {
        return window(
            path,
            materials,
            WindowOptions { max_frames: args.frames, screenshot: args.screenshot, inputs: Vec::new() },
        );
    }
    let level = match Level::load(path, materials) {
        Ok(level) => level,
        Err(e) => {
            eprint!("{e}");
            return ExitCode::from(2);
        }
    };
    let mut editor = Editor::new(level.file);
    if let Some(commands) = &args.apply
        && let Err(e) = apply(&mut editor, commands)
    {
        eprintln!("{e}");
        return ExitCode::from(2);
    }
    let check_only = args.save.is_none();
    let out = args.save.unwrap_or_else(|| path.to_path_buf());
    if check_only {
        // `--apply` alone only checks what the commands make.
        return match Level::parse(&editor::to_ron(editor.level()), &out.display().to_string(), materials) {
            Ok(_) => ExitCode::SUCCESS,
            Err(e) => {
                eprint!("{e}");
                ExitCode::from(2)
            }
        };
    }
    match editor::save(&out, editor.level(), materials) {
        Ok(()) => {
            log::info!("saved {}", out.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprint!("{e}");
            ExitCode::from(2)
        }
    }
}

/// The editor window on the level at `path`, or on a blank level to be saved there.
fn window(path: &Path, materials: &MaterialTable, opts: WindowOptions) -> ExitCode {
    let session = if path.exists() {
        Session::open(path, materials.clone())
    } else {
        Ok(Session::blank(path, materials.clone()))
    };
    let session = match session {
        Ok(session) => session,
        Err(e) => {
            eprint!("{}", e.trim_end());
            eprintln!();
            return ExitCode::from(2);
        }
    };
    match magmaflow::app::edit(session, opts) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("magmaflow edit: {e}");
            ExitCode::from(1)
        }
    }
}

/// Runs the command list in `file`; the first that fails is named at its line.
fn apply(editor: &mut Editor, file: &Path) -> Result<(), String> {
    let source = file.display().to_string();
    let text = magmaflow::files::read_bounded(file, magmaflow::level::MAX_LEVEL_BYTES)
        .map_err(|e| format!("{source}: cannot read: {e}"))?;
    let locations = locate(&text);
    let commands: Vec<Command> = ron::Options::default().from_str(&text).map_err(|e| {
        format!("{source}:{}:{}: {}", e.span.start.line.max(1), e.span.start.col.max(1), e.code)
    })?;
    for (i, cmd) in commands.iter().enumerate() {
        if let Err(reason) = editor.run(cmd) {
            let mut problems = Problems::new(&source, &locations);
            problems.push(&format!("[{i}]"), reason);
            return Err(problems.fail().to_string().trim_end().to_string());
        }
    }
    Ok(())
}
