//! The feasibility boundary along one key (`--find KEY=a..b`): the heaviest payload, the
//! shortest period. Both ends are solved first and must differ in their verdict; then the
//! interval is halved, keeping a feasible and an infeasible end, until it is no wider than the
//! tolerance. A variant whose solve fails (a singular posture, a target out of reach) counts as
//! not feasible, its error as its reason.

use serde_json::json;

use super::study::{Row, Study};
use super::Key;
use crate::assess::feasibility::Status;
use crate::error::{Error, Result};
use crate::units::{parse_quantity, Dim};

/// The boundary found: the last feasible and the first infeasible value, each side's row.
#[derive(Debug, Clone)]
pub struct Boundary {
    pub key: String,
    pub feasible: Row,
    pub infeasible: Row,
    pub tolerance: f64,
    /// Variants solved.
    pub evaluations: usize,
    /// The unit kind the ends were written with.
    pub dim: Dim,
}

/// Parses `a..b` of `--find`, values with units as the task takes them.
pub fn parse_interval(key: &str, range: &str) -> Result<(f64, f64, Dim)> {
    let bad = |msg: String| Error::input("", format!("--find {key}"), msg);
    let (a, b) = range
        .split_once("..")
        .ok_or_else(|| bad(format!("'{range}' is not a..b (e.g. --find path.period=10..30)")))?;
    let (a, da) = parse_quantity(a).map_err(bad)?;
    let (b, db) = parse_quantity(b).map_err(bad)?;
    if da != db && da != Dim::Plain && db != Dim::Plain {
        return Err(bad(format!("the ends mix {} and {}", da.noun(), db.noun())));
    }
    if a == b {
        return Err(bad(format!("the ends of '{range}' are equal: nothing to search")));
    }
    Ok((a, b, if da == Dim::Plain { db } else { da }))
}

/// The tolerance: `--tolerance` (with units as the key takes them), or a thousandth of the
/// interval.
pub fn parse_tolerance(text: Option<&str>, a: f64, b: f64) -> Result<f64> {
    let Some(text) = text else {
        return Ok((b - a).abs() * 1e-3);
    };
    let (t, _) = parse_quantity(text).map_err(|m| Error::input("", "--tolerance", m))?;
    if t <= 0.0 {
        return Err(Error::input("", "--tolerance", format!("must be positive, not {t}")));
    }
    Ok(t)
}

/// A row's verdict in words, for messages: `FEASIBLE (smallest margin 12.3 %, knee effort)`.
pub fn verdict_text(row: &Row) -> String {
    match &row.outcome {
        Err(e) => format!("the solve failed: {e}"),
        Ok(m) if m.status == Status::Undetermined => {
            format!("UNDETERMINED (not judged: {})", m.unjudged.join(", "))
        }
        Ok(m) if m.feasible => {
            let margin = m
                .min_margin_pct
                .map(|p| {
                    format!(
                        " (smallest margin {} %{})",
                        crate::util::fmt::significant(p),
                        m.tightest.as_ref().map(|t| format!(", {t}")).unwrap_or_default()
                    )
                })
                .unwrap_or_default();
            format!("FEASIBLE{margin}")
        }
        Ok(m) => format!(
            "NOT FEASIBLE ({}{})",
            m.limiting.join(", "),
            m.min_margin_pct
                .map(|p| format!("; smallest margin {} %", crate::util::fmt::significant(p)))
                .unwrap_or_default()
        ),
    }
}

fn feasible(row: &Row) -> bool {
    row.outcome.as_ref().is_ok_and(|m| m.feasible)
}

/// A boundary needs a verdict at each value it tries: an undetermined one (something not
/// judged) is refused with the joints it could not judge.
fn refuse_undetermined(r: &Row, key: &Key) -> Result<()> {
    match &r.outcome {
        Ok(m) if m.status == Status::Undetermined => Err(Error::input(
            "",
            format!("--find {}", key.name),
            format!(
                "the verdict at {} is UNDETERMINED, so no boundary can be found: not judged: {} (give these joints a capacity and a range in the crew file or the robot, or waive them with `joint: none  # reason`)",
                crate::util::fmt::significant(r.values[0]),
                m.unjudged.join(", ")
            ),
        )),
        _ => Ok(()),
    }
}

/// Bisects `key` between `a` and `b` to `tolerance`; refused when both ends have the same
/// verdict (the message gives both).
pub fn find(study: &Study, key: &Key, a: f64, b: f64, tolerance: f64, dim: Dim) -> Result<Boundary> {
    let mut scratch = study.scratch();
    let keys = std::slice::from_ref(key);
    let mut evaluations = 0;
    let mut eval = |v: f64| {
        evaluations += 1;
        study.evaluate(&mut scratch, keys, 0, &[v])
    };
    let (ra, rb) = (eval(a), eval(b));
    for r in [&ra, &rb] {
        refuse_undetermined(r, key)?;
    }
    if feasible(&ra) == feasible(&rb) {
        return Err(Error::input(
            "",
            format!("--find {}", key.name),
            format!(
                "both ends have the same verdict, so the range holds no boundary: at {} {}; at {} {}",
                a,
                verdict_text(&ra),
                b,
                verdict_text(&rb)
            ),
        ));
    }
    let (mut good, mut bad) = if feasible(&ra) { (ra, rb) } else { (rb, ra) };
    while (good.values[0] - bad.values[0]).abs() > tolerance {
        let mid = 0.5 * (good.values[0] + bad.values[0]);
        if mid == good.values[0] || mid == bad.values[0] {
            break;
        }
        let r = eval(mid);
        refuse_undetermined(&r, key)?;
        if feasible(&r) {
            good = r;
        } else {
            bad = r;
        }
    }
    Ok(Boundary {
        key: key.name.clone(),
        feasible: good,
        infeasible: bad,
        tolerance,
        evaluations,
        dim,
    })
}

impl Boundary {
    /// `find.json`.
    pub fn json(&self, task: &str) -> String {
        let side = |r: &Row| match &r.outcome {
            Ok(m) => json!({
                "value": r.values[0],
                "feasible": m.feasible,
                "verdict": m.status.key(),
                "min_margin_pct": m.min_margin_pct,
                "tightest": m.tightest,
                "limiting": m.limiting,
            }),
            Err(e) => json!({"value": r.values[0], "feasible": false, "error": e}),
        };
        let limiting = match &self.infeasible.outcome {
            Ok(m) => m.limiting.clone(),
            Err(e) => vec![format!("error: {e}")],
        };
        let v = json!({
            "task": task,
            "key": self.key,
            "feasible_value": self.feasible.values[0],
            "infeasible_value": self.infeasible.values[0],
            "limiting": limiting,
            "tolerance": self.tolerance,
            "evaluations": self.evaluations,
            "feasible_side": side(&self.feasible),
            "infeasible_side": side(&self.infeasible),
        });
        let mut s = serde_json::to_string_pretty(&v).expect("JSON of plain values");
        s.push('\n');
        s
    }

    /// What the command prints.
    pub fn text(&self) -> String {
        let (scale, unit) = display_unit(self.dim);
        let show = |v: f64| format!("{}{unit}", crate::util::fmt::significant(v * scale));
        format!(
            "boundary of {} between {} and {} (tolerance {}, {} solves)\n  feasible at {}: {}\n  not feasible at {}: {}\n",
            self.key,
            show(self.feasible.values[0]),
            show(self.infeasible.values[0]),
            show(self.tolerance),
            self.evaluations,
            show(self.feasible.values[0]),
            verdict_text(&self.feasible),
            show(self.infeasible.values[0]),
            verdict_text(&self.infeasible),
        )
    }
}

/// The factor and unit a value of `dim` is shown in to people (degrees for angles).
pub fn display_unit(dim: Dim) -> (f64, &'static str) {
    match dim {
        Dim::Angle => (180.0 / std::f64::consts::PI, " deg"),
        Dim::Length => (1.0, " m"),
        Dim::Time => (1.0, " s"),
        Dim::Rate => (1.0, " Hz"),
        Dim::Mass => (1.0, " kg"),
        Dim::Plain => (1.0, ""),
    }
}
