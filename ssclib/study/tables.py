"""The tables of the reproduction contract, each from the study's own results.

The chapters show these same DataFrames and ``python -m ssclib reproduce`` writes them as CSV,
so the book and the files cannot disagree. Every table is tidy: key columns, ``paper`` (the
published value from :mod:`ssclib.model.paper`), ``model`` (computed here), then extra columns.
The rows of a table that several chapters share (Tables 2-5) come from the chapters'
results (:mod:`ssclib.study.lq`, :mod:`ssclib.study.drf`) and are joined here.

Examples
--------
>>> from ssclib.study import Scenario, tables
>>> tables.compute(Scenario(), "frequencies.csv").columns.tolist()
['mode', 'paper', 'model', 'error %', 'model Hz']
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from . import digital, drf, lab, lq, published, vlab
from .designs import Design
from .scenario import Scenario

__all__ = ["CONTRACT_TABLES", "compute", "frequencies", "table1", "table2", "table3", "table4", "table5",
           "parameters", "fig5", "pc1000_mfdrf", "pc1000_lqdrf", "pc1000_lqg"]


def _join(*parts) -> pd.DataFrame:
    return pd.concat(parts, ignore_index=True, sort=False)


def compute(scenario: Scenario, name: str) -> pd.DataFrame | np.ndarray:
    """The table of the contract file ``name`` (a DataFrame, or an array for ``pc1000_*``).

    Raises
    ------
    KeyError
        ``name`` is not a file of the contract; the message lists them.

    Examples
    --------
    >>> from ssclib.study import Scenario
    >>> compute(Scenario(), "table1.csv").columns.tolist()[:4]
    ['design', 'actuator', 'sensor', 'paper']
    """
    if name not in CONTRACT_TABLES:
        raise KeyError(f"no table {name!r}; the tables are {', '.join(CONTRACT_TABLES)}.")
    return CONTRACT_TABLES[name](scenario)


def frequencies(scenario: Scenario) -> pd.DataFrame:
    """Open-loop natural frequencies of the modes (rad/s): Table 4 IP beside the model."""
    w = lab.structure(scenario).modes().omega
    t4 = published.table(4, wide=True)
    df = pd.DataFrame({"mode": np.arange(1, w.size + 1), "paper": t4["open loop IP"].to_numpy(float),
                       "model": w})
    df["error %"] = 100 * (df["model"] / df["paper"] - 1)
    df["model Hz"] = w / (2 * np.pi)
    return df


def table1(scenario: Scenario) -> pd.DataFrame:
    """Table 1: the DRF gain matrices D (lb-s/in.)."""
    return _join(drf.table1(scenario))


def table2(scenario: Scenario) -> pd.DataFrame:
    """Table 2: closed-loop damping ratios of modes 1-6 (LQ rows, then DRF rows)."""
    return _join(lq.table2(scenario), drf.table2(scenario))


def table3(scenario: Scenario) -> pd.DataFrame:
    """Table 3: quadratic performance indices (Q = I, R = 0.22 I, higher modes 0.001)."""
    return _join(lq.table3(scenario), drf.table3(scenario))


def table4(scenario: Scenario) -> pd.DataFrame:
    """Table 4: open- and closed-loop roots of modes 1-19 (1/s)."""
    return _join(lq.table4(scenario), drf.table4(scenario))


def table5(scenario: Scenario) -> pd.DataFrame:
    """Table 5: quadratic performance indices with the energy Q of Eq. (36)."""
    return _join(lq.table5(scenario), drf.table5(scenario))


def parameters(scenario: Scenario) -> pd.DataFrame:
    """Scalar design parameters: LQR R, Kalman alpha shift, MFDRF gamma, LQDRF q, ..."""
    return _join(lq.parameters(scenario), drf.parameters(scenario))


def fig5(scenario: Scenario) -> pd.DataFrame:
    """Fig. 5 features of the MFDRF loop (response at grid point 6, excitation at 9)."""
    return _join(vlab.fig5_table(scenario))


def pc1000_mfdrf(scenario: Scenario) -> np.ndarray:
    """PC-1000 matrix of the MFDRF law: -D in F11's 3 x 3 block, all else zero."""
    return digital.matrix(scenario, Design.MFDRF)


def pc1000_lqdrf(scenario: Scenario) -> np.ndarray:
    """PC-1000 matrix of the LQDRF law: -D in F11's 3 x 3 block, all else zero."""
    return digital.matrix(scenario, Design.LQDRF)


def pc1000_lqg(scenario: Scenario) -> np.ndarray:
    """PC-1000 matrix of the reduced LQG discretized at 0.001 s (Eqs. 38-41)."""
    return digital.matrix(scenario, Design.LQG)


#: The files of the reproduction contract, in order, with the function that computes each (the
#: PC-1000 matrices are 48 x 48 arrays, the rest tidy tables).
CONTRACT_TABLES = {
    "frequencies.csv": frequencies,
    "table1.csv": table1,
    "table2.csv": table2,
    "table3.csv": table3,
    "table4.csv": table4,
    "table5.csv": table5,
    "parameters.csv": parameters,
    "fig5.csv": fig5,
    "pc1000_MFDRF.csv": pc1000_mfdrf,
    "pc1000_LQDRF.csv": pc1000_lqdrf,
    "pc1000_LQG.csv": pc1000_lqg,
}
