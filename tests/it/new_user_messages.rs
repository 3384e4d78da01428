//! What a new user trips on, each said plainly (exit 2, one line naming the file and place):
//! a row no joint moves, a URDF given as a task and a task given as a URDF, a key given twice,
//! a misspelt word, absurd numbers, a massless link with inertia, a `;`-separated CSV, and the
//! `limits: keep` hint under `limits: report`.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn evasolve(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_evasolve"))
        .args(args)
        .current_dir(root())
        .output()
        .unwrap()
}

/// The one-line error of a refused command (exit 2).
fn refused(args: &[&str]) -> String {
    let out = evasolve(args);
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(2), "evasolve {args:?}:\n{err}");
    assert!(!err.contains("panicked"), "{err}");
    err
}

/// The bundled move-then-hold task with `from` replaced by `to`, written in `dir`.
fn edited(dir: &Path, from: &str, to: &str) -> PathBuf {
    let text = std::fs::read_to_string(root().join("tasks/payload_move_hold.yaml"))
        .unwrap()
        .replace("../robots/", &format!("{}/robots/", root().display()));
    assert!(text.contains(from), "{from}");
    let path = dir.join("edited.yaml");
    std::fs::write(&path, text.replace(from, to)).unwrap();
    path
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn a_row_no_joint_moves_is_named_not_called_singular() {
    let tmp = tempfile::tempdir().unwrap();
    // The sagittal astronaut's joints all turn about z: nothing moves the hand along z.
    let task = edited(tmp.path(), "task_space: [x, y]", "task_space: [x, y, z]");
    let err = refused(&["solve", s(&task), "-o", s(&tmp.path().join("out"))]);
    assert!(
        err.contains("no joint of the chain") && err.contains("along z"),
        "{err}"
    );
    assert!(err.contains("task_space") && !err.contains("singular"), "{err}");
}

#[test]
fn a_urdf_given_to_solve_and_a_task_given_to_inspect_say_which_command_takes_them() {
    let err = refused(&["solve", "robots/astronaut_emu.urdf"]);
    assert!(
        err.contains("looks like a URDF") && err.contains("inspect") && err.contains("robot:"),
        "{err}"
    );
    assert!(!err.contains("expected struct"), "{err}");
    let err = refused(&["inspect", "tasks/spartan_circle.yaml"]);
    assert!(
        err.contains("looks like a task file") && err.contains("evasolve solve"),
        "{err}"
    );
    assert!(!err.contains("malformed XML"), "{err}");
    let err = refused(&["pose", "robots/astronaut_emu.body.yaml"]);
    assert!(
        err.contains("looks like a body file") && err.contains("evasolve model"),
        "{err}"
    );
}

#[test]
fn a_key_given_twice_is_reported_at_its_own_line() {
    let tmp = tempfile::tempdir().unwrap();
    let task = edited(tmp.path(), "rate: 100\n", "rate: 100\ntask_space: [x]\n");
    let line = std::fs::read_to_string(&task)
        .unwrap()
        .lines()
        .position(|l| l.starts_with("task_space: [x, y]"))
        .unwrap()
        + 1;
    let err = refused(&["solve", s(&task)]);
    assert!(
        err.contains(&format!("line {line}:")) && err.contains("'task_space' is given twice"),
        "{err}"
    );
}

#[test]
fn every_word_valued_key_says_did_you_mean() {
    let tmp = tempfile::tempdir().unwrap();
    for (from, to, want) in [
        ("kind: waypoints", "kind: waypoint", "did you mean 'waypoints'?"),
        (
            "  kind: waypoints",
            "  end: clamped\n  kind: waypoints",
            "did you mean 'clamped-cubic'?",
        ),
        ("task_space: [x, y]", "task_space: [x, yy]", "did you mean 'y'?"),
        (
            "task_space: [x, y]",
            "task_space: [x, y]\nredundancy: { method: damp }",
            "did you mean 'damped'?",
        ),
        (
            "task_space: [x, y]",
            "task_space: [x, y]\nredundancy: { tasks: orderd }",
            "did you mean 'ordered'?",
        ),
        (
            "task_space: [x, y]",
            "task_space: [x, y]\nredundancy: { limits: kep }",
            "did you mean 'keep'?",
        ),
        (
            "task_space: [x, y]",
            "task_space: [x, y]\nacceleration: consistant",
            "did you mean 'consistent'?",
        ),
    ] {
        let task = edited(tmp.path(), from, to);
        let err = refused(&["solve", s(&task)]);
        assert!(err.contains(want), "{to}: {err}");
    }
    let body = std::fs::read_to_string(root().join("robots/astronaut_emu.body.yaml"))
        .unwrap()
        .replace("layout: sagittal", "layout: sagital");
    let path = tmp.path().join("body.yaml");
    std::fs::write(&path, body).unwrap();
    let err = refused(&["model", s(&path), "-o", s(&tmp.path().join("b.urdf"))]);
    assert!(err.contains("did you mean 'sagittal'?"), "{err}");
}

#[test]
fn absurd_numbers_are_printed_in_scientific_notation() {
    let tmp = tempfile::tempdir().unwrap();
    let task = edited(tmp.path(), "duration: 20", "duration: -1e300");
    let err = refused(&["solve", s(&task)]);
    assert!(err.contains("1e300") && !err.contains("0000000000000000000"), "{err}");
}

#[test]
fn a_massless_link_with_inertia_is_named_in_a_warning() {
    let tmp = tempfile::tempdir().unwrap();
    let urdf = r#"<robot name="r">
  <link name="base"/>
  <link name="ghost"><inertial><mass value="0"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <joint name="j" type="revolute"><parent link="base"/><child link="ghost"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>"#;
    let path = tmp.path().join("ghost.urdf");
    std::fs::write(&path, urdf).unwrap();
    let out = evasolve(&["inspect", s(&path)]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{err}");
    assert!(
        err.contains("warning") && err.contains("ghost") && err.contains("zero <mass>"),
        "{err}"
    );
}

#[test]
fn a_semicolon_separated_csv_names_its_separator() {
    let tmp = tempfile::tempdir().unwrap();
    let motion = tmp.path().join("motion.csv");
    std::fs::write(
        &motion,
        "time,q.ankle,q.knee,q.hip,q.shoulder,q.elbow,q.wrist\n0;0;0;0;0;0;0\n0.1;0;0;0;0;0;0\n",
    )
    .unwrap();
    let err = refused(&["dynamics", "robots/astronaut_emu.urdf", s(&motion)]);
    assert!(err.contains("separates its values with ';'"), "{err}");
    let samples = tmp.path().join("samples.csv");
    std::fs::write(&samples, "time;x;y;z\n0;0;0;0\n1;0.1;0;0\n").unwrap();
    let task = tmp.path().join("samples.yaml");
    let text = std::fs::read_to_string(edited(tmp.path(), "x", "x")).unwrap();
    let head: String = text
        .lines()
        .take_while(|l| !l.starts_with("path:"))
        .map(|l| format!("{l}\n"))
        .collect();
    std::fs::write(
        &task,
        format!("{head}path: {{ kind: samples, file: samples.csv }}\ntask_space: [x, y]\n"),
    )
    .unwrap();
    let err = refused(&["solve", s(&task)]);
    assert!(err.contains("separates its values with ';'"), "{err}");
}

#[test]
fn joint_limits_broken_under_report_suggest_limits_keep() {
    let tmp = tempfile::tempdir().unwrap();
    // The paper's circle leaves the EMU's joint ranges under the default `limits: report`.
    let out = evasolve(&[
        "solve",
        "tasks/spartan_circle.yaml",
        "-o",
        s(&tmp.path().join("o")),
        "--no-animation",
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("past its limits") && text.contains("set `limits: keep`"),
        "{text}"
    );
    let out = evasolve(&[
        "solve",
        "tasks/spartan_circle_keep.yaml",
        "-o",
        s(&tmp.path().join("k")),
        "--no-animation",
    ]);
    assert!(!String::from_utf8_lossy(&out.stdout).contains("set `limits: keep`"));
}
