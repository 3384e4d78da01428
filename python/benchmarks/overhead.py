"""Time of one `Model.inverse_dynamics` call from Python, and of the batched form per state, on
the bundled robots (and the public ones in ../shared/robots when that folder is there, or $EVASOLVE_SHARED_ROBOTS). The
batched form's time per state is the Rust call's plus a loop step, so the difference is the cost
of one call's crossing from Python (argument checks, arrays in and out). The Rust figures to set
beside these come from `cargo bench --bench engine -- id/` (criterion),
which cycles through 128 random states within the limits under gravity (0, 0, -9.81) as this
script does.

    python python/benchmarks/overhead.py            # from the repository root
"""

import os
import statistics
import sys
import time
from pathlib import Path

import numpy as np

import evasolve

ROOT = Path(__file__).resolve().parents[2]
SHARED = Path(os.environ.get("EVASOLVE_SHARED_ROBOTS", ROOT.parent / "shared" / "robots"))
ROBOTS = [
    ("astronaut_emu", ROOT / "robots" / "astronaut_emu.urdf"),
    ("arm7", ROOT / "robots" / "arm7.urdf"),
    ("twin_arm_torso", ROOT / "robots" / "twin_arm_torso.urdf"),
    ("ur5", SHARED / "ur5" / "ur5_robot.urdf"),
    ("panda_arm", SHARED / "panda" / "panda_arm.urdf"),
    ("iiwa", SHARED / "iiwa" / "lbr_iiwa14.urdf"),
    ("talos", SHARED / "talos" / "talos_reduced.urdf"),
]
STATES = 128
GRAVITY = (0.0, 0.0, -9.81)


def median_per_call(fn, calls, repeats=31):
    """Median over `repeats` runs of the time per call of `calls` calls (s), in CPU time of this
    thread, which a machine shared with other work does not inflate as it does wall time (the
    batched form runs on this thread too, with the GIL released)."""
    times = []
    for _ in range(repeats):
        start = time.thread_time()
        fn(calls)
        times.append((time.thread_time() - start) / calls)
    return statistics.median(times)


def main():
    rng = np.random.default_rng(0)
    print(f"{'robot':<16}{'dof':>4}{'one call (us)':>16}{'batch of 10000, per state (us)':>34}{'difference (us)':>18}")
    for name, path in ROBOTS:
        if not path.exists():
            print(f"{name:<16} skipped: {path} is absent", file=sys.stderr)
            continue
        m = evasolve.Model(path)
        lo = np.where(np.isnan(m.lower), -np.pi, m.lower)
        hi = np.where(np.isnan(m.upper), np.pi, m.upper)
        q = lo + (hi - lo) * rng.random((STATES, m.dof))
        qd, qdd = rng.normal(size=(2, STATES, m.dof))
        rows = [(q[k].copy(), qd[k].copy(), qdd[k].copy()) for k in range(STATES)]

        def single(calls):
            for k in range(calls):
                a, b, c = rows[k % STATES]
                m.inverse_dynamics(a, b, c, gravity=GRAVITY)

        big = 10000
        Q, QD, QDD = (np.tile(x, (big // STATES + 1, 1))[:big].copy() for x in (q, qd, qdd))

        def batched(calls):
            for _ in range(calls):
                m.inverse_dynamics(Q, QD, QDD, gravity=GRAVITY)

        one = median_per_call(single, 2000)
        per_state = median_per_call(batched, 3, repeats=15) / big
        print(f"{name:<16}{m.dof:>4}{one * 1e6:>16.3f}{per_state * 1e6:>34.3f}{(one - per_state) * 1e6:>18.3f}")


if __name__ == "__main__":
    main()
