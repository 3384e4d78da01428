//! Replays the fuzz corpus: every file in `tests/fuzz_corpus/<target>/` (the seeds and every
//! input that ever made a fuzz target fail) goes through the same check the fuzz target runs
//! (`fuzz/src/lib.rs`, included here). An `Err` from evasolve is fine; a panic, or a NaN or an
//! infinity in an accepted model, task, solution or torque table, fails the test with the file's
//! name. The repository's robots and the bad inputs of `tests/bad_inputs/` are replayed too.

#[path = "../../fuzz/src/lib.rs"]
#[allow(dead_code)]
mod checks;

use crate::common;

use common::root;

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};

/// The files of `dir` (sorted), those whose name ends with `suffix`.
fn files(dir: &Path, suffix: &str) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_file() && p.to_string_lossy().ends_with(suffix))
        .collect();
    v.sort();
    v
}

/// Runs `check` on every file; fails listing each file that panicked and why.
fn replay(files: &[PathBuf], check: impl Fn(&[u8])) {
    assert!(!files.is_empty(), "no files to replay");
    let mut failed = Vec::new();
    for f in files {
        let bytes = std::fs::read(f).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        if let Err(e) = catch_unwind(AssertUnwindSafe(|| check(&bytes))) {
            let why = e
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| e.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            failed.push(format!("{}: {why}", f.display()));
        }
    }
    assert!(
        failed.is_empty(),
        "{} of {} inputs failed:\n{}",
        failed.len(),
        files.len(),
        failed.join("\n")
    );
    eprintln!("{} inputs replayed", files.len());
}

#[test]
fn urdf_corpus_parses_or_is_refused_without_panic() {
    let mut v = files(&root().join("tests/fuzz_corpus/urdf_parse"), "");
    v.extend(files(&root().join("robots"), ".urdf"));
    v.extend(files(&root().join("tests/bad_inputs"), ".urdf"));
    replay(&v, checks::urdf_parse);
}

/// Found by `urdf_parse` (files `crash_processing_instruction_*` in the corpus): a processing
/// instruction holding `?]>` or `?/>` before the root (`<?x ?]><m/>?>`) ends early for urdf-rs,
/// which then reads `<m/>` as an empty robot, while roxmltree (the pre-scan) sees a `<robot>`
/// with a link. `build` was handed a robot with no links, found no root and called
/// `cycle_from(0)`, which indexed an empty vector ("index out of bounds: the len is 0 but the
/// index is 0", src/urdf.rs). Now urdf-rs is handed each link and joint on its own, written out
/// from roxmltree's reading, so both readers see the same document: the robot of roxmltree.
#[test]
fn a_processing_instruction_urdf_rs_misreads_no_longer_hides_the_links() {
    let read = |text: &'static str| catch_unwind(|| evasolve::parsers::urdf::parse(text, "pi.urdf")).expect("no panic");
    let model = read("<?x ?]><m/>?><robot name=\"r\"><link name=\"a\"/></robot>").expect("robot 'r' loads");
    assert_eq!((model.name.as_str(), model.root.as_str(), model.nv()), ("r", "a", 0));
    let e = read("<?i?/><y/>?><robot><link name=\"\"/></robot>").expect_err("no robot name");
    assert!(e.to_string().contains("<robot> has no name attribute"), "{e}");
}

#[test]
fn task_corpus_parses_and_solves_or_is_refused_without_panic() {
    let mut v = files(&root().join("tests/fuzz_corpus/task_parse"), "");
    v.extend(files(&root().join("tests/bad_inputs"), ".yaml"));
    let root = root();
    replay(&v, |bytes| checks::task_parse(bytes, &root));
}

#[test]
fn motion_corpus_gives_finite_torques_or_is_refused_without_panic() {
    let model = evasolve::parsers::urdf::load(&root().join("robots/arm7.urdf")).expect("robots/arm7.urdf loads");
    let mut v = files(&root().join("tests/fuzz_corpus/motion_csv"), "");
    v.extend(files(&root().join("tests/bad_inputs"), ".csv"));
    replay(&v, |bytes| checks::motion_csv(bytes, &model));
}

/// Tasks that would run for ever (`timeout_*` in the task corpus) are refused by the parser,
/// before any solve: the fuzz target skips long tasks, so this is their check.
#[test]
fn endless_tasks_are_refused() {
    let root = root();
    let v: Vec<PathBuf> = files(&root.join("tests/fuzz_corpus/task_parse"), ".yaml")
        .into_iter()
        .filter(|f| f.file_name().unwrap().to_string_lossy().starts_with("timeout_"))
        .collect();
    assert!(!v.is_empty());
    for f in v {
        let text = std::fs::read_to_string(&f).unwrap();
        let e = evasolve::task::parse(&text, "t.yaml", &root, "t").err();
        let e = e.unwrap_or_else(|| panic!("{}: accepted", f.display())).to_string();
        assert!(e.contains("integration steps"), "{}: {e}", f.display());
    }
}

/// The task seeds are only useful to the fuzzer if they get past the parser: every `seed_*`
/// task parses, and the short ones (`seed_short_*`) solve.
#[test]
fn task_seeds_parse_and_the_short_ones_solve() {
    let root = root();
    for f in files(&root.join("tests/fuzz_corpus/task_parse"), ".yaml") {
        let name = f.file_name().unwrap().to_string_lossy().into_owned();
        if !name.starts_with("seed_") {
            continue;
        }
        let text = std::fs::read_to_string(&f).unwrap();
        let task = evasolve::task::parse(&text, &name, &root, "seed").unwrap_or_else(|e| panic!("{e}"));
        if name.starts_with("seed_short_") {
            let samples = evasolve::solve::sample_count(&task);
            assert!(samples <= checks::MAX_SAMPLES, "{name}: {samples} samples");
            assert!(samples * task.substeps <= checks::MAX_STEPS, "{name}: too many steps");
            evasolve::solve::solve(&task).unwrap_or_else(|e| panic!("{e}"));
        }
    }
}

/// Motions whose derivatives or torques overflow are refused with the line and the column, not
/// turned into infinite or NaN torques.
#[test]
fn overflowing_motions_are_refused() {
    let model = evasolve::parsers::urdf::load(&root().join("robots/arm7.urdf")).unwrap();
    let dir = root().join("tests/fuzz_corpus/motion_csv");
    for (name, expect) in [
        ("crash_time_steps_too_short.csv", "line 2, column 'q.shoulder_yaw': differentiating q.shoulder_yaw over time gives a velocity that is not finite"),
        ("crash_torques_overflow.csv", "is not finite: the row's positions, velocities or accelerations are too large"),
    ] {
        let text = std::fs::read_to_string(dir.join(name)).unwrap();
        let motion = evasolve::cli::dynamics::Motion::parse(&text, name).unwrap();
        let loads = evasolve::algorithm::kane::Loads::gravity(nalgebra::Vector3::new(0.0, 0.0, -9.81));
        let e = evasolve::cli::dynamics::Trajectory::new(&model, &motion, name)
            .and_then(|t| evasolve::cli::dynamics::torques(&model, &motion, &t, &loads, name))
            .err()
            .unwrap_or_else(|| panic!("{name}: accepted"))
            .to_string();
        assert!(e.contains(expect), "{name}: {e}");
    }
}

/// Likewise the motion seeds: each one gets through to the torques.
#[test]
fn motion_seeds_reach_the_torques() {
    let model = evasolve::parsers::urdf::load(&root().join("robots/arm7.urdf")).unwrap();
    for f in files(&root().join("tests/fuzz_corpus/motion_csv"), ".csv") {
        let name = f.file_name().unwrap().to_string_lossy().into_owned();
        if !name.starts_with("seed_") {
            continue;
        }
        let text = std::fs::read_to_string(&f).unwrap();
        let motion = evasolve::cli::dynamics::Motion::parse(&text, &name).unwrap_or_else(|e| panic!("{e}"));
        evasolve::cli::dynamics::Trajectory::new(&model, &motion, &name).unwrap_or_else(|e| panic!("{e}"));
    }
}

/// Found by `task_parse` on its first seeds: in `src/kinematics.rs` `sin_cos`, for x in
/// (-3 pi/4, -pi/4) the quadrant k is -1, and `(k + 1) & 2` on `k as u64` overflowed, a panic
/// ("attempt to add with overflow") in every build with overflow checks (`cargo test` without
/// `--release`, the fuzz targets). Now `k.wrapping_add(1)`. Run this test without `--release`
/// for it to mean anything.
#[test]
fn kinematics_at_a_negative_quarter_turn_does_not_overflow() {
    let urdf = r#"<robot name="one"><link name="base"/><link name="arm"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
<joint name="j" type="continuous"><parent link="base"/><child link="arm"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/></joint></robot>"#;
    let model = evasolve::parsers::urdf::parse(urdf, "one.urdf").unwrap();
    let mut data = evasolve::algorithm::kinematics::Data::new(&model);
    for q in [-2.3, -1.2, -0.8] {
        let result = catch_unwind(AssertUnwindSafe(|| {
            evasolve::algorithm::kinematics::positions(&model, &mut data, &[q])
        }));
        assert!(result.is_ok(), "positions at q = {q} panicked");
        let rot = data.pose[0].rot;
        assert!((rot[(0, 0)] - f64::cos(q)).abs() < 1e-15 && (rot[(1, 0)] - f64::sin(q)).abs() < 1e-15);
    }
}

/// A circle's plane normal: NaN or infinite numbers are refused (they used to give a path of
/// NaN), and huge finite ones give the plane of the same direction (they used to overflow the
/// norm to infinity, which collapsed the circle onto a line).
#[test]
fn plane_normals_are_finite_and_scale_free() {
    let root = root();
    let dir = root.join("tests/fuzz_corpus/task_parse");
    let text = std::fs::read_to_string(dir.join("crash_plane_normal_infinite.yaml")).unwrap();
    let Err(e) = evasolve::task::parse(&text, "t.yaml", &root, "t") else {
        panic!("an infinite plane normal was accepted");
    };
    let e = e.to_string();
    assert!(e.contains("plane normal") && e.contains("NaN or infinite"), "{e}");
    let axes = |normal: &str| {
        let text = std::fs::read_to_string(dir.join("crash_plane_normal_overflows.yaml"))
            .unwrap()
            .replace("[1e200, 1e200, 1]", normal);
        match evasolve::task::parse(&text, "t.yaml", &root, "t").unwrap().path {
            evasolve::ik::path::Path::Circle { u, v, .. } => (u, v),
            other => panic!("{other:?}"),
        }
    };
    let (u, v) = axes("[1e200, 1e200, 1]");
    let (u1, v1) = axes("[1, 1, 1e-200]");
    assert!(
        (u - u1).norm() < 1e-15 && (v - v1).norm() < 1e-15,
        "{u:?} {v:?} vs {u1:?} {v1:?}"
    );
    assert!((u.norm() - 1.0).abs() < 1e-15 && (v.norm() - 1.0).abs() < 1e-15 && u.dot(&v).abs() < 1e-15);
}
