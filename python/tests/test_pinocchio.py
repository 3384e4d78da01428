"""Inverse dynamics, mass matrix, frame Jacobians, frame poses and centre of mass against
Pinocchio, an independent multibody library, on the bundled robots and (when the folder is
there) the public robots in ../shared/robots. Skipped without the `pin` package."""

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
