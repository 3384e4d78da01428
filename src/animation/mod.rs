//! `DIR/animation.html`: one self-contained page that plays the solved motion in a browser.
//!
//! The page is plain HTML, CSS and JavaScript drawing on canvases (no library, no network); its
//! three parts are the asset files beside this module, embedded at build time. The motion goes
//! into a `<script type="application/json" id="evasolve-data">` block ([`data::AnimationData`]):
//! the model (bodies, frames, limits), every sample of the joint values, torques, efforts,
//! end-effector trace and commanded path, and optional series the page draws when present (the
//! effort shares the verdict judges, a grasped payload's poses). The page computes
//! the poses from the joint values itself, so the file holds the motion once.

pub mod data;
pub mod geometry;

use std::path::Path;

use crate::assess::feasibility::Verdict;
use crate::error::Result;
use crate::solve::Solution;
use crate::task::Task;
use crate::util::io::AtomicFile;
use crate::verify::Replay;
use data::{
    AnimationData, BodyData, DofData, FrameData, ModelData, OptionalData, PoseData, Series, SeriesData, TaskData,
};

const TEMPLATE: &str = include_str!("page.html");
const STYLE: &str = include_str!("page.css");
const SCRIPT: &str = include_str!("page.js");

/// The id of the data block in the page.
pub const DATA_ID: &str = "evasolve-data";

/// The data block of a solved task (and of its verification, when there is one), with the
/// efforts of the task's suit ([`crate::assess::feasibility::efforts`]).
pub fn data(task: &Task, sol: &Solution, replay: Option<&Replay>) -> AnimationData {
    let assessment = crate::assess::feasibility::assess_task(task, sol, None);
    let forces: Vec<nalgebra::Vector3<f64>> = assessment.base.iter().map(|w| w.force).collect();
    data_with_base(task, sol, replay, &forces, &assessment.effort, &assessment.verdict)
}

/// [`data`](fn@data) with the base force of every sample given (world axes, N), the muscles' efforts
/// `tau + suit` (samples x nv) and the verdict, as the run already has them from the trajectory's
/// rows and the verdict (judging again would cost as much as the run's own verdict).
pub fn data_with_base(
    task: &Task,
    sol: &Solution,
    replay: Option<&Replay>,
    base_force: &[nalgebra::Vector3<f64>],
    effort: &[f64],
    verdict: &Verdict,
) -> AnimationData {
    let model = &task.model;
    let n = sol.len();
    let nv = sol.nv;
    let g = task.loads.gravity;
    AnimationData {
        format: "evasolve-animation".into(),
        version: 1,
        task: TaskData {
            name: task.name.clone(),
            robot: model.name.clone(),
            end_effector: model.frames[task.frame].name.clone(),
            duration: task.duration,
            rate: task.rate,
            samples: n,
            gravity: [g.x, g.y, g.z],
        },
        view: geometry::view(task),
        model: model_data(task),
        boxes: geometry::payload_boxes(task),
        shapes: geometry::link_shapes(task),
        series: SeriesData {
            time: Series::new(vec![n], sol.time.iter().copied()),
            q: Series::new(vec![n, nv], sol.q.iter().copied()),
            tau: Series::new(vec![n, nv], sol.tau.iter().copied()),
            effort: Series::new(vec![n, nv], effort.iter().copied()),
            ee: Series::points(&sol.ee),
            target: Series::points(&sol.target),
        },
        optional: OptionalData {
            replayed_ee: replay.filter(|r| r.dynamic_ran).map(|r| Series::points(&r.ee)),
            base_force: Some(Series::points(base_force)),
            capacity: Some(capacity_series(&task.capacity, sol)),
            share: Some(share_series(&task.capacity, sol, effort)),
            grasp_payload: task.grasp.as_ref().and_then(|g| grasp_payload(g, sol)),
            verdict: Some(data::VerdictData {
                status: verdict.status.key().into(),
                headline: verdict.headline(),
            }),
            contacts: contact_forces(task, sol),
        },
    }
}

/// The model the page poses the motion with: bodies, frames, degrees of freedom.
fn model_data(task: &Task) -> ModelData {
    let model = &task.model;
    let finite = |x: f64| x.is_finite().then_some(x);
    let bodies = model
        .bodies
        .iter()
        .map(|b| BodyData {
            link: b.link.clone(),
            joint: b.joint.clone(),
            parent: b.parent,
            origin: PoseData::from(&b.origin),
            axis: [b.axis.x, b.axis.y, b.axis.z],
            kind: b.kind.urdf_name().into(),
            dof: b.dof,
            scale: b.scale,
            offset: b.offset,
            com: [b.inertia.com.x, b.inertia.com.y, b.inertia.com.z],
            mass: b.inertia.mass,
        })
        .collect();
    let frames = model
        .frames
        .iter()
        .map(|f| FrameData {
            name: f.name.clone(),
            body: f.body,
            offset: PoseData::from(&f.offset),
        })
        .collect();
    let dofs = model
        .dofs
        .iter()
        .map(|d| DofData {
            name: d.name.clone(),
            kind: d.kind.urdf_name().into(),
            lower: finite(d.lower),
            upper: finite(d.upper),
            effort: d.effort,
        })
        .collect();
    ModelData {
        bodies,
        frames,
        dofs,
        end_effector: task.frame,
    }
}

/// Each joint's effort share (%) at every sample for `optional.share`: `100 - margin` with the
/// verdict's effort margin ([`crate::assess::feasibility::effort_margin_at`]) against the capacity of
/// the side used at that angle ([`crate::human::capacity::Capacity::at`]), so that the page's colour
/// and table say what the verdict judges; NaN for a joint without a capacity.
pub fn share_series(capacity: &crate::human::capacity::Capacity, sol: &Solution, effort: &[f64]) -> Series {
    let nv = sol.nv;
    let shares = (0..sol.len() * nv).map(|i| match capacity.at_rate(i % nv, sol.q[i], sol.qd[i]) {
        Some((lo, hi)) => 100.0 - crate::assess::feasibility::effort_margin_at(effort[i], lo, hi).0,
        None => f64::NAN,
    });
    Series::new_f64(vec![sol.len(), nv], shares)
}

/// The box of a grasp's payload and its pose at every sample of `sol` (the payload's path at
/// the sample's time, as the hands' carried targets use it): the task's `box` along the
/// payload's axes, else the uniform box of its mass and inertia ([`geometry::inertia_box`]).
/// `None` for a payload of no volume.
pub fn grasp_payload(grasp: &crate::grasp::Grasp, sol: &Solution) -> Option<data::GraspPayload> {
    let p = &grasp.payload;
    let (size, axes, source) = match grasp.sides {
        Some(s) => ([s.x, s.y, s.z], nalgebra::Matrix3::identity(), "box"),
        None => {
            let (size, axes) = geometry::inertia_box(p.mass, &p.inertia)?;
            (size, axes, "inertia")
        }
    };
    let poses: Vec<crate::ik::path::Target> = sol.time.iter().map(|&t| p.path.at(t, &p.rot0)).collect();
    let pos = Series::new_f64(
        vec![poses.len(), 3],
        poses.iter().flat_map(|m| [m.pos.x, m.pos.y, m.pos.z]),
    );
    let rot = Series::new_f64(
        vec![poses.len(), 9],
        poses.iter().flat_map(|m| PoseData::rot_of(&m.rot)),
    );
    Some(data::GraspPayload {
        size,
        axes: PoseData::rot_of(&axes),
        source: source.into(),
        pos,
        rot,
    })
}

/// The force the world exerts on the root link (the foot restraint, the mount) at every sample,
/// world axes (N): Kane's pass at the sample's state under the task's loads, summed over the
/// base by [`crate::algorithm::interface_loads::Interfaces`].
pub fn base_forces(task: &Task, sol: &Solution) -> Vec<nalgebra::Vector3<f64>> {
    crate::assess::feasibility::base_reactions(task, sol)
        .iter()
        .map(|w| w.force)
        .collect()
}

/// The per-sample capacities of `capacity` along `sol` (each joint's bounds at its angle) for
/// `optional.capacity`, so that the page colours each joint by its effort against the capacity
/// of the side used: `positive` the upper bound, `negative` minus the lower bound, 0 where the
/// joint has no capacity or none in that direction (the page then shows no share).
pub fn capacity_series(capacity: &crate::human::capacity::Capacity, sol: &Solution) -> data::Capacity {
    let nv = sol.nv;
    // Constant bounds (no angle tables) need one row, not one per sample.
    // Curves depend on the angle and the rate: one row per sample.
    let constant = capacity.joints.iter().flatten().all(|c| {
        matches!(
            (&c.lower, &c.upper),
            (
                crate::human::capacity::Bound::Constant(_),
                crate::human::capacity::Bound::Constant(_)
            )
        )
    });
    let rows = if constant { 1.min(sol.len()) } else { sol.len() };
    let (mut positive, mut negative) = (Vec::with_capacity(rows * nv), Vec::with_capacity(rows * nv));
    for k in 0..rows {
        for d in 0..nv {
            let (lo, hi) = capacity
                .at_rate(d, sol.q[k * nv + d], sol.qd[k * nv + d])
                .unwrap_or((0.0, 0.0));
            positive.push(hi.max(0.0));
            negative.push((-lo).max(0.0));
        }
    }
    data::Capacity {
        positive: Series::new(vec![rows, nv], positive),
        negative: Series::new(vec![rows, nv], negative),
    }
}

/// The page for `data`: the template with the style, the script and the data block put in.
pub fn page(data: &AnimationData) -> String {
    // The series' base64 text dominates the block: room for it up front spares the copies of a
    // growing buffer.
    let mut bytes = Vec::with_capacity(data.series_bytes() + (64 << 10));
    serde_json::to_writer(&mut bytes, data).expect("JSON of plain values");
    let mut json = String::from_utf8(bytes).expect("serde_json writes UTF-8");
    // Inside <script>, "</" could end the element early: every '<' is written as its JSON escape
    // (base64 has none, so the common case copies nothing).
    if json.contains('<') {
        json = json.replace('<', "\\u003c");
    }
    let title = html_escape(&format!("{} — evasolve animation", data.task.name));
    fill(
        TEMPLATE,
        &[
            ("{{TITLE}}", &title),
            ("{{STYLE}}", STYLE),
            ("{{DATA_ID}}", DATA_ID),
            ("{{DATA}}", &json),
            ("{{SCRIPT}}", SCRIPT),
        ],
    )
}

/// `template` with each placeholder replaced once, in one pass over the template, so that text
/// put in (a task name, say) is never searched for the placeholders that follow.
fn fill(template: &str, parts: &[(&str, &str)]) -> String {
    let mut out = String::with_capacity(template.len() + parts.iter().map(|p| p.1.len()).sum::<usize>());
    let mut rest = template;
    for (key, value) in parts {
        let at = rest.find(key).expect("the template holds every placeholder, in order");
        out.push_str(&rest[..at]);
        out.push_str(value);
        rest = &rest[at + key.len()..];
    }
    out.push_str(rest);
    out
}

fn html_escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

/// The JSON text of the data block of `page`, if it has one.
pub fn data_block(page: &str) -> Option<&str> {
    let open = format!("<script type=\"application/json\" id=\"{DATA_ID}\">");
    let start = page.find(&open)? + open.len();
    let len = page[start..].find("</script>")?;
    Some(&page[start..start + len])
}

/// Writes `path` (the page of `task`'s solution) under a temporary name, to be committed with the
/// run's other files ([`crate::util::io::Batch`]).
pub fn prepare(path: &Path, task: &Task, sol: &Solution, replay: Option<&Replay>) -> Result<AtomicFile> {
    crate::util::io::prepare(path, page(&data(task, sol, replay)).as_bytes())
}

/// [`prepare`] with the base force, the efforts of every sample and the verdict given
/// ([`data_with_base`]).
pub fn prepare_with_base(
    path: &Path,
    task: &Task,
    sol: &Solution,
    replay: Option<&Replay>,
    base_force: &[nalgebra::Vector3<f64>],
    effort: &[f64],
    verdict: &Verdict,
) -> Result<AtomicFile> {
    crate::util::io::prepare(
        path,
        page(&data_with_base(task, sol, replay, base_force, effort, verdict)).as_bytes(),
    )
}

/// Each contact's force at every sample (`optional.contacts`), from the solution's contact
/// columns: the first three rows of each contact's wrench.
fn contact_forces(task: &Task, sol: &Solution) -> Vec<data::ContactForce> {
    let m: usize = task.contacts.iter().map(|c| c.kind.rows()).sum();
    let mut row = 0;
    task.contacts
        .iter()
        .map(|c| {
            let force: Vec<nalgebra::Vector3<f64>> = (0..sol.len())
                .map(|k| nalgebra::Vector3::from_column_slice(&sol.contact[k * m + row..k * m + row + 3]))
                .collect();
            row += c.kind.rows();
            data::ContactForce {
                link: c.link.clone(),
                frame: c.frame,
                force: Series::points(&force),
            }
        })
        .collect()
}
