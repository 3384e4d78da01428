"""Inverse dynamics, mass matrix, frame Jacobians, frame poses and centre of mass against
Pinocchio, an independent multibody library, on the bundled robots and (when the folder is
there) the public robots in ../shared/robots; and the free-floating tasks' solutions against
Pinocchio's free-flyer root (zero base wrench, conserved centroidal momentum, contact wrenches
balancing the equations of motion). Skipped without the `pin` package."""

import os
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

import evasolve
from conftest import ROBOTS, ROOT

pin = pytest.importorskip("pinocchio")

SHARED_DIR = Path(os.environ.get("EVASOLVE_SHARED_ROBOTS", ROOT.parent / "shared" / "robots"))
SHARED = sorted(SHARED_DIR.glob("*/*.urdf"))
if not SHARED:
    print(f"{SHARED_DIR} is absent: comparing with Pinocchio on the bundled robots only")
GRAVITY = np.array([0.4, -0.3, -9.81])
TOL = 1e-12


def mimics(urdf):
    """{mimic joint: (joint it follows, multiplier, offset)} from the URDF."""
    out = {}
    for j in ET.parse(urdf).getroot().iter("joint"):
        m = j.find("mimic")
        if m is not None and j.get("type") != "fixed":
            out[j.get("name")] = (m.get("joint"), float(m.get("multiplier", 1)), float(m.get("offset", 0)))
    return out


class Pair:
    """The same robot in both libraries, with the maps between their coordinates: Pinocchio
    takes (cos, sin) for a continuous joint and keeps a mimic joint as a coordinate of its own,
    so q_pin = f(q) and v_pin = G v, with G the derivative of the mimic relations."""

    def __init__(self, urdf):
        self.m = evasolve.Model(urdf)
        self.p = pin.buildModelFromUrdf(str(urdf))
        if floating_root(urdf):
            # evasolve.Model welds a `floating` root to the world (a task makes it free);
            # Pinocchio reads it as a free flyer: lock that joint at the identity to compare.
            self.p = pin.buildReducedModel(self.p, [1], pin.neutral(self.p))
        self.p.gravity.linear = GRAVITY
        self.d = self.p.createData()
        self.mimic = mimics(urdf)
        names = list(self.p.names)
        self.joints = {}
        for name in self.m.joint_names + list(self.mimic):
            jm = self.p.joints[names.index(name)]
            self.joints[name] = (jm.idx_q, jm.idx_v, jm.nq)
        self.G = np.zeros((self.p.nv, self.m.dof))
        for i, name in enumerate(self.m.joint_names):
            self.G[self.joints[name][1], i] = 1.0
        for name, (master, mult, _) in self.mimic.items():
            self.G[self.joints[name][1], self.m.joint_names.index(master)] = mult

    def q(self, q):
        out = pin.neutral(self.p)
        values = dict(zip(self.m.joint_names, q))
        for name, (master, mult, offset) in self.mimic.items():
            values[name] = mult * values[master] + offset
        for name, x in values.items():
            iq, _, nq = self.joints[name]
            out[iq : iq + nq] = [np.cos(x), np.sin(x)] if nq == 2 else [x]
        return out


def robots():
    return [pytest.param(p, id=p.stem) for p in ROBOTS + SHARED]


def random_states(m, k, seed):
    rng = np.random.default_rng(seed)
    lo = np.where(np.isnan(m.lower), -np.pi, m.lower)
    hi = np.where(np.isnan(m.upper), np.pi, m.upper)
    return lo + (hi - lo) * rng.random((k, m.dof)), rng.normal(size=(k, m.dof)), rng.normal(size=(k, m.dof))


def close(a, b):
    return np.abs(a - b).max() <= TOL * max(1.0, np.abs(b).max())


@pytest.mark.parametrize("urdf", robots())
def test_dynamics_and_kinematics_equal_pinocchios(urdf):
    pair = Pair(urdf)
    m, p, d, G = pair.m, pair.p, pair.d, pair.G
    q, qd, qdd = random_states(m, 10, seed=11)
    tau = m.inverse_dynamics(q, qd, qdd, gravity=GRAVITY)
    mass = m.mass_matrix(q)
    for k in range(len(q)):
        qp, v, a = pair.q(q[k]), G @ qd[k], G @ qdd[k]
        # With mimic joints, G qdd misses the (zero) curvature of the linear mimic map: exact.
        assert close(tau[k], G.T @ pin.rnea(p, d, qp, v, a)), k
        mp = pin.crba(p, d, qp)
        mp = np.triu(mp) + np.triu(mp, 1).T
        assert close(mass[k], G.T @ mp @ G), k
        pin.forwardKinematics(p, d, qp)
        pin.updateFramePlacements(p, d)
        pin.computeJointJacobians(p, d, qp)
        for f in m.frames:
            fid = p.getFrameId(f)
            jac = pin.getFrameJacobian(p, d, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
            assert close(m.frame_jacobian(q[k], f), jac @ G), (k, f)
            assert close(m.frame_pose(q[k], f), d.oMf[fid].homogeneous), (k, f)
        # Pinocchio's centre of mass leaves out the links fixed to the base (its universe
        # inertia); evasolve's includes them.
        base = p.inertias[0]
        moving = m.total_mass - base.mass
        whole = (pin.centerOfMass(p, d, qp) * moving + base.lever * base.mass) / m.total_mass
        assert close(m.center_of_mass(q[k]), whole), k


@pytest.mark.parametrize("urdf", robots())
def test_forward_dynamics_equals_pinocchios_aba(urdf):
    pair = Pair(urdf)
    if pair.mimic:
        pytest.skip("Pinocchio's ABA takes a mimic joint as a free coordinate")
    m, p, d = pair.m, pair.p, pair.d
    q, qd, tau = random_states(m, 10, seed=12)
    qdd = m.forward_dynamics(q, qd, tau, gravity=GRAVITY)
    for k in range(len(q)):
        ref = pair.G.T @ pin.aba(p, d, pair.q(q[k]), pair.G @ qd[k], pair.G @ tau[k])
        assert np.abs(qdd[k] - ref).max() <= 1e-9 * max(1.0, np.abs(ref).max()), k


# ---------------------------------------------------------------------------------------------
# Free floating against Pinocchio's free-flyer root.

FREE_TASKS = ["spartan_circle_free.yaml", "satellite_arm7_free.yaml"]
FREE_TOL = 1e-9


def floating_root(urdf):
    """True when the URDF joins its root link to the world by a `floating` joint, which
    Pinocchio reads as a free flyer itself; otherwise the free flyer is added in code."""
    return any(j.get("type") == "floating" for j in ET.parse(urdf).getroot().iter("joint"))


class FreePair:
    """A solved free-base task and the same robot in Pinocchio on a JointModelFreeFlyer root,
    with the maps from the solution's columns to Pinocchio's coordinates.

    evasolve writes the root as `root.x y z` (the root link's origin, world), `root.qx qy qz qw`
    (scalar last, as Pinocchio's free-flyer configuration), `root.vx vy vz` and `root.wx wy wz`
    (the origin's velocity and the angular velocity, world axes) and `root.ax ay az`, `root.dwx
    dwy dwz` (their time derivatives, world axes). Pinocchio's free-flyer velocity is the body
    twist in the root's own axes, v = (R^T v_o, R^T w), and its acceleration is the derivative of
    those components, a = (R^T a_o - w_l x v_l, R^T dw) with w_l = R^T w, v_l = R^T v_o (the
    classical acceleration of the origin is v_l' + w_l x v_l in the root's axes)."""

    def __init__(self, task_file):
        self.task = evasolve.Task(task_file)
        self.sol = self.task.solve()
        urdf = self.task.robot_file
        if floating_root(urdf):
            self.p = pin.buildModelFromUrdf(str(urdf))
        else:
            self.p = pin.buildModelFromUrdf(str(urdf), pin.JointModelFreeFlyer())
        root = self.p.joints[1]
        assert root.shortname() == "JointModelFreeFlyer" and (root.idx_q, root.idx_v) == (0, 0)
        self.p.gravity.linear = np.array(self.task.gravity)
        self.d = self.p.createData()
        self.names = [c[2:] for c in self.sol.columns if c.startswith("q.")]
        self.mimic = mimics(urdf)
        names = list(self.p.names)
        self.joints = {}
        for name in self.names + list(self.mimic):
            jm = self.p.joints[names.index(name)]
            self.joints[name] = (jm.idx_q, jm.idx_v, jm.nq)
        # v_pin = G (base twist, joint rates); mimic joints follow their masters.
        self.G = np.zeros((self.p.nv, 6 + len(self.names)))
        self.G[:6, :6] = np.eye(6)
        for i, name in enumerate(self.names):
            self.G[self.joints[name][1], 6 + i] = 1.0
        for name, (master, mult, _) in self.mimic.items():
            self.G[self.joints[name][1], 6 + self.names.index(master)] = mult
        col = lambda *keys: np.column_stack([self.sol["root." + k] for k in keys])
        self.pos, self.quat = col("x", "y", "z"), col("qx", "qy", "qz", "qw")
        self.vel, self.omega = col("vx", "vy", "vz"), col("wx", "wy", "wz")
        self.acc, self.alpha = col("ax", "ay", "az"), col("dwx", "dwy", "dwz")
        self.jq, self.jqd, self.jqdd, self.tau = self.sol.q, self.sol.qd, self.sol.qdd, self.sol.tau
        assert self.jq.shape[1] == len(self.names)

    def __len__(self):
        return len(self.sol)

    def state(self, k):
        """Pinocchio's (q, v, a) at sample k."""
        q = pin.neutral(self.p)
        q[:7] = np.concatenate([self.pos[k], self.quat[k]])
        R = pin.XYZQUATToSE3(q[:7]).rotation
        v_l, w_l = R.T @ self.vel[k], R.T @ self.omega[k]
        values = dict(zip(self.names, self.jq[k]))
        for name, (master, mult, offset) in self.mimic.items():
            values[name] = mult * values[master] + offset
        for name, x in values.items():
            iq, _, nq = self.joints[name]
            q[iq : iq + nq] = [np.cos(x), np.sin(x)] if nq == 2 else [x]
        base_v = np.concatenate([v_l, w_l])
        base_a = np.concatenate([R.T @ self.acc[k] - np.cross(w_l, v_l), R.T @ self.alpha[k]])
        v = self.G @ np.concatenate([base_v, self.jqd[k]])
        a = self.G @ np.concatenate([base_a, self.jqdd[k]])
        return q, v, a


@pytest.fixture(scope="module", params=FREE_TASKS)
def free_pair(request):
    return FreePair(ROOT / "tasks" / request.param)


def test_a_free_base_carries_no_wrench_in_pinocchios_rnea(free_pair):
    fp = free_pair
    scale = np.abs(fp.tau).max()
    assert scale > 1e-3, "the joints work"
    base_worst, joint_worst = 0.0, 0.0
    for k in range(len(fp)):
        q, v, a = fp.state(k)
        tau = fp.G.T @ pin.rnea(fp.p, fp.d, q, v, a)
        base_worst = max(base_worst, np.abs(tau[:6]).max())
        joint_worst = max(joint_worst, np.abs(tau[6:] - fp.tau[k]).max())
    assert base_worst <= FREE_TOL * scale, (base_worst, scale)
    assert joint_worst <= FREE_TOL * scale, (joint_worst, scale)


def test_a_free_base_keeps_pinocchios_centroidal_momentum(free_pair):
    fp = free_pair
    h0, drift, scale, com0, com_drift = None, 0.0, 0.0, None, 0.0
    for k in range(len(fp)):
        q, v, _ = fp.state(k)
        hg = pin.computeCentroidalMomentum(fp.p, fp.d, q, v)
        h = np.concatenate([hg.linear, hg.angular])
        com = fp.d.com[0].copy()
        if h0 is None:
            h0, com0 = h, com
        drift = max(drift, np.linalg.norm(h[:3] - h0[:3]) + np.linalg.norm(h[3:] - h0[3:]))
        com_drift = max(com_drift, np.linalg.norm(com - com0))
        # The scale: the largest momentum one body carries (the whole body's stays zero).
        pin.forwardKinematics(fp.p, fp.d, q, v)
        for i in range(1, fp.p.njoints):
            hb = fp.p.inertias[i] * fp.d.v[i]
            scale = max(scale, np.linalg.norm(hb.linear) + np.linalg.norm(hb.angular))
    assert scale > 1e-3, "the bodies move"
    assert drift <= FREE_TOL * scale, (drift, scale)
    assert com_drift <= 1e-9, com_drift


def test_contact_wrenches_balance_pinocchios_rnea_on_a_free_base():
    """tasks/two_feet_stance.yaml: a free base held by two feet welded to the ground, under
    gravity. The equations of motion M a + h = S^T tau + sum J_c^T lambda, with J_c Pinocchio's
    LOCAL_WORLD_ALIGNED frame Jacobian of each foot (the origin's velocity and the angular
    velocity, world axes) and lambda the `contact.<link>.*` columns (the world's force on the
    link and its moment about the link origin, world axes): rnea minus the contacts' part is
    zero on the six base rows and the solved torques on the joints."""
    fp = FreePair(ROOT / "tasks" / "two_feet_stance.yaml")
    links = sorted({c.split(".")[1] for c in fp.sol.columns if c.startswith("contact.")})
    assert links == ["left_foot", "right_foot"]
    wrench = {l: np.column_stack([fp.sol[f"contact.{l}.{a}"] for a in ("fx", "fy", "fz", "mx", "my", "mz")]) for l in links}
    worst, scale = 0.0, 0.0
    for k in range(len(fp)):
        q, v, a = fp.state(k)
        tau = pin.rnea(fp.p, fp.d, q, v, a)
        pin.computeJointJacobians(fp.p, fp.d, q)
        pin.updateFramePlacements(fp.p, fp.d)
        held = np.zeros(fp.p.nv)
        for l in links:
            J = pin.getFrameJacobian(fp.p, fp.d, fp.p.getFrameId(l), pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
            held += J.T @ wrench[l][k]
        want = np.concatenate([np.zeros(6), fp.tau[k]])
        worst = max(worst, np.abs(fp.G.T @ (tau - held) - want).max())
        scale = max(scale, np.abs(tau).max())
    # The base rows carry the body's weight: the check is not of zeros against zeros.
    assert scale > 100.0, scale
    assert worst <= FREE_TOL * scale, (worst, scale)
