//! `base: {attached: <link>}` (a hand on a handrail, no foot restraint) against an independent
//! route: the same serial chain written twice, rooted at one end (A) and at the other (B). With
//! A attached at its tip, its joint torques must be B's fixed-base inverse dynamics (Kane's
//! method on B, at A's solved motion with each joint's sign turned round) and the weld's wrench
//! B's root reaction (the interface pass on B), both to 1e-9 relative; A's constrained replay
//! moves as B's tree forward dynamics says; attached at A's own root it is `base: fixed`; and
//! bad input is refused with the file, line and key.

use std::path::PathBuf;

use evasolve::algorithm::interface_loads::Interfaces;
use evasolve::algorithm::kane::{self, Loads, Wrench};
use evasolve::algorithm::kinematics::{self, Data};
use evasolve::multibody::model::Model;
use nalgebra::{Matrix3, Vector3};

/// Joint origins `p_k` (in link k-1's axes, no rotation), axes `a_k`, and the links' masses,
/// centres of mass (in their own frames) and inertia tensors `[ixx, iyy, izz, ixy, ixz, iyz]`.
const P: [[f64; 3]; 3] = [[0.1, 0.05, 0.4], [0.05, -0.35, 0.1], [0.3, 0.1, -0.05]];
const AXIS: [[f64; 3]; 3] = [[0.0, 0.0, 1.0], [0.6, 0.8, 0.0], [1.0, 0.0, 0.0]];
const MASS: [f64; 4] = [3.0, 2.0, 1.5, 0.8];
const COM: [[f64; 3]; 4] = [
    [0.02, 0.03, 0.15],
    [0.03, -0.15, 0.05],
    [0.12, 0.04, -0.02],
    [0.05, 0.0, 0.01],
];
const INERTIA: [[f64; 6]; 4] = [
    [0.05, 0.06, 0.03, 0.004, -0.002, 0.001],
    [0.03, 0.01, 0.035, -0.003, 0.001, 0.002],
    [0.008, 0.02, 0.022, 0.001, 0.0005, -0.001],
    [0.002, 0.003, 0.0025, 0.0, 0.0001, 0.0],
];

fn link(name: &str, k: usize, shift: [f64; 3]) -> String {
    let c = COM[k];
    let i = INERTIA[k];
    format!(
        "  <link name=\"{name}\"><inertial><origin xyz=\"{} {} {}\"/><mass value=\"{}\"/>\
         <inertia ixx=\"{}\" iyy=\"{}\" izz=\"{}\" ixy=\"{}\" ixz=\"{}\" iyz=\"{}\"/></inertial></link>\n",
        c[0] - shift[0],
        c[1] - shift[1],
        c[2] - shift[2],
        MASS[k],
        i[0],
        i[1],
        i[2],
        i[3],
        i[4],
        i[5]
    )
}

fn joint(name: &str, parent: &str, child: &str, origin: [f64; 3], axis: [f64; 3]) -> String {
    format!(
        "  <joint name=\"{name}\" type=\"revolute\"><parent link=\"{parent}\"/><child link=\"{child}\"/>\
         <origin xyz=\"{} {} {}\"/><axis xyz=\"{} {} {}\"/><limit lower=\"-3\" upper=\"3\" effort=\"100\" velocity=\"10\"/></joint>\n",
        origin[0], origin[1], origin[2], axis[0], axis[1], axis[2]
    )
}

fn neg(p: [f64; 3]) -> [f64; 3] {
    [-p[0], -p[1], -p[2]]
}

/// A: l0 (root) -j1- l1 -j2- l2 -j3- l3 (the tip), and `l3tip` fixed to l3.
fn urdf_a() -> String {
    let mut s = String::from("<robot name=\"chain_a\">\n");
    for k in 0..4 {
        s += &link(&format!("l{k}"), k, [0.0; 3]);
    }
    for k in 0..3 {
        s += &joint(
            &format!("j{}", k + 1),
            &format!("l{k}"),
            &format!("l{}", k + 1),
            P[k],
            AXIS[k],
        );
    }
    // A point off j3's axis, for a fixed-base task whose hand is l3.
    s += "  <link name=\"l3tip\"/>\n  <joint name=\"l3tip\" type=\"fixed\"><parent link=\"l3\"/><child link=\"l3tip\"/><origin xyz=\"0.1 0.05 0.02\"/></joint>\n";
    s + "</robot>\n"
}

/// B: the same chain rooted at l3. Link k's frame (k < 3) sits at the joint to its A child,
/// `L_k' = L_k Trans(p_(k+1))`, so each joint keeps its axis with origin `-p_(k+2)` and turns by
/// `-q`: its torque is `-tau`. `l0tip` (fixed) is A's l0 origin, for the load.
fn urdf_b() -> String {
    let mut s = String::from("<robot name=\"chain_b\">\n");
    s += &link("l3", 3, [0.0; 3]);
    for k in (0..3).rev() {
        s += &link(&format!("l{k}"), k, P[k]);
    }
    s += "  <link name=\"l0tip\"/>\n";
    s += &joint("j3", "l3", "l2", [0.0; 3], AXIS[2]);
    s += &joint("j2", "l2", "l1", neg(P[2]), AXIS[1]);
    s += &joint("j1", "l1", "l0", neg(P[1]), AXIS[0]);
    s += &format!(
        "  <joint name=\"tip\" type=\"fixed\"><parent link=\"l0\"/><child link=\"l0tip\"/><origin xyz=\"{} {} {}\"/></joint>\n",
        -P[0][0], -P[0][1], -P[0][2]
    );
    s + "</robot>\n"
}

const FORCE: [f64; 3] = [4.0, -3.0, 2.0];
const MOMENT: [f64; 3] = [0.5, 0.2, -0.3];

fn task_a(edit: impl Fn(String) -> String) -> String {
    edit(format!(
        "robot: chain_a.urdf\n\
         base: {{attached: l3}}\n\
         end_effector: l0\n\
         gravity: [1.0, -2.0, -9.81]\n\
         loads:\n  - {{link: l0, force: [{}, {}, {}], moment: [{}, {}, {}]}}\n\
         duration: 1 s\n\
         rate: 100\n\
         initial: {{j1: 0.3, j2: -0.7, j3: 0.5}}\n\
         path: {{kind: line, by: [0.05, -0.03, 0.04]}}\n\
         task_space: [x, y, z]\n",
        FORCE[0], FORCE[1], FORCE[2], MOMENT[0], MOMENT[1], MOMENT[2]
    ))
}

/// A folder of its own for each call, holding the chain's URDF: the tests run in parallel, and
/// one writing the file while another parses it made the parse fail now and then.
fn scratch() -> PathBuf {
    static CALLS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let call = CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let dir = std::env::temp_dir().join(format!("evasolve-handrail-{}-{call}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("chain_a.urdf"), urdf_a()).unwrap();
    dir
}

fn vec3(a: [f64; 3]) -> Vector3<f64> {
    Vector3::new(a[0], a[1], a[2])
}

#[test]
fn a_chain_held_at_its_tip_has_the_torques_of_the_chain_rooted_there() {
    let dir = scratch();
    let task = evasolve::task::parse(&task_a(|s| s), "held.yaml", &dir, "held").unwrap();
    let sol = evasolve::solve::solve(&task).unwrap();
    let a = &task.model;
    assert!(a.is_free());
    assert_eq!(task.contacts.len(), 1);
    assert_eq!(task.contacts[0].link, "l3");
    assert_eq!(sol.contact.len(), 6 * sol.len());
    let b: Model = evasolve::parsers::urdf::parse(&urdf_b(), "chain_b.urdf").unwrap();
    assert!(!b.is_free());
    let (na, nb) = (a.nv(), b.nv());
    let dof_a = |name: &str| a.dofs.iter().position(|d| d.name == name).unwrap();
    let dof_b = |name: &str| b.dofs.iter().position(|d| d.name == name).unwrap();
    let names = ["j1", "j2", "j3"];
    let l3 = a.frame("l3").unwrap();
    let tip = b.frame("l0tip").unwrap();
    let interfaces = Interfaces::new(&b, &[]).unwrap();
    let (mut da, mut db) = (Data::new(a), Data::new(&b));
    let (mut qb, mut qdb, mut qddb, mut taub) = (vec![0.0; nb], vec![0.0; nb], vec![0.0; nb], vec![0.0; nb]);
    let (mut worst_tau, mut peak_tau, mut worst_w, mut peak_w) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let mut held_drift = 0.0f64;
    let pose0 = {
        kinematics::positions(a, &mut da, &task.q0);
        kinematics::frame_pose(a, &da, l3)
    };
    for k in 0..sol.len() {
        let rows = k * na..(k + 1) * na;
        kinematics::positions(a, &mut da, &sol.q[rows.clone()]);
        // B's world is A's held link where it is at this sample.
        let held = kinematics::frame_pose(a, &da, l3);
        held_drift = held_drift.max((held.pos - pose0.pos).norm());
        let r: Matrix3<f64> = held.rot;
        for name in names {
            let (i, j) = (dof_a(name), dof_b(name));
            qb[j] = -sol.q[k * na + i];
            qdb[j] = -sol.qd[k * na + i];
            qddb[j] = -sol.qdd[k * na + i];
        }
        let loads = Loads {
            gravity: r.transpose() * task.loads.gravity,
            external: vec![Wrench {
                frame: tip,
                force: r.transpose() * vec3(FORCE),
                moment: r.transpose() * vec3(MOMENT),
            }],
        };
        kane::inverse_dynamics(&b, &mut db, &qb, &qdb, &qddb, &loads, &mut taub);
        let reaction = interfaces.compute(&b, &db, &loads, &mut []);
        for name in names {
            let (ta, tb) = (sol.tau[k * na + dof_a(name)], taub[dof_b(name)]);
            worst_tau = worst_tau.max((ta + tb).abs());
            peak_tau = peak_tau.max(ta.abs());
        }
        // The base coordinates are unactuated: the weld holds the body.
        assert!(sol.tau[rows][..6].iter().all(|t| *t == 0.0));
        let c = &sol.contact[6 * k..6 * (k + 1)];
        let (f, m) = (r * reaction.force, r * reaction.moment);
        worst_w = worst_w
            .max((vec3([c[0], c[1], c[2]]) - f).norm())
            .max((vec3([c[3], c[4], c[5]]) - m).norm());
        peak_w = peak_w.max(f.norm()).max(m.norm());
    }
    eprintln!(
        "figures: torque {:.2e} of {peak_tau:.3} N m, wrench {:.2e} of {peak_w:.3}, held drift {held_drift:.1e} m",
        worst_tau / peak_tau,
        worst_w / peak_w
    );
    assert!(held_drift < 1e-9, "the held link moved {held_drift:e} m");
    assert!(
        peak_tau > 1.0 && peak_w > 50.0,
        "a load worth comparing: {peak_tau} N m, {peak_w}"
    );
    assert!(
        worst_tau <= 1e-9 * peak_tau,
        "joint torques differ from the re-rooted chain's by {worst_tau:e} (peak {peak_tau})"
    );
    assert!(
        worst_w <= 1e-9 * peak_w,
        "the weld's wrench differs from the re-rooted root reaction by {worst_w:e} (peak {peak_w})"
    );
    // Statics at t = 0 (at rest, a minimum-jerk line starts with zero acceleration): the
    // weld's force balances the weight and the load, m g + F + f = 0.
    let total: f64 = MASS.iter().sum();
    let f0 = vec3([sol.contact[0], sol.contact[1], sol.contact[2]]);
    assert!((f0 + task.loads.gravity * total + vec3(FORCE)).norm() < 1e-9 * f0.norm());
}

fn refused(edit: impl Fn(String) -> String) -> String {
    let dir = scratch();
    match evasolve::task::parse(&task_a(edit), "held.yaml", &dir, "held") {
        Ok(_) => panic!("accepted"),
        Err(e) => {
            assert_eq!(e.exit_code(), 2, "{e}");
            e.to_string()
        }
    }
}

#[test]
fn bad_attached_bases_are_refused_with_file_line_and_key() {
    let e = refused(|s| s.replace("{attached: l3}", "{attached: l33}"));
    assert!(
        e.contains("held.yaml") && e.contains("line 2") && e.contains("key 'attached'"),
        "{e}"
    );
    assert!(e.contains("l33") && e.contains("'l3'"), "{e}");
    let e = refused(|s| {
        s.replace(
            "base: {attached: l3}",
            "base: {attached: l3}\ncontacts: [{link: l3, kind: point}]",
        )
    });
    assert!(
        e.contains("key 'attached'") && e.contains("contradictory") && e.contains("l3"),
        "{e}"
    );
    let e = refused(|s| s.replace("{attached: l3}", "{attached: l3, kind: weld}"));
    assert!(e.contains("key 'kind'") && e.contains("does not belong to base"), "{e}");
    let e = refused(|s| s.replace("{attached: l3}", "{attached: [l3]}"));
    assert!(e.contains("key 'attached'") && e.contains("name of a link"), "{e}");
    // The held link cannot also follow a path.
    let e = refused(|s| s.replace("end_effector: l0", "end_effector: l3"));
    assert!(
        e.contains("line 2, key 'attached'") && e.contains("contradictory") && e.contains("end-effector"),
        "{e}"
    );
}

/// The constrained replay of A (forward dynamics with the held link as six constraint rows,
/// [`evasolve::verify::contact_replay`]) against B's tree forward dynamics: at every replayed
/// sample, B's accelerations at the mapped state under the mapped torques are A's, sign turned.
#[test]
fn the_constrained_replay_of_a_held_chain_moves_as_the_chain_rooted_there() {
    let dir = scratch();
    let task = evasolve::task::parse(&task_a(|s| s), "held.yaml", &dir, "held").unwrap();
    let sol = evasolve::solve::solve(&task).unwrap();
    let a = &task.model;
    let b: Model = evasolve::parsers::urdf::parse(&urdf_b(), "chain_b.urdf").unwrap();
    let mut da = Data::new(a);
    let r = evasolve::verify::contact_replay::replay(&task, &sol, 10, &mut da).unwrap();
    let (na, nb) = (a.nv(), b.nv());
    let dof_a = |name: &str| a.dofs.iter().position(|d| d.name == name).unwrap();
    let dof_b = |name: &str| b.dofs.iter().position(|d| d.name == name).unwrap();
    let (l3, tip) = (a.frame("l3").unwrap(), b.frame("l0tip").unwrap());
    let mut db = Data::new(&b);
    let (mut qb, mut qdb, mut taub, mut qddb) = (vec![0.0; nb], vec![0.0; nb], vec![0.0; nb], vec![0.0; nb]);
    let (mut worst, mut peak) = (0.0f64, 0.0f64);
    for k in 0..sol.len() {
        let rows = k * na..(k + 1) * na;
        kinematics::positions(a, &mut da, &r.replay.q[rows.clone()]);
        let rot = kinematics::frame_pose(a, &da, l3).rot;
        for name in ["j1", "j2", "j3"] {
            let (i, j) = (dof_a(name), dof_b(name));
            qb[j] = -r.replay.q[k * na + i];
            qdb[j] = -r.replay.qd[k * na + i];
            taub[j] = -sol.tau[k * na + i];
        }
        let loads = Loads {
            gravity: rot.transpose() * task.loads.gravity,
            external: vec![Wrench {
                frame: tip,
                force: rot.transpose() * vec3(FORCE),
                moment: rot.transpose() * vec3(MOMENT),
            }],
        };
        evasolve::algorithm::forward_dynamics::forward_dynamics(&b, &mut db, &qb, &qdb, &taub, &loads, &mut qddb)
            .unwrap();
        for name in ["j1", "j2", "j3"] {
            let qdd_a = r.replay.qdd[k * na + dof_a(name)];
            worst = worst.max((qdd_a + qddb[dof_b(name)]).abs());
            peak = peak.max(qdd_a.abs());
        }
    }
    eprintln!(
        "figures: replayed accelerations {:.2e} of their peak {peak:.3} rad/s^2 from the re-rooted chain's; held link within {:.1e} m",
        worst / peak,
        r.loop_position_error
    );
    assert!(peak > 0.1, "a motion worth comparing: {peak}");
    assert!(worst <= 1e-7 * peak, "accelerations differ by {worst:e} (peak {peak})");
    assert!(r.loop_position_error < 1e-9 && r.lambda_error < 1e-6, "{r:?}");
}

/// Attached at the robot file's own root, the body is held as `base: fixed` holds it: the same
/// motion, the same joint torques, and the weld's wrench the fixed base's reaction (moment about
/// the root origin, which sits at the world origin at t = 0).
#[test]
fn attached_at_the_root_is_the_fixed_base() {
    let dir = scratch();
    let text = |base: &str| {
        task_a(|s| {
            s.replace("base: {attached: l3}", base)
                .replace("end_effector: l0", "end_effector: l3tip")
                .replace("by: [0.05, -0.03, 0.04]", "by: [0.03, 0.01, -0.02]")
                .replace("j3: 0.5}", "j3: -1.2}")
                .replace("j1: 0.3, j2: -0.7", "j1: -0.5, j2: 1.0")
        })
    };
    let held = evasolve::task::parse(&text("base: {attached: l0}"), "held.yaml", &dir, "held").unwrap();
    let fixed = evasolve::task::parse(&text("base: fixed"), "fixed.yaml", &dir, "fixed").unwrap();
    let (sh, sf) = (
        evasolve::solve::solve(&held).unwrap(),
        evasolve::solve::solve(&fixed).unwrap(),
    );
    let reactions = evasolve::assess::feasibility::base_reactions(&fixed, &sf);
    let (nh, nf) = (held.model.nv(), fixed.model.nv());
    assert_eq!(nh, nf + 6);
    let (mut dq, mut dtau, mut dw, mut peak_tau, mut peak_w) = (0.0f64, 0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for (k, w) in reactions.iter().enumerate() {
        for j in 0..nf {
            dq = dq.max((sh.q[k * nh + 6 + j] - sf.q[k * nf + j]).abs());
            dtau = dtau.max((sh.tau[k * nh + 6 + j] - sf.tau[k * nf + j]).abs());
            peak_tau = peak_tau.max(sf.tau[k * nf + j].abs());
        }
        let c = &sh.contact[6 * k..6 * (k + 1)];
        dw = dw
            .max((vec3([c[0], c[1], c[2]]) - w.force).norm())
            .max((vec3([c[3], c[4], c[5]]) - w.moment).norm());
        peak_w = peak_w.max(w.force.norm()).max(w.moment.norm());
    }
    eprintln!(
        "figures: attached at the root against base: fixed: joints {dq:.1e} rad, torques {:.1e}, wrench {:.1e} (relative)",
        dtau / peak_tau,
        dw / peak_w
    );
    assert!(dq < 1e-9, "joints differ by {dq:e}");
    assert!(dtau <= 1e-8 * peak_tau, "torques differ by {dtau:e} of {peak_tau}");
    assert!(
        dw <= 1e-8 * peak_w,
        "the weld's wrench differs from the base reaction by {dw:e} of {peak_w}"
    );
}

/// A sweep of the bundled handrail task (its `payload` on the free base that `attached` makes)
/// gives, for the task's own payload, the peak torques of `evasolve solve`'s trajectory.csv to
/// the last bit: a variant's payload, laid on the already-free model, keeps the six base
/// coordinates the base's (before, relumping dropped them and the sweep solved another body).
#[test]
fn a_sweep_of_the_handrail_task_has_the_solves_torques() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let dir = tempfile::tempdir().unwrap();
    let bin = env!("CARGO_BIN_EXE_evasolve");
    let task = root.join("tasks/handrail_tool_move.yaml");
    let run = |args: &[&str]| {
        let out = std::process::Command::new(bin).args(args).output().unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    };
    let (solved, swept) = (dir.path().join("solve"), dir.path().join("sweep"));
    run(&[
        "solve",
        task.to_str().unwrap(),
        "-o",
        solved.to_str().unwrap(),
        "--no-animation",
    ]);
    run(&[
        "sweep",
        task.to_str().unwrap(),
        "--vary",
        "payload.mass=20,30",
        "-o",
        swept.to_str().unwrap(),
    ]);
    let table = |p: PathBuf| {
        let text = std::fs::read_to_string(p).unwrap();
        let mut lines = text.lines();
        let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
        let rows: Vec<Vec<String>> = lines.map(|l| l.split(',').map(String::from).collect()).collect();
        (header, rows)
    };
    let (th, trows) = table(solved.join("trajectory.csv"));
    let (sh, srows) = table(swept.join("sweep.csv"));
    let row = &srows[0];
    assert_eq!(
        row[sh.iter().position(|c| c == "payload.mass").unwrap()]
            .parse::<f64>()
            .unwrap(),
        20.0
    );
    let mut compared = 0;
    for (c, name) in th.iter().enumerate() {
        let Some(joint) = name.strip_prefix("tau.") else {
            continue;
        };
        let peak = trows
            .iter()
            .map(|r| r[c].parse::<f64>().unwrap().abs())
            .fold(0.0, f64::max);
        let at = sh.iter().position(|h| *h == format!("peak_tau.{joint}")).unwrap();
        assert_eq!(row[at].parse::<f64>().unwrap(), peak, "{joint}");
        compared += 1;
    }
    assert!(compared >= 20, "{compared} joints compared");
    // The base's coordinates are not joints to judge.
    let unjudged = &row[sh.iter().position(|c| c == "unjudged").unwrap()];
    assert!(!unjudged.contains("root."), "{unjudged}");
}
