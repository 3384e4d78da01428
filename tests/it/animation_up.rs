//! The animation's up and shapes (issue 26, item 4): the 3-D view stands the model up against
//! gravity when there is gravity, else by the robot file's `<evasolve:view up>` hint (which
//! `evasolve model` writes for its y-up bodies), else along the root-to-head direction; a task's
//! `view: {up: ...}` overrides them all. Each link is drawn by its shape as the clearance check
//! sees it: the URDF's collision (else visual) primitives, else the uniform box of its inertia
//! (a generated body's segments).
//! The page in a real browser is checked by tests/browser/check.sh.

use std::path::PathBuf;

use evasolve::animation::geometry::{self, UpSource};
use nalgebra::{Matrix3, Vector3};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The task `text` read as if it were a file in tasks/ (its relative paths work).
fn task_in_tasks(text: &str) -> evasolve::Result<evasolve::task::Task> {
    evasolve::task::parse(text, "up_test.yaml", &root().join("tasks"), "up_test")
}

/// The bundled task `name` with the line starting `gravity:` replaced by `gravity` and `extra`
/// appended.
fn bundled_with(name: &str, gravity: &str, extra: &str) -> String {
    let text = std::fs::read_to_string(root().join("tasks").join(name)).unwrap();
    let mut out: Vec<String> = text
        .lines()
        .map(|l| {
            if l.starts_with("gravity:") {
                format!("gravity: {gravity}")
            } else {
                l.to_string()
            }
        })
        .collect();
    out.push(extra.to_string());
    out.join("\n") + "\n"
}

fn up_of(task: &evasolve::task::Task) -> ([f64; 3], String) {
    let v = geometry::view(task);
    (v.world_up, v.up_source)
}

fn assert_close(got: [f64; 3], want: [f64; 3], what: &str) {
    for k in 0..3 {
        assert!((got[k] - want[k]).abs() < 1e-12, "{what}: {got:?} vs {want:?}");
    }
}

/// The whole-body astronaut in microgravity (the bundled two_hand_spartan) stands along +y, as
/// its generated URDF says; the task's gravity and `view.up` come first when given.
#[test]
fn the_up_comes_from_the_task_then_gravity_then_the_robot_file() {
    let text = std::fs::read_to_string(root().join("tasks/two_hand_spartan.yaml")).unwrap();
    let task = task_in_tasks(&text).unwrap();
    assert_eq!(task.model.up, Some(Vector3::y()), "the generated URDF carries the hint");
    let (up, source) = up_of(&task);
    assert_close(up, [0.0, 1.0, 0.0], "microgravity whole body");
    assert_eq!(source, UpSource::RobotFile.key());
    // Gravity (any direction) wins over the file: up is against it.
    let task = task_in_tasks(&bundled_with("two_hand_spartan.yaml", "[3, 0, -4]", "")).unwrap();
    let (up, source) = up_of(&task);
    assert_close(up, [-0.6, 0.0, 0.8], "against gravity");
    assert_eq!(source, "gravity");
    // The task's view wins over both, as a word or as numbers.
    let task = task_in_tasks(&bundled_with(
        "two_hand_spartan.yaml",
        "[0, 0, -9.81]",
        "view: {up: -x}",
    ))
    .unwrap();
    assert_eq!(up_of(&task), ([-1.0, 0.0, 0.0], "task".to_string()));
    let task = task_in_tasks(&bundled_with(
        "two_hand_spartan.yaml",
        "[0, 0, 0]",
        "view: {up: [0, 3, 4]}",
    ))
    .unwrap();
    let (up, _) = up_of(&task);
    assert_close(up, [0.0, 0.6, 0.8], "view.up numbers, normalised");
    // The planar astronaut (spartan_circle, microgravity) keeps its y-up plane.
    let text = std::fs::read_to_string(root().join("tasks/spartan_circle.yaml")).unwrap();
    let v = geometry::view(&task_in_tasks(&text).unwrap());
    assert!(v.planar);
    assert_eq!((v.up, v.world_up), ([0.0, 1.0, 0.0], [0.0, 1.0, 0.0]));
}

/// The hint is in the root link's frame: a free base turned at the start turns the up with it.
/// Without the hint, the model's shape says: the y-up body (its URDF with the hint taken out)
/// stands along +y by its head, the z-up arm7 along +z by its tool; checked against the head's
/// and the tool's positions summed from the URDF's joint origins (read by urdf-rs).
#[test]
fn without_gravity_or_hint_the_root_to_head_direction_says_up() {
    let dir = tempfile::tempdir().unwrap();
    let hinted = std::fs::read_to_string(root().join("robots/astronaut_whole_body.urdf")).unwrap();
    assert!(
        hinted.contains("<evasolve:view up=\"0 1 0\"/>"),
        "evasolve model writes the hint"
    );
    let plain: String = hinted
        .lines()
        .filter(|l| !l.contains("<evasolve:view"))
        .map(|l| format!("{l}\n"))
        .collect();
    let urdf = dir.path().join("plain_body.urdf");
    std::fs::write(&urdf, &plain).unwrap();
    // urdf-rs reads the hinted file as it reads the plain one: the hint is an element it leaves out.
    let (a, b) = (
        urdf_rs::read_from_string(&hinted).unwrap(),
        urdf_rs::read_from_string(&plain).unwrap(),
    );
    assert_eq!((a.links.len(), a.joints.len()), (b.links.len(), b.joints.len()));
    assert_eq!(a.links.len(), 34);
    // The head's position at the zero posture from the URDF's joint origins, root to head.
    let head = chain_position(&b, "head");
    assert!(
        head.y > 1.2 && head.x.abs() < 0.3 && head.z.abs() < 0.3,
        "head at {head:?}"
    );
    let task_text = format!(
        "robot: {}\nend_effector: right_hand\ngravity: [0, 0, 0]\nduration: 1\nrate: 10\npath: {{ kind: line, by: [0, 0, 0] }}\ntask_space: [x, y, z]\n",
        urdf.display()
    );
    let task = evasolve::task::parse(&task_text, "t.yaml", dir.path(), "t").unwrap();
    assert_eq!(task.model.up, None);
    assert_eq!(up_of(&task), ([0.0, 1.0, 0.0], UpSource::ModelShape.key().to_string()));

    let arm = urdf_rs::read_file(root().join("robots/arm7.urdf")).unwrap();
    let tool = chain_position(&arm, "tool");
    assert!(tool.z > 3.0 * tool.x.abs().max(tool.y.abs()), "arm7's tool at {tool:?}");
    let text = "robot: ../robots/arm7.urdf\nend_effector: tool\ngravity: [0, 0, 0]\nduration: 1\nrate: 10\npath: { kind: line, by: [0, 0, 0] }\ntask_space: [x, y, z]\n";
    let task = task_in_tasks(text).unwrap();
    assert_eq!(up_of(&task), ([0.0, 0.0, 1.0], "model shape".to_string()));
}

/// The position of `link` at the zero posture: the root's frame is the world, each joint's
/// origin composed from the root (roll-pitch-yaw as URDF defines them), independently of
/// evasolve's kinematics.
fn chain_position(r: &urdf_rs::Robot, link: &str) -> Vector3<f64> {
    let rpy = |v: [f64; 3]| {
        let (r, p, y) = (v[0], v[1], v[2]);
        let rx = Matrix3::new(1.0, 0.0, 0.0, 0.0, r.cos(), -r.sin(), 0.0, r.sin(), r.cos());
        let ry = Matrix3::new(p.cos(), 0.0, p.sin(), 0.0, 1.0, 0.0, -p.sin(), 0.0, p.cos());
        let rz = Matrix3::new(y.cos(), -y.sin(), 0.0, y.sin(), y.cos(), 0.0, 0.0, 0.0, 1.0);
        rz * ry * rx
    };
    let mut chain = Vec::new();
    let mut at = link.to_string();
    while let Some(j) = r.joints.iter().find(|j| j.child.link == at) {
        chain.push(j);
        at = j.parent.link.clone();
    }
    let (mut rot, mut pos) = (Matrix3::identity(), Vector3::zeros());
    for j in chain.iter().rev() {
        pos += rot * Vector3::from(j.origin.xyz.0);
        rot *= rpy(j.origin.rpy.0);
    }
    pos
}

/// A free base turned a quarter turn about x at the start turns the file's y-up to +z.
#[test]
fn the_robot_files_up_turns_with_a_free_base() {
    let text = "robot: ../robots/astronaut_whole_body.urdf\nbase: free\nend_effector: right_hand\ngravity: [0, 0, 0]\nduration: 1\nrate: 10\npath: { kind: line, by: [0, 0, 0] }\ntask_space: [x, y, z]\n";
    let mut task = task_in_tasks(text).unwrap();
    assert_eq!(up_of(&task), ([0.0, 1.0, 0.0], "robot file".to_string()));
    let rx = evasolve::multibody::base::NAMES
        .iter()
        .position(|n| *n == "root.rx")
        .unwrap();
    task.q0[rx] = std::f64::consts::FRAC_PI_2;
    let (up, source) = up_of(&task);
    assert_eq!(source, "robot file");
    assert_close(up, [0.0, 0.0, 1.0], "y turned 90 deg about x");
}

/// `view` keys and words that are not understood stop the task in one line naming the file, the
/// line and the key, with a "did you mean".
#[test]
fn bad_view_values_are_one_line_errors_with_did_you_mean() {
    let cases = [
        ("view: {up: y-axis}", "did you mean 'y'?"),
        ("view: {up: Z axis}", "did you mean 'z'?"),
        ("view: {up: sideways}", "is not a direction"),
        ("view: {up: [0, 0, 0]}", "not all zero"),
        ("view: {up: [0, 1]}", "three numbers"),
        ("view: {upp: y}", "did you mean 'up'?"),
        ("view: y", "expected a mapping"),
    ];
    for (extra, want) in cases {
        let text = bundled_with("two_hand_spartan.yaml", "[0, 0, 0]", extra);
        let line = text.lines().count();
        let e = task_in_tasks(&text)
            .err()
            .unwrap_or_else(|| panic!("{extra} was taken"))
            .to_string();
        assert!(e.contains(want), "{extra}: {e}");
        assert!(
            e.contains("up_test.yaml") && e.contains(&format!("line {line}")),
            "{extra}: {e}"
        );
        assert!(!e.contains('\n'), "{extra}: {e}");
    }
}

/// A robot file's hint that is not a direction names the file and its line; an undeclared
/// `evasolve:` prefix is read as the declared one.
#[test]
fn the_robot_files_hint_is_read_declared_or_not_and_checked() {
    let body = |view: &str, ns: &str| {
        format!(
            "<?xml version=\"1.0\"?>\n<robot name=\"r\"{ns}>\n  {view}\n  <link name=\"base\"/>\n  <link name=\"arm\">\n    <inertial><mass value=\"1\"/><inertia ixx=\"0.1\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" iyz=\"0\" izz=\"0.1\"/></inertial>\n  </link>\n  <joint name=\"j\" type=\"revolute\"><parent link=\"base\"/><child link=\"arm\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"10\" velocity=\"1\"/></joint>\n</robot>\n"
        )
    };
    let ns = " xmlns:evasolve=\"urn:evasolve:urdf\"";
    let m = evasolve::parsers::urdf::parse(&body("<evasolve:view up=\"-x\"/>", ns), "r.urdf").unwrap();
    assert_eq!(m.up, Some(-Vector3::x()));
    let m = evasolve::parsers::urdf::parse(&body("<evasolve:view up=\"0 0 2\"/>", ""), "r.urdf").unwrap();
    assert_eq!(m.up, Some(Vector3::z()), "undeclared prefix");
    let m = evasolve::parsers::urdf::parse(&body("", ""), "r.urdf").unwrap();
    assert_eq!(m.up, None);
    // Another namespace's <view> is not evasolve's.
    let other = body("<other:view up=\"x\"/>", " xmlns:other=\"urn:other\"");
    assert_eq!(evasolve::parsers::urdf::parse(&other, "r.urdf").unwrap().up, None);
    let e = evasolve::parsers::urdf::parse(&body("<evasolve:view up=\"upward\"/>", ns), "r.urdf")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("r.urdf") && e.contains("line 3") && e.contains("upward"),
        "{e}"
    );
    assert!(!e.contains('\n'), "{e}");
    // urdf-rs reads the hinted file.
    let r = urdf_rs::read_from_string(&body("<evasolve:view up=\"-x\"/>", ns)).unwrap();
    assert_eq!(r.links.len(), 2);
}

/// Each link's collision (else visual) primitives are its shapes, in its frame; a link with a
/// mesh alone is drawn as its inertia box, as the clearance check sees it; a massless link with a
/// mesh alone is drawn as the stick.
#[test]
fn links_are_drawn_by_their_primitives() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = r#"<?xml version="1.0"?>
<robot name="shapes">
  <link name="base">
    <collision><origin xyz="0 0 -0.05"/><geometry><box size="0.4 0.3 0.1"/></geometry></collision>
  </link>
  <link name="upper">
    <inertial><origin xyz="0 0 0.25"/><mass value="2"/><inertia ixx="0.05" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.01"/></inertial>
    <visual><origin xyz="0 0 0.25"/><geometry><cylinder radius="0.05" length="0.5"/></geometry></visual>
  </link>
  <link name="tip">
    <inertial><mass value="0.5"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
    <collision><geometry><sphere radius="0.07"/></geometry></collision>
    <visual><geometry><box size="1 1 1"/></geometry></visual>
  </link>
  <link name="tool">
    <inertial><origin xyz="0 0 0.02"/><mass value="0.2"/><inertia ixx="0.0013" ixy="0" ixz="0" iyy="0.0010" iyz="0" izz="0.0005"/></inertial>
    <visual><geometry><mesh filename="tool.stl"/></geometry></visual>
  </link>
  <link name="marker">
    <visual><geometry><mesh filename="marker.stl"/></geometry></visual>
  </link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="upper"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="50" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="upper"/><child link="tip"/><origin xyz="0 0 0.5"/><axis xyz="1 0 0"/><limit lower="-2" upper="2" effort="50" velocity="1"/></joint>
  <joint name="j3" type="fixed"><parent link="tip"/><child link="tool"/><origin xyz="0 0 0.1"/></joint>
  <joint name="j4" type="fixed"><parent link="tool"/><child link="marker"/><origin xyz="0 0 0.05"/></joint>
</robot>
"#;
    std::fs::write(dir.path().join("shapes.urdf"), urdf).unwrap();
    let text = "robot: shapes.urdf\nend_effector: tool\ngravity: [0, 0, -9.81]\nduration: 1\nrate: 10\npath: { kind: line, by: [0, 0, 0] }\ntask_space: [x, z]\n";
    let task = evasolve::task::parse(text, "t.yaml", dir.path(), "t").unwrap();
    let shapes = geometry::link_shapes(&task);
    let find = |l: &str| shapes.iter().find(|s| s.link == l);
    let base = find("base").expect("the base's box");
    assert_eq!((base.kind.as_str(), base.source.as_str()), ("box", "collision"));
    assert_close(base.size, [0.4, 0.3, 0.1], "box sides");
    assert_close(base.pose.pos, [0.0, 0.0, -0.05], "box centre");
    let upper = find("upper").expect("the visual cylinder");
    assert_eq!((upper.kind.as_str(), upper.source.as_str()), ("capsule", "visual"));
    // The cylinder's capsule: its radius, and flush with the end faces (0.5 m in all).
    assert!((upper.radius - 0.05).abs() < 1e-12 && (upper.length + 2.0 * upper.radius - 0.5).abs() < 1e-12);
    let tip = find("tip").expect("the collision sphere, not the visual box");
    assert_eq!(
        (tip.kind.as_str(), tip.source.as_str(), tip.length),
        ("capsule", "collision", 0.0)
    );
    assert!((tip.radius - 0.07).abs() < 1e-12);
    // The mesh-only tool: the uniform box of its inertia, whose edges give back the moments
    // (Ixx = m (b^2 + c^2) / 12 ...): a^2 = 6 (Iyy + Izz - Ixx) / m.
    let tool = find("tool").expect("the tool's inertia box");
    assert_eq!((tool.kind.as_str(), tool.source.as_str()), ("box", "inertia"));
    let (m, i): (f64, [f64; 3]) = (0.2, [0.0013, 0.0010, 0.0005]);
    let mut want: Vec<f64> = (0..3)
        .map(|k| (6.0 * (i[(k + 1) % 3] + i[(k + 2) % 3] - i[k]) / m).sqrt())
        .collect();
    let mut got = tool.size.to_vec();
    want.sort_by(f64::total_cmp);
    got.sort_by(f64::total_cmp);
    for (g, w) in got.iter().zip(&want) {
        assert!((g - w).abs() < 1e-12, "tool box {got:?} vs {want:?}");
    }
    assert_close(tool.pose.pos, [0.0, 0.0, 0.02], "at the tool's centre of mass");
    assert!(find("marker").is_none(), "a massless mesh is drawn as the stick");
    assert_eq!(shapes.len(), 4);
    for s in &shapes {
        assert_eq!(task.model.frames[s.frame].name, s.link);
    }
}

/// A generated body carries its segments' envelopes as `<collision>` (`evasolve model`): each
/// segment is drawn by that primitive (a cylinder as its capsule, the head's sphere, the foot's
/// box) at the URDF's collision origin (read by urdf-rs), and a link with mass but no geometry
/// (the paper's PLSS, given by its inertia alone) as the uniform box of its inertia; the grasped
/// payload is not among them.
#[test]
fn a_generated_body_is_drawn_by_its_segments_envelopes() {
    for (task, urdf, segments) in [
        ("two_hand_spartan.yaml", "astronaut_two_hand.urdf", 15),
        ("spartan_circle.yaml", "astronaut_emu.urdf", 8),
    ] {
        let text = std::fs::read_to_string(root().join("tasks").join(task)).unwrap();
        let task = task_in_tasks(&text).unwrap();
        let raw = urdf_rs::read_file(root().join("robots").join(urdf)).unwrap();
        let shapes = geometry::link_shapes(&task);
        let massive: Vec<&urdf_rs::Link> = raw
            .links
            .iter()
            .filter(|l| l.inertial.mass.value > 0.0 && l.name != "payload")
            .collect();
        assert_eq!(massive.len(), segments, "segments with mass in {}", raw.name);
        assert_eq!(shapes.len(), massive.len(), "one shape per segment with mass");
        let mut boxes = Vec::new();
        for link in massive {
            let s = shapes
                .iter()
                .find(|s| s.link == link.name)
                .unwrap_or_else(|| panic!("no shape for {}", link.name));
            let [c] = link.collision.as_slice() else {
                assert!(link.collision.is_empty());
                boxes.push(link.clone());
                continue;
            };
            assert_eq!(s.source, "collision", "{}", link.name);
            assert!(
                (Vector3::from(s.pose.pos) - Vector3::from(c.origin.xyz.0)).norm() < 1e-12,
                "{}",
                link.name
            );
            match &c.geometry {
                urdf_rs::Geometry::Cylinder { radius, length } => {
                    assert_eq!(s.kind, "capsule", "{}", link.name);
                    assert!((s.radius - radius).abs() < 1e-12 && (s.length - (length - 2.0 * radius)).abs() < 1e-12);
                }
                urdf_rs::Geometry::Sphere { radius } => {
                    assert!(s.kind == "capsule" && s.length == 0.0 && (s.radius - radius).abs() < 1e-12)
                }
                urdf_rs::Geometry::Box { size } => {
                    assert_eq!(s.kind, "box");
                    for k in 0..3 {
                        assert!((s.size[k] - size[k]).abs() < 1e-12, "{}", link.name);
                    }
                }
                other => panic!("{}: {other:?}", link.name),
            }
        }
        // Only what has no geometry is drawn by its inertia: the paper's PLSS on both.
        assert_eq!(boxes.iter().map(|l| l.name.as_str()).collect::<Vec<_>>(), ["plss"]);
        segments_are_their_inertia_boxes(&task, &boxes);
    }
}

/// Each of `links` is drawn as its inertia box, which gives back its `<inertial>` about its
/// centre of mass.
fn segments_are_their_inertia_boxes(task: &evasolve::task::Task, links: &[urdf_rs::Link]) {
    let shapes = geometry::link_shapes(task);
    for link in links {
        let s = shapes
            .iter()
            .find(|s| s.link == link.name)
            .unwrap_or_else(|| panic!("no shape for {}", link.name));
        assert_eq!((s.kind.as_str(), s.source.as_str()), ("box", "inertia"));
        let i = &link.inertial;
        let origin = nalgebra::Rotation3::from_euler_angles(i.origin.rpy[0], i.origin.rpy[1], i.origin.rpy[2]);
        let t = &i.inertia;
        let urdf_tensor = origin.matrix()
            * Matrix3::new(t.ixx, t.ixy, t.ixz, t.ixy, t.iyy, t.iyz, t.ixz, t.iyz, t.izz)
            * origin.matrix().transpose();
        let m = i.mass.value;
        let [a, b, c] = s.size;
        let box_diag = Matrix3::from_diagonal(&Vector3::new(b * b + c * c, a * a + c * c, a * a + b * b)) * (m / 12.0);
        let r = Matrix3::from_row_slice(&s.pose.rot);
        let box_tensor = r * box_diag * r.transpose();
        let scale = urdf_tensor.norm();
        assert!(
            (box_tensor - urdf_tensor).norm() < 1e-9 * scale,
            "{}: {box_tensor} vs {urdf_tensor}",
            link.name
        );
        let com = Vector3::from(i.origin.xyz.0);
        assert!((Vector3::from(s.pose.pos) - com).norm() < 1e-12, "{}", link.name);
    }
}
