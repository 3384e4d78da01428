//! Sweeps over keys that cannot change the motion (payload mass and inertia, gravity, loads:
//! the torques only; capacity and suit: the verdict only) solve the motion once per thread and
//! recompute only what the key changes. Their rows must be those of full solves, to the last
//! bit: each row is compared, every field (every `sweep.csv` column), with the row of the same
//! variant evaluated from a fresh scratch (which always solves), and the torques a reused
//! motion gets ([`evasolve::solve::retorque`]) with a separate solve of the variant's task.

use std::path::{Path, PathBuf};

use evasolve::sweep::{self, Grid, Shard, Study};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The bundled task `name` at `rate` samples per second (in place of `was`), absolute paths.
fn task_at(dir: &Path, name: &str, was: &str, rate: &str) -> PathBuf {
    let text = std::fs::read_to_string(root().join("tasks").join(name)).unwrap();
    let robots = root().join("robots").display().to_string();
    assert!(text.contains(was), "{name}");
    let text = text.replace(was, rate).replace("../robots", &robots);
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// Runs `grid` on two threads and checks every row against a full solve of its variant.
fn rows_equal_full_solves(path: &Path, grid: Grid) -> usize {
    let study = Study::load(path).unwrap();
    let keys = study.keys(&grid).unwrap();
    assert!(keys.iter().all(|k| !k.changes_motion()), "keys that keep the motion");
    let rows = sweep::run(&study, &grid, &keys, Shard::whole(), 2, &|| {}).unwrap();
    for (i, row) in rows.iter().enumerate() {
        let full = study.evaluate(&mut study.scratch(), &keys, i, &grid.point(i));
        assert!(row.outcome.is_ok(), "variant {i}: {:?}", row.outcome);
        assert_eq!(*row, full, "variant {i} {:?}", row.values);
    }
    rows.len()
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
    assert_eq!(rows_equal_full_solves(&path, grid), 50);
}

#[test]
fn a_grasped_box_under_swept_gravity_equals_full_solves() {
    let tmp = tempfile::tempdir().unwrap();
    let path = task_at(tmp.path(), "two_hand_box.yaml", "rate: 200", "rate: 20");
    let grid = Grid::new(vec![sweep::parse_range("gravity.2", "-9.81..0:4").unwrap()]).unwrap();
    assert_eq!(rows_equal_full_solves(&path, grid), 4);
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
