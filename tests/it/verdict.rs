//! The feasibility verdict as `solve` prints and writes it: every margin in the table and in
//! summary.json recomputed here from trajectory.csv's columns and the crew file's numbers (read
//! here with serde_yaml, the limits of the paper's Table 2 typed in), the limiting items with
//! their crossings, `--strict`, the suit and the URDF's `<dynamics>` in `suit.*`, and the
//! feasibility plots holding the numbers their bands stand for.

use crate::common;

use std::path::Path;
use std::process::Output;

use common::{evasolve, root};
use evasolve::util::fmt::significant;

const JOINTS: [&str; 6] = ["ankle", "knee", "hip", "shoulder", "elbow", "wrist"];

/// The paper's Table 2 ranges (deg), lower then upper.
const TABLE_2: [(&str, f64, f64); 6] = [
    ("ankle", -40.0, 40.0),
    ("knee", 0.0, 120.0),
    ("hip", -70.0, 0.0),
    ("shoulder", 0.0, 180.0),
    ("elbow", 0.0, 130.0),
    ("wrist", -28.3, 22.8),
];

struct Csv {
    header: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Csv {
    fn read(path: &Path) -> Csv {
        let text = std::fs::read_to_string(path).unwrap();
        let mut lines = text.lines();
        let header = lines.next().unwrap().split(',').map(String::from).collect();
        let rows = lines
            .map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect())
            .collect();
        Csv { header, rows }
    }

    fn col(&self, name: &str) -> Vec<f64> {
        let i = self
            .header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name}"));
        self.rows.iter().map(|r| r[i]).collect()
    }
}

fn solve(task: &Path, out: &Path, extra: &[&str]) -> Output {
    // A bundled task is copied beside `out` with clearance off ([`UNCLEAR`]).
    let text = std::fs::read_to_string(task).unwrap();
    let task = if text.contains("clearance:") || !text.contains("../robots") {
        task.to_path_buf()
    } else {
        let copy = out.with_extension("yaml");
        let text = text.replace("../robots", &root().join("robots").display().to_string());
        std::fs::write(&copy, format!("{}{UNCLEAR}", text.replace("\nclearance: off", "\n#"))).unwrap();
        copy
    };
    evasolve()
        .arg("solve")
        .arg(&task)
        .arg("-o")
        .arg(out)
        .args(extra)
        .output()
        .unwrap()
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// The crew file's `[lower, upper]` per joint.
fn crew() -> Vec<(String, f64, f64)> {
    let text = std::fs::read_to_string(root().join("robots/astronaut_emu.crew.yaml")).unwrap();
    let map: serde_yaml::Mapping = serde_yaml::from_str(&text).unwrap();
    map.iter()
        // `body:` records the body the file was made for, not a joint.
        .filter(|(k, _)| k.as_str() != Some("body"))
        .map(|(k, v)| {
            let b: Vec<f64> = serde_yaml::from_value(v.clone()).unwrap();
            (k.as_str().unwrap().to_string(), b[0], b[1])
        })
        .collect()
}

/// Per sample the effort margin `100 (1 - |e| / |c|)` with `c` the bound of the side used.
fn effort_margins(e: &[f64], bounds: impl Fn(usize) -> (f64, f64)) -> Vec<f64> {
    (0..e.len())
        .map(|k| {
            let (lo, hi) = bounds(k);
            let c = if e[k] >= 0.0 { hi } else { lo };
            100.0 * (1.0 - e[k].abs() / c.abs())
        })
        .collect()
}

/// Where `margin` (linear between samples) is negative: first crossing and total time.
fn outside(margin: &[f64], time: &[f64]) -> (f64, f64) {
    let (mut first, mut total) = (None, 0.0);
    if margin[0] < 0.0 {
        first = Some(time[0]);
    }
    for k in 1..margin.len() {
        let (a, b, dt) = (margin[k - 1], margin[k], time[k] - time[k - 1]);
        if a < 0.0 && b < 0.0 {
            total += dt;
        } else if a >= 0.0 && b < 0.0 {
            let at = time[k - 1] + dt * a / (a - b);
            first.get_or_insert(at);
            total += time[k] - at;
        } else if a < 0.0 && b >= 0.0 {
            total += dt * a / (a - b);
        }
    }
    (first.unwrap(), total)
}

fn argmin(v: &[f64]) -> usize {
    (0..v.len()).min_by(|&a, &b| v[a].total_cmp(&v[b])).unwrap()
}

#[test]
fn the_paper_task_against_the_crew_file_with_margins_recomputed_from_the_trajectory() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("run");
    let o = solve(&root().join("tasks/spartan_circle_crew.yaml"), &out, &[]);
    let stdout = String::from_utf8_lossy(&o.stdout).to_string();
    assert_eq!(o.status.code(), Some(0), "{stdout}");
    let csv = Csv::read(&out.join("trajectory.csv"));
    let summary = json(&out.join("summary.json"));
    let time = csv.col("time");
    let margins = summary["joint_margins"].as_array().unwrap();
    let crew = crew();
    let velocity_limits: Vec<f64> = summary["joints"]
        .as_array()
        .unwrap()
        .iter()
        .map(|j| j["limits"]["velocity"].as_f64().unwrap())
        .collect();
    let mut table_lines = stdout
        .lines()
        .skip_while(|l| !l.starts_with("margins at the worst instant"));
    // The block's title, then its column heads.
    assert!(table_lines.next().is_some() && table_lines.next().unwrap().starts_with("joint "));
    let mut angle = Vec::new();
    for (d, name) in JOINTS.iter().enumerate() {
        let m = &margins[d];
        assert_eq!(m["joint"], *name);
        // No suit: the efforts are the rigid-body torques.
        let e = csv.col(&format!("effort.{name}"));
        assert_eq!(e, csv.col(&format!("tau.{name}")));
        let (_, lo, hi) = crew.iter().find(|c| c.0 == *name).unwrap().clone();
        let pct = effort_margins(&e, |_| (lo, hi));
        let k = argmin(&pct);
        let got = &m["effort"];
        assert!((got["margin"].as_f64().unwrap() - pct[k]).abs() < 1e-9, "{name}: {got}");
        assert_eq!(got["unit"], "%");
        assert_eq!(got["effort"].as_f64().unwrap(), e[k]);
        assert_eq!(got["capacity"].as_f64().unwrap(), if e[k] >= 0.0 { hi } else { lo });
        assert_eq!(got["time"].as_f64().unwrap(), time[k]);
        assert_eq!(got["source"], "capacity");
        // Every effort within the paper's Table 3 references, as the paper found.
        assert!(pct[k] > 40.0, "{name}: {}", pct[k]);
        // The angle margin: the distance to the nearer Table 2 limit at the worst instant.
        let (_, lo_deg, hi_deg) = TABLE_2[d];
        let q = csv.col(&format!("q.{name}"));
        let dist: Vec<f64> = q
            .iter()
            .map(|v| (v - lo_deg.to_radians()).min(hi_deg.to_radians() - v))
            .collect();
        let ka = argmin(&dist);
        let a = &m["angle"];
        // The URDF writes the limits in radians to 10 decimals.
        assert!((a["margin"].as_f64().unwrap() - dist[ka]).abs() < 1e-9, "{name}: {a}");
        assert_eq!(a["unit"], "rad");
        angle.push((dist.clone(), ka));
        // The velocity margin.
        let qd = csv.col(&format!("qd.{name}"));
        let fastest = qd.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let v = m["velocity"]["margin"].as_f64().unwrap();
        assert!((v - (velocity_limits[d] - fastest)).abs() < 1e-12, "{name}");
        // The printed row: effort margin and capacity, angle margin in degrees.
        let row = table_lines.next().unwrap();
        assert!(row.starts_with(&format!("{name} ")), "{row}");
        let cap = if e[k] >= 0.0 { hi } else { lo };
        assert!(row.contains(&format!("{:.1} %", pct[k])), "{row}");
        assert!(row.contains(&format!("{cap:.1} N m")), "{row}");
        assert!(
            row.contains(&format!("{} deg", significant(dist[ka].to_degrees()))),
            "{row}"
        );
        assert_eq!(row.ends_with("LIMIT"), dist[ka] < 0.0, "{row}");
    }
    // Not feasible, for the elbow and the wrist angles only, each with its crossing.
    assert_eq!(summary["feasible"], false);
    let limiting = summary["limiting"].as_array().unwrap();
    let items: Vec<(&str, &str)> = limiting
        .iter()
        .map(|l| (l["item"].as_str().unwrap(), l["quantity"].as_str().unwrap()))
        .collect();
    assert_eq!(items, [("elbow", "angle"), ("wrist", "angle")]);
    let mut headline = String::from("NOT FEASIBLE: ");
    for (i, (name, (lo_deg, hi_deg))) in [("elbow", (0.0f64, 130.0f64)), ("wrist", (-28.3, 22.8))]
        .iter()
        .enumerate()
    {
        let d = JOINTS.iter().position(|j| j == name).unwrap();
        let (dist, ka) = &angle[d];
        let (first, total) = outside(dist, &time);
        let l = &limiting[i];
        assert_eq!(l["kind"], "joint");
        assert_eq!(l["unit"], "rad");
        assert!((l["margin"].as_f64().unwrap() - dist[*ka]).abs() < 1e-9, "{l}");
        // A limit 1e-10 rad off moves a crossing by that over the joint's rate there.
        assert!(
            (l["first_time"].as_f64().unwrap() - first).abs() < 1e-6,
            "{l} vs {first}"
        );
        assert!((l["duration"].as_f64().unwrap() - total).abs() < 2e-6, "{l} vs {total}");
        let q = csv.col(&format!("q.{name}"))[*ka].to_degrees();
        let (side, limit) = if q > *hi_deg {
            ("upper", hi_deg)
        } else {
            ("lower", lo_deg)
        };
        if i > 0 {
            headline.push_str("; ");
        }
        headline.push_str(&format!(
            "{name} angle {} deg is {} deg beyond its {side} limit {} deg from t = {first:.2} s for {total:.2} s",
            significant(q),
            significant(-dist[*ka].to_degrees()),
            significant(*limit)
        ));
    }
    assert_eq!(stdout.lines().next().unwrap(), headline);
    assert_eq!(summary["headline"], headline);
    assert_eq!(summary["verdict"], "not_feasible");
    // Every joint was judged on its effort and its angle.
    assert_eq!(summary["unjudged"], serde_json::json!([]));
    assert_eq!(summary["waived"], serde_json::json!([]));
    // The base reaction's peak force, from the base.* columns.
    let (fx, fy, fz) = (csv.col("base.fx"), csv.col("base.fy"), csv.col("base.fz"));
    let force: Vec<f64> = (0..time.len())
        .map(|k| (fx[k] * fx[k] + fy[k] * fy[k] + fz[k] * fz[k]).sqrt())
        .collect();
    let kf = (0..force.len()).max_by(|&a, &b| force[a].total_cmp(&force[b])).unwrap();
    let base = &summary["base"]["force"];
    assert!(
        (base["peak"].as_f64().unwrap() - force[kf]).abs() < 1e-9 * force[kf],
        "{base}"
    );
    assert_eq!(base["time"].as_f64().unwrap(), time[kf]);
    assert!(base["limit"].is_null() && base["margin"].is_null());
}

/// The paper's task text with the robot path made absolute and `extra` keys added.
fn paper_task(dir: &Path, name: &str, extra: &str) -> std::path::PathBuf {
    let text = std::fs::read_to_string(root().join("tasks/spartan_circle.yaml")).unwrap();
    let mut text = text.replace("../robots", &root().join("robots").display().to_string());
    if extra.contains("capacity:") {
        // The task's own capacity in place of the crew file's.
        text = text
            .lines()
            .filter(|l| !l.starts_with("capacity:"))
            .map(|l| format!("{l}\n"))
            .collect();
    }
    let path = dir.join(format!("{name}.yaml"));
    std::fs::write(&path, format!("{text}{extra}")).unwrap();
    path
}

#[test]
fn a_weak_knee_is_limiting_with_its_crossing_and_strict_exits_1() {
    let tmp = tempfile::tempdir().unwrap();
    let task = paper_task(tmp.path(), "weak", "capacity: { knee: [-10, 65.1] }\n");
    let out = tmp.path().join("run");
    let o = solve(&task, &out, &[]);
    let stdout = String::from_utf8_lossy(&o.stdout).to_string();
    assert_eq!(
        o.status.code(),
        Some(0),
        "without --strict the verdict is reported, not an error"
    );
    let csv = Csv::read(&out.join("trajectory.csv"));
    let time = csv.col("time");
    let e = csv.col("effort.knee");
    let pct = effort_margins(&e, |_| (-10.0, 65.1));
    let w = argmin(&pct);
    let (first, total) = outside(&pct, &time);
    let message = format!(
        "knee effort {:.1} N m is {:.0} % of its capacity -10.0 N m from t = {first:.2} s for {total:.2} s",
        e[w],
        100.0 - pct[w]
    );
    assert!(e[w] < -10.0, "the knee pushes beyond -10 N m: {}", e[w]);
    let head = stdout.lines().next().unwrap();
    assert!(
        head.starts_with("NOT FEASIBLE: ") && head.contains(&message),
        "{head}\n{message}"
    );
    let summary = json(&out.join("summary.json"));
    let knee = summary["limiting"]
        .as_array()
        .unwrap()
        .iter()
        .find(|l| l["item"] == "knee")
        .unwrap()
        .clone();
    assert_eq!(knee["quantity"], "effort");
    assert_eq!(knee["unit"], "%");
    assert!((knee["margin"].as_f64().unwrap() - pct[w]).abs() < 1e-9, "{knee}");
    assert!((knee["first_time"].as_f64().unwrap() - first).abs() < 1e-9, "{knee}");
    assert!((knee["duration"].as_f64().unwrap() - total).abs() < 1e-9, "{knee}");
    // The summary's effort violation: the knee's effort beyond -10 N m by as much as the CSV says.
    let joints = summary["joints"].as_array().unwrap();
    let kj = joints.iter().find(|j| j["name"] == "knee").unwrap();
    let v = kj["violations"]
        .as_array()
        .unwrap()
        .iter()
        .find(|v| v["limit"] == "effort")
        .unwrap();
    assert_eq!(v["limit_value"].as_f64().unwrap(), -10.0);
    assert_eq!(v["worst"].as_f64().unwrap(), e[w]);
    let deepest = e.iter().fold(f64::INFINITY, |a, &x| a.min((65.1 - x).min(x + 10.0)));
    assert!((kj["margins"]["effort"].as_f64().unwrap() - deepest).abs() < 1e-12);
    // --strict: exit 1 with the headline as the one error line.
    let o = solve(&task, &tmp.path().join("strict"), &["--strict"]);
    assert_eq!(o.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&o.stderr).to_string();
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(
        stderr.starts_with("error: NOT FEASIBLE: ") && stderr.contains(&message),
        "{stderr}"
    );
}

/// A two-link planar arm whose shoulder has URDF damping and friction.
const ARM: &str = r#"<?xml version="1.0"?>
<robot name="arm">
  <link name="base"/>
  <link name="upper">
    <inertial><origin xyz="0.15 0 0"/><mass value="2"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial>
  </link>
  <link name="fore">
    <inertial><origin xyz="0.12 0 0"/><mass value="1.5"/><inertia ixx="0.005" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <link name="tip"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="upper"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="50" velocity="5"/>
    <dynamics damping="0.7" friction="0.3"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="upper"/><child link="fore"/><origin xyz="0.3 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="30" velocity="5"/>
  </joint>
  <joint name="tip_joint" type="fixed">
    <parent link="fore"/><child link="tip"/><origin xyz="0.25 0 0"/>
  </joint>
</robot>
"#;

#[test]
fn suit_and_urdf_dynamics_add_to_the_effort() {
    let tmp = tempfile::tempdir().unwrap();
    std::fs::write(tmp.path().join("arm.urdf"), ARM).unwrap();
    let task = tmp.path().join("push.yaml");
    std::fs::write(
        &task,
        "robot: arm.urdf\nend_effector: tip\nduration: 2\nrate: 200\ngravity: [0, -9.81, 0]\n\
         initial: { shoulder: 20 deg, elbow: 70 deg }\npath: { kind: line, by: [0.08, -0.05, 0] }\n\
         task_space: [x, y]\nsuit:\n  shoulder: { damping: 0.1 }\n  elbow: { angle: [0 deg, 90 deg], torque: [0.5, 2.5], damping: 0.2 }\n",
    )
    .unwrap();
    let out = tmp.path().join("run");
    let o = solve(&task, &out, &[]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = Csv::read(&out.join("trajectory.csv"));
    let (q, qd, tau, suit, effort) = (
        [csv.col("q.shoulder"), csv.col("q.elbow")],
        [csv.col("qd.shoulder"), csv.col("qd.elbow")],
        [csv.col("tau.shoulder"), csv.col("tau.elbow")],
        [csv.col("suit.shoulder"), csv.col("suit.elbow")],
        [csv.col("effort.shoulder"), csv.col("effort.elbow")],
    );
    let mut moving_fast = 0;
    for k in 0..q[0].len() {
        // Shoulder: the suit's 0.1 and the URDF's 0.7 N m s/rad, the URDF's 0.3 N m friction
        // regularised as 0.3 tanh(qd / 0.01).
        let v = qd[0][k];
        let want = 0.1 * v + 0.7 * v + 0.3 * (v / 0.01).tanh();
        assert!(
            (suit[0][k] - want).abs() < 1e-12,
            "shoulder at {k}: {} vs {want}",
            suit[0][k]
        );
        if v.abs() > 0.04 {
            // Beyond four regularisation speeds the friction is Coulomb's to 2e-4 N m.
            let coulomb = 0.8 * v + 0.3 * v.signum();
            assert!((suit[0][k] - coulomb).abs() < 2e-4);
            moving_fast += 1;
        }
        // Elbow: the table 0.5 -> 2.5 N m over 0 -> 90 deg, held beyond, and 0.2 N m s/rad.
        let s = (q[1][k] / std::f64::consts::FRAC_PI_2).clamp(0.0, 1.0);
        let want = 0.5 + 2.0 * s + 0.2 * qd[1][k];
        assert!((suit[1][k] - want).abs() < 1e-12, "elbow at {k}");
        for j in 0..2 {
            assert!((effort[j][k] - (tau[j][k] + suit[j][k])).abs() < 1e-12);
        }
    }
    assert!(
        moving_fast > 100,
        "the shoulder moves faster than 0.04 rad/s for a while"
    );
    // The summary's effort extremes are those of the effort column.
    let summary = json(&out.join("summary.json"));
    let shoulder = &summary["joints"][0];
    let lowest = effort[0].iter().copied().fold(f64::INFINITY, f64::min);
    assert_eq!(shoulder["effort"]["min"].as_f64().unwrap(), lowest);
}

#[test]
fn negative_urdf_damping_is_refused_with_the_joint() {
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("arm.urdf");
    std::fs::write(&path, ARM.replace("damping=\"0.7\"", "damping=\"-0.7\"")).unwrap();
    let o = evasolve().arg("inspect").arg(&path).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&o.stderr).to_string();
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(
        stderr.contains("arm.urdf: joint 'shoulder' (line ") && stderr.contains("<dynamics> damping -0.7 is negative"),
        "{stderr}"
    );
    // A xacro leftover: the <dynamics> is left out with a warning, and --strict refuses it.
    std::fs::write(&path, ARM.replace("damping=\"0.7\"", "damping=\"${d}\"")).unwrap();
    let o = evasolve().arg("inspect").arg(&path).output().unwrap();
    assert_eq!(o.status.code(), Some(0));
    let stderr = String::from_utf8_lossy(&o.stderr).to_string();
    assert!(
        stderr.contains("joint 'shoulder' (line ") && stderr.contains("<dynamics> is left out"),
        "{stderr}"
    );
    let o = evasolve().arg("inspect").arg(&path).arg("--strict").output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    std::fs::write(&path, ARM.replace("friction=\"0.3\"", "friction=\"nan\"")).unwrap();
    let o = evasolve().arg("inspect").arg(&path).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&o.stderr).to_string();
    assert!(
        stderr.contains("joint 'shoulder'") && stderr.contains("<dynamics> friction is NaN, not a finite number"),
        "{stderr}"
    );
}

#[test]
fn the_feasibility_plots_hold_the_bands_values() {
    let tmp = tempfile::tempdir().unwrap();
    // The elbow's capacity changes with its angle; the base has limits, the moment's below its
    // peak.
    let task = paper_task(
        tmp.path(),
        "bands",
        "capacity:\n  elbow: { angle: [120 deg, 135 deg], lower: [-40, -50], upper: [30, 45] }\n  base: { force: 20, moment: 12 }\n",
    );
    let out = tmp.path().join("run");
    let o = solve(&task, &out, &["--no-animation"]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = Csv::read(&out.join("trajectory.csv"));
    let time = csv.col("time");
    let plots = out.join("plots");
    let read = |name: &str| {
        let svg = std::fs::read_to_string(plots.join(name)).unwrap();
        assert!(svg.starts_with("<svg") && !svg.contains("NaN"), "{name}");
        svg
    };
    // The elbow's band: its capacity at its angle at every sample.
    let interp = |q: f64, a: f64, b: f64| {
        let s = ((q.to_degrees() - 120.0) / 15.0).clamp(0.0, 1.0);
        a + s * (b - a)
    };
    let q = csv.col("q.elbow");
    let e = csv.col("effort.elbow");
    let lower: Vec<f64> = q.iter().map(|&v| interp(v, -40.0, -50.0)).collect();
    let upper: Vec<f64> = q.iter().map(|&v| interp(v, 30.0, 45.0)).collect();
    let span = |v: &[f64]| {
        let (a, b) = v
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
        format!("{} .. {}", significant(a), significant(b))
    };
    let pct = effort_margins(&e, |k| (lower[k], upper[k]));
    let efforts = read("efforts.svg");
    let caption = format!(
        "elbow: capacity {} / {} N m, margin {} %",
        span(&lower),
        span(&upper),
        significant(pct[argmin(&pct)])
    );
    assert!(efforts.contains(&caption), "no '{caption}' in efforts.svg");
    assert!(efforts.contains("knee: capacity -65.10 / 65.10 N m, margin "));
    assert!(efforts.contains("ankle: no strength data, not judged"));
    assert!(efforts.contains("Joint efforts against capacity — bands"));
    // One band per joint with a capacity: the knee, shoulder, elbow and wrist.
    assert_eq!(efforts.matches("<polygon").count(), 4, "bands in efforts.svg");
    // The angles: every joint of the astronaut has limits, the elbow's margin is negative.
    let angles = read("angle_limits.svg");
    let dist = q
        .iter()
        .map(|v| (v.to_degrees()).min(130.0 - v.to_degrees()))
        .fold(f64::INFINITY, f64::min);
    let caption = format!("elbow: limits 0.00 / 130.00 deg, margin {} deg", significant(dist));
    assert!(angles.contains(&caption), "no '{caption}' in angle_limits.svg");
    assert_eq!(angles.matches("<polygon").count(), 6);
    // The base reaction, with the moment beyond its 12 N m limit.
    let (mx, my, mz) = (csv.col("base.mx"), csv.col("base.my"), csv.col("base.mz"));
    let moment: Vec<f64> = (0..time.len())
        .map(|k| (mx[k] * mx[k] + my[k] * my[k] + mz[k] * mz[k]).sqrt())
        .collect();
    let k = (0..moment.len())
        .max_by(|&a, &b| moment[a].total_cmp(&moment[b]))
        .unwrap();
    let base = read("base_reaction.svg");
    let caption = format!(
        "peak {} N m at t = {} s, limit 12.00",
        significant(moment[k]),
        significant(time[k])
    );
    assert!(base.contains(&caption), "no '{caption}' in base_reaction.svg");
    for label in ["fx", "fy", "fz", "|f|", "mx", "my", "mz", "|m|", "force (N)"] {
        assert!(
            base.contains(&format!(">\n{label}\n<")) || base.contains(label),
            "{label}"
        );
    }
    // The verdict lists the base moment, its margin from the base.m* columns.
    let summary = json(&out.join("summary.json"));
    let item = summary["limiting"]
        .as_array()
        .unwrap()
        .iter()
        .find(|l| l["quantity"] == "base moment")
        .unwrap()
        .clone();
    assert_eq!(item["item"], "base");
    assert_eq!(item["kind"], "interface");
    let margin = 100.0 * (1.0 - moment[k] / 12.0);
    assert!((item["margin"].as_f64().unwrap() - margin).abs() < 1e-9, "{item}");
    let margins: Vec<f64> = moment.iter().map(|m| 100.0 * (1.0 - m / 12.0)).collect();
    let (first, total) = outside(&margins, &time);
    assert!((item["first_time"].as_f64().unwrap() - first).abs() < 1e-9, "{item}");
    assert!((item["duration"].as_f64().unwrap() - total).abs() < 1e-9, "{item}");
    assert!(
        !summary["limiting"]
            .as_array()
            .unwrap()
            .iter()
            .any(|l| l["quantity"] == "base force"),
        "the force stays below 20 N"
    );
}

/// The paper's circle with joint ranges held (`limits: keep`), which is feasible against the
/// crew file, with the capacity mapping `capacity` in place of the crew file.
fn kept_circle(dir: &Path, name: &str, capacity: &str) -> std::path::PathBuf {
    let text = std::fs::read_to_string(root().join("tasks/spartan_circle_keep.yaml")).unwrap();
    let text = text.replace("../robots", &root().join("robots").display().to_string());
    let text: String = text
        .lines()
        .filter(|l| !l.starts_with("capacity:"))
        .map(|l| format!("{l}\n"))
        .collect();
    let path = dir.join(format!("{name}.yaml"));
    std::fs::write(
        &path,
        format!("{}{capacity}{UNCLEAR}", text.replace("\nclearance: off", "\n#")),
    )
    .unwrap();
    path
}

/// The Spartan box is centred on the hand, so it passes through the body
/// (tests/it/clearance.rs); the tests here judge strength and ranges, with clearance off.
const UNCLEAR: &str = "# these tests judge strength and ranges: the Spartan box centred on the hand passes through the body (tests/it/clearance.rs)\nclearance: off\n";

/// The crew file's strengths but the hip's, whose URDF effort is 0: no strength data there.
const NO_HIP: &str = "capacity:\n  wrist: [-17.2, 13.1]\n  elbow: [-48.1, 45.6]\n  shoulder: [-66.4, 71.2]\n  knee: [-41.5, 65.1]\n  ankle: [-118.4, 41.1]\n";

#[test]
fn a_joint_without_strength_data_is_undetermined_never_feasible() {
    let tmp = tempfile::tempdir().unwrap();
    // With the whole crew file: every joint judged, nothing fails.
    let whole = tmp.path().join("whole");
    let o = solve(
        &root().join("tasks/spartan_circle_keep.yaml"),
        &whole,
        &["--no-animation"],
    );
    assert_eq!(
        String::from_utf8_lossy(&o.stdout).lines().next(),
        Some("FEASIBLE (waived: clearance (clearance: off in the task))")
    );
    assert_eq!(json(&whole.join("summary.json"))["verdict"], "feasible");
    // Without the hip's strength the same motion is undetermined: on the first line, in the
    // summary with the joint and the reason, on the animation page; --strict exits 1.
    let task = kept_circle(tmp.path(), "nohip", NO_HIP);
    let out = tmp.path().join("nohip");
    let o = solve(&task, &out, &[]);
    assert_eq!(o.status.code(), Some(0));
    let stdout = String::from_utf8_lossy(&o.stdout).to_string();
    let head = "UNDETERMINED: 1 joint has no strength data (hip)";
    assert_eq!(stdout.lines().next(), Some(head), "{stdout}");
    let hip_row = stdout
        .lines()
        .skip_while(|l| !l.starts_with("margins at the worst instant"))
        .find(|l| l.starts_with("hip "))
        .unwrap();
    assert!(hip_row.contains("NOT JUDGED"), "{hip_row}");
    let summary = json(&out.join("summary.json"));
    assert_eq!(summary["verdict"], "undetermined");
    assert_eq!(summary["feasible"], false);
    assert_eq!(summary["headline"], head);
    let unjudged = summary["unjudged"].as_array().unwrap();
    assert_eq!(unjudged.len(), 1, "{unjudged:?}");
    assert_eq!(unjudged[0]["joint"], "hip");
    assert_eq!(unjudged[0]["item"], "effort");
    assert!(unjudged[0]["reason"].as_str().unwrap().contains("no strength data"));
    let page = std::fs::read_to_string(out.join("animation.html")).unwrap();
    assert!(page.contains(
        r#""verdict":{"status":"undetermined","headline":"UNDETERMINED: 1 joint has no strength data (hip)"}"#
    ));
    let o = solve(&task, &tmp.path().join("strict"), &["--strict", "--no-animation"]);
    assert_eq!(o.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&o.stderr).to_string();
    assert_eq!(stderr.trim_end(), format!("error: {head} (--strict)"));
}

#[test]
fn a_waived_joint_is_listed_and_lets_the_verdict_be_feasible() {
    let tmp = tempfile::tempdir().unwrap();
    // In the capacity: `hip: none` with its comment as the reason.
    let capacity = format!("{NO_HIP}  hip: none   # not loaded in this test\n");
    let task = kept_circle(tmp.path(), "waived", &capacity);
    let out = tmp.path().join("waived");
    let o = solve(&task, &out, &["--strict", "--no-animation"]);
    let stdout = String::from_utf8_lossy(&o.stdout).to_string();
    assert_eq!(o.status.code(), Some(0), "{stdout}");
    assert_eq!(
        stdout.lines().next(),
        Some("FEASIBLE (waived: hip effort (not loaded in this test), clearance (clearance: off in the task))")
    );
    let summary = json(&out.join("summary.json"));
    assert_eq!(summary["verdict"], "feasible");
    assert_eq!(
        summary["waived"],
        serde_json::json!([{"joint": "hip", "item": "effort", "reason": "not loaded in this test"}])
    );
    // The task's `waive:` does the same over a crew file.
    let task = kept_circle(
        tmp.path(),
        "task_waive",
        &format!("{NO_HIP}waive:\n  hip: the hip is braced\n"),
    );
    let o = solve(&task, &tmp.path().join("task_waive"), &["--no-animation"]);
    assert_eq!(
        String::from_utf8_lossy(&o.stdout).lines().next(),
        Some("FEASIBLE (waived: hip effort (the hip is braced), clearance (clearance: off in the task))")
    );
    // A waiver of a joint the robot does not have: exit 2 naming the file, line and key.
    let task = kept_circle(tmp.path(), "bad_waive", &format!("{NO_HIP}waive:\n  hipp: braced\n"));
    let o = solve(&task, &tmp.path().join("bad"), &["--no-animation"]);
    assert_eq!(o.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&o.stderr).to_string();
    let line = std::fs::read_to_string(&task)
        .unwrap()
        .lines()
        .position(|l| l.starts_with("  hipp:"))
        .unwrap()
        + 1;
    assert!(
        stderr.contains("bad_waive.yaml")
            && stderr.contains(&format!("line {line}, key 'hipp'"))
            && stderr.contains("did you mean 'hip'"),
        "{stderr}"
    );
}

#[test]
fn sweeps_and_find_carry_the_undetermined_verdict() {
    let tmp = tempfile::tempdir().unwrap();
    let task = kept_circle(tmp.path(), "nohip", NO_HIP);
    let out = tmp.path().join("sweep");
    let o = evasolve()
        .args(["sweep"])
        .arg(&task)
        .args(["--vary", "path.period=18..20:2", "--jobs", "1", "-o"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    for line in lines {
        let f: Vec<&str> = line.split(',').collect();
        assert_eq!(f[col("verdict")], "undetermined", "{line}");
        assert_eq!(f[col("feasible")], "false", "{line}");
        assert_eq!(f[col("unjudged")], "hip effort", "{line}");
    }
    let stdout = String::from_utf8_lossy(&o.stdout).to_string();
    assert!(stdout.contains("0 feasible, 0 not, 2 undetermined"), "{stdout}");
    // A bisection cannot stand on undetermined ends: refused, naming the joint.
    let o = evasolve()
        .args(["sweep"])
        .arg(&task)
        .args(["--find", "path.period=10..20", "-o"])
        .arg(tmp.path().join("find"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&o.stderr).to_string();
    assert!(
        stderr.contains("UNDETERMINED") && stderr.contains("hip effort"),
        "{stderr}"
    );
}
