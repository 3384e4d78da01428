"""evasolve.sweep: the rows against separate solves of the same variants, the threads, and the
errors."""

import numpy as np
import pytest

import evasolve
from conftest import ROOT

TASK = ROOT / "tasks" / "spartan_circle_envelope.yaml"


def test_rows_equal_separate_solves():
    rows = evasolve.sweep(str(TASK), {"path.period": "10..20:3", "path.radius": [0.05, 6.0]})
    assert rows["keys"] == ["path.period", "path.radius"]
    assert list(rows["variant"]) == list(range(6))
    assert list(rows["values"]["path.period"]) == [10.0, 10.0, 15.0, 15.0, 20.0, 20.0]
    # The 6 m circles are out of reach: failed rows, NaN numbers, and the sweep went on.
    assert list(rows["ok"]) == [True, False] * 3
    assert all("out of reach" in rows["message"][k] for k in (1, 3, 5))
    assert np.isnan(rows["peak_tau"][1]).all()
    task = evasolve.Task(str(TASK))
    for k in (0, 2, 4):
        period = rows["values"]["path.period"][k]
        sol = task.with_values({"path.period": float(period), "path.radius": 0.05}).solve()
        assert np.array_equal(rows["peak_tau"][k], np.abs(sol.tau).max(axis=0))
        assert rows["max_path_error"][k] < 1e-9
    # A 10 s circle is too fast for the wrist, a 20 s one is not.
    assert not rows["feasible"][0] and rows["feasible"][4]
    assert rows["min_margin_pct"][0] < 0 < rows["min_margin_pct"][4]
    assert "wrist effort" in rows["limiting"][0]


def test_threads_do_not_change_the_rows():
    one = evasolve.sweep(str(TASK), {"path.period": "12..16:4"}, jobs=1)
    two = evasolve.sweep(str(TASK), {"path.period": "12..16:4"}, jobs=2)
    for name in ("peak_tau", "peak_effort", "effort_margin_pct", "min_margin_pct"):
        assert np.array_equal(one[name], two[name], equal_nan=True), name


def test_bad_keys_and_ranges_are_input_errors():
    with pytest.raises(evasolve.InputError, match="did you mean 'path.period'"):
        evasolve.sweep(str(TASK), {"path.perod": "10..20:3"})
    with pytest.raises(evasolve.InputError, match="at least 1"):
        evasolve.sweep(str(TASK), {"path.period": "10..20:0"})
    with pytest.raises(evasolve.InputError, match="finite"):
        evasolve.sweep(str(TASK), {"path.period": [10.0, float("nan")]})
    with pytest.raises(evasolve.InputError, match="nothing to vary"):
        evasolve.sweep(str(TASK), {})


def test_the_table_and_its_files_are_the_command_lines(cli, in_root, tmp_path):
    flags = ["--vary", "path.period=10..20:3", "--vary", "path.radius=0.05,6"]
    task = "tasks/spartan_circle_envelope.yaml"
    assert cli("sweep", task, *flags, "-o", tmp_path / "cli").returncode == 0
    table = evasolve.sweep(task, {"path.period": "10..20:3", "path.radius": "0.05,6"}, jobs=2)
    assert isinstance(table, evasolve.SweepTable)
    header = (tmp_path / "cli" / "sweep.csv").read_text().splitlines()[0]
    assert ",".join(table.columns) == header
    assert list(table["status"]) == ["ok", "error"] * 3
    table.to_csv(tmp_path / "py")
    for name in ("sweep.csv", "sweep.json"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    table.to_csv(tmp_path / "alone.csv")
    assert (tmp_path / "alone.csv").read_bytes() == (tmp_path / "cli" / "sweep.csv").read_bytes()
    back = evasolve.read_sweep(tmp_path / "cli")
    assert back.equals(table) and back.meta == table.meta
    for k in (0, 1):
        assert cli("sweep", task, *flags, "--shard", f"{k}/2", "-o", tmp_path / f"s{k}").returncode == 0
    merged = evasolve.sweep_merge([tmp_path / "s1", tmp_path / "s0"], tmp_path / "merged")
    assert merged.csv == table.csv
    assert (tmp_path / "merged" / "sweep.json").read_bytes() == (tmp_path / "cli" / "sweep.json").read_bytes()
    with pytest.raises(evasolve.InputError, match="missing"):
        evasolve.sweep_merge([tmp_path / "s1"], tmp_path / "bad")
