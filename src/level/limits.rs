//! How much a level may ask for, checked before anything is allocated for it, so a hostile or
//! mistaken file gets an error at its field instead of a hang or an exhausted memory (the
//! shipped levels use a small fraction of each).

use super::error::Problems;
use super::raster::{WallPolygons, lattice_points};
use super::schema::{EntitySpec, LevelFile, Shape, WallShape};
use crate::field::WallMap;
use crate::sim::material::MAX_MATERIALS;

/// Largest level file read (the shipped ones are under 3 KiB).
pub const MAX_LEVEL_BYTES: u64 = 1 << 20;
/// Wall shapes, pools, emitters and entities a level may list.
pub const MAX_WALL_SHAPES: usize = 1024;
pub const MAX_POOLS: usize = 256;
pub const MAX_EMITTERS: usize = 256;
pub const MAX_ENTITIES: usize = 1024;
/// Points one polygon may have.
pub const MAX_POLYGON_POINTS: usize = 4096;
/// The wall shapes' bounding boxes together cover at most this many maps (rasterising visits
/// each box once).
pub const MAX_WALL_COVER: f64 = 64.0;
/// Particles the pools may fill (the game holds 65,536 at once).
pub const MAX_POOL_PARTICLES: usize = 65_536;
/// Lattice points the pools' bounding boxes may hold before the walls are known (room for
/// the points the walls take).
pub const MAX_POOL_LATTICE: f64 = 4.0 * MAX_POOL_PARTICLES as f64;
/// Longest name (the level's, a gate's, a vent's, a magnet's, one a switch lists), in bytes.
pub const MAX_NAME_BYTES: usize = 128;
/// Fastest emitter nozzle, px/s (a particle never moves more than a few hundred px/s: the step
/// bounds it; anything near this is a typo).
pub const MAX_EMITTER_SPEED: f32 = 1000.0;

/// The counts, sizes and lengths of `level` against the limits; whether its lists are within
/// theirs (a long name or polygon is reported but stops nothing).
pub fn check_counts(level: &LevelFile, problems: &mut Problems) -> bool {
    let mut within = true;
    let mut lists = vec![
        ("materials".to_string(), level.materials.len(), MAX_MATERIALS),
        ("walls".to_string(), level.walls.len(), MAX_WALL_SHAPES),
        ("pools".to_string(), level.pools.len(), MAX_POOLS),
        ("emitters".to_string(), level.emitters.len(), MAX_EMITTERS),
        ("entities".to_string(), level.entities.len(), MAX_ENTITIES),
    ];
    for (i, e) in level.entities.iter().enumerate() {
        if let EntitySpec::Switch { gates, vents, magnets, .. } = e {
            for (field, names, max) in [
                ("gates", gates, MAX_WALL_SHAPES),
                ("vents", vents, MAX_EMITTERS),
                ("magnets", magnets, MAX_ENTITIES),
            ] {
                lists.push((format!("entities[{i}].{field}"), names.len(), max));
            }
        }
    }
    for (path, n, max) in lists {
        if n > max {
            problems.push(&path, format!("{n} entries, more than the {max} it may have"));
            within = false;
        }
    }
    let field = |w: &WallShape| if matches!(w, WallShape::Template { .. }) { "path" } else { "points" };
    let shapes =
        level.walls.iter().enumerate().map(|(i, w)| (format!("walls[{i}].{}", field(w)), w.points()));
    let pools = level.pools.iter().enumerate().filter_map(|(i, p)| match &p.shape {
        Shape::Polygon { points } => Some((format!("pools[{i}].shape.points"), &points[..])),
        Shape::Rect { .. } => None,
    });
    for (path, points) in shapes.chain(pools) {
        if points.len() > MAX_POLYGON_POINTS {
            let n = points.len();
            problems
                .push(&path, format!("{n} points, more than the {MAX_POLYGON_POINTS} a polygon may have"));
        }
    }
    for (path, name) in names(level) {
        if name.len() > MAX_NAME_BYTES {
            problems.push(&path, format!("{} bytes long, longer than {MAX_NAME_BYTES}", name.len()));
        }
    }
    within
}

/// Every name the level gives or refers to, with its field path.
fn names(level: &LevelFile) -> Vec<(String, &str)> {
    let mut out = vec![("name".to_string(), level.name.as_str())];
    out.extend(level.materials.iter().enumerate().map(|(i, m)| (format!("materials[{i}]"), m.as_str())));
    for (i, w) in level.walls.iter().enumerate() {
        if let super::WallShape::Gate { name, .. } = w {
            out.push((format!("walls[{i}].name"), name));
        }
    }
    for (i, e) in level.emitters.iter().enumerate() {
        out.extend(e.name.as_deref().map(|n| (format!("emitters[{i}].name"), n)));
    }
    for (i, e) in level.entities.iter().enumerate() {
        out.extend(e.names().into_iter().map(|(field, n)| (format!("entities[{i}].{field}"), n)));
    }
    out
}

/// The wall polygons' bounding boxes (a template's laid parts included) against
/// `MAX_WALL_COVER` maps (call once the points are known to be inside the map).
pub fn check_wall_cover(level: &LevelFile, polygons: &WallPolygons, problems: &mut Problems) {
    let map = level.size.0 as f64 * level.size.1 as f64;
    let cover: f64 = polygons.iter().flatten().map(|p| box_area(p)).sum();
    if cover > MAX_WALL_COVER * map {
        let maps = cover / map;
        problems.push("walls", format!("the shapes cover {maps:.0} maps, more than {MAX_WALL_COVER}"));
    }
}

/// The pools' lattices before the walls are known: at most `MAX_POOL_LATTICE` points in their
/// bounding boxes (call once the shapes and spacings are valid).
pub fn check_pool_lattice(level: &LevelFile, problems: &mut Problems) {
    let points: f64 = level.pools.iter().map(|p| lattice_bound(&p.shape, p.spacing)).sum();
    if points > MAX_POOL_LATTICE {
        problems.push(
            "pools",
            format!("their boxes hold {points:.0} lattice points, more than {MAX_POOL_LATTICE}: use a wider spacing"),
        );
    }
}

/// The particles the pools fill, once the walls are known, against `MAX_POOL_PARTICLES`.
pub fn check_pool_particles(level: &LevelFile, walls: &WallMap, problems: &mut Problems) {
    let n: usize = level.pools.iter().map(|p| lattice_points(&p.shape, p.spacing, walls).len()).sum();
    if n > MAX_POOL_PARTICLES {
        problems.push(
            "pools",
            format!("they fill {n} particles, more than the {MAX_POOL_PARTICLES} a level holds"),
        );
    }
}

fn box_area(points: &[(f32, f32)]) -> f64 {
    let (lo, hi) = bounds(points);
    (hi.0 - lo.0) * (hi.1 - lo.1)
}

fn bounds(points: &[(f32, f32)]) -> ((f64, f64), (f64, f64)) {
    let start = ((f64::INFINITY, f64::INFINITY), (f64::NEG_INFINITY, f64::NEG_INFINITY));
    let (lo, hi) = points.iter().fold(start, |(lo, hi), &(x, y)| {
        let (x, y) = (x as f64, y as f64);
        ((lo.0.min(x), lo.1.min(y)), (hi.0.max(x), hi.1.max(y)))
    });
    if lo.0 > hi.0 { ((0.0, 0.0), (0.0, 0.0)) } else { (lo, hi) }
}

/// An upper bound on the lattice points of `shape` at `spacing` (its bounding box's).
fn lattice_bound(shape: &Shape, spacing: f32) -> f64 {
    let (lo, hi) = match shape {
        Shape::Rect { min, max } => bounds(&[*min, *max]),
        Shape::Polygon { points } => bounds(points),
    };
    let s = spacing as f64;
    ((hi.0 - lo.0) / s + 1.0).floor() * ((hi.1 - lo.1) / s + 1.0).floor()
}

#[cfg(test)]
mod tests {
    use crate::level::Level;
    use crate::sim::MaterialTable;

    fn problems(walls: &str, entities: &str) -> Vec<String> {
        let text = format!(
            "(version: 2, name: \"t\", size: (64, 64), base: Open, walls: [{walls}], ship_start: (32, 20), entities: [{entities}])"
        );
        let table = MaterialTable::shipped().unwrap();
        match Level::parse(&text, "t.ron", &table) {
            Ok(_) => Vec::new(),
            Err(e) => e.0.iter().map(|p| format!("{}: {}", p.path, p.reason)).collect(),
        }
    }

    #[test]
    fn too_many_entities_or_polygon_points_are_named_at_their_list() {
        let gems = vec!["Gem(pos: (10, 10))"; 1025].join(", ");
        let got = problems("", &format!("Exit(pos: (5, 5)), {gems}"));
        assert_eq!(got, ["entities: 1026 entries, more than the 1024 it may have"]);
        let ring: Vec<String> = (0..4097)
            .map(|i| {
                let a = i as f32 / 4097.0 * std::f32::consts::TAU;
                format!("({:.3}, {:.3})", 32.0 + 20.0 * a.cos(), 32.0 + 20.0 * a.sin())
            })
            .collect();
        let got = problems(&format!("Solid(points: [{}])", ring.join(", ")), "Exit(pos: (5, 5))");
        assert_eq!(got, ["walls[0].points: 4097 points, more than the 4096 a polygon may have"]);
        // A long list of names is refused before any name in it is compared with the others.
        let gates = vec!["\"g\""; 1025].join(", ");
        let got = problems("", &format!("Exit(pos: (5, 5)), Switch(pos: (9, 9), gates: [{gates}])"));
        assert_eq!(got, ["entities[1].gates: 1025 entries, more than the 1024 it may have"]);
    }
}
