"""Throughput of evasolve.sweep on a 2-worker Dask LocalCluster against `evasolve sweep --jobs 2`,
measured in one run on the same grid (README "Scale on paper"), and the figures the chunk size
comes from: the per-variant cost on one thread and the per-chunk overhead of the cluster.

    python python/benchmarks/cluster_throughput.py [--variants 1000] [--rounds 2]

Run from the repository root after `cargo build --release` and `pip install ./python[dask]`.
The CLI and the cluster take turns, `--rounds` times each; each side's best round is reported,
so a burst of other load on the machine hits both alike. The cluster is started before the
clock starts (a cluster is started once for many sweeps); the pilot variants the client times,
the chunking, the pickling and the gathering are inside the clock.
"""

import argparse
import os
import subprocess
import tempfile
import time
from pathlib import Path

import evasolve

ROOT = Path(__file__).resolve().parents[2]
CLI = Path(os.environ.get("EVASOLVE_BIN", ROOT / "target" / "release" / "evasolve"))
TASK = "tasks/spartan_circle_envelope.yaml"


def grid(n):
    """About `n` variants of the envelope task, every one solvable: periods x radii."""
    radii = 20 if n >= 100 else max(1, n // 5)
    periods = max(1, n // radii)
    return {"path.period": f"10..25:{periods}", "path.radius": f"0.05..0.15:{radii}"}, periods * radii


def cli_seconds(vary, jobs, out):
    flags = [a for k, v in vary.items() for a in ("--vary", f"{k}={v}")]
    start = time.perf_counter()
    subprocess.run([str(CLI), "sweep", TASK, *flags, "-o", out, "--jobs", str(jobs)], cwd=ROOT, check=True,
                   capture_output=True)
    return time.perf_counter() - start


def cluster_seconds(client, vary, chunk="auto"):
    start = time.perf_counter()
    table = evasolve.sweep(TASK, vary, client=client, chunk=chunk)
    return time.perf_counter() - start, table


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--variants", type=int, default=1000)
    ap.add_argument("--rounds", type=int, default=2)
    args = ap.parse_args()
    os.chdir(ROOT)
    vary, n = grid(args.variants)
    from distributed import Client, LocalCluster

    with tempfile.TemporaryDirectory() as tmp, \
            LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        cli, dask = [], []
        for _ in range(args.rounds):
            cli.append(cli_seconds(vary, 2, f"{tmp}/cli"))
            seconds, table = cluster_seconds(client, vary)
            dask.append(seconds)
        same = table.csv.encode() == Path(f"{tmp}/cli/sweep.csv").read_bytes()
        one = cli_seconds(vary, 1, f"{tmp}/one")
        small, m = grid(200)
        per_chunk, _ = cluster_seconds(client, small, chunk=1)
        auto, _ = cluster_seconds(client, small)
    t_cli, t_dask = min(cli), min(dask)
    per_variant = one / n
    # With chunk=1 each of the m variants is a chunk; the two workers share them, so a chunk's
    # overhead is the extra wall time over the auto-chunked run, times 2 workers, over m chunks.
    overhead = max(0.0, 2 * (per_chunk - auto) / m)
    print(f"grid: {n} variants of {TASK} ({' x '.join(vary.values())})")
    print(f"evasolve sweep --jobs 2: {t_cli:.2f} s ({n / t_cli:.0f} variants/s), rounds {['%.2f' % t for t in cli]}")
    print(f"LocalCluster 2 workers:  {t_dask:.2f} s ({n / t_dask:.0f} variants/s), rounds {['%.2f' % t for t in dask]}")
    print(f"ratio (cluster throughput / CLI throughput): {t_cli / t_dask:.2f}; sweep.csv identical: {same}")
    print(f"per variant, one thread (CLI --jobs 1): {per_variant * 1e3:.1f} ms")
    print(f"per chunk on the cluster (chunk=1 against auto, {m} variants): {overhead * 1e3:.1f} ms")


if __name__ == "__main__":
    main()
