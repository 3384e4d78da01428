//! Pictures of a sweep (SVG): for one varied key, each joint's peak effort and the capacity it
//! meets against the varied value (`sweep_efforts.svg`); for two, a heat map of the smallest
//! margin over the grid with the feasibility boundary, the margin's zero contour, drawn on it
//! (`sweep_margin.svg`); for three or more, the same map over the first two keys, each cell the
//! worst case over the other keys' values ([`margin_cells`]). Angles are shown in degrees.
//! Failed variants are left out (gaps in the curves, grey cells).

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::{Error, Result};
use crate::sweep::find::display_unit;
use crate::sweep::study::Row;
use crate::sweep::table::Meta;
use crate::units::Dim;

type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;
type DrawResult = std::result::Result<(), DrawingAreaErrorKind<std::io::Error>>;

const FONT: &str = "sans-serif";
const EFFORT: RGBColor = RGBColor(31, 119, 180);
const CAPACITY: RGBColor = RGBColor(214, 39, 40);
const FAILED: RGBColor = RGBColor(200, 200, 200);
const NEGATIVE: RGBColor = RGBColor(215, 48, 39);
const POSITIVE: RGBColor = RGBColor(49, 130, 189);

/// The unit kind of an SI unit name as `sweep.json` stores it.
pub fn dim_of_unit(unit: &str) -> Dim {
    match unit {
        "rad" => Dim::Angle,
        "m" => Dim::Length,
        "s" => Dim::Time,
        "Hz" => Dim::Rate,
        "kg" => Dim::Mass,
        _ => Dim::Plain,
    }
}

/// The SI unit name of a unit kind.
pub fn unit_of_dim(dim: Dim) -> &'static str {
    dim.si_unit()
}

/// An axis title and the factor its SI values are shown with.
fn axis_title(meta: &Meta, k: usize) -> (String, f64) {
    let (scale, unit) = display_unit(dim_of_unit(&meta.units[k]));
    let unit = unit.trim();
    let title = if unit.is_empty() {
        meta.keys[k].clone()
    } else {
        format!("{} ({unit})", meta.keys[k])
    };
    (title, scale)
}

/// The pictures of a sweep, by file name: the efforts for a 1-D sweep, the margin map for two
/// keys or more (none when no variant succeeded).
pub fn draw(meta: &Meta, rows: &[Row]) -> Result<Vec<(&'static str, String)>> {
    if rows.iter().all(|r| r.outcome.is_err()) {
        return Ok(Vec::new());
    }
    let fail = |e: String| Error::input("", "sweep pictures", format!("cannot draw ({e})"));
    Ok(match meta.keys.len() {
        1 => {
            let cols = meta.joints.len().clamp(1, 3);
            let lines = meta.joints.len().div_ceil(cols).max(1);
            let size = (360 * cols as u32 + 40, 300 * lines as u32 + 60);
            vec![(
                "sweep_efforts.svg",
                render(size, |root| efforts(root, meta, rows, cols)).map_err(fail)?,
            )]
        }
        0 => Vec::new(),
        _ => vec![(
            "sweep_margin.svg",
            render((900, 640), |root| margin_map(root, meta, rows)).map_err(fail)?,
        )],
    })
}

fn render(size: (u32, u32), draw: impl FnOnce(&Area<'_>) -> DrawResult) -> std::result::Result<String, String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE)
            .and_then(|_| draw(&root))
            .and_then(|_| root.present())
            .map_err(|e| e.to_string())?;
    }
    if svg.contains("NaN") {
        return Err("the picture would hold a value that is not a number".into());
    }
    Ok(svg)
}

/// The lowest and highest of `values`, widened when they are equal, padded by 5 %.
fn span(values: impl Iterator<Item = f64>, from_zero: bool) -> (f64, f64) {
    let (mut lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if from_zero {
        lo = lo.min(0.0);
    }
    if hi - lo <= 1e-12 * hi.abs().max(1.0) {
        let d = 0.5 * hi.abs().max(1.0);
        return (lo - d, hi + d);
    }
    let pad = 0.05 * (hi - lo);
    (if from_zero && lo == 0.0 { 0.0 } else { lo - pad }, hi + pad)
}

/// Each joint's peak effort and the capacity at it, one panel per joint.
fn efforts(root: &Area<'_>, meta: &Meta, rows: &[Row], cols: usize) -> DrawResult {
    let (title, scale) = axis_title(meta, 0);
    let root = root.titled(
        &format!(
            "peak effort |tau + suit| (solid) and the capacity it meets (dashed) against {}",
            meta.keys[0]
        ),
        (FONT, 18),
    )?;
    let lines = meta.joints.len().div_ceil(cols).max(1);
    let panels = root.split_evenly((lines, cols));
    let xs: Vec<f64> = rows.iter().map(|r| r.values[0] * scale).collect();
    let (x0, x1) = span(xs.iter().copied(), false);
    for (j, (name, area)) in meta.joints.iter().zip(&panels).enumerate() {
        let effort = |r: &Row| r.outcome.as_ref().ok().map(|m| m.peak_effort[j]);
        let capacity = |r: &Row| r.outcome.as_ref().ok().and_then(|m| m.peak_capacity[j]);
        let (y0, y1) = span(rows.iter().flat_map(|r| [effort(r), capacity(r)]).flatten(), true);
        let mut chart = ChartBuilder::on(area)
            .caption(name, (FONT, 16))
            .margin(8)
            .x_label_area_size(40)
            .y_label_area_size(56)
            .build_cartesian_2d(x0..x1, y0..y1)?;
        chart
            .configure_mesh()
            .x_desc(&title)
            .y_desc("N m (N)")
            .label_style((FONT, 12))
            .axis_desc_style((FONT, 13))
            .x_labels(6)
            .y_labels(6)
            .light_line_style(RGBColor(244, 244, 244))
            .draw()?;
        for (series, colour, dashed) in [
            (&effort as &dyn Fn(&Row) -> Option<f64>, EFFORT, false),
            (&capacity, CAPACITY, true),
        ] {
            for run in runs(rows.iter().zip(&xs).map(|(r, &x)| (x, series(r)))) {
                let style = colour.stroke_width(2);
                if dashed {
                    chart.draw_series(DashedLineSeries::new(run.clone(), 7, 4, style))?;
                } else {
                    chart.draw_series(LineSeries::new(run.clone(), style))?;
                    chart.draw_series(run.iter().map(|&p| Circle::new(p, 2, colour.filled())))?;
                }
            }
        }
    }
    Ok(())
}

/// The unbroken stretches of a curve with missing values.
fn runs(points: impl Iterator<Item = (f64, Option<f64>)>) -> Vec<Vec<(f64, f64)>> {
    let mut out = vec![Vec::new()];
    for (x, y) in points {
        match y.filter(|y| y.is_finite()) {
            Some(y) => out.last_mut().expect("one run").push((x, y)),
            None if !out.last().expect("one run").is_empty() => out.push(Vec::new()),
            None => {}
        }
    }
    out.retain(|r| !r.is_empty());
    out
}

/// The edges of the cells around sorted centres: midpoints, the ends half a step out.
fn edges(centres: &[f64]) -> Vec<f64> {
    let n = centres.len();
    if n == 1 {
        let d = 0.5 * centres[0].abs().max(1.0);
        return vec![centres[0] - d, centres[0] + d];
    }
    let mut e = Vec::with_capacity(n + 1);
    e.push(centres[0] - 0.5 * (centres[1] - centres[0]));
    for k in 0..n - 1 {
        e.push(0.5 * (centres[k] + centres[k + 1]));
    }
    e.push(centres[n - 1] + 0.5 * (centres[n - 1] - centres[n - 2]));
    e
}

/// The colour of margin `m` on a scale from `limit.0` (< 0) to `limit.1` (> 0): red below zero,
/// blue above, white at zero, each side full at its end.
fn shade(m: f64, limit: (f64, f64)) -> RGBColor {
    let t = if m < 0.0 { -m / limit.0 } else { m / limit.1 }.clamp(-1.0, 1.0);
    let (c, t) = if t < 0.0 { (NEGATIVE, -t) } else { (POSITIVE, t) };
    let mix = |a: u8| (255.0 + (a as f64 - 255.0) * t).round() as u8;
    RGBColor(mix(c.0), mix(c.1), mix(c.2))
}

/// The margin of row `r`, when it was solved and has one.
fn margin(r: &Row) -> Option<f64> {
    r.outcome
        .as_ref()
        .ok()
        .and_then(|m| m.min_margin_pct)
        .filter(|m| m.is_finite())
}

/// The cells of the margin map over the first two keys, by grid position (the second key
/// fastest): each cell's smallest margin over the values of the other keys (the variant itself
/// for two keys), and whether all of them were solved. A cell where a variant failed has no
/// margin, since its worst case is that failure (grey); one whose variants were solved without
/// a margin (nothing is checked) has none either (white).
pub fn margin_cells(meta: &Meta, rows: &[Row]) -> (Vec<Option<f64>>, Vec<bool>) {
    let (nx, ny) = (meta.values[0].len(), meta.values[1].len());
    let others: usize = meta.values[2..].iter().map(Vec::len).product();
    let mut cells: Vec<Option<f64>> = vec![None; nx * ny];
    let mut solved = vec![true; nx * ny];
    let mut seen = vec![false; nx * ny];
    for r in rows.iter().filter(|r| r.variant < nx * ny * others) {
        let k = r.variant / others;
        seen[k] = true;
        solved[k] &= r.outcome.is_ok();
        if let Some(m) = margin(r) {
            cells[k] = Some(cells[k].map_or(m, |c: f64| c.min(m)));
        }
    }
    for k in 0..nx * ny {
        solved[k] &= seen[k];
        if !solved[k] {
            cells[k] = None;
        }
    }
    (cells, solved)
}

/// The map's title: what a cell is, and over which keys it is the worst case.
fn margin_title(meta: &Meta) -> String {
    let what = match &meta.keys[2..] {
        [] => "smallest margin (%) over every joint and the base".to_string(),
        others => format!("smallest margin (%), worst over {}", others.join(", ")),
    };
    format!("{what}; black line: the feasibility boundary (margin 0)")
}

/// The heat map of the smallest margin with its zero contour.
fn margin_map(root: &Area<'_>, meta: &Meta, rows: &[Row]) -> DrawResult {
    let (xt, xs) = axis_title(meta, 0);
    let (yt, ys) = axis_title(meta, 1);
    let xv: Vec<f64> = meta.values[0].iter().map(|v| v * xs).collect();
    let yv: Vec<f64> = meta.values[1].iter().map(|v| v * ys).collect();
    let (nx, ny) = (xv.len(), yv.len());
    let (grid, solved) = margin_cells(meta, rows);
    // Each side's scale ends at its largest margin, at most 100 % (an effort far beyond its
    // capacity is as red as one twice it).
    let below = grid.iter().flatten().fold(-1e-9f64, |a, &m| a.min(m)).max(-100.0);
    let above = grid.iter().flatten().fold(1e-9f64, |a, &m| a.max(m)).min(100.0);
    let limit = (below, above);
    let (xe, ye) = (sorted_edges(&xv), sorted_edges(&yv));
    let root = root.titled(&margin_title(meta), (FONT, 16))?;
    let (map, bar) = root.split_horizontally(800);
    let (xa, xb) = (
        xe.iter().copied().fold(f64::INFINITY, f64::min),
        xe.iter().copied().fold(f64::NEG_INFINITY, f64::max),
    );
    let (ya, yb) = (
        ye.iter().copied().fold(f64::INFINITY, f64::min),
        ye.iter().copied().fold(f64::NEG_INFINITY, f64::max),
    );
    let mut chart = ChartBuilder::on(&map)
        .margin(12)
        .x_label_area_size(48)
        .y_label_area_size(70)
        .build_cartesian_2d(xa..xb, ya..yb)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(&xt)
        .y_desc(&yt)
        .label_style((FONT, 13))
        .axis_desc_style((FONT, 15))
        .draw()?;
    let cell_edges = |e: &[f64], v: &[f64], i: usize| {
        // Edges were computed for the values in order; they follow the values' own order.
        let (a, b) = (e[i], e[i + 1]);
        if v.len() > 1 && v[v.len() - 1] < v[0] {
            (b, a)
        } else {
            (a, b)
        }
    };
    for i in 0..nx {
        for j in 0..ny {
            let k = i * ny + j;
            let colour = match grid[k] {
                Some(m) => shade(m, limit),
                None if solved[k] => WHITE,
                None => FAILED,
            };
            let (x0, x1) = cell_edges(&xe, &xv, i);
            let (y0, y1) = cell_edges(&ye, &yv, j);
            chart.draw_series(std::iter::once(Rectangle::new([(x0, y0), (x1, y1)], colour.filled())))?;
        }
    }
    for seg in zero_contour(&xv, &yv, &grid) {
        chart.draw_series(LineSeries::new(seg.to_vec(), BLACK.stroke_width(3)))?;
    }
    colour_bar(&bar, limit)
}

/// The cell edges of values in either order (edges listed in the values' order).
fn sorted_edges(v: &[f64]) -> Vec<f64> {
    if v.len() > 1 && v[v.len() - 1] < v[0] {
        let rev: Vec<f64> = v.iter().rev().copied().collect();
        let mut e = edges(&rev);
        e.reverse();
        e
    } else {
        edges(v)
    }
}

/// The colour scale beside the map.
fn colour_bar(area: &Area<'_>, limit: (f64, f64)) -> DrawResult {
    let mut chart = ChartBuilder::on(area)
        .margin_top(60)
        .margin_bottom(60)
        .margin_right(10)
        .y_label_area_size(48)
        .build_cartesian_2d(0.0..1.0, limit.0..limit.1)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_desc("%")
        .label_style((FONT, 12))
        .draw()?;
    let steps = 60;
    for s in 0..steps {
        let a = limit.0 + (limit.1 - limit.0) * s as f64 / steps as f64;
        let b = limit.0 + (limit.1 - limit.0) * (s + 1) as f64 / steps as f64;
        chart.draw_series(std::iter::once(Rectangle::new(
            [(0.0, a), (1.0, b)],
            shade(0.5 * (a + b), limit).filled(),
        )))?;
    }
    chart.draw_series(std::iter::once(PathElement::new(
        vec![(0.0, 0.0), (1.0, 0.0)],
        BLACK.stroke_width(2),
    )))?;
    Ok(())
}

/// The zero contour of `m` over the grid of centres `x` by `y` (marching squares, linear
/// along the edges; squares with a missing corner are skipped), as line segments.
pub fn zero_contour(x: &[f64], y: &[f64], m: &[Option<f64>]) -> Vec<[(f64, f64); 2]> {
    let ny = y.len();
    let at = |i: usize, j: usize| m[i * ny + j];
    let mut out = Vec::new();
    for i in 0..x.len().saturating_sub(1) {
        for j in 0..ny.saturating_sub(1) {
            let (Some(a), Some(b), Some(c), Some(d)) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)) else {
                continue;
            };
            // Corners counter-clockwise from (i, j), and the crossings on the edges between them.
            let corners = [
                (x[i], y[j], a),
                (x[i + 1], y[j], b),
                (x[i + 1], y[j + 1], c),
                (x[i], y[j + 1], d),
            ];
            let mut cross = Vec::with_capacity(4);
            for e in 0..4 {
                let (p, q) = (corners[e], corners[(e + 1) % 4]);
                if (p.2 < 0.0) != (q.2 < 0.0) {
                    let t = p.2 / (p.2 - q.2);
                    cross.push((p.0 + t * (q.0 - p.0), p.1 + t * (q.1 - p.1)));
                }
            }
            match cross.len() {
                2 => out.push([cross[0], cross[1]]),
                4 => {
                    // A saddle: the centre's sign decides which corners join.
                    let centre = 0.25 * (a + b + c + d);
                    if (centre < 0.0) == (a < 0.0) {
                        out.push([cross[0], cross[1]]);
                        out.push([cross[2], cross[3]]);
                    } else {
                        out.push([cross[1], cross[2]]);
                        out.push([cross[3], cross[0]]);
                    }
                }
                _ => {}
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_zero_contour_of_a_plane_is_its_zero_line() {
        // m = x + y - 1 on a 3 x 3 grid: the contour lies on x + y = 1.
        let v = [0.0, 0.5, 1.0];
        let m: Vec<Option<f64>> = v
            .iter()
            .flat_map(|&x| v.iter().map(move |&y| Some(x + y - 1.0)))
            .collect();
        let segs = zero_contour(&v, &v, &m);
        assert!(!segs.is_empty());
        for s in &segs {
            for p in s {
                assert!((p.0 + p.1 - 1.0).abs() < 1e-12, "{p:?}");
            }
        }
    }

    /// A solved row of margin `m` (or a failed one), with nothing else in it.
    fn row(variant: usize, m: Option<f64>) -> Row {
        let metrics = |m| crate::sweep::study::Metrics {
            feasible: m >= 0.0,
            status: if m >= 0.0 {
                crate::assess::feasibility::Status::Feasible
            } else {
                crate::assess::feasibility::Status::NotFeasible
            },
            unjudged: Vec::new(),
            limiting: Vec::new(),
            tightest: None,
            min_margin_pct: Some(m),
            peak_tau: Vec::new(),
            peak_effort: Vec::new(),
            peak_capacity: Vec::new(),
            effort_margin_pct: Vec::new(),
            max_path_error: 0.0,
            clearance: None,
        };
        Row {
            variant,
            values: Vec::new(),
            outcome: m.map(metrics).ok_or_else(|| "out of reach".to_string()),
            warnings: Vec::new(),
        }
    }

    #[test]
    fn a_cell_of_three_keys_is_the_worst_over_the_third_and_a_failure_is_worst() {
        let meta = Meta {
            task: "t.yaml".into(),
            hash: String::new(),
            keys: vec!["a".into(), "b".into(), "c".into()],
            values: vec![vec![0.0, 1.0], vec![0.0, 1.0], vec![0.0, 1.0, 2.0]],
            units: vec![String::new(); 3],
            joints: Vec::new(),
            variants: 12,
            shard: None,
            warnings: Vec::new(),
        };
        // Margin 10 a + 3 b - 4 c, the last variant (a = 1, b = 1, c = 2) failed.
        let rows: Vec<Row> = (0..12)
            .map(|v| {
                let (a, b, c) = ((v / 6) as f64, ((v / 3) % 2) as f64, (v % 3) as f64);
                row(v, (v != 11).then_some(10.0 * a + 3.0 * b - 4.0 * c))
            })
            .collect();
        let (cells, solved) = margin_cells(&meta, &rows);
        assert_eq!(cells, [Some(-8.0), Some(-5.0), Some(2.0), None]);
        assert_eq!(solved, [true, true, true, false]);
        assert!(margin_title(&meta).contains("worst over c;"));
        let pictures = draw(&meta, &rows).unwrap();
        assert_eq!(pictures.len(), 1);
        assert_eq!(pictures[0].0, "sweep_margin.svg");
        assert!(pictures[0].1.contains("worst over c"));
    }
}
