//! Body models (`evasolve model`): the checked-in URDFs are what their body files generate; the
//! numbers match the published tables they come from (typed here from the sources, not taken
//! from evasolve's tables); the whole-body model is a mirror image left to right; Hanavan's
//! shapes agree with closed forms and numerical integration; bad body files are refused in one
//! line naming the file, key and segment.

use std::path::{Path, PathBuf};
use std::process::Command;

use approx::assert_relative_eq;
use evasolve::algorithm::kinematics::{self, Data};
use evasolve::human::shapes::{self, Shape};
use evasolve::spatial::Pose;
use nalgebra::{Matrix3, Vector3};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn generate(body: &str) -> String {
    let robot = evasolve::human::load(&root().join(body)).unwrap();
    evasolve::human::urdf_out::write(&robot)
}

fn raw(text: &str) -> urdf_rs::Robot {
    urdf_rs::read_from_string(text).unwrap()
}

fn link<'a>(r: &'a urdf_rs::Robot, name: &str) -> &'a urdf_rs::Link {
    r.links
        .iter()
        .find(|l| l.name == name)
        .unwrap_or_else(|| panic!("no link {name}"))
}

fn joint<'a>(r: &'a urdf_rs::Robot, name: &str) -> &'a urdf_rs::Joint {
    r.joints
        .iter()
        .find(|j| j.name == name)
        .unwrap_or_else(|| panic!("no joint {name}"))
}

#[test]
fn checked_in_urdfs_are_what_their_body_files_generate() {
    for (body, urdf) in [
        ("robots/astronaut_emu.body.yaml", "robots/astronaut_emu.urdf"),
        (
            "robots/astronaut_whole_body.body.yaml",
            "robots/astronaut_whole_body.urdf",
        ),
        ("robots/astronaut_two_hand.body.yaml", "robots/astronaut_two_hand.urdf"),
    ] {
        let fresh = generate(body);
        let stored = std::fs::read_to_string(root().join(urdf)).unwrap();
        assert!(
            fresh == stored,
            "{urdf} differs from what {body} generates: run `evasolve model {body} -o {urdf}`"
        );
    }
}

#[test]
fn sagittal_model_reproduces_table_1() {
    let r = raw(&std::fs::read_to_string(root().join("robots/astronaut_emu.urdf")).unwrap());
    // The paper's Table 1: segment, length (m), mass (kg), Iz (kg m^2).
    let table = [
        ("hand", 0.2070, 0.53, 0.001),
        ("upper_arm", 0.3970, 2.05, 0.015),
        ("forearm", 0.3090, 1.45, 0.010),
        ("trunk", 0.6275, 28.61, 0.392),
        ("plss", 0.8130, 66.46, 3.813),
        ("upper_leg", 0.3875, 10.34, 0.178),
        ("lower_leg", 0.4100, 4.04, 0.063),
        ("payload", 1.3090, 1201.4, 334.800),
    ];
    for (name, _, mass, iz) in table {
        let i = &link(&r, name).inertial;
        assert_eq!(i.mass.value, mass, "{name} mass");
        assert_eq!(i.inertia.izz, iz, "{name} Iz");
    }
    // Lengths: each joint sits at the far end of its parent segment.
    for (j, len) in [
        ("knee", 0.41),
        ("hip", 0.3875),
        ("shoulder", 0.6275),
        ("elbow", 0.397),
        ("wrist", 0.309),
    ] {
        let xyz = joint(&r, j).origin.xyz;
        assert_relative_eq!(Vector3::new(xyz[0], xyz[1], xyz[2]).norm(), len, epsilon = 1e-15);
    }
    // Table 2 ranges.
    for (j, lo, hi) in [
        ("wrist", -28.3, 22.8),
        ("elbow", 0.0, 130.0),
        ("shoulder", 0.0, 180.0),
        ("hip", -70.0, 0.0),
        ("knee", 0.0, 120.0),
        ("ankle", -40.0, 40.0),
    ] {
        let l = &joint(&r, j).limit;
        assert!(
            (l.lower.to_degrees() - lo).abs() < 1e-8 && (l.upper.to_degrees() - hi).abs() < 1e-8,
            "{j}"
        );
    }
    let model = evasolve::parsers::urdf::load(&root().join("robots/astronaut_emu.urdf")).unwrap();
    let t1: f64 = table.iter().map(|t| t.2).sum();
    assert_relative_eq!(model.total_mass(), t1 + 2.5, epsilon = 1e-9);
}

/// de Leva 1996 Table 4, females, typed from the publication: mass fraction, length (mm) of the
/// 1.735 m reference subject.
const DE_LEVA_FEMALE: [(&str, f64, f64); 8] = [
    ("foot", 0.0129, 228.3),
    ("lower_leg", 0.0481, 432.3),
    ("upper_leg", 0.1478, 368.5),
    ("trunk", 0.4257, 614.8),
    ("head", 0.0668, 243.7),
    ("upper_arm", 0.0255, 275.1),
    ("forearm", 0.0138, 264.3),
    ("hand", 0.0056, 78.0),
];

fn build(text: &str) -> evasolve::Result<evasolve::human::urdf_out::Robot> {
    evasolve::human::parse(text, "test.body.yaml", "test.body.yaml")
}

#[test]
fn de_leva_masses_and_lengths_are_the_fractions_times_mass_and_height() {
    let (h, m) = (1.62, 57.5);
    let robot = build(&format!(
        "layout: whole-body\nanthropometry: de-leva-female\nheight: {h}\nmass: {m}\n"
    ))
    .unwrap();
    let r = raw(&evasolve::human::urdf_out::write(&robot));
    for (seg, frac, mm) in DE_LEVA_FEMALE {
        let name = if seg == "trunk" || seg == "head" {
            seg.to_string()
        } else {
            format!("left_{seg}")
        };
        assert_relative_eq!(link(&r, &name).inertial.mass.value, frac * m, max_relative = 1e-9);
        let _ = mm;
    }
    let length = |mm: f64| mm / 1000.0 * h / 1.735;
    // Joint origins along the left leg and arm give the segment lengths.
    let y = |j: &str| joint(&r, j).origin.xyz[1];
    assert_relative_eq!(-y("left_knee"), length(368.5), max_relative = 1e-9);
    assert_relative_eq!(-y("left_ankle_flexion"), length(432.3), max_relative = 1e-9);
    assert_relative_eq!(-y("left_elbow"), length(275.1), max_relative = 1e-9);
    assert_relative_eq!(-y("left_forearm_rotation"), length(264.3), max_relative = 1e-9);
    assert_relative_eq!(y("neck"), length(614.8), max_relative = 1e-9);
    // The whole body weighs the body mass: the fractions sum to 1 (0.9999 as published).
    assert_relative_eq!(robot.total_mass(), 0.9999 * m, max_relative = 1e-9);
    // The upper arm's centre of mass is 0.5754 of its length below the shoulder, and its
    // moment about the medio-lateral axis m (0.260 L)^2 (transverse radius).
    let ua = &link(&r, "left_upper_arm").inertial;
    assert_relative_eq!(-ua.origin.xyz[1], 0.5754 * length(275.1), max_relative = 1e-9);
    assert_relative_eq!(
        ua.inertia.izz,
        0.0255 * m * (0.260 * length(275.1)).powi(2),
        max_relative = 1e-8
    );
    // In the sagittal layout the limbs carry both sides.
    let sag = build(&format!(
        "layout: sagittal\nanthropometry: de-leva-male\nheight: {h}\nmass: {m}\n"
    ))
    .unwrap();
    let thigh = sag.link("upper_leg").unwrap().inertial.unwrap().0;
    assert_relative_eq!(thigh, 2.0 * 0.1416 * m, max_relative = 1e-12);
    assert_relative_eq!(sag.total_mass(), m, max_relative = 1e-12);
}

/// Body-file masses take `kg` and `g`: the subject's, a segment's and the payload's give the
/// links that the plain kilograms give.
#[test]
fn body_masses_take_kilograms_or_grams() {
    let text = |body: &str, seg: &str, pay: &str| {
        format!(
            "layout: sagittal\nanthropometry: de-leva-male\nheight: 1.8\nmass: {body}\nsegments:\n  hand: {{ mass: {seg} }}\npayload: {{ mass: {pay}, box: [0.5, 0.5, 0.5] }}\n"
        )
    };
    let plain = raw(&evasolve::human::urdf_out::write(
        &build(&text("75", "0.6", "20")).unwrap(),
    ));
    for (body, seg, pay) in [("75 kg", "600 g", "20 kg"), ("75000 g", "0.6 kg", "20000 g")] {
        let r = raw(&evasolve::human::urdf_out::write(
            &build(&text(body, seg, pay)).unwrap(),
        ));
        assert_eq!(r.links.len(), plain.links.len());
        for (a, b) in r.links.iter().zip(&plain.links) {
            assert_eq!(a.name, b.name);
            assert_relative_eq!(a.inertial.mass.value, b.inertial.mass.value, max_relative = 1e-12);
            assert_relative_eq!(a.inertial.inertia.ixx, b.inertial.inertia.ixx, max_relative = 1e-12);
        }
    }
    let total = |t: &str| build(t).unwrap().total_mass();
    assert!(
        total(&text("75", "0.6", "20")) > 75.0 + 20.0 - 1.0,
        "the payload is counted"
    );
}

#[test]
fn dempster_masses_follow_winter_table_4_1() {
    let robot = build("layout: whole-body\nanthropometry: dempster\nheight: 1.8\nmass: 80\n").unwrap();
    for (name, frac) in [
        ("left_upper_leg", 0.100),
        ("left_lower_leg", 0.0465),
        ("trunk", 0.497),
        ("head", 0.081),
        ("right_hand", 0.006),
    ] {
        assert_relative_eq!(
            robot.link(name).unwrap().inertial.unwrap().0,
            frac * 80.0,
            max_relative = 1e-12
        );
    }
    assert_relative_eq!(robot.total_mass(), 80.0, max_relative = 1e-12);
}

fn mirror_pose(p: &Pose) -> Pose {
    let m = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, -1.0));
    Pose {
        rot: m * p.rot * m,
        pos: m * p.pos,
    }
}

fn inverse(p: &Pose) -> Pose {
    Pose {
        rot: p.rot.transpose(),
        pos: -(p.rot.transpose() * p.pos),
    }
}

#[test]
fn whole_body_is_a_mirror_image_and_its_mass_adds_up() {
    let text = "layout: whole-body\nanthropometry: de-leva-male\nheight: 1.741\nmass: 73\n\
                suit:\n  segments:\n    upper_arm: { mass: 1.5, com: 0.5, gyration: [0.3, 0.1, 0.3] }\n    \
                lower_leg: { mass: 2.0, com: [0.01, -0.2, 0.02], inertia: { ixx: 0.02, iyy: 0.004, izz: 0.02, ixz: 0.001 } }\n  \
                plss: { mass: 66.46, box: [0.166, 0.813, 0.5], offset: [-0.23, 0.4, 0] }\n\
                payload: { mass: 300, box: [1.0, 0.8, 0.6], offset: [0.2, 0, 0] }\n";
    let robot = build(text).unwrap();
    assert_relative_eq!(
        robot.total_mass(),
        73.0 + 2.0 * (1.5 + 2.0) + 66.46 + 300.0,
        max_relative = 1e-12
    );
    let model = evasolve::parsers::urdf::parse(&evasolve::human::urdf_out::write(&robot), "wb.urdf").unwrap();
    assert_eq!(model.nv(), 26);
    // Same values on both sides: the arms mirror each other in the world (the trunk stays
    // upright with the legs at 0), the legs relative to the trunk.
    let mut rng = evasolve::multibody::sampling::Rng::new(7);
    let mut data = Data::new(&model);
    for _ in 0..20 {
        let mut q = vec![0.0; model.nv()];
        for d in 0..model.nv() {
            let name = &model.dofs[d].name;
            if let Some(base) = name.strip_prefix("left_") {
                let v = rng.uniform(-1.0, 1.0);
                q[d] = v;
                q[model.dof(&format!("right_{base}")).unwrap()] = v;
            }
        }
        let legs_zero: Vec<f64> = (0..model.nv())
            .map(|d| {
                if model.dofs[d].name.contains("shoulder")
                    || model.dofs[d].name.contains("elbow")
                    || model.dofs[d].name.contains("wrist")
                    || model.dofs[d].name.contains("forearm")
                {
                    q[d]
                } else {
                    0.0
                }
            })
            .collect();
        kinematics::positions(&model, &mut data, &legs_zero);
        for f in 0..model.frames.len() {
            let name = &model.frames[f].name;
            let Some(base) = name.strip_prefix("left_") else {
                continue;
            };
            if !(base.contains("arm")
                || base.contains("hand")
                || base.contains("wrist")
                || base.contains("shoulder")
                || base.contains("elbow"))
            {
                continue;
            }
            let l = kinematics::frame_pose(&model, &data, f);
            let r = kinematics::frame_pose(&model, &data, model.frame(&format!("right_{base}")).unwrap());
            let m = mirror_pose(&r);
            assert!(
                (l.pos - m.pos).norm() < 1e-12 && (l.rot - m.rot).norm() < 1e-12,
                "{name}"
            );
        }
        kinematics::positions(&model, &mut data, &q);
        let trunk = kinematics::frame_pose(&model, &data, model.frame("trunk").unwrap());
        for base in ["foot", "lower_leg", "upper_leg"] {
            let rel = |side: &str| {
                inverse(&trunk).compose(&kinematics::frame_pose(
                    &model,
                    &data,
                    model.frame(&format!("{side}_{base}")).unwrap(),
                ))
            };
            let (l, r) = (rel("left"), mirror_pose(&rel("right")));
            // Leg frames sit at the hip, knee and ankle on the left, at the ankle and knee on the
            // right: compare the ankles (foot frames) and the rotations of every segment.
            assert!((l.rot - r.rot).norm() < 1e-12, "{base} rotation");
            if base == "foot" {
                assert!((l.pos - r.pos).norm() < 1e-12, "foot position");
            }
        }
    }
    // Segment inertias mirror: the right lower leg's products ixz, iyz change sign.
    let (ml, cl, il) = robot.link("left_lower_leg").unwrap().inertial.unwrap();
    let (mr, cr, ir) = robot.link("right_lower_leg").unwrap().inertial.unwrap();
    assert_eq!(ml, mr);
    let m = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, -1.0));
    assert!((il - m * ir * m).norm() < 1e-15);
    // The left frame is at the knee, the right at the ankle: the centres of mass, measured from
    // the knee, mirror.
    let knee_l = Vector3::zeros();
    let knee_r = Vector3::new(
        0.0,
        robot.joints.iter().find(|j| j.name == "right_knee").unwrap().xyz.y,
        0.0,
    );
    assert!(((cl - knee_l) - m * (cr - knee_r)).norm() < 1e-12, "{cl} {cr}");
}

/// Numerical integration of a frustum's inertia over (y, r) slices (theta analytically).
fn frustum_numeric(r0: f64, r1: f64, h: f64, mass: f64) -> (f64, f64, f64) {
    let (ny, nr) = (2000, 400);
    let (mut m, mut my, mut ixx0, mut iyy) = (0.0, 0.0, 0.0, 0.0);
    for i in 0..ny {
        let y = (i as f64 + 0.5) * h / ny as f64;
        let rad = r0 + (r1 - r0) * y / h;
        for k in 0..nr {
            let r = (k as f64 + 0.5) * rad / nr as f64;
            let dv = r * (rad / nr as f64) * (h / ny as f64); // times 2 pi below
            m += dv;
            my += dv * y;
            // x^2 + z^2 = r^2 averages over theta to r^2; z^2 alone to r^2 / 2.
            iyy += dv * r * r;
            ixx0 += dv * (y * y + r * r / 2.0);
        }
    }
    let rho = mass / m;
    let yc = my / m;
    (yc, rho * ixx0 - mass * yc * yc, rho * iyy)
}

#[test]
fn hanavan_shapes_match_closed_forms_and_integration() {
    let (m, h) = (3.0, 0.4);
    // Cylinder: m (3 R^2 + h^2) / 12 and m R^2 / 2.
    let (c, t) = shapes::inertia(Shape::Frustum { r0: 0.05, r1: 0.05 }, m, h);
    assert_relative_eq!(c.y, h / 2.0, epsilon = 1e-15);
    assert_relative_eq!(t[(0, 0)], m * (3.0 * 0.0025 + h * h) / 12.0, max_relative = 1e-12);
    assert_relative_eq!(t[(1, 1)], m * 0.0025 / 2.0, max_relative = 1e-12);
    // Cone with its base at y = 0: centroid h / 4, 3 m R^2 / 20 + 3 m h^2 / 80, 3 m R^2 / 10.
    let r = 0.06;
    let (c, t) = shapes::inertia(Shape::Frustum { r0: r, r1: 0.0 }, m, h);
    assert_relative_eq!(c.y, h / 4.0, max_relative = 1e-12);
    assert_relative_eq!(
        t[(2, 2)],
        3.0 * m * r * r / 20.0 + 3.0 * m * h * h / 80.0,
        max_relative = 1e-12
    );
    assert_relative_eq!(t[(1, 1)], 3.0 * m * r * r / 10.0, max_relative = 1e-12);
    // A general frustum against integration.
    let (c, t) = shapes::inertia(Shape::Frustum { r0: 0.065, r1: 0.042 }, m, h);
    let (yc, it, ia) = frustum_numeric(0.065, 0.042, h, m);
    assert_relative_eq!(c.y, yc, max_relative = 1e-6);
    assert_relative_eq!(t[(0, 0)], it, max_relative = 1e-5);
    assert_relative_eq!(t[(2, 2)], it, max_relative = 1e-5);
    assert_relative_eq!(t[(1, 1)], ia, max_relative = 1e-5);
    // Elliptical cylinder a = b is a cylinder; sphere 2 m r^2 / 5; box m (b^2 + c^2) / 12.
    let (_, e) = shapes::inertia(Shape::EllipticalCylinder { a: 0.05, b: 0.05 }, m, h);
    let (_, cy) = shapes::inertia(Shape::Frustum { r0: 0.05, r1: 0.05 }, m, h);
    assert!((e - cy).norm() < 1e-15);
    let (_, s) = shapes::inertia(Shape::Ellipsoid { semi: [0.1; 3] }, m, h);
    assert_relative_eq!(s[(0, 0)], 0.4 * m * 0.01, max_relative = 1e-12);
    let (_, b) = shapes::inertia(Shape::Box { sides: [0.1, 0.2, 0.3] }, m, h);
    assert_relative_eq!(b[(0, 0)], m * (0.04 + 0.09) / 12.0, max_relative = 1e-12);
    assert_relative_eq!(b[(2, 2)], m * (0.01 + 0.04) / 12.0, max_relative = 1e-12);
    // Through a body file: a frustum upper arm puts its centre of mass at the centroid.
    let robot = build(
        "layout: whole-body\nanthropometry: de-leva-male\nheight: 1.741\nmass: 73\n\
         segments:\n  upper_arm: { shape: { frustum: [0.05, 0.035] }, source: test }\n  hand: { shape: { box: [0.03, 0.09, 0.08] } }\n",
    )
    .unwrap();
    let (mass, com, ten) = robot.link("left_upper_arm").unwrap().inertial.unwrap();
    let l = 0.2817;
    let (c, t) = shapes::inertia(Shape::Frustum { r0: 0.05, r1: 0.035 }, mass, l);
    assert_relative_eq!(-com.y, c.y, max_relative = 1e-12);
    assert!((ten - t).norm() < 1e-15);
}

/// Runs `evasolve model` on `body_text` written as `name`: its exit code and standard error,
/// checking that a failed run wrote nothing.
pub(crate) fn model_cli(body_text: &str, name: &str) -> (i32, String) {
    let dir = tempfile::tempdir().unwrap();
    let body = dir.path().join(name);
    std::fs::write(&body, body_text).unwrap();
    let out = dir.path().join("out.urdf");
    let o = Command::new(env!("CARGO_BIN_EXE_evasolve"))
        .arg("model")
        .arg(&body)
        .arg("-o")
        .arg(&out)
        .output()
        .unwrap();
    let code = o.status.code().unwrap_or(-1);
    if code != 0 {
        assert!(!out.exists(), "a failed model run wrote its output");
    }
    (code, String::from_utf8_lossy(&o.stderr).into_owned())
}

#[test]
fn bad_body_files_are_refused_in_one_line() {
    let base = "layout: whole-body\nanthropometry: de-leva-male\nheight: 1.8\nmass: 75\n";
    let cases: &[(&str, &[&str])] = &[
        (
            "layout: sagittal\nanthropometry: de-leva-mal\nheight: 1.8\nmass: 75\n",
            &["anthropometry", "de-leva-mal", "de-leva-male"],
        ),
        (
            "layout: sagittal\nanthropometry: dempster\nheight: -1.8\nmass: 75\n",
            &[
                "line 3, key 'height'",
                "height -1.8 m is not a human stature",
                "ANSUR II",
            ],
        ),
        (
            "layout: sagittal\nanthropometry: dempster\nheight: 1.8\nmass: 0\n",
            &["line 4, key 'mass'", "mass 0 kg is not a human body mass"],
        ),
        // Unit slips and typos: the stature in cm or mm without the unit, a mass with a zero
        // too many, a body no survey holds; and a segment heavier than the whole body.
        (
            "layout: sagittal\nanthropometry: dempster\nheight: 188\nmass: 75\n",
            &["line 3, key 'height': height 188 m: did you mean 188 cm?"],
        ),
        (
            "layout: sagittal\nanthropometry: dempster\nheight: 1880\nmass: 75\n",
            &["height 1880 m: did you mean 1880 mm?"],
        ),
        (
            "layout: sagittal\nanthropometry: dempster\nheight: 1.88\nmass: 9800\n",
            &[
                "line 4, key 'mass'",
                "mass 9800 kg is not a human body mass",
                "35-150 kg",
            ],
        ),
        (
            "layout: sagittal\nanthropometry: dempster\nheight: 1.95\nmass: 40\n",
            &["line 4, key 'mass'", "body mass index of 10.5"],
        ),
        (
            &format!("{base}segments:\n  forearm:\n    mass: 80\n"),
            &[
                "line 7, key 'segments.forearm.mass'",
                "80 kg is more than the whole body's mass 75 kg",
            ],
        ),
        (
            &format!("{base}segments:\n  forearm: {{ mass: -1 }}\n"),
            &["segments.forearm.mass", "negative"],
        ),
        (
            &format!("{base}segments:\n  hand: {{ shape: {{ box: [0.03, 0, 0.08] }} }}\n"),
            &["segments.hand.shape.box", "positive"],
        ),
        (
            &format!("{base}payload: {{ mass: 300, box: [1, -0.5, 1] }}\n"),
            &["payload.box", "positive"],
        ),
        (
            &format!("{base}payload: {{ mass: -3, box: [1, 1, 1] }}\n"),
            &["payload.mass"],
        ),
        (
            &format!("{base}segments:\n  thigh: {{ mass: 9 }}\n"),
            &["segments.thigh", "no segment"],
        ),
        (
            &format!("{base}joint_limits:\n  kne: {{ upper: 100 deg }}\n"),
            &["joint_limits.kne", "knee"],
        ),
        (
            "layout: sagittal\nsegments:\n  hand: { mass: 1 }\n",
            &["segments.", "length"],
        ),
        (&format!("{base}colour: blue\n"), &["colour"]),
        (
            &format!("{base}payload: {{ mass: 30 deg, box: [1, 1, 1] }}\n"),
            &["payload.mass", "is a mass", "kg or g"],
        ),
    ];
    for (text, words) in cases {
        let (code, err) = model_cli(text, "bad.body.yaml");
        assert_eq!(code, 2, "{text}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(err.contains("bad.body.yaml"), "{err}");
        for w in *words {
            assert!(err.contains(w), "'{w}' not in: {err}");
        }
    }
}

#[test]
fn model_writes_a_urdf_that_reads_back() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sub/wb.urdf");
    let o = Command::new(env!("CARGO_BIN_EXE_evasolve"))
        .args(["model", "robots/astronaut_whole_body.body.yaml", "-o"])
        .arg(&out)
        .current_dir(root())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let model = evasolve::parsers::urdf::load(Path::new(&out)).unwrap();
    assert_relative_eq!(model.total_mass(), 73.0 + 66.46 + 1201.4, max_relative = 1e-9);
}

/// Every generated segment carries its envelope as `<collision>`: the solid of its own mass at
/// 1050 kg/m^3 (a cylinder joint to joint for limbs and trunk, a sphere for the head, a box for
/// the foot), read back here with urdf-rs; the PLSS and payload carry their boxes.
#[test]
fn generated_segments_carry_their_equal_volume_envelope() {
    let robot = build(
        "layout: whole-body\nanthropometry: de-leva-female\nheight: 1.62\nmass: 57.5\n\
         suit: { plss: { mass: 66.46, box: [0.166, 0.813, 0.5], offset: [-0.23, 0.4, 0] } }\n\
         payload: { mass: 300, box: [1.0, 0.8, 0.6] }\n",
    )
    .unwrap();
    let r = raw(&evasolve::human::urdf_out::write(&robot));
    let mut seen = 0;
    for l in &r.links {
        let [c] = l.collision.as_slice() else {
            assert!(l.collision.is_empty(), "{}: more than one collision", l.name);
            continue;
        };
        seen += 1;
        let volume = match &c.geometry {
            urdf_rs::Geometry::Cylinder { radius, length } => std::f64::consts::PI * radius * radius * length,
            urdf_rs::Geometry::Sphere { radius } => 4.0 / 3.0 * std::f64::consts::PI * radius.powi(3),
            urdf_rs::Geometry::Box { size } => size[0] * size[1] * size[2],
            other => panic!("{}: {other:?}", l.name),
        };
        match l.name.as_str() {
            "plss" => assert_relative_eq!(volume, 0.166 * 0.813 * 0.5, max_relative = 1e-9),
            "payload" => assert_relative_eq!(volume, 1.0 * 0.8 * 0.6, max_relative = 1e-9),
            _ => assert_relative_eq!(volume, l.inertial.mass.value / 1050.0, max_relative = 1e-8),
        }
    }
    // 2 x (foot, lower leg, thigh, upper arm, forearm, hand) + trunk + head + PLSS + payload.
    assert_eq!(seen, 16);
    // The upper arm's cylinder runs from the shoulder to the elbow: centred half-way, along y.
    let ua = &link(&r, "left_upper_arm").collision[0];
    let elbow = joint(&r, "left_elbow").origin.xyz;
    for k in 0..3 {
        assert!((ua.origin.xyz[k] - 0.5 * elbow[k]).abs() < 1e-9, "{:?}", ua.origin.xyz);
    }
    let rot = nalgebra::Rotation3::from_euler_angles(ua.origin.rpy[0], ua.origin.rpy[1], ua.origin.rpy[2]);
    assert!((rot * Vector3::z()).cross(&Vector3::y()).norm() < 1e-9);
    // And clearance reads them as the segments' shapes, no longer the boxes of their inertia.
    let model = evasolve::parsers::urdf::parse(&evasolve::human::urdf_out::write(&robot), "wb.urdf").unwrap();
    let trunk: Vec<_> = model.shapes.items.iter().filter(|s| s.link == "trunk").collect();
    assert_eq!(trunk.len(), 1);
    assert_eq!(trunk[0].source, "collision");
}
