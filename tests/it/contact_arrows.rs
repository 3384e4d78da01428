//! The animation page's contact arrows: the data block carries one `optional.contacts` entry per
//! contact, its frame the contact link's and its force the `contact.<link>.fx fy fz` columns of
//! the solution (read back here from the f32 series); a task without contacts has none, and the
//! page draws each contact (its `contacts` status count, checked in headless Chromium by
//! tests/browser/check.sh).

use crate::common;

#[test]
fn each_contact_force_is_in_the_animation_data_as_solved() {
    for (name, links) in [
        ("two_feet_stance", vec!["left_foot", "right_foot"]),
        ("handrail_tool_move", vec!["left_hand_com"]),
    ] {
        let task = common::bundled(name, |s| s);
        let sol = evasolve::solve::solve(&task).unwrap();
        let d = evasolve::animation::data(&task, &sol, None);
        let got: Vec<&str> = d.optional.contacts.iter().map(|c| c.link.as_str()).collect();
        assert_eq!(got, links, "{name}");
        let m: usize = task.contacts.iter().map(|c| c.kind.rows()).sum();
        let mut row = 0;
        for (c, tc) in d.optional.contacts.iter().zip(&task.contacts) {
            assert_eq!(d.model.frames[c.frame].name, tc.link);
            assert_eq!(c.force.shape, vec![sol.len(), 3]);
            let v = c.force.values().unwrap();
            let peak = (0..sol.len())
                .map(|k| {
                    sol.contact[k * m + row..k * m + row + 3]
                        .iter()
                        .map(|f| f * f)
                        .sum::<f64>()
                        .sqrt()
                })
                .fold(0.0f64, f64::max);
            assert!(peak > 0.1, "{name}: a force worth drawing");
            for k in 0..sol.len() {
                for a in 0..3 {
                    let want = sol.contact[k * m + row + a];
                    assert!(
                        (v[3 * k + a] as f64 - want).abs() <= 1e-6 * peak,
                        "{name} {}: sample {k} component {a}",
                        c.link
                    );
                }
            }
            row += tc.kind.rows();
        }
        let json = serde_json::to_string(&d).unwrap();
        assert!(json.contains("\"contacts\":[{\"link\""), "{name}");
    }
    let task = common::bundled("spartan_circle", |s| s);
    let sol = evasolve::solve::solve(&task).unwrap();
    let d = evasolve::animation::data(&task, &sol, None);
    assert!(d.optional.contacts.is_empty());
    assert!(!serde_json::to_string(&d).unwrap().contains("\"contacts\""));
}
