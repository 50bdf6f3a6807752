"""The LQ designs of chapter 2 on the laboratory structure (Eqs. 9-24, 36), as functions of a
:class:`~ssclib.study.scenario.Scenario`.

The paper's LQR, alpha-shift Kalman filter and LQG loops (full-order and reduced-model, three and
five sensors) with ``Q = I``, ``R = 0.22 I`` or the energy weight of Eq. (36); their roots per
mode, their performance indices and the threshold of higher-mode damping that stabilizes them;
the LQ columns of Tables 2-5 and of the parameters table (``lq.loop(scenario, Design.LQG)``,
``lq.table2(scenario)``); designs and indices are in the design time unit (cs), roots in 1/s.

Every function's settings come from the scenario: ``lq_r`` (``R = r I``, the paper's 0.22),
``lq_target_zeta`` (the 3 % rule), ``kalman_ratio`` and ``kalman_alpha`` (the alpha shift,
:func:`kalman_alpha`), ``kalman_w``, ``kalman_v``, ``higher_mode_damping_table3``,
``table5_higher_modes`` and ``table5_r``. The results are cached (:func:`ssclib.study.cache.cached`).

Besides the designs and Tables 2-4:

* Table 5 (:func:`table5`, :func:`table5_readings`, :func:`table5_margin_sweep`): the designs
  with the energy weight of Eq. (36), the readings the paper's text allows (it states neither
  the reduced model's state weight nor the control weight with Eq. 36, ``scenario.table5_r``),
  and the loss near the reduced LQG's stability boundary;
* chapter 2's readings (:func:`kalman_noise_sweep`, :func:`table4_agreement`,
  :func:`spillover_summary`, :func:`spillover_classification`, :func:`modelled_mode_shift`):
  the paper's statements on the Kalman filter and on spillover (Sec. III, Table 4; Eqs. 11, 13,
  20-24) checked on the model, and :func:`paper_beside_model`, the tidy tables of the chapters
  as columns side by side.

Examples
--------
>>> from ssclib.study import Design, Scenario, lq
>>> lq.loop(Scenario(), Design.LQG).unstable_modes
(9, 10, 12, 14, 17, 18, 19)
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike
from scipy.optimize import brentq

from ..laws.lq import (
    KalmanResult,
    LQRResult,
    WeightSelection,
    kalman_alpha_for_ratio,
    kalman_alpha_shift,
    lqg_full_matrices,
    lqg_full_x0,
    lqr,
    reduced_lqg_matrices,
    reduced_lqg_x0,
    select_control_weight,
)
from ..laws.performance import (
    UnstableLoopError,
    quadratic_index,
    strain_energy_weight,
)
from ..core._checks import as_vector, check_bool, check_choice, check_in_range, check_positive, readonly
from ..core.closedloop import feedback
from ..core.reduction import reduced_stiffness, retained_stiffness
from ..core.statespace import TIME_UNIT_CS
from ..core.tracking import ModeTracking
from ..model import paper
from . import lab, published
from ._rows import extra_rows, paper_rows, per_mode, with_error
from .cache import cached
from .designs import LQ_DESIGNS, Design, check_design, labels
from .lab import LabModels
from .scenario import Scenario
from .text import mode_numbers_text

__all__ = [
    "LQ_WEIGHTS", "LQ_SETTINGS", "TABLE5_REDUCED_WEIGHTS", "ControlWeight", "LQLoop", "paper_beside_model",
    "state_weight", "control_weight_rule", "r_value", "regulator", "kalman_alpha", "kalman", "loop_matrices",
    "loop", "index", "open_loop", "regulator_tracking", "filter_tracking", "filter_regulator_ratio",
    "stabilizing_higher_mode_damping", "table2", "table3_lqg_damping", "table3", "table4", "parameters",
    "settings", "higher_mode_damping_sweep", "table5_r", "table5", "table5_readings", "table5_margin_sweep",
    "kalman_noise_sweep", "table4_agreement", "spillover_summary", "spillover_classification",
    "modelled_mode_shift",
]

#: State weights of the LQ designs: ``Q = I`` (Tables 2-4) or the strain energy of Eq. (36) (Table 5).
LQ_WEIGHTS = ("identity", "energy")
#: The scenario settings the LQ designs of chapter 2 depend on (:func:`settings`).
LQ_SETTINGS = ("n_modelled", "lq_r", "lq_target_zeta", "kalman_ratio", "kalman_alpha", "kalman_w",
               "kalman_v", "higher_mode_damping_table3", "table5_higher_modes", "table5_r")
#: Reduced-model state weights ``Q_R`` of the Table 5 readings (:func:`table5_readings`):
#: Eq. (36) with the modal ``k_R`` of :func:`ssclib.core.reduction.reduced_stiffness`, with the
#: partition or the Guyan condensation of ``k`` (:func:`ssclib.core.reduction.retained_stiffness`),
#: or ``Q_R = I``.
TABLE5_REDUCED_WEIGHTS = ("modal", "partition", "Guyan", "identity")

#: The control weight ``r`` of ``R = r I`` as the functions take it: a positive number, ``'rule'``
#: (the paper's 3 % rule, :func:`control_weight_rule`) or None (the scenario's ``lq_r``).
ControlWeight = float | str | None

def _check_weight(weight):
    check_choice(weight, "weight", LQ_WEIGHTS)


def _check_models(m):
    if not isinstance(m, LabModels):
        raise TypeError(f"models must be an ssclib.study.LabModels (from ssclib.study.lab.models), got {type(m).__name__}.")
    return m


@dataclass(frozen=True)
class LQLoop:
    """A closed LQ loop on the full 19-DOF structure, in cs units.

    Attributes
    ----------
    design : Design
        One of :data:`ssclib.study.designs.LQ_DESIGNS`.
    A_cl, Q_cl : ndarray
        ``A - B F`` with ``Q + F^T R F`` (LQR, Eq. 10), ``A_bar, Q_bar`` (Eqs. 15, 19) or
        ``A_E, Q_E`` (Eqs. 21, 24).
    x0 : ndarray
        Initial states of the six mode-shape initial conditions in the loop's coordinates
        (``x0``, ``[x0; x0]`` or ``[x0; 0]``).
    tracking : ModeTracking
        Closed-loop root of each of the 19 structural modes.
    higher_modes : float
        Damping ratio of modes 7-19 of the plant.
    """

    design: Design
    A_cl: np.ndarray
    Q_cl: np.ndarray
    x0: np.ndarray
    tracking: ModeTracking
    higher_modes: float

    def __post_init__(self):
        for name in ("A_cl", "Q_cl", "x0"):
            object.__setattr__(self, name, readonly(getattr(self, name)))

    @property
    def roots(self) -> np.ndarray:
        """Root of each structural mode, 1/s."""
        return self.tracking.roots / TIME_UNIT_CS

    @property
    def zeta(self) -> np.ndarray:
        """Damping ratio of each structural mode."""
        return self.tracking.zeta

    @property
    def unstable_modes(self) -> tuple:
        """Mode numbers (1-based) whose closed-loop root has a real part >= 0."""
        return tuple(int(i) + 1 for i in np.flatnonzero(self.tracking.roots.real >= 0))

    @property
    def max_real_part(self) -> float:
        """Largest real part of all eigenvalues of the loop (plant and controller), 1/s."""
        return float(self.tracking.eigenvalues.real.max() / TIME_UNIT_CS)

    def index(self) -> np.ndarray:
        """Quadratic index of the six mode-shape initial conditions (Eqs. 10, 17, 22).

        Raises :class:`ssclib.laws.performance.UnstableLoopError` when the loop is not stable.
        """
        return quadratic_index(self.A_cl, self.Q_cl, self.x0)


# -- weights
def state_weight(scenario: Scenario, weight: str, models: LabModels, reduced: bool = False) -> np.ndarray:
    """State weight ``Q``: ``I`` or ``[[0, 0], [0, k]]`` of Eq. (36) (full ``k`` or ``k_R``).

    Examples
    --------
    >>> from ssclib.study import Scenario, lab, lq
    >>> sc = Scenario()
    >>> m = lab.models(sc)
    >>> lq.state_weight(sc, "identity", m).shape, lq.state_weight(sc, "energy", m, reduced=True).shape
    ((38, 38), (12, 12))
    """
    _check_weight(weight)
    _check_models(models)
    reduced = check_bool(reduced, "reduced")
    n = len(models.reduced.dof_labels) if reduced else models.structure.n
    if weight == "identity":
        return np.eye(2 * n)
    k = reduced_stiffness(models.reduced) if reduced else models.structure.K
    return strain_energy_weight(k)


@cached
def control_weight_rule(scenario: Scenario, weight: str = "identity") -> WeightSelection:
    """``r`` of ``R = r I`` by the paper's rule: the full-order LQR just gives 3 % damping.

    The largest ``r`` at which the least damped of modes 1-6 of ``A - B F`` (full plant,
    paper's zero higher-mode damping, modes tracked by
    :func:`ssclib.core.tracking.track_modes`) has ``zeta = lq_target_zeta``
    (:func:`ssclib.laws.lq.select_control_weight`). ``weight`` selects ``Q = I`` or the
    energy weight of Eq. (36).
    """
    _check_weight(weight)
    m = lab.models(scenario, 0.0)
    Q = state_weight(scenario, weight, m)
    n_r = scenario.n_modelled

    def zeta(r):
        res = lqr(m.full, Q, r * np.eye(m.full.B.shape[1]))
        return m.track(feedback(m.full, res.F, state=True).A).zeta[:n_r]

    return select_control_weight(zeta, scenario.lq_target_zeta, r_bounds=(1e-3, 1e3))


def r_value(scenario: Scenario, r: ControlWeight, weight: str) -> float:
    """The control weight ``r``: None is the scenario's ``lq_r``, ``'rule'`` the 3 % rule.

    Examples
    --------
    >>> from ssclib.study import Scenario, lq
    >>> lq.r_value(Scenario(), None, "identity"), lq.r_value(Scenario(), 0.5, "energy")
    (0.22, 0.5)
    """
    _check_weight(weight)
    if r is None:
        return scenario.lq_r
    if isinstance(r, str):
        if r == "rule":
            return control_weight_rule(scenario, weight).r
        raise ValueError(f"the control weight r must be positive, 'rule' or None, got {r!r}.")
    if isinstance(r, (bool, np.bool_)) or np.ndim(r) != 0:
        raise ValueError(f"the control weight r must be positive, 'rule' or None, got {r!r}.")
    r = float(r)
    if not (np.isfinite(r) and r > 0):
        raise ValueError(f"the control weight r must be positive, 'rule' or None, got {r!r}.")
    return r


# -- regulator and filter
@cached
def regulator(scenario: Scenario, model: str = "full", weight: str = "identity", r: ControlWeight = None,
              higher_modes: float = 0.0) -> LQRResult:
    """Regulator of Eqs. (9)-(13) designed on the full plant or on the reduced model (cs units).

    Parameters
    ----------
    scenario : Scenario
    model : {'full', 'reduced'}
        ``'reduced'`` is the design of Eqs. (20)-(21), on the reduced plant ``A_R, B_R``:
        its damping is that of modes 1-6 only, so it does not depend on ``higher_modes``.
    weight : {'identity', 'energy'}
    r : None, float or 'rule'
        ``R = r I`` (see :func:`r_value`).
    higher_modes : float
        Damping ratio of modes 7-19 of the full plant.
    """
    _check_weight(weight)
    check_choice(model, "model", ("full", "reduced"))
    rv = r_value(scenario, r, weight)
    if model == "full":
        m = lab.models(scenario, higher_modes)
        p, Q = m.full, state_weight(scenario, weight, m)
    elif model == "reduced":
        m = lab.models(scenario, 0.0)
        p, Q = m.reduced_plant, state_weight(scenario, weight, m, reduced=True)
    else:
        raise ValueError(f"model must be 'full' or 'reduced', got {model!r}.")
    return lqr(p, Q, rv * np.eye(p.B.shape[1]))


def _filter(scenario: Scenario, p, alpha: float | None = None) -> KalmanResult:
    N, ns = p.A.shape[0], p.C.shape[0]
    alpha = kalman_alpha(scenario) if alpha is None else alpha
    return kalman_alpha_shift(p, scenario.kalman_w * np.eye(N), scenario.kalman_v * np.eye(ns), alpha)


@cached
def kalman_alpha(scenario: Scenario) -> float:
    """The alpha shift of every Kalman filter (1/cs): the scenario's ``kalman_alpha``, or, when
    it is None (the default), the paper's rule.

    The rule (Sec. III): the real parts of the filter poles about ``kalman_ratio`` (three)
    times those of the regulator poles, read on the full-order design of Table 4: the
    slowest real part of the full-order filter ``A - K C`` is ``kalman_ratio`` times the
    fastest of the full-order regulator ``A - B F`` (``Q = I``, ``R = 0.22 I``, zero damping
    in modes 7-19). Solved for alpha by ``scipy.optimize.brentq``; the filter's real parts
    move with alpha (with little noise they sit near ``-2 alpha``), the regulator's do not.
    The same alpha serves the reduced-model filters (the paper: "the same alpha shift").
    """
    sc = scenario
    if sc.kalman_alpha is not None:
        return float(sc.kalman_alpha)
    m = lab.models(sc, 0.0)
    fastest = float(regulator_tracking(sc, 0.0).roots.real.min())
    p = m.full
    lo, hi = 1e-3, 1.0
    try:
        return kalman_alpha_for_ratio(p, sc.kalman_w * np.eye(p.A.shape[0]), sc.kalman_v * np.eye(p.C.shape[0]),
                                      fastest, sc.kalman_ratio, bracket=(lo, hi),
                                      slowest=lambda A_f: float(m.track(A_f).roots.real.max()))
    except ValueError as exc:
        if "no alpha shift" not in str(exc):
            raise
        raise ValueError(f"no alpha shift in [{lo}, {hi}] per cs gives a filter {sc.kalman_ratio:g} times "
                         "faster than the regulator; give scenario.kalman_alpha explicitly.") from None


@cached
def kalman(scenario: Scenario, model: str = "full", higher_modes: float = 0.0) -> KalmanResult:
    """Alpha-shift Kalman filter (Eq. 11) with the alpha of :func:`kalman_alpha` and the
    scenario's ``W``, ``V`` (cs units).

    ``model``: ``'full'`` (unreduced model, 3 sensors), ``'reduced'`` (3 sensors at 5, 7, 9)
    or ``'reduced5'`` (5 sensors: 5, 7, 9, 1, 3), the same alpha and noise for all.
    """
    check_choice(model, "model", ("full", "reduced", "reduced5"))
    if model == "full":
        p = lab.models(scenario, higher_modes).full
    elif model == "reduced":
        p = lab.models(scenario, 0.0).reduced_plant
    elif model == "reduced5":
        p = lab.models(scenario, 0.0).reduced_plant5
    else:
        raise ValueError(f"model must be 'full', 'reduced' or 'reduced5', got {model!r}.")
    return _filter(scenario, p)


# -- loops
def loop_matrices(scenario: Scenario, design: Design | str, m: LabModels, weight: str = "identity",
                  r: ControlWeight = None, cached: bool = True) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``A_cl, Q_cl, x0`` of an LQ loop on the plant of ``m``.

    ``cached``: ``m`` is ``lab.models(scenario, m.higher_modes)``, so the full-order regulator
    and filter are those of :func:`regulator` and :func:`kalman`; a search over uncached models
    (:func:`stabilizing_higher_mode_damping`) passes False and they are designed anew. The
    reduced-model controller never depends on ``m``.
    """
    design = check_design(design, LQ_DESIGNS)
    _check_models(m)
    cached = check_bool(cached, "cached")
    rv = r_value(scenario, r, weight)
    Q = state_weight(scenario, weight, m)
    if design in (Design.LQR, Design.LQG_FULL):
        p = m.full
        R = rv * np.eye(p.B.shape[1])
        if cached:
            reg = regulator(scenario, "full", weight, r, m.higher_modes)
        else:
            reg = lqr(p, Q, rv * np.eye(p.B.shape[1]))
        if design == Design.LQR:
            Qc = Q + reg.F.T @ R @ reg.F
            return feedback(p, reg.F, state=True).A, 0.5 * (Qc + Qc.T), m.x0
        kf = kalman(scenario, "full", m.higher_modes) if cached else _filter(scenario, p)
        A_bar, Q_bar = lqg_full_matrices(p, reg.F, kf.K, Q, R)
        return A_bar, Q_bar, lqg_full_x0(m.x0)
    if design in (Design.LQG, Design.LQG_5_SENSOR):
        five = design == Design.LQG_5_SENSOR
        p = m.full5 if five else m.full
        pr = m.reduced_plant5 if five else m.reduced_plant
        reg = regulator(scenario, "reduced", weight, r)
        kf = kalman(scenario, "reduced5" if five else "reduced")
        R = rv * np.eye(p.B.shape[1])
        A_E, Q_E = reduced_lqg_matrices(p, pr, reg.F, kf.K, Q, R)
        return A_E, Q_E, reduced_lqg_x0(m.x0, pr.n_states)
    raise ValueError(f"design must be one of {labels(LQ_DESIGNS)}, got {design!r}.")


@cached
def loop(scenario: Scenario, design: Design | str, higher_modes: float = 0.0, weight: str = "identity",
         r: ControlWeight = None) -> LQLoop:
    """The closed loop of an LQ design on the full structure (cached).

    Parameters
    ----------
    scenario : Scenario
    design : Design or {'LQR', 'LQG full', 'LQG', 'LQG 5-sensor'}
        Full-state LQR (Eq. 10); LQG designed on the full model (Eqs. 14-19, the "LQG full
        model" of Table 5); reduced-model LQG with 3 or 5 sensors on the full plant
        (Eqs. 20-24). The 5-sensor variant has the same ``F_R``, alpha and noise.
    higher_modes : float
        Damping ratio of modes 7-19 of the plant (0: the paper's analysis; 0.001: Table 3).
        The reduced-model controller does not change with it (its model has modes 1-6 only).
    weight : {'identity', 'energy'}
        ``Q = I`` or the energy weight of Eq. (36).
    r : None, float or 'rule'
        Control weight (see :func:`r_value`).

    Examples
    --------
    >>> from ssclib.study import Design, Scenario, lq
    >>> loop = lq.loop(Scenario(), Design.LQR)
    >>> loop.design.label, loop.A_cl.shape, loop.unstable_modes
    ('LQR', (38, 38), ())
    """
    design = check_design(design, LQ_DESIGNS)
    _check_weight(weight)
    m = lab.models(scenario, higher_modes)
    A_cl, Q_cl, x0 = loop_matrices(scenario, design, m, weight, r)
    return LQLoop(design, A_cl, Q_cl, x0, m.track(A_cl), float(higher_modes))


def index(scenario: Scenario, design: Design | str, higher_modes: float = 0.0, weight: str = "identity",
          r: ControlWeight = None) -> np.ndarray:
    """Quadratic index of modes 1-6 initial conditions; raises ``UnstableLoopError`` for an
    unstable loop (never NaN)."""
    return loop(scenario, design, higher_modes, weight, r).index()


def open_loop(scenario: Scenario, higher_modes: float = 0.0) -> ModeTracking:
    """Open-loop roots of the 19 modes (tracked, cs units)."""
    m = lab.models(scenario, higher_modes)
    return m.track(m.full.A)


def regulator_tracking(scenario: Scenario, higher_modes: float = 0.0, weight: str = "identity",
                       r: ControlWeight = None) -> ModeTracking:
    """Roots of ``A - B F`` of the full-order design, per mode (cs units)."""
    return loop(scenario, Design.LQR, higher_modes, weight, r).tracking


def filter_tracking(scenario: Scenario, higher_modes: float = 0.0) -> ModeTracking:
    """Roots of ``A - K C`` of the full-order Kalman filter, per mode (cs units)."""
    m = lab.models(scenario, higher_modes)
    return m.track(m.full.A - kalman(scenario, "full", higher_modes).K @ m.full.C)


def filter_regulator_ratio(scenario: Scenario, higher_modes: float = 0.0) -> float:
    """Slowest full-filter real part over the fastest regulator real part (paper: about 3)."""
    f = filter_tracking(scenario, higher_modes).roots.real
    g = regulator_tracking(scenario, higher_modes).roots.real
    return float(f.max() / g.min())


@cached
def stabilizing_higher_mode_damping(scenario: Scenario, design: Design | str = Design.LQG, weight: str = "identity",
                                    r: ControlWeight = None, upper: float = 0.05, xtol: float = 1e-7) -> float:
    """Smallest uniform damping ratio of modes 7-19 that makes the loop asymptotically stable.

    Only the plant changes: the controller is the one designed on the reduced model (modes
    1-6, their measured damping), which no higher-mode damping affects; the regulator of an
    'LQR' or 'LQG full' design would be redesigned. Bisection (``scipy.optimize.brentq``) on
    the largest real part of all loop eigenvalues between 0 and ``upper``; returns 0 if the
    loop is already stable without damping.

    Raises
    ------
    ValueError
        If the loop is still unstable at ``upper`` (a damping ratio in (0, 1)), or a bad
        ``design``, ``weight``, ``r``, ``xtol``.
    """
    design = check_design(design, LQ_DESIGNS)
    _check_weight(weight)
    upper = check_in_range(upper, "upper (damping ratio)", 0.0, 1.0, low_open=True, high_open=True)
    xtol = check_positive(xtol, "xtol")

    def worst(z):
        A_cl = loop_matrices(scenario, design, lab.build_models(scenario, z), weight, r, cached=False)[0]
        return float(np.linalg.eigvals(A_cl).real.max())

    if worst(0.0) < 0:
        return 0.0
    if worst(upper) >= 0:
        raise ValueError(f"{design}: still unstable with higher-mode damping {upper:g}; raise upper.")
    return float(brentq(worst, 0.0, upper, xtol=xtol))


# -- the tables
def table2(scenario: Scenario) -> pd.DataFrame:
    """Table 2, LQ columns: damping ratios of modes 1-6 (paper's zero higher-mode damping).

    ``LQR``, ``LQG``, ``LQG 5-sensor`` with ``Q = I``, ``R = 0.22 I``; an extra design
    ``LQR (rule r)`` uses the ``r`` of :func:`control_weight_rule` (paper blank).
    """
    designs = (Design.LQR, Design.LQG, Design.LQG_5_SENSOR)
    n_r = scenario.n_modelled
    vals = {d.label: loop(scenario, d).zeta for d in designs}
    df = paper_rows(published.table(2), "design", tuple(vals), vals)
    z = loop(scenario, Design.LQR, r="rule").zeta
    extra = extra_rows(per_mode("LQR (rule r)", z[:n_r]), "design")
    return with_error(pd.concat([df, extra], ignore_index=True))


def table3_lqg_damping(scenario: Scenario) -> float:
    """Higher-mode damping of the extra Table 3 LQG rows: the smallest multiple of the paper's
    0.001 for which the three-sensor reduced LQG loop of this model is stable."""
    step = scenario.higher_mode_damping_table3
    zmin = stabilizing_higher_mode_damping(scenario, Design.LQG)
    return float(np.ceil(zmin / step) * step)


def table3(scenario: Scenario) -> pd.DataFrame:
    """Table 3, LQ columns: indices (Q = I, R = 0.22 I, cs) with higher-mode damping 0.001.

    A loop that is unstable with that damping has ``model`` blank and says so in ``note``.
    Extra designs (paper blank): ``LQG (higher modes Z)`` with the damping of
    :func:`table3_lqg_damping`, and ``LQR (rule r)``.
    """
    z3 = scenario.higher_mode_damping_table3
    n_r = scenario.n_modelled
    designs = (Design.LQR, Design.LQG, Design.LQG_5_SENSOR)
    vals, notes = {}, {}
    for d in designs:
        lp = loop(scenario, d, z3)
        try:
            vals[d.label] = lp.index()
            notes[d.label] = ""
        except UnstableLoopError:
            vals[d.label] = np.full(n_r, np.nan)
            modes = ", ".join(str(k) for k in lp.unstable_modes)
            notes[d.label] = f"unstable with higher-mode damping {z3:g} (mode {modes})"
    df = paper_rows(published.table(3), "design", tuple(vals), vals)
    df["note"] = [notes[d] for d in df["design"]]
    zl = table3_lqg_damping(scenario)
    J = loop(scenario, Design.LQG, zl).index()
    Jr = loop(scenario, Design.LQR, z3, r="rule").index()
    extra = extra_rows(per_mode(f"LQG (higher modes {zl:g})", J[:n_r]) + per_mode("LQR (rule r)", Jr[:n_r]),
                       "design")
    extra["note"] = ""
    return with_error(pd.concat([df, extra], ignore_index=True))


def table4(scenario: Scenario) -> pd.DataFrame:
    """Table 4, LQ columns: roots in 1/s of the 19 modes (paper's zero higher-mode damping).

    Open loop (RP, IP), full-order regulator ``A - B F`` (RP), full-order filter ``A - K C``
    (RP, IP), reduced-model LQG on the full plant with 3 and 5 sensors (RP of ``A_E``).
    """
    s = 1.0 / TIME_UNIT_CS
    ol = open_loop(scenario).roots * s
    flt = filter_tracking(scenario).roots * s
    vals = {
        "open loop RP": ol.real,
        "open loop IP": ol.imag,
        "LQG full regulator RP": regulator_tracking(scenario).roots.real * s,
        "LQG full filter RP": flt.real,
        "LQG full filter IP": flt.imag,
        "LQG RP": loop(scenario, Design.LQG).roots.real,
        "LQG 5-sensor RP": loop(scenario, Design.LQG_5_SENSOR).roots.real,
    }
    df = paper_rows(published.table(4), "column", tuple(vals), vals)
    df["difference"] = df["model"] - df["paper"]
    return with_error(df)


def parameters(scenario: Scenario) -> pd.DataFrame:
    """Parameters of the LQ designs: ``LQR R`` (model: the r of the 3 % rule) and
    ``Kalman alpha shift`` (model: the scenario's alpha in 1/s), with extra rows."""
    sc = scenario
    ratio_paper = float(paper.value("Kalman filter to regulator real-part ratio"))
    alpha = kalman_alpha(sc)
    rows = [
        ("LQR R", sc.lq_r, control_weight_rule(sc, "identity").r,
         "1 (R = r I with Q = I, time unit 0.01 s)",
         f"model: r of the 3 % rule; the tables use the paper's {sc.lq_r:g}"),
        ("Kalman alpha shift", np.nan, alpha / TIME_UNIT_CS, "1/s",
         f"{alpha:.6g} per cs"
         + (" by the paper's rule" if sc.kalman_alpha is None else " (set in the scenario)")
         + f"; W = {sc.kalman_w:g} I, V = {sc.kalman_v:g} I"),
        ("LQR R energy Q", np.nan, control_weight_rule(sc, "energy").r,
         "1 (R = r I with Q of Eq. 36)", "3 % rule with the energy weight (Table 5)"),
        ("Kalman filter to regulator real-part ratio", ratio_paper, filter_regulator_ratio(sc), "1",
         "slowest full-filter real part / fastest regulator real part"),
        ("LQG stabilizing higher-mode damping", np.nan, stabilizing_higher_mode_damping(sc, Design.LQG), "1",
         "smallest damping ratio of modes 7-19 that stabilizes the 3-sensor LQG"),
        ("LQG 5-sensor stabilizing higher-mode damping", np.nan,
         stabilizing_higher_mode_damping(sc, Design.LQG_5_SENSOR), "1", "same for the 5-sensor LQG"),
    ]
    return pd.DataFrame(rows, columns=["name", "paper", "model", "unit", "note"])


# -- chapter 2's summaries (tables for reading)
def settings(scenario: Scenario) -> pd.DataFrame:
    """The scenario settings of the LQ designs (:data:`LQ_SETTINGS`) with their tags.

    Columns ``setting`` (the field's name), ``value`` (as text, with its unit unless the
    setting is a pure number), ``tag`` (``paper``, ``choice`` or ``fitted``) and ``note``
    (the paper's sentence or the reason for the choice), from
    :meth:`ssclib.study.scenario.Scenario.table`.
    """
    t = scenario.table().set_index("name").loc[list(LQ_SETTINGS)].reset_index()
    value = [str(v) if (not u or u.startswith("1") or v is None) else f"{v} {u}"
             for v, u in zip(t["value"], t["unit"])]
    return pd.DataFrame({"setting": t["name"], "value": value, "tag": t["source"], "note": t["note"]})


def higher_mode_damping_sweep(scenario: Scenario, dampings: ArrayLike | None = None,
                              designs: Sequence[Design | str] = (Design.LQG, Design.LQG_5_SENSOR)) -> pd.DataFrame:
    """Largest real part of a reduced LQG loop against the damping ratio of modes 7-19.

    The controller stays the one designed on the reduced model (see
    :func:`stabilizing_higher_mode_damping`); only the plant's damping of modes 7-19 changes.
    ``dampings`` default: 0 to 0.003 in steps of 0.0005. Columns ``damping``, ``design`` (the
    label), ``largest RP (1/s)`` (all eigenvalues of ``A_E``, Eq. 21) and ``least stable mode``
    (the structural mode with the largest real part). Every loop is cached.

    Raises
    ------
    ValueError
        For a negative or non-finite damping, or a design not in
        :data:`ssclib.study.designs.LQ_DESIGNS`.
    """
    z = np.linspace(0.0, 0.003, 7) if dampings is None else np.atleast_1d(np.asarray(dampings, float))
    if z.size == 0 or not np.all(np.isfinite(z)) or np.any(z < 0):
        raise ValueError(f"dampings must be finite and >= 0, got {dampings!r}.")
    bad = [d for d in designs if d not in LQ_DESIGNS]
    if bad:
        raise ValueError(f"designs must be among {labels(LQ_DESIGNS)}, got {bad}.")
    rows = []
    for d in designs:
        d = Design(d)
        for zi in z:
            lp = loop(scenario, d, float(zi))
            rows.append((float(zi), d.label, lp.max_real_part, int(np.argmax(lp.roots.real)) + 1))
    return pd.DataFrame(rows, columns=["damping", "design", "largest RP (1/s)", "least stable mode"])


# -- Table 5: the energy weight of Eq. (36), its readings, its stability boundary
def table5_r(scenario: Scenario) -> tuple[tuple[ControlWeight, str], tuple[ControlWeight, str]]:
    """``(r of the model column, label)`` and the other reading, by ``scenario.table5_r``:
    ``('rule', '3 % rule')`` and ``(None, '0.22 I')`` (the scenario's ``lq_r``), in that order
    by default."""
    rule, plain = ("rule", "3 % rule"), (None, f"{scenario.lq_r:g} I")
    return (rule, plain) if scenario.table5_r == "rule" else (plain, rule)


def table5(scenario: Scenario) -> pd.DataFrame:
    """Table 5, LQ columns: indices with the energy weight of Eq. (36).

    The control weight is not stated with this Q. ``model`` uses the reading of
    ``scenario.table5_r`` (:func:`table5_r`): by default ``R = r I`` re-selected by the same
    3 % rule (:func:`control_weight_rule` ``(scenario, 'energy')``); extra designs
    ``... (R = ...)`` give the other reading (blank and a note where the loop is unstable).
    ``LQG full model`` is the full-order LQG (filter on the unreduced model, Eqs. 17-19);
    ``LQG`` the reduced design on the full plant (Eqs. 22-24). Higher-mode damping
    ``scenario.table5_higher_modes``.
    """
    z = scenario.table5_higher_modes
    n_r = scenario.n_modelled
    (r_main, _), (r_other, other_label) = table5_r(scenario)
    names = {"LQR": Design.LQR, "LQG full model": Design.LQG_FULL, "LQG": Design.LQG}

    def indices(d, r):
        lp = loop(scenario, d, z, "energy", r)
        try:
            return lp.index(), ""
        except UnstableLoopError:
            return np.full(n_r, np.nan), f"unstable (mode {', '.join(str(k) for k in lp.unstable_modes)})"

    main = {label: indices(d, r_main) for label, d in names.items()}
    df = paper_rows(published.table(5), "design", tuple(names), {k: v[0] for k, v in main.items()})
    df["note"] = [main[d][1] for d in df["design"]]
    extra = []
    for label, d in names.items():
        J, note = indices(d, r_other)
        extra += [(i + 1, f"{label} (R = {other_label})", np.nan, J[i], note) for i in range(n_r)]
    extra = pd.DataFrame(extra, columns=["mode", "design", "paper", "model", "note"])
    return with_error(pd.concat([df, extra], ignore_index=True))


def _table5_reduced_weight(scenario: Scenario, name: str, m: LabModels) -> np.ndarray:
    if name == "modal":
        return state_weight(scenario, "energy", m, reduced=True)
    if name == "identity":
        return state_weight(scenario, "identity", m, reduced=True)
    return strain_energy_weight(retained_stiffness(m.structure, m.reduced.dof_labels, name.lower()))


@cached
def table5_readings(scenario: Scenario) -> pd.DataFrame:
    """Readings of the Table 5 energy design: which reduced-model weight and control weight?

    The paper states neither the reduced state weight nor ``R`` used with Eq. (36). One row
    per reading: ``Q_R`` of :data:`TABLE5_REDUCED_WEIGHTS` times ``R`` = 0.22 I (``r`` =
    ``scenario.lq_r``) or the full-model 3 % rule (:func:`control_weight_rule`
    ``(scenario, 'energy')``), the same ``R`` in the LQR, the reduced design and the indices.
    The filter is :func:`kalman` ``(scenario, 'reduced')`` as designed; the plant has
    higher-mode damping ``scenario.table5_higher_modes``; every index uses the full energy
    weight (cs units).

    Columns: ``Q_R``, ``R`` (label), ``r``; ``LQR mode 6`` (full-state LQR index of the
    mode-6 initial condition); ``LQG mode 1`` ... ``LQG mode 6`` (reduced LQG on the full
    plant, Eqs. 22-24; blank where the loop is unstable, ``note`` says which modes);
    ``LQG/LQR mode 6``; ``spillover RP 1/s`` (largest real part of the roots of modes 7-19)
    and ``spillover / Q = I`` (that real part over the same of the paper's ``Q = I``,
    ``R = 0.22 I`` LQG, :func:`loop` ``(scenario, Design.LQG, table5_higher_modes)``). The row
    ``modal``, ``3 % rule`` is the ``LQG`` model column of :func:`table5` (with the default
    ``table5_r``).
    """
    sc = scenario
    n_r = sc.n_modelled
    z = sc.table5_higher_modes
    m, m0 = lab.models(sc, z), lab.models(sc, 0.0)
    p, pr = m.full, m0.reduced_plant
    Q = state_weight(sc, "energy", m)
    KR = kalman(sc, "reduced").K
    base = float(loop(sc, Design.LQG, z).roots.real[n_r:].max())
    cols = [f"LQG mode {i + 1}" for i in range(n_r)]
    rows = []
    for r_arg, r_label in ((None, f"{sc.lq_r:g} I"), ("rule", "3 % rule")):
        rv = r_value(sc, r_arg, "energy")
        R = rv * np.eye(p.B.shape[1])
        J_lqr6 = float(index(sc, Design.LQR, z, "energy", r_arg)[n_r - 1])
        for name in TABLE5_REDUCED_WEIGHTS:
            FR = lqr(pr, _table5_reduced_weight(sc, name, m0), R).F
            A_E, Q_E = reduced_lqg_matrices(p, pr, FR, KR, Q, R)
            lp = LQLoop(Design.LQG, A_E, Q_E, reduced_lqg_x0(m.x0, pr.n_states), m.track(A_E), z)
            try:
                J, note = lp.index(), ""
            except UnstableLoopError:
                J = np.full(n_r, np.nan)
                u = lp.unstable_modes
                note = f"unstable (mode{'s' if len(u) > 1 else ''} {mode_numbers_text(u)})"
            spill = float(lp.roots.real[n_r:].max())
            rows.append({"Q_R": name, "R": r_label, "r": rv, "LQR mode 6": J_lqr6,
                         **dict(zip(cols, J)), "LQG/LQR mode 6": J[-1] / J_lqr6,
                         "spillover RP 1/s": spill, "spillover / Q = I": spill / base, "note": note})
    return pd.DataFrame(rows)


@cached
def _table5_margin_sweep(scenario: Scenario, margins: tuple) -> pd.DataFrame:
    n_r = scenario.n_modelled
    z = scenario.table5_higher_modes
    lqr_paper = published.table(5, wide=True)["LQR"].to_numpy()

    def spill(r):
        return float(loop(scenario, Design.LQG, z, "energy", float(r)).roots.real[n_r:].max())

    r_lo, r_hi = scenario.lq_r, control_weight_rule(scenario, "energy").r
    if not (spill(r_lo) > 0 > spill(r_hi)):
        raise ValueError("the reduced energy LQG is not unstable at R = 0.22 I and stable at the rule's r: "
                         "no stability boundary to sweep.")
    r_b = brentq(spill, r_lo, r_hi, xtol=1e-14, rtol=4 * np.finfo(float).eps)
    rows = []
    for mg in margins:
        r = brentq(lambda x: spill(x) + mg, r_b, r_hi, xtol=1e-15, rtol=4 * np.finfo(float).eps)
        J_lqr = loop(scenario, Design.LQR, z, "energy", float(r)).index()
        lp = loop(scenario, Design.LQG, z, "energy", float(r))
        err = 100.0 * np.abs(J_lqr / lqr_paper - 1.0)
        mode = n_r + int(np.argmax(lp.roots.real[n_r:])) + 1
        rows.append((mg, r, mode, float(np.median(err)), float(err.max()), *(lp.index() / J_lqr)))
    cols = (["margin 1/s", "r", "least stable mode", "LQR median error %", "LQR max error %"]
            + [f"LQG/LQR mode {i + 1}" for i in range(n_r)])
    out = pd.DataFrame(rows, columns=cols)
    out.attrs["r_boundary"] = float(r_b)
    return out


def table5_margin_sweep(scenario: Scenario,
                        margins: ArrayLike = (1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6)) -> pd.DataFrame:
    """Table 5 near the stability boundary of the reduced energy LQG (how the mode-6 loss can arise).

    The reduced LQG with the energy weight (modal ``k_R``, Eq. 36) and ``R = r I`` is
    unstable at ``r`` = 0.22 and stable at the 3 % rule's ``r``; between them (damping
    ``scenario.table5_higher_modes`` in modes 7-19) lies the ``r`` at which it loses
    stability, ``attrs['r_boundary']``. For each stability margin (1/s, positive) the ``r``
    at which the largest real part of the roots of modes 7-19 is ``-margin``: its least
    stable mode, the error of its LQR indices against the paper's LQR column (median and
    largest, %) and the ratio of the reduced LQG index to the LQR index per mode-shape
    initial condition. Cached.
    """
    m = tuple(float(x) for x in as_vector(margins, "margins (1/s)"))
    if not m or any(not x > 0 for x in m):
        raise ValueError(f"margins must be positive (1/s), got {margins!r}.")
    return _table5_margin_sweep(scenario, m)


# -- chapter 2's readings of the filter and of spillover
def paper_beside_model(df: pd.DataFrame, key: str, unit: str = "",
                       labels: Sequence[str] | None = None) -> pd.DataFrame:
    """A tidy table of the paper's and the model's values as columns side by side, for reading.

    Parameters
    ----------
    df : pandas.DataFrame
        Tidy rows ``mode``, ``key``, ``paper``, ``model`` (as :func:`table2` and the other
        tables return them).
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


@cached
def _kalman_noise_sweep(scenario: Scenario, factors: tuple) -> pd.DataFrame:
    rows = []
    for f in factors:
        w = scenario.kalman_w * f
        other = scenario if f == 1.0 else scenario.replace(kalman_w=w)
        rp = filter_tracking(other).roots.real / TIME_UNIT_CS
        rows.append((w, kalman_alpha(other) / TIME_UNIT_CS, float(rp.max()), float(rp.min()),
                     filter_regulator_ratio(other)))
    return pd.DataFrame(rows, columns=["W (times I)", "alpha (1/s)", "slowest filter RP (1/s)",
                                       "fastest filter RP (1/s)", "filter/regulator ratio"])


def kalman_noise_sweep(scenario: Scenario, factors: ArrayLike = (1e-2, 1.0, 1e2)) -> pd.DataFrame:
    """The full-order Kalman filter (Eq. 11) with the process noise ``W`` scaled by ``factors``.

    The paper (Sec. III): "The alpha shift dominated the design, whereas the noise matrices had
    an insignificant influence." For each factor a scenario with ``kalman_w`` times the factor
    (column ``W (times I)``): its alpha shift (``alpha (1/s)``; by the three-times rule,
    :func:`kalman_alpha`, unless the scenario fixes ``kalman_alpha``), the slowest and the
    fastest real part of ``A - K C`` (``slowest filter RP (1/s)``, ``fastest filter RP
    (1/s)``) and the filter-to-regulator ratio (:func:`filter_regulator_ratio`). Cached.

    Raises
    ------
    ValueError
        If a factor is not a positive finite number.
    """
    fs = tuple(float(f) for f in np.atleast_1d(factors))
    if not fs or any(not (np.isfinite(f) and f > 0) for f in fs):
        raise ValueError(f"factors must be positive and finite, got {factors!r}.")
    return _kalman_noise_sweep(scenario, fs)


def table4_agreement(scenario: Scenario) -> pd.DataFrame:
    """Agreement of the Table 4 root columns with the paper, modelled and unmodelled modes apart.

    One row per column of :func:`table4` with real parts (the full-order regulator and
    filter, the reduced LQG with 3 and 5 sensors) and per group of modes (``1-6``, ``7-19``):
    the largest and the median ``|model/paper - 1|`` (columns ``largest |error| (%)``,
    ``median |error| (%)``).
    """
    t4 = table4(scenario)
    n_r, n = scenario.n_modelled, int(t4["mode"].max())
    groups = {f"1-{n_r}": (1, n_r), f"{n_r + 1}-{n}": (n_r + 1, n)}
    rows = []
    for col in ("LQG full regulator RP", "LQG full filter RP", "LQG RP", "LQG 5-sensor RP"):
        for label, (lo, hi) in groups.items():
            e = t4.loc[(t4.column == col) & t4["mode"].between(lo, hi), "error %"].abs()
            rows.append((col, label, float(e.max()), float(e.median())))
    return pd.DataFrame(rows, columns=["column", "modes", "largest |error| (%)", "median |error| (%)"])


def spillover_summary(scenario: Scenario) -> pd.DataFrame:
    """Which modes the LQ loops destabilize (paper's zero damping in modes 7-19), model and paper.

    Rows ``LQR`` (the full-order regulator, Table 4's regulator column), ``LQG`` and
    ``LQG 5-sensor`` (the reduced-model design on the full plant, Eq. 21): the unstable modes
    (real part >= 0; the paper's from its Table 4 columns, as text) and the largest real part
    of the roots of modes 7-19 (``largest RP of 7-19, model (1/s)``, ``... paper (1/s)``).
    """
    pub4 = published.table(4, wide=True)
    n_r = scenario.n_modelled
    rows = []
    for d, col in ((Design.LQR, "LQG full regulator RP"), (Design.LQG, "LQG RP"),
                   (Design.LQG_5_SENSOR, "LQG 5-sensor RP")):
        lp = loop(scenario, d)
        rows.append((d.label, mode_numbers_text(lp.unstable_modes), mode_numbers_text(pub4.index[pub4[col] >= 0]),
                     float(lp.roots.real[n_r:].max()), float(pub4[col].iloc[n_r:].max())))
    return pd.DataFrame(rows, columns=["design", "unstable modes, model", "unstable modes, paper",
                                       "largest RP of 7-19, model (1/s)", "largest RP of 7-19, paper (1/s)"])


# -- the facts the text states
def spillover_classification(scenario: Scenario, clear: float = 0.05) -> pd.DataFrame:
    """The unmodelled modes of the reduced-model LQG sorted by how clearly they are (un)stable.

    The real parts of the roots of modes 7-19 of the reduced-model LQG on the full plant
    (``A_E`` of Eq. 21, the paper's zero damping in modes 7-19) with three and with five
    sensors, the model's (:func:`loop`) and the paper's (Table 4, columns ``LQG RP`` and
    ``LQG 5-sensor RP``), four real parts per mode. A mode is ``'clearly unstable'`` when all
    four exceed ``clear``, ``'clearly stable'`` when all four lie below ``-clear``, ``'near
    the axis'`` when all four lie within ``clear`` of zero, and ``'mixed'`` otherwise: the
    first class is what model and paper agree on whatever the sensor set, the third is where
    a small change of the high modes' shapes at the sensors can move a root across the axis.

    Parameters
    ----------
    scenario : Scenario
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
    >>> from ssclib.study import Scenario, lq
    >>> cls = lq.spillover_classification(Scenario())
    >>> [int(m) for m in cls.index[cls["class"] == "clearly unstable"]]
    [9, 10]
    """
    clear = check_positive(clear, "clear (1/s)")
    n_r = scenario.n_modelled
    t4 = table4(scenario)
    cols = {}
    for design in (Design.LQG, Design.LQG_5_SENSOR):
        rows = t4[t4.column == f"{design.label} RP"].set_index("mode").sort_index()
        for kind in ("model", "paper"):
            cols[f"{design.label}, {kind} (1/s)"] = rows[kind]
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


def modelled_mode_shift(scenario: Scenario) -> pd.DataFrame:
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
    n_r = scenario.n_modelled
    t4 = table4(scenario).set_index(["column", "mode"])
    modes = pd.RangeIndex(1, n_r + 1, name="mode")

    def column(name, kind):
        return t4.loc[name, kind].reindex(modes).to_numpy(dtype=float)

    poles = regulator(scenario, "reduced").poles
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
