"""One cache for every result of the study: keyed by (function, scenario, arguments).

Every result of the chapters is a plain function of a :class:`~ssclib.study.scenario.Scenario`
and a few arguments (``lq.loop(scenario, Design.LQG)``). :func:`cached` keeps what such a
function returns, so a chapter, ``python -m ssclib reproduce`` and the tests see the same
numbers and a design several tables share is computed once.

* The key is the function's module and name, the scenario (compared by value: an equal scenario
  made anew finds the same results) and the arguments (floats by value, arrays by content,
  enum members by their value, so ``"LQG"`` and ``Design.LQG`` are one key).
* The results of the most recent :data:`MAX_SCENARIOS` scenarios are kept; an ensemble of
  hundreds of scenarios does not keep hundreds of studies in memory.
* Results are frozen dataclasses with read-only arrays; tables (DataFrames) are copied, with
  their ``attrs``, on every hand-out, so a caller that edits a table does not edit the cache.

Why not ``functools.lru_cache``: it keys by the arguments' hashes, and neither a NumPy array
nor a float given as ``0`` and ``0.0`` (equal, one key wanted) is handled as wanted; nor can it
evict by scenario.
"""

from __future__ import annotations

import enum
import functools
import inspect
from collections import OrderedDict
from collections.abc import Callable
from typing import TypeVar

import numpy as np
import pandas as pd

from .scenario import Scenario

__all__ = ["MAX_SCENARIOS", "cached", "clear_cache", "cache_size"]

#: How many scenarios' results are kept (the least recently used scenario is dropped first).
MAX_SCENARIOS = 8

_STORE: OrderedDict = OrderedDict()  # scenario -> {(function, args, kwargs): result}

F = TypeVar("F", bound=Callable)


def _key_value(v: object) -> object:
    """A hashable, value-normalized form of a cache key argument."""
    if isinstance(v, enum.Enum):
        v = v.value
    if isinstance(v, (bool, np.bool_)):
        return bool(v)
    if isinstance(v, (int, np.integer)):
        return int(v)
    if isinstance(v, (float, np.floating)):
        return float(v)
    if isinstance(v, str):
        return str(v)
    if isinstance(v, np.ndarray):
        return ("array", v.dtype.str, v.shape, v.tobytes())
    if isinstance(v, (tuple, list)):
        return tuple(_key_value(x) for x in v)
    return v


def _hand_out(value):
    if isinstance(value, pd.DataFrame):
        out = value.copy()
        out.attrs = dict(value.attrs)
        return out
    return value


def cached(func: F) -> F:
    """Cache ``func(scenario, *args, **kwargs)`` in the study's one cache (module docstring).

    The first parameter of ``func`` must be the scenario. Arguments are bound to the signature
    first, so a default given or left out is one key.
    """
    sig = inspect.signature(func)
    name = f"{func.__module__}.{func.__qualname__}"

    @functools.wraps(func)
    def wrapper(scenario, *args, **kwargs):
        if not isinstance(scenario, Scenario):
            raise TypeError(f"{func.__name__}: the first argument must be an ssclib.study.Scenario, "
                            f"got {type(scenario).__name__}.")
        bound = sig.bind(scenario, *args, **kwargs)
        bound.apply_defaults()
        key = (name, tuple((k, _key_value(v)) for k, v in list(bound.arguments.items())[1:]))
        return _remember(scenario, key, lambda: func(scenario, *args, **kwargs))

    return wrapper  # type: ignore[return-value]


def clear_cache(scenario: object = None) -> None:
    """Forget the results of ``scenario`` (of every scenario for ``None``); they are recomputed,
    identically, when next asked for."""
    if scenario is None:
        _STORE.clear()
    else:
        _STORE.pop(scenario, None)


def cache_size(scenario: object = None) -> int:
    """How many results are kept (for ``scenario``, or in all)."""
    if scenario is None:
        return sum(len(r) for r in _STORE.values())
    return len(_STORE.get(scenario, {}))


def _remember(scenario: object, key: object, compute: Callable[[], object]) -> object:
    """The result stored for ``scenario`` under ``key``, computed by ``compute()`` the first
    time; the least recently used scenarios beyond :data:`MAX_SCENARIOS` are dropped."""
    try:
        results = _STORE[scenario]
        _STORE.move_to_end(scenario)
    except KeyError:
        results = _STORE[scenario] = {}
        while len(_STORE) > MAX_SCENARIOS:
            _STORE.popitem(last=False)
    try:
        value = results[key]
    except KeyError:
        value = results[key] = compute()
    return _hand_out(value)
