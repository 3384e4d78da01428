//! The checks behind evasolve's fuzz targets. `tests/it/fuzz_regressions.rs` includes this file as
//! a module, so every saved input is replayed by exactly the code that fuzzed it.
//!
//! Each check takes raw bytes, runs public entry points of evasolve on them and panics only when
//! the library misbehaves: a panic inside evasolve, a model or task that holds a NaN or an
//! infinity, or an `Ok` result with a non-finite number in it. An `Err` is always fine: refusing
//! bad input is what the library should do.
//!
//! Finite numbers can still overflow when they are absurdly large (a mass of 1e300 kg under
//! gravity). So the outputs of an accepted model must be finite only when every number in the
//! model (or motion) is within [`SANE`] in magnitude; beyond it the checks ask for no panic and
//! no NaN-holding model, nothing more.

use std::path::Path;

use evasolve::algorithm::kane::{self, Loads};
use evasolve::algorithm::kinematics::{self, Data};
use evasolve::cli::dynamics::{self as motion, Motion, Trajectory};
use evasolve::multibody::model::Model;
use nalgebra::{Matrix6xX, Vector3};

/// Magnitude below which no product the engines form can overflow (products of a few such
/// numbers over a few thousand bodies stay far below f64::MAX).
pub const SANE: f64 = 1e60;

/// Largest number of output samples a fuzzed task is solved for.
pub const MAX_SAMPLES: usize = 2000;

/// Largest number of Runge-Kutta steps (samples x substeps) a fuzzed task is solved for.
pub const MAX_STEPS: usize = 20_000;

fn finite(xs: impl IntoIterator<Item = f64>) -> bool {
    xs.into_iter().all(f64::is_finite)
}

fn all_finite(what: &str, xs: impl IntoIterator<Item = f64>) {
    let xs: Vec<f64> = xs.into_iter().collect();
    if let Some(k) = xs.iter().position(|x| !x.is_finite()) {
        panic!("{what}: value {k} of {} is {}", xs.len(), xs[k]);
    }
}

fn v3(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// Every number a model holds, for the finiteness and magnitude checks.
fn model_numbers(model: &Model) -> Vec<f64> {
    let mut v = Vec::new();
    let inertia = |i: &evasolve::multibody::model::Inertia, v: &mut Vec<f64>| {
        v.push(i.mass);
        v.extend(v3(&i.com));
        v.extend(i.tensor.iter().copied());
    };
    inertia(&model.base_inertia, &mut v);
    for b in &model.bodies {
        v.extend(b.origin.rot.iter().copied());
        v.extend(v3(&b.origin.pos));
        v.extend(v3(&b.axis));
        v.push(b.scale);
        v.push(b.offset);
        inertia(&b.inertia, &mut v);
    }
    for f in &model.frames {
        v.extend(f.offset.rot.iter().copied());
        v.extend(v3(&f.offset.pos));
    }
    v
}

/// What a parsed model must satisfy whatever the input: a consistent tree, unit axes, finite
/// numbers, non-negative masses.
pub fn check_model(model: &Model) {
    let n = model.bodies.len();
    let nv = model.nv();
    for (i, b) in model.bodies.iter().enumerate() {
        if let Some(p) = b.parent {
            assert!(p < i, "body {i} ('{}'): parent {p} is not before it", b.link);
            assert!(model.supports(p, i), "body {i}: not in its parent's subtree");
        }
        assert!(
            b.subtree_end > i && b.subtree_end <= n,
            "body {i}: subtree end {}",
            b.subtree_end
        );
        assert!(b.dof < nv, "body {i}: dof {} of {nv}", b.dof);
        assert!(
            (b.axis.norm() - 1.0).abs() < 1e-9,
            "body {i} ('{}'): joint axis {:?} is not a unit vector",
            b.joint,
            b.axis
        );
        assert!(b.inertia.mass >= 0.0, "body {i}: mass {}", b.inertia.mass);
    }
    for (d, dof) in model.dofs.iter().enumerate() {
        assert!(dof.body < n, "dof {d} ('{}'): body {}", dof.name, dof.body);
        assert_eq!(model.bodies[dof.body].dof, d, "dof {d}: its body drives another dof");
        assert!(
            dof.lower <= dof.upper,
            "dof {d}: limits {} and {} are not in order",
            dof.lower,
            dof.upper
        );
    }
    for f in &model.frames {
        assert!(f.body.is_none_or(|b| b < n), "frame '{}': body {:?}", f.name, f.body);
    }
    all_finite("model numbers", model_numbers(model));
}

/// True when every number of the model is within [`SANE`].
pub fn model_is_sane(model: &Model) -> bool {
    model_numbers(model).iter().all(|x| x.abs() <= SANE)
}

/// Kinematics and Kane's inverse dynamics of a model at one state: every pose, Jacobian and
/// torque must be finite when the model and the state are within [`SANE`].
pub fn check_engines(model: &Model, q: &[f64], qd: &[f64], qdd: &[f64], gravity: Vector3<f64>) {
    let n = model.nv();
    let mut data = Data::new(model);
    let sane = model_is_sane(model) && finite(q.iter().chain(qd).chain(qdd).copied());
    kinematics::positions(model, &mut data, q);
    let mut jac = Matrix6xX::zeros(n);
    let mut numbers = Vec::new();
    for f in 0..model.frames.len() {
        let p = kinematics::frame_pose(model, &data, f);
        numbers.extend(p.rot.iter().copied());
        numbers.extend(v3(&p.pos));
        kinematics::frame_jacobian(model, &data, f, &mut jac);
        numbers.extend(jac.iter().copied());
    }
    numbers.extend(v3(&kinematics::center_of_mass(model, &data)));
    let mut tau = vec![0.0; n];
    kane::inverse_dynamics(model, &mut data, q, qd, qdd, &Loads::gravity(gravity), &mut tau);
    numbers.extend(tau.iter().copied());
    if sane {
        all_finite("poses, Jacobians and torques", numbers);
    }
}

/// Fuzz target `urdf_parse`: bytes as URDF text. An accepted model must be consistent and
/// finite, and its kinematics and torques finite at rest and at a moving state.
pub fn urdf_parse(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(model) = evasolve::parsers::urdf::parse(text, "fuzz.urdf") else {
        return;
    };
    check_model(&model);
    let n = model.nv();
    let zero = vec![0.0; n];
    check_engines(&model, &zero, &zero, &zero, Vector3::new(0.0, 0.0, -9.81));
    check_engines(
        &model,
        &vec![0.3; n],
        &vec![0.5; n],
        &vec![-0.2; n],
        Vector3::new(0.0, -9.81, 0.0),
    );
}

/// True when the path's own numbers keep its targets clear of overflow: lengths and rates
/// within [`SANE`], times (line durations, spline steps) at least 1 / [`SANE`].
pub fn path_is_sane(path: &evasolve::ik::path::Path, rot0: &nalgebra::Matrix3<f64>) -> bool {
    use evasolve::ik::path::Path;
    let small = |x: f64| x.abs() <= SANE;
    match path {
        Path::Circle {
            start, radius, omega, ..
        } => small(start.amax()) && small(*radius) && small(*omega),
        Path::Line {
            start,
            end,
            duration,
            turn,
            ..
        } => small(start.amax()) && small(end.amax()) && *duration >= 1.0 / SANE && small(turn.amax()),
        Path::Spline { .. } => {
            let knots = path.breaks();
            knots.windows(2).all(|w| w[1] - w[0] >= 1.0 / SANE)
                && knots.iter().all(|&t| small(t) && small(path.at(t, rot0).pos.amax()))
        }
        Path::Carried {
            body,
            body_rot0,
            offset,
        } => small(offset.amax()) && path_is_sane(body, body_rot0),
    }
}

/// Fuzz target `task_parse`: bytes as a task file whose paths resolve against `root` (the
/// repository, so `robot: robots/astronaut_emu.urdf` is found). An accepted task must be
/// finite; a small one (at most [`MAX_SAMPLES`] samples and [`MAX_STEPS`] integration steps)
/// is solved, and a solution must be finite throughout.
pub fn task_parse(data: &[u8], root: &Path) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    // Device and kernel files can block or never end; the library reads whatever it is given.
    if ["/dev", "/proc", "/sys"].iter().any(|d| text.contains(d)) {
        return;
    }
    let Ok(task) = evasolve::task::parse(text, "fuzz.yaml", root, "fuzz") else {
        return;
    };
    check_model(&task.model);
    let n = task.model.nv();
    assert_eq!(task.q0.len(), n, "q0 length");
    assert_eq!(task.weights.len(), n, "weights length");
    assert!(task.frame < task.model.frames.len(), "frame index");
    assert!(task.model.frames[task.frame].body.is_some(), "end-effector on the base");
    assert!(
        !task.rows.is_empty() && task.rows.iter().all(|&r| r < 6),
        "rows {:?}",
        task.rows
    );
    assert!(task.substeps >= 1, "substeps 0");
    assert!(
        task.duration > 0.0 && task.rate > 0.0,
        "duration {} rate {}",
        task.duration,
        task.rate
    );
    assert!(task.weights.iter().all(|&w| w > 0.0), "weights {:?}", task.weights);
    let mut numbers = vec![
        task.duration,
        task.rate,
        task.posture_gain,
        task.limit_gain,
        task.feedback,
        task.max_path_error,
    ];
    numbers.extend(task.replay_window);
    numbers.extend(task.q0.iter().copied());
    numbers.extend(task.weights.iter().copied());
    numbers.extend(v3(&task.loads.gravity));
    for w in &task.loads.external {
        assert!(w.frame < task.model.frames.len(), "load frame");
        numbers.extend(v3(&w.force));
        numbers.extend(v3(&w.moment));
    }
    if let evasolve::task::Method::Damped { max, threshold } = task.method {
        numbers.extend([max, threshold]);
    }
    all_finite("task numbers", numbers);

    // The path, sampled over the run: finite wherever the solver will ask.
    let mut kin = Data::new(&task.model);
    kinematics::positions(&task.model, &mut kin, &task.q0);
    let rot0 = kinematics::frame_pose(&task.model, &kin, task.frame).rot;
    let sane = model_is_sane(&task.model) && task.duration <= SANE && path_is_sane(&task.path, &rot0);
    for k in 0..=16 {
        let t = task.duration * k as f64 / 16.0;
        let g = task.path.at(t, &rot0);
        let mut v: Vec<f64> = [g.pos, g.vel, g.acc, g.omega, g.alpha].iter().flat_map(v3).collect();
        v.extend(g.rot.iter().copied());
        if sane {
            all_finite(&format!("path target at t = {t}"), v);
        }
    }

    let samples = evasolve::solve::sample_count(&task);
    if samples > MAX_SAMPLES || samples.saturating_mul(task.substeps) > MAX_STEPS || n > 64 {
        return;
    }
    let Ok(sol) = evasolve::solve::solve(&task) else {
        return;
    };
    assert_eq!(sol.len(), samples, "sample count");
    let mut out: Vec<f64> = Vec::new();
    out.extend(&sol.time);
    out.extend(&sol.q);
    out.extend(&sol.qd);
    out.extend(&sol.qdd);
    out.extend(&sol.tau);
    out.extend(sol.ee.iter().chain(&sol.target).flat_map(v3));
    out.extend(&sol.position_error);
    out.extend(&sol.orientation_error);
    out.push(sol.sigma_min);
    out.push(sol.max_damping);
    all_finite("solution", out);
}

/// Fuzz target `motion_csv`: bytes as a motion CSV for `model` (robots/arm7.urdf), through the
/// steps of `evasolve dynamics`: parse, differentiate, Kane's inverse dynamics under gravity.
/// Accepted positions, velocities, accelerations and torques must be finite, and a motion within
/// [`SANE`] must not be refused for its torques.
pub fn motion_csv(data: &[u8], model: &Model) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(m) = Motion::parse(text, "fuzz.csv") else {
        return;
    };
    assert!(!m.rows.is_empty(), "a motion without rows was accepted");
    assert_eq!(m.rows.len(), m.lines.len(), "one line per row");
    for row in &m.rows {
        assert_eq!(row.len(), m.columns.len(), "row length");
        all_finite("motion cells", row.iter().copied());
    }
    let Ok(traj) = Trajectory::new(model, &m, "fuzz.csv") else {
        return;
    };
    assert_eq!((traj.nv, traj.len()), (model.nv(), m.rows.len()), "trajectory shape");
    let states: Vec<f64> = traj.q.iter().chain(&traj.qd).chain(&traj.qdd).copied().collect();
    all_finite("q, qd, qdd", states.iter().copied());
    let loads = Loads::gravity(Vector3::new(0.0, 0.0, -9.81));
    let table = match motion::torques(model, &m, &traj, &loads, "fuzz.csv") {
        Ok(table) => table,
        Err(e) => {
            // Only a motion too large for f64 arithmetic may be refused here.
            assert!(
                !states.iter().all(|x| x.abs() <= SANE),
                "a motion within {SANE:e} refused: {e}"
            );
            return;
        }
    };
    assert_eq!(table.len(), m.rows.len(), "table rows");
    all_finite("torques", table.values.iter().copied());
    // The CSV the command writes reads back to the same numbers.
    let back = Motion::parse(&table.to_csv(), "out.csv").expect("the output CSV parses");
    assert_eq!(back.columns, table.columns, "output header");
    let flat: Vec<f64> = back.rows.concat();
    assert!(
        flat.iter()
            .zip(&table.values)
            .all(|(a, b)| a.to_bits() == b.to_bits() || (*a == 0.0 && *b == 0.0)),
        "output numbers do not read back exactly"
    );
}
