//! A robot file with warnings (here non-physical inertias) loads and computes; every command
//! prints the warnings on stderr and lists them in its JSON, and `--strict` refuses the file.

use crate::common;

use common::{evasolve, root};

const ROBOT: &str = "tests/urdf_quirks/dummy_root_inertia.urdf";

fn stderr(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).to_string()
}

#[test]
fn commands_warn_list_and_refuse_under_strict() {
    // inspect: two warnings (the dummy root and the antenna), exit 0; JSON lists them.
    let o = evasolve().args(["inspect", ROBOT, "--json"]).output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let warned: Vec<String> = stderr(&o).lines().map(String::from).collect();
    assert_eq!(warned.len(), 2, "{warned:?}");
    assert!(warned[0].starts_with(&format!("warning: {ROBOT}: link 'base' (line 6): inertia tensor")));
    assert!(warned[1].contains("link 'antenna' (line 15)"), "{warned:?}");
    let json: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let list = json["warnings"].as_array().unwrap();
    assert_eq!(list.len(), 2);
    assert_eq!(list[1]["kind"], "non_physical_inertia");
    assert_eq!(list[1]["line"], 15);
    // --strict: the first warning is the error, exit 2, nothing on stdout.
    for args in [
        vec!["inspect", ROBOT, "--strict"],
        vec!["dynamics", ROBOT, "motion.csv", "--strict"],
    ] {
        let o = evasolve().args(&args).output().unwrap();
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert_eq!(stderr(&o).lines().count(), 1);
        assert!(
            stderr(&o).starts_with(&format!("error: {ROBOT}: link 'base' (line 6): ")),
            "{}",
            stderr(&o)
        );
        assert!(o.stdout.is_empty());
    }
    // A task on the robot: solved with the warnings printed and kept in summary.json.
    let dir = tempfile::tempdir().unwrap();
    let task = dir.path().join("turn.yaml");
    std::fs::write(
        &task,
        format!(
            "robot: {}\nend_effector: antenna\nduration: 1\nrate: 50\n\
             path: {{ kind: line, by: [0, 0, 0], rotate: [0, 0, 0.3] }}\ntask_space: [rz]\n",
            root().join(ROBOT).display()
        ),
    )
    .unwrap();
    let out = dir.path().join("out");
    let o = evasolve()
        .args([
            "solve",
            task.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--no-animation",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        stderr(&o).lines().filter(|l| l.starts_with("warning: ")).count(),
        2,
        "{}",
        stderr(&o)
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["robot_warnings"].as_array().unwrap().len(), 2);
    let o = evasolve()
        .args([
            "solve",
            task.to_str().unwrap(),
            "-o",
            dir.path().join("strict").to_str().unwrap(),
            "--strict",
        ])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(!dir.path().join("strict").exists());
}
