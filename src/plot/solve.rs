//! SVG plots of a solved task (`solve`) and of its verification (`verify`), written into
//! `DIR/plots/`.
//!
//! `solve` draws the joint histories against time (the paper's Figs. 3-6), the end-effector trace
//! against the commanded path (Fig. 8) and a stick figure of the robot at several instants
//! (Fig. 1). `verify` draws the solved histories against the dynamic replay and the Kane torques
//! against the mass-matrix route (Figs. 9-12), and the replayed end-effector trace.
//!
//! Rotational joints are plotted in degrees; prismatic joints, when the robot has any, get a
//! panel of their own below, in millimetres (and newtons for their forces). Trace and posture
//! plots use equal scales on both axes. Legends sit in a column beside the curves. Values that are
//! not finite are left out of the curves, so no file ever holds `NaN`. Every file is rendered to
//! memory first and then written atomically.

use std::ops::Range;
use std::path::Path;

use nalgebra::Vector3;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::algorithm::kinematics::{self, Data};
use crate::animation::geometry::PayloadBox;
use crate::error::{Error, Result};
use crate::multibody::model::Model;
use crate::solve::Solution;
use crate::task::{Task, ROW_NAMES};
use crate::util::io::AtomicFile;
use crate::verify::Replay;

pub(super) type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;
pub(super) type Chart<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;
pub(super) type DrawResult<T = ()> = std::result::Result<T, DrawingAreaErrorKind<std::io::Error>>;

/// Size of a one-panel plot (px).
pub(super) const WIDTH: u32 = 900;
pub(super) const HEIGHT: u32 = 560;
/// Height of a plot with a second panel for prismatic joints (px).
const TWO_PANEL_HEIGHT: u32 = 860;
/// Width of the legend column at the right (px).
pub(super) const LEGEND_WIDTH: u32 = 240;
pub(super) const FONT: &str = "sans-serif";
/// Font sizes as plotters takes them (it draws text at 1/1.24 of the size given).
pub(super) const TITLE_SIZE: i32 = 26;
pub(super) const DESC_SIZE: i32 = 20;
const TICK_SIZE: i32 = 18;
const LEGEND_SIZE: i32 = 18;
pub(super) const NOTE_SIZE: i32 = 16;
/// Every length is drawn at this many backend pixels per displayed pixel: plotters rounds
/// coordinates to whole backend pixels, and the finer grid keeps slow curves from looking stepped.
pub(super) const S: i32 = 4;
/// Number of replayed markers drawn along each curve.
const MARKERS: usize = 40;
/// Number of instants of the posture plot.
const INSTANTS: usize = 5;
/// Distinct colours for the joints (Tableau 10); beyond ten joints they repeat, dashed.
pub(super) const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];
const GRID_BOLD: RGBColor = RGBColor(222, 222, 222);
const GRID_LIGHT: RGBColor = RGBColor(244, 244, 244);
const LEGEND_BORDER: RGBColor = RGBColor(190, 190, 190);
const NOTE_COLOUR: RGBColor = RGBColor(70, 70, 70);
const COMMANDED: RGBColor = RGBColor(235, 140, 140);
const ACHIEVED: RGBColor = RGBColor(25, 70, 170);
const SOLVED_BAND: RGBColor = RGBColor(150, 185, 235);
const REPLAYED: RGBColor = RGBColor(205, 85, 0);
const START: RGBColor = RGBColor(30, 140, 60);
const END_EFFECTOR: RGBColor = RGBColor(200, 30, 30);

/// Draws `angles.svg`, `velocities.svg`, `accelerations.svg`, `torques.svg`, `path.svg` and
/// `posture.svg` for a solved task into `dir`, each under a temporary name, to be committed with
/// the run's other files ([`crate::util::io::Batch`]).
///
/// The six plots are drawn on two threads, three each.
pub fn solve_plots(dir: &Path, task: &Task, sol: &Solution) -> Result<Vec<AtomicFile>> {
    let time_plots = |quantities: &[Series], files: &mut Vec<AtomicFile>| -> Result<()> {
        for &q in quantities {
            let path = dir.join(q.file());
            files.push(render(&path, time_plot_size(&task.model), |root| {
                let title = format!("{} — {}", q.title(), task.name);
                time_plot(root, &title, task, sol, q, q.solved(sol), None)
            })?);
        }
        Ok(())
    };
    std::thread::scope(|scope| {
        let other = scope.spawn(|| -> Result<Vec<AtomicFile>> {
            let mut files = Vec::new();
            time_plots(&[Series::Position, Series::Velocity], &mut files)?;
            files.push(render(&dir.join("path.svg"), (WIDTH, HEIGHT), |root| {
                path_plot(root, task, sol)
            })?);
            Ok(files)
        });
        let here = (|| -> Result<Vec<AtomicFile>> {
            let mut files = Vec::new();
            time_plots(&[Series::Acceleration, Series::Effort], &mut files)?;
            files.push(render(&dir.join("posture.svg"), (WIDTH, HEIGHT), |root| {
                posture_plot(root, task, sol)
            })?);
            Ok(files)
        })();
        let other = other.join().expect("plotting does not panic");
        let (mut first, second) = (other?, here?);
        first.extend(second);
        Ok(first)
    })
}

/// Draws `replay_angles.svg`, `replay_velocities.svg`, `replay_accelerations.svg`,
/// `replay_torques.svg` and `replay_path.svg` for a verified task into `dir`, each under a
/// temporary name (as [`solve_plots`]).
pub fn verify_plots(dir: &Path, task: &Task, sol: &Solution, replay: &Replay) -> Result<Vec<AtomicFile>> {
    let mut files = Vec::new();
    for q in Series::ALL {
        let path = dir.join(format!("replay_{}", q.file()));
        let other = match q {
            Series::Position => &replay.q,
            Series::Velocity => &replay.qd,
            Series::Acceleration => &replay.qdd,
            Series::Effort => &replay.tau_mass_matrix,
        };
        let compare = Compare {
            values: other,
            solved_label: if q == Series::Effort { "Kane" } else { "solved" },
            other_label: if q == Series::Effort {
                "M(q) qdd + h"
            } else {
                "dynamic replay"
            },
        };
        files.push(render(&path, time_plot_size(&task.model), |root| {
            let title = if q == Series::Effort {
                format!("Joint torques: Kane vs mass matrix — {}", task.name)
            } else {
                format!("{}: solved vs dynamic replay — {}", q.title(), task.name)
            };
            time_plot(root, &title, task, sol, q, q.solved(sol), Some(&compare))
        })?);
    }
    let path = dir.join("replay_path.svg");
    files.push(render(&path, (WIDTH, HEIGHT), |root| {
        replay_path_plot(root, task, sol, replay)
    })?);
    Ok(files)
}

/// Renders one SVG in memory with `draw` and writes it under a temporary name for `path`.
pub(super) fn render(path: &Path, size: (u32, u32), draw: impl FnOnce(&Area<'_>) -> DrawResult) -> Result<AtomicFile> {
    let fail = |msg: String| Error::input(path.display().to_string(), "", msg);
    let (w, h) = size;
    let (sw, sh) = (w * S as u32, h * S as u32);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (sw, sh)).into_drawing_area();
        root.fill(&WHITE)
            .and_then(|_| draw(&root))
            .and_then(|_| root.present())
            .map_err(|e| fail(format!("cannot draw the plot ({e})")))?;
    }
    // Displayed at the nominal size; the view box keeps the finer drawing grid.
    let svg = svg.replacen(
        &format!("<svg width=\"{sw}\" height=\"{sh}\""),
        &format!("<svg width=\"{w}\" height=\"{h}\""),
        1,
    );
    if svg.contains("NaN") {
        return Err(fail("the plot would hold a value that is not a number".into()));
    }
    crate::util::io::prepare(path, svg.as_bytes())
}

/// Backend pixels for `v` displayed pixels.
pub(super) fn z(v: i32) -> i32 {
    v * S
}

// ------------------------------------------------------------------------------------------------
// Joint histories against time.

/// Which joint history a time plot shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Series {
    Position,
    Velocity,
    Acceleration,
    Effort,
}

impl Series {
    const ALL: [Series; 4] = [Series::Position, Series::Velocity, Series::Acceleration, Series::Effort];

    fn file(self) -> &'static str {
        match self {
            Series::Position => "angles.svg",
            Series::Velocity => "velocities.svg",
            Series::Acceleration => "accelerations.svg",
            Series::Effort => "torques.svg",
        }
    }

    fn title(self) -> &'static str {
        match self {
            Series::Position => "Joint angles",
            Series::Velocity => "Joint velocities",
            Series::Acceleration => "Joint accelerations",
            Series::Effort => "Joint torques",
        }
    }

    fn solved(self, sol: &Solution) -> &[f64] {
        match self {
            Series::Position => &sol.q,
            Series::Velocity => &sol.qd,
            Series::Acceleration => &sol.qdd,
            Series::Effort => &sol.tau,
        }
    }

    /// Axis description, factor from SI and unit, for rotational or prismatic joints.
    fn axis(self, rotational: bool) -> (&'static str, f64, &'static str) {
        let deg = 180.0 / std::f64::consts::PI;
        match (self, rotational) {
            (Series::Position, true) => ("joint angle (deg)", deg, "deg"),
            (Series::Velocity, true) => ("joint velocity (deg/s)", deg, "deg/s"),
            (Series::Acceleration, true) => ("joint acceleration (deg/s²)", deg, "deg/s²"),
            (Series::Effort, true) => ("joint torque (N m)", 1.0, "N m"),
            (Series::Position, false) => ("joint position (mm)", 1000.0, "mm"),
            (Series::Velocity, false) => ("joint velocity (mm/s)", 1000.0, "mm/s"),
            (Series::Acceleration, false) => ("joint acceleration (mm/s²)", 1000.0, "mm/s²"),
            (Series::Effort, false) => ("joint force (N)", 1.0, "N"),
        }
    }
}

/// A second set of joint histories drawn as markers over the solved curves.
struct Compare<'a> {
    values: &'a [f64],
    solved_label: &'a str,
    other_label: &'a str,
}

/// Rotational and prismatic degrees of freedom, each group only when not empty.
fn joint_groups(model: &Model) -> Vec<(bool, Vec<usize>)> {
    let (rot, pri): (Vec<usize>, Vec<usize>) = (0..model.nv()).partition(|&j| model.dofs[j].kind.is_rotational());
    [(true, rot), (false, pri)]
        .into_iter()
        .filter(|(_, g)| !g.is_empty())
        .collect()
}

fn time_plot_size(model: &Model) -> (u32, u32) {
    if joint_groups(model).len() > 1 {
        (WIDTH, TWO_PANEL_HEIGHT)
    } else {
        (WIDTH, HEIGHT)
    }
}

fn time_plot(
    root: &Area<'_>,
    title: &str,
    task: &Task,
    sol: &Solution,
    q: Series,
    values: &[f64],
    compare: Option<&Compare<'_>>,
) -> DrawResult {
    let area = root.margin(z(6), 0, 0, 0).titled(title, (FONT, z(TITLE_SIZE)))?;
    let groups = joint_groups(&task.model);
    if groups.is_empty() {
        return area.draw(&Text::new("no joints to plot", (z(20), z(20)), (FONT, z(DESC_SIZE))));
    }
    let panels = if groups.len() > 1 {
        let (_, h) = area.dim_in_pixel();
        let (a, b) = area.split_vertically(h / 2);
        vec![a, b]
    } else {
        vec![area]
    };
    for ((rotational, joints), panel) in groups.iter().zip(&panels) {
        let caption = (groups.len() > 1).then_some(if *rotational {
            "revolute and continuous joints"
        } else {
            "prismatic joints"
        });
        time_panel(panel, caption, task, sol, q, *rotational, joints, values, compare)?;
    }
    Ok(())
}

/// Value of joint `j` at sample `k` of a flat `samples x nv` array, if present and finite.
fn sample(values: &[f64], nv: usize, k: usize, j: usize) -> Option<f64> {
    values.get(k * nv + j).copied().filter(|v| v.is_finite())
}

fn time_panel(
    area: &Area<'_>,
    caption: Option<&str>,
    task: &Task,
    sol: &Solution,
    q: Series,
    rotational: bool,
    joints: &[usize],
    values: &[f64],
    compare: Option<&Compare<'_>>,
) -> DrawResult {
    let model = &task.model;
    let nv = sol.nv;
    let (desc, scale, unit) = q.axis(rotational);
    let (chart_area, legend_area) = area.split_horizontally(z((WIDTH - LEGEND_WIDTH) as i32));
    let time = &sol.time;
    let samples = time.len();

    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    let mut largest_difference: f64 = 0.0;
    for &j in joints {
        for k in 0..samples {
            let a = sample(values, nv, k, j).map(|v| v * scale);
            let b = compare.and_then(|c| sample(c.values, nv, k, j)).map(|v| v * scale);
            for v in a.iter().chain(b.iter()) {
                lo = lo.min(*v);
                hi = hi.max(*v);
            }
            if let (Some(a), Some(b)) = (a, b) {
                largest_difference = largest_difference.max((a - b).abs());
            }
        }
    }
    let (y0, y1) = padded(lo, hi, 0.05);
    let (t0, t1) = time_range(time);

    let mut builder = ChartBuilder::on(&chart_area);
    builder
        .margin(z(12))
        .margin_right(z(20))
        .x_label_area_size(z(56))
        .y_label_area_size(z(96));
    if let Some(c) = caption {
        builder.caption(c, (FONT, z(DESC_SIZE)));
    }
    let mut chart = builder.build_cartesian_2d(t0..t1, y0..y1)?;
    draw_mesh(&mut chart, "time (s)", desc, (t1 - t0, 10), (y1 - y0, 10))?;

    let stride = (samples / MARKERS).max(1);
    let mut entries = Vec::new();
    for &j in joints {
        let (colour, dashed) = joint_style(j);
        let points = (0..samples).map(|k| (time[k], sample(values, nv, k, j).map(|v| v * scale)));
        draw_curve(&mut chart, points, colour, 2, dashed)?;
        if let Some(c) = compare {
            let marks = (0..samples)
                .filter(|k| k % stride == 0 || *k + 1 == samples)
                .filter_map(|k| Some((time[k], sample(c.values, nv, k, j)? * scale)));
            chart.draw_series(marks.map(|p| Cross::new(p, z(4), colour.stroke_width(z(2) as u32))))?;
        }
        entries.push(Entry {
            label: model.dofs[j].name.clone(),
            swatch: if dashed {
                Swatch::Dashed(colour)
            } else {
                Swatch::Line(colour, 2)
            },
        });
    }
    let mut notes = Vec::new();
    if let Some(c) = compare {
        entries.push(Entry {
            label: String::new(),
            swatch: Swatch::Gap,
        });
        entries.push(Entry {
            label: c.solved_label.to_string(),
            swatch: Swatch::Line(BLACK, 2),
        });
        entries.push(Entry {
            label: c.other_label.to_string(),
            swatch: Swatch::Cross(BLACK),
        });
        notes.push("largest difference:".to_string());
        notes.push(format!("{} {unit}", sci(largest_difference)));
    }
    let top = 12 + if caption.is_some() { 28 } else { 0 };
    legend(&legend_area, top, &entries, &notes)
}

fn joint_style(j: usize) -> (RGBColor, bool) {
    (PALETTE[j % PALETTE.len()], (j / PALETTE.len()) % 2 == 1)
}

pub(super) fn time_range(time: &[f64]) -> (f64, f64) {
    let t0 = time.first().copied().filter(|t| t.is_finite()).unwrap_or(0.0);
    let t1 = time.last().copied().filter(|t| t.is_finite()).unwrap_or(1.0);
    if t1 > t0 {
        (t0, t1)
    } else {
        (t0, t0 + 1.0)
    }
}

// ------------------------------------------------------------------------------------------------
// End-effector traces.

/// The two position axes of the trace plots: the two with the largest extent of the commanded
/// path, in axis order; the task's position rows when the path spans less than a plane.
fn path_axes(task: &Task, sol: &Solution) -> [usize; 2] {
    let e = extents(sol.target.iter());
    let mut order = [0usize, 1, 2];
    order.sort_by(|&a, &b| e[b].total_cmp(&e[a]));
    let scale = e[order[0]].max(1e-300);
    let mut axes = if e[order[1]] > 1e-9 * scale {
        [order[0], order[1]]
    } else {
        let rows: Vec<usize> = task.rows.iter().copied().filter(|&r| r < 3).collect();
        match rows.as_slice() {
            [a, b, ..] => [*a, *b],
            [a] if *a == 0 => [0, 1],
            [a] => [0, *a],
            [] => [0, 1],
        }
    };
    axes.sort_unstable();
    axes
}

/// Extent (max - min) of each coordinate over finite points.
fn extents<'a>(points: impl Iterator<Item = &'a Vector3<f64>>) -> [f64; 3] {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in points.filter(|p| p.iter().all(|v| v.is_finite())) {
        for i in 0..3 {
            lo[i] = lo[i].min(p[i]);
            hi[i] = hi[i].max(p[i]);
        }
    }
    std::array::from_fn(|i| if hi[i] >= lo[i] { hi[i] - lo[i] } else { 0.0 })
}

/// Length unit for a trace of this extent (m): mm below half a metre.
fn length_unit(extent: f64) -> (&'static str, f64) {
    if extent < 0.5 {
        ("mm", 1000.0)
    } else {
        ("m", 1.0)
    }
}

/// Unit for a small error (m).
fn error_unit(largest: f64) -> (&'static str, f64) {
    if largest < 1e-6 {
        ("nm", 1e9)
    } else if largest < 1e-3 {
        ("µm", 1e6)
    } else if largest < 1.0 {
        ("mm", 1e3)
    } else {
        ("m", 1.0)
    }
}

fn project(p: &Vector3<f64>, axes: [usize; 2], scale: f64) -> Option<(f64, f64)> {
    let (x, y) = (p[axes[0]] * scale, p[axes[1]] * scale);
    (x.is_finite() && y.is_finite()).then_some((x, y))
}

/// A 2-D trace in plot units.
struct Trace {
    points: Vec<Option<(f64, f64)>>,
    swatch: Swatch,
    label: String,
    /// Draw crosses every this many points as well.
    markers: Option<usize>,
}

/// One of the two traces of a path plot: points (m), style, label and marker stride.
type PathTrace<'a> = (&'a [Vector3<f64>], Swatch, String, Option<usize>);

/// Two end-effector traces on the task's plane, with `error` (m) against time beside them.
fn path_comparison(
    root: &Area<'_>,
    task: &Task,
    sol: &Solution,
    title: &str,
    pair: [PathTrace<'_>; 2],
    error: &[f64],
    names: (&str, &str),
) -> DrawResult {
    let axes = path_axes(task, sol);
    let e = extents(pair[0].0.iter().chain(pair[1].0.iter()));
    let (unit, scale) = length_unit(e[axes[0]].max(e[axes[1]]));
    let traces = pair.map(|(points, swatch, label, markers)| Trace {
        points: points.iter().map(|p| project(p, axes, scale)).collect(),
        swatch,
        label,
        markers,
    });
    let title = format!(
        "{title} ({}-{} plane) — {}",
        ROW_NAMES[axes[0]], ROW_NAMES[axes[1]], task.name
    );
    trace_plot(root, &title, axes, unit, &traces, &sol.time, error, names)
}

fn path_plot(root: &Area<'_>, task: &Task, sol: &Solution) -> DrawResult {
    let frame = &task.model.frames[task.frame].name;
    let pair = [
        (&sol.target[..], Swatch::Band(COMMANDED), "commanded path".into(), None),
        (
            &sol.ee[..],
            Swatch::Line(ACHIEVED, 2),
            format!("achieved ({frame})"),
            None,
        ),
    ];
    let names = ("path error", "error");
    path_comparison(root, task, sol, "End-effector path", pair, &sol.position_error, names)
}

fn replay_path_plot(root: &Area<'_>, task: &Task, sol: &Solution, replay: &Replay) -> DrawResult {
    let stride = (replay.ee.len() / MARKERS).max(1);
    let pair = [
        (&sol.ee[..], Swatch::Band(SOLVED_BAND), "solved".into(), None),
        (
            &replay.ee[..],
            Swatch::LineCross(REPLAYED),
            "dynamic replay".into(),
            Some(stride),
        ),
    ];
    let deviation: Vec<f64> = sol.ee.iter().zip(&replay.ee).map(|(a, b)| (a - b).norm()).collect();
    let title = "End-effector path, solved vs dynamic replay";
    path_comparison(
        root,
        task,
        sol,
        title,
        pair,
        &deviation,
        ("replay deviation", "deviation"),
    )
}

/// Traces on equal axes at the left; at the right the legend and a small plot of `error` (m)
/// against time.
fn trace_plot(
    root: &Area<'_>,
    title: &str,
    axes: [usize; 2],
    unit: &str,
    traces: &[Trace],
    time: &[f64],
    error: &[f64],
    (error_name, error_axis): (&str, &str),
) -> DrawResult {
    let area = root.margin(z(6), 0, 0, 0).titled(title, (FONT, z(TITLE_SIZE)))?;
    let (left, right) = area.split_horizontally(z(WIDTH as i32 - 330));
    let (legend_area, error_area) = right.split_vertically(z(170));

    let (mut xl, mut xh, mut yl, mut yh) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for (x, y) in traces.iter().flat_map(|t| t.points.iter().flatten()) {
        xl = xl.min(*x);
        xh = xh.max(*x);
        yl = yl.min(*y);
        yh = yh.max(*y);
    }
    let mut chart = plane_chart(&left, axes, unit, (xl, xh), (yl, yh), 0.06)?;

    for t in traces {
        match t.swatch {
            Swatch::Band(c) => draw_curve(&mut chart, t.points.iter().map(|p| p2(*p)), c, 7, false)?,
            Swatch::Line(c, w) => draw_curve(&mut chart, t.points.iter().map(|p| p2(*p)), c, w, false)?,
            Swatch::LineCross(c) => draw_curve(&mut chart, t.points.iter().map(|p| p2(*p)), c, 1, false)?,
            _ => {}
        }
        if let (Some(stride), Some(c)) = (t.markers, t.swatch.colour()) {
            let marks = t.points.iter().step_by(stride).flatten().copied();
            chart.draw_series(marks.map(|p| Cross::new(p, z(5), c.stroke_width(z(2) as u32))))?;
        }
    }
    let start = traces.first().and_then(|t| t.points.iter().flatten().next().copied());
    if let Some(p) = start {
        chart.draw_series(std::iter::once(Circle::new(p, z(6), START.filled())))?;
    }

    let mut entries: Vec<Entry> = traces
        .iter()
        .map(|t| Entry {
            label: t.label.clone(),
            swatch: t.swatch,
        })
        .collect();
    if start.is_some() {
        entries.push(Entry {
            label: format!("start (t = {} s)", short(time.first().copied().unwrap_or(0.0))),
            swatch: Swatch::Dot(START),
        });
    }
    let largest = error.iter().copied().filter(|v| v.is_finite()).fold(0.0, f64::max);
    let (eunit, escale) = error_unit(largest);
    let notes = vec![format!("largest {error_name}: {} {eunit}", sci(largest * escale))];
    legend(&legend_area, 12, &entries, &notes)?;

    // The error against time.
    let (t0, t1) = time_range(time);
    let (e0, e1) = padded(0.0, largest * escale, 0.05);
    let mut chart = ChartBuilder::on(&error_area)
        .margin(z(10))
        .margin_right(z(20))
        .caption(error_name, (FONT, z(DESC_SIZE)))
        .x_label_area_size(z(52))
        .y_label_area_size(z(84))
        .build_cartesian_2d(t0..t1, 0.0f64.min(e0)..e1)?;
    draw_mesh(
        &mut chart,
        "time (s)",
        &format!("{error_axis} ({eunit})"),
        (t1 - t0, 5),
        (e1, 5),
    )?;
    let points = time
        .iter()
        .zip(error)
        .map(|(t, e)| (*t, Some(e * escale).filter(|v| v.is_finite())));
    draw_curve(&mut chart, points, ACHIEVED, 2, false)
}

fn p2(p: Option<(f64, f64)>) -> (f64, Option<f64>) {
    match p {
        Some((x, y)) => (x, Some(y)),
        None => (0.0, None),
    }
}

// ------------------------------------------------------------------------------------------------
// Posture.

/// The robot drawn at one instant, in world coordinates.
struct Figure {
    time: f64,
    /// Straight segments from parent to child origins.
    links: Vec<(Vector3<f64>, Vector3<f64>)>,
    /// Straight segments from body origins to the frames fixed in them.
    frame_links: Vec<(Vector3<f64>, Vector3<f64>)>,
    /// Joint origins.
    joints: Vec<Vector3<f64>>,
    end_effector: Vector3<f64>,
    /// The eight corners of each payload box.
    payloads: Vec<Vec<Vector3<f64>>>,
}

fn figure(model: &Model, data: &mut Data, q: &[f64], time: f64, frame: usize, boxes: &[PayloadBox]) -> Figure {
    kinematics::positions(model, data, q);
    let base = model
        .frame(&model.root)
        .map(|f| kinematics::frame_pose(model, data, f).pos)
        .unwrap_or_else(Vector3::zeros);
    let mut links = Vec::new();
    let mut joints = Vec::new();
    for (i, b) in model.bodies.iter().enumerate() {
        let p = data.pose[i].pos;
        let parent = b.parent.map(|j| data.pose[j].pos).unwrap_or(base);
        links.push((parent, p));
        joints.push(p);
    }
    let mut frame_links = Vec::new();
    let mut payloads = Vec::new();
    for (f, fr) in model.frames.iter().enumerate() {
        let pose = kinematics::frame_pose(model, data, f);
        let origin = fr.body.map(|b| data.pose[b].pos).unwrap_or(base);
        if fr.offset.pos.norm() > 1e-9 {
            frame_links.push((origin, pose.pos));
        }
        for b in boxes.iter().filter(|b| b.frame == f) {
            let centre = pose.compose(&b.local);
            let corners = (0..8)
                .map(|k| {
                    let sign = |bit: usize| if k >> bit & 1 == 1 { 0.5 } else { -0.5 };
                    centre.point(&Vector3::new(
                        sign(0) * b.size[0],
                        sign(1) * b.size[1],
                        sign(2) * b.size[2],
                    ))
                })
                .collect();
            payloads.push(corners);
        }
    }
    Figure {
        time,
        links,
        frame_links,
        joints,
        end_effector: kinematics::frame_pose(model, data, frame).pos,
        payloads,
    }
}

/// Indices of `count` evenly spaced samples out of `len`, first and last included.
fn instants(len: usize, count: usize) -> Vec<usize> {
    let mut k: Vec<usize> = match (len, count) {
        (0, _) | (_, 0) => Vec::new(),
        (_, 1) => vec![0],
        _ => (0..count)
            .map(|i| ((i as f64) * (len - 1) as f64 / (count - 1) as f64).round() as usize)
            .collect(),
    };
    k.dedup();
    k
}

fn shade(i: usize, count: usize) -> RGBColor {
    let s = if count > 1 { i as f64 / (count - 1) as f64 } else { 1.0 };
    let light = [170.0, 190.0, 228.0];
    let dark = [10.0, 30.0, 95.0];
    let c: [u8; 3] = std::array::from_fn(|k| (light[k] + (dark[k] - light[k]) * s).round() as u8);
    RGBColor(c[0], c[1], c[2])
}

fn posture_plot(root: &Area<'_>, task: &Task, sol: &Solution) -> DrawResult {
    let model = &task.model;
    let mut data = Data::new(model);
    let boxes = crate::animation::geometry::payload_box_poses(task);
    let figures: Vec<Figure> = instants(sol.len(), INSTANTS)
        .into_iter()
        .map(|k| figure(model, &mut data, sol.q_at(k), sol.time[k], task.frame, &boxes))
        .collect();
    let (axes, x, y) = posture_view(&figures, sol);
    let pr = |p: &Vector3<f64>| project(p, axes, 1.0);
    let title = format!(
        "Posture at {} instants, {}-{} plane — {}",
        figures.len(),
        ROW_NAMES[axes[0]],
        ROW_NAMES[axes[1]],
        task.name
    );
    let area = root.margin(z(6), 0, 0, 0).titled(&title, (FONT, z(TITLE_SIZE)))?;
    let (left, legend_area) = area.split_horizontally(z(WIDTH as i32 - LEGEND_WIDTH as i32 - 30));
    let mut chart = plane_chart(&left, axes, "m", x, y, 0.04)?;
    draw_curve(&mut chart, sol.target.iter().map(|p| p2(pr(p))), COMMANDED, 2, false)?;
    let n = figures.len();
    let mut has_payload = false;
    for (i, f) in figures.iter().enumerate() {
        has_payload |= draw_figure(&mut chart, f, shade(i, n), i + 1 == n, &pr)?;
    }
    let base = model
        .frame(&model.root)
        .map(|f| {
            kinematics::positions(model, &mut data, &task.q0);
            kinematics::frame_pose(model, &data, f).pos
        })
        .unwrap_or_else(Vector3::zeros);
    if let Some(p) = pr(&base) {
        chart.draw_series(std::iter::once(TriangleMarker::new(p, z(8), BLACK.filled())))?;
    }
    let notes: Vec<String> = boxes
        .iter()
        .map(|b| {
            let [x, y, z] = b.size;
            format!(
                "{} box {} x {} x {} m ({})",
                b.link,
                short(x),
                short(y),
                short(z),
                b.source
            )
        })
        .collect();
    posture_legend(&legend_area, task, &figures, has_payload, &notes)
}

/// The convex hull of `points`, counter-clockwise (Andrew's monotone chain): the outline of a
/// box's projected corners.
fn hull(mut points: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    points.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    points.dedup();
    if points.len() < 3 {
        return points;
    }
    let cross = |o: (f64, f64), a: (f64, f64), b: (f64, f64)| (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0);
    let mut out: Vec<(f64, f64)> = Vec::with_capacity(2 * points.len());
    for pass in [false, true] {
        let start = out.len();
        let iter: Box<dyn Iterator<Item = &(f64, f64)>> = if pass {
            Box::new(points.iter().rev())
        } else {
            Box::new(points.iter())
        };
        for &p in iter {
            while out.len() >= start + 2 && cross(out[out.len() - 2], out[out.len() - 1], p) <= 0.0 {
                out.pop();
            }
            out.push(p);
        }
        out.pop();
    }
    out
}

/// The plane of the two largest extents of the joint origins (for a planar robot, its plane),
/// and the ranges on it that hold the figures, their payloads and the commanded path.
fn posture_view(figures: &[Figure], sol: &Solution) -> ([usize; 2], (f64, f64), (f64, f64)) {
    let mut origins: Vec<Vector3<f64>> = figures.iter().flat_map(|f| f.joints.iter().copied()).collect();
    origins.extend(figures.iter().flat_map(|f| f.frame_links.iter().map(|l| l.1)));
    let e = extents(origins.iter());
    let mut order = [0usize, 1, 2];
    order.sort_by(|&a, &b| e[b].total_cmp(&e[a]));
    let mut axes = [order[0], order[1]];
    axes.sort_unstable();
    let pr = |p: &Vector3<f64>| project(p, axes, 1.0);
    let mut all: Vec<(f64, f64)> = origins.iter().filter_map(pr).collect();
    all.extend(figures.iter().flat_map(|f| f.payloads.iter().flatten()).filter_map(pr));
    all.extend(sol.target.iter().filter_map(pr));
    let range = |c: fn(&(f64, f64)) -> f64| {
        all.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |a, p| {
            (a.0.min(c(p)), a.1.max(c(p)))
        })
    };
    (axes, range(|p| p.0), range(|p| p.1))
}

/// World point to plot coordinates (`None` when not finite).
type Projection<'a> = dyn Fn(&Vector3<f64>) -> Option<(f64, f64)> + 'a;

/// One instant's figure: payload boxes (filled on the `last`), links, joints and the
/// end-effector, in `colour`. True when a payload box was drawn.
fn draw_figure(
    chart: &mut Chart<'_, '_>,
    f: &Figure,
    colour: RGBColor,
    last: bool,
    pr: &Projection<'_>,
) -> DrawResult<bool> {
    let mut has_payload = false;
    for corners in &f.payloads {
        let pts = hull(corners.iter().filter_map(pr).collect());
        if pts.len() >= 3 {
            has_payload = true;
            if last {
                chart.draw_series(std::iter::once(Polygon::new(pts.clone(), colour.mix(0.06).filled())))?;
            }
            let mut outline = pts;
            outline.push(outline[0]);
            chart.draw_series(std::iter::once(PathElement::new(
                outline,
                colour.stroke_width(z(2) as u32),
            )))?;
        }
    }
    for ((a, b), width) in f
        .links
        .iter()
        .map(|l| (l, 3))
        .chain(f.frame_links.iter().map(|l| (l, 2)))
    {
        if let (Some(a), Some(b)) = (pr(a), pr(b)) {
            let style = colour.stroke_width(z(width) as u32);
            chart.draw_series(std::iter::once(PathElement::new(vec![a, b], style)))?;
        }
    }
    chart.draw_series(
        f.joints
            .iter()
            .filter_map(pr)
            .map(|p| Circle::new(p, z(4), colour.filled())),
    )?;
    if let Some(p) = pr(&f.end_effector) {
        chart.draw_series(std::iter::once(Circle::new(
            p,
            z(6),
            END_EFFECTOR.stroke_width(z(2) as u32),
        )))?;
    }
    Ok(has_payload)
}

/// The posture plot's legend: the instants, the markers, the payload box and the base.
fn posture_legend(area: &Area<'_>, task: &Task, figures: &[Figure], has_payload: bool, notes: &[String]) -> DrawResult {
    let n = figures.len();
    let last = shade(n.saturating_sub(1), n);
    let mut entries: Vec<Entry> = figures
        .iter()
        .enumerate()
        .map(|(i, f)| Entry {
            label: format!("t = {} s", short(f.time)),
            swatch: Swatch::Line(shade(i, n), 3),
        })
        .collect();
    let entry = |label: String, swatch: Swatch| Entry { label, swatch };
    entries.push(entry(String::new(), Swatch::Gap));
    entries.push(entry("joint".into(), Swatch::Dot(last)));
    entries.push(entry(
        task.model.frames[task.frame].name.clone(),
        Swatch::Ring(END_EFFECTOR),
    ));
    entries.push(entry("commanded path".into(), Swatch::Line(COMMANDED, 2)));
    if has_payload {
        entries.push(entry("payload box".into(), Swatch::Rect(last)));
    }
    entries.push(entry(format!("base ({})", task.model.root), Swatch::Triangle(BLACK)));
    legend(area, 12, &entries, notes)
}

// ------------------------------------------------------------------------------------------------
// Shared drawing.

/// A chart on `area` whose ranges cover `x` and `y` with equal scales on both axes.
/// An equal-axis chart of the plane of task `axes` over ranges `x`, `y` (in `unit`), with its
/// grid and axis labels.
fn plane_chart<'a, 'b>(
    area: &'a Area<'b>,
    axes: [usize; 2],
    unit: &str,
    x: (f64, f64),
    y: (f64, f64),
    pad: f64,
) -> DrawResult<Chart<'a, 'b>> {
    let mut chart = equal_chart(area, x, y, pad)?;
    let (xr, yr) = (chart.x_range(), chart.y_range());
    let xdesc = format!("{} ({unit})", ROW_NAMES[axes[0]]);
    let ydesc = format!("{} ({unit})", ROW_NAMES[axes[1]]);
    draw_mesh(
        &mut chart,
        &xdesc,
        &ydesc,
        (xr.end - xr.start, 8),
        (yr.end - yr.start, 8),
    )?;
    Ok(chart)
}

fn equal_chart<'a, 'b>(area: &'a Area<'b>, x: (f64, f64), y: (f64, f64), pad: f64) -> DrawResult<Chart<'a, 'b>> {
    let build = |x: Range<f64>, y: Range<f64>| {
        ChartBuilder::on(area)
            .margin(z(12))
            .margin_right(z(20))
            .x_label_area_size(z(56))
            .y_label_area_size(z(96))
            .build_cartesian_2d(x, y)
    };
    let (x0, x1) = padded(x.0, x.1, 0.0);
    let (y0, y1) = padded(y.0, y.1, 0.0);
    let px = build(x0..x1, y0..y1)?.plotting_area().dim_in_pixel();
    let (w, h) = (px.0.max(1) as f64, px.1.max(1) as f64);
    let units_per_px = ((x1 - x0) / w).max((y1 - y0) / h) * (1.0 + 2.0 * pad);
    let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
    let (hw, hh) = (units_per_px * w / 2.0, units_per_px * h / 2.0);
    build(cx - hw..cx + hw, cy - hh..cy + hh)
}

pub(super) fn draw_mesh(
    chart: &mut Chart<'_, '_>,
    xdesc: &str,
    ydesc: &str,
    (xspan, xn): (f64, usize),
    (yspan, yn): (f64, usize),
) -> DrawResult {
    let fx = move |v: &f64| tick(*v, xspan / xn as f64);
    let fy = move |v: &f64| tick(*v, yspan / yn as f64);
    chart
        .configure_mesh()
        .x_desc(xdesc)
        .y_desc(ydesc)
        .axis_desc_style((FONT, z(DESC_SIZE)))
        .label_style((FONT, z(TICK_SIZE)))
        .x_labels(xn)
        .y_labels(yn)
        .bold_line_style(GRID_BOLD.stroke_width(z(1) as u32))
        .light_line_style(GRID_LIGHT.stroke_width(z(1) as u32))
        .max_light_lines(4)
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .draw()
}

/// At most about 700 buckets of a long curve (more than one per displayed pixel of a chart about
/// 560 pixels wide), each kept as its first, lowest, highest and last point in order: far fewer
/// points than a 20,001-sample run, the same picture (no peak lost).
pub(super) fn thin(points: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    thin_to(points, 700)
}

/// [`thin`] to at most about `buckets` buckets (a narrower chart needs fewer).
pub(super) fn thin_to(points: Vec<(f64, f64)>, buckets: usize) -> Vec<(f64, f64)> {
    if points.len() <= 4 * buckets {
        return points;
    }
    let size = points.len().div_ceil(buckets);
    let mut out = Vec::with_capacity(4 * buckets + 1);
    for chunk in points.chunks(size) {
        let lo = chunk
            .iter()
            .enumerate()
            .min_by(|a, b| a.1 .1.total_cmp(&b.1 .1))
            .map_or(0, |(i, _)| i);
        let hi = chunk
            .iter()
            .enumerate()
            .max_by(|a, b| a.1 .1.total_cmp(&b.1 .1))
            .map_or(0, |(i, _)| i);
        let mut keep = [0, lo.min(hi), lo.max(hi), chunk.len() - 1];
        keep.sort_unstable();
        let mut last = usize::MAX;
        for i in keep {
            if i != last {
                out.push(chunk[i]);
                last = i;
            }
        }
    }
    out
}

/// Draws a curve, broken where a value is missing.
pub(super) fn draw_curve(
    chart: &mut Chart<'_, '_>,
    points: impl Iterator<Item = (f64, Option<f64>)>,
    colour: RGBColor,
    width: u32,
    dashed: bool,
) -> DrawResult {
    let mut segments: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut current = Vec::new();
    for (x, y) in points {
        match y.filter(|y| y.is_finite() && x.is_finite()) {
            Some(y) => current.push((x, y)),
            None if !current.is_empty() => segments.push(std::mem::take(&mut current)),
            None => {}
        }
    }
    segments.push(current);
    let style = colour.stroke_width(z(width as i32) as u32);
    for s in segments.into_iter().filter(|s| !s.is_empty()).map(thin) {
        if dashed {
            chart.draw_series(DashedLineSeries::new(s, z(8), z(5), style))?;
        } else {
            chart.draw_series(LineSeries::new(s, style))?;
        }
    }
    Ok(())
}

/// How a legend entry is drawn.
#[derive(Debug, Clone, Copy)]
pub(super) enum Swatch {
    Line(RGBColor, u32),
    Dashed(RGBColor),
    /// A wide, light line (a reference under a thin one).
    Band(RGBColor),
    /// A thin line with crosses.
    LineCross(RGBColor),
    Cross(RGBColor),
    Dot(RGBColor),
    Ring(RGBColor),
    Rect(RGBColor),
    Triangle(RGBColor),
    /// An empty row.
    Gap,
}

impl Swatch {
    fn colour(self) -> Option<RGBColor> {
        match self {
            Swatch::Line(c, _)
            | Swatch::Dashed(c)
            | Swatch::Band(c)
            | Swatch::LineCross(c)
            | Swatch::Cross(c)
            | Swatch::Dot(c)
            | Swatch::Ring(c)
            | Swatch::Rect(c)
            | Swatch::Triangle(c) => Some(c),
            Swatch::Gap => None,
        }
    }
}

pub(super) struct Entry {
    pub(super) label: String,
    pub(super) swatch: Swatch,
}

/// A legend box at the top of `area`, `top` displayed pixels down, with notes below it.
pub(super) fn legend(area: &Area<'_>, top: i32, entries: &[Entry], notes: &[String]) -> DrawResult {
    let (w, h) = area.dim_in_pixel();
    let (w, h) = (w as i32 / S, h as i32 / S);
    let pad = 8;
    let notes_height = 20 * notes.len() as i32 + if notes.is_empty() { 0 } else { 10 };
    let room = (h - top - 2 * pad - notes_height).max(0);
    let n = entries.len().max(1) as i32;
    let row = (room / n).clamp(12, 24);
    let (x0, x1) = (6, w - 10);
    let y1 = top + 2 * pad + row * entries.len() as i32;
    let at = |x: i32, y: i32| (z(x), z(y));
    let line = |c: RGBColor, width: i32| c.stroke_width(z(width) as u32);
    area.draw(&Rectangle::new([at(x0, top), at(x1, y1)], WHITE.filled()))?;
    area.draw(&Rectangle::new([at(x0, top), at(x1, y1)], line(LEGEND_BORDER, 1)))?;
    let text = TextStyle::from((FONT, z(LEGEND_SIZE)).into_font()).pos(Pos::new(HPos::Left, VPos::Center));
    // Text is drawn at 1/1.24 of the font size; about half an em a character of a sans-serif font.
    let em = LEGEND_SIZE as f64 / 1.24;
    let max_chars = (((x1 - x0 - 56) as f64) / (em * 0.5)).max(4.0) as usize;
    for (i, e) in entries.iter().enumerate() {
        let y = top + pad + row * i as i32 + row / 2;
        let (a, b, m) = (x0 + 8, x0 + 40, x0 + 24);
        match e.swatch {
            Swatch::Line(c, width) => area.draw(&PathElement::new(vec![at(a, y), at(b, y)], line(c, width as i32)))?,
            Swatch::Dashed(c) => {
                area.draw(&PathElement::new(vec![at(a, y), at(a + 12, y)], line(c, 2)))?;
                area.draw(&PathElement::new(vec![at(a + 19, y), at(b, y)], line(c, 2)))?;
            }
            Swatch::Band(c) => area.draw(&PathElement::new(vec![at(a, y), at(b, y)], line(c, 7)))?,
            Swatch::LineCross(c) => {
                area.draw(&PathElement::new(vec![at(a, y), at(b, y)], line(c, 1)))?;
                area.draw(&Cross::new(at(m, y), z(5), line(c, 2)))?;
            }
            Swatch::Cross(c) => area.draw(&Cross::new(at(m, y), z(5), line(c, 2)))?,
            Swatch::Dot(c) => area.draw(&Circle::new(at(m, y), z(4), c.filled()))?,
            Swatch::Ring(c) => area.draw(&Circle::new(at(m, y), z(6), line(c, 2)))?,
            Swatch::Rect(c) => {
                let corners = [at(a + 4, y - 6), at(b - 4, y + 6)];
                area.draw(&Rectangle::new(corners, c.mix(0.07).filled()))?;
                area.draw(&Rectangle::new(corners, line(c, 2)))?;
            }
            Swatch::Triangle(c) => area.draw(&TriangleMarker::new(at(m, y), z(7), c.filled()))?,
            Swatch::Gap => continue,
        }
        area.draw(&Text::new(truncate(&e.label, max_chars), at(x0 + 48, y), text.clone()))?;
    }
    let note = TextStyle::from((FONT, z(NOTE_SIZE)).into_font())
        .color(&NOTE_COLOUR)
        .pos(Pos::new(HPos::Left, VPos::Center));
    for (i, s) in notes.iter().enumerate() {
        let y = y1 + 18 + 20 * i as i32;
        area.draw(&Text::new(s.clone(), at(x0 + 2, y), note.clone()))?;
    }
    Ok(())
}

fn truncate(s: &str, max: usize) -> String {
    if s.chars().count() <= max {
        s.to_string()
    } else {
        let mut t: String = s.chars().take(max.saturating_sub(1)).collect();
        t.push('…');
        t
    }
}

/// A padded range around `lo..hi`; a flat or empty range is widened so that it can be drawn.
pub(super) fn padded(lo: f64, hi: f64, frac: f64) -> (f64, f64) {
    if !(lo.is_finite() && hi.is_finite()) || lo > hi {
        return (-1.0, 1.0);
    }
    let span = hi - lo;
    let mag = lo.abs().max(hi.abs());
    if span <= 1e-12 * mag || span == 0.0 {
        let p = if mag > 0.0 { 0.05 * mag } else { 1.0 };
        return (lo - p, hi + p);
    }
    (lo - frac * span, hi + frac * span)
}

/// A tick label for value `v` on an axis with ticks about `step` apart.
fn tick(v: f64, step: f64) -> String {
    if !v.is_finite() {
        return String::new();
    }
    let step = step.abs();
    if v.abs() < 1e-9 * step.max(1e-300) || v == 0.0 {
        return "0".into();
    }
    let mag = v.abs().max(step);
    if !((1e-3..1e6).contains(&mag) && step.is_finite() && step > 0.0) {
        return sci(v);
    }
    let decimals = (-(step.log10().floor())).clamp(0.0, 6.0) as usize;
    let mut s = format!("{v:.decimals$}");
    if s.contains('.') {
        s = s.trim_end_matches('0').trim_end_matches('.').to_string();
    }
    if s.trim_start_matches('-').chars().all(|c| c == '0' || c == '.') {
        "0".into()
    } else {
        s
    }
}

/// A value with three significant digits, scientific when very small or large.
fn sci(v: f64) -> String {
    if !v.is_finite() {
        return "-".into();
    }
    if v == 0.0 {
        return "0".into();
    }
    if (1e-2..1e5).contains(&v.abs()) {
        let decimals = (2 - v.abs().log10().floor() as i32).max(0) as usize;
        format!("{v:.decimals$}")
    } else {
        let s = format!("{v:.2e}");
        let (mantissa, exponent) = s.split_once('e').unwrap_or((&s, "0"));
        let superscript: String = exponent
            .chars()
            .map(|c| match c {
                '-' => '⁻',
                '0' => '⁰',
                '1' => '¹',
                '2' => '²',
                '3' => '³',
                '4' => '⁴',
                '5' => '⁵',
                '6' => '⁶',
                '7' => '⁷',
                '8' => '⁸',
                _ => '⁹',
            })
            .collect();
        format!("{mantissa} × 10{superscript}")
    }
}

/// A time for a label: without trailing zeros.
fn short(t: f64) -> String {
    if !t.is_finite() {
        return "-".into();
    }
    let s = format!("{t:.3}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn instants_are_spread_over_the_run() {
        assert_eq!(instants(2001, 5), vec![0, 500, 1000, 1500, 2000]);
        assert_eq!(instants(3, 5), vec![0, 1, 2]);
        assert_eq!(instants(1, 5), vec![0]);
        assert!(instants(0, 5).is_empty());
    }

    #[test]
    fn ranges_and_labels_stay_finite() {
        assert_eq!(padded(f64::INFINITY, f64::NEG_INFINITY, 0.05), (-1.0, 1.0));
        assert_eq!(padded(0.0, 0.0, 0.05), (-1.0, 1.0));
        let (a, b) = padded(30.0, 30.0, 0.05);
        assert!(a < 30.0 && b > 30.0);
        assert_eq!(tick(0.5, 0.25), "0.5");
        assert_eq!(tick(-1e-17, 0.1), "0");
        assert_eq!(tick(12.0, 5.0), "12");
        assert_eq!(tick(f64::NAN, 1.0), "");
        assert_eq!(short(5.0), "5");
        assert_eq!(short(2.5), "2.5");
    }
}
