//! A crew file records the body it was made for; used with a model whose body differs by more
//! than 5 % in height or mass, it is a warning naming both bodies, and `--strict` refuses it.

use std::path::Path;
use std::process::Command;

use crate::common;

/// Writes the two-hand astronaut's body file with `height` and `mass` into `dir`, generates its
/// URDF and crew file there, and returns the URDF's path.
fn generated(dir: &Path, height: &str, mass: &str) -> std::path::PathBuf {
    let body = std::fs::read_to_string(common::root().join("robots/astronaut_two_hand.body.yaml")).unwrap();
    let body = body
        .replace("height: 1.741", &format!("height: {height}"))
        .replace("mass: 73.0", &format!("mass: {mass}"));
    std::fs::write(dir.join("crew.body.yaml"), body).unwrap();
    let urdf = dir.join("crew.urdf");
    let o = common::evasolve()
        .arg("model")
        .arg(dir.join("crew.body.yaml"))
        .arg("-o")
        .arg(&urdf)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    urdf
}

/// The bundled two-hand carry, shortened to 2 s at 20 Hz, on `urdf` with the crew file `crew`.
fn task(dir: &Path, urdf: &Path, crew: &Path) -> std::path::PathBuf {
    let text = std::fs::read_to_string(common::root().join("tasks/two_hand_spartan.yaml")).unwrap();
    let text = text
        .replace(
            "robot: ../robots/astronaut_two_hand.urdf",
            &format!("robot: {}", urdf.display()),
        )
        .replace(
            "capacity: ../robots/astronaut_two_hand.crew.yaml",
            &format!("capacity: {}", crew.display()),
        )
        .replace("duration: 30", "duration: 2")
        .replace("rate: 50", "rate: 20");
    let path = dir.join("carry.yaml");
    std::fs::write(&path, text).unwrap();
    path
}

fn solve(task: &Path, dir: &Path, strict: bool) -> (i32, String) {
    let mut c: Command = common::evasolve();
    c.arg("solve").arg(task).arg("-o").arg(dir.join("out"));
    if strict {
        c.arg("--strict");
    }
    let o = c.output().unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn the_male_crew_file_on_a_small_female_body_is_named_and_strict_refuses_it() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = generated(dir.path(), "1.55", "52");
    let male = common::root().join("robots/astronaut_two_hand.crew.yaml");
    let t = task(dir.path(), &urdf, &male);
    let (code, err) = solve(&t, dir.path(), false);
    let line = err
        .lines()
        .find(|l| l.contains("made for a body"))
        .unwrap_or_else(|| panic!("no mismatch warning in: {err}"));
    assert!(
        line.starts_with("warning: ") && line.contains("astronaut_two_hand.crew.yaml"),
        "{line}"
    );
    assert!(
        line.contains("1.741 m, 73 kg") && line.contains("1.55 m, 52 kg"),
        "{line}"
    );
    // 73/52 - 1 = 40 %, 1.741/1.55 - 1 = 12 %, both relative to the model's body.
    assert!(
        line.contains("mass by 40 %") && line.contains("height by 12 %"),
        "{line}"
    );
    assert_ne!(code, 2, "without --strict the run goes on: {err}");

    let (code, err) = solve(&t, dir.path(), true);
    assert_eq!(code, 2, "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(err.contains("--strict") && err.contains("made for a body"), "{err}");
}

#[test]
fn a_crew_file_made_for_the_body_is_accepted_without_a_word() {
    let dir = tempfile::tempdir().unwrap();
    // 4 % heavier than the crew file's 73 kg body: inside the 5 % tolerance.
    let urdf = generated(dir.path(), "1.741", "75.9");
    let male = common::root().join("robots/astronaut_two_hand.crew.yaml");
    let (_, err) = solve(&task(dir.path(), &urdf, &male), dir.path(), false);
    assert!(!err.contains("made for a body"), "{err}");
    // Its own generated crew file matches exactly.
    let own = dir.path().join("crew.crew.yaml");
    assert!(own.exists());
    let (_, err) = solve(&task(dir.path(), &urdf, &own), dir.path(), false);
    assert!(!err.contains("made for a body"), "{err}");
}

#[test]
fn a_task_payload_keeps_the_body_record_so_the_bundled_male_file_is_named_for_a_small_female() {
    // The README's strength-scaling example: a sagittal 52 kg, 1.55 m de Leva female with the
    // paper's PLSS, given the bundled (reference male) crew file by a task that sets a payload.
    let dir = tempfile::tempdir().unwrap();
    let body = "layout: sagittal\nanthropometry: de-leva-female\nheight: 155 cm\nmass: 52\n\
        suit: { plss: { mass: 66.46, inertia: { ixx: 5.04525, iyy: 1.53692, izz: 3.813 }, offset: [-0.23, 0.40, 0] } }\n\
        payload: { mass: 1201.4, box: [1.0, 0.8, 0.9] }\n";
    std::fs::write(dir.path().join("f52.body.yaml"), body).unwrap();
    let urdf = dir.path().join("f52.urdf");
    let o = common::evasolve()
        .arg("model")
        .arg(dir.path().join("f52.body.yaml"))
        .arg("-o")
        .arg(&urdf)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(common::root().join("tasks/spartan_payload_envelope.yaml")).unwrap();
    let crew = common::root().join("robots/astronaut_emu.crew.yaml");
    let text: String = text
        .lines()
        .map(|l| {
            if l.starts_with("robot:") {
                format!("robot: {}\n", urdf.display())
            } else if l.starts_with("capacity:") {
                format!("capacity: {}\n", crew.display())
            } else if l.starts_with("rate:") {
                "rate: 20\n".into()
            } else {
                format!("{l}\n")
            }
        })
        .collect();
    assert!(text.contains("\npayload:"), "the task sets a payload");
    let task = dir.path().join("t.yaml");
    std::fs::write(&task, text).unwrap();
    let (_, err) = solve(&task, dir.path(), false);
    assert!(
        err.contains("made for a body of 1.741 m, 73 kg, but the model's body is 1.55 m, 52 kg"),
        "{err}"
    );
}
