//! Generated crew files: every capacity recomputed here from Anderson et al. 2007's published
//! coefficients (typed in from the paper's Table 3), the paper's Table 3 and the body's mass and
//! height; and the verdict's effort margins recomputed from `trajectory.csv`'s effort, angle and
//! rate columns with an independent evaluation of the torque-angle-velocity curve.

use crate::common;

use std::path::Path;

use common::{evasolve, root};

const G: f64 = 9.81;

/// A sagittal de Leva female with the paper's PLSS and the Spartan payload.
const BODY: &str = "layout: sagittal\nanthropometry: de-leva-female\nheight: 162 cm\nmass: 57.5\n\
suit: { plss: { mass: 66.46, inertia: { ixx: 5.04525, iyy: 1.53692, izz: 3.813 }, offset: [-0.23, 0.40, 0] } }\n\
payload: { mass: 1201.4, box: [1.0, 0.8, 0.9] }\nstrength: { model: anderson-2007, sex: female, age: 55-65 }\n";

/// Anderson 2007 Table 3, female 55-65: (joint, direction) -> c1, c2, c3, c4, c5.
fn anderson_female_55(joint: &str, direction: &str) -> [f64; 5] {
    match (joint, direction) {
        ("hip", "extension") => [0.14, 0.83, 1.241, 1.444, 2.919],
        ("hip", "flexion") => [0.091, 0.812, -0.196, 2.145, 4.366],
        ("knee", "extension") => [0.128, 1.286, 1.141, 1.332, 3.469],
        ("knee", "flexion") => [0.06, 0.967, 0.402, 1.693, 4.41],
        ("ankle", "extension") => [0.093, 1.504, 0.381, 0.86, 3.126],
        ("ankle", "flexion") => [0.024, 1.308, -0.254, 0.596, 1.654],
        _ => unreachable!(),
    }
}

fn yaml(path: &Path) -> serde_yaml::Value {
    serde_yaml::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn model(dir: &Path) -> (std::path::PathBuf, std::path::PathBuf) {
    let body = dir.join("f.body.yaml");
    std::fs::write(&body, BODY).unwrap();
    let urdf = dir.join("f.urdf");
    let o = evasolve()
        .arg("model")
        .arg(&body)
        .arg("-o")
        .arg(&urdf)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    (urdf, dir.join("f.crew.yaml"))
}

/// Anderson's curve at joint angle `theta` (the paper's) and rate `w` in the torque's direction,
/// eccentric rates given the isometric torque.
fn curve(peak: f64, c: [f64; 5], theta: f64, w: f64) -> f64 {
    let shape = (c[1] * (theta - c[2])).cos().max(0.0);
    let (c4, c5) = (c[3], c[4]);
    let f = if w <= 0.0 {
        1.0
    } else {
        let num = 2.0 * c4 * c5 + w * (c5 - 3.0 * c4);
        let den = 2.0 * c4 * c5 + w * (2.0 * c5 - 4.0 * c4);
        if den <= 0.0 {
            0.0
        } else {
            (num / den).max(0.0)
        }
    };
    peak * shape * f
}

#[test]
fn a_generated_crew_file_holds_the_published_model_scaled_to_the_body() {
    let tmp = tempfile::tempdir().unwrap();
    let (_, crew) = model(tmp.path());
    let c = yaml(&crew);
    let (m, h) = (57.5, 1.62);
    assert_eq!(c["body"]["sex"], "female");
    assert_eq!(c["body"]["height"].as_f64(), Some(h));
    assert_eq!(c["body"]["mass"].as_f64(), Some(m));
    // The suited derating: the paper's knee (+65.1 / -41.5 N m) over Anderson's male 18-25
    // knee for the de Leva reference male (73.0 kg, 1.741 m).
    let ref_mgh = 73.0 * G * 1.741;
    let (ext, flex) = (65.1 / (0.163 * ref_mgh), 41.5 / (0.087 * ref_mgh));
    let mgh = m * G * h;
    // Sagittal signs: hip flexion negative (the paper's angle is -q), knee flexion and ankle
    // dorsiflexion positive.
    for (joint, lower, upper, sign) in [
        ("hip", "flexion", "extension", -1.0),
        ("knee", "extension", "flexion", 1.0),
        ("ankle", "extension", "flexion", 1.0),
    ] {
        for (side, direction, s) in [("lower", lower, -1.0), ("upper", upper, 1.0)] {
            let got = &c[joint][side];
            let coef = anderson_female_55(joint, direction);
            let derate = if direction == "extension" { ext } else { flex };
            let want = s * coef[0] * mgh * derate;
            let peak = got["peak"].as_f64().unwrap();
            assert!(
                (peak - want).abs() <= 1e-9 * want.abs(),
                "{joint} {side}: {peak} vs {want}"
            );
            for (k, key) in ["c2", "c3", "c4", "c5"].iter().enumerate() {
                assert_eq!(got[*key].as_f64(), Some(coef[k + 1]), "{joint} {side} {key}");
            }
            assert_eq!(got["sign"].as_f64(), Some(sign), "{joint} {side}");
        }
    }
    // The arm: the paper's Table 3 scaled by m h from the reference male.
    let s = m * h / (73.0 * 1.741);
    for (joint, lo, hi) in [
        ("shoulder", -66.4, 71.2),
        ("elbow", -48.1, 45.6),
        ("wrist", -17.2, 13.1),
    ] {
        let b: Vec<f64> = serde_yaml::from_value(c[joint].clone()).unwrap();
        assert!(
            (b[0] - lo * s).abs() < 1e-9 * lo.abs() && (b[1] - hi * s).abs() < 1e-9 * hi,
            "{joint}: {b:?}"
        );
    }
    // Every number is commented with its source.
    let text = std::fs::read_to_string(&crew).unwrap();
    for line in text
        .lines()
        .filter(|l| l.contains("peak:") || l.trim_start().starts_with("shoulder:"))
    {
        assert!(line.contains("# "), "no source on: {line}");
    }
}

#[test]
fn the_verdict_judges_the_curves_at_each_samples_angle_and_rate() {
    let tmp = tempfile::tempdir().unwrap();
    let (urdf, crew) = model(tmp.path());
    let task_text = std::fs::read_to_string(root().join("tasks/spartan_payload_envelope.yaml")).unwrap();
    let task_text: String = task_text
        .lines()
        .map(|l| {
            if l.starts_with("robot:") {
                format!("robot: {}\n", urdf.display())
            } else if l.starts_with("capacity:") {
                format!("capacity: {}\n", crew.display())
            } else if l.starts_with("payload:") {
                "payload: { link: payload, mass: 300, box: [1.0 m, 0.8 m, 0.9 m] }\n".into()
            } else {
                format!("{l}\n")
            }
        })
        .collect();
    let task = tmp.path().join("task.yaml");
    std::fs::write(&task, task_text).unwrap();
    let out = tmp.path().join("run");
    let o = evasolve()
        .args(["solve"])
        .arg(&task)
        .args(["--no-animation", "-o"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(
        summary["unjudged"],
        serde_json::json!([]),
        "every joint of the sagittal body is judged"
    );
    let text = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    let col = |name: &str| {
        let i = header.iter().position(|h| *h == name).unwrap();
        rows.iter().map(|r| r[i]).collect::<Vec<f64>>()
    };
    let c = yaml(&crew);
    let mut worst_overall = f64::INFINITY;
    for joint in ["hip", "knee", "ankle"] {
        let (e, q, qd) = (
            col(&format!("effort.{joint}")),
            col(&format!("q.{joint}")),
            col(&format!("qd.{joint}")),
        );
        let side = |s: &str| {
            let g = &c[joint][s];
            let f = |k: &str| g[k].as_f64().unwrap();
            (f("peak"), [0.0, f("c2"), f("c3"), f("c4"), f("c5")], f("sign"))
        };
        let (lo, hi) = (side("lower"), side("upper"));
        let margins: Vec<f64> = (0..e.len())
            .map(|k| {
                let (peak, coef, sign) = if e[k] >= 0.0 { hi } else { lo };
                let cap = curve(peak, coef, sign * q[k], qd[k] * peak.signum());
                if cap * e[k] >= 0.0 && cap != 0.0 {
                    100.0 * (1.0 - e[k].abs() / cap.abs())
                } else if e[k] == 0.0 {
                    100.0
                } else {
                    -100.0 * (1.0 + e[k].abs())
                }
            })
            .collect();
        let worst = margins.iter().copied().fold(f64::INFINITY, f64::min);
        worst_overall = worst_overall.min(worst);
        let m = summary["joint_margins"]
            .as_array()
            .unwrap()
            .iter()
            .find(|m| m["joint"] == joint)
            .unwrap();
        let got = m["effort"]["margin"].as_f64().unwrap();
        assert!(
            (got - worst).abs() <= 1e-9 * worst.abs().max(1.0),
            "{joint}: {got} vs {worst}"
        );
        // The verdict follows: the joint's effort is a limiting item exactly when it is beyond.
        let limiting = summary["limiting"]
            .as_array()
            .unwrap()
            .iter()
            .any(|l| l["item"] == joint && l["quantity"] == "effort");
        assert_eq!(limiting, worst < 0.0, "{joint}: {worst}");
    }
    let failing = summary["limiting"].as_array().unwrap();
    assert_eq!(
        summary["verdict"] == "feasible",
        failing.is_empty() && worst_overall >= 0.0
    );
}
