"""Linear quadratic regulator, alpha-shift Kalman filter and the LQG loops (Eqs. 9-24).

* :func:`lqr`: ``F = R^-1 B^T S`` (Eq. 13) with ``S`` from the algebraic Riccati equation, the
  optimum of Eq. (9) being ``x0^T S x0`` (Eq. 10).
* :func:`kalman_alpha_shift`: the observer gain ``K`` of Eq. (11) of a Kalman filter whose poles
  all lie left of ``-alpha`` (prescribed stability margin, "alpha shift").
* :func:`lqg_full_matrices`: ``A_bar`` and ``Q_bar`` of Eqs. (15) and (19) in ``[x; e]``
  coordinates, for the index of Eqs. (17)-(18) from ``[x0; x0]`` (:func:`lqg_full_x0`).
* :func:`reduced_lqg_matrices`: ``A_E`` and ``Q_E`` of Eqs. (21) and (24): the full plant with
  the controller designed on the reduced model, in ``[x; xhat_R]`` coordinates, for the index
  of Eqs. (22)-(23) from ``[x0; 0]`` (:func:`reduced_lqg_x0`).
* :func:`kalman_alpha_for_ratio`: the alpha shift of the paper's rule, a filter ``ratio``
  (three) times faster than the regulator (Sec. III).
* :func:`select_control_weight`: the scalar ``r`` of ``R = r I`` that just achieves a damping
  ratio in the tracked modes (the paper's rule for ``R``).

Every function takes the plant as a :class:`ssclib.core.statespace.Plant`, a python-control
``StateSpace`` or a tuple ``(A, B, C)``; the loops are closed by :func:`ssclib.core.closedloop.feedback`.

Units: every function is unit-agnostic; pass the plant and the weights in the design time unit
(for the paper, the "cs" of :data:`ssclib.core.statespace.TIME_UNIT_CS`, where ``Q = I`` and
``R = 0.22 I``). Poles come out per that time unit
(:meth:`ssclib.core.statespace.Plant.per_second` converts them).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
from numpy.typing import ArrayLike
from scipy.optimize import brentq

from ..core._checks import (
    check_in_range,
    as_matrix,
    as_square,
    check_callable,
    check_count,
    check_finite,
    check_nonnegative,
    check_positive,
    check_positive_definite,
    check_positive_semidefinite,
    check_real,
    readonly,
)
from ..core.closedloop import Controller, feedback, system_matrices
from ._validate import SystemLike, check_interval

__all__ = [
    "LQRResult",
    "KalmanResult",
    "lqr",
    "kalman_alpha_shift",
    "kalman_alpha_for_ratio",
    "lqg_full_matrices",
    "lqg_full_x0",
    "observer_controller",
    "reduced_lqg_matrices",
    "reduced_lqg_x0",
    "WeightSelection",
    "select_control_weight",
]


@dataclass(frozen=True)
class LQRResult:
    """Regulator of Eqs. (9)-(13).

    Attributes
    ----------
    F : ndarray, shape (n_c, N)
        Gain of ``u = -F x`` (Eq. 13).
    S : ndarray, shape (N, N)
        Riccati solution; ``x0^T S x0`` is the optimal index (Eq. 10).
    poles : ndarray
        Eigenvalues of ``A - B F`` (per time unit of ``A``).

    The arrays are read-only.
    """

    F: np.ndarray
    S: np.ndarray
    poles: np.ndarray

    def __post_init__(self):
        for name, arr in zip(("F", "S", "poles"), readonly(self.F, self.S, self.poles)):
            object.__setattr__(self, name, arr)


@dataclass(frozen=True)
class KalmanResult:
    """Observer of Eq. (11) from the alpha-shifted filter Riccati equation.

    Attributes
    ----------
    K : ndarray, shape (N, n_s)
        Observer gain ``K = Pe C^T V^-1``.
    Pe : ndarray, shape (N, N)
        Solution of the shifted filter Riccati equation.
    poles : ndarray
        Eigenvalues of ``A - K C``; all have real part ``< -alpha``.
    alpha : float
        The prescribed stability margin.

    The arrays are read-only.
    """

    K: np.ndarray
    Pe: np.ndarray
    poles: np.ndarray
    alpha: float

    def __post_init__(self):
        for name, arr in zip(("K", "Pe", "poles"), readonly(self.K, self.Pe, self.poles)):
            object.__setattr__(self, name, arr)


def _uncontrollable_modes(A, B, tol=1e-9):
    """Eigenvalues with Re >= 0 that fail the PBH rank test for (A, B)."""
    N = A.shape[0]
    bad = []
    scale = max(np.abs(A).max(), np.abs(B).max(), 1.0)
    for lam in np.linalg.eigvals(A):
        if lam.real < -tol * scale:
            continue
        s = np.linalg.svd(np.hstack([A - lam * np.eye(N), B]), compute_uv=False)
        if s[-1] < tol * scale * max(1, N):
            bad.append(lam)
    return np.array(bad)


def _unobservable_axis_modes(A, Q, tol=1e-9):
    """Imaginary-axis eigenvalues of A that the weight Q does not see (no stabilizing ARE
    solution then exists)."""
    N = A.shape[0]
    w, U = np.linalg.eigh(Q)
    Qh = (U * np.sqrt(np.clip(w, 0, None))) @ U.T
    scale = max(np.abs(A).max(), np.abs(Qh).max(), 1.0)
    bad = []
    for lam in np.linalg.eigvals(A):
        if abs(lam.real) > tol * scale:
            continue
        s = np.linalg.svd(np.vstack([A - lam * np.eye(N), Qh]), compute_uv=False)
        if s[-1] < tol * scale * max(1, N):
            bad.append(lam)
    return np.array(bad)


def _solve_are(A, B, Q, R, what):
    """Stabilizing solution of A^T S + S A - S B R^-1 B^T S + Q = 0 with clear failures."""
    bad = _uncontrollable_modes(A, B)
    if bad.size:
        raise ValueError(
            f"{what}: not stabilizable, {bad.size} unstable or undamped mode(s) cannot be moved "
            f"(e.g. {complex(bad[0]):.4g}); add actuators/sensors that reach them."
        )
    bad = _unobservable_axis_modes(A, Q)
    if bad.size:
        raise ValueError(
            f"{what}: the weight does not see {bad.size} undamped mode(s) (e.g. "
            f"{complex(bad[0]):.4g}), so no stabilizing Riccati solution exists; weight them."
        )
    try:
        S = sla.solve_continuous_are(A, B, Q, R)
    except (np.linalg.LinAlgError, ValueError) as exc:
        raise ValueError(f"{what}: the Riccati equation could not be solved ({exc}).") from None
    S = 0.5 * (S + S.T)
    resid = A.T @ S + S @ A - S @ B @ np.linalg.solve(R, B.T @ S) + Q
    scale = max(np.abs(S).max() * np.abs(A).max(), np.abs(Q).max(), 1e-300)
    if not np.all(np.isfinite(S)) or np.abs(resid).max() > 1e-6 * scale:
        raise ValueError(f"{what}: the Riccati solution is inaccurate (residual {np.abs(resid).max():.1e}).")
    return S


def _plant(plant, need_C=True):
    """Validated ``(A, B, C)`` of a Plant, a python-control StateSpace or a tuple ``(A, B, C)``
    (``(A, B)`` where ``C`` is not needed)."""
    if not need_C and isinstance(plant, tuple) and len(plant) == 2:
        plant = (*plant, np.zeros((0, np.shape(plant[0])[0])))
    A, B, C = system_matrices(plant)
    A = as_square(A, "plant A")
    N = A.shape[0]
    if N == 0:
        raise ValueError("plant A has no states (it is 0 x 0); the plant needs at least one state.")
    B = as_matrix(B, "plant B", N)
    C = as_matrix(C, "plant C", None, N) if need_C else None
    return A, B, C


def lqr(plant: SystemLike, Q: ArrayLike, R: ArrayLike) -> LQRResult:
    """Steady-state LQ regulator minimizing Eq. (9): ``F = R^-1 B^T S`` (Eq. 13).

    Parameters
    ----------
    plant : Plant, control.StateSpace or tuple (A, B) / (A, B, C)
        Plant (Eqs. 3-4) in the design time unit (its ``C`` is not used).
    Q : (N, N) symmetric positive semidefinite
    R : (n_c, n_c) symmetric positive definite
        Weights of Eq. (9), in the plant's time unit.

    Returns
    -------
    LQRResult
        ``F``, ``S`` (``J_min = x0^T S x0``, Eq. 10) and the regulator poles.

    Raises
    ------
    ValueError
        Shapes, NaN, weights that are not symmetric PSD/PD, a plant that is not stabilizable or
        undamped modes the weight does not see.

    Examples
    --------
    A unit mass on a unit spring with ``Q = I``, ``R = 1``: the gain has the closed form
    ``F = [sqrt(2 sqrt(2) - 1), sqrt(2) - 1]``, the same as ``control.lqr``.

    >>> import numpy as np
    >>> A = np.array([[0.0, -1.0], [1.0, 0.0]]); B = np.array([[1.0], [0.0]])
    >>> F = lqr((A, B), np.eye(2), np.eye(1)).F
    >>> np.allclose(F, [[np.sqrt(2 * np.sqrt(2) - 1), np.sqrt(2) - 1]])
    True
    """
    A, B, _ = _plant(plant, need_C=False)
    N = A.shape[0]
    Q = check_positive_semidefinite(as_square(Q, "state weight Q", N), "state weight Q")
    R = check_positive_definite(as_square(R, "control weight R", B.shape[1]), "control weight R")
    if B.shape[1] == 0:
        raise ValueError("LQR: the plant has no inputs (B has zero columns); add actuators.")
    S = _solve_are(A, B, Q, R, "LQR")
    F = np.linalg.solve(R, B.T @ S)
    poles = np.linalg.eigvals(feedback((A, B, np.zeros((0, N))), F, state=True).A)
    if poles.real.max() >= 0:
        raise ValueError(f"LQR: the regulator is not stabilizing (pole {poles[np.argmax(poles.real)]:.4g}).")
    return LQRResult(F, S, poles)


def kalman_alpha_shift(plant: SystemLike, W: ArrayLike, V: ArrayLike, alpha: float = 0.0) -> KalmanResult:
    """Kalman filter gain of Eq. (11) with every filter pole left of ``-alpha``.

    The filter Riccati equation is solved for the shifted plant ``A + alpha I`` (the dual
    problem: ``solve_continuous_are((A + alpha I)^T, C^T, W, V)``), ``K = Pe C^T V^-1``.
    ``A + alpha I - K C`` is then stable, so ``A - K C`` has its poles left of ``-alpha``.

    Parameters
    ----------
    plant : Plant, control.StateSpace or tuple (A, B, C)
        Plant and sensors (design time unit; its ``B`` is not used).
    W : (N, N) symmetric PSD
        Process-noise intensity (noise ``w_1`` entering every state, Eq. 2).
    V : (n_s, n_s) symmetric PD
        Measurement-noise intensity.
    alpha : float >= 0
        Prescribed stability margin, per time unit of the plant.

    Raises
    ------
    ValueError
        Shapes, NaN, ``alpha`` negative or not finite, noise matrices not PSD/PD, no sensors,
        an undetectable shifted plant.
    """
    A, _, C = _plant(plant)
    N = A.shape[0]
    if C.shape[0] == 0:
        raise ValueError("Kalman filter: the plant has no sensors (C has zero rows); add sensors.")
    W = check_positive_semidefinite(as_square(W, "process noise W", N), "process noise W")
    V = check_positive_definite(as_square(V, "measurement noise V", C.shape[0]), "measurement noise V")
    alpha = check_nonnegative(alpha, "the stability margin alpha")
    As = A + alpha * np.eye(N)
    Pe = _solve_are(As.T, C.T, W, V, f"Kalman filter (alpha = {alpha:g})")
    K = Pe @ C.T @ np.linalg.inv(V)
    poles = np.linalg.eigvals(A - K @ C)
    worst = poles.real.max()
    if worst >= -alpha:
        raise ValueError(
            f"Kalman filter: a pole at real part {worst:.4g} is not left of -alpha = {-alpha:.4g}."
        )
    return KalmanResult(K, Pe, poles, alpha)


def kalman_alpha_for_ratio(plant: SystemLike, W: ArrayLike, V: ArrayLike, regulator_fastest: float,
                           ratio: float = 3.0, *, slowest: Callable[[np.ndarray], float] | None = None,
                           bracket: tuple[float, float] = (1e-3, 1.0),
                           widen_to: tuple[float, float] | None = None, xtol: float = 1e-12) -> float:
    """The alpha shift of the paper's rule: the filter ``ratio`` times faster than the regulator.

    Sec. III: the real parts of the filter poles about three times those of the regulator. Solved
    by ``scipy.optimize.brentq`` for ``alpha`` such that the slowest real part of the filter
    ``A - K(alpha) C`` (:func:`kalman_alpha_shift`) is ``ratio`` times ``regulator_fastest``.

    Parameters
    ----------
    plant : Plant, control.StateSpace or tuple (A, B, C)
    W, V : ndarray
        Noise intensities, as :func:`kalman_alpha_shift`.
    regulator_fastest : float
        The fastest (most negative) real part of the regulator's poles, < 0, per time unit.
    ratio : float
        The factor, > 0.
    slowest : callable, optional
        ``slowest(A_f)``: the real part that counts of the filter matrix ``A_f`` (for example
        that of the tracked structural roots); default its largest eigenvalue real part.
    bracket : (float, float)
        Interval of ``alpha`` (per time unit) searched.
    widen_to : (float, float), optional
        Outer limits ``0 < low <= bracket[0] < bracket[1] <= high``: when ``bracket`` holds no
        solution, the end on the side of the solution moves geometrically (each step by a
        factor of 10) until the solution is bracketed, the limit is reached or the filter's
        Riccati equation can no longer be solved accurately. Default: no widening.
    xtol : float
        Absolute tolerance of ``alpha`` (``brentq``).

    Raises
    ------
    ValueError
        No ``alpha`` in ``bracket`` (widened to ``widen_to``) meets the ratio: the message gives
        the ratio reached at both ends; ``regulator_fastest`` not < 0; bad input of
        :func:`kalman_alpha_shift`.

    Examples
    --------
    One undamped mode measured in velocity, little process noise: the filter's real parts sit
    near ``-2 alpha``, so a regulator at ``-0.1`` asks for ``alpha`` of about 0.15.

    >>> A = np.array([[0.0, -1.0], [1.0, 0.0]]); C = np.array([[1.0, 0.0]]); W = 1e-6 * np.eye(2)
    >>> a = kalman_alpha_for_ratio((A, np.zeros((2, 1)), C), W, np.eye(1), -0.1, 3.0)
    >>> K = kalman_alpha_shift((A, np.zeros((2, 1)), C), W, np.eye(1), a).K
    >>> round(float(np.linalg.eigvals(A - K @ C).real.max()), 9)
    -0.3
    """
    fastest = check_real(regulator_fastest, "regulator_fastest")
    if not fastest < 0:
        raise ValueError(f"regulator_fastest must be a real part < 0, got {regulator_fastest!r}.")
    ratio = check_positive(ratio, "ratio")
    lo, hi = check_interval(bracket, "bracket (alpha per time unit)", 0.0)
    A, _, C = _plant(plant)
    slowest = check_callable(slowest, "slowest", optional=True)
    rp = slowest if slowest is not None else (lambda A_f: float(np.linalg.eigvals(A_f).real.max()))

    xtol = check_positive(xtol, "xtol")
    w_lo, w_hi = widen_limits(widen_to, lo, hi, "widen_to (alpha per time unit)")

    def excess(alpha):
        K = kalman_alpha_shift(plant, W, V, alpha).K
        return float(rp(A - K @ C)) / fastest - ratio

    e_lo, e_hi = excess(lo), excess(hi)
    step = 10.0
    why = ""
    while not (e_lo < 0 < e_hi):
        try:
            if e_hi <= 0 and hi < w_hi:  # too slow at the top: a larger alpha
                nxt = min(hi * step, w_hi)
                e_nxt = excess(nxt)
                lo, e_lo, hi, e_hi = hi, e_hi, nxt, e_nxt
                continue
            if e_lo >= 0 and lo > w_lo:  # too fast already at the bottom: a smaller alpha
                nxt = max(lo / step, w_lo)
                e_nxt = excess(nxt)
                hi, e_hi, lo, e_lo = lo, e_lo, nxt, e_nxt
                continue
        except ValueError as exc:  # the filter cannot be computed beyond: the widening ends here
            why = f"; widening stopped at alpha = {nxt:.3g}: {str(exc).rstrip('.')}"
        raise ValueError(f"no alpha shift in [{lo:.3g}, {hi:.3g}] gives a filter {ratio:g} times faster "
                         f"than the regulator (it is {e_lo + ratio:.3g} times at alpha = {lo:.3g} and "
                         f"{e_hi + ratio:.3g} at {hi:.3g}){why}; widen the bracket or check that the "
                         "sensors see the modes.")
    return float(brentq(excess, lo, hi, xtol=xtol, rtol=4 * np.finfo(float).eps))


def lqg_full_matrices(plant: SystemLike, F: ArrayLike, K: ArrayLike, Q: ArrayLike,
                      R: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """``A_bar`` (Eq. 15) and ``Q_bar`` (Eq. 19) of the LQG loop in ``[x; e]``, ``e = x - xhat``.

    With ``u = -F xhat = -F (x - e)``: the state feedback ``[F, -F]`` of the plant augmented by
    the estimation error, whose dynamics ``e' = (A - K C) e`` the control does not reach
    (:func:`ssclib.core.closedloop.feedback`)::

        A_bar = [[A - B F, B F], [0, A - K C]]
        Q_bar = [[Q + F^T R F, -F^T R F], [-F^T R F, F^T R F]]

    The index of Eq. (17) is ``quadratic_index(A_bar, Q_bar, lqg_full_x0(x0))``.

    Parameters
    ----------
    plant : Plant, control.StateSpace or tuple (A, B, C)
        The plant the filter and the regulator were designed on (design time unit).
    F, K : ndarray
        Regulator gain (``n_c x N``, :func:`lqr`) and observer gain (``N x n_s``,
        :func:`kalman_alpha_shift`).
    Q, R : ndarray
        The weights of Eq. (9).
    """
    A, B, C = _plant(plant)
    N = A.shape[0]
    F = as_matrix(F, "regulator gain F", B.shape[1], N)
    K = as_matrix(K, "observer gain K", N, C.shape[0])
    Q = check_positive_semidefinite(as_square(Q, "state weight Q", N), "state weight Q")
    R = check_positive_semidefinite(as_square(R, "control weight R", B.shape[1]), "control weight R")
    Z = np.zeros((N, N))
    A_aug = np.block([[A, Z], [Z, A - K @ C]])
    B_aug = np.vstack([B, np.zeros_like(B)])
    A_bar = feedback((A_aug, B_aug, np.zeros((0, 2 * N))), np.hstack([F, -F]), state=True).A
    FRF = F.T @ R @ F
    Q_bar = np.block([[Q + FRF, -FRF], [-FRF, FRF]])
    return A_bar, 0.5 * (Q_bar + Q_bar.T)


def _initial_states(x0) -> np.ndarray:
    """``x0`` as a finite, non-empty vector or matrix of columns."""
    x0 = check_finite(x0, "initial conditions x0")
    if x0.ndim not in (1, 2) or x0.shape[0] == 0:
        raise ValueError(f"initial conditions x0 must be a non-empty vector or a matrix of columns, got shape "
                         f"{x0.shape}.")
    return x0


def lqg_full_x0(x0: ArrayLike) -> np.ndarray:
    """``[x0; x0]``: the augmented initial state of Eq. (17) (estimate ``xhat(0) = 0``, so
    ``e(0) = x0``); columns of a matrix are handled one by one.

    Raises
    ------
    ValueError
        ``x0`` is empty, not a vector or a matrix, or not finite.

    Examples
    --------
    >>> lqg_full_x0([1.0, 2.0])
    array([1., 2., 1., 2.])
    """
    x0 = _initial_states(x0)
    return np.concatenate([x0, x0], axis=0)


def observer_controller(reduced_plant: SystemLike, F_R: ArrayLike, K_R: ArrayLike) -> Controller:
    """The controller of Eqs. (11)-(12) as a system: ``xc' = A_c xc + K_R y``, ``u = -F_R xc``.

    ``A_c = A_R - K_R C_R - B_R F_R`` (Eq. 41's ``A~_R``); its state is the estimate
    ``xhat_R``. Under negative feedback (:func:`ssclib.core.closedloop.feedback`) the plant input
    is ``u = -F_R xhat_R`` (Eq. 12).

    Parameters
    ----------
    reduced_plant : Plant, control.StateSpace or tuple (A_R, B_R, C_R)
        The model the controller was designed on.
    F_R, K_R : ndarray
        Its regulator and observer gains.

    Returns
    -------
    ssclib.core.closedloop.Controller
        ``A = A_c``, ``B = K_R``, ``C = F_R``, ``D = 0``.
    """
    A_R, B_R, C_R = _plant(reduced_plant)
    nR = A_R.shape[0]
    F_R = as_matrix(F_R, "regulator gain F_R", B_R.shape[1], nR)
    K_R = as_matrix(K_R, "observer gain K_R", nR, C_R.shape[0])
    return Controller(A_R - K_R @ C_R - B_R @ F_R, K_R, F_R, np.zeros((B_R.shape[1], C_R.shape[0])))


def reduced_lqg_matrices(plant: SystemLike, reduced_plant: SystemLike, F_R: ArrayLike, K_R: ArrayLike,
                         Q: ArrayLike, R: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """``A_E`` (Eq. 21) and ``Q_E`` (Eq. 24): full plant with the reduced-model LQG controller.

    In ``[x; xhat_R]``::

        A_E = [[A, -B F_R], [K_R C, A_R - K_R C_R - B_R F_R]]
        Q_E = [[Q, 0], [0, F_R^T R F_R]]

    ``C`` is the full plant's sensor matrix (the controller sees the real measurements) and
    ``C_R`` the reduced model's. ``Q`` weighs the full state (``N x N``). The index of Eq. (22)
    is ``quadratic_index(A_E, Q_E, reduced_lqg_x0(x0, A_R.shape[0]))``.

    Parameters
    ----------
    plant : Plant, control.StateSpace or tuple (A, B, C)
        The full plant (design time unit).
    reduced_plant : Plant, control.StateSpace or tuple (A_R, B_R, C_R)
        The reduced model the controller was designed on (same actuators and sensors).
    F_R, K_R : ndarray
        Its regulator and observer gains.
    Q, R : ndarray
        Weights of Eq. (9) on the full state and the control.
    """
    A, B, C = _plant(plant)
    N = A.shape[0]
    ctrl = observer_controller(reduced_plant, F_R, K_R)
    _, B_R, C_R = _plant(reduced_plant)
    if B_R.shape[1] != B.shape[1]:
        raise ValueError(f"B_R has {B_R.shape[1]} actuators but B has {B.shape[1]}.")
    if C_R.shape[0] != C.shape[0]:
        raise ValueError(f"C_R has {C_R.shape[0]} sensors but C has {C.shape[0]}.")
    Q = check_positive_semidefinite(as_square(Q, "state weight Q", N), "state weight Q")
    R = check_positive_semidefinite(as_square(R, "control weight R", B.shape[1]), "control weight R")
    A_E = feedback((A, B, C), ctrl).A
    F_R = ctrl.C
    nR = ctrl.A.shape[0]
    Q_E = np.zeros((N + nR, N + nR))
    Q_E[:N, :N] = Q
    Q_E[N:, N:] = F_R.T @ R @ F_R
    return A_E, 0.5 * (Q_E + Q_E.T)


def reduced_lqg_x0(x0: ArrayLike, n_controller_states: int) -> np.ndarray:
    """``[x0; 0]``: the initial state of Eq. (22) (estimate ``xhat_R(0) = 0``).

    Raises
    ------
    TypeError
        ``n_controller_states`` is not an integer (``2.7`` is refused, not truncated).
    ValueError
        ``n_controller_states`` is negative; ``x0`` is empty, not a vector or a matrix, or not
        finite.

    Examples
    --------
    >>> reduced_lqg_x0([1.0, 2.0], 2)
    array([1., 2., 0., 0.])
    """
    x0 = _initial_states(x0)
    n = check_count(n_controller_states, "n_controller_states", 0)
    zeros = np.zeros((n,) + x0.shape[1:])
    return np.concatenate([x0, zeros], axis=0)


# -- the paper's rule for the control weight (Sec. III) and the widening of a rule's bracket

def widen_limits(widen_to: tuple[float, float] | None, lo: float, hi: float, name: str) -> tuple[float, float]:
    """The outer limits of a geometric widening of ``[lo, hi]`` (none: ``(lo, hi)``)."""
    if widen_to is None:
        return lo, hi
    w_lo, w_hi = check_interval(widen_to, name, 0.0)
    if not (0 < w_lo <= lo and hi <= w_hi):
        raise ValueError(f"{name} must satisfy 0 < low <= {lo:g} and {hi:g} <= high, got {widen_to!r}.")
    return w_lo, w_hi


@dataclass(frozen=True)
class WeightSelection:
    """Result of :func:`select_control_weight`.

    Attributes
    ----------
    r : float
        The weight (``R = r I``) at which ``min(zeta) = target``.
    zeta : ndarray
        Damping ratios returned by the design function at ``r``.
    target : float
    evaluations : int
        Number of design evaluations.
    r_bounds : (float, float)
        The interval that held the answer (``r_bounds`` or, widened, a later one).
    """

    r: float
    zeta: np.ndarray
    target: float
    evaluations: int
    r_bounds: tuple = ()

    @property
    def min_zeta(self) -> float:
        return float(np.min(self.zeta))


def select_control_weight(design_fn: Callable[[float], ArrayLike], target_zeta: float,
                          r_bounds: tuple[float, float] = (1e-4, 1e4), n_grid: int = 17,
                          xtol: float = 1e-10, *, widen_to: tuple[float, float] | None = None) -> WeightSelection:
    """Largest ``r`` (``R = r I``) at which the least damped tracked mode just has ``target_zeta``.

    The paper's rule: "R selected to just achieve 3% damping in the first six modes". More
    control weight ``r`` means less control and less damping, so the answer is the largest
    ``r`` with ``min(zeta(r)) >= target``. The function scans a geometric grid of ``n_grid``
    values from ``r_max`` down for the first one that meets the target, then refines the root of
    ``min(zeta(r)) - target`` by ``scipy.optimize.brentq`` in ``log r`` between it and the grid
    point above.

    Parameters
    ----------
    design_fn : callable
        ``r -> damping ratios`` of the tracked modes (e.g. the first ``n_m`` entries of
        :func:`ssclib.core.tracking.track_modes` ``.zeta`` of the designed loop). Structure independent.
    target_zeta : float
        Required smallest damping ratio (e.g. 0.03), in (0, 1).
    r_bounds : (float, float)
        Search interval ``0 < r_min < r_max``.
    n_grid : int
        Grid points of the initial scan (>= 2).
    xtol : float
        Tolerance on ``log r``.
    widen_to : (float, float), optional
        Outer limits ``0 < low <= r_min < r_max <= high``: when the interval holds no answer,
        it moves geometrically (each step by the factor ``r_max / r_min``, toward larger ``r``
        when the target is met already at ``r_max``, toward smaller ``r`` when it is not met at
        ``r_min``) until it does or the limit is reached; the interval that held the answer is
        :attr:`WeightSelection.r_bounds`. Default: no widening.

    Raises
    ------
    TypeError
        ``design_fn`` is not callable or returns something that is not numbers; ``n_grid`` is
        not an integer; a bound, ``target_zeta`` or ``xtol`` is not a real number.
    ValueError
        Bad bounds, a target outside (0, 1), ``n_grid < 2``, ``xtol <= 0``, a design function
        that returns NaN, or no bracket: the message reports the smallest damping reached at
        both ends of the interval and which way to widen it.

    Examples
    --------
    A damping that falls with ``r`` as ``0.1 / sqrt(r)`` reaches 0.05 at ``r = 4``:

    >>> sel = select_control_weight(lambda r: [0.1 / np.sqrt(r)], 0.05, r_bounds=(0.01, 100.0))
    >>> round(sel.r, 6), round(sel.min_zeta, 6)
    (4.0, 0.05)
    """
    check_callable(design_fn, "design_fn")
    r_lo, r_hi = check_interval(r_bounds, "r_bounds")
    if not r_lo > 0:
        raise ValueError(f"r_bounds must satisfy 0 < r_min < r_max, got {r_bounds!r}.")
    target = check_in_range(target_zeta, "target_zeta", 0.0, 1.0, low_open=True, high_open=True)
    n_grid = check_count(n_grid, "n_grid", 2)
    xtol = check_positive(xtol, "xtol")
    count = [0]
    cache = {}

    def g(logr):
        if logr not in cache:
            count[0] += 1
            out = design_fn(float(np.exp(logr)))
            try:
                z = np.asarray(out, dtype=float).ravel()
            except (TypeError, ValueError):
                raise TypeError(f"design_fn must return damping ratios (numbers), got {type(out).__name__} "
                                f"at r = {np.exp(logr):.4g}.") from None
            if z.size == 0 or not np.all(np.isfinite(z)):
                raise ValueError(f"design_fn returned no or non-finite damping ratios at r = {np.exp(logr):.4g}.")
            cache[logr] = z
        return cache[logr].min() - target

    w_lo, w_hi = widen_limits(widen_to, r_lo, r_hi, "widen_to (control weight r)")
    step = r_hi / r_lo
    while True:
        grid = np.linspace(np.log(r_hi), np.log(r_lo), n_grid)
        prev = None
        for lr in grid:
            if g(lr) >= 0:
                if prev is None:
                    break
                root = brentq(g, lr, prev, xtol=xtol)
                g(root)
                return WeightSelection(float(np.exp(root)), cache[root], target, count[0], (r_lo, r_hi))
            prev = lr
        if prev is None:  # met already at r_max
            if r_hi >= w_hi:
                raise ValueError(
                    f"the target damping {target:g} is met already at r_max = {r_hi:.4g} "
                    f"(min zeta {cache[grid[0]].min():.4g}); increase r_max."
                )
            r_lo, r_hi = r_hi, min(r_hi * step, w_hi)
        else:
            if r_lo <= w_lo:
                raise ValueError(
                    f"the target damping {target:g} is not reached in r in [{r_lo:.4g}, {r_hi:.4g}]: min zeta "
                    f"is {cache[grid[0]].min():.4g} at r_max and {cache[grid[-1]].min():.4g} at r_min; "
                    "decrease r_min or check that the actuators reach the modes."
                )
            r_lo, r_hi = max(r_lo / step, w_lo), r_lo
