"""Errors: the command line's one-line messages as InputError or SolveError, and arguments of
the wrong shape, with NaN or of the wrong kind refused with a message (never a panic)."""

import numpy as np
import pytest

import evasolve
from conftest import BAD, ROOT


def cli_error(run):
    assert run.returncode == 2, (run.returncode, run.stdout, run.stderr)
    line = run.stderr.strip()
    assert line.startswith("error: ") and "\n" not in line
    return line[len("error: ") :]


def test_errors_form_one_family():
    assert issubclass(evasolve.InputError, evasolve.Error)
    assert issubclass(evasolve.SolveError, evasolve.Error)
    assert issubclass(evasolve.Error, Exception)
    assert not issubclass(evasolve.InputError, evasolve.SolveError)


@pytest.mark.parametrize("urdf", sorted(p.name for p in BAD.glob("*.urdf")))
def test_bad_urdf_raises_the_command_lines_message(urdf, cli):
    expected = cli_error(cli("inspect", f"tests/bad_inputs/{urdf}"))
    with pytest.raises(evasolve.InputError) as e:
        evasolve.Model(ROOT / "tests" / "bad_inputs" / urdf)
    assert str(e.value) == expected.replace("tests/bad_inputs/", str(BAD) + "/")


@pytest.mark.parametrize("task", sorted(p.name for p in BAD.glob("task_*.yaml")))
def test_bad_task_raises_the_command_lines_message(task, cli, in_root, tmp_path):
    # Read errors come from Task(), numerical ones (singular posture, out of reach) from
    # solve(): the command line says the same line and exits 2 for both. A task there that the
    # command line solves (with a warning) solves here too.
    run = cli("solve", f"tests/bad_inputs/{task}", "-o", tmp_path / "out")
    if run.returncode == 0:
        evasolve.Task(f"tests/bad_inputs/{task}").solve()
        return
    expected = cli_error(run)
    try:
        t = evasolve.Task(f"tests/bad_inputs/{task}")
    except evasolve.InputError as e:
        assert str(e) == expected
        return
    with pytest.raises(evasolve.SolveError) as e:
        t.solve()
    assert str(e.value) == expected


def test_numerical_failures_are_solve_errors(in_root):
    with pytest.raises(evasolve.SolveError, match="singular posture"):
        evasolve.Task("tests/bad_inputs/task_singular_start.yaml").solve()
    with pytest.raises(evasolve.SolveError, match="out of reach"):
        evasolve.Task("tests/bad_inputs/task_out_of_reach.yaml").solve()


def test_missing_files_name_the_file():
    with pytest.raises(evasolve.InputError, match=r"^nope\.urdf: no such file$"):
        evasolve.Model("nope.urdf")
    with pytest.raises(evasolve.InputError, match=r"^nope\.yaml: no such file$"):
        evasolve.Task("nope.yaml")


@pytest.fixture(scope="module")
def arm():
    return evasolve.Model(ROOT / "robots" / "arm7.urdf")


Z = np.zeros(7)


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda m: m.inverse_dynamics(np.zeros(3), Z, Z), r"^q: shape \(3,\) where this takes \(7,\) for one state or \(k, 7\)"),
        (lambda m: m.inverse_dynamics(Z, np.zeros((2, 7)), Z), r"^qd: holds 2 states \(2, 7\) but q holds one state"),
        (lambda m: m.mass_matrix(np.zeros((2, 3, 7))), r"^q: shape \(2, 3, 7\)"),
        (lambda m: m.mass_matrix(np.zeros((4, 6))), r"^q: shape \(4, 6\)"),
        (lambda m: m.inverse_dynamics(Z, Z, np.full(7, np.nan)), r"^qdd\[0\]: NaN, where every value must be finite$"),
        (lambda m: m.forward_dynamics(np.full((3, 7), np.inf), np.zeros((3, 7)), np.zeros((3, 7))), r"^q\[0, 0\]: inf"),
        (lambda m: m.inverse_dynamics(Z, Z, Z, gravity=(0, -9.81)), r"^gravity: 2 values where this takes three"),
        (lambda m: m.inverse_dynamics(Z, Z, Z, gravity=(0, np.nan, 0)), r"^gravity\[1\]: NaN"),
        (lambda m: m.inverse_dynamics("abc", Z, Z), r"^q: not an array of numbers"),
        (lambda m: m.frame_pose(Z, "flang"), r"^frame: no frame 'flang' in robot 'arm7' \(did you mean 'flange'\?\)$"),
        (lambda m: m.frame_jacobian(np.full((2, 7), np.nan), "base_link"), r"^q\[0, 0\]: NaN"),
        (lambda m: m.center_of_mass(None), r"^q: shape \(\) where"),
        (lambda m: m.center_of_mass([[1, 2], [3]]), r"^q: not an array of numbers"),
    ],
)
def test_bad_arguments_are_refused_with_a_message(arm, call, message):
    with pytest.raises(evasolve.InputError, match=message):
        call(arm)


def test_nan_is_found_where_it_is(arm):
    q = np.zeros((4, 7))
    q[2, 5] = np.nan
    with pytest.raises(evasolve.InputError, match=r"^q\[2, 5\]: NaN"):
        arm.center_of_mass(q)


@pytest.mark.parametrize(
    "change, message",
    [
        ({"colour": "red"}, "unknown field `colour`"),
        ({"duration": -1}, "duration"),
        ({"end_effector": "hand_cm"}, "hand_com"),
        ({"duration": float("nan")}, r"^duration: NaN, where every number must be finite$"),
        ({"initial": {"ankle": object()}}, r"^initial\.ankle: a value of type object, which a task cannot hold"),
        ({1: 2}, r"^<dict>: the key 1, not a string$"),
        ({"robot": "robots/no_such.urdf"}, r"^<dict>: key 'robot': robot file 'robots/no_such.urdf' does not exist \(paths are relative to the working directory\)$"),
        ({"colour": "red"}, r"^<dict>: unknown field `colour`"),
    ],
)
def test_bad_dictionaries_are_input_errors(change, message, in_root):
    from test_task import PAYLOAD

    with pytest.raises(evasolve.InputError, match=message):
        evasolve.Task.from_dict({**PAYLOAD, **change})


def test_robot_in_a_dictionary_is_relative_to_the_working_directory(tmp_path, monkeypatch):
    from test_task import PAYLOAD

    monkeypatch.chdir(tmp_path)
    with pytest.raises(evasolve.InputError, match="robot file 'robots/astronaut_emu.urdf' does not exist"):
        evasolve.Task.from_dict(PAYLOAD)
    monkeypatch.chdir(ROOT)
    assert evasolve.Task.from_dict(PAYLOAD).model.dof == 6


def test_singular_mass_matrix_is_a_solve_error_naming_the_state(tmp_path):
    # A moving body with no mass and no massive children: M is singular.
    urdf = tmp_path / "massless.urdf"
    urdf.write_text(
        """<robot name="massless">
  <link name="base"/>
  <link name="arm"/>
  <joint name="j" type="continuous"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/></joint>
</robot>"""
    )
    m = evasolve.Model(urdf)
    assert m.inverse_dynamics([0.0], [0.0], [1.0])[0] == 0.0
    with pytest.raises(evasolve.SolveError) as e:
        m.forward_dynamics([0.0], [0.0], [1.0])
    assert "\n" not in str(e.value)
    with pytest.raises(evasolve.SolveError, match=r"\(state 0 of the batch\)$"):
        m.forward_dynamics([[0.0]], [[0.0]], [[1.0]])
