"""Closed-loop roots assigned to the structure's modes by eigenvector content, not by sorting.

A closed loop (structure plus rate feedback, LQR, LQG, a reduced-model controller, filters...)
has a state whose first ``2n`` entries are the plant state ``x = [q'; q]`` of Eq. (5) and whose
further entries belong to the observer, controller or filters. The damping constraints of
Eqs. (28) and (34) and the tables of closed-loop roots speak of "the root of mode j": this module
says which closed-loop root that is.

Method
------
1. Eigen-decompose ``A_cl`` (``scipy.linalg.eig``, unit-norm right eigenvectors ``v``). Keep the
   roots with ``Im >= 0``: one per complex-conjugate pair, and every real root.
2. For each kept root ``lambda`` take the plant part ``(q', q)`` of ``v`` and its modal
   coordinates ``eta = T q``, ``eta' = T q'`` with ``T = Phi^T M`` when the mass matrix is given
   (exact for mass-normalized modes, also for a rectangular ``Phi``), otherwise ``T = Phi^-1``
   (square ``Phi``) or the pseudo-inverse ``Phi^+`` (rectangular ``Phi``).
3. The energy-like content of open-loop mode ``i`` is ``E_i = |eta'_i|^2 + w_i^2 |eta_i|^2``
   (kinetic plus strain energy of a mass-normalized mode), with ``w_i`` the open-loop frequency
   of mode ``i`` when given (``omega_open``, same time unit as ``A_cl``) and ``|lambda|``
   otherwise. Since ``q' = lambda q`` for every eigenvector of a loop built on Eq. (3), the
   default weighting is the share of the modal displacement amplitudes; it is independent of the
   time unit.
4. The modal content of root ``j`` in mode ``i`` is ``c_ij = f_j E_ij / sum_k E_kj``, with
   ``f_j`` the fraction of the plant part that the columns of ``Phi`` represent (1 for a square
   ``Phi``). It lies in [0, 1]; a root whose plant motion is purely mode ``i`` has content 1
   for ``i`` and 0 elsewhere.
5. The assignment score is ``s_ij = p_j c_ij`` where ``p_j = |x_j|^2 / |v_j|^2`` is the plant
   fraction of the (unit) eigenvector: a root that hardly moves the structure (an observer root
   in ``[x; xhat]`` coordinates, whose plant part is rounding noise with arbitrary modal
   content) scores near zero, and an observer root whose eigenvector also moves the structure
   (``[x; e]`` coordinates) loses to the regulator root of the same mode. ``p_j`` depends on
   how the non-plant states are scaled, so it is used to choose, not reported as content.
6. ``scipy.optimize.linear_sum_assignment`` gives every mode exactly one root, maximizing the
   total score. Roots that are not assigned are "other" roots (observer, controller, filters,
   or structural modes outside ``Phi``). ``content`` reports ``c_ij`` of the assigned roots,
   ``runner_up`` the best score ``s_ij`` of mode ``i`` among the roots not assigned to it
   (compare with ``plant_fraction * content`` to see how clear the choice was).

Real roots (overdamped modes). An overdamped mode has two real roots with the same modal
content. Each real root is a candidate; when one is assigned to mode ``i``, the unassigned real
root with the highest score for mode ``i`` (at least half the assigned one's) is taken as its
partner: the mode's ``omega = sqrt(s1 s2)`` and ``zeta = -(s1 + s2) / (2 omega) >= 1`` then
describe the pair, and the partner is not listed among the other roots. A real root without
partner has ``zeta = -sign(s)`` (1 if stable, -1 if unstable) and ``omega = |s|``.

All quantities are in the time unit of ``A_cl`` (the caller's design unit); nothing here
depends on it.
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np
import scipy.linalg as sla
from numpy.typing import ArrayLike
from scipy.optimize import linear_sum_assignment

from ._checks import as_square, check_count, check_finite, readonly

__all__ = ["ModeTracking", "track_modes", "associate_roots", "damping_ratio"]


def damping_ratio(lam: ArrayLike) -> np.ndarray | float:
    """Damping ratio ``zeta = -Re(lambda) / |lambda|`` of (an array of) roots.

    A root at the origin has ``zeta = 0`` (undamped rigid-body motion); a stable real root has
    ``zeta = 1`` and an unstable one ``zeta < 0``. Unit-free.

    Returns
    -------
    ndarray or float
        An array shaped like ``lam``, a float for a single root.

    Raises
    ------
    ValueError
        ``lam`` is not numeric or holds NaN or inf.

    Examples
    --------
    >>> damping_ratio(-0.6 + 0.8j)
    0.6
    >>> damping_ratio([-2.0, 0.0, 1.0]).tolist()
    [1.0, 0.0, -1.0]
    """
    lam = check_finite(lam, "roots lam", complex_ok=True).astype(complex)
    mag = np.abs(lam)
    with np.errstate(invalid="ignore", divide="ignore"):
        z = np.where(mag > 0, -lam.real / np.where(mag > 0, mag, 1.0), 0.0)
    return z if z.ndim else float(z)


@dataclass(frozen=True)
class ModeTracking:
    """Closed-loop roots assigned to open-loop structural modes.

    Attributes
    ----------
    roots : ndarray of complex, shape (k,)
        The root of each structural mode (column of ``Phi``), ``Im >= 0``, in 1/(time unit of
        ``A_cl``).
    zeta : ndarray, shape (k,)
        Damping ratios ``-Re / |lambda|`` (overdamped pair: ``-(s1 + s2) / (2 sqrt(s1 s2))``).
    omega : ndarray, shape (k,)
        ``|lambda|`` (overdamped pair: ``sqrt(s1 s2)``), same unit as ``roots``.
    content : ndarray, shape (k,)
        Modal content in [0, 1] of each assigned root (see the module docstring); near 1 means
        the root's structural motion is clearly that mode.
    plant_fraction : ndarray, shape (k,)
        Share ``|x|^2 / |v|^2`` of the plant state in each assigned (unit) eigenvector.
    runner_up : ndarray, shape (k,)
        For each mode, the best assignment score among the candidate roots not assigned to it.
    eigvecs : ndarray of complex, shape (N, k)
        Right eigenvectors of the assigned roots (unit norm).
    index : ndarray of int, shape (k,)
        Positions of the assigned roots in ``eigenvalues``.
    other_roots : ndarray of complex
        Roots with ``Im >= 0`` not assigned to a mode (observer, controller, filters, or
        structural modes not in ``Phi``), sorted by ascending magnitude.
    other_index : ndarray of int
        Their positions in ``eigenvalues``.
    partner_index : ndarray of int, shape (k,)
        For an overdamped mode, the position of the second real root; -1 otherwise.
    eigenvalues : ndarray of complex, shape (N,)
        All eigenvalues of ``A_cl`` as computed.
    scores : ndarray, shape (k, n_candidates)
        The assignment scores ``s_ij`` (modes x candidate roots ``candidate_index``).
    candidate_index : ndarray of int
        Positions in ``eigenvalues`` of the candidate roots (``Im >= 0``).

    Every array is read-only. Built by :func:`associate_roots` and :func:`track_modes`.

    Raises
    ------
    ValueError
        The per-mode arrays (``roots`` to ``partner_index``) are not all of one length.
    """

    roots: np.ndarray
    zeta: np.ndarray
    omega: np.ndarray
    content: np.ndarray
    plant_fraction: np.ndarray
    runner_up: np.ndarray
    eigvecs: np.ndarray
    index: np.ndarray
    other_roots: np.ndarray
    other_index: np.ndarray
    partner_index: np.ndarray
    eigenvalues: np.ndarray
    scores: np.ndarray
    candidate_index: np.ndarray

    def __post_init__(self) -> None:
        names = [f.name for f in fields(self)]
        per_mode = ("roots", "zeta", "omega", "content", "plant_fraction", "runner_up", "index", "partner_index")
        sizes = {n: np.size(getattr(self, n)) for n in per_mode}
        if len(set(sizes.values())) > 1:
            raise ValueError(f"the per-mode arrays of a ModeTracking must have one length; got {sizes}.")
        for name, arr in zip(names, readonly(*(getattr(self, n) for n in names))):
            object.__setattr__(self, name, arr)

    @property
    def min_content(self) -> float:
        """Smallest modal content of the assigned roots: a value well below 1 (say < 0.5) flags
        an ambiguous association (strongly coupled or coalescing modes, or a mode badly
        represented by ``Phi``)."""
        return float(np.min(self.content)) if self.content.size else 1.0

    @property
    def n_modes(self) -> int:
        """Number of tracked modes (columns of ``Phi``)."""
        return self.roots.size

    @property
    def is_stable(self) -> bool:
        """True when every eigenvalue of the loop has a negative real part."""
        return bool(np.all(self.eigenvalues.real < 0))


def _modal_transform(Phi: np.ndarray, M: ArrayLike | None) -> tuple:
    n, k = Phi.shape
    if M is not None:
        M = as_square(M, "mass matrix M", n)
        T = Phi.T @ M
        ortho = np.abs(T @ Phi - np.eye(k)).max()
        if ortho > 1e-6:
            raise ValueError(
                f"Phi is not mass-normalized for the given M (|Phi^T M Phi - I| = {ortho:.1e}); "
                "pass the mass-normalized modes of Structure.modes()."
            )
        return T, M
    if k == n:
        cond = np.linalg.cond(Phi)
        if not np.isfinite(cond) or cond > 1e12:
            raise ValueError(f"the modal matrix Phi is singular (condition {cond:.1e}).")
        return np.linalg.inv(Phi), None
    return np.linalg.pinv(Phi), None


def associate_roots(eigenvalues: ArrayLike, eigvecs: ArrayLike, Phi: ArrayLike, n_dof: int | None = None, *,
                    M: ArrayLike | None = None, omega_open: ArrayLike | None = None) -> ModeTracking:
    """Assign given closed-loop eigenpairs to the modes in ``Phi`` (see the module docstring).

    Parameters
    ----------
    eigenvalues : array_like of complex, shape (N,)
    eigvecs : array_like of complex, shape (N, N)
        Right eigenvectors as columns, in the order of ``eigenvalues`` (any order: the result
        does not depend on it).
    Phi : array_like, shape (n, k)
        Open-loop mass-normalized modal matrix (``k <= n`` modes to track).
    n_dof : int, optional
        Number of plant DOF ``n`` (the plant state is the first ``2n`` entries); default
        ``Phi.shape[0]``.
    M : array_like, shape (n, n), optional
        Mass matrix: modal coordinates are then ``Phi^T M q`` (exact for a rectangular ``Phi``).
    omega_open : array_like, shape (k,), optional
        Open-loop frequencies of the modes in the time unit of the eigenvalues, for the
        energy weighting; default ``|lambda|`` of each root.

    Raises
    ------
    ValueError
        Non-finite or inconsistent eigenpairs, ``Phi`` or ``omega_open``; ``n_dof`` < 1;
        fewer candidate roots than modes; a ``Phi`` that is not mass-normalized for ``M``.
    TypeError
        ``n_dof`` is not an integer.
    """
    try:
        lam = np.asarray(eigenvalues, dtype=complex).ravel()
        V = np.asarray(eigvecs, dtype=complex)
    except (TypeError, ValueError):
        raise ValueError("eigenvalues and eigvecs must be numeric arrays.") from None
    if not (np.all(np.isfinite(lam)) and np.all(np.isfinite(V))):
        raise ValueError("the closed-loop eigenvalues or eigenvectors contain NaN or inf.")
    N = lam.size
    if V.shape != (N, N):
        raise ValueError(f"eigvecs must be {N} x {N} for {N} eigenvalues, got {V.shape}.")
    Phi = check_finite(Phi, "modal matrix Phi")
    if Phi.ndim != 2:
        raise ValueError(f"Phi must be a matrix (n x k), got shape {Phi.shape}.")
    n = Phi.shape[0] if n_dof is None else check_count(n_dof, "n_dof", minimum=1)
    k = Phi.shape[1]
    if Phi.shape[0] != n:
        raise ValueError(f"Phi has {Phi.shape[0]} rows but the plant has n_dof = {n} DOF.")
    if k > n or k < 1:
        raise ValueError(f"Phi must have between 1 and n = {n} columns, got {k}.")
    if N < 2 * n:
        raise ValueError(
            f"A_cl has {N} states but the plant state x = [q'; q] alone has 2 n = {2 * n}."
        )
    w_open = None
    if omega_open is not None:
        w_open = check_finite(omega_open, "omega_open").ravel()
        if w_open.size != k:
            raise ValueError(f"omega_open needs one frequency per column of Phi ({k}), got {w_open.size}.")
    T, Mm = _modal_transform(Phi, M)

    cand = np.flatnonzero(lam.imag >= 0)
    if cand.size < k:
        raise ValueError(
            f"only {cand.size} closed-loop roots with Im >= 0 for {k} modes; is A_cl real?"
        )
    Vc = V[:, cand] / np.linalg.norm(V[:, cand], axis=0)
    qd, q = Vc[:n], Vc[n : 2 * n]
    lamc = lam[cand]
    mag = np.abs(lamc)
    wl = np.where(mag > 0, mag, 1.0)
    eta, etad = T @ q, T @ qd
    w = (w_open[:, None] if w_open is not None else wl[None, :]) * np.ones((k, cand.size))
    E = np.abs(etad) ** 2 + w**2 * np.abs(eta) ** 2
    Esum = E.sum(axis=0)
    share = np.divide(E, Esum, out=np.zeros_like(E), where=Esum > 0)
    # fraction of the plant part represented by the columns of Phi
    if Mm is not None:
        tot = np.real(np.einsum("ij,ik,kj->j", qd.conj(), Mm, qd)) + wl**2 * np.real(
            np.einsum("ij,ik,kj->j", q.conj(), Mm, q)
        )
        rep = (np.abs(etad) ** 2).sum(0) + wl**2 * (np.abs(eta) ** 2).sum(0)
    else:
        tot = (np.abs(qd) ** 2).sum(0) + wl**2 * (np.abs(q) ** 2).sum(0)
        rep = (np.abs(Phi @ etad) ** 2).sum(0) + wl**2 * (np.abs(Phi @ eta) ** 2).sum(0)
    f = np.clip(np.divide(rep, tot, out=np.zeros_like(rep), where=tot > 0), 0.0, 1.0)
    p = (np.abs(Vc[: 2 * n]) ** 2).sum(0)
    modal = share * f[None, :]
    scores = modal * p[None, :]

    rows, cols = linear_sum_assignment(scores, maximize=True)
    order = np.argsort(rows)
    cols = cols[order]
    idx = cand[cols]
    roots = lam[idx]
    content = modal[np.arange(k), cols]
    assigned_score = scores[np.arange(k), cols]
    runner = np.zeros(k)
    if cand.size > 1:
        masked = scores.copy()
        masked[np.arange(k), cols] = -np.inf
        runner = masked.max(axis=1)
    zeta = damping_ratio(roots).astype(float).reshape(-1)
    omega = np.abs(roots)

    # overdamped pairs: give each assigned real root its best unassigned real partner
    partner = -np.ones(k, dtype=int)
    used = set(cols.tolist())
    real_c = [c for c in range(cand.size) if lamc[c].imag == 0]
    for i in np.argsort(-assigned_score):
        c = cols[i]
        if lamc[c].imag != 0:
            continue
        free = [r for r in real_c if r not in used]
        if not free:
            continue
        best = max(free, key=lambda r: scores[i, r])
        if scores[i, best] >= 0.5 * assigned_score[i] and scores[i, best] > 0:
            used.add(best)
            partner[i] = cand[best]
            s1, s2 = lamc[c].real, lamc[best].real
            if s1 * s2 > 0:
                omega[i] = np.sqrt(s1 * s2)
                zeta[i] = -(s1 + s2) / (2 * omega[i])

    other = np.array([cand[c] for c in range(cand.size) if c not in used], dtype=int)
    if other.size:
        other = other[np.argsort(np.abs(lam[other]), kind="stable")]
    return ModeTracking(
        roots=roots,
        zeta=zeta,
        omega=omega,
        content=content,
        plant_fraction=p[cols],
        runner_up=runner,
        eigvecs=V[:, idx],
        index=idx,
        other_roots=lam[other] if other.size else np.zeros(0, complex),
        other_index=other,
        partner_index=partner,
        eigenvalues=lam,
        scores=scores,
        candidate_index=cand,
    )


def track_modes(A_cl: ArrayLike, Phi: ArrayLike, n_dof: int | None = None, *, M: ArrayLike | None = None,
                omega_open: ArrayLike | None = None) -> ModeTracking:
    """Closed-loop root of each open-loop structural mode, by eigenvector content.

    Parameters
    ----------
    A_cl : array_like, shape (N, N)
        Closed-loop matrix whose first ``2n`` states are the plant state ``x = [q'; q]``
        (Eq. 5); further states belong to observers, controllers or filters (e.g. ``A_bar`` of
        Eq. 15 or ``A_E`` of Eq. 21). Any time unit.
    Phi : array_like, shape (n, k)
        Open-loop mass-normalized modal matrix (``Structure.modes().Phi``), all ``n`` modes or
        the first ``k`` to track.
    n_dof : int, optional
        Number of plant DOF ``n``; default ``Phi.shape[0]``.
    M : array_like, optional
        Mass matrix, for exact modal coordinates ``Phi^T M q`` (recommended with a rectangular
        ``Phi``).
    omega_open : array_like, optional
        Open-loop frequencies of the modes in the time unit of ``A_cl`` (energy weighting).

    Returns
    -------
    ModeTracking
        ``roots[i]`` is the root of mode ``i``; check ``min_content`` for ambiguity.

    Raises
    ------
    ValueError
        Non-square or non-finite ``A_cl``, ``Phi`` inconsistent with ``n_dof`` or ``A_cl``.
    TypeError
        ``n_dof`` is not an integer.

    Examples
    --------
    Two uncoupled unit masses on springs of 1 and 4 lb/in., damped by rate feedback
    ``u = -diag(0.2, 0.8) v``: each root goes to its mode, whatever order ``eig`` returns them
    in, with ``zeta_i = d_i / (2 omega_i)``.

    >>> from ssclib.core import Structure, feedback, plant
    >>> s = Structure(np.eye(2), np.diag([1.0, 4.0]), ("w1", "w2"))
    >>> p = plant(s, ["w1", "w2"], ["w1", "w2"])
    >>> tr = track_modes(feedback(p, np.diag([0.2, 0.8])).A, s.modes().Phi)
    >>> tr.omega.round(6).tolist(), tr.zeta.round(6).tolist(), round(tr.min_content, 6)
    ([1.0, 2.0], [0.1, 0.2], 1.0)
    """
    A_cl = as_square(A_cl, "closed-loop matrix A_cl")
    lam, V = sla.eig(A_cl)
    return associate_roots(lam, V, Phi, n_dof, M=M, omega_open=omega_open)
