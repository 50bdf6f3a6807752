"""The results of an ensemble of plausible models: its members and the spread of every entry
(chapter 7; the entries of Tables 1-5, Fig. 5 and the parameters).

The ensemble of the book ships as ``ssclib/data/ensemble.csv`` with ``ensemble.json``
(:func:`load_ensemble`), one row per member of :func:`ssclib.study.ensemble.run_ensemble`.
:meth:`Ensemble.summary` gives every entry's median and central 95 % band beside the paper and
the book's model; :meth:`Ensemble.fraction` answers a new question of the members in one call;
:func:`entry_rows` cuts one table of chapter 7 out of a summary.

Examples
--------
>>> from ssclib.study.ensemble_results import load_ensemble
>>> ens = load_ensemble()
>>> ens.size >= 200
True
>>> f = ens.fraction("LQG RP mode 12 (higher modes 0.001) >= 0")  # unstable at damping 0.001?
>>> 0.0 <= f.value <= 1.0
True
"""

from __future__ import annotations

import json
import os
import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np
import pandas as pd

from ..model.lab import LabParameters

__all__ = [
    "META_COLUMNS",
    "EnsembleFraction",
    "Ensemble",
    "load_ensemble",
    "ENTRY_HEADINGS",
    "entry_rows",
    "inside_counts",
    "paper_rows",
    "paper_layout",
    "outside_mark",
]

#: The columns of a member's row before its quantities: its number, seed, status (``ok`` or
#: ``failed``), the reason of a failure, wall-clock and processor seconds of its worker, the
#: fit's cost and residual evaluations. The fitted laboratory parameters (``lab <name>``) and
#: the entries of :func:`member_entries` follow.
META_COLUMNS = ("member", "seed", "status", "reason", "seconds", "cpu seconds", "fit cost", "fit nfev")
REQUIRED_COLUMNS = ("member", "seed", "status", "reason")


@dataclass(frozen=True)
class EnsembleFraction:
    """The answer of :meth:`Ensemble.fraction`: in how many members a condition holds.

    Attributes
    ----------
    condition : str
        The condition asked.
    count, members : int
        Members in which it holds, and members asked (those that have the quantities).
    value : float
        ``count / members``.
    low, high : float
        Clopper-Pearson 95 % interval of the fraction (how far 200 members pin it down).
    """

    condition: str
    count: int
    members: int
    value: float
    low: float
    high: float

    def __str__(self) -> str:
        return (f"{self.count} of {self.members} members ({100 * self.value:.0f} %; 95 % interval "
                f"{100 * self.low:.0f}-{100 * self.high:.0f} %): {self.condition}")


_CONDITION = re.compile(r"^\s*(?P<entry>.*\S)\s*(?P<op><=|>=|<|>|==)\s*(?P<value>[-+]?[0-9.]+(?:[eE][-+]?\d+)?)\s*$")
_OPS = {"<": np.less, "<=": np.less_equal, ">": np.greater, ">=": np.greater_equal, "==": np.equal}


class Ensemble:
    """The members of an ensemble of plausible models and their provenance.

    Made by :func:`run_ensemble` or read by :func:`load_ensemble`. ``members`` is the wide table
    of ``ensemble.csv`` (one row per member, :data:`META_COLUMNS`, ``lab <name>``, then one
    column per entry of :func:`member_entries`); ``provenance`` the dict of ``ensemble.json``.
    """

    def __init__(self, members: pd.DataFrame, provenance: Mapping | None = None) -> None:
        if not isinstance(members, pd.DataFrame):
            raise TypeError(f"members must be a pandas DataFrame, got {type(members).__name__}.")
        missing = [c for c in REQUIRED_COLUMNS if c not in members.columns]
        if missing:
            raise ValueError(f"members lacks the columns {missing} of an ensemble table.")
        if provenance is not None and not isinstance(provenance, Mapping):
            raise TypeError(f"provenance must be a dict (of ensemble.json) or None, got {type(provenance).__name__}.")
        self.members = members.reset_index(drop=True)
        self.provenance = dict(provenance or {})

    def __repr__(self) -> str:
        return f"Ensemble({self.size} members, {len(self.failures)} failed, seed {self.provenance.get('seed')})"

    @property
    def size(self) -> int:
        """Number of members, failed ones included."""
        return len(self.members)

    @property
    def ok(self) -> pd.DataFrame:
        """The members that converged (``status == 'ok'``): the ones every statistic is over."""
        return self.members[self.members["status"] == "ok"].reset_index(drop=True)

    @property
    def failures(self) -> pd.DataFrame:
        """The failed members: ``member`` and ``reason`` (stage and one-line error)."""
        f = self.members[self.members["status"] != "ok"]
        return f[["member", "reason"]].reset_index(drop=True)

    @property
    def entries(self) -> list:
        """The quantity columns (``lab <name>`` and the entries of :func:`member_entries`)."""
        return [c for c in self.members.columns if c not in META_COLUMNS]

    def _column(self, entry: str) -> pd.Series:
        if not isinstance(entry, str):
            raise TypeError(f"entry must be the name of an entry (a string), got {type(entry).__name__}.")
        if entry not in self.members.columns or entry in META_COLUMNS:
            import difflib

            close = difflib.get_close_matches(entry, self.entries, n=3)
            hint = f" (did you mean {', '.join(repr(c) for c in close)}?)" if close else ""
            raise KeyError(f"the ensemble has no entry {entry!r}{hint}; Ensemble.entries lists them.")
        return self.ok[entry].astype(float)

    def values(self, entry: str) -> np.ndarray:
        """The values of ``entry`` over the converged members that have it (blanks left out)."""
        v = self._column(entry).to_numpy()
        return v[np.isfinite(v)]

    def band(self, entry: str, level: float = 0.95) -> tuple:
        """``(median, low, high, members)`` of ``entry``: the bounds of the central ``level`` of
        the members' values (linear interpolation between order statistics)."""
        _check_level(level)
        v = self.values(entry)
        if v.size == 0:
            return (np.nan, np.nan, np.nan, 0)
        q = np.quantile(v, [0.5, (1 - level) / 2, (1 + level) / 2])
        return (float(q[0]), float(q[1]), float(q[2]), int(v.size))

    def reference(self) -> pd.DataFrame:
        """The book's values stored with the ensemble when it was computed (``entry``, ``paper``,
        ``model``, ``paper ±`` of :func:`member_entries`), and the stored fit's parameters as
        ``lab <name>`` (paper blank)."""
        from ..model.lab import LabParameters, lab_parameters

        ref = self.provenance.get("reference") or {}
        rows = [(e, *(np.nan if x is None else float(x) for x in (list(v) + [None] * 3)[:3])) for e, v in ref.items()]
        stored = lab_parameters()
        rows += [(f"lab {n}", np.nan, float(getattr(stored, n)), np.nan) for n in LabParameters.names()]
        return pd.DataFrame(rows, columns=["entry", "paper", "model", "paper ±"])

    def summary(self, reference: pd.DataFrame | None = None, level: float = 0.95) -> pd.DataFrame:
        """Every entry's median and central band beside the paper and the book's model.

        Parameters
        ----------
        reference : pandas.DataFrame, optional
            ``entry``, ``paper``, ``model`` (and ``paper ±``) of the book
            (:func:`member_entries` of ``Scenario()``); default the values stored in the
            provenance (:meth:`reference`).
        level : float
            Central fraction of the band (0.95: from the 2.5 % to the 97.5 % quantile).

        Returns
        -------
        pandas.DataFrame
            ``entry``, ``paper`` (blank where the paper has none), ``model``, ``median``,
            ``low``, ``high``, ``members`` (converged members that have a value), and
            ``paper inside``: whether the paper's value, read as the interval its printed digits
            allow (``paper ±`` half a unit of the last digit), meets the band; blank without a
            paper value or a band. One row per entry, in the order of the members' columns.
        """
        _check_level(level)
        if reference is not None:
            if not isinstance(reference, pd.DataFrame):
                raise TypeError(f"reference must be a DataFrame of entry, paper, model or None, got "
                                f"{type(reference).__name__}.")
            missing = [c for c in ("entry", "paper", "model") if c not in reference.columns]
            if missing:
                raise ValueError(f"reference lacks the columns {missing} (member_entries gives them).")
        stored = self.reference()
        ref = stored if reference is None else reference
        if "paper ±" not in ref:
            ref = ref.assign(**{"paper ±": np.nan})
        ref = pd.concat([ref, stored[~stored["entry"].isin(ref["entry"])]], ignore_index=True)
        ref = ref.drop_duplicates("entry").set_index("entry")
        rows = []
        for e in self.entries:
            med, lo, hi, n = self.band(e, level)
            p, m, h = (float(ref[c].get(e, np.nan)) for c in ("paper", "model", "paper ±"))
            h = 0.0 if np.isnan(h) else h
            inside = None if (np.isnan(p) or n == 0) else bool(lo - h <= p <= hi + h)
            rows.append((e, p, m, med, lo, hi, n, inside))
        return pd.DataFrame(rows, columns=["entry", "paper", "model", "median", "low", "high", "members",
                                           "paper inside"])

    def fraction(self, condition: str | Callable[[pd.Series], bool]) -> EnsembleFraction:
        """In what fraction of the converged members does ``condition`` hold?

        Parameters
        ----------
        condition : str or callable
            ``"<entry> <op> <number>"`` with ``op`` one of ``<``, ``<=``, ``>``, ``>=``, ``==``
            (members without a value of the entry are left out); or a function of one member's
            row (a :class:`pandas.Series` indexed by the entries) returning True or False,
            asked of every converged member.

        Returns
        -------
        EnsembleFraction

        Examples
        --------
        In what fraction of plausible models is mode 12 unstable under the reduced LQG when
        modes 7-19 have the damping 0.001 of Table 3?

        >>> ens = load_ensemble()
        >>> f = ens.fraction("LQG RP mode 12 (higher modes 0.001) >= 0")
        >>> f.members == len(ens.ok)
        True

        Does the reduced LQG destabilize mode 9 and leave mode 18 stable, both at once?

        >>> g = ens.fraction(lambda m: m["table4 LQG RP mode 9"] > 0 and m["table4 LQG RP mode 18"] < 0)
        >>> 0 <= g.count <= g.members
        True
        """
        ok = self.ok
        if isinstance(condition, str):
            m = _CONDITION.match(condition)
            if not m:
                raise ValueError(f"condition {condition!r} must read '<entry> <op> <number>' with op one of "
                                 f"{', '.join(_OPS)}, or be a function of a member's row.")
            v = self._column(m["entry"]).to_numpy()
            has = np.isfinite(v)
            hold = _OPS[m["op"]](v[has], float(m["value"]))
            count, members, text = int(hold.sum()), int(has.sum()), condition.strip()
        elif callable(condition):
            hold = []
            for _, r in ok.iterrows():
                try:
                    h = condition(r)
                except Exception as exc:  # noqa: BLE001 - named with the member, chained
                    raise ValueError(f"condition raised {type(exc).__name__}: {' '.join(str(exc).split())[:120]} "
                                     f"for member {r['member']}; it must return True or False for "
                                     "every converged member.") from exc
                if not isinstance(h, (bool, np.bool_)):
                    raise TypeError(f"condition must return True or False, got {type(h).__name__} "
                                    f"for member {r['member']}.")
                hold.append(bool(h))
            count, members = int(sum(hold)), len(hold)
            name = getattr(condition, "__name__", "")
            # a lambda's name is "<lambda>": say what it is instead
            text = name.replace("_", " ") if name.isidentifier() else "the condition asked"
        else:
            raise TypeError(f"condition must be a string or a function of a member's row, got "
                            f"{type(condition).__name__}.")
        if members == 0:
            raise ValueError(f"no converged member has the quantities of {text!r}.")
        from scipy.stats import binomtest

        ci = binomtest(count, members).proportion_ci(0.95, method="exact")
        return EnsembleFraction(text, count, members, count / members, float(ci.low), float(ci.high))

    def unstable_fraction(self, mode: int, higher_modes: float = 0.0) -> EnsembleFraction:
        """The fraction of members in which the reduced LQG (3 sensors) makes ``mode`` unstable.

        ``higher_modes`` is the damping ratio of modes 7-19: ``0`` (the paper's analysis, the
        roots of Table 4) or the Table 3 damping stored with the members (0.001).
        """
        if isinstance(mode, bool) or not isinstance(mode, (int, np.integer)) or not 1 <= mode <= 19:
            raise ValueError(f"mode must be a mode number 1-19, got {mode!r}.")
        if float(higher_modes) == 0.0:
            entry = f"table4 LQG RP mode {int(mode)}"
        else:
            entry = f"LQG RP mode {int(mode)} (higher modes {float(higher_modes):g})"
            if entry not in self.members.columns:
                raise KeyError(f"the members hold the LQG roots with higher-mode damping 0 and "
                               f"{self._stored_dampings()}, not {higher_modes!r}.")
        return self.fraction(f"{entry} >= 0")

    def _stored_dampings(self) -> str:
        found = sorted({m.group(1) for c in self.entries if (m := re.search(r"\(higher modes (.*)\)$", c))})
        return ", ".join(found) or "none"


def data_file(name: str) -> Path:
    return Path(str(resources.files("ssclib").joinpath("data", name)))


def load_ensemble(path: str | os.PathLike | None = None) -> Ensemble:
    """The shipped ensemble (``ssclib/data/ensemble.csv`` and ``ensemble.json``), or the one at
    ``path`` (a folder holding both, or the CSV file with its JSON beside it)."""
    if path is None:
        csv = data_file("ensemble.csv")
    else:
        if not isinstance(path, (str, os.PathLike)):
            raise TypeError(f"path must be a folder or file path or None, got {type(path).__name__}.")
        path = Path(path)
        csv = path / "ensemble.csv" if path.is_dir() else path
    if not csv.is_file():
        raise FileNotFoundError(f"no ensemble at {csv}; compute one with "
                                "`python -m ssclib ensemble --n 200 --out DIR`.")
    try:
        members = pd.read_csv(csv, keep_default_na=False, na_values=[""])
    except (ValueError, UnicodeDecodeError) as exc:  # pandas' EmptyDataError and ParserError are ValueErrors
        raise ValueError(f"{csv} is not an ensemble table ({type(exc).__name__}: "
                         f"{' '.join(str(exc).split())[:100]}).") from None
    missing = [c for c in REQUIRED_COLUMNS if c not in members.columns]
    if missing:
        raise ValueError(f"{csv} is not an ensemble table: it lacks the columns {missing}.")
    members["reason"] = members["reason"].fillna("").astype(str)
    prov_path = csv.with_suffix(".json")
    try:
        provenance = json.loads(prov_path.read_text(encoding="utf-8")) if prov_path.is_file() else {}
    except (ValueError, UnicodeDecodeError) as exc:
        raise ValueError(f"{prov_path} is not the JSON provenance of an ensemble ({type(exc).__name__}).") from None
    if not isinstance(provenance, dict):
        raise ValueError(f"{prov_path} is not the JSON provenance of an ensemble (not an object).")
    return Ensemble(members, provenance)


def _check_level(level) -> None:
    if isinstance(level, bool) or not isinstance(level, (int, float, np.integer, np.floating)):
        raise TypeError(f"level must be a number between 0 and 1, got {type(level).__name__}.")
    if not 0 < level < 1:
        raise ValueError(f"level must lie between 0 and 1, got {level!r}.")


def _summary_frame(summary, needed: tuple, name: str = "summary") -> pd.DataFrame:
    if not isinstance(summary, pd.DataFrame):
        raise TypeError(f"{name} must be the DataFrame of Ensemble.summary, got {type(summary).__name__}.")
    if "entry" not in summary.columns:
        summary = summary.reset_index()
    missing = [c for c in needed if c not in summary.columns]
    if missing:
        raise ValueError(f"{name} lacks the columns {missing} of Ensemble.summary.")
    return summary


#: Headings of :func:`entry_rows` for a table of the book (``{column: heading}``).
ENTRY_HEADINGS = {"entry": "entry", "paper": "paper", "model": "book", "median": "median",
                  "low": "2.5 %", "high": "97.5 %", "inside": "inside"}


def entry_rows(summary: pd.DataFrame, prefix: str) -> pd.DataFrame:
    """The rows of an :meth:`Ensemble.summary` whose entry starts with ``prefix`` and that have
    a paper value, with ``inside`` spelled ``yes`` / ``no``: one table of chapter 7.

    Parameters
    ----------
    summary : pandas.DataFrame
        :meth:`Ensemble.summary`, with ``entry`` as a column or as the index.
    prefix : str
        Start of the entries' names, e.g. ``"table2 "``.

    Returns
    -------
    pandas.DataFrame
        The columns of :data:`ENTRY_HEADINGS`, one row per entry.

    Raises
    ------
    ValueError
        No entry starts with ``prefix``.

    Examples
    --------
    >>> s = pd.DataFrame({"entry": ["table2 a", "table2 b", "fig5 c"], "paper": [1.0, None, 2.0],
    ...                   "model": [1.1, 1.2, 2.1], "median": [1.0, 1.2, 2.0], "low": [0.9, 1.1, 1.9],
    ...                   "high": [1.2, 1.3, 2.2], "paper inside": [True, None, True]})
    >>> entry_rows(s, "table2 ")[["entry", "inside"]].to_dict("records")
    [{'entry': 'table2 a', 'inside': 'yes'}]
    """
    summary = _summary_frame(summary, (*[c for c in ENTRY_HEADINGS if c != "inside"], "paper inside"))
    if not isinstance(prefix, str):
        raise TypeError(f"prefix must be a string (the start of the entries' names), got {type(prefix).__name__}.")
    rows = summary[summary["entry"].astype(str).str.startswith(prefix)]
    if rows.empty:
        raise ValueError(f"no entry of the summary starts with {prefix!r}.")
    rows = rows[rows["paper"].notna()].reset_index(drop=True)
    rows = rows.assign(inside=rows["paper inside"].map({True: "yes", False: "no"}))
    return rows[list(ENTRY_HEADINGS)]


def inside_counts(summary: pd.DataFrame) -> dict[str, tuple[int, int]]:
    """For each published table (``frequency``, ``table2`` ... ``fig5``): how many of the paper's
    entries that the members give lie inside the ensemble's band, and of how many.

    Parameters
    ----------
    summary : pandas.DataFrame
        :meth:`Ensemble.summary`, with ``entry`` as a column or as the index.

    Returns
    -------
    dict
        ``{table: (inside, entries)}``, in the order the tables first appear.

    Examples
    --------
    >>> s = pd.DataFrame({"entry": ["table2 a", "table2 b", "fig5 c", "table3 d"],
    ...                   "paper": [1.0, 2.0, 3.0, None], "members": [200, 200, 200, 200],
    ...                   "paper inside": [True, False, True, None]})
    >>> inside_counts(s)
    {'table2': (1, 2), 'fig5': (1, 1)}
    """
    summary = _summary_frame(summary, ("entry", "paper", "members", "paper inside"))
    pub = summary[summary["paper"].notna() & (summary["members"] > 0)]
    tables = pub["entry"].str.split().str[0]
    return {t: (int(pub.loc[tables == t, "paper inside"].astype(bool).sum()), int((tables == t).sum()))
            for t in dict.fromkeys(tables)}


_TABLE_ENTRY = re.compile(r"^table(?P<n>[2-5]) (?P<column>.+) mode (?P<mode>\d+)$")
#: The marks of :func:`paper_layout`: the paper's value above or below the ensemble's band.
OUTSIDE_MARKS = {"above": " \u25b2", "below": " \u25bc"}


def outside_mark(cell: object) -> bool:
    """Whether a cell of :func:`paper_layout` carries the mark of a value outside the band
    (the test to give :func:`ssclib.notebook.show`'s ``highlight``)."""
    return isinstance(cell, str) and cell.endswith(tuple(OUTSIDE_MARKS.values()))


def paper_rows(summary: pd.DataFrame, table: int) -> pd.DataFrame:
    """One published table of the paper (2-5) from an :meth:`Ensemble.summary`, one row per
    entry with a paper value, labelled as the paper labels it.

    Parameters
    ----------
    summary : pandas.DataFrame
        :meth:`Ensemble.summary`, with ``entry`` as a column or as the index.
    table : int
        2, 3, 4 or 5.

    Returns
    -------
    pandas.DataFrame
        ``mode``, ``column`` (the paper's design or column, e.g. ``LQR``, ``open loop RP``),
        ``paper``, ``model``, ``median``, ``low``, ``high``, ``members`` and ``side``: where the
        paper's value lies against the band (``inside``, ``above``, ``below``; ``no band``
        where no member has a value).

    Raises
    ------
    ValueError
        ``table`` is not 2-5, or the summary has no entry of it.

    Examples
    --------
    >>> s = pd.DataFrame({"entry": ["table2 LQR mode 1", "table2 LQR mode 2"],
    ...                   "paper": [0.62, 0.23], "model": [0.61, 0.22], "median": [0.61, 0.22],
    ...                   "low": [0.60, 0.21], "high": [0.63, 0.225], "members": [200, 200],
    ...                   "paper inside": [True, False]})
    >>> paper_rows(s, 2)[["mode", "column", "side"]].to_dict("records")
    [{'mode': 1, 'column': 'LQR', 'side': 'inside'}, {'mode': 2, 'column': 'LQR', 'side': 'above'}]
    """
    if table not in (2, 3, 4, 5):
        raise ValueError(f"table must be one of the paper's Tables 2-5, got {table!r}.")
    if "entry" not in summary.columns:
        summary = summary.reset_index()
    rows = []
    for r in summary.itertuples(index=False):
        m = _TABLE_ENTRY.match(r.entry)
        if m is None or int(m["n"]) != table or not np.isfinite(r.paper):
            continue
        if r.members == 0 or not np.isfinite(r.low):
            side = "no band"
        elif bool(r._asdict().get("paper inside", r.low <= r.paper <= r.high)) is True:
            side = "inside"
        else:
            side = "above" if r.paper > r.high else "below"
        rows.append((int(m["mode"]), m["column"], r.paper, r.model, r.median, r.low, r.high,
                     int(r.members), side))
    if not rows:
        raise ValueError(f"the summary has no entry of Table {table} with a paper value.")
    return pd.DataFrame(rows, columns=["mode", "column", "paper", "model", "median", "low", "high",
                                       "members", "side"])


def paper_layout(summary: pd.DataFrame, table: int) -> pd.DataFrame:
    """One published table in the paper's layout: a row per mode, a column per design (or
    Table 4 column), each cell the paper's value as printed, marked \u25b2 (above) or \u25bc
    (below) where it lies outside the ensemble's band (:func:`outside_mark`).

    Examples
    --------
    >>> s = pd.DataFrame({"entry": ["table2 LQR mode 1", "table2 LQR mode 2"],
    ...                   "paper": [0.62, 0.23], "model": [0.61, 0.22], "median": [0.61, 0.22],
    ...                   "low": [0.60, 0.21], "high": [0.63, 0.225], "members": [200, 200],
    ...                   "paper inside": [True, False]})
    >>> paper_layout(s, 2)["LQR"].tolist()
    ['0.62', '0.23 \u25b2']
    """
    rows = paper_rows(summary, table)
    cells = [np.format_float_positional(p, trim="-") + OUTSIDE_MARKS.get(side, "")
             for p, side in zip(rows["paper"], rows["side"])]
    wide = rows.assign(cell=cells).pivot(index="mode", columns="column", values="cell")
    wide = wide[list(dict.fromkeys(rows["column"]))].fillna("\u2013")
    wide.columns.name = None
    return wide.reset_index()
