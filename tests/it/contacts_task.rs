//! Contact tasks through the front end (`contacts:`, `contact_split:`): the bundled two-foot
//! stance on a free base against m g / 2 per foot and its mirror symmetry, the equations of
//! motion `M qdd + h = Sᵀ τ + Jᵀ λ` recomputed from the solution's columns alone, a second foot
//! on a fixed base taking load, and bad contact keys refused with file, line and key.

use crate::common;

use evasolve::algorithm::contact_split::contact_jacobian;
use evasolve::algorithm::kinematics::{self, Data};
use evasolve::algorithm::mass_matrix::{bias_forces, mass_matrix};
use evasolve::task::Task;
use nalgebra::{DMatrix, DVector, Matrix6xX};

/// `|M qdd + h − Sᵀ τ − Jᵀ λ|∞ / |M qdd + h|∞` at sample `k`, from `sol`'s q, qd, qdd, tau and
/// contact columns, with M by composite rigid bodies.
fn residual(task: &Task, sol: &evasolve::Solution, k: usize) -> f64 {
    let m = &task.model;
    let n = m.nv();
    let rows = k * n..(k + 1) * n;
    let (q, qd, qdd) = (&sol.q[rows.clone()], &sol.qd[rows.clone()], &sol.qdd[rows.clone()]);
    let mut data = Data::new(m);
    mass_matrix(m, &mut data, q);
    let mass = DMatrix::from_column_slice(n, n, data.mass.as_slice());
    let mut h = vec![0.0; n];
    bias_forces(m, &mut data, q, qd, &task.loads, &mut h);
    kinematics::positions(m, &mut data, q);
    let pairs: Vec<_> = task.contacts.iter().map(|c| (c.frame, c.kind)).collect();
    let rows_c: usize = pairs.iter().map(|p| p.1.rows()).sum();
    let mut jac = DMatrix::zeros(rows_c, n);
    contact_jacobian(m, &data, &pairs, &mut Matrix6xX::zeros(n), &mut jac);
    let lambda = DVector::from_column_slice(&sol.contact[k * rows_c..(k + 1) * rows_c]);
    let lhs = mass * DVector::from_column_slice(qdd) + DVector::from_column_slice(&h);
    let rhs = DVector::from_column_slice(&sol.tau[rows]) + jac.transpose() * lambda;
    (&lhs - rhs).amax() / lhs.amax()
}

#[test]
fn two_feet_share_the_weight_of_a_symmetric_stance() {
    let task = common::bundled("two_feet_stance", |s| s);
    let sol = evasolve::solve::solve(&task).unwrap();
    let weight = task.model.total_mass() * 9.81;
    assert_eq!(sol.contact.len(), 12 * sol.len());
    // At rest (t = 0, a minimum-jerk line starts with zero acceleration) each foot carries
    // half the weight, with no fore-aft force and no squeeze. The least effort shares do lean
    // on the ankles' pitch moment (the same on both feet), which spares the knees.
    let l0 = &sol.contact[0..12];
    for f in [&l0[0..6], &l0[6..12]] {
        assert!(
            (f[2] - weight / 2.0).abs() <= 1e-9 * weight,
            "fz {} against {}",
            f[2],
            weight / 2.0
        );
        for k in [0, 1, 3, 5] {
            assert!(f[k].abs() <= 1e-9 * weight, "component {k}: {}", f[k]);
        }
    }
    assert!(
        l0[4] < -1.0 && (l0[4] - l0[10]).abs() <= 1e-9 * weight,
        "ankle moments {} {}",
        l0[4],
        l0[10]
    );
    for k in 0..sol.len() {
        let c = &sol.contact[12 * k..12 * (k + 1)];
        // The mirror image y -> -y: fx, fz, my equal; fy, mx, mz opposite.
        for (a, sign) in [(0, 1.0), (1, -1.0), (2, 1.0), (3, -1.0), (4, 1.0), (5, -1.0)] {
            assert!(
                (c[a] - sign * c[6 + a]).abs() <= 1e-8 * weight,
                "sample {k}, component {a}"
            );
        }
        let r = residual(&task, &sol, k);
        assert!(r <= 1e-9, "sample {k}: equations of motion off by {r:e}");
        assert!(sol.tau[k * task.model.nv()..][..6].iter().all(|t| *t == 0.0));
    }
}

#[test]
fn least_norm_gives_the_same_half_weight_at_rest() {
    let task = common::bundled("two_feet_stance", |s| {
        s.replace("contact_split: effort-shares", "contact_split: least-norm")
    });
    let sol = evasolve::solve::solve(&task).unwrap();
    let weight = task.model.total_mass() * 9.81;
    assert!((sol.contact[2] - weight / 2.0).abs() <= 1e-9 * weight);
    assert!((sol.contact[8] - weight / 2.0).abs() <= 1e-9 * weight);
    assert!(sol.contact[1].abs() <= 1e-9 * weight && sol.contact[7].abs() <= 1e-9 * weight);
    for k in (0..sol.len()).step_by(17) {
        assert!(residual(&task, &sol, k) <= 1e-9);
    }
}

#[test]
fn a_second_foot_on_a_fixed_base_takes_load() {
    // The pelvis is welded (the robot's root), both feet are contacts too: a redundant split in
    // which neither the root weld nor one foot carries everything.
    let task = common::bundled("two_feet_stance", |s| {
        s.replace("base: free", "base: fixed")
            .replace("kind: weld}", "kind: point}")
            .replace("end_effector: pelvis", "end_effector: left_shank")
            .replace("by: [0, 0, -0.05]", "by: [0, 0, 0]")
            .replace("task_space: [x, y, z]", "task_space: [y]")
    });
    let sol = evasolve::solve::solve(&task).unwrap();
    let weight = task.model.total_mass() * 9.81;
    for k in [0, sol.len() / 2, sol.len() - 1] {
        let c = &sol.contact[6 * k..6 * (k + 1)];
        assert!(
            c[2] > 0.05 * weight && c[5] > 0.05 * weight,
            "sample {k}: {} and {}",
            c[2],
            c[5]
        );
        assert!((c[2] - c[5]).abs() <= 1e-8 * weight, "the stance is symmetric");
        assert!(residual(&task, &sol, k) <= 1e-9);
    }
}

fn refused(edit: impl Fn(String) -> String) -> String {
    let dir = common::root().join("tasks");
    let text = edit(std::fs::read_to_string(dir.join("two_feet_stance.yaml")).unwrap());
    match evasolve::task::parse(&text, "two_feet_stance.yaml", &dir, "t") {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => {
            assert_eq!(e.exit_code(), 2, "{e}");
            e.to_string()
        }
    }
}

#[test]
fn bad_contacts_are_refused_with_file_line_and_key() {
    let e = refused(|s| s.replace("{link: right_foot, kind: weld}", "{link: right_fot, kind: weld}"));
    assert!(
        e.contains("two_feet_stance.yaml") && e.contains("line 7, key 'contacts'"),
        "{e}"
    );
    assert!(e.contains("right_fot") && e.contains("right_foot"), "{e}");
    let e = refused(|s| s.replace("{link: right_foot, kind: weld}", "{link: right_foot, kind: glue}"));
    assert!(e.contains("key 'kind'") && e.contains("weld or point"), "{e}");
    let e = refused(|s| s.replace("{link: right_foot, kind: weld}", "{link: left_foot, kind: point}"));
    assert!(e.contains("contradictory") && e.contains("left_foot"), "{e}");
    let e = refused(|s| s.replace("{link: right_foot, kind: weld}", "{link: left_ankle_link, kind: weld}"));
    assert!(
        e.contains("contradictory") && e.contains("one rigid body") || e.contains("rows"),
        "{e}"
    );
    let e = refused(|s| s.replace("contact_split: effort-shares", "contact_split: least-effort"));
    assert!(e.contains("key 'contact_split'") && e.contains("effort-shares"), "{e}");
    // A contact on the moving end-effector contradicts its path.
    let e = refused(|s| s.replace("{link: right_foot, kind: weld}", "{link: pelvis, kind: point}"));
    assert!(e.contains("contradictory") && e.contains("pelvis"), "{e}");
    // More rows than the chain has degrees of freedom: three welds and the pelvis rows on 18.
    let e = refused(|s| {
        s.replace("task_space: [x, y, z]", "task_space: [x, y, z, rx, ry, rz]")
            .replace(
                "  - {link: right_foot, kind: weld}",
                "  - {link: right_foot, kind: weld}\n  - {link: right_thigh, kind: weld}",
            )
    });
    assert!(e.contains("key 'contacts'") && e.contains("degrees of freedom"), "{e}");
}

#[test]
fn a_contact_on_the_welded_root_is_refused() {
    let e = refused(|s| {
        s.replace("base: free", "base: fixed")
            .replace("end_effector: pelvis", "end_effector: left_thigh")
            .replace("{link: right_foot, kind: weld}", "{link: pelvis, kind: weld}")
    });
    assert!(e.contains("welded to the world") && e.contains("pelvis"), "{e}");
}

#[test]
fn the_split_at_a_sample_allocates_nothing() {
    use common::alloc::allocations;
    for split in ["effort-shares", "least-norm"] {
        for base in ["free", "fixed"] {
            let task = common::bundled("two_feet_stance", |s| {
                let s = s.replace("contact_split: effort-shares", &format!("contact_split: {split}"));
                if base == "fixed" {
                    s.replace("base: free", "base: fixed")
                        .replace("kind: weld}", "kind: point}")
                        .replace("end_effector: pelvis", "end_effector: left_shank")
                        .replace("by: [0, 0, -0.05]", "by: [0, 0, 0]")
                        .replace("task_space: [x, y, z]", "task_space: [y]")
                } else {
                    s
                }
            });
            let model = &task.model;
            let n = model.nv();
            let mut work = evasolve::solve::contacts::ContactWork::new(&task).unwrap();
            let mut data = Data::new(model);
            let (qd, qdd) = (vec![0.1; n], vec![0.2; n]);
            let mut tau = vec![0.0; n];
            evasolve::algorithm::kane::inverse_dynamics(model, &mut data, &task.q0, &qd, &qdd, &task.loads, &mut tau);
            work.apply(&task, &data, &task.q0, &qd, &mut tau);
            let before = allocations();
            for _ in 0..20 {
                evasolve::algorithm::kane::inverse_dynamics(
                    model,
                    &mut data,
                    &task.q0,
                    &qd,
                    &qdd,
                    &task.loads,
                    &mut tau,
                );
                work.apply(&task, &data, &task.q0, &qd, &mut tau);
            }
            assert_eq!(allocations() - before, 0, "{split}, {base} base: the split allocated");
            assert!(tau.iter().chain(&work.split.lambda).all(|x| x.is_finite()));
        }
    }
}

/// Contact loads with no limits in the crew file cannot be judged: the stance is UNDETERMINED,
/// naming both feet, never FEASIBLE.
#[test]
fn unjudged_contact_loads_make_the_stance_undetermined() {
    let task = common::bundled("two_feet_stance", |s| s);
    let sol = evasolve::solve::solve(&task).unwrap();
    let v = evasolve::assess::feasibility::assess_task(&task, &sol, None).verdict;
    assert_eq!(
        v.status,
        evasolve::assess::feasibility::Status::Undetermined,
        "{}",
        v.headline()
    );
    assert!(
        v.headline()
            .contains("2 contacts have no load limit (left_foot, right_foot)"),
        "{}",
        v.headline()
    );
}

/// The largest force and moment magnitudes on each foot over the run, recomputed from the
/// solution's contact columns (force, then moment, 6 per weld).
fn peaks(sol: &evasolve::Solution) -> [[f64; 2]; 2] {
    let mut out = [[0.0f64; 2]; 2];
    for row in sol.contact.chunks_exact(12) {
        for (foot, w) in row.chunks_exact(6).enumerate() {
            let f = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
            let m = (w[3] * w[3] + w[4] * w[4] + w[5] * w[5]).sqrt();
            out[foot] = [out[foot][0].max(f), out[foot][1].max(m)];
        }
    }
    out
}

/// Contact limits from the crew file (`contacts: {<link>: {force, moment}}`) are judged: above
/// the peaks recomputed from the contact columns the stance is FEASIBLE; a force limit 5 % below
/// one foot's peak makes it NOT FEASIBLE with that foot's margin to 1e-9; a foot with a force
/// limit and no moment limit leaves its moment unjudged (UNDETERMINED otherwise).
#[test]
fn crew_file_contact_limits_are_judged() {
    let with = |caps: String| common::bundled("two_feet_stance", move |s| format!("{s}capacity: {caps}\n"));
    let sol = evasolve::solve::solve(&with("{}".into())).unwrap();
    let [[fl, ml], [fr, mr]] = peaks(&sol);
    assert!((fl - fr).abs() <= 1e-9 * fl && (ml - mr).abs() <= 1e-9 * ml.max(1.0));
    let verdict = |caps: String| {
        let task = with(caps);
        let sol = evasolve::solve::solve(&task).unwrap();
        evasolve::assess::feasibility::assess_task(&task, &sol, None).verdict
    };
    let ok = verdict(format!(
        "{{contacts: {{left_foot: {{force: {}, moment: {}}}, right_foot: {{force: {}, moment: {}}}}}}}",
        1.1 * fl,
        1.1 * ml,
        1.1 * fr,
        1.1 * mr
    ));
    assert_eq!(
        ok.status,
        evasolve::assess::feasibility::Status::Feasible,
        "{}",
        ok.headline()
    );
    assert!(ok.unjudged.is_empty(), "{:?}", ok.unjudged);

    let limit = 0.95 * fr;
    let bad = verdict(format!(
        "{{contacts: {{left_foot: {{force: {}, moment: {}}}, right_foot: {{force: {limit}, moment: {}}}}}}}",
        1.1 * fl,
        1.1 * ml,
        1.1 * mr
    ));
    assert_eq!(
        bad.status,
        evasolve::assess::feasibility::Status::NotFeasible,
        "{}",
        bad.headline()
    );
    let item = bad
        .limiting
        .iter()
        .find(|l| l.quantity == "contact force")
        .expect("the right foot's force limits the verdict");
    assert_eq!(item.item, "right_foot");
    assert!(
        (item.margin - 100.0 * (1.0 - fr / limit)).abs() < 1e-9,
        "{}",
        item.margin
    );
    assert!(
        bad.headline().contains("contact force on 'right_foot'"),
        "{}",
        bad.headline()
    );
    assert_eq!(bad.limiting.len(), 1, "{:?}", bad.limiting);

    let half = verdict(format!(
        "{{contacts: {{left_foot: {{force: {}, moment: {}}}, right_foot: {{force: {}}}}}}}",
        1.1 * fl,
        1.1 * ml,
        1.1 * fr
    ));
    assert_eq!(
        half.status,
        evasolve::assess::feasibility::Status::Undetermined,
        "{}",
        half.headline()
    );
    assert_eq!(half.unjudged.len(), 1);
    assert!(half.unjudged[0].joint == "right_foot" && half.unjudged[0].reason.contains("no moment limit"));
}

#[test]
fn contact_limits_on_unknown_links_or_keys_are_refused() {
    for (caps, words) in [
        (
            "{contacts: {rigt_foot: {force: 300}}}",
            &["'rigt_foot' is not a link of 'biped'", "did you mean 'right_foot'"][..],
        ),
        (
            "{contacts: {left_foot: {forse: 300}}}",
            &["contacts.left_foot: unknown key 'forse'", "did you mean 'force'"][..],
        ),
        (
            "{contacts: {left_foot: {force: -3}}}",
            &["contacts.left_foot force limit must be positive"][..],
        ),
    ] {
        let e = refused(|s| format!("{s}capacity: {caps}\n"));
        for w in words {
            assert!(e.contains(w), "missing {w:?} in {e}");
        }
        assert!(e.contains("two_feet_stance.yaml"), "{e}");
    }
}
