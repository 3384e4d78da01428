//! `evasolve dynamics` end to end: the binary's torques against the library's inverse dynamics
//! on an analytic trajectory of robots/arm7.urdf, torques from differentiated q against the exact
//! ones, gravity, the output file, and every kind of bad motion file.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use evasolve::algorithm::kane::{inverse_dynamics, Loads};
use evasolve::algorithm::kinematics::Data;
use evasolve::algorithm::mass_matrix::mass_matrix;
use evasolve::multibody::model::Model;
use nalgebra::Vector3;

const ARM7: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/robots/arm7.urdf");
const JOINTS: [&str; 7] = [
    "shoulder_yaw",
    "shoulder_pitch",
    "elbow",
    "forearm_slide",
    "wrist_roll",
    "wrist_pitch",
    "tool_roll",
];

fn evasolve(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_evasolve"))
        .args(args)
        .output()
        .expect("the evasolve binary runs")
}

fn arm7() -> Model {
    let model = evasolve::parsers::urdf::load(Path::new(ARM7)).expect("arm7 loads");
    let names: Vec<&str> = model.dofs.iter().map(|d| d.name.as_str()).collect();
    assert_eq!(names, JOINTS, "the degrees of freedom of arm7.urdf");
    model
}

/// q_k(t) = a_k sin(w_k t + p_k) + b_k: amplitudes, angular frequencies (rad/s), phases, offsets.
/// The prismatic forearm_slide stays inside its 0 .. 0.25 m.
const A: [f64; 7] = [0.7, 0.5, 0.8, 0.1, 0.9, 0.6, 1.2];
const W: [f64; 7] = [1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 2.2];
const P: [f64; 7] = [0.0, 0.4, 1.1, 0.3, 2.0, 0.7, 1.6];
const B: [f64; 7] = [0.1, 0.3, -0.4, 0.12, 0.0, 0.2, -0.5];

/// Exact (q, qd, qdd) of the analytic trajectory at time t.
fn exact(t: f64) -> ([f64; 7], [f64; 7], [f64; 7]) {
    let (mut q, mut qd, mut qdd) = ([0.0; 7], [0.0; 7], [0.0; 7]);
    for k in 0..7 {
        let phase = W[k] * t + P[k];
        q[k] = A[k] * phase.sin() + B[k];
        qd[k] = A[k] * W[k] * phase.cos();
        qdd[k] = -A[k] * W[k] * W[k] * phase.sin();
    }
    (q, qd, qdd)
}

/// `n` sample times over [0, 2] s: uniform, or with steps jittered by up to +-40 %.
fn times(n: usize, jitter: bool) -> Vec<f64> {
    let mut steps: Vec<f64> = (0..n - 1)
        .map(|i| {
            if jitter {
                1.0 + 0.4 * ((i as f64 * 2.399).sin())
            } else {
                1.0
            }
        })
        .collect();
    let total: f64 = steps.iter().sum();
    steps.iter_mut().for_each(|s| *s *= 2.0 / total);
    let mut t = vec![0.0];
    for s in steps {
        t.push(t.last().unwrap() + s);
    }
    t
}

/// A parsed CSV: header and rows of numbers.
struct Csv {
    header: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Csv {
    fn parse(text: &str) -> Csv {
        let mut lines = text.lines();
        let header = lines.next().expect("a header").split(',').map(str::to_string).collect();
        let rows = lines
            .map(|l| l.split(',').map(|c| c.parse().expect("a number")).collect())
            .collect();
        Csv { header, rows }
    }

    fn col(&self, name: &str) -> usize {
        self.header
            .iter()
            .position(|c| c == name)
            .unwrap_or_else(|| panic!("no column {name}"))
    }
}

/// A motion file: `columns` in this order, `value(column, time)` in each row.
fn write_motion(path: &Path, columns: &[String], t: &[f64], value: impl Fn(&str, f64) -> f64) -> Vec<Vec<f64>> {
    let mut text = columns.join(",") + "\n";
    let mut rows = Vec::new();
    for &ti in t {
        let row: Vec<f64> = columns.iter().map(|c| value(c, ti)).collect();
        text += &row.iter().map(|v| format!("{v}")).collect::<Vec<_>>().join(",");
        text.push('\n');
        rows.push(row);
    }
    std::fs::write(path, text).unwrap();
    rows
}

/// The analytic trajectory's value for a column name.
fn analytic(column: &str, t: f64) -> f64 {
    if column == "time" {
        return t;
    }
    let (kind, joint) = column.split_once('.').unwrap();
    let k = JOINTS.iter().position(|j| *j == joint).unwrap();
    let (q, qd, qdd) = exact(t);
    match kind {
        "q" => q[k],
        "qd" => qd[k],
        "qdd" => qdd[k],
        _ => unreachable!(),
    }
}

/// The columns in a scrambled order: accelerations first, time in the middle, q reversed.
fn scrambled_columns(with_derivatives: bool) -> Vec<String> {
    let mut c: Vec<String> = Vec::new();
    if with_derivatives {
        c.extend(JOINTS.iter().map(|j| format!("qdd.{j}")));
    }
    c.push("time".into());
    c.extend(JOINTS.iter().rev().map(|j| format!("q.{j}")));
    if with_derivatives {
        c.extend(JOINTS.iter().map(|j| format!("qd.{j}")));
    }
    c
}

/// The library's torques on the exact trajectory at `t` under `loads`.
fn library_tau(model: &Model, data: &mut Data, t: f64, loads: &Loads) -> Vec<f64> {
    let (q, qd, qdd) = exact(t);
    let mut tau = vec![0.0; 7];
    inverse_dynamics(model, data, &q, &qd, &qdd, loads, &mut tau);
    tau
}

fn run_ok(args: &[&str]) -> Csv {
    let out = evasolve(args);
    assert!(
        out.status.success(),
        "{args:?}: {:?}\n{}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.stderr.is_empty(), "{}", String::from_utf8_lossy(&out.stderr));
    Csv::parse(&String::from_utf8(out.stdout).unwrap())
}

#[test]
fn torques_equal_the_library_on_a_given_trajectory() {
    let model = arm7();
    let mut data = Data::new(&model);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("motion.csv");
    let columns = scrambled_columns(true);
    let t = times(200, true);
    let written = write_motion(&path, &columns, &t, analytic);
    let out = run_ok(&["dynamics", ARM7, path.to_str().unwrap()]);

    let mut expected_header = columns.clone();
    expected_header.extend(JOINTS.iter().map(|j| format!("tau.{j}")));
    assert_eq!(out.header, expected_header, "input columns in order, then tau per dof");
    assert_eq!(out.rows.len(), t.len());
    let mut biggest = 0.0f64;
    for (i, row) in out.rows.iter().enumerate() {
        // The input values come back bit for bit.
        for (k, v) in written[i].iter().enumerate() {
            assert_eq!(row[k].to_bits(), v.to_bits(), "row {i} column {}", columns[k]);
        }
        let want = library_tau(&model, &mut data, t[i], &Loads::default());
        for (k, j) in JOINTS.iter().enumerate() {
            let got = row[out.col(&format!("tau.{j}"))];
            assert!(
                (got - want[k]).abs() <= 1e-9 * want[k].abs() + 1e-300,
                "row {i} tau.{j}: {got} vs {}",
                want[k]
            );
            biggest = biggest.max(got.abs());
        }
    }
    assert!(biggest > 1.0, "the motion must load the joints: {biggest}");
}

/// Torques from q alone: the binary differentiates q over time with a not-a-knot cubic spline,
/// whose second derivative errs by at most about (3/8) h^2 max|q''''| (h the largest step;
/// Hall and Meyer's bound for cubic spline interpolation). Here q'''' = a w^4 sin(...), so
/// |qdd error_k| <= (3/8) h^2 a_k w_k^4, and in microgravity the torque error is
/// M(q) times the acceleration error (velocity errors are O(h^3), far smaller), giving the
/// per-sample bound |tau error_j| <= sum_k |M_jk| (3/8) h^2 a_k w_k^4. Inside the grid the spline
/// keeps well within it (measured: under 0.3 of it); at the first and last sample the not-a-knot
/// end condition is allowed twice the bound (measured: up to 0.95 of it). With 1000 samples over
/// 2 s (h = 2e-3 s) the worst error is about 1e-5 of the largest torque.
#[test]
fn torques_from_differentiated_q_match_the_exact_ones() {
    let model = arm7();
    let mut data = Data::new(&model);
    let dir = tempfile::tempdir().unwrap();
    for jitter in [false, true] {
        let path = dir.path().join(format!("q_only_{jitter}.csv"));
        let t = times(1000, jitter);
        let h = t.windows(2).map(|w| w[1] - w[0]).fold(0.0, f64::max);
        write_motion(&path, &scrambled_columns(false), &t, analytic);
        let out = run_ok(&["dynamics", ARM7, path.to_str().unwrap()]);
        let (mut worst_ratio, mut worst_error, mut biggest) = (0.0f64, 0.0f64, 0.0f64);
        for (i, row) in out.rows.iter().enumerate() {
            let want = library_tau(&model, &mut data, t[i], &Loads::default());
            let (q, _, _) = exact(t[i]);
            mass_matrix(&model, &mut data, &q);
            for (j, name) in JOINTS.iter().enumerate() {
                let got = row[out.col(&format!("tau.{name}"))];
                let bound: f64 = (0..7)
                    .map(|k| data.mass[(j, k)].abs() * 0.375 * h * h * A[k] * W[k].powi(4))
                    .sum();
                let error = (got - want[j]).abs();
                let margin = if i == 0 || i == t.len() - 1 { 2.0 } else { 1.0 };
                assert!(
                    error <= margin * bound + 1e-12,
                    "jitter {jitter}, row {i}, tau.{name}: {got} vs {} (error {error:e}, bound {bound:e})",
                    want[j]
                );
                worst_ratio = worst_ratio.max(error / bound);
                worst_error = worst_error.max(error);
                biggest = biggest.max(want[j].abs());
            }
        }
        eprintln!(
            "jitter {jitter}: h = {h:.3e} s, worst torque error {worst_error:.3e} = {:.3e} of the largest \
             torque ({biggest:.3}), worst error / bound {worst_ratio:.3}",
            worst_error / biggest
        );
    }
}

/// A static posture in gravity: the torques hold the arm up, and match the library's.
#[test]
fn gravity_flag_gives_the_static_holding_torques() {
    let model = arm7();
    let mut data = Data::new(&model);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("static.csv");
    let q = [0.2, 0.6, -0.9, 0.1, 0.4, 0.5, -0.3];
    let mut columns: Vec<String> = JOINTS.iter().map(|j| format!("q.{j}")).collect();
    columns.extend(JOINTS.iter().map(|j| format!("qd.{j}")));
    columns.extend(JOINTS.iter().map(|j| format!("qdd.{j}")));
    write_motion(&path, &columns, &[0.0], |c, _| {
        c.strip_prefix("q.")
            .map_or(0.0, |j| q[JOINTS.iter().position(|x| *x == j).unwrap()])
    });
    let g = Vector3::new(0.0, 0.0, -9.81);
    let mut want = vec![0.0; 7];
    inverse_dynamics(
        &model,
        &mut data,
        &q,
        &[0.0; 7],
        &[0.0; 7],
        &Loads::gravity(g),
        &mut want,
    );
    assert!(want.iter().any(|t| t.abs() > 1.0), "gravity loads the arm: {want:?}");

    let file = path.to_str().unwrap();
    for args in [
        vec!["dynamics", ARM7, file, "--gravity", "0,0,-9.81"],
        vec!["dynamics", "--gravity=0,0,-9.81", ARM7, file],
    ] {
        let out = run_ok(&args);
        for (k, j) in JOINTS.iter().enumerate() {
            let got = out.rows[0][out.col(&format!("tau.{j}"))];
            assert!(
                (got - want[k]).abs() <= 1e-9 * want[k].abs() + 1e-300,
                "{args:?} tau.{j}: {got} vs {}",
                want[k]
            );
        }
    }
    // The default is microgravity: a motionless arm needs no torque.
    let out = run_ok(&["dynamics", ARM7, file]);
    for j in JOINTS {
        assert_eq!(
            out.rows[0][out.col(&format!("tau.{j}"))],
            0.0,
            "tau.{j} without gravity"
        );
    }
    // A leading minus sign is a value, not an option.
    let out = run_ok(&["dynamics", ARM7, file, "--gravity", "-9.81,0,0"]);
    assert!(out.rows[0].iter().any(|t| *t != 0.0));

    for bad in ["0,-9.81", "0,0,-9.81,0", "0,0,down", "0,0,NaN"] {
        let out = evasolve(&["dynamics", ARM7, file, "--gravity", bad]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "--gravity {bad}: {stderr}");
        assert!(
            stderr.starts_with("error: --gravity: expected three"),
            "{bad}: {stderr}"
        );
        assert_eq!(stderr.lines().count(), 1, "{stderr}");
        assert!(out.stdout.is_empty());
    }
}

#[test]
fn output_file_is_written_and_stdout_stays_empty() {
    let dir = tempfile::tempdir().unwrap();
    let motion = dir.path().join("motion.csv");
    write_motion(&motion, &scrambled_columns(true), &times(20, false), analytic);
    let to_stdout = evasolve(&["dynamics", ARM7, motion.to_str().unwrap()]);
    assert!(to_stdout.status.success());

    let out_path = dir.path().join("results").join("tau.csv");
    let out = evasolve(&[
        "dynamics",
        ARM7,
        motion.to_str().unwrap(),
        "-o",
        out_path.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(out.stdout.is_empty(), "nothing on stdout with -o");
    assert!(out.stderr.is_empty());
    assert_eq!(
        std::fs::read(&out_path).unwrap(),
        to_stdout.stdout,
        "the file holds the same table"
    );
    assert_eq!(
        listing(out_path.parent().unwrap()),
        ["tau.csv"],
        "no temporary file left"
    );
}

fn listing(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

fn bad_input(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/bad_inputs")
        .join(name)
}

/// Every bad motion file: exit 2, one line `error: FILE: line N[, column C]: ...` with the
/// expected words, no panic, and a previous output file left exactly as it was.
#[test]
fn bad_motion_files_are_reported_on_one_line_and_write_nothing() {
    // (file, line, column as printed, words of the message)
    let cases: &[(&str, u32, Option<&str>, &str)] = &[
        ("motion_missing_column.csv", 1, Some("'q.elbow'"), "missing column"),
        (
            "motion_junk_cell.csv",
            4,
            Some("'q.wrist_roll'"),
            "'0.1x' is not a number",
        ),
        ("motion_empty_cell.csv", 3, Some("'q.elbow'"), "empty cell"),
        (
            "motion_short_row.csv",
            3,
            Some("'q.tool_roll'"),
            "short row: expected 8 values",
        ),
        (
            "motion_long_row.csv",
            3,
            Some("9"),
            "long row: expected 8 values (one per header column), found 9",
        ),
        (
            "motion_unsorted_time.csv",
            5,
            Some("'time'"),
            "time 0.02 is before 0.03 on line 4",
        ),
        ("motion_repeated_time.csv", 4, Some("'time'"), "time 0.01 repeats"),
        (
            "motion_nan.csv",
            3,
            Some("'q.shoulder_pitch'"),
            "'NaN' is not a finite number",
        ),
        (
            "motion_inf.csv",
            2,
            Some("'q.forearm_slide'"),
            "'-inf' is not a finite number",
        ),
        (
            "motion_unknown_column.csv",
            1,
            Some("'q.elbw'"),
            "did you mean 'q.elbow'?",
        ),
        ("motion_unknown_prefix.csv", 1, Some("'Time'"), "did you mean 'time'?"),
        ("motion_partial_qd.csv", 1, Some("'qd.wrist_pitch'"), "missing column"),
        ("motion_no_time.csv", 1, Some("'time'"), "needs a time column"),
        ("motion_two_rows.csv", 3, Some("'time'"), "only 2 rows"),
        ("motion_empty.csv", 1, None, "the file is empty"),
        ("motion_header_only.csv", 1, None, "header only"),
        (
            "motion_duplicate_column.csv",
            1,
            Some("'q.elbow'"),
            "duplicate column name (columns 4 and 9)",
        ),
    ];
    let dir = tempfile::tempdir().unwrap();
    let previous = dir.path().join("out.csv");
    let before = b"time,tau.elbow\n0,1.5\n";
    std::fs::write(&previous, before).unwrap();
    for &(name, line, column, words) in cases {
        let path = bad_input(name);
        let file = path.to_str().unwrap();
        for with_output in [false, true] {
            let mut args = vec!["dynamics", ARM7, file];
            if with_output {
                args.extend(["-o", previous.to_str().unwrap()]);
            }
            let out = evasolve(&args);
            let stderr = String::from_utf8_lossy(&out.stderr);
            assert_eq!(out.status.code(), Some(2), "{name}: {stderr}");
            assert!(!stderr.contains("panicked"), "{name}: {stderr}");
            assert_eq!(stderr.lines().count(), 1, "{name}: one line: {stderr}");
            let place = match column {
                Some(c) => format!("error: {file}: line {line}, column {c}"),
                None => format!("error: {file}: line {line}: "),
            };
            assert!(stderr.starts_with(&place), "{name}: expected `{place}`, got {stderr}");
            assert!(stderr.contains(words), "{name}: expected `{words}` in {stderr}");
            assert!(out.stdout.is_empty(), "{name}: nothing on stdout");
            assert_eq!(
                std::fs::read(&previous).unwrap(),
                before,
                "{name}: the previous output is unchanged"
            );
            assert_eq!(listing(dir.path()), ["out.csv"], "{name}: no temporary file left");
        }
    }
}

#[test]
fn a_missing_motion_file_is_an_input_error() {
    let out = evasolve(&["dynamics", ARM7, "no/such/motion.csv"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr.starts_with("error: no/such/motion.csv: cannot read the motion file"),
        "{stderr}"
    );
    assert_eq!(stderr.lines().count(), 1);
}

/// Velocities given, accelerations not: qdd is the spline derivative of the given qd, and is
/// exact for a trajectory whose velocity is quadratic in time.
#[test]
fn accelerations_come_from_given_velocities() {
    let model = arm7();
    let mut data = Data::new(&model);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("q_qd.csv");
    let mut columns: Vec<String> = vec!["time".into()];
    columns.extend(JOINTS.iter().map(|j| format!("q.{j}")));
    columns.extend(JOINTS.iter().map(|j| format!("qd.{j}")));
    // q = c t^3 / 3 + 0.1, qd = c t^2, qdd = 2 c t, with c_k = 0.1 (k + 1).
    let c = |j: &str| 0.1 * (1 + JOINTS.iter().position(|x| *x == j).unwrap()) as f64;
    let t = times(30, true);
    write_motion(&path, &columns, &t, |col, t| match col.split_once('.') {
        None => t,
        Some(("q", j)) => c(j) * t * t * t / 3.0 + 0.1,
        Some((_, j)) => c(j) * t * t,
    });
    let out = run_ok(&["dynamics", ARM7, path.to_str().unwrap()]);
    for (i, &ti) in t.iter().enumerate() {
        let q: Vec<f64> = JOINTS.iter().map(|j| c(j) * ti * ti * ti / 3.0 + 0.1).collect();
        let qd: Vec<f64> = JOINTS.iter().map(|j| c(j) * ti * ti).collect();
        let qdd: Vec<f64> = JOINTS.iter().map(|j| 2.0 * c(j) * ti).collect();
        let mut want = vec![0.0; 7];
        inverse_dynamics(&model, &mut data, &q, &qd, &qdd, &Loads::default(), &mut want);
        for (k, j) in JOINTS.iter().enumerate() {
            let got = out.rows[i][out.col(&format!("tau.{j}"))];
            assert!(
                (got - want[k]).abs() <= 1e-8 * (1.0 + want[k].abs()),
                "row {i} tau.{j}: {got} vs {}",
                want[k]
            );
        }
    }
}
