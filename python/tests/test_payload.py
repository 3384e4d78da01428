"""The task's payload from Python: `with_values({"payload.mass": ...})` changes the payload's
mass on the task's model (the one already there taken off first), as editing the file would."""

import numpy as np
import pytest

import evasolve
from conftest import ROOT

TASK = "tasks/spartan_circle_300kg.yaml"


def test_payload_mass_set_by_with_values_changes_the_model_and_torques(in_root):
    base = evasolve.Task(TASK).with_values({"rate": 10})
    heavier = base.with_values({"payload.mass": 600})
    heaviest = base.with_values({"payload.mass": 900})
    # Set on a model that already carries the payload, the payload is replaced, not added.
    masses = [t.model.total_mass for t in (base, heavier, heaviest)]
    assert masses[1] - masses[0] == pytest.approx(300, abs=1e-9)
    assert masses[2] - masses[0] == pytest.approx(600, abs=1e-9)
    # The motion does not depend on the mass, so the torques are affine in it.
    tau = [t.solve().tau for t in (base, heavier, heaviest)]
    np.testing.assert_array_equal(tau[0].shape, tau[1].shape)
    assert np.abs(tau[1] - tau[0]).max() > 0.5
    np.testing.assert_allclose(tau[2] - 2 * tau[1] + tau[0], 0, atol=1e-9 * np.abs(tau[2]).max())


def test_payload_mass_from_python_equals_the_edited_file(in_root):
    varied = evasolve.Task(TASK).with_values({"payload.mass": 450, "rate": 10})
    text = (ROOT / TASK).read_text()
    assert "mass: 300 " in text and "rate: 100 " in text
    changed = ROOT / "tasks" / "_payload_mass_check.yaml"
    changed.write_text(text.replace("mass: 300 ", "mass: 450 ").replace("rate: 100 ", "rate: 10 "))
    try:
        ref = evasolve.Task(changed).solve()
    finally:
        changed.unlink()
    np.testing.assert_array_equal(varied.solve().tau, ref.tau)
    assert varied.solve().summary["payloads"][0]["mass"] == 450


def test_a_bad_payload_mass_is_refused_with_its_key(in_root):
    base = evasolve.Task(TASK)
    with pytest.raises(evasolve.InputError, match=r"payload\.mass.*positive"):
        base.with_values({"payload.mass": -1})
    with pytest.raises(evasolve.InputError, match="has no link 'paylod'"):
        base.with_values({"payload.link": "paylod"})
