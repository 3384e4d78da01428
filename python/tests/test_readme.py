"""The Python blocks of the book's Python chapter (docs/src/python.md) run as written, in order and
in one namespace (matplotlib replaced by a recorder); the first gives peak knee torques that grow
with the payload mass."""

import re
import sys
import types

import numpy as np

from conftest import ROOT

CHAPTER = "docs/src/python.md"


def test_readme_example_runs_and_torque_grows_with_mass(in_root, monkeypatch):
    text = (ROOT / CHAPTER).read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    assert len(blocks) >= 2, f"{CHAPTER}: expected the mass example and the sweep example"
    plotted = []
    pyplot = types.ModuleType("matplotlib.pyplot")
    pyplot.plot = lambda x, y, *a, **k: plotted.append((list(x), list(y)))
    pyplot.xlabel = pyplot.ylabel = pyplot.show = lambda *a, **k: None
    matplotlib = types.ModuleType("matplotlib")
    matplotlib.pyplot = pyplot
    monkeypatch.setitem(sys.modules, "matplotlib", matplotlib)
    monkeypatch.setitem(sys.modules, "matplotlib.pyplot", pyplot)
    assert len(blocks[0].strip().splitlines()) <= 20
    namespace = {}
    for code in blocks:
        exec(compile(code, CHAPTER, "exec"), namespace)
    (masses, peaks), = plotted
    assert masses == [100, 400, 800, 1201.4, 1600]
    assert np.all(np.diff(peaks) > 0), peaks
    # The sweep block: 11 periods by 2 radii, one row each; the cluster block: 200 variants
    # written as the command line's files.
    rows = namespace["table"]
    assert len(rows["variant"]) == 22 and rows["feasible"].shape == (22,)
    envelope = namespace["envelope"]
    assert len(envelope) == 200 and set(envelope["status"]) == {"ok", "error"}
    assert (ROOT / "results" / "envelope" / "sweep.csv").read_text() == envelope.csv
