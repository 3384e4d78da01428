//! How `solve` writes its files: the trajectory streamed to disk during the solve is exactly the
//! library's CSV, a run that fails part-way leaves nothing behind (not even the folders it made),
//! and a second run replaces the first one's files without leaving anything aside.

use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::process::Command;

use crate::common;

use common::{evasolve, files_under, root};

use evasolve::report::trajectory_csv;
use evasolve::solve::{solve, solve_observed};

fn solve_cli(task: &Path, out: &Path) -> std::process::Output {
    evasolve()
        .args(["solve"])
        .arg(task)
        .arg("-o")
        .arg(out)
        .output()
        .expect("runs evasolve")
}

/// The paper's task at `rate` samples per second, in `dir`, with the robot path made absolute.
fn paper_task_at(dir: &Path, rate: u32) -> PathBuf {
    let text = std::fs::read_to_string(root().join("tasks/spartan_circle.yaml")).unwrap();
    assert!(text.contains("rate: 100 "), "the bundled task's rate line changed");
    let text = text
        .replace("rate: 100 ", &format!("rate: {rate} "))
        .replace("../robots", &root().join("robots").display().to_string());
    let path = dir.join(format!("circle_{rate}.yaml"));
    std::fs::write(&path, text).unwrap();
    path
}

const TWO_LINK: &str = r#"<?xml version="1.0"?>
<robot name="two">
  <link name="base"/>
  <link name="upper"><inertial><origin xyz="0.5 0 0"/><mass value="1"/><inertia ixx="0.01" iyy="0.08" izz="0.08" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="fore"><inertial><origin xyz="0.5 0 0"/><mass value="1"/><inertia ixx="0.01" iyy="0.08" izz="0.08" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="tip"/>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="100" velocity="10"/></joint>
  <joint name="elbow" type="revolute"><parent link="upper"/><child link="fore"/><origin xyz="1 0 0"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="100" velocity="10"/></joint>
  <joint name="tip_joint" type="fixed"><parent link="fore"/><child link="tip"/><origin xyz="1 0 0"/></joint>
</robot>
"#;

#[test]
fn the_streamed_trajectory_is_the_library_csv_byte_for_byte() {
    let tmp = tempfile::tempdir().unwrap();
    // 1 kHz: 20,001 rows, many blocks through the writing thread.
    let task_path = paper_task_at(tmp.path(), 1000);
    let out = tmp.path().join("out");
    let o = solve_cli(&task_path, &out);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let written = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
    let task = evasolve::task::load(&task_path).unwrap();
    let expected = trajectory_csv(&task, &solve(&task).unwrap());
    assert_eq!(written.lines().count(), 20_002);
    assert!(written == expected, "the streamed file differs from trajectory_csv");
}

#[test]
fn the_observer_sees_every_sample_once_in_order_as_it_is_solved() {
    let tmp = tempfile::tempdir().unwrap();
    let task = evasolve::task::load(&paper_task_at(tmp.path(), 130)).unwrap();
    let mut seen = Vec::new();
    let sol = solve_observed(&task, &mut |sol, rows| {
        // Every sample of the block is already solved when the block is handed over.
        assert_eq!(sol.len(), rows.end);
        seen.push(rows);
        ControlFlow::Continue(())
    })
    .unwrap();
    assert!(seen.len() > 5, "{} blocks", seen.len());
    let mut next = 0;
    for r in &seen {
        assert_eq!(r.start, next, "blocks {seen:?}");
        assert!(r.end > r.start);
        next = r.end;
    }
    assert_eq!(next, sol.len());
    // Observing changes nothing.
    let plain = solve(&task).unwrap();
    assert_eq!(plain.q, sol.q);
    assert_eq!(plain.tau, sol.tau);

    // An observer that says stop ends the solve there, with an error naming the time.
    let mut calls = 0;
    let stopped = solve_observed(&task, &mut |_, _| {
        calls += 1;
        if calls == 3 {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    });
    let message = stopped.unwrap_err().to_string();
    assert_eq!(calls, 3);
    assert!(message.contains("stopped") && message.contains("t = "), "{message}");
}

#[test]
fn a_solve_failing_part_way_leaves_no_file_and_no_folder() {
    let tmp = tempfile::tempdir().unwrap();
    // Heavy damping and no feedback: the hand falls behind the line until, after several
    // hundred samples have gone to the writing thread, the path error passes its bound.
    let task = drifting_task(tmp.path());
    let before = files_under(tmp.path());
    let o = solve_cli(&task, &tmp.path().join("new/nested/out"));
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    let t: f64 = stderr
        .split("t = ")
        .nth(1)
        .and_then(|s| s.split(' ').next())
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("no time in {stderr}"));
    assert!(t > 0.3, "fails at t = {t} s, before the first block was streamed");
    assert_eq!(files_under(tmp.path()), before, "{stderr}");
}

#[test]
fn a_second_run_replaces_the_first_and_leaves_nothing_aside() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    for rate in [200, 50] {
        let task_path = paper_task_at(tmp.path(), rate);
        let o = solve_cli(&task_path, &out);
        assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
        let written = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
        assert_eq!(written.lines().count(), 20 * rate as usize + 2, "rate {rate}");
    }
    let hidden: Vec<PathBuf> = files_under(&out)
        .into_iter()
        .filter(|p| p.file_name().is_some_and(|n| n.to_string_lossy().starts_with('.')))
        .collect();
    assert!(hidden.is_empty(), "left behind: {hidden:?}");
}

#[test]
fn rate_on_the_command_line_replaces_the_task_rate() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let o = evasolve()
        .args(["solve", "tasks/spartan_circle.yaml", "--rate", "1000", "-o"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let written = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
    // The same as the task file written at 1 kHz, byte for byte.
    let task = evasolve::task::load(&paper_task_at(tmp.path(), 1000)).unwrap();
    assert_eq!(task.substeps, 1);
    assert!(written == trajectory_csv(&task, &solve(&task).unwrap()));

    // Numbers that are not a rate get evasolve's one-line error; what is not a number at all
    // gets the argument parser's (with its hint to try --help).
    for (bad, one_line) in [("0", true), ("-5", true), ("nan", true), ("inf", true), ("fast", false)] {
        let o = evasolve()
            .args(["solve", "tasks/spartan_circle.yaml", "-o"])
            .arg(tmp.path().join("bad"))
            .arg(format!("--rate={bad}"))
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "--rate {bad}: {stderr}");
        if one_line {
            assert_eq!(stderr.lines().count(), 1, "--rate {bad}: {stderr}");
        }
        assert!(
            stderr.starts_with("error: ") && stderr.contains("rate"),
            "--rate {bad}: {stderr}"
        );
        assert!(!tmp.path().join("bad").exists(), "--rate {bad}");
    }
}

/// Writes the two-link arm and the drifting task (which fails at t = 0.448 s) into `dir`.
fn drifting_task(dir: &Path) -> PathBuf {
    std::fs::write(dir.join("two.urdf"), TWO_LINK).unwrap();
    let task = dir.join("drift.yaml");
    std::fs::write(
        &task,
        "robot: two.urdf\nend_effector: tip\nduration: 2\nrate: 1000\n\
         initial: { shoulder: -0.5, elbow: 1.0 }\npath: { kind: line, to: [1.2, 0.8, 0] }\n\
         task_space: [x, y]\nredundancy: { method: damped, damping: 0.5, threshold: 10 }\n\
         feedback: 0\nmax_path_error: 0.02\n",
    )
    .unwrap();
    task
}

#[test]
fn a_failing_run_removes_only_the_folders_it_made_even_through_dot_dot() {
    let tmp = tempfile::tempdir().unwrap();
    let task = drifting_task(tmp.path());
    std::fs::create_dir(tmp.path().join("existing")).unwrap();
    let before = files_under(tmp.path());
    // `new` is made on the way and must go; `existing` was there and must stay.
    let out = tmp.path().join("new/../existing/sub");
    let o = solve_cli(&task, &out);
    assert_eq!(o.status.code(), Some(2), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(files_under(tmp.path()), before);
}

#[test]
fn a_run_failing_after_the_solve_puts_no_file_in_place() {
    // A file where the plots folder should be: the solve succeeds, drawing the plots fails, and
    // neither the trajectory nor the summary may appear (all files are committed together).
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    std::fs::create_dir(&out).unwrap();
    std::fs::write(out.join("plots"), "in the way").unwrap();
    let o = solve_cli(&root().join("tasks/spartan_circle.yaml"), &out);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(stderr.contains("plots"), "{stderr}");
    assert_eq!(files_under(&out), vec![out.join("plots")]);

    // A folder where trajectory.csv should be: renaming it into place fails; nothing else lands.
    std::fs::remove_file(out.join("plots")).unwrap();
    std::fs::create_dir_all(out.join("trajectory.csv/inside")).unwrap();
    let o = solve_cli(&root().join("tasks/spartan_circle.yaml"), &out);
    assert_eq!(o.status.code(), Some(2), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(
        files_under(&out),
        vec![out.join("trajectory.csv"), out.join("trajectory.csv/inside")]
    );
}

#[test]
fn rates_too_small_to_have_a_period_are_refused() {
    for (args, place) in [(vec!["--rate=1e-310"], "--rate"), (vec!["--rate=1e7"], "--rate")] {
        let tmp = tempfile::tempdir().unwrap();
        let o = evasolve()
            .args(["solve", "tasks/spartan_circle.yaml", "-o"])
            .arg(tmp.path().join("out"))
            .args(&args)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {stderr}");
        assert_eq!(stderr.lines().count(), 1, "{args:?}: {stderr}");
        assert!(stderr.starts_with(&format!("error: {place}: ")), "{args:?}: {stderr}");
        assert!(!stderr.contains("NaN"), "{args:?}: {stderr}");
    }
}

/// Ctrl-C or SIGTERM in the middle of a long solve: the partly written trajectory and the folders
/// the run made are removed, and the exit code says interrupted.
#[cfg(unix)]
#[test]
fn an_interrupted_solve_leaves_nothing_behind() {
    for signal in ["-INT", "-TERM"] {
        let tmp = tempfile::tempdir().unwrap();
        let out = tmp.path().join("new/out");
        let child = evasolve()
            .args(["solve", "tasks/spartan_circle.yaml", "--rate", "100000", "-o"])
            .arg(&out)
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        // Wait until the trajectory is being written.
        let started = std::time::Instant::now();
        let writing = || {
            std::fs::read_dir(&out)
                .map(|d| {
                    d.flatten()
                        .any(|e| e.file_name().to_string_lossy().starts_with(".trajectory"))
                })
                .unwrap_or(false)
        };
        while !writing() {
            assert!(started.elapsed().as_secs() < 30, "the trajectory never appeared");
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
        // The shell's own `kill`, so no separate program is needed.
        let killed = Command::new("sh")
            .arg("-c")
            .arg(format!("kill {signal} {}", child.id()))
            .status()
            .unwrap();
        assert!(killed.success());
        let o = child.wait_with_output().unwrap();
        assert_eq!(
            o.status.code(),
            Some(130),
            "{signal}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        assert!(
            files_under(tmp.path()).is_empty(),
            "{signal}: {:?}",
            files_under(tmp.path())
        );
    }
}

#[test]
fn a_folder_that_cannot_be_made_takes_away_those_made_before_it() {
    // `new` can be made, a 300-character name under it cannot (ext4 allows 255): the run stops
    // before solving and `new` goes too.
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("new").join("x".repeat(300)).join("out");
    let o = solve_cli(&root().join("tasks/spartan_circle.yaml"), &out);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("cannot create the folder"), "{stderr}");
    assert!(files_under(tmp.path()).is_empty(), "{:?}", files_under(tmp.path()));
}
