"""evasolve.sweep on real engines: a Dask LocalCluster of worker processes (the rows pickled
there and back) and of worker threads (the GIL released), a worker killed mid-sweep, Ray as a
single-node cluster, a ProcessPoolExecutor, each against the command line's files byte for
byte; and the bad inputs refused before anything is submitted."""

import os
import signal
import threading
import time
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor

import pandas as pd
import pytest

import evasolve
from conftest import ROOT

# The paper's circle from inside every joint range, judged against the crew's strength:
# 20 periods x 10 radii = 200 variants (the fast circles beyond the crew's strength, those of
# more than half a metre out of reach: error rows).
PAPER = "tasks/spartan_circle_envelope.yaml"
VARY = {"path.period": "6..25:20", "path.radius": "0.05..0.95:10"}
FLAGS = ["--vary", "path.period=6..25:20", "--vary", "path.radius=0.05..0.95:10"]
# A smaller grid for the timing and failure tests.
SMALL = {"path.period": "10..25:16", "path.radius": "0.05,0.1,0.15"}
SMALL_FLAGS = ["--vary", "path.period=10..25:16", "--vary", "path.radius=0.05,0.1,0.15"]


def need(module):
    """`module` imported; in CI (where the extras are installed) missing it is a failure."""
    if os.environ.get("CI"):
        return __import__(module)
    return pytest.importorskip(module, reason=f"{module} is not installed (pip install ./python[dask])")


distributed = need("distributed")


def cli_files(cli, flags, out):
    """`evasolve sweep` of the paper's task on two threads: its sweep.csv and sweep.json."""
    run = cli("sweep", PAPER, *flags, "-o", out, "--jobs", "2")
    assert run.returncode == 0, run.stderr
    return (ROOT / out / "sweep.csv").read_bytes(), (ROOT / out / "sweep.json").read_bytes()


@pytest.fixture(scope="module")
def reference(cli):
    return cli_files(cli, FLAGS, "target/cluster_tests/cli")


@pytest.fixture(scope="module")
def small_reference(cli):
    return cli_files(cli, SMALL_FLAGS, "target/cluster_tests/cli_small")


def same_files(table, expected, folder):
    """`table.to_csv(folder)` writes exactly the command line's two files."""
    table.to_csv(folder)
    assert (folder / "sweep.csv").read_bytes() == expected[0]
    assert (folder / "sweep.json").read_bytes() == expected[1]


def cluster(n, processes):
    return distributed.LocalCluster(
        n_workers=n, threads_per_worker=1, processes=processes, dashboard_address=None, silence_logs=40
    )


def test_worker_processes_give_the_command_lines_files(in_root, reference, tmp_path):
    with cluster(2, True) as c, distributed.Client(c) as client:
        with distributed.get_task_stream(client) as stream:
            table = evasolve.sweep(PAPER, VARY, client=client, progress=True)
    assert len({t["worker"] for t in stream.data}) == 2, "both worker processes solved chunks"
    assert len(table) == 200 and list(table["variant"]) == list(range(200))
    assert set(table["status"]) == {"ok", "error"}, "some variants fail, as the CLI's do"
    assert table["feasible"].eq(True).any() and table["feasible"].eq(False).any()
    same_files(table, reference, tmp_path)
    cli_table = pd.read_csv(ROOT / "target/cluster_tests/cli/sweep.csv", keep_default_na=False,
                            na_values=[""], **evasolve._sweep._EXACT)
    pd.testing.assert_frame_equal(pd.DataFrame(table), cli_table, check_exact=True)
    assert list(table.columns) == reference[0].decode().splitlines()[0].split(",")


def timed_sweep(workers):
    """The table, the wall time and, over the chunks' compute spans on different workers, the
    share of the busiest-but-one worker's time spent computing at once with another."""
    with cluster(workers, False) as c, distributed.Client(c) as client:
        with distributed.get_task_stream(client) as stream:
            start = time.perf_counter()
            table = evasolve.sweep(PAPER, SMALL, client=client)
            wall = time.perf_counter() - start
    spans = {}
    for task in stream.data:
        for s in task["startstops"]:
            if s["action"] == "compute":
                spans.setdefault(task["worker"], []).append((s["start"], s["stop"]))
    shared = 0.0
    if len(spans) == 2:
        a, b = spans.values()
        common = sum(max(0.0, min(e1, e2) - max(s1, s2)) for s1, e1 in a for s2, e2 in b)
        shared = common / min(sum(e - s for s, e in v) for v in (a, b))
    return table, wall, shared


def test_worker_threads_run_at_once(in_root, small_reference, tmp_path):
    """Two worker threads in one process take at most 0.65 of one thread's wall time (best of
    three tries). Where the machine's other load leaves less than two cores, the wall time
    cannot show it, and the check is that the two workers computed chunks at the same time for
    more than half of their time: the scheduler's compute spans are stamped with the GIL, so
    with the GIL held through a chunk two of them could not overlap."""
    best = (float("inf"), 0.0)
    for _ in range(3):
        one, t1, _ = timed_sweep(1)
        two, t2, shared = timed_sweep(2)
        same_files(one, small_reference, tmp_path / "one")
        same_files(two, small_reference, tmp_path / "two")
        best = min(best, (t2 / t1, shared))
        if best[0] <= 0.65:
            break
    ratio, shared = best
    print(f"2 threads: {ratio:.2f} of 1 thread's wall time, computing at once {shared:.0%} of the time")
    if ratio > 0.65:
        load = os.getloadavg()[0]
        assert load > (os.cpu_count() or 1) - 1.5, f"ratio {ratio:.2f} on an idle machine (load {load:.1f})"
        assert shared > 0.5, f"ratio {ratio:.2f} under load {load:.1f}, and chunks at once only {shared:.0%}"


def test_a_killed_worker_loses_only_its_chunk(in_root, small_reference, tmp_path):
    killed = {}
    with cluster(2, True) as c, distributed.Client(c) as client:
        pids = client.run(os.getpid)
        victim = sorted(pids)[0]

        def kill_when_busy():
            deadline = time.time() + 60
            while time.time() < deadline and not killed:
                if client.processing().get(victim):
                    os.kill(pids[victim], signal.SIGKILL)
                    killed["at"] = time.time()
                    return
                time.sleep(0.01)

        killer = threading.Thread(target=kill_when_busy)
        killer.start()
        table = evasolve.sweep(PAPER, SMALL, client=client, chunk=3)
        done = time.time()
        killer.join()
        after = client.run(os.getpid)
    assert "at" in killed and killed["at"] < done, "the worker was killed while the sweep ran"
    assert pids[victim] not in after.values(), "the killed worker is gone"
    same_files(table, small_reference, tmp_path)


def test_a_process_pool_gives_the_same_files(in_root, small_reference, tmp_path):
    with ProcessPoolExecutor(2) as pool:
        table = evasolve.sweep(PAPER, SMALL, executor=pool, chunk=7)
    same_files(table, small_reference, tmp_path)


def test_ray_single_node(in_root, small_reference, tmp_path):
    try:
        import ray
    except ImportError:
        pytest.skip("ray's wheel is not installed on this machine (pip install ./python[ray]): Ray not tested")
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False, configure_logging=False)
    try:
        table = evasolve.sweep(PAPER, SMALL, executor=evasolve.RayExecutor())
    finally:
        ray.shutdown()
    same_files(table, small_reference, tmp_path)


class Recorder(ThreadPoolExecutor):
    """An executor that counts what is submitted to it."""

    submitted = 0

    def submit(self, *args, **kwargs):
        Recorder.submitted += 1
        return super().submit(*args, **kwargs)


def test_bad_input_is_refused_before_anything_is_submitted(in_root):
    with Recorder(1) as pool:
        with pytest.raises(evasolve.InputError, match=r"vary\['path.period'\]: a value of type function"):
            evasolve.sweep(PAPER, {"path.period": lambda: 1}, executor=pool)
        with pytest.raises(evasolve.InputError, match=r"vary\['path.period'\]\[1\]: a value of type lock"):
            evasolve.sweep(PAPER, {"path.period": [10.0, threading.Lock()]}, executor=pool)
        with pytest.raises(evasolve.InputError, match="did you mean 'path.period'"):
            evasolve.sweep(PAPER, {"path.perod": "10..20:3"}, executor=pool)
        with pytest.raises(ValueError, match="chunk=0"):
            evasolve.sweep(PAPER, SMALL, executor=pool, chunk=0)
    assert Recorder.submitted == 0
    with pytest.raises(RuntimeError, match="shut down"):
        evasolve.sweep(PAPER, SMALL, executor=pool)
    with cluster(1, False) as c:
        client = distributed.Client(c)
        client.close()
        with pytest.raises(RuntimeError, match="the Dask client is closed"):
            evasolve.sweep(PAPER, SMALL, client=client)
    with pytest.raises(TypeError, match="dask.distributed.Client"):
        evasolve.sweep(PAPER, SMALL, client=ThreadPoolExecutor(1))
    with pytest.raises(ValueError, match="not both"):
        evasolve.sweep(PAPER, SMALL, client=object(), executor=object())
