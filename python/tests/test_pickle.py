"""Pickling: Model, Task, Solution, SweepPlan and SweepTable come back equal in a process that
has none of the task's files (they travel in the bytes), and a Rust call lets other Python
threads run (the GIL is released)."""

import os
import pickle
import shutil
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import evasolve
from conftest import ROOT

ENVELOPE = ROOT / "tasks" / "spartan_circle_envelope.yaml"


def side_files_task(folder):
    """A task in `folder` that reads a robot, a crew file and a samples file beside it."""
    for name in ("astronaut_emu.urdf", "astronaut_emu.crew.yaml"):
        shutil.copy(ROOT / "robots" / name, folder / name)
    base = (ENVELOPE.read_text().replace("../robots/", "").replace("rate: 100", "rate: 20"))
    (folder / "circle.yaml").write_text(base)
    sol = evasolve.Task(str(folder / "circle.yaml")).solve()
    # The circle's own trace (its path error is below 1e-9 m) as a samples file.
    trace = zip(sol.time, sol["ee.x"], sol["ee.y"], sol["ee.z"])
    rows = ["time,x,y,z"] + [",".join(repr(float(v)) for v in row) for row in trace]
    (folder / "trace.csv").write_text("\n".join(rows) + "\n")
    text = base.replace(
        "path: { kind: circle, radius: 0.075, period: 20, plane: xy, direction: ccw }",
        "path: { kind: samples, file: trace.csv }",
    )
    assert "kind: samples" in text
    (folder / "trace.yaml").write_text(text)
    return folder / "trace.yaml"


def in_other_process(payload, code):
    """Runs `code` in a fresh Python in an empty folder with `payload` (pickled) as `obj`;
    returns what it prints."""
    empty = ROOT / "target" / "pickle_empty"
    empty.mkdir(parents=True, exist_ok=True)
    script = "import pickle, sys\nobj = pickle.loads(sys.stdin.buffer.read())\n" + code
    out = subprocess.run(
        [sys.executable, "-c", script], input=payload, cwd=empty, capture_output=True, check=False
    )
    assert out.returncode == 0, out.stderr.decode()
    return out.stdout.decode()


def test_objects_travel_with_their_files(tmp_path):
    path = side_files_task(tmp_path)
    task = evasolve.Task(str(path))
    sol = task.solve()
    model = evasolve.Model(str(tmp_path / "astronaut_emu.urdf"))
    plan = evasolve.SweepPlan(str(path), {"gravity.1": "0,-1.62,-9.81"})
    payload = pickle.dumps((model, task, sol, task.model, plan))
    expected = (sol.tau.tobytes().hex(), sol.summary["max_path_error"])
    shutil.rmtree(tmp_path)
    code = (
        "model, task, sol, tmodel, plan = obj\n"
        "again = task.solve()\n"
        "assert (again.tau == sol.tau).all() and (again.q == sol.q).all()\n"
        "assert again.summary == sol.summary, (again.summary, sol.summary)\n"
        "print(sol.tau.tobytes().hex())\n"
        "print(repr(sol.summary['max_path_error']))\n"
        "print(model.dof, tmodel.total_mass > model.total_mass - 1e-9, plan.variants)\n"
        "print(len(plan.solve([0, 1, 2])))\n"
    )
    lines = in_other_process(payload, code).splitlines()
    assert lines[0] == expected[0]
    assert float(lines[1]) == expected[1]
    assert lines[2] == f"{model.dof} True 3"
    assert int(lines[3]) > 100


def test_pickled_objects_equal_the_originals():
    task = evasolve.Task(str(ROOT / "tasks" / "spartan_circle_300kg.yaml"))
    back = pickle.loads(pickle.dumps(task))
    assert back.model.total_mass == task.model.total_mass
    assert back.q0 == task.q0 and back.duration == task.duration and back.name == task.name
    model = evasolve.Model(str(ROOT / "robots" / "astronaut_emu.urdf"))
    m2 = pickle.loads(pickle.dumps(model))
    q = np.linspace(-0.3, 0.4, model.dof)
    assert np.array_equal(m2.mass_matrix(q), model.mass_matrix(q))
    assert m2.file == model.file and repr(m2) == repr(model)
    sol = task.solve()
    s2 = pickle.loads(pickle.dumps(sol))
    for name in sol.columns:
        assert np.array_equal(s2[name], sol[name]), name
    assert s2.verify()["passed"] == sol.verify()["passed"]
    table = evasolve.sweep(str(ENVELOPE), {"path.period": "14..16:3"})
    t2 = pickle.loads(pickle.dumps(table))
    assert type(t2) is evasolve.SweepTable and t2.equals(table) and t2.csv == table.csv


def test_bad_state_is_an_input_error():
    with pytest.raises(evasolve.InputError, match="not the bytes of an evasolve object"):
        evasolve.Task._from_state(b"garbage")
    _, (state,) = evasolve.Model(str(ROOT / "robots" / "astronaut_emu.urdf")).__reduce__()
    with pytest.raises(evasolve.InputError, match="the model state: (cut short|a count of .* more than the bytes left)"):
        evasolve.Model._from_state(state[:-40])
    with pytest.raises(evasolve.InputError, match="the task state"):
        evasolve.Task._from_state(state)


def overlap(a, b):
    """The time two lists of (start, stop) intervals, each disjoint, have in common."""
    return sum(max(0.0, min(e1, e2) - max(s1, s2)) for s1, e1 in a for s2, e2 in b)


def two_threads(call, repeats=3, rounds=3):
    """The wall time of `call` made `repeats` times on each of two threads over `2 repeats` times
    on one thread, best of `rounds` tries, and, for that try, the share of the calls' time that
    the two threads spent inside calls at once (each call timed on its own)."""
    best, shared = float("inf"), 0.0
    for _ in range(rounds):
        start = time.perf_counter()
        for _ in range(2 * repeats):
            call()
        one = time.perf_counter() - start
        spans = [[], []]

        def timed(k):
            for _ in range(repeats):
                t0 = time.perf_counter()
                call()
                spans[k].append((t0, time.perf_counter()))

        threads = [threading.Thread(target=timed, args=(k,)) for k in range(2)]
        start = time.perf_counter()
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        two = time.perf_counter() - start
        busy = min(sum(e - s for s, e in spans[k]) for k in range(2))
        if two / one < best:
            best, shared = two / one, overlap(spans[0], spans[1]) / busy
        if best <= 0.65:
            break
    return best, shared


def test_two_threads_solve_faster_than_one():
    """Two threads solving at once take at most 0.65 of the time one takes for the same work
    (best of three tries). On a machine whose other load leaves less than two cores free, the
    wall time cannot show it, and the check is that the two threads were inside solves at the
    same time for more than half of it: each thread stamps the time, with the GIL, before and
    after each solve, so with the GIL held through a solve two such spans could not overlap."""
    if (os.cpu_count() or 1) < 2:
        pytest.skip("one core: two threads cannot run at once")
    task = evasolve.Task(str(ENVELOPE))
    best, shared = two_threads(task.solve)
    print(f"two threads: {best:.2f} of one thread's wall time, inside their solves together {shared:.0%}")
    if best > 0.65:
        load = os.getloadavg()[0]
        assert load > (os.cpu_count() or 1) - 1.5, f"ratio {best:.2f} on an idle machine (load {load:.1f})"
        print(f"the machine is loaded ({load:.1f}): checking the overlap instead")
        assert shared > 0.5, shared
