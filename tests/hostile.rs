//! Inputs that once broke a reader (`tests/hostile/`, one folder per reader), each refused now
//! with the error beside it in `NAME.expect`, exit 2: levels through `check-level`, material
//! tables through `--materials`, replays through `replay --verify`, snapshots through
//! `replay --from-snapshot`. A new one joins by its file and its `.expect`.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

/// The command that reads `input`, by the folder it lies in.
fn reader(kind: &str, input: &Path) -> Command {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_magmaflow"));
    cmd.current_dir(common::repo_path("")).env("RUST_LOG", "off");
    let level = "levels/01_water_cave.ron";
    let replay = "tests/replays/12_switch_turns_a_magnet_on.replay";
    match kind {
        "levels" => cmd.arg("check-level").arg(input),
        "materials" => cmd.arg("check-level").arg("--materials").arg(input).arg(level),
        "replays" => cmd.args(["replay", "--headless", "--verify"]).arg(input),
        "snapshots" => cmd.args(["replay", "--headless", "--from-snapshot"]).arg(input).arg(replay),
        other => panic!("tests/hostile/{other}: no reader for this folder"),
    };
    cmd
}

/// Every input under `tests/hostile/` with its folder, relative to the repository.
fn inputs() -> Vec<(String, PathBuf)> {
    let root = common::repo_path("tests/hostile");
    let mut out = Vec::new();
    for kind in std::fs::read_dir(&root).expect("tests/hostile is there") {
        let kind = kind.unwrap().path();
        for file in std::fs::read_dir(&kind).unwrap() {
            let file = file.unwrap().path();
            if file.extension().is_some_and(|e| e != "expect") {
                let name = kind.file_name().unwrap().to_string_lossy().into_owned();
                out.push((name, file.strip_prefix(common::repo_path("")).unwrap().to_path_buf()));
            }
        }
    }
    out.sort();
    out
}

#[test]
fn every_input_that_once_broke_a_reader_gets_its_error_and_exit_2() {
    let all = inputs();
    for kind in ["levels", "materials", "replays", "snapshots"] {
        assert!(all.iter().any(|(k, _)| k == kind), "tests/hostile/{kind} holds nothing");
    }
    for (kind, input) in all {
        let expect = std::fs::read_to_string(common::repo_path("").join(input.with_extension("expect")))
            .unwrap_or_else(|_| panic!("{} has no .expect beside it", input.display()));
        let out = reader(&kind, &input).output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{}: {stderr}", input.display());
        assert_eq!(stderr.trim_end(), expect.trim_end(), "{}", input.display());
    }
}
