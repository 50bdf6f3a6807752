"""Helpers the chapters use to put computed numbers into their prose.

The narrative of a chapter quotes results through myst-nb's ``glue``; :func:`glue` rounds
floating-point values to a fixed number of significant digits first, so that the stored outputs
(which nbval compares) do not depend on rounding noise of a particular machine.
"""

from __future__ import annotations

import numpy as np

from .study.text import mode_numbers_text

__all__ = ["glue", "mode_numbers_text", "side_by_side"]


def glue(name: str, value, display: bool = False, sig: int = 6):
    """Glue ``value`` under ``name`` for ``{glue:text}`` in a chapter's markdown.

    Floats (and numpy floating scalars) are rounded to ``sig`` significant digits and integers
    are stored as Python ints; strings and other objects are glued as they are. Requires myst-nb
    (installed with the book's environment).
    """
    from myst_nb import glue as _glue

    if isinstance(value, (bool, np.bool_)):
        value = bool(value)
    elif isinstance(value, (int, np.integer)):
        value = int(value)
    elif isinstance(value, (float, np.floating)):
        if not np.isfinite(value):
            raise ValueError(f"glue {name!r}: value is {value}; a chapter must not quote a non-finite number.")
        value = float(f"{float(value):.{int(sig)}g}")
    _glue(name, value, display=display)


def side_by_side(df, key, digits=4):
    """A tidy table (``mode``, ``key``, ``paper``, ``model``) as paper and model columns next to
    each other, one row per mode, rounded to ``digits`` (for reading, not for computing)."""
    wide = df.pivot(index="mode", columns=key, values=["paper", "model"]).swaplevel(axis=1)
    order = list(dict.fromkeys(df[key]))
    return wide[[(k, c) for k in order for c in ("paper", "model")]].round(digits)
