//! `animation.html`: the page written by `solve` and `verify` embeds the full solved motion (every
//! sample of q, torques, the traced and the commanded path), the model the page poses from it,
//! the payload box and the view, and it loads nothing from anywhere else. The page in a real
//! browser is checked by tests/browser/check.sh.

use std::path::{Path, PathBuf};

use evasolve::animation::data::{AnimationData, Series};
use evasolve::cli::run::{self, Outcome, RunOptions as Options};

fn task(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tasks").join(name)
}

fn solve(name: &str, verify: bool, no_animation: bool) -> (tempfile::TempDir, Outcome) {
    let dir = tempfile::tempdir().unwrap();
    let options = Options {
        output: Some(dir.path().join("out")),
        verify,
        no_animation,
        ..Options::default()
    };
    let outcome = run::solve(&task(name), &options).expect("the task solves");
    (dir, outcome)
}

fn read_data(outcome: &Outcome) -> (String, AnimationData) {
    let page = std::fs::read_to_string(outcome.dir.join("animation.html")).expect("animation.html written");
    let block = evasolve::animation::data_block(&page).expect("the page has a data block");
    let data: AnimationData = serde_json::from_str(block).expect("the data block is JSON of the documented layout");
    (page, data)
}

/// The series' values are the solution's rounded to f32, bit for bit, in the solution's order.
fn assert_series(series: &Series, shape: &[usize], want: impl Iterator<Item = f64>, what: &str) {
    assert_eq!(series.shape, shape, "{what}: shape");
    let got = series
        .values()
        .unwrap_or_else(|| panic!("{what}: not valid f32 base64"));
    let want: Vec<f64> = want.collect();
    assert_eq!(got.len(), want.len(), "{what}: length");
    for (k, (g, w)) in got.iter().zip(&want).enumerate() {
        assert_eq!(g.to_bits(), (*w as f32).to_bits(), "{what}[{k}]: {g} vs {w}");
    }
}

fn assert_full_motion(outcome: &Outcome, data: &AnimationData) {
    let sol = &outcome.solution;
    let (n, nv) = (sol.len(), sol.nv);
    assert_eq!(data.task.samples, n);
    assert_series(&data.series.time, &[n], sol.time.iter().copied(), "time");
    assert_series(&data.series.q, &[n, nv], sol.q.iter().copied(), "q");
    assert_series(&data.series.tau, &[n, nv], sol.tau.iter().copied(), "tau");
    let xyz = |p: &[nalgebra::Vector3<f64>]| p.iter().flat_map(|v| [v.x, v.y, v.z]).collect::<Vec<f64>>();
    assert_series(&data.series.ee, &[n, 3], xyz(&sol.ee).into_iter(), "ee");
    assert_series(&data.series.target, &[n, 3], xyz(&sol.target).into_iter(), "target");
    // The model the page poses the motion with is the task's.
    let model = &outcome.task.model;
    assert_eq!(data.model.bodies.len(), model.bodies.len());
    assert_eq!(data.model.end_effector, outcome.task.frame);
    for (d, m) in data.model.dofs.iter().zip(&model.dofs) {
        assert_eq!(d.name, m.name);
        assert_eq!(d.effort, m.effort);
        assert_eq!(d.lower, m.lower.is_finite().then_some(m.lower));
    }
}

#[test]
fn the_planar_page_holds_the_whole_motion_the_payload_box_and_the_plane() {
    let (_dir, outcome) = solve("spartan_circle.yaml", false, false);
    let (page, data) = read_data(&outcome);
    assert_full_motion(&outcome, &data);
    assert_eq!((data.format.as_str(), data.version), ("evasolve-animation", 1));
    assert_eq!(data.task.samples, 2001);
    // Every axis along +-z: drawn in the x-y plane, x to the right, y up (no gravity to say up).
    assert!(data.view.planar);
    assert_eq!(data.view.normal, [0.0, 0.0, 1.0]);
    assert_eq!(data.view.right, [1.0, 0.0, 0.0]);
    assert_eq!(data.view.up, [0.0, 1.0, 0.0]);
    // The payload's box is its <collision>, written by `evasolve model` from the body file's
    // `box`: the paper's 1.344 x 1.241 m face and 1.309 m depth.
    assert_eq!(data.boxes.len(), 1);
    let b = &data.boxes[0];
    assert_eq!((b.link.as_str(), b.source.as_str()), ("payload", "collision"));
    let mut size = b.size;
    size.sort_by(f64::total_cmp);
    for (got, want) in size.iter().zip([1.241, 1.309, 1.344]) {
        assert!((got - want).abs() < 2e-3, "payload box {size:?}");
    }
    assert!(data.optional.replayed_ee.is_none());
    // The task's crew file gives constant capacities per joint and direction: the page holds
    // the upper ones (and minus the lower ones) in one row.
    let capacity = data.optional.capacity.as_ref().expect("capacities from the efforts");
    let task =
        evasolve::task::load(&std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tasks/spartan_circle.yaml"))
            .unwrap();
    let nv = task.model.nv();
    let positive = capacity.positive.values().expect("decodes");
    for (d, dof) in task.model.dofs.iter().enumerate() {
        assert_eq!(
            positive[d] as f64,
            task.capacity.at(d, 0.0).map_or(0.0, |(_, hi)| hi.max(0.0)) as f32 as f64,
            "{}",
            dof.name
        );
        assert_eq!(capacity.positive.shape, [1, nv], "constant capacities take one row");
    }
    // The optional series the page knows are absent from the block, not null.
    assert!(!evasolve::animation::data_block(&page).unwrap().contains("replayed_ee"));
    assert!(data.optional.base_force.is_some());
}

#[test]
fn the_tree_page_gets_an_orbit_view_and_the_replayed_path() {
    let (_dir, outcome) = solve("twin_arm_reach.yaml", true, false);
    let (_, data) = read_data(&outcome);
    assert_full_motion(&outcome, &data);
    assert!(!data.view.planar);
    assert_eq!(data.view.world_up, [0.0, 0.0, 1.0], "against gravity");
    assert!(data.boxes.is_empty());
    let replay = outcome.replay.as_ref().unwrap();
    let replayed = data
        .optional
        .replayed_ee
        .as_ref()
        .expect("verify adds the replayed path");
    let values = replayed.values().unwrap();
    assert_eq!(replayed.shape, [replay.ee.len(), 3]);
    assert_eq!(values[3 * 500 + 2], replay.ee[500].z as f32);
}

#[test]
fn the_page_is_self_contained() {
    let (_dir, outcome) = solve("twin_arm_reach.yaml", false, false);
    let (page, _) = read_data(&outcome);
    for external in [
        "http://",
        "https://",
        "src=",
        "<link",
        "@import",
        "url(",
        "fetch(",
        "XMLHttpRequest",
        "<img",
    ] {
        assert!(!page.contains(external), "the page refers outside itself: '{external}'");
    }
    assert!(page.starts_with("<!DOCTYPE html>"));
    // Every placeholder of the template was filled.
    assert!(!page.contains("{{"), "an unfilled placeholder");
}

#[test]
fn no_animation_leaves_the_page_out() {
    let (_dir, outcome) = solve("spartan_circle.yaml", false, true);
    assert!(!outcome.dir.join("animation.html").exists());
    assert!(outcome.dir.join("trajectory.csv").exists());
}

#[test]
fn names_that_look_like_markup_cannot_break_out_of_the_data_block() {
    let (_dir, outcome) = solve("spartan_circle.yaml", false, true);
    let mut data = evasolve::animation::data(&outcome.task, &outcome.solution, None);
    data.task.name = "a</script><script>alert(1)</script>{{DATA}}".into();
    data.model.dofs[0].name = "<!-- x -->".into();
    let page = evasolve::animation::page(&data);
    let back: AnimationData = serde_json::from_str(evasolve::animation::data_block(&page).unwrap()).unwrap();
    assert_eq!(back, data);
    assert_eq!(
        page.matches("</script>").count(),
        3,
        "the error hook, the data block and the script"
    );
    assert!(page
        .contains("<title>a&lt;/script&gt;&lt;script&gt;alert(1)&lt;/script&gt;{{DATA}} — evasolve animation</title>"));
}

#[test]
fn a_failed_run_leaves_no_page() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(task("spartan_circle.yaml"))
        .unwrap()
        .replace("radius: 0.075", "radius: 5.0")
        .replace("../robots/", &format!("{}/robots/", env!("CARGO_MANIFEST_DIR")));
    let file = dir.path().join("far.yaml");
    std::fs::write(&file, text).unwrap();
    let options = Options {
        output: Some(dir.path().join("out")),
        ..Options::default()
    };
    let e = run::solve(&file, &options).unwrap_err().to_string();
    assert!(e.contains("out of reach"), "{e}");
    assert!(!dir.path().join("out").exists(), "nothing written");
}

/// The base force of the page against the momentum balance, without Kane's pass: the world's
/// force on the robot is `M (a_com - g)`, the centre of mass's acceleration taken by central
/// differences of its positions at the samples. Measured: within 9e-7 of the 9.7 N peak
/// (spartan_circle, no gravity) and 5e-8 of the 347 N peak (twin_arm_reach, under gravity).
#[test]
fn the_base_force_is_the_rate_of_change_of_momentum() {
    for name in ["spartan_circle.yaml", "twin_arm_reach.yaml"] {
        let (_dir, outcome) = solve(name, false, false);
        let (_, data) = read_data(&outcome);
        let (task, sol) = (&outcome.task, &outcome.solution);
        let model = &task.model;
        let force = data.optional.base_force.as_ref().expect("the page has the base force");
        assert_eq!(force.shape, [sol.len(), 3]);
        let force = force.values().unwrap();
        let mut d = evasolve::multibody::data::Data::new(model);
        let com: Vec<nalgebra::Vector3<f64>> = (0..sol.len())
            .map(|k| {
                evasolve::algorithm::kinematics::positions(model, &mut d, sol.q_at(k));
                evasolve::algorithm::kinematics::center_of_mass(model, &d)
            })
            .collect();
        let h = sol.time[1] - sol.time[0];
        let mass = model.total_mass();
        let g = task.loads.gravity;
        let (mut worst, mut peak) = (0.0f64, 0.0f64);
        for k in 1..sol.len() - 1 {
            let a = (com[k + 1] - 2.0 * com[k] + com[k - 1]) / (h * h);
            let want = mass * (a - g);
            let got = nalgebra::Vector3::new(force[3 * k] as f64, force[3 * k + 1] as f64, force[3 * k + 2] as f64);
            worst = worst.max((got - want).norm());
            peak = peak.max(want.norm());
        }
        eprintln!("{name}: base force within {worst:.3e} N of M (a_com - g), peak {peak:.3e} N");
        assert!(peak > 0.0);
        assert!(worst < 1e-5 * peak, "{name}: {worst} N of {peak} N");
    }
}

/// Capacities for the page: each joint's bounds at its angle, sample by sample; the URDF effort
/// limits give `[-effort, effort]`, a joint without a limit 0 (no share shown).
#[test]
fn capacities_follow_the_joint_angles() {
    let (_dir, outcome) = solve("spartan_circle.yaml", false, true);
    let (model, sol) = (&outcome.task.model, &outcome.solution);
    let capacity = evasolve::human::capacity::Capacity::from_efforts(model);
    // Constant bounds: one row serves every sample.
    let series = evasolve::animation::capacity_series(&capacity, sol);
    assert_eq!(series.positive.shape, [1, sol.nv]);
    let (positive, negative) = (series.positive.values().unwrap(), series.negative.values().unwrap());
    let knee = model.dof("knee").unwrap();
    let ankle = model.dof("ankle").unwrap();
    assert_eq!(positive[knee], 65.1f32);
    assert_eq!(negative[knee], 65.1f32);
    assert_eq!(positive[ankle], 0.0, "the ankle has no effort limit");
    // An angle table: each sample's bounds at its joint angle.
    let text = "elbow: { angle: [120 deg, 135 deg], lower: [-40, -50], upper: [30, 45] }";
    let table: serde_yaml::Value = serde_yaml::from_str(text).unwrap();
    let varying = evasolve::human::capacity::Capacity::parse(model, &table, "crew.yaml", text).unwrap();
    let by_angle = evasolve::animation::capacity_series(&varying, sol);
    assert_eq!(by_angle.positive.shape, [sol.len(), sol.nv]);
    let up = by_angle.positive.values().unwrap();
    let elbow = model.dof("elbow").unwrap();
    for k in [0, 700, sol.len() - 1] {
        let q = sol.q[k * sol.nv + elbow];
        let s = ((q - 120f64.to_radians()) / 15f64.to_radians()).clamp(0.0, 1.0);
        assert!(
            (up[k * sol.nv + elbow] as f64 - (30.0 + 15.0 * s)).abs() < 1e-4,
            "sample {k}"
        );
    }
    // A page with them parses back with them.
    let mut data = evasolve::animation::data(&outcome.task, sol, None);
    data.optional.capacity = Some(series.clone());
    let page = evasolve::animation::page(&data);
    let back: AnimationData = serde_json::from_str(evasolve::animation::data_block(&page).unwrap()).unwrap();
    assert_eq!(back.optional.capacity, Some(series));
}

/// trajectory.csv's column `name`, every row.
fn csv_column(dir: &Path, name: &str) -> Vec<f64> {
    let text = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let i = header
        .iter()
        .position(|h| *h == name)
        .unwrap_or_else(|| panic!("no column {name}"));
    lines
        .map(|l| l.split(',').nth(i).unwrap().parse::<f64>().unwrap())
        .collect()
}

/// The paper's task against the crew file, in the example suit: the page colours each joint by
/// the muscles' effort `tau + suit` against the crew file's bound of the side used. Its shares,
/// recomputed here from trajectory.csv's effort columns and the crew file (read with
/// serde_yaml), agree to 1e-9 %, the verdict's margins are `100 - ` their worst, and the suit
/// moves them by whole percentage points from what the torques alone would give.
#[test]
fn the_page_colours_by_the_suited_effort_the_verdict_judges() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = tempfile::tempdir().unwrap();
    let robots = format!("{}/robots/", root.display());
    let text = std::fs::read_to_string(task("spartan_circle_crew.yaml"))
        .unwrap()
        .replace("../robots/", &robots)
        + &format!("suit: {robots}emu_suit.example.yaml\n");
    let file = dir.path().join("suited.yaml");
    std::fs::write(&file, text).unwrap();
    let options = Options {
        output: Some(dir.path().join("out")),
        ..Options::default()
    };
    let outcome = run::solve(&file, &options).expect("the suited task solves");
    let (_, data) = read_data(&outcome);
    let crew: serde_yaml::Mapping =
        serde_yaml::from_str(&std::fs::read_to_string(root.join("robots/astronaut_emu.crew.yaml")).unwrap()).unwrap();
    let share = data.optional.share.as_ref().expect("the page has the shares");
    let nv = data.model.dofs.len();
    let n = data.task.samples;
    assert_eq!((share.shape.clone(), share.dtype.as_str()), (vec![n, nv], "f64"));
    let share = share.values_f64().unwrap();
    let page_effort = data.series.effort.values().unwrap();
    let margins = &outcome.assessment.verdict.joints;
    let mut suit_moves = 0.0f64;
    for (d, dof) in data.model.dofs.iter().enumerate() {
        let bounds: Vec<f64> = serde_yaml::from_value(crew[dof.name.as_str()].clone()).unwrap();
        let (lo, hi) = (bounds[0], bounds[1]);
        let effort = csv_column(&outcome.dir, &format!("effort.{}", dof.name));
        let tau = csv_column(&outcome.dir, &format!("tau.{}", dof.name));
        let of = |e: f64| 100.0 * e.abs() / (if e >= 0.0 { hi } else { lo }).abs();
        let mut worst = f64::NEG_INFINITY;
        for k in 0..n {
            let got = share[k * nv + d];
            assert!(
                (got - of(effort[k])).abs() < 1e-9,
                "{} at sample {k}: {got} vs {}",
                dof.name,
                of(effort[k])
            );
            assert_eq!(
                page_effort[k * nv + d],
                effort[k] as f32,
                "{}: the effort series",
                dof.name
            );
            worst = worst.max(got);
            suit_moves = suit_moves.max((of(effort[k]) - of(tau[k])).abs());
        }
        let margin = margins[d].effort_pct.expect("every joint has a crew capacity");
        assert!(
            (100.0 - worst - margin).abs() < 1e-9,
            "{}: {worst} % vs margin {margin} %",
            dof.name
        );
    }
    eprintln!("the suit moves a share by up to {suit_moves:.2} percentage points");
    assert!(suit_moves > 1.0, "the suit changes the shares: {suit_moves}");
}

/// A two-hand grasp: the page holds the payload's box (the task's `box`) and its pose at every
/// sample, equal to the payload's path at the sample's time; the box's centre is where the
/// hands hold it (each hand's traced position minus its carried offset turned by the pose).
#[test]
fn the_grasped_payload_is_drawn_at_its_pose_every_sample() {
    let (_dir, outcome) = solve("two_hand_box.yaml", false, false);
    let (_, data) = read_data(&outcome);
    let (task, sol) = (&outcome.task, &outcome.solution);
    let grasp = task.grasp.as_ref().expect("a grasp task");
    let p = data
        .optional
        .grasp_payload
        .as_ref()
        .expect("the page has the grasped payload");
    assert_eq!((p.size, p.source.as_str()), ([0.25, 0.36, 0.2], "box"));
    assert_eq!(p.axes, [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]);
    assert_eq!(
        (p.pos.shape.clone(), p.rot.shape.clone()),
        (vec![sol.len(), 3], vec![sol.len(), 9])
    );
    let (pos, rot) = (p.pos.values_f64().unwrap(), p.rot.values_f64().unwrap());
    let model = &task.model;
    let mut d = evasolve::multibody::data::Data::new(model);
    let mut moved = 0.0f64;
    for k in 0..sol.len() {
        let m = grasp.payload.path.at(sol.time[k], &grasp.payload.rot0);
        for i in 0..3 {
            assert!((pos[3 * k + i] - m.pos[i]).abs() < 1e-12, "sample {k}");
            for j in 0..3 {
                assert!((rot[9 * k + 3 * i + j] - m.rot[(i, j)]).abs() < 1e-12, "sample {k}");
            }
        }
        // Independently: where the solved posture puts each hand, less its carried offset.
        evasolve::algorithm::kinematics::positions(model, &mut d, sol.q_at(k));
        for h in &grasp.hands {
            let hand = evasolve::algorithm::kinematics::frame_position(model, &d, h.frame);
            let centre = hand - m.rot * h.offset;
            assert!(
                (centre - m.pos).norm() < 1e-6,
                "sample {k}: {}",
                (centre - m.pos).norm()
            );
        }
        moved = moved.max((m.pos - grasp.payload.com0).norm());
    }
    // The box moves (0.1 m along the line) and turns (15 deg about z).
    assert!((moved - 0.1).abs() < 1e-9, "{moved}");
    let last = sol.len() - 1;
    assert!((rot[9 * last + 3] - 15f64.to_radians().sin()).abs() < 1e-9);
}

/// With only an inertia, the grasped payload's box is the uniform box of that inertia: the
/// task's box sides back (in some order), with axes that give back the tensor.
#[test]
fn an_inertia_payload_gets_its_equivalent_box() {
    let (_dir, outcome) = solve("two_hand_box.yaml", false, true);
    let mut grasp = outcome.task.grasp.clone().unwrap();
    grasp.sides = None;
    let p = evasolve::animation::grasp_payload(&grasp, &outcome.solution).unwrap();
    assert_eq!(p.source, "inertia");
    let mut size = p.size;
    size.sort_by(f64::total_cmp);
    for (got, want) in size.iter().zip([0.2, 0.25, 0.36]) {
        assert!((got - want).abs() < 1e-12, "{size:?}");
    }
    let axes = nalgebra::Matrix3::from_row_slice(&p.axes);
    let s = nalgebra::Vector3::from(p.size);
    let back = axes * evasolve::grasp::Payload::box_inertia(6.0, &s) * axes.transpose();
    assert!(
        (back - grasp.payload.inertia).norm() < 1e-12,
        "{back} vs {}",
        grasp.payload.inertia
    );
}
