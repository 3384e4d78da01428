"""evasolve: redundant inverse kinematics and Kane inverse dynamics for kinematic chains and
trees read from URDF, with numpy arrays of float64 in and out.

    >>> import evasolve
    >>> m = evasolve.Model("robots/arm7.urdf")
    >>> tau = m.inverse_dynamics(q, qd, qdd, gravity=(0, 0, -9.81))
    >>> s = evasolve.Task("tasks/payload_transfer.yaml").solve()
    >>> s.tau.max(axis=0), s.summary["max_path_error"], s.verify()["passed"]
    >>> table = evasolve.sweep("tasks/spartan_circle.yaml", {"path.period": "15..25:11"})
    >>> table[["path.period", "feasible", "min_margin_pct"]]; table.to_csv("results/sweep")
    >>> evasolve.sweep(task, vary, client=dask_client)   # or executor=evasolve.RayExecutor()

Arrays are SI and radians. Errors are `InputError` (bad files, keys, values, array shapes,
NaN) and `SolveError` (singular posture, target out of reach, divergence), both `Error`.
"""

from ._native import Error, InputError, Model, Solution, SolveError, SweepPlan, Task, __version__
from ._sweep import RayExecutor, SweepTable, read_sweep, sweep, sweep_merge

__all__ = [
    "Error",
    "InputError",
    "Model",
    "RayExecutor",
    "Solution",
    "SolveError",
    "SweepPlan",
    "SweepTable",
    "Task",
    "__version__",
    "read_sweep",
    "sweep",
    "sweep_merge",
]
