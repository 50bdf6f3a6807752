"""The study object: one scenario, the laboratory models built from it, and every result of the
chapters, each computed once.

``Study()`` is the book's study (the default :class:`~ssclib.study.scenario.Scenario`);
``Study(scenario)`` or :meth:`Study.with_changes` any other. Its results are reached through one
namespace per chapter of the paper's study:

* :attr:`Study.lq` (chapter 2, :class:`ssclib.study.lq.LQDesigns`): LQR, Kalman filter, LQG and
  spillover, the LQ columns of Tables 2-5;
* :attr:`Study.drf` (chapter 3, :class:`ssclib.study.drf.DRFDesigns`): MFDRF and LQDRF, the DRF
  columns of Tables 1-5;
* :attr:`Study.digital` (chapter 4, :class:`ssclib.study.digital.DigitalDesigns`): the PC-1000
  and the sampled-data loops;
* :attr:`Study.vlab` (chapter 5, :class:`ssclib.study.vlab.VirtualLabStudy`): the virtual
  laboratory and Fig. 5;
* :attr:`Study.tables` (:class:`ssclib.study.tables.Tables`): the tables of the reproduction
  contract, joined from the chapters' rows.

A study owns its cache: each result is computed the first time it is asked for and kept (arrays
read-only, tables copied on every hand-out), so a chapter, ``python -m ssclib reproduce`` and the
tests see the same numbers. Nothing is cached at module level. The study cannot be changed; a
changed scenario is a new study with an empty cache.

Units: the LQ designs and performance indices are in the paper's design time unit
(:data:`ssclib.core.statespace.TIME_UNIT_CS`, 10^-2 s), as the paper's ``Q = I, R = 0.22 I``
are; roots are reported in 1/s; rate-feedback gains in lb-s/in.
"""

from __future__ import annotations

import functools
import importlib
import inspect
from collections.abc import Callable

from ..core.structure import Structure
from . import lab
from .cache import clear_cache, key_value, remember
from .lab import LabModels, check_higher_modes
from .scenario import Scenario

__all__ = ["LabModels", "Study", "StudyPart", "memo"]


class StudyPart:
    """A part of a :class:`Study` (``study.lq``, ``study.drf`` ...): the results of one chapter.

    Its methods read the settings from :attr:`scenario` and cache their results in the study
    (:func:`memo`).
    """

    def __init__(self, study: Study) -> None:
        self.study = study

    @property
    def scenario(self) -> Scenario:
        """The settings of the study this part belongs to."""
        return self.study.scenario


def memo(method: Callable) -> Callable:
    """Cache a method of a study namespace (an object with a ``study`` attribute) in the study's
    one cache (:func:`ssclib.study.cache.remember`, keyed by the scenario)."""

    @functools.wraps(method)
    def wrapper(self, *args, **kwargs):
        key = (method.__qualname__, key_value(args), tuple(sorted((k, key_value(v)) for k, v in kwargs.items())))
        return remember(self.study.scenario, key, lambda: method(self, *args, **kwargs))

    return wrapper


class _Bound:
    """A converted chapter module with the scenario bound: ``study.lq.loop(d)`` is
    ``lq.loop(study.scenario, d)``."""

    def __init__(self, module, scenario):
        self._module, self._scenario = module, scenario

    def __getattr__(self, name):
        attr = getattr(self._module, name)
        if callable(attr) and not isinstance(attr, type):
            try:
                first = next(iter(inspect.signature(attr).parameters))
            except (StopIteration, ValueError, TypeError):
                return attr
            if first == "scenario":
                return functools.partial(attr, self._scenario)
        return attr


_PARTS = {"lq": ("lq", "LQDesigns"), "drf": ("drf", "DRFDesigns"), "digital": ("digital", "DigitalDesigns"),
          "vlab": ("vlab", "VirtualLabStudy"), "robust": ("robust", "RobustStudy"), "tables": ("tables", "Tables")}


class Study:
    """The paper's study on one scenario (see the module docstring).

    Parameters
    ----------
    scenario : Scenario, optional
        The settings; default the book's (:class:`~ssclib.study.scenario.Scenario` ``()``).

    Attributes
    ----------
    lq : ssclib.study.lq.LQDesigns
        Chapter 2: LQR, Kalman filter, LQG and spillover.
    drf : ssclib.study.drf.DRFDesigns
        Chapter 3: MFDRF and LQDRF.
    digital : ssclib.study.digital.DigitalDesigns
        Chapter 4: the PC-1000 and the sampled-data loops.
    vlab : ssclib.study.vlab.VirtualLabStudy
        Chapter 5: the virtual laboratory and Fig. 5.
    tables : ssclib.study.tables.Tables
        The tables of the reproduction contract.

    Examples
    --------
    >>> from ssclib.study import Study
    >>> study = Study()
    >>> round(float(study.structure().modes().hz[0]), 2)
    1.9
    >>> study.scenario.source("lq_r"), study.scenario.lq_r
    ('paper', 0.22)
    """

    __slots__ = ("_scenario", "_cache", "lq", "drf", "digital", "vlab", "robust", "tables", "_frozen")

    def __init__(self, scenario: Scenario | None = None) -> None:
        if scenario is None:
            scenario = Scenario()
        if not isinstance(scenario, Scenario):
            raise TypeError(f"scenario must be an ssclib.study.Scenario, got {type(scenario).__name__}.")
        object.__setattr__(self, "_scenario", scenario)
        object.__setattr__(self, "_cache", None)
        for part, (mod, cls) in _PARTS.items():
            module = importlib.import_module(f"ssclib.study.{mod}")
            obj = getattr(module, cls)(self) if hasattr(module, cls) else _Bound(module, scenario)
            object.__setattr__(self, part, obj)
        object.__setattr__(self, "_frozen", True)

    def __setattr__(self, name, value):
        raise AttributeError("a Study cannot be changed; make a new one with Study.with_changes(...).")

    def __repr__(self) -> str:
        changed = self._scenario.changed()
        return f"Study({', '.join(f'{k}={v!r}' for k, v in changed.items()) or 'the book scenario'})"

    @property
    def scenario(self) -> Scenario:
        """The settings of this study (immutable)."""
        return self._scenario

    def with_changes(self, **changes: object) -> "Study":
        """A new study whose scenario has ``changes`` (see :meth:`Scenario.replace`)."""
        return Study(self._scenario.replace(**changes))

    def _remember(self, key, compute):
        return remember(self._scenario, key, compute)

    def clear_cache(self) -> None:
        """Forget every computed result (they are recomputed, identically, when asked for)."""
        clear_cache(self._scenario)

    def structure(self, higher_modes: float | None = None) -> Structure:
        """:func:`ssclib.study.lab.structure` of this scenario."""
        return lab.structure(self._scenario, higher_modes)

    def build_models(self, higher_modes: float = 0.0) -> LabModels:
        """:func:`ssclib.study.lab.build_models` of this scenario."""
        return lab.build_models(self._scenario, higher_modes)

    def models(self, higher_modes: float = 0.0) -> LabModels:
        """:func:`ssclib.study.lab.models` of this scenario."""
        return lab.models(self._scenario, higher_modes)

    # a Study is its own namespace for memo (``self.study``)
    @property
    def study(self) -> "Study":
        return self
