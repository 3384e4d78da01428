//! `evasolve verify` on contact tasks: the replay integrates the forward dynamics with the
//! contacts as constraints (`src/verify/contact_replay.rs`). The bundled contact tasks pass it
//! (the motion, the held links and the contact wrenches reproduced), and torques that are not
//! the solve's are caught by it.

use crate::common;

use evasolve::verify;

fn checks_of(name: &str) -> (evasolve::task::Task, evasolve::Solution, verify::Replay) {
    let task = common::bundled(name, |s| s);
    let sol = evasolve::solve::solve(&task).unwrap();
    let replay = verify::verify(&task, &sol).unwrap();
    (task, sol, replay)
}

#[test]
fn the_bundled_contact_tasks_pass_the_constrained_replay() {
    for name in ["two_feet_stance", "handrail_tool_move"] {
        let (task, sol, replay) = checks_of(name);
        let text = verify::text(&task, &sol, &replay);
        eprintln!("{name}:\n{text}");
        assert!(replay.passed() && replay.dynamic_ran, "{name}:\n{text}");
        assert!(replay.not_run().next().is_none(), "{name}:\n{text}");
        for what in [
            "constrained replay (contacts as constraints): end-effector position",
            "contact links where they are held, position",
            "welded contact links where they are held, orientation",
            "contact wrenches (multipliers) against the solve's split",
        ] {
            assert!(
                replay.checks.iter().any(|c| c.name.contains(what) && c.passed()),
                "{name}: no passed check '{what}':\n{text}"
            );
        }
        // Momentum is not conserved with contacts: no momentum check.
        assert!(!replay.checks.iter().any(|c| c.name.contains("momentum")), "{text}");
        assert_eq!(replay.q.len(), sol.q.len());
    }
}

#[test]
fn torques_that_are_not_the_solves_fail_the_constrained_replay() {
    let task = common::bundled("handrail_tool_move", |s| s);
    let mut sol = evasolve::solve::solve(&task).unwrap();
    let n = task.model.nv();
    let elbow = task.model.dofs.iter().position(|d| d.name == "right_elbow").unwrap();
    // 0.05 N m more at the right elbow, about a tenth of its peak: the multipliers take the
    // difference at once and the tool leaves its path.
    for k in 0..sol.len() {
        sol.tau[k * n + elbow] += 0.05;
    }
    let replay = verify::verify(&task, &sol).unwrap();
    let text = verify::text(&task, &sol, &replay);
    let failed: Vec<&str> = replay
        .checks
        .iter()
        .filter(|c| c.failed())
        .map(|c| c.name.as_str())
        .collect();
    assert!(
        failed.iter().any(|c| c.contains("multipliers")) && failed.iter().any(|c| c.contains("end-effector position")),
        "{text}"
    );
    // The torque check fails too: the split no longer balances the equations of motion.
    assert!(failed.iter().any(|c| c.starts_with("torques")), "{text}");
}

/// On a fixed base the root weld is no coordinate and holds what the contacts do not: the
/// replay's multipliers are still the solve's split (the redundant split of two point feet and
/// the root weld), and the point contacts stay where they are held.
#[test]
fn point_contacts_beside_a_fixed_base_pass_the_constrained_replay() {
    let task = common::bundled("two_feet_stance", |s| {
        s.replace("base: free", "base: fixed")
            .replace("kind: weld}", "kind: point}")
            .replace("end_effector: pelvis", "end_effector: left_shank")
            .replace("by: [0, 0, -0.05]", "by: [0, 0.02, 0]")
            .replace("task_space: [x, y, z]", "task_space: [y]")
    });
    let sol = evasolve::solve::solve(&task).unwrap();
    let replay = verify::verify(&task, &sol).unwrap();
    let text = verify::text(&task, &sol, &replay);
    assert!(replay.passed() && replay.dynamic_ran, "{text}");
    let lambda = replay
        .checks
        .iter()
        .find(|c| c.name.contains("multipliers"))
        .unwrap_or_else(|| panic!("{text}"));
    eprintln!(
        "fixed base, point feet: multipliers {:.2e} of the solve's",
        lambda.value
    );
    assert!(lambda.passed(), "{text}");
    // Points hold no attitude: no orientation check.
    assert!(!replay
        .checks
        .iter()
        .any(|c| c.name.contains("orientation") && c.name.contains("constrained")));
}
