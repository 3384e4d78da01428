"""Time of one `Model.inverse_dynamics` call from Python, and of the batched form per state, on
the bundled robots (and the public ones in ../shared/robots when that folder is there). The
Rust figures to set beside these come from `cargo bench --bench engine -- id/` (criterion),
which cycles through 128 random states within the limits under gravity (0, 0, -9.81) as this
script does.

    python python/benchmarks/overhead.py            # from the repository root
"""

import statistics
import sys
import time
from pathlib import Path

import numpy as np

import evasolve

ROOT = Path(__file__).resolve().parents[2]
ROBOTS = [
    ("astronaut_emu", ROOT / "robots" / "astronaut_emu.urdf"),
    ("arm7", ROOT / "robots" / "arm7.urdf"),
    ("twin_arm_torso", ROOT / "robots" / "twin_arm_torso.urdf"),
    ("ur5", ROOT.parent / "shared" / "robots" / "ur5" / "ur5_robot.urdf"),
    ("panda_arm", ROOT.parent / "shared" / "robots" / "panda" / "panda_arm.urdf"),
    ("iiwa", ROOT.parent / "shared" / "robots" / "iiwa" / "lbr_iiwa14.urdf"),
    ("talos", ROOT.parent / "shared" / "robots" / "talos" / "talos_reduced.urdf"),
]
STATES = 128
GRAVITY = (0.0, 0.0, -9.81)


def median_per_call(fn, calls, repeats=31):
    """Median over `repeats` runs of the time per call of `calls` calls (s)."""
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn(calls)
        times.append((time.perf_counter() - start) / calls)
    return statistics.median(times)


def main():
    rng = np.random.default_rng(0)
    print(f"{'robot':<16}{'dof':>4}{'one call (us)':>16}{'batch of 10000, per state (us)':>34}")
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
        print(f"{name:<16}{m.dof:>4}{one * 1e6:>16.3f}{per_state * 1e6:>34.3f}")


if __name__ == "__main__":
    main()
