//! Starts the real window loop under Xvfb for a few frames: window, surface, fixed-tick loop and
//! a clean exit. Without Xvfb it skips with a message, except under CI=true where it fails.

use std::process::Command;

fn have(cmd: &str) -> bool {
    Command::new("sh").args(["-c", &format!("command -v {cmd}")]).output().is_ok_and(|o| o.status.success())
}

/// Whether xvfb-run is here; without it the test says it skips, and under CI=true fails.
fn xvfb_or_skip() -> bool {
    if have("xvfb-run") {
        return true;
    }
    let msg = "xvfb-run not found: install xvfb (make test does) to run the window smoke test";
    assert!(std::env::var("CI").as_deref() != Ok("true"), "{msg}");
    eprintln!("skipped: {msg}");
    false
}

#[test]
fn play_opens_a_window_renders_frames_and_exits_cleanly() {
    if !xvfb_or_skip() {
        return;
    }
    let out = Command::new("xvfb-run")
        .args([
            "-a",
            "-s",
            "-screen 0 1280x720x24",
            env!("CARGO_BIN_EXE_magmaflow"),
            "play",
            "--frames",
            "30",
        ])
        .arg("levels/02_magma_cave.ron")
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("xvfb-run starts");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "play exited with {:?}:\n{err}", out.status);
    assert!(err.contains("shown 30 frames"), "the loop did not report its frames:\n{err}");
}

#[test]
fn a_replay_plays_in_a_window_from_the_frame_it_seeks_to() {
    if !xvfb_or_skip() {
        return;
    }
    let out = Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 1280x720x24", env!("CARGO_BIN_EXE_magmaflow"), "replay"])
        .args(["tests/replays/01_fly_the_cave.replay", "--seek", "240", "--frames", "20"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("xvfb-run starts");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "replay exited with {:?}:\n{err}", out.status);
    let ticks: u64 = err
        .split("shown 20 frames, ")
        .nth(1)
        .and_then(|rest| rest.split(' ').next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("the loop did not report its frames:\n{err}"));
    assert!(
        (240..=600).contains(&ticks),
        "the replay should start at tick 240 and play on, ended at {ticks}"
    );
}
