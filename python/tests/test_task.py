"""Task and Solution against the command line: the same code runs, so the numbers are equal bit
for bit (trajectory.csv prints the shortest text that reads back to the same double)."""

import csv
import json

import numpy as np
import pytest

import evasolve
from conftest import ROOT, TASKS


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    values = np.array([[float(x) for x in row] for row in body])
    return header, values


@pytest.fixture(scope="module")
def solved(tmp_path_factory, cli):
    """Every bundled task, solved and verified by the command line and by the package."""
    out = {}
    for task in SOLVABLE:
        d = tmp_path_factory.mktemp(task.stem)
        run = cli("verify", task, "-o", d)
        assert run.returncode == 0, run.stderr
        s = evasolve.Task(task).solve()
        out[task.stem] = (d, s)
    return out


# Tasks with `optimize:` take seconds per solve: they are checked on a small arm below.
OPTIMIZED = [t for t in TASKS if "\noptimize:" in t.read_text()]
SOLVABLE = [t for t in TASKS if t not in OPTIMIZED]


def arm3(tmp_path):
    """A planar 3-link arm (0.4 m, 1 kg links, effort limits 6/4/2 N m) moving its hand by
    (-0.2, 0.1) m in 1 s under gravity, with the whole-motion optimisation of its one redundant
    direction."""
    parts = ['<?xml version="1.0"?>\n<robot name="arm3">\n  <link name="base"/>\n']
    inertial = (
        '<inertial><origin xyz="0.2 0 0"/><mass value="1"/>'
        '<inertia ixx="0.001" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>'
    )
    parent = "base"
    for i, effort in enumerate([6, 4, 2]):
        link, x = f"l{i + 1}", 0.0 if i == 0 else 0.4
        parts.append(
            f'  <link name="{link}">{inertial}</link>\n  <joint name="j{i + 1}" type="revolute">'
            f'<parent link="{parent}"/><child link="{link}"/><origin xyz="{x} 0 0"/><axis xyz="0 0 1"/>'
            f'<limit lower="-3" upper="3" effort="{effort}" velocity="0"/></joint>\n'
        )
        parent = link
    parts.append(
        f'  <link name="hand"/>\n  <joint name="tip" type="fixed"><parent link="{parent}"/>'
        '<child link="hand"/><origin xyz="0.4 0 0"/></joint>\n</robot>\n'
    )
    (tmp_path / "arm3.urdf").write_text("".join(parts))
    task = tmp_path / "arm3.yaml"
    task.write_text(
        "robot: arm3.urdf\nend_effector: hand\ngravity: [0, -9.81, 0]\nduration: 1\nrate: 50\nsubsteps: 4\n"
        "initial: { j1: 20 deg, j2: 40 deg, j3: 30 deg }\npath: { kind: line, by: [-0.2, 0.1, 0] }\n"
        "task_space: [x, y]\nredundancy: { method: min-norm }\n"
        "optimize: { objective: peak-share, knots: 4 }\n"
    )
    return task


def test_an_optimized_task_solves_as_the_command_line_solves_it(tmp_path, cli):
    assert OPTIMIZED, "no bundled task with optimize"
    task = arm3(tmp_path)
    run = cli("solve", task, "-o", tmp_path / "out", "--no-animation")
    assert run.returncode in (0, 1), run.stderr
    s = evasolve.Task(task).solve()
    header, values = read_csv(tmp_path / "out" / "trajectory.csv")
    assert s.columns == header
    np.testing.assert_array_equal(s.q, values[:, 1:4])
    np.testing.assert_array_equal(s.tau, values[:, [header.index(f"tau.j{i}") for i in (1, 2, 3)]])
    want = json.loads((tmp_path / "out" / "summary.json").read_text())["optimize"]
    got = s.optimization
    assert got is not None and s.summary["optimize"].keys() == want.keys()
    for k in want.keys() - {"seconds"}:
        assert got[k] == want[k], k
    # It bought something: the optimum's largest share is below the warm start's.
    assert got["optimised"]["largest_share"] < got["warm_start"]["largest_share"]
    # The diagnostics survive pickling, as the motion does.
    import pickle

    back = pickle.loads(pickle.dumps(s))
    assert back.optimization == got
    np.testing.assert_array_equal(back.q, s.q)
    assert evasolve.Task(SOLVABLE[0]).solve().optimization is None


@pytest.mark.parametrize("task", [t.stem for t in SOLVABLE])
def test_solution_equals_the_trajectory_csv_bit_for_bit(solved, task):
    d, s = solved[task]
    header, values = read_csv(d / "trajectory.csv")
    assert s.columns == header
    assert len(s) == values.shape[0]
    # The joints (a free base's six coordinates are the root.* columns, not joints).
    n = s.q.shape[1]
    assert header[1 : 1 + n] == ["q." + j for j in s.task.model.joint_names[-n:]]
    assert n == s.task.model.dof or any(c.startswith("root.") for c in header)
    assert s.q.shape == (len(s), n) and s.tau.shape == (len(s), n)
    np.testing.assert_array_equal(s.time, values[:, 0])
    np.testing.assert_array_equal(s.q, values[:, 1 : 1 + n])
    np.testing.assert_array_equal(s.qd, values[:, 1 + n : 1 + 2 * n])
    np.testing.assert_array_equal(s.qdd, values[:, 1 + 2 * n : 1 + 3 * n])
    np.testing.assert_array_equal(s.tau, values[:, 1 + 3 * n : 1 + 4 * n])
    for c, name in enumerate(header):
        np.testing.assert_array_equal(s[name], values[:, c], err_msg=name)


@pytest.mark.parametrize("task", [t.stem for t in SOLVABLE])
def test_summary_and_verification_equal_the_json_files(solved, task):
    d, s = solved[task]
    summary = json.loads((d / "summary.json").read_text())
    assert s.summary == summary
    assert s.verify() == json.loads((d / "verify.json").read_text())
    assert s.clearance == summary.get("clearance")
    assert s.optimization is None


def test_clearance_names_the_penetration_the_verdict_gives(solved):
    d, s = solved["spartan_circle"]
    c = s.clearance
    # The paper's payload overlaps the body: the smallest clearance is a penetration, and the
    # verdict's limiting item for that segment has the same depth.
    assert c["min_m"] < 0
    items = [i for i in s.summary["limiting"] if i["quantity"] == "clearance" and i["item"] == c["segment"]]
    assert items and items[0]["margin"] == pytest.approx(c["min_m"], rel=1e-12)
    assert s.verdict == "not_feasible" and not s.feasible


def test_verify_reports_every_check_with_its_value_and_verdict(solved):
    _, s = solved["payload_transfer"]
    v = s.verify()
    assert v["passed"] is True
    assert len(v["checks"]) == 4
    for c in v["checks"]:
        assert set(c) == {"name", "value", "tolerance", "unit", "ran", "not_run", "passed", "cause"}
        # Every check ran here (nothing is missing for forward dynamics), so each verdict is its
        # value against its tolerance.
        assert c["ran"] is True and c["not_run"] is None
        assert c["passed"] == (c["value"] <= c["tolerance"])


def test_solution_torques_are_the_models_inverse_dynamics(solved):
    # An independent route to the same torques: the Model's batched inverse dynamics on the
    # solved states and the task's gravity.
    _, s = solved["spartan_circle_ground"]
    t = s.task
    tau = t.model.inverse_dynamics(s.q, s.qd, s.qdd, gravity=t.gravity)
    assert np.abs(tau - s.tau).max() <= 1e-12 * np.abs(s.tau).max()


PAYLOAD = {
    "robot": "robots/astronaut_emu.urdf",
    "end_effector": "hand_com",
    "duration": 30,
    "rate": 100,
    "initial": {"ankle": "21 deg", "knee": "47 deg", "hip": "-52 deg", "shoulder": "44 deg", "elbow": "120 deg", "wrist": "-20 deg"},
    "path": {"kind": "line", "by": [0.15, 0.05, 0]},
    "task_space": ["x", "y", "rz"],
    "redundancy": {"method": "damped", "damping": 0.05, "threshold": 0.05, "posture": 0.2},
    "capacity": "robots/astronaut_emu.crew.yaml",
}


def test_from_dict_solves_as_the_file_does(in_root):
    text = (ROOT / "tasks" / "payload_transfer.yaml").read_text()
    assert "robot: ../robots/astronaut_emu.urdf" in text and "by: [0.15, 0.05, 0]" in text
    extra = {}
    for line in text.splitlines():
        key = line.split(":")[0]
        if line and not line.startswith((" ", "#")) and key not in PAYLOAD:
            extra[key] = line.split(":", 1)[1].strip()
    assert not extra, f"the dictionary misses keys of the file: {extra}"
    a = evasolve.Task("tasks/payload_transfer.yaml").solve()
    b = evasolve.Task.from_dict(PAYLOAD).solve()
    np.testing.assert_array_equal(a.q, b.q)
    np.testing.assert_array_equal(a.tau, b.tau)
    assert b.task.file == "<dict>" and b.task.name == "task"


def test_from_dict_takes_numpy_values_and_a_name(in_root):
    values = dict(PAYLOAD, name="heavier", duration=np.float64(3.0), rate=np.int64(50))
    values["path"] = {"kind": "line", "by": np.array([0.15, 0.05, 0.0])}
    t = evasolve.Task.from_dict(values)
    assert (t.name, t.duration, t.rate, t.samples) == ("heavier", 3.0, 50.0, 151)
    assert t.frame == "hand_com" and t.model.dof == 6


def test_to_pandas_has_the_csv_columns(solved):
    pd = pytest.importorskip("pandas")
    _, s = solved["arm7_turn_waypoints"]
    df = s.to_pandas()
    assert isinstance(df, pd.DataFrame)
    assert list(df.columns) == s.columns
    np.testing.assert_array_equal(df["tau.elbow"].to_numpy(), s["tau.elbow"])


def test_to_pandas_without_pandas_raises_a_clear_import_error(solved, monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "pandas", None)
    _, s = solved["arm7_turn_waypoints"]
    with pytest.raises(ImportError, match="needs pandas"):
        s.to_pandas()


def test_reprs_are_one_informative_line(solved):
    _, s = solved["payload_transfer"]
    t = s.task
    for text in (repr(s), repr(t), repr(t.model)):
        assert "\n" not in text and text.startswith("<evasolve.")
    assert "3001 samples" in repr(s) and "payload_transfer" in repr(t) and "6 dof" in repr(t.model)


def test_unknown_column_is_a_key_error_with_a_suggestion(solved):
    _, s = solved["payload_transfer"]
    with pytest.raises(KeyError, match="did you mean 'tau.knee'"):
        s["tau.kne"]
    assert "tau.knee" in s and "tau.kne" not in s


def test_with_values_equals_the_same_change_in_the_file(tmp_path, in_root):
    # The copy with dotted keys set solves as a task file with those values does.
    base = evasolve.Task("tasks/spartan_circle.yaml")
    varied = base.with_values({"path.radius": 0.05, "initial.elbow": "125 deg", "rate": 50})
    text = (ROOT / "tasks" / "spartan_circle.yaml").read_text()
    for old, new in (("radius: 0.075", "radius: 0.05"), ("elbow: 130 deg", "elbow: 125 deg"), ("rate: 100 ", "rate: 50 ")):
        assert old in text
        text = text.replace(old, new)
    changed = ROOT / "tasks" / "_with_values_check.yaml"
    changed.write_text(text)
    try:
        ref = evasolve.Task(changed).solve()
    finally:
        changed.unlink()
    s = varied.solve()
    assert varied.rate == 50 and base.rate == 100 and len(s) == 1001
    np.testing.assert_array_equal(s.q, ref.q)
    np.testing.assert_array_equal(s.tau, ref.tau)
    # The original is unchanged.
    np.testing.assert_array_equal(base.solve().q, evasolve.Task("tasks/spartan_circle.yaml").solve().q)


def test_with_values_refuses_bad_keys_and_values(in_root):
    base = evasolve.Task("tasks/spartan_circle.yaml")
    with pytest.raises(evasolve.InputError, match="unknown field `radiuss`"):
        base.with_values({"path.radiuss": 0.05})
    with pytest.raises(evasolve.InputError, match="a dotted key needs a name between dots"):
        base.with_values({"path..radius": 0.05})
    with pytest.raises(evasolve.InputError, match="duration"):
        base.with_values({"duration": -1})
    with pytest.raises(evasolve.InputError, match="NaN"):
        base.with_values({"rate": float("nan")})
    varied = evasolve.Task.from_dict(PAYLOAD).with_values({"duration": 3})
    assert varied.samples == 301 and varied.file == "<dict>"
