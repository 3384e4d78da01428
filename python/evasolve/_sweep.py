"""evasolve.sweep: every variant of a task file over a grid of keys, here on every core or on a
Dask cluster or any concurrent.futures executor (Ray's through evasolve.RayExecutor), with the
same rows, the same table and the same files as `evasolve sweep`."""

import concurrent.futures
import io
import json
import math
import os
import time

import pandas

from . import _native

#: The wall time a chunk of variants is sized to take on a worker, by default (s).
CHUNK_SECONDS = 1.0
#: Chunks per worker at least, so that the last chunks do not leave workers idle.
CHUNKS_PER_WORKER = 4
#: Variants the client solves first to time one (their rows are kept).
PILOT = 2

# pandas reads every number back exactly: by default from pandas 3 on, with "round_trip" before.
_EXACT = {} if int(pandas.__version__.split(".")[0]) >= 3 else {"float_precision": "round_trip"}

# The keys of the dictionary `sweep` returned before it returned a table, still answered.
_ARRAYS = ("keys", "joints", "values", "ok", "peak_tau", "peak_effort", "peak_capacity", "effort_margin_pct")


class SweepTable(pandas.DataFrame):
    """The rows of a sweep: a pandas DataFrame with the columns of `sweep.csv`, in variant
    order, as `pandas.read_csv` reads the file `evasolve sweep` writes (numbers exact, empty
    fields NaN). `to_csv(folder)` writes `sweep.csv` and `sweep.json` byte for byte as
    `evasolve sweep` does; a frame derived from it is a plain DataFrame."""

    _metadata = ["_evasolve_files"]

    @property
    def _constructor(self):
        return pandas.DataFrame

    @property
    def csv(self):
        """The text of `sweep.csv`."""
        return self._evasolve_files[0]

    @property
    def meta(self):
        """The content of `sweep.json`: task, hash, keys, values, units, joints, counts,
        warnings."""
        return json.loads(self._evasolve_files[1])

    def to_csv(self, path_or_buf=None, *args, **kwargs):
        """With a folder: writes `sweep.csv` and `sweep.json` there (made when missing), both
        or neither, the bytes `evasolve sweep` writes. With a path ending in `.csv`: that file
        alone. With nothing: returns the CSV text. With any other argument: pandas' own
        `DataFrame.to_csv`."""
        if args or kwargs or (path_or_buf is not None and not isinstance(path_or_buf, (str, os.PathLike))):
            return pandas.DataFrame.to_csv(self, path_or_buf, *args, **kwargs)
        csv, meta = self._evasolve_files
        if path_or_buf is None:
            return csv
        path = os.fspath(path_or_buf)
        if path.endswith(".csv") and not os.path.isdir(path):
            folder = os.path.dirname(path) or "."
            os.makedirs(folder, exist_ok=True)
            with open(path + ".part", "w", encoding="utf-8", newline="") as f:
                f.write(csv)
            os.replace(path + ".part", path)
            return None
        _native.write_sweep(path, csv, meta)
        return None

    def __getitem__(self, key):
        if isinstance(key, str) and key in _ARRAYS and key not in self.columns:
            return _array(self, key)
        return super().__getitem__(key)


SweepTable.__module__ = "evasolve"


def _array(table, key):
    """The arrays of the dictionary `sweep` returned before it returned a table."""
    meta = table.meta
    if key in ("keys", "joints"):
        return list(meta[key])
    if key == "values":
        return {k: table[k].to_numpy(dtype=float) for k in meta["keys"]}
    if key == "ok":
        return (table["status"] == "ok").to_numpy()
    columns = [f"{key}.{j}" for j in meta["joints"]]
    return table[columns].to_numpy(dtype=float)


def _frame(csv, meta):
    """The table of a sweep's two files."""
    frame = pandas.read_csv(io.StringIO(csv), keep_default_na=False, na_values=[""], **_EXACT)
    table = SweepTable(frame)
    object.__setattr__(table, "_evasolve_files", (csv, meta))
    return table


def read_sweep(folder):
    """The table of the sweep in `folder` (its `sweep.csv` and `sweep.json`, as `evasolve sweep`
    or `to_csv` wrote them)."""
    folder = os.fspath(folder)
    with open(os.path.join(folder, "sweep.csv"), encoding="utf-8", newline="") as f:
        csv = f.read()
    with open(os.path.join(folder, "sweep.json"), encoding="utf-8", newline="") as f:
        meta = f.read()
    return _frame(csv, meta)


def sweep_merge(folders, output):
    """`evasolve sweep-merge`: joins the shard folders `folders` (of `evasolve sweep --shard K/N`)
    into `output`'s `sweep.csv` and `sweep.json`, refused when they are of different sweeps or
    one is missing, and returns the whole sweep's table."""
    if isinstance(folders, (str, os.PathLike)):
        raise TypeError("sweep_merge takes a list of shard folders, not one path")
    csv, meta = _native.sweep_merge([os.fspath(f) for f in folders], os.fspath(output))
    return _frame(csv, meta)


def _dask_client(client):
    """`client` checked: a dask.distributed Client that is running."""
    if not (hasattr(client, "submit") and hasattr(client, "nthreads")):
        raise TypeError(
            f"client= takes a dask.distributed.Client, not a {type(client).__name__} "
            "(pass a concurrent.futures executor as executor=)"
        )
    status = getattr(client, "status", "running")
    if status != "running":
        raise RuntimeError(f"the Dask client is {status}, not running: open a new Client before sweeping")
    if getattr(client, "asynchronous", False):
        raise RuntimeError("the Dask client is asynchronous: evasolve.sweep needs a synchronous Client")
    return client


def _executor(executor):
    """`executor` checked: a concurrent.futures executor that is not shut down."""
    if not callable(getattr(executor, "submit", None)):
        raise TypeError(f"executor= takes a concurrent.futures.Executor, not a {type(executor).__name__}")
    for flag in ("_shutdown", "_shutdown_thread", "_broken", "_closed"):
        if getattr(executor, flag, False):
            raise RuntimeError(f"the executor {type(executor).__name__} is shut down or broken: make a new one")
    return executor


def _workers(client, executor):
    """How many workers the engine has (at least 1)."""
    if client is not None:
        return max(1, sum(client.nthreads().values()))
    return max(1, int(getattr(executor, "_max_workers", 0) or getattr(executor, "workers", 0) or os.cpu_count() or 1))


def _solve_chunk(plan, variants):
    """A worker's job: the rows of `variants` as bytes."""
    return plan.solve(variants)


def _chunks(total, start, size):
    """Contiguous chunks of `size` variants from `start` on (contiguous, so that a strength swept
    fastest reuses its motion)."""
    return [list(range(a, min(a + size, total))) for a in range(start, total, size)]


def _chunk_size(plan, chunk, chunk_seconds, workers, pilot_seconds, pilot):
    """The variants per chunk: `chunk` when given, else what takes `chunk_seconds` at the
    pilot's pace, no more than leaves `CHUNKS_PER_WORKER` chunks per worker."""
    left = plan.variants - pilot
    if chunk != "auto":
        if isinstance(chunk, bool) or not isinstance(chunk, int) or chunk < 1:
            raise ValueError(f"chunk={chunk!r}: give a whole number of variants of at least 1, or 'auto'")
        return chunk
    per_variant = pilot_seconds / max(pilot, 1)
    by_time = int(chunk_seconds / per_variant) if per_variant > 0 else left
    balanced = math.ceil(left / (CHUNKS_PER_WORKER * workers)) if left > 0 else 1
    return max(1, min(by_time, balanced))


class _Bar:
    """A tqdm bar over the variants, or nothing."""

    def __init__(self, total, on):
        self.bar = None
        if on:
            try:
                from tqdm.auto import tqdm
            except ImportError as e:
                raise ImportError("progress=True needs tqdm: pip install tqdm") from e
            self.bar = tqdm(total=total, unit="variant", desc="evasolve sweep")

    def add(self, n):
        if self.bar is not None:
            self.bar.update(n)

    def close(self):
        if self.bar is not None:
            self.bar.close()


def _gather_dask(client, plan, chunks, bar, retries):
    """Submits `chunks` to the Dask `client`; a chunk on a worker that dies is run again by the
    scheduler (up to its `allowed-failures`), and one that raised is resubmitted `retries`
    times."""
    from distributed import as_completed

    futures = {}
    for c in chunks:
        f = client.submit(_solve_chunk, plan, c, pure=False, retries=retries)
        futures[f] = c
    parts = []
    try:
        for f in as_completed(list(futures)):
            parts.append(f.result())
            bar.add(len(futures[f]))
    except BaseException:
        client.cancel(list(futures))
        raise
    return parts


def _gather_executor(executor, plan, chunks, bar, retries):
    """Submits `chunks` to `executor`, resubmitting a chunk that failed up to `retries` times."""
    pending = {executor.submit(_solve_chunk, plan, c): (c, 0) for c in chunks}
    parts = []
    try:
        while pending:
            done, _ = concurrent.futures.wait(pending, return_when=concurrent.futures.FIRST_COMPLETED)
            for f in done:
                c, tries = pending.pop(f)
                try:
                    parts.append(f.result())
                    bar.add(len(c))
                except (_native.Error, TypeError, ValueError):
                    raise
                except Exception:
                    if tries >= retries:
                        raise
                    pending[executor.submit(_solve_chunk, plan, c)] = (c, tries + 1)
    except BaseException:
        for f in pending:
            f.cancel()
        raise
    return parts


def sweep(task, vary, jobs=0, *, client=None, executor=None, chunk="auto", chunk_seconds=CHUNK_SECONDS,
          progress=False, retries=3):
    """Solves every variant of the task file `task` over the grid of `vary` as `evasolve sweep`
    does, and returns its table (`SweepTable`, a pandas DataFrame with the columns of
    `sweep.csv` in variant order; `.to_csv(folder)` writes the command line's files byte for
    byte).

    `vary` maps dotted keys to ranges as the command line writes them (`"15..25:11"`,
    `"40deg..50deg:3"`, `"1..100:5:log"`, `"0.05,0.1"`) or to sequences of SI numbers; the last
    key varies fastest. Without `client` or `executor` the variants run here on `jobs` threads
    (0: one per core), without the GIL. With a `dask.distributed.Client` (`client=`) or a
    `concurrent.futures.Executor` (`executor=`, e.g. `evasolve.RayExecutor()`), the grid is cut
    into chunks of contiguous variants, each sized to take about `chunk_seconds` (timed on the
    first `PILOT` variants, which the client solves) or of `chunk` variants, which are
    submitted, gathered and put in variant order. A chunk lost with its worker is run again.
    `progress=True` shows a tqdm bar. Bad keys, ranges or engines raise before anything is
    submitted; a variant that fails is a row with status `error` and its message.
    """
    if client is not None and executor is not None:
        raise ValueError("give client= (Dask) or executor= (concurrent.futures), not both")
    if client is not None:
        _dask_client(client)
    if executor is not None:
        _executor(executor)
    if isinstance(task, _native.Task):
        raise TypeError("sweep takes the task file's path (the sweep reads it once), not a Task object")
    if not isinstance(vary, dict):
        raise TypeError(f"vary must be a dict of keys to ranges, not a {type(vary).__name__}")
    if isinstance(retries, bool) or not isinstance(retries, int) or retries < 0:
        raise ValueError(f"retries={retries!r}: give a whole number of at least 0")
    if not (isinstance(chunk_seconds, (int, float)) and chunk_seconds > 0):
        raise ValueError(f"chunk_seconds={chunk_seconds!r}: give a positive number of seconds")
    plan = _native.SweepPlan(os.fspath(task), vary)
    if client is None and executor is None:
        return _frame(*plan.run(jobs))
    return _frame(*_distributed(plan, client, executor, chunk, chunk_seconds, progress, retries))


def _distributed(plan, client, executor, chunk, chunk_seconds, progress, retries):
    """The two files of `plan` solved in chunks on `client` or `executor`."""
    if chunk != "auto":
        _chunk_size(plan, chunk, chunk_seconds, 1, 0.0, 0)
    pilot = min(PILOT, plan.variants) if chunk == "auto" else 0
    bar = _Bar(plan.variants, progress)
    try:
        parts = []
        start = time.perf_counter()
        if pilot:
            parts.append(plan.solve(list(range(pilot))))
            bar.add(pilot)
        size = _chunk_size(plan, chunk, chunk_seconds, _workers(client, executor), time.perf_counter() - start, pilot)
        chunks = _chunks(plan.variants, pilot, size)
        if client is not None:
            parts += _gather_dask(client, plan, chunks, bar, retries)
        else:
            parts += _gather_executor(executor, plan, chunks, bar, retries)
    finally:
        bar.close()
    return plan.files(parts)


class RayExecutor(concurrent.futures.Executor):
    """A concurrent.futures executor over Ray tasks, for `evasolve.sweep(..., executor=)`:
    each `submit` is a Ray task (its `options`, e.g. `num_cpus=1`, `max_retries=3`), so Ray runs a
    chunk again when its worker dies. Call `ray.init(...)` first (or let Ray start a local
    cluster on first use)."""

    def __init__(self, **options):
        import ray

        self._ray = ray
        self._options = {"num_cpus": 1, "max_retries": 3, **options}
        self._remote = {}
        self._closed = False

    def submit(self, fn, /, *args, **kwargs):
        if self._closed:
            raise RuntimeError("the RayExecutor is shut down")
        remote = self._remote.get(fn)
        if remote is None:
            remote = self._remote[fn] = self._ray.remote(**self._options)(fn)
        return remote.remote(*args, **kwargs).future()

    def shutdown(self, wait=True, *, cancel_futures=False):
        self._closed = True
