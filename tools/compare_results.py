"""Compare two output folders of ``python -m ssclib reproduce``, file by file and row by row.

    python tools/compare_results.py results-a/ results-b/ [--rows] [--columns model]

For every CSV file present in both folders it prints the largest relative difference
``|a - b| / max(|a|, |b|)`` of the computed values, with the row and column where it occurs;
``--rows`` adds one line per row. Beside it stands the largest difference scaled by the
largest magnitude of its column (of the whole matrix for the PC-1000 files), which is what a
small entry of a gain matrix should be judged by. A pair of values both smaller than ``--atol``
in magnitude (default 1e-10, in the file's units) counts as equal: such a value is zero up to
round-off (an undamped mode's real part, say), and its relative difference says nothing. The
computed values
are the columns whose name starts with ``model`` (``--columns`` chooses others, such as
``"error %"``); the headerless PC-1000 matrices are compared cell by cell. Key columns (text and
integer columns, such as ``mode`` and ``design``) must agree exactly, and so must the shapes.

Use it to see how much the results move between two environments, for example between the
oldest and the newest allowed library versions, or between one and two BLAS threads
(``OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1``).
"""

import argparse
import sys
from pathlib import Path

import numpy as np
import pandas as pd


def read(path):
    """One reproduce CSV as a DataFrame (the headerless PC-1000 matrices: floats, integer column names)."""
    if path.name.startswith("pc1000_"):
        return pd.read_csv(path, header=None, dtype=float)
    return pd.read_csv(path)


def relative_difference(a, b, atol=1e-10):
    """Elementwise ``|a - b| / max(|a|, |b|)``.

    0 where both magnitudes are below `atol` or both are NaN, inf where one is NaN.
    """
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    scale = np.maximum(np.abs(a), np.abs(b))
    with np.errstate(divide="ignore", invalid="ignore"):
        rel = np.where(scale >= atol, np.abs(a - b) / scale, 0.0)
    both_nan = np.isnan(a) & np.isnan(b)
    rel = np.where(both_nan, 0.0, np.where(np.isnan(a) | np.isnan(b), np.inf, rel))
    return rel


def compare(path_a, path_b, columns=None, atol=1e-10):
    """Relative differences of two reproduce CSV files.

    Parameters
    ----------
    path_a, path_b : pathlib.Path
        The two files.
    columns : list of str, optional
        Numeric columns to compare; default those whose name starts with ``model`` (all columns
        of a headerless matrix).
    atol : float
        Two values both smaller than this in magnitude count as equal.

    Returns
    -------
    keys : list of str
        A label per row (its key columns, or its index for a headerless matrix).
    cols : list
        The compared columns.
    rel : ndarray, shape (n_rows, len(cols))
        Relative differences.
    scaled : float
        The largest ``|a - b|`` divided by the largest magnitude of its column (of the whole
        table for a headerless matrix).
    """
    a, b = read(path_a), read(path_b)
    if a.shape != b.shape or list(a.columns) != list(b.columns):
        raise ValueError(f"{path_a.name}: shapes or columns differ: {a.shape} {list(a.columns)} "
                         f"vs {b.shape} {list(b.columns)}")
    floats = [c for c in a.columns if pd.api.types.is_float_dtype(a[c]) or pd.api.types.is_float_dtype(b[c])]
    key_cols = [c for c in a.columns if c not in floats]
    for c in key_cols:
        if not a[c].equals(b[c]):
            raise ValueError(f"{path_a.name}: key column {c!r} differs")
    if columns is None:
        columns = [c for c in floats if str(c).startswith("model")] if key_cols else floats
    missing = [c for c in columns if c not in floats]
    if missing:
        raise KeyError(f"columns {missing} are not numeric columns of {path_a.name}; numeric: {floats}")
    floats = list(columns)
    if key_cols:
        keys = [" ".join(str(v) for v in row if not pd.isna(v)) for row in a[key_cols].itertuples(index=False)]
    else:
        keys = [f"row {i}" for i in range(len(a))]
    va, vb = a[floats].to_numpy(dtype=float), b[floats].to_numpy(dtype=float)
    rel = relative_difference(va, vb, atol)
    diff, size = np.abs(va - vb), np.maximum(np.abs(va), np.abs(vb))
    if not key_cols:
        diff, size = diff.reshape(-1, 1), size.reshape(-1, 1)
    with np.errstate(invalid="ignore"):
        col_scale = np.nanmax(size, axis=0, initial=0.0)
        per_col = np.where(col_scale >= atol, np.nanmax(diff, axis=0, initial=0.0) / col_scale, 0.0)
    scaled = float(per_col.max(initial=0.0))
    return keys, floats, rel.reshape(len(a), len(floats)), scaled


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("a", type=Path, help="first output folder")
    parser.add_argument("b", type=Path, help="second output folder")
    parser.add_argument("--rows", action="store_true", help="print the largest difference of every row")
    parser.add_argument("--columns", nargs="+", help="numeric columns to compare (default: those "
                        "named model...); a file lacking one of them is skipped")
    parser.add_argument("--atol", type=float, default=1e-10,
                        help="two values both smaller than this in magnitude count as equal (default 1e-10)")
    args = parser.parse_args(argv)
    for d in (args.a, args.b):
        if not d.is_dir():
            raise ValueError(f"{d} must be an output folder of python -m ssclib reproduce")
    names = sorted(p.name for p in args.a.glob("*.csv") if (args.b / p.name).exists())
    only = sorted({p.name for p in args.a.glob("*.csv")} ^ {p.name for p in args.b.glob("*.csv")})
    if only:
        print("in one folder only: " + ", ".join(only))
    print(f"{'file':<20} {'rows':>4}  {'largest rel. diff':>17}  {'scaled':>7}  where")
    for name in names:
        try:
            keys, cols, rel, scaled = compare(args.a / name, args.b / name, args.columns, args.atol)
        except KeyError:
            if args.columns is None:
                raise
            continue
        if rel.size == 0:
            print(f"{name:<20} {len(keys):>4}  {'(no numbers)':>17}")
            continue
        i, j = np.unravel_index(np.argmax(rel), rel.shape)
        print(f"{name:<20} {len(keys):>4}  {rel[i, j]:>17.1e}  {scaled:>7.1e}  {keys[i]}, column {cols[j]}")
        if args.rows:
            for k, r in zip(keys, rel.max(axis=1)):
                print(f"    {r:8.1e}  {k}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
