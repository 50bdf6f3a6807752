"""The paper's published numbers as tidy tables: Tables 1-5, the Fig. 5 values and the facts.

The numbers themselves are :mod:`ssclib.model.paper`'s (read once from ``data/paper.json``,
handed out as arrays); this module lays them out as the DataFrames the reproduction contract and
the chapters show: key columns, then ``paper``.

Examples
--------
>>> from ssclib.study import published
>>> t = published.table(2)
>>> list(t.columns), len(t)
(['mode', 'design', 'paper'], 30)
>>> published.table(4, wide=True).shape
(19, 9)
"""

from __future__ import annotations

import pandas as pd

from ..core._checks import check_bool
from ..model import paper

__all__ = ["table", "fig5", "facts"]


def table(n: int, wide: bool = False) -> pd.DataFrame:
    """One published table in the tidy long form of the reproduction contract.

    Parameters
    ----------
    n : int
        Table number, 1 to 5.
    wide : bool, optional
        For Tables 2-5, return the table as printed instead: index ``mode``, one column per
        design (or Table 4 column). Table 1 is always long (use
        :func:`ssclib.model.paper.table1` for matrices).

    Returns
    -------
    pandas.DataFrame
        Long form: the key columns, then ``paper``.

        * Table 1: ``design``, ``actuator``, ``sensor``, ``paper`` (lb-s/in);
        * Tables 2, 3, 5: ``mode``, ``design``, ``paper`` (damping ratio; performance index with
          Q = I, R = 0.22 I; performance index with the energy Q of Eq. (36));
        * Table 4: ``mode``, ``column``, ``paper`` (1/s).

        Rows are ordered by the first key, then the paper's column order.

    Raises
    ------
    TypeError
        ``n`` is not an integer, or ``wide`` not a bool.
    ValueError
        ``n`` is not 1 to 5.
    """
    labels = paper.labels(n)
    n = int(n)
    wide = check_bool(wide, "wide")
    if n == 1:
        gp = paper.grid_points()
        rows = [(design, gp[i], gp[j], float(paper.table1(design)[i, j]))
                for design in labels for i in range(len(gp)) for j in range(len(gp))]
        return pd.DataFrame(rows, columns=["design", "actuator", "sensor", "paper"])
    modes = paper.modes(n).tolist()
    cols = {lab: paper.column(n, lab) for lab in labels}
    if wide:
        return pd.DataFrame(cols, index=pd.Index(modes, name="mode"))
    key = "column" if n == 4 else "design"
    rows = [(m, lab, float(cols[lab][k])) for k, m in enumerate(modes) for lab in labels]
    return pd.DataFrame(rows, columns=["mode", key, "paper"])


def fig5() -> pd.DataFrame:
    """Fig. 5 values quoted in Sec. V (MFDRF, response at grid point 6, excitation at 9).

    Returns
    -------
    pandas.DataFrame
        Columns ``feature`` (first peak, second peak, third peak, antiresonance), ``quantity``
        (frequency, theory magnitude, experiment magnitude), ``paper`` and ``unit`` (Hz for the
        frequency, in./lb for the displacement-to-force FRF magnitudes). 12 rows.
    """
    rows = [(feat, qty, paper.fig5_value(feat, qty), paper.fig5_unit(qty))
            for feat in paper.FIG5_FEATURES for qty in paper.FIG5_QUANTITIES]
    return pd.DataFrame(rows, columns=["feature", "quantity", "paper", "unit"])


def facts() -> pd.DataFrame:
    """All stated facts: columns ``name``, ``value``, ``unit``, ``source``."""
    rows = [(k, paper.value(k), paper.fact(k)["unit"], paper.fact(k)["source"]) for k in paper.fact_names()]
    return pd.DataFrame(rows, columns=["name", "value", "unit", "source"])


