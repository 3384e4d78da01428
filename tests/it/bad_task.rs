//! `evasolve solve` on task files with one mistake each (tests/bad_inputs/task_*.yaml): exit code
//! 2, one stderr line `error: FILE: PLACE: what is wrong`, no panic, and nothing written.

use crate::common;

use common::{evasolve, files_under, root};

/// Runs `evasolve solve tests/bad_inputs/NAME -o TMPDIR` and checks what every bad input must
/// give; returns the one stderr line without its `error: ` prefix.
fn refused(name: &str) -> String {
    let task = format!("tests/bad_inputs/{name}");
    assert!(root().join(&task).exists(), "{task} is missing");
    let tmp = tempfile::tempdir().unwrap();
    let o = evasolve()
        .args(["solve", &task, "-o", tmp.path().to_str().unwrap()])
        .output()
        .expect("runs evasolve");
    let stderr = String::from_utf8_lossy(&o.stderr).to_string();
    let stdout = String::from_utf8_lossy(&o.stdout).to_string();
    assert_eq!(o.status.code(), Some(2), "{task}: stdout {stdout} stderr {stderr}");
    assert!(!stderr.contains("panicked"), "{task}: {stderr}");
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 1, "{task}: not one line:\n{stderr}");
    let line = lines[0]
        .strip_prefix("error: ")
        .unwrap_or_else(|| panic!("{task}: {stderr}"));
    assert!(stdout.is_empty(), "{task}: printed {stdout}");
    let left = files_under(tmp.path());
    assert!(left.is_empty(), "{task}: left {left:?}");
    line.to_string()
}

/// The message starts with the task file and then `place`.
fn at(line: &str, name: &str, place: &str) {
    let head = format!("tests/bad_inputs/{name}: {place}: ");
    assert!(line.starts_with(&head), "expected '{head}...', got '{line}'");
}

#[test]
fn unknown_top_level_key() {
    let name = "task_unknown_top_level_key.yaml";
    let line = refused(name);
    at(&line, name, "line 5, column 1");
    assert!(line.contains("unknown field `durations`"), "{line}");
}

#[test]
fn unknown_key_inside_path() {
    let name = "task_unknown_path_key.yaml";
    let line = refused(name);
    at(&line, name, "line 9, column 3");
    assert!(line.contains("path: unknown field `radious`"), "{line}");
    assert!(line.contains("`radius`"), "{line}");
}

#[test]
fn unknown_key_inside_redundancy() {
    let name = "task_unknown_redundancy_key.yaml";
    let line = refused(name);
    at(&line, name, "line 13, column 3");
    assert!(line.contains("redundancy: unknown field `gain`"), "{line}");
}

#[test]
fn duration_of_the_wrong_type() {
    let name = "task_duration_not_a_number.yaml";
    let line = refused(name);
    at(&line, name, "line 4, column 11");
    assert!(line.contains("duration: 'abc' is not a number"), "{line}");
}

#[test]
fn unknown_joint_in_initial_with_a_suggestion() {
    let name = "task_unknown_initial_joint.yaml";
    let line = refused(name);
    at(&line, name, "line 11, key 'elbw'");
    assert!(
        line.contains("joint 'elbw'") && line.contains("(did you mean 'elbow'?)"),
        "{line}"
    );
}

#[test]
fn unknown_end_effector_with_a_suggestion() {
    let name = "task_unknown_end_effector.yaml";
    let line = refused(name);
    at(&line, name, "line 3, key 'end_effector'");
    assert!(
        line.contains("no link 'hand_comm'") && line.contains("(did you mean 'hand_com'?)"),
        "{line}"
    );
}

#[test]
fn negative_duration() {
    let name = "task_negative_duration.yaml";
    let line = refused(name);
    at(&line, name, "line 4, key 'duration'");
    assert!(line.contains("duration must be positive, not -2"), "{line}");
}

#[test]
fn zero_rate() {
    let name = "task_zero_rate.yaml";
    let line = refused(name);
    at(&line, name, "line 5, key 'rate'");
    assert!(line.contains("rate must be a positive number, not 0"), "{line}");
}

#[test]
fn zero_radius() {
    let name = "task_zero_radius.yaml";
    let line = refused(name);
    at(&line, name, "line 9, key 'radius'");
    assert!(line.contains("radius must be positive, not 0"), "{line}");
}

#[test]
fn waypoint_too_far_for_the_spline() {
    let name = "task_waypoint_overflows.yaml";
    let line = refused(name);
    at(&line, name, "line 6, key 'path'");
    assert!(line.contains("is not a finite number"), "{line}");
}

#[test]
fn end_effector_on_the_root_link() {
    let name = "task_end_effector_on_root.yaml";
    let line = refused(name);
    at(&line, name, "line 3, key 'end_effector'");
    assert!(
        line.contains("'foot' is fixed to the base: no joint moves it"),
        "{line}"
    );
}

#[test]
fn path_out_of_reach() {
    let name = "task_out_of_reach.yaml";
    let line = refused(name);
    // The hand starts 1.38 m from the ankle and the chain reaches 2.2357 m: a minimum-jerk line
    // of 5 m over 2 s crosses that sphere a little after t = 0.7 s.
    let place = line
        .strip_prefix(&format!("tests/bad_inputs/{name}: t = "))
        .unwrap_or_else(|| panic!("{line}"));
    let t: f64 = place.split(' ').next().unwrap().parse().unwrap();
    assert!(t > 0.5 && t < 1.0, "{line}");
    assert!(
        line.contains("out of reach") && line.contains("2.2357 m at most"),
        "{line}"
    );
}

#[test]
fn singular_start_of_the_astronaut() {
    let name = "task_singular_start.yaml";
    let line = refused(name);
    at(&line, name, "t = 0.0000 s");
    assert!(
        line.contains("singular posture (smallest singular value 0.00e0)"),
        "{line}"
    );
    assert!(line.contains("method: damped"), "{line}");
}

#[test]
fn singular_start_of_the_stretched_arm() {
    let name = "task_singular_stretched_arm.yaml";
    let line = refused(name);
    at(&line, name, "t = 0.0000 s");
    assert!(line.contains("singular posture"), "{line}");
}

#[test]
fn unknown_path_kind() {
    let name = "task_unknown_path_kind.yaml";
    let line = refused(name);
    at(&line, name, "line 8, key 'kind'");
    assert!(line.contains("unknown path kind 'spiral'"), "{line}");
}

#[test]
fn unknown_redundancy_method() {
    let name = "task_unknown_redundancy_method.yaml";
    let line = refused(name);
    at(&line, name, "line 12, key 'method'");
    assert!(line.contains("unknown redundancy method 'pseudo-inverse'"), "{line}");
}

#[test]
fn unknown_task_space_row() {
    let name = "task_unknown_task_space_row.yaml";
    let line = refused(name);
    at(&line, name, "line 10, key 'task_space'");
    assert!(line.contains("unknown task-space row 'rw'"), "{line}");
}

#[test]
fn weights_without_the_weighted_method() {
    let name = "task_weights_without_weighted.yaml";
    let line = refused(name);
    at(&line, name, "line 13, key 'weights'");
    assert!(line.contains("'weights' needs method: weighted"), "{line}");
}

#[test]
fn missing_robot_file() {
    let line = refused("task_missing_robot.yaml");
    assert!(
        line.contains("no_such_robot.urdf") && line.contains("does not exist"),
        "{line}"
    );
}

#[test]
fn missing_robot_file_names_the_task_and_the_key() {
    let name = "task_missing_robot.yaml";
    let line = refused(name);
    at(&line, name, "line 2, key 'robot'");
}

#[test]
fn negative_max_path_error() {
    let name = "task_negative_max_path_error.yaml";
    let line = refused(name);
    at(&line, name, "line 11, key 'max_path_error'");
}

#[test]
fn samples_file_with_a_bad_header() {
    let line = refused("task_samples_bad_header.yaml");
    assert!(
        line.starts_with("tests/bad_inputs/task_samples_bad_header.csv: line 1: header is 'time,x,y'"),
        "{line}"
    );
}

#[test]
fn samples_file_that_does_not_start_at_the_hand() {
    let line = refused("task_samples_off_start.yaml");
    assert!(
        line.starts_with(
            "tests/bad_inputs/task_samples_off_start.csv: line 2: the first sample [0.5000, 1.2000, 0.0000]"
        ),
        "{line}"
    );
}

#[test]
fn more_task_rows_than_joints_on_the_chain() {
    let name = "task_more_rows_than_joints.yaml";
    let line = refused(name);
    at(&line, name, "line 11, key 'task_space'");
    // Waist, shoulder pitch and roll, elbow, wrist; the finger copies the wrist.
    assert!(
        line.contains(
            "the chain from the root 'pelvis' to the end-effector 'right_finger_link' has 5 joints for 6 task rows"
        ),
        "{line}"
    );
    assert!(!line.contains("singular") && !line.contains("method: damped"), "{line}");
}

#[test]
fn initial_value_in_radians_meant_as_degrees() {
    let name = "task_initial_outside_limits.yaml";
    let line = refused(name);
    at(&line, name, "line 6, key 'knee'");
    assert!(
        line.contains("'knee' is 2692.9 deg, outside its limits [0.0, 120.0] deg"),
        "{line}"
    );
    assert!(line.contains("write `47 deg`"), "{line}");
}

#[test]
fn initial_value_just_outside_the_limits() {
    let name = "task_initial_just_outside_limits.yaml";
    let line = refused(name);
    at(&line, name, "line 10, key 'hip'");
    assert!(
        line.contains("'hip' is 0.5 deg, outside its limits [-70.0, 0.0] deg"),
        "{line}"
    );
    // A value given in degrees needs no advice about degrees.
    assert!(!line.contains("write"), "{line}");
}

#[test]
fn circle_in_a_plane_the_task_does_not_control() {
    let name = "task_plane_outside_task_space.yaml";
    let line = refused(name);
    at(&line, name, "line 10, key 'plane'");
    // The circle of radius 0.075 m spans 0.15 m along its first axis, z.
    assert!(
        line.contains("moves the end-effector along z by up to 0.1500 m")
            && line.contains("task_space [x, y] does not control 'z'"),
        "{line}"
    );
}

#[test]
fn line_along_an_axis_the_task_does_not_control() {
    let name = "task_line_along_uncontrolled_axis.yaml";
    let line = refused(name);
    at(&line, name, "line 9, key 'by'");
    assert!(
        line.contains("along z by up to 0.0500 m") && line.contains("does not control 'z'"),
        "{line}"
    );
}

#[test]
fn orientation_target_without_a_rotational_row() {
    let name = "task_orientation_without_rotational_row.yaml";
    let line = refused(name);
    at(&line, name, "line 10, key 'rotate'");
    assert!(
        line.contains("turns the end-effector about z by up to 20.000 deg")
            && line.contains("task_space [x, y, z] does not control 'rz'"),
        "{line}"
    );
}

#[test]
fn duration_given_in_hertz() {
    let name = "task_duration_in_hertz.yaml";
    let line = refused(name);
    at(&line, name, "line 4, key 'duration'");
    assert!(
        line.ends_with("'duration' is given with a rate; it takes a time (s, ms, min) or a plain number (seconds)"),
        "{line}"
    );
}

#[test]
fn grasp_mass_given_in_degrees() {
    let name = "task_grasp_mass_in_degrees.yaml";
    let line = refused(name);
    at(&line, name, "line 15, key 'mass'");
    assert!(
        line.ends_with("'mass' is given with an angle; it takes a mass (kg, g) or a plain number (kilograms)"),
        "{line}"
    );
}

#[test]
fn unknown_time_unit_lists_the_time_units() {
    let name = "task_unknown_time_unit.yaml";
    let line = refused(name);
    at(&line, name, "line 7, column 46");
    assert!(
        line.ends_with("path.period: unknown unit 'sec' in '20 sec' ('period' takes a time (s, ms, min) or a plain number (seconds))"),
        "{line}"
    );
    // Only the units of a time.
    for other in ["deg", "mm", "Hz"] {
        assert!(!line.contains(other), "{line}");
    }
}

#[test]
fn tab_in_the_indentation() {
    let name = "task_tab_indentation.yaml";
    let line = refused(name);
    at(&line, name, "line 8, column 1");
    assert!(
        line.ends_with("YAML indentation cannot use tabs: indent with spaces"),
        "{line}"
    );
}

#[test]
fn every_bad_task_file_is_exercised() {
    // A new file in tests/bad_inputs/ needs a test here.
    let src = std::fs::read_to_string(root().join("tests/it/bad_task.rs")).unwrap();
    let mut names: Vec<String> = std::fs::read_dir(root().join("tests/bad_inputs"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with("task_") && n.ends_with(".yaml"))
        .collect();
    names.sort();
    assert!(names.len() >= 20, "{names:?}");
    for n in &names {
        assert!(src.contains(&format!("\"{n}\"")), "{n} has no test");
    }
}

#[test]
fn a_failed_solve_leaves_earlier_results_alone() {
    let tmp = tempfile::tempdir().unwrap();
    let (csv, json) = (tmp.path().join("trajectory.csv"), tmp.path().join("summary.json"));
    std::fs::write(&csv, "earlier trajectory\n").unwrap();
    std::fs::write(&json, "{\"earlier\": true}\n").unwrap();
    for name in [
        "task_out_of_reach.yaml",
        "task_singular_start.yaml",
        "task_zero_rate.yaml",
    ] {
        let o = evasolve()
            .args(["solve", &format!("tests/bad_inputs/{name}"), "-o"])
            .arg(tmp.path())
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "{name}");
    }
    assert_eq!(std::fs::read_to_string(&csv).unwrap(), "earlier trajectory\n");
    assert_eq!(std::fs::read_to_string(&json).unwrap(), "{\"earlier\": true}\n");
    assert_eq!(files_under(tmp.path()).len(), 2);
}

#[test]
fn capacity_for_an_unknown_joint() {
    let name = "task_capacity_unknown_joint.yaml";
    let line = refused(name);
    at(&line, name, "line 11, key 'kneee'");
    assert!(
        line.ends_with(
            "capacity for 'kneee', which is not a degree of freedom of 'astronaut_emu' (did you mean 'knee'?)"
        ),
        "{line}"
    );
}

#[test]
fn capacity_in_a_crew_file_for_an_unknown_joint_names_the_crew_file() {
    let line = refused("task_crew_file_unknown_joint.yaml");
    assert!(
        line.starts_with("tests/bad_inputs/crew_unknown_joint.yaml: line 3, key 'shoulder_pitch': "),
        "{line}"
    );
    assert!(line.contains("(did you mean 'shoulder'?)"), "{line}");
}

#[test]
fn capacity_with_the_lower_bound_above_the_upper() {
    let name = "task_capacity_lower_above_upper.yaml";
    let line = refused(name);
    at(&line, name, "line 11, key 'knee'");
    assert!(
        line.ends_with("joint 'knee': lower bound 65.1 N m is above the upper bound -41.5 N m"),
        "{line}"
    );
}

#[test]
fn capacity_angles_that_do_not_increase() {
    let name = "task_capacity_angles_not_increasing.yaml";
    let line = refused(name);
    at(&line, name, "line 10, key 'elbow'");
    assert!(
        line.ends_with("joint 'elbow': angles must increase: entry 3 is not above entry 2"),
        "{line}"
    );
}

#[test]
fn capacity_that_is_not_finite() {
    let name = "task_capacity_not_finite.yaml";
    let line = refused(name);
    at(&line, name, "line 10, key 'wrist'");
    assert!(line.ends_with("joint 'wrist': a bound is not finite"), "{line}");
}

#[test]
fn suit_table_of_the_wrong_length() {
    let name = "task_suit_table_wrong_length.yaml";
    let line = refused(name);
    at(&line, name, "line 10, key 'knee'");
    assert!(
        line.ends_with("joint 'knee': the torque table has 2 torques for 3 angles; give one per angle"),
        "{line}"
    );
}

#[test]
fn suit_damping_that_is_not_finite() {
    let name = "task_suit_not_finite.yaml";
    let line = refused(name);
    at(&line, name, "line 10, key 'elbow'");
    assert!(line.ends_with("joint 'elbow': damping is not finite"), "{line}");
}
