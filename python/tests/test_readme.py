"""The README's Python example runs as written (matplotlib replaced by a recorder) and gives
peak knee torques that grow with the payload mass."""

import re
import sys
import types

import numpy as np

from conftest import ROOT


def test_readme_example_runs_and_torque_grows_with_mass(in_root, monkeypatch):
    text = (ROOT / "README.md").read_text()
    section = text[text.index("\n## Python\n") :]
    code = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    plotted = []
    pyplot = types.ModuleType("matplotlib.pyplot")
    pyplot.plot = lambda x, y, *a, **k: plotted.append((list(x), list(y)))
    pyplot.xlabel = pyplot.ylabel = pyplot.show = lambda *a, **k: None
    matplotlib = types.ModuleType("matplotlib")
    matplotlib.pyplot = pyplot
    monkeypatch.setitem(sys.modules, "matplotlib", matplotlib)
    monkeypatch.setitem(sys.modules, "matplotlib.pyplot", pyplot)
    assert len(code.strip().splitlines()) <= 20
    exec(compile(code, "README.md", "exec"), {})
    (masses, peaks), = plotted
    assert masses == [100, 400, 800, 1201.4, 1600]
    assert np.all(np.diff(peaks) > 0), peaks
