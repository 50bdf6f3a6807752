"""Chapter 2's readings of the LQ designs: the paper's statements on the Kalman filter and on
spillover, checked on the model (Sec. III, Table 4; Eqs. 11, 13, 20-24).

A part of :class:`ssclib.study.lq.LQDesigns` (``study.lq``), kept apart from the designs: the
tables for reading that set the model's roots beside the paper's (the Kalman filter's noise,
the agreement of Table 4's columns, which modes the reduced-model LQG destabilizes and how far
it moves the modelled ones), and :func:`paper_beside_model`, the tidy tables of the chapters
as columns side by side. Roots in 1/s.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike

from ..core._checks import check_positive
from ..model import paper
from .study import memo

__all__ = ["paper_beside_model", "LQReadings"]


def paper_beside_model(df: pd.DataFrame, key: str, unit: str = "",
                       labels: Sequence[str] | None = None) -> pd.DataFrame:
    """A tidy table of the paper's and the model's values as columns side by side, for reading.

    Parameters
    ----------
    df : pandas.DataFrame
        Tidy rows ``mode``, ``key``, ``paper``, ``model`` (as :meth:`LQDesigns.table2` and the
        other tables return them).
    key : str
        The column naming the design or the table column (``'design'``, ``'column'``).
    unit : str
        Unit appended to every heading, e.g. ``'1/s'``; none by default.
    labels : sequence of str, optional
        The values of ``key`` to show, in order; default all, in the order of ``df``.

    Returns
    -------
    pandas.DataFrame
        ``mode`` and, per label, ``'<label>, paper (<unit>)'`` and ``'<label>, model (<unit>)'``;
        a label the paper has no value for (an extra design) has its model column only.

    Raises
    ------
    KeyError
        If ``df`` lacks one of the columns or a label is not in ``df[key]``.
    """
    need = ["mode", key, "paper", "model"]
    missing = [c for c in need if c not in df.columns]
    if missing:
        raise KeyError(f"df has no columns {missing}; it needs {need}.")
    order = list(dict.fromkeys(df[key])) if labels is None else list(labels)
    absent = [lab for lab in order if lab not in set(df[key])]
    if absent:
        raise KeyError(f"no rows with {key} {absent}; the table has {list(dict.fromkeys(df[key]))}.")
    suffix = f" ({unit})" if unit else ""
    out = pd.DataFrame({"mode": sorted(df["mode"].unique())})
    for lab in order:
        rows = df[df[key] == lab].set_index("mode")
        for kind in ("paper", "model"):
            col = rows[kind].reindex(out["mode"]).to_numpy(dtype=float)
            if kind == "paper" and np.isnan(col).all():
                continue
            out[f"{lab}, {kind}{suffix}"] = col
    return out


class LQReadings:
    """The readings of chapter 2 in ``study.lq`` (see :class:`ssclib.study.lq.LQDesigns`)."""

    @memo
    def _kalman_noise_sweep(self, factors: tuple) -> pd.DataFrame:
        from ..core.statespace import TIME_UNIT_CS

        rows = []
        for f in factors:
            w = self.scenario.kalman_w * f
            other = self if f == 1.0 else self.study.with_changes(kalman_w=w).lq
            rp = other.filter_tracking().roots.real / TIME_UNIT_CS
            rows.append((w, other.kalman_alpha() / TIME_UNIT_CS, float(rp.max()), float(rp.min()),
                         other.filter_regulator_ratio()))
        return pd.DataFrame(rows, columns=["W (times I)", "alpha (1/s)", "slowest filter RP (1/s)",
                                           "fastest filter RP (1/s)", "filter/regulator ratio"])

    def kalman_noise_sweep(self, factors: ArrayLike = (1e-2, 1.0, 1e2)) -> pd.DataFrame:
        """The full-order Kalman filter (Eq. 11) with the process noise ``W`` scaled by ``factors``.

        The paper (Sec. III): "The alpha shift dominated the design, whereas the noise matrices had
        an insignificant influence." For each factor a study with ``kalman_w`` times the factor
        (column ``W (times I)``): its alpha shift (``alpha (1/s)``; by the three-times rule,
        :meth:`~ssclib.study.lq.LQDesigns.kalman_alpha`, unless the scenario fixes
        ``kalman_alpha``), the slowest and the fastest real part of ``A - K C`` (``slowest filter RP
        (1/s)``, ``fastest filter RP (1/s)``) and the filter-to-regulator ratio
        (:meth:`~ssclib.study.lq.LQDesigns.filter_regulator_ratio`). Cached.

        Raises
        ------
        ValueError
            If a factor is not a positive finite number.
        """
        fs = tuple(float(f) for f in np.atleast_1d(factors))
        if not fs or any(not (np.isfinite(f) and f > 0) for f in fs):
            raise ValueError(f"factors must be positive and finite, got {factors!r}.")
        return self._kalman_noise_sweep(fs)

    def table4_agreement(self) -> pd.DataFrame:
        """Agreement of the Table 4 root columns with the paper, modelled and unmodelled modes apart.

        One row per column of :meth:`~ssclib.study.lq.LQDesigns.table4` with real parts (the
        full-order regulator and filter, the reduced LQG with 3 and 5 sensors) and per group of
        modes (``1-6``, ``7-19``): the largest and the median ``|model/paper - 1|`` (columns
        ``largest |error| (%)``, ``median |error| (%)``).
        """
        t4 = self.table4()
        n_r, n = self.scenario.n_modelled, int(t4["mode"].max())
        groups = {f"1-{n_r}": (1, n_r), f"{n_r + 1}-{n}": (n_r + 1, n)}
        rows = []
        for col in ("LQG full regulator RP", "LQG full filter RP", "LQG RP", "LQG 5-sensor RP"):
            for label, (lo, hi) in groups.items():
                e = t4.loc[(t4.column == col) & t4["mode"].between(lo, hi), "error %"].abs()
                rows.append((col, label, float(e.max()), float(e.median())))
        return pd.DataFrame(rows, columns=["column", "modes", "largest |error| (%)", "median |error| (%)"])

    def spillover_summary(self) -> pd.DataFrame:
        """Which modes the LQ loops destabilize (paper's zero damping in modes 7-19), model and paper.

        Rows ``LQR`` (the full-order regulator, Table 4's regulator column), ``LQG`` and
        ``LQG 5-sensor`` (the reduced-model design on the full plant, Eq. 21): the unstable modes
        (real part >= 0; the paper's from its Table 4 columns, as text) and the largest real part
        of the roots of modes 7-19 (``largest RP of 7-19, model (1/s)``, ``... paper (1/s)``).
        """
        from .text import mode_numbers_text

        pub4 = paper.table(4, wide=True)
        n_r = self.scenario.n_modelled
        rows = []
        for d, col in (("LQR", "LQG full regulator RP"), ("LQG", "LQG RP"), ("LQG 5-sensor", "LQG 5-sensor RP")):
            loop = self.loop(d)
            rows.append((d, mode_numbers_text(loop.unstable_modes), mode_numbers_text(pub4.index[pub4[col] >= 0]),
                         float(loop.roots.real[n_r:].max()), float(pub4[col].iloc[n_r:].max())))
        return pd.DataFrame(rows, columns=["design", "unstable modes, model", "unstable modes, paper",
                                           "largest RP of 7-19, model (1/s)", "largest RP of 7-19, paper (1/s)"])

    # -- the facts the text states
    def spillover_classification(self, clear: float = 0.05) -> pd.DataFrame:
        """The unmodelled modes of the reduced-model LQG sorted by how clearly they are (un)stable.

        The real parts of the roots of modes 7-19 of the reduced-model LQG on the full plant
        (``A_E`` of Eq. 21, the paper's zero damping in modes 7-19) with three and with five
        sensors, the model's (:meth:`~ssclib.study.lq.LQDesigns.loop`) and the paper's (Table 4,
        columns ``LQG RP`` and ``LQG 5-sensor RP``), four real parts per mode. A mode is ``'clearly
        unstable'`` when all four exceed ``clear``, ``'clearly stable'`` when all four lie below
        ``-clear``, ``'near the axis'`` when all four lie within ``clear`` of zero, and ``'mixed'``
        otherwise: the first class is what model and paper agree on whatever the sensor set, the
        third is where a small change of the high modes' shapes at the sensors can move a root
        across the axis.

        Parameters
        ----------
        clear : float
            Distance from the imaginary axis (1/s, positive) beyond which a root counts as
            clearly off it; default 0.05 1/s.

        Returns
        -------
        pandas.DataFrame
            Index ``mode`` (the unmodelled modes, 7-19); columns ``LQG, model (1/s)``,
            ``LQG, paper (1/s)``, ``LQG 5-sensor, model (1/s)``, ``LQG 5-sensor, paper (1/s)``,
            ``largest RP (1/s)`` and ``largest |RP| (1/s)`` (over the four), ``class``;
            ``attrs['clear']`` is ``clear``.

        Raises
        ------
        ValueError
            If ``clear`` is not a positive finite number.

        Examples
        --------
        >>> from ssclib.study import Study
        >>> cls = Study().lq.spillover_classification()
        >>> [int(m) for m in cls.index[cls["class"] == "clearly unstable"]]
        [9, 10]
        """
        clear = check_positive(clear, "clear (1/s)")
        n_r = self.scenario.n_modelled
        t4 = self.table4()
        cols = {}
        for design in ("LQG", "LQG 5-sensor"):
            rows = t4[t4.column == f"{design} RP"].set_index("mode").sort_index()
            for kind in ("model", "paper"):
                cols[f"{design}, {kind} (1/s)"] = rows[kind]
        rp = pd.DataFrame(cols).loc[n_r + 1:]
        rp.index.name = "mode"
        out = rp.copy()
        out["largest RP (1/s)"] = rp.max(axis=1)
        out["largest |RP| (1/s)"] = rp.abs().max(axis=1)
        kind = np.select([(rp > clear).all(axis=1), (rp < -clear).all(axis=1),
                          (rp.abs() <= clear).all(axis=1)],
                         ["clearly unstable", "clearly stable", "near the axis"], "mixed")
        out["class"] = kind
        out.attrs["clear"] = clear
        return out

    def modelled_mode_shift(self) -> pd.DataFrame:
        """How far the reduced-model LQG moves the roots of modes 1-6 from the regulators' roots.

        Real parts (1/s) of the root of each modelled mode: of the three-sensor reduced-model
        LQG on the full plant (``A_E``, Eq. 21, the paper's zero damping in modes 7-19), of the
        full-order regulator ``A - B F`` (Eq. 13, Table 4's regulator column), the same two from
        the paper's Table 4, and of the regulator designed on the reduced model itself,
        ``A_R - B_R F_R`` (Eqs. 20-21, its pole pairs in order of frequency). The reduced
        controller alone moves modes 1-6: on the reduced plant ``A_E`` has exactly the roots of
        ``A_R - B_R F_R`` and of the filter (separation), so the LQG's distance from the
        reduced regulator measures what the estimator and the unmodelled modes add.

        Returns
        -------
        pandas.DataFrame
            Index ``mode`` (1-6); columns ``LQG RP, model (1/s)``, ``regulator RP, model (1/s)``,
            ``reduced regulator RP (1/s)``, ``LQG RP, paper (1/s)``, ``regulator RP, paper
            (1/s)``, and the relative distances ``|LQG/regulator - 1|`` in the model and in the
            paper and ``|LQG/reduced regulator - 1|`` in the model (``LQG vs regulator, model
            (%)``, ``LQG vs regulator, paper (%)``, ``LQG vs reduced regulator (%)``).

        Raises
        ------
        ValueError
            If the reduced regulator does not have one complex pole pair per modelled mode (a
            scenario whose regulator overdamps a mode), so that its poles cannot be matched to
            the modes by frequency.
        """
        from ..core.statespace import TIME_UNIT_CS

        n_r = self.scenario.n_modelled
        t4 = self.table4().set_index(["column", "mode"])
        modes = pd.RangeIndex(1, n_r + 1, name="mode")

        def column(name, kind):
            return t4.loc[name, kind].reindex(modes).to_numpy(dtype=float)

        poles = self.regulator("reduced").poles
        pairs = poles[poles.imag > 0]
        if pairs.size != n_r:
            raise ValueError(f"the reduced regulator has {pairs.size} complex pole pairs, not one for each of "
                             f"the {n_r} modelled modes; its poles cannot be matched to the modes by frequency.")
        reduced = pairs[np.argsort(pairs.imag)].real / TIME_UNIT_CS  # by frequency, mode 1 first
        out = pd.DataFrame({
            "LQG RP, model (1/s)": column("LQG RP", "model"),
            "regulator RP, model (1/s)": column("LQG full regulator RP", "model"),
            "reduced regulator RP (1/s)": reduced,
            "LQG RP, paper (1/s)": column("LQG RP", "paper"),
            "regulator RP, paper (1/s)": column("LQG full regulator RP", "paper"),
        }, index=modes)
        lqg, lqg_p = out["LQG RP, model (1/s)"], out["LQG RP, paper (1/s)"]
        out["LQG vs regulator, model (%)"] = 100 * (lqg / out["regulator RP, model (1/s)"] - 1).abs()
        out["LQG vs regulator, paper (%)"] = 100 * (lqg_p / out["regulator RP, paper (1/s)"] - 1).abs()
        out["LQG vs reduced regulator (%)"] = 100 * (lqg / out["reduced regulator RP (1/s)"] - 1).abs()
        return out
