//! Clearance between the payload and the body: the signed distance of two convex shapes against
//! a brute-force search (the support functions of the shapes' sampled vertices and caps over a
//! dense set of directions, and the closest pair of points sampled on their surfaces), closed
//! forms, the bundled astronaut with a box driven into its trunk, the bundled tasks' verdicts,
//! and bad `clearance` keys.

use crate::common;

use common::{evasolve, root, Rng};
use evasolve::spatial::shapes::{signed_distance, Convex};
use evasolve::spatial::{axis_angle, Pose};
use nalgebra::Vector3;

fn random_pose(r: &mut Rng, spread: f64) -> Pose {
    let axis = Vector3::new(r.uniform(-1.0, 1.0), r.uniform(-1.0, 1.0), r.uniform(-1.0, 1.0)).normalize();
    Pose {
        rot: axis_angle(&axis, r.uniform(-3.1, 3.1)),
        pos: Vector3::new(
            r.uniform(-spread, spread),
            r.uniform(-spread, spread),
            r.uniform(-spread, spread),
        ),
    }
}

fn random_shape(r: &mut Rng, kind: usize) -> Convex {
    match kind {
        0 => Convex::cuboid([r.uniform(0.05, 1.0), r.uniform(0.05, 1.0), r.uniform(0.05, 1.0)]),
        1 => Convex::Capsule {
            radius: r.uniform(0.02, 0.3),
            half_length: r.uniform(0.05, 0.6),
        },
        _ => Convex::sphere(r.uniform(0.02, 0.4)),
    }
}

/// The core's extreme points (a box's corners, a segment's ends) in world coordinates, and the
/// radius around them: the support function is `max(n . p) + radius |n|` over them.
fn vertices(s: &Convex, p: &Pose) -> (Vec<Vector3<f64>>, f64) {
    match *s {
        Convex::Box { half } => {
            let mut v = Vec::new();
            for k in 0..8 {
                let c = Vector3::new(
                    if k & 1 == 0 { -half[0] } else { half[0] },
                    if k & 2 == 0 { -half[1] } else { half[1] },
                    if k & 4 == 0 { -half[2] } else { half[2] },
                );
                v.push(p.point(&c));
            }
            (v, 0.0)
        }
        Convex::Capsule { radius, half_length } => (
            vec![
                p.point(&Vector3::new(0.0, 0.0, half_length)),
                p.point(&Vector3::new(0.0, 0.0, -half_length)),
            ],
            radius,
        ),
    }
}

/// `h_A(n) + h_B(-n)` from the sampled vertices.
fn overlap(a: &(Vec<Vector3<f64>>, f64), b: &(Vec<Vector3<f64>>, f64), n: &Vector3<f64>) -> f64 {
    let ha = a.0.iter().map(|v| n.dot(v)).fold(f64::NEG_INFINITY, f64::max) + a.1;
    let hb = b.0.iter().map(|v| -n.dot(v)).fold(f64::NEG_INFINITY, f64::max) + b.1;
    ha + hb
}

/// The core of a shape as generators `(direction, half extent)` about a centre: a box's three
/// axes, a segment's one, none for a point; and its radius.
fn core(s: &Convex, p: &Pose) -> (Vec<(Vector3<f64>, f64)>, f64) {
    match *s {
        Convex::Box { half } => ((0..3).map(|k| (p.rot.column(k).into(), half[k])).collect(), 0.0),
        Convex::Capsule { radius, half_length } => (vec![(p.rot.column(2).into(), half_length)], radius),
    }
}

/// The distance of the two cores by brute force: `|pa - pb + sum u_k g_k|` minimised over the
/// local coordinates `|u_k| <= h_k` of both (a bounded least-squares problem), by cyclic
/// coordinate descent, each step the exact minimiser along one coordinate.
fn brute_core_distance(a: &Convex, pa: &Pose, b: &Convex, pb: &Pose) -> f64 {
    let (ga, _) = core(a, pa);
    let (gb, _) = core(b, pb);
    let gens: Vec<(Vector3<f64>, f64)> = ga.into_iter().chain(gb.into_iter().map(|(g, h)| (-g, h))).collect();
    let mut u = vec![0.0; gens.len()];
    let residual =
        |u: &[f64]| -> Vector3<f64> { gens.iter().zip(u).fold(pa.pos - pb.pos, |v, ((g, _), x)| v + g * *x) };
    for _ in 0..20000 {
        for k in 0..gens.len() {
            let v = residual(&u);
            let (g, h) = gens[k];
            u[k] = (u[k] - v.dot(&g) / g.norm_squared()).clamp(-h, h);
        }
    }
    residual(&u).norm()
}

/// The signed distance by brute force: `-min over unit n of h_A(n) + h_B(-n)` (the separating
/// axis of largest gap when apart, the shortest way out when overlapping), over 4000 directions
/// of a Fibonacci sphere, the best 12 refined by a shrinking random search.
fn brute_signed_distance(a: &Convex, pa: &Pose, b: &Convex, pb: &Pose, r: &mut Rng) -> f64 {
    let (va, vb) = (vertices(a, pa), vertices(b, pb));
    let n = 4000;
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    let mut dirs: Vec<(f64, Vector3<f64>)> = (0..n)
        .map(|i| {
            let z = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
            let rho = (1.0 - z * z).sqrt();
            let t = golden * i as f64;
            let d = Vector3::new(rho * t.cos(), rho * t.sin(), z);
            (overlap(&va, &vb, &d), d)
        })
        .collect();
    dirs.sort_by(|x, y| x.0.total_cmp(&y.0));
    let mut best = f64::INFINITY;
    for &(mut f, mut d) in dirs.iter().take(12) {
        let mut step = 0.1;
        while step > 1e-9 {
            let mut improved = false;
            for _ in 0..40 {
                let e = Vector3::new(r.uniform(-1.0, 1.0), r.uniform(-1.0, 1.0), r.uniform(-1.0, 1.0));
                let trial = (d + e * step).normalize();
                let g = overlap(&va, &vb, &trial);
                if g < f {
                    (f, d, improved) = (g, trial, true);
                }
            }
            if !improved {
                step *= 0.5;
            }
        }
        best = best.min(f);
    }
    -best
}

/// Points on the surface of the shape, about `k` per unit of its smallest... spacing `h`.
fn surface_points(s: &Convex, p: &Pose, k: usize) -> Vec<Vector3<f64>> {
    let mut out = Vec::new();
    let grid = |i: usize| -1.0 + 2.0 * i as f64 / (k - 1) as f64;
    match *s {
        Convex::Box { half } => {
            for axis in 0..3 {
                for sign in [-1.0, 1.0] {
                    for i in 0..k {
                        for j in 0..k {
                            let mut c = [0.0; 3];
                            c[axis] = sign * half[axis];
                            c[(axis + 1) % 3] = grid(i) * half[(axis + 1) % 3];
                            c[(axis + 2) % 3] = grid(j) * half[(axis + 2) % 3];
                            out.push(p.point(&Vector3::new(c[0], c[1], c[2])));
                        }
                    }
                }
            }
        }
        Convex::Capsule { radius, half_length } => {
            // The cylinder, then the two caps (a sphere's halves).
            for i in 0..k {
                for j in 0..2 * k {
                    let t = std::f64::consts::PI * j as f64 / k as f64;
                    let z = grid(i) * half_length;
                    out.push(p.point(&Vector3::new(radius * t.cos(), radius * t.sin(), z)));
                }
            }
            for i in 0..k {
                let phi = std::f64::consts::FRAC_PI_2 * i as f64 / (k - 1) as f64;
                for j in 0..2 * k {
                    let t = std::f64::consts::PI * j as f64 / k as f64;
                    let (x, y, z) = (
                        radius * phi.cos() * t.cos(),
                        radius * phi.cos() * t.sin(),
                        radius * phi.sin(),
                    );
                    out.push(p.point(&Vector3::new(x, y, half_length + z)));
                    out.push(p.point(&Vector3::new(x, y, -half_length - z)));
                }
            }
        }
    }
    out
}

#[test]
fn the_signed_distance_matches_a_brute_force_search_for_every_pair_of_shapes() {
    let mut r = Rng::new(25);
    let (mut apart, mut inside) = (0, 0);
    for case in 0..360 {
        let (ka, kb) = (case % 3, (case / 3) % 3);
        let a = random_shape(&mut r, ka);
        let b = random_shape(&mut r, kb);
        let pa = random_pose(&mut r, 0.2);
        let pb = random_pose(&mut r, 0.5);
        let sd = signed_distance(&a, &pa, &b, &pb);
        // The cores' distance by bounded least squares, less the radii; for overlapping cores,
        // the depth by the search over directions (never below the true signed distance: each
        // direction's overlap bounds the depth from above).
        let core_gap = brute_core_distance(&a, &pa, &b, &pb);
        let radii = core(&a, &pa).1 + core(&b, &pb).1;
        let search = brute_signed_distance(&a, &pa, &b, &pb, &mut r);
        assert!(search <= sd + 1e-9, "case {case}: search {search} above {sd}");
        let (bf, tol) = if core_gap > 1e-6 {
            (core_gap - radii, 1e-9)
        } else {
            (search, 1e-5)
        };
        assert!(
            (sd - bf).abs() < tol,
            "case {case}: {a:?} at {pa:?} and {b:?} at {pb:?}: {sd} vs brute force {bf}"
        );
        // Symmetric.
        let ba = signed_distance(&b, &pb, &a, &pa);
        assert!((sd - ba).abs() < 1e-9, "case {case}: {sd} vs swapped {ba}");
        if sd > 0.0 {
            apart += 1;
        } else {
            inside += 1;
        }
    }
    // Both kinds are well represented, penetrations with their depth checked.
    assert!(apart > 80 && inside > 80, "{apart} apart, {inside} overlapping");
}

#[test]
fn the_distance_of_separated_shapes_is_that_of_their_closest_sampled_points() {
    let mut r = Rng::new(7);
    let mut checked = 0;
    for case in 0..150 {
        let (a, b) = (random_shape(&mut r, case % 3), random_shape(&mut r, (case / 3) % 3));
        let (pa, pb) = (random_pose(&mut r, 0.2), random_pose(&mut r, 1.2));
        let sd = signed_distance(&a, &pa, &b, &pb);
        if sd <= 0.0 {
            continue;
        }
        let (sa, sb) = (surface_points(&a, &pa, 14), surface_points(&b, &pb, 14));
        let closest = sa
            .iter()
            .flat_map(|x| sb.iter().map(move |y| (x - y).norm()))
            .fold(f64::INFINITY, f64::min);
        // No sampled pair is closer than the distance, and the samples (spacing below 0.1 m on
        // these sizes) come within a few centimetres of it.
        assert!(closest >= sd - 1e-9, "case {case}: sampled {closest} < {sd}");
        assert!(closest - sd < 0.08, "case {case}: sampled {closest} vs {sd}");
        checked += 1;
    }
    assert!(checked > 40, "{checked} separated cases");
}

#[test]
fn closed_forms() {
    let at = |x: f64, y: f64, z: f64| Pose {
        pos: Vector3::new(x, y, z),
        ..Pose::IDENTITY
    };
    // Two spheres: centres apart less the radii.
    let d = signed_distance(
        &Convex::sphere(0.3),
        &at(0.0, 0.0, 0.0),
        &Convex::sphere(0.2),
        &at(0.3, 0.4, 0.0),
    );
    assert!((d - 0.0).abs() < 1e-12, "{d}");
    // Crossed capsules along z and x, 0.9 apart along y: 0.9 - 0.1 - 0.2.
    let along_x = Pose {
        rot: axis_angle(&Vector3::y(), std::f64::consts::FRAC_PI_2),
        pos: Vector3::new(0.0, 0.9, 0.0),
    };
    let cap = |r| Convex::Capsule {
        radius: r,
        half_length: 1.0,
    };
    let d = signed_distance(&cap(0.1), &at(0.0, 0.0, 0.0), &cap(0.2), &along_x);
    assert!((d - 0.6).abs() < 1e-12, "{d}");
    // The same crossing at 0.1 apart: the segments are 0.1 apart, the capsules overlap by 0.2.
    let close = Pose {
        pos: Vector3::new(0.0, 0.1, 0.0),
        ..along_x
    };
    let d = signed_distance(&cap(0.1), &at(0.0, 0.0, 0.0), &cap(0.2), &close);
    assert!((d + 0.2).abs() < 1e-12, "{d}");
    // Axis-aligned boxes overlapping by 0.2 along x (1.3 along y): depth 0.2.
    let d = signed_distance(
        &Convex::cuboid([2.0, 2.0, 2.0]),
        &at(0.0, 0.0, 0.0),
        &Convex::cuboid([1.0, 1.0, 1.0]),
        &at(1.3, 0.2, 0.0),
    );
    assert!((d + 0.2).abs() < 1e-12, "{d}");
    // A sphere off a box's corner: sqrt(3) - r.
    let d = signed_distance(
        &Convex::cuboid([2.0, 2.0, 2.0]),
        &at(0.0, 0.0, 0.0),
        &Convex::sphere(0.5),
        &at(2.0, 2.0, 2.0),
    );
    assert!((d - (3f64.sqrt() - 0.5)).abs() < 1e-12, "{d}");
    // A sphere whose centre is inside a box, 0.1 under its top face: out through that face.
    let d = signed_distance(
        &Convex::cuboid([2.0, 2.0, 2.0]),
        &at(0.0, 0.0, 0.0),
        &Convex::sphere(0.5),
        &at(0.2, 0.3, 0.9),
    );
    assert!((d + 0.6).abs() < 1e-12, "{d}");
}

#[test]
fn the_distance_routine_allocates_nothing() {
    let mut r = Rng::new(3);
    let pairs: Vec<(Convex, Pose, Convex, Pose)> = (0..50)
        .map(|k| {
            (
                random_shape(&mut r, k % 3),
                random_pose(&mut r, 0.3),
                random_shape(&mut r, (k / 3) % 3),
                random_pose(&mut r, 0.6),
            )
        })
        .collect();
    let mut sum = 0.0;
    let n = common::alloc::allocations_in(|| {
        for (a, pa, b, pb) in &pairs {
            sum += signed_distance(a, pa, b, pb);
        }
    });
    assert_eq!(n, 0, "allocations");
    assert!(sum.is_finite());
}

/// The bundled astronaut with a 0.12 m box in its hand, the hand driven back into the trunk
/// while the legs are made stiff (weights), so the arm does the moving.
fn into_the_trunk() -> String {
    let robots = root().join("robots");
    format!(
        "robot: {0}/astronaut_emu.urdf\ncapacity: {0}/astronaut_emu.crew.yaml\nend_effector: hand_com\n\
         gravity: [0, 0, 0]\nduration: 10\nrate: 50\n\
         initial: {{ ankle: 21 deg, knee: 47 deg, hip: -52 deg, shoulder: 44 deg, elbow: 130 deg, wrist: -28 deg }}\n\
         path: {{ kind: line, by: [-0.45, -0.25, 0] }}\ntask_space: [x, y]\n\
         redundancy: {{ method: weighted, weights: {{ ankle: 1000, knee: 1000, hip: 1000 }} }}\n\
         payload: {{ link: payload, mass: 20, box: [0.12, 0.12, 0.12] }}\n",
        robots.display()
    )
}

#[test]
fn a_box_driven_into_the_trunk_is_not_feasible() {
    let dir = tempfile::tempdir().unwrap();
    let task = dir.path().join("through.yaml");
    std::fs::write(&task, into_the_trunk()).unwrap();
    let out = dir.path().join("out");
    let run = evasolve().arg("solve").arg(&task).arg("-o").arg(&out).output().unwrap();
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(run.status.success(), "{stdout}{}", String::from_utf8_lossy(&run.stderr));
    let first = stdout.lines().next().unwrap();
    assert!(first.starts_with("NOT FEASIBLE"), "{first}");
    assert!(first.contains("payload penetrates 'trunk' by "), "{first}");
    let strict = evasolve()
        .arg("solve")
        .arg(&task)
        .arg("-o")
        .arg(&out)
        .arg("--strict")
        .output()
        .unwrap();
    assert_eq!(strict.status.code(), Some(1), "--strict on a NOT FEASIBLE run");
    // summary.json: the smallest clearance is the trunk's penetration, and the limiting item.
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let c = &summary["clearance"];
    assert_eq!(c["judged"], true);
    assert_eq!(c["segment"], "trunk");
    let depth = -c["min_m"].as_f64().unwrap();
    let item = summary["limiting"]
        .as_array()
        .unwrap()
        .iter()
        .find(|l| l["quantity"] == "clearance" && l["item"] == "trunk")
        .expect("a clearance item for the trunk");
    assert!(item["first_time"].as_f64().unwrap() > 1.0, "{item}");
    // The depth again from the last sample's posture, by brute force on the two shapes: the
    // trunk's collision cylinder (a capsule) that `evasolve model` wrote, the payload's box at
    // the hand's centre of mass.
    let parsed = evasolve::task::parse(&into_the_trunk(), "through.yaml", dir.path(), "through").unwrap();
    let traj = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
    let last: Vec<f64> = traj
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    let model = &parsed.model;
    let q = &last[1..1 + model.nv()];
    let mut data = evasolve::algorithm::kinematics::Data::new(model);
    evasolve::algorithm::kinematics::positions(model, &mut data, q);
    let trunk = model.frame("trunk").unwrap();
    let shape = model
        .shapes
        .items
        .iter()
        .find(|s| s.link == "trunk")
        .expect("the trunk's collision shape");
    assert_eq!(shape.source, "collision");
    assert!(matches!(shape.shape, Convex::Capsule { .. }), "{:?}", shape.shape);
    let trunk_pose = evasolve::algorithm::kinematics::frame_pose(model, &data, trunk).compose(&shape.local);
    let payload_pose = evasolve::algorithm::kinematics::frame_pose(model, &data, model.frame("payload").unwrap());
    let bf = brute_signed_distance(
        &shape.shape,
        &trunk_pose,
        &Convex::cuboid([0.12; 3]),
        &payload_pose,
        &mut Rng::new(1),
    );
    assert!(bf < -0.01, "the brute force finds a penetration: {bf}");
    // The worst instant is the end (the hand keeps going in), to the summary's digits.
    assert!((depth + bf).abs() < 1e-6, "summary {depth} vs brute force {}", -bf);
}

#[test]
fn excluding_the_trunk_or_switching_clearance_off_is_honoured() {
    let dir = std::env::temp_dir();
    let text = into_the_trunk();
    let solve = |t: &str| {
        let task = evasolve::task::parse(t, "through.yaml", &dir, "through").unwrap();
        let sol = evasolve::solve::solve(&task).unwrap();
        evasolve::assess::feasibility::assess_task(&task, &sol, None).verdict
    };
    let v = solve(&format!("{text}clearance: {{ exclude: [trunk] }}\n"));
    assert!(!v.limiting.iter().any(|l| l.item == "trunk"), "{}", v.headline());
    let c = v.clearance.as_ref().unwrap();
    assert!(c.excluded.contains(&"trunk".to_string()) && c.excluded.contains(&"hand".to_string()));
    let v = solve(&format!("{}clearance: off\n", text.replace("\nclearance: off", "\n#")));
    assert!(!v.limiting.iter().any(|l| l.quantity == "clearance"));
    assert!(v.clearance.as_ref().unwrap().waived);
}

#[test]
fn a_payload_without_body_shapes_leaves_clearance_unjudged() {
    // A chain of massless links with no geometry carrying a payload: nothing to check it against.
    let urdf = "<robot name=\"r\"><link name=\"base\"/>\
        <link name=\"arm\"/>\
        <link name=\"tip\"><inertial><mass value=\"1\"/><inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/></inertial></link>\
        <joint name=\"j1\" type=\"revolute\"><parent link=\"base\"/><child link=\"arm\"/><axis xyz=\"0 0 1\"/><limit lower=\"-3\" upper=\"3\" effort=\"100\" velocity=\"10\"/></joint>\
        <joint name=\"j2\" type=\"revolute\"><parent link=\"arm\"/><child link=\"tip\"/><origin xyz=\"0.5 0 0\"/><axis xyz=\"0 0 1\"/><limit lower=\"-3\" upper=\"3\" effort=\"100\" velocity=\"10\"/></joint>\
        <link name=\"tool\"/>\
        <joint name=\"j3\" type=\"fixed\"><parent link=\"tip\"/><child link=\"tool\"/><origin xyz=\"0.3 0 0\"/></joint>\
        </robot>";
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("r.urdf"), urdf).unwrap();
    let text = "robot: r.urdf\nend_effector: tool\ngravity: [0, 0, 0]\nduration: 1\nrate: 20\n\
        initial: { j1: 0.3, j2: 0.5 }\npath: { kind: line, by: [0.01, 0, 0] }\ntask_space: [x, y]\n\
        payload: { link: tip, mass: 2, box: [0.1, 0.1, 0.1] }\n";
    let task = evasolve::task::parse(text, "t.yaml", dir.path(), "t").unwrap();
    let sol = evasolve::solve::solve(&task).unwrap();
    let v = evasolve::assess::feasibility::assess_task(&task, &sol, None).verdict;
    assert_eq!(
        v.status,
        evasolve::assess::feasibility::Status::Undetermined,
        "{}",
        v.headline()
    );
    assert!(
        v.headline().contains("clearance not judged (no shapes for the body"),
        "{}",
        v.headline()
    );
    // With a collision box on the arm, 0.3 m from the payload's box at the tip: judged, clear.
    let shaped = urdf.replace(
        "<link name=\"arm\"/>",
        "<link name=\"arm\"><collision><origin xyz=\"0.1 0 0\"/><geometry><box size=\"0.1 0.1 0.1\"/></geometry></collision></link>",
    );
    std::fs::write(dir.path().join("r.urdf"), shaped).unwrap();
    let task = evasolve::task::parse(text, "t.yaml", dir.path(), "t").unwrap();
    let sol = evasolve::solve::solve(&task).unwrap();
    let v = evasolve::assess::feasibility::assess_task(&task, &sol, None).verdict;
    assert_eq!(
        v.status,
        evasolve::assess::feasibility::Status::Feasible,
        "{}",
        v.headline()
    );
    let c = v.clearance.unwrap().closest.unwrap();
    assert_eq!(c.segment, "arm");
    // The payload's box stays 0.5 - 0.05 - (0.1 + 0.05) = 0.3 m from the arm's along the arm
    // (j2 turns the tip about the arm's end, which only moves it away or along the face).
    assert!(c.distance > 0.25 && c.distance <= 0.3 + 1e-9, "{}", c.distance);
}

#[test]
fn an_unknown_excluded_link_is_refused_with_its_line() {
    let dir = tempfile::tempdir().unwrap();
    let task = dir.path().join("bad.yaml");
    std::fs::write(
        &task,
        format!("{}clearance:\n  exclude: [trunk, torso]\n", into_the_trunk()),
    )
    .unwrap();
    let run = evasolve().arg("solve").arg(&task).output().unwrap();
    let err = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(2), "{err}");
    let lines = into_the_trunk().lines().count();
    assert!(err.contains("bad.yaml"), "{err}");
    assert!(err.contains(&format!("line {}", lines + 2)), "{err}");
    assert!(err.contains("clearance.exclude: 'torso' is not a link"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}

/// The verdict of each bundled task: those without a payload, or whose payload stays clear of
/// the body, keep the verdict they had; the astronaut tasks hold the Spartan box (1 to 1.3 m a
/// side) centred on the hand, so it passes through the trunk and arms at every instant and
/// they are NOT FEASIBLE with the trunk among the penetrated segments. The two envelope tasks
/// (strength and ranges) waive clearance in the file and say so in their headline.
#[test]
fn the_bundled_tasks_keep_their_verdicts_unless_the_payload_passes_through_the_body() {
    use evasolve::assess::feasibility::Status::*;
    let expect = [
        ("arm7_orientation_held", Feasible, false),
        ("arm7_turn_waypoints", NotFeasible, false),
        ("two_arm_reach", Feasible, false),
        ("two_arm_reach_keep", Feasible, false),
        ("two_arm_ordered", Feasible, false),
        ("twin_arm_reach", Feasible, false),
        ("two_hand_box", Feasible, false),
        ("spartan_circle_envelope", Feasible, false),
        ("spartan_payload_envelope", Feasible, false),
        ("spartan_circle", NotFeasible, true),
        ("paper_push_keep", NotFeasible, true),
        ("two_hand_spartan", NotFeasible, true),
    ];
    for (name, status, through_trunk) in expect {
        let task = common::bundled(name, |t| t);
        let sol = evasolve::solve::solve(&task).unwrap();
        let v = evasolve::assess::feasibility::assess_task(&task, &sol, None).verdict;
        assert_eq!(v.status, status, "{name}: {}", v.headline());
        if name.ends_with("_envelope") {
            assert!(v.headline().contains("waived: clearance"), "{name}: {}", v.headline());
        }
        let trunk = v
            .limiting
            .iter()
            .any(|l| l.quantity == "clearance" && l.item == "trunk");
        assert_eq!(trunk, through_trunk, "{name}: {}", v.headline());
        if !through_trunk {
            assert!(
                !v.limiting.iter().any(|l| l.quantity == "clearance"),
                "{name}: {}",
                v.headline()
            );
        }
    }
}

#[test]
fn the_per_sample_clearance_check_allocates_nothing() {
    let dir = std::env::temp_dir();
    let task = evasolve::task::parse(&into_the_trunk(), "through.yaml", &dir, "through").unwrap();
    let sol = evasolve::solve::solve(&task).unwrap();
    let check = evasolve::assess::clearance::Check::new(&task);
    assert!(check.pairs() >= 6, "{} pairs", check.pairs());
    let mut data = evasolve::algorithm::kinematics::Data::new(&task.model);
    let mut out = vec![0.0; check.pairs()];
    let mut smallest = f64::INFINITY;
    let n = common::alloc::allocations_in(|| {
        for k in 0..sol.len() {
            check.at(&task.model, &mut data, sol.q_at(k), sol.time[k], &mut out);
            smallest = out.iter().fold(smallest, |a, &b| a.min(b));
        }
    });
    assert_eq!(n, 0, "allocations over {} samples", sol.len());
    assert!(smallest < -0.01, "{smallest}");
}
