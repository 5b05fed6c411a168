//! The game around the levels, driven headless through the same `InputFrame`s a player's pad
//! gives: the level select and what completing a level opens, the pause menu, the end-of-level
//! screen and its saved replay, the settings screen, and the progress and settings files.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::{materials, repo_path};
use magmaflow::front::{
    Campaign, DataDir, Progress, Screen, Settings, Shell, ShellOptions, load_or_default, save,
};
use magmaflow::game::{Game, LevelResult, Outcome};
use magmaflow::input::{InputFrame, button};
use magmaflow::level::EntitySpec;
use winit::keyboard::KeyCode;

const HOP: &str = "tests/levels/campaign/campaign.ron";

/// An empty data folder of the test's own.
fn data_dir(test: &str) -> DataDir {
    let dir = std::env::temp_dir().join(format!("magmaflow-front-{test}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    DataDir::at(dir)
}

fn campaign(path: &str) -> Campaign {
    Campaign::load(&repo_path(path), &materials()).unwrap_or_else(|e| panic!("{path}:\n{e}"))
}

fn shell(data: &DataDir) -> (Shell, Vec<String>) {
    Shell::new(ShellOptions {
        materials: materials(),
        campaign: campaign(HOP),
        data: Some(data.clone()),
        record: None,
    })
}

fn frame(buttons: u16) -> InputFrame {
    InputFrame { buttons, ..InputFrame::NEUTRAL }
}

/// A press and its release, as a player's tap.
fn press(shell: &mut Shell, buttons: u16) {
    shell.tick(frame(buttons));
    shell.tick(InputFrame::NEUTRAL);
}

fn stick(shell: &mut Shell, x: i8, y: i8) {
    shell.tick(InputFrame { move_x: x, move_y: y, ..InputFrame::NEUTRAL });
    shell.tick(InputFrame::NEUTRAL);
}

fn down(shell: &mut Shell, times: usize) {
    (0..times).for_each(|_| stick(shell, 0, 127));
}

fn confirm(shell: &mut Shell) {
    press(shell, button::FIRE);
}

/// From the title screen, through the level select, into the first (open) level.
fn start_the_first_hop(shell: &mut Shell) {
    confirm(shell);
    confirm(shell);
    assert_eq!((shell.screen(), shell.level_name()), (Screen::Playing, "Hop"));
}

/// Flies a hop level: down onto the survivor with the claw, then right past the gem into the
/// exit. Returns the ticks it took.
fn fly_the_hop(shell: &mut Shell) -> usize {
    let grab = InputFrame { move_y: 127, buttons: button::GRAB, ..InputFrame::NEUTRAL };
    let right = InputFrame { move_x: 127, ..InputFrame::NEUTRAL };
    let route = std::iter::repeat_n(grab, 40).chain(std::iter::repeat_n(right, 400));
    for (i, f) in route.enumerate() {
        shell.tick(f);
        if shell.screen() == Screen::Ended {
            shell.tick(InputFrame::NEUTRAL);
            return i + 1;
        }
    }
    panic!("the hop was not completed: {:?}", shell.view());
}

fn hash_now(shell: &mut Shell) -> (u64, u64) {
    let game = shell.game_mut().expect("a game on screen");
    (game.tick(), game.state_hash())
}

fn fresh_hop_hash() -> u64 {
    Game::new(&campaign(HOP).stages[0].level, materials()).state_hash()
}

fn files_in(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .map(|d| d.map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect())
        .unwrap_or_default();
    names.sort();
    names
}

#[test]
fn completing_the_first_level_opens_the_second_and_keeps_its_best() {
    let data = data_dir("unlock");
    let (mut shell, warnings) = shell(&data);
    assert!(warnings.is_empty(), "{warnings:?}");
    assert_eq!(shell.screen(), Screen::Title);
    confirm(&mut shell);
    assert_eq!(shell.screen(), Screen::LevelSelect);
    let view = shell.view();
    assert_eq!(view.focus, 0, "the level select opens on the last open level");
    assert_eq!((view.items[0].1, view.items[1].1), (true, false), "only the first level is open: {view:?}");
    assert!(view.items[1].0.contains("locked: complete Hop and hold 1 gem (you have 0)"), "{view:?}");

    down(&mut shell, 1);
    confirm(&mut shell);
    assert_eq!(shell.screen(), Screen::LevelSelect, "a locked level does not start");
    assert!(shell.view().notice.unwrap().contains("Second hop is locked"));

    stick(&mut shell, 0, -127);
    confirm(&mut shell);
    assert_eq!(shell.screen(), Screen::Playing);
    let ticks = fly_the_hop(&mut shell);
    assert!((60..200).contains(&ticks), "the hop took {ticks} ticks");
    let view = shell.view();
    assert_eq!(view.title, "Level complete");
    assert!(view.lines.contains(&"Rescued 1 of 1, lost 0".to_string()), "{view:?}");
    assert!(view.lines.contains(&"Score 1500".to_string()), "{view:?}");
    assert_eq!(view.items[0], ("Next level: Second hop".to_string(), true), "{view:?}");

    let best = shell.progress().best("01_hop").copied().expect("the hop's best is kept");
    assert_eq!((best.rescued, best.gems, best.score), (1, 1, 1500));
    let (on_disk, warning) = load_or_default::<Progress, _>(&data.progress(), Progress::check);
    assert_eq!((on_disk, warning), (shell.progress().clone(), None), "progress is saved as the level ends");

    confirm(&mut shell);
    assert_eq!((shell.screen(), shell.level_name()), (Screen::Playing, "Second hop"));

    // A new session finds the second level open and the first's best on the level select.
    let (mut again, _) = self::shell(&data);
    confirm(&mut again);
    let view = again.view();
    assert_eq!(view.focus, 1, "{view:?}");
    assert!(view.items[1].1, "the second level is open after a restart of the game: {view:?}");
    assert!(view.items[0].0.contains("best: 1/1 rescued, 1/1 gems"), "{view:?}");
}

#[test]
fn restart_from_the_pause_menu_or_the_pad_resets_the_tick_and_the_state_hash() {
    let data = data_dir("restart");
    let (mut shell, _) = shell(&data);
    confirm(&mut shell);
    shell.tick(frame(button::FIRE));
    let start = fresh_hop_hash();
    assert_eq!(hash_now(&mut shell), (0, start), "a level starts at its start");
    for _ in 0..30 {
        shell.tick(InputFrame { move_x: 127, move_y: -60, ..InputFrame::NEUTRAL });
    }
    press(&mut shell, button::PAUSE);
    assert_eq!(shell.screen(), Screen::Paused);
    let (tick, hash) = hash_now(&mut shell);
    assert_eq!(tick, 30, "the pausing tick does not advance the game");
    assert_ne!(hash, start);
    down(&mut shell, 1);
    assert_eq!(shell.view().items[shell.view().focus].0, "Restart the level");
    shell.tick(frame(button::FIRE));
    assert_eq!(shell.screen(), Screen::Playing);
    assert_eq!(hash_now(&mut shell), (0, start), "the pause menu's restart");

    for _ in 0..20 {
        shell.tick(InputFrame { move_x: 127, ..InputFrame::NEUTRAL });
    }
    shell.tick(frame(button::RESTART));
    assert_eq!(hash_now(&mut shell), (0, start), "the pad's restart button");
}

#[test]
fn the_pause_menu_resumes_goes_back_to_the_level_select_and_quits() {
    let data = data_dir("pause");
    let (mut shell, _) = shell(&data);
    start_the_first_hop(&mut shell);
    (0..10).for_each(|_| _ = shell.tick(InputFrame::NEUTRAL));
    press(&mut shell, button::PAUSE);
    assert_eq!(shell.screen(), Screen::Paused);
    assert!(shell.game_mut().unwrap().paused());
    let paused_at = hash_now(&mut shell);
    (0..10).for_each(|_| _ = shell.tick(InputFrame { move_x: 127, ..InputFrame::NEUTRAL }));
    assert_eq!(hash_now(&mut shell), paused_at, "menu input does not reach a paused game");

    press(&mut shell, button::PAUSE);
    assert_eq!(shell.screen(), Screen::Playing, "pause again resumes");
    assert!(hash_now(&mut shell).0 > paused_at.0);

    shell.focus_lost();
    assert_eq!(shell.screen(), Screen::Paused, "losing focus pauses");
    confirm(&mut shell);
    assert_eq!(shell.screen(), Screen::Playing, "confirm on Resume");

    press(&mut shell, button::PAUSE);
    down(&mut shell, 2);
    confirm(&mut shell);
    assert_eq!(shell.screen(), Screen::LevelSelect);
    assert_eq!(files_in(&data.replays()), Vec::<String>::new(), "an unsaved run's recording is thrown away");

    press(&mut shell, button::PAUSE);
    assert_eq!(shell.screen(), Screen::Title, "back from the level select");
    down(&mut shell, 2);
    confirm(&mut shell);
    assert!(shell.quit_requested());
}

#[test]
fn a_run_saved_from_the_end_screen_is_a_replay_that_verifies() {
    let data = data_dir("save");
    let (mut shell, _) = shell(&data);
    start_the_first_hop(&mut shell);
    fly_the_hop(&mut shell);
    down(&mut shell, 2);
    assert_eq!(shell.view().items[shell.view().focus], ("Save the replay".to_string(), true));
    confirm(&mut shell);
    let notice = shell.view().notice.expect("a notice says where");
    assert!(notice.starts_with("replay saved to "), "{notice}");
    assert_eq!(shell.view().items[2], ("Replay saved".to_string(), false), "saved once");
    assert_eq!(files_in(&data.replays()), vec!["01_hop-001.replay".to_string()]);

    // Retry, then leave: the second run is not kept.
    stick(&mut shell, 0, -127);
    confirm(&mut shell);
    assert_eq!(shell.screen(), Screen::Playing);
    press(&mut shell, button::PAUSE);
    down(&mut shell, 2);
    confirm(&mut shell);
    assert_eq!(files_in(&data.replays()), vec!["01_hop-001.replay".to_string()]);

    let saved: PathBuf = data.replays().join("01_hop-001.replay");
    let out = Command::new(env!("CARGO_BIN_EXE_magmaflow"))
        .args(["replay", "--headless", "--verify"])
        .arg(&saved)
        .output()
        .expect("magmaflow runs");
    let text = format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success(), "the saved replay does not verify:\n{text}");
    let replay = std::fs::read_to_string(&saved).unwrap();
    assert!(replay.contains("Completed"), "the replay ends with the completed result:\n{replay}");
}

#[test]
fn settings_change_on_the_settings_screen_are_saved_and_come_back() {
    let data = data_dir("settings");
    let (mut shell, _) = shell(&data);
    down(&mut shell, 1);
    confirm(&mut shell);
    assert_eq!(shell.screen(), Screen::Settings);
    stick(&mut shell, 127, 0);
    assert_eq!(shell.settings().music_volume, 80);
    down(&mut shell, 1);
    (0..3).for_each(|_| stick(&mut shell, -127, 0));
    assert_eq!(shell.settings().effects_volume, 70);
    down(&mut shell, 1);
    confirm(&mut shell);
    assert!(shell.settings().fullscreen);
    down(&mut shell, 1);
    confirm(&mut shell);
    assert!(shell.wants_key(), "confirm on a key waits for the key");
    assert!(shell.view().items[3].0.contains("press a key"), "{:?}", shell.view());
    shell.bind_key(KeyCode::KeyT);
    assert!(!shell.wants_key());
    assert_eq!(shell.settings().keys.up, vec![KeyCode::KeyT]);

    let (again, warnings) = self::shell(&data);
    assert!(warnings.is_empty(), "{warnings:?}");
    assert_eq!(again.settings(), shell.settings(), "the settings file brings them back");
    assert_ne!(again.settings(), &Settings::default());
}

#[test]
fn a_damaged_settings_or_progress_file_gives_defaults_and_one_warning_each() {
    let data = data_dir("damaged");
    std::fs::create_dir_all(data.root()).unwrap();
    let mut changed = Settings { music_volume: 20, ..Settings::default() };
    changed.keys.fire = vec![KeyCode::KeyZ];
    save(&data.settings(), &changed).unwrap();
    let text = std::fs::read_to_string(data.settings()).unwrap();
    std::fs::write(data.settings(), &text[..text.len() / 2]).unwrap();
    std::fs::write(
        data.progress(),
        "(levels: {\"01_hop\": (rescued: 9, survivors: 1, gems: 0, gems_total: 1, time: 1.0, score: 1)})",
    )
    .unwrap();

    let (mut shell, warnings) = shell(&data);
    assert_eq!(warnings.len(), 2, "{warnings:?}");
    for w in &warnings {
        assert!(!w.contains('\n') && w.contains("; using defaults"), "one line each: {w:?}");
    }
    assert!(warnings[0].contains("progress.ron: levels.01_hop: more rescued or gems"), "{warnings:?}");
    assert!(warnings[1].contains("settings.ron:"), "{warnings:?}");
    assert_eq!(shell.settings(), &Settings::default());
    assert_eq!(shell.progress(), &Progress::default());
    assert_eq!(shell.view().notice.as_deref(), Some(warnings[1].as_str()), "the title screen shows it");

    // The next change writes a whole file again.
    down(&mut shell, 1);
    confirm(&mut shell);
    stick(&mut shell, 127, 0);
    let (settings, warning) = load_or_default::<Settings, _>(&data.settings(), Settings::check);
    assert_eq!((settings.music_volume, warning), (80, None));
    let kept = ["progress.ron.damaged", "settings.ron", "settings.ron.damaged"];
    assert_eq!(files_in(data.root()), kept, "the damaged files are kept aside, no temp file left");
}

#[test]
fn the_shipped_campaign_lists_every_shipped_level_in_order() {
    let campaign = campaign(magmaflow::front::DEFAULT_CAMPAIGN);
    let keys: Vec<String> = campaign.stages.iter().map(|s| format!("{}.ron", s.key)).collect();
    assert_eq!(keys, common::shipped_level_names());
    assert_eq!(campaign.stages[0].gems, 0, "the first level is always open");
}

/// A completed run of `stage` holding `gems` of its gems.
fn completed(stage: &magmaflow::front::Stage, gems: u32) -> LevelResult {
    let total = stage.level.file.entities.iter().filter(|e| matches!(e, EntitySpec::Gem { .. })).count();
    let survivors = stage.level.file.entities.iter().filter(|e| matches!(e, EntitySpec::Survivor { .. }));
    let n = survivors.count() as u32;
    LevelResult {
        outcome: Outcome::Completed,
        survivors: n,
        rescued: n,
        lost: 0,
        ships_lost: 0,
        gems,
        gems_total: total as u32,
        enemies_destroyed: 0,
        score: 1000 * n,
        time: 60.0,
    }
}

#[test]
fn the_shipped_campaign_opens_level_by_level_for_a_player_who_finds_the_gems() {
    let campaign = campaign(magmaflow::front::DEFAULT_CAMPAIGN);
    let (mut all_gems, mut no_gems) = (Progress::default(), Progress::default());
    for (i, stage) in campaign.stages.iter().enumerate() {
        assert!(campaign.unlocked(i, &all_gems), "{} opens after the levels before it", stage.key);
        let later = campaign.stages.iter().enumerate().skip(i + 1);
        assert!(later.clone().all(|(j, _)| !campaign.unlocked(j, &all_gems)), "only in order");
        // The gems a stage asks for are a gate: without them it stays shut.
        let gated = stage.gems > 0;
        assert_eq!(campaign.unlocked(i, &no_gems), !gated && (i == 0 || campaign.unlocked(i - 1, &no_gems)));
        let gems = completed(stage, 0).gems_total;
        assert!(gems > 0, "{} hides a gem", stage.key);
        all_gems.record(&stage.key, &completed(stage, gems));
        no_gems.record(&stage.key, &completed(stage, 0));
    }
    assert_eq!(all_gems.gems(), 9, "the campaign's gems");
}

#[test]
fn a_campaign_naming_a_missing_level_is_reported_at_its_field() {
    let dir = std::env::temp_dir().join(format!("magmaflow-front-campaign-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("campaign.ron");
    std::fs::write(&path, "(\n    levels: [\n        (file: \"nowhere.ron\"),\n    ],\n)\n").unwrap();
    let err = Campaign::load(&path, &materials()).err().expect("a missing level is an error").to_string();
    assert!(err.starts_with(&format!("{}:3:16: levels[0].file: no level file at", path.display())), "{err}");
    std::fs::write(&path, "(levels: [], extra: 1)").unwrap();
    let err = Campaign::load(&path, &materials()).err().expect("an unknown field is an error").to_string();
    assert!(err.contains(":1:14:") && err.contains("extra"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_level_played_on_its_own_offers_no_empty_level_select_and_keeps_its_game_on_screen() {
    let data = data_dir("alone");
    let options = ShellOptions {
        materials: materials(),
        campaign: Campaign { stages: Vec::new() },
        data: Some(data.clone()),
        record: None,
    };
    let (mut shell, _) = Shell::new(options);
    let level = campaign(HOP).stages[0].level.clone();
    shell.play(level, None);
    press(&mut shell, button::PAUSE);
    let labels = |shell: &Shell| shell.view().items.into_iter().map(|(l, _)| l).collect::<Vec<_>>();
    assert_eq!(labels(&shell), ["Resume", "Restart the level", "Quit"]);
    press(&mut shell, button::PAUSE);
    fly_the_hop(&mut shell);
    assert_eq!(shell.screen(), Screen::Ended);
    assert_eq!(labels(&shell), ["Retry", "Save the replay", "Quit"]);
    press(&mut shell, button::LASER);
    assert_eq!(shell.screen(), Screen::Ended, "back (B) has nowhere to go");
    assert!(shell.game_mut().is_some(), "the level stays on screen behind the menu");
    down(&mut shell, 2);
    confirm(&mut shell);
    assert!(shell.quit_requested());
}
