//! Charts of benchmark results as SVG files (`bench sim --plot DIR`, `bench field --plot DIR`):
//! speed against error with its Pareto front, speed against size, and error maps. The charts
//! take plain numbers; what to chart is the bench's business (`cli::bench_plot`).

mod charts;

pub use charts::{heat_map, line_chart, pareto_chart};

/// One measured setting: its cost, its error and what it was.
#[derive(Clone, Debug, PartialEq)]
pub struct Labeled {
    pub label: String,
    pub x: f64,
    pub y: f64,
}

/// A named line of (x, y) points.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    pub name: String,
    pub points: Vec<(f64, f64)>,
}

/// A row-major grid of values (an error map), `f32::NAN` where there is nothing to show (walls).
#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    pub width: usize,
    pub height: usize,
    pub values: Vec<f32>,
}

impl Grid {
    /// The largest finite value (0 when there is none).
    pub fn max(&self) -> f32 {
        self.values.iter().copied().filter(|v| v.is_finite()).fold(0.0, f32::max)
    }
}

/// The indices of the points no other point beats in both cost and error (smaller is better in
/// both), sorted by cost: the settings worth choosing.
pub fn pareto_front(points: &[Labeled]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..points.len()).filter(|&k| points[k].x.is_finite()).collect();
    order.retain(|&k| points[k].y.is_finite());
    order.sort_by(|&a, &b| points[a].x.total_cmp(&points[b].x).then(points[a].y.total_cmp(&points[b].y)));
    let mut front = Vec::new();
    let mut best = f64::INFINITY;
    for k in order {
        if points[k].y < best {
            best = points[k].y;
            front.push(k);
        }
    }
    front
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(label: &str, x: f64, y: f64) -> Labeled {
        Labeled { label: label.into(), x, y }
    }

    #[test]
    fn the_front_keeps_only_what_nothing_beats_in_both() {
        let points = [
            point("cheap, poor", 1.0, 10.0),
            point("dominated", 2.0, 12.0),
            point("middle", 2.0, 5.0),
            point("dear, exact", 8.0, 0.5),
            point("dear, worse", 9.0, 0.5),
            point("not measured", f64::NAN, 0.1),
        ];
        assert_eq!(pareto_front(&points), vec![0, 2, 3]);
    }

    #[test]
    fn charts_are_written_with_every_point_and_the_front() {
        let dir = std::env::temp_dir().join(format!("magmaflow-plot-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let points = [point("a", 1.0, 4.0), point("b", 2.0, 1.0), point("c", 3.0, 2.0)];
        let pareto = dir.join("pareto.svg");
        pareto_chart(&pareto, "speed against error", "ms", "error", &points).unwrap();
        let svg = std::fs::read_to_string(&pareto).unwrap();
        assert_eq!(
            svg.matches("<circle").count(),
            3 + 2,
            "every point, and a ring on each of the front's two"
        );
        assert!(svg.contains("speed against error"), "the title");
        assert!(svg.contains("\nb\n"), "point b's label");
        assert!(svg.contains("<polyline"), "the front's line");

        let series = [Series { name: "1 thread".into(), points: vec![(1e3, 1.0), (1e4, 9.0)] }];
        let lines = dir.join("lines.svg");
        line_chart(&lines, "scaling", "particles", "ms", &series).unwrap();
        let svg = std::fs::read_to_string(&lines).unwrap();
        assert!(svg.contains("1 thread") && svg.contains("<polyline"));

        let grid = Grid { width: 3, height: 2, values: vec![0.0, 0.5, f32::NAN, 1.0, 0.25, 0.0] };
        let map = dir.join("map.svg");
        heat_map(&map, "error map", &grid, grid.max()).unwrap();
        let svg = std::fs::read_to_string(&map).unwrap();
        assert!(svg.matches("<rect").count() >= 6, "a cell each");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
