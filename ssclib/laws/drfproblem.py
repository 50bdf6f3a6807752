"""The scaled direct rate feedback design problem shared by MFDRF and LQDRF (Eqs. 27-28, 33-35).

Variables ``z`` (the free gain entries scaled to O(1), the objective ``gamma`` or ``beta``, and for
LQDRF ``log10 q``) and constraints ``g(z) >= 0`` scaled to O(1): damping ``zeta_j / zeta_L - 1``
(Eqs. 28, 34), ``D > 0`` through ``(lambda_min(sym D) - eps_pd) / d_scale``, MFDRF rows
``gamma - sum_j s(d_ij)`` (Eqs. 27-28), LQDRF indices ``beta - J_i`` (Eqs. 33-35). This module
holds the problem (``DRFProblem``), its deterministic starting gains (the first-order diagonal
estimate :func:`diagonal_gain_estimate` and its coupling sign patterns) and the assembly of the
result with the evidence that it is a local optimum; the options and the result type are in
:mod:`ssclib.laws.drfdesign`, the designs themselves are :func:`ssclib.laws.drf.mfdrf` and
:func:`ssclib.laws.drf.lqdrf`.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike
from scipy.optimize import linprog

from ..core._checks import check_in_range
from ..core.statespace import Plant
from ..optim.multistart import MultistartResult, OptimizationError, optimum_evidence
from ._validate import check_plant
from .drfdesign import DRFDesign, DRFOptions
from .performance import (
    UnstableLoopError,
    rate_feedback_index,
    rate_feedback_index_and_gradient,
)
from .ratefb import (
    GainParameterisation,
    check_gain_shape,
    check_positive_definite_gain,
    is_colocated,
    min_eigenvalue_and_gradient,
    smooth_abs,
)
from .sensitivity import (
    check_mode_indices,
    check_phi,
    damping_plant_units,
    open_loop_frequencies,
    damping_and_gradient,
    tracked_roots,
)

__all__ = [
    "diagonal_gain_estimate",
]

def diagonal_gain_estimate(plant: Plant, Phi: ArrayLike, modes: Sequence[int], zeta_floor: float, *,
                           M: ArrayLike | None = None) -> np.ndarray:
    """Diagonal gains (lb-s/in.) that meet the damping floors to first order in ``D``.

    Linearises the tracked damping at ``D = 0`` (:func:`damping_and_gradient`) and solves the
    linear program ``min max_i d_i`` subject to ``zeta_j(0) + sum_i (dzeta_j/dd_ii) d_i >=
    zeta_L``, ``d_i >= 0``. Every ``d_i`` is then raised to at least 5 % of the largest, so
    that the start is positive definite. Used to start the design optimisations.

    The estimate is only a starting point: the designs then solve the exact (nonlinear)
    problem and check their optimum, so the estimate need not be feasible. If the linear
    program fails (e.g. the first-order floors cannot all be met), the estimate falls back
    to the heuristic ``d_i = max_j need_j / sum_i (dzeta_j/dd_ii)`` for every pair (the
    equal gain that meets the largest first-order shortfall ``need_j = zeta_L - zeta_j(0)``),
    without an error. The designs record which of the two gave their start in
    ``DRFDesign.info['diagonal_estimate']`` (``'linear program'`` or the fallback with the
    solver's message) and :meth:`DRFDesign.summary` mentions a fallback.

    Raises
    ------
    TypeError
        ``plant`` is not an ssclib Plant, ``modes`` not a sequence of integers, ``zeta_floor``
        not a number.
    ValueError
        ``Phi`` or ``modes`` do not fit the plant, ``zeta_floor`` is not in (0, 1), or a
        constrained mode is neither damped nor controllable by the pairs at first order.

    Examples
    --------
    One mass on a spring (``omega = 1``): ``zeta = d / 2`` is linear in ``d``, so the estimate
    for a floor of 5 % is exact, ``d = 0.1``.

    >>> import numpy as np
    >>> from ssclib.core import Structure, plant
    >>> s = Structure(np.eye(1), np.eye(1), ("a",))
    >>> np.round(diagonal_gain_estimate(plant(s, ["a"], ["a"]), s.modes().Phi, [0], 0.05), 9)
    array([[0.1]])
    """
    Phi = check_phi(plant, Phi)
    modes = check_mode_indices(modes, Phi.shape[1])
    zeta_floor = _check_floor(zeta_floor)
    return diagonal_estimate(plant, Phi, modes, zeta_floor, M)[0]


def _check_floor(zeta_floor: float) -> float:
    return check_in_range(zeta_floor, "the damping floor zeta_L", 0.0, 1.0, low_open=True, high_open=True)


def diagonal_estimate(plant: Plant, Phi: np.ndarray, modes: np.ndarray, zeta_floor: float,
                      M: ArrayLike | None) -> tuple[np.ndarray, str]:
    """:func:`diagonal_gain_estimate` and a note on how it was found (LP or fallback)."""
    n_c = plant.B.shape[1]
    D0 = np.zeros((n_c, plant.C.shape[0]))
    z0, dz = damping_and_gradient(plant, D0, Phi, modes, M=M)
    k = min(n_c, plant.C.shape[0])
    Gd = np.stack([np.diag(g)[:k] for g in dz])  # (n_m, k)
    need = zeta_floor - z0
    for j, (nd, g) in enumerate(zip(need, Gd)):
        if nd > 0 and np.all(g <= 0):
            raise ValueError(
                f"mode {np.asarray(list(modes))[j] + 1} cannot be damped by diagonal rate feedback at "
                "first order (zero modal displacement at every pair); choose other pair locations."
            )
    # variables [d_1..d_k, t]: minimise t, d_i <= t, -G d <= -need
    c = np.zeros(k + 1)
    c[-1] = 1.0
    A_ub = np.vstack([np.hstack([np.eye(k), -np.ones((k, 1))]), np.hstack([-Gd, np.zeros((Gd.shape[0], 1))])])
    b_ub = np.concatenate([np.zeros(k), -need])
    res = linprog(c, A_ub=A_ub, b_ub=b_ub, bounds=[(0, None)] * (k + 1), method="highs")
    if res.status != 0:
        # fallback (documented above): an equal gain for the largest first-order shortfall
        scale = float(np.max(np.where(Gd.sum(1) > 0, need / np.maximum(Gd.sum(1), 1e-300), 0.0)))
        d = np.full(k, max(scale, 1e-12))
        note = f"fallback equal diagonal gain (the linear program failed: {res.message})"
    else:
        d = res.x[:k]
        note = "linear program"
    d = np.maximum(d, 0.05 * max(d.max(), 1e-12))
    D = np.zeros_like(D0)
    D[range(k), range(k)] = d
    return D, note


class DRFProblem:
    """Scaled design problem: variables ``z``, objective ``z[obj]``, constraints ``g(z) >= 0``."""

    def __init__(self, kind: Literal["MFDRF", "LQDRF"], plant: Plant, Phi: np.ndarray, modes: np.ndarray,
                 zeta_floor: float, par: GainParameterisation, d_scale: float, *, M: ArrayLike | None,
                 pd_floor: float, abs_eps: float | None, Q: np.ndarray | None = None,
                 R: np.ndarray | None = None, x0: np.ndarray | None = None,
                 log_q_bounds: tuple[float, float] | None = None, beta_scale: float = 1.0,
                 x0_names: Sequence[str] | None = None) -> None:
        self.kind = kind
        self.plant = plant
        self.Phi = Phi
        self.modes = modes
        self.zeta_floor = zeta_floor
        self.par = par
        self.d_scale = d_scale
        self.M = M
        self.omega_open = open_loop_frequencies(plant, Phi, M)
        self.pd_floor = pd_floor
        self.abs_eps = abs_eps
        self.Q, self.R, self.x0 = Q, R, x0
        self.log_q_bounds = log_q_bounds
        self.beta_scale = beta_scale
        self.P = par.size
        self.n_var = self.P + (1 if kind == "MFDRF" else 2)
        self.obj_index = self.P
        names = [f"zeta mode {m + 1}" for m in modes] + ["D > 0"]
        kinds = [("damping", int(m) + 1) for m in modes] + [("definite", None)]
        if kind == "MFDRF":
            names += [f"row {a} force" for a in plant.actuators]
            kinds += [("force", a) for a in plant.actuators]
        else:
            names += [f"J {nm}" for nm in x0_names]
            kinds += [("index", i) for i in range(len(x0_names))]
        self.names = names
        #: What each constraint is, by name: ``(kind, what)`` with kind ``'damping'`` (the mode
        #: number), ``'definite'`` (``None``), ``'force'`` (the actuator's DOF label),
        #: ``'index'`` (the column of ``x0``) or ``'q bound'`` (``'lower'``, ``'upper'``),
        #: so that a caller never reads a constraint's name to learn what it is.
        self.kinds = dict(zip(names, kinds))
        if kind == "LQDRF":
            self.kinds.update({"log10 q lower bound": ("q bound", "lower"), "log10 q upper bound": ("q bound", "upper")})
        self.nfev = 0
        self.njev = 0
        #: Trial points (line-search evaluations without gradient) whose loop was unstable, so
        #: their indices are infinite: each got the substitute index 1e3 beta_scale (a point the
        #: solver must step back from); counted here and reported in ``DRFDesign.info``.
        self.unstable_trials = 0
        self._vcache = (None, None)
        self._gcache = (None, None)
        self._dzcache = (None, None)
        self.eager = False

    @property
    def free_indices(self) -> list[int]:
        """Variables a neighbourhood check perturbs: the gain entries (and ``log10 q``)."""
        return list(range(self.P)) + ([self.P + 1] if self.kind == "LQDRF" else [])

    @property
    def n_hard(self) -> int:
        """Leading constraints a perturbed point must keep (damping floors and ``D > 0``)."""
        return len(self.modes) + 1

    # -- variables
    def gain(self, z: ArrayLike) -> np.ndarray:
        return self.par.to_matrix(np.asarray(z[: self.P]) * self.d_scale)

    def q(self, z: ArrayLike) -> float | None:
        return 10.0 ** z[self.P + 1] if self.kind == "LQDRF" else None

    def bounds(self) -> list[tuple[float | None, float | None]]:
        b = [(None, None)] * self.n_var
        if self.kind == "LQDRF":
            b[self.P + 1] = self.log_q_bounds
        return b

    # -- evaluation
    def _evaluate(self, z: ArrayLike, grad: bool) -> tuple[np.ndarray, np.ndarray | None]:
        z = np.asarray(z, dtype=float)
        D = self.gain(z)
        Dp = self.plant.rate_gain(D)
        key = z.tobytes()
        if self._dzcache[0] == key:
            zeta, dz = self._dzcache[1]
        else:
            # with analytic gradients the left eigenvectors come at no extra cost with the
            # eigen-decomposition: keep the damping gradient for the jacobian call that follows
            eager = grad or self.eager
            zeta, dz, _ = damping_plant_units(self.plant, Dp, self.Phi, self.modes, self.M, eager,
                                               self.omega_open)
            if eager:
                self._dzcache = (key, (zeta, dz))
        g_z = zeta / self.zeta_floor - 1.0
        lam, Glam = min_eigenvalue_and_gradient(D)
        g_pd = np.array([(lam - self.pd_floor) / self.d_scale])
        t = z[self.P]
        if self.kind == "MFDRF":
            s, ds = smooth_abs(D, self.abs_eps)
            g_x = t - s.sum(axis=1) / self.d_scale
        else:
            q = 10.0 ** z[self.P + 1]
            try:
                if grad:
                    ix = rate_feedback_index_and_gradient(self.plant, D, self.Q, self.R, self.x0, q)
                    J, dJ, JQ = np.asarray(ix.J, float).ravel(), ix.dJ_dD, np.asarray(ix.dJ_dq, float).ravel()
                else:
                    J = index_values(self.plant, D, self.Q, self.R, self.x0, q)
            except UnstableLoopError:
                if grad:
                    raise
                self.unstable_trials += 1
                J = np.full(self.x0.shape[1], 1e3 * self.beta_scale * max(t, 1.0))
            g_x = t - J / self.beta_scale
        g = np.concatenate([g_z, g_pd, g_x])
        if not grad:
            return g, None
        jac = np.zeros((g.size, self.n_var))
        m = len(self.modes)
        tu = self.plant.time_unit
        jac[:m, : self.P] = self.par.pullback(dz / tu) * self.d_scale / self.zeta_floor
        jac[m, : self.P] = self.par.pullback(Glam)
        if self.kind == "MFDRF":
            n_c = D.shape[0]
            G = np.zeros((n_c, n_c, D.shape[1]))
            G[np.arange(n_c), np.arange(n_c), :] = ds
            jac[m + 1 :, : self.P] = -self.par.pullback(G)
            jac[m + 1 :, self.P] = 1.0
        else:
            jac[m + 1 :, : self.P] = -self.par.pullback(dJ) * self.d_scale / self.beta_scale
            jac[m + 1 :, self.P] = 1.0
            jac[m + 1 :, self.P + 1] = -np.log(10.0) * q * JQ / self.beta_scale
        return g, jac

    def values(self, z: ArrayLike) -> np.ndarray:
        key = np.asarray(z, float).tobytes()
        if self._vcache[0] != key:
            self.nfev += 1
            self._vcache = (key, self._evaluate(z, False)[0])
        return self._vcache[1]

    def jacobian(self, z: ArrayLike) -> np.ndarray:
        key = np.asarray(z, float).tobytes()
        if self._gcache[0] != key:
            self.njev += 1
            g, jac = self._evaluate(z, True)
            self._gcache = (key, jac)
            self._vcache = (key, g)
        return self._gcache[1]

    def fd_jacobian(self, z: ArrayLike, h: float = 1e-6) -> np.ndarray:
        """Central finite differences of the scaled constraints (the ``gradient='fd'`` path)."""
        key = np.asarray(z, float).tobytes()
        if self._gcache[0] == key:
            return self._gcache[1]
        self.njev += 1
        z = np.asarray(z, float)
        cols = []
        for k in range(self.n_var):
            e = np.zeros_like(z)
            e[k] = h
            gp = self._evaluate(z + e, False)[0]
            gm = self._evaluate(z - e, False)[0]
            self.nfev += 2
            cols.append((gp - gm) / (2 * h))
        jac = np.column_stack(cols)
        self._gcache = (key, jac)
        return jac

    def objective_grad(self) -> np.ndarray:
        g = np.zeros(self.n_var)
        g[self.obj_index] = 1.0
        return g

    def bound_constraints(self, z: ArrayLike) -> list[tuple[str, float, np.ndarray]]:
        """Bounds as named constraints ``g >= 0`` with gradients."""
        out = []
        if self.kind == "LQDRF":
            lo, hi = self.log_q_bounds
            e = np.zeros(self.n_var)
            e[self.P + 1] = 1.0
            out.append(("log10 q lower bound", z[self.P + 1] - lo, e))
            out.append(("log10 q upper bound", hi - z[self.P + 1], -e))
        return out

    def true_objective(self, z: ArrayLike) -> float:
        """The scaled objective a gain implies (``gamma`` = max smoothed row sum, ``beta`` = max J)."""
        g = self.values(z)
        m = len(self.modes) + 1
        return z[self.P] - g[m:].min()

    def describe(self, z: ArrayLike, i: int) -> str:
        """Constraint ``i`` at ``z`` in natural units, for messages."""
        name = self.names[i]
        g = self.values(z)[i]
        if name.startswith("zeta"):
            return f"{name} = {(g + 1) * self.zeta_floor:.4g} (floor {self.zeta_floor:g})"
        return f"{name} (scaled slack {g:.3g})"

    @property
    def objective_scale(self) -> float:
        """Natural unit of the scaled objective (lb-s/in. for ``gamma``, index unit for ``beta``)."""
        return self.d_scale if self.kind == "MFDRF" else self.beta_scale

    def natural_objective(self, z: ArrayLike) -> float:
        """``gamma`` (lb-s/in.) or ``beta`` implied by the gain (and ``q``) in ``z``."""
        return float(self.true_objective(z) * self.objective_scale)


def index_values(plant: Plant, D: ArrayLike, Q: ArrayLike, R: ArrayLike, x0: ArrayLike,
                 q: float) -> np.ndarray:
    """LQ indices without gradients (one Lyapunov solve) for line-search evaluations.

    ``D`` in lb-s/in.; the loop and its weight are those of
    :func:`ssclib.laws.performance.rate_feedback_index`.
    """
    return np.asarray(rate_feedback_index(plant, D, Q, R, x0, q), float).ravel()


def prepare_problem(plant: Plant, Phi: ArrayLike, modes: Sequence[int], zeta_floor: float, symmetric: bool,
                    M: ArrayLike | None) -> tuple[np.ndarray, np.ndarray, float, GainParameterisation]:
    check_plant(plant)
    if not is_colocated(plant):
        raise ValueError(
            f"direct rate feedback designs need colocated pairs (actuators {plant.actuators} == sensors "
            f"{plant.sensors}) for the stability guarantee of D > 0."
        )
    Phi = check_phi(plant, Phi)
    modes = check_mode_indices(modes, Phi.shape[1])
    zeta_floor = _check_floor(zeta_floor)
    par = GainParameterisation(plant.B.shape[1], plant.C.shape[0], symmetric)
    return Phi, modes, zeta_floor, par


def starting_gains(plant: Plant, Phi: np.ndarray, modes: np.ndarray, zeta_floor: float,
                   par: GainParameterisation, M: ArrayLike | None, n_starts: int,
                   seed: int,
                   D0: ArrayLike | None) -> tuple[list[np.ndarray], float, str]:
    """Deterministic starting gains (lb-s/in.).

    In order: ``D0`` if given; the first-order diagonal estimate ``Dd``
    (:func:`diagonal_gain_estimate`); ``Dd`` plus off-diagonal couplings of size
    ``0.4 sqrt(d_i d_j)`` with every sign pattern (all of them when there are at most
    ``n_starts - 2`` patterns, otherwise a seeded random selection), since the kinks of
    ``|d_ij|`` separate local optima by the signs of the couplings; then seeded random
    perturbations. Every start is made positive definite. Returns the starts, their scale and
    the note of ``diagonal_estimate`` (LP or fallback).
    """
    Dd, note = diagonal_estimate(plant, Phi, modes, zeta_floor, M)
    scale = float(np.abs(Dd).max())
    rng = np.random.default_rng(seed)
    n_starts = max(int(n_starts), 1)
    out = []
    if D0 is not None:
        D0 = check_gain_shape(plant, D0)
        check_positive_definite_gain(D0, "starting gain D0")
        out.append(D0 if not par.symmetric else 0.5 * (D0 + D0.T))
    out.append(Dd)
    k = min(par.n_c, par.n_s)
    d = np.sqrt(np.abs(np.diag(Dd)[:k]))
    if par.symmetric:
        off = [(i, j) for i in range(k) for j in range(i + 1, k)]
    else:
        off = [(i, j) for i in range(par.n_c) for j in range(par.n_s) if i != j and i < k and j < k]
    budget = n_starts - len(out) - 1
    if off and budget > 0:
        n_pat = 2 ** len(off)
        if n_pat <= budget:
            pats = [[1 - 2 * ((m >> b) & 1) for b in range(len(off))] for m in range(n_pat)]
        else:
            pats = [list(rng.choice([-1, 1], size=len(off))) for _ in range(budget)]
        for pat in pats:
            cand = Dd.copy()
            for sgn, (i, j) in zip(pat, off):
                cand[i, j] = sgn * 0.4 * d[i] * d[j]
                if par.symmetric:
                    cand[j, i] = cand[i, j]
            out.append(cand)
    while len(out) < n_starts:
        P = rng.standard_normal((par.n_c, par.n_s)) * 0.3 * scale
        if par.symmetric:
            P = 0.5 * (P + P.T)
        out.append(Dd * rng.uniform(0.7, 1.6) + P)
    starts = []
    for cand in out[:n_starts]:
        lam = np.linalg.eigvalsh(0.5 * (cand + cand.T)).min()
        if lam < 0.05 * scale:
            cand = cand + (0.05 * scale - lam) * np.eye(par.n_c)
        starts.append(cand)
    return starts, scale, note


def finish_design(kind: Literal["MFDRF", "LQDRF"], plant: Plant, problem: DRFProblem, z: np.ndarray,
                  outcome: MultistartResult, options: DRFOptions, method: str, info: dict[str, Any],
                  problems: Sequence[DRFProblem] = (), path: Sequence[Any] = ()) -> DRFDesign:
    """The :class:`DRFDesign` of the point ``z`` of ``problem``, with its evidence.

    ``outcome`` carries the solver's message, the winning start, the start summaries, the wall
    time and the counts; ``problems`` are every problem object the solve used (their unstable
    trial points are added up in ``info['unstable_trials']``); ``info['failed_starts']`` counts
    the starts that did not end feasible.
    """
    ev = optimum_evidence(problem, z, active_tol=options.active_tol, n_samples=options.local_samples,
                          seed=options.seed)
    if ev["max_violation"] > 10 * max(options.active_tol, 1e-7):
        raise OptimizationError(
            f"{kind}: the optimum returned by {method} violates its constraints by {ev['max_violation']:.3g} "
            f"(scaled): {outcome.result.message!r}."
        )
    D = problem.gain(z)
    tr = tracked_roots(plant, D, problem.Phi, M=problem.M)
    q = problem.q(z)
    J = None
    if kind == "LQDRF":
        J = index_values(plant, D, problem.Q, problem.R, problem.x0, q)
    rows = np.abs(D).sum(axis=1)
    info = dict(info)
    info["failed_starts"] = len(outcome.failed_starts)
    info["unstable_trials"] = int(sum(pr.unstable_trials for pr in {id(x): x for x in (problem, *problems)}.values()))
    counts = outcome.counts
    return DRFDesign(
        kind=kind,
        D=D,
        objective=problem.natural_objective(z),
        q=q,
        zeta=tr.zeta[problem.modes],
        modes=tuple(int(m) for m in problem.modes),
        roots=plant.per_second(tr.roots[problem.modes]),
        zeta_floor=problem.zeta_floor,
        row_forces=rows,
        gamma=float(rows.max()),
        J=J,
        constraints=ev["constraints"],
        constraint_kinds={c: problem.kinds[c] for c in ev["constraints"]},
        active=ev["active"],
        multipliers=ev["multipliers"],
        max_violation=ev["max_violation"],
        kkt_residual=ev["kkt_residual"],
        local_improvement=ev["local_improvement"],
        local_feasible=ev["local_feasible"],
        local_samples=ev["local_samples"],
        nit=counts["nit"],
        nfev=counts["nfev"],
        njev=counts["njev"],
        wall_time=float(outcome.wall_time),
        start=int(outcome.start),
        starts=outcome.summaries,
        gradient=options.gradient,
        method=method,
        message=str(outcome.result.message),
        time_unit=float(plant.time_unit),
        info=info,
        path=path,
    )
