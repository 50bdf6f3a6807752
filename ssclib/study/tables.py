"""The tables of the reproduction contract, each from the study's own results.

The chapters show these same DataFrames and ``python -m ssclib reproduce`` writes them as CSV,
so the book and the files cannot disagree. Every table is tidy: key columns, ``paper`` (the
published value from :mod:`ssclib.model.paper`), ``model`` (computed here), then extra columns.
The rows of a table that several chapters share (Tables 2-5) come from the chapters'
namespaces of the study (``study.lq``, ``study.drf``) and are joined here. Reached as
``study.tables`` (:class:`Tables`).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..model import paper
from . import published
from .study import StudyPart

__all__ = ["CONTRACT_TABLES", "Tables"]

#: The files of the reproduction contract, in order, with the method of :class:`Tables` that
#: computes each (the PC-1000 matrices are 48 x 48 arrays, the rest tidy tables).
CONTRACT_TABLES = {
    "frequencies.csv": "frequencies",
    "table1.csv": "table1",
    "table2.csv": "table2",
    "table3.csv": "table3",
    "table4.csv": "table4",
    "table5.csv": "table5",
    "parameters.csv": "parameters",
    "fig5.csv": "fig5",
    "pc1000_MFDRF.csv": "pc1000_mfdrf",
    "pc1000_LQDRF.csv": "pc1000_lqdrf",
    "pc1000_LQG.csv": "pc1000_lqg",
}


def _join(*parts) -> pd.DataFrame:
    return pd.concat(parts, ignore_index=True, sort=False)


class Tables(StudyPart):
    """The reproduced tables of one :class:`~ssclib.study.Study` (``study.tables``)."""

    def compute(self, name: str) -> pd.DataFrame | np.ndarray:
        """The table of the contract file ``name`` (a DataFrame, or an array for ``pc1000_*``).

        Raises
        ------
        KeyError
            ``name`` is not a file of the contract; the message lists them.

        Examples
        --------
        >>> from ssclib.study import Study
        >>> Study().tables.compute("frequencies.csv").columns.tolist()
        ['mode', 'paper', 'model', 'error %', 'model Hz']
        """
        if name not in CONTRACT_TABLES:
            raise KeyError(f"no table {name!r}; the tables are {', '.join(CONTRACT_TABLES)}.")
        return getattr(self, CONTRACT_TABLES[name])()

    def frequencies(self) -> pd.DataFrame:
        """Open-loop natural frequencies of the modes (rad/s): Table 4 IP beside the model."""
        w = self.study.structure().modes().omega
        t4 = published.table(4, wide=True)
        df = pd.DataFrame({"mode": np.arange(1, w.size + 1), "paper": t4["open loop IP"].to_numpy(float),
                           "model": w})
        df["error %"] = 100 * (df["model"] / df["paper"] - 1)
        df["model Hz"] = w / (2 * np.pi)
        return df

    def table1(self) -> pd.DataFrame:
        """Table 1: the DRF gain matrices D (lb-s/in.)."""
        return _join(self.study.drf.table1())

    def table2(self) -> pd.DataFrame:
        """Table 2: closed-loop damping ratios of modes 1-6 (LQ rows, then DRF rows)."""
        return _join(self.study.lq.table2(), self.study.drf.table2())

    def table3(self) -> pd.DataFrame:
        """Table 3: quadratic performance indices (Q = I, R = 0.22 I, higher modes 0.001)."""
        return _join(self.study.lq.table3(), self.study.drf.table3())

    def table4(self) -> pd.DataFrame:
        """Table 4: open- and closed-loop roots of modes 1-19 (1/s)."""
        return _join(self.study.lq.table4(), self.study.drf.table4())

    def table5(self) -> pd.DataFrame:
        """Table 5: quadratic performance indices with the energy Q of Eq. (36)."""
        return _join(self.study.lq.table5(), self.study.drf.table5())

    def parameters(self) -> pd.DataFrame:
        """Scalar design parameters: LQR R, Kalman alpha shift, MFDRF gamma, LQDRF q, ..."""
        return _join(self.study.lq.parameters(), self.study.drf.parameters())

    def fig5(self) -> pd.DataFrame:
        """Fig. 5 features of the MFDRF loop (response at grid point 6, excitation at 9)."""
        return _join(self.study.vlab.fig5_table())

    def pc1000_mfdrf(self) -> np.ndarray:
        """PC-1000 matrix of the MFDRF law: -D in F11's 3 x 3 block, all else zero."""
        return self.study.digital.matrix("MFDRF")

    def pc1000_lqdrf(self) -> np.ndarray:
        """PC-1000 matrix of the LQDRF law: -D in F11's 3 x 3 block, all else zero."""
        return self.study.digital.matrix("LQDRF")

    def pc1000_lqg(self) -> np.ndarray:
        """PC-1000 matrix of the reduced LQG discretized at 0.001 s (Eqs. 38-41)."""
        return self.study.digital.matrix("LQG")
