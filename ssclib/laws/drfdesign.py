"""The options of the direct rate feedback designs and their result (Eqs. 27-28, 33-35).

:class:`DRFOptions` says how :func:`ssclib.laws.drf.mfdrf` and
:func:`ssclib.laws.drf.lqdrf` solve their problem (starts, tolerances, gradients, method);
:class:`DRFDesign` is what they return: the gain ``D`` (lb-s/in.), the damping and roots of the
constrained modes, the objective (``gamma`` of Eq. 27 or ``beta`` of Eq. 34) and the evidence that
it is a local optimum (active constraints, multipliers, KKT residual, a sampled neighbourhood
check), with what the solver did besides converging (failed or dropped starts, substitute
values).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..core._checks import (
    check_bool,
    check_choice,
    check_count,
    check_finite,
    check_positive,
    readonly,
)
from ..optim.sumt import SUMTOptions

__all__ = ["DRFOptions", "DRFDesign"]

#: Solution methods of the designs (``'interior-penalty'``: LQDRF only).
METHODS = ("SLSQP", "trust-constr", "interior-penalty")
GRADIENTS = ("analytic", "fd")


@dataclass(frozen=True)
class DRFOptions:
    """How :func:`ssclib.laws.drf.mfdrf` and :func:`ssclib.laws.drf.lqdrf` solve their problem.

    Every field is checked when the options are made, before any computation: a value of the
    wrong kind (``n_starts=2.5``, ``symmetric=1``, ``tol="1e-9"``) raises ``TypeError``, a value
    out of range or an unknown method ``ValueError``, each naming the field.

    Attributes
    ----------
    symmetric : bool
        Symmetric ``D`` (default, as the paper's Table 1 gains are) or a full ``D``
        (:class:`ssclib.laws.ratefb.GainParameterisation`).
    method : {'SLSQP', 'trust-constr', 'interior-penalty'}
        ``'SLSQP'`` and ``'trust-constr'``: the exact (KKT) optimum from the deterministic
        multistart. ``'interior-penalty'`` (LQDRF only): the paper's kind of sequential
        unconstrained minimisation (:class:`ssclib.optim.sumt.SUMTOptions`), one path from a
        strictly feasible start, stopped by the SUMT rule; ``n_starts``, ``tol``,
        ``screen_tol``, ``maxiter`` and ``feas_tol`` are then unused.
    gradient : {'analytic', 'fd'}
        Exact gradients or central finite differences (for timing comparisons).
    n_starts : int >= 1
        Number of deterministic starts: the first-order diagonal estimate
        (:func:`diagonal_gain_estimate`), then that estimate with couplings of every sign
        pattern, then seeded random perturbations. Every start is screened with
        ``screen_tol``; the best three are polished with ``tol`` after rescaling.
    seed : int >= 0
        Seed of the random starts and of the neighbourhood samples.
    start : array_like, optional
        An extra first start ``D0`` (lb-s/in.), positive definite (for the interior-penalty
        method: strictly feasible).
    abs_eps : float, optional
        MFDRF: smoothing half-width of ``|d_ij|`` (Eq. 28) in lb-s/in.; default ``1e-3``
        times the scale of the starting gains.
    pd_floor : float, optional
        Lower limit (lb-s/in., > 0) of the smallest eigenvalue of ``sym D``; default ``1e-6``
        times that scale.
    q_start : float, optional
        LQDRF: starting ``q`` of the first two starts (default the lower bound; the random
        starts draw ``log10 q`` uniformly within the bounds).
    tol, screen_tol : float > 0
        Final and screening solver tolerances (SLSQP ``ftol`` on the scaled objective).
    maxiter : int >= 1
        Iteration limit of each local solve.
    feas_tol : float > 0
        Accepted scaled constraint violation.
    active_tol : float > 0
        Active-set tolerance of the evidence.
    local_samples : int >= 0
        Number of neighbourhood samples of the evidence (0: none).
    accept_unpolished : bool
        When every tight polishing fails (SLSQP's "Positive directional derivative for
        linesearch"), accept the best feasible point with its KKT evidence instead of raising
        (:func:`ssclib.optim.multistart.solve_multistart`); the design's ``info['polish']``
        and :meth:`DRFDesign.fallback_summary` say so. Default False (the book's designs).
    time_budget : float > 0, optional
        Seconds for the multistart: once spent, the remaining starts are skipped (one feasible
        start at least). Default none; ``maxiter`` bounds every local solve.
    sumt : SUMTOptions
        Settings of the interior-penalty method.

    Examples
    --------
    >>> DRFOptions(n_starts=4, method="trust-constr").n_starts
    4
    >>> DRFOptions(n_starts=0)
    Traceback (most recent call last):
    ...
    ValueError: n_starts must be an integer >= 1, got 0.
    >>> DRFOptions(method="NEWSUMT")
    Traceback (most recent call last):
    ...
    ValueError: method must be one of 'SLSQP', 'trust-constr', 'interior-penalty'; got 'NEWSUMT'.
    """

    symmetric: bool = True
    method: str = "SLSQP"
    gradient: str = "analytic"
    n_starts: int = 10
    seed: int = 0
    start: np.ndarray | None = None
    abs_eps: float | None = None
    pd_floor: float | None = None
    q_start: float | None = None
    tol: float = 1e-12
    screen_tol: float = 1e-6
    maxiter: int = 500
    feas_tol: float = 1e-7
    active_tol: float = 1e-6
    local_samples: int = 200
    accept_unpolished: bool = False
    time_budget: float | None = None
    sumt: SUMTOptions = field(default_factory=SUMTOptions)

    def __post_init__(self):
        check_bool(self.symmetric, "symmetric")
        check_bool(self.accept_unpolished, "accept_unpolished")
        if self.time_budget is not None:
            check_positive(self.time_budget, "time_budget")
        check_choice(self.method, "method", METHODS)
        check_choice(self.gradient, "gradient", GRADIENTS)
        check_count(self.n_starts, "n_starts", 1)
        check_count(self.seed, "seed", 0)
        check_count(self.maxiter, "maxiter", 1)
        check_count(self.local_samples, "local_samples", 0)
        for name in ("tol", "screen_tol", "feas_tol", "active_tol"):
            check_positive(getattr(self, name), name)
        for name in ("abs_eps", "pd_floor", "q_start"):
            if getattr(self, name) is not None:
                check_positive(getattr(self, name), name)
        if self.start is not None:
            D0 = check_finite(self.start, "start (starting gain D0)")
            if D0.ndim != 2:
                raise ValueError(f"start (starting gain D0) must be a matrix, got shape {D0.shape}.")
            object.__setattr__(self, "start", readonly(D0))
        if not isinstance(self.sumt, SUMTOptions):
            raise TypeError(f"sumt must be an ssclib.optim.sumt.SUMTOptions, got {type(self.sumt).__name__}.")



@dataclass(frozen=True)
class DRFDesign:
    """A direct rate feedback design and the evidence that it solves its problem.

    Attributes
    ----------
    kind : {'MFDRF', 'LQDRF'}
    D : ndarray, shape (n_c, n_s)
        Gain matrix, lb-s/in. (Table 1 unit).
    objective : float
        ``gamma`` (MFDRF, lb-s/in., with the smoothed ``|.|``) or ``beta`` (LQDRF, the largest
        index ``J_i`` in the plant's time unit).
    q : float or None
        LQDRF scale of ``Q`` (Eq. 35).
    zeta : ndarray
        Closed-loop damping ratios of the constrained (tracked) modes.
    modes : tuple of int
        0-based constrained modes (columns of ``Phi``).
    roots : ndarray of complex
        Their closed-loop roots in 1/s.
    zeta_floor : float
    row_forces : ndarray
        ``f_i = sum_j |d_ij|`` of Eq. (27) (exact absolute values), lb-s/in.
    gamma : float
        ``max_i f_i`` (exact absolute values).
    J : ndarray or None
        LQDRF indices ``J_i`` at the optimum (plant time unit).
    constraints : dict
        Every constraint ``g >= 0`` scaled to O(1): damping ``zeta_j / zeta_L - 1``, ``D > 0``
        ``(lambda_min - eps_pd)/d_scale``, rows ``(gamma - f_i)/d_scale``, indices
        ``(beta - J_i)/beta_scale``, bounds of ``log10 q``.
    constraint_kinds : dict
        What each constraint of ``constraints`` is: ``name -> (kind, what)``, kind ``'damping'``
        (what: the mode number), ``'definite'`` (``None``), ``'force'`` (the actuator's DOF
        label), ``'index'`` (the column ``i`` of the initial conditions; with ``x0 = n_f`` mode
        shapes, mode ``i + 1``) or ``'q bound'`` (``'lower'`` or ``'upper'``).
    active : tuple of str
        Constraints with ``|g| <= active_tol`` at the optimum.
    multipliers : dict
        Non-negative Lagrange multipliers of the active constraints (least squares on the
        stationarity condition, scaled variables).
    max_violation : float
        Largest ``max(0, -g)`` over the scaled constraints.
    kkt_residual : float
        ``|grad f - sum mu_k grad g_k| / |grad f|`` in scaled variables (analytic gradients).
    local_improvement : float
        Best relative decrease of the objective found among sampled feasible perturbations of
        the optimum (``<= 0``: none better; small positive values are at the level of the
        constraint tolerance).
    local_feasible : int
        How many of the ``local_samples`` sampled perturbations were feasible.
    nit : int
        Iterations of the winning start (plus its polishing run).
    nfev, njev : int
        Constraint evaluations and gradient evaluations over all starts and the polishing run
        (with ``gradient='fd'`` each gradient adds ``2 n_var`` evaluations).
    wall_time : float
        Seconds spent in the optimisation (all starts and polishing), evidence excluded.
    start : int
        Index of the winning start.
    starts : list of dict
        Summary of every start (objective, success, violation, message).
    gradient, method, message : str
    time_unit : float
        Plant time unit (s) of ``J``, ``beta`` and ``Q``, ``R``.
    info : dict
        Settings and method-specific evidence (for the interior-penalty method: the final
        ``r``, the barrier gap bound ``m r beta_0``, the relative residual of the perturbed KKT
        conditions ``grad f = sum (r / g_j) grad g_j`` in the scaled variables (large where the
        barrier Hessian is stiff), the final quasi-Newton decrement of the last cycle (the
        predicted decrease of ``phi``, the convergence measure), the smallest slack).
    path : tuple of BarrierCycle
        The penalty cycles of the interior-penalty method (empty for the other methods).

    The arrays (``D``, ``zeta``, ``roots``, ``row_forces``, ``J`` and those in ``info``) are
    read-only copies: a design is a result, and the study (:mod:`ssclib.study.cache`) caches it.
    """

    kind: str
    D: np.ndarray
    objective: float
    q: float | None
    zeta: np.ndarray
    modes: tuple
    roots: np.ndarray
    zeta_floor: float
    row_forces: np.ndarray
    gamma: float
    J: np.ndarray | None
    constraints: dict
    constraint_kinds: dict
    active: tuple
    multipliers: dict
    max_violation: float
    kkt_residual: float
    local_improvement: float
    local_feasible: int
    local_samples: int
    nit: int
    nfev: int
    njev: int
    wall_time: float
    start: int
    starts: list
    gradient: str
    method: str
    message: str
    time_unit: float
    info: dict = field(default_factory=dict)
    path: tuple = ()

    def __post_init__(self):
        # a design is a result (and cached by a study): its arrays are read-only copies
        for name, arr in zip(("D", "zeta", "roots", "row_forces", "J"),
                             readonly(self.D, self.zeta, self.roots, self.row_forces, self.J)):
            object.__setattr__(self, name, arr)
        object.__setattr__(self, "info", {k: readonly(v) if isinstance(v, np.ndarray) else v
                                          for k, v in self.info.items()})
        object.__setattr__(self, "path", tuple(self.path))

    def summary(self) -> str:
        """A few lines describing the design."""
        lines = [
            f"{self.kind}: objective {self.objective:.6g}"
            + (f", q = {self.q:.3g}" if self.q is not None else "")
            + f", gamma = max row sum |D| = {self.gamma:.5f} lb-s/in",
            "D (lb-s/in) =\n" + np.array2string(self.D, precision=5, suppress_small=True),
            "zeta = " + np.array2string(self.zeta, precision=4),
            f"active: {', '.join(self.active)}",
            f"max violation {self.max_violation:.1e}, KKT residual {self.kkt_residual:.1e}, "
            f"local improvement {self.local_improvement:.1e} ({self.local_feasible}/{self.local_samples} "
            "feasible samples)",
            f"{self.nit} iterations, {self.nfev} evaluations, {self.njev} gradients, "
            f"{self.wall_time:.3f} s ({self.gradient} gradients, {self.method}, start {self.start})",
        ]
        note = self.info.get("diagonal_estimate")
        if note is not None and note != "linear program":
            lines.append(f"starting estimate: {note}")
        lines.append(self.fallback_summary())
        return "\n".join(lines)

    def fallback_summary(self) -> str:
        """What the solver did besides converging: starts that failed (and why, in ``starts``),
        starts dropped before solving because their loop was unstable, and trial points whose
        unstable loop got a substitute index (LQDRF)."""
        n = len(self.starts)
        failed = int(self.info.get("failed_starts", 0))
        dropped = int(self.info.get("dropped_starts", 0))
        trials = int(self.info.get("unstable_trials", 0))
        parts = []
        if n:
            parts.append(f"{n - failed} of {n} starts ended feasible")
        if dropped:
            parts.append(f"{dropped} start(s) dropped (unstable loop at the start)")
        parts.append(f"{trials} unstable trial point(s) given a substitute index" if self.kind == "LQDRF"
                     else "no substitute values")
        if self.info.get("polish"):
            parts.append(f"{self.info['polish']} (KKT residual {self.kkt_residual:.1e}, max violation "
                         f"{self.max_violation:.1e})")
        return "; ".join(parts)


