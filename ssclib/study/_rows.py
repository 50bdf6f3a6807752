"""Tidy rows of the reproduced tables: the paper's rows with the model's values, extra rows, the
relative error. Shared by the chapters' modules of :mod:`ssclib.study`."""

from __future__ import annotations

from collections.abc import Iterable, Sequence

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike


def with_error(df: pd.DataFrame) -> pd.DataFrame:
    """Add ``error %`` of model against paper (blank where the paper has no value or prints 0)."""
    ref = df["paper"].where(df["paper"] != 0)
    df["error %"] = 100.0 * (df["model"] / ref - 1.0)
    return df


def paper_rows(published: pd.DataFrame, key: str, labels: Iterable[str], values: dict) -> pd.DataFrame:
    """Rows of ``published`` (tidy) whose ``key`` is in ``labels``, with ``model`` from ``values``
    (``values[label][mode - 1]``)."""
    df = published[published[key].isin(labels)].copy()
    df["model"] = [float(values[lab][mode - 1]) for mode, lab in zip(df["mode"], df[key])]
    return df.reset_index(drop=True)


def extra_rows(rows: Sequence[tuple], key: str) -> pd.DataFrame:
    """Rows ``(mode, label, paper, model)`` of designs the paper does not have (paper blank)."""
    return pd.DataFrame(rows, columns=["mode", key, "paper", "model"])


def per_mode(label: str, values: ArrayLike, paper: float = np.nan) -> list[tuple[int, str, float, float]]:
    """``(mode, label, paper, model)`` for each entry of ``values`` (mode 1 first)."""
    return [(i + 1, label, paper, float(v)) for i, v in enumerate(values)]
