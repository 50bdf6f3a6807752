"""Writing result files so that a file on disk is always complete.

:func:`atomic_path` gives a temporary name in the target's own folder and renames it into place
only when the writing succeeded (``os.replace``, atomic on one file system); on any failure the
temporary file is removed and the previous file, if any, is left as it was.
:func:`write_matrix_csv` writes a matrix as a headerless CSV file that way (the PC-1000
coefficient matrices of Eq. 37).
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path

import numpy as np

__all__ = ["atomic_path", "write_matrix_csv"]


@contextlib.contextmanager
def atomic_path(path) -> Iterator[Path]:
    """A temporary path beside ``path`` that replaces ``path`` when the ``with`` block succeeds.

    Parameters
    ----------
    path : str or path-like
        The file to write; its folder must exist.

    Yields
    ------
    pathlib.Path
        Where to write (same folder, a hidden temporary name).

    Examples
    --------
    >>> import tempfile, pathlib
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> with atomic_path(folder / "a.txt") as tmp:
    ...     _ = tmp.write_text("complete")
    >>> (folder / "a.txt").read_text()
    'complete'
    """
    target = Path(path)
    fd, name = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent)
    os.close(fd)
    tmp = Path(name)
    try:
        yield tmp
        os.replace(tmp, target)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            tmp.unlink()
        raise


def write_matrix_csv(path, matrix) -> Path:
    """Write a 2-D array as a CSV file without header or index, atomically.

    Used for the PC-1000 coefficient matrices of Eq. (37) (48 x 48). Numbers are written with
    full double precision (``repr`` round-trip), so reading the file back gives the same array.

    Parameters
    ----------
    path : str or path-like
        Output file; its folder must exist.
    matrix : array_like
        Real, finite, 2-D.

    Returns
    -------
    pathlib.Path
        The path written.

    Raises
    ------
    ValueError
        If ``matrix`` is not 2-D, is complex, or holds NaN or infinite entries.
    """
    a = np.asarray(matrix)
    if a.ndim != 2:
        raise ValueError(f"matrix must be 2-D, got shape {a.shape}")
    if np.iscomplexobj(a):
        raise ValueError("matrix must be real; take the real part explicitly if that is intended")
    a = a.astype(float)
    if not np.all(np.isfinite(a)):
        raise ValueError("matrix holds NaN or infinite entries")
    path = Path(path)
    with atomic_path(path) as tmp:
        np.savetxt(tmp, a, delimiter=",", fmt="%.17g")
    return path
