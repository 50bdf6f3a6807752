"""The paper's published numbers: Tables 1-5, the Fig. 5 values of Sec. V and the stated facts.

Every number lives once, in ``ssclib/data/paper.json``, copied exactly as published. This module
reads that file once and hands the numbers out as arrays (the same numbers as tidy tables, key
columns then ``paper``, are :mod:`ssclib.study.published`), with the labels of the reproduction
contract:

* Tables 2 and 3 designs: ``LQR``, ``LQG``, ``LQG 5-sensor``, ``MFDRF``, ``LQDRF``;
* Table 4 columns: ``open loop RP``, ``open loop IP``, ``LQG full regulator RP``,
  ``LQG full filter RP``, ``LQG full filter IP``, ``LQG RP``, ``LQG 5-sensor RP``,
  ``MFDRF RP``, ``LQDRF RP``;
* Table 5 designs: ``LQR``, ``LQG full model``, ``LQG``, ``LQDRF``.

Quantities that follow from the published numbers (the MFDRF force ratio gamma of Eq. (27), the
open-loop roots and damping ratios of Table 4) are computed here, never stored.

Units: Table 1 in lb-s/in; Table 2 damping ratios; Tables 3 and 5 performance indices
(dimensionless, weights in the design time unit 0.01 s); Table 4 roots in 1/s; Fig. 5 frequencies
in Hz and magnitudes in in./lb.
"""

from __future__ import annotations

import copy
import json
from functools import lru_cache
from importlib import resources

import numpy as np

from ..core._checks import check_bool, check_count

__all__ = [
    "FIG5_FEATURES",
    "FIG5_QUANTITIES",
    "TABLE2_DESIGNS",
    "TABLE4_COLUMNS",
    "TABLE5_DESIGNS",
    "column",
    "fact",
    "fact_names",
    "fig5_unit",
    "fig5_value",
    "grid_points",
    "labels",
    "mfdrf_gamma",
    "modes",
    "open_loop_damping",
    "open_loop_roots",
    "table1",
    "value",
]

TABLE2_DESIGNS = ("LQR", "LQG", "LQG 5-sensor", "MFDRF", "LQDRF")
"""Design labels of Tables 2 and 3, in the paper's column order."""

TABLE4_COLUMNS = (
    "open loop RP",
    "open loop IP",
    "LQG full regulator RP",
    "LQG full filter RP",
    "LQG full filter IP",
    "LQG RP",
    "LQG 5-sensor RP",
    "MFDRF RP",
    "LQDRF RP",
)
"""Column labels of Table 4, in the paper's column order."""

TABLE5_DESIGNS = ("LQR", "LQG full model", "LQG", "LQDRF")
"""Design labels of Table 5, in the paper's column order."""

FIG5_FEATURES = ("first peak", "second peak", "third peak", "antiresonance")
"""The Fig. 5 features quoted in Sec. V."""
FIG5_QUANTITIES = ("frequency", "theory magnitude", "experiment magnitude")
"""The quantities of each Fig. 5 feature."""
_LABELS = {2: TABLE2_DESIGNS, 3: TABLE2_DESIGNS, 4: TABLE4_COLUMNS, 5: TABLE5_DESIGNS}


@lru_cache(maxsize=1)
def _raw() -> dict:
    """The parsed data file (read once; callers must not mutate it)."""
    text = resources.files("ssclib").joinpath("data/paper.json").read_text(encoding="utf-8")
    return json.loads(text)


def _table_data(n: int) -> dict:
    try:
        n = check_count(n, "table number n", 1, 5)
    except TypeError:
        raise TypeError(f"table number n must be an integer (the paper has Tables 1 to 5), got {n!r}.") from None
    except ValueError:
        raise ValueError(f"The paper has Tables 1 to 5; got table n = {n!r}.") from None
    return _raw()["tables"][str(n)]


def _check_name(name: object, what: str) -> str:
    if not isinstance(name, str):
        raise TypeError(f"{what} must be a string, got {name!r} ({type(name).__name__}).")
    return name


def table1(design: str) -> np.ndarray:
    """Published gain matrix D of a direct rate feedback design (Table 1), in lb-s/in.

    Parameters
    ----------
    design : {'MFDRF', 'LQDRF'}
        The design whose matrix D of Eq. (25) is wanted.

    Returns
    -------
    numpy.ndarray
        3 x 3 array (a fresh copy): row i is the actuator at grid point 5, 7, 9, column j the
        sensor at grid point 5, 7, 9, so that ``u = -D @ qdot`` with ``qdot`` in in./s and ``u``
        in lb (Eqs. 25-26).

    Raises
    ------
    TypeError
        ``design`` is not a string.
    KeyError
        ``design`` is not a design of Table 1; the message lists them.

    Examples
    --------
    >>> table1("MFDRF").shape
    (3, 3)
    """
    designs = _table_data(1)["designs"]
    _check_name(design, "design")
    if design not in designs:
        raise KeyError(f"Table 1 has designs {sorted(designs)}; got {design!r}.")
    return np.array(designs[design], dtype=float)


def labels(n: int) -> tuple[str, ...]:
    """The column labels of Table ``n`` (2-5) in the paper's order (designs, or Table 4's
    columns); for Table 1 its designs.

    Examples
    --------
    >>> labels(5)
    ('LQR', 'LQG full model', 'LQG', 'LQDRF')
    """
    data = _table_data(n)
    return tuple(data["designs"]) if int(n) == 1 else _LABELS[int(n)]


def modes(n: int) -> np.ndarray:
    """The mode numbers of the rows of Table ``n`` (2-5), in the printed order."""
    data = _table_data(n)
    if int(n) == 1:
        raise ValueError("Table 1 has no modes: it is the 3 x 3 gain matrices (use table1).")
    return np.asarray(data["modes"], dtype=int)


def column(n: int, label: str) -> np.ndarray:
    """One printed column of Table ``n`` (2-5) as a float array, row ``k`` for mode
    ``modes(n)[k]``.

    Raises
    ------
    KeyError
        ``label`` is not a column of that table; the message lists them.

    Examples
    --------
    >>> column(4, "open loop IP").shape
    (19,)
    >>> column(2, "MFDRF").size, modes(2).tolist() == list(range(1, 7))
    (6, True)
    """
    data = _table_data(n)
    _check_name(label, "column label")
    if int(n) == 1:
        raise ValueError("Table 1 is the 3 x 3 gain matrices: use table1(design).")
    if label not in _LABELS[int(n)]:
        raise KeyError(f"Table {int(n)} has columns {_LABELS[int(n)]}; got {label!r}.")
    return np.asarray(data["columns"][label], dtype=float)


def grid_points() -> tuple[int, ...]:
    """The grid points of Table 1's rows (actuators) and columns (sensors): 5, 7, 9."""
    return tuple(_table_data(1)["grid_points"])


def fig5_value(feature: str, quantity: str) -> float:
    """A Fig. 5 value quoted in Sec. V: ``feature`` of :data:`FIG5_FEATURES`, ``quantity`` of
    :data:`FIG5_QUANTITIES` (unit :func:`fig5_unit`)."""
    data = _raw()["fig5"]
    if feature not in FIG5_FEATURES or quantity not in FIG5_QUANTITIES:
        raise KeyError(f"Fig. 5 features are {FIG5_FEATURES} and quantities {FIG5_QUANTITIES}; "
                       f"got {feature!r}, {quantity!r}.")
    return float(data["features"][feature][quantity])


def fig5_unit(quantity: str) -> str:
    """The unit of a Fig. 5 quantity (Hz for the frequency, in./lb for the magnitudes)."""
    if quantity not in FIG5_QUANTITIES:
        raise KeyError(f"Fig. 5 quantities are {FIG5_QUANTITIES}; got {quantity!r}.")
    return _raw()["fig5"]["units"][quantity]


def fact_names() -> tuple[str, ...]:
    """The names of the facts the paper states (:func:`fact`, :func:`value`), in file order."""
    return tuple(_raw()["values"])


def fact(name: str) -> dict:
    """A stated fact with its provenance: ``{'value', 'unit', 'source'}``.

    Parameters
    ----------
    name : str
        One of the names listed by :func:`fact_names` (e.g. ``'LQR R'``, ``'LQDRF q'``).

    Raises
    ------
    TypeError
        ``name`` is not a string.
    KeyError
        If the paper states no fact under that name; the message lists the known names.

    Examples
    --------
    >>> sorted(fact("LQR R"))
    ['source', 'unit', 'value']
    """
    _check_name(name, "fact name")
    values = _raw()["values"]
    if name not in values:
        raise KeyError(
            f"No stated fact named {name!r}. Known names: " + ", ".join(sorted(values)) + "."
        )
    return copy.deepcopy(values[name])


def value(name: str) -> float | int | str | bool | tuple:
    """The value of a fact stated in the paper's text (scalar, string or tuple).

    Parameters
    ----------
    name : str
        Fact name, e.g. ``'LQR R'`` (0.22, with Q = I, time unit 0.01 s), ``'LQDRF q'``,
        ``'zeta_L'``, ``'LQG sampling period'`` (s), ``'beam length'`` (in). See :func:`fact_names`
        for all names with their units and the sentence they come from.

    Returns
    -------
    float, int, str, bool or tuple
        Lists in the data file are returned as tuples.

    Raises
    ------
    TypeError
        ``name`` is not a string.
    KeyError
        If the name is unknown; the message lists the known names.

    Examples
    --------
    >>> value("LQR R"), value("beam length"), value("n_R")
    (0.22, 80.0, 6)
    """
    v = fact(name)["value"]
    return tuple(v) if isinstance(v, list) else v


def open_loop_roots() -> np.ndarray:
    """Open-loop roots of the 19 modes from Table 4, RP + j IP, in 1/s.

    Returns
    -------
    numpy.ndarray
        Complex array of length 19 (upper-half-plane root of each mode, mode 1 first).
    """
    cols = _table_data(4)["columns"]
    return np.asarray(cols["open loop RP"], dtype=float) + 1j * np.asarray(
        cols["open loop IP"], dtype=float
    )


def open_loop_damping() -> np.ndarray:
    """Open-loop damping ratios implied by Table 4, ``zeta_i = -RP / |lambda_i|``.

    Returns
    -------
    numpy.ndarray
        Length 19, mode 1 first; 0 for the modes 7-19 the paper left undamped (RP = 0.00).
        These are the inherent damping ratios used in Eq. (6) for the first six modes, to the
        precision of the printed roots.
    """
    lam = open_loop_roots()
    return -lam.real / np.abs(lam) + 0.0  # + 0.0 turns -0.0 of the undamped modes into 0.0


def mfdrf_gamma() -> float:
    """Maximum force ratio gamma of the published MFDRF gains (Table 1, Eqs. 27-28), lb-s/in.

    ``gamma = max_i sum_j |d_ij|``, the largest actuator force per unit sensor velocity bound.

    Returns
    -------
    float
        Computed from :func:`table1` ``('MFDRF')``, not stored.

    Examples
    --------
    >>> D = table1("MFDRF")
    >>> mfdrf_gamma() == float(np.abs(D).sum(axis=1).max())
    True
    """
    return float(np.abs(table1("MFDRF")).sum(axis=1).max())
