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

/// `magmaflow ARGS` on a 1280x720 Xvfb screen, run in the repository.
fn under_xvfb(args: &[&str]) -> Command {
    let mut cmd = Command::new("xvfb-run");
    cmd.args(["-a", "-s", "-screen 0 1280x720x24", env!("CARGO_BIN_EXE_magmaflow")]).args(args);
    cmd.current_dir(env!("CARGO_MANIFEST_DIR"));
    cmd
}

/// The share of `points` of a screenshot that are egui's dark neutral panel grey.
fn grey_share(shot: &std::path::Path, points: impl Iterator<Item = (u32, u32)>) -> f32 {
    let (w, _, rgba) = magmaflow::render::read_png(shot).expect("the screenshot is a PNG");
    let grey = |&(x, y): &(u32, u32)| {
        let i = ((y * w + x) * 4) as usize;
        let (r, g, b) = (rgba[i] as i32, rgba[i + 1] as i32, rgba[i + 2] as i32);
        (r - g).abs() <= 3 && (g - b).abs() <= 3 && (20..=90).contains(&g)
    };
    let points: Vec<(u32, u32)> = points.collect();
    points.iter().filter(|p| grey(p)).count() as f32 / points.len() as f32
}

/// A data folder of the test's own, so a run never touches the player's.
fn data_dir(test: &str) -> std::path::PathBuf {
    std::env::temp_dir().join(format!("magmaflow-window-{test}-{}", std::process::id()))
}

#[test]
fn the_title_screen_opens_the_level_select_from_scripted_input_and_screenshots_it() {
    if !xvfb_or_skip() {
        return;
    }
    let dir = data_dir("title");
    std::fs::create_dir_all(&dir).unwrap();
    let script = dir.join("menu.inputs.ron");
    std::fs::write(&script, "[(frames: 5), (frames: 2, buttons: [Fire]), (frames: 3)]").unwrap();
    let shot = dir.join("level-select.png");
    let out = under_xvfb(&["play", "--frames", "20"])
        .arg("--inputs")
        .arg(&script)
        .arg("--screenshot")
        .arg(&shot)
        .env("MAGMAFLOW_DATA_DIR", &dir)
        .output()
        .expect("xvfb-run starts");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "play exited with {:?}:\n{err}", out.status);
    let (w, h, _) = magmaflow::render::read_png(&shot).expect("the screenshot is a PNG");
    assert_eq!((w, h), (1280, 720));
    // The menu's panel is egui's dark neutral grey, opaque, over the middle of the picture
    // (the cave behind is blue-black and the rock brown).
    let patch = (0..40).flat_map(|dy| (0..100).map(move |dx| (w / 2 - 50 + dx, h / 2 - 20 + dy)));
    let share = grey_share(&shot, patch);
    assert!(share > 0.6, "no menu panel in the middle: {:.0} % grey", share * 100.0);
}

#[test]
fn play_opens_a_window_renders_frames_and_exits_cleanly() {
    if !xvfb_or_skip() {
        return;
    }
    let out = under_xvfb(&["play", "--frames", "30", "levels/02_magma_cave.ron"])
        .env("MAGMAFLOW_DATA_DIR", data_dir("level"))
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
    let out =
        under_xvfb(&["replay", "tests/replays/01_fly_the_cave.replay", "--seek", "240", "--frames", "20"])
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

#[test]
fn the_editor_opens_its_panel_beside_the_level_and_exits_cleanly() {
    if !xvfb_or_skip() {
        return;
    }
    let dir = data_dir("edit");
    std::fs::create_dir_all(&dir).unwrap();
    let shot = dir.join("editor.png");
    let out = under_xvfb(&["edit", "--frames", "20", "levels/01_water_cave.ron", "--screenshot"])
        .arg(&shot)
        .env("MAGMAFLOW_DATA_DIR", &dir)
        .output()
        .expect("xvfb-run starts");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "edit exited with {:?}:\n{err}", out.status);
    let (w, h, _) = magmaflow::render::read_png(&shot).expect("the screenshot is a PNG");
    let share = |x0: u32, x1: u32| {
        let columns = (x0..x1).step_by(4);
        grey_share(&shot, columns.flat_map(|x| (0..h).step_by(4).map(move |y| (x, y))))
    };
    let panel = share(w - 280, w);
    let level = share(0, w - 320);
    assert!(panel > 0.6, "no tool panel on the right: {:.0} % grey", panel * 100.0);
    assert!(level < 0.3, "the level is not drawn left of the panel: {:.0} % grey", level * 100.0);
}
