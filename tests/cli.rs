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
    for name in common::shipped_level_names() {
        let level = format!("levels/{name}");
        let out = magmaflow(&["check-level", &level]);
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
fn edit_without_a_level_names_what_it_needs_and_exits_2() {
    let out = magmaflow(&["edit"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("name the level file to edit"), "{}", stderr(&out));
}

/// Whether a pixel has the colour of `material` as the renderer draws it.
fn looks_like(material: &str, [r, g, b]: [i32; 3]) -> bool {
    let water = b > r + 60 && b > g + 20;
    match material {
        "water" => water,
        "magma" => r > 180 && r > b + 100 && g > 80,
        "ice" => b > 180 && g > 160 && r > 120,
        _ => r >= b && r - b < 60 && (40..170).contains(&r) && !water,
    }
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
    // The level's materials where the level puts them (the map at a quarter scale): the lake,
    // the magma basin, the ice block on its ledge, and rock at the edge and under the pools.
    let at = |x: usize, y: usize| -> [i32; 3] {
        let i = (y * w as usize + x) * 4;
        [rgba[i] as i32, rgba[i + 1] as i32, rgba[i + 2] as i32]
    };
    let samples = [
        ("water", (60, 150)),
        ("water", (120, 160)),
        ("magma", (240, 158)),
        ("ice", (90, 118)),
        ("rock", (316, 100)),
        ("rock", (90, 178)),
    ];
    for (what, (x, y)) in samples {
        assert!(looks_like(what, at(x, y)), "{what} expected at ({x}, {y}), found {:?}", at(x, y));
    }
    // RUST_LOG reaches the libraries' logs (here wgpu's), each line naming its source.
    let logged = Command::new(env!("CARGO_BIN_EXE_magmaflow"))
        .args([
            "render-frame",
            "levels/01_water_cave.ron",
            "--ticks",
            "1",
            "--out",
            &out_arg,
            "--size",
            "64x36",
        ])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("RUST_LOG", "wgpu_core=debug")
        .output()
        .expect("the magmaflow binary runs");
    assert!(stderr(&logged).contains("[DEBUG wgpu_core::"), "{}", stderr(&logged));
    assert!(!stderr(&logged).contains("[INFO] graphics adapter"), "RUST_LOG chooses: {}", stderr(&logged));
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
    // The scenes against physics at the default setting: a throw on its closed form, a column
    // shorter than its rest packing.
    let row = |scene: &str| rows.as_array().unwrap().iter().find(|r| r["scene"] == scene).cloned();
    let error =
        |scene: &str, k: usize| row(scene).unwrap_or_else(|| panic!("no {scene}"))["errors"][k][1].as_f64();
    assert!(
        error("ballistic, 1/60 s ticks", 0).is_some_and(|e| e < 0.1),
        "{:?}",
        row("ballistic, 1/60 s ticks")
    );
    assert!(error("hydrostatic 100 layers", 1).is_some_and(|e| (-0.5..0.0).contains(&e)));
}

fn stdout(out: &Output) -> String {
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Records `tests/replays/01_fly_the_cave.inputs.ron` on level 1 into `dir/fly.replay`.
fn record_fly(dir: &std::path::Path) -> String {
    let replay = dir.join("fly.replay").display().to_string();
    let out = magmaflow(&[
        "play",
        "--headless",
        "--inputs",
        "tests/replays/01_fly_the_cave.inputs.ron",
        "--ticks",
        "300",
        "--record",
        &replay,
        "levels/01_water_cave.ron",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(stderr(&out).contains("ticks per second"), "play reports its real-time factor: {}", stderr(&out));
    replay
}

#[test]
fn a_recorded_replay_verifies_and_a_changed_hash_is_named() {
    let dir = common::scratch("verify");
    let replay = record_fly(&dir);
    let text = std::fs::read_to_string(&replay).unwrap();
    assert_eq!(
        text.lines().filter(|l| l.starts_with("h ")).count(),
        5,
        "a checkpoint every 60 frames:\n{text}"
    );
    assert!(text.lines().rev().nth(1).unwrap().starts_with("end 300 "), "{text}");
    assert!(
        !std::path::Path::new(&format!("{replay}.part")).exists(),
        "the .part file is renamed into place"
    );

    let out = magmaflow(&["replay", &replay, "--headless", "--verify"]);
    assert!(out.status.success(), "{}{}", stdout(&out), stderr(&out));
    assert!(stdout(&out).contains("verified 6 checkpoints over 300 frames"), "{}", stdout(&out));
    assert!(!stderr(&out).contains("ETA"), "no progress bar on a pipe: {}", stderr(&out));

    // The recorded result changed (a rescue that did not happen): verify says so.
    assert!(text.lines().last().unwrap().starts_with("result {\"outcome\":\"Playing\""), "{text}");
    let claimed = dir.join("claimed.replay");
    std::fs::write(&claimed, text.replace("\"rescued\":0", "\"rescued\":1")).unwrap();
    let out = magmaflow(&["replay", claimed.to_str().unwrap(), "--headless", "--verify"]);
    assert_eq!(out.status.code(), Some(1), "{}", stdout(&out));
    assert!(stdout(&out).contains("the result differs: recorded LevelResult"), "{}", stdout(&out));

    // The third checkpoint's hash changed: verify names it and the last good one, and says
    // this build agrees with itself at 1 thread (so the recording is what changed).
    let line = text.lines().filter(|l| l.starts_with("h ")).nth(2).unwrap();
    let bad = dir.join("bad.replay");
    std::fs::write(&bad, text.replace(line, "h 0123456789abcdef")).unwrap();
    let out = magmaflow(&["replay", bad.to_str().unwrap(), "--headless", "--verify"]);
    assert_eq!(out.status.code(), Some(1), "{}", stdout(&out));
    let said = stdout(&out);
    assert!(
        said.contains("checkpoint at frame 180 differs")
            && said.contains("the last good checkpoint is frame 120"),
        "{said}"
    );
    assert!(said.contains("the same states at") && said.contains("from frame 120 to 180"), "{said}");
}

#[test]
fn bad_replays_exit_2_with_one_line_naming_the_file() {
    let dir = common::scratch("bad-replays");
    let replay = record_fly(&dir);
    let text = std::fs::read_to_string(&replay).unwrap();
    let cases = [
        (
            "truncated.replay",
            text.lines().take(4).collect::<Vec<_>>().join("\n"),
            "ends before the header's `level_hash`",
        ),
        ("foreign.replay", "\u{89}PNG\r\n".to_string(), "not a magmaflow replay"),
        (
            "newer.replay",
            text.replacen("magmaflow-replay 1", "magmaflow-replay 9", 1),
            "newer than this build reads",
        ),
        ("corrupt.replay", text.replacen("r 0 0 0 0 0 0", "r 0 0 0 zz 0 0", 1), "aim_x \"zz\""),
        (
            "other-level.replay",
            text.replacen("levels/01_water_cave.ron", "levels/02_magma_cave.ron", 1),
            "the level levels/02_magma_cave.ron changed since recording",
        ),
    ];
    for (name, body, want) in cases {
        let path = dir.join(name);
        std::fs::write(&path, body).unwrap();
        let out = magmaflow(&["replay", path.to_str().unwrap(), "--headless", "--verify"]);
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{name}: {err}");
        assert!(err.starts_with(&path.display().to_string()) && err.contains(want), "{name}: {err}");
        assert!(!err.contains("panicked"), "{name}: {err}");
    }
    // --force plays the replay on the changed level anyway, without verifying.
    let path = dir.join("other-level.replay");
    let out = magmaflow(&["replay", path.to_str().unwrap(), "--headless", "--verify", "--force"]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("playing anyway, not verifying")
            && stdout(&out).contains("played over 300 frames")
    );
}

#[test]
fn a_snapshot_resumes_a_replay_and_the_sync_test_and_trace_run() {
    let dir = common::scratch("snapshot");
    let replay = record_fly(&dir);
    let snap = dir.join("at137.snap").display().to_string();
    let out = magmaflow(&["replay", &replay, "--headless", "--verify", "--snapshot-at", "137", &snap]);
    assert!(out.status.success(), "{}", stderr(&out));
    let out =
        magmaflow(&["replay", &replay, "--headless", "--verify", "--from-snapshot", &snap, "--stats-json"]);
    assert!(out.status.success(), "{}{}", stdout(&out), stderr(&out));
    assert!(stdout(&out).contains("verified 4 checkpoints over 300 frames"), "{}", stdout(&out));

    let trace = dir.join("trace.jsonl").display().to_string();
    let out = magmaflow(&[
        "replay",
        &replay,
        "--headless",
        "--verify",
        "--synctest",
        "2",
        "--trace",
        &trace,
        "--every",
        "100",
    ]);
    assert!(out.status.success(), "{}{}", stdout(&out), stderr(&out));
    let lines: Vec<serde_json::Value> =
        std::fs::read_to_string(&trace).unwrap().lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(lines.iter().map(|l| l["tick"].as_u64().unwrap()).collect::<Vec<_>>(), [100, 200, 300]);
    // The spring's 600 on the pool's 5,405; what the missiles' blasts boiled is steam now.
    let count = |m: &str| lines[2]["particles"]["by_material"][m]["count"].as_u64().unwrap();
    assert_eq!(count("water") + count("steam"), 5405 + 600);
    assert!(count("steam") > 0, "the missiles fired into the lake boil some of it");
    assert_eq!(lines[2]["entities"][1]["kind"], "ship");

    let damaged = dir.join("damaged.snap");
    let mut bytes = std::fs::read(&snap).unwrap();
    bytes.truncate(bytes.len() / 2);
    std::fs::write(&damaged, bytes).unwrap();
    let out = magmaflow(&["replay", &replay, "--headless", "--from-snapshot", damaged.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("damaged or truncated"), "{}", stderr(&out));
}

#[test]
fn a_replay_folder_prints_a_line_per_case_a_summary_and_junit() {
    let dir = common::scratch("corpus");
    let replay = record_fly(&dir);
    std::fs::write(
        dir.join("fly.expect.ron"),
        "(checks: [(stat: \"particles.by_material.water.count\", min: 99999)])",
    )
    .unwrap();
    let junit = dir.join("junit.xml").display().to_string();
    let out = magmaflow(&["replay", "--verify", dir.to_str().unwrap(), "--junit", &junit]);
    assert_eq!(out.status.code(), Some(1), "{}", stdout(&out));
    let said = stdout(&out);
    assert!(
        said.contains("FAIL fly: particles.by_material.water.count is ")
            && said.contains(" at the end, expected 99999..="),
        "{said}"
    );
    assert!(stdout(&out).contains("replays: 0 passed, 1 failed"));
    assert!(std::fs::read_to_string(&junit).unwrap().contains("failures=\"1\""));
    // Re-recording never hides a failing expectation: the replay is left as it was.
    let before = std::fs::read_to_string(&replay).unwrap();
    let out = magmaflow(&["replay", "--rehash", dir.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    assert!(stdout(&out).contains("not re-recorded, its expectations fail"), "{}", stdout(&out));
    assert_eq!(std::fs::read_to_string(&replay).unwrap(), before);
}

#[test]
fn options_that_do_nothing_in_a_mode_are_refused() {
    let out = magmaflow(&["play", "--ticks", "5", "levels/01_water_cave.ron"]);
    assert_eq!(out.status.code(), Some(2), "--ticks without --headless: {}", stderr(&out));
    let out = magmaflow(&["play", "--headless", "--frames", "5", "levels/01_water_cave.ron"]);
    assert_eq!(out.status.code(), Some(2), "--frames with --headless: {}", stderr(&out));
    let out = magmaflow(&["replay", "tests/replays/01_fly_the_cave.replay", "--verify"]);
    assert_eq!(out.status.code(), Some(2), "--verify in a window: {}", stderr(&out));
    assert!(stderr(&out).contains("--verify needs --headless"), "{}", stderr(&out));
    let out = magmaflow(&["replay", "--verify", "tests/replays", "--until", "5"]);
    assert_eq!(out.status.code(), Some(2), "--until on a folder: {}", stderr(&out));
    assert!(stderr(&out).contains("--until plays one replay"), "{}", stderr(&out));
    // A sync test longer than the replay would check nothing: it fails instead.
    let case = "tests/replays/05_missile_sets_off_a_chain.replay";
    let out = magmaflow(&["replay", case, "--headless", "--synctest", "1000"]);
    assert_eq!(out.status.code(), Some(1), "{}", stdout(&out));
    assert!(
        stdout(&out).contains("the sync test's 1000 frames are more than the 300 played"),
        "{}",
        stdout(&out)
    );
}

#[test]
fn check_level_names_format_2s_impossible_goals_and_calls_format_1_a_sandbox() {
    let out = magmaflow(&["check-level", &write_level("sandbox.ron", GOOD)]);
    assert!(stdout(&out).contains("format 1: a sandbox with no goal"), "{}", stdout(&out));
    let v2 = GOOD.replace("version: 1", "version: 2");
    let cases = [
        (
            "no-exit.ron",
            v2.replace(
                "ship_start: (32, 20),",
                "ship_start: (32, 20),\n    entities: [Survivor(pos: (20, 50))],",
            ),
            ":10:15: entities: a format-2 level needs an Exit",
        ),
        (
            "in-rock.ron",
            v2.replace(
                "ship_start: (32, 20),",
                "ship_start: (32, 20),\n    entities: [Exit(pos: (10, 20)), Survivor(pos: (20, 62))],",
            ),
            ":10:51: entities[1].pos: (20, 62) is inside a wall",
        ),
        (
            "outside.ron",
            v2.replace(
                "ship_start: (32, 20),",
                "ship_start: (32, 20),\n    entities: [Exit(pos: (10, 99))],",
            ),
            ":10:26: entities[0].pos: (10, 99) is outside the map",
        ),
        (
            "v1-entities.ron",
            GOOD.replace(
                "ship_start: (32, 20),",
                "ship_start: (32, 20),\n    entities: [Exit(pos: (10, 20))],",
            ),
            ":10:15: entities: entities need format 2",
        ),
    ];
    for (name, text, want) in cases {
        let path = write_level(name, &text);
        let out = magmaflow(&["check-level", &path]);
        assert_eq!(out.status.code(), Some(2), "{name}: {}", stdout(&out));
        assert!(stderr(&out).contains(&format!("{path}{want}")), "{name}: {}", stderr(&out));
    }
}

#[test]
fn every_subcommand_takes_a_material_table_validated_like_a_level() {
    let shipped = std::fs::read_to_string(common::repo_path("assets/materials.ron")).unwrap();
    // A tuned table loads: the level checks against it and plays with it.
    let tuned = write_level(
        "tuned.ron",
        &shipped
            .replace("mass: 1.5,\n         wall_friction: 0.15", "mass: 1.5,\n         wall_friction: 0.25"),
    );
    assert_ne!(std::fs::read_to_string(&tuned).unwrap(), shipped, "the magma was tuned");
    let out = magmaflow(&["check-level", "levels/02_magma_cave.ron", "--materials", &tuned]);
    assert!(out.status.success(), "{}", stderr(&out));
    let out =
        magmaflow(&["play", "--headless", "--ticks", "2", "--materials", &tuned, "levels/02_magma_cave.ron"]);
    assert!(out.status.success(), "{}", stderr(&out));
    // A replay on a level whose magma changed no longer verifies; one on a level without magma
    // still does.
    let verify = |case: &str| magmaflow(&["replay", "--materials", &tuned, "--headless", "--verify", case]);
    let out = verify("tests/replays/02_magma_meets_water.replay");
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("the level's materials changed since recording"), "{}", stderr(&out));
    let out = verify("tests/replays/01_fly_the_cave.replay");
    assert!(out.status.success(), "{}", stderr(&out));
    // A bad table is reported at its file, line, material and field, exit 2, on each command.
    let bad = write_level("bad_materials.ron", &shipped.replacen("radius: 2.0", "radius: -2.0", 1));
    let want = format!("{bad}:6: material `water`, field `radius`:");
    for args in [
        vec!["check-level", "levels/01_water_cave.ron"],
        vec!["play", "--headless", "--ticks", "1", "levels/01_water_cave.ron"],
        vec!["replay", "--headless", "tests/replays/01_fly_the_cave.replay"],
        vec!["render-frame", "levels/01_water_cave.ron", "--out", "/nonexistent/x.png"],
        vec!["bench", "game"],
    ] {
        let out = magmaflow(&[&args[..], &["--materials", &bad]].concat());
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
        assert!(stderr(&out).starts_with(&want), "{args:?}: {}", stderr(&out));
    }
    let out = magmaflow(&["check-level", "levels/01_water_cave.ron", "--materials", "/nonexistent/m.ron"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).starts_with("/nonexistent/m.ron: cannot read"), "{}", stderr(&out));
}

#[test]
fn validate_checks_a_headless_run_and_is_refused_without_headless() {
    let out = magmaflow(&["play", "--headless", "--validate", "--ticks", "60", "levels/02_magma_cave.ron"]);
    assert!(out.status.success(), "level 2's first second is valid: {}", stderr(&out));
    let out = magmaflow(&[
        "replay",
        "--headless",
        "--validate",
        "tests/replays/05_missile_sets_off_a_chain.replay",
    ]);
    assert!(out.status.success(), "a chain of explosions is valid: {}", stderr(&out));
    for args in
        [vec!["play", "--validate", "levels/01_water_cave.ron"], vec!["replay", "--validate", "x.replay"]]
    {
        let out = magmaflow(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(stderr(&out).contains("--headless"), "{args:?}: {}", stderr(&out));
    }
}
