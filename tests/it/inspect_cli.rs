//! `evasolve inspect` on the bundled robots and on the public ones in `../shared/robots`: exit
//! code, degrees of freedom and masses, checked against what urdf-rs reads from the same files.

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

fn manifest(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

/// Runs `evasolve inspect` with `args`, asserts exit 0 and an empty stderr, returns stdout.
fn inspect_ok(robot: &Path, args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_evasolve"))
        .arg("inspect")
        .arg(robot)
        .args(args)
        .output()
        .expect("the evasolve binary runs");
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(
        out.status.code(),
        Some(0),
        "inspect {} {args:?} failed\nstderr:\n{stderr}",
        robot.display()
    );
    assert!(
        stderr.is_empty(),
        "inspect {}: unexpected stderr:\n{stderr}",
        robot.display()
    );
    stdout
}

fn inspect_json(robot: &Path) -> Value {
    let out = inspect_ok(robot, &["--json"]);
    serde_json::from_str(&out).unwrap_or_else(|e| panic!("inspect --json {}: not JSON ({e}):\n{out}", robot.display()))
}

/// The number after `label` on its line of the text output, e.g. `total mass: 1317.3800 kg`.
fn number_after(text: &str, label: &str) -> f64 {
    let line = text
        .lines()
        .find(|l| l.starts_with(label))
        .unwrap_or_else(|| panic!("no line starting with {label:?} in:\n{text}"));
    line[label.len()..]
        .split_whitespace()
        .next()
        .and_then(|t| t.parse().ok())
        .unwrap_or_else(|| panic!("no number after {label:?} in {line:?}"))
}

/// What urdf-rs reads from the file: degrees of freedom (moving joints that are not mimics), the
/// total mass, and the names of those joints in file order.
struct Counted {
    dof: usize,
    mass: f64,
    dof_names: Vec<String>,
    prismatic: usize,
    mimics: Vec<String>,
}

fn count(path: &Path) -> Counted {
    let robot = urdf_rs::read_file(path).unwrap_or_else(|e| panic!("urdf-rs reads {}: {e}", path.display()));
    let moving: Vec<&urdf_rs::Joint> = robot
        .joints
        .iter()
        .filter(|j| j.joint_type != urdf_rs::JointType::Fixed)
        .collect();
    let dofs: Vec<&urdf_rs::Joint> = moving.iter().copied().filter(|j| j.mimic.is_none()).collect();
    Counted {
        dof: dofs.len(),
        mass: robot.links.iter().map(|l| l.inertial.mass.value).sum(),
        dof_names: dofs.iter().map(|j| j.name.clone()).collect(),
        prismatic: dofs
            .iter()
            .filter(|j| j.joint_type == urdf_rs::JointType::Prismatic)
            .count(),
        mimics: moving
            .iter()
            .filter(|j| j.mimic.is_some())
            .map(|j| j.name.clone())
            .collect(),
    }
}

fn dof_joint_names(json: &Value) -> Vec<String> {
    json["joints"]
        .as_array()
        .expect("joints array")
        .iter()
        .filter(|j| j.get("dof").is_some())
        .map(|j| j["name"].as_str().expect("joint name").to_string())
        .collect()
}

/// The checks every robot must pass: text and JSON agree with each other and with urdf-rs.
fn check_robot(path: &Path) -> (String, Value, Counted) {
    let counted = count(path);
    let text = inspect_ok(path, &[]);
    let json = inspect_json(path);
    let name = path.display();
    assert_eq!(
        number_after(&text, "degrees of freedom:") as usize,
        counted.dof,
        "{name}: text DOF"
    );
    assert_eq!(json["dof"].as_u64(), Some(counted.dof as u64), "{name}: JSON DOF");
    let mut names = dof_joint_names(&json);
    let mut expected = counted.dof_names.clone();
    names.sort();
    expected.sort();
    assert_eq!(names, expected, "{name}: the joints that are degrees of freedom");
    let total = json["total_mass"].as_f64().expect("total_mass");
    assert!(
        (total - counted.mass).abs() < 1e-9 * counted.mass.max(1.0),
        "{name}: JSON total mass {total} vs {} summed from the file",
        counted.mass
    );
    let printed = number_after(&text, "total mass:");
    assert!(
        (printed - counted.mass).abs() < 0.01,
        "{name}: printed total mass {printed} vs {} summed from the file",
        counted.mass
    );
    // The bodies and the base carry all of the mass.
    let bodies: f64 = json["bodies"]
        .as_array()
        .expect("bodies")
        .iter()
        .map(|b| b["mass"].as_f64().expect("mass"))
        .sum();
    let base = json["base_mass"].as_f64().expect("base_mass");
    assert!(
        (bodies + base - total).abs() < 1e-9 * total.max(1.0),
        "{name}: body masses"
    );
    // Every URDF link is a frame.
    let robot = urdf_rs::read_file(path).expect("urdf-rs");
    assert_eq!(
        json["frames"].as_array().expect("frames").len(),
        robot.links.len(),
        "{name}: frames"
    );
    (text, json, counted)
}

#[test]
fn astronaut() {
    let path = manifest("robots/astronaut_emu.urdf");
    let (text, json, counted) = check_robot(&path);
    assert!(text.contains("degrees of freedom: 6\n"), "{text}");

    // The paper's eight Table 1 items weigh 1314.88 kg; the file adds the foot, whose mass is
    // read from the file itself.
    let robot = urdf_rs::read_file(&path).expect("urdf-rs reads the astronaut");
    let foot = robot.links.iter().find(|l| l.name == "foot").expect("link foot");
    let expected = 1314.88 + foot.inertial.mass.value;
    assert!((counted.mass - expected).abs() < 1e-9, "file sums to {}", counted.mass);
    let printed = number_after(&text, "total mass:");
    assert!(
        (printed - expected).abs() < 0.01,
        "printed total mass {printed}, expected {expected}"
    );
    let total = json["total_mass"].as_f64().expect("total_mass");
    assert!(
        (total - expected).abs() < 1e-9,
        "JSON total mass {total}, expected {expected}"
    );

    assert_eq!(json["dof"], 6);
    assert_eq!(json["root"], "foot");
    assert_eq!(
        dof_joint_names(&json),
        ["ankle", "knee", "hip", "shoulder", "elbow", "wrist"],
        "the six joints, in chain order"
    );
    for j in json["joints"].as_array().expect("joints") {
        if j.get("dof").is_some() {
            assert_eq!(j["type"], "revolute", "{j}");
        }
    }
    // effort 0 in the file (ankle, hip) is "no effort limit".
    let joint = |name: &str| {
        json["joints"]
            .as_array()
            .expect("joints")
            .iter()
            .find(|j| j["name"] == name)
            .unwrap_or_else(|| panic!("joint {name}"))
            .clone()
    };
    assert!(joint("ankle")["effort"].is_null());
    assert_eq!(joint("knee")["effort"], 65.1);
    assert!(text.contains("no effort limit"), "{text}");
}

#[test]
fn arm7_has_seven_dofs_and_one_prismatic_joint() {
    let path = manifest("robots/arm7.urdf");
    let (text, json, counted) = check_robot(&path);
    assert_eq!(json["dof"], 7);
    assert_eq!(counted.prismatic, 1);
    let prismatic: Vec<&Value> = json["joints"]
        .as_array()
        .expect("joints")
        .iter()
        .filter(|j| j["type"] == "prismatic")
        .collect();
    assert_eq!(prismatic.len(), 1, "one prismatic joint");
    assert_eq!(prismatic[0]["name"], "forearm_slide");
    assert!(
        prismatic[0].get("dof").is_some(),
        "the prismatic joint is a degree of freedom"
    );
    // Its limits are in metres, not degrees.
    let line = text
        .lines()
        .find(|l| l.trim_start().starts_with("forearm_slide "))
        .expect("forearm_slide in the tree");
    assert!(line.contains("[0.0000, 0.2500] m") && line.contains(" N,"), "{line}");
}

#[test]
fn twin_arm_torso_is_a_tree_with_a_mimic_joint() {
    let path = manifest("robots/twin_arm_torso.urdf");
    let (text, json, counted) = check_robot(&path);
    assert_eq!(json["dof"], 10);
    assert_eq!(counted.mimics, ["right_finger"]);

    let finger = json["joints"]
        .as_array()
        .expect("joints")
        .iter()
        .find(|j| j["name"] == "right_finger")
        .expect("joint right_finger")
        .clone();
    assert!(
        finger.get("dof").is_none(),
        "a mimic joint is not a degree of freedom: {finger}"
    );
    assert_eq!(finger["mimic"]["joint"], "right_wrist");
    assert_eq!(finger["mimic"]["multiplier"], 0.5);
    assert_eq!(finger["mimic"]["offset"], 0.0);
    assert!(
        text.contains("mimic joints (not degrees of freedom): right_finger"),
        "{text}"
    );
    let line = text
        .lines()
        .find(|l| l.trim_start().starts_with("right_finger "))
        .expect("right_finger in the tree");
    assert!(line.contains("mimic") && line.contains("q(right_wrist)"), "{line}");

    // A tree: some moving body has two or more children (the torso carries both arms and the
    // head).
    let bodies = json["bodies"].as_array().expect("bodies");
    let children = |link: &str| bodies.iter().filter(|b| b["parent"] == link).count();
    let branching: Vec<&str> = bodies
        .iter()
        .map(|b| b["link"].as_str().expect("link"))
        .filter(|l| children(l) >= 2)
        .collect();
    assert!(!branching.is_empty(), "no body has two children");
    assert_eq!(children("torso"), 3, "torso carries two arms and the head");
}

#[test]
fn public_robots() {
    let dir = manifest("../shared/robots");
    if !dir.is_dir() {
        eprintln!(
            "public_robots: skipped: {} does not exist (expected ../shared/robots relative to CARGO_MANIFEST_DIR)",
            dir.display()
        );
        return;
    }
    // DOF counted by hand in each file (non-fixed joints without <mimic>; talos and panda carry
    // <mimic> only on fixed joints).
    let mut expected: Vec<(PathBuf, usize)> = [
        ("ur5/ur5_robot.urdf", 6),
        ("panda/panda_arm.urdf", 7),
        ("iiwa/lbr_iiwa14.urdf", 7),
        ("talos/talos_reduced.urdf", 32),
    ]
    .iter()
    .map(|(f, n)| (dir.join(f), *n))
    .collect();
    let pendulums: Vec<PathBuf> = std::fs::read_dir(dir.join("double_pendulum"))
        .map(|rd| {
            rd.filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|x| x == "urdf"))
                .collect()
        })
        .unwrap_or_default();
    assert!(!pendulums.is_empty(), "no double_pendulum/*.urdf in {}", dir.display());
    expected.extend(pendulums.into_iter().map(|p| (p, 2)));
    for (path, dof) in &expected {
        assert!(path.is_file(), "{} is missing", path.display());
        let (_, json, counted) = check_robot(path);
        assert_eq!(counted.dof, *dof, "{}: degrees of freedom", path.display());
        eprintln!(
            "public_robots: {}: {} degrees of freedom, {:.4} kg",
            path.display(),
            counted.dof,
            json["total_mass"].as_f64().expect("total_mass")
        );
    }
}

#[test]
fn text_output_reads_as_a_table() {
    // The body table stays aligned when names are long (talos has 31-character link names): the
    // mass column ends at the same character on every row.
    let talos = manifest("../shared/robots/talos/talos_reduced.urdf");
    let path = if talos.is_file() {
        talos
    } else {
        eprintln!("text_output_reads_as_a_table: ../shared/robots is missing, using twin_arm_torso instead of talos");
        manifest("robots/twin_arm_torso.urdf")
    };
    let text = inspect_ok(&path, &[]);
    let rows: Vec<&str> = text
        .lines()
        .skip_while(|l| !l.starts_with("moving bodies"))
        .skip(1)
        .take_while(|l| !l.is_empty())
        .collect();
    assert!(rows.len() > 2, "{text}");
    let header = rows[0];
    let mass_end = header.find("mass (kg)").expect("mass column") + "mass (kg)".len();
    for row in &rows[1..] {
        let before: &str = &row[..mass_end];
        let mass = before.split_whitespace().last().expect("a mass");
        assert!(mass.parse::<f64>().is_ok(), "mass column misaligned in {row:?}");
        assert!(row.len() == header.len(), "row width differs from the header: {row:?}");
        assert!(
            !row.contains("-0.0000 ") && !row.ends_with("-0.0000"),
            "negative zero in {row:?}"
        );
    }
}
