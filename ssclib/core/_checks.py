"""Input validation shared by every module: one place for the clear error messages."""

from __future__ import annotations

import numpy as np

__all__ = [
    "as_matrix",
    "as_square",
    "check_symmetric",
    "check_positive_definite",
    "check_positive_semidefinite",
    "check_finite",
    "check_positive",
    "readonly",
]


def check_finite(a, name: str, *, complex_ok: bool = False) -> np.ndarray:
    """Return ``a`` as a finite float (or, if allowed, complex) array.

    Parameters
    ----------
    a : array_like
    name : str
        What ``a`` is, for the error message.
    complex_ok : bool
        Accept complex input and return it as a complex array. Without it, complex input is
        rejected unless every imaginary part is exactly zero (nothing is then lost in the float
        conversion).

    Raises
    ------
    ValueError
        ``a`` holds NaN or inf, is not numeric, or has nonzero imaginary parts while
        ``complex_ok`` is false.
    """
    arr = np.asarray(a)
    if np.iscomplexobj(arr):
        if complex_ok:
            arr = arr.astype(complex, copy=False)
        elif np.any(arr.imag != 0):
            raise ValueError(
                f"{name} must be real but has complex entries (largest imaginary part "
                f"{np.nanmax(np.abs(arr.imag)):.3e}); pass its real part explicitly if that is meant."
            )
        else:
            arr = arr.real.astype(float)
    else:
        try:
            arr = np.asarray(arr, dtype=float)
        except (TypeError, ValueError):
            raise ValueError(f"{name} must be numeric, got {type(a).__name__}.") from None
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} contains NaN or infinite entries; check how it was computed.")
    return arr


def check_positive(value, name: str) -> float:
    """Return ``value`` as a float, raising ``ValueError`` unless it is finite and > 0."""
    v = float(value)
    if not np.isfinite(v) or v <= 0.0:
        raise ValueError(f"{name} must be a positive finite number, got {value!r}.")
    return v


def as_matrix(a, name: str, rows: int | None = None, cols: int | None = None) -> np.ndarray:
    """Return ``a`` as a finite float matrix, of ``rows`` x ``cols`` where they are given.

    Raises
    ------
    ValueError
        ``a`` is not two-dimensional, has the wrong number of rows or columns, or is not finite.
    """
    arr = check_finite(a, name)
    if arr.ndim != 2:
        raise ValueError(f"{name} must be a matrix, got shape {arr.shape}.")
    if (rows is not None and arr.shape[0] != rows) or (cols is not None and arr.shape[1] != cols):
        want = f"{rows if rows is not None else 'any'} x {cols if cols is not None else 'any'}"
        raise ValueError(f"{name} must be {want}, got {arr.shape[0]} x {arr.shape[1]}.")
    return arr


def as_square(a, name: str, n: int | None = None) -> np.ndarray:
    """Return ``a`` as a finite square float matrix (of order ``n`` if given)."""
    arr = check_finite(a, name)
    if arr.ndim != 2 or arr.shape[0] != arr.shape[1]:
        raise ValueError(f"{name} must be a square matrix, got shape {arr.shape}.")
    if n is not None and arr.shape[0] != n:
        raise ValueError(f"{name} must be {n} x {n}, got {arr.shape[0]} x {arr.shape[1]}.")
    return arr


def check_symmetric(a, name: str, rtol: float = 1e-10) -> np.ndarray:
    """Return ``a`` symmetrized, raising ``ValueError`` if it is not symmetric to ``rtol``."""
    arr = as_square(a, name)
    if arr.size == 0:
        return arr.copy()
    scale = max(np.abs(arr).max(), np.finfo(float).tiny)
    asym = np.abs(arr - arr.T).max() / scale
    if asym > rtol:
        raise ValueError(
            f"{name} must be symmetric; its largest asymmetry is {asym:.2e} of its largest entry."
        )
    return 0.5 * (arr + arr.T)


def check_positive_definite(a, name: str) -> np.ndarray:
    """Return ``a`` symmetrized, raising ``ValueError`` unless it is symmetric positive definite."""
    arr = check_symmetric(a, name)
    if arr.size == 0:
        return arr
    try:
        np.linalg.cholesky(arr)
    except np.linalg.LinAlgError:
        lam = np.linalg.eigvalsh(arr).min()
        raise ValueError(
            f"{name} must be positive definite; its smallest eigenvalue is {lam:.3e}."
        ) from None
    return arr


def check_positive_semidefinite(a, name: str, tol: float = 1e-9) -> np.ndarray:
    """Return ``a`` symmetrized, raising ``ValueError`` unless it is symmetric positive semidefinite.

    The test is relative to the matrix's own size: an eigenvalue below
    ``-tol * max|eigenvalue|`` fails, whatever the units (``-1e-10 I`` is rejected, rounding
    noise of a large semidefinite matrix is not).
    """
    arr = check_symmetric(a, name)
    if arr.size == 0:
        return arr
    lam = np.linalg.eigvalsh(arr)
    if lam.min() < -tol * max(np.abs(lam).max(), np.finfo(float).tiny):
        raise ValueError(
            f"{name} must be positive semidefinite; its smallest eigenvalue is {lam.min():.3e} "
            f"(largest magnitude {np.abs(lam).max():.3e})."
        )
    return arr


def readonly(*arrays):
    """Read-only copies of arrays, for results that must not change once handed out.

    Each argument is copied (unless it is already a read-only array that owns its data) and
    its ``writeable`` flag cleared, so neither the caller who passed it nor anyone who later
    receives it can change the stored value in place; ``None`` passes through.

    Returns
    -------
    ndarray or tuple of ndarray
        One array for one argument, otherwise a tuple in the order given.
    """
    out = []
    for a in arrays:
        if a is None:
            out.append(None)
            continue
        arr = np.asarray(a)
        if arr.flags.writeable or arr.base is not None:
            arr = arr.copy()
        arr.setflags(write=False)
        out.append(arr)
    return out[0] if len(out) == 1 else tuple(out)
