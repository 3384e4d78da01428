//! Shared test fixtures: a seeded random-number generator and random robots written as URDF,
//! so that the parser, the lumping and the engines are all exercised on inputs no one tuned.
#![allow(dead_code)]

pub mod alloc;

use std::fmt::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

use evasolve::multibody::model::Model;

/// The library's seeded generator (SplitMix64).
pub use evasolve::multibody::sampling::Rng;

/// What a random robot may contain.
#[derive(Clone, Copy)]
pub struct Shape {
    /// Number of links after the root.
    pub links: usize,
    /// Chain (each link on the previous) or tree (each on a random earlier link).
    pub tree: bool,
    pub prismatic: bool,
    pub fixed: bool,
    pub mimic: bool,
}

/// A random URDF: random origins and axes, offset and rotated inertias, the joint kinds `shape`
/// allows. Every moving link carries mass, so the mass matrix is positive definite.
pub fn random_urdf(seed: u64, shape: Shape) -> String {
    let mut r = Rng::new(seed);
    let mut s = String::from("<?xml version=\"1.0\"?>\n<robot name=\"random\">\n");
    link(&mut s, &mut r, "l0", true);
    let mut moving: Vec<usize> = Vec::new();
    for i in 1..=shape.links {
        let parent = if shape.tree { r.below(i) } else { i - 1 };
        let kind = match r.below(10) {
            0 | 1 if shape.prismatic => "prismatic",
            2 if shape.fixed => "fixed",
            3 => "continuous",
            _ => "revolute",
        };
        let massive = kind != "fixed" || r.below(2) == 0;
        link(&mut s, &mut r, &format!("l{i}"), massive);
        let xyz = r.vec(3, -0.4, 0.4);
        let rpy = r.vec(3, -3.0, 3.0);
        let axis = r.vec(3, -1.0, 1.0);
        let _ = writeln!(
            s,
            "  <joint name=\"j{i}\" type=\"{kind}\">\n    <parent link=\"l{parent}\"/>\n    <child link=\"l{i}\"/>\n    <origin xyz=\"{} {} {}\" rpy=\"{} {} {}\"/>\n    <axis xyz=\"{} {} {}\"/>",
            xyz[0], xyz[1], xyz[2], rpy[0], rpy[1], rpy[2], axis[0], axis[1], axis[2]
        );
        if kind != "fixed" {
            let _ = writeln!(s, "    <limit lower=\"-2\" upper=\"2\" effort=\"100\" velocity=\"3\"/>");
        }
        if kind != "fixed" && shape.mimic && !moving.is_empty() && r.below(6) == 0 {
            let target = moving[r.below(moving.len())];
            let _ = writeln!(
                s,
                "    <mimic joint=\"j{target}\" multiplier=\"{}\" offset=\"{}\"/>",
                r.uniform(-1.5, 1.5),
                r.uniform(-0.3, 0.3)
            );
        } else if kind != "fixed" {
            moving.push(i);
        }
        s.push_str("  </joint>\n");
    }
    s.push_str("</robot>\n");
    s
}

fn link(s: &mut String, r: &mut Rng, name: &str, massive: bool) {
    if !massive {
        let _ = writeln!(s, "  <link name=\"{name}\"/>");
        return;
    }
    let m = r.uniform(0.5, 5.0);
    // Second moments d give principal moments that always obey the triangle inequality.
    let d = r.vec(3, 0.002, 0.05);
    let (a, b, c) = (m * (d[1] + d[2]), m * (d[0] + d[2]), m * (d[0] + d[1]));
    let xyz = r.vec(3, -0.2, 0.2);
    let rpy = r.vec(3, -3.0, 3.0);
    let _ = writeln!(
        s,
        "  <link name=\"{name}\">\n    <inertial>\n      <origin xyz=\"{} {} {}\" rpy=\"{} {} {}\"/>\n      <mass value=\"{m}\"/>\n      <inertia ixx=\"{a}\" ixy=\"0\" ixz=\"0\" iyy=\"{b}\" iyz=\"0\" izz=\"{c}\"/>\n    </inertial>\n  </link>",
        xyz[0], xyz[1], xyz[2], rpy[0], rpy[1], rpy[2]
    );
}

/// A parsed random robot.
pub fn random_model(seed: u64, shape: Shape) -> Model {
    evasolve::parsers::urdf::parse(&random_urdf(seed, shape), &format!("random-{seed}.urdf"))
        .expect("random URDF parses")
}

/// The robots in the repository's `robots/` folder.
pub fn repo_robots() -> Vec<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("robots");
    let mut v: Vec<PathBuf> = std::fs::read_dir(&dir)
        .map(|rd| {
            rd.filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|x| x == "urdf"))
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

/// The public robots in `../shared/robots/`, when that folder exists; says so when it does not.
pub fn shared_robots() -> Vec<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/robots");
    let names = [
        "ur5/ur5_robot.urdf",
        "panda/panda_arm.urdf",
        "iiwa/lbr_iiwa14.urdf",
        "double_pendulum/double_pendulum_simple.urdf",
        "double_pendulum/double_pendulum_continuous.urdf",
        "talos/talos_reduced.urdf",
    ];
    let found: Vec<PathBuf> = names.iter().map(|n| dir.join(n)).filter(|p| p.exists()).collect();
    if found.is_empty() {
        eprintln!("skipped the public robots: {} does not exist", dir.display());
    }
    found
}

/// Random joint values within limits (or +-2 rad where there are none).
pub fn random_q(model: &Model, r: &mut Rng) -> Vec<f64> {
    model
        .dofs
        .iter()
        .map(|d| {
            let (lo, hi) = if d.has_position_limits() {
                (d.lower, d.upper)
            } else {
                (-2.0, 2.0)
            };
            r.uniform(lo, hi)
        })
        .collect()
}

/// The repository root (tests run with it as the working directory of the binary).
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The `evasolve` binary, started in the repository root.
pub fn evasolve() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_evasolve"));
    c.current_dir(root());
    c
}

/// Every path (files and folders, hidden ones included) under `dir`, sorted.
pub fn files_under(dir: &Path) -> Vec<PathBuf> {
    let mut v = Vec::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            v.extend(files_under(&p));
        }
        v.push(p);
    }
    v.sort();
    v
}

/// A bundled task's text with `edit` applied, parsed as if it sat in tasks/.
pub fn bundled(name: &str, edit: impl Fn(String) -> String) -> evasolve::task::Task {
    let dir = root().join("tasks");
    let text = edit(std::fs::read_to_string(dir.join(format!("{name}.yaml"))).unwrap());
    evasolve::task::parse(&text, &format!("{name}.yaml"), &dir, name).unwrap()
}

/// The largest difference between qdd and the central difference of the solved qd, and the
/// largest |qdd|.
pub fn derivative_gap(sol: &evasolve::solve::Solution, rate: f64) -> (f64, f64) {
    let (n, h) = (sol.nv, 1.0 / rate);
    let size = sol.qdd.iter().fold(0.0f64, |a, &b| a.max(b.abs()));
    let mut worst = 0.0f64;
    for k in 1..sol.len() - 1 {
        for j in 0..n {
            let fd = (sol.qd[(k + 1) * n + j] - sol.qd[(k - 1) * n + j]) / (2.0 * h);
            worst = worst.max((fd - sol.qdd[k * n + j]).abs());
        }
    }
    (worst, size)
}

/// Asserts that `qdd` is the central difference `(plus - minus) / 2h` of a velocity field taken
/// `h` either side along the motion, to 1e-6 of the accelerations' size (at least 1e-3).
pub fn assert_central_difference(plus: &[f64], minus: &[f64], h: f64, qdd: &[f64], what: &str) {
    let size = qdd.iter().fold(1e-3f64, |a, &b| a.max(b.abs()));
    for k in 0..qdd.len() {
        let fd = (plus[k] - minus[k]) / (2.0 * h);
        assert!(
            (fd - qdd[k]).abs() <= 1e-6 * size,
            "{what}: joint {k}: qdd {} against {fd} (size {size})",
            qdd[k]
        );
    }
}
