"""Assembly of global mass and stiffness matrices over named degrees of freedom.

:class:`Assembler` collects element matrices (:mod:`ssclib.core.elements`), lumped masses and
springs at named DOF and builds ``M`` and ``K`` of Eq. (1). A degree of freedom named ``None``
(or not added) is fixed.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ._checks import check_finite, check_positive

__all__ = [
    "Assembler",
]


@dataclass
class Assembler:
    """Global mass and stiffness matrices over named degrees of freedom.

    Add degrees of freedom with :meth:`add_dof`, then elements with :meth:`add`, lumped masses
    with :meth:`add_mass` and springs with :meth:`add_spring`. A degree-of-freedom name of
    ``None`` stands for a fixed (grounded) one: its rows and columns are dropped.

    Examples
    --------
    >>> asm = Assembler()
    >>> asm.add_dof("w1"); asm.add_dof("w2")
    >>> k, m = string_element(10.0, 5.0, 0.0)
    >>> asm.add(["w1", "w2"], k, m)
    >>> asm.K.shape
    (2, 2)
    """

    labels: list = field(default_factory=list)
    _K: list = field(default_factory=list, repr=False)
    _M: list = field(default_factory=list, repr=False)

    def add_dof(self, label: str) -> int:
        """Add a degree of freedom and return its index."""
        if not isinstance(label, str) or not label:
            raise ValueError(f"a degree-of-freedom label must be a non-empty string, got {label!r}.")
        if label in self.labels:
            raise ValueError(f"degree of freedom {label!r} exists already.")
        self.labels.append(label)
        return len(self.labels) - 1

    def index(self, label: str) -> int:
        """Index of the named degree of freedom."""
        try:
            return self.labels.index(label)
        except ValueError:
            raise KeyError(f"no degree of freedom named {label!r}; known: {self.labels}") from None

    def _scatter(self, labels, k, m):
        k = check_finite(k, "element stiffness")
        m = check_finite(m, "element mass")
        n = len(labels)
        if k.shape != (n, n) or m.shape != (n, n):
            raise ValueError(
                f"element matrices must be {n} x {n} for {n} labels, got {k.shape} and {m.shape}."
            )
        idx = [None if lab is None else self.index(lab) for lab in labels]
        self._K.append((idx, k))
        self._M.append((idx, m))

    def add(self, labels, k, m=None):
        """Add an element's stiffness ``k`` (and mass ``m``) at the named degrees of freedom."""
        k = np.asarray(k, dtype=float)
        self._scatter(list(labels), k, np.zeros_like(k) if m is None else m)

    def add_mass(self, label, mass, shape=None):
        """Add a lumped mass at a degree of freedom, or at ``shape @ [dofs]`` (list of labels).

        With ``shape`` given, ``label`` is a list of labels and the mass moves with the
        interpolated displacement ``shape @ q[labels]`` (for a mass between beam nodes).
        """
        mass = float(check_finite(mass, "lumped mass"))
        if mass < 0:
            raise ValueError(f"a lumped mass must be >= 0, got {mass!r}.")
        if shape is None:
            self._scatter([label], np.zeros((1, 1)), np.array([[mass]]))
        else:
            N = np.asarray(shape, dtype=float)
            self._scatter(list(label), np.zeros((N.size, N.size)), mass * np.outer(N, N))

    def add_spring(self, label_a, label_b, stiffness, shape_a=None):
        """Add a spring between two degrees of freedom (``label_b=None`` grounds it).

        With ``shape_a`` given, ``label_a`` is a list of labels and the spring's first end moves
        with ``shape_a @ q[label_a]`` (a spring attached between beam nodes).
        """
        kval = check_positive(stiffness, "spring stiffness")
        a_labels = list(label_a) if shape_a is not None else [label_a]
        Na = np.ones(1) if shape_a is None else np.asarray(shape_a, dtype=float)
        G = np.concatenate([Na, [-1.0]])
        self._scatter(a_labels + [label_b], kval * np.outer(G, G), np.zeros((G.size, G.size)))

    def _build(self, parts):
        n = len(self.labels)
        out = np.zeros((n, n))
        for idx, mat in parts:
            keep = [i for i, g in enumerate(idx) if g is not None]
            gi = [idx[i] for i in keep]
            np.add.at(out, np.ix_(gi, gi), mat[np.ix_(keep, keep)])  # repeated DOF accumulate
        return out

    @property
    def K(self) -> np.ndarray:
        """Global stiffness matrix."""
        return self._build(self._K)

    @property
    def M(self) -> np.ndarray:
        """Global mass matrix."""
        return self._build(self._M)
