"""Assembly of global mass and stiffness matrices over named degrees of freedom.

:class:`Assembler` collects element matrices (:mod:`ssclib.core.elements`),
lumped masses and springs at named DOF and builds ``M`` and ``K`` of
Eq. (1). A degree of freedom named ``None`` is fixed.

Two builds of the same contributions:

* :attr:`Assembler.K` and :attr:`Assembler.M`: dense arrays, for models of a few hundred DOF (the
  laboratory structure);
* :meth:`Assembler.sparse_matrices`: ``scipy.sparse.csr_array`` matrices, from the element
  entries collected as COO triplets and summed, so the cost is linear in the number of
  elements (large models, :class:`ssclib.core.sparse.SparseStructure`).

Labels are looked up in a dict, and :meth:`Assembler.add_elements` adds many elements of the
same size in one call (arrays of element matrices), so that models of 10^5 DOF assemble in
about a second.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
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
    _pos: dict = field(default_factory=dict, init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        self.labels = list(check_labels(self.labels, "degree-of-freedom labels", allow_empty=True))
        self._pos = {lab: i for i, lab in enumerate(self.labels)}

    def _positions(self) -> dict:
        """The label -> index dict, rebuilt if ``labels`` was changed from outside."""
        if len(self._pos) != len(self.labels):
            self._pos = {lab: i for i, lab in enumerate(self.labels)}
        return self._pos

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
        pos = self._positions()
        if label in pos:
            raise ValueError(f"degree of freedom {label!r} exists already.")
        self.labels.append(label)
        pos[label] = len(self.labels) - 1
        return pos[label]

    def index(self, label: str) -> int:
        """Index of the named degree of freedom.

        Raises
        ------
        KeyError
            No degree of freedom has that name; the message lists the known ones.
        """
        try:
            return self._positions()[label]
        except (KeyError, TypeError):  # TypeError: an unhashable label
            known = self.labels if len(self.labels) <= 40 else [*self.labels[:40], "..."]
            raise KeyError(f"no degree of freedom named {label!r}; known: {known}") from None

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

    def add_elements(self, labels: Sequence[Sequence[str | None]], k: ArrayLike, m: ArrayLike | None = None) -> None:
        """Add many elements of the same size at once (the large-model form of :meth:`add`).

        Parameters
        ----------
        labels : sequence of sequences of str or None, shape (n_e, n)
            The labels of each element's DOF (``None``: a fixed DOF).
        k, m : array_like, shape (n_e, n, n) or (n, n)
            Element stiffness and (optionally) mass matrices, finite; a single ``n x n`` matrix
            is used for every element.

        Raises
        ------
        TypeError
            ``labels`` is a string or holds something other than strings and ``None``.
        ValueError
            ``labels`` is not a table of ``n_e`` rows of ``n`` labels, or ``k`` or ``m`` is not
            finite of shape ``(n_e, n, n)`` or ``(n, n)``.
        KeyError
            A label is not a degree of freedom.

        Examples
        --------
        A chain of three unit springs, fixed at its first end:

        >>> asm = Assembler(["q1", "q2", "q3"])
        >>> asm.add_elements([[None, "q1"], ["q1", "q2"], ["q2", "q3"]], [[1.0, -1.0], [-1.0, 1.0]])
        >>> asm.K
        array([[ 2., -1.,  0.],
               [-1.,  2., -1.],
               [ 0., -1.,  1.]])
        """
        if isinstance(labels, str):
            raise TypeError(f"element labels must be a table of labels (one row per element), not the string {labels!r}.")
        try:
            rows = [_label_list(r, "element labels (each row)") for r in labels]
        except TypeError as exc:
            raise TypeError(f"element labels must be a table of labels (one row per element): {exc}") from None
        if not rows:
            return
        n = len(rows[0])
        if any(len(r) != n for r in rows):
            raise ValueError("element labels must have the same number of labels in every row.")
        ne = len(rows)
        pos = self._positions()
        try:
            idx = np.array([[-1 if lab is None else pos[lab] for lab in r] for r in rows], dtype=np.int64)
        except KeyError as exc:
            raise KeyError(f"no degree of freedom named {exc.args[0]!r} (element labels).") from None
        mats = []
        for name, a in (("element stiffness k", k), ("element mass m", m)):
            if a is None:
                mats.append(None)
                continue
            a = check_finite(a, name)
            if a.shape == (n, n):
                a = np.broadcast_to(a, (ne, n, n))
            if a.shape != (ne, n, n):
                raise ValueError(f"{name} must be {ne} x {n} x {n} (or {n} x {n}) for {ne} elements of {n} labels, got {a.shape}.")
            mats.append(a)
        self._K.append((idx, mats[0]))
        if mats[1] is not None:
            self._M.append((idx, mats[1]))

    def _build(self, parts: list) -> np.ndarray:
        n = len(self.labels)
        out = np.zeros((n, n))
        for idx, mat in parts:
            if isinstance(idx, np.ndarray):  # a block of elements from add_elements
                for gidx, emat in zip(idx, mat):
                    keep = np.flatnonzero(gidx >= 0)
                    gi = gidx[keep]
                    np.add.at(out, np.ix_(gi, gi), emat[np.ix_(keep, keep)])
                continue
            keep = [i for i, g in enumerate(idx) if g is not None]
            gi = [idx[i] for i in keep]
            np.add.at(out, np.ix_(gi, gi), mat[np.ix_(keep, keep)])  # repeated DOF accumulate
        return out

    def _build_sparse(self, parts: list) -> sp.csr_array:
        """The COO triplets of every contribution, summed into CSR (duplicates add)."""
        n = len(self.labels)
        rows, cols, vals = [], [], []

        def flush(idx: np.ndarray, mat: np.ndarray) -> None:
            ne, nd = idx.shape
            r = np.broadcast_to(idx[:, :, None], (ne, nd, nd))
            c = np.broadcast_to(idx[:, None, :], (ne, nd, nd))
            keep = (r >= 0) & (c >= 0) & (mat != 0)
            rows.append(r[keep])
            cols.append(c[keep])
            vals.append(mat[keep])

        for idx, mat in parts:
            if isinstance(idx, np.ndarray):
                flush(idx, np.asarray(mat))
            else:
                flush(np.array([[-1 if g is None else g for g in idx]], dtype=np.int64), mat[None])
        if rows:
            r, c, v = np.concatenate(rows), np.concatenate(cols), np.concatenate(vals)
        else:
            r = c = np.zeros(0, dtype=np.int64)
            v = np.zeros(0)
        out = sp.coo_array((v, (r, c)), shape=(n, n)).tocsr()
        out.sum_duplicates()
        return out

    @property
    def K(self) -> np.ndarray:
        """Global stiffness matrix (dense)."""
        return self._build(self._K)

    @property
    def M(self) -> np.ndarray:
        """Global mass matrix (dense)."""
        return self._build(self._M)

    def sparse_matrices(self) -> tuple[sp.csr_array, sp.csr_array]:
        """Global mass and stiffness matrices as ``scipy.sparse.csr_array``.

        The element entries are collected as COO triplets (zeros and fixed DOF left out) and
        summed into CSR, so the cost is linear in the number of elements. The entries equal those
        of :attr:`M` and :attr:`K` up to the order of the floating-point sums.

        Returns
        -------
        M, K : scipy.sparse.csr_array, shape (n, n)
            Mass and stiffness matrices.

        Examples
        --------
        >>> asm = Assembler(["q1", "q2"])
        >>> asm.add(["q1", "q2"], [[1.0, -1.0], [-1.0, 1.0]], [[2.0, 0.0], [0.0, 2.0]])
        >>> asm.add_spring("q1", None, 3.0)
        >>> M, K = asm.sparse_matrices()
        >>> K.toarray()
        array([[ 4., -1.],
               [-1.,  1.]])
        >>> int(M.nnz), int(K.nnz)
        (2, 4)
        """
        return self._build_sparse(self._M), self._build_sparse(self._K)
