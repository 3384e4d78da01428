"""Model: properties, the engines against independent routes (finite differences, inverse
dynamics columns, inversion), batches against single calls, and inverse dynamics against the
command line's `evasolve dynamics`."""

import csv

import numpy as np
import pytest

import evasolve
from conftest import ROBOTS, ROOT

GRAVITY = (0.3, -0.2, -9.81)


def states(m, k, seed=1):
    """k random states within the joint limits (or +-pi without limits)."""
    rng = np.random.default_rng(seed)
    lo = np.where(np.isnan(m.lower), -np.pi, m.lower)
    hi = np.where(np.isnan(m.upper), np.pi, m.upper)
    q = lo + (hi - lo) * rng.random((k, m.dof))
    return q, rng.normal(size=(k, m.dof)), rng.normal(size=(k, m.dof))


@pytest.fixture(params=[p.stem for p in ROBOTS])
def model(request):
    return evasolve.Model(ROOT / "robots" / f"{request.param}.urdf")


def test_properties_describe_arm7():
    m = evasolve.Model(str(ROOT / "robots" / "arm7.urdf"))
    assert m.name == "arm7" and m.dof == 7 and len(m.joint_names) == 7
    assert m.joint_names[3] == "forearm_slide"
    assert "base_link" in m.frames and len(m.frames) == 9
    assert m.total_mass == pytest.approx(19.95, abs=1e-12)
    assert m.lower.shape == m.upper.shape == (7,)
    assert m.lower[3] == 0.0 and m.upper[3] == 0.25
    assert np.all(m.lower < m.upper)


def test_continuous_joints_have_nan_limits():
    m = evasolve.Model(ROOT / "robots" / "twin_arm_torso.urdf")
    urdf = (ROOT / "robots" / "twin_arm_torso.urdf").read_text()
    continuous = [j for j in m.joint_names if f'name="{j}" type="continuous"' in urdf]
    assert continuous, "the test needs a continuous joint"
    for j in continuous:
        i = m.joint_names.index(j)
        assert np.isnan(m.lower[i]) and np.isnan(m.upper[i])


def test_batches_equal_single_calls_bit_for_bit(model):
    q, qd, qdd = states(model, 5)
    frame = model.frames[-1]
    batched = {
        "id": model.inverse_dynamics(q, qd, qdd, gravity=GRAVITY),
        "m": model.mass_matrix(q),
        "fd": model.forward_dynamics(q, qd, qdd, gravity=GRAVITY),
        "pose": model.frame_pose(q, frame),
        "jac": model.frame_jacobian(q, frame),
        "com": model.center_of_mass(q),
    }
    n = model.dof
    shapes = {"id": (5, n), "m": (5, n, n), "fd": (5, n), "pose": (5, 4, 4), "jac": (5, 6, n), "com": (5, 3)}
    for key, value in batched.items():
        assert value.shape == shapes[key] and value.dtype == np.float64
    for k in range(5):
        np.testing.assert_array_equal(batched["id"][k], model.inverse_dynamics(q[k], qd[k], qdd[k], gravity=GRAVITY))
        np.testing.assert_array_equal(batched["m"][k], model.mass_matrix(q[k]))
        np.testing.assert_array_equal(batched["fd"][k], model.forward_dynamics(q[k], qd[k], qdd[k], gravity=GRAVITY))
        np.testing.assert_array_equal(batched["pose"][k], model.frame_pose(q[k], frame))
        np.testing.assert_array_equal(batched["jac"][k], model.frame_jacobian(q[k], frame))
        np.testing.assert_array_equal(batched["com"][k], model.center_of_mass(q[k]))


def test_mass_matrix_columns_are_inverse_dynamics_differences(model):
    # M e_j = ID(q, 0, e_j) - ID(q, 0, 0): the recursive Newton-Euler route against the
    # composite rigid bodies.
    q, _, _ = states(model, 3, seed=2)
    n = model.dof
    for qk in q:
        m = model.mass_matrix(qk)
        zero = np.zeros(n)
        bias = model.inverse_dynamics(qk, zero, zero, gravity=GRAVITY)
        cols = model.inverse_dynamics(np.tile(qk, (n, 1)), np.zeros((n, n)), np.eye(n), gravity=GRAVITY) - bias
        scale = np.abs(m).max()
        assert np.abs(cols.T - m).max() <= 1e-12 * scale
        assert np.abs(m - m.T).max() <= 1e-14 * scale
        assert np.all(np.linalg.eigvalsh(m) > 0)


def test_forward_dynamics_inverts_inverse_dynamics(model):
    q, qd, qdd = states(model, 4, seed=3)
    tau = model.inverse_dynamics(q, qd, qdd, gravity=GRAVITY)
    back = model.forward_dynamics(q, qd, tau, gravity=GRAVITY)
    assert np.abs(back - qdd).max() <= 1e-9 * max(1.0, np.abs(qdd).max())


def test_frame_jacobian_is_the_derivative_of_frame_pose(model):
    # Central differences of the pose: linear rows from the origin, angular rows from
    # dR R^T (world axes).
    q, _, _ = states(model, 2, seed=4)
    h = 1e-6
    for frame in model.frames:
        for qk in q:
            jac = model.frame_jacobian(qk, frame)
            fd = np.zeros_like(jac)
            r0 = model.frame_pose(qk, frame)[:3, :3]
            for j in range(model.dof):
                dq = np.zeros(model.dof)
                dq[j] = h
                plus, minus = model.frame_pose(qk + dq, frame), model.frame_pose(qk - dq, frame)
                fd[:3, j] = (plus[:3, 3] - minus[:3, 3]) / (2 * h)
                w = (plus[:3, :3] - minus[:3, :3]) / (2 * h) @ r0.T
                fd[3:, j] = [w[2, 1], w[0, 2], w[1, 0]]
            assert np.abs(jac - fd).max() < 1e-7, frame


def test_frame_pose_is_a_rigid_transform(model):
    q, _, _ = states(model, 3, seed=5)
    poses = model.frame_pose(q, model.frames[-1])
    for t in poses:
        np.testing.assert_allclose(t[:3, :3] @ t[:3, :3].T, np.eye(3), atol=1e-14)
        np.testing.assert_array_equal(t[3], [0, 0, 0, 1])


def test_center_of_mass_gradient_gives_the_static_torques():
    # With gravity g, the static torque of joint j is -m_total g . (dc/dq_j): the centre of
    # mass Jacobian by differences against inverse dynamics.
    m = evasolve.Model(ROOT / "robots" / "arm7.urdf")
    q, _, _ = states(m, 2, seed=6)
    g = np.array(GRAVITY)
    h = 1e-6
    for qk in q:
        tau = m.inverse_dynamics(qk, np.zeros(m.dof), np.zeros(m.dof), gravity=g)
        for j in range(m.dof):
            dq = np.zeros(m.dof)
            dq[j] = h
            dc = (m.center_of_mass(qk + dq) - m.center_of_mass(qk - dq)) / (2 * h)
            assert tau[j] == pytest.approx(-m.total_mass * g @ dc, abs=1e-6)


def test_array_likes_and_views_are_taken():
    m = evasolve.Model(ROOT / "robots" / "arm7.urdf")
    q, qd, qdd = states(m, 6, seed=7)
    ref = m.inverse_dynamics(q[::2], qd[::2], qdd[::2])
    np.testing.assert_array_equal(ref, m.inverse_dynamics(q[::2].copy(), qd[::2].copy(), qdd[::2].copy()))
    single = qdd[0].astype(np.float32)
    np.testing.assert_array_equal(
        m.inverse_dynamics(q[0], qd[0], single.astype(np.float64)), m.inverse_dynamics(list(q[0]), tuple(qd[0]), single)
    )
    assert m.inverse_dynamics(np.zeros((0, 7)), np.zeros((0, 7)), np.zeros((0, 7))).shape == (0, 7)
    np.testing.assert_array_equal(m.center_of_mass(np.zeros(7, dtype=int)), m.center_of_mass(np.zeros(7)))


def test_inverse_dynamics_equals_the_command_line(tmp_path, cli):
    for urdf in ROBOTS:
        m = evasolve.Model(urdf)
        q, qd, qdd = states(m, 20, seed=8)
        motion = tmp_path / f"{urdf.stem}.csv"
        with open(motion, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow([f"{p}.{j}" for p in ("q", "qd", "qdd") for j in m.joint_names])
            for row in np.hstack([q, qd, qdd]):
                w.writerow([repr(float(x)) for x in row])
        out = tmp_path / f"{urdf.stem}_tau.csv"
        run = cli("dynamics", urdf, motion, "--gravity", ",".join(map(str, GRAVITY)), "-o", out)
        assert run.returncode == 0, run.stderr
        with open(out, newline="") as f:
            rows = list(csv.reader(f))
        cols = [rows[0].index(f"tau.{j}") for j in m.joint_names]
        tau = np.array([[float(r[c]) for c in cols] for r in rows[1:]])
        np.testing.assert_array_equal(m.inverse_dynamics(q, qd, qdd, gravity=GRAVITY), tau)
