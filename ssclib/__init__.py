"""ssclib: structural vibration control of a cable-suspended beam, after the paper
"Analytical and Experimental Investigation of Output Feedback vs Linear Quadratic Regulator".

Inches, pounds and seconds at the public boundary; the paper's design time unit of 10^-2 s is
:data:`ssclib.core.statespace.TIME_UNIT_CS`, converted explicitly by
:meth:`ssclib.core.statespace.Plant.in_time_unit`.

The subpackages follow the paper and the flow of data, each using only those before it:

* :mod:`ssclib.core`: elements, assembly, structure, reduction (Eqs. 1-8), the plant
  (Eqs. 2-5), the one loop-closing function, mode tracking;
* :mod:`ssclib.model`: the paper's published data and the laboratory structure (Section III);
* :mod:`ssclib.optim`: multistart with KKT evidence, the SUMT interior penalty;
* :mod:`ssclib.laws`: LQR, Kalman filter and LQG (Eqs. 9-24), performance indices, direct
  rate feedback and its MFDRF and LQDRF designs (Eqs. 25-36);
* :mod:`ssclib.calibration`: the reconstruction of the laboratory structure;
* :mod:`ssclib.digital`: the PC-1000 and the sampled-data loop (Eqs. 37-42);
* :mod:`ssclib.experiment`: frequency responses, simulation and the virtual laboratory
  (Sections IV-V);
* :mod:`ssclib.study`: the paper's study, every result a function of a
  :class:`ssclib.study.Scenario` (``study.lq.loop(scenario, Design.LQG)``);
* :mod:`ssclib.cli`: ``python -m ssclib reproduce``; :mod:`ssclib.fileio`: files written so that
  they are always complete.

:mod:`ssclib.plots` and :mod:`ssclib.notebook` serve the book's chapters.
"""

from __future__ import annotations

import importlib
from typing import Any

__version__ = "0.2.0"

# The names a chapter uses most, by where they are defined. They are imported when first used
# (PEP 562), so that ``import ssclib`` and ``python -m ssclib --help`` stay fast.
_EXPORTS = {
    "Assembler": "core", "beam_element": "core", "hermite_shape": "core", "string_element": "core",
    "TIME_UNIT_CS": "core", "Plant": "core", "plant": "core", "reduced_plant": "core", "feedback": "core",
    "Modes": "core", "ReducedModel": "core", "Structure": "core", "modal_damping_matrix": "core",
    "reduce_model": "core", "first_order": "core", "lab_structure": "model.lab", "Scenario": "study", "Design": "study",
    "hinfstruct": "robust", "hinfnorm": "robust",
}
_SUBPACKAGES = ("core", "model", "optim", "laws", "calibration", "digital", "experiment", "robust", "study", "cli",
                "plots", "notebook", "fileio")

__all__ = list(_EXPORTS)


def __getattr__(name: str) -> Any:
    """The names of ``_EXPORTS`` and the subpackages, imported when first used (PEP 562)."""
    if name in _EXPORTS:
        value = getattr(importlib.import_module(f".{_EXPORTS[name]}", __name__), name)
        globals()[name] = value
        return value
    if name in _SUBPACKAGES:
        return importlib.import_module(f".{name}", __name__)
    raise AttributeError(f"module 'ssclib' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(list(globals()) + list(_EXPORTS) + list(_SUBPACKAGES))
