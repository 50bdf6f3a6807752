"""Assembly of global mass and stiffness matrices over named degrees of freedom.

:class:`Assembler` collects element matrices (:mod:`ssclib.core.elements`), lumped masses and
springs at named DOF and builds ``M`` and ``K`` of Eq. (1). A degree of freedom named ``None``
(or not added) is fixed.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from ._checks import as_square, as_vector, check_finite, check_labels, check_nonnegative, check_positive

__all__ = [
    "Assembler",
]


def _label_list(labels: Sequence[str | None], name: str) -> list:
    """``labels`` as a list of labels (``None`` for a fixed DOF); a bare string is refused, since
    ``list("w1")`` would be ``['w', '1']``."""
    if isinstance(labels, str):
        raise TypeError(f"{name} must be a sequence of labels (a list or tuple), not the string {labels!r}.")
    try:
        out = list(labels)
    except TypeError:
        raise TypeError(f"{name} must be a sequence of labels, got {type(labels).__name__}.") from None
    bad = [lab for lab in out if lab is not None and not isinstance(lab, str)]
    if bad:
        raise TypeError(f"{name} must be strings (or None for a fixed DOF), got {bad[0]!r}.")
    return out


@dataclass
class Assembler:
    """Global mass and stiffness matrices over named degrees of freedom.

    Add degrees of freedom with :meth:`add_dof`, then elements with :meth:`add`, lumped masses
    with :meth:`add_mass` and springs with :meth:`add_spring`. A degree-of-freedom name of
    ``None`` stands for a fixed (grounded) one: its rows and columns are dropped.

    Parameters
    ----------
    labels : list of str, optional
        Degrees of freedom to start with (unique, non-empty strings).

    Examples
    --------
    Two masses on a string of tension 5 lb and length 10 in., the second end grounded by a
    spring of 2 lb/in.:

    >>> from ssclib.core import string_element
    >>> asm = Assembler()
    >>> asm.add_dof("w1"), asm.add_dof("w2")
    (0, 1)
    >>> k, m = string_element(10.0, 5.0, 0.0)
    >>> asm.add(["w1", "w2"], k, m)
    >>> asm.add_mass("w1", 0.1); asm.add_mass("w2", 0.2)
    >>> asm.add_spring("w2", None, 2.0)
    >>> asm.K
    array([[ 0.5, -0.5],
           [-0.5,  2.5]])
    >>> asm.M
    array([[0.1, 0. ],
           [0. , 0.2]])
    """

    labels: list = field(default_factory=list)
    _K: list = field(default_factory=list, repr=False)
    _M: list = field(default_factory=list, repr=False)

    def __post_init__(self) -> None:
        self.labels = list(check_labels(self.labels, "degree-of-freedom labels", allow_empty=True))

    def add_dof(self, label: str) -> int:
        """Add a degree of freedom and return its index.

        Raises
        ------
        TypeError
            ``label`` is not a string.
        ValueError
            ``label`` is empty or exists already.
        """
        if not isinstance(label, str):
            raise TypeError(f"a degree-of-freedom label must be a non-empty string, got {label!r}.")
        if not label:
            raise ValueError("a degree-of-freedom label must be a non-empty string, got ''.")
        if label in self.labels:
            raise ValueError(f"degree of freedom {label!r} exists already.")
        self.labels.append(label)
        return len(self.labels) - 1

    def index(self, label: str) -> int:
        """Index of the named degree of freedom.

        Raises
        ------
        KeyError
            No degree of freedom has that name; the message lists the known ones.
        """
        try:
            return self.labels.index(label)
        except ValueError:
            raise KeyError(f"no degree of freedom named {label!r}; known: {self.labels}") from None

    def _scatter(self, labels: list, k: np.ndarray, m: np.ndarray) -> None:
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

    def add(self, labels: Sequence[str | None], k: ArrayLike, m: ArrayLike | None = None) -> None:
        """Add an element's stiffness ``k`` (and mass ``m``) at the named degrees of freedom.

        Parameters
        ----------
        labels : sequence of str or None
            One label per row of ``k`` (``None``: a fixed DOF).
        k, m : array_like, shape (n, n)
            Element stiffness and (optionally) mass, finite.

        Raises
        ------
        TypeError
            ``labels`` is a string or holds something other than strings and ``None``.
        ValueError
            ``k`` or ``m`` is not a finite ``n x n`` matrix for ``n`` labels.
        KeyError
            A label is not a degree of freedom.
        """
        labels = _label_list(labels, "element labels")
        k = as_square(k, "element stiffness k")
        self._scatter(labels, k, np.zeros_like(k) if m is None else m)

    def add_mass(self, label: str | Sequence[str | None], mass: float, shape: ArrayLike | None = None) -> None:
        """Add a lumped mass at a degree of freedom, or at ``shape @ [dofs]`` (list of labels).

        With ``shape`` given, ``label`` is a list of labels and the mass moves with the
        interpolated displacement ``shape @ q[labels]`` (for a mass between beam nodes).

        Raises
        ------
        TypeError
            ``mass`` is not a real number, or ``label`` is not a label (a list of them with
            ``shape``).
        ValueError
            ``mass`` is negative or not finite; ``shape`` is not finite or has not one entry per
            label.
        KeyError
            A label is not a degree of freedom.
        """
        mass = check_nonnegative(mass, "lumped mass")
        if shape is None:
            if label is not None and not isinstance(label, str):
                raise TypeError(f"label must be a degree-of-freedom label (a string), got {label!r}.")
            self._scatter([label], np.zeros((1, 1)), np.array([[mass]]))
        else:
            labels = _label_list(label, "label (with shape: a list of labels)")
            N = as_vector(shape, "shape", len(labels))
            self._scatter(labels, np.zeros((N.size, N.size)), mass * np.outer(N, N))

    def add_spring(self, label_a: str | Sequence[str | None], label_b: str | None, stiffness: float,
                   shape_a: ArrayLike | None = None) -> None:
        """Add a spring between two degrees of freedom (``label_b=None`` grounds it).

        With ``shape_a`` given, ``label_a`` is a list of labels and the spring's first end moves
        with ``shape_a @ q[label_a]`` (a spring attached between beam nodes).

        Raises
        ------
        TypeError
            ``stiffness`` is not a real number, or a label is not a label.
        ValueError
            ``stiffness`` is not finite and > 0; ``shape_a`` is not finite or has not one entry
            per label of ``label_a``.
        KeyError
            A label is not a degree of freedom.
        """
        kval = check_positive(stiffness, "spring stiffness")
        if label_b is not None and not isinstance(label_b, str):
            raise TypeError(f"label_b must be a degree-of-freedom label or None, got {label_b!r}.")
        if shape_a is None:
            if label_a is not None and not isinstance(label_a, str):
                raise TypeError(f"label_a must be a degree-of-freedom label (a string), got {label_a!r}.")
            a_labels = [label_a]
            Na = np.ones(1)
        else:
            a_labels = _label_list(label_a, "label_a (with shape_a: a list of labels)")
            Na = as_vector(shape_a, "shape_a", len(a_labels))
        G = np.concatenate([Na, [-1.0]])
        self._scatter(a_labels + [label_b], kval * np.outer(G, G), np.zeros((G.size, G.size)))

    def _build(self, parts: list) -> np.ndarray:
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
