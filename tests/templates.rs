//! Wall templates (src/level/templates.rs): laid along a path their parts join without a gap or
//! an overlap for any seed's loops and reverses, corners are closed, the seed alone decides the
//! layout; a level resolves them (a missing, cyclic, too deeply nested or mismatched template,
//! or a part without its joints, is an error at the wall's field) and hashes their text.

mod common;

use glam::Vec2;
use magmaflow::field::WallMap;
use magmaflow::level::templates::{Resolved, Templates, lay};
use magmaflow::level::{Level, LevelErrors};

fn shipped(name: &str) -> Resolved {
    Templates::shipped().resolve(name).unwrap_or_else(|e| panic!("{name}: {e}"))
}

#[test]
fn parts_join_end_to_end_along_a_segment_for_any_seed() {
    let t = shipped("cave_wall");
    assert_eq!(t.parts.len(), 4, "its own ledge and the boulders' three");
    for seed in 0..64u64 {
        let len = 100.0 + 37.0 * seed as f32;
        let (a, b) = (Vec2::new(20.0, 300.0), Vec2::new(20.0 + len * 0.8, 300.0 - len * 0.6));
        let u = (b - a) / len;
        let polygons = lay(&t, &[(a.x, a.y), (b.x, b.y)], seed, 1.0 + (seed % 3) as f32 * 0.5);
        let n = polygons.len();
        let each = len / n as f32;
        for (k, p) in polygons.iter().enumerate() {
            let along: Vec<f32> = p.iter().map(|&(x, y)| (Vec2::new(x, y) - a).dot(u)).collect();
            let lo = along.iter().copied().fold(f32::INFINITY, f32::min);
            let hi = along.iter().copied().fold(f32::NEG_INFINITY, f32::max);
            // Each part spans its own stretch of the path: no gap, no overlap, to a hundredth of a pixel.
            assert!(
                (lo - k as f32 * each).abs() < 0.01,
                "seed {seed} part {k} starts at {lo}, not {}",
                k as f32 * each
            );
            assert!((hi - (k + 1) as f32 * each).abs() < 0.01, "seed {seed} part {k} ends at {hi}");
        }
    }
}

#[test]
fn the_seed_picks_and_reverses_the_parts_and_nothing_else_does() {
    let t = shipped("boulders");
    let path = [(0.0, 200.0), (900.0, 200.0)];
    assert_eq!(lay(&t, &path, 5, 1.0), lay(&t, &path, 5, 1.0));
    let layouts: std::collections::BTreeSet<String> =
        (0..8).map(|seed| format!("{:?}", lay(&t, &path, seed, 1.0))).collect();
    assert!(layouts.len() >= 7, "eight seeds gave {} layouts", layouts.len());
}

/// Whether every point along `path`, `depth` px into the base side, is wall once `polygons` are
/// painted on an open map.
fn base_is_solid(polygons: &[Vec<(f32, f32)>], path: &[(f32, f32)], depth: f32) -> Result<(), Vec2> {
    let mut walls = WallMap::new(1024, 1024).unwrap();
    polygons.iter().for_each(|p| walls.fill_polygon(p, true));
    let last = path.len() - 2;
    for (k, s) in path.windows(2).enumerate() {
        let (a, b) = (Vec2::from(s[0]), Vec2::from(s[1]));
        let u = (b - a).normalize();
        let base = Vec2::new(-u.y, u.x) * depth;
        let steps = (a.distance(b) * 2.0) as usize;
        // From a pixel past the path's start to a pixel before its end (its end caps are edges).
        let (from, to) = (if k == 0 { 2 } else { 0 }, if k == last { steps - 2 } else { steps });
        for i in from..=to {
            let p = a + (b - a) * (i as f32 / steps as f32) + base;
            if !walls.is_wall(p.x as u32, p.y as u32) {
                return Err(p);
            }
        }
    }
    Ok(())
}

#[test]
fn a_winding_path_is_walled_without_a_gap_at_its_corners() {
    let t = shipped("cave_wall");
    let path =
        [(40.0, 500.0), (300.0, 420.0), (520.0, 600.0), (700.0, 380.0), (980.0, 400.0), (1000.0, 700.0)];
    for seed in 0..16 {
        let polygons = lay(&t, &path, seed, 1.0);
        if let Err(p) = base_is_solid(&polygons, &path, 4.0) {
            panic!("seed {seed}: a gap at {p}");
        }
    }
}

fn level_with(walls: &str, templates: &Templates) -> Result<Level, LevelErrors> {
    let text = format!(
        "(version: 1, name: \"t\", size: (640, 360), base: Open, walls: [\n{walls}\n], ship_start: (40, 40))"
    );
    Level::parse_with(&text, "t.ron", &common::materials(), templates)
}

/// A folder of template files (one of its own each call: the tests run side by side).
fn folder(files: &[(&str, &str)]) -> Templates {
    static NEXT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let n = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let dir = common::scratch(&format!("templates-{n}"));
    for (name, text) in files {
        std::fs::write(dir.join(format!("{name}.ron")), text).unwrap();
    }
    Templates::load_dir(&dir).unwrap()
}

const PART: &str = "[(0, 0), (8, -6), (16, 0), (16, 4), (0, 4)]";

#[test]
fn a_level_lays_its_templates_and_hashes_their_text() {
    let wall = "Template(template: \"boulders\", path: [(0, 300), (640, 300)], seed: 2, scale: 1.5)";
    let level = level_with(wall, &Templates::shipped()).expect("a level with a template loads");
    assert!(
        level.walls.is_wall(320, 302) && !level.walls.is_wall(320, 250),
        "the boulders lie along y = 300"
    );
    let soft = level_with(&wall.replace("seed: 2", "seed: 2, paint: Soft"), &Templates::shipped()).unwrap();
    assert!(soft.soft.is_wall(320, 302), "a soft template paints soft rock");
    // The same level with a template of other text is another level.
    let a = folder(&[("boulders", &format!("(length: 16, parts: [{PART}])"))]);
    let b = folder(&[("boulders", &format!("(length: 16, parts: [{PART}, {PART}])"))]);
    assert_ne!(level_with(wall, &a).unwrap().content_hash, level_with(wall, &b).unwrap().content_hash);
    assert_ne!(level.content_hash, level_with(wall, &a).unwrap().content_hash);
}

fn error_of(templates: &Templates) -> String {
    let wall = "Template(template: \"a\", path: [(0, 300), (640, 300)])";
    level_with(wall, templates).expect_err("the template cannot be used").to_string()
}

#[test]
fn a_missing_cyclic_deep_mismatched_or_jointless_template_is_an_error_at_the_wall() {
    let one = |name: &str, inc: &str| {
        (name.to_string(), format!("(length: 16, parts: [{PART}], includes: [{inc}])"))
    };
    let set = |files: Vec<(String, String)>| {
        folder(&files.iter().map(|(n, t)| (n.as_str(), t.as_str())).collect::<Vec<_>>())
    };
    let missing = error_of(&set(vec![one("a", "\"b\"")]));
    assert!(
        missing.contains("t.ron:2:") && missing.contains("walls[0].template: no template \"b\""),
        "{missing}"
    );
    let cycle = error_of(&set(vec![one("a", "\"b\""), one("b", "\"c\""), one("c", "\"a\"")]));
    assert!(cycle.contains("template \"a\" includes itself (a -> b -> c -> a)"), "{cycle}");
    // Ten templates, each including the next: two more than the nesting allows.
    let names: Vec<String> =
        std::iter::once("a".to_string()).chain((1..10).map(|k| format!("t{k}"))).collect();
    let next = |k: usize| names.get(k + 1).map_or(String::new(), |m| format!("{m:?}"));
    let deep = error_of(&set(names.iter().enumerate().map(|(k, n)| one(n, &next(k))).collect()));
    assert!(deep.contains("templates nested deeper than 8"), "{deep}");
    let long = "(length: 32, parts: [[(0, 0), (16, -6), (32, 0), (32, 4), (0, 4)]])";
    let other = error_of(&set(vec![one("a", "\"b\""), ("b".into(), long.into())]));
    assert!(other.contains("template \"b\" is 32 long, not 16"), "{other}");
    let jointless =
        error_of(&set(vec![("a".into(), "(length: 16, parts: [[(0, 0), (8, -6), (16, 4)]])".into())]));
    assert!(jointless.contains("parts[0]: a part needs the joints (0, 0) and (16, 0)"), "{jointless}");
}

#[test]
fn every_shipped_template_resolves() {
    for name in ["boulders", "ice", "cave_wall"] {
        let t = shipped(name);
        assert!(!t.parts.is_empty() && t.length > 0.0, "{name}");
    }
}
