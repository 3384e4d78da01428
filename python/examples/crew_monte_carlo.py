"""Which share of the crew population can do the paper's circle task with a payload?

A Monte Carlo over anthropometry x payload mass, on a Dask cluster (a LocalCluster by default;
give --scheduler ADDRESS for a running one, e.g. a dask_jobqueue.SLURMCluster's):

1. Draw crew members: sex, then stature and body mass from the ANSUR II survey (US Army 2012:
   4082 men, 1986 women; stature men 1756 +- 69 mm, women 1629 +- 64 mm; mass men 85.5 +- 14.2 kg,
   women 67.8 +- 11.0 kg; as given in /work/shared/data/suit.md, "Crew and human body
   ranges"), each a normal distribution, redrawn outside the survey's observed ranges
   (stature 1491-1993 / 1409-1829 mm, mass 45.9-144.2 / 35.8-119.6 kg, BMI 15.4-43.5 /
   16.4-40.8). The survey's height-mass correlation is not in that source, so the two are
   drawn independently and the BMI range alone rejects implausible pairs.
2. Build each member's suited body with `evasolve model` (de Leva 1996's male or female table,
   J. Biomech. 29(9):1223-1230, scaled to the member's stature and mass; the EMU's PLSS), and
   their strength: the crew file's joint strengths (the paper's Table 3, for the de Leva
   reference male, 1.741 m, 73.0 kg) scaled by m h / (73.0 kg x 1.741 m), the form of Anderson,
   Madigan and Nussbaum 2007 (J. Biomech. 40(14):3105-3113: peak torque c1 m g h), with their
   female-to-male c1 ratios for the hip, knee and ankle (18-25 years) and 1 for the arm's joints,
   for which that source has no female data.
3. For each member and each payload mass, solve the paper's circle (from the start posture of
   tasks/spartan_circle_envelope.yaml, inside every joint range, one turn in 8 s) on their body
   with a 0.6 x 0.5 x 0.4 m payload box at the hand, and judge it by the feasibility verdict.
   Each member's Task is pickled to a worker with their URDF inside it.
4. Report, per payload mass, the feasible share with a 95 % Wilson score interval, and plot it.

Run from the repository root, after `pip install ./python[dask]` and `cargo build --release`:

    python python/examples/crew_monte_carlo.py --members 200 --masses 0,200,400,600,800

It writes results/crew_monte_carlo/{members.csv,share.csv,share.svg} (the plot needs
matplotlib; without it the CSV files are still written).
"""

import argparse
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np

import evasolve

ROOT = Path(__file__).resolve().parents[2]
CLI = Path(os.environ.get("EVASOLVE_BIN", ROOT / "target" / "release" / "evasolve"))

# ANSUR II (suit.md): mean, SD, observed range of stature (m) and mass (kg), and BMI range.
POPULATION = {
    "male": {"height": (1.756, 0.069, 1.491, 1.993), "mass": (85.5, 14.2, 45.9, 144.2), "bmi": (15.4, 43.5)},
    "female": {"height": (1.629, 0.064, 1.409, 1.829), "mass": (67.8, 11.0, 35.8, 119.6), "bmi": (16.4, 40.8)},
}
# The crew file's strengths are for de Leva's reference male (strength.md, crew.yaml).
REFERENCE_MH = 73.0 * 1.741
# Anderson 2007 c1, 18-25 years: female over male, per joint and direction (lower, upper); the
# crew file's sign convention puts hip flexion and ankle plantarflexion on the negative side.
FEMALE_RATIO = {
    "hip": (0.127 / 0.113, 0.181 / 0.161),
    "knee": (0.080 / 0.087, 0.159 / 0.163),
    "ankle": (0.104 / 0.095, 0.027 / 0.033),
}
# The paper's circle from inside every joint range (tasks/spartan_circle_envelope.yaml's start).
INITIAL = {"ankle": "21 deg", "knee": "47 deg", "hip": "-52 deg", "shoulder": "44 deg", "elbow": "120 deg",
           "wrist": "-20 deg"}
# One turn of the circle in 8 s (the paper's takes 20 s: at that pace even 1600 kg is feasible).
PERIOD = 8
CREW = {"wrist": [-17.2, 13.1], "elbow": [-48.1, 45.6], "shoulder": [-66.4, 71.2], "hip": [-140.9, 200.7],
        "knee": [-41.5, 65.1], "ankle": [-118.4, 41.1]}


def draw_members(n, female_share, rng):
    """`n` crew members: (sex, stature m, mass kg), each drawn as the module's doc says."""
    members = []
    while len(members) < n:
        sex = "female" if rng.random() < female_share else "male"
        p = POPULATION[sex]
        h = rng.normal(*p["height"][:2])
        m = rng.normal(*p["mass"][:2])
        bmi = m / h**2
        if p["height"][2] <= h <= p["height"][3] and p["mass"][2] <= m <= p["mass"][3] and \
                p["bmi"][0] <= bmi <= p["bmi"][1]:
            members.append((sex, round(h, 4), round(m, 2)))
    return members


def body_urdf(k, sex, height, mass, folder):
    """The member's suited body as a URDF, from `evasolve model`."""
    body = folder / f"member{k}.body.yaml"
    urdf = folder / f"member{k}.urdf"
    body.write_text(
        f"layout: sagittal\nanthropometry: de-leva-{sex}\nheight: {height}\nmass: {mass}\n"
        "suit:\n  plss: { mass: 66.46, box: [0.166, 0.813, 0.5], offset: [-0.23, 0.40, 0] }\n"
    )
    run = subprocess.run([str(CLI), "model", str(body), "-o", str(urdf)], capture_output=True, text=True)
    if run.returncode != 0:
        sys.exit(f"evasolve model failed for member {k}: {run.stderr.strip()}")
    return urdf


def strength(sex, height, mass):
    """The member's joint strengths (N m), [lower, upper] per joint."""
    scale = mass * height / REFERENCE_MH
    out = {}
    for joint, (lo, hi) in CREW.items():
        r_lo, r_hi = FEMALE_RATIO.get(joint, (1.0, 1.0)) if sex == "female" else (1.0, 1.0)
        out[joint] = [lo * scale * r_lo, hi * scale * r_hi]
    return out


def member_task(urdf, sex, height, mass):
    """The paper's circle on the member's body, judged against their strength, with a payload
    box held at the hand's centre of mass (its mass set per variant)."""
    return evasolve.Task.from_dict({
        "name": urdf.stem,
        "robot": str(urdf),
        "end_effector": "hand_com",
        "gravity": [0, 0, 0],
        "duration": PERIOD,
        "rate": 50,
        "initial": INITIAL,
        "path": {"kind": "circle", "radius": 0.075, "period": PERIOD, "plane": "xy", "direction": "ccw"},
        "task_space": ["x", "y"],
        "redundancy": {"method": "min-norm"},
        "capacity": strength(sex, height, mass),
        "payload": {"attach": "hand_com", "name": "box", "mass": 1.0, "box": [0.6, 0.5, 0.4]},
    })


def judge(task, masses):
    """On a worker: for each payload mass, True when the verdict is feasible, False when it is
    not, None when it is undetermined (something not judged) or the task cannot be solved (out
    of reach, singular): those are left out of the share and counted."""
    out = []
    for m in masses:
        try:
            verdict = task.with_values({"payload.mass": max(m, 1e-3)}).solve().verdict
        except evasolve.SolveError:
            verdict = None
        out.append({"feasible": True, "not_feasible": False}.get(verdict))
    return out


def wilson(k, n, z=1.96):
    """The 95 % Wilson score interval of a share k / n."""
    if n == 0:
        return (math.nan, math.nan)
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return (centre - half, centre + half)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--members", type=int, default=100)
    ap.add_argument("--masses", default="0,200,400,600,800", help="payload masses, kg")
    ap.add_argument("--female-share", type=float, default=0.5)
    ap.add_argument("--seed", type=int, default=2026)
    ap.add_argument("--scheduler", help="a running Dask scheduler's address (default: a LocalCluster)")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("-o", "--output", default="results/crew_monte_carlo")
    args = ap.parse_args()
    masses = [float(m) for m in args.masses.split(",")]
    out = Path(args.output)
    (out / "bodies").mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(args.seed)
    members = draw_members(args.members, args.female_share, rng)
    tasks = [member_task(body_urdf(k, *m, out / "bodies"), *m) for k, m in enumerate(members)]

    from distributed import Client, LocalCluster

    cluster = None if args.scheduler else LocalCluster(n_workers=args.workers, threads_per_worker=1)
    with Client(args.scheduler or cluster) as client:
        verdicts = client.gather(client.map(judge, tasks, masses=masses, pure=False))
    if cluster is not None:
        cluster.close()

    with open(out / "members.csv", "w") as f:
        f.write("member,sex,height,mass," + ",".join(f"feasible_{m:g}kg" for m in masses) + "\n")
        for k, ((sex, h, m), v) in enumerate(zip(members, verdicts)):
            f.write(f"{k},{sex},{h},{m}," + ",".join("" if x is None else str(x).lower() for x in v) + "\n")
    rows = []
    for j, m in enumerate(masses):
        judged = [v[j] for v in verdicts if v[j] is not None]
        k, n = sum(judged), len(judged)
        lo, hi = wilson(k, n)
        rows.append((m, k, n, len(verdicts) - n, k / n if n else math.nan, lo, hi))
    with open(out / "share.csv", "w") as f:
        f.write("payload_mass,feasible,judged,not_judged,share,ci95_low,ci95_high\n")
        for r in rows:
            f.write(",".join(f"{x:.6g}" if isinstance(x, float) else str(x) for x in r) + "\n")
    for m, k, n, u, share, lo, hi in rows:
        print(f"payload {m:6.0f} kg: {k}/{n} feasible = {share:.1%} (95 % CI {lo:.1%} - {hi:.1%}), "
              f"{u} unsolved or undetermined")
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed: no plot (share.csv has the numbers)")
        return
    m, share, lo, hi = (np.array([r[i] for r in rows]) for i in (0, 4, 5, 6))
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.fill_between(m, lo * 100, hi * 100, alpha=0.3, label="95 % Wilson interval")
    ax.plot(m, share * 100, "o-", label=f"feasible share of {len(members)} crew members")
    ax.set_xlabel("payload mass (kg)")
    ax.set_ylabel("crew for whom the task is feasible (%)")
    ax.set_ylim(0, 100)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "share.svg")
    print(f"wrote {out / 'share.svg'}")


if __name__ == "__main__":
    main()
