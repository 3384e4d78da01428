//! `evasolve pose` against forward kinematics written out here for the planar astronaut, and
//! `evasolve reach` postures: within their limits, placing the frame within 1e-9 m (checked by
//! that independent forward kinematics and by `pose`), ready to paste into a task; unreachable
//! targets and bad options refused with the right exit code.

use std::path::PathBuf;
use std::process::Command;

use serde_json::Value;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn evasolve(args: &[&str]) -> (i32, String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_evasolve"))
        .args(args)
        .current_dir(root())
        .output()
        .unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// The hand's centre of mass of robots/astronaut_emu.urdf in the x-y plane, from the paper's
/// Table 1 lengths and the [W] centre-of-mass fraction of the hand, summing segment vectors at
/// their absolute angles (ankle axis -z; the legs and trunk point up, the arm down).
fn emu_hand_com(q: [f64; 6]) -> (f64, f64) {
    let [ankle, knee, hip, shoulder, elbow, wrist] = q;
    let up = |a: f64, l: f64| (-l * a.sin(), l * a.cos());
    let down = |a: f64, l: f64| (l * a.sin(), -l * a.cos());
    let mut a = -ankle;
    let (mut x, mut y) = up(a, 0.41);
    a += knee;
    let p = up(a, 0.3875);
    x += p.0;
    y += p.1;
    a += hip;
    let p = up(a, 0.6275);
    x += p.0;
    y += p.1;
    for (turn, l) in [(shoulder, 0.397), (elbow, 0.309), (wrist, 0.506 * 0.207)] {
        a += turn;
        let p = down(a, l);
        x += p.0;
        y += p.1;
    }
    (x, y)
}

fn frame<'a>(pose: &'a Value, name: &str) -> &'a Value {
    pose["frames"]
        .as_array()
        .unwrap()
        .iter()
        .find(|f| f["name"] == name)
        .unwrap()
}

fn xyz(v: &Value) -> [f64; 3] {
    let a = v.as_array().unwrap();
    [a[0].as_f64().unwrap(), a[1].as_f64().unwrap(), a[2].as_f64().unwrap()]
}

#[test]
fn pose_matches_planar_forward_kinematics() {
    let (code, out, err) = evasolve(&[
        "pose",
        "robots/astronaut_emu.urdf",
        "--set",
        "ankle=21deg,knee=47deg,hip=-52deg,shoulder=44deg,elbow=130deg,wrist=-28deg",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let pose: Value = serde_json::from_str(&out).unwrap();
    let q = [21.0f64, 47.0, -52.0, 44.0, 130.0, -28.0].map(f64::to_radians);
    let (x, y) = emu_hand_com(q);
    let p = xyz(&frame(&pose, "hand_com")["position"]);
    assert!(
        (p[0] - x).abs() < 1e-12 && (p[1] - y).abs() < 1e-12 && p[2] == 0.0,
        "{p:?} vs {x} {y}"
    );
    // README: hand_com at (0.629, 1.232) m in the paper's initial posture.
    assert!((x - 0.629).abs() < 5e-4 && (y - 1.232).abs() < 5e-4);
    // Orientation: the hand's absolute angle is -ankle + knee + hip + shoulder + elbow + wrist.
    let yaw = frame(&pose, "hand")["rpy"].as_array().unwrap()[2].as_f64().unwrap();
    let a = -q[0] + q[1] + q[2] + q[3] + q[4] + q[5];
    assert!((yaw - a).abs() < 1e-12, "{yaw} vs {a}");
    assert!((pose["total_mass"].as_f64().unwrap() - 1317.38).abs() < 1e-9);
    // The centre of mass is dominated by the payload at the hand's centre of mass.
    let c = xyz(&pose["com"]);
    assert!((c[0] - x).abs() < 0.1 && (c[1] - y).abs() < 0.1);
    // Text form.
    let (code, text, _) = evasolve(&["pose", "robots/astronaut_emu.urdf", "--set", "knee=47deg"]);
    assert_eq!(code, 0);
    assert!(text.contains("hand_com") && text.contains("centre of mass") && text.contains("total mass: 1317.3800 kg"));
}

fn reach_json(args: &[&str]) -> (i32, Value, String) {
    let mut all = vec!["reach"];
    all.extend_from_slice(args);
    all.push("--json");
    let (code, out, err) = evasolve(&all);
    (code, serde_json::from_str(&out).unwrap_or(Value::Null), err)
}

#[test]
fn reach_postures_are_within_limits_and_on_target() {
    let model = evasolve::parsers::urdf::load(&root().join("robots/astronaut_emu.urdf")).unwrap();
    let near = "ankle=21deg,knee=47deg,hip=-52deg,shoulder=44deg,elbow=130deg,wrist=-28deg";
    for target in [
        [0.60, 1.25],
        [0.70, 1.10],
        [0.40, 1.45],
        [0.9, 0.9],
        [0.2, 1.6],
        [-0.3, 1.2],
    ] {
        let to = format!("{},{},0", target[0], target[1]);
        let (code, v, err) = reach_json(&[
            "robots/astronaut_emu.urdf",
            "--frame",
            "hand_com",
            "--to",
            &to,
            "--rows",
            "x,y",
            "--near",
            near,
        ]);
        assert_eq!(code, 0, "{to}: {err}");
        let joints = &v["joints"];
        let mut q = [0.0; 6];
        for (k, name) in ["ankle", "knee", "hip", "shoulder", "elbow", "wrist"]
            .iter()
            .enumerate()
        {
            q[k] = joints[name].as_f64().unwrap();
            let d = &model.dofs[model.dof(name).unwrap()];
            assert!(
                q[k] >= d.lower && q[k] <= d.upper,
                "{to}: {name} = {} outside the limits",
                q[k]
            );
        }
        let (x, y) = emu_hand_com(q);
        let miss = ((x - target[0]).powi(2) + (y - target[1]).powi(2)).sqrt();
        assert!(miss < 1e-9, "{to}: {miss} m off");
        // The printed initial line, pasted into a task, gives the same posture.
        let line = v["initial"].as_str().unwrap();
        let inner = line.trim_start_matches("initial: {").trim_end_matches('}');
        for (k, item) in inner.split(',').enumerate() {
            let (_, val) = item.split_once(':').unwrap();
            let (rad, _) = evasolve::task::parse_quantity(val).unwrap();
            assert!((rad - q[k]).abs() < 1e-11, "{item}");
            let d = &model.dofs[k];
            assert!(
                rad >= d.lower && rad <= d.upper,
                "{item} outside the limits once pasted"
            );
        }
    }
    // The 3-D whole-body model, all three rows, checked by `pose`.
    let wb = evasolve::parsers::urdf::load(&root().join("robots/astronaut_whole_body.urdf")).unwrap();
    for target in [[0.5, 1.2, -0.2], [0.3, 1.5, -0.4], [0.6, 0.9, 0.1]] {
        let to = format!("{},{},{}", target[0], target[1], target[2]);
        let (code, v, err) = reach_json(&[
            "robots/astronaut_whole_body.urdf",
            "--frame",
            "right_hand_com",
            "--to",
            &to,
            "--near",
            "right_elbow=60deg,right_shoulder_flexion=40deg",
        ]);
        assert_eq!(code, 0, "{to}: {err}");
        let mut set = Vec::new();
        for d in &wb.dofs {
            let x = v["joints"][&d.name].as_f64().unwrap();
            assert!(x >= d.lower && x <= d.upper, "{to}: {} outside its limits", d.name);
            set.push(format!("{}={x}", d.name));
        }
        let (_, out, _) = evasolve(&[
            "pose",
            "robots/astronaut_whole_body.urdf",
            "--set",
            &set.join(","),
            "--json",
        ]);
        let pose: Value = serde_json::from_str(&out).unwrap();
        let p = xyz(&frame(&pose, "right_hand_com")["position"]);
        let miss = (0..3).map(|k| (p[k] - target[k]).powi(2)).sum::<f64>().sqrt();
        assert!(miss < 1e-9, "{to}: {miss} m off");
    }
}

#[test]
fn unreachable_targets_fail_with_the_closest_distance() {
    let (code, out, err) = evasolve(&[
        "reach",
        "robots/astronaut_emu.urdf",
        "--frame",
        "hand_com",
        "--to",
        "3,1.2,0",
        "--rows",
        "x,y",
    ]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("closest") && err.contains("hand_com"), "{err}");
    assert!(out.contains("initial:"), "{out}");
    // The full reach of the body is the sum of its segments: 3 m is beyond it by about 1.1 m.
    let miss: f64 = err
        .split("reaches ")
        .nth(1)
        .unwrap()
        .split(' ')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!(miss > 0.5 && miss < 3.0, "{miss}");
    // z is out of the sagittal plane: no posture moves the hand there.
    let (code, _, err) = evasolve(&[
        "reach",
        "robots/astronaut_emu.urdf",
        "--frame",
        "hand_com",
        "--to",
        "0.6,1.2,0.1",
    ]);
    assert_eq!(code, 1, "{err}");
}

#[test]
fn bad_pose_and_reach_options_exit_2_in_one_line() {
    let cases: &[(&[&str], &[&str])] = &[
        (
            &["pose", "robots/astronaut_emu.urdf", "--set", "kne=47deg"],
            &["--set", "kne", "knee", "astronaut_emu.urdf"],
        ),
        (
            &["pose", "robots/astronaut_emu.urdf", "--set", "knee=47 m"],
            &["knee", "angle"],
        ),
        (
            &[
                "reach",
                "robots/astronaut_emu.urdf",
                "--frame",
                "hand_com",
                "--to",
                "0.6,1.2",
                "--rows",
                "x,y",
            ],
            &["--to", "three numbers"],
        ),
        (
            &[
                "reach",
                "robots/astronaut_emu.urdf",
                "--frame",
                "hand_com",
                "--to",
                "0.6,a,0",
            ],
            &["--to"],
        ),
        (
            &[
                "reach",
                "robots/astronaut_emu.urdf",
                "--frame",
                "hand_com",
                "--to",
                "0.6,1.2,0",
                "--near",
                "elbw=30deg",
            ],
            &["--near", "elbw", "elbow"],
        ),
        (
            &[
                "reach",
                "robots/astronaut_emu.urdf",
                "--frame",
                "hand",
                "--to",
                "0.6,1.2,0",
                "--rows",
                "x,w",
            ],
            &["--rows", "w"],
        ),
        (
            &[
                "reach",
                "robots/astronaut_emu.urdf",
                "--frame",
                "hnd_com",
                "--to",
                "0.6,1.2,0",
            ],
            &["--frame", "hand_com"],
        ),
    ];
    for (args, words) in cases {
        let (code, _, err) = evasolve(args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        for w in *words {
            assert!(err.contains(w), "'{w}' not in: {err}");
        }
    }
}

const WALKTHROUGH: &str = "docs/src/new-task.md";

/// The ```yaml block of the book's "A new task from scratch" (docs/src/new-task.md) whose first
/// line is `# <name>...`.
fn readme_block(name: &str) -> String {
    let text = std::fs::read_to_string(root().join(WALKTHROUGH)).unwrap();
    let start = text
        .find(&format!("```yaml\n# {name}"))
        .unwrap_or_else(|| panic!("{WALKTHROUGH} has no block for {name}"));
    let body = &text[start + "```yaml\n".len()..];
    body[..body.find("```").unwrap()].to_string()
}

#[test]
fn readme_walkthrough_from_scratch_runs() {
    let dir = tempfile::tempdir().unwrap();
    let scratch = dir.path().join("scratch");
    std::fs::create_dir(&scratch).unwrap();
    std::fs::write(
        scratch.join("new_astronaut.body.yaml"),
        readme_block("scratch/new_astronaut.body.yaml"),
    )
    .unwrap();
    let task = readme_block("scratch/new_task.yaml");
    std::fs::write(scratch.join("new_task.yaml"), &task).unwrap();
    let run = |args: &[&str]| {
        let o = Command::new(env!("CARGO_BIN_EXE_evasolve"))
            .args(args)
            .current_dir(dir.path())
            .output()
            .unwrap();
        assert!(o.status.success(), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8_lossy(&o.stdout).into_owned()
    };
    run(&[
        "model",
        "scratch/new_astronaut.body.yaml",
        "-o",
        "scratch/new_astronaut.urdf",
    ]);
    let near = "ankle=20deg,knee=45deg,hip=-50deg,shoulder=45deg,elbow=110deg,wrist=-20deg";
    run(&["pose", "scratch/new_astronaut.urdf", "--set", near]);
    let out = run(&[
        "reach",
        "scratch/new_astronaut.urdf",
        "--frame",
        "hand_com",
        "--to",
        "0.65,1.3,0",
        "--rows",
        "x,y",
        "--near",
        near,
    ]);
    let initial = out.lines().find(|l| l.starts_with("initial:")).unwrap();
    assert!(
        task.contains(initial),
        "{WALKTHROUGH}'s task does not hold what reach prints now: {initial}"
    );
    let page = std::fs::read_to_string(root().join(WALKTHROUGH)).unwrap();
    assert!(page.contains(initial), "{WALKTHROUGH}'s reach output is stale");
    let solved = run(&["solve", "scratch/new_task.yaml", "-o", "scratch/results"]);
    assert!(solved.contains("largest path error"), "{solved}");
    assert!(!solved.contains("LIMIT"), "a joint limit is broken: {solved}");
}

#[test]
fn reach_returns_the_near_posture_when_it_already_reaches() {
    // The paper's initial posture puts hand_com at a point; asked for that point from there,
    // reach must answer that posture (the nearest one) and not wander along the null space.
    let q = [21.0f64, 47.0, -52.0, 44.0, 130.0, -28.0].map(f64::to_radians);
    let (x, y) = emu_hand_com(q);
    let to = format!("{x},{y},0");
    let near = "ankle=21deg,knee=47deg,hip=-52deg,shoulder=44deg,elbow=130deg,wrist=-28deg";
    let (code, v, err) = reach_json(&[
        "robots/astronaut_emu.urdf",
        "--frame",
        "hand_com",
        "--to",
        &to,
        "--rows",
        "x,y",
        "--near",
        near,
    ]);
    assert_eq!(code, 0, "{err}");
    for (k, name) in ["ankle", "knee", "hip", "shoulder", "elbow", "wrist"]
        .iter()
        .enumerate()
    {
        let got = v["joints"][name].as_f64().unwrap();
        assert!((got - q[k]).abs() < 1e-9, "{name}: {got} vs {}", q[k]);
    }
    // A target 5 cm away from a posture well inside the limits is reached by a posture a few
    // degrees away, not by a distant one.
    let near2 = "ankle=10deg,knee=40deg,hip=-40deg,shoulder=60deg,elbow=90deg,wrist=0deg";
    let q2 = [10.0f64, 40.0, -40.0, 60.0, 90.0, 0.0].map(f64::to_radians);
    let (x2, y2) = emu_hand_com(q2);
    let to2 = format!("{},{},0", x2 + 0.03, y2 - 0.04);
    let (code, v, _) = reach_json(&[
        "robots/astronaut_emu.urdf",
        "--frame",
        "hand_com",
        "--to",
        &to2,
        "--rows",
        "x,y",
        "--near",
        near2,
    ]);
    assert_eq!(code, 0);
    let moved: f64 = ["ankle", "knee", "hip", "shoulder", "elbow", "wrist"]
        .iter()
        .enumerate()
        .map(|(k, n)| (v["joints"][n].as_f64().unwrap() - q2[k]).powi(2))
        .sum::<f64>()
        .sqrt();
    assert!(moved.to_degrees() < 10.0, "moved {} deg", moved.to_degrees());
}
