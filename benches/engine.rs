//! Speed of the engines, per call: forward kinematics with a frame Jacobian, J-dot qd, Kane
//! inverse dynamics, the mass matrix and forward dynamics, on the repository's robots, the
//! public robots in `../shared/robots/` (when that folder exists) and generated serial chains of
//! 6 to 96 revolute joints.
//!
//! Every call takes the next of a precomputed set of random states within the joint limits, so
//! no input is constant from one call to the next. Group names are the algorithm, function names
//! the robot: `cargo bench --bench engine -- id/` runs the inverse dynamics on every robot,
//! `cargo bench --bench engine -- ur5` every algorithm on the UR5.
//!
//! | group    | one call                                                              |
//! |----------|-----------------------------------------------------------------------|
//! | `fk_jac` | `positions` + `frame_jacobian`                                       |
//! | `jdot_qd`| `accelerations` with `qdd = 0` + `frame_acceleration`                 |
//! | `id`     | `inverse_dynamics`, gravity (0, 0, -9.81)                             |
//! | `mass`   | `mass_matrix`                                                         |
//! | `fd`     | `forward_dynamics`, gravity (0, 0, -9.81), torques consistent with ID |

use std::fmt::Write;
use std::hint::black_box;
use std::path::{Path, PathBuf};

use criterion::{BenchmarkId, Criterion};
use evasolve::algorithm::forward_dynamics::forward_dynamics;
use evasolve::algorithm::kane::{inverse_dynamics, Loads};
use evasolve::algorithm::kinematics::{self, Data};
use evasolve::algorithm::mass_matrix::mass_matrix;
use evasolve::multibody::model::Model;
use evasolve::multibody::sampling::Rng;
use nalgebra::{Matrix6xX, Vector3};

/// Number of precomputed states each benchmark cycles through.
const STATES: usize = 128;

/// Chain lengths of the generated robots.
const CHAINS: [usize; 5] = [6, 12, 24, 48, 96];

/// One joint-space state, and the torques that give its accelerations under gravity.
struct State {
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    tau: Vec<f64>,
}

/// A robot to time: the model, the frame of the Jacobian benches and the states.
struct Case {
    name: String,
    model: Model,
    frame: usize,
    states: Vec<State>,
}

fn gravity() -> Loads {
    Loads::gravity(Vector3::new(0.0, 0.0, -9.81))
}

impl Case {
    fn new(name: &str, model: Model, frame: &str) -> Case {
        let frame = model
            .frame(frame)
            .unwrap_or_else(|| panic!("{name}: no frame called {frame}"));
        let n = model.nv();
        let mut rng = Rng::new(0x5EED ^ n as u64);
        let mut data = Data::new(&model);
        let loads = gravity();
        let states = (0..STATES)
            .map(|_| {
                let q = rng.joint_values(&model);
                let qd = rng.vec(n, -1.0, 1.0);
                let qdd = rng.vec(n, -1.0, 1.0);
                let mut tau = vec![0.0; n];
                inverse_dynamics(&model, &mut data, &q, &qd, &qdd, &loads, &mut tau);
                State { q, qd, qdd, tau }
            })
            .collect();
        Case {
            name: name.to_string(),
            model,
            frame,
            states,
        }
    }

    fn load(name: &str, path: &Path, frame: &str) -> Case {
        let model = evasolve::parsers::urdf::load(path).unwrap_or_else(|e| panic!("{e}"));
        Case::new(name, model, frame)
    }
}

/// A serial chain of `n` revolute joints: axes turning through z, y and x, link frames rotated
/// by rpy, every link with an offset centre of mass and a full inertia tensor.
fn chain_urdf(n: usize) -> String {
    let mut s = format!("<?xml version=\"1.0\"?>\n<robot name=\"chain{n}\">\n  <link name=\"l0\"/>\n");
    for i in 1..=n {
        let m = 1.0 + 0.1 * (i % 7) as f64;
        let _ = writeln!(
            s,
            "  <link name=\"l{i}\"><inertial><origin xyz=\"0.01 -0.02 0.05\" rpy=\"0.1 0.2 0.3\"/>\
             <mass value=\"{m}\"/><inertia ixx=\"0.012\" ixy=\"0.001\" ixz=\"-0.0005\" iyy=\"0.011\" \
             iyz=\"0.0007\" izz=\"0.009\"/></inertial></link>"
        );
        let axis = ["0 0 1", "0 1 0", "1 0 0"][i % 3];
        let roll = [0.0, 0.3, -0.2][i % 3];
        let _ = writeln!(
            s,
            "  <joint name=\"j{i}\" type=\"revolute\"><parent link=\"l{}\"/><child link=\"l{i}\"/>\
             <origin xyz=\"0.02 0 0.1\" rpy=\"{roll} 0 0\"/><axis xyz=\"{axis}\"/>\
             <limit lower=\"-2.5\" upper=\"2.5\" effort=\"100\" velocity=\"3\"/></joint>",
            i - 1
        );
    }
    s.push_str("</robot>\n");
    s
}

fn cases() -> Vec<Case> {
    let here = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let robots = here.join("robots");
    let mut v = vec![
        Case::load("astronaut_emu", &robots.join("astronaut_emu.urdf"), "hand_com"),
        Case::load("arm7", &robots.join("arm7.urdf"), "tool"),
        Case::load("twin_arm_torso", &robots.join("twin_arm_torso.urdf"), "left_hand"),
    ];
    let shared = here.join("../shared/robots");
    if shared.is_dir() {
        for (name, file, frame) in [
            ("ur5", "ur5/ur5_robot.urdf", "tool0"),
            ("panda_arm", "panda/panda_arm.urdf", "panda_hand_tcp"),
            ("iiwa", "iiwa/lbr_iiwa14.urdf", "lbr_iiwa_link_7"),
            ("dpend", "double_pendulum/double_pendulum_simple.urdf", "link3"),
            ("talos", "talos/talos_reduced.urdf", "gripper_left_base_link"),
        ] {
            let path = shared.join(file);
            if path.exists() {
                v.push(Case::load(name, &path, frame));
            } else {
                println!("skipped {name}: {} does not exist", path.display());
            }
        }
    } else {
        println!(
            "skipped the public robots (ur5, panda_arm, iiwa, dpend, talos): {} does not exist",
            shared.display()
        );
    }
    for n in CHAINS {
        let model =
            evasolve::parsers::urdf::parse(&chain_urdf(n), &format!("chain{n}.urdf")).expect("generated chain parses");
        v.push(Case::new(&format!("chain{n}"), model, &format!("l{n}")));
    }
    v
}

/// The states in turn, one a call.
fn cycle<'a>(states: &'a [State]) -> impl FnMut() -> &'a State + 'a {
    let mut k = 0;
    move || {
        k = (k + 1) % states.len();
        &states[k]
    }
}

fn bench_fk_jac(c: &mut Criterion, cases: &[Case]) {
    let mut g = c.benchmark_group("fk_jac");
    for case in cases {
        let (model, f) = (&case.model, case.frame);
        let mut data = Data::new(model);
        let mut jac = Matrix6xX::zeros(model.nv());
        let mut next = cycle(&case.states);
        g.bench_function(BenchmarkId::from_parameter(&case.name), |b| {
            b.iter(|| {
                let s = next();
                kinematics::positions(model, &mut data, black_box(&s.q));
                kinematics::frame_jacobian(model, &data, black_box(f), &mut jac);
                black_box(jac[(0, 0)])
            })
        });
    }
    g.finish();
}

fn bench_jdot_qd(c: &mut Criterion, cases: &[Case]) {
    let mut g = c.benchmark_group("jdot_qd");
    for case in cases {
        let (model, f) = (&case.model, case.frame);
        let mut data = Data::new(model);
        let zeros = vec![0.0; model.nv()];
        let mut next = cycle(&case.states);
        g.bench_function(BenchmarkId::from_parameter(&case.name), |b| {
            b.iter(|| {
                let s = next();
                kinematics::accelerations(model, &mut data, black_box(&s.q), black_box(&s.qd), black_box(&zeros));
                black_box(kinematics::frame_acceleration(model, &data, black_box(f)))
            })
        });
    }
    g.finish();
}

fn bench_id(c: &mut Criterion, cases: &[Case]) {
    let mut g = c.benchmark_group("id");
    let loads = gravity();
    for case in cases {
        let model = &case.model;
        let mut data = Data::new(model);
        let mut tau = vec![0.0; model.nv()];
        let mut next = cycle(&case.states);
        g.bench_function(BenchmarkId::from_parameter(&case.name), |b| {
            b.iter(|| {
                let s = next();
                inverse_dynamics(
                    model,
                    &mut data,
                    black_box(&s.q),
                    black_box(&s.qd),
                    black_box(&s.qdd),
                    black_box(&loads),
                    &mut tau,
                );
                black_box(tau[0])
            })
        });
    }
    g.finish();
}

fn bench_mass(c: &mut Criterion, cases: &[Case]) {
    let mut g = c.benchmark_group("mass");
    for case in cases {
        let model = &case.model;
        let mut data = Data::new(model);
        let mut next = cycle(&case.states);
        let n = model.nv();
        g.bench_function(BenchmarkId::from_parameter(&case.name), |b| {
            b.iter(|| {
                let s = next();
                mass_matrix(model, &mut data, black_box(&s.q));
                black_box(data.mass[(0, n - 1)])
            })
        });
    }
    g.finish();
}

fn bench_fd(c: &mut Criterion, cases: &[&Case]) {
    let mut g = c.benchmark_group("fd");
    let loads = gravity();
    for case in cases {
        let model = &case.model;
        let mut data = Data::new(model);
        let mut qdd = vec![0.0; model.nv()];
        let mut next = cycle(&case.states);
        g.bench_function(BenchmarkId::from_parameter(&case.name), |b| {
            b.iter(|| {
                let s = next();
                let ok = forward_dynamics(
                    model,
                    &mut data,
                    black_box(&s.q),
                    black_box(&s.qd),
                    black_box(&s.tau),
                    black_box(&loads),
                    &mut qdd,
                );
                black_box((ok.is_ok(), qdd[0]))
            })
        });
    }
    g.finish();
}

fn main() {
    let cases = cases();
    // Forward dynamics needs a positive definite mass matrix: leave out robots without one.
    let fd_cases: Vec<&Case> = cases
        .iter()
        .filter(|case| {
            let n = case.model.nv();
            let mut data = Data::new(&case.model);
            let mut qdd = vec![0.0; n];
            let s = &case.states[0];
            let ok = forward_dynamics(&case.model, &mut data, &s.q, &s.qd, &s.tau, &gravity(), &mut qdd).is_ok();
            if !ok {
                println!("skipped fd/{}: its mass matrix is singular", case.name);
            }
            ok
        })
        .collect();
    let mut c = Criterion::default().configure_from_args();
    bench_fk_jac(&mut c, &cases);
    bench_jdot_qd(&mut c, &cases);
    bench_id(&mut c, &cases);
    bench_mass(&mut c, &cases);
    bench_fd(&mut c, &fd_cases);
    c.final_summary();
}
