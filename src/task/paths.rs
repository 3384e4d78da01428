//! The `path` mapping into a [`Path`]: one function per kind, each checking its own keys.

use nalgebra::{Matrix3, Vector3};

use super::raw::{PathFile, WaypointFile};
use super::reader::Reader;
use super::samples::{checked_turn, place, read_table, turn_to};
use crate::error::Result;
use crate::ik::path::{Path, Spline, SplineEnd};
use crate::spatial::rpy_matrix;
use crate::units::Quantity;
use crate::util::suggest::suggest;

/// The initial pose of the end-effector, which a path's relative parts start from.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Start {
    pub pos: Vector3<f64>,
    pub rot: Matrix3<f64>,
    pub duration: f64,
}

/// Builds the path of kind `p.kind`, refusing keys that belong to another kind.
pub(crate) fn build_path(p: &PathFile, start: &Start, r: &Reader) -> Result<Path> {
    let allowed: &[&str] = match p.kind.as_str() {
        "circle" => &["radius", "period", "plane", "direction"],
        "line" => &["to", "by", "orientation", "rotate", "period"],
        "waypoints" => &["points", "end"],
        "samples" => &["file", "end"],
        other => {
            return Err(r.bad(
                "kind",
                format!(
                    "unknown path kind '{other}'{} (use circle, line, waypoints or samples)",
                    suggest(other, &["circle", "line", "waypoints", "samples"])
                ),
            ))
        }
    };
    for (key, present) in p.given() {
        if present && !allowed.contains(&key) {
            return Err(r.bad(key, format!("'{key}' does not belong to a '{}' path", p.kind)));
        }
    }
    match p.kind.as_str() {
        "circle" => circle(p, start, r),
        "line" => line(p, start, r),
        "waypoints" => match &p.points {
            Some(points) => waypoints(points, spline_end(p, r)?, start, r),
            None => Err(r.bad_in_path("kind", "a waypoints path needs 'points'")),
        },
        _ => samples(p.file.as_deref(), spline_end(p, r)?, start, r),
    }
}

pub(crate) fn vec3(a: &[Quantity; 3]) -> Vector3<f64> {
    Vector3::new(a[0].0, a[1].0, a[2].0)
}

/// A positive `period` (the duration when not given).
fn period(p: &PathFile, start: &Start, r: &Reader) -> Result<f64> {
    let period = p.period.map_or(start.duration, |q| q.0);
    if period <= 0.0 {
        return Err(r.bad_in_path("period", format!("period must be positive, not {period}")));
    }
    Ok(period)
}

/// `circle`: the paper's Eqs. 1-4 in the plane's axes.
fn circle(p: &PathFile, start: &Start, r: &Reader) -> Result<Path> {
    let radius = p
        .radius
        .ok_or_else(|| r.bad_in_path("kind", "a circle needs 'radius'"))?
        .0;
    if radius <= 0.0 {
        return Err(r.bad_in_path("radius", format!("radius must be positive, not {radius}")));
    }
    let period = period(p, start, r)?;
    let (u, v) = plane_axes(p.plane.as_ref()).map_err(|m| r.bad_in_path("plane", m))?;
    let sign = match p.direction.as_deref().unwrap_or("ccw") {
        "ccw" => 1.0,
        "cw" => -1.0,
        other => {
            return Err(r.bad_in_path(
                "direction",
                format!(
                    "unknown direction '{other}'{} (use ccw or cw)",
                    suggest(other, &["ccw", "cw"])
                ),
            ))
        }
    };
    Ok(Path::Circle {
        start: start.pos,
        radius,
        omega: sign * 2.0 * std::f64::consts::PI / period,
        u,
        v,
    })
}

/// `line`: a minimum-jerk move to a point, optionally turning.
fn line(p: &PathFile, start: &Start, r: &Reader) -> Result<Path> {
    let end = match (&p.to, &p.by) {
        (Some(to), None) => vec3(to),
        (None, Some(by)) => start.pos + vec3(by),
        _ => return Err(r.bad_in_path("kind", "a line needs exactly one of 'to' (a point) or 'by' (an offset)")),
    };
    let time = period(p, start, r)?;
    let turn = match (&p.orientation, &p.rotate) {
        (None, None) => Vector3::zeros(),
        (Some(rpy), None) => turn_to(rpy_matrix([rpy[0].0, rpy[1].0, rpy[2].0]), &start.rot)
            .map_err(|m| r.bad_in_path("orientation", m))?,
        (None, Some(q)) => checked_turn(vec3(q)).map_err(|m| r.bad_in_path("rotate", m))?,
        (Some(_), Some(_)) => return Err(r.bad_in_path("rotate", "give 'orientation' or 'rotate', not both")),
    };
    Ok(Path::Line {
        start: start.pos,
        end,
        duration: time,
        turn,
    })
}

/// `end`: `rest` (the minimum-jerk spline, the default) or `clamped-cubic`.
fn spline_end(p: &PathFile, r: &Reader) -> Result<SplineEnd> {
    const NAMES: [&str; 2] = ["rest", "clamped-cubic"];
    match p.end.as_deref() {
        None | Some("rest") => Ok(SplineEnd::Rest),
        Some("clamped-cubic") => Ok(SplineEnd::ClampedCubic),
        Some(other) => Err(r.bad_in_path(
            "end",
            format!(
                "unknown end '{other}'{} (use rest or clamped-cubic)",
                suggest(other, &NAMES)
            ),
        )),
    }
}

/// `waypoints`: the spline through the initial pose and the points.
fn waypoints(points: &[WaypointFile], end: SplineEnd, start: &Start, r: &Reader) -> Result<Path> {
    let mut times = vec![0.0];
    let mut pts = vec![start.pos];
    let mut turns = vec![Vector3::zeros()];
    let oriented = points.iter().any(|w| w.orientation.is_some() || w.rotate.is_some());
    for (k, w) in points.iter().enumerate() {
        let t = w.time.0;
        let prev = *times.last().expect("non-empty");
        if t < prev || (t == prev && k > 0) || t < 0.0 {
            return Err(r.bad_in_path(
                "time",
                format!(
                    "waypoint {} has time {t} s, not after the previous one ({prev} s)",
                    k + 1
                ),
            ));
        }
        let target = match (&w.to, &w.by) {
            (Some(to), None) => vec3(to),
            (None, Some(by)) => start.pos + vec3(by),
            _ => {
                return Err(r.bad_in_path(
                    "points",
                    format!("waypoint {} needs exactly one of 'to' or 'by'", k + 1),
                ))
            }
        };
        if t == 0.0 {
            if (target - start.pos).norm() > 1e-9 {
                return Err(r.bad_in_path(
                    "time",
                    format!("waypoint {} at time 0 is not the initial end-effector position", k + 1),
                ));
            }
            continue;
        }
        let previous = *turns.last().expect("non-empty");
        times.push(t);
        pts.push(target);
        turns.push(waypoint_turn(w, k, previous, &start.rot, r)?);
    }
    if times.len() < 2 {
        return Err(r.bad_in_path("points", "waypoints need at least one point after time 0"));
    }
    let turn = oriented.then(|| Spline::with_end(times.clone(), turns, end));
    Ok(Path::Spline {
        pos: Spline::with_end(times, pts, end),
        turn,
    })
}

/// The turn at waypoint `k` (0-based): its own, or the previous one's when it gives none.
fn waypoint_turn(
    w: &WaypointFile,
    k: usize,
    previous: Vector3<f64>,
    rot0: &Matrix3<f64>,
    r: &Reader,
) -> Result<Vector3<f64>> {
    match (&w.orientation, &w.rotate) {
        (Some(rpy), None) => turn_to(rpy_matrix([rpy[0].0, rpy[1].0, rpy[2].0]), rot0)
            .map_err(|m| r.bad_in_path("orientation", format!("waypoint {}: {m}", k + 1))),
        (None, Some(q)) => {
            checked_turn(vec3(q)).map_err(|m| r.bad_in_path("rotate", format!("waypoint {}: {m}", k + 1)))
        }
        (None, None) => Ok(previous),
        (Some(_), Some(_)) => Err(r.bad_in_path(
            "rotate",
            format!("waypoint {} gives both 'orientation' and 'rotate'", k + 1),
        )),
    }
}

/// `samples`: the splines through every row of a CSV file, taken from the reader's files
/// already read when it holds this one (a sweep reads each once), else read now.
fn samples(file: Option<&str>, end: SplineEnd, start: &Start, r: &Reader) -> Result<Path> {
    let name = file.ok_or_else(|| r.bad_in_path("kind", "a samples path needs 'file'"))?;
    let csv = r.dir.join(name);
    let (times, pts, turns) = match r.samples.and_then(|s| s.get(&csv)) {
        Some(table) => place(table, start.pos, &start.rot)?,
        None => place(&read_table(&csv)?, start.pos, &start.rot)?,
    };
    let turn = turns.map(|t| Spline::with_end(times.clone(), t, end));
    Ok(Path::Spline {
        pos: Spline::with_end(times, pts, end),
        turn,
    })
}

/// In-plane axes `(u, v)` of a circle: `xy`, `yz`, `zx`, `xz`... (u the first letter), or a normal
/// vector `[nx, ny, nz]` (u the world x axis projected on the plane, or y if x is normal).
pub(crate) fn plane_axes(
    plane: Option<&serde_yaml::Value>,
) -> std::result::Result<(Vector3<f64>, Vector3<f64>), String> {
    match plane {
        None => Ok((Vector3::x(), Vector3::y())),
        Some(serde_yaml::Value::String(s)) => named_plane(s),
        Some(serde_yaml::Value::Sequence(seq)) if seq.len() == 3 => {
            let n: Option<Vec<f64>> = seq.iter().map(|v| v.as_f64()).collect();
            let n = n.ok_or("the plane normal must be three numbers")?;
            normal_plane(Vector3::new(n[0], n[1], n[2]))
        }
        Some(_) => Err("plane must be a name such as xy or a normal vector [nx, ny, nz]".into()),
    }
}

/// `xy`, `zx`...: u the first axis, v the second.
fn named_plane(s: &str) -> std::result::Result<(Vector3<f64>, Vector3<f64>), String> {
    let axis = |c: char| match c {
        'x' => Some(Vector3::x()),
        'y' => Some(Vector3::y()),
        'z' => Some(Vector3::z()),
        _ => None,
    };
    let c: Vec<char> = s.chars().collect();
    match (
        c.len(),
        c.first().and_then(|&a| axis(a)),
        c.get(1).and_then(|&b| axis(b)),
    ) {
        (2, Some(u), Some(v)) if u != v => Ok((u, v)),
        _ => Err(format!(
            "unknown plane '{s}' (use xy, yz, zx, ... or a normal vector [nx, ny, nz])"
        )),
    }
}

/// The plane of normal `n`: u the world x axis projected on it (y when x is the normal).
fn normal_plane(n: Vector3<f64>) -> std::result::Result<(Vector3<f64>, Vector3<f64>), String> {
    if n.iter().any(|x| !x.is_finite()) {
        return Err(format!(
            "the plane normal [{}, {}, {}] has a NaN or infinite number",
            n.x, n.y, n.z
        ));
    }
    if n.norm() <= 1e-12 {
        return Err("the plane normal is zero".into());
    }
    // Scaled first, so that a normal such as [1e200, 1e200, 0] does not overflow.
    let n = (n / n.amax()).normalize();
    let mut u = Vector3::x() - n * n.x;
    if u.norm() < 1e-6 {
        u = Vector3::y() - n * n.y;
    }
    let u = u.normalize();
    Ok((u, n.cross(&u)))
}
