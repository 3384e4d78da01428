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
    state = pickle.dumps(evasolve.Model(str(ROOT / "robots" / "astronaut_emu.urdf")))
    with pytest.raises(evasolve.InputError, match="cut short"):
        pickle.loads(state[:-40] + state[-2:])


def _spin_while(busy):
    """Counts Python iterations while `busy` is set."""
    n = 0
    while busy.is_set():
        n += 1
    return n


def test_a_solve_releases_the_gil():
    """While one thread is inside task.solve(), another runs Python: with the GIL held it
    could not (its count would be 0, whatever the machine's load)."""
    task = evasolve.Task(str(ENVELOPE))
    busy, counts = threading.Event(), []
    busy.set()
    spinner = threading.Thread(target=lambda: counts.append(_spin_while(busy)))
    old = sys.getswitchinterval()
    sys.setswitchinterval(10.0)  # with the GIL held, the spinner would wait out the whole solve
    try:
        spinner.start()
        time.sleep(0.05)
        start = time.perf_counter()
        for _ in range(3):
            task.solve()
        solve_seconds = time.perf_counter() - start
    finally:
        busy.clear()
        spinner.join()
        sys.setswitchinterval(old)
    assert solve_seconds < 10.0
    assert counts[0] > 1000, counts


def two_thread_ratio(work, rounds=3):
    """The wall time of `work` run twice on two threads over twice on one thread, best of
    `rounds` tries, and the CPU seconds the process used per wall second on two threads."""
    best, overlap = float("inf"), 0.0
    for _ in range(rounds):
        start = time.perf_counter()
        work()
        work()
        one = time.perf_counter() - start
        threads = [threading.Thread(target=work) for _ in range(2)]
        start, cpu = time.perf_counter(), time.process_time()
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        two = time.perf_counter() - start
        ratio, used = two / one, (time.process_time() - cpu) / two
        if ratio < best:
            best, overlap = ratio, used
        if best <= 0.65:
            break
    return best, overlap


def test_two_threads_solve_faster_than_one():
    """Two threads solving at once take at most 0.65 of the time one takes for the same work
    (best of three tries); on a machine whose other load leaves less than two cores free, the
    process's CPU time per wall second on two threads (above 1 only when both threads ran at
    once, which the GIL forbids) stands in for the wall time, saying so."""
    if (os.cpu_count() or 1) < 2:
        pytest.skip("one core: two threads cannot run at once")
    task = evasolve.Task(str(ENVELOPE))
    best, overlap = two_thread_ratio(lambda: [task.solve() for _ in range(4)])
    print(f"two threads: {best:.2f} of one thread's wall time, {overlap:.2f} CPU s per s")
    if best > 0.65:
        load = os.getloadavg()[0]
        assert load > (os.cpu_count() or 1) - 1.5, f"ratio {best:.2f} on an idle machine (load {load:.1f})"
        print(f"the machine is loaded ({load:.1f}): checking the CPU overlap instead")
        assert overlap > 1.2, overlap
