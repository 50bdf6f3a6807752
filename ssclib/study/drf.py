"""The direct rate feedback designs of chapter 3 on the laboratory structure (Eqs. 25-35).

The MFDRF and LQDRF designs (:func:`ssclib.control.drf.mfdrf`, :func:`ssclib.control.drf.lqdrf`)
with the paper's settings and their variants (the exact LQDRF optimum, other numbers of initial
conditions), the LQDRF interior-penalty paths (log barrier and NEWSUMT-A's extended penalty), the
sensitivity of the stopping rule, and the DRF columns of Tables 1-5 and of the parameters table.
Reached as ``study.drf`` (:class:`DRFDesigns`); gains in lb-s/in., indices in the design time
unit.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike

from ..control.drf import BarrierCycle, lqdrf, mfdrf
from ..control.drfdesign import DRFDesign, DRFOptions
from ..control.performance import rate_feedback_index_and_gradient
from ..control.ratefb import closed_loop_matrix
from ..core._checks import (
    _describe,
    as_vector,
    check_bool,
    check_choice,
    check_finite,
    check_nonnegative,
    check_positive,
    check_real,
)
from ..core.statespace import TIME_UNIT_CS
from ..core.tracking import ModeTracking
from ..model import paper
from ..model.lab import PAIRS
from ..optim.sumt import SUMTOptions
from ._rows import extra_rows, paper_rows, per_mode, with_error
from .lq import ControlWeight
from .study import StudyPart, memo

__all__ = ["DRF_DESIGNS", "DRFDesigns"]

#: The two direct rate feedback designs of the paper.
DRF_DESIGNS = ("MFDRF", "LQDRF")

#: Penalty functions compared by :meth:`DRFDesigns.penalty_comparison`, with the r range of their
#: paths (the extended penalty approaches the optimum as sqrt(r), so its path needs more decades).
LQDRF_PENALTY_PATHS = {"log": (-1.5, -6.0), "extended": (-1.5, -9.0)}


def _check_decades(decades) -> tuple[float, float]:
    """``(first, last)`` exponents of ``r``, ``first > last`` (the path runs down in ``r``)."""
    if isinstance(decades, (str, bytes)) or not isinstance(decades, (tuple, list)) or len(decades) != 2:
        raise TypeError(f"decades must be a pair (first, last) of exponents of r, got {_describe(decades)}.")
    first, last = (check_real(v, "decades entries") for v in decades)
    if not first > last:
        raise ValueError(f"decades must run down (first > last, r decreasing), got {decades!r}.")
    return first, last


class DRFDesigns(StudyPart):
    """The DRF designs of chapter 3 for one :class:`~ssclib.study.Study` (``study.drf``).

    Settings from ``study.scenario``: ``zeta_l`` and ``n_m`` (the damping floors), ``lq_r``
    (``R = 0.22 I``), ``lqdrf_n_f`` and ``lqdrf_n_f_checks``, ``lqdrf_q_lower`` and
    ``lqdrf_q_upper`` (the search range of ``q``), ``mfdrf_starts``, ``lqdrf_sumt``.
    """

    @property
    def modes(self) -> tuple:
        """Constrained modes (0-based): the first ``n_m``."""
        return tuple(range(self.scenario.n_m))

    @property
    def variants(self) -> tuple:
        """Extra designs: the exact (KKT) LQDRF optimum, the n_f checks of Sec. III."""
        checks = self.scenario.lqdrf_n_f_checks
        return (("LQDRF (exact optimum)",) + tuple(f"LQDRF (n_f = {k})" for k in checks)
                + tuple(f"LQDRF (exact optimum, n_f = {k})" for k in checks))

    def gain(self, design: str, source: str = "model") -> np.ndarray:
        """Gain matrix D (lb-s/in., actuators x sensors at grid points 5, 7, 9) of a DRF design.

        ``source="model"`` gives this project's optimum (:meth:`design`); ``source="paper"``
        the published gain of Table 1.
        """
        if design not in DRF_DESIGNS:
            raise KeyError(f"DRF designs are {DRF_DESIGNS}; got {design!r}.")
        check_choice(source, "source", ("model", "paper"))
        if source == "paper":
            return paper.table1(design)
        return self.design(design).D

    def _lqdrf(self, n_f: int, method: str, sumt: SUMTOptions | None = None, local_samples: int = 200):
        sc = self.scenario
        m = self.study.models(0.0)
        p = m.full
        opts = DRFOptions(method=method, sumt=sumt if sumt is not None else sc.lqdrf_sumt,
                          local_samples=local_samples)
        return lqdrf(p, m.modes.Phi, sc.zeta_l, np.eye(p.n_states), sc.lq_r * np.eye(p.B.shape[1]), self.modes,
                     x0=int(n_f), q_bounds=(sc.lqdrf_q_lower, sc.lqdrf_q_upper), M=m.structure.M, options=opts)

    @memo
    def design(self, design: str) -> DRFDesign:
        """The project's DRF design on the lab structure, with its optimizer evidence.

        ``'MFDRF'``: :func:`ssclib.control.drf.mfdrf` (Eqs. 27-28) with ``mfdrf_starts`` starts.
        ``'LQDRF'``: :func:`ssclib.control.drf.lqdrf` (Eqs. 33-35) by the interior-penalty
        method of the paper's optimizer (``lqdrf_sumt``), ``n_f = 6``, ``Q = I``, ``R = 0.22 I``
        (cs), ``q`` in the scenario's range. Both: pairs at grid points 5, 7, 9, ``zeta >=
        0.03`` in modes 1-6, ``D > 0``, the paper's model (no damping in modes 7-19).
        """
        if design not in DRF_DESIGNS:
            raise KeyError(f"DRF designs are {DRF_DESIGNS}; got {design!r}.")
        if design == "MFDRF":
            m = self.study.models(0.0)
            return mfdrf(m.full, m.modes.Phi, self.scenario.zeta_l, self.modes, M=m.structure.M,
                         options=DRFOptions(n_starts=self.scenario.mfdrf_starts))
        return self._lqdrf(self.scenario.lqdrf_n_f, "interior-penalty")

    @memo
    def variant(self, name: str) -> DRFDesign:
        """An extra DRF design of :attr:`variants`.

        ``'LQDRF (exact optimum)'``: the same problem solved to its KKT point by SLSQP
        (multistart); ``'LQDRF (n_f = k)'``: the interior-penalty design with ``k`` initial
        conditions; ``'LQDRF (exact optimum, n_f = k)'``: its exact optimum. ``'MFDRF'`` and
        ``'LQDRF'`` give :meth:`design`.
        """
        if name in DRF_DESIGNS:
            return self.design(name)
        if name not in self.variants:
            raise KeyError(f"DRF variants are {self.variants}; got {name!r}.")
        n_f = self.scenario.lqdrf_n_f
        if "n_f = " in name:
            n_f = int(name.split("n_f = ")[1].rstrip(")"))
        method = "SLSQP" if "exact optimum" in name else "interior-penalty"
        return self._lqdrf(n_f, method)

    def gains(self, published: bool = True) -> dict[str, np.ndarray]:
        """Gains (lb-s/in.) of the DRF rows of the tables: the designs, the exact LQDRF optimum
        and, with ``published``, the Table 1 gains as ``'<design> (published D)'``."""
        published = check_bool(published, "published")
        out = {d: self.design(d).D for d in DRF_DESIGNS}
        out["LQDRF (exact optimum)"] = self.variant("LQDRF (exact optimum)").D
        if published:
            for d in DRF_DESIGNS:
                out[f"{d} (published D)"] = paper.table1(d)
        return out

    def tracking(self, D: ArrayLike, higher_modes: float = 0.0) -> ModeTracking:
        """Roots of the 19 modes under ``u = -D y`` (Eq. 31), tracked, in cs (``D`` in lb-s/in.).

        Examples
        --------
        >>> import numpy as np
        >>> from ssclib.study import Study
        >>> tr = Study().drf.tracking(0.1 * np.eye(3))
        >>> tr.zeta.shape, bool(np.all(tr.roots.real < 0))
        ((19,), True)
        """
        m = self.study.models(higher_modes)
        return m.track(closed_loop_matrix(m.full, D))

    def index(self, D: ArrayLike, higher_modes: float | None = None, weight: str = "identity",
              r: ControlWeight = None, q: float = 1.0) -> np.ndarray:
        """Index of modes 1-6 initial conditions under ``u = -D y`` (Eqs. 29-32, 35), cs units.

        ``Q_cl = q Q + F_D^T R F_D`` with ``Q`` = ``study.lq.state_weight(weight)`` and
        ``R = r I`` (None is the paper's 0.22, ``'rule'`` the 3 % rule); ``higher_modes``
        defaults to the scenario's Table 3 damping.
        """
        q = check_nonnegative(q, "the state-weight scale q")
        if higher_modes is None:
            higher_modes = self.scenario.higher_mode_damping_table3
        m = self.study.models(higher_modes)
        p = m.full
        lq = self.study.lq
        R = lq.r_value(r, weight) * np.eye(p.B.shape[1])
        ix = rate_feedback_index_and_gradient(p, D, q * lq.state_weight(weight, m), R, m.x0, 1.0)
        return np.asarray(ix.J, float).ravel()

    def _rows(self, table_no, key, labels, values, suffix=""):
        """Tidy rows of the DRF ``labels`` of a table (``suffix`` " RP" for Table 4): the paper's
        rows for its designs; extra rows with ``paper`` = the paper's value of the base design
        for a ``(published D)`` gain (same gain, the paper's model), blank for the others."""
        pub = paper.table(table_no)
        base = [d for d in labels if d in DRF_DESIGNS]
        df = paper_rows(pub, key, [d + suffix for d in base], {d + suffix: values[d] for d in base})
        extra = []
        for d in labels:
            if d in DRF_DESIGNS:
                continue
            ref = None
            if d.endswith(" (published D)"):
                ref = pub[pub[key] == d.replace(" (published D)", "") + suffix].set_index("mode")["paper"]
            for i, v in enumerate(values[d]):
                extra.append((i + 1, d + suffix, float(ref[i + 1]) if ref is not None else np.nan, float(v)))
        return pd.concat([df, extra_rows(extra, key)], ignore_index=True)

    # -- the interior-penalty paths
    @memo
    def barrier_path(self, step: float = 0.25, decades: tuple[float, float] = (-1.5, -6.0),
                     penalty: str = "log") -> DRFDesign:
        """The LQDRF interior-penalty path on a fine grid of ``r`` (for chapter 3).

        ``r = 10^k`` for ``k`` from ``decades[0]`` down to ``decades[1]`` in steps of ``step``;
        no stopping rule (:class:`ssclib.optim.sumt.SUMTOptions` ``r_values``); ``penalty``
        ``'log'`` (the design's) or ``'extended'`` (NEWSUMT-A's). Returns the design at the last
        ``r`` with its ``path``.

        Raises
        ------
        TypeError, ValueError
            ``step`` not a positive number, ``decades`` not a pair ``(first, last)`` of numbers
            with ``first > last``, an unknown ``penalty``.
        """
        step = check_positive(step, "step (decades of r)")
        decades = _check_decades(decades)
        check_choice(penalty, "penalty", tuple(LQDRF_PENALTY_PATHS))
        ks = np.arange(decades[0], decades[1] - 1e-9, -abs(step))
        opts = SUMTOptions(r_values=tuple(float(10.0**k) for k in ks), penalty=penalty)
        return self._lqdrf(self.scenario.lqdrf_n_f, "interior-penalty", sumt=opts, local_samples=0)

    @memo
    def extended_design(self) -> DRFDesign:
        """The LQDRF design by NEWSUMT-A's quadratic extended interior penalty with the otherwise
        unchanged standard settings (``lqdrf_sumt`` with ``penalty='extended'``)."""
        return self._lqdrf(self.scenario.lqdrf_n_f, "interior-penalty",
                           sumt=replace(self.scenario.lqdrf_sumt, penalty="extended"))

    @staticmethod
    def gain_distance(D: ArrayLike) -> float:
        """Largest entry difference (lb-s/in.) of ``D`` from the published LQDRF gain of Table 1.

        Examples
        --------
        >>> from ssclib.model import paper
        >>> DRFDesigns.gain_distance(paper.table1("LQDRF"))
        0.0
        """
        ref = paper.table1("LQDRF")
        D = check_finite(D, "rate gain D")
        if D.shape != ref.shape:
            raise ValueError(f"rate gain D must be {ref.shape[0]} x {ref.shape[1]} (lb-s/in.), got shape {D.shape}.")
        return float(np.abs(D - ref).max())

    @memo
    def path_closest_to_table1(self, penalty: str = "log", step: float = 0.02) -> BarrierCycle:
        """The point of the LQDRF interior-penalty path nearest the Table 1 gain.

        The path of :meth:`barrier_path` on its grid (``LQDRF_PENALTY_PATHS``), then followed
        again from the start with steps of ``step`` decades of ``r`` between the two grid
        neighbours of its nearest cycle; the distance is :meth:`gain_distance`.
        """
        check_choice(penalty, "penalty", tuple(LQDRF_PENALTY_PATHS))
        step = check_positive(step, "step (decades of r)")
        dec = LQDRF_PENALTY_PATHS[penalty]
        path = self.barrier_path(decades=dec, penalty=penalty).path
        k = min(range(len(path)), key=lambda i: self.gain_distance(path[i].D))
        lo, hi = np.log10(path[min(k + 1, len(path) - 1)].r), np.log10(path[max(k - 1, 0)].r)
        fine = np.arange(hi, lo - 1e-9, -abs(step))
        r_values = [c.r for c in path[: max(k - 1, 0)]] + [float(10.0**v) for v in fine]
        opts = SUMTOptions(r_values=tuple(r_values), penalty=penalty)
        walk = self._lqdrf(self.scenario.lqdrf_n_f, "interior-penalty", sumt=opts, local_samples=0).path
        return min(walk, key=lambda c: self.gain_distance(c.D))

    def penalty_comparison(self) -> pd.DataFrame:
        """The two penalty functions on the LQDRF problem: where each path comes closest to the
        published gain, and where the standard stopping rule ends it.

        One row per penalty (``log``: the design's log barrier; ``extended``: NEWSUMT-A's
        quadratic extended interior penalty) and point (``closest to Table 1``:
        :meth:`path_closest_to_table1`; ``standard stop``: :meth:`design` ``('LQDRF')`` or
        :meth:`extended_design`). Columns: ``r``, ``cycles`` (standard stop only), ``beta above
        optimum %`` (against ``'LQDRF (exact optimum)'``), ``max |D - D_Table1|`` (lb-s/in.) and
        ``max |zeta - zeta_Table2|`` over modes 1-6.
        """
        zp = paper.table(2, wide=True)["LQDRF"].to_numpy()
        best = self.variant("LQDRF (exact optimum)").objective
        rows = []
        for pen in LQDRF_PENALTY_PATHS:
            c = self.path_closest_to_table1(pen)
            std = self.design("LQDRF") if pen == "log" else self.extended_design()
            for point, r, n, beta, D, zeta in (
                    ("closest to Table 1", c.r, np.nan, c.beta, c.D, c.zeta),
                    ("standard stop", std.info["r"], len(std.path), std.objective, std.D, std.zeta)):
                rows.append((pen, point, float(r), n, 100.0 * (beta / best - 1.0), self.gain_distance(D),
                             float(np.abs(np.asarray(zeta) - zp).max())))
        return pd.DataFrame(rows, columns=["penalty", "point", "r", "cycles", "beta above optimum %",
                                           "max |D - D_Table1|", "max |zeta - zeta_Table2|"])

    @memo
    def _standard_schedule_path(self, n_cycles: int = 6) -> tuple:
        sc = self.scenario
        n_con = len(self.modes) + 1 + sc.lqdrf_n_f
        rv = tuple(sc.lqdrf_sumt.schedule(n_con)[:n_cycles])
        design = self._lqdrf(sc.lqdrf_n_f, "interior-penalty", sumt=SUMTOptions(r_values=rv), local_samples=0)
        return tuple(design.path)

    def stopping_sensitivity(self, tols: ArrayLike = (1e-1, 3e-2, 1e-2, 1e-3, 1e-4)) -> pd.DataFrame:
        """Where the SUMT stopping rule ends the LQDRF path of ``lqdrf_sumt``, per tolerance.

        For each relative tolerance: the cycle at which ``|beta_k - beta_{k-1}| <= tol beta_k``
        first holds, its ``r``, ``beta``, damping of modes 1-6 and the largest distance of its
        gains from Table 1 (lb-s/in.).
        """
        tols = as_vector(tols, "tols", allow_empty=False)
        if not np.all(tols > 0):
            raise ValueError(f"tols must be positive relative tolerances, got {tols.tolist()}.")
        n_r = self.scenario.n_modelled
        path = self._standard_schedule_path()
        rows = []
        for tol in tols:
            k = next((k for k in range(1, len(path))
                      if abs(path[k].beta - path[k - 1].beta) <= tol * abs(path[k].beta)), None)
            if k is None:
                rows.append((tol, np.nan, np.nan, np.nan) + (np.nan,) * n_r)
                continue
            c = path[k]
            rows.append((tol, k + 1, c.r, c.beta, self.gain_distance(c.D)) + tuple(c.zeta))
        cols = ["tol", "cycle", "r", "beta", "max |D - D_Table1|"] + [f"zeta {i + 1}" for i in range(n_r)]
        return pd.DataFrame(rows, columns=cols)

    def nf_sensitivity(self) -> pd.DataFrame:
        """The paper's check of n_f (Sec. III): LQDRF with n_f = 3, 6, 9 initial conditions.

        One row per ``n_f`` and method (``interior penalty``: the design's method; ``exact
        optimum``: SLSQP): ``beta`` (index with q at its bound), the damping of modes 1-6 and
        the Table 3 indices (q = 1, higher modes 0.001) of modes 1-6.
        """
        sc = self.scenario
        n_r = sc.n_modelled
        rows = []
        for n_f in sorted((sc.lqdrf_n_f,) + sc.lqdrf_n_f_checks):
            for method, label in (("interior penalty", "LQDRF"), ("exact optimum", "LQDRF (exact optimum)")):
                name = label if n_f == sc.lqdrf_n_f else (
                    f"LQDRF (n_f = {n_f})" if method == "interior penalty" else f"LQDRF (exact optimum, n_f = {n_f})")
                d = self.variant(name)
                J = self.index(d.D)
                rows.append((n_f, method, d.objective, *self.tracking(d.D).zeta[:n_r], *J))
        cols = (["n_f", "method", "beta"] + [f"zeta {i + 1}" for i in range(n_r)]
                + [f"J {i + 1}" for i in range(n_r)])
        return pd.DataFrame(rows, columns=cols)

    def start_summary(self) -> pd.DataFrame:
        """Objective (gamma, lb-s/in.) each MFDRF start reached, whether it ended feasible and
        whether it is the optimum; ``message`` says why a start failed."""
        d = self.design("MFDRF")
        rows = [(s_["start"], s_["objective"], bool(s_["success"]), "" if s_["success"] else s_["message"])
                for s_ in d.starts]
        df = pd.DataFrame(rows, columns=["start", "gamma", "feasible", "message"])
        df["best"] = np.isclose(df["gamma"], df["gamma"].min(), rtol=1e-5, atol=0)
        return df

    # -- the tables
    def table1(self) -> pd.DataFrame:
        """Table 1: gains D (lb-s/in.), ``design``, ``actuator``, ``sensor`` (grid points 5, 7, 9).

        ``MFDRF`` and ``LQDRF`` are this project's designs; the extra design
        ``LQDRF (exact optimum)`` (paper blank) is the KKT optimum of the same problem.
        ``difference`` = model - paper.
        """
        pub = paper.table(1)
        grid = [int(lab[1:]) for lab in PAIRS]
        rows = []
        for design, D in (("MFDRF", self.design("MFDRF").D), ("LQDRF", self.design("LQDRF").D),
                          ("LQDRF (exact optimum)", self.variant("LQDRF (exact optimum)").D)):
            for i, a in enumerate(grid):
                for j, s_ in enumerate(grid):
                    hit = pub[(pub.design == design) & (pub.actuator == a) & (pub.sensor == s_)]
                    rows.append((design, a, s_, float(hit.paper.iloc[0]) if len(hit) else np.nan, float(D[i, j])))
        df = pd.DataFrame(rows, columns=["design", "actuator", "sensor", "paper", "model"])
        df[["actuator", "sensor"]] = df[["actuator", "sensor"]].astype(int)
        df["difference"] = df["model"] - df["paper"]
        return df

    def table2(self) -> pd.DataFrame:
        """Table 2, DRF columns: damping of modes 1-6 (paper's zero higher-mode damping).

        Extra designs: ``LQDRF (exact optimum)`` (paper blank) and the Table 1 gains
        ``MFDRF (published D)``, ``LQDRF (published D)``, whose ``paper`` is the paper's value for
        that same gain (so model - paper is the difference of the models alone).
        """
        n_r = self.scenario.n_modelled
        gains = self.gains()
        vals = {d: self.tracking(D).zeta[:n_r] for d, D in gains.items()}
        return with_error(self._rows(2, "design", tuple(gains), vals))

    def table3(self) -> pd.DataFrame:
        """Table 3, DRF columns: indices with Q = I, R = 0.22 I, q = 1 (cs), higher modes 0.001.

        Extra designs as in :meth:`table2`.
        """
        gains = self.gains()
        vals = {d: self.index(D) for d, D in gains.items()}
        df = self._rows(3, "design", tuple(gains), vals)
        df["note"] = ""
        return with_error(df)

    def table4(self) -> pd.DataFrame:
        """Table 4, DRF columns: real parts (1/s) of the roots of the 19 modes, ``MFDRF RP`` and
        ``LQDRF RP`` (paper's zero higher-mode damping); extra columns ``<design> RP`` for the
        exact LQDRF optimum and the published gains (``paper`` = the paper's column of that
        gain). ``difference`` = model - paper."""
        gains = self.gains()
        vals = {d: (self.tracking(D).roots / TIME_UNIT_CS).real for d, D in gains.items()}
        df = self._rows(4, "column", tuple(gains), vals, suffix=" RP")
        df["difference"] = df["model"] - df["paper"]
        return with_error(df)

    def table5(self) -> pd.DataFrame:
        """Table 5, DRF column: the LQDRF design evaluated with the energy Q of Eq. (36).

        ``R = r I`` with the reading of ``scenario.table5_r`` (by default the ``r`` of the 3 %
        rule for that Q, as :meth:`ssclib.study.lq_table5.LQTable5.table5`), ``q = 1``, higher
        modes ``scenario.table5_higher_modes``. Extra designs: the exact LQDRF optimum, the
        published LQDRF gain (paper: the paper's LQDRF column) and ``LQDRF (R = ...)`` (the other
        reading, paper blank).
        """
        z = self.scenario.table5_higher_modes
        (r_main, _), (r_other, other_label) = self.study.lq._table5_r()
        labels = ("LQDRF", "LQDRF (exact optimum)", "LQDRF (published D)")
        gains = self.gains()
        vals = {d: self.index(gains[d], z, "energy", r_main) for d in labels}
        df = self._rows(5, "design", labels, vals)
        J = self.index(gains["LQDRF"], z, "energy", r_other)
        extra = extra_rows(per_mode(f"LQDRF (R = {other_label})", J), "design")
        df = pd.concat([df, extra], ignore_index=True)
        df["note"] = ""
        return with_error(df)

    def parameters(self) -> pd.DataFrame:
        """``MFDRF gamma`` (largest row sum of ``abs(D)``, lb-s/in.; paper from Table 1) and
        ``LQDRF q``, with extra rows: the LQDRF objective beta of the designs and of the
        published gain."""
        sc = self.scenario
        mf, lq = self.design("MFDRF"), self.design("LQDRF")
        ex = self.variant("LQDRF (exact optimum)")
        m = self.study.models(0.0)
        Jpub = np.asarray(rate_feedback_index_and_gradient(
            m.full, paper.table1("LQDRF"), np.eye(m.full.n_states), sc.lq_r * np.eye(m.full.B.shape[1]),
            m.x0, lq.q).J, float)
        bounds = (sc.lqdrf_q_lower, sc.lqdrf_q_upper)
        rows = [
            ("MFDRF gamma", paper.mfdrf_gamma(), mf.gamma, "lb-s/in", "max_i sum_j |d_ij| of the model's optimum"),
            ("LQDRF q", float(paper.value("LQDRF q")), lq.q, "1",
             f"on the lower bound of the search {bounds} (every index grows with q)"),
            ("LQDRF beta", np.nan, lq.objective, "1 (index, cs)", "largest J_i, interior-penalty design"),
            ("LQDRF (exact optimum) beta", np.nan, ex.objective, "1 (index, cs)", "largest J_i at the KKT optimum"),
            ("LQDRF (published D) beta", np.nan, float(Jpub.max()), "1 (index, cs)",
             "largest J_i of the Table 1 gain on this model, q = lower bound"),
            ("MFDRF (published D) gamma", paper.mfdrf_gamma(), paper.mfdrf_gamma(), "lb-s/in", "Table 1 gain"),
        ]
        return pd.DataFrame(rows, columns=["name", "paper", "model", "unit", "note"])
