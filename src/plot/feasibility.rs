//! SVG plots of a run's feasibility, written into `DIR/plots/` beside the others:
//!
//! - `efforts.svg`: one panel per joint with its effort (`tau + suit`, and `tau` dashed when
//!   the suit adds anything) inside its capacity band, lower to upper, evaluated at the joint's
//!   angle at every sample (so an angle table shows as a band that bends);
//! - `angle_limits.svg`: one panel per joint with its angle (degrees) and the allowed range
//!   shaded, the limits drawn as lines;
//! - `base_reaction.svg`: the wrench the world exerts on the root link, force (N) above and
//!   moment about the root link's origin (N m) below, each with its magnitude and the foot
//!   restraint's limit when the capacity gives one.
//!
//! Each panel's caption states the numbers the band stands for (the capacity or the limits,
//! and the margin at the worst instant), so the file can be read without the table.

use std::path::Path;

use plotters::prelude::*;

use super::solve::{
    draw_curve, draw_mesh, legend, padded, render, thin_to, time_range, z, Area, DrawResult, Entry, Swatch, FONT,
    LEGEND_WIDTH, PALETTE, TITLE_SIZE, WIDTH,
};
use crate::assess::feasibility::Assessment;
use crate::error::Result;
use crate::solve::Solution;
use crate::task::Task;
use crate::util::{fmt::significant, io::AtomicFile};

/// Buckets a curve of a half-width panel is thinned to (about one per displayed pixel of its
/// chart, first, lowest, highest and last point of each kept).
const PANEL_BUCKETS: usize = 400;

/// `time` against `values`, thinned for a half-width panel.
fn curve(time: &[f64], values: &[f64]) -> Vec<(f64, Option<f64>)> {
    let points = time.iter().copied().zip(values.iter().copied()).collect();
    thin_to(points, PANEL_BUCKETS)
        .into_iter()
        .map(|(t, v)| (t, Some(v)))
        .collect()
}

/// Height of one row of joint panels (displayed px).
const ROW_HEIGHT: u32 = 300;
/// Height of the base reaction plot (two panels).
const BASE_HEIGHT: u32 = 860;
/// Caption size of a joint panel.
const CAPTION_SIZE: i32 = 17;
/// The capacity band and the allowed range.
const BAND: RGBColor = RGBColor(120, 190, 120);
const LIMIT: RGBColor = RGBColor(200, 40, 40);
const RIGID: RGBColor = RGBColor(120, 120, 120);

/// Draws `efforts.svg`, `angle_limits.svg` and `base_reaction.svg` into `dir`, each under a
/// temporary name, to be committed with the run's other files.
pub fn plots(dir: &Path, task: &Task, sol: &Solution, assessment: &Assessment) -> Result<Vec<AtomicFile>> {
    // One panel per joint; the free base's virtual coordinates are not joints.
    let nb = task.model.base_dofs;
    let nv = task.model.nv() - nb;
    let (cols, rows) = grid(nv);
    let joints_size = (WIDTH, ROW_HEIGHT * rows as u32 + 50);
    let mut files = Vec::with_capacity(3);
    files.push(render(&dir.join("efforts.svg"), joints_size, |root| {
        let title = format!("Joint efforts against capacity — {}", task.name);
        panels(root, &title, nv, cols, |area, d| {
            effort_panel(area, task, sol, assessment, d + nb)
        })
    })?);
    files.push(render(&dir.join("angle_limits.svg"), joints_size, |root| {
        let title = format!("Joint angles against their limits — {}", task.name);
        panels(root, &title, nv, cols, |area, d| {
            angle_panel(area, task, sol, assessment, d + nb)
        })
    })?);
    files.push(render(&dir.join("base_reaction.svg"), (WIDTH, BASE_HEIGHT), |root| {
        base_plot(root, task, sol, assessment)
    })?);
    Ok(files)
}

/// Columns and rows of the joint panels: two columns from two joints on.
fn grid(n: usize) -> (usize, usize) {
    let cols = if n > 1 { 2 } else { 1 };
    (cols, n.div_ceil(cols).max(1))
}

/// A titled figure split into one panel per joint, drawn by `draw`.
fn panels(
    root: &Area<'_>,
    title: &str,
    n: usize,
    cols: usize,
    mut draw: impl FnMut(&Area<'_>, usize) -> DrawResult,
) -> DrawResult {
    let area = root.margin(z(6), 0, 0, 0).titled(title, (FONT, z(TITLE_SIZE)))?;
    if n == 0 {
        return area.draw(&Text::new("no joints to plot", (z(20), z(20)), (FONT, z(CAPTION_SIZE))));
    }
    let (_, rows) = grid(n);
    for (d, cell) in area.split_evenly((rows, cols)).iter().enumerate().take(n) {
        draw(cell, d)?;
    }
    Ok(())
}

/// One chart in `area` over the run's time with `caption`, y from `lo` to `hi` (padded).
fn chart<'a, 'b>(
    area: &'a Area<'b>,
    caption: &str,
    ydesc: &str,
    time: &[f64],
    (lo, hi): (f64, f64),
) -> DrawResult<super::solve::Chart<'a, 'b>> {
    let (y0, y1) = padded(lo, hi, 0.08);
    let (t0, t1) = time_range(time);
    let mut chart = ChartBuilder::on(area)
        .margin(z(8))
        .margin_right(z(14))
        .caption(caption, (FONT, z(CAPTION_SIZE)))
        .x_label_area_size(z(44))
        .y_label_area_size(z(70))
        .build_cartesian_2d(t0..t1, y0..y1)?;
    draw_mesh(&mut chart, "time (s)", ydesc, (t1 - t0, 5), (y1 - y0, 5))?;
    Ok(chart)
}

/// `points` without the inner points of runs at one value (a constant bound is two points).
fn without_flat_runs(points: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    let n = points.len();
    (0..n)
        .filter(|&i| i == 0 || i + 1 == n || points[i - 1].1 != points[i].1 || points[i + 1].1 != points[i].1)
        .map(|i| points[i])
        .collect()
}

/// A shaded band between `lower` and `upper` over `time` (each thinned like a curve).
fn band(chart: &mut super::solve::Chart<'_, '_>, time: &[f64], lower: &[f64], upper: &[f64]) -> DrawResult {
    let edge = |v: &[f64]| {
        without_flat_runs(thin_to(
            time.iter().copied().zip(v.iter().copied()).collect(),
            PANEL_BUCKETS,
        ))
    };
    let (up, down) = (edge(upper), edge(lower));
    let outline: Vec<(f64, f64)> = up.iter().copied().chain(down.iter().rev().copied()).collect();
    chart.draw_series(std::iter::once(Polygon::new(outline, BAND.mix(0.22).filled())))?;
    for edge in [up, down] {
        chart.draw_series(LineSeries::new(edge, BAND.stroke_width(z(1) as u32)))?;
    }
    Ok(())
}

/// Joint `d`'s column of a flat samples x nv array.
fn column(values: &[f64], nv: usize, d: usize) -> Vec<f64> {
    values.chunks_exact(nv).map(|row| row[d]).collect()
}

fn span(series: &[&[f64]]) -> (f64, f64) {
    series
        .iter()
        .flat_map(|s| s.iter())
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)))
}

/// `a / b` for a constant capacity, `a .. b / c .. d` for one that changes with the angle.
fn range_text(lower: &[f64], upper: &[f64]) -> String {
    let (l0, l1) = span(&[lower]);
    let (u0, u1) = span(&[upper]);
    let one = |a: f64, b: f64| {
        if a == b {
            significant(a)
        } else {
            format!("{} .. {}", significant(a), significant(b))
        }
    };
    format!("{} / {}", one(l0, l1), one(u0, u1))
}

/// Joint `d`'s effort inside its capacity band.
fn effort_panel(area: &Area<'_>, task: &Task, sol: &Solution, a: &Assessment, d: usize) -> DrawResult {
    let dof = &task.model.dofs[d];
    let nv = sol.nv;
    let unit = if dof.kind.is_rotational() { "N m" } else { "N" };
    let effort = column(&a.effort, nv, d);
    let tau = column(&sol.tau, nv, d);
    let q = column(&sol.q, nv, d);
    let qd = column(&sol.qd, nv, d);
    // The band the verdict judges: at each sample's angle and rate.
    let bounds: Option<(Vec<f64>, Vec<f64>)> = task.capacity.joints[d].as_ref().map(|_| {
        q.iter()
            .zip(&qd)
            .map(|(&v, &w)| task.capacity.at_rate(d, v, w).expect("a capacity"))
            .unzip()
    });
    let margin = &a.verdict.joints[d - task.model.base_dofs];
    let caption = match (&bounds, margin.effort_pct) {
        (Some((lo, hi)), Some(p)) => format!(
            "{}: capacity {} {unit}, margin {} %",
            dof.name,
            range_text(lo, hi),
            significant(p)
        ),
        _ => format!("{}: no strength data, not judged", dof.name),
    };
    let suit = !task.suit.is_empty();
    let mut all: Vec<&[f64]> = vec![&effort];
    if suit {
        all.push(&tau);
    }
    if let Some((lo, hi)) = &bounds {
        all.push(lo);
        all.push(hi);
    }
    let mut chart = chart(area, &caption, unit, &sol.time, span(&all))?;
    if let Some((lo, hi)) = &bounds {
        band(&mut chart, &sol.time, lo, hi)?;
    }
    if suit {
        draw_curve(&mut chart, curve(&sol.time, &tau).into_iter(), RIGID, 1, true)?;
    }
    draw_curve(
        &mut chart,
        curve(&sol.time, &effort).into_iter(),
        PALETTE[d % PALETTE.len()],
        2,
        false,
    )?;
    Ok(())
}

/// Joint `d`'s angle (degrees for a rotational joint, mm for a prismatic one) with its range.
fn angle_panel(area: &Area<'_>, task: &Task, sol: &Solution, a: &Assessment, d: usize) -> DrawResult {
    let dof = &task.model.dofs[d];
    let (scale, unit) = if dof.kind.is_rotational() {
        (180.0 / std::f64::consts::PI, "deg")
    } else {
        (1000.0, "mm")
    };
    let q: Vec<f64> = column(&sol.q, sol.nv, d).iter().map(|v| v * scale).collect();
    let (lo, hi) = span(&[&q]);
    let margin = &a.verdict.joints[d - task.model.base_dofs];
    let (caption, range) = match margin.angle.filter(|_| dof.has_position_limits()) {
        Some(m) => {
            let (lower, upper) = (dof.lower * scale, dof.upper * scale);
            // The view holds the motion and the nearer limit, so the margin shows.
            let nearer = if (lo - lower).abs() < (upper - hi).abs() {
                lower
            } else {
                upper
            };
            let caption = format!(
                "{}: limits {} / {} {unit}, margin {} {unit}",
                dof.name,
                significant(lower),
                significant(upper),
                significant(m * scale)
            );
            (caption, (lo.min(nearer), hi.max(nearer)))
        }
        None => (format!("{}: no limit", dof.name), (lo, hi)),
    };
    let mut chart = chart(area, &caption, unit, &sol.time, range)?;
    if dof.has_position_limits() {
        let (y0, y1) = {
            let r = chart.y_range();
            (r.start, r.end)
        };
        let clip = |v: f64| v.clamp(y0, y1);
        let (lower, upper) = (dof.lower * scale, dof.upper * scale);
        let n = sol.time.len();
        band(&mut chart, &sol.time, &vec![clip(lower); n], &vec![clip(upper); n])?;
        let (t0, t1) = time_range(&sol.time);
        for limit in [lower, upper].into_iter().filter(|l| (y0..=y1).contains(l)) {
            chart.draw_series(LineSeries::new(
                [(t0, limit), (t1, limit)],
                LIMIT.stroke_width(z(2) as u32),
            ))?;
        }
    }
    draw_curve(
        &mut chart,
        curve(&sol.time, &q).into_iter(),
        PALETTE[d % PALETTE.len()],
        2,
        false,
    )?;
    Ok(())
}

/// The base reaction: force above, moment below, each component and the magnitude.
fn base_plot(root: &Area<'_>, task: &Task, sol: &Solution, a: &Assessment) -> DrawResult {
    let title = format!("Base reaction on '{}' (world axes) — {}", task.model.root, task.name);
    let area = root.margin(z(6), 0, 0, 0).titled(&title, (FONT, z(TITLE_SIZE)))?;
    let (_, h) = area.dim_in_pixel();
    let (top, bottom) = area.split_vertically(h / 2);
    let force: Vec<[f64; 3]> = a.base.iter().map(|w| w.force.into()).collect();
    let moment: Vec<[f64; 3]> = a.base.iter().map(|w| w.moment.into()).collect();
    let b = a.verdict.base.as_ref();
    let peak = |v: f64, t: f64, unit: &str| format!("peak {} {unit} at t = {} s", significant(v), significant(t));
    base_panel(
        &top,
        sol,
        &force,
        ("force (N)", "f"),
        b.map(|b| peak(b.force, b.force_time, "N")),
        task.capacity.base_force,
    )?;
    base_panel(
        &bottom,
        sol,
        &moment,
        ("moment about the root link's origin (N m)", "m"),
        b.map(|b| peak(b.moment, b.moment_time, "N m")),
        task.capacity.base_moment,
    )
}

fn base_panel(
    area: &Area<'_>,
    sol: &Solution,
    values: &[[f64; 3]],
    (desc, letter): (&str, &str),
    peak: Option<String>,
    limit: Option<f64>,
) -> DrawResult {
    let (chart_area, legend_area) = area.split_horizontally(z((WIDTH - LEGEND_WIDTH) as i32));
    let norm: Vec<f64> = values
        .iter()
        .map(|v| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt())
        .collect();
    let comps: Vec<Vec<f64>> = (0..3).map(|c| values.iter().map(|v| v[c]).collect()).collect();
    let mut all: Vec<&[f64]> = comps.iter().map(Vec::as_slice).collect();
    all.push(&norm);
    let (mut lo, mut hi) = span(&all);
    if let Some(l) = limit {
        (lo, hi) = (lo.min(-0.0), hi.max(l));
    }
    let caption = match (&peak, limit) {
        (Some(p), Some(l)) => format!("{p}, limit {}", significant(l)),
        (Some(p), None) => format!("{p}, no limit"),
        _ => String::new(),
    };
    let mut chart = chart(&chart_area, &caption, desc, &sol.time, (lo, hi))?;
    let mut entries = Vec::new();
    for (c, axis) in ["x", "y", "z"].iter().enumerate() {
        let points = sol.time.iter().zip(&comps[c]).map(|(&t, &v)| (t, Some(v)));
        draw_curve(&mut chart, points, PALETTE[c], 2, false)?;
        entries.push(Entry {
            label: format!("{letter}{axis}"),
            swatch: Swatch::Line(PALETTE[c], 2),
        });
    }
    let points = sol.time.iter().zip(&norm).map(|(&t, &v)| (t, Some(v)));
    draw_curve(&mut chart, points, BLACK, 2, true)?;
    entries.push(Entry {
        label: format!("|{letter}|"),
        swatch: Swatch::Dashed(BLACK),
    });
    if let Some(l) = limit {
        let (t0, t1) = time_range(&sol.time);
        chart.draw_series(LineSeries::new([(t0, l), (t1, l)], LIMIT.stroke_width(z(2) as u32)))?;
        entries.push(Entry {
            label: "limit".into(),
            swatch: Swatch::Line(LIMIT, 2),
        });
    }
    legend(&legend_area, 40, &entries, &[])
}
