//! Every mistake a person makes in a URDF gives exit code 2 and one line on stderr that names the
//! file, the link or joint (or the line), and the problem; and never a panic or a backtrace.
//!
//! The inputs are the `*.urdf` files in `tests/bad_inputs/`, one per mistake, each named for it.
//! The second half checks, through the library, URDF features that are easy to get wrong when
//! they are legal: mimic joints, continuous joints, links without `<inertial>`, effort 0.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Command;

use evasolve::multibody::model::{JointKind, JointRole, Model};

fn bad_input(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/bad_inputs")
        .join(name)
}

struct Run {
    code: Option<i32>,
    stdout: String,
    stderr: String,
}

fn inspect(path: &Path) -> Run {
    let out = Command::new(env!("CARGO_BIN_EXE_evasolve"))
        .arg("inspect")
        .arg(path)
        .env("RUST_BACKTRACE", "1")
        .output()
        .expect("the evasolve binary runs");
    Run {
        code: out.status.code(),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

/// Runs `inspect` on `path` and checks the error contract: exit 2, empty stdout, and stderr one
/// line `error: <path>: ...` holding every phrase of `must` (the element and the problem).
fn assert_refused(path: &Path, must: &[&str]) {
    let run = inspect(path);
    let shown = format!("stderr:\n{}\nstdout:\n{}", run.stderr, run.stdout);
    assert_eq!(run.code, Some(2), "{}: exit code should be 2\n{shown}", path.display());
    assert!(
        run.stdout.is_empty(),
        "{}: stdout should be empty\n{shown}",
        path.display()
    );
    assert!(
        !run.stderr.contains("panicked") && !run.stderr.to_lowercase().contains("backtrace"),
        "{}: a panic or backtrace reached the user\n{shown}",
        path.display()
    );
    assert!(
        run.stderr.ends_with('\n') && run.stderr.lines().count() == 1,
        "{}: stderr should be exactly one line\n{shown}",
        path.display()
    );
    let line = run.stderr.trim_end_matches('\n');
    assert!(
        line.starts_with("error: "),
        "{}: should start with 'error: '\n{shown}",
        path.display()
    );
    let file = path.display().to_string();
    assert!(
        line.contains(&file),
        "{}: the message should name the file\n{shown}",
        path.display()
    );
    for phrase in must {
        assert!(
            line.contains(phrase),
            "{}: the message should contain {phrase:?}\n{shown}",
            path.display()
        );
    }
}

/// One `#[test]` per file of `tests/bad_inputs/`, and the list of files, so that a file without
/// a case (or a case without a file) is noticed.
macro_rules! bad_urdf {
    ($($test:ident: $file:literal => [$($must:literal),+ $(,)?];)*) => {
        const CASES: &[&str] = &[$($file),*];
        $(
            #[test]
            fn $test() {
                assert_refused(&bad_input($file), &[$($must),+]);
            }
        )*
    };
}

bad_urdf! {
    malformed_xml_unclosed_tag: "malformed_xml_unclosed_tag.urdf"
        => ["line 16", "malformed XML", "<link name=\"arm\"> opened on line 5 is never closed", "</robot> found here"];
    unclosed_limit_in_joint: "unclosed_limit_in_joint.urdf"
        => ["line 12", "<limit> opened on line 11 is never closed", "</joint> found here"];
    spherical_joint: "spherical_joint.urdf"
        => ["joint 'ball' (line 7)", "'spherical' is not supported", "floating and planar are held fixed"];
    robot_without_name: "robot_without_name.urdf"
        => ["line 3", "<robot> has no name attribute"];
    joint_parent_link_missing: "joint_parent_link_missing.urdf"
        => ["joint 'shoulder' (line 6)", "parent link 'torso' does not exist"];
    joint_child_link_missing: "joint_child_link_missing.urdf"
        => ["joint 'shoulder' (line 10)", "child link 'upper_arm' does not exist"];
    link_with_two_parents: "link_with_two_parents.urdf"
        => ["link 'hand' (line 6)", "two parents", "'wrist_a'", "'wrist_b'"];
    joint_cycle: "joint_cycle.urdf"
        => ["link 'upper_arm' (line 6)", "cycle", "upper_arm -> forearm -> upper_arm"];
    joint_cycle_without_root: "joint_cycle_without_root.urdf"
        => ["link 'base' (line 5)", "cycle", "base -> arm -> hand -> base", "no root link"];
    several_root_links: "several_root_links.urdf"
        => ["several root links", "'base'", "'tool'"];
    duplicate_link_name: "duplicate_link_name.urdf"
        => ["link 'arm' (line 6)", "duplicate link name", "already defined on line 5"];
    duplicate_joint_name: "duplicate_joint_name.urdf"
        => ["joint 'shoulder' (line 13)", "duplicate joint name", "already defined on line 7"];
    negative_mass: "negative_mass.urdf"
        => ["link 'arm' (line 5)", "negative mass -2.5 kg"];
    nan_in_origin: "nan_in_origin.urdf"
        => ["joint 'shoulder' (line 6)", "<origin>", "NaN"];
    infinite_mass: "infinite_mass.urdf"
        => ["link 'arm' (line 5)", "<mass>", "inf", "not a finite number"];
    infinite_axis: "infinite_axis.urdf"
        => ["joint 'shoulder' (line 6)", "<axis>", "inf"];
    zero_axis: "zero_axis.urdf"
        => ["joint 'shoulder' (line 6)", "zero <axis>"];
    lower_limit_above_upper: "lower_limit_above_upper.urdf"
        => ["joint 'shoulder' (line 6)", "lower limit 1.5 is above upper limit -1.5"];
    revolute_without_limit: "revolute_without_limit.urdf"
        => ["joint 'shoulder' (line 7)", "revolute joint has no <limit>"];
    prismatic_without_limit: "prismatic_without_limit.urdf"
        => ["joint 'slide' (line 6)", "prismatic joint has no <limit>"];
    empty_robot: "empty_robot.urdf"
        => ["robot 'nothing_here' (line 3)", "empty robot", "no <link>"];
    top_element_not_robot: "top_element_not_robot.urdf"
        => ["line 3", "top element is <model>", "needs <robot>"];
    unknown_joint_type_typo: "unknown_joint_type_typo.urdf"
        => ["joint 'elbow' (line 6)", "unknown joint type 'revolut'", "did you mean 'revolute'"];
    number_that_is_not_a_number: "number_that_is_not_a_number.urdf"
        => ["link 'arm' (line 5)", "<mass>", "\"2,5\"", "not a number"];
    xacro_expression_not_expanded: "xacro_expression_not_expanded.urdf"
        => ["joint 'shoulder' (line 6)", "<origin> rpy", "xacro"];
    axis_with_two_numbers: "axis_with_two_numbers.urdf"
        => ["joint 'shoulder' (line 6)", "<axis>", "has 2 numbers, 3 expected"];
    joint_without_parent_element: "joint_without_parent_element.urdf"
        => ["joint 'shoulder' (line 6)", "no <parent> element"];
    inertial_without_mass: "inertial_without_mass.urdf"
        => ["link 'arm' (line 5)", "<inertial>", "no <mass> element"];
    limit_without_velocity: "limit_without_velocity.urdf"
        => ["joint 'shoulder' (line 6)", "<limit>", "no velocity attribute"];
    joint_joins_link_to_itself: "joint_joins_link_to_itself.urdf"
        => ["joint 'spin' (line 7)", "joins link 'arm' to itself"];
    mimic_cycle: "mimic_cycle.urdf"
        => ["joint 'a' (line 7)", "<mimic> joints form a cycle", "a mimics b mimics a"];
    negative_effort: "negative_effort.urdf"
        => ["joint 'shoulder' (line 6)", "effort -5 is negative"];
    link_without_name: "link_without_name.urdf"
        => ["line 5", "<link> has no name"];
    urdf_1_2_revolute_without_position_limits: "urdf_1_2_revolute_without_position_limits.urdf"
        => ["joint 'shoulder' (line 6)", "no lower limit", "continuous"];
}

#[test]
fn every_bad_input_has_a_case() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad_inputs");
    let files: BTreeSet<String> = std::fs::read_dir(&dir)
        .expect("tests/bad_inputs exists")
        .map(|e| e.expect("directory entry").file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".urdf"))
        .collect();
    let cases: BTreeSet<String> = CASES.iter().map(|c| c.to_string()).collect();
    assert_eq!(
        files, cases,
        "tests/bad_inputs/*.urdf and the cases of bad_urdf.rs differ"
    );
}

#[test]
fn missing_file() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let path = dir.path().join("no_such_robot.urdf");
    assert_refused(&path, &["no such file"]);
}

#[test]
fn unreadable_file() {
    use std::os::unix::fs::PermissionsExt;
    let dir = tempfile::tempdir().expect("temporary directory");
    let path = dir.path().join("locked.urdf");
    std::fs::copy(bad_input("zero_axis.urdf"), &path).expect("copy a URDF");
    std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o000)).expect("chmod 000");
    if std::fs::read(&path).is_ok() {
        // Root (and a process with CAP_DAC_OVERRIDE) reads a mode-000 file anyway.
        eprintln!(
            "unreadable_file: skipped the mode-000 sub-case: {} is still readable (running as root?); \
             the directory sub-case below still runs",
            path.display()
        );
    } else {
        assert_refused(&path, &["permission denied"]);
    }
    std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o644)).expect("chmod back");

    // A directory given where a file is expected cannot be read as one, root or not.
    let as_dir = dir.path().join("robot_dir.urdf");
    std::fs::create_dir(&as_dir).expect("create a directory");
    assert_refused(&as_dir, &["is a directory"]);
}

#[test]
fn not_utf8() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let path = dir.path().join("latin1.urdf");
    std::fs::write(&path, b"<robot name=\"r\">\n<link name=\"caf\xe9\"/>\n</robot>\n").expect("write");
    assert_refused(&path, &["not UTF-8"]);
}

#[test]
fn empty_file() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let path = dir.path().join("empty.urdf");
    std::fs::write(&path, "").expect("write");
    assert_refused(&path, &["line 1", "malformed XML", "empty"]);
}

#[test]
fn top_element_never_closed() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let path = dir.path().join("truncated.urdf");
    std::fs::write(&path, "<robot name=\"r\">\n  <link name=\"base\"/>\n").expect("write");
    assert_refused(
        &path,
        &[
            "line 2 (end of file)",
            "malformed XML",
            "<robot name=\"r\"> opened on line 1 is never closed",
        ],
    );
}

#[test]
fn file_ending_inside_a_link() {
    // Cut off inside <link name="trunk">: the innermost open element is named with its line,
    // not only the end of the file where the parser noticed.
    let dir = tempfile::tempdir().expect("temporary directory");
    let path = dir.path().join("cut.urdf");
    let mut text = String::from("<robot name=\"r\">\n  <link name=\"base\"/>\n");
    for i in 0..5 {
        text.push_str(&format!("  <!-- comment {i} with <link> inside -->\n"));
    }
    text.push_str("  <link name=\"trunk\">\n    <inertial>\n      <mass value=\"1\"/>\n    </inertial>\n");
    std::fs::write(&path, text).expect("write");
    assert_refused(
        &path,
        &[
            "(end of file)",
            "<link name=\"trunk\"> opened on line 8 is never closed",
        ],
    );
}

// ---------------------------------------------------------------------------------------------
// Legal URDF features, through the library.

fn parse(text: &str, name: &str) -> Model {
    evasolve::parsers::urdf::parse(text, name).unwrap_or_else(|e| panic!("{name} should parse: {e}"))
}

const INERTIAL: &str =
    r#"<inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>"#;

fn link(name: &str) -> String {
    format!("<link name=\"{name}\">{INERTIAL}</link>\n")
}

fn revolute(name: &str, parent: &str, child: &str, extra: &str) -> String {
    format!(
        r#"<joint name="{name}" type="revolute"><parent link="{parent}"/><child link="{child}"/>
  <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="10" velocity="1"/>{extra}</joint>
"#
    )
}

fn body_of<'m>(model: &'m Model, joint: &str) -> &'m evasolve::multibody::model::Body {
    model
        .bodies
        .iter()
        .find(|b| b.joint == joint)
        .unwrap_or_else(|| panic!("a body moved by joint '{joint}'"))
}

#[test]
fn mimic_joint_is_a_body_with_scale_and_offset_but_not_a_dof() {
    let text = format!(
        "<robot name=\"m\">\n{}{}{}{}</robot>\n",
        link("base") + &link("a") + &link("b") + &link("c"),
        revolute("drive", "base", "a", ""),
        revolute(
            "follow",
            "a",
            "b",
            r#"<mimic joint="drive" multiplier="2" offset="0.1"/>"#
        ),
        // A mimic of a mimic: q = -0.5 * (2 q + 0.1) + 0.3 = -q + 0.25.
        revolute(
            "follow2",
            "b",
            "c",
            r#"<mimic joint="follow" multiplier="-0.5" offset="0.3"/>"#
        ),
    );
    let model = parse(&text, "mimic.urdf");
    assert_eq!(model.nv(), 1, "only 'drive' is a degree of freedom");
    assert_eq!(model.dofs[0].name, "drive");
    assert_eq!(model.bodies.len(), 3, "each mimic joint still moves a body");
    assert!(model.dof("follow").is_none() && model.dof("follow2").is_none());

    let follow = body_of(&model, "follow");
    assert_eq!((follow.dof, follow.scale, follow.offset), (0, 2.0, 0.1));
    let follow2 = body_of(&model, "follow2");
    assert_eq!(follow2.dof, 0);
    assert!((follow2.scale - -1.0).abs() < 1e-15, "scale {}", follow2.scale);
    assert!((follow2.offset - 0.25).abs() < 1e-15, "offset {}", follow2.offset);
    let i = model.bodies.iter().position(|b| b.joint == "follow2").expect("body");
    assert!((model.joint_value(i, &[0.4]) - (-0.4 + 0.25)).abs() < 1e-15);

    let role = |name: &str| {
        model
            .joints
            .iter()
            .find(|j| j.name == name)
            .expect("joint")
            .role
            .clone()
    };
    assert_eq!(role("drive"), JointRole::Dof(0));
    assert_eq!(
        role("follow2"),
        JointRole::Mimic {
            joint: "follow".to_string(),
            multiplier: -0.5,
            offset: 0.3
        }
    );
}

#[test]
fn mimic_may_follow_a_joint_later_in_the_tree() {
    // 'left_finger' (first branch) mimics 'right_grip' (second branch, after it in the file and
    // in depth-first order). Multiplier and offset default to 1 and 0.
    let text = format!(
        "<robot name=\"m\">\n{}{}{}</robot>\n",
        link("base") + &link("left") + &link("right"),
        revolute("left_finger", "base", "left", r#"<mimic joint="right_grip"/>"#),
        revolute("right_grip", "base", "right", ""),
    );
    let model = parse(&text, "mimic_later.urdf");
    assert_eq!(model.nv(), 1);
    let left = body_of(&model, "left_finger");
    assert_eq!(
        (left.dof, left.scale, left.offset),
        (model.dof("right_grip").unwrap(), 1.0, 0.0)
    );
}

#[test]
fn continuous_joint_has_no_position_limits() {
    let text = r#"<robot name="c">
  <link name="base"/>
  <link name="wheel"/>
  <link name="rim"/>
  <joint name="spin" type="continuous">
    <parent link="base"/><child link="wheel"/>
    <axis xyz="0 0 1"/>
    <limit effort="3" velocity="10"/>
  </joint>
  <joint name="rim_point" type="fixed">
    <parent link="wheel"/><child link="rim"/>
    <origin xyz="1 0 0"/>
  </joint>
</robot>
"#;
    let model = parse(text, "wheel.urdf");
    assert_eq!(model.nv(), 1);
    let d = &model.dofs[0];
    assert_eq!(d.kind, JointKind::Continuous);
    assert!(!d.has_position_limits());
    assert!(d.lower == f64::NEG_INFINITY && d.upper == f64::INFINITY);
    assert_eq!(d.effort, Some(3.0));

    // q = 7 rad is a legal value: past one full turn, within the (absent) limits, and the rim
    // point is where a rotation by 7 rad puts it.
    let q = 7.0_f64;
    assert!(d.lower <= q && q <= d.upper);
    let mut data = evasolve::algorithm::kinematics::Data::new(&model);
    evasolve::algorithm::kinematics::positions(&model, &mut data, &[q]);
    let rim = model.frame("rim").expect("frame rim");
    let p = evasolve::algorithm::kinematics::frame_pose(&model, &data, rim).pos;
    assert!(
        (p.x - q.cos()).abs() < 1e-12 && (p.y - q.sin()).abs() < 1e-12 && p.z.abs() < 1e-12,
        "{p:?}"
    );
}

#[test]
fn continuous_joint_without_limit_element_is_legal() {
    let text = r#"<robot name="c">
  <link name="base"/><link name="wheel"/>
  <joint name="spin" type="continuous"><parent link="base"/><child link="wheel"/><axis xyz="1 0 0"/></joint>
</robot>
"#;
    let model = parse(text, "bare_wheel.urdf");
    assert_eq!(model.dofs[0].kind, JointKind::Continuous);
    assert_eq!((model.dofs[0].effort, model.dofs[0].velocity), (None, None));
}

#[test]
fn link_without_inertial_has_zero_mass() {
    // 'arm' is a moving link with no <inertial>, 'marker' a massless frame on a fixed joint, and
    // the root 'base' has no <inertial> either.
    let text = format!(
        r#"<robot name="z">
  <link name="base"/>
  <link name="arm"/>
  <link name="marker"/>
  {}<link name="tip">{INERTIAL}</link>
  <joint name="mark" type="fixed"><parent link="arm"/><child link="marker"/><origin xyz="0 0 0.5"/></joint>
  <joint name="tip_joint" type="fixed"><parent link="arm"/><child link="tip"/><origin xyz="0 0 1"/></joint>
</robot>
"#,
        revolute("shoulder", "base", "arm", "")
    );
    let model = parse(&text, "massless.urdf");
    assert_eq!(model.base_inertia.mass, 0.0);
    let arm = body_of(&model, "shoulder");
    assert_eq!(arm.inertia.mass, 1.0, "only 'tip' weighs anything");
    assert!((arm.inertia.com.z - 1.0).abs() < 1e-15);
    assert_eq!(model.total_mass(), 1.0);
    let marker = model.frame("marker").expect("the massless link is still a frame");
    assert_eq!(model.frames[marker].body, Some(0));
    assert!((model.frames[marker].offset.pos.z - 0.5).abs() < 1e-15);

    let alone = parse(
        &format!(
            "<robot name=\"z\">\n<link name=\"base\"/><link name=\"arm\"/>\n{}</robot>\n",
            revolute("j", "base", "arm", "")
        ),
        "massless_arm.urdf",
    );
    assert_eq!(alone.bodies[0].inertia.mass, 0.0);
    assert_eq!(alone.total_mass(), 0.0);
}

#[test]
fn effort_zero_means_no_effort_limit() {
    let text = r#"<robot name="e">
  <link name="base"/><link name="arm"/><link name="hand"/>
  <joint name="free_spin" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="0" velocity="0"/></joint>
  <joint name="wrist" type="revolute"><parent link="arm"/><child link="hand"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="12.5" velocity="2"/></joint>
</robot>
"#;
    let model = parse(text, "effort.urdf");
    let free = &model.dofs[model.dof("free_spin").expect("dof")];
    assert_eq!(free.effort, None);
    assert_eq!(free.velocity, None);
    let wrist = &model.dofs[model.dof("wrist").expect("dof")];
    assert_eq!(wrist.effort, Some(12.5));
    assert_eq!(wrist.velocity, Some(2.0));
}

#[test]
fn urdf_1_2_omitted_effort_and_velocity_mean_no_limit() {
    // URDF 1.2 reads an omitted effort or velocity as infinity; evasolve reports it as no limit
    // rather than refusing an infinite number the file never wrote.
    let text = r#"<robot name="v" version="1.2">
  <link name="base"/><link name="arm"/>
  <joint name="j" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1"/></joint>
</robot>
"#;
    let model = parse(text, "v12.urdf");
    assert_eq!((model.dofs[0].effort, model.dofs[0].velocity), (None, None));
    assert_eq!((model.dofs[0].lower, model.dofs[0].upper), (-1.0, 1.0));
}

#[test]
fn library_errors_are_one_line_and_name_the_file() {
    // The same checks without the binary: `parse` names the file it is given.
    let text = std::fs::read_to_string(bad_input("link_with_two_parents.urdf")).expect("read");
    let e = evasolve::parsers::urdf::parse(&text, "given_name.urdf").expect_err("two parents");
    let msg = e.to_string();
    assert_eq!(e.exit_code(), 2);
    assert!(msg.starts_with("given_name.urdf: link 'hand'"), "{msg}");
    assert!(!msg.contains('\n'));
}
