//! The task's `payload` key: a payload given in the task gives the model, and the torques, that
//! the same payload written into the URDF gives; the box inertia against summed point masses;
//! the mass-only form, lists and `set_key`; the summary, table and drawn box; bad input.

use crate::common;

use std::path::{Path, PathBuf};

use evasolve::multibody::model::Model;
use evasolve::multibody::payload::{self, box_inertia, Mount, Payload, Shape};
use evasolve::spatial::Pose;
use evasolve::task::Task;
use nalgebra::{Matrix3, Vector3};

use common::{evasolve, files_under, root};

fn emu_text() -> String {
    std::fs::read_to_string(root().join("robots/astronaut_emu.urdf")).unwrap()
}

/// The paper's circle task on `robot` at 20 samples per second, with `extra` appended.
fn circle_task(robot: &Path, extra: &str) -> String {
    let text = std::fs::read_to_string(root().join("tasks/spartan_circle.yaml")).unwrap();
    let text = text
        .replace(
            "robot: ../robots/astronaut_emu.urdf",
            &format!("robot: {}", robot.display()),
        )
        .replace("rate: 100", "rate: 20");
    assert!(text.contains(&format!("robot: {}", robot.display())));
    format!("{text}\n{extra}")
}

fn parse(text: &str) -> Task {
    evasolve::task::parse(text, "payload_task.yaml", &root().join("tasks"), "payload_task").unwrap()
}

/// Writes `text` as a URDF in `dir`.
fn write_urdf(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// An `<inertial>` with mass `m`, the box's diagonal inertia, at `com` turned by `rpy`. `{:?}`
/// writes the shortest text that reads back as the same number.
fn inertial(m: f64, size: [f64; 3], com: [f64; 3], rpy: [f64; 3]) -> String {
    let t = box_inertia(m, size);
    format!(
        "<inertial><origin xyz=\"{:?} {:?} {:?}\" rpy=\"{:?} {:?} {:?}\"/><mass value=\"{m:?}\"/>\
         <inertia ixx=\"{:?}\" ixy=\"0\" ixz=\"0\" iyy=\"{:?}\" iyz=\"0\" izz=\"{:?}\"/></inertial>",
        com[0],
        com[1],
        com[2],
        rpy[0],
        rpy[1],
        rpy[2],
        t[(0, 0)],
        t[(1, 1)],
        t[(2, 2)]
    )
}

/// The URDF text with the `payload` link's inertial replaced.
fn with_payload_inertial(text: &str, inertial: &str) -> String {
    let start = text.find("<link name=\"payload\">").unwrap();
    let end = start + text[start..].find("</link>").unwrap();
    format!("{}<link name=\"payload\">{inertial}{}", &text[..start], &text[end..])
}

/// Largest difference of the torques over their largest magnitude.
fn relative_torque_difference(a: &Task, b: &Task) -> f64 {
    let sa = evasolve::solve::solve(a).unwrap();
    let sb = evasolve::solve::solve(b).unwrap();
    assert_eq!(sa.tau.len(), sb.tau.len());
    let scale = sb.tau.iter().fold(0.0f64, |m, t| m.max(t.abs()));
    assert!(scale > 0.1, "torques too small to compare: {scale}");
    let diff = sa
        .tau
        .iter()
        .zip(&sb.tau)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    diff / scale
}

/// Every body's lumped inertia, the base's, the frames and the derived constants agree.
fn assert_same_model(a: &Model, b: &Model) {
    assert_eq!(a.bodies.len(), b.bodies.len());
    let close = |x: &evasolve::multibody::model::Inertia, y: &evasolve::multibody::model::Inertia, what: &str| {
        let s = 1.0 + y.mass + y.tensor.norm();
        assert!(
            (x.mass - y.mass).abs() <= 1e-12 * s,
            "{what}: mass {} vs {}",
            x.mass,
            y.mass
        );
        assert!(
            (x.com - y.com).norm() <= 1e-12 * (1.0 + y.com.norm()),
            "{what}: com {} vs {}",
            x.com,
            y.com
        );
        assert!(
            (x.tensor - y.tensor).norm() <= 1e-12 * s,
            "{what}: {} vs {}",
            x.tensor,
            y.tensor
        );
    };
    for (x, y) in a.bodies.iter().zip(&b.bodies) {
        assert_eq!(x.link, y.link);
        close(&x.inertia, &y.inertia, &x.link);
    }
    close(&a.base_inertia, &b.base_inertia, "base");
    let names = |m: &Model| m.frames.iter().map(|f| (f.name.clone(), f.body)).collect::<Vec<_>>();
    assert_eq!(names(a), names(b));
    for (x, y) in a.frames.iter().zip(&b.frames) {
        assert!((x.offset.pos - y.offset.pos).norm() < 1e-12, "frame {}", x.name);
        assert!((x.offset.rot - y.offset.rot).norm() < 1e-12, "frame {}", x.name);
        close(&x.inertia, &y.inertia, &x.name);
    }
    let joints = |m: &Model| {
        m.joints
            .iter()
            .map(|j| (j.name.clone(), j.parent.clone(), j.child.clone()))
            .collect::<Vec<_>>()
    };
    assert_eq!(joints(a), joints(b));
    assert_eq!(a.massless, b.massless);
    assert_eq!(a.structure, b.structure);
    assert_eq!(a.parents, b.parents);
    assert!((a.total_mass() - b.total_mass()).abs() < 1e-9);
}

#[test]
fn a_task_payload_gives_the_torques_of_the_same_payload_written_into_the_urdf() {
    let tmp = tempfile::tempdir().unwrap();
    let (m, size, com, axes) = (300.0, [1.0, 0.8, 0.9], [0.1, -0.05, 0.2], [0.1, 0.2, -0.3]);
    let edited = with_payload_inertial(&emu_text(), &inertial(m, size, com, axes));
    let urdf = write_urdf(tmp.path(), "edited.urdf", &edited);
    let from_urdf = parse(&circle_task(&urdf, ""));
    let from_task = parse(&circle_task(
        &root().join("robots/astronaut_emu.urdf"),
        "payload: { link: payload, mass: 300, box: [1.0, 80 cm, 900 mm], com: [0.1, -0.05, 0.2], axes: [0.1 rad, 0.2, -0.3] }\n",
    ));
    assert_same_model(&from_task.model, &from_urdf.model);
    assert!(from_task.warnings.is_empty(), "{:?}", from_task.warnings);
    let d = relative_torque_difference(&from_task, &from_urdf);
    assert!(d < 1e-12, "torques differ by {d:e} of their largest");
    // The payload matters: the file's 1201.4 kg payload gives other torques.
    let original = parse(&circle_task(&root().join("robots/astronaut_emu.urdf"), ""));
    assert!(relative_torque_difference(&original, &from_urdf) > 0.1);
}

#[test]
fn the_attach_form_equals_a_urdf_with_the_extra_fixed_link() {
    let tmp = tempfile::tempdir().unwrap();
    let (size, com, axes) = ([0.3, 0.2, 0.25], [0.02, 0.0, -0.03], [0.0, 0.4, 0.1]);
    let (offset, rpy) = ([0.1, -0.2, 0.05], [0.3, -0.1, 1.2]);
    // On the trunk (a moving body with the PLSS already fixed to it) and on the hand's frame.
    for parent in ["trunk", "hand_com"] {
        let extra = format!(
            "  <link name=\"tool_bag\">{}</link>\n  <joint name=\"tool_bag_mount\" type=\"fixed\"><parent link=\"{parent}\"/>\
             <child link=\"tool_bag\"/><origin xyz=\"{:?} {:?} {:?}\" rpy=\"{:?} {:?} {:?}\"/></joint>\n</robot>",
            inertial(12.0, size, com, axes),
            offset[0],
            offset[1],
            offset[2],
            rpy[0],
            rpy[1],
            rpy[2]
        );
        let edited = emu_text().replace("</robot>", &extra);
        let urdf = write_urdf(tmp.path(), "with_bag.urdf", &edited);
        let from_urdf = parse(&circle_task(&urdf, ""));
        let key = format!(
            "payload:\n  attach: {parent}\n  name: tool_bag\n  mass: 12\n  box: [0.3, 0.2, 0.25]\n  com: [0.02, 0, -0.03]\n  axes: [0, 0.4, 0.1]\n  offset: [0.1, -0.2, 0.05]\n  rpy: [0.3, -0.1, 1.2]\n"
        );
        let from_task = parse(&circle_task(&root().join("robots/astronaut_emu.urdf"), &key));
        assert_same_model(&from_task.model, &from_urdf.model);
        let d = relative_torque_difference(&from_task, &from_urdf);
        assert!(
            d < 1e-12,
            "attached to {parent}: torques differ by {d:e} of their largest"
        );
    }
}

/// `payload::apply` on every robot of the repository (and the public ones when present): a new
/// link on every link in turn, against the URDF reader given the link written in.
#[test]
fn applying_a_payload_equals_reading_it_from_the_urdf_on_every_robot() {
    let mut robots = common::repo_robots();
    robots.extend(common::shared_robots());
    let mut checked = 0;
    for path in robots {
        let text = std::fs::read_to_string(&path).unwrap();
        let Ok(model) = evasolve::parsers::urdf::parse(&text, "robot.urdf") else {
            continue;
        };
        for (k, frame) in model.frames.iter().enumerate().step_by(3) {
            let p = Payload {
                link: "extra_mass".into(),
                mount: Mount::Attach {
                    parent: frame.name.clone(),
                    origin: Pose::from_xyz_rpy([0.05, 0.1, -0.02], [0.2, 0.0, -0.4]),
                },
                mass: 2.5 + k as f64,
                shape: Shape::Box {
                    size: [0.1, 0.2, 0.3],
                    frame: Pose::from_xyz_rpy([0.01, 0.02, 0.03], [0.5, 0.1, 0.0]),
                },
            };
            let applied = payload::apply(&model, &[p]).unwrap();
            let extra = format!(
                "<link name=\"extra_mass\">{}</link><joint name=\"extra_mass_mount\" type=\"fixed\"><parent link=\"{}\"/>\
                 <child link=\"extra_mass\"/><origin xyz=\"0.05 0.1 -0.02\" rpy=\"0.2 0 -0.4\"/></joint></robot>",
                inertial(2.5 + k as f64, [0.1, 0.2, 0.3], [0.01, 0.02, 0.03], [0.5, 0.1, 0.0]),
                frame.name
            );
            let end = text.rfind("</robot>").unwrap();
            let written = format!("{}{extra}", &text[..end]);
            let read = evasolve::parsers::urdf::parse(&written, "robot.urdf").unwrap();
            assert_same_model(&applied, &read);
            // Taken off again, the model is the file's.
            assert_same_model(&payload::removed(&applied), &model);
            checked += 1;
        }
    }
    assert!(checked >= 10, "only {checked} robots and links checked");
}

/// The inertia of a box of point masses on an n x n x n grid, about its centre of mass, in the
/// frame where the box is centred at `centre` with axes `rot`: the midpoint sums give each
/// `sum x^2` as `a^2 (1 - 1/n^2) / 12` of the exact integral.
fn grid_inertia(
    m: f64,
    size: [f64; 3],
    centre: Vector3<f64>,
    rot: Matrix3<f64>,
    n: usize,
) -> (Vector3<f64>, Matrix3<f64>) {
    let dm = m / (n * n * n) as f64;
    let at = |k: usize, side: f64| ((k as f64 + 0.5) / n as f64 - 0.5) * side;
    let mut first = Vector3::zeros();
    let mut second = Matrix3::zeros();
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                let p = rot * Vector3::new(at(i, size[0]), at(j, size[1]), at(k, size[2])) + centre;
                first += p * dm;
                second += p * p.transpose() * dm;
            }
        }
    }
    let com = first / m;
    // About the centre of mass: sum m (|r|^2 I - r r^T) with r from the centre of mass.
    let about = second - com * com.transpose() * m;
    (com, Matrix3::identity() * about.trace() - about)
}

#[test]
fn the_box_inertia_is_the_sum_of_its_point_masses() {
    let (m, size) = (300.0, [1.0, 0.8, 0.9]);
    let n = 80;
    let (com, tensor) = grid_inertia(m, size, Vector3::zeros(), Matrix3::identity(), n);
    assert!(com.norm() < 1e-12);
    let t = box_inertia(m, size);
    // The grid's moments fall short of the box's by 1/n^2 of them.
    let tol = 1.5 / (n * n) as f64;
    assert!((tensor - t).norm() <= tol * t.norm(), "{tensor} vs {t}");
    assert!(
        (tensor - t).norm() > 0.1 * tol * t.norm(),
        "the grid should differ by its 1/n^2"
    );
    // Turned and moved: the payload's inertia in the link frame.
    let frame = Pose::from_xyz_rpy([0.1, -0.05, 0.2], [0.1, 0.2, -0.3]);
    let p = Payload {
        link: "payload".into(),
        mount: Mount::Replace,
        mass: m,
        shape: Shape::Box { size, frame },
    };
    let got = p.inertia(&evasolve::multibody::model::Inertia::ZERO);
    let (com, tensor) = grid_inertia(m, size, frame.pos, frame.rot, n);
    assert!((got.com - com).norm() < 1e-12);
    assert!(
        (got.tensor - tensor).norm() <= tol * t.norm(),
        "{} vs {tensor}",
        got.tensor
    );
    assert!(got.tensor[(0, 1)].abs() > 1.0, "the turned box has products of inertia");
}

#[test]
fn a_mass_alone_scales_the_file_inertia_and_says_so() {
    let robot = root().join("robots/astronaut_emu.urdf");
    let original = parse(&circle_task(&robot, ""));
    let task = parse(&circle_task(&robot, "payload: { link: payload, mass: 600.7 }\n"));
    let f = task.model.frame("payload").unwrap();
    let (before, after) = (original.model.frames[f].inertia, task.model.frames[f].inertia);
    assert_eq!(after.mass, 600.7);
    assert!((after.tensor - before.tensor * 0.5).norm() < 1e-12 * before.tensor.norm());
    assert_eq!(task.warnings.len(), 1, "{:?}", task.warnings);
    let w = &task.warnings[0];
    assert!(w.contains("key 'payload.mass'") && w.contains("scaled by 0.5"), "{w}");
    assert!((task.model.total_mass() - original.model.total_mass() + 600.7).abs() < 1e-9);
}

/// `kg` and `g` on a payload's mass give the model that the plain number of kilograms gives.
#[test]
fn a_payload_mass_takes_kilograms_or_grams() {
    let robot = root().join("robots/astronaut_emu.urdf");
    let with = |mass: &str| {
        parse(&circle_task(
            &robot,
            &format!("payload: {{ link: payload, mass: {mass}, box: [1, 0.8, 0.9] }}\n"),
        ))
    };
    let plain = with("300");
    let f = plain.model.frame("payload").unwrap();
    assert_eq!(plain.model.frames[f].inertia.mass, 300.0);
    for mass in ["300 kg", "300kg", "300000 g", "3e5 g"] {
        let task = with(mass);
        let (a, b) = (task.model.frames[f].inertia, plain.model.frames[f].inertia);
        assert!((a.mass - 300.0).abs() < 1e-12 * 300.0, "{mass}: {}", a.mass);
        assert!((a.tensor - b.tensor).norm() < 1e-12 * b.tensor.norm(), "{mass}");
    }
}

/// The grasped payload's mass takes `kg` and `g` too: the same mass and box inertia.
#[test]
fn a_grasped_payload_mass_takes_kilograms_or_grams() {
    let text = std::fs::read_to_string(root().join("tasks/two_hand_box.yaml")).unwrap();
    let with = |mass: &str| {
        let t = text.replacen("    mass: 6\n", &format!("    mass: {mass}\n"), 1);
        assert!(t.contains(mass));
        let task = parse(&t);
        let g = task.grasp.unwrap();
        (g.payload.mass, g.payload.inertia)
    };
    let (m, i) = with("6");
    assert_eq!(m, 6.0);
    for mass in ["6 kg", "6000 g"] {
        let (m2, i2) = with(mass);
        assert!((m2 - 6.0).abs() < 1e-12, "{mass}: {m2}");
        assert!((i2 - i).norm() < 1e-12 * i.norm(), "{mass}");
    }
}

#[test]
fn a_list_of_payloads_and_set_key_by_index() {
    let robot = root().join("robots/astronaut_emu.urdf");
    let key = "payload:\n  - link: payload\n    mass: 300\n    box: [1, 0.8, 0.9]\n  - attach: trunk\n    name: tool_bag\n    mass: 12\n    box: [0.3, 0.2, 0.25]\n";
    let text = circle_task(&robot, key);
    let task = parse(&text);
    assert_eq!(task.model.payloads.len(), 2);
    let base = parse(&circle_task(&robot, ""));
    let want = base.model.total_mass() - 1201.4 + 300.0 + 12.0;
    assert!((task.model.total_mass() - want).abs() < 1e-9);

    // A sweep sets `payload.1.mass` in the document and builds again on the task's model: the
    // payloads already on it are taken off first, so the result is the fresh task's.
    let mut doc: serde_yaml::Value = serde_yaml::from_str(&text).unwrap();
    evasolve::task::builder::set_key(&mut doc, "payload.1.mass", 20.0.into()).unwrap();
    let dir = root().join("tasks");
    let again = evasolve::task::from_value(&doc, "payload_task", &dir, Some(&task.model)).unwrap();
    let fresh = parse(&text.replace("mass: 12", "mass: 20"));
    assert_same_model(&again.model, &fresh.model);
    assert_eq!(again.model.payloads.len(), 2);

    // An index past the end, or a name where a number belongs, is refused.
    let e = evasolve::task::builder::set_key(&mut doc, "payload.2.mass", 1.0.into()).unwrap_err();
    assert!(e.to_string().contains("'payload' has 2 entries"), "{e}");
    let e = evasolve::task::builder::set_key(&mut doc, "payload.mass", 1.0.into()).unwrap_err();
    assert!(e.to_string().contains("'payload' is a list"), "{e}");
    // One mapping: `payload.mass`.
    let mut one: serde_yaml::Value = serde_yaml::from_str(&circle_task(
        &robot,
        "payload: { link: payload, mass: 300, box: [1, 0.8, 0.9] }",
    ))
    .unwrap();
    evasolve::task::builder::set_key(&mut one, "payload.mass", 150.0.into()).unwrap();
    let t = evasolve::task::from_value(&one, "payload_task", &dir, Some(&task.model)).unwrap();
    assert_eq!(t.model.payloads.len(), 1);
    assert!((t.model.total_mass() - (base.model.total_mass() - 1201.4 + 150.0)).abs() < 1e-9);
}

#[test]
fn the_summary_table_and_posture_box_use_the_task_payload() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let o = evasolve()
        .args(["solve", "tasks/spartan_circle_300kg.yaml", "--rate", "10", "-o"])
        .arg(&out)
        .current_dir(root())
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success() || o.status.code() == Some(1),
        "{stdout} {}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(
        stdout
            .contains("payload 'payload' (task): 300 kg, box 1 x 0.8 x 0.9 m, in place of the robot file's 1201.4 kg"),
        "{stdout}"
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let p = &summary["payloads"][0];
    assert_eq!(p["link"], "payload");
    assert_eq!(p["mass"], 300.0);
    assert_eq!(p["replaced_mass"], 1201.4);
    assert_eq!(p["box"], serde_json::json!([1.0, 0.8, 0.9]));
    let ixx = p["inertia"]["ixx"].as_f64().unwrap();
    assert!((ixx - 300.0 * (0.64 + 0.81) / 12.0).abs() < 1e-9, "{ixx}");

    let task = evasolve::task::load(&root().join("tasks/spartan_circle_300kg.yaml")).unwrap();
    let boxes = evasolve::animation::geometry::payload_box_poses(&task);
    assert_eq!(boxes.len(), 1, "{boxes:?}");
    assert_eq!(
        (boxes[0].link.as_str(), boxes[0].size, boxes[0].source),
        ("payload", [1.0, 0.8, 0.9], "task")
    );
    // Without the key, the file's box (from its inertia) is drawn.
    let file = evasolve::task::load(&root().join("tasks/spartan_circle.yaml")).unwrap();
    let boxes = evasolve::animation::geometry::payload_box_poses(&file);
    assert_eq!(boxes.len(), 1);
    assert!(
        (boxes[0].size.iter().product::<f64>() - 1.344 * 1.241 * 1.309).abs() < 1e-3,
        "{boxes:?}"
    );
}

/// Runs `evasolve solve` on the circle task with `key` appended: exit 2, one line, nothing
/// written; returns the line.
fn refused(key: &str) -> String {
    let tmp = tempfile::tempdir().unwrap();
    let task = tmp.path().join("bad_payload.yaml");
    std::fs::write(&task, circle_task(&root().join("robots/astronaut_emu.urdf"), key)).unwrap();
    let out = tmp.path().join("out");
    let o = evasolve().arg("solve").arg(&task).arg("-o").arg(&out).output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr).to_string();
    assert_eq!(o.status.code(), Some(2), "{key}: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 1, "{key}: not one line: {stderr}");
    assert!(
        lines[0].starts_with(&format!("error: {}: ", task.display())),
        "{stderr}"
    );
    assert!(
        files_under(tmp.path()).iter().all(|f| f == &task),
        "{key}: wrote {:?}",
        files_under(tmp.path())
    );
    lines[0].to_string()
}

#[test]
fn bad_payloads_are_refused_with_file_key_and_line() {
    // The circle task has 17 lines; the key starts on line 18 or 19.
    let lines = circle_task(Path::new("x"), "").lines().count();
    let line = |k: usize| format!("line {}", lines + k);
    let cases: [(&str, String, &str); 14] = [
        (
            "payload: { link: paylod, mass: 300, box: [1, 1, 1] }",
            format!("{}, key 'payload.link'", line(1)),
            "robot 'astronaut_emu' has no link 'paylod' (did you mean 'payload'?)",
        ),
        (
            "payload: { attach: hand_cm, name: bag, mass: 3, box: [1, 1, 1] }",
            format!("{}, key 'payload.attach'", line(1)),
            "has no link 'hand_cm' (did you mean 'hand_com'?)",
        ),
        (
            "payload:\n  link: payload\n  mass: 300\n  box: [1, 0, 1]",
            format!("{}, key 'payload.box'", line(4)),
            "every side of the box must be positive, not 0 m",
        ),
        (
            "payload: { link: payload, mass: 0, box: [1, 1, 1] }",
            format!("{}, key 'payload.mass'", line(1)),
            "payload mass must be a positive number of kg, not 0",
        ),
        (
            "payload: { link: payload, mass: -5, box: [1, 1, 1] }",
            format!("{}, key 'payload.mass'", line(1)),
            "not -5",
        ),
        ("payload: { link: payload, mass: .nan, box: [1, 1, 1] }", line(1), "NaN is not a finite number"),
        (
            "payload: { attach: trunk, name: plss, mass: 3, box: [1, 1, 1] }",
            format!("{}, key 'payload.name'", line(1)),
            "robot 'astronaut_emu' already has a link 'plss'",
        ),
        (
            "payload: { link: payload, attach: trunk, mass: 3, box: [1, 1, 1] }",
            format!("{}, key 'payload.attach'", line(1)),
            "'link' (replace that link's inertial) or 'attach' (a new link fixed there), not both",
        ),
        (
            "payload: { mass: 3, box: [1, 1, 1] }",
            format!("{}, key 'payload'", line(1)),
            "a payload needs 'link'",
        ),
        (
            "payload:\n  - link: payload\n    mass: 300\n    box: [1, 1, 1]\n  - attach: trunk\n    name: bag\n    mass: -1\n    box: [1, 1, 1]",
            format!("{}, key 'payload.1.mass'", line(7)),
            "not -1",
        ),
        (
            "payload: { link: payload, mass: 30 deg, box: [1, 1, 1] }",
            format!("{}, key 'payload.mass'", line(1)),
            "'mass' is given with an angle; it takes a mass (kg, g) or a plain number (kilograms)",
        ),
        (
            "payload: { link: payload, mass: 30 lb, box: [1, 1, 1] }",
            line(1),
            "unknown unit 'lb' in '30 lb' ('mass' takes a mass (kg, g) or a plain number (kilograms))",
        ),
        (
            "payload: { link: payload, mass: 3, box: [1 deg, 1, 1] }",
            format!("{}, key 'payload.box'", line(1)),
            "'box' is given with an angle; it takes a length (m, cm, mm)",
        ),
        (
            "payload: { link: payload, mass: 3, inertia: { ixx: 1, iyy: 1, izz: 5 } }",
            format!("{}, key 'payload.inertia'", line(1)),
            "breaks the triangle inequality",
        ),
    ];
    for (key, place, what) in cases {
        let got = refused(key);
        assert!(
            got.contains(&format!(": {place}")),
            "{key}\n  expected place '{place}' in\n  {got}"
        );
        assert!(got.contains(what), "{key}\n  expected '{what}' in\n  {got}");
    }
}

#[test]
fn a_new_link_needs_its_shape_and_a_replaced_link_keeps_its_joint() {
    let robot = root().join("robots/astronaut_emu.urdf");
    let err = |key: &str| {
        evasolve::task::parse(&circle_task(&robot, key), "t.yaml", &root().join("tasks"), "t")
            .unwrap_err()
            .to_string()
    };
    let e = err("payload: { attach: trunk, name: bag, mass: 3 }");
    assert!(
        e.contains("key 'payload.mass'") && e.contains("needs 'box' or 'inertia'"),
        "{e}"
    );
    let e = err("payload: { link: payload, mass: 3, box: [1, 1, 1], offset: [0, 0, 1] }");
    assert!(
        e.contains("key 'payload.offset'") && e.contains("belongs to a payload that attaches"),
        "{e}"
    );
    let e = err("payload: { attach: trunk, mass: 3, box: [1, 1, 1] }");
    assert!(e.contains("'attach' needs 'name'"), "{e}");
    let e = err("payload: { link: hand_com, mass: 3 }");
    assert!(e.contains("no mass in the robot file to scale"), "{e}");
    let e = err("payload: [{ link: payload, mass: 3 }, { link: payload, mass: 4 }]");
    assert!(
        e.contains("key 'payload.1.link'") && e.contains("given two payloads"),
        "{e}"
    );
    // A point mass is an inertia of zeros.
    let t = parse(&circle_task(
        &robot,
        "payload: { attach: hand_com, name: bag, mass: 3, inertia: { ixx: 0, iyy: 0, izz: 0 } }",
    ));
    let f = t.model.frame("bag").expect("the new link is a frame");
    assert_eq!(t.model.frames[f].inertia.mass, 3.0);
    assert_eq!(t.model.frames[f].inertia.tensor, Matrix3::zeros());
    let base = parse(&circle_task(&robot, ""));
    assert!((t.model.total_mass() - base.model.total_mass() - 3.0).abs() < 1e-9);
}

#[test]
fn a_replaced_inertia_takes_the_file_warning_about_it_along() {
    // The payload link's inertia breaks the triangle inequality: a warning on the file.
    let bad = "<inertial><mass value=\"5\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"3\"/></inertial>";
    let text = with_payload_inertial(&emu_text(), bad);
    let model = evasolve::parsers::urdf::parse(&text, "bad_payload.urdf").unwrap();
    let about_payload = |m: &Model| m.warnings.iter().filter(|w| w.name == "payload").count();
    assert_eq!(about_payload(&model), 1, "{:?}", model.warnings);
    let p = Payload {
        link: "payload".into(),
        mount: Mount::Replace,
        mass: 5.0,
        shape: Shape::Box {
            size: [1.0, 1.0, 1.0],
            frame: Pose::IDENTITY,
        },
    };
    let applied = payload::apply(&model, std::slice::from_ref(&p)).unwrap();
    assert_eq!(about_payload(&applied), 0, "{:?}", applied.warnings);
    // A mass alone keeps the file's (scaled) tensor, and with it the warning.
    let scaled = Payload {
        shape: Shape::Scaled { com: None },
        ..p
    };
    let kept = payload::apply(&model, &[scaled]).unwrap();
    assert_eq!(about_payload(&kept), 1, "{:?}", kept.warnings);
    // Taken off, the file's warnings are back.
    assert_eq!(payload::removed(&applied).warnings, model.warnings);
    assert_eq!(payload::removed(&kept).warnings, model.warnings);
}
