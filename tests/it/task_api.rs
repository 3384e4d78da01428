//! Tasks through the library: units of time and rate, warnings, the builder (a task in memory
//! from a loaded model, with the file's checks), text parsed against a loaded model, and a YAML
//! document with dotted keys set before it is built.

use std::path::PathBuf;

use evasolve::task::{self, builder::set_key, Method, Task, TaskBuilder};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn spartan_text() -> String {
    std::fs::read_to_string(root().join("tasks/spartan_circle.yaml")).unwrap()
}

/// The paper's task with `key: old` replaced by `key: new` (each must occur once).
fn spartan_with(changes: &[(&str, &str)]) -> String {
    let mut text = spartan_text();
    for (old, new) in changes {
        assert_eq!(text.matches(old).count(), 1, "{old}");
        text = text.replace(old, new);
    }
    text
}

fn parse(text: &str) -> evasolve::Result<Task> {
    task::parse(text, "t.yaml", &root().join("tasks"), "t")
}

/// The fields a solve reads, as text (Task holds floats, paths and a model).
fn solved_fields(t: &Task) -> String {
    format!(
        "{:?}",
        (
            t.frame,
            &t.loads,
            t.duration,
            t.rate,
            &t.q0,
            &t.path,
            &t.rows,
            &t.method,
            &t.weights,
            (t.posture_gain, t.limit_gain, t.feedback, t.acceleration),
            (t.substeps, t.max_path_error, t.replay_window),
            t.model.nv(),
        )
    )
}

#[test]
fn times_and_rates_take_their_units() {
    let plain = parse(&spartan_text()).unwrap();
    let with_units = parse(&spartan_with(&[
        ("duration: 20 ", "duration: 20 s "),
        ("rate: 100 ", "rate: 0.1 kHz "),
        ("period: 20\n", "period: 20000 ms\n"),
    ]))
    .unwrap();
    assert_eq!(solved_fields(&plain), solved_fields(&with_units));
    let minutes = parse(&spartan_with(&[
        ("duration: 20 ", "duration: 2 min "),
        ("rate: 100 ", "rate: 10 Hz "),
    ]))
    .unwrap();
    assert_eq!((minutes.duration, minutes.rate), (120.0, 10.0));
    let window = parse(&format!("{}replay_window: 250 ms\n", spartan_text())).unwrap();
    assert_eq!(window.replay_window, Some(0.25));
    // A waypoint's time in milliseconds.
    let points = "path:\n  kind: waypoints\n  points:\n    - { time: 1500 ms, by: [0.01, 0, 0] }\n";
    let text = spartan_with(&[(
        "path:\n  kind: circle                    # Eqs. 1-4: theta = pi + omega t, centre r along +x\n  radius: 0.075\n  period: 20\n  plane: xy\n  direction: ccw\n",
        points,
    )]);
    let t = parse(&text).unwrap();
    assert_eq!(t.path.breaks(), vec![0.0, 1.5]);
}

#[test]
fn a_rate_in_seconds_lists_the_rate_units() {
    let line = spartan_text().lines().position(|l| l.starts_with("rate:")).unwrap() + 1;
    let e = parse(&spartan_with(&[("rate: 100 ", "rate: 100 s ")]))
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with(&format!("t.yaml: line {line}, key 'rate': "))
            && e.ends_with("'rate' is given with a time; it takes a rate (Hz, kHz) or a plain number (per second)"),
        "{e}"
    );
    let e = parse(&spartan_with(&[("rate: 100 ", "rate: 100 hz ")]))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("unknown unit 'hz' in '100 hz' ('rate' takes a rate (Hz, kHz) or a plain number (per second))"),
        "{e}"
    );
}

#[test]
fn a_period_longer_than_the_run_is_a_warning() {
    assert!(parse(&spartan_text()).unwrap().warnings.is_empty());
    let t = parse(&spartan_with(&[("period: 20\n", "period: 30\n")])).unwrap();
    assert_eq!(t.warnings.len(), 1, "{:?}", t.warnings);
    let line = spartan_text().lines().position(|l| l.contains("period: 20")).unwrap() + 1;
    assert_eq!(
        t.warnings[0],
        format!("t.yaml: line {line}, key 'period': period 30 s is longer than duration 20 s: the circle is 67% done when the run ends")
    );
}

/// The paper's task, value by value, in memory.
fn spartan_builder(model: &evasolve::multibody::model::Model) -> TaskBuilder {
    let mut b = TaskBuilder::new(model, "hand_com");
    b.name("spartan_circle").duration(20.0).rate(100.0).gravity([0.0; 3]);
    for (joint, deg) in [
        ("ankle", 21.0),
        ("knee", 47.0),
        ("hip", -52.0),
        ("shoulder", 44.0),
        ("elbow", 130.0),
        ("wrist", -28.0),
    ] {
        b.initial(joint, f64::to_radians(deg));
    }
    b.circle(0.075, Some(20.0), "xy")
        .task_space(&["x", "y"])
        .method(&Method::MinNorm);
    b
}

#[test]
fn the_builder_gives_the_task_of_the_file() {
    let file = task::load(&root().join("tasks/spartan_circle.yaml")).unwrap();
    let built = spartan_builder(&file.model).build().unwrap();
    assert_eq!(solved_fields(&file), solved_fields(&built));
    assert_eq!(built.name, "spartan_circle");
    // And so the same solution, to the bit.
    let (a, b) = (
        evasolve::solve::solve(&file).unwrap(),
        evasolve::solve::solve(&built).unwrap(),
    );
    assert_eq!(a.q, b.q);
    assert_eq!(a.tau, b.tau);
}

#[test]
fn the_builder_refuses_what_the_file_refuses() {
    let model = evasolve::parsers::urdf::load(&root().join("robots/astronaut_emu.urdf")).unwrap();
    let mut b = spartan_builder(&model);
    b.initial("knee", 47.0);
    let e = b.build().unwrap_err().to_string();
    assert_eq!(
        e,
        "spartan_circle: key 'knee': initial value of 'knee' is 2692.9 deg, outside its limits [0.0, 120.0] deg; a plain number is read in radians: for degrees write `47 deg`"
    );
    let mut b = spartan_builder(&model);
    b.circle(0.075, None, "zx");
    let e = b.build().unwrap_err().to_string();
    assert!(
        e.starts_with("spartan_circle: key 'plane': the path moves the end-effector along z"),
        "{e}"
    );
    let mut b = spartan_builder(&model);
    b.duration(f64::NAN);
    let e = b.build().unwrap_err().to_string();
    assert_eq!(e, "spartan_circle: duration: NaN is not a finite number");
    let twin = evasolve::parsers::urdf::load(&root().join("robots/twin_arm_torso.urdf")).unwrap();
    let mut b = TaskBuilder::new(&twin, "right_finger_link");
    b.duration(1.0)
        .rate(100.0)
        .line_by([0.01, 0.0, 0.0], None)
        .task_space(&["x", "y", "z", "rx", "ry", "rz"]);
    let e = b.build().unwrap_err().to_string();
    assert!(e.contains("has 5 joints for 6 task rows"), "{e}");
}

#[test]
fn vary_the_radius_and_solve_again() {
    let model = evasolve::parsers::urdf::load(&root().join("robots/astronaut_emu.urdf")).unwrap();
    let mut b = spartan_builder(&model);
    b.duration(4.0).rate(50.0);
    for radius in [0.02, 0.05, 0.1] {
        b.circle(radius, None, "xy");
        let s = evasolve::solve::solve(&b.build().unwrap()).unwrap();
        // One full turn: the hand is back where it started, and it went 2 r away along +x.
        let start = s.ee[0];
        let far = s.ee.iter().map(|p| (p - start).norm()).fold(0.0, f64::max);
        assert!((far - 2.0 * radius).abs() < 1e-5, "r = {radius}: {far}");
        assert!((s.ee.last().unwrap() - start).norm() < 1e-6, "r = {radius}");
    }
}

#[test]
fn text_against_a_loaded_model() {
    let file = task::load(&root().join("tasks/spartan_circle.yaml")).unwrap();
    // No robot key: the model is given.
    let text: String = spartan_text()
        .lines()
        .filter(|l| !l.starts_with("robot:"))
        .map(|l| format!("{l}\n"))
        .collect();
    let t = task::parse_with_model(&text, "sweep.yaml", &root().join("tasks"), "sweep", &file.model).unwrap();
    assert_eq!(solved_fields(&file), solved_fields(&t));
    assert_eq!(t.name, "sweep");
    // Without a model and without the key, the key is missing.
    let e = task::parse(&text, "sweep.yaml", &root().join("tasks"), "sweep")
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("sweep.yaml: missing field `robot`"), "{e}");
}

#[test]
fn dotted_keys_on_a_document() {
    let mut doc: serde_yaml::Value = serde_yaml::from_str(&spartan_text()).unwrap();
    set_key(&mut doc, "path.radius", 0.1.into()).unwrap();
    set_key(&mut doc, "initial.knee", "50 deg".into()).unwrap();
    set_key(&mut doc, "redundancy.posture", 0.5.into()).unwrap();
    let t = task::from_value(&doc, "sweep.yaml", &root().join("tasks"), None).unwrap();
    match t.path {
        evasolve::ik::path::Path::Circle { radius, .. } => assert_eq!(radius, 0.1),
        ref other => panic!("{other:?}"),
    }
    let knee = t.model.dof("knee").unwrap();
    assert!((t.q0[knee] - 50f64.to_radians()).abs() < 1e-15);
    assert_eq!(t.posture_gain, 0.5);
    assert_eq!(t.name, "sweep");
    // A value the file would refuse is refused by key.
    set_key(&mut doc, "path.radius", (-1.0).into()).unwrap();
    let e = task::from_value(&doc, "sweep.yaml", &root().join("tasks"), Some(&t.model))
        .unwrap_err()
        .to_string();
    assert_eq!(e, "sweep.yaml: key 'radius': radius must be positive, not -1");
    // A key through a value that is not a mapping.
    let e = set_key(&mut doc, "duration.x", 1.into()).unwrap_err().to_string();
    assert!(e.contains("'duration' is not a mapping"), "{e}");
}

#[test]
fn a_path_without_its_points_or_file_is_refused() {
    for (path, msg) in [
        ("path: { kind: waypoints }", "a waypoints path needs 'points'"),
        (
            "path: { kind: waypoints, points: [] }",
            "waypoints need at least one point after time 0",
        ),
        ("path: { kind: samples }", "a samples path needs 'file'"),
    ] {
        let text = spartan_text();
        let start = text.find("path:\n").unwrap();
        let end = text.find("task_space:").unwrap();
        let text = format!("{}{path}\n{}", &text[..start], &text[end..]);
        let e = parse(&text).unwrap_err().to_string();
        assert!(e.starts_with("t.yaml: line ") && e.ends_with(msg), "{e}");
    }
}

#[test]
fn a_prismatic_initial_value_outside_its_limits() {
    let model = evasolve::parsers::urdf::load(&root().join("robots/arm7.urdf")).unwrap();
    let mut b = TaskBuilder::new(&model, "tool");
    b.duration(1.0)
        .rate(100.0)
        .initial("forearm_slide", 0.2501)
        .line_by([0.01, 0.0, 0.0], None)
        .task_space(&["x", "y", "z"]);
    let e = b.build().unwrap_err().to_string();
    assert_eq!(
        e,
        "task: key 'forearm_slide': initial value of 'forearm_slide' is 0.2501 m, outside its limits [0.0000, 0.2500] m"
    );
    // On the limit is inside.
    b.initial("forearm_slide", 0.25);
    assert!(b.build().is_ok());
}

#[test]
fn rows_by_index_or_by_name() {
    let model = evasolve::parsers::urdf::load(&root().join("robots/astronaut_emu.urdf")).unwrap();
    let mut b = spartan_builder(&model);
    let by_name = b.build().unwrap();
    let by_index = b.rows(&[1, 0]).build().unwrap();
    assert_eq!(solved_fields(&by_name), solved_fields(&by_index));
    let e = b.rows(&[0, 7]).build().unwrap_err().to_string();
    assert!(e.contains("unknown task-space row 'row 7'"), "{e}");
}

#[test]
fn shipped_tasks_load_without_warnings() {
    let mut n = 0;
    for e in std::fs::read_dir(root().join("tasks")).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "yaml") {
            let t = task::load(&p).unwrap_or_else(|e| panic!("{e}"));
            assert!(t.warnings.is_empty(), "{}: {:?}", p.display(), t.warnings);
            n += 1;
        }
    }
    assert!(n >= 6, "{n} tasks");
}
