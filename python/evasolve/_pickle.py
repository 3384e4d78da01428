"""What pickle calls to build evasolve's objects again from their bytes (each class's
`__reduce__` names one of these): a compact, versioned byte form that carries the files the
object read, so a process without them (a Dask or Ray worker) builds the same object."""

from . import _native

# A worker receives the same sweep plan with every chunk: the last few are kept built.
_PLANS = {}
_KEEP = 4


def model(state):
    return _native.Model._from_state(state)


def task(state):
    return _native.Task._from_state(state)


def solution(state):
    return _native.Solution._from_state(state)


def sweep_plan(state):
    plan = _PLANS.get(state)
    if plan is None:
        plan = _native.SweepPlan._from_state(state)
        if len(_PLANS) >= _KEEP:
            _PLANS.pop(next(iter(_PLANS)))
        _PLANS[state] = plan
    return plan
