"""Helpers the chapters use to put computed numbers into their prose.

The narrative of a chapter quotes results through myst-nb's ``glue``; :func:`glue` rounds
floating-point values to a fixed number of significant digits first, so that the stored outputs
(which nbval compares) do not depend on rounding noise of a particular machine.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd

from .core._checks import check_bool, check_count
from .study.text import mode_numbers_text

__all__ = ["glue", "mode_numbers_text", "side_by_side", "rounded"]


def rounded(value: Any, sig: int = 6) -> Any:
    """``value`` as :func:`glue` stores it: a float (or numpy floating scalar) rounded to ``sig``
    significant digits, an integer as a Python int, a bool as a bool, anything else unchanged.

    Raises
    ------
    TypeError
        ``sig`` is not an integer.
    ValueError
        ``sig`` is not 1 to 17, or ``value`` is a NaN or infinite float.

    Examples
    --------
    >>> rounded(3.14159265, 3), rounded(np.int64(7)), rounded(np.bool_(True)), rounded("text")
    (3.14, 7, True, 'text')
    >>> rounded(float("nan"))
    Traceback (most recent call last):
    ...
    ValueError: value is nan; a chapter must not quote a non-finite number.
    """
    sig = check_count(sig, "sig (significant digits)", 1, 17)
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        if not np.isfinite(value):
            raise ValueError(f"value is {value}; a chapter must not quote a non-finite number.")
        return float(f"{float(value):.{sig}g}")
    return value


def glue(name: str, value: Any, display: bool = False, sig: int = 6) -> None:
    """Glue ``value`` under ``name`` for ``{glue:text}`` in a chapter's markdown.

    Floats (and numpy floating scalars) are rounded to ``sig`` significant digits and integers
    are stored as Python ints; strings and other objects are glued as they are
    (:func:`rounded`). Requires myst-nb (installed with the book's environment).

    Raises
    ------
    TypeError
        ``name`` is not a string, ``display`` not a bool, ``sig`` not an integer.
    ValueError
        ``name`` is empty, ``sig`` is not 1 to 17, or ``value`` is a NaN or infinite float.
    """
    if not isinstance(name, str):
        raise TypeError(f"glue name must be a string, got {name!r}.")
    if not name:
        raise ValueError("glue name must not be empty.")
    display = check_bool(display, "display")
    try:
        value = rounded(value, sig)
    except ValueError as exc:
        raise ValueError(f"glue {name!r}: {exc}") from None
    from myst_nb import glue as _glue

    _glue(name, value, display=display)


def side_by_side(df: pd.DataFrame, key: str, digits: int = 4) -> pd.DataFrame:
    """A tidy table (``mode``, ``key``, ``paper``, ``model``) as paper and model columns next to
    each other, one row per mode, rounded to ``digits`` (for reading, not for computing).

    Raises
    ------
    TypeError
        ``df`` is not a DataFrame, ``digits`` not an integer.
    ValueError
        ``digits`` < 0, or a (mode, key) pair appears twice.
    KeyError
        ``df`` lacks one of the columns ``mode``, ``key``, ``paper``, ``model``.

    Examples
    --------
    >>> df = pd.DataFrame({"mode": [1, 1, 2, 2], "design": ["A", "B", "A", "B"],
    ...                    "paper": [0.1, 0.2, 0.3, 0.4], "model": [0.11, 0.19, 0.31, 0.41]})
    >>> side_by_side(df, "design", 2).to_numpy().tolist()
    [[0.1, 0.11, 0.2, 0.19], [0.3, 0.31, 0.4, 0.41]]
    """
    if not isinstance(df, pd.DataFrame):
        raise TypeError(f"df must be a pandas DataFrame, got {type(df).__name__}.")
    digits = check_count(digits, "digits")
    missing = [c for c in ("mode", key, "paper", "model") if c not in df.columns]
    if missing:
        raise KeyError(f"df lacks the column(s) {missing}; it has {list(df.columns)}")
    if df.duplicated(["mode", key]).any():
        raise ValueError(f"df must have one row per (mode, {key}); some appear twice.")
    wide = df.pivot(index="mode", columns=key, values=["paper", "model"]).swaplevel(axis=1)
    order = list(dict.fromkeys(df[key]))
    return wide[[(k, c) for k in order for c in ("paper", "model")]].round(digits)
