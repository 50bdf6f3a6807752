"""The study's one cache (ssclib.study.cache): one key per (function, scenario, arguments)."""

from collections import OrderedDict

import numpy as np
import pandas as pd
import pytest

from ssclib import study
from ssclib.study import Design, Scenario, cache

CALLS = []


@cache.cached
def _counted(scenario, x, design="LQG", table=False):
    CALLS.append((x, design))
    if table:
        return pd.DataFrame({"x": [x]})
    return object()


@pytest.fixture(autouse=True)
def _own_store(monkeypatch):
    """A store of this module's own, so that the session's results stay cached for the others."""
    monkeypatch.setattr(cache, "_STORE", OrderedDict())
    CALLS.clear()


def test_equal_scenarios_and_equal_arguments_are_one_key():
    a = _counted(Scenario(), 1)
    assert _counted(Scenario(), 1.0) is a  # an equal scenario made anew; 1 and 1.0
    assert _counted(Scenario(), 1, "LQG") is a  # a default given or left out
    assert _counted(Scenario(), 1, Design.LQG) is a  # a member and its label
    assert _counted(Scenario(), np.float64(1.0), design="LQG") is a
    assert len(CALLS) == 1
    assert _counted(Scenario(), 2) is not a
    assert _counted(Scenario().replace(mfdrf_starts=4), 1) is not a
    assert len(CALLS) == 3


def test_arrays_are_keyed_by_content():
    x = np.arange(3.0)
    a = _counted(Scenario(), x)
    assert _counted(Scenario(), x.copy()) is a
    assert _counted(Scenario(), x + 1) is not a


def test_tables_are_copies_on_every_hand_out():
    t = _counted(Scenario(), 1, table=True)
    t.loc[0, "x"] = 99
    assert _counted(Scenario(), 1, table=True).loc[0, "x"] == 1
    assert len(CALLS) == 1


def test_the_least_recently_used_scenarios_are_dropped():
    scenarios = [Scenario().replace(mfdrf_starts=k + 1) for k in range(cache.MAX_SCENARIOS + 1)]
    first = _counted(scenarios[0], 1)
    for sc in scenarios[1:]:
        _counted(sc, 1)
    assert cache.cache_size(scenarios[0]) == 0  # dropped, recomputed when asked again
    assert _counted(scenarios[0], 1) is not first
    assert cache.cache_size() <= cache.MAX_SCENARIOS


def test_clear_cache_of_one_scenario():
    a, b = Scenario(), Scenario().replace(mfdrf_starts=3)
    _counted(a, 1), _counted(b, 1)
    cache.clear_cache(a)
    assert cache.cache_size(a) == 0 and cache.cache_size(b) == 1


def test_a_function_of_the_scenario_refuses_anything_else():
    with pytest.raises(TypeError, match="must be an ssclib.study.Scenario, got dict"):
        _counted({}, 1)


def test_a_study_result_is_computed_once_for_equal_scenarios():
    assert study.lab.models(Scenario()) is study.lab.models(Scenario(), 0)
    assert cache.cache_size(Scenario()) >= 1
