//! URDF files as real robots are published: elements evasolve does not use, and problems that
//! warn instead of refusing the model. Each quirk has a small file in `tests/urdf_quirks/`.
//!
//! Files that only add elements without dynamic meaning (geometry, materials, textures,
//! simulator and controller elements, extensions) must give the same model as
//! `clean_arm.urdf`, number for number. Files with warnings must load, name the link or joint
//! and its line in each warning, compute, and be refused by `--strict`
//! ([`evasolve::parsers::urdf::refuse_warnings`]) with the error evasolve gave before warnings existed.

use std::path::{Path, PathBuf};
use std::process::Command;

use evasolve::algorithm::kane::{inverse_dynamics, Loads};
use evasolve::multibody::model::{JointKind, JointRole, Model, ModelWarning, WarningKind};
use evasolve::Data;
use nalgebra::Vector3;

fn quirk(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/urdf_quirks")
        .join(name)
}

fn load(name: &str) -> Model {
    evasolve::parsers::urdf::load(&quirk(name)).unwrap_or_else(|e| panic!("{name} should load: {e}"))
}

/// Asserts that two models are the same robot: bodies, inertias, joint frames, axes, limits,
/// frames, base mass; every number to the last bit (the same text is read either way).
fn assert_same_model(a: &Model, b: &Model, what: &str) {
    assert_eq!(a.bodies.len(), b.bodies.len(), "{what}: bodies");
    for (x, y) in a.bodies.iter().zip(&b.bodies) {
        assert_eq!(
            (&x.link, &x.joint, x.parent, x.kind),
            (&y.link, &y.joint, y.parent, y.kind),
            "{what}"
        );
        assert_eq!(x.inertia, y.inertia, "{what}: inertia of '{}'", x.link);
        assert_eq!(
            (x.origin.pos, x.origin.rot, x.axis),
            (y.origin.pos, y.origin.rot, y.axis),
            "{what}: '{}'",
            x.joint
        );
    }
    assert_eq!(a.dofs.len(), b.dofs.len(), "{what}: dofs");
    for (x, y) in a.dofs.iter().zip(&b.dofs) {
        let limits = |d: &evasolve::multibody::model::Dof| (d.name.clone(), d.lower, d.upper, d.effort, d.velocity);
        assert_eq!(limits(x), limits(y), "{what}");
    }
    let frames = |m: &Model| -> Vec<(String, Option<usize>, Vector3<f64>)> {
        m.frames
            .iter()
            .map(|f| (f.name.clone(), f.body, f.offset.pos))
            .collect()
    };
    let (fa, fb) = (frames(a), frames(b));
    for f in &fb {
        assert!(fa.contains(f), "{what}: frame {f:?} missing");
    }
    assert_eq!(a.base_inertia, b.base_inertia, "{what}: base inertia");
}

fn only_warning(model: &Model, name: &str) -> ModelWarning {
    assert_eq!(model.warnings.len(), 1, "{name}: {:?}", model.warnings);
    model.warnings[0].clone()
}

/// `--strict` refuses the model with exit code 2 and a one-line message holding every phrase.
fn assert_strict_refuses(model: &Model, name: &str, must: &[&str]) {
    let e = evasolve::parsers::urdf::refuse_warnings(model, name).expect_err("strict refuses a model with warnings");
    let msg = e.to_string();
    assert_eq!(e.exit_code(), 2, "{msg}");
    assert!(msg.starts_with(&format!("{name}: ")) && !msg.contains('\n'), "{msg}");
    for phrase in must {
        assert!(msg.contains(phrase), "{msg:?} should contain {phrase:?}");
    }
}

#[test]
fn clean_arm_has_no_warnings() {
    let model = load("clean_arm.urdf");
    assert!(model.warnings.is_empty(), "{:?}", model.warnings);
    assert_eq!(model.nv(), 2);
    assert!(evasolve::parsers::urdf::refuse_warnings(&model, "clean_arm.urdf").is_ok());
}

#[test]
fn texture_without_filename_is_ignored() {
    let model = load("texture_without_filename.urdf");
    assert_same_model(&model, &load("clean_arm.urdf"), "texture");
    assert!(model.warnings.is_empty());
}

#[test]
fn collision_checking_extension_with_capsule_is_ignored() {
    let model = load("collision_checking_capsule.urdf");
    assert_same_model(&model, &load("clean_arm.urdf"), "collision_checking");
    assert!(model.warnings.is_empty());
}

#[test]
fn simulator_and_controller_elements_are_ignored() {
    // Also: the second <inertial> of 'upper' (99 kg) is not read, as urdfdom reads the first.
    let model = load("simulator_elements.urdf");
    assert_same_model(&model, &load("clean_arm.urdf"), "gazebo/transmission");
    assert!((model.total_mass() - 4.6).abs() < 1e-12, "{}", model.total_mass());
}

#[test]
fn a_default_xml_namespace_on_robot_is_still_urdf() {
    let text = std::fs::read_to_string(quirk("clean_arm.urdf")).expect("read");
    let text = text.replace(
        "<robot name=\"arm\">",
        "<robot xmlns=\"http://www.ros.org/urdf\" name=\"arm\">",
    );
    let model = evasolve::parsers::urdf::parse(&text, "ns.urdf").expect("loads");
    assert_same_model(&model, &load("clean_arm.urdf"), "default namespace");
}

#[test]
fn undeclared_namespace_prefixes_are_extensions() {
    let model = load("undeclared_prefix.urdf");
    assert_same_model(&model, &load("clean_arm.urdf"), "undeclared prefix");
    // Declaring the prefixes keeps every line where it was: an error still names its line.
    let text = std::fs::read_to_string(quirk("undeclared_prefix.urdf")).expect("read");
    let text = text.replace(
        "</robot>",
        "  <joint name=\"stray\" type=\"fixed\"><parent link=\"tool\"/><child link=\"nowhere\"/></joint>\n</robot>",
    );
    let e = evasolve::parsers::urdf::parse(&text, "p.urdf").expect_err("unknown child link");
    assert!(
        e.to_string()
            .contains("joint 'stray' (line 30): child link 'nowhere' does not exist"),
        "{e}"
    );
    // The same with a byte-order mark in front (files saved by some editors).
    let e = evasolve::parsers::urdf::parse(&format!("\u{feff}{text}"), "p.urdf").expect_err("unknown child link");
    assert!(e.to_string().contains("joint 'stray' (line 30)"), "{e}");
}

#[test]
fn broken_geometry_is_ignored() {
    let model = load("broken_geometry.urdf");
    assert_same_model(&model, &load("clean_arm.urdf"), "geometry");
}

#[test]
fn floating_root_joint_marks_the_model_free_without_a_warning() {
    // A floating joint from the root link is the file's way of saying the body floats free: the
    // model is read as the file's tree (the joint's origin kept as a fixed offset) and marked
    // `floating_root`, so that a task's base defaults to `free` (tests/it/free_base.rs).
    let model = load("floating_root_on_arm.urdf");
    assert_eq!(model.root, "world");
    assert_same_model(&model, &load("clean_arm.urdf"), "floating root");
    assert!(model.floating_root);
    assert!(model.warnings.is_empty(), "{:?}", model.warnings);
    assert!(!load("clean_arm.urdf").floating_root);
    let info = model
        .joints
        .iter()
        .find(|j| j.name == "root_joint")
        .expect("joint listed");
    assert_eq!((info.urdf_type, &info.role), ("fixed", &JointRole::Fixed));
}

#[test]
fn planar_joint_is_held_fixed_with_a_warning() {
    let model = load("planar_joint.urdf");
    assert_eq!(model.nv(), 0);
    let puck = model.frame("puck").expect("puck is a frame");
    assert_eq!(
        model.frames[puck].body, None,
        "held fixed: the puck is part of the base"
    );
    let w = only_warning(&model, "planar_joint.urdf");
    assert_eq!(
        (w.kind, w.name.as_str(), w.line),
        (WarningKind::JointHeldFixed, "table", 6)
    );
    assert!(w.message.starts_with("planar joint held fixed"), "{}", w.message);
}

#[test]
fn degree_like_revolute_limits_warn_naming_the_joint() {
    let model = load("degree_limits.urdf");
    let w = only_warning(&model, "degree_limits.urdf");
    assert_eq!(
        (w.kind, w.element, w.name.as_str(), w.line),
        (WarningKind::LimitLooksLikeDegrees, "joint", "knee", 16)
    );
    for phrase in ["-90 .. 120 rad", "look like degrees", "-1.5708 .. 2.0944 rad"] {
        assert!(w.message.contains(phrase), "{:?} should contain {phrase:?}", w.message);
    }
    // The limits are kept as written: the warning informs, it does not convert.
    let knee = &model.dofs[model.dof("knee").expect("knee")];
    assert_eq!((knee.lower, knee.upper), (-90.0, 120.0));
    assert_strict_refuses(&model, "leg.urdf", &["joint 'knee' (line 16)", "look like degrees"]);
}

#[test]
fn non_physical_inertia_warns_once_per_link_and_computes() {
    let model = load("dummy_root_inertia.urdf");
    assert_eq!(model.warnings.len(), 2, "{:?}", model.warnings);
    let (root, antenna) = (&model.warnings[0], &model.warnings[1]);
    assert_eq!(
        (root.kind, root.element, root.name.as_str(), root.line),
        (WarningKind::NonPhysicalInertia, "link", "base", 6)
    );
    for phrase in [
        "triangle inequality",
        "principal moment 3.00000e-6 kg m^2 exceeds the sum of the other two (0 + 0)",
        "by 3.00000e-6 kg m^2 (100 % of the largest)",
    ] {
        assert!(
            root.message.contains(phrase),
            "{:?} should contain {phrase:?}",
            root.message
        );
    }
    assert_eq!((antenna.name.as_str(), antenna.line), ("antenna", 15));
    for phrase in [
        "principal moment 0.005 kg m^2",
        "(0.001 + 0.001) by 0.003 kg m^2 (60 % of the largest)",
    ] {
        assert!(
            antenna.message.contains(phrase),
            "{:?} should contain {phrase:?}",
            antenna.message
        );
    }
    assert_eq!(root.to_string(), format!("link 'base' (line 6): {}", root.message));

    // It computes, with the tensor as written: the antenna turns about z through its centre
    // of mass offset 0.2 m, so tau = (izz + m d^2) qdd with izz = 0.005 and no gravity torque
    // about a vertical axis.
    let mut data = Data::new(&model);
    let mut tau = [0.0];
    let loads = Loads::gravity(Vector3::new(0.0, 0.0, -9.81));
    inverse_dynamics(&model, &mut data, &[0.3], &[0.0], &[2.0], &loads, &mut tau);
    let expected = (0.005 + 0.01 * 0.2 * 0.2) * 2.0;
    assert!((tau[0] - expected).abs() < 1e-15, "{} vs {expected}", tau[0]);
}

#[test]
fn non_physical_inertia_under_strict_is_the_error_of_before() {
    let psd = load("inertia_not_positive_semidefinite.urdf");
    let w = only_warning(&psd, "psd");
    assert_eq!(
        (w.kind, w.name.as_str(), w.line),
        (WarningKind::NonPhysicalInertia, "arm", 6)
    );
    assert_strict_refuses(
        &psd,
        "psd.urdf",
        &[
            "link 'arm' (line 6)",
            "not positive semi-definite",
            "-1, 1 and 3",
            "below 0 by 1 kg m^2 (33.3333 % of the largest)",
        ],
    );
    let tri = load("inertia_triangle_inequality.urdf");
    assert_strict_refuses(
        &tri,
        "tri.urdf",
        &[
            "link 'arm' (line 5)",
            "triangle inequality",
            "principal moment 3",
            "(1 + 1) by 1 kg m^2",
        ],
    );
    // The tensor is used as written: about z, tau = izz qdd = 3 qdd.
    let mut data = Data::new(&tri);
    let mut tau = [0.0];
    inverse_dynamics(
        &tri,
        &mut data,
        &[0.1],
        &[0.5],
        &[1.5],
        &Loads::gravity(Vector3::zeros()),
        &mut tau,
    );
    assert!((tau[0] - 4.5).abs() < 1e-14, "{}", tau[0]);
}

#[test]
fn mimic_of_nothing_is_ignored_with_a_warning() {
    for (file, joint, line, target, why) in [
        (
            "mimic_of_unknown_joint.urdf",
            "finger",
            13,
            "gripper",
            "does not exist (did you mean 'grip'?)",
        ),
        ("mimic_of_fixed_joint.urdf", "finger", 11, "mount", "which is fixed"),
        (
            "mimic_chain_to_unknown_joint.urdf",
            "right_finger",
            22,
            "right_grip",
            "does not exist",
        ),
    ] {
        let model = load(file);
        let w = only_warning(&model, file);
        assert_eq!(
            (w.kind, w.name.as_str(), w.line),
            (WarningKind::MimicIgnored, joint, line),
            "{file}"
        );
        assert!(
            w.message.contains(&format!("<mimic> names joint '{target}', which")),
            "{file}: {}",
            w.message
        );
        assert!(
            w.message.contains(why) && w.message.contains("moves on its own"),
            "{file}: {}",
            w.message
        );
        let d = model
            .dof(joint)
            .unwrap_or_else(|| panic!("{file}: '{joint}' is a degree of freedom"));
        assert_eq!(model.dofs[d].name, joint);
        assert_strict_refuses(
            &model,
            file,
            &[
                &format!("joint '{joint}' (line {line})"),
                &format!("<mimic> names joint '{target}'"),
            ],
        );
    }
    // A mimic of the ignored mimic still follows it: left_finger = right_finger.
    let model = load("mimic_chain_to_unknown_joint.urdf");
    assert_eq!(model.nv(), 2, "right_wrist and right_finger");
    let left = model.bodies.iter().find(|b| b.joint == "left_finger").expect("body");
    assert_eq!(
        (left.dof, left.scale, left.offset),
        (model.dof("right_finger").unwrap(), 1.0, 0.0)
    );
}

#[test]
fn missing_axis_is_x_and_missing_effort_is_no_limit() {
    let model = load("missing_axis_and_effort.urdf");
    assert!(model.warnings.is_empty());
    let roll = &model.bodies[0];
    assert_eq!(roll.axis, Vector3::x());
    let d = &model.dofs[model.dof("roll").expect("roll")];
    assert_eq!((d.kind, d.effort, d.velocity), (JointKind::Revolute, None, Some(2.0)));
    assert_eq!(model.dofs[model.dof("spin").expect("spin")].kind, JointKind::Continuous);
    // About x, with the hand's centre of mass 0.1 m along y and gravity along -z:
    // tau = (ixx + m d^2) qdd + m g d cos(q).
    let mut data = Data::new(&model);
    let mut tau = [0.0; 2];
    let (q, qdd) = (0.4_f64, 1.2);
    let loads = Loads::gravity(Vector3::new(0.0, 0.0, -9.81));
    inverse_dynamics(&model, &mut data, &[q, 0.0], &[0.0, 0.0], &[qdd, 0.0], &loads, &mut tau);
    let expected = (0.01 + 0.01) * qdd + 9.81 * 0.1 * q.cos();
    assert!((tau[0] - expected).abs() < 1e-13, "{} vs {expected}", tau[0]);
}

#[test]
fn every_quirk_file_loads_through_the_command_line() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/urdf_quirks");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("tests/urdf_quirks exists")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "urdf"))
        .collect();
    files.sort();
    assert!(files.len() >= 14, "{files:?}");
    for path in files {
        let out = Command::new(env!("CARGO_BIN_EXE_evasolve"))
            .arg("inspect")
            .arg(&path)
            .output()
            .expect("the evasolve binary runs");
        assert!(
            out.status.success(),
            "{}: {}",
            path.display(),
            String::from_utf8_lossy(&out.stderr)
        );
    }
}

/// The principal moments of a symmetric tensor, smallest first (Jacobi rotations, independent
/// of the eigen solver the reader uses).
fn principal_moments(t: &nalgebra::Matrix3<f64>) -> [f64; 3] {
    let mut a = *t;
    for _ in 0..50 {
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            if a[(p, q)].abs() < 1e-300 {
                continue;
            }
            let theta = 0.5 * (2.0 * a[(p, q)]).atan2(a[(q, q)] - a[(p, p)]);
            let (c, s) = (theta.cos(), theta.sin());
            let mut r = nalgebra::Matrix3::identity();
            r[(p, p)] = c;
            r[(q, q)] = c;
            r[(p, q)] = s;
            r[(q, p)] = -s;
            a = r.transpose() * a * r;
        }
    }
    let mut e = [a[(0, 0)], a[(1, 1)], a[(2, 2)]];
    e.sort_by(f64::total_cmp);
    e
}

/// The least radius of gyration is a ball of osmium's: its moment summed over thin shells,
/// `I = sum (2/3) r^2 dm`, against `smallest_gyration`.
#[test]
fn the_least_radius_of_gyration_is_a_ball_of_the_densest_element() {
    for m in [0.01, 1.0, 1500.0] {
        let r = (3.0 * m / (4.0 * std::f64::consts::PI * evasolve::parsers::urdf::DENSEST)).cbrt();
        let n = 20_000;
        let dr = r / n as f64;
        let moment: f64 = (0..n)
            .map(|i| {
                let x = (i as f64 + 0.5) * dr;
                2.0 / 3.0 * x * x * evasolve::parsers::urdf::DENSEST * 4.0 * std::f64::consts::PI * x * x * dr
            })
            .sum();
        let k = (moment / m).sqrt();
        let least = evasolve::parsers::urdf::smallest_gyration(m);
        assert!((k - least).abs() < 1e-7 * least, "{m} kg: {k} vs {least}");
    }
}

/// A mass edited without its inertia loads with a warning naming the link, its line and the
/// criterion; the radius of gyration in the message is the one the file's numbers give; a link
/// whose tensor no body can have keeps that one warning; a point mass and a link too light to
/// judge give none; `--strict` refuses the file and `inspect --json` lists the kinds.
#[test]
fn a_mass_edited_without_its_inertia_warns() {
    let name = "mass_edited_without_inertia.urdf";
    let model = load(name);
    let got: Vec<(WarningKind, &str, u32)> = model
        .warnings
        .iter()
        .map(|w| (w.kind, w.name.as_str(), w.line))
        .collect();
    assert_eq!(
        got,
        [
            (WarningKind::ImplausibleInertia, "upper", 11),
            (WarningKind::ImplausibleInertia, "tool", 17),
            (WarningKind::NonPhysicalInertia, "grip", 20),
        ]
    );
    let text = std::fs::read_to_string(quirk(name)).unwrap();
    let raw = urdf_rs::read_from_string(&text).unwrap();
    let gyration = |link: &str| {
        let l = raw.links.iter().find(|l| l.name == link).unwrap();
        let i = &l.inertial.inertia;
        let t = nalgebra::Matrix3::new(i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz);
        (principal_moments(&t)[2] / l.inertial.mass.value).sqrt()
    };
    let (upper, tool) = (gyration("upper"), gyration("tool"));
    assert!(
        upper < 0.1 * evasolve::parsers::urdf::smallest_gyration(1500.0),
        "{upper}"
    );
    assert!(tool > evasolve::parsers::urdf::LARGEST_GYRATION, "{tool}");
    let shown = |w: &ModelWarning| -> f64 {
        let at = w.message.find("sqrt(I_max/m) = ").unwrap() + "sqrt(I_max/m) = ".len();
        w.message[at..].split(' ').next().unwrap().parse().unwrap()
    };
    assert!(
        (shown(&model.warnings[0]) - upper).abs() < 1e-5 * upper,
        "{}",
        model.warnings[0]
    );
    assert!(
        (shown(&model.warnings[1]) - tool).abs() < 1e-5 * tool,
        "{}",
        model.warnings[1]
    );
    for phrase in [
        "mass 1500 kg",
        "below the 0.158876 m of a solid ball of osmium",
        "changed without <inertia>",
    ] {
        assert!(
            model.warnings[0].message.contains(phrase),
            "{phrase}: {}",
            model.warnings[0]
        );
    }
    assert!(
        model.warnings[1].message.contains("above 10 m"),
        "{}",
        model.warnings[1]
    );
    // The model computes with the tensors as written: the arm keeps its 1500 kg.
    assert!((model.total_mass() - (2.0 + 1500.0 + 0.8 + 0.004 + 1000.0 + 0.5 + 0.0005)).abs() < 1e-9);
    assert_strict_refuses(
        &model,
        name,
        &["link 'upper' (line 11)", "implausible for the link's mass"],
    );
    let o = Command::new(env!("CARGO_BIN_EXE_evasolve"))
        .args(["inspect", quirk(name).to_str().unwrap(), "--json"])
        .output()
        .unwrap();
    assert!(o.status.success());
    let json: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let kinds: Vec<&str> = json["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w["kind"].as_str().unwrap())
        .collect();
    assert_eq!(
        kinds,
        ["implausible_inertia", "implausible_inertia", "non_physical_inertia"]
    );
    assert_eq!(evasolve::report::model_warnings_json(&model), json["warnings"]);
}
