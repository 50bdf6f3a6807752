"""The registry of reproduced tables behind ``python -m ssclib reproduce``.

Each published table of the paper is written as one CSV file by one function. A function is
registered under its file name with :func:`register`; :func:`write_tables` calls the registered
functions in registration order and writes what they return:

* a :class:`pandas.DataFrame` is written as a tidy table with a header: key columns first, then
  ``paper`` (the published value, blank where the paper has none) and ``model`` (the value this
  project computes), then optional extra columns;
* a 2-D :class:`numpy.ndarray` is written without header or index, as
  :func:`write_matrix_csv` does (the 48 x 48 PC-1000 coefficient matrices of Eq. (37)).

The files and their columns follow the project's reproduction contract, in this order:
``frequencies.csv``, ``table1.csv`` ... ``table5.csv``, ``parameters.csv``, ``fig5.csv``,
``pc1000_MFDRF.csv``, ``pc1000_LQDRF.csv``, ``pc1000_LQG.csv``.

The modules that compute the tables register them when they are imported. This module imports
nothing heavier than numpy and pandas; :func:`load_all` imports the registering modules listed in
:data:`REGISTERING_MODULES`.

Examples
--------
>>> import pandas as pd
>>> from ssclib import reproduce
>>> @reproduce.register("example.csv")
... def example():
...     return pd.DataFrame({"mode": [1], "paper": [1.0], "model": [1.0]})
>>> "example.csv" in reproduce.TABLES
True
>>> del reproduce.TABLES["example.csv"]
"""

from __future__ import annotations

import importlib
import time
from collections import OrderedDict
from collections.abc import Callable, Iterable
from pathlib import Path

import numpy as np
import pandas as pd

__all__ = [
    "TABLES",
    "REGISTERING_MODULES",
    "TableError",
    "register",
    "load_all",
    "write_matrix_csv",
    "write_table",
    "write_tables",
]

#: Registered table writers, in registration order: file name -> function of no arguments
#: returning a :class:`pandas.DataFrame` or a 2-D :class:`numpy.ndarray`.
TABLES: OrderedDict[str, Callable[[], object]] = OrderedDict()

#: Modules whose import registers tables, imported by :func:`load_all` in this order.
REGISTERING_MODULES: list[str] = ["ssclib.cli.contract"]


class TableError(RuntimeError):
    """A registered table could not be computed or written.

    Attributes
    ----------
    name : str
        File name of the table that failed.
    """

    def __init__(self, name: str, message: str):
        super().__init__(message)
        self.name = name


def register(name: str) -> Callable[[Callable[[], object]], Callable[[], object]]:
    """Register a table writer under the CSV file name ``name``.

    Parameters
    ----------
    name : str
        File name, for example ``"frequencies.csv"``. It must end in ``.csv``, contain no
        directory part, and not be registered already.

    Returns
    -------
    callable
        A decorator that records the function in :data:`TABLES` and returns it unchanged.

    Raises
    ------
    ValueError
        If ``name`` is not a plain ``.csv`` file name or is already registered.
    """
    if not isinstance(name, str) or not name.endswith(".csv") or Path(name).name != name:
        raise ValueError(
            f"table name {name!r} must be a plain file name ending in '.csv', "
            "for example 'frequencies.csv'"
        )
    if name in TABLES:
        raise ValueError(
            f"table {name!r} is already registered (by {TABLES[name].__module__}."
            f"{TABLES[name].__qualname__}); register each table once"
        )

    def decorator(func: Callable[[], object]) -> Callable[[], object]:
        if not callable(func):
            raise ValueError(f"table {name!r}: register a function, got {type(func).__name__}")
        TABLES[name] = func
        return func

    return decorator


def load_all() -> list[str]:
    """Import every module in :data:`REGISTERING_MODULES`, so that their tables are registered.

    Returns
    -------
    list of str
        The names of the registered tables after the imports, in registration order.
    """
    for module in REGISTERING_MODULES:
        importlib.import_module(module)
    return list(TABLES)


def write_matrix_csv(path, matrix) -> Path:
    """Write a 2-D array as a CSV file without header or index.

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
    np.savetxt(path, a, delimiter=",", fmt="%.17g")
    return path


def write_table(name: str, result, out_dir) -> int:
    """Write one table's ``result`` to ``out_dir / name``; return the number of rows written.

    Parameters
    ----------
    name : str
        File name of the table.
    result : pandas.DataFrame or numpy.ndarray
        A DataFrame is written with its header and without its index; a 2-D array is written
        headerless with :func:`write_matrix_csv`.
    out_dir : str or path-like
        Existing output folder.

    Raises
    ------
    ValueError
        If ``result`` is neither a DataFrame nor a 2-D array.
    """
    path = Path(out_dir) / name
    if isinstance(result, pd.DataFrame):
        result.to_csv(path, index=False)
        return len(result)
    if isinstance(result, np.ndarray):
        write_matrix_csv(path, result)
        return result.shape[0]
    raise ValueError(
        f"a table function must return a pandas DataFrame or a 2-D numpy array, "
        f"got {type(result).__name__}"
    )


def write_tables(
    out_dir,
    names: Iterable[str] | None = None,
    progress: Callable[[str], object] | None = print,
) -> list[Path]:
    """Compute the registered tables and write one CSV file each into ``out_dir``.

    Parameters
    ----------
    out_dir : str or path-like
        Output folder, created (with parents) if missing. Existing files of the same names are
        overwritten.
    names : iterable of str, optional
        Tables to write, in registration order regardless of the order given. Default: all
        registered tables.
    progress : callable or None, optional
        Called with one line per table as it is written, for example
        ``"wrote frequencies.csv (19 rows) in 0.1 s"``. Default ``print``; ``None`` is
        silent.

    Returns
    -------
    list of pathlib.Path
        The files written, in order.

    Raises
    ------
    ValueError
        If a name in ``names`` is not registered (the message lists the registered names).
    TableError
        If a table function raises or returns something that cannot be written. The message
        names the table; the original exception is chained as ``__cause__``.
    """
    if names is None:
        selected = list(TABLES)
    else:
        wanted = list(names)
        unknown = [n for n in wanted if n not in TABLES]
        if unknown:
            known = ", ".join(TABLES) or "none"
            raise ValueError(f"unknown table(s) {', '.join(unknown)}; registered tables: {known}")
        selected = [n for n in TABLES if n in set(wanted)]
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for name in selected:
        start = time.perf_counter()
        try:
            rows = write_table(name, TABLES[name](), out)
        except Exception as exc:  # noqa: BLE001 - re-raised with the table's name, chained
            raise TableError(
                name, f"table {name} failed: {type(exc).__name__}: {exc}"
            ) from exc
        elapsed = time.perf_counter() - start
        written.append(out / name)
        if progress is not None:
            progress(f"wrote {name} ({rows} rows) in {elapsed:.1f} s")
    return written
