"""A structure's matrices, its modes and its inherent damping (Eq. 1).

The equations of motion are Eq. (1) of the paper, ``m q'' + c q' + k q = U u``. A
:class:`Structure` holds ``M``, ``K`` and optionally ``C`` with named degrees of freedom; its modes
are mass-normalized (``Phi^T M Phi = I``), so the modal masses ``M_i`` of Eq. (8) are one.
:func:`modal_damping_matrix` gives the damping that does not couple the undamped modes (the
assumption under Eq. 1).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np
import scipy.linalg as sla

from ._checks import (
    as_square,
    check_finite,
    check_positive_definite,
    check_positive_semidefinite,
    readonly,
)

__all__ = [
    "Modes",
    "Structure",
    "modal_damping_matrix",
]


@dataclass(frozen=True)
class Modes:
    """Undamped modes of a structure.

    Attributes
    ----------
    omega : ndarray, shape (n,)
        Natural frequencies (rad/s), ascending.
    Phi : ndarray, shape (n, n)
        Mass-normalized mode shapes as columns, each signed so that its largest translation
        entry is positive.

    Both arrays are read-only.
    """

    omega: np.ndarray
    Phi: np.ndarray

    def __post_init__(self):
        omega, Phi = readonly(self.omega, self.Phi)
        object.__setattr__(self, "omega", omega)
        object.__setattr__(self, "Phi", Phi)

    @property
    def hz(self) -> np.ndarray:
        """Natural frequencies in Hz."""
        return self.omega / (2 * np.pi)


@dataclass(frozen=True)
class Structure:
    """Mass, stiffness and (optional) damping of a structure with named degrees of freedom.

    Parameters
    ----------
    M, K : array_like, shape (n, n)
        Mass (symmetric positive definite) and stiffness (symmetric positive semidefinite)
        matrices, in lb-s^2/in and lb/in for translations.
    dof_labels : sequence of str
        One unique name per degree of freedom.
    C : array_like, shape (n, n), optional
        Inherent damping matrix (symmetric positive semidefinite); zero if omitted.

    ``M``, ``K`` and ``C`` are stored as read-only (symmetrized) copies.
    """

    M: np.ndarray
    K: np.ndarray
    dof_labels: tuple
    C: np.ndarray | None = None
    info: dict = field(default_factory=dict, compare=False)

    def __post_init__(self):
        M = check_positive_definite(self.M, "mass matrix M")
        n = M.shape[0]
        K = check_positive_semidefinite(as_square(self.K, "stiffness matrix K", n), "stiffness matrix K")
        labels = tuple(self.dof_labels)
        if len(labels) != n:
            raise ValueError(f"{len(labels)} DOF labels given for {n} degrees of freedom.")
        if len(set(labels)) != n:
            raise ValueError("DOF labels must be unique.")
        C = None
        if self.C is not None:
            C = check_positive_semidefinite(as_square(self.C, "damping matrix C", n), "damping matrix C")
        M, K, C = readonly(M, K, C)
        object.__setattr__(self, "M", M)
        object.__setattr__(self, "K", K)
        object.__setattr__(self, "C", C)
        object.__setattr__(self, "dof_labels", labels)

    @property
    def n(self) -> int:
        """Number of degrees of freedom."""
        return self.M.shape[0]

    @property
    def damping(self) -> np.ndarray:
        """The damping matrix ``C`` (zeros when the structure is undamped)."""
        return np.zeros_like(self.M) if self.C is None else self.C

    def index(self, labels):
        """Index (or list of indices) of named degrees of freedom."""
        if isinstance(labels, str):
            try:
                return self.dof_labels.index(labels)
            except ValueError:
                raise KeyError(
                    f"no degree of freedom named {labels!r}; known: {', '.join(self.dof_labels)}"
                ) from None
        return [self.index(lab) for lab in labels]

    def modes(self) -> Modes:
        """Undamped, mass-normalized modes (``scipy.linalg.eigh(K, M)``)."""
        lam, Phi = sla.eigh(self.K, self.M)
        lam = np.clip(lam, 0.0, None)
        # deterministic sign: the largest-magnitude translation entry of each mode is positive
        trans = [i for i, lab in enumerate(self.dof_labels) if not lab.startswith("t")] or list(range(self.n))
        for j in range(self.n):
            col = Phi[trans, j]
            if col[np.argmax(np.abs(col))] < 0:
                Phi[:, j] *= -1
        return Modes(np.sqrt(lam), Phi)

    def load_matrix(self, labels) -> np.ndarray:
        """Load distribution ``U`` (n x n_c) of unit forces at the named DOF (Eq. 1)."""
        idx = self.index(list(labels))
        U = np.zeros((self.n, len(idx)))
        U[idx, range(len(idx))] = 1.0
        return U

    def with_modal_damping(self, zeta) -> "Structure":
        """A copy whose damping gives ratio ``zeta[i]`` to mode ``i`` (the rest undamped).

        ``zeta`` may be shorter than ``n``: higher modes get no damping, as in the paper.
        """
        modes = self.modes()
        return replace(self, C=modal_damping_matrix(self.M, modes.Phi, modes.omega, zeta))


def modal_damping_matrix(M, Phi, omega, zeta) -> np.ndarray:
    """Damping matrix that gives mode ``i`` the ratio ``zeta[i]`` without coupling the modes.

    ``C = M Phi_d diag(2 zeta_i omega_i) Phi_d^T M`` over the first ``len(zeta)`` mass-normalized
    modes, so ``Phi^T C Phi = diag(2 zeta omega)`` (the assumption under Eq. 1 that ``c`` does
    not couple the undamped modes).
    """
    zeta = check_finite(zeta, "damping ratios zeta").ravel()
    if np.any(zeta < 0):
        raise ValueError("damping ratios must be >= 0.")
    M = np.asarray(M, float)
    Phi = np.asarray(Phi, float)
    nd = zeta.size
    if nd > Phi.shape[1]:
        raise ValueError(f"{nd} damping ratios given for {Phi.shape[1]} modes.")
    P = M @ Phi[:, :nd]
    C = P @ np.diag(2 * zeta * np.asarray(omega)[:nd]) @ P.T
    return 0.5 * (C + C.T)
