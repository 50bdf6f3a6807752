"""Computed numbers as prose, for the chapters' text (:func:`mode_numbers_text`)."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ..core._checks import check_real

__all__ = ["mode_numbers_text"]


def _whole(m) -> int:
    v = check_real(m, "mode numbers")
    if v != int(v) or v < 0:
        raise ValueError(f"mode numbers must be whole numbers >= 0, got {m!r}.")
    return int(v)


def mode_numbers_text(modes: ArrayLike) -> str:
    """Mode (or grid point) numbers as prose: ``(10, 11, 12)`` -> ``'10-12'``,
    ``(7, 8)`` -> ``'7 and 8'``, ``(9, 10, 18)`` -> ``'9, 10 and 18'``.

    Runs of three or more consecutive numbers become ranges; ``'none'`` for no numbers. Used to
    put computed lists of modes into the book's prose.

    Raises
    ------
    TypeError
        An entry is not a number (``True`` and ``'7'`` are refused).
    ValueError
        An entry is not a whole number >= 0 (``2.5`` is refused, not truncated; ``7.0`` is 7).

    Examples
    --------
    >>> mode_numbers_text((10, 11, 12)), mode_numbers_text([7, 8]), mode_numbers_text([9, 10, 18])
    ('10-12', '7 and 8', '9, 10 and 18')
    >>> mode_numbers_text(())
    'none'
    """
    nums = sorted({_whole(m) for m in np.atleast_1d(modes)}) if np.size(modes) else []
    if not nums:
        return "none"
    runs, start = [], nums[0]
    for a, b in zip(nums, nums[1:] + [None]):
        if b != a + 1:
            runs.append(str(start) if a == start else f"{start}-{a}" if a > start + 1 else f"{start}, {a}")
            start = b
    parts = ", ".join(runs).split(", ")
    return parts[0] if len(parts) == 1 else ", ".join(parts[:-1]) + " and " + parts[-1]
