//! Sweeps over keys that cannot change the motion (payload mass and inertia, gravity, loads:
//! the torques only; capacity and suit: the verdict only) solve each motion once and recompute
//! only what the key changes, through the payload's inertial regressor where it applies. Their
//! rows must be those of full solves, to the last bit: `sweep.csv` (every column) of a sweep
//! against the same sweep with reuse off (every variant solved in full), the rows field by
//! field, the regressor's torques against full solves to 1e-12, the torques a reused motion gets
//! from Kane's pass ([`evasolve::solve::retorque`]) bit for bit, and the classification of keys
//! against the tasks that change it.

use std::path::{Path, PathBuf};

use evasolve::sweep::{self, table, Class, Grid, Shard, Study};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The bundled task `name` at `rate` samples per second (in place of `was`), absolute paths,
/// with `extra` appended.
fn task_with(dir: &Path, name: &str, was: &str, rate: &str, extra: &str) -> PathBuf {
    let text = std::fs::read_to_string(root().join("tasks").join(name)).unwrap();
    let robots = root().join("robots").display().to_string();
    assert!(text.contains(was), "{name}");
    let text = text.replace(was, rate).replace("../robots", &robots) + extra;
    let path = dir.join(format!("{}-{}.yaml", name.trim_end_matches(".yaml"), text.len()));
    std::fs::write(&path, text).unwrap();
    path
}

fn task_at(dir: &Path, name: &str, was: &str, rate: &str) -> PathBuf {
    task_with(dir, name, was, rate, "")
}

/// Runs `grid` on two threads with reuse and without (every variant solved in full) and checks
/// that `sweep.csv` is the same text and every row the same, field by field. Returns the rows.
fn rows_equal_full_solves(path: &Path, grid: Grid) -> Vec<sweep::Row> {
    let study = Study::load(path).unwrap();
    let keys = study.keys(&grid).unwrap();
    assert!(
        keys.iter().any(|k| study.class(k) != Class::Motion),
        "a key that keeps the motion"
    );
    let rows = sweep::run(&study, &grid, &keys, Shard::whole(), 2, &|| {}).unwrap();
    let mut full = study.clone();
    full.reuse = false;
    let reference = sweep::run(&full, &grid, &keys, Shard::whole(), 2, &|| {}).unwrap();
    let names: Vec<String> = grid.keys().iter().map(|k| k.to_string()).collect();
    let csv = table::csv(&names, &study.joints(), &rows);
    let want = table::csv(&names, &study.joints(), &reference);
    for (i, (a, b)) in csv.lines().zip(want.lines()).enumerate() {
        assert_eq!(a, b, "sweep.csv line {i}");
    }
    assert_eq!(csv, want);
    for (i, (row, full)) in rows.iter().zip(&reference).enumerate() {
        assert!(row.outcome.is_ok(), "variant {i}: {:?}", row.outcome);
        assert_eq!(row, full, "variant {i} {:?}", row.values);
    }
    rows
}

/// The done-when test: 50 payload masses of the 300 kg circle at the task's own 100 Hz, with the
/// payload's box judged for clearance (its penetrations are in the rows).
#[test]
fn a_fifty_variant_payload_mass_sweep_csv_equals_full_solves() {
    let path = root().join("tasks/spartan_circle_300kg.yaml");
    let grid = Grid::new(vec![sweep::parse_range("payload.mass", "100..1300:50").unwrap()]).unwrap();
    let rows = rows_equal_full_solves(&path, grid);
    assert_eq!(rows.len(), 50);
    let peak = |r: &sweep::Row| r.outcome.as_ref().unwrap().peak_tau.clone();
    assert!(peak(&rows[0]) != peak(&rows[49]), "the mass changes the torques");
}

#[test]
fn a_fifty_variant_payload_and_gravity_sweep_equals_full_solves() {
    let tmp = tempfile::tempdir().unwrap();
    let path = task_at(tmp.path(), "spartan_circle_300kg.yaml", "rate: 100", "rate: 10");
    let grid = Grid::new(vec![
        sweep::parse_range("payload.mass", "100..1300:10").unwrap(),
        sweep::parse_range("gravity.1", "-1.62..0:5").unwrap(),
    ])
    .unwrap();
    assert_eq!(rows_equal_full_solves(&path, grid).len(), 50);
}

/// A mixed grid with the motion key fastest (so that no two neighbours share a motion), the
/// payload's mass, centre and inertia through the regressor under gravity, and a capacity
/// (judgement) key: against full solves.
#[test]
fn a_mixed_grid_reuses_the_motion_along_its_dynamics_axes() {
    let tmp = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(root().join("tasks/spartan_circle_300kg.yaml")).unwrap();
    let crew = "capacity: { wrist: [-17.2, 13.1], elbow: [-48.1, 45.6], shoulder: [-66.4, 71.2], hip: [-140.9, 200.7], knee: [-41.5, 65.1], ankle: [-118.4, 41.1] }\n";
    let payload = "payload:\n  link: payload\n  mass: 300\n  com: [0.05, -0.02, 0.1]\n  inertia: { ixx: 40, iyy: 30, izz: 25, ixy: 1.5, ixz: -0.5, iyz: 0.3 }\n";
    let start = text.find("\npayload:").unwrap() + 1;
    let text = text[..start].to_string() + payload;
    let text = text
        .replace("rate: 100", "rate: 10")
        .replace("gravity: [0, 0, 0]", "gravity: [0, -1.62, 0]")
        .replace("../robots", &root().join("robots").display().to_string());
    let text = text
        .lines()
        .filter(|l| !l.starts_with("capacity:"))
        .collect::<Vec<_>>()
        .join("\n")
        + "\n"
        + crew;
    let path = tmp.path().join("mixed.yaml");
    std::fs::write(&path, text).unwrap();
    let grid = Grid::new(vec![
        sweep::parse_range("payload.mass", "100..1300:4").unwrap(),
        sweep::parse_range("payload.com.2", "0..0.3:2").unwrap(),
        sweep::parse_range("payload.inertia.ixx", "10,50").unwrap(),
        sweep::parse_range("capacity.wrist.1", "2,13.1").unwrap(),
        sweep::parse_range("path.period", "15,20").unwrap(),
    ])
    .unwrap();
    let study = Study::load(&path).unwrap();
    let classes: Vec<Class> = study.keys(&grid).unwrap().iter().map(|k| study.class(k)).collect();
    assert_eq!(
        classes,
        [
            Class::Dynamics,
            Class::Dynamics,
            Class::Dynamics,
            Class::Judgement,
            Class::Motion
        ]
    );
    let rows = rows_equal_full_solves(&path, grid);
    assert_eq!(rows.len(), 64);
    // The capacity axis (stride 2: the period is fastest) changes the wrist's margin only.
    let metrics = |i: usize| rows[i].outcome.as_ref().unwrap();
    for i in (0..64).filter(|i| i % 4 < 2) {
        let (a, b) = (metrics(i), metrics(i + 2));
        assert_eq!(a.peak_tau, b.peak_tau, "variant {i}");
        assert!(
            a.effort_margin_pct[5] != b.effort_margin_pct[5],
            "variant {i}: the wrist's margin"
        );
    }
    // The mass axis changes the torques.
    assert!(metrics(0).peak_tau != metrics(16).peak_tau);
}

#[test]
fn a_grasped_box_under_swept_gravity_equals_full_solves() {
    let tmp = tempfile::tempdir().unwrap();
    let path = task_at(tmp.path(), "two_hand_box.yaml", "rate: 200", "rate: 20");
    let grid = Grid::new(vec![
        sweep::parse_range("gravity.2", "-9.81..0:4").unwrap(),
        sweep::parse_range("grasp.payload.mass", "2,6,12").unwrap(),
    ])
    .unwrap();
    assert_eq!(rows_equal_full_solves(&path, grid).len(), 12);
}

/// The regressor's torques of the payload's body along a solved motion, for other masses,
/// centres and inertias of the payload, against each variant's own solve: within 1e-12 of the
/// largest torque (they are the same numbers in real arithmetic).
#[test]
fn regressor_torques_match_full_solves_to_1e_12() {
    let tmp = tempfile::tempdir().unwrap();
    let base = "payload:\n  link: payload\n  mass: 300\n  com: [0.05, -0.02, 0.1]\n  inertia: { ixx: 40, iyy: 30, izz: 25, ixy: 1.5, ixz: -0.5, iyz: 0.3 }\n";
    let text = std::fs::read_to_string(root().join("tasks/spartan_circle_300kg.yaml")).unwrap();
    let text = text[..text.find("\npayload:").unwrap() + 1].to_string();
    let text = text
        .replace("rate: 100", "rate: 20")
        .replace("gravity: [0, 0, 0]", "gravity: [0.4, -9.81, 0.2]")
        .replace("../robots", &root().join("robots").display().to_string());
    let parse = |payload: &str| evasolve::task::parse(&(text.clone() + payload), "t.yaml", tmp.path(), "t").unwrap();
    let solved = parse(base);
    let sol = evasolve::solve::solve(&solved).unwrap();
    let model = &solved.model;
    let bodies: Vec<usize> = model
        .payloads
        .iter()
        .filter_map(|p| model.frames[p.frame].body)
        .collect();
    assert_eq!(bodies.len(), 1);
    let reg = evasolve::solve::reuse::Regressor::new(&solved, &sol, &bodies);
    for variant in [
        base.replace("mass: 300", "mass: 1201.4"),
        base.replace("mass: 300", "mass: 12")
            .replace("com: [0.05, -0.02, 0.1]", "com: [-0.3, 0.25, 0.4]"),
        base.replace(
            "ixx: 40, iyy: 30, izz: 25, ixy: 1.5",
            "ixx: 400, iyy: 310, izz: 250, ixy: -15",
        ),
    ] {
        let other = parse(&variant);
        let full = evasolve::solve::solve(&other).unwrap();
        assert!(full.q == sol.q, "the motion is the same");
        let change = reg.change(&solved, &other).expect("only the payload's body changes");
        let mut tau = vec![0.0; sol.tau.len()];
        reg.torques(&sol, &change, &mut tau);
        let scale = full.tau.iter().fold(0.0f64, |a, t| a.max(t.abs()));
        let moved = full
            .tau
            .iter()
            .zip(&sol.tau)
            .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
        assert!(
            moved > 1e-3 * scale,
            "{variant}: the payload changes the torques ({moved} of {scale})"
        );
        let worst = tau.iter().zip(&full.tau).fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
        assert!(worst <= 1e-12 * scale, "{variant}: {worst} of {scale}");
    }
    // A change elsewhere than the payload's body is not the regressor's.
    let other = parse(&base.replace("mass: 300", "mass: 301"));
    let mut moved = other.clone();
    moved.loads.gravity.x += 1.0;
    assert!(reg.change(&solved, &moved).is_none());
}

/// `--find` over the payload's mass takes the motion once and gives the boundary full solves
/// give.
#[test]
fn find_over_the_payload_mass_equals_full_solves() {
    let tmp = tempfile::tempdir().unwrap();
    let path = task_with(
        tmp.path(),
        "spartan_payload_envelope.yaml",
        "period: 20, plane",
        "period: 10, plane",
        "",
    );
    let text = std::fs::read_to_string(&path).unwrap().replace("rate: 100", "rate: 20");
    std::fs::write(&path, text).unwrap();
    let study = Study::load(&path).unwrap();
    let key = study.key("payload.mass").unwrap();
    assert_eq!(study.class(&key), Class::Dynamics);
    let dim = evasolve::units::Dim::Mass;
    let found = sweep::find::find(&study, &key, 200.0, 2000.0, 1.0, dim).unwrap();
    let mut full = study.clone();
    full.reuse = false;
    let want = sweep::find::find(&full, &key, 200.0, 2000.0, 1.0, dim).unwrap();
    assert_eq!(found.feasible, want.feasible);
    assert_eq!(found.infeasible, want.infeasible);
    assert_eq!(found.evaluations, want.evaluations);
    let mass = found.feasible.values[0];
    assert!(mass > 500.0 && mass < 1500.0, "{mass}");
}

/// Each key's class against what the task does with it: a free base, the least-effort method
/// and contacts make keys that look like dynamics keys change the motion or the torques.
#[test]
fn keys_are_classified_by_what_the_task_lets_them_change() {
    let tmp = tempfile::tempdir().unwrap();
    let class = |path: &Path, key: &str| {
        let study = Study::load(path).unwrap();
        study.class(&study.key(key).unwrap())
    };
    let inline = "capacity: { wrist: [-17.2, 13.1], elbow: [-48.1, 45.6], shoulder: [-66.4, 71.2], hip: [-140.9, 200.7], knee: [-41.5, 65.1], ankle: [-118.4, 41.1] }\n";
    let fixed = task_at(tmp.path(), "spartan_circle_300kg.yaml", "rate: 100", "rate: 10");
    let text = std::fs::read_to_string(&fixed).unwrap();
    let no_file: String = text
        .lines()
        .filter(|l| !l.starts_with("capacity:"))
        .map(|l| format!("{l}\n"))
        .collect();
    let fixed_inline = tmp.path().join("inline.yaml");
    std::fs::write(&fixed_inline, no_file.clone() + inline).unwrap();
    for (key, want) in [
        ("payload.mass", Class::Dynamics),
        ("payload.box.0", Class::Dynamics),
        ("gravity.1", Class::Dynamics),
        ("capacity.wrist.1", Class::Judgement),
        ("path.period", Class::Motion),
        ("path.radius", Class::Motion),
        ("initial.knee", Class::Motion),
        ("duration", Class::Motion),
        ("rate", Class::Motion),
    ] {
        assert_eq!(class(&fixed_inline, key), want, "{key}");
    }
    // The least-effort method picks the motion by the efforts: every key that changes them
    // changes the motion.
    let least = tmp.path().join("least.yaml");
    std::fs::write(
        &least,
        no_file.replace("method: min-norm", "method: least-effort") + inline,
    )
    .unwrap();
    for key in ["payload.mass", "gravity.1", "capacity.wrist.1"] {
        assert_eq!(class(&least, key), Class::Motion, "least-effort {key}");
    }
    // On a free base the payload's mass changes the momentum.
    let free = task_with(
        tmp.path(),
        "spartan_circle_free.yaml",
        "rate: 100",
        "rate: 10",
        "payload: { link: payload, mass: 300, box: [1.0, 0.8, 0.9] }\n",
    );
    assert_eq!(class(&free, "payload.mass"), Class::Motion);
    // The grasped payload's mass changes the hands' wrenches, its offset their paths.
    let grasp = task_at(tmp.path(), "two_hand_box.yaml", "rate: 200", "rate: 20");
    assert_eq!(class(&grasp, "grasp.payload.mass"), Class::Dynamics);
    assert_eq!(class(&grasp, "grasp.payload.offset.0"), Class::Motion);
    // Reuse off: every key is solved in full.
    let mut study = Study::load(&fixed_inline).unwrap();
    study.reuse = false;
    assert_eq!(study.class(&study.key("payload.mass").unwrap()), Class::Motion);
}

/// The torques and grip wrenches of a reused motion, bit for bit those of the variant's solve.
#[test]
fn retorque_gives_the_torques_of_a_full_solve() {
    let tmp = tempfile::tempdir().unwrap();
    for (name, was, rate, from, to) in [
        (
            "spartan_circle_300kg.yaml",
            "rate: 100",
            "rate: 10",
            "  mass: 300 ",
            "  mass: 1201.4 ",
        ),
        (
            "spartan_circle_300kg.yaml",
            "rate: 100",
            "rate: 10",
            "gravity: [0, 0, 0]",
            "gravity: [0, -3.7, 0]",
        ),
        ("two_hand_box.yaml", "rate: 200", "rate: 20", "mass: 6", "mass: 11.5"),
        (
            "two_hand_box.yaml",
            "rate: 200",
            "rate: 20",
            "gravity: [0, 0, -9.81]",
            "gravity: [0, 0, -1.62]",
        ),
    ] {
        let path = task_at(tmp.path(), name, was, rate);
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.contains(from), "{from}");
        let variant = text.replacen(from, to, 1);
        let parse = |t: &str| evasolve::task::parse(t, name, tmp.path(), "t").unwrap();
        let (base, other) = (parse(&text), parse(&variant));
        let mut reused = evasolve::solve::solve(&base).unwrap();
        let full = evasolve::solve::solve(&other).unwrap();
        assert!(reused.q == full.q, "{name}: the motion is the same");
        assert!(reused.tau != full.tau, "{name}: {to} changes the torques");
        evasolve::solve::retorque(&other, &mut reused);
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&reused.tau), bits(&full.tau), "{name} {to}");
        assert_eq!(reused.grip, full.grip, "{name} {to}");
    }
}
