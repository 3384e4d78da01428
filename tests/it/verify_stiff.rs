//! A replay of a model with almost no inertia in one link: it never prints inf or NaN, and a
//! replay that diverges names the stiff links (README: "Verification").

use std::path::PathBuf;

use evasolve::solve::solve;
use evasolve::task;
use evasolve::verify;

#[test]
fn a_light_finger_replays_without_inf_and_is_named_when_stiff() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/stiff/light_finger.yaml");
    let task = task::load(&path).unwrap();
    let sol = solve(&task).unwrap();
    let replay = verify::verify(&task, &sol).unwrap();
    let text = verify::text(&task, &sol, &replay);
    assert!(!text.contains("inf") && !text.contains("NaN"), "{text}");
    for c in &replay.checks {
        assert!(c.value.is_finite(), "{}: {}", c.name, c.value);
    }
    assert!(replay.passed(), "{text}");
    let light = verify::stiff_links(&task.model);
    assert_eq!(light.len(), 1, "{light:?}");
    assert!(light[0].starts_with("'finger'"), "{light:?}");
}
