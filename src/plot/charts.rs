//! The three chart kinds, drawn by `plotters` into SVG files. Axes are logarithmic where the
//! values span a decade or more, else linear; labels are moved apart so none covers another.

use super::{Grid, Labeled, Series, pareto_front};
use plotters::coord::Shift;
use plotters::coord::ranged1d::{Ranged, ValueFormatter};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::ops::Range;
use std::path::Path;

const SIZE: (u32, u32) = (960, 600);
/// A heat map's: its square map and the colour bar beside it.
const MAP_SIZE: (u32, u32) = (740, 620);
const FONT: &str = "sans-serif";
/// Pixels a label's character takes at `LABEL_PX` (the naive font's width is not known).
const CHAR_PX: i32 = 7;
const LABEL_PX: i32 = 12;

type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;

/// A chart's caption and axis descriptions.
struct Titles<'a> {
    title: &'a str,
    x: &'a str,
    y: &'a str,
}

/// One axis's extent: logarithmic for values spanning a decade or more.
enum Axis {
    Linear(Range<f64>),
    Log(Range<f64>),
}

/// Calls `$f(args.., x, y)` with the coordinate types `$x` and `$y` stand for.
macro_rules! on_axes {
    ($x:expr, $y:expr, $f:ident ( $($arg:expr),* )) => {
        match ($x, $y) {
            (Axis::Linear(x), Axis::Linear(y)) => $f($($arg,)* RangedCoordf64::from(x), RangedCoordf64::from(y)),
            (Axis::Linear(x), Axis::Log(y)) => $f($($arg,)* RangedCoordf64::from(x), LogCoord::from(y.log_scale())),
            (Axis::Log(x), Axis::Linear(y)) => $f($($arg,)* LogCoord::from(x.log_scale()), RangedCoordf64::from(y)),
            (Axis::Log(x), Axis::Log(y)) => $f($($arg,)* LogCoord::from(x.log_scale()), LogCoord::from(y.log_scale())),
        }
    };
}

/// Cost against error: every point labelled, the Pareto front ringed and joined. On a log
/// error axis, errors of 0 are drawn on its floor, a decade under the smallest other.
pub fn pareto_chart(path: &Path, title: &str, x: &str, y: &str, points: &[Labeled]) -> Result<(), String> {
    let (x_axis, y_axis) = (axis(points.iter().map(|p| p.x)), axis(points.iter().map(|p| p.y)));
    let floor = match &y_axis {
        Axis::Log(r) => r.start,
        Axis::Linear(_) => 0.0,
    };
    let at = |p: &Labeled| (p.x, if p.y > 0.0 { p.y } else { floor });
    let front: Vec<(f64, f64)> = pareto_front(points).into_iter().map(|k| at(&points[k])).collect();
    let marks: Vec<((f64, f64), &str)> = points.iter().map(|p| (at(p), p.label.as_str())).collect();
    let titles = Titles { title, x, y };
    on_axes!(x_axis, y_axis, draw_pareto(path, &titles, &marks, &front))
}

/// Lines of (x, y), one colour and legend entry each.
pub fn line_chart(path: &Path, title: &str, x: &str, y: &str, series: &[Series]) -> Result<(), String> {
    let all = || series.iter().flat_map(|s| s.points.iter().copied());
    let (x_axis, y_axis) = (axis(all().map(|p| p.0)), axis(all().map(|p| p.1)));
    on_axes!(x_axis, y_axis, draw_lines(path, &Titles { title, x, y }, series))
}

fn draw_pareto<X, Y>(
    path: &Path,
    titles: &Titles,
    marks: &[((f64, f64), &str)],
    front: &[(f64, f64)],
    x: X,
    y: Y,
) -> Result<(), String>
where
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let root = SVGBackend::new(path, SIZE).into_drawing_area();
    let mut chart = frame(&root, titles, x, y)?;
    let dot = BLUE.mix(0.8).filled();
    chart.draw_series(marks.iter().map(|&(p, _)| Circle::new(p, 4, dot))).map_err(text)?;
    chart.draw_series(front.iter().map(|&p| Circle::new(p, 8, RED.stroke_width(2)))).map_err(text)?;
    chart
        .draw_series(LineSeries::new(front.iter().copied(), RED.stroke_width(2)))
        .map_err(text)?
        .label("Pareto front: nothing is both cheaper and more accurate")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], RED.stroke_width(2)));
    legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    let at: Vec<((i32, i32), &str)> = marks.iter().map(|&(p, l)| (chart.backend_coord(&p), l)).collect();
    for (pos, label) in spread_labels(&at) {
        root.draw(&Text::new(label.to_string(), pos, (FONT, LABEL_PX))).map_err(text)?;
    }
    root.present().map_err(text)
}

fn draw_lines<X, Y>(path: &Path, titles: &Titles, series: &[Series], x: X, y: Y) -> Result<(), String>
where
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let root = SVGBackend::new(path, SIZE).into_drawing_area();
    let mut chart = frame(&root, titles, x, y)?;
    for (k, s) in series.iter().enumerate() {
        let colour = Palette99::pick(k).to_rgba();
        let marks = s.points.iter().map(move |&p| Circle::new(p, 4, colour.filled()));
        chart.draw_series(marks).map_err(text)?;
        chart
            .draw_series(LineSeries::new(s.points.iter().copied(), colour.stroke_width(2)))
            .map_err(text)?
            .label(s.name.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], colour.stroke_width(2)));
    }
    // Costs grow to the right: the upper left is where no line runs.
    legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
    root.present().map_err(text)
}

/// A white chart with its caption, axes, grid and axis descriptions.
fn frame<'a, X, Y>(
    root: &Area<'a>,
    titles: &Titles,
    x: X,
    y: Y,
) -> Result<ChartContext<'a, SVGBackend<'a>, Cartesian2d<X, Y>>, String>
where
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    root.fill(&WHITE).map_err(text)?;
    let mut chart = ChartBuilder::on(root)
        .caption(titles.title, (FONT, 20))
        .margin(16)
        .margin_right(40)
        .x_label_area_size(44)
        .y_label_area_size(72)
        .build_cartesian_2d(x, y)
        .map_err(text)?;
    (chart.configure_mesh())
        .x_desc(titles.x)
        .y_desc(titles.y)
        .x_labels(8)
        .y_labels(10)
        .max_light_lines(1)
        .x_label_formatter(&short)
        .y_label_formatter(&short)
        .draw()
        .map_err(text)?;
    Ok(chart)
}

/// A grid as coloured cells, 0 dark to `max` bright (viridis), NaN cells grey, with a colour
/// bar of the scale on the right.
pub fn heat_map(path: &Path, title: &str, grid: &Grid, max: f32) -> Result<(), String> {
    let max = if max > 0.0 { max } else { 1.0 };
    let root = SVGBackend::new(path, MAP_SIZE).into_drawing_area();
    root.fill(&WHITE).map_err(text)?;
    let (map_area, bar_area) = root.split_horizontally(MAP_SIZE.0 - 130);
    let (w, h) = (grid.width as i32, grid.height as i32);
    let mut chart = ChartBuilder::on(&map_area)
        .caption(title, (FONT, 16))
        .margin(16)
        .build_cartesian_2d(0..w, 0..h)
        .map_err(text)?;
    let cell = |k: usize| {
        let (x, y) = ((k % grid.width) as i32, h - 1 - (k / grid.width) as i32);
        let v = grid.values[k];
        let colour = if v.is_finite() {
            ViridisRGB.get_color_normalized(v.min(max), 0.0, max)
        } else {
            RGBColor(90, 90, 90)
        };
        Rectangle::new([(x, y), (x + 1, y + 1)], colour.filled())
    };
    chart.draw_series((0..grid.values.len()).map(cell)).map_err(text)?;
    colour_bar(&bar_area, max)?;
    root.present().map_err(text)
}

/// The heat map's scale: 0 at the foot to `max` at the head.
fn colour_bar(area: &Area<'_>, max: f32) -> Result<(), String> {
    let mut bar = ChartBuilder::on(area)
        .margin_top(56)
        .margin_bottom(16)
        .margin_right(8)
        .y_label_area_size(64)
        .build_cartesian_2d(0..1, 0.0..max as f64)
        .map_err(text)?;
    (bar.configure_mesh().disable_x_mesh().disable_x_axis())
        .y_desc("px")
        .y_label_formatter(&short)
        .label_style((FONT, 13))
        .draw()
        .map_err(text)?;
    let steps = 64;
    let band = |k: i32| {
        let (lo, hi) = (max as f64 * k as f64 / steps as f64, max as f64 * (k + 1) as f64 / steps as f64);
        let colour = ViridisRGB.get_color_normalized((lo + hi) as f32 / 2.0, 0.0, max);
        Rectangle::new([(0, lo), (1, hi)], colour.filled())
    };
    bar.draw_series((0..steps).map(band)).map_err(text)?;
    Ok(())
}

fn legend<'a, DB: DrawingBackend + 'a, CT: plotters::coord::CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
    at: SeriesLabelPosition,
) -> Result<(), String> {
    chart
        .configure_series_labels()
        .position(at)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font((FONT, 13))
        .draw()
        .map_err(text)
}

/// Where each label goes (pixels): beside its point (right of it, or left near the chart's
/// right edge), or the nearest row above or below that no label placed before it covers.
fn spread_labels<'l>(points: &[((i32, i32), &'l str)]) -> Vec<((i32, i32), &'l str)> {
    let mut placed: Vec<(i32, i32, i32)> = Vec::new();
    let mut out = Vec::new();
    for &((px, py), label) in points {
        let width = CHAR_PX * label.chars().count() as i32;
        // Left of the point where the label would run off the chart.
        let x = if px + 8 + width > SIZE.0 as i32 - 4 { px - 8 - width } else { px + 8 };
        let mut y = py - LABEL_PX - 2;
        for k in 0..40 {
            let dy = (k + 1) / 2 * (LABEL_PX + 1) * if k % 2 == 0 { 1 } else { -1 };
            let tried = py - LABEL_PX - 2 + dy;
            let clear = |&(bx, by, bw): &(i32, i32, i32)| {
                x + width <= bx || bx + bw <= x || tried + LABEL_PX <= by || by + LABEL_PX <= tried
            };
            if placed.iter().all(clear) {
                y = tried;
                break;
            }
        }
        placed.push((x, y, width));
        out.push(((x, y), label));
    }
    out
}

/// A linear axis padded by a twentieth each side, or a logarithmic one widened by a fifth of
/// a decade each side where the positive values span a decade or more.
fn axis(values: impl Iterator<Item = f64> + Clone) -> Axis {
    let finite = values.filter(|v| v.is_finite());
    let (lo, hi) = finite.clone().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(v), h.max(v)));
    let positive = finite.filter(|v| *v > 0.0);
    let min_positive = positive.fold(f64::INFINITY, f64::min);
    if lo.partial_cmp(&hi).is_none_or(|o| o == std::cmp::Ordering::Greater) {
        return Axis::Linear(0.0..1.0);
    }
    if min_positive.is_finite() && hi >= 10.0 * min_positive {
        // Zeros are drawn at the floor, a decade under the smallest positive value.
        let low = if lo <= 0.0 { min_positive / 10.0 } else { lo };
        let pad = 10f64.powf(0.2);
        return Axis::Log(low / pad..hi * pad);
    }
    let pad = if hi > lo { (hi - lo) / 20.0 } else { hi.abs().max(1.0) / 2.0 };
    let start = if lo >= 0.0 { (lo - pad).max(0.0) } else { lo - pad };
    Axis::Linear(start..hi + pad)
}

/// A tick label: up to four significant digits, no trailing zeros; powers of ten below 0.001
/// and from ten million.
fn short(v: &f64) -> String {
    let a = v.abs();
    if a == 0.0 {
        "0".into()
    } else if !(1e-3..1e7).contains(&a) {
        format!("{v:.0e}")
    } else {
        let digits = (3 - a.log10().floor() as i32).clamp(0, 6) as usize;
        let s = format!("{v:.digits$}");
        if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s }
    }
}

fn text(e: impl std::fmt::Display) -> String {
    e.to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_are_short() {
        assert_eq!(short(&10000.0), "10000");
        assert_eq!(short(&131072.0), "131072");
        assert_eq!(short(&0.125), "0.125");
        assert_eq!(short(&0.16754), "0.1675");
        assert_eq!(short(&2.5), "2.5");
        assert_eq!(short(&1e-5), "1e-5");
        assert_eq!(short(&0.0), "0");
    }

    #[test]
    fn axes_go_logarithmic_over_a_decade() {
        assert!(matches!(axis([0.1, 0.2].into_iter()), Axis::Linear(_)));
        assert!(matches!(axis([0.01, 0.2].into_iter()), Axis::Log(_)));
        let Axis::Log(r) = axis([0.0, 0.01, 1.0].into_iter()) else { panic!("a log axis") };
        assert!(r.start < 1e-3 && r.start > 1e-4, "zeros sit a decade under 0.01: {r:?}");
    }

    #[test]
    fn labels_never_cover_each_other() {
        let same = [((100, 100), "first"), ((100, 100), "second"), ((102, 101), "third")];
        let placed = spread_labels(&same);
        for (i, a) in placed.iter().enumerate() {
            for b in &placed[i + 1..] {
                assert!((a.0.1 - b.0.1).abs() >= LABEL_PX, "{a:?} and {b:?} overlap");
            }
        }
    }
}
