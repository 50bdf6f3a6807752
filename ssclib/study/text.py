"""Computed numbers as prose, for the chapters' text (:func:`mode_numbers_text`)."""

from __future__ import annotations

import numpy as np

__all__ = ["mode_numbers_text"]


def mode_numbers_text(modes) -> str:
    """Mode (or grid point) numbers as prose: ``(10, 11, 12)`` -> ``'10-12'``,
    ``(7, 8)`` -> ``'7 and 8'``, ``(9, 10, 18)`` -> ``'9, 10 and 18'``.

    Runs of three or more consecutive numbers become ranges; ``'none'`` for no numbers. Used to
    put computed lists of modes into the book's prose.
    """
    nums = sorted({int(m) for m in np.atleast_1d(modes)}) if np.size(modes) else []
    if not nums:
        return "none"
    runs, start = [], nums[0]
    for a, b in zip(nums, nums[1:] + [None]):
        if b != a + 1:
            runs.append(str(start) if a == start else f"{start}-{a}" if a > start + 1 else f"{start}, {a}")
            start = b
    parts = ", ".join(runs).split(", ")
    return parts[0] if len(parts) == 1 else ", ".join(parts[:-1]) + " and " + parts[-1]
