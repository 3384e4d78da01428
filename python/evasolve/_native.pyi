"""Type stubs of evasolve's compiled module (re-exported by `evasolve`)."""

from os import PathLike
from typing import Any, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

__version__: str

ArrayLike = npt.ArrayLike
"""A float64 array, or anything numpy turns into one (lists, tuples, integer arrays)."""
Vector3 = Union[Sequence[float], npt.NDArray[np.float64]]
Float64Array = npt.NDArray[np.float64]
StrPath = Union[str, "PathLike[str]"]

class Error(Exception):
    """Base of every error evasolve raises; the message is one line naming the file, the place
    and what is wrong."""

class InputError(Error):
    """Bad input: a file that cannot be read or parsed, an unknown key or name, a value out of
    range, an array of the wrong shape or with NaN."""

class SolveError(Error):
    """A computation that could not be carried out on valid input: a singular posture, a
    target out of reach, a mass matrix that is not positive definite, a diverging replay."""

class Model:
    """A robot read from a URDF file: its degrees of freedom, frames and inertias.

    Every method takes one state as 1-D arrays of length `dof` and returns one result, or a
    batch as 2-D arrays with one state a row (looped over in Rust without the GIL) and returns
    the results stacked along a first axis of the same length. SI units, radians.
    """

    def __init__(self, path: StrPath) -> None:
        """Reads and checks the URDF file at `path`; raises InputError when it is malformed."""
    @property
    def name(self) -> str:
        """The `<robot name>` of the URDF."""
    @property
    def file(self) -> str:
        """The URDF file, as given."""
    @property
    def dof(self) -> int:
        """Number of degrees of freedom (joints that are neither fixed nor mimic)."""
    @property
    def joint_names(self) -> list[str]:
        """Names of the degree-of-freedom joints, in the order of q."""
    @property
    def frames(self) -> list[str]:
        """Names of every frame (every URDF link), in URDF order."""
    @property
    def total_mass(self) -> float:
        """Total mass (kg), base included."""
    @property
    def lower(self) -> Float64Array:
        """Lower position limits (rad or m), NaN where a joint has none."""
    @property
    def upper(self) -> Float64Array:
        """Upper position limits (rad or m), NaN where a joint has none."""
    @property
    def effort_limit(self) -> Float64Array:
        """Effort limits (N m or N), NaN where the URDF gives none."""
    @property
    def velocity_limit(self) -> Float64Array:
        """Velocity limits (rad/s or m/s), NaN where the URDF gives none."""
    def inverse_dynamics(
        self, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike, gravity: Optional[Vector3] = (0.0, 0.0, 0.0)
    ) -> Float64Array:
        """Joint torques (dof, or k x dof) that produce `qdd` at `(q, qd)` under `gravity`
        (m/s^2, world axes); Kane's method."""
    def mass_matrix(self, q: ArrayLike) -> Float64Array:
        """The joint-space mass matrix M(q): dof x dof, or k x dof x dof."""
    def forward_dynamics(
        self, q: ArrayLike, qd: ArrayLike, tau: ArrayLike, gravity: Optional[Vector3] = (0.0, 0.0, 0.0)
    ) -> Float64Array:
        """Joint accelerations under torques `tau` at `(q, qd)`: M(q) qdd = tau - h(q, qd).
        Raises SolveError when M is not positive definite."""
    def frame_pose(self, q: ArrayLike, frame: str) -> Float64Array:
        """World pose of `frame`: 4 x 4 homogeneous matrix (or k x 4 x 4), metres."""
    def frame_jacobian(self, q: ArrayLike, frame: str) -> Float64Array:
        """The Jacobian of `frame`, 6 x dof (or k x 6 x dof): rows 0-2 the velocity of the frame
        origin, rows 3-5 the angular velocity, both in world axes."""
    def center_of_mass(self, q: ArrayLike) -> Float64Array:
        """World centre of mass of the whole robot, base included: 3 (or k x 3), metres."""

class Task:
    """A task ready to solve, read and checked as `evasolve solve` reads a task file."""

    def __init__(self, path: StrPath) -> None:
        """Reads and checks the task file at `path`; its robot path is relative to the file."""
    @staticmethod
    def from_dict(values: dict[str, Any]) -> Task:
        """A task from a dictionary with the keys of a task file; the robot path is relative to
        the working directory."""
    def with_values(self, values: dict[str, Any]) -> Task:
        """A copy with some keys set, dotted for nested ones
        (`{"path.radius": 0.1, "initial.knee": "50 deg", "payload.mass": 300}`), checked as a
        task file would be."""
    def solve(self) -> Solution:
        """Solves the task over its duration (without the GIL); raises SolveError at a singular
        posture, a target out of reach or a path error beyond `max_path_error`."""
    @property
    def name(self) -> str:
        """The task's name (the file stem unless the task gives `name`)."""
    @property
    def file(self) -> str:
        """The task file as given (`<dict>` for `from_dict`)."""
    @property
    def robot_file(self) -> str:
        """The URDF file of the robot."""
    @property
    def model(self) -> Model:
        """The robot."""
    @property
    def frame(self) -> str:
        """The controlled frame."""
    @property
    def duration(self) -> float:
        """Duration (s)."""
    @property
    def rate(self) -> float:
        """Output samples per second."""
    @property
    def samples(self) -> int:
        """Number of output samples of a solve."""
    @property
    def gravity(self) -> list[float]:
        """Gravity (m/s^2, world axes)."""
    @property
    def q0(self) -> list[float]:
        """Initial joint values (rad or m)."""

class Solution:
    """A solved task: `time` (k), `q`, `qd`, `qdd`, `tau` (k x dof), and every trajectory.csv
    column by name (`s["ee.x"]`)."""

    @property
    def time(self) -> Float64Array:
        """Sample times (s)."""
    @property
    def q(self) -> Float64Array:
        """Joint values (rad or m), k x dof."""
    @property
    def qd(self) -> Float64Array:
        """Joint velocities, k x dof."""
    @property
    def qdd(self) -> Float64Array:
        """Joint accelerations, k x dof."""
    @property
    def tau(self) -> Float64Array:
        """Joint torques (N m, N for prismatic joints), k x dof."""
    @property
    def columns(self) -> list[str]:
        """The trajectory.csv column names, in its order."""
    def __getitem__(self, name: str) -> Float64Array:
        """The column called `name`; KeyError when there is none."""
    def __contains__(self, name: str) -> bool: ...
    def __len__(self) -> int:
        """Number of samples."""
    @property
    def task(self) -> Task:
        """The task that was solved."""
    @property
    def summary(self) -> dict[str, Any]:
        """The content of summary.json."""
    @property
    def verdict(self) -> str:
        """`feasible`, `not_feasible` or `undetermined`."""
    @property
    def feasible(self) -> bool:
        """True only for the `feasible` verdict."""
    @property
    def optimization(self) -> dict[str, Any] | None:
        """With `optimize:`, what the optimisation bought (summary.json's `optimize`); else None."""
    @property
    def clearance(self) -> dict[str, Any] | None:
        """summary.json's `clearance` (smallest payload-body distance, m); None with no payload."""
    def verify(self) -> dict[str, Any]:
        """The checks of `evasolve verify`, as verify.json holds them: `passed`, and `checks`
        with `name`, `value`, `tolerance`, `unit`, `passed` each."""
    def to_pandas(self) -> Any:
        """The columns as a pandas DataFrame; ImportError without pandas."""

class SweepPlan:
    """A task file and the grid of its variants, read and checked once; pickles into bytes that
    carry the task's files, so a worker solves its chunk without them (evasolve.sweep drives it)."""

    def __init__(self, task: StrPath, vary: dict[str, Union[str, Sequence[float]]]) -> None: ...
    @property
    def variants(self) -> int: ...
    @property
    def keys(self) -> list[str]: ...
    @property
    def joints(self) -> list[str]: ...
    @property
    def header(self) -> str:
        """The header line of sweep.csv."""
    def solve(self, variants: Sequence[int]) -> bytes:
        """The rows of these variants (indices into the grid), as bytes for `files`."""
    def run(self, jobs: int = 0) -> tuple[str, str]:
        """Every variant here on `jobs` threads: the texts of sweep.csv and sweep.json."""
    def files(self, parts: Sequence[bytes]) -> tuple[str, str]:
        """The texts of sweep.csv and sweep.json from the rows of every part, in any order."""

def write_sweep(dir: StrPath, csv: str, json: str) -> None:
    """Writes sweep.csv and sweep.json into `dir`, both or neither."""

def sweep_merge(dirs: Sequence[StrPath], output: StrPath) -> tuple[str, str]:
    """`evasolve sweep-merge`: the shards joined into output's sweep.csv and sweep.json."""
