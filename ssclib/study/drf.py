"""The direct rate feedback designs of chapter 3 on the laboratory structure (Eqs. 25-35).

Plain functions of a :class:`~ssclib.study.scenario.Scenario`: the MFDRF and LQDRF designs
(:func:`ssclib.laws.drf.mfdrf`, :func:`ssclib.laws.drf.lqdrf`) with the paper's settings
(:func:`design`) and their variants (:func:`variant`: the exact LQDRF optimum and other numbers
of initial conditions, each an :class:`~ssclib.study.designs.LQDRFVariant`); the evidence that
the designs solve their problems (the local optima of the MFDRF starts, the active constraints
with their Lagrange multipliers, the checks of optimality, the exact gradients against finite
differences); the LQDRF interior-penalty paths (the design's log barrier and NEWSUMT-A's extended
penalty), the sensitivity of the design to its stopping rule and to ``n_f``; and the DRF columns
of Tables 1-5 and of the parameters table. Gains in lb-s/in., indices in the design time unit.

Settings from the scenario: ``zeta_l`` and ``n_m`` (the damping floors), ``lq_r``
(``R = 0.22 I``), ``lqdrf_n_f`` and ``lqdrf_n_f_checks``, ``lqdrf_q_lower`` and
``lqdrf_q_upper`` (the search range of ``q``), ``mfdrf_starts``, ``lqdrf_sumt``.

Examples
--------
>>> from ssclib.study import Scenario, drf
>>> drf.design(Scenario(), "MFDRF").D.shape
(3, 3)
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import replace

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike

from ..core._checks import (as_square, as_vector, check_bool, check_choice, check_count, check_finite,
                            check_nonnegative, check_positive)
from ..core.statespace import TIME_UNIT_CS
from ..core.tracking import ModeTracking
from ..laws.drf import BarrierCycle, lqdrf, mfdrf
from ..laws.drfdesign import DRFDesign, DRFOptions
from ..laws.performance import rate_feedback_index, rate_feedback_index_and_gradient
from ..laws.ratefb import closed_loop_matrix
from ..laws.sensitivity import damping_and_gradient
from ..model import paper
from ..model.lab import PAIRS, grid_points
from ..optim.sumt import SUMTOptions
from . import lab, lq, published
from ._rows import extra_rows, paper_rows, per_mode, with_error
from .cache import cached
from .designs import DRF_DESIGNS, Design, LQDRFVariant, design_named
from .lq import ControlWeight
from .scenario import Scenario
from .text import below, mode_numbers_text

__all__ = ["LQDRF_PENALTY_PATHS", "COMPARISON_COLUMNS", "SETTINGS", "DesignName",
           "modes", "variants", "gain", "design", "variant", "gains", "tracking", "index", "entries",
           "free_entries", "comparison", "root_errors", "stability_table", "settings", "paper_and_model",
           "table1", "table2", "table3", "table4", "table5", "parameters",
           "start_summary", "constraint_text", "active_constraints", "active_text", "evidence", "start_optima",
           "gradient_check", "path_r_values", "barrier_path", "path_schedule_agreement", "extended_design",
           "gain_distance", "path_closest_to_table1", "penalty_comparison", "stopping_sensitivity",
           "nf_sensitivity"]

#: A DRF design or variant as the functions take it: a :class:`~ssclib.study.designs.Design` of
#: :data:`~ssclib.study.designs.DRF_DESIGNS`, an :class:`~ssclib.study.designs.LQDRFVariant` of
#: :func:`variants`, or the label of either.
DesignName = str | Design | LQDRFVariant

#: The exact (KKT) LQDRF optimum with the design's ``n_f``.
_EXACT = LQDRFVariant(exact=True)

#: Penalty functions compared by :func:`penalty_comparison`, with the grid of their drawn paths
#: (:func:`barrier_path`): ``(points per reduction cycle of r, cycles)``. The design's log
#: barrier over five cycles (``r0`` to ``r0 factor^4``: enough for the standard stopping rule and
#: the tolerances of :func:`stopping_sensitivity`), NEWSUMT-A's extended penalty over the three
#: cycles in which it passes the published gain.
LQDRF_PENALTY_PATHS = {"log": (2, 5), "extended": (2, 3)}

#: Columns of :func:`comparison`: heading -> (row label of the table, 'paper' or 'model').
COMPARISON_COLUMNS = {
    "MFDRF paper": ("MFDRF", "paper"), "MFDRF model": ("MFDRF", "model"),
    "MFDRF, Table 1 D": ("MFDRF (published D)", "model"), "LQDRF paper": ("LQDRF", "paper"),
    "LQDRF model": ("LQDRF", "model"), "LQDRF exact optimum": ("LQDRF (exact optimum)", "model"),
    "LQDRF, Table 1 D": ("LQDRF (published D)", "model"),
}

#: The scenario settings of chapter 3, in the order :func:`settings` lists them.
SETTINGS = ("zeta_l", "n_m", "lq_r", "lqdrf_n_f", "lqdrf_n_f_checks", "lqdrf_q_lower", "lqdrf_q_upper",
            "mfdrf_starts", "lqdrf_sumt")

#: The rows of the published gains of Table 1 in the tables: row label -> its design's label.
_PUBLISHED = {f"{d.label} (published D)": d.label for d in DRF_DESIGNS}
#: The same gains as the stability and root tables name them.
_TABLE1_GAIN = {f"{d.label} (published D)": f"{d.label} (Table 1 gain)" for d in DRF_DESIGNS}


def modes(scenario: Scenario) -> tuple[int, ...]:
    """Constrained modes (0-based): the first ``n_m``."""
    return tuple(range(scenario.n_m))


def variants(scenario: Scenario) -> tuple[LQDRFVariant, ...]:
    """Extra designs: the exact (KKT) LQDRF optimum, the n_f checks of Sec. III (interior penalty,
    then exact optimum, for each ``n_f`` of ``lqdrf_n_f_checks``)."""
    checks = scenario.lqdrf_n_f_checks
    return (_EXACT, *(LQDRFVariant(k) for k in checks), *(LQDRFVariant(k, exact=True) for k in checks))


def gain(scenario: Scenario, design: str | Design, source: str = "model") -> np.ndarray:
    """Gain matrix D (lb-s/in., actuators x sensors at grid points 5, 7, 9) of a DRF design.

    ``source="model"`` gives this project's optimum (:func:`design`); ``source="paper"``
    the published gain of Table 1.
    """
    d = design_named(design, DRF_DESIGNS, "DRF design")
    check_choice(source, "source", ("model", "paper"))
    if source == "paper":
        return paper.table1(d.label)
    return _design(scenario, d).D


def _lqdrf(scenario: Scenario, n_f: int, method: str, sumt: SUMTOptions | None = None, local_samples: int = 200,
           start=None, n_starts: int = 10):
    sc = scenario
    m = lab.models(scenario, 0.0)
    p = m.full
    opts = DRFOptions(method=method, sumt=sumt if sumt is not None else sc.lqdrf_sumt,
                      local_samples=local_samples, start=start, n_starts=n_starts)
    return lqdrf(p, m.modes.Phi, sc.zeta_l, np.eye(p.n_states), sc.lq_r * np.eye(p.B.shape[1]), modes(scenario),
                 x0=int(n_f), q_bounds=(sc.lqdrf_q_lower, sc.lqdrf_q_upper), M=m.structure.M, options=opts)


def design(scenario: Scenario, design: str | Design) -> DRFDesign:
    """The project's DRF design on the lab structure, with its optimizer evidence (cached).

    ``'MFDRF'``: :func:`ssclib.laws.drf.mfdrf` (Eqs. 27-28) with ``mfdrf_starts`` starts.
    ``'LQDRF'``: :func:`ssclib.laws.drf.lqdrf` (Eqs. 33-35) by the interior-penalty
    method of the paper's optimizer (``lqdrf_sumt``), ``n_f = 6``, ``Q = I``, ``R = 0.22 I``
    (cs), ``q`` in the scenario's range. Both: pairs at grid points 5, 7, 9, ``zeta >=
    0.03`` in modes 1-6, ``D > 0``, the paper's model (no damping in modes 7-19). ``design`` is
    a :class:`~ssclib.study.designs.Design` of :data:`~ssclib.study.designs.DRF_DESIGNS` or its
    label.
    """
    return _design(scenario, design_named(design, DRF_DESIGNS, "DRF design"))


@cached
def _design(scenario: Scenario, design: Design) -> DRFDesign:
    if design is Design.MFDRF:
        m = lab.models(scenario, 0.0)
        return mfdrf(m.full, m.modes.Phi, scenario.zeta_l, modes(scenario), M=m.structure.M,
                     options=DRFOptions(n_starts=scenario.mfdrf_starts))
    return _lqdrf(scenario, scenario.lqdrf_n_f, "interior-penalty")


def variant(scenario: Scenario, name: DesignName) -> DRFDesign:
    """An extra DRF design of :func:`variants` (cached).

    ``LQDRFVariant(exact=True)`` (``'LQDRF (exact optimum)'``): the same problem solved to its
    KKT point by SLSQP from the deterministic multistart (ten starts); ``LQDRFVariant(k)``
    (``'LQDRF (n_f = k)'``): the interior-penalty design with ``k`` initial conditions;
    ``LQDRFVariant(k, exact=True)`` (``'LQDRF (exact optimum, n_f = k)'``): the KKT point SLSQP
    reaches from the design ``'LQDRF'`` (one start: the design's gain, polished for ``k``
    initial conditions). The ``n_f`` checks carry no neighbourhood samples (``local_samples =
    0``; their KKT residual is computed). ``'MFDRF'`` and ``'LQDRF'`` (a
    :class:`~ssclib.study.designs.Design` or its label, or ``LQDRFVariant()``) give
    :func:`design`. A label is looked up among the labels of :func:`variants`, never parsed.
    """
    known = variants(scenario)
    if isinstance(name, LQDRFVariant):
        v = name
    elif name in DRF_DESIGNS:
        return design(scenario, name)
    else:
        v = {x.label: x for x in known}.get(name) if isinstance(name, str) else None
    if v == LQDRFVariant():
        return design(scenario, Design.LQDRF)
    if v not in known:
        raise KeyError(f"DRF variants are {tuple(x.label for x in known)}; got {name!r}.")
    return _variant(scenario, v)


@cached
def _variant(scenario: Scenario, v: LQDRFVariant) -> DRFDesign:
    if v == _EXACT:
        return _lqdrf(scenario, scenario.lqdrf_n_f, "SLSQP")
    # the n_f checks are compared by their indices only: no neighbourhood samples
    if v.exact:
        return _lqdrf(scenario, v.n_f, "SLSQP", start=design(scenario, Design.LQDRF).D, n_starts=1,
                      local_samples=0)
    return _lqdrf(scenario, v.n_f, "interior-penalty", local_samples=0)


def gains(scenario: Scenario, published: bool = True) -> dict[str, np.ndarray]:
    """Gains (lb-s/in.) of the DRF rows of the tables: the designs, the exact LQDRF optimum
    and, with ``published``, the Table 1 gains as ``'<design> (published D)'``."""
    published = check_bool(published, "published")
    out = {d.label: design(scenario, d).D for d in DRF_DESIGNS}
    out[_EXACT.label] = variant(scenario, _EXACT).D
    if published:
        for label, d in _PUBLISHED.items():
            out[label] = paper.table1(d)
    return out


def tracking(scenario: Scenario, D: ArrayLike, higher_modes: float = 0.0) -> ModeTracking:
    """Roots of the 19 modes under ``u = -D y`` (Eq. 31), tracked, in cs (``D`` in lb-s/in.).

    Examples
    --------
    >>> import numpy as np
    >>> from ssclib.study import Scenario, drf
    >>> tr = drf.tracking(Scenario(), 0.1 * np.eye(3))
    >>> tr.zeta.shape, bool(np.all(tr.roots.real < 0))
    ((19,), True)
    """
    m = lab.models(scenario, higher_modes)
    return m.track(closed_loop_matrix(m.full, D))


def index(scenario: Scenario, D: ArrayLike, higher_modes: float | None = None, weight: str = "identity",
          r: ControlWeight = None, q: float = 1.0) -> np.ndarray:
    """Index of modes 1-6 initial conditions under ``u = -D y`` (Eqs. 29-32, 35), cs units.

    ``Q_cl = q Q + F_D^T R F_D`` with ``Q`` = :func:`ssclib.study.lq.state_weight` ``(weight)``
    and ``R = r I`` (None is the paper's 0.22, ``'rule'`` the 3 % rule); ``higher_modes``
    defaults to the scenario's Table 3 damping.
    """
    q = check_nonnegative(q, "the state-weight scale q")
    if higher_modes is None:
        higher_modes = scenario.higher_mode_damping_table3
    m = lab.models(scenario, higher_modes)
    p = m.full
    R = lq.r_value(scenario, r, weight) * np.eye(p.B.shape[1])
    ix = rate_feedback_index_and_gradient(p, D, q * lq.state_weight(scenario, weight, m), R, m.x0, 1.0)
    return np.asarray(ix.J, float).ravel()


def _rows(table_no, key, labels, values, suffix=""):
    """Tidy rows of the DRF ``labels`` of a table (``suffix`` " RP" for Table 4): the paper's
    rows for its designs; extra rows with ``paper`` = the paper's value of the base design
    for a ``(published D)`` gain (same gain, the paper's model), blank for the others."""
    pub = published.table(table_no)
    base = [d for d in labels if d in DRF_DESIGNS]
    df = paper_rows(pub, key, [d + suffix for d in base], {d + suffix: values[d] for d in base})
    extra = []
    for d in labels:
        if d in DRF_DESIGNS:
            continue
        ref = None
        if d in _PUBLISHED:
            ref = pub[pub[key] == _PUBLISHED[d] + suffix].set_index("mode")["paper"]
        for i, v in enumerate(values[d]):
            extra.append((i + 1, d + suffix, float(ref[i + 1]) if ref is not None else np.nan, float(v)))
    return pd.concat([df, extra_rows(extra, key)], ignore_index=True)


def entries(scenario: Scenario) -> tuple[str, ...]:
    """Names of the free entries of a symmetric gain, ``('d55', 'd57', 'd59', 'd77', 'd79',
    'd99')`` for the pairs at grid points 5, 7, 9: ``d_ij`` is the gain from the sensor at
    grid point ``j`` to the actuator at grid point ``i``, in the order of
    :func:`free_entries`."""
    grid = [int(lab_[1:]) for lab_ in PAIRS]
    return tuple(f"d{grid[i]}{grid[j]}" for i, j in zip(*np.triu_indices(len(grid))))


def free_entries(D: ArrayLike) -> np.ndarray:
    """The upper-triangle entries of a square gain ``D`` (row by row), as :func:`entries`."""
    D = as_square(D, "rate gain D")
    return D[np.triu_indices(D.shape[0])]


def comparison(scenario: Scenario, table_no: int, exact: bool = True, unit: str = "") -> pd.DataFrame:
    """Table ``table_no`` (2, 3, 4 or 5) for reading: one column per design and source.

    The columns of :data:`COMPARISON_COLUMNS` that the table has (Table 5: LQDRF only,
    and the design evaluated with the other reading of ``R``), by :func:`paper_and_model`;
    ``exact=False`` leaves out the exact LQDRF optimum; ``unit`` (e.g. ``'1/s'``) is added to
    every heading in parentheses. ``Table 1 D`` is the published gain on this model (the
    paper's value of that gain is the ``paper`` column of its design).
    """
    tables = {2: (table2, "design", ""), 3: (table3, "design", ""), 4: (table4, "column", " RP"),
              5: (table5, "design", "")}
    if table_no not in tables:
        raise ValueError(f"table_no must be one of {sorted(tables)}, got {table_no!r}.")
    make, key, suffix = tables[table_no]
    df = make(scenario)
    labels = set(df[key])
    cols = {h: (lab_ + suffix, w) for h, (lab_, w) in COMPARISON_COLUMNS.items()
            if lab_ + suffix in labels and (exact or lab_ != _EXACT.label)}
    if table_no == 5:
        _, (_, other_label) = lq.table5_r(scenario)
        cols[f"LQDRF model, R = {other_label}"] = (f"LQDRF (R = {other_label})", "model")
    if unit:
        cols = {f"{h} ({unit})": v for h, v in cols.items()}
    return paper_and_model(df, key, cols)


def root_errors(scenario: Scenario) -> pd.DataFrame:
    """How well the real parts of Table 4 agree: per DRF gain (the designs and the Table 1
    gains), the median and largest ``|error|`` (%) of modes 1-6 and the median of modes
    7-19 (no damping in modes 7-19), and whether every root is stable."""
    t4 = table4(scenario)
    n_r = scenario.n_modelled
    rows = []
    for d in (*(d.label for d in DRF_DESIGNS), *_PUBLISHED):
        x = t4[t4.column == d + " RP"].set_index("mode")
        e = x["error %"].abs()
        rows.append((_TABLE1_GAIN.get(d, d), e.iloc[:n_r].median(), e.iloc[:n_r].max(),
                     e.iloc[n_r:].median(), bool((x["model"] < 0).all())))
    return pd.DataFrame(rows, columns=["gain", "median 1-6", "largest 1-6", "median 7-19", "stable"])


def stability_table(scenario: Scenario) -> pd.DataFrame:
    """The guarantee on all modes: for each gain of :func:`gains` (``(published D)`` named
    ``(Table 1 gain)``) on the paper's model (no damping in modes 7-19), the largest real
    part of the 19 tracked roots (1/s), its mode and whether the loop is stable."""
    rows = []
    for name, D in gains(scenario).items():
        rp = tracking(scenario, D).roots.real / TIME_UNIT_CS
        rows.append((_TABLE1_GAIN.get(name, name), float(rp.max()), int(np.argmax(rp)) + 1, bool(rp.max() < 0)))
    return pd.DataFrame(rows, columns=["gain", "largest real part", "mode", "stable"])


def settings(scenario: Scenario) -> pd.DataFrame:
    """The settings the DRF designs use (:data:`SETTINGS`), from ``scenario.table()``:
    ``name``, ``value`` (as text; the interior-penalty options by the fields that differ
    from nothing: penalty, ``r0``, factor, tolerance), ``unit``, ``source`` (paper, choice)
    and ``note`` (the paper's sentence or the reason for the choice)."""
    t = scenario.table().set_index("name").loc[list(SETTINGS)].reset_index()

    def text(v):
        if isinstance(v, SUMTOptions):
            r0 = "0.1/m" if v.r0 is None else f"{v.r0:g}"
            return f"{v.penalty} penalty, r0 = {r0}, factor {v.factor:g}, tol {v.tol:g}"
        if isinstance(v, tuple):
            return ", ".join(map(str, v))
        return f"{v:g}" if isinstance(v, float) else str(v)

    t["value"] = t["value"].map(text)
    return t[["name", "value", "unit", "source", "note"]]


def paper_and_model(df: pd.DataFrame, key: str, columns: dict) -> pd.DataFrame:
    """A tidy table of paper and model values as one column per design, for reading.

    ``df`` has ``mode``, ``key`` (the design or column label), ``paper`` and ``model``
    (the tables of this module); ``columns`` maps each heading to ``(label, 'paper')``
    or ``(label, 'model')``. Returns ``mode`` and the headings in order (blank where a
    label has no row for a mode).
    """
    out = pd.DataFrame({"mode": sorted(df["mode"].unique())})
    for heading, (label, which) in columns.items():
        if which not in ("paper", "model"):
            raise ValueError(f"column {heading!r}: the value must be 'paper' or 'model', got {which!r}.")
        rows = df[df[key] == label]
        if rows.empty:
            raise KeyError(f"column {heading!r}: no rows with {key} = {label!r}; there are "
                           f"{list(dict.fromkeys(df[key]))}.")
        out[heading] = out["mode"].map(rows.set_index("mode")[which]).astype(float)
    return out


# -- the tables
def table1(scenario: Scenario) -> pd.DataFrame:
    """Table 1: gains D (lb-s/in.), ``design``, ``actuator``, ``sensor`` (grid points 5, 7, 9).

    ``MFDRF`` and ``LQDRF`` are this project's designs; the extra design
    ``LQDRF (exact optimum)`` (paper blank) is the KKT optimum of the same problem.
    ``difference`` = model - paper.
    """
    pub = published.table(1)
    grid = [int(lab_[1:]) for lab_ in PAIRS]
    rows = []
    for label, D in ((Design.MFDRF.label, design(scenario, Design.MFDRF).D),
                     (Design.LQDRF.label, design(scenario, Design.LQDRF).D),
                     (_EXACT.label, variant(scenario, _EXACT).D)):
        for i, a in enumerate(grid):
            for j, s_ in enumerate(grid):
                hit = pub[(pub.design == label) & (pub.actuator == a) & (pub.sensor == s_)]
                rows.append((label, a, s_, float(hit.paper.iloc[0]) if len(hit) else np.nan, float(D[i, j])))
    df = pd.DataFrame(rows, columns=["design", "actuator", "sensor", "paper", "model"])
    df[["actuator", "sensor"]] = df[["actuator", "sensor"]].astype(int)
    df["difference"] = df["model"] - df["paper"]
    return df


def table2(scenario: Scenario) -> pd.DataFrame:
    """Table 2, DRF columns: damping of modes 1-6 (paper's zero higher-mode damping).

    Extra designs: ``LQDRF (exact optimum)`` (paper blank) and the Table 1 gains
    ``MFDRF (published D)``, ``LQDRF (published D)``, whose ``paper`` is the paper's value for
    that same gain (so model - paper is the difference of the models alone).
    """
    n_r = scenario.n_modelled
    g = gains(scenario)
    vals = {d: tracking(scenario, D).zeta[:n_r] for d, D in g.items()}
    return with_error(_rows(2, "design", tuple(g), vals))


def table3(scenario: Scenario) -> pd.DataFrame:
    """Table 3, DRF columns: indices with Q = I, R = 0.22 I, q = 1 (cs), higher modes 0.001.

    Extra designs as in :func:`table2`.
    """
    g = gains(scenario)
    vals = {d: index(scenario, D) for d, D in g.items()}
    df = _rows(3, "design", tuple(g), vals)
    df["note"] = ""
    return with_error(df)


def table4(scenario: Scenario) -> pd.DataFrame:
    """Table 4, DRF columns: real parts (1/s) of the roots of the 19 modes, ``MFDRF RP`` and
    ``LQDRF RP`` (paper's zero higher-mode damping); extra columns ``<design> RP`` for the
    exact LQDRF optimum and the published gains (``paper`` = the paper's column of that
    gain). ``difference`` = model - paper."""
    g = gains(scenario)
    vals = {d: (tracking(scenario, D).roots / TIME_UNIT_CS).real for d, D in g.items()}
    df = _rows(4, "column", tuple(g), vals, suffix=" RP")
    df["difference"] = df["model"] - df["paper"]
    return with_error(df)


def table5(scenario: Scenario) -> pd.DataFrame:
    """Table 5, DRF column: the LQDRF design evaluated with the energy Q of Eq. (36).

    ``R = r I`` with the reading of ``scenario.table5_r`` (by default the ``r`` of the 3 %
    rule for that Q, as :func:`ssclib.study.lq.table5`), ``q = 1``, higher modes
    ``scenario.table5_higher_modes``. Extra designs: the exact LQDRF optimum, the published
    LQDRF gain (paper: the paper's LQDRF column) and ``LQDRF (R = ...)`` (the other reading,
    paper blank).
    """
    z = scenario.table5_higher_modes
    (r_main, _), (r_other, other_label) = lq.table5_r(scenario)
    published = next(k for k, d in _PUBLISHED.items() if d == Design.LQDRF.label)
    labels = (Design.LQDRF.label, _EXACT.label, published)
    g = gains(scenario)
    vals = {d: index(scenario, g[d], z, "energy", r_main) for d in labels}
    df = _rows(5, "design", labels, vals)
    J = index(scenario, g[Design.LQDRF.label], z, "energy", r_other)
    extra = extra_rows(per_mode(f"LQDRF (R = {other_label})", J), "design")
    df = pd.concat([df, extra], ignore_index=True)
    df["note"] = ""
    return with_error(df)


def parameters(scenario: Scenario) -> pd.DataFrame:
    """``MFDRF gamma`` (largest row sum of ``abs(D)``, lb-s/in.; paper from Table 1) and
    ``LQDRF q``, with extra rows: the LQDRF objective beta of the designs and of the
    published gain."""
    sc = scenario
    mf, lqd = design(scenario, Design.MFDRF), design(scenario, Design.LQDRF)
    ex = variant(scenario, _EXACT)
    m = lab.models(scenario, 0.0)
    Jpub = np.asarray(rate_feedback_index_and_gradient(
        m.full, paper.table1("LQDRF"), np.eye(m.full.n_states), sc.lq_r * np.eye(m.full.B.shape[1]),
        m.x0, lqd.q).J, float)
    bounds = (sc.lqdrf_q_lower, sc.lqdrf_q_upper)
    rows = [
        ("MFDRF gamma", paper.mfdrf_gamma(), mf.gamma, "lb-s/in", "max_i sum_j |d_ij| of the model's optimum"),
        ("LQDRF q", float(paper.value("LQDRF q")), lqd.q, "1",
         f"on the lower bound of the search {bounds} (every index grows with q)"),
        ("LQDRF beta", np.nan, lqd.objective, "1 (index, cs)", "largest J_i, interior-penalty design"),
        ("LQDRF (exact optimum) beta", np.nan, ex.objective, "1 (index, cs)", "largest J_i at the KKT optimum"),
        ("LQDRF (published D) beta", np.nan, float(Jpub.max()), "1 (index, cs)",
         "largest J_i of the Table 1 gain on this model, q = lower bound"),
        ("MFDRF (published D) gamma", paper.mfdrf_gamma(), paper.mfdrf_gamma(), "lb-s/in", "Table 1 gain"),
    ]
    return pd.DataFrame(rows, columns=["name", "paper", "model", "unit", "note"])


# -- the evidence that the designs solve their problems
def start_summary(scenario: Scenario) -> pd.DataFrame:
    """Objective (gamma, lb-s/in.) each MFDRF start reached, whether it ended feasible and
    whether it is the optimum; ``message`` says why a start failed."""
    d = design(scenario, Design.MFDRF)
    rows = [(s_["start"], s_["objective"], bool(s_["success"]), "" if s_["success"] else s_["message"])
            for s_ in d.starts]
    df = pd.DataFrame(rows, columns=["start", "gamma", "feasible", "message"])
    df["best"] = np.isclose(df["gamma"], df["gamma"].min(), rtol=1e-5, atol=0)
    return df


def constraint_text(kind: tuple) -> str:
    """A constraint of a :class:`~ssclib.laws.drfdesign.DRFDesign` in words, from its kind
    (:attr:`~ssclib.laws.drfdesign.DRFDesign.constraint_kinds`): ``('damping', 2)`` ->
    ``'damping of mode 2 at its floor'``. The designs of the study have the mode shapes as
    initial conditions (``x0 = n_f``): index ``i`` is mode ``i + 1``."""
    what, key = kind
    if what == "damping":
        return f"damping of mode {key} at its floor"
    if what == "force":
        return f"force bound of the actuator at grid point {grid_points([key])[0]}"
    if what == "index":
        return f"index of mode {key + 1} equal to β"
    if what == "definite":
        return "smallest eigenvalue of D at its floor"
    if what == "q bound":
        return f"q at its {key} bound"
    raise ValueError(f"unknown constraint kind {kind!r}")


def active_constraints(scenario: Scenario, name: DesignName) -> pd.DataFrame:
    """Active constraints of the design or variant ``name`` (:func:`variant`) with their Lagrange
    multipliers (non-negative, scaled problem; :class:`~ssclib.laws.drfdesign.DRFDesign`):
    ``constraint`` (the solver's name), ``meaning`` (:func:`constraint_text`),
    ``multiplier``."""
    d = variant(scenario, name)
    return pd.DataFrame([(c, constraint_text(d.constraint_kinds[c]), float(d.multipliers.get(c, np.nan)))
                         for c in d.active],
                        columns=["constraint", "meaning", "multiplier"])


def active_text(scenario: Scenario, name: DesignName) -> str:
    """The active constraints of ``name`` as prose: ``'the damping floors of modes 2, 4 and
    6 and the force bounds of the actuators at grid points 5 and 7'``."""
    d = variant(scenario, name)
    kinds = [d.constraint_kinds[c] for c in d.active]
    modes_ = [k for what, k in kinds if what == "damping"]
    rows = grid_points([k for what, k in kinds if what == "force"])
    J = [k + 1 for what, k in kinds if what == "index"]
    parts = []
    if modes_:
        parts.append(f"the damping floor{'s' if len(modes_) > 1 else ''} of mode{'s' if len(modes_) > 1 else ''} "
                     f"{mode_numbers_text(modes_)}")
    if rows:
        parts.append(f"the force bound{'s' if len(rows) > 1 else ''} of the actuator{'s' if len(rows) > 1 else ''} "
                     f"at grid point{'s' if len(rows) > 1 else ''} {mode_numbers_text(rows)}")
    if J:
        parts.append(f"the index bound of mode{'s' if len(J) > 1 else ''} {mode_numbers_text(J)}")
    parts += [constraint_text(k) for k in kinds if k[0] not in ("damping", "force", "index")]
    if not parts:
        return "no constraint"
    return parts[0] if len(parts) == 1 else ", ".join(parts[:-1]) + " and " + parts[-1]


def evidence(scenario: Scenario, name: DesignName) -> pd.DataFrame:
    """The evidence that the design or variant ``name`` solves its problem, as text for a
    table (``check``, ``result``), with round-off-level quantities as bounds.

    The damping of modes 1-6 against the floor, the smallest eigenvalue of ``D``, the largest
    scaled violation (``below 1e-9``), the KKT residual (``below 1e-5``; for the interior
    point, which has no active constraint, the residual of the perturbed KKT conditions and
    the last quasi-Newton decrement instead) and the sampled neighbourhood (how many
    samples were feasible, whether one was better by more than ``1e-6`` relative).
    """
    d = variant(scenario, name)
    n_r = scenario.n_modelled
    rows = [("damping of modes 1-6", ", ".join(f"{z:.4f}" for z in tracking(scenario, d.D).zeta[:n_r])
             + f" (floor {d.zeta_floor:g})"),
            ("smallest eigenvalue of D", f"{np.linalg.eigvalsh(0.5 * (d.D + d.D.T)).min():.4f} lb-s/in."),
            ("largest constraint violation", below(d.max_violation, 1e-9))]
    if d.method == "interior-penalty":
        rows += [("perturbed KKT residual", below(d.info["barrier_kkt_residual"], 1e-4)),
                 ("last quasi-Newton decrement", below(d.info["barrier_decrement"], 1e-10))]
    else:
        rows.append(("KKT residual", below(d.kkt_residual, 1e-5)))
    if d.local_samples:
        x = d.local_improvement
        better = ("none better" if not x > 1e-6 else
                  "better ones, by less than 0.01 %" if x < 1e-4 else f"better ones, by {100 * x:.2g} %")
        rows.append(("sampled neighbourhood", f"{d.local_feasible} of {d.local_samples} samples feasible, "
                     + better))
    return pd.DataFrame(rows, columns=["check", "result"])


def start_optima(scenario: Scenario, rtol: float = 1e-4) -> pd.DataFrame:
    """The local optima the MFDRF starts end at, before polishing (from :func:`start_summary`).

    The feasible starts' ``gamma`` (lb-s/in.) grouped within the relative tolerance
    ``rtol``, smallest first: ``gamma`` (the group's smallest), ``starts`` (how many) and
    ``start numbers`` (0-based, as text). Starts that failed are not in a group; their
    count and messages are in :func:`start_summary`.
    """
    s = start_summary(scenario)
    s = s[s["feasible"]].sort_values("gamma")
    groups = []
    for g, k in zip(s["gamma"], s["start"]):
        if groups and np.isclose(g, groups[-1][0], rtol=rtol, atol=0):
            groups[-1][1].append(int(k))
        else:
            groups.append([float(g), [int(k)]])
    return pd.DataFrame([(g, len(ks), ", ".join(map(str, sorted(ks)))) for g, ks in groups],
                        columns=["gamma", "starts", "start numbers"])


def gradient_check(scenario: Scenario, name: DesignName = _EXACT, rel_step: float = 1e-6,
                   repeat: int = 5) -> pd.DataFrame:
    """Exact against central finite-difference gradients at the gain of the design ``name``
    (default the exact LQDRF optimum, ``LQDRFVariant(exact=True)``).

    For the LQDRF indices ``J_i`` of the ``n_f`` initial conditions (Eqs. 29-35, ``q`` of the
    design; :func:`ssclib.laws.performance.rate_feedback_index_and_gradient`, one extra
    Lyapunov solve per initial condition) and the damping ratios of the constrained modes
    (:func:`ssclib.laws.sensitivity.damping_and_gradient`, left eigenvectors): the
    gradient with respect to the six free entries of the symmetric ``D``, exactly and by
    central differences with the step ``rel_step`` times the largest gain (two evaluations
    per entry). Columns ``quantity``, ``exact (ms)`` and ``finite differences (ms)`` (the
    fastest of ``repeat`` runs on this machine), ``evaluations`` (of the finite-difference
    gradient) and ``difference`` (largest ``|exact - fd|`` over the largest ``|exact|``).
    Not cached: it measures time.
    """
    d = variant(scenario, name)
    m = lab.models(scenario, 0.0)
    p = m.full
    sc = scenario
    constrained = modes(scenario)
    Q, R = np.eye(p.n_states), sc.lq_r * np.eye(p.B.shape[1])
    x0 = m.x0[:, : sc.lqdrf_n_f]
    q = d.q if d.q is not None else 1.0
    iu = np.triu_indices(d.D.shape[0])
    h = float(rel_step) * float(np.abs(d.D).max())

    def sym(k):
        E = np.zeros_like(d.D)
        E[iu[0][k], iu[1][k]] = E[iu[1][k], iu[0][k]] = 1.0
        return E

    def index_(D):
        return np.asarray(rate_feedback_index(p, D, Q, R, x0, q), float).ravel()

    def damping(D):
        return damping_and_gradient(p, D, m.modes.Phi, constrained, M=m.structure.M)[0]

    def exact_index():
        g = rate_feedback_index_and_gradient(p, d.D, Q, R, x0, q).dJ_dD
        return np.array([[np.sum(gi * sym(k)) for k in range(iu[0].size)] for gi in g])

    def exact_damping():
        g = damping_and_gradient(p, d.D, m.modes.Phi, constrained, M=m.structure.M)[1]
        return np.array([[np.sum(gi * sym(k)) for k in range(iu[0].size)] for gi in g])

    def fd(f):
        return np.column_stack([(f(d.D + h * sym(k)) - f(d.D - h * sym(k))) / (2 * h) for k in range(iu[0].size)])

    def fastest(fn):
        best, out = np.inf, None
        for _ in range(max(int(repeat), 1)):
            t0 = time.perf_counter()
            out = fn()
            best = min(best, time.perf_counter() - t0)
        return 1e3 * best, out

    rows = []
    for quantity, f, exact in ((f"indices J_i ({sc.lqdrf_n_f} initial conditions)", index_, exact_index),
                               (f"damping ratios ({len(constrained)} modes)", damping, exact_damping)):
        t_ex, g_ex = fastest(exact)
        t_fd, g_fd = fastest(lambda f=f: fd(f))
        rows.append((quantity, t_ex, t_fd, 2 * iu[0].size, float(np.abs(g_ex - g_fd).max() / np.abs(g_ex).max())))
    return pd.DataFrame(rows, columns=["quantity", "exact (ms)", "finite differences (ms)", "evaluations",
                                       "difference"])


# -- the interior-penalty paths and the sensitivities of the LQDRF design
def path_r_values(scenario: Scenario, per_cycle: int = 2, cycles: int = 5) -> tuple[float, ...]:
    """The multipliers ``r`` of a drawn LQDRF path: the standard schedule refined.

    ``r_k = r_0 factor^(k / per_cycle)`` for ``k = 0 .. per_cycle (cycles - 1)``, with
    ``r_0`` (``0.1 / m`` for ``m`` constraints) and ``factor`` of the scenario's
    ``lqdrf_sumt`` (:class:`ssclib.optim.sumt.SUMTOptions`): every ``per_cycle``-th point is a
    point of the standard schedule, so the stopping rule can be read off the path
    (:func:`stopping_sensitivity`).
    """
    per_cycle = check_count(per_cycle, "per_cycle", 1)
    cycles = check_count(cycles, "cycles", 1)
    sc = scenario
    n_con = len(modes(scenario)) + 1 + sc.lqdrf_n_f  # damping floors, D > 0, the n_f indices
    r0 = replace(sc.lqdrf_sumt, penalty="log", r_values=None).schedule(n_con)[0]
    k = np.arange(per_cycle * (cycles - 1) + 1)
    return tuple(float(r0 * sc.lqdrf_sumt.factor ** (kk / per_cycle)) for kk in k)


def barrier_path(scenario: Scenario, penalty: str = "log", per_cycle: int | None = None,
                 cycles: int | None = None) -> DRFDesign:
    """The LQDRF interior-penalty path on a grid of ``r`` finer than the method's (chapter 3).

    The multipliers of :func:`path_r_values` (``per_cycle`` points per reduction cycle over
    ``cycles`` cycles; default ``LQDRF_PENALTY_PATHS[penalty]``), each cycle started from the
    previous minimiser, no stopping rule (:class:`ssclib.optim.sumt.SUMTOptions`
    ``r_values``), the same strictly feasible start as the design; ``penalty`` ``'log'`` (the
    design's) or ``'extended'`` (NEWSUMT-A's). Returns the design at the last ``r`` with its
    ``path`` (one :class:`~ssclib.laws.drf.BarrierCycle` per ``r``), without neighbourhood
    samples (cached).
    """
    check_choice(penalty, "penalty", tuple(LQDRF_PENALTY_PATHS))
    n, k = LQDRF_PENALTY_PATHS[penalty]
    per_cycle = n if per_cycle is None else check_count(per_cycle, "per_cycle", 1)
    cycles = k if cycles is None else check_count(cycles, "cycles", 1)
    return _barrier_path(scenario, per_cycle, cycles, penalty)


@cached
def _barrier_path(scenario: Scenario, per_cycle: int, cycles: int, penalty: str) -> DRFDesign:
    opts = SUMTOptions(r_values=path_r_values(scenario, per_cycle, cycles), penalty=penalty)
    return _lqdrf(scenario, scenario.lqdrf_n_f, "interior-penalty", sumt=opts, local_samples=0)


def path_schedule_agreement(scenario: Scenario) -> dict:
    """How well the drawn log-barrier path stands for the design's own cycles.

    The design ``'LQDRF'`` visits the standard schedule ``r_0 factor^j``, each cycle started
    from the previous minimiser; :func:`barrier_path` reaches the same ``r`` through the
    points in between. A barrier minimiser depends on ``r`` alone, so the two agree to the
    inner tolerance. Returns the largest differences over the design's cycles:
    ``{'gain': lb-s/in., 'beta': relative, 'zeta': absolute}``.
    """
    n = LQDRF_PENALTY_PATHS["log"][0]
    path = barrier_path(scenario, "log").path
    own = design(scenario, Design.LQDRF).path
    pairs = [(c, path[n * j]) for j, c in enumerate(own) if n * j < len(path)]
    return {"gain": max(float(np.abs(a.D - b.D).max()) for a, b in pairs),
            "beta": max(abs(a.beta - b.beta) / abs(a.beta) for a, b in pairs),
            "zeta": max(float(np.abs(a.zeta - b.zeta).max()) for a, b in pairs)}


@cached
def extended_design(scenario: Scenario) -> DRFDesign:
    """The LQDRF design by NEWSUMT-A's quadratic extended interior penalty with the otherwise
    unchanged standard settings (``lqdrf_sumt`` with ``penalty='extended'``; cached)."""
    return _lqdrf(scenario, scenario.lqdrf_n_f, "interior-penalty",
                  sumt=replace(scenario.lqdrf_sumt, penalty="extended"))


def gain_distance(D: ArrayLike) -> float:
    """Largest entry difference (lb-s/in.) of ``D`` from the published LQDRF gain of Table 1.

    Examples
    --------
    >>> from ssclib.model import paper
    >>> from ssclib.study import drf
    >>> drf.gain_distance(paper.table1("LQDRF"))
    0.0
    """
    ref = paper.table1("LQDRF")
    D = check_finite(D, "rate gain D")
    if D.shape != ref.shape:
        raise ValueError(f"rate gain D must be {ref.shape[0]} x {ref.shape[1]} (lb-s/in.), got shape {D.shape}.")
    return float(np.abs(D - ref).max())


def path_closest_to_table1(scenario: Scenario, penalty: str = "log", step: float | None = None) -> BarrierCycle:
    """The point of the LQDRF interior-penalty path nearest the Table 1 gain.

    ``step=None``: the cycle of :func:`barrier_path` nearest it (the distance is
    :func:`gain_distance`), an upper bound on how close the path comes. A number: the path
    followed again from the start, with steps of ``step`` decades of ``r`` between the two
    grid neighbours of that cycle, and the nearest of those cycles (slower; cached).
    """
    check_choice(penalty, "penalty", tuple(LQDRF_PENALTY_PATHS))
    if step is not None:
        return _closest_refined(scenario, penalty, check_positive(step, "step (decades of r)"))
    path = barrier_path(scenario, penalty=penalty).path
    return path[min(range(len(path)), key=lambda i: gain_distance(path[i].D))]


@cached
def _closest_refined(scenario: Scenario, penalty: str, step: float) -> BarrierCycle:
    path = barrier_path(scenario, penalty=penalty).path
    k = min(range(len(path)), key=lambda i: gain_distance(path[i].D))
    lo, hi = np.log10(path[min(k + 1, len(path) - 1)].r), np.log10(path[max(k - 1, 0)].r)
    fine = np.arange(hi, lo - 1e-9, -abs(step))
    r_values = [c.r for c in path[: max(k - 1, 0)]] + [float(10.0**v) for v in fine]
    opts = SUMTOptions(r_values=tuple(r_values), penalty=penalty)
    walk = _lqdrf(scenario, scenario.lqdrf_n_f, "interior-penalty", sumt=opts, local_samples=0).path
    return min(walk, key=lambda c: gain_distance(c.D))


def penalty_comparison(scenario: Scenario) -> pd.DataFrame:
    """The two penalty functions on the LQDRF problem: where each path comes closest to the
    published gain, and where the standard stopping rule ends it.

    One row per penalty (``log``: the design's log barrier; ``extended``: NEWSUMT-A's quadratic
    extended interior penalty) and point (``closest to Table 1``:
    :func:`path_closest_to_table1`; ``standard stop``: :func:`design` ``('LQDRF')`` or
    :func:`extended_design`). Columns: ``r``, ``cycles`` (standard stop only), ``beta above
    optimum %`` (against ``'LQDRF (exact optimum)'``), ``max |D - D_Table1|`` (lb-s/in.) and
    ``max |zeta - zeta_Table2|`` over modes 1-6.
    """
    zp = published.table(2, wide=True)["LQDRF"].to_numpy()
    best = variant(scenario, _EXACT).objective
    rows = []
    for pen in LQDRF_PENALTY_PATHS:
        c = path_closest_to_table1(scenario, pen)
        std = design(scenario, Design.LQDRF) if pen == "log" else extended_design(scenario)
        for point, r, n, beta, D, zeta in (
                ("closest to Table 1", c.r, np.nan, c.beta, c.D, c.zeta),
                ("standard stop", std.info["r"], len(std.path), std.objective, std.D, std.zeta)):
            rows.append((pen, point, float(r), n, 100.0 * (beta / best - 1.0), gain_distance(D),
                         float(np.abs(np.asarray(zeta) - zp).max())))
    return pd.DataFrame(rows, columns=["penalty", "point", "r", "cycles", "beta above optimum %",
                                       "max |D - D_Table1|", "max |zeta - zeta_Table2|"])


def stopping_sensitivity(scenario: Scenario, tols: ArrayLike = (1e-1, 3e-2, 1e-2, 1e-3, 1e-4)) -> pd.DataFrame:
    """Where the SUMT stopping rule ends the LQDRF path of ``lqdrf_sumt``, per tolerance.

    Read off the log-barrier :func:`barrier_path` at the points of the standard schedule
    ``r_0 factor^j`` (see :func:`path_schedule_agreement`): for each relative tolerance, the
    cycle ``j + 1`` at which ``|beta_j - beta_{j-1}| <= tol beta_j`` first holds, its ``r``,
    ``beta``, the largest distance of its gains from Table 1 (lb-s/in.) and the damping of
    modes 1-6; blank where the rule does not stop within the path's cycles.
    """
    tols = as_vector(tols, "tols", allow_empty=False)
    if not np.all(tols > 0):
        raise ValueError(f"tols must be positive relative tolerances, got {tols.tolist()}.")
    n_r = scenario.n_modelled
    path = barrier_path(scenario, "log").path[:: LQDRF_PENALTY_PATHS["log"][0]]
    rows = []
    for tol in tols:
        k = next((k for k in range(1, len(path))
                  if abs(path[k].beta - path[k - 1].beta) <= tol * abs(path[k].beta)), None)
        if k is None:
            rows.append((tol, np.nan, np.nan, np.nan, np.nan) + (np.nan,) * n_r)
            continue
        c = path[k]
        rows.append((tol, k + 1, c.r, c.beta, gain_distance(c.D)) + tuple(c.zeta))
    cols = ["tol", "cycle", "r", "beta", "max |D - D_Table1|"] + [f"zeta {i + 1}" for i in range(n_r)]
    return pd.DataFrame(rows, columns=cols)


def nf_sensitivity(scenario: Scenario, methods: Sequence[str] = ("interior penalty", "exact optimum"),
                   n_f_values: Sequence[int] | None = None) -> pd.DataFrame:
    """The paper's check of n_f (Sec. III): LQDRF with n_f = 3, 6, 9 initial conditions.

    One row per ``n_f`` and method of ``methods``: ``'interior penalty'`` (the design's method)
    and ``'exact optimum'`` (SLSQP: the multistart optimum for the design's ``n_f``, for the
    checks the design's gain polished for ``n_f`` initial conditions; see :func:`variant`), for
    each ``n_f`` of ``n_f_values`` (default the design's ``lqdrf_n_f`` and the checks
    ``lqdrf_n_f_checks``). Columns ``n_f``, ``method``, ``beta`` (index with q at its bound),
    the damping of modes 1-6 and the Table 3 indices (q = 1, higher modes 0.001) of modes 1-6.
    """
    known = ("interior penalty", "exact optimum")
    if isinstance(methods, str) or not methods or any(mt not in known for mt in methods):
        raise ValueError(f"methods must be a non-empty sequence of {known}, got {methods!r}.")
    sc = scenario
    n_r = sc.n_modelled
    allowed = (sc.lqdrf_n_f,) + tuple(sc.lqdrf_n_f_checks)
    n_fs = allowed if n_f_values is None else tuple(n_f_values)
    if any(k not in allowed for k in n_fs):
        raise ValueError(f"n_f_values must be among the scenario's {sorted(allowed)}, got {n_f_values!r}.")
    rows = []
    for n_f in sorted(set(n_fs)):
        for method in methods:
            v = LQDRFVariant(None if n_f == sc.lqdrf_n_f else n_f, exact=method == "exact optimum")
            d = variant(scenario, v)
            J = index(scenario, d.D)
            rows.append((n_f, method, d.objective, *tracking(scenario, d.D).zeta[:n_r], *J))
    cols = (["n_f", "method", "beta"] + [f"zeta {i + 1}" for i in range(n_r)]
            + [f"J {i + 1}" for i in range(n_r)])
    return pd.DataFrame(rows, columns=cols)
