//! Wall templates (the talk's episode 4: "designers create patterns for wall decorations; the
//! level creator uses the templates to design the walls; templates broken into several parts;
//! using randomized loops and reverses, joints are automatically made seamless; vector format
//! for nice scaling").
//!
//! A template (`assets/templates/NAME.ron`) is a set of parts, each a polygon in part space: x
//! along the path from 0 to the template's `length`, y across it (negative: the path's left, up
//! for a path drawn left to right). Every part has the joint points (0, 0) and (`length`, 0), so
//! any part follows any other, either way round. A template may include others of its length
//! (their parts join its own). A level lays a template along a path (`Template` in its walls):
//! each segment gets a whole number of parts stretched to fit, each chosen and reversed by a
//! seeded generator, and each corner is closed by the hull of the joints meeting there.

use super::error::Problems;
use super::raster::WallPolygons;
use super::schema::{LevelFile, WallShape};
use crate::rng::SplitMix64;
use glam::Vec2;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::Path;

/// Deepest chain of includes (a template including one that includes another…).
pub const MAX_TEMPLATE_DEPTH: usize = 8;
/// Longest part, px at scale 1.
pub const MAX_TEMPLATE_LENGTH: f32 = 4096.0;
/// Parts a level's templates may lay in all (each is rasterised).
pub const MAX_LAID_PARTS: usize = 65_536;
/// The scales a template may be laid at.
pub const TEMPLATE_SCALES: std::ops::RangeInclusive<f32> = 0.05..=16.0;

/// The shipped templates, built in (the folder's copy is read instead where it is).
const SHIPPED: &[(&str, &str)] = &[
    ("boulders", include_str!("../../assets/templates/boulders.ron")),
    ("ice", include_str!("../../assets/templates/ice.ron")),
    ("cave_wall", include_str!("../../assets/templates/cave_wall.ron")),
];

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TemplateFile {
    length: f32,
    #[serde(default)]
    parts: Vec<Vec<(f32, f32)>>,
    #[serde(default)]
    includes: Vec<String>,
}

/// The template files a level may use, by name: each one's source (for messages) and text.
#[derive(Clone, Debug, Default)]
pub struct Templates {
    files: BTreeMap<String, (String, String)>,
}

/// A template with its includes resolved.
#[derive(Clone, Debug, PartialEq)]
pub struct Resolved {
    pub length: f32,
    pub parts: Vec<Vec<(f32, f32)>>,
    /// The text of every file it was made from, in the order read (for the level's hash).
    pub texts: Vec<String>,
}

impl Templates {
    /// The templates built in.
    pub fn shipped() -> Templates {
        let files = SHIPPED
            .iter()
            .map(|(name, text)| {
                (name.to_string(), (format!("assets/templates/{name}.ron"), text.to_string()))
            })
            .collect();
        Templates { files }
    }

    /// The templates' names, sorted.
    pub fn names(&self) -> Vec<String> {
        self.files.keys().cloned().collect()
    }

    /// `assets/templates/` of the working folder where it is (a designer's edits apply without a
    /// rebuild), else the templates built in.
    pub fn standard() -> Templates {
        let dir = Path::new("assets/templates");
        if dir.is_dir() {
            Templates::load_dir(dir).unwrap_or_else(|_| Templates::shipped())
        } else {
            Templates::shipped()
        }
    }

    /// Every `NAME.ron` of `dir` (each read bounded; one that cannot be read is left out and
    /// reported when a level asks for it).
    pub fn load_dir(dir: &Path) -> std::io::Result<Templates> {
        let mut files = BTreeMap::new();
        for entry in std::fs::read_dir(dir)? {
            let path = entry?.path();
            let (Some(stem), Some("ron")) = (path.file_stem(), path.extension().and_then(|e| e.to_str()))
            else {
                continue;
            };
            if let Ok(text) = crate::files::read_bounded(&path, super::MAX_LEVEL_BYTES) {
                files.insert(stem.to_string_lossy().into_owned(), (path.display().to_string(), text));
            }
        }
        Ok(Templates { files })
    }

    /// `name` with its includes, or why it cannot be used.
    pub fn resolve(&self, name: &str) -> Result<Resolved, String> {
        let mut out = Resolved { length: 0.0, parts: Vec::new(), texts: Vec::new() };
        self.gather(name, &mut vec![name.to_string()], &mut out)?;
        if out.parts.is_empty() {
            return Err(format!("template {name:?} has no parts"));
        }
        Ok(out)
    }

    fn gather(&self, name: &str, chain: &mut Vec<String>, out: &mut Resolved) -> Result<(), String> {
        let Some((source, text)) = self.files.get(name) else {
            return Err(format!("no template {name:?} (assets/templates/{name}.ron)"));
        };
        let file: TemplateFile = ron::Options::default().from_str(text).map_err(|e| {
            format!("template {name:?}: {source}:{}:{}: {}", e.span.start.line, e.span.start.col, e.code)
        })?;
        check_template(&file).map_err(|why| format!("template {name:?} ({source}): {why}"))?;
        if out.texts.is_empty() {
            out.length = file.length;
        } else if file.length != out.length {
            return Err(format!(
                "template {name:?} is {} long, not {} as the one including it",
                file.length, out.length
            ));
        }
        out.texts.push(text.clone());
        out.parts.extend(file.parts);
        for inc in &file.includes {
            if chain.contains(inc) {
                return Err(format!("template {inc:?} includes itself ({} -> {inc})", chain.join(" -> ")));
            }
            if chain.len() >= MAX_TEMPLATE_DEPTH {
                return Err(format!(
                    "templates nested deeper than {MAX_TEMPLATE_DEPTH} ({} -> {inc})",
                    chain.join(" -> ")
                ));
            }
            chain.push(inc.clone());
            self.gather(inc, chain, out)?;
            chain.pop();
        }
        Ok(())
    }
}

/// A template's own rules: a length, and parts that are polygons within it with both joints.
fn check_template(t: &TemplateFile) -> Result<(), String> {
    if !(t.length.is_finite() && t.length >= 1.0 && t.length <= MAX_TEMPLATE_LENGTH) {
        return Err(format!("length {} must be within 1..={MAX_TEMPLATE_LENGTH}", t.length));
    }
    if t.parts.len() + t.includes.len() > super::MAX_WALL_SHAPES {
        return Err(format!("more than {} parts and includes", super::MAX_WALL_SHAPES));
    }
    for (i, part) in t.parts.iter().enumerate() {
        if !(3..=super::MAX_POLYGON_POINTS).contains(&part.len()) {
            return Err(format!("parts[{i}]: a part needs 3 to {} points", super::MAX_POLYGON_POINTS));
        }
        let within =
            |&(x, y): &(f32, f32)| (0.0..=t.length).contains(&x) && y.is_finite() && y.abs() <= t.length;
        if !part.iter().all(within) {
            return Err(format!("parts[{i}]: every point needs 0 <= x <= {} and |y| <= it", t.length));
        }
        if !(part.contains(&(0.0, 0.0)) && part.contains(&(t.length, 0.0))) {
            return Err(format!("parts[{i}]: a part needs the joints (0, 0) and ({}, 0)", t.length));
        }
    }
    Ok(())
}

/// Lays every template wall of `level` (the other shapes get no polygons here), reporting a
/// template that cannot be used, or parts beyond `MAX_LAID_PARTS`, at its field; with the text
/// of every template file used (the level's hash covers them). Call once the paths and
/// scales are valid.
pub fn lay_walls(
    level: &LevelFile,
    templates: &Templates,
    problems: &mut Problems,
) -> (WallPolygons, Vec<String>) {
    let mut laid = vec![Vec::new(); level.walls.len()];
    let (mut texts, mut parts) = (Vec::new(), 0);
    for (i, wall) in level.walls.iter().enumerate() {
        let WallShape::Template { template, path, seed, scale, .. } = wall else { continue };
        let resolved = match templates.resolve(template) {
            Ok(resolved) => resolved,
            Err(why) => {
                problems.push(&format!("walls[{i}].template"), why);
                continue;
            }
        };
        parts += part_count(resolved.length, path, *scale);
        if parts > MAX_LAID_PARTS {
            let why = format!("the templates lay {parts} parts by here, more than {MAX_LAID_PARTS}");
            problems.push(&format!("walls[{i}].path"), why);
            break;
        }
        laid[i] = lay(&resolved, path, *seed, *scale);
        texts.extend(resolved.texts);
    }
    (laid, texts)
}

/// How many parts `template` lays along `path` at `scale` (checked against `MAX_LAID_PARTS`
/// before anything is laid).
pub fn part_count(length: f32, path: &[(f32, f32)], scale: f32) -> usize {
    path.windows(2).map(|s| parts_on(seg_len(s[0], s[1]), length * scale)).sum()
}

fn seg_len(a: (f32, f32), b: (f32, f32)) -> f32 {
    Vec2::from(a).distance(Vec2::from(b))
}

/// Parts on a segment `len` long, each about `part` long (none on a segment under a pixel).
fn parts_on(len: f32, part: f32) -> usize {
    if len < 1.0 { 0 } else { ((len / part).round() as usize).max(1) }
}

/// The polygons `template` lays along `path`: its parts end to end on each segment, chosen and
/// reversed by `seed`, scaled across by `scale`, and a hull closing each corner.
pub fn lay(template: &Resolved, path: &[(f32, f32)], seed: u64, scale: f32) -> Vec<Vec<(f32, f32)>> {
    let mut rng = SplitMix64::new(seed);
    let mut out = Vec::new();
    // The joint points each segment's first and last parts put at its ends.
    let mut ends: Vec<(Vec<Vec2>, Vec<Vec2>)> = Vec::new();
    for s in path.windows(2) {
        let (a, b) = (Vec2::from(s[0]), Vec2::from(s[1]));
        let n = parts_on(a.distance(b), template.length * scale);
        if n == 0 {
            continue;
        }
        let u = (b - a) / a.distance(b);
        let across = Vec2::new(u.y, -u.x);
        let stretch = a.distance(b) / (n as f32 * template.length);
        let (mut first, mut last) = (Vec::new(), Vec::new());
        for k in 0..n {
            let part = &template.parts[rng.below(template.parts.len() as u32) as usize];
            let reverse = rng.below(2) == 1;
            let place = |&(x, y): &(f32, f32)| {
                let x = if reverse { template.length - x } else { x };
                a + u * ((k as f32 * template.length + x) * stretch) - across * (y * scale)
            };
            let placed: Vec<Vec2> = part.iter().map(place).collect();
            let at = |edge: f32| -> Vec<Vec2> {
                let edge = if reverse { template.length - edge } else { edge };
                part.iter().filter(|p| p.0 == edge).map(place).collect()
            };
            if k == 0 {
                first = at(0.0);
            }
            if k == n - 1 {
                last = at(template.length);
            }
            out.push(placed.iter().map(|p| (p.x, p.y)).collect());
        }
        ends.push((first, last));
    }
    for pair in ends.windows(2) {
        let hull = convex_hull(pair[0].1.iter().chain(&pair[1].0).copied().collect());
        if hull.len() >= 3 {
            out.push(hull.iter().map(|p| (p.x, p.y)).collect());
        }
    }
    out
}

/// Andrew's monotone chain: the hull of `points`, counter-clockwise.
fn convex_hull(mut points: Vec<Vec2>) -> Vec<Vec2> {
    points.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    points.dedup();
    if points.len() < 3 {
        return points;
    }
    let cross = |o: Vec2, a: Vec2, b: Vec2| (a - o).perp_dot(b - o);
    let half = |points: &mut dyn Iterator<Item = Vec2>| {
        let mut h: Vec<Vec2> = Vec::new();
        for p in points {
            while h.len() >= 2 && cross(h[h.len() - 2], h[h.len() - 1], p) <= 0.0 {
                h.pop();
            }
            h.push(p);
        }
        h.pop();
        h
    };
    let mut hull = half(&mut points.iter().copied());
    hull.extend(half(&mut points.iter().rev().copied()));
    hull
}
