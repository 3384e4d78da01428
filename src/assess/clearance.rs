//! Clearance: a payload that passes through the crew member's own body is not a feasible motion.
//!
//! At every sample, the signed distance ([`crate::spatial::shapes::signed_distance`]) between
//! each payload and each body segment it is not attached to. The payloads are the task's
//! `payload` entries (their box, else the uniform box of their inertia), the links of the robot
//! file whose name contains `payload` (their collision or visual primitives, else the uniform
//! box of their inertia) and a grasp's payload (its box, else the box of its inertia), moved
//! along its path. The segments are every other link with a shape: its collision (else visual)
//! primitives, else, for a link with mass, the uniform box of its own mass and inertia (an
//! estimate of its envelope, listed as such). Left out: the links of the rigid body that holds
//! a payload (the hand it is fixed to and every link lumped with it), the bodies of a grasp's
//! hands, and the task's `clearance: {exclude: [...]}`.
//!
//! A segment the payload enters deeper than [`SLACK`] is a limiting item of the verdict
//! (`payload penetrates 'trunk' by 0.12 m from t = 3.10 s for 2.00 s`). The rule when it cannot
//! be judged: a task with no payload has nothing to judge (no line); a task with a payload but
//! no payload shape or no segment shape lists clearance as not judged, and the verdict is then
//! at best UNDETERMINED. `clearance: off` waives it (listed as waived).

use crate::algorithm::kinematics::{self, Data};
use crate::multibody::collision::inertia_box;
use crate::multibody::model::Model;
use crate::solve::Solution;
use crate::spatial::shapes::{signed_distance, Convex};
use crate::spatial::Pose;
use crate::task::Task;

use super::excursion::excursion;

/// Penetrations shallower than this (m) are contact, not penetration.
pub const SLACK: f64 = 1e-6;

/// The clearance part of a verdict.
#[derive(Debug, Clone, PartialEq)]
pub struct Clearance {
    /// Why it was not judged (`None`: judged).
    pub not_judged: Option<String>,
    /// `clearance: off` in the task.
    pub waived: bool,
    /// The smallest signed distance over the run (m, negative: penetration), where and when.
    pub closest: Option<Closest>,
    /// Links left out: holding a payload, or excluded by the task.
    pub excluded: Vec<String>,
    /// Segments whose shape is the uniform box of their mass and inertia (no geometry given).
    pub estimated: Vec<String>,
    /// Geometry of the robot file that could not be used (meshes).
    pub skipped: Vec<String>,
}

/// A segment the payload enters: how deep at worst (m, positive), the first crossing and the
/// time inside (s), and the sentence for people.
#[derive(Debug, Clone, PartialEq)]
pub struct Penetration {
    pub segment: String,
    pub depth: f64,
    pub first_time: f64,
    pub duration: f64,
    pub message: String,
}

/// The smallest clearance of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct Closest {
    pub distance: f64,
    pub segment: String,
    pub payload: String,
    pub time: f64,
}

/// What carries a payload's shape.
#[derive(Debug, Clone, PartialEq)]
enum Carrier {
    /// A frame of the model.
    Frame(usize),
    /// The grasp's payload, along its path.
    Grasp,
}

#[derive(Debug, Clone, PartialEq)]
struct Piece {
    name: String,
    carrier: Carrier,
    shape: Convex,
    local: Pose,
}

/// The pairs to check, built once per task; [`Check::at`] evaluates one sample without
/// allocating.
#[derive(Debug, Clone)]
pub struct Check {
    payloads: Vec<Piece>,
    segments: Vec<Piece>,
    grasp: Option<crate::grasp::Payload>,
    excluded: Vec<String>,
    estimated: Vec<String>,
}

/// A box as a shape with its pose in the frame.
fn box_piece(name: &str, carrier: Carrier, size: [f64; 3], local: Pose) -> Piece {
    Piece {
        name: name.to_string(),
        carrier,
        shape: Convex::cuboid(size),
        local,
    }
}

/// The uniform box of an inertia, as a shape in the frame of that inertia.
fn inertia_piece(name: &str, carrier: Carrier, inertia: &crate::multibody::model::Inertia) -> Option<Piece> {
    let (size, axes) = inertia_box(inertia.mass, &inertia.tensor)?;
    let local = Pose {
        rot: axes,
        pos: inertia.com,
    };
    Some(box_piece(name, carrier, size, local))
}

impl Check {
    /// The payloads and segments of `task`.
    pub fn new(task: &Task) -> Check {
        let model = &task.model;
        let mut payloads = Vec::new();
        let mut holders: Vec<Option<usize>> = Vec::new();
        let mut payload_frames = Vec::new();
        for p in &model.payloads {
            let carrier = Carrier::Frame(p.frame);
            let piece = match p.size {
                Some(size) => Some(box_piece(&p.link, carrier, size, p.box_frame)),
                None => inertia_piece(&p.link, carrier, &p.inertia),
            };
            payloads.extend(piece);
            payload_frames.push(p.frame);
        }
        for (f, frame) in model.frames.iter().enumerate() {
            if payload_frames.contains(&f) || !frame.name.to_lowercase().contains("payload") {
                continue;
            }
            payload_frames.push(f);
            payloads.extend(frame_pieces(model, f).0);
        }
        for &f in &payload_frames {
            holders.push(model.frames[f].body);
        }
        let grasp = task.grasp.as_ref().map(|g| g.payload.clone());
        if let Some(g) = &task.grasp {
            let p = &g.payload;
            let piece = match g.sides {
                Some(s) => Some(box_piece("payload", Carrier::Grasp, [s.x, s.y, s.z], Pose::IDENTITY)),
                None => inertia_box(p.mass, &p.inertia).map(|(size, axes)| {
                    box_piece(
                        "payload",
                        Carrier::Grasp,
                        size,
                        Pose {
                            rot: axes,
                            pos: nalgebra::Vector3::zeros(),
                        },
                    )
                }),
            };
            payloads.extend(piece);
            holders.extend(g.hands.iter().map(|h| model.frames[h.frame].body));
        }
        let (mut segments, mut excluded, mut estimated) = (Vec::new(), Vec::new(), Vec::new());
        for (f, frame) in model.frames.iter().enumerate() {
            if payload_frames.contains(&f) {
                continue;
            }
            let (pieces, guessed) = frame_pieces(model, f);
            if pieces.is_empty() {
                continue;
            }
            if holders.contains(&frame.body) || task.clearance.exclude.contains(&frame.name) {
                excluded.push(frame.name.clone());
                continue;
            }
            if guessed {
                estimated.push(frame.name.clone());
            }
            segments.extend(pieces);
        }
        Check {
            payloads,
            segments,
            grasp,
            excluded,
            estimated,
        }
    }

    /// Whether `other` checks the same shapes on the same carriers (a sweep's variants that
    /// differ only in a payload's mass: their clearance is the same along the same motion).
    /// `model` and `other_model` are the two tasks' robots (the frames that carry the shapes
    /// must sit at the same places on their bodies).
    pub fn same_shapes(&self, model: &Model, other: &Check, other_model: &Model) -> bool {
        let carriers_stay = self.payloads.iter().chain(&self.segments).all(|p| match p.carrier {
            Carrier::Frame(f) => {
                let (a, b) = (model.frames.get(f), other_model.frames.get(f));
                a.map(|a| (a.body, a.offset)) == b.map(|b| (b.body, b.offset))
            }
            Carrier::Grasp => true,
        });
        carriers_stay
            && self.payloads == other.payloads
            && self.segments == other.segments
            && self.excluded == other.excluded
            && self.estimated == other.estimated
            && self.grasp.is_some() == other.grasp.is_some()
    }

    /// Number of (payload, segment) pairs: the length of [`Check::at`]'s output.
    pub fn pairs(&self) -> usize {
        self.payloads.len() * self.segments.len()
    }

    /// The signed distance of every pair at the posture `q` and time `t`, payload-major, into
    /// `out` (length [`Check::pairs`]). Allocates nothing.
    pub fn at(&self, model: &Model, data: &mut Data, q: &[f64], t: f64, out: &mut [f64]) {
        kinematics::positions(model, data, q);
        let grasp = self.grasp.as_ref().map(|g| {
            let m = g.path.at(t, &g.rot0);
            Pose { rot: m.rot, pos: m.pos }
        });
        let world = |p: &Piece| -> Pose {
            let carrier = match p.carrier {
                Carrier::Frame(f) => kinematics::frame_pose(model, data, f),
                Carrier::Grasp => grasp.unwrap_or(Pose::IDENTITY),
            };
            carrier.compose(&p.local)
        };
        let ns = self.segments.len();
        for (i, p) in self.payloads.iter().enumerate() {
            let pp = world(p);
            for (j, s) in self.segments.iter().enumerate() {
                out[i * ns + j] = signed_distance(&p.shape, &pp, &s.shape, &world(s));
            }
        }
    }
}

/// The shapes of frame `f`: the robot file's primitives, else the uniform box of the link's own
/// inertia; and whether they are that estimate.
fn frame_pieces(model: &Model, f: usize) -> (Vec<Piece>, bool) {
    let frame = &model.frames[f];
    let given: Vec<Piece> = model
        .shapes
        .items
        .iter()
        .filter(|s| s.link == frame.name)
        .map(|s| Piece {
            name: frame.name.clone(),
            carrier: Carrier::Frame(f),
            shape: s.shape,
            local: s.local,
        })
        .collect();
    if !given.is_empty() {
        return (given, false);
    }
    let guess = inertia_piece(&frame.name, Carrier::Frame(f), &frame.inertia);
    (guess.into_iter().collect(), true)
}

/// The clearance of `sol`, with its penetrations (the verdict's limiting items,
/// [`crate::assess::feasibility::add_task_judgements`]); `None` when the task has no payload.
pub fn judge(task: &Task, sol: &Solution) -> Option<(Clearance, Vec<Penetration>)> {
    judge_with(task, sol, &Check::new(task))
}

/// [`judge`] with the task's [`Check`] already built.
pub fn judge_with(task: &Task, sol: &Solution, check: &Check) -> Option<(Clearance, Vec<Penetration>)> {
    let has_payload = !task.model.payloads.is_empty()
        || task.grasp.is_some()
        || task
            .model
            .frames
            .iter()
            .any(|f| f.name.to_lowercase().contains("payload"));
    if !has_payload {
        return None;
    }
    let mut c = Clearance {
        not_judged: None,
        waived: task.clearance.off,
        closest: None,
        excluded: check.excluded.clone(),
        estimated: check.estimated.clone(),
        skipped: task.model.shapes.skipped.clone(),
    };
    if c.waived {
        return Some((c, Vec::new()));
    }
    if check.payloads.is_empty() {
        c.not_judged = Some("the payload has no shape (no box in the task, no geometry, no inertia)".into());
        return Some((c, Vec::new()));
    }
    if check.segments.is_empty() {
        c.not_judged = Some("no shapes for the body (no collision or visual geometry, no link inertia)".into());
        return Some((c, Vec::new()));
    }
    let (np, ns, n) = (check.payloads.len(), check.segments.len(), sol.len());
    let (seg, who) = closest_over_payloads(check, task, sol);
    let mut limiting: Vec<Penetration> = Vec::new();
    for j in 0..ns {
        let series = &seg[j * n..(j + 1) * n];
        let name = &check.segments[j].name;
        if let Some((d, k)) = closest_sample(series) {
            if c.closest.as_ref().is_none_or(|x| d < x.distance) {
                c.closest = Some(Closest {
                    distance: d,
                    segment: name.clone(),
                    payload: check.payloads[who[j * n + k]].name.clone(),
                    time: sol.time[k],
                });
            }
        }
        // A segment with several shapes gives one item.
        if limiting.iter().any(|l| &l.segment == name) {
            continue;
        }
        let beyond: Vec<f64> = (0..n)
            .map(|k| {
                (0..ns)
                    .filter(|&m| &check.segments[m].name == name)
                    .map(|m| -seg[m * n + k])
                    .fold(f64::NEG_INFINITY, f64::max)
            })
            .collect();
        if let Some(x) = excursion(&beyond, &sol.time, SLACK) {
            let payload = &check.payloads[who[j * n + x.worst]].name;
            let subject = if np == 1 {
                "payload".to_string()
            } else {
                format!("payload '{payload}'")
            };
            limiting.push(Penetration {
                segment: name.clone(),
                depth: beyond[x.worst],
                first_time: x.first_time,
                duration: x.time_outside,
                message: format!(
                    "{subject} penetrates '{name}' by {} m from t = {:.2} s for {:.2} s",
                    crate::util::fmt::significant(beyond[x.worst]),
                    x.first_time,
                    x.time_outside
                ),
            });
        }
    }
    Some((c, limiting))
}

/// Per segment and sample (`[segment * samples + sample]`): the smallest distance over the
/// payloads, and which payload. The samples are shared out in blocks over the thread pool; each
/// block has its own kinematics workspace, and the per-sample loop allocates nothing.
fn closest_over_payloads(check: &Check, task: &Task, sol: &Solution) -> (Vec<f64>, Vec<usize>) {
    use rayon::prelude::*;
    const BLOCK: usize = 512;
    let (np, ns, n) = (check.payloads.len(), check.segments.len(), sol.len());
    // Sample-major within each block: `[sample * ns + segment]`.
    let blocks: Vec<(Vec<f64>, Vec<usize>)> = (0..n.div_ceil(BLOCK))
        .into_par_iter()
        .map(|b| {
            let range = b * BLOCK..((b + 1) * BLOCK).min(n);
            let mut data = Data::new(&task.model);
            let mut out = vec![0.0; np * ns];
            let mut seg = vec![f64::INFINITY; ns * range.len()];
            let mut who = vec![0usize; ns * range.len()];
            for (r, k) in range.enumerate() {
                check.at(&task.model, &mut data, sol.q_at(k), sol.time[k], &mut out);
                for i in 0..np {
                    for j in 0..ns {
                        let d = out[i * ns + j];
                        if d < seg[r * ns + j] {
                            seg[r * ns + j] = d;
                            who[r * ns + j] = i;
                        }
                    }
                }
            }
            (seg, who)
        })
        .collect();
    let mut seg = vec![f64::INFINITY; ns * n];
    let mut who = vec![0usize; ns * n];
    for (b, (bs, bw)) in blocks.iter().enumerate() {
        for r in 0..bs.len() / ns.max(1) {
            let k = b * BLOCK + r;
            for j in 0..ns {
                seg[j * n + k] = bs[r * ns + j];
                who[j * n + k] = bw[r * ns + j];
            }
        }
    }
    (seg, who)
}

/// Distances this close (m) are one: in a hold, the distance repeats to rounding.
const SAME: f64 = 1e-12;

/// The smallest value of `series` and the first sample within [`SAME`] of it, so that rounding
/// noise along a hold does not choose the time.
fn closest_sample(series: &[f64]) -> Option<(f64, usize)> {
    let min = series.iter().copied().min_by(f64::total_cmp)?;
    let k = series.iter().position(|&d| d <= min + SAME)?;
    Some((min, k))
}

impl Clearance {
    /// The text report's line: `clearance: 0.031 m (forearm, t = 2.00 s)`, or why it was not
    /// judged.
    pub fn line(&self) -> String {
        if self.waived {
            return "clearance: waived (clearance: off in the task)".into();
        }
        if let Some(why) = &self.not_judged {
            return format!("clearance: not judged: {why}");
        }
        let Some(c) = &self.closest else {
            return "clearance: nothing to check".into();
        };
        let what = if c.distance < 0.0 { "penetration" } else { "smallest" };
        let mut s = format!(
            "clearance: {what} {} m between {} and '{}' at t = {:.2} s",
            crate::util::fmt::significant(c.distance.abs()),
            c.payload,
            c.segment,
            c.time
        );
        if !self.estimated.is_empty() {
            s.push_str(&format!(
                " (segments without geometry taken as the box of their inertia: {})",
                self.estimated.join(", ")
            ));
        }
        s
    }
}
