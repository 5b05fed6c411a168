//! What `bench sim --plot DIR` and `bench field --plot DIR` chart: which rows make which
//! chart (`magmaflow::plot` draws them). Every file name says what it shows.

use std::collections::BTreeMap;
use std::path::Path;

use magmaflow::field::bench::FieldBenchRow;
use magmaflow::plot::{self, Grid, Labeled, Series};
use magmaflow::sim::bench::SimBenchRow;
use magmaflow::sim::bench_physics::PhysicsRow;

/// The cave map the error maps are drawn on (px square), and the cell each colour covers.
pub const ERROR_MAP_SIZE: u32 = 256;
const ERROR_MAP_CELL: usize = 4;

/// The particle step's charts: speed against particle count, the accuracy sweep's Pareto
/// chart, and one Pareto chart per scene against physics (its first error).
pub fn sim(dir: &Path, rows: &[SimBenchRow], physics: &[PhysicsRow]) -> Result<(), String> {
    super::bench::chart_dir(dir)?;
    let scaling = scaling_series(rows);
    if !scaling.is_empty() {
        let title = "Particle step: ms per 1/60 s frame against particles";
        plot::line_chart(&dir.join("sim_scaling.svg"), title, "particles", "ms per frame", &scaling)?;
    }
    let sweep: Vec<Labeled> = (rows.iter().filter(|r| r.knob.starts_with("substeps")))
        .filter_map(|r| r.height_error.map(|e| labeled(&r.knob, r.ms_per_frame, e.abs())))
        .collect();
    if !sweep.is_empty() {
        let title = "100-layer column, 600 ticks: ms against height error, per setting";
        plot::pareto_chart(
            &dir.join("sim_sweep_column.svg"),
            title,
            "ms per frame",
            "|height vs rest|",
            &sweep,
        )?;
    }
    for (scene, scene_rows) in by_key(physics, |r| r.scene.clone()) {
        let Some((error, _)) = scene_rows[0].errors.first() else { continue };
        let points: Vec<Labeled> = (scene_rows.iter())
            .filter_map(|r| r.errors.first().map(|(_, e)| labeled(&r.knob, r.ms_per_frame, e.abs())))
            .collect();
        let title = format!("{scene}: ms against |{error}|, per setting");
        let file = dir.join(format!("physics_{}.svg", slug(&scene)));
        plot::pareto_chart(&file, &title, "ms per frame", &format!("|{error}|"), &points)?;
    }
    Ok(())
}

/// The distance fields' charts: a Pareto chart per map and size (ms at the most threads
/// against the mean error), and each method's error map on the cave map.
pub fn field(dir: &Path, rows: &[FieldBenchRow], maps: &[(String, Vec<f32>)]) -> Result<(), String> {
    super::bench::chart_dir(dir)?;
    let most = rows.iter().map(|r| r.threads).max().unwrap_or(0);
    for ((map, size), group) in by_key(rows, |r| (r.map.clone(), r.size)) {
        let points: Vec<Labeled> = (group.iter())
            .filter(|r| r.threads == most || r.threads == 0)
            .map(|r| labeled(&r.method, r.ms, r.mean_abs_err_px))
            .collect();
        let title = format!("Distance fields, {map} {size}²: ms ({most} threads) against mean error");
        let file = dir.join(format!("field_{map}_{size}.svg"));
        plot::pareto_chart(&file, &title, "ms", "mean |distance error| (px)", &points)?;
    }
    for (method, errors) in maps {
        let grid = cells(errors, ERROR_MAP_SIZE as usize, ERROR_MAP_CELL);
        let title = format!(
            "{method} against exact, cave {ERROR_MAP_SIZE}²: largest error in each {ERROR_MAP_CELL} px cell (walls grey)"
        );
        plot::heat_map(&dir.join(format!("field_error_{}.svg", slug(method))), &title, &grid, grid.max())?;
    }
    Ok(())
}

/// ms against particles for the dam break and the column, one line per scene and thread count.
fn scaling_series(rows: &[SimBenchRow]) -> Vec<Series> {
    let sized = rows.iter().filter(|r| r.knob.is_empty() && (r.scene == "dam_break" || r.scene == "column"));
    let lines = by_key(&sized.cloned().collect::<Vec<_>>(), |r| (r.scene.clone(), r.threads));
    (lines.into_iter())
        .map(|((scene, threads), rs)| {
            let mut points: Vec<(f64, f64)> =
                rs.iter().map(|r| (r.particles as f64, r.ms_per_frame)).collect();
            points.sort_by(|a, b| a.0.total_cmp(&b.0));
            let name = format!("{scene}, {threads} thread{}", if threads == 1 { "" } else { "s" });
            Series { name, points }
        })
        .collect()
}

/// A square map's per-pixel values pooled into `cell`-px cells: each the largest finite value
/// in it, NaN where it has none.
fn cells(values: &[f32], size: usize, cell: usize) -> Grid {
    let n = size.div_ceil(cell);
    let mut out = vec![f32::NAN; n * n];
    for (k, &v) in values.iter().enumerate().filter(|(_, v)| v.is_finite()) {
        let c = &mut out[(k / size / cell) * n + (k % size) / cell];
        *c = if c.is_finite() { c.max(v) } else { v };
    }
    Grid { width: n, height: n, values: out }
}

/// Rows grouped by `key`, in key order, each group in row order.
fn by_key<T: Clone, K: Ord>(rows: &[T], key: impl Fn(&T) -> K) -> BTreeMap<K, Vec<T>> {
    let mut groups: BTreeMap<K, Vec<T>> = BTreeMap::new();
    for r in rows {
        groups.entry(key(r)).or_default().push(r.clone());
    }
    groups
}

/// A point labelled with its setting, shortened ("substeps 4, bias rate 0.12/s" to "4 sub, 0.12/s").
fn labeled(label: &str, x: f64, y: f64) -> Labeled {
    let label = label.replace("substeps ", "").replace(", bias rate ", " sub, ");
    Labeled { label, x, y }
}

/// A file-name-safe form of a name: lowercase letters and digits, runs of anything else as `_`.
fn slug(name: &str) -> String {
    let lower = name.to_lowercase();
    let words: Vec<&str> =
        lower.split(|c: char| !c.is_ascii_alphanumeric()).filter(|w| !w.is_empty()).collect();
    words.join("_")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_keep_the_largest_error_and_leave_walls_empty() {
        // A 4x4 map in 2 px cells: the top-left cell is all wall.
        let nan = f32::NAN;
        let values = [
            nan, nan, 0.1, 0.2, //
            nan, nan, 0.4, 0.3, //
            0.0, 0.5, 0.0, 0.0, //
            0.0, 0.0, 0.0, 0.7,
        ];
        let grid = cells(&values, 4, 2);
        assert_eq!((grid.width, grid.height), (2, 2));
        assert!(grid.values[0].is_nan());
        assert_eq!(&grid.values[1..], &[0.4, 0.5, 0.7]);
    }

    #[test]
    fn names_become_file_names() {
        assert_eq!(slug("exact, clamped d=16 (default)"), "exact_clamped_d_16_default");
        assert_eq!(slug("hydrostatic 100 layers"), "hydrostatic_100_layers");
        assert_eq!(labeled("substeps 4, bias rate 0.12/s", 1.0, 2.0).label, "4 sub, 0.12/s");
    }
}
