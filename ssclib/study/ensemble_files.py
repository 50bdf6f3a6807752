"""The files of an ensemble run (chapter 7): one CSV file per member, the combined table and
its provenance, each written whole or not at all.

The members of :func:`ssclib.study.ensemble.run_ensemble` are written one by one as
``members/member-0007.csv`` (under a temporary name, then renamed into place), so that a
stopped run is resumed from the folder; then ``ensemble.csv`` (one row per member: the
frequencies of Table 4, the entries of Tables 1-5 and Fig. 5, the parameters) and
``ensemble.json`` (seed, versions, machine, the earlier runs). Private helpers of the runner;
nothing here is public.
"""

from __future__ import annotations

import json
import os
import platform
import re
from pathlib import Path

import numpy as np
import pandas as pd

from .ensemble_results import META_COLUMNS

__all__: list[str] = []

_MEMBER_FILE = re.compile(r"^member-(\d+)\.csv$")


def _member_path(folder: Path, index: int) -> Path:
    return folder / f"member-{int(index):04d}.csv"


def _write_text(path: Path, text: str) -> None:
    """Write ``text`` to a temporary file beside ``path``, flush it to disk, rename it into place."""
    import secrets

    from ..fileio import replace_into_place

    tmp = path.with_name(f".{path.name}.{secrets.token_hex(4)}.tmp")
    fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
    try:
        with open(fd, "w", encoding="utf-8") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    replace_into_place(tmp, path)


def _write_frame(path: Path, frame: pd.DataFrame) -> None:
    from ..fileio import replace_into_place, write_temporary

    replace_into_place(write_temporary(path, frame), path)


def _read_members(folder: Path, seed: int) -> dict:
    """``{index: row}`` of the member files in ``folder`` (all of the same ``seed``)."""
    out = {}
    if not folder.is_dir():
        return out
    for p in sorted(folder.iterdir()):
        m = _MEMBER_FILE.match(p.name)
        if not m:
            continue
        row = pd.read_csv(p, keep_default_na=False, na_values=[""])
        if len(row) != 1 or "member" not in row or "seed" not in row:
            raise ValueError(f"{p} is not a member file of an ensemble (one row with member and seed); "
                             "move it away or give another folder.")
        r = row.iloc[0]
        if int(r["member"]) != int(m.group(1)):
            raise ValueError(f"{p} holds member {int(r['member'])}, not {int(m.group(1))}; move it away.")
        if int(r["seed"]) != int(seed):
            raise ValueError(f"{folder} holds members of the ensemble of seed {int(r['seed'])}, not {seed}; "
                             f"give --seed {int(r['seed'])} to resume it, or another folder.")
        out[int(r["member"])] = r.to_dict()
    return out


def _sig(v, digits: int):
    if isinstance(v, (float, np.floating)) and np.isfinite(v):
        return float(f"{float(v):.{digits}g}")
    return v


def _combine(rows: list) -> pd.DataFrame:
    """One row per member, sorted, columns in the order first seen (META, lab, entries)."""
    cols = list(META_COLUMNS)
    for r in rows:
        cols += [c for c in r if c not in cols]
    df = pd.DataFrame([{c: r.get(c, np.nan) for c in cols} for r in rows], columns=cols)
    df = df.sort_values("member", kind="stable").reset_index(drop=True)
    df["reason"] = df["reason"].fillna("").astype(str)
    return df


def _stat(members: pd.DataFrame, column: str, kind: str):
    v = members[column].to_numpy(float)
    if not np.isfinite(v).any():
        return None
    return float(np.nanmedian(v) if kind.startswith("median") else np.nanmean(v))


def _previous_runs(out: Path) -> list:
    """The runs recorded in ``out/ensemble.json`` by earlier calls (the folder's history)."""
    try:
        runs = json.loads((out / "ensemble.json").read_text(encoding="utf-8")).get("runs", [])
    except (OSError, ValueError):
        return []
    return runs if isinstance(runs, list) else []


def _git_commit() -> str | None:
    import subprocess

    here = Path(__file__).resolve().parent
    try:
        res = subprocess.run(["git", "rev-parse", "HEAD"], cwd=here, capture_output=True, text=True, timeout=10)
    except (OSError, subprocess.SubprocessError):
        return None
    return res.stdout.strip() or None if res.returncode == 0 else None


def _versions() -> dict:
    import scipy

    import ssclib

    out = {"ssclib": ssclib.__version__, "python": platform.python_version(), "numpy": np.__version__,
           "scipy": scipy.__version__, "pandas": pd.__version__}
    try:
        import control

        out["control"] = control.__version__
    except ImportError:  # pragma: no cover - a dependency of the package
        pass
    return out
