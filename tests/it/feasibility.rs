//! The feasibility verdict on the paper's task: efforts against the crew file's capacities,
//! margins recomputed here from the solved torques, and the joints the min-norm motion takes
//! outside the suit's range reported with their crossings.

use crate::common;

use evasolve::assess::feasibility::{assess, efforts};
use evasolve::human::capacity::Capacity;
use evasolve::human::suit::Suit;

#[test]
fn the_paper_task_is_strong_enough_but_leaves_the_range() {
    let root = common::root();
    let task = evasolve::task::load(&root.join("tasks/spartan_circle.yaml")).unwrap();
    let sol = evasolve::solve::solve(&task).unwrap();
    let model = &task.model;
    let capacity = Capacity::load(model, &root.join("robots/astronaut_emu.crew.yaml")).unwrap();
    // Without a suit the efforts are the rigid-body torques.
    let (suit, effort) = efforts(&sol, &Suit::none(model));
    assert!(suit.iter().all(|s| *s == 0.0) && effort == sol.tau);
    let verdict = assess(model, &sol, &effort, &capacity, None);
    let n = sol.nv;
    for (d, j) in verdict.joints.iter().enumerate() {
        // The margin at the worst instant, recomputed sample by sample.
        let worst = (0..sol.len())
            .map(|k| {
                let t = sol.tau[k * n + d];
                let (lo, hi) = capacity.at(d, sol.q[k * n + d]).unwrap();
                100.0 * (1.0 - t.abs() / if t >= 0.0 { hi } else { -lo })
            })
            .fold(f64::INFINITY, f64::min);
        assert!(
            (j.effort_pct.unwrap() - worst).abs() < 1e-9,
            "{}: {:?} vs {worst}",
            j.name,
            j.effort_pct
        );
        assert!(worst > 40.0, "{}: the torques are well within the references", j.name);
    }
    // The knee's worst instant: its most negative torque against the -41.5 N m capacity.
    let knee = &verdict.joints[model.dof("knee").unwrap()];
    assert!(
        (knee.capacity_worst + 41.5).abs() < 1e-12 && knee.effort_worst < 0.0,
        "{knee:?}"
    );
    // The elbow starts on its 130 deg limit and the wrist goes below -28.3 deg: not feasible,
    // for the angles only.
    assert!(!verdict.feasible);
    let items: Vec<(&str, &str)> = verdict.limiting.iter().map(|l| (l.item.as_str(), l.quantity)).collect();
    assert_eq!(
        items,
        [("elbow", "angle"), ("wrist", "angle")],
        "{:?}",
        verdict.limiting
    );
    let elbow = &verdict.limiting[0];
    assert!(elbow.margin < 0.0 && elbow.duration > 0.0 && elbow.duration < task.duration);
    let head = verdict.headline();
    assert!(
        head.starts_with(
            "NOT FEASIBLE: elbow angle 130.64 deg is 0.643 deg beyond its upper limit 130.00 deg from t = "
        ),
        "{head}"
    );
    // A weaker crew: a 5 N m knee fails on effort, with its first crossing.
    let weak: serde_yaml::Value = serde_yaml::from_str("knee: [-5, 5]").unwrap();
    let capacity = Capacity::parse(model, &weak, "weak.yaml", "knee: [-5, 5]").unwrap();
    let verdict = assess(model, &sol, &effort, &capacity, None);
    let knee = verdict.limiting.iter().find(|l| l.item == "knee").unwrap();
    assert_eq!(knee.quantity, "effort");
    let kd = model.dof("knee").unwrap();
    let peak = (0..sol.len()).map(|k| sol.tau[k * n + kd].abs()).fold(0.0, f64::max);
    assert!((knee.margin - 100.0 * (1.0 - peak / 5.0)).abs() < 1e-9, "{knee:?}");
    let first = (0..sol.len()).find(|&k| sol.tau[k * n + kd].abs() > 5.0).unwrap();
    let earliest = if first == 0 { 0.0 } else { sol.time[first - 1] };
    assert!(
        knee.first_time <= sol.time[first] && knee.first_time >= earliest,
        "{knee:?}"
    );
    let outside = (0..sol.len()).filter(|&k| sol.tau[k * n + kd].abs() > 5.0).count() as f64 / task.rate;
    assert!(
        (knee.duration - outside).abs() < 2.0 / task.rate * 4.0,
        "{knee:?} vs {outside}"
    );
}
