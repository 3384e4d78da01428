//! The feasibility verdict: can this astronaut, in this suit, do this motion, and with how much
//! margin at each joint?
//!
//! The muscles must supply `effort = tau + suit` ([`crate::human::suit`]); each joint's effort is
//! checked against its capacity on the side it is used ([`crate::human::capacity`]), its angle against
//! its range and its rate against its velocity limit, and the base reaction against the foot
//! restraint's limits. Margins, at the worst instant:
//!
//! - effort: `100 (1 - |effort| / |capacity|)` % with the capacity of the side used (negative:
//!   exceeded);
//! - angle: the distance to the nearer limit (negative: outside the range);
//! - velocity: `limit - |qd|` (negative: too fast);
//! - base: `100 (1 - |f| / F)` % for the force and likewise the moment.
//!
//! Each item that fails is reported with its first crossing and the total time it stays
//! beyond (interpolated linearly between samples).
//!
//! The verdict is one of three ([`Status`]), never a silent one: `FEASIBLE` only when every
//! degree of freedom was judged on its effort (a capacity) and on its angle (a finite range),
//! or explicitly waived (`joint: none` in the crew file or the task's capacity, or the task's
//! `waive:`), and nothing judged fails; `NOT FEASIBLE` when something judged fails;
//! `UNDETERMINED` when nothing judged fails but something was not judged ([`Unjudged`]).

use crate::algorithm::interface_loads::Wrench;
use crate::human::capacity::Capacity;
use crate::human::suit::Suit;
use crate::multibody::model::Model;
use crate::solve::Solution;
use crate::task::Task;

pub use super::excursion::{excursion, Excursion};

/// The suit's torques and the efforts `tau + suit` of every sample (flat, samples x nv).
pub fn efforts(sol: &Solution, suit: &Suit) -> (Vec<f64>, Vec<f64>) {
    let n = sol.nv;
    let mut suit_tau = vec![0.0; sol.tau.len()];
    for k in 0..sol.len() {
        for d in 0..n {
            let i = k * n + d;
            suit_tau[i] = suit.torque(d, sol.q[i], sol.qd[i]);
        }
    }
    let effort = sol.tau.iter().zip(&suit_tau).map(|(t, s)| t + s).collect();
    (suit_tau, effort)
}

/// One joint's margins (`None`: nothing to check against).
#[derive(Debug, Clone, PartialEq)]
pub struct JointMargins {
    pub name: String,
    /// Effort margin (%) at the worst instant, and that instant's effort, capacity and time.
    pub effort_pct: Option<f64>,
    pub effort_worst: f64,
    pub capacity_worst: f64,
    pub effort_time: f64,
    /// Distance to the nearer position limit at the worst instant (rad or m).
    pub angle: Option<f64>,
    pub angle_time: f64,
    /// Velocity limit minus the largest |qd| (rad/s or m/s), and when.
    pub velocity: Option<f64>,
    pub velocity_time: f64,
    /// Where the capacity comes from: `capacity` (task or crew file), `effort` (the URDF), or
    /// `None` (no limit).
    pub capacity_source: Option<&'static str>,
}

/// An item that fails, with when and for how long.
#[derive(Debug, Clone, PartialEq)]
pub struct Limiting {
    /// The joint's name, or `base`.
    pub item: String,
    /// `effort`, `angle`, `velocity`, `base force`, `base moment`, `clearance`, `contact force`
    /// or `contact moment`.
    pub quantity: &'static str,
    /// The margin at the worst instant (% for effort and base; rad or m for angle; rad/s or m/s
    /// for velocity), negative.
    pub margin: f64,
    pub first_time: f64,
    pub duration: f64,
    /// The sentence for people (degrees for angles).
    pub message: String,
}

/// Which of the three verdicts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// Every degree of freedom judged (or waived), nothing fails.
    Feasible,
    /// Something judged fails.
    NotFeasible,
    /// Nothing judged fails, but some joint's effort or angle could not be judged.
    Undetermined,
}

impl Status {
    /// `feasible`, `not_feasible` or `undetermined` (summary.json, sweep.csv).
    pub fn key(self) -> &'static str {
        match self {
            Status::Feasible => "feasible",
            Status::NotFeasible => "not_feasible",
            Status::Undetermined => "undetermined",
        }
    }

    /// The inverse of [`Status::key`].
    pub fn from_key(key: &str) -> Option<Status> {
        [Status::Feasible, Status::NotFeasible, Status::Undetermined]
            .into_iter()
            .find(|s| s.key() == key)
    }
}

/// What of a joint could not be judged, or was waived.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Judged {
    /// Its effort: no capacity (no strength data).
    Effort,
    /// Its angle: no finite range (no measured range).
    Angle,
    /// A contact's load (`joint` names the contact's link): no load limit to judge it against.
    Contact,
}

impl Judged {
    /// `effort` or `angle`.
    pub fn name(self) -> &'static str {
        match self {
            Judged::Effort => "effort",
            Judged::Angle => "angle",
            Judged::Contact => "contact load",
        }
    }
}

/// A joint's effort or angle that the verdict could not judge, and why.
#[derive(Debug, Clone, PartialEq)]
pub struct Unjudged {
    pub joint: String,
    pub what: Judged,
    pub reason: String,
}

/// A joint's effort or angle that the crew or task file waived, with the reason given.
#[derive(Debug, Clone, PartialEq)]
pub struct Waived {
    pub joint: String,
    pub what: Judged,
    pub reason: String,
}

/// The verdict over a whole solution.
#[derive(Debug, Clone, PartialEq)]
pub struct Verdict {
    /// `status == Status::Feasible`.
    pub feasible: bool,
    pub status: Status,
    /// What could not be judged (effort before angle, in the joints' order).
    pub unjudged: Vec<Unjudged>,
    /// What the files waived.
    pub waived: Vec<Waived>,
    pub joints: Vec<JointMargins>,
    /// Failing items in the joints' order (effort, angle, velocity of each), then the base.
    pub limiting: Vec<Limiting>,
    /// The smallest effort margin (%) over the joints that have a capacity.
    pub min_effort_margin_pct: Option<f64>,
    /// The base reaction's peaks and margins, when it was computed.
    pub base: Option<BaseMargins>,
    /// The payload's clearance from the body ([`crate::assess::clearance`]); `None` when not
    /// assessed (no payload, or a verdict from [`assess`] alone).
    pub clearance: Option<crate::assess::clearance::Clearance>,
}

/// The base reaction's largest force and moment magnitudes over the run, when they occur, and
/// the margins against the foot restraint's limits (%, `None` without a limit).
#[derive(Debug, Clone, PartialEq)]
pub struct BaseMargins {
    pub force: f64,
    pub force_time: f64,
    pub moment: f64,
    pub moment_time: f64,
    pub force_pct: Option<f64>,
    pub moment_pct: Option<f64>,
}

impl BaseMargins {
    fn of(sol: &Solution, base: &[Wrench], capacity: &Capacity) -> BaseMargins {
        let peak = |pick: fn(&Wrench) -> f64| {
            base.iter()
                .enumerate()
                .map(|(k, w)| (pick(w), sol.time[k]))
                .fold((0.0, 0.0), |a, b| if b.0 > a.0 { b } else { a })
        };
        let (force, force_time) = peak(|w| w.force.norm());
        let (moment, moment_time) = peak(|w| w.moment.norm());
        BaseMargins {
            force,
            force_time,
            moment,
            moment_time,
            force_pct: capacity.base_force.map(|l| 100.0 * (1.0 - force / l)),
            moment_pct: capacity.base_moment.map(|l| 100.0 * (1.0 - moment / l)),
        }
    }
}

/// Assesses `sol` with the `effort` from [`efforts`], the capacity, and the base reaction per
/// sample when computed.
pub fn assess(model: &Model, sol: &Solution, effort: &[f64], capacity: &Capacity, base: Option<&[Wrench]>) -> Verdict {
    let n = sol.nv;
    let mut joints = Vec::with_capacity(n);
    let mut limiting = Vec::new();
    let column = |v: &[f64], d: usize| -> Vec<f64> { (0..sol.len()).map(|k| v[k * n + d]).collect() };
    // The base's virtual coordinates are the base, not joints: never judged.
    for (d, dof) in model.dofs.iter().enumerate().skip(model.base_dofs) {
        let q = column(&sol.q, d);
        let mut m = JointMargins {
            name: dof.name.clone(),
            effort_pct: None,
            effort_worst: 0.0,
            capacity_worst: 0.0,
            effort_time: 0.0,
            angle: None,
            angle_time: 0.0,
            velocity: None,
            velocity_time: 0.0,
            capacity_source: capacity.joints[d].as_ref().map(|c| c.source),
        };
        if capacity.joints[d].is_some() {
            let state = (&q[..], &column(&sol.qd, d)[..]);
            limiting.extend(effort_margin(
                model,
                sol,
                d,
                state,
                &column(effort, d),
                capacity,
                &mut m,
            ));
        }
        if dof.has_position_limits() {
            limiting.extend(angle_margin(model, sol, d, &q, &mut m));
        }
        if let Some(limit) = dof.velocity {
            limiting.extend(velocity_margin(model, sol, d, limit, &column(&sol.qd, d), &mut m));
        }
        joints.push(m);
    }
    if let Some(base) = base {
        limiting.extend(base_margins(sol, base, capacity));
    }
    let min_effort_margin_pct = joints.iter().filter_map(|j| j.effort_pct).reduce(f64::min);
    let (unjudged, waived) = coverage(model, capacity);
    let status = if !limiting.is_empty() {
        Status::NotFeasible
    } else if !unjudged.is_empty() {
        Status::Undetermined
    } else {
        Status::Feasible
    };
    Verdict {
        feasible: status == Status::Feasible,
        status,
        unjudged,
        waived,
        joints,
        limiting,
        min_effort_margin_pct,
        base: base.map(|b| BaseMargins::of(sol, b, capacity)),
        clearance: None,
    }
}

/// What the verdict cannot judge in `model` with `capacity`, and what the files waived: a
/// joint without a capacity has no strength data, one without a finite range no measured
/// range; a waived joint's missing items are waived instead.
pub fn coverage(model: &Model, capacity: &Capacity) -> (Vec<Unjudged>, Vec<Waived>) {
    let (mut unjudged, mut waived) = (Vec::new(), Vec::new());
    for (d, dof) in model.dofs.iter().enumerate().skip(model.base_dofs) {
        let mut missing = Vec::new();
        if capacity.joints[d].is_none() {
            missing.push((
                Judged::Effort,
                "no strength data: no capacity in the crew file or task, and no URDF effort limit",
            ));
        }
        if !dof.has_position_limits() {
            let why = match dof.kind {
                crate::multibody::model::JointKind::Continuous => {
                    "no measured range: a continuous joint (a generated model's unknown range)"
                }
                _ => "no measured range: the URDF gives no finite position limits",
            };
            missing.push((Judged::Angle, why));
        }
        for (what, reason) in missing {
            match capacity.waived.get(d).cloned().flatten() {
                Some(note) => waived.push(Waived {
                    joint: dof.name.clone(),
                    what,
                    reason: note,
                }),
                None => unjudged.push(Unjudged {
                    joint: dof.name.clone(),
                    what,
                    reason: reason.to_string(),
                }),
            }
        }
    }
    unjudged.sort_by_key(|u| u.what == Judged::Angle);
    (unjudged, waived)
}

/// `2 joints have no strength data (hip, ankle); 1 joint has no measured range (x)`.
pub fn unjudged_words(unjudged: &[Unjudged]) -> String {
    let mut parts = Vec::new();
    for (what, noun) in [
        (Judged::Effort, "no strength data"),
        (Judged::Angle, "no measured range"),
        (Judged::Contact, "no load limit"),
    ] {
        let names: Vec<&str> = unjudged
            .iter()
            .filter(|u| u.what == what)
            .map(|u| u.joint.as_str())
            .collect();
        if !names.is_empty() {
            let thing = if what == Judged::Contact { "contact" } else { "joint" };
            let (n, verb) = if names.len() == 1 {
                (format!("1 {thing}"), "has")
            } else {
                (format!("{} {thing}s", names.len()), "have")
            };
            parts.push(format!("{n} {verb} {noun} ({})", names.join(", ")));
        }
    }
    parts.join("; ")
}

/// The effort margin (%) of effort `e` against the capacity `[lo, hi]` at that instant, and the
/// bound of the side used: `100 (1 - |e| / |c|)` with `c = hi` for `e >= 0`, else `lo`;
/// 100 for no effort, and `-100 (1 + |e|)` when the capacity cannot act in that direction at
/// all. The animation page's effort share is `100 - margin`.
pub fn effort_margin_at(e: f64, lo: f64, hi: f64) -> (f64, f64) {
    let c = if e >= 0.0 { hi } else { lo };
    let margin = if c * e >= 0.0 && c != 0.0 {
        100.0 * (1.0 - e.abs() / c.abs())
    } else if e == 0.0 {
        100.0
    } else {
        // The capacity cannot act in this direction at all.
        -100.0 * (1.0 + e.abs())
    };
    (margin, c)
}

/// Joint `d`'s effort margin at every sample, from the capacity of the side used at that
/// sample's angle and rate (`(q, qd)`); the worst into `m`, the failing stretch as the result.
fn effort_margin(
    model: &Model,
    sol: &Solution,
    d: usize,
    (q, qd): (&[f64], &[f64]),
    e: &[f64],
    capacity: &Capacity,
    m: &mut JointMargins,
) -> Option<Limiting> {
    let dof = &model.dofs[d];
    let unit = if dof.kind.is_rotational() { "N m" } else { "N" };
    let (pct, cap): (Vec<f64>, Vec<f64>) = (0..sol.len())
        .map(|k| {
            let (lo, hi) = capacity.at_rate(d, q[k], qd[k]).expect("a joint with a capacity");
            effort_margin_at(e[k], lo, hi)
        })
        .unzip();
    let k = (0..pct.len()).min_by(|&a, &b| pct[a].total_cmp(&pct[b])).unwrap_or(0);
    (m.effort_pct, m.effort_worst, m.capacity_worst, m.effort_time) = (Some(pct[k]), e[k], cap[k], sol.time[k]);
    let beyond: Vec<f64> = pct.iter().map(|p| -p).collect();
    let x = excursion(&beyond, &sol.time, 1e-9)?;
    let w = x.worst;
    Some(Limiting {
        item: dof.name.clone(),
        quantity: "effort",
        margin: pct[w],
        first_time: x.first_time,
        duration: x.time_outside,
        message: {
            let (effort, capacity) = crate::util::fmt::apart(e[w].abs(), cap[w].abs(), 1);
            let sign = |v: f64, t: String| if v < 0.0 { format!("-{t}") } else { t };
            format!(
                "{} effort {} {unit} is {} % of its capacity {} {unit} from t = {:.2} s for {:.2} s",
                dof.name,
                sign(e[w], effort),
                crate::util::fmt::share_pct(100.0 - pct[w], 0),
                sign(cap[w], capacity),
                x.first_time,
                x.time_outside
            )
        },
    })
}

/// Joint `d`'s distance to the nearer position limit; the worst into `m`, the stretch outside
/// the range as the result.
fn angle_margin(model: &Model, sol: &Solution, d: usize, q: &[f64], m: &mut JointMargins) -> Option<Limiting> {
    let dof = &model.dofs[d];
    let dist: Vec<f64> = q.iter().map(|v| (v - dof.lower).min(dof.upper - v)).collect();
    let k = (0..dist.len())
        .min_by(|&a, &b| dist[a].total_cmp(&dist[b]))
        .unwrap_or(0);
    (m.angle, m.angle_time) = (Some(dist[k]), sol.time[k]);
    let beyond: Vec<f64> = dist.iter().map(|x| -x).collect();
    let x = excursion(&beyond, &sol.time, 1e-9)?;
    let w = x.worst;
    let (side, limit) = if q[w] > dof.upper {
        ("upper", dof.upper)
    } else {
        ("lower", dof.lower)
    };
    let show = |v: f64| {
        if dof.kind.is_rotational() {
            format!("{} deg", crate::util::fmt::significant(v.to_degrees()))
        } else {
            format!("{} m", crate::util::fmt::significant(v))
        }
    };
    Some(Limiting {
        item: dof.name.clone(),
        quantity: "angle",
        margin: dist[w],
        first_time: x.first_time,
        duration: x.time_outside,
        message: format!(
            "{} angle {} is {} beyond its {side} limit {} from t = {:.2} s for {:.2} s",
            dof.name,
            show(q[w]),
            show(-dist[w]),
            show(limit),
            x.first_time,
            x.time_outside
        ),
    })
}

/// Joint `d`'s velocity margin `limit - |qd|`; the worst into `m`, the stretch above the limit as
/// the result.
fn velocity_margin(
    model: &Model,
    sol: &Solution,
    d: usize,
    limit: f64,
    qd: &[f64],
    m: &mut JointMargins,
) -> Option<Limiting> {
    let dof = &model.dofs[d];
    let over: Vec<f64> = qd.iter().map(|v| v.abs() - limit).collect();
    m.velocity = Some(-over.iter().fold(f64::NEG_INFINITY, |a, &b| a.max(b)));
    m.velocity_time = sol.time[(0..over.len())
        .max_by(|&a, &b| over[a].total_cmp(&over[b]))
        .unwrap_or(0)];
    let x = excursion(&over, &sol.time, 1e-9 * limit.max(1.0))?;
    let (scale, unit) = if dof.kind.is_rotational() {
        (180.0 / std::f64::consts::PI, "deg/s")
    } else {
        (1.0, "m/s")
    };
    Some(Limiting {
        item: dof.name.clone(),
        quantity: "velocity",
        margin: -over[x.worst],
        first_time: x.first_time,
        duration: x.time_outside,
        message: format!(
            "{} velocity {} {unit} is above its limit {} {unit} from t = {:.2} s for {:.2} s",
            dof.name,
            crate::util::fmt::significant(qd[x.worst].abs() * scale),
            crate::util::fmt::significant(limit * scale),
            x.first_time,
            x.time_outside
        ),
    })
}

/// The base reaction's force and moment magnitudes against the foot restraint's limits.
fn base_margins(sol: &Solution, base: &[Wrench], capacity: &Capacity) -> Vec<Limiting> {
    let mut out = Vec::new();
    for (quantity, limit, pick) in [
        (
            "base force",
            capacity.base_force,
            (|w: &Wrench| w.force.norm()) as fn(&Wrench) -> f64,
        ),
        ("base moment", capacity.base_moment, |w: &Wrench| w.moment.norm()),
    ] {
        let Some(limit) = limit else { continue };
        let pct: Vec<f64> = base.iter().map(|w| 100.0 * (1.0 - pick(w) / limit)).collect();
        let beyond: Vec<f64> = pct.iter().map(|p| -p).collect();
        if let Some(x) = excursion(&beyond, &sol.time, 1e-9) {
            let unit = if quantity == "base force" { "N" } else { "N m" };
            out.push(Limiting {
                item: "base".into(),
                quantity,
                margin: pct[x.worst],
                first_time: x.first_time,
                duration: x.time_outside,
                message: format!(
                    "{quantity} {} {unit} is {} % of its limit {limit} {unit} from t = {:.2} s for {:.2} s",
                    crate::util::fmt::apart(pick(&base[x.worst]), limit, 1).0,
                    crate::util::fmt::share_pct(100.0 - pct[x.worst], 0),
                    x.first_time,
                    x.time_outside
                ),
            });
        }
    }
    out
}

/// Everything a run's verdict rests on, per sample, with the verdict.
#[derive(Debug, Clone)]
pub struct Assessment {
    /// The suit's torques (the URDF's joint dynamics included), samples x nv.
    pub suit: Vec<f64>,
    /// The muscles' efforts `tau + suit`, samples x nv.
    pub effort: Vec<f64>,
    /// The base reaction at every sample (world axes, moment about the root link's origin).
    pub base: Vec<Wrench>,
    pub verdict: Verdict,
}

/// The verdict on `task`'s solution `sol`: the efforts with the task's suit against its
/// capacity, the angles and rates against the URDF limits, and the base reaction (`base`, one
/// per sample, when already computed, e.g. by [`crate::report::RowMaker`]; otherwise
/// [`base_reactions`] computes it) against the capacity's base limits.
pub fn assess_task(task: &Task, sol: &Solution, base: Option<Vec<Wrench>>) -> Assessment {
    let base = match base {
        Some(b) if b.len() == sol.len() => b,
        _ => base_reactions(task, sol),
    };
    let (suit, effort) = efforts(sol, &task.suit);
    let mut verdict = assess(&task.model, sol, &effort, &task.capacity, Some(&base));
    add_task_judgements(task, sol, &mut verdict);
    Assessment {
        suit,
        effort,
        base,
        verdict,
    }
}

/// Adds to `verdict` what the task judges beyond the joints, for every caller (the run, sweeps,
/// the animation page): the clearance of `sol` and the task's contacts.
pub fn add_task_judgements(task: &Task, sol: &Solution, verdict: &mut Verdict) {
    add_clearance(crate::assess::clearance::judge(task, sol), verdict);
    add_contacts(task, sol, verdict);
}

/// [`add_task_judgements`] with the clearance already judged (`clearance::judge` of this task
/// and motion, kept by a sweep whose variants share both).
pub fn add_task_judgements_with(
    task: &Task,
    sol: &Solution,
    clearance: Option<(
        crate::assess::clearance::Clearance,
        Vec<crate::assess::clearance::Penetration>,
    )>,
    verdict: &mut Verdict,
) {
    add_clearance(clearance, verdict);
    add_contacts(task, sol, verdict);
}

/// The task's contacts against the crew file's load limits ([`crate::assess::contacts`]): a
/// load beyond its limit makes the verdict NOT FEASIBLE, a load with no limit makes a FEASIBLE
/// one UNDETERMINED.
fn add_contacts(task: &Task, sol: &Solution, verdict: &mut Verdict) {
    let (limiting, unjudged) = crate::assess::contacts::judge(task, sol);
    if !limiting.is_empty() {
        verdict.status = Status::NotFeasible;
    } else if !unjudged.is_empty() && verdict.status == Status::Feasible {
        verdict.status = Status::Undetermined;
    }
    verdict.limiting.extend(limiting.into_iter().map(|b| Limiting {
        item: b.link,
        quantity: b.quantity,
        margin: b.margin,
        first_time: b.first_time,
        duration: b.duration,
        message: b.message,
    }));
    verdict.unjudged.extend(unjudged.into_iter().map(|n| Unjudged {
        joint: n.link,
        what: Judged::Contact,
        reason: n.reason,
    }));
    verdict.feasible = verdict.status == Status::Feasible;
}

/// The clearance of `sol` ([`crate::assess::clearance`]): its penetrations as limiting items
/// (NOT FEASIBLE), and a FEASIBLE verdict becomes UNDETERMINED when clearance could not be
/// judged.
fn add_clearance(
    judged: Option<(
        crate::assess::clearance::Clearance,
        Vec<crate::assess::clearance::Penetration>,
    )>,
    verdict: &mut Verdict,
) {
    let Some((c, penetrations)) = judged else {
        return;
    };
    verdict.limiting.extend(penetrations.into_iter().map(|p| Limiting {
        item: p.segment,
        quantity: "clearance",
        margin: -p.depth,
        first_time: p.first_time,
        duration: p.duration,
        message: p.message,
    }));
    if !verdict.limiting.is_empty() {
        verdict.status = Status::NotFeasible;
    } else if c.not_judged.is_some() && verdict.status == Status::Feasible {
        verdict.status = Status::Undetermined;
    }
    verdict.feasible = verdict.status == Status::Feasible;
    verdict.clearance = Some(c);
}

/// The wrench the world exerts on the root link at every sample of `sol`: Kane's pass at the
/// sample's state under the task's loads (with a grasp, and the payload's push on the hands),
/// summed over the base
/// ([`crate::algorithm::interface_loads::Interfaces`]).
pub fn base_reactions(task: &Task, sol: &Solution) -> Vec<Wrench> {
    let model = &task.model;
    let interfaces = crate::algorithm::interface_loads::Interfaces::new(model, &[]).expect("no joints named");
    let mut data = crate::multibody::data::Data::new(model);
    let mut loads = crate::assess::grip_loads::GripLoads::of_task(task);
    let mut tau = vec![0.0; sol.nv];
    let nv = sol.nv;
    (0..sol.len())
        .map(|k| {
            let rows = k * nv..(k + 1) * nv;
            let loads = loads.set_sample(sol, k);
            crate::algorithm::kane::inverse_dynamics(
                model,
                &mut data,
                &sol.q[rows.clone()],
                &sol.qd[rows.clone()],
                &sol.qdd[rows],
                loads,
                &mut tau,
            );
            interfaces.compute(model, &data, loads, &mut [])
        })
        .collect()
}

impl Verdict {
    /// The first line of the printed table: `FEASIBLE` (with what was waived), `NOT FEASIBLE:`
    /// and the limiting items (and what was not judged), or `UNDETERMINED:` and what was not
    /// judged.
    pub fn headline(&self) -> String {
        let unjudged = self.unjudged_all();
        match self.status {
            Status::Feasible if self.waived_words().is_empty() => "FEASIBLE".into(),
            Status::Feasible => format!("FEASIBLE (waived: {})", self.waived_words()),
            Status::Undetermined => format!("UNDETERMINED: {unjudged}"),
            Status::NotFeasible => {
                let items: Vec<&str> = self.limiting.iter().map(|l| l.message.as_str()).collect();
                let also = if unjudged.is_empty() {
                    String::new()
                } else {
                    format!(" (not judged: {unjudged})")
                };
                format!("NOT FEASIBLE: {}{also}", items.join("; "))
            }
        }
    }

    /// What was not judged: the joints ([`unjudged_words`]), then clearance when it could not be.
    fn unjudged_all(&self) -> String {
        let mut parts = vec![unjudged_words(&self.unjudged)];
        if let Some(why) = self.clearance.as_ref().and_then(|c| c.not_judged.as_ref()) {
            parts.push(format!("clearance not judged ({why})"));
        }
        parts.retain(|p| !p.is_empty());
        parts.join("; ")
    }

    /// `hip_rotation effort (not loaded in this task), ...`.
    pub fn waived_words(&self) -> String {
        let mut items: Vec<String> = self
            .waived
            .iter()
            .map(|w| format!("{} {} ({})", w.joint, w.what.name(), w.reason))
            .collect();
        if self.clearance.as_ref().is_some_and(|c| c.waived) {
            items.push("clearance (clearance: off in the task)".into());
        }
        items.join(", ")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn excursions_interpolate_their_crossings() {
        // Crosses zero at t = 0.5 going out and at t = 2.25 coming back.
        let time = [0.0, 1.0, 2.0, 3.0];
        let beyond = [-1.0, 1.0, 0.5, -1.5];
        let x = excursion(&beyond, &time, 0.0).unwrap();
        assert_eq!(x.worst, 1);
        assert!((x.first_time - 0.5).abs() < 1e-15);
        assert!((x.time_outside - (0.5 + 1.0 + 0.25)).abs() < 1e-15);
        assert!(excursion(&[-1.0, -0.5], &[0.0, 1.0], 0.0).is_none());
        // Outside from the start.
        let x = excursion(&[0.2, -0.2], &[0.0, 1.0], 0.0).unwrap();
        assert_eq!((x.first_time, x.time_outside), (0.0, 0.5));
    }
}
