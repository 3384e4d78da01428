//! `grasp`: a payload held by several hands, checked against the robot and resolved at the
//! initial posture (README "Two-hand carrying").

use nalgebra::{Matrix3, Vector3};

use super::checks::{self, chain_dofs};
use super::paths::{build_path, vec3, Start};
use super::raw::{GraspFile, GraspPayloadFile, PathFile};
use super::reader::Reader;
use super::Effector;
use crate::algorithm::kinematics::{self, Data};
use crate::error::Result;
use crate::grasp::{split::MAX_HANDS, Grasp, Payload};
use crate::multibody::model::Model;
use crate::spatial::rpy_matrix;
use crate::util::suggest::did_you_mean;

/// The grasp of the file, with each hand attached where it is at `q0`.
pub(crate) fn read(g: &GraspFile, model: &Model, q0: &[f64], duration: f64, r: &Reader) -> Result<Grasp> {
    checks::check_grasp_units(g, r)?;
    let hands = hands(g, model, r)?;
    let (mass, inertia) = mass_properties(&g.payload, r)?;
    let mut data = Data::new(model);
    kinematics::positions(model, &mut data, q0);
    let mid = hands
        .iter()
        .map(|&f| kinematics::frame_position(model, &data, f))
        .sum::<Vector3<f64>>()
        / hands.len() as f64;
    let p = &g.payload;
    let com0 = mid + p.offset.as_ref().map_or(Vector3::zeros(), vec3);
    let rot0 = p
        .rpy
        .map_or(Matrix3::identity(), |a| rpy_matrix([a[0].0, a[1].0, a[2].0]));
    let file = payload_path(p, r)?;
    let start = Start {
        pos: com0,
        rot: rot0,
        duration,
    };
    let path = build_path(&file, &start, r)?;
    checks::check_path_finite(&path, &start, r)?;
    let payload = Payload {
        mass,
        inertia,
        com0,
        rot0,
        path,
    };
    let mut grasp = Grasp::new(model, q0, payload, &hands);
    grasp.weights = weights(g, r)?;
    grasp.sides = p.sides.as_ref().map(vec3);
    grasp.squeeze = match g.squeeze {
        None => 0.0,
        Some(q) if q.0.is_finite() => q.0,
        Some(q) => return Err(r.bad("squeeze", format!("squeeze must be a finite force in N, not {}", q.0))),
    };
    Ok(grasp)
}

/// The hands' frames: at least two, each a moving link of the robot, no two on one rigid body,
/// and each pair closing a loop through at least six joints.
fn hands(g: &GraspFile, model: &Model, r: &Reader) -> Result<Vec<usize>> {
    if g.hands.len() < 2 {
        return Err(r.bad(
            "hands",
            format!(
                "a grasp needs at least two hands (got {}); a payload held in one hand is a link fixed to that hand in the URDF",
                g.hands.len()
            ),
        ));
    }
    if g.hands.len() > MAX_HANDS {
        return Err(r.bad(
            "hands",
            format!("a grasp takes at most {MAX_HANDS} hands (got {})", g.hands.len()),
        ));
    }
    let mut frames: Vec<usize> = Vec::with_capacity(g.hands.len());
    for (k, name) in g.hands.iter().enumerate() {
        let f = model.frame(name).ok_or_else(|| {
            let hint = did_you_mean(model.closest_frame(name));
            r.bad("hands", format!("robot '{}' has no link '{name}'{hint}", model.name))
        })?;
        if model.frames[f].body.is_none() {
            return Err(r.bad(
                "hands",
                format!("hand '{name}' is fixed to the base: no joint moves it"),
            ));
        }
        if let Some(j) = frames.iter().position(|&o| o == f) {
            return Err(r.bad(
                "hands",
                format!(
                    "hands {} and {} are both link '{name}': list each hand once",
                    j + 1,
                    k + 1
                ),
            ));
        }
        for &o in &frames {
            check_loop(model, o, f, r)?;
        }
        frames.push(f);
    }
    Ok(frames)
}

/// The loop that two hands close through the robot must have at least six joints: the grasp
/// fixes all six coordinates of one hand relative to the other, so with fewer the joints of the
/// loop are locked and the two hands' rows are dependent (the stacked Jacobian loses rank).
/// Two hands on one rigid body close no loop at all.
fn check_loop(model: &Model, a: usize, b: usize, r: &Reader) -> Result<()> {
    let (na, nb) = (&model.frames[a].name, &model.frames[b].name);
    if model.frames[a].body == model.frames[b].body {
        return Err(r.bad(
            "hands",
            format!(
                "hands '{na}' and '{nb}' are on one rigid body (no joint between them): holding the payload with both adds no loop and makes their rows the same; hold it with one of them (a link fixed to it in the URDF) or choose hands on different branches"
            ),
        ));
    }
    let (ca, cb) = (chain_dofs(model, a), chain_dofs(model, b));
    let only_a = ca.iter().filter(|d| !cb.contains(d)).count();
    let only_b = cb.iter().filter(|d| !ca.contains(d)).count();
    let joints = only_a + only_b;
    if joints >= 6 {
        return Ok(());
    }
    let why = if only_a == 0 || only_b == 0 {
        let (up, down) = if only_a == 0 { (na, nb) } else { (nb, na) };
        format!("hand '{up}' is on the chain to hand '{down}' with only {joints} joint(s) between them")
    } else {
        format!("the loop from '{na}' through their common branch to '{nb}' has only {joints} joint(s)")
    };
    Err(r.bad(
        "hands",
        format!(
            "{why}: a rigid grasp fixes the 6 coordinates of one hand relative to the other, which locks those joints and makes the two hands' rows dependent (a degenerate loop); choose hands with at least 6 joints between them"
        ),
    ))
}

/// Mass and rotational inertia about the centre of mass (payload axes): `mass` with `box`
/// (a uniform box) or `inertia`.
fn mass_properties(p: &GraspPayloadFile, r: &Reader) -> Result<(f64, Matrix3<f64>)> {
    let mass = match p.mass {
        None => return Err(r.bad("payload", "the payload needs a 'mass' (kg)")),
        Some(q) => q.0,
    };
    if !(mass > 0.0 && mass.is_finite()) {
        return Err(r.bad("mass", format!("the payload's mass must be positive, not {mass} kg")));
    }
    let inertia = match (&p.sides, &p.inertia) {
        (Some(b), None) => {
            let s = vec3(b);
            if !(s.min() > 0.0 && s.iter().all(|x| x.is_finite())) {
                return Err(r.bad(
                    "box",
                    format!("the box's sides must be positive, not [{}, {}, {}] m", s.x, s.y, s.z),
                ));
            }
            Payload::box_inertia(mass, &s)
        }
        (None, Some(i)) => {
            let v = |q: Option<crate::units::Quantity>| q.map_or(0.0, |q| q.0);
            let (xy, xz, yz) = (v(i.ixy), v(i.ixz), v(i.iyz));
            let t = Matrix3::new(i.ixx.0, xy, xz, xy, i.iyy.0, yz, xz, yz, i.izz.0);
            if let Err(why) = crate::parsers::urdf::check_inertia_tensor(&t) {
                return Err(r.bad("inertia", format!("the payload's inertia is not physical: {why}")));
            }
            t
        }
        (Some(_), Some(_)) => return Err(r.bad("inertia", "give the payload's 'box' or its 'inertia', not both")),
        (None, None) => {
            return Err(r.bad(
                "payload",
                "the payload needs a 'box' (its sides, m) or an 'inertia' (kg m^2 about its centre of mass)",
            ))
        }
    };
    Ok((mass, inertia))
}

/// The payload's path, with `orientation`/`rotate` given beside it moved into it.
fn payload_path(p: &GraspPayloadFile, r: &Reader) -> Result<PathFile> {
    let mut f = p.path.clone();
    for (key, outer, inner) in [
        ("orientation", &p.orientation, &mut f.orientation),
        ("rotate", &p.rotate, &mut f.rotate),
    ] {
        if let Some(v) = outer {
            if inner.is_some() {
                return Err(r.bad(
                    key,
                    format!("give the payload's '{key}' once, in its path or beside it"),
                ));
            }
            *inner = Some(*v);
        }
    }
    Ok(f)
}

/// `grasp.weights`: one positive weight per named hand, 1 for the others.
fn weights(g: &GraspFile, r: &Reader) -> Result<Vec<f64>> {
    let mut w = vec![1.0; g.hands.len()];
    for (name, q) in &g.weights {
        let Some(k) = g.hands.iter().position(|h| h == name) else {
            let hint = did_you_mean(crate::util::suggest::closest(name, g.hands.iter().map(String::as_str)));
            return Err(r.bad("weights", format!("'{name}' is not one of the grasp's hands{hint}")));
        };
        if !(q.0 > 0.0 && q.0.is_finite()) {
            return Err(r.bad(
                "weights",
                format!("the weight of '{name}' must be positive, not {}", q.0),
            ));
        }
        w[k] = q.0;
    }
    Ok(w)
}

/// The grasp's hands as end-effectors, first in the list: each follows its frame carried by the
/// payload on all six rows. A hand that is also listed in `end_effectors` is refused.
pub(crate) fn add_hands(g: &Grasp, model: &Model, q0: &[f64], effectors: &mut Vec<Effector>, r: &Reader) -> Result<()> {
    let mut data = Data::new(model);
    kinematics::positions(model, &mut data, q0);
    let mut hands = Vec::with_capacity(g.hands.len() + effectors.len());
    for (i, h) in g.hands.iter().enumerate() {
        let link = &model.frames[h.frame].name;
        if effectors.iter().any(|e| e.frame == h.frame) {
            return Err(r.bad(
                "hands",
                format!("hand '{link}' is also an end-effector: the grasp moves it with the payload; leave it out of end_effectors"),
            ));
        }
        hands.push(Effector {
            link: link.clone(),
            frame: h.frame,
            path: g.hand_path(i),
            rot0: kinematics::frame_pose(model, &data, h.frame).rot,
            rows: (0..6).collect(),
            weight: 1.0,
        });
    }
    hands.append(effectors);
    *effectors = hands;
    check_rows(model, effectors, r)
}

/// The grasp's rows (six per hand) with the other end-effectors' against the joints that move
/// any of them: more rows than joints can never all be met.
fn check_rows(model: &Model, effectors: &[Effector], r: &Reader) -> Result<()> {
    let mut dofs: Vec<usize> = effectors.iter().flat_map(|e| chain_dofs(model, e.frame)).collect();
    dofs.sort_unstable();
    dofs.dedup();
    let rows: usize = effectors.iter().map(|e| e.rows.len()).sum();
    if rows <= dofs.len() {
        return Ok(());
    }
    let links: Vec<&str> = effectors.iter().map(|e| e.link.as_str()).collect();
    Err(r.bad(
        "hands",
        format!(
            "the grasp holds each hand on 6 rows: with the end-effectors [{}] that is {rows} rows, but the chains from the root '{}' to them have {} joints; hold the payload with hands that have more joints above them",
            links.join(", "),
            model.root,
            dofs.len()
        ),
    ))
}
