"""Shared helpers of evasolve's Python tests: where the repository and the command line are."""

import os
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
ROBOTS = sorted((ROOT / "robots").glob("*.urdf"))
TASKS = sorted((ROOT / "tasks").glob("*.yaml"))
BAD = ROOT / "tests" / "bad_inputs"


def cli_path():
    """The evasolve command line: $EVASOLVE_BIN, else target/release/evasolve of the repository."""
    given = os.environ.get("EVASOLVE_BIN")
    if given:
        return Path(given)
    found = ROOT / "target" / "release" / "evasolve"
    if found.exists():
        return found
    on_path = shutil.which("evasolve")
    return Path(on_path) if on_path else None


@pytest.fixture(scope="session")
def cli():
    """Runs the command line in the repository root: cli(args...) -> CompletedProcess."""
    path = cli_path()
    if path is None or not path.exists():
        if os.environ.get("CI"):
            pytest.fail("the evasolve command line is not built (cargo build --release)")
        pytest.skip("the evasolve command line is not built (cargo build --release); set EVASOLVE_BIN")

    def run(*args):
        return subprocess.run([str(path), *map(str, args)], cwd=ROOT, capture_output=True, text=True)

    return run


@pytest.fixture
def in_root(monkeypatch):
    """Runs the test with the repository root as working directory."""
    monkeypatch.chdir(ROOT)
    return ROOT
