//! The command line as a user meets it: check-level's messages and exit codes, headless play's
//! JSON, and a clear message (not a panic) where there is no display.

mod common;

use std::process::{Command, Output};

fn magmaflow(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_magmaflow"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("the magmaflow binary runs")
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn write_level(name: &str, text: &str) -> String {
    let dir = std::env::temp_dir().join(format!("magmaflow-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.display().to_string()
}

const GOOD: &str = "(\n    version: 1,\n    name: \"t\",\n    size: (64, 64),\n    base: Open,\n    walls: [\n        Solid(points: [(0, 60), (64, 60), (64, 64), (0, 64)]),\n    ],\n    ship_start: (32, 20),\n)\n";

#[test]
fn shipped_levels_pass_check_level() {
    for level in ["levels/01_water_cave.ron", "levels/02_magma_cave.ron"] {
        let out = magmaflow(&["check-level", level]);
        assert!(out.status.success(), "{level}: {}", stderr(&out));
        assert!(String::from_utf8_lossy(&out.stdout).contains("ok"));
    }
}

#[test]
fn an_unknown_field_is_reported_with_file_line_column_and_path() {
    let text = GOOD.replace("    ship_start: (32, 20),", "    ship_start: (32, 20),\n    colour: 3,");
    let path = write_level("unknown_field.ron", &text);
    let out = magmaflow(&["check-level", &path]);
    assert_eq!(out.status.code(), Some(2));
    let err = stderr(&out);
    assert!(err.starts_with(&format!("{path}:10:5: colour: ")), "{err}");
    assert!(err.contains("Unexpected field named `colour`"), "{err}");
}

#[test]
fn nan_and_out_of_map_positions_are_each_reported_at_their_field() {
    let text = GOOD
        .replace("(0, 60), (64, 60)", "(0, 60), (NaN, 60)")
        .replace("ship_start: (32, 20)", "ship_start: (32, 99)");
    let path = write_level("bad_numbers.ron", &text);
    let out = magmaflow(&["check-level", &path]);
    assert_eq!(out.status.code(), Some(2));
    let err = stderr(&out);
    assert!(
        err.contains(&format!("{path}:7:34: walls[0].points[1][0]: NaN is not a finite number")),
        "{err}"
    );
    assert!(err.contains(&format!("{path}:9:17: ship_start: (32, 99) is outside the map")), "{err}");
    assert_eq!(err.lines().count(), 2, "exactly the two problems: {err}");
}

#[test]
fn a_syntax_error_and_a_missing_file_exit_2_without_a_panic() {
    let path = write_level("syntax.ron", "(\n    version: 1,\n    name: \"t\"\n    size: (64, 64),\n)");
    let out = magmaflow(&["check-level", &path]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).starts_with(&format!("{path}:4:")), "{}", stderr(&out));
    let out = magmaflow(&["check-level", "/nonexistent/level.ron"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("cannot read"));
    assert!(!stderr(&out).contains("panicked"));
}

#[test]
fn headless_play_prints_stats_json() {
    let out =
        magmaflow(&["play", "--headless", "--ticks", "600", "--stats-json", "levels/01_water_cave.ron"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).expect("stdout is one JSON object");
    assert_eq!(json["tick"], 600);
    let hash = json["state_hash"].as_str().unwrap();
    assert_eq!(hash.len(), 16);
    assert!(u64::from_str_radix(hash, 16).is_ok());
    assert_eq!(json["nonfinite"], 0);
    assert!(json["particles"]["total"].is_u64());
    // The same run twice gives the same hash.
    let again =
        magmaflow(&["play", "--headless", "--ticks", "600", "--stats-json", "levels/01_water_cave.ron"]);
    let again: serde_json::Value = serde_json::from_slice(&again.stdout).unwrap();
    assert_eq!(again["state_hash"], json["state_hash"]);
}

#[test]
fn play_without_a_display_says_so_and_suggests_headless() {
    let out = Command::new(env!("CARGO_BIN_EXE_magmaflow"))
        .args(["play", "levels/01_water_cave.ron"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .env_remove("WAYLAND_SOCKET")
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = stderr(&out);
    assert!(err.contains("no display found") && err.contains("--headless"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn subcommands_not_built_yet_say_so_and_exit_2() {
    let out = magmaflow(&["edit"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("not implemented yet"));
}

#[test]
fn render_frame_writes_a_png_of_the_level() {
    let out_path = std::env::temp_dir().join(format!("magmaflow-frame-{}.png", std::process::id()));
    let out_arg = out_path.display().to_string();
    let out = magmaflow(&[
        "render-frame",
        "levels/02_magma_cave.ron",
        "--ticks",
        "90",
        "--out",
        &out_arg,
        "--size",
        "320x180",
    ]);
    if !out.status.success() && stderr(&out).contains("no GPU adapter") {
        assert!(std::env::var("CI").as_deref() != Ok("true"), "CI=true but no adapter: {}", stderr(&out));
        eprintln!("skipped: {}", stderr(&out));
        return;
    }
    assert!(out.status.success(), "{}", stderr(&out));
    let (w, h, rgba) = magmaflow::render::read_png(&out_path).expect("a readable PNG");
    assert_eq!((w, h), (320, 180));
    // Walls, water and magma: the picture has many distinct colours, not a blank target.
    let mut colours: Vec<&[u8]> = rgba.chunks_exact(4).collect();
    colours.sort();
    colours.dedup();
    assert!(colours.len() > 500, "only {} distinct colours", colours.len());
    let bad = magmaflow(&["render-frame", "levels/02_magma_cave.ron", "--out", &out_arg, "--size", "wide"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(stderr(&bad).contains("WIDTHxHEIGHT"));
}

#[test]
fn bench_sim_runs_the_particle_counts_asked_for() {
    let out = magmaflow(&["bench", "sim", "--quick", "--threads", "1", "--particles", "1500,2500", "--json"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let rows: serde_json::Value = serde_json::from_slice(&out.stdout).expect("a JSON array");
    let sizes = |scene: &str| -> Vec<u64> {
        let rows = rows.as_array().expect("an array").iter().filter(|r| r["scene"] == scene);
        rows.map(|r| r["particles"].as_u64().expect("a count")).collect()
    };
    // The scenes are built to about the size asked (the dam break's block rounds up a little).
    for scene in ["dam_break", "column"] {
        let got = sizes(scene);
        assert_eq!(got.len(), 2, "{scene}: {got:?}");
        for (n, want) in got.iter().zip([1500u64, 2500]) {
            assert!(n.abs_diff(want) * 20 < want, "{scene}: {n} particles for {want}");
        }
    }
    assert!(rows.as_array().unwrap().iter().all(|r| r["threads"] == 1));
}
