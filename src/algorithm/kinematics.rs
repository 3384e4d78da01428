//! Forward kinematics of every body and frame, frame Jacobians, their time derivative, and the
//! centre of mass (paper Eqs. 5-13, in recursive form).
//!
//! Everything is expressed in world axes. A body's origin is its joint frame; a revolute axis
//! passes through it. The recursion runs parents before children (the model's order):
//!
//! - revolute: `w = w_p + s qd`, `v = v_p + w_p x r`,
//!   `alpha = alpha_p + w_p x s qd + s qdd`, `a = a_p + alpha_p x r + w_p x (w_p x r)`;
//! - prismatic: `w = w_p`, `v = v_p + w_p x r + s qd`,
//!   `a = a_p + alpha_p x r + w_p x (w_p x r) + 2 w_p x s qd + s qdd`;
//!
//! with `s` the world axis and `r` the parent-to-child origin offset. The accelerations are
//! classical (of material points), so with `qdd = 0` they give `J-dot qd`.

use nalgebra::{Matrix3, Matrix6xX, Vector3};

pub use crate::multibody::data::Data;

use crate::multibody::model::Model;
use crate::spatial::Pose;

/// Poses of every body for coordinates `q`.
pub fn positions(model: &Model, data: &mut Data, q: &[f64]) {
    forward::<0>(model, data, q, &[], &[]);
}

/// Poses and velocities of every body.
pub fn velocities(model: &Model, data: &mut Data, q: &[f64], qd: &[f64]) {
    forward::<1>(model, data, q, qd, &[]);
}

/// Poses, velocities and accelerations of every body (`qdd = 0` gives the bias accelerations).
pub fn accelerations(model: &Model, data: &mut Data, q: &[f64], qd: &[f64], qdd: &[f64]) {
    forward::<2>(model, data, q, qd, qdd);
}

/// Poses of the bodies `chain` only (indices in increasing order, each body's parent listed
/// before it, as [`chain_to`] gives them), without centres of mass: what a frame Jacobian and
/// pose need. The other bodies keep what they held.
pub fn positions_of_chain(model: &Model, data: &mut Data, q: &[f64], chain: &[usize]) {
    assert_eq!(q.len(), model.nv(), "q has the wrong length");
    for &i in chain {
        data.trig[i] = joint_trig(&model.bodies[i], q);
    }
    for &i in chain {
        let b = &model.bodies[i];
        let (rot, pos, s, _) = body_pose(b, b.parent.map(|p| &data.pose[p]), data.trig[i]);
        data.pose[i] = Pose { rot, pos };
        data.axis[i] = s;
    }
}

/// The bodies from the root to the body frame `f` is fixed to, root first (empty for a frame
/// on the base).
pub fn chain_to(model: &Model, f: usize) -> Vec<usize> {
    let mut chain = Vec::new();
    let mut next = model.frames[f].body;
    while let Some(i) = next {
        chain.push(i);
        next = model.bodies[i].parent;
    }
    chain.reverse();
    chain
}

/// Velocities of every body on the poses already in `data` (from [`positions`] at the same
/// `q`): the second half of [`velocities`] without recomputing the poses.
pub fn velocities_at_poses(model: &Model, data: &mut Data, qd: &[f64]) {
    rates::<1>(model, data, qd, &[], 0..model.bodies.len());
}

/// Velocities of the bodies `chain` (as [`chain_to`] gives them) on the poses already in
/// `data`: what the frame's J-dot needs.
pub fn velocities_of_chain(model: &Model, data: &mut Data, qd: &[f64], chain: &[usize]) {
    rates::<1>(model, data, qd, &[], chain.iter().copied());
}

/// Velocities and accelerations of every body on the poses already in `data` (from
/// [`positions`] at the same `q`); [`accelerations`] without recomputing the poses.
pub fn accelerations_at_poses(model: &Model, data: &mut Data, qd: &[f64], qdd: &[f64]) {
    rates::<2>(model, data, qd, qdd, 0..model.bodies.len());
}

/// World pose of body `b` from its parent's pose: its rotation and origin, its world joint axis
/// and the parent-to-child origin offset.
///
/// A body's world rotation is `R_p R_o R(axis, value)`: `R_p R_o` is one 3 x 3 product (none
/// when the joint origin has no rotation), and a rotation about a coordinate axis mixes only two
/// of its columns, with the third, the world joint axis, left as it is.
#[inline(always)]
fn body_pose(
    b: &crate::multibody::model::Body,
    parent: Option<&Pose>,
    trig: (f64, f64),
) -> (Matrix3<f64>, Vector3<f64>, Vector3<f64>, Vector3<f64>) {
    // Joint frame at zero joint value, in world axes, and the parent-to-joint offset.
    let (frame, mut r, parent_pos) = match parent {
        Some(p) => (
            if b.origin_turns { p.rot * b.origin.rot } else { p.rot },
            p.rot * b.origin.pos,
            p.pos,
        ),
        None => (b.origin.rot, b.origin.pos, Vector3::zeros()),
    };
    let (rot, s) = if b.kind.is_rotational() {
        turn(&frame, &b.axis, trig.0, trig.1)
    } else {
        let s = frame * b.axis;
        r += s * trig.0;
        (frame, s)
    };
    (rot, parent_pos + r, s, r)
}

/// `(sin, cos)` of body `b`'s joint value for a rotational joint, `(value, 0)` for a prismatic one.
#[inline(always)]
fn joint_trig(b: &crate::multibody::model::Body, q: &[f64]) -> (f64, f64) {
    let value = b.scale * q[b.dof] + b.offset;
    if b.kind.is_rotational() {
        sin_cos(value)
    } else {
        (value, 0.0)
    }
}

/// The recursion of the module header, parents before children. `LEVEL` says how far it goes:
/// 0 poses, 1 velocities too, 2 accelerations too (`qd`, `qdd` are read only when needed).
#[inline(always)]
fn forward<const LEVEL: u8>(model: &Model, data: &mut Data, q: &[f64], qd: &[f64], qdd: &[f64]) {
    assert_eq!(q.len(), model.nv(), "q has the wrong length");
    // The sines and cosines first, in a loop of their own: they do not depend on one another,
    // so their long chains of arithmetic overlap instead of waiting on each parent's pose.
    for (t, b) in data.trig.iter_mut().zip(&model.bodies) {
        *t = joint_trig(b, q);
    }
    for (i, b) in model.bodies.iter().enumerate() {
        let (rot, pos, s, r) = body_pose(b, b.parent.map(|p| &data.pose[p]), data.trig[i]);
        data.pose[i] = Pose { rot, pos };
        data.axis[i] = s;
        data.com[i] = rot * b.inertia.com + pos;
        if LEVEL > 0 {
            motion_of::<LEVEL>(b, i, data, &r, &s, qd, qdd);
        }
    }
}

/// [`forward`]'s velocities and accelerations on the poses in `data`, for `bodies` (each after
/// its parent).
#[inline(always)]
fn rates<const LEVEL: u8>(
    model: &Model,
    data: &mut Data,
    qd: &[f64],
    qdd: &[f64],
    bodies: impl Iterator<Item = usize>,
) {
    assert_eq!(qd.len(), model.nv(), "qd has the wrong length");
    for i in bodies {
        let b = &model.bodies[i];
        let r = match b.parent {
            Some(p) => data.pose[i].pos - data.pose[p].pos,
            None => data.pose[i].pos,
        };
        let s = data.axis[i];
        motion_of::<LEVEL>(b, i, data, &r, &s, qd, qdd);
    }
}

/// Velocity (and with `LEVEL` 2 acceleration) of body `i` from its parent's, with `r` the
/// parent-to-child origin offset and `s` the world joint axis.
#[inline(always)]
fn motion_of<const LEVEL: u8>(
    b: &crate::multibody::model::Body,
    i: usize,
    data: &mut Data,
    r: &Vector3<f64>,
    s: &Vector3<f64>,
    qd: &[f64],
    qdd: &[f64],
) {
    let z = Vector3::zeros();
    let (w_p, v_p, al_p, a_p) = match b.parent {
        Some(p) => {
            let (al, a) = if LEVEL >= 2 {
                (data.alpha[p], data.acc[p])
            } else {
                (z, z)
            };
            (data.omega[p], data.vel[p], al, a)
        }
        None => (z, z, z, z),
    };
    let rate = b.scale * qd[b.dof];
    let rotational = b.kind.is_rotational();
    let wr = w_p.cross(r);
    if rotational {
        data.omega[i] = w_p + s * rate;
        data.vel[i] = v_p + wr;
    } else {
        data.omega[i] = w_p;
        data.vel[i] = v_p + wr + s * rate;
    }
    if LEVEL == 1 {
        return;
    }
    let accel = b.scale * qdd[b.dof];
    let base = a_p + al_p.cross(r) + w_p.cross(&wr);
    let ws = w_p.cross(s) * rate;
    let (alpha, acc) = if rotational {
        (al_p + ws + s * accel, base)
    } else {
        (al_p, base + ws * 2.0 + s * accel)
    };
    data.alpha[i] = alpha;
    data.acc[i] = acc;
}

/// `frame * R(axis, angle)` from the sine and cosine of the angle, and the world axis
/// `frame * axis`. Axes along a coordinate direction (either sign) take 12 products.
#[inline(always)]
fn turn(frame: &Matrix3<f64>, axis: &Vector3<f64>, sin: f64, cos: f64) -> (Matrix3<f64>, Vector3<f64>) {
    let c0: Vector3<f64> = frame.column(0).into();
    let c1: Vector3<f64> = frame.column(1).into();
    let c2: Vector3<f64> = frame.column(2).into();
    if axis.x == 0.0 && axis.y == 0.0 {
        // +-z: R = [c -s 0; s c 0; 0 0 1] with s signed by the direction.
        let s = sin * axis.z;
        let rot = Matrix3::from_columns(&[c0 * cos + c1 * s, c1 * cos - c0 * s, c2]);
        (rot, c2 * axis.z)
    } else if axis.y == 0.0 && axis.z == 0.0 {
        let s = sin * axis.x;
        let rot = Matrix3::from_columns(&[c0, c1 * cos + c2 * s, c2 * cos - c1 * s]);
        (rot, c0 * axis.x)
    } else if axis.x == 0.0 && axis.z == 0.0 {
        let s = sin * axis.y;
        let rot = Matrix3::from_columns(&[c0 * cos - c2 * s, c1, c2 * cos + c0 * s]);
        (rot, c1 * axis.y)
    } else {
        (frame * rotation(axis, sin, cos), frame * axis)
    }
}

/// Rotation about the unit vector `axis` by the angle of the given sine and cosine (Rodrigues).
#[inline(always)]
fn rotation(axis: &Vector3<f64>, s: f64, c: f64) -> Matrix3<f64> {
    let t = 1.0 - c;
    let (x, y, z) = (axis.x, axis.y, axis.z);
    let (tx, ty, tz) = (t * x, t * y, t * z);
    let (sx, sy, sz) = (s * x, s * y, s * z);
    Matrix3::new(
        tx * x + c,
        tx * y - sz,
        tx * z + sy,
        tx * y + sz,
        ty * y + c,
        ty * z - sx,
        tx * z - sy,
        ty * z + sx,
        tz * z + c,
    )
}

/// Sine and cosine of `x`, at most 3 ulps from the correctly rounded values (measured against
/// the standard library on [-1000, 1000]), without a call: a three-part reduction by
/// pi/2 (exact for |x| below 2^20 pi/2), then the Taylor series of both on [-pi/4, pi/4], which
/// at degree 17 and 16 are below 2e-18 off there. Larger or non-finite arguments go to the
/// standard library.
#[inline(always)]
pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
    // pi/2 = P1 + P2 + P3: P1 and P2 with 33 significant bits, so k P1 and k P2 are exact.
    const P1: f64 = 1.570_796_326_734_125_6;
    const P2: f64 = 6.077_100_506_303_966e-11;
    const P3: f64 = 2.022_266_248_795_950_6e-21;
    // Adding and taking away 1.5 * 2^52 rounds to the nearest integer.
    const ROUND: f64 = 6_755_399_441_055_744.0;
    if x.abs() >= 1.0e6 || x.is_nan() {
        return x.sin_cos();
    }
    let k = (x * std::f64::consts::FRAC_2_PI + ROUND) - ROUND;
    let r = ((x - k * P1) - k * P2) - k * P3;
    // sin r = r (1 - r^2/3! + ... + r^16/17!), cos r = 1 - r^2/2! + ... + r^16/16!, both as
    // polynomials of degree 8 in y = r^2, evaluated by Estrin's scheme: the terms are paired,
    // the pairs combined with y^2, y^4 and y^8, so the chain of dependent operations is half
    // as long as Horner's.
    let y = r * r;
    let (y2, y4) = (y * y, y * y * (y * y));
    let y8 = y4 * y4;
    let sp = (1.0 - y * (1.0 / 6.0))
        + y2 * (1.0 / 120.0 - y * (1.0 / 5040.0))
        + y4 * ((1.0 / 362_880.0 - y * (1.0 / 39_916_800.0))
            + y2 * (1.0 / 6_227_020_800.0 - y * (1.0 / 1_307_674_368_000.0)))
        + y8 * (1.0 / 355_687_428_096_000.0);
    let cp = (1.0 - y * 0.5)
        + y2 * (1.0 / 24.0 - y * (1.0 / 720.0))
        + y4 * ((1.0 / 40_320.0 - y * (1.0 / 3_628_800.0)) + y2 * (1.0 / 479_001_600.0 - y * (1.0 / 87_178_291_200.0)))
        + y8 * (1.0 / 20_922_789_888_000.0);
    let (s, c) = (r * sp, cp);
    // x = k pi/2 + r: by k mod 4, (sin x, cos x) is (s, c), (c, -s), (-s, -c) or (-c, s). The
    // quadrant of a joint angle is as good as random, so select and negate with bit masks
    // rather than branches.
    let k = k as i64 as u64;
    let swap = 0u64.wrapping_sub(k & 1);
    let (s, c) = (s.to_bits(), c.to_bits());
    let sin = (s & !swap) | (c & swap);
    let cos = (c & !swap) | (s & swap);
    (
        f64::from_bits(sin ^ ((k & 2) << 62)),
        f64::from_bits(cos ^ ((k.wrapping_add(1) & 2) << 62)),
    )
}

/// World position of frame `f`'s origin (after [`positions`] or a richer pass): the translation
/// of [`frame_pose`] without its rotation product.
#[inline]
pub fn frame_position(model: &Model, data: &Data, f: usize) -> Vector3<f64> {
    let frame = &model.frames[f];
    match frame.body {
        Some(b) => data.pose[b].rot * frame.offset.pos + data.pose[b].pos,
        None => frame.offset.pos,
    }
}

/// World pose of frame `f` (after [`positions`] or a richer pass).
#[inline]
pub fn frame_pose(model: &Model, data: &Data, f: usize) -> Pose {
    let frame = &model.frames[f];
    match frame.body {
        Some(b) => data.pose[b].compose(&frame.offset),
        None => frame.offset,
    }
}

/// Velocity of frame `f`'s origin and its angular velocity (after [`velocities`]).
pub fn frame_velocity(model: &Model, data: &Data, f: usize) -> (Vector3<f64>, Vector3<f64>) {
    let Some(b) = model.frames[f].body else {
        return (Vector3::zeros(), Vector3::zeros());
    };
    let r = frame_position(model, data, f) - data.pose[b].pos;
    (data.vel[b] + data.omega[b].cross(&r), data.omega[b])
}

/// Classical acceleration of frame `f`'s origin and its angular acceleration (after
/// [`accelerations`]); with `qdd = 0` this is `J-dot qd`.
pub fn frame_acceleration(model: &Model, data: &Data, f: usize) -> (Vector3<f64>, Vector3<f64>) {
    let Some(b) = model.frames[f].body else {
        return (Vector3::zeros(), Vector3::zeros());
    };
    let r = frame_position(model, data, f) - data.pose[b].pos;
    let w = data.omega[b];
    (
        data.acc[b] + data.alpha[b].cross(&r) + w.cross(&w.cross(&r)),
        data.alpha[b],
    )
}

/// The 6 x nv Jacobian of frame `f` (after [`positions`]): rows 0-2 the velocity of the frame
/// origin, rows 3-5 the angular velocity, both in world axes. Columns of joints that do not
/// move the frame are zero.
pub fn frame_jacobian(model: &Model, data: &Data, f: usize, jac: &mut Matrix6xX<f64>) {
    // The matrix is column-major: column j is the six entries from 6 j. Writing them through
    // the slice keeps the fill a memset and each column one bounds check.
    let cols = jac.as_mut_slice();
    cols.fill(0.0);
    let p = frame_position(model, data, f);
    let mut next = model.frames[f].body;
    while let Some(i) = next {
        let b = &model.bodies[i];
        let s = data.axis[i] * b.scale;
        let col: &mut [f64; 6] = (&mut cols[6 * b.dof..6 * b.dof + 6]).try_into().expect("6 rows");
        if b.kind.is_rotational() {
            let lin = s.cross(&(p - data.pose[i].pos));
            add_column(col, &lin, &s);
        } else {
            add_column(col, &s, &Vector3::zeros());
        }
        next = b.parent;
    }
}

/// Adds `[lin; ang]` to a Jacobian column (a joint can appear more than once in a chain
/// through mimic joints, so the columns add).
#[inline(always)]
fn add_column(col: &mut [f64; 6], lin: &Vector3<f64>, ang: &Vector3<f64>) {
    for k in 0..3 {
        col[k] += lin[k];
        col[k + 3] += ang[k];
    }
}

/// The time derivative of [`frame_jacobian`] along the motion (after [`velocities`]), analytic:
/// for a revolute column `[s x (p - o); s]`, `s' = w x s` and
/// `d/dt (s x (p - o)) = s' x (p - o) + s x (v_p - v_o)`.
pub fn frame_jacobian_dot(model: &Model, data: &Data, f: usize, jdot: &mut Matrix6xX<f64>) {
    let cols = jdot.as_mut_slice();
    cols.fill(0.0);
    let p = frame_position(model, data, f);
    let (vp, _) = frame_velocity(model, data, f);
    let mut next = model.frames[f].body;
    while let Some(i) = next {
        let b = &model.bodies[i];
        let s = data.axis[i] * b.scale;
        let sd = data.omega[i].cross(&s);
        let col: &mut [f64; 6] = (&mut cols[6 * b.dof..6 * b.dof + 6]).try_into().expect("6 rows");
        if b.kind.is_rotational() {
            let lin = sd.cross(&(p - data.pose[i].pos)) + s.cross(&(vp - data.vel[i]));
            add_column(col, &lin, &sd);
        } else {
            add_column(col, &sd, &Vector3::zeros());
        }
        next = b.parent;
    }
}

/// Centre of mass of the whole robot, base included (after [`positions`]).
pub fn center_of_mass(model: &Model, data: &Data) -> Vector3<f64> {
    let mut first = model.base_inertia.com * model.base_inertia.mass;
    let mut mass = model.base_inertia.mass;
    for (i, b) in model.bodies.iter().enumerate() {
        first += data.com[i] * b.inertia.mass;
        mass += b.inertia.mass;
    }
    if mass > 0.0 {
        first / mass
    } else {
        Vector3::zeros()
    }
}

/// The 3 x nv Jacobian of the centre of mass (after [`positions`]), O(n): column of joint j is
/// `(m_sub / m) s x (c_sub - o)` over the subtree it moves (`(m_sub / m) s` when prismatic).
pub fn com_jacobian(model: &Model, data: &mut Data, jac: &mut nalgebra::Matrix3xX<f64>) {
    jac.fill(0.0);
    let total = model.total_mass();
    if total <= 0.0 {
        return;
    }
    for (i, b) in model.bodies.iter().enumerate() {
        data.ic_mass[i] = b.inertia.mass;
        data.ic_first[i] = data.com[i] * b.inertia.mass;
    }
    for i in (0..model.bodies.len()).rev() {
        if let Some(p) = model.bodies[i].parent {
            let (m, h) = (data.ic_mass[i], data.ic_first[i]);
            data.ic_mass[p] += m;
            data.ic_first[p] += h;
        }
    }
    for (i, b) in model.bodies.iter().enumerate() {
        let s = data.axis[i];
        let col = if b.kind.is_rotational() {
            s.cross(&(data.ic_first[i] - data.pose[i].pos * data.ic_mass[i]))
        } else {
            s * data.ic_mass[i]
        } * (b.scale / total);
        let mut c = jac.column_mut(b.dof);
        c += col;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sin_cos_is_within_a_few_ulps_of_the_standard_library() {
        let mut worst: f64 = 0.0;
        let mut x = -40.0;
        while x < 40.0 {
            let (s, c) = sin_cos(x);
            let (se, ce) = x.sin_cos();
            worst = worst.max((s - se).abs()).max((c - ce).abs());
            x += 0.000_731;
        }
        assert!(worst < 3.0e-16, "worst error {worst:e}");
        for x in [0.0, -0.0, 1e-300, 7.0, 1e5, -999_999.0, 1e7, f64::INFINITY, f64::NAN] {
            let (s, c) = sin_cos(x);
            let (se, ce) = x.sin_cos();
            let close = |a: f64, b: f64| (a.is_nan() && b.is_nan()) || (a - b).abs() <= 1e-15 * (1.0 + x.abs()).log2();
            assert!(close(s, se) && close(c, ce), "{x}: ({s}, {c}) vs ({se}, {ce})");
        }
    }
}
