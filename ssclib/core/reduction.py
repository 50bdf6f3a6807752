"""The reduced model of Eqs. (6)-(8): a subset of physical DOF and as many lowest modes.

The paper's controller is designed on a model that keeps ``n_R`` physical DOF ``q_R`` (not the
modal amplitudes) and the lowest ``n_R`` undamped modes. :func:`reduce_model` builds
``m_R^-1 c_R``, ``m_R^-1 k_R`` and ``m_R^-1 U_R`` from the partition ``Phi_R`` of the mass-normalized
modal matrix; the result is exact in the retained modes at the retained DOF.
:func:`reduced_stiffness` is the stiffness ``k_R`` consistent with it (the energy weight of
Eq. 36 on the reduced model) and :func:`retained_stiffness` two alternatives taken from the full
``k`` (partition, Guyan condensation).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ._checks import (
    as_square,
    as_vector,
    check_count,
    check_labels,
    readonly,
)
from .structure import Structure

__all__ = [
    "ReducedModel",
    "reduce_model",
    "reduced_stiffness",
    "retained_stiffness",
]


@dataclass(frozen=True)
class ReducedModel:
    """Reduced model of Eqs. (6)-(8): a subset of physical DOF and as many modes.

    Attributes
    ----------
    dof_labels : tuple of str
        The retained physical degrees of freedom (``q_R``).
    MinvC, MinvK : ndarray
        ``m_R^-1 c_R`` (Eq. 6) and ``m_R^-1 k_R`` (Eq. 7).
    Phi_R : ndarray
        Retained rows and columns of the mass-normalized modal matrix.
    omega, zeta : ndarray
        Frequencies (rad/s) and damping ratios of the retained modes.

    The arrays are read-only. Built by :func:`reduce_model`.

    Raises
    ------
    ValueError
        The arrays are not finite or not of the sizes ``n_R`` of ``dof_labels`` (square
        ``n_R x n_R`` matrices, ``n_R`` frequencies and ratios), or a damping ratio is negative.
    TypeError
        A label is not a string.
    """

    dof_labels: tuple
    MinvC: np.ndarray
    MinvK: np.ndarray
    Phi_R: np.ndarray
    omega: np.ndarray
    zeta: np.ndarray

    def __post_init__(self) -> None:
        labels = check_labels(self.dof_labels, "retained DOF labels dof_labels")
        n = len(labels)
        arrays = (as_square(self.MinvC, "m_R^-1 c_R (MinvC)", n), as_square(self.MinvK, "m_R^-1 k_R (MinvK)", n),
                  as_square(self.Phi_R, "Phi_R", n), as_vector(self.omega, "omega", n),
                  as_vector(self.zeta, "zeta", n))
        if np.any(arrays[4] < 0):
            raise ValueError("damping ratios zeta must be >= 0.")
        object.__setattr__(self, "dof_labels", labels)
        for name, arr in zip(("MinvC", "MinvK", "Phi_R", "omega", "zeta"), readonly(*arrays)):
            object.__setattr__(self, name, arr)

    def MinvU(self, labels: str | Iterable[str]) -> np.ndarray:
        """``m_R^-1 U_R`` of Eq. (8) for unit forces at the named retained DOF.

        Raises
        ------
        TypeError, ValueError
            ``labels`` is not one label or a sequence of distinct labels.
        KeyError
            A label is not a retained DOF; the message lists the retained ones.
        """
        labels = check_labels(labels, "actuator labels", allow_empty=True)
        missing = [lab for lab in labels if lab not in self.dof_labels]
        if missing:
            raise KeyError(f"actuator DOF {missing} not retained in the reduced model; retained: {', '.join(self.dof_labels)}")
        idx = [self.dof_labels.index(lab) for lab in labels]
        U_R = np.zeros((len(self.dof_labels), len(idx)))
        U_R[idx, range(len(idx))] = 1.0
        return self.Phi_R @ self.Phi_R.T @ U_R  # M_i = 1 for mass-normalized modes


def _check_structure(structure: object, name: str = "structure") -> Structure:
    if not isinstance(structure, Structure):
        raise TypeError(f"{name} must be a Structure, got {type(structure).__name__}.")
    return structure


def reduce_model(structure: Structure, retained: Iterable[str], zeta: ArrayLike,
                 n_modes: int | None = None) -> ReducedModel:
    """Reduced model of Eqs. (6)-(8) on the retained DOF and the lowest modes.

    Parameters
    ----------
    structure : Structure
    retained : sequence of str
        Physical DOF kept (``q_R``, distinct); as many modes as DOF are kept unless ``n_modes``
        says so (it must equal ``len(retained)`` for ``Phi_R`` to be square).
    zeta : array_like
        Inherent damping ratios (>= 0) of the retained modes.
    n_modes : int, optional
        Number of modes, ``len(retained)``.

    Returns
    -------
    ReducedModel
        Its ``m_R^-1 k_R`` has eigenvalues ``omega_i^2`` and eigenvectors the retained rows of
        the full mode shapes: the reduced model is exact in those modes at those DOF.

    Raises
    ------
    TypeError
        ``structure`` is not a :class:`Structure`; a label is not a string; ``n_modes`` is
        not an integer.
    ValueError
        No DOF retained, a DOF retained twice, damping ratios that are negative, not finite or
        not one per retained mode, ``n_modes`` other than ``len(retained)``, or a singular
        partition ``Phi_R``.
    KeyError
        A retained DOF is not in the structure.

    Examples
    --------
    Two springs in series (1 lb/in. each, unit masses) kept on the free end only: the reduced
    model holds the lower mode, ``omega^2 = (3 - sqrt 5) / 2``.

    >>> s = Structure(np.eye(2), [[2.0, -1.0], [-1.0, 1.0]], ("w1", "w2"))
    >>> r = reduce_model(s, ["w2"], [0.02])
    >>> r.MinvK.round(6), r.MinvC.round(6)
    (array([[0.381966]]), array([[0.024721]]))
    """
    structure = _check_structure(structure)
    retained = check_labels(retained, "retained DOF", structure.dof_labels)
    nR = len(retained)
    if n_modes is not None and check_count(n_modes, "n_modes") != nR:
        raise ValueError(f"Eqs. (6)-(8) need as many modes as retained DOF ({nR}), got n_modes = {n_modes}.")
    zeta = as_vector(zeta, "damping ratios zeta")
    if zeta.size != nR:
        raise ValueError(f"{zeta.size} damping ratios given for {nR} retained modes.")
    if np.any(zeta < 0):
        raise ValueError(
            f"damping ratios zeta must be >= 0 (a negative ratio makes the reduced model unstable), got {zeta.tolist()}."
        )
    modes = structure.modes()
    idx = structure.index(list(retained))
    Phi_R = modes.Phi[np.ix_(idx, range(nR))]
    cond = np.linalg.cond(Phi_R)
    if cond > 1e10:
        raise ValueError(
            f"the retained partition of the modal matrix is singular (condition {cond:.1e}); "
            "choose DOF where the retained modes are independent."
        )
    w = modes.omega[:nR]
    Pinv = np.linalg.inv(Phi_R)
    return ReducedModel(
        dof_labels=retained,
        MinvC=Phi_R @ np.diag(2 * zeta * w) @ Pinv,
        MinvK=Phi_R @ np.diag(w**2) @ Pinv,
        Phi_R=Phi_R,
        omega=w,
        zeta=zeta,
    )


def reduced_stiffness(reduced: ReducedModel) -> np.ndarray:
    """Stiffness ``k_R`` of the reduced model consistent with Eqs. (6)-(8), in lb/in.

    The reduced mass is ``m_R = Phi_R^-T Phi_R^-1`` (mass-normalized modes, ``M_i = 1``), so
    with Eq. (7) ``k_R = m_R (m_R^-1 k_R) = Phi_R^-T diag(omega_i^2) Phi_R^-1``: the matrix for
    which ``Phi_R^T k_R Phi_R = diag(omega_i^2)``. It is the energy weight of Eq. (36) for the
    reduced-model design.

    Raises
    ------
    TypeError
        ``reduced`` is not a :class:`ReducedModel`.
    """
    if not isinstance(reduced, ReducedModel):
        raise TypeError(f"reduced must be a ReducedModel, got {type(reduced).__name__}.")
    Pinv = np.linalg.inv(reduced.Phi_R)
    k = Pinv.T @ np.diag(np.asarray(reduced.omega) ** 2) @ Pinv
    return 0.5 * (k + k.T)


def retained_stiffness(structure: Structure, retained: Iterable[str], method: str = "guyan") -> np.ndarray:
    """Stiffness at the retained DOF of a reduced model taken from the full ``k``, in lb/in.

    Alternatives to the modal :func:`reduced_stiffness` for the energy weight of Eq. (36) on the
    reduced model (the paper does not say which it used; see
    :func:`ssclib.study.lq.table5_readings`).

    Parameters
    ----------
    structure : Structure
        The full structure (its stiffness ``K``).
    retained : sequence of str
        Labels of the retained DOF (e.g. ``ReducedModel.dof_labels``).
    method : {'partition', 'guyan'}
        ``'partition'``: the block ``k_rr`` of ``k`` at the retained DOF (the other DOF held
        fixed). ``'guyan'``: static (Guyan) condensation ``k_rr - k_ro k_oo^-1 k_or`` (the other
        DOF free and massless), which gives the retained displacements of the full model under
        any static load applied at the retained DOF.

    Raises
    ------
    TypeError
        ``structure`` is not a :class:`Structure`, or a label is not a string.
    ValueError
        An unknown ``method``; no DOF retained, or one retained twice.
    KeyError
        A retained DOF is not in the structure.

    Examples
    --------
    >>> s = Structure(np.eye(2), [[2.0, -1.0], [-1.0, 1.0]], ("w1", "w2"))
    >>> retained_stiffness(s, ["w2"], "partition"), retained_stiffness(s, ["w2"], "guyan")
    (array([[1.]]), array([[0.5]]))
    """
    if not isinstance(method, str) or method not in ("partition", "guyan"):
        raise ValueError(f"method must be 'partition' or 'guyan', got {method!r}.")
    structure = _check_structure(structure)
    retained = check_labels(retained, "retained DOF", structure.dof_labels)
    K = structure.K
    r = list(structure.index(retained))
    k = K[np.ix_(r, r)]
    if method == "guyan":
        o = [i for i in range(structure.n) if i not in r]
        if o:
            k = k - K[np.ix_(r, o)] @ np.linalg.solve(K[np.ix_(o, o)], K[np.ix_(o, r)])
    return 0.5 * (k + k.T)
