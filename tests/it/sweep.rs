//! Sweeps: the rows against separate solves of the same variants (each built from task text with
//! the key edited, as a user would), the files against the number of threads and against shards
//! merged, the `--find` boundary against independent solves either side, and every bad input
//! the command refuses.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use evasolve::sweep::{self, table, Grid, Shard, Study};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The bundled task `name` at 20 samples per second with absolute robot paths, written into
/// `dir` as `file` (its text checked to hold `expect`).
fn at_20_hz(dir: &Path, name: &str, file: &str, expect: &str) -> (PathBuf, String) {
    let text = std::fs::read_to_string(root().join("tasks").join(name)).unwrap();
    let robots = root().join("robots").display().to_string();
    let text = text.replace("rate: 100", "rate: 20").replace("../robots", &robots);
    // These sweeps study strength: the Spartan box centred on the hand passes through the body
    // (tests/it/clearance.rs), so clearance is off.
    let text = format!("{}clearance: off\n", text.replace("\nclearance: off", "\n#"));
    assert!(text.contains("rate: 20") && text.contains(expect), "{name}");
    let path = dir.join(file);
    std::fs::write(&path, &text).unwrap();
    (path, text)
}

/// The envelope task (the paper's circle from inside every joint range, against the crew's
/// strength) at 20 samples per second, with absolute paths, written into `dir`.
fn envelope_task(dir: &Path) -> (PathBuf, String) {
    at_20_hz(dir, "spartan_circle_envelope.yaml", "envelope.yaml", "period: 20")
}

fn evasolve(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_evasolve"))
        .args(args)
        .output()
        .unwrap()
}

fn run_ok(args: &[&str]) -> String {
    let out = evasolve(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{args:?} failed: {err}");
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Runs a command that must refuse its input: exit 2 and one line on stderr, which is returned.
fn run_bad(args: &[&str]) -> String {
    let out = evasolve(args);
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    let lines: Vec<&str> = err.lines().filter(|l| !l.starts_with("warning:")).collect();
    assert_eq!(lines.len(), 1, "{args:?}: not one line: {err}");
    assert!(lines[0].starts_with("error: "), "{err}");
    lines[0].to_string()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A variant solved the ordinary way: the task text with `edits` made, parsed, solved, judged.
fn solve_text(text: &str, dir: &Path, edits: &[(&str, String)]) -> (evasolve::Task, evasolve::Solution) {
    let mut text = text.to_string();
    for (from, to) in edits {
        assert!(text.contains(from), "{from}");
        text = text.replacen(from, to, 1);
    }
    let task = evasolve::task::parse(&text, "envelope.yaml", dir, "envelope").unwrap();
    let sol = evasolve::solve::solve(&task).unwrap();
    (task, sol)
}

#[test]
fn rows_equal_separate_solves_of_the_same_variants() {
    let tmp = tempfile::tempdir().unwrap();
    let (path, text) = envelope_task(tmp.path());
    let study = Study::load(&path).unwrap();
    let grid = Grid::new(vec![
        sweep::parse_range("path.period", "9,14,20").unwrap(),
        sweep::parse_range("initial.knee", "40 deg..50 deg:2").unwrap(),
    ])
    .unwrap();
    let keys = study.keys(&grid).unwrap();
    let rows = sweep::run(&study, &grid, &keys, Shard::whole(), 2, &|| {}).unwrap();
    assert_eq!(rows.len(), 6);
    let mut feasible = 0;
    for (i, row) in rows.iter().enumerate() {
        assert_eq!(row.variant, i);
        let (period, knee) = (row.values[0], row.values[1]);
        let (task, sol) = solve_text(
            &text,
            tmp.path(),
            &[
                ("period: 20", format!("period: {period}")),
                ("knee: 47 deg", format!("knee: {knee}")),
            ],
        );
        let m = row.outcome.as_ref().unwrap();
        let n = sol.nv;
        for d in 0..n {
            let peak = (0..sol.len()).map(|k| sol.tau[k * n + d].abs()).fold(0.0, f64::max);
            assert_eq!(m.peak_tau[d], peak, "variant {i} joint {d}");
            // No suit: the effort is the torque.
            assert_eq!(m.peak_effort[d], peak);
        }
        let max_err = sol.position_error.iter().copied().fold(0.0, f64::max);
        assert_eq!(m.max_path_error, max_err);
        let (_, effort) = evasolve::assess::feasibility::efforts(&sol, &task.suit);
        let verdict = evasolve::assess::feasibility::assess(&task.model, &sol, &effort, &task.capacity, None);
        assert_eq!(m.feasible, verdict.feasible, "variant {i}");
        let effort_pct: Vec<Option<f64>> = verdict.joints.iter().map(|j| j.effort_pct).collect();
        assert_eq!(m.effort_margin_pct, effort_pct);
        // The smallest margin's sign is the verdict.
        assert_eq!(m.min_margin_pct.unwrap() >= 0.0, verdict.feasible, "variant {i}");
        feasible += verdict.feasible as usize;
    }
    // The grid spans the boundary: the 9 s circles are too fast for the wrist, the 20 s ones not.
    assert!(feasible > 0 && feasible < rows.len(), "{feasible} feasible");
}

#[test]
fn a_swept_strength_judges_the_same_motion_as_separate_solves() {
    // The capacity does not change the motion: variants that differ only in it share one solve
    // within a thread. Their rows must still be those of separate solves.
    let tmp = tempfile::tempdir().unwrap();
    let (_, text) = envelope_task(tmp.path());
    let crew = text.lines().find(|l| l.starts_with("capacity:")).unwrap().to_string();
    // Every joint with a strength (hip and ankle as in the crew file), so that the verdict is
    // a judged one.
    let text = text.replace(
        &crew,
        "capacity: { wrist: [-17.2, 13.1], knee: [-41.5, 65.1], hip: [-140.9, 200.7], ankle: [-118.4, 41.1] }",
    );
    let path = tmp.path().join("inline.yaml");
    std::fs::write(&path, &text).unwrap();
    let study = Study::load(&path).unwrap();
    let grid = Grid::new(vec![
        sweep::parse_range("path.period", "10,20").unwrap(),
        sweep::parse_range("capacity.wrist.1", "5,13.1,30").unwrap(),
    ])
    .unwrap();
    let keys = study.keys(&grid).unwrap();
    let rows = sweep::run(&study, &grid, &keys, Shard::whole(), 1, &|| {}).unwrap();
    let mut verdicts = Vec::new();
    for row in &rows {
        let (period, upper) = (row.values[0], row.values[1]);
        let (task, sol) = solve_text(
            &text,
            tmp.path(),
            &[
                ("period: 20", format!("period: {period}")),
                ("wrist: [-17.2, 13.1]", format!("wrist: [-17.2, {upper}]")),
            ],
        );
        let (_, effort) = evasolve::assess::feasibility::efforts(&sol, &task.suit);
        let verdict = evasolve::assess::feasibility::assess(&task.model, &sol, &effort, &task.capacity, None);
        let m = row.outcome.as_ref().unwrap();
        assert_eq!(m.feasible, verdict.feasible, "{:?}", row.values);
        let pct: Vec<Option<f64>> = verdict.joints.iter().map(|j| j.effort_pct).collect();
        assert_eq!(m.effort_margin_pct, pct, "{:?}", row.values);
        let wrist = task.model.dof("wrist").unwrap();
        let peak = (0..sol.len())
            .map(|k| sol.tau[k * sol.nv + wrist].abs())
            .fold(0.0, f64::max);
        assert_eq!(m.peak_tau[wrist], peak);
        verdicts.push(verdict.feasible);
    }
    // A weaker wrist fails where a stronger one does not.
    assert_ne!(verdicts[3], verdicts[5], "{verdicts:?}");
}

#[test]
fn files_do_not_depend_on_the_number_of_threads() {
    let tmp = tempfile::tempdir().unwrap();
    let (path, _) = envelope_task(tmp.path());
    let mut files = Vec::new();
    for jobs in ["1", "2"] {
        let out = tmp.path().join(format!("jobs{jobs}"));
        run_ok(&[
            "sweep",
            s(&path),
            "--vary",
            "path.period=8..20:5",
            "--vary",
            "path.radius=0.05,0.1,6",
            "--jobs",
            jobs,
            "-o",
            s(&out),
        ]);
        let csv = std::fs::read(out.join("sweep.csv")).unwrap();
        let json = std::fs::read(out.join("sweep.json")).unwrap();
        let svg = std::fs::read(out.join("sweep_margin.svg")).unwrap();
        files.push((csv, json, svg));
    }
    assert!(files[0] == files[1], "--jobs 1 and --jobs 2 wrote different files");
    // The 6 m circles are out of reach: their rows are errors, and the sweep went on.
    let csv = String::from_utf8(files[0].0.clone()).unwrap();
    let errors: Vec<&str> = csv.lines().filter(|l| l.contains(",error,")).collect();
    assert_eq!(errors.len(), 5, "{csv}");
    assert!(errors.iter().all(|l| l.contains("out of reach")), "{errors:?}");
    assert_eq!(csv.lines().filter(|l| l.contains(",ok,")).count(), 10);
}

#[test]
fn merged_shards_equal_the_unsharded_sweep() {
    let tmp = tempfile::tempdir().unwrap();
    let (path, _) = envelope_task(tmp.path());
    let vary = ["--vary", "path.period=10..20:4", "--vary", "path.radius=0.05,0.1,6"];
    let whole = tmp.path().join("whole");
    let mut args = vec!["sweep", s(&path)];
    args.extend(vary);
    run_ok(&[args.clone(), vec!["-o", s(&whole)]].concat());
    let mut shards = Vec::new();
    for k in 0..3 {
        let dir = tmp.path().join(format!("shard{k}"));
        let spec = format!("{k}/3");
        run_ok(&[args.clone(), vec!["--shard", &spec, "-o", s(&dir)]].concat());
        shards.push(dir);
    }
    let merged = tmp.path().join("merged");
    // Any order of the shards.
    run_ok(&[
        "sweep-merge",
        s(&shards[2]),
        s(&shards[0]),
        s(&shards[1]),
        "-o",
        s(&merged),
    ]);
    for f in ["sweep.csv", "sweep.json", "sweep_margin.svg"] {
        let a = std::fs::read(whole.join(f)).unwrap();
        let b = std::fs::read(merged.join(f)).unwrap();
        assert!(a == b, "{f} of the merged shards differs from the unsharded sweep's");
    }
    // The library reads back what it wrote, error rows included.
    let (meta, rows) = table::read(&merged).unwrap();
    assert_eq!(rows.len(), 12);
    assert_eq!(
        table::csv(&meta.keys, &meta.joints, &rows).as_bytes(),
        std::fs::read(merged.join("sweep.csv")).unwrap()
    );

    // A shard missing, one given twice, and a shard of another sweep.
    let msg = run_bad(&["sweep-merge", s(&shards[0]), s(&shards[1]), "-o", s(&merged)]);
    assert!(msg.contains("shard 2/3 is missing"), "{msg}");
    let msg = run_bad(&[
        "sweep-merge",
        s(&shards[0]),
        s(&shards[0]),
        s(&shards[1]),
        "-o",
        s(&merged),
    ]);
    assert!(msg.contains("given twice"), "{msg}");
    let other = tmp.path().join("other");
    run_ok(&[
        "sweep",
        s(&path),
        "--vary",
        "path.period=10..20:5",
        "--vary",
        "path.radius=0.05,0.1,6",
        "--shard",
        "2/3",
        "-o",
        s(&other),
    ]);
    let msg = run_bad(&["sweep-merge", s(&shards[0]), s(&shards[1]), s(&other), "-o", s(&merged)]);
    assert!(msg.contains("another sweep") && msg.contains("hash"), "{msg}");
}

/// Whether `value` of `path.period` is feasible, solved on its own from the edited task text.
fn period_feasible(text: &str, dir: &Path, value: f64) -> bool {
    let (task, sol) = solve_text(text, dir, &[("period: 20", format!("period: {value}"))]);
    let (_, effort) = evasolve::assess::feasibility::efforts(&sol, &task.suit);
    evasolve::assess::feasibility::assess(&task.model, &sol, &effort, &task.capacity, None).feasible
}

#[test]
fn find_brackets_the_boundary_within_the_tolerance() {
    let tmp = tempfile::tempdir().unwrap();
    let (path, text) = envelope_task(tmp.path());
    let out = tmp.path().join("find");
    let printed = run_ok(&[
        "sweep",
        s(&path),
        "--find",
        "path.period=5..20",
        "--tolerance",
        "0.01",
        "-o",
        s(&out),
    ]);
    assert!(printed.contains("boundary of path.period"), "{printed}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("find.json")).unwrap()).unwrap();
    assert_eq!(json["key"], "path.period");
    let good = json["feasible_value"].as_f64().unwrap();
    let bad = json["infeasible_value"].as_f64().unwrap();
    assert!((good - bad).abs() <= 0.01, "{good} {bad}");
    assert!(good > bad, "a longer period is the easier one");
    assert!(period_feasible(&text, tmp.path(), good), "{good} is not feasible");
    assert!(!period_feasible(&text, tmp.path(), bad), "{bad} is feasible");
    let limiting = json["limiting"].as_array().unwrap();
    assert!(
        !limiting.is_empty() && limiting.iter().all(|l| l.as_str().unwrap().ends_with("effort")),
        "{limiting:?}"
    );

    // Both ends feasible: refused, with both verdicts.
    let msg = run_bad(&["sweep", s(&path), "--find", "path.period=18..20", "-o", s(&out)]);
    assert!(
        msg.contains("same verdict") && msg.matches("FEASIBLE").count() == 2,
        "{msg}"
    );
}

#[test]
fn bad_input_is_one_line_and_exit_2() {
    let tmp = tempfile::tempdir().unwrap();
    let (path, _) = envelope_task(tmp.path());
    let out = tmp.path().join("out");
    let o = s(&out);
    let t = s(&path);
    let cases: &[(&[&str], &[&str])] = &[
        (
            &["--vary", "path.perod=10..20:3"],
            &["path.perod", "did you mean 'path.period'"],
        ),
        (&["--vary", "path.kind=1,2"], &["path.kind", "not a number"]),
        (&["--vary", "path=1,2"], &["is a mapping", "path.radius"]),
        (&["--vary", "path.period=10..20"], &["no number of values"]),
        (&["--vary", "path.period=10..20:0"], &["at least 1"]),
        (&["--vary", "path.period=10:20:3"], &["not a range", "a..b:n"]),
        (&["--vary", "path.period=10,x"], &["'x' is not a number"]),
        (&["--vary", "path.period"], &["not KEY=RANGE"]),
        (&["--vary", "gravity.1=-1..1:3:log"], &["log range", "zero"]),
        (&["--vary", "gravity.5=1,2"], &["no index 5"]),
        (&["--vary", "initial.knee=10 mm,20 mm"], &["a length", "an angle"]),
        (
            &["--vary", "capacity.knee.1=40,50"],
            &["from the file", "astronaut_emu.crew.yaml"],
        ),
        (
            &[
                "--vary",
                "path.period=10..20:4000",
                "--vary",
                "path.radius=0.05..0.1:4000",
            ],
            &["more than 10000000 variants"],
        ),
        (
            &["--vary", "path.period=10..20:3", "--shard", "3/3"],
            &["shard 3 of 3 does not exist"],
        ),
        (&["--vary", "path.period=10..20:3", "--shard", "1-3"], &["not K/N"]),
        (
            &["--vary", "path.period=10,20", "--vary", "path.period=5,6"],
            &["varied twice"],
        ),
        (&["--find", "path.period=10"], &["not a..b"]),
        (&[], &["nothing to vary"]),
    ];
    for (args, words) in cases {
        let mut all = vec!["sweep", t, "-o", o];
        all.extend_from_slice(args);
        let msg = run_bad(&all);
        for w in *words {
            assert!(msg.contains(w), "{args:?}: '{w}' not in: {msg}");
        }
    }
    assert!(!out.exists(), "a refused sweep wrote {}", out.display());
    // The task's own errors are the task's messages.
    let broken = tmp.path().join("broken.yaml");
    std::fs::write(
        &broken,
        std::fs::read_to_string(&path)
            .unwrap()
            .replace("duration: 20", "duration: -1"),
    )
    .unwrap();
    let msg = run_bad(&["sweep", s(&broken), "--vary", "path.period=10,20", "-o", o]);
    assert!(msg.contains("duration must be positive"), "{msg}");
    // A folder that is not a sweep's.
    let msg = run_bad(&["sweep-merge", s(tmp.path()), "-o", o]);
    assert!(msg.contains("sweep.json") && msg.contains("no such file"), "{msg}");
}

/// The envelope task following its own circle as a `samples` path: the circle's targets every
/// 0.1 s written into `circle.csv` beside the task (the spline through them starts and ends at
/// rest, so it is not the circle's motion), with a `feedback` key to vary.
fn samples_task(dir: &Path) -> (PathBuf, String) {
    let (circle, text) = envelope_task(dir);
    let task = evasolve::task::load(&circle).unwrap();
    let mut csv = String::from("time,x,y,z\n");
    for k in 0..=200 {
        let t = k as f64 * 0.1;
        let p = task.effectors[0].target(t).pos;
        csv.push_str(&format!("{t},{},{},{}\n", p.x, p.y, p.z));
    }
    std::fs::write(dir.join("circle.csv"), csv).unwrap();
    let line = text.lines().find(|l| l.starts_with("path:")).unwrap();
    let text = text.replace(line, "path: { kind: samples, file: circle.csv }\nfeedback: 0");
    let path = dir.join("samples.yaml");
    std::fs::write(&path, &text).unwrap();
    (path, text)
}

#[test]
fn a_samples_task_is_read_once_and_its_rows_equal_separate_solves() {
    let tmp = tempfile::tempdir().unwrap();
    let (path, text) = samples_task(tmp.path());
    let study = Study::load(&path).unwrap();
    // The file is kept from here on: a sweep run after it is gone gives the same rows.
    let csv = tmp.path().join("circle.csv");
    let kept = std::fs::read(&csv).unwrap();
    std::fs::remove_file(&csv).unwrap();
    let grid = Grid::new(vec![
        sweep::parse_range("duration", "12,20").unwrap(),
        sweep::parse_range("feedback", "0,2").unwrap(),
    ])
    .unwrap();
    let keys = study.keys(&grid).unwrap();
    let rows = sweep::run(&study, &grid, &keys, Shard::whole(), 2, &|| {}).unwrap();
    std::fs::write(&csv, kept).unwrap();
    assert_eq!(rows.len(), 4);
    for row in &rows {
        let (duration, feedback) = (row.values[0], row.values[1]);
        let (task, sol) = solve_text(
            &text,
            tmp.path(),
            &[
                ("duration: 20", format!("duration: {duration}")),
                ("feedback: 0", format!("feedback: {feedback}")),
            ],
        );
        let m = row.outcome.as_ref().unwrap_or_else(|e| panic!("{:?}: {e}", row.values));
        let n = sol.nv;
        for d in 0..n {
            let peak = (0..sol.len()).map(|k| sol.tau[k * n + d].abs()).fold(0.0, f64::max);
            assert_eq!(m.peak_tau[d], peak, "{:?} joint {d}", row.values);
        }
        assert_eq!(m.max_path_error, sol.position_error.iter().copied().fold(0.0, f64::max));
        let (_, effort) = evasolve::assess::feasibility::efforts(&sol, &task.suit);
        let verdict = evasolve::assess::feasibility::assess(&task.model, &sol, &effort, &task.capacity, None);
        assert_eq!(m.feasible, verdict.feasible, "{:?}", row.values);
        let pct: Vec<Option<f64>> = verdict.joints.iter().map(|j| j.effort_pct).collect();
        assert_eq!(m.effort_margin_pct, pct, "{:?}", row.values);
    }
    // Each variant is its own motion: a 12 s run is not the 20 s one.
    assert_eq!((rows[0].values[0], rows[2].values[0]), (12.0, 20.0));
    assert_ne!(rows[0].outcome, rows[2].outcome);
}

/// Runs a command that must succeed, returning its standard error.
fn run_ok_stderr(args: &[&str]) -> String {
    let out = evasolve(args);
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(out.status.success(), "{args:?} failed: {err}");
    err
}

#[test]
fn variants_own_warnings_are_counted_once_per_kind_and_survive_a_merge() {
    let tmp = tempfile::tempdir().unwrap();
    let (path, text) = envelope_task(tmp.path());
    // Periods of 25 s and 30 s outlast the 20 s run: variants 2 to 5 warn, 1 and 0 do not.
    let mut args = vec!["sweep", s(&path), "--vary", "path.period=10,25,30"];
    args.extend(["--vary", "path.radius=0.05,0.1"]);
    let whole = tmp.path().join("whole");
    let err = run_ok_stderr(&[args.clone(), vec!["-o", s(&whole)]].concat());
    let lines: Vec<&str> = err.lines().filter(|l| l.contains("variant(s)")).collect();
    let first = format!(
        "warning: 4 variant(s), first variant 2: {}: key 'period': period 25 s is longer than duration 20 s: the circle is 80% done when the run ends",
        path.display()
    );
    assert_eq!(lines, [first.as_str()], "{err}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(whole.join("sweep.json")).unwrap()).unwrap();
    let w = &json["warnings"];
    assert_eq!(w.as_array().unwrap().len(), 1, "{w}");
    assert_eq!(
        (w[0]["count"].as_u64(), w[0]["first_variant"].as_u64()),
        (Some(4), Some(2))
    );
    assert!(first.ends_with(w[0]["text"].as_str().unwrap()), "{w}");
    // sweep.csv keeps its columns.
    let csv = std::fs::read_to_string(whole.join("sweep.csv")).unwrap();
    assert!(!csv.contains("longer than"), "{csv}");

    // Three shards each see part of the group (shard 1 only the 30 s variant 4); merged in
    // any order they give the unsharded files and the same line.
    let mut shards = Vec::new();
    for k in 0..3 {
        let dir = tmp.path().join(format!("shard{k}"));
        let spec = format!("{k}/3");
        run_ok_stderr(&[args.clone(), vec!["--shard", &spec, "-o", s(&dir)]].concat());
        shards.push(dir);
    }
    let shard1: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(shards[1].join("sweep.json")).unwrap()).unwrap();
    assert_eq!(shard1["warnings"][0]["first_variant"], 4);
    assert!(shard1["warnings"][0]["text"].as_str().unwrap().contains("period 30 s"));
    let merged = tmp.path().join("merged");
    let err = run_ok_stderr(&[
        "sweep-merge",
        s(&shards[1]),
        s(&shards[2]),
        s(&shards[0]),
        "-o",
        s(&merged),
    ]);
    assert!(err.lines().any(|l| l == first), "{err}");
    for f in ["sweep.csv", "sweep.json", "sweep_margin.svg"] {
        let a = std::fs::read(whole.join(f)).unwrap();
        let b = std::fs::read(merged.join(f)).unwrap();
        assert!(a == b, "{f} of the merged shards differs from the unsharded sweep's");
    }

    // A warning the task as written gives is printed once, as for `solve`, not per variant.
    let long = tmp.path().join("long.yaml");
    std::fs::write(&long, text.replace("period: 20", "period: 25")).unwrap();
    let err = run_ok_stderr(&[
        "sweep",
        s(&long),
        "--vary",
        "path.radius=0.05,0.1",
        "-o",
        s(&tmp.path().join("long")),
    ]);
    assert_eq!(err.matches("longer than duration").count(), 1, "{err}");
    assert!(!err.contains("variant(s)"), "{err}");
}

#[test]
fn three_keys_draw_the_worst_margin_over_the_third() {
    let tmp = tempfile::tempdir().unwrap();
    let (path, _) = envelope_task(tmp.path());
    let out = tmp.path().join("three");
    run_ok(&[
        "sweep",
        s(&path),
        "--vary",
        "path.period=9,12,16,20",
        "--vary",
        "path.radius=0.05,0.075",
        "--vary",
        "initial.knee=42 deg,47 deg,52 deg",
        "-o",
        s(&out),
    ]);
    let svg = std::fs::read_to_string(out.join("sweep_margin.svg")).unwrap();
    assert!(svg.contains("worst over initial.knee"), "the title does not say so");
    let (meta, rows) = table::read(&out).unwrap();
    assert_eq!(rows.len(), 24);
    let (cells, solved) = evasolve::plot::sweep::margin_cells(&meta, &rows);
    assert_eq!(cells.len(), 8);
    // Each cell against the smallest margin of the rows with its period and radius, found by
    // their values.
    let mut spread = 0.0f64;
    for (i, &period) in meta.values[0].iter().enumerate() {
        for (j, &radius) in meta.values[1].iter().enumerate() {
            let margins: Vec<f64> = rows
                .iter()
                .filter(|r| r.values[0] == period && r.values[1] == radius)
                .map(|r| r.outcome.as_ref().unwrap().min_margin_pct.unwrap())
                .collect();
            assert_eq!(margins.len(), 3);
            let worst = margins.iter().copied().fold(f64::INFINITY, f64::min);
            let best = margins.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            spread = spread.max(best - worst);
            assert!(solved[i * 2 + j]);
            assert_eq!(cells[i * 2 + j], Some(worst), "period {period} radius {radius}");
        }
    }
    // The knee matters (the worst case is not any one knee's), and the map spans the boundary.
    assert!(spread > 1.0, "the knee changes the margin by {spread} % at most");
    assert!(cells.iter().flatten().any(|&m| m < 0.0) && cells.iter().flatten().any(|&m| m > 0.0));
    assert!(!evasolve::plot::sweep::zero_contour(&meta.values[0], &meta.values[1], &cells).is_empty());
    // One key still draws the efforts, and no margin map.
    let one = tmp.path().join("one");
    run_ok(&["sweep", s(&path), "--vary", "path.period=9,20", "-o", s(&one)]);
    assert!(one.join("sweep_efforts.svg").exists() && !one.join("sweep_margin.svg").exists());
}

/// The 300 kg payload task at 20 samples per second, with absolute paths, written into `dir`.
fn payload_task(dir: &Path) -> (PathBuf, String) {
    at_20_hz(dir, "spartan_circle_300kg.yaml", "payload.yaml", "  mass: 300 ")
}

/// A payload mass swept as plain kilograms, in `kg` and in `g` gives the same values and rows,
/// each that of a separate solve of the task with the mass written in; the command line takes
/// the `kg` range and refuses one in degrees.
#[test]
fn a_payload_mass_sweeps_in_kilograms_or_grams() {
    let tmp = tempfile::tempdir().unwrap();
    let (path, text) = payload_task(tmp.path());
    let study = Study::load(&path).unwrap();
    let mut peaks = Vec::new();
    for range in ["100..300:3", "100 kg..300 kg:3", "100000 g..300000 g:3"] {
        let grid = Grid::new(vec![sweep::parse_range("payload.mass", range).unwrap()]).unwrap();
        let keys = study.keys(&grid).unwrap();
        let rows = sweep::run(&study, &grid, &keys, Shard::whole(), 1, &|| {}).unwrap();
        let values: Vec<f64> = rows.iter().map(|r| r.values[0]).collect();
        for (v, want) in values.iter().zip([100.0, 200.0, 300.0]) {
            assert!((v - want).abs() < 1e-9, "{range}: {values:?}");
        }
        peaks.push(
            rows.iter()
                .map(|r| r.outcome.as_ref().unwrap().peak_tau.clone())
                .collect::<Vec<_>>(),
        );
    }
    assert_eq!(peaks[0], peaks[1]);
    for (a, b) in peaks[0].iter().flatten().zip(peaks[2].iter().flatten()) {
        assert!((a - b).abs() <= 1e-9 * a.abs().max(1.0), "{a} vs {b}");
    }
    let (_, sol) = solve_text(&text, tmp.path(), &[("  mass: 300 ", "  mass: 200 kg ".into())]);
    let n = sol.nv;
    for (d, swept) in peaks[1][1].iter().enumerate() {
        let peak = (0..sol.len()).map(|k| sol.tau[k * n + d].abs()).fold(0.0, f64::max);
        assert_eq!(*swept, peak, "joint {d}");
    }
    assert_eq!(peaks[1][1].len(), n);
    // The two ends differ: the mass matters to the torques.
    assert!(peaks[0][0] != peaks[0][2]);
    let out = tmp.path().join("out");
    run_ok(&[
        "sweep",
        s(&path),
        "--vary",
        "payload.mass=100 kg..300 kg:2",
        "-o",
        s(&out),
    ]);
    assert!(out.join("sweep.csv").exists());
    let err = run_bad(&[
        "sweep",
        s(&path),
        "--vary",
        "payload.mass=10 deg..20 deg:2",
        "-o",
        s(&out),
    ]);
    assert!(err.contains("an angle") && err.contains("a mass (kg, g)"), "{err}");
}
