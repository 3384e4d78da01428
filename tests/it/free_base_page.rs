//! The animation page of a free base: the data block says how many of its degrees of freedom are
//! the base's virtual coordinates (`model.base_dofs`), so that the page lists and charts only the
//! joints after them and draws the base at the moving root link; and it carries no base reaction
//! force, which is zero by construction when nothing welds the root to the world. The page itself
//! (its table rows, where it draws the base, its legend) is checked in headless Chromium by
//! tests/browser/check.sh against trajectory.csv's `root.x y z`.

use crate::common;
use evasolve::animation::data::{AnimationData, BodyData};

/// Body `i`'s world position at sample `k` composed from the data block alone, as the page's
/// `pose()` does: each body's joint origin in its parent, then its joint value along (prismatic)
/// or about (rotational) its axis.
fn page_position(d: &AnimationData, q: &[f32], k: usize, i: usize) -> nalgebra::Vector3<f64> {
    let nv = d.model.dofs.len();
    let mut rot = vec![nalgebra::Matrix3::identity(); d.model.bodies.len()];
    let mut pos = vec![nalgebra::Vector3::zeros(); d.model.bodies.len()];
    for (j, b) in d.model.bodies.iter().enumerate().take(i + 1) {
        let BodyData { origin, axis, .. } = b;
        let (pr, pp) = b
            .parent
            .map_or((nalgebra::Matrix3::identity(), nalgebra::Vector3::zeros()), |p| {
                (rot[p], pos[p])
            });
        let o_rot = nalgebra::Matrix3::from_row_slice(&origin.rot);
        let frame = pr * o_rot;
        let r = pr * nalgebra::Vector3::from(origin.pos);
        let value = b.scale * f64::from(q[k * nv + b.dof]) + b.offset;
        let axis = nalgebra::Vector3::from(*axis);
        if b.kind == "prismatic" {
            rot[j] = frame;
            pos[j] = pp + r + frame * axis * value;
        } else {
            let turn = nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), value);
            rot[j] = frame * turn.matrix();
            pos[j] = pp + r;
        }
    }
    pos[i]
}

#[test]
fn a_free_base_page_knows_its_base_coordinates_and_has_no_base_reaction() {
    for name in ["satellite_arm7_free", "handrail_tool_move"] {
        let task = common::bundled(name, |s| s);
        let sol = evasolve::solve::solve(&task).unwrap();
        let d = evasolve::animation::data(&task, &sol, None);
        assert_eq!(d.model.base_dofs, 6, "{name}");
        let names: Vec<&str> = d.model.dofs[..6].iter().map(|x| x.name.as_str()).collect();
        assert_eq!(
            names,
            evasolve::multibody::base::NAMES,
            "{name}: the base's coordinates come first"
        );
        assert!(
            d.model.dofs[6..].iter().all(|x| !x.name.starts_with("root.")),
            "{name}: no base coordinate among the joints"
        );
        assert!(
            d.optional.base_force.is_none(),
            "{name}: no base reaction for a free base"
        );
        assert!(!serde_json::to_string(&d).unwrap().contains("\"base_force\""), "{name}");
        // The body the page draws the base at (the last virtual body) is the root link, and it
        // moves with the root as the solution's root pose says (the multibody's own chart,
        // `base::root_pose`), within the f32 rounding of the block's joint values.
        let root = d.model.base_dofs - 1;
        assert_eq!(d.model.bodies[root].link, task.model.root, "{name}");
        let q = d.series.q.values().unwrap();
        let nv = sol.nv;
        let mut travel = 0.0f64;
        let start = evasolve::multibody::base::root_pose(&sol.q[..nv]).pos;
        for k in (0..sol.len()).step_by(7).chain([sol.len() - 1]) {
            let want = evasolve::multibody::base::root_pose(&sol.q[k * nv..(k + 1) * nv]).pos;
            let got = page_position(&d, &q, k, root);
            assert!((got - want).norm() < 1e-6, "{name} sample {k}: {got} vs {want}");
            travel = travel.max((want - start).norm());
        }
        assert!(
            travel > 1e-4,
            "{name}: the root moves ({travel} m), so the check means something"
        );
    }
    // A welded base: no base coordinates, and its reaction is drawn.
    let task = common::bundled("spartan_circle", |s| s);
    let sol = evasolve::solve::solve(&task).unwrap();
    let d = evasolve::animation::data(&task, &sol, None);
    assert_eq!(d.model.base_dofs, 0);
    assert!(d.optional.base_force.is_some());
}

#[test]
fn an_older_block_without_base_dofs_reads_as_a_welded_base() {
    let task = common::bundled("spartan_circle", |s| s);
    let sol = evasolve::solve::solve(&task).unwrap();
    let d = evasolve::animation::data(&task, &sol, None);
    let mut json: serde_json::Value = serde_json::to_value(&d).unwrap();
    json["model"].as_object_mut().unwrap().remove("base_dofs");
    let back: AnimationData = serde_json::from_value(json).unwrap();
    assert_eq!(back.model.base_dofs, 0);
}
