//! Semantic checks on a parsed level: every number finite, every position inside the map, every
//! material known, shapes that can be rasterised. All problems are collected, not just the
//! first, so a designer fixes a file in one pass.

use super::error::Problems;
use super::limits::MAX_EMITTER_SPEED;
use super::schema::{EntitySpec, LEVEL_VERSION, LevelFile, Shape, WallShape};
use super::templates::TEMPLATE_SCALES;
use crate::sim::MaterialTable;

/// Smallest and largest map side accepted (the wall field refuses anything larger).
pub const MIN_SIDE: u32 = 16;
pub const MAX_SIDE: u32 = crate::field::MAX_SIDE;
/// Pools finer than this would put several particles in one pixel.
pub const MIN_SPACING: f32 = 1.0;
/// An emitter faster than this would flood any level within a second.
pub const MAX_EMITTER_RATE: f32 = 10_000.0;

/// Checks `level` against the material table.
pub fn validate(level: &LevelFile, table: &MaterialTable, problems: &mut Problems) {
    let supported = (1..=LEVEL_VERSION).contains(&level.version);
    if !supported {
        problems.push(
            "version",
            format!("unsupported version {} (this build reads 1 to {LEVEL_VERSION})", level.version),
        );
    }
    // Over a limit, the checks below could take as long as the list is long squared.
    if !super::limits::check_counts(level, problems) {
        return;
    }
    let known = table.names();
    for (i, name) in level.materials.iter().enumerate() {
        check_material(&format!("materials[{i}]"), name, &known, &[], problems);
        if level.materials[..i].contains(name) {
            problems.push(&format!("materials[{i}]"), format!("{name:?} is already declared"));
        }
    }
    let declared = &level.materials;
    let (w, h) = level.size;
    for (i, side) in [w, h].into_iter().enumerate() {
        if !(MIN_SIDE..=MAX_SIDE).contains(&side) {
            problems.push(&format!("size[{i}]"), format!("{side} is outside {MIN_SIDE}..={MAX_SIDE}"));
        }
    }
    let map = (w as f32, h as f32);
    for (i, shape) in level.walls.iter().enumerate() {
        match shape {
            WallShape::Template { path, scale, .. } => check_template_wall(i, path, *scale, map, problems),
            _ => check_polygon(&format!("walls[{i}].points"), shape.points(), map, problems),
        }
    }
    check_point("ship_start", level.ship_start, map, problems);
    for (i, pool) in level.pools.iter().enumerate() {
        let path = format!("pools[{i}]");
        check_material(&format!("{path}.material"), &pool.material, &known, declared, problems);
        check_shape(&format!("{path}.shape"), &pool.shape, map, problems);
        if !(pool.spacing.is_finite() && pool.spacing >= MIN_SPACING) {
            problems.push(
                &format!("{path}.spacing"),
                format!("{} must be a number >= {MIN_SPACING}", pool.spacing),
            );
        }
    }
    for (i, emitter) in level.emitters.iter().enumerate() {
        let path = format!("emitters[{i}]");
        check_material(&format!("{path}.material"), &emitter.material, &known, declared, problems);
        if table.id(&emitter.material).is_some_and(|id| table.get(id).rigid) {
            problems.push(
                &format!("{path}.material"),
                format!("{} is rigid: its particles would never leave the nozzle", emitter.material),
            );
        }
        check_point(&format!("{path}.pos"), emitter.pos, map, problems);
        let speed = (emitter.velocity.0 as f64).hypot(emitter.velocity.1 as f64);
        if check_finite(&format!("{path}.velocity"), emitter.velocity, problems)
            && speed > MAX_EMITTER_SPEED as f64
        {
            let why = format!(
                "a speed of {speed:.0} px/s, faster than the {MAX_EMITTER_SPEED} an emitter may have"
            );
            problems.push(&format!("{path}.velocity"), why);
        }
        if !(emitter.rate.is_finite() && (0.0..=MAX_EMITTER_RATE).contains(&emitter.rate)) {
            problems.push(
                &format!("{path}.rate"),
                format!("{} must be within 0..={MAX_EMITTER_RATE} particles per second", emitter.rate),
            );
        }
        if emitter.stop_tick.is_some_and(|stop| stop < emitter.start_tick) {
            problems.push(&format!("{path}.stop_tick"), "stop_tick is before start_tick".to_string());
        }
    }
    // The rules of a version this build does not read would only add noise.
    if supported {
        check_entities(level, map, problems);
    }
}

/// Format 2's entities: inside the map, and a goal that can be reached (an exit).
fn check_entities(level: &LevelFile, map: (f32, f32), problems: &mut Problems) {
    if level.is_sandbox() {
        if !level.entities.is_empty() {
            problems.push("entities", "entities need format 2 (`version: 2`)".to_string());
        }
        return;
    }
    for (i, e) in level.entities.iter().enumerate() {
        check_point(&format!("entities[{i}].pos"), e.pos(), map, problems);
        if let EntitySpec::Laser { aim, .. } = e
            && check_finite(&format!("entities[{i}].aim"), *aim, problems)
            && aim.0 == 0.0
            && aim.1 == 0.0
        {
            problems.push(&format!("entities[{i}].aim"), "a laser needs a direction, not (0, 0)".to_string());
        }
    }
    if !level.entities.iter().any(|e| matches!(e, EntitySpec::Exit { .. })) {
        problems.push("entities", "a format-2 level needs an Exit, or it cannot be finished".to_string());
    }
    check_switches(level, problems);
}

/// Gate, vent and magnet names are unique, and every name a switch lists is one of them.
fn check_switches(level: &LevelFile, problems: &mut Problems) {
    let gates: Vec<(String, &str)> = level
        .walls
        .iter()
        .enumerate()
        .filter_map(|(i, w)| match w {
            WallShape::Gate { name, .. } => Some((format!("walls[{i}].name"), name.as_str())),
            _ => None,
        })
        .collect();
    let vents: Vec<(String, &str)> = level
        .emitters
        .iter()
        .enumerate()
        .filter_map(|(i, e)| Some((format!("emitters[{i}].name"), e.name.as_deref()?)))
        .collect();
    let magnets: Vec<(String, &str)> = level
        .entities
        .iter()
        .enumerate()
        .filter_map(|(i, e)| match e {
            EntitySpec::Magnet { name: Some(name), .. } => {
                Some((format!("entities[{i}].name"), name.as_str()))
            }
            _ => None,
        })
        .collect();
    check_unique("gate", &gates, problems);
    check_unique("vent", &vents, problems);
    check_unique("magnet", &magnets, problems);
    for (i, e) in level.entities.iter().enumerate() {
        let EntitySpec::Switch { gates: to_open, vents: to_turn, magnets: to_flip, .. } = e else { continue };
        check_named(&format!("entities[{i}].gates"), "gate", to_open, &gates, problems);
        check_named(&format!("entities[{i}].vents"), "vent", to_turn, &vents, problems);
        check_named(&format!("entities[{i}].magnets"), "magnet", to_flip, &magnets, problems);
    }
}

fn check_unique(what: &str, named: &[(String, &str)], problems: &mut Problems) {
    for (i, (path, name)) in named.iter().enumerate() {
        if named[..i].iter().any(|(_, earlier)| earlier == name) {
            problems.push(path, format!("another {what} is already named {name:?}"));
        }
    }
}

fn check_named(path: &str, what: &str, names: &[String], known: &[(String, &str)], problems: &mut Problems) {
    for (i, name) in names.iter().enumerate() {
        if !known.iter().any(|(_, k)| k == name) {
            let list: Vec<&str> = known.iter().map(|(_, k)| *k).collect();
            let named = if list.is_empty() {
                "none is named".to_string()
            } else {
                format!("named: {}", list.join(", "))
            };
            problems.push(&format!("{path}[{i}]"), format!("no {what} is named {name:?} ({named})"));
        }
    }
}

/// `name` is in the table, and among the level's `declared` materials when it declares any.
fn check_material(path: &str, name: &str, known: &[String], declared: &[String], problems: &mut Problems) {
    if !known.iter().any(|m| m == name) {
        problems.push(path, format!("unknown material {name:?} (known: {})", known.join(", ")));
    } else if !declared.is_empty() && !declared.iter().any(|m| m == name) {
        let list = declared.join(", ");
        problems.push(path, format!("{name:?} is not among the level's materials (declared: {list})"));
    }
}

fn check_shape(path: &str, shape: &Shape, map: (f32, f32), problems: &mut Problems) {
    match shape {
        Shape::Rect { min, max } => {
            let ok_min = check_point(&format!("{path}.min"), *min, map, problems);
            let ok_max = check_point(&format!("{path}.max"), *max, map, problems);
            if ok_min && ok_max && !(min.0 < max.0 && min.1 < max.1) {
                problems
                    .push(&format!("{path}.max"), "max must be greater than min on both axes".to_string());
            }
        }
        Shape::Polygon { points } => check_polygon(&format!("{path}.points"), points, map, problems),
    }
}

fn check_polygon(path: &str, points: &[(f32, f32)], map: (f32, f32), problems: &mut Problems) {
    if points.len() < 3 {
        problems.push(path, format!("a polygon needs at least 3 points, found {}", points.len()));
    }
    for (i, p) in points.iter().enumerate() {
        check_point(&format!("{path}[{i}]"), *p, map, problems);
    }
}

/// A template's path: at least two points, inside the map; a scale within `TEMPLATE_SCALES`.
fn check_template_wall(i: usize, path: &[(f32, f32)], scale: f32, map: (f32, f32), problems: &mut Problems) {
    if path.len() < 2 {
        problems.push(
            &format!("walls[{i}].path"),
            format!("a path needs at least 2 points, found {}", path.len()),
        );
    }
    for (k, p) in path.iter().enumerate() {
        check_point(&format!("walls[{i}].path[{k}]"), *p, map, problems);
    }
    if !TEMPLATE_SCALES.contains(&scale) {
        let (lo, hi) = (TEMPLATE_SCALES.start(), TEMPLATE_SCALES.end());
        problems.push(&format!("walls[{i}].scale"), format!("{scale} is outside {lo}..={hi}"));
    }
}

/// A point must be finite and inside the map (edges included). Returns whether it was.
fn check_point(path: &str, p: (f32, f32), map: (f32, f32), problems: &mut Problems) -> bool {
    if !check_finite(path, p, problems) {
        return false;
    }
    let inside = (0.0..=map.0).contains(&p.0) && (0.0..=map.1).contains(&p.1);
    if !inside {
        problems.push(path, format!("({}, {}) is outside the map 0..{} x 0..{}", p.0, p.1, map.0, map.1));
    }
    inside
}

fn check_finite(path: &str, p: (f32, f32), problems: &mut Problems) -> bool {
    let mut ok = true;
    for (i, v) in [p.0, p.1].into_iter().enumerate() {
        if !v.is_finite() {
            problems.push(&format!("{path}[{i}]"), format!("{v} is not a finite number"));
            ok = false;
        }
    }
    ok
}

/// The ship must start in open space, or the first tick would push it through rock.
pub fn check_ship_start(level: &LevelFile, walls: &crate::field::WallMap, problems: &mut Problems) {
    let (x, y) = level.ship_start;
    if walls.is_wall(x as u32, y as u32) {
        problems.push("ship_start", format!("({x}, {y}) is inside a wall"));
    }
}

/// Every entity and emitter stands in open space (an emitter in rock would push its particles
/// out wherever the rock is thinnest, through it if need be).
pub fn check_entities_in_open_space(
    level: &LevelFile,
    walls: &crate::field::WallMap,
    problems: &mut Problems,
) {
    let entities = level.entities.iter().enumerate().map(|(i, e)| (format!("entities[{i}].pos"), e.pos()));
    let emitters = level.emitters.iter().enumerate().map(|(i, e)| (format!("emitters[{i}].pos"), e.pos));
    for (path, (x, y)) in entities.chain(emitters) {
        if walls.is_wall(x as u32, y as u32) {
            problems.push(&path, format!("({x}, {y}) is inside a wall"));
        }
    }
}
