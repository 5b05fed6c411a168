//! The level, material, template, campaign, settings and progress readers on hostile input (property
//! tests, bounded case counts): arbitrary bytes and mutations of every shipped file (byte
//! flips, truncations, duplicated and deleted lines, numbers replaced by extremes) give a value
//! or a clean error naming the file, never a panic; a level that loads stays inside its limits
//! and can be played. Files past the size limit are refused before they are read.

mod common;

use proptest::prelude::*;

use magmaflow::front::{Campaign, Progress, Settings, load_or_default};
use magmaflow::game::Game;
use magmaflow::input::InputFrame;
use magmaflow::level::{Level, MAX_LEVEL_BYTES, MAX_POOL_PARTICLES, lattice_points};
use magmaflow::sim::MaterialTable;

fn shipped(rel: &str) -> String {
    std::fs::read_to_string(common::repo_path(rel)).unwrap_or_else(|e| panic!("{rel}: {e}"))
}

/// A file of the test's own in the temp folder.
fn scratch(name: &str) -> std::path::PathBuf {
    std::env::temp_dir().join(format!("magmaflow-hostile-{}-{name}", std::process::id()))
}

/// A level that loaded: within its limits, and a few ticks of it run.
fn playable(level: &Level) -> Result<(), TestCaseError> {
    let pooled: usize =
        level.file.pools.iter().map(|p| lattice_points(&p.shape, p.spacing, &level.walls).len()).sum();
    prop_assert!(pooled <= MAX_POOL_PARTICLES);
    let mut game = Game::new(level, common::materials());
    for _ in 0..2 {
        game.step(InputFrame::NEUTRAL);
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn arbitrary_bytes_are_a_level_a_table_or_a_clean_error(bytes in proptest::collection::vec(any::<u8>(), 0..600)) {
        let text = String::from_utf8_lossy(&bytes);
        if let Err(e) = Level::parse(&text, "fuzz.ron", &common::materials()) {
            prop_assert!(e.to_string().starts_with("fuzz.ron:"), "{e}");
        }
        if let Err(e) = MaterialTable::from_ron(&text, "fuzz.ron") {
            prop_assert!(e.to_string().starts_with("fuzz.ron"), "{e}");
        }
    }

    #[test]
    fn arbitrary_strings_are_a_level_or_a_clean_error(text in "\\PC{0,300}") {
        if let Err(e) = Level::parse(&text, "fuzz.ron", &common::materials()) {
            prop_assert!(e.to_string().starts_with("fuzz.ron:"), "{e}");
        }
    }

    #[test]
    fn a_mutated_material_table_loads_or_names_the_file(kind in 0u8..5, at in 0usize..8000, extreme in 0usize..100) {
        let text = common::mutate(&shipped("assets/materials.ron"), kind, at, extreme);
        if let Err(e) = MaterialTable::from_ron(&text, "m.ron") {
            prop_assert!(e.to_string().starts_with("m.ron"), "{e}");
        }
    }

    #[test]
    fn a_mutated_template_is_laid_or_named_at_the_wall(which in 0usize..3, kind in 0u8..5, at in 0usize..1500, extreme in 0usize..100) {
        let name = ["boulders", "ice", "cave_wall"][which];
        let dir = scratch("templates");
        std::fs::create_dir_all(&dir).unwrap();
        for other in ["boulders", "ice", "cave_wall"] {
            let text = shipped(&format!("assets/templates/{other}.ron"));
            let text = if other == name { common::mutate(&text, kind, at, extreme) } else { text };
            std::fs::write(dir.join(format!("{other}.ron")), text).unwrap();
        }
        let templates = magmaflow::level::Templates::load_dir(&dir).unwrap();
        let level = format!("(version: 1, name: \"t\", size: (640, 360), base: Open, walls: [
            Template(template: {name:?}, path: [(0, 300), (320, 200), (640, 300)], seed: 9)], ship_start: (40, 40))");
        match Level::parse_with(&level, "t.ron", &common::materials(), &templates) {
            Ok(level) => playable(&level)?,
            Err(e) => prop_assert!(e.to_string().starts_with("t.ron:2:") && e.to_string().contains("walls[0]"), "{e}"),
        }
    }

    #[test]
    fn mutated_settings_progress_and_campaigns_give_values_or_one_warning(kind in 0u8..5, at in 0usize..2000, extreme in 0usize..100) {
        let settings = ron::ser::to_string_pretty(&Settings::default(), Default::default()).unwrap();
        let path = scratch("settings.ron");
        std::fs::write(&path, common::mutate(&settings, kind, at, extreme)).unwrap();
        let (_, warning) = load_or_default::<Settings, _>(&path, Settings::check);
        prop_assert!(warning.is_none_or(|w| w.starts_with(&path.display().to_string())));
        let mut progress = Progress::default();
        let done = magmaflow::game::LevelResult { gems: 1, gems_total: 1, ..finished() };
        progress.record("01_water_cave", &done);
        let text = ron::ser::to_string_pretty(&progress, Default::default()).unwrap();
        let path = scratch("progress.ron");
        std::fs::write(&path, common::mutate(&text, kind, at, extreme)).unwrap();
        let (_, warning) = load_or_default::<Progress, _>(&path, Progress::check);
        prop_assert!(warning.is_none_or(|w| w.starts_with(&path.display().to_string())));
        // The shipped campaign, naming the shipped levels where they are, mutated.
        let levels = format!("\"{}/", common::repo_path("levels").display());
        let campaign = shipped("assets/campaign.ron").replace("\"../levels/", &levels);
        let path = scratch("campaign.ron");
        std::fs::write(&path, common::mutate(&campaign, kind, at, extreme)).unwrap();
        let loaded = Campaign::load(&path, &common::materials());
        if let Err(e) = loaded {
            prop_assert!(e.to_string().starts_with(&path.display().to_string()), "{e}");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 160, ..ProptestConfig::default() })]

    #[test]
    fn a_mutated_shipped_level_loads_and_plays_or_names_the_file(which in 0usize..8, kind in 0u8..5, at in 0usize..4000, extreme in 0usize..100) {
        let names = common::shipped_level_names();
        let name = &names[which % names.len()];
        let text = common::mutate(&shipped(&format!("levels/{name}")), kind, at, extreme);
        match Level::parse(&text, "m.ron", &common::materials()) {
            Ok(level) => playable(&level)?,
            Err(e) => prop_assert!(e.to_string().starts_with("m.ron:"), "{e}"),
        }
    }
}

/// A completed run with nothing in it.
fn finished() -> magmaflow::game::LevelResult {
    magmaflow::game::LevelResult {
        outcome: magmaflow::game::Outcome::Completed,
        survivors: 1,
        rescued: 1,
        lost: 0,
        ships_lost: 0,
        gems: 0,
        gems_total: 0,
        enemies_destroyed: 0,
        score: 1000,
        time: 10.0,
    }
}

#[test]
fn a_level_file_past_the_size_limit_is_refused_unread_and_so_is_an_endless_one() {
    let path = scratch("huge.ron");
    let mut text = shipped("levels/01_water_cave.ron");
    text.push_str(&" ".repeat(MAX_LEVEL_BYTES as usize));
    std::fs::write(&path, &text).unwrap();
    let err = Level::load(&path, &common::materials()).expect_err("refused").to_string();
    assert_eq!(
        err,
        format!(
            "{}:1:1: (file): cannot read: larger than the {MAX_LEVEL_BYTES} bytes it may be",
            path.display()
        )
    );
    std::fs::remove_file(&path).unwrap();
    let err = Level::parse(&text, "big.ron", &common::materials()).expect_err("refused").to_string();
    assert!(err.starts_with("big.ron:1:1: "), "{err}");
    // /dev/zero never ends: the reader stops one byte past the limit.
    let err = Level::load(std::path::Path::new("/dev/zero"), &common::materials()).expect_err("refused");
    assert!(err.to_string().contains("larger than"), "{err}");
}
