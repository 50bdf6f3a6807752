"""An ensemble of plausible laboratory models, and how sure each conclusion of the book is (chapter 7).

The book rests on one reconstruction of the laboratory structure (:mod:`ssclib.calibration`):
the parameter set that fits the published frequencies and rate-feedback roots best. Others fit
them about as well. An ensemble member is a refit of the same calibration (same parameters,
bounds and weights, warm-started from the stored fit) to targets perturbed by their
uncertainty, and every result of the book recomputed on it with the chapters' own code
(:func:`member_entries`, the methods of :class:`~ssclib.study.Study`). The spread of a result
over the members says how far it depends on the choice of the reconstruction.

The uncertainty of the targets (:class:`Perturbation`)
------------------------------------------------------
Two parts, drawn independently for every member from its own seed:

* **Rounding.** A published number is known only to the last digit printed. Each target is
  drawn uniformly within +-half a unit of its last printed digit, read from the printed value
  itself in ``ssclib/data/paper.json`` (which keeps the paper's trailing zeros): ``0.0304`` is
  +-0.00005, ``-2.1`` is +-0.05 (:func:`printed_half_units`). One exception: a column whose every
  entry ends in ``.0`` (the open-loop frequencies of Table 4, all of Tables 3 and 5) was printed
  as whole numbers, the ``.0`` being the text recovery's (no table prints an index as
  ``10675.0``); its unit is 1, so the frequencies are +-0.5 rad/s, as chapter 1 reads them. The
  published gains of Table 1, inputs of the fit, are rounded the same way (+-0.00005 lb-s/in.;
  the six distinct entries of each symmetric matrix, mirrored).
* **Misfit (residual bootstrap).** No parameter set of the model reproduces the targets
  exactly: the stored fit leaves log-ratio residuals ``ln(paper / model)`` of a few per cent
  (:func:`ssclib.calibration.fit.fit_report`). Within each residual group of
  :data:`ssclib.calibration.fit.FIT_WEIGHTS` (frequencies 1-6, frequencies 7-19, DRF real
  parts, DRF damping ratios), the group's residuals, centred on their mean, are drawn with
  replacement and added to the (rounded) targets in log space: each member's targets differ
  from the paper's by a misfit of the size the book's own model has.

Left fixed: the measured open-loop damping of modes 1-6 (Table 4), which the study reads from
the paper as the structure's inherent damping, and every setting of the
:class:`~ssclib.study.Scenario` but its laboratory parameters.

A member is *failed*, counted and reported with its reason, never dropped silently, when the
fit raises, when it ends with a cost above ``max_cost_ratio`` times the stored fit's, or when a
design of the study raises (``status`` and ``reason`` of its row).

Running it (:func:`run_ensemble`, ``python -m ssclib ensemble``)
-------------------------------------------------------------------
Members are computed in parallel by :class:`joblib.Parallel` (the ``loky`` backend on all local
cores by default; ``n_jobs`` chooses), with a ``tqdm`` progress bar on stderr. Member ``i``'s
seed is ``numpy.random.SeedSequence(seed, spawn_key=(i,))``, the ``i``-th child of
``SeedSequence(seed).spawn``, so a member does not depend on the ensemble's size or on the order
in which members finish. Each finished member is written at once as one small CSV file
(``members/member-0007.csv``, under a temporary name then renamed into place), so a run that is
stopped can be resumed: the members already in the folder are skipped. Then the combined
``ensemble.csv`` (one row per member, one column per quantity) and its provenance
``ensemble.json`` are written the same way. The same run goes to a cluster through joblib's Dask
backend: ``with joblib.parallel_config(backend="dask"):`` around :func:`run_ensemble`, with a
``dask.distributed.Client`` connected (README, "The ensemble of plausible models").

The results (:class:`Ensemble`)
-------------------------------
The ensemble of the book ships as ``ssclib/data/ensemble.csv`` with ``ensemble.json``
(:func:`load_ensemble`). :meth:`Ensemble.summary` gives every entry's median and central 95 %
band beside the paper and the book's model; :meth:`Ensemble.fraction` answers a new question of
the members in one call.

Examples
--------
>>> from ssclib.study.ensemble import load_ensemble
>>> ens = load_ensemble()
>>> ens.size >= 200
True
>>> f = ens.fraction("LQG RP mode 12 (higher modes 0.001) >= 0")  # unstable at damping 0.001?
>>> 0.0 <= f.value <= 1.0
True
"""

from __future__ import annotations

import datetime
import decimal
import functools
import json
import os
import platform
import re
import sys
import time
import traceback
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np
import pandas as pd

from ..model.lab import LabParameters
from .study import Study

__all__ = [
    "ENSEMBLE_SEED",
    "ENSEMBLE_SIZE",
    "MAX_COST_RATIO",
    "META_COLUMNS",
    "Perturbation",
    "printed_half_units",
    "fit_log_residuals",
    "member_seed",
    "member_targets",
    "member_entries",
    "compute_member",
    "run_ensemble",
    "EnsembleFraction",
    "Ensemble",
    "load_ensemble",
    "ensemble_summary",
    "ENTRY_HEADINGS",
    "entry_rows",
]

#: Seed of the book's ensemble (the year of the paper).
ENSEMBLE_SEED = 1990
#: Number of members of the book's ensemble.
ENSEMBLE_SIZE = 200
#: A member whose refit ends above this multiple of the stored fit's cost has not converged.
MAX_COST_RATIO = 10.0
#: The columns of a member's row before its quantities: its number, seed, status (``ok`` or
#: ``failed``), the reason of a failure, wall-clock and processor seconds of its worker, the
#: fit's cost and residual evaluations. The fitted laboratory parameters (``lab <name>``) and
#: the entries of :func:`member_entries` follow.
META_COLUMNS = ("member", "seed", "status", "reason", "seconds", "cpu seconds", "fit cost", "fit nfev")
_REQUIRED = ("member", "seed", "status", "reason")

_FLOAT_DIGITS = 6  # significant digits of the shipped quantities


# -- the perturbation model -------------------------------------------------------------------
@functools.lru_cache(maxsize=1)
def _printed_paper() -> dict:
    """paper.json with every number as the :class:`decimal.Decimal` printed (trailing zeros kept)."""
    text = resources.files("ssclib").joinpath("data/paper.json").read_text(encoding="utf-8")
    return json.loads(text, parse_float=decimal.Decimal)


def _half_units(values) -> np.ndarray:
    """Half a unit of the last printed digit of each value of one printed column.

    A column whose every entry ends in ``.0`` was printed as whole numbers (module docstring).
    """
    vals = [decimal.Decimal(v) if not isinstance(v, decimal.Decimal) else v for v in values]
    exps = np.array([v.as_tuple().exponent for v in vals], dtype=int)
    whole = all(e == -1 and v == v.to_integral_value() for e, v in zip(exps, vals))
    if whole:
        exps = np.zeros_like(exps)
    # 5 x 10^(e - 1) from its decimal form: correctly rounded on every numpy (a float power of
    # 10 is not: numpy 1.26's gives 0.049999999999999996 for 0.5 x 10^-1)
    return np.array([float(decimal.Decimal(5).scaleb(int(e) - 1)) for e in exps])


def printed_half_units() -> dict:
    """Half a unit of the last printed digit of every calibration target and published gain.

    Returns
    -------
    dict
        In the form of :func:`ssclib.calibration.fit.calibration_data`: ``omega`` (19, rad/s),
        ``drf_rp`` and ``drf_zeta`` (``{'MFDRF': (6,), 'LQDRF': (6,)}``, 1/s and damping
        ratio), ``D`` (``{design: (3, 3)}``, lb-s/in.).

    Examples
    --------
    >>> h = printed_half_units()
    >>> float(h["omega"][0]), float(h["drf_rp"]["MFDRF"][0]), float(h["drf_zeta"]["MFDRF"][1])
    (0.5, 0.05, 5e-05)
    """
    from ..model.lab import N_R

    raw = _printed_paper()["tables"]
    t4, t2, t1 = raw["4"]["columns"], raw["2"]["columns"], raw["1"]["designs"]
    designs = ("MFDRF", "LQDRF")
    return {
        "omega": _half_units(t4["open loop IP"]),
        "drf_rp": {d: _half_units(t4[f"{d} RP"])[:N_R] for d in designs},
        "drf_zeta": {d: _half_units(t2[d])[:N_R] for d in designs},
        "D": {d: _half_units(np.ravel(t1[d])).reshape(3, 3) for d in designs},
    }


def _target_labels(data: dict) -> list:
    """``(group, label, key path)`` of every target, in the order of the fit's residuals."""
    from ..calibration.fit import FIT_WEIGHTS
    from ..model.lab import N_R

    low, high = list(FIT_WEIGHTS)[:2]
    out = [(low if i < N_R else high, f"omega {i + 1}", ("omega", i)) for i in range(len(data["omega"]))]
    for d in ("MFDRF", "LQDRF"):
        out += [("DRF root", f"{d} RP {i + 1}", ("drf_rp", d, i)) for i in range(N_R)]
        out += [("DRF damping", f"{d} zeta {i + 1}", ("drf_zeta", d, i)) for i in range(N_R)]
    return out


def fit_log_residuals(parameters: LabParameters | None = None) -> dict[str, np.ndarray]:
    """The stored fit's log-ratio residuals ``ln(paper / model)`` per residual group.

    Unweighted (the weights of :data:`ssclib.calibration.fit.FIT_WEIGHTS` divided out), from
    :func:`ssclib.calibration.fit.fit_report` at ``parameters`` (default the stored fit).

    Returns
    -------
    dict
        ``{group: ndarray}``, the groups of ``FIT_WEIGHTS``, entries in the order of the targets.
    """
    from ..calibration.fit import fit_report
    from ..model.lab import lab_parameters

    rep = fit_report(lab_parameters() if parameters is None else parameters)
    out = {}
    for group, g in rep.groupby("group", sort=False):
        out[group] = np.log(g["paper"].to_numpy(float) / g["model"].to_numpy(float))
    return out


def _copy_data(data: dict) -> dict:
    return {k: ({d: np.array(v, dtype=float) for d, v in val.items()} if isinstance(val, dict)
                else np.array(val, dtype=float)) for k, val in data.items()}


@dataclass(frozen=True)
class Perturbation:
    """The uncertainty model of the calibration targets (module docstring).

    Attributes
    ----------
    rounding : bool
        Draw each target uniformly within +-half a unit of its last printed digit.
    bootstrap : bool
        Add, per residual group, the stored fit's centred log residuals drawn with replacement.
    gains : bool
        Round the published gains of Table 1 too (they are inputs of the fit).
    """

    rounding: bool = True
    bootstrap: bool = True
    gains: bool = True

    def __post_init__(self):
        for name in ("rounding", "bootstrap", "gains"):
            if not isinstance(getattr(self, name), (bool, np.bool_)):
                raise TypeError(f"Perturbation.{name} must be True or False, got {getattr(self, name)!r}.")

    def describe(self) -> str:
        """One line for the provenance."""
        parts = []
        if self.rounding:
            parts.append("targets uniform within +-half a unit of their last printed digit")
        if self.gains:
            parts.append("Table 1 gains likewise (symmetric)")
        if self.bootstrap:
            parts.append("plus, per residual group, the stored fit's centred log residuals resampled "
                         "with replacement, added in log space")
        return "; ".join(parts) or "none (the published targets)"

    def targets(self, rng: np.random.Generator, base: dict | None = None, residuals: dict | None = None) -> dict:
        """Perturbed calibration data, in the form of :func:`ssclib.calibration.fit.calibration_data`.

        Parameters
        ----------
        rng : numpy.random.Generator
            The member's generator; the draws are made in a fixed order (rounding of the
            targets, of the gains, then the bootstrap), so one seed gives one set of targets.
        base : dict, optional
            The published data (default :func:`~ssclib.calibration.fit.calibration_data`).
        residuals : dict, optional
            ``{group: log residuals}`` (default :func:`fit_log_residuals`).
        """
        from ..calibration.fit import calibration_data

        if not isinstance(rng, np.random.Generator):
            raise TypeError(f"rng must be a numpy.random.Generator, got {type(rng).__name__}.")
        data = _copy_data(calibration_data() if base is None else base)
        labels = _target_labels(data)
        half = printed_half_units()

        def at(d, path):
            return d[path[0]][path[1]] if len(path) == 2 else d[path[0]][path[1]][path[2]]

        def put(d, path, v):
            if len(path) == 2:
                d[path[0]][path[1]] = v
            else:
                d[path[0]][path[1]][path[2]] = v

        if self.rounding:
            u = rng.uniform(-1.0, 1.0, len(labels))
            for k, (_, _, path) in enumerate(labels):
                put(data, path, at(data, path) + u[k] * at(half, path))
        if self.gains:
            iu = np.triu_indices(3)
            for d in ("MFDRF", "LQDRF"):
                du = np.zeros((3, 3))
                du[iu] = rng.uniform(-1.0, 1.0, len(iu[0])) * half["D"][d][iu]
                data["D"][d] = data["D"][d] + du + np.triu(du, 1).T
        if self.bootstrap:
            res = fit_log_residuals() if residuals is None else residuals
            for group in dict.fromkeys(g for g, _, _ in labels):
                paths = [p for g, _, p in labels if g == group]
                e = np.asarray(res[group], float)
                e = e - e.mean()
                draw = e[rng.integers(0, e.size, len(paths))]
                for path, eps in zip(paths, draw):
                    put(data, path, at(data, path) * np.exp(eps))
        return data


def member_seed(seed: int, index: int) -> np.random.SeedSequence:
    """The seed sequence of member ``index`` of the ensemble of ``seed``: the ``index``-th child
    of ``numpy.random.SeedSequence(seed).spawn``, independent of the ensemble's size."""
    for name, v in (("seed", seed), ("index", index)):
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 0:
            raise ValueError(f"{name} must be an integer >= 0, got {v!r}.")
    return np.random.SeedSequence(int(seed), spawn_key=(int(index),))


def member_targets(index: int, seed: int = ENSEMBLE_SEED, perturbation: Perturbation | None = None) -> dict:
    """The perturbed calibration targets of member ``index`` (reproducible from the seed)."""
    perturbation = Perturbation() if perturbation is None else perturbation
    return perturbation.targets(np.random.default_rng(member_seed(seed, index)))


# -- one member -------------------------------------------------------------------------------
def _decimal_half_unit(v) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, decimal.Decimal)):
        return np.nan
    return 0.5 * 10.0 ** (v.as_tuple().exponent if isinstance(v, decimal.Decimal) else 0)


class _PaperRounding:
    """Half a unit of the last printed digit of each published value of an entry."""

    def __init__(self) -> None:
        raw = _printed_paper()
        self.tables = raw["tables"]
        self.fig5 = raw["fig5"]["features"]
        self.values = raw["values"]

    def column(self, n: int, label: str, mode: int) -> float:
        cols = self.tables[str(n)]["columns"]
        return float(_half_units(cols[label])[mode - 1]) if label in cols else np.nan

    def gain(self, design: str, actuator: int, sensor: int) -> float:
        designs, gp = self.tables["1"]["designs"], self.tables["1"]["grid_points"]
        if design not in designs:
            return np.nan
        return _decimal_half_unit(designs[design][gp.index(actuator)][gp.index(sensor)])

    def parameter(self, name: str) -> float:
        if name.startswith("MFDRF") and name.endswith("gamma"):  # a row sum of three printed gains
            return float(np.max(np.sum(_half_units(np.ravel(self.tables["1"]["designs"]["MFDRF"])).reshape(3, 3), 1)))
        v = self.values.get(name, {}).get("value")
        return _decimal_half_unit(v)


def member_entries(study: Study) -> pd.DataFrame:
    """Every result of the book that the ensemble follows, for one study: ``entry``, ``paper``,
    ``model`` and ``paper ±`` (half a unit of the paper's last printed digit, the module
    docstring's rounding; blank without a paper value).

    All from the study's own methods, the code of the chapters (``study.tables``, ``study.lq``,
    ``study.drf``, ``study.vlab``). Entries are named after the table, the design and the mode
    (the reproduction contract's ``ensemble.csv``):

    * ``frequency mode k (Hz)``: the 19 natural frequencies (paper: Table 4 IP / 2 pi);
    * ``table1 D actuator a sensor s``: the gains of ``MFDRF``, ``LQDRF`` and
      ``LQDRF (exact optimum)`` (lb-s/in.);
    * ``table2 D mode k``, ``table3 D mode k``, ``table5 D mode k``: the paper's designs and
      ``LQDRF (exact optimum)``; ``table4 C mode k``: the paper's columns and
      ``LQDRF (exact optimum) RP`` (1/s);
    * ``fig5 F Q``: the Fig. 5 features (``first peak frequency`` ...; Hz, in./lb), the
      experiment magnitude from the virtual lab's single-period measurement;
    * ``parameter N``: every row of ``study.tables.parameters()`` (``LQR R`` is the 3 % rule's
      ``r``, ``LQG stabilizing higher-mode damping`` the smallest damping of modes 7-19 that
      stabilizes the reduced LQG, ``MFDRF gamma``, ``LQDRF beta`` ...);
    * ``table5 reading Q_R X, R Y: LQG/LQR mode 6``: the mode-6 ratio under each reading of
      chapter 2 (:meth:`ssclib.study.lq_table5.LQTable5.table5_readings`);
    * ``LQG RP mode k (higher modes 0.001)``: the reduced LQG's roots with the Table 3 damping
      (1/s); with zero damping they are ``table4 LQG RP mode k``.

    Blank (NaN) where the study has no value (an index of a loop that is unstable).
    """
    from ..model import paper

    pr = _PaperRounding()
    rows = []
    t = study.tables
    two_pi = 2 * np.pi

    freq = t.frequencies()
    for r in freq.itertuples(index=False):
        rows.append((f"frequency mode {r.mode} (Hz)", r.paper / two_pi, r.model / two_pi,
                     pr.column(4, "open loop IP", int(r.mode)) / two_pi))
    t1 = t.table1()
    for r in t1.itertuples(index=False):
        rows.append((f"table1 {r.design} actuator {r.actuator} sensor {r.sensor}", r.paper, r.model,
                     pr.gain(r.design, int(r.actuator), int(r.sensor))))
    exact = "LQDRF (exact optimum)"
    for n, key in ((2, "design"), (3, "design"), (4, "column"), (5, "design")):
        df = t.compute(f"table{n}.csv")
        keep = set(paper.table(n)[key]) | {exact, exact + " RP"}
        df = df[df[key].isin(keep)]
        for mode, label, p, m in zip(df["mode"], df[key], df["paper"], df["model"]):
            rows.append((f"table{n} {label} mode {int(mode)}", p, m, pr.column(n, label, int(mode))))
    f5 = t.fig5()
    for r in f5.itertuples(index=False):
        rows.append((f"fig5 {r.feature} {r.quantity}", r.paper, r.model,
                     _decimal_half_unit(pr.fig5[r.feature][r.quantity])))
    par = t.parameters()
    for r in par.itertuples(index=False):
        rows.append((f"parameter {r.name}", r.paper, r.model, pr.parameter(r.name)))
    rd = study.lq.table5_readings()
    for q_r, r_label, ratio in zip(rd["Q_R"], rd["R"], rd["LQG/LQR mode 6"]):
        rows.append((f"table5 reading Q_R {q_r}, R {r_label}: LQG/LQR mode 6", np.nan, ratio, np.nan))
    z3 = study.scenario.higher_mode_damping_table3
    rp = study.lq.loop("LQG", z3).roots.real
    for k, v in enumerate(rp, start=1):
        rows.append((f"LQG RP mode {k} (higher modes {z3:g})", np.nan, v, np.nan))
    out = pd.DataFrame(rows, columns=["entry", "paper", "model", "paper ±"])
    out[["paper", "model", "paper ±"]] = out[["paper", "model", "paper ±"]].astype(float)
    out.loc[out["paper"].isna(), "paper ±"] = np.nan
    if out["entry"].duplicated().any():
        raise RuntimeError(f"duplicate ensemble entries: {out.loc[out.entry.duplicated(), 'entry'].tolist()}")
    return out


def _stored_fit_cost() -> float:
    """The cost of the stored fit against the published targets (half the sum of squares)."""
    from ..calibration.fit import calibration_data, fit_residuals
    from ..model.lab import lab_parameters

    r = fit_residuals(np.log(lab_parameters().to_vector()), calibration_data())
    return float(0.5 * r @ r)


def _one_line(exc: BaseException) -> str:
    return " ".join(f"{type(exc).__name__}: {exc}".split())


def compute_member(index: int, seed: int = ENSEMBLE_SEED, perturbation: Perturbation | None = None,
                   max_cost_ratio: float = MAX_COST_RATIO) -> dict:
    """One member of the ensemble: its perturbed targets, its refit, every result of the book on it.

    The targets are :func:`member_targets` ``(index, seed, perturbation)``; the fit is
    :func:`ssclib.calibration.fit.fit_lab_parameters` with ``n_starts=0`` from the stored fit
    (``x0``), the bounds and weights of chapter 1; the results are :func:`member_entries` of
    ``Study(Scenario(lab=fitted))``.

    Returns
    -------
    dict
        The member's row: :data:`META_COLUMNS` (``status`` ``'ok'`` or ``'failed'``, ``reason``
        the stage and one-line error of a failure, ``seconds`` of wall-clock time), the fitted
        parameters as ``lab <name>`` (blank if the fit failed) and every entry of
        :func:`member_entries` (blank for a failed member). A failure never raises: it is a
        result, counted by :class:`Ensemble`. Only Ctrl-C (``KeyboardInterrupt``) propagates.
    """
    from ..calibration.fit import fit_lab_parameters
    from ..model.lab import LabParameters, lab_parameters
    from .scenario import Scenario
    from .study import Study

    start, cpu = time.perf_counter(), time.process_time()
    row = {"member": int(index), "seed": int(seed), "status": "ok", "reason": "", "seconds": np.nan,
           "cpu seconds": np.nan, "fit cost": np.nan, "fit nfev": np.nan}
    row.update({f"lab {n}": np.nan for n in LabParameters.names()})
    stage = "targets"
    try:
        data = member_targets(index, seed, perturbation)
        stage = "fit"
        fit = fit_lab_parameters(n_starts=0, x0=lab_parameters(), data=data)
        row["fit cost"], row["fit nfev"] = fit.cost, fit.nfev
        row.update({f"lab {n}": float(getattr(fit.parameters, n)) for n in LabParameters.names()})
        limit = max_cost_ratio * _stored_fit_cost()
        if not fit.cost <= limit:
            raise RuntimeError(f"the refit ends at cost {fit.cost:.4g}, above {max_cost_ratio:g} times the "
                               f"stored fit's ({limit:.4g}): not converged")
        stage = "study"
        entries = member_entries(Study(Scenario(lab=fit.parameters)))
        row.update(zip(entries["entry"], entries["model"]))
    except KeyboardInterrupt:
        raise
    except Exception as exc:  # noqa: BLE001 - a failed member is a result, reported with its reason
        row["status"] = "failed"
        where = stage
        if stage == "study":  # the innermost method of the study that raised
            here = os.path.dirname(os.path.abspath(__file__))
            names = [f.name for f in traceback.extract_tb(exc.__traceback__)
                     if os.path.dirname(os.path.abspath(f.filename)) == here
                     and os.path.abspath(f.filename) != os.path.abspath(__file__)]
            where = f"study ({names[-1]})" if names else "study"
        row["reason"] = f"{where}: {_one_line(exc)}"
    row["seconds"] = time.perf_counter() - start
    row["cpu seconds"] = time.process_time() - cpu
    return row


# -- the runner -------------------------------------------------------------------------------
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


def run_ensemble(out: str | os.PathLike, n: int = ENSEMBLE_SIZE, seed: int = ENSEMBLE_SEED, n_jobs: int | None = None,
                 compute: Callable[[int, int], Mapping] | None = None, progress: bool = True,
                 reference: bool = True) -> Ensemble:
    """Compute the ensemble's members in parallel into the folder ``out``, resuming what is there.

    Parameters
    ----------
    out : str or path-like
        Output folder (created if missing). Member ``i`` is written, as soon as it is done, to
        ``out/members/member-000i.csv`` (a temporary file renamed into place); members already
        there are skipped, so an interrupted run is resumed by running it again. When all ``n``
        are done, ``out/ensemble.csv`` (members ``0 .. n-1``, one row each) and
        ``out/ensemble.json`` (the provenance) are written the same way.
    n : int
        Number of members (at least 1).
    seed : int
        Seed of the ensemble (:func:`member_seed`); a folder holding members of another seed is
        refused.
    n_jobs : int, optional
        Parallel workers of :class:`joblib.Parallel`: ``None`` uses the active
        ``joblib.parallel_config`` (all local cores with the default ``loky`` backend),
        ``-1`` all cores, ``1`` no parallelism. Under ``joblib.parallel_config(backend="dask")``
        with a ``dask.distributed.Client`` the members are computed on its cluster.
    compute : callable, optional
        ``compute(index, seed) -> row``, a mapping with at least ``member``, ``seed``,
        ``status`` and ``reason`` (the other :data:`META_COLUMNS` are blank if missing); default
        :func:`compute_member`. It must be picklable for process-based backends.
    progress : bool
        Show a ``tqdm`` progress bar on stderr.
    reference : bool
        Store the book's own values (:func:`member_entries` of ``Study()``) in the provenance,
        so that a later change of the book's results shows (``tests/test_ensemble.py``).

    Returns
    -------
    Ensemble

    Raises
    ------
    ValueError
        Bad ``n``, ``seed`` or ``n_jobs``, an ``out`` that is a file, or a folder whose member
        files are of another seed or not member files; before anything is computed.
    KeyboardInterrupt
        On Ctrl-C: the members written so far stay, and the same call resumes.
    """
    import joblib
    from tqdm.auto import tqdm

    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
        raise ValueError(f"n (the number of members) must be an integer >= 1, got {n!r}.")
    member_seed(seed, 0)  # checks the seed
    if n_jobs is not None and (isinstance(n_jobs, bool) or not isinstance(n_jobs, (int, np.integer)) or n_jobs == 0):
        raise ValueError(f"n_jobs must be a non-zero integer (-1: all cores) or None, got {n_jobs!r}.")
    compute = compute_member if compute is None else compute
    if not callable(compute):
        raise TypeError(f"compute must be callable as compute(index, seed), got {type(compute).__name__}.")
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise ValueError(f"out {out} is a file, not a folder; give a folder (it is created if missing).")
    folder = out / "members"
    done = _read_members(folder, seed)
    folder.mkdir(parents=True, exist_ok=True)
    todo = [i for i in range(int(n)) if i not in done]

    start = time.perf_counter()
    backend = None
    with tqdm(total=int(n), initial=int(n) - len(todo), desc="ensemble", unit="member", file=sys.stderr,
              disable=not progress, dynamic_ncols=True) as bar:
        if todo:
            par = joblib.Parallel(n_jobs=n_jobs, return_as="generator_unordered")
            backend = type(joblib.parallel.get_active_backend()[0]).__name__
            for row in par(joblib.delayed(compute)(i, int(seed)) for i in todo):
                row = dict(row)
                missing = [c for c in _REQUIRED if c not in row]
                if missing:
                    raise ValueError(f"compute returned a row without {missing} for a member.")
                _write_frame(_member_path(folder, row["member"]), pd.DataFrame([row]))
                done[int(row["member"])] = row
                bar.update(1)
                if row["status"] != "ok":
                    bar.write(f"member {row['member']} failed: {row['reason']}", file=sys.stderr)
    elapsed = time.perf_counter() - start

    members = _combine([done[i] for i in range(int(n))])
    provenance = {
        "description": "Ensemble of plausible laboratory models: one row per member of ensemble.csv "
                       "(ssclib.study.ensemble, chapter 7).",
        "seed": int(seed),
        "size": int(n),
        "members ok": int((members["status"] == "ok").sum()),
        "members failed": int((members["status"] != "ok").sum()),
        "failures": [{"member": int(r.member), "reason": r.reason}
                     for r in members.itertuples(index=False) if r.status != "ok"],
        "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d"),
        "versions": _versions(),
        "git commit": _git_commit(),
        "machine": {"platform": platform.platform(), "cpus": os.cpu_count()},
        "perturbation": Perturbation().describe() if compute is compute_member else "as computed by "
                        + getattr(compute, "__qualname__", repr(compute)),
        "max cost ratio": MAX_COST_RATIO,
        "stored fit cost": _stored_fit_cost(),
        "seconds per member": {k: _stat(members, c, k) for c, k in (("seconds", "median"), ("seconds", "mean"),
                                                                   ("cpu seconds", "median cpu"))},
        "runs": _previous_runs(out) + ([{"date": datetime.datetime.now(datetime.timezone.utc).isoformat(
            timespec="seconds"), "members computed": len(todo), "wall seconds": elapsed, "n_jobs": n_jobs,
            "backend": backend, "cpus": os.cpu_count()}] if todo else []),
        "float format": f"{_FLOAT_DIGITS} significant digits",
        "layout": "wide: one row per member; columns " + ", ".join(META_COLUMNS)
                  + ", 'lab <parameter>' (fitted parameters, in, lb, s), then one column per entry "
                  "of ssclib.study.ensemble.member_entries; a blank is a value the member does not have",
    }
    if reference:
        from .study import Study

        ref = member_entries(Study())
        provenance["reference"] = {r[0]: [None if np.isnan(v) else float(v) for v in r[1:]]
                                   for r in ref[["entry", "paper", "model", "paper ±"]].itertuples(index=False)}
    shipped = members.copy()
    for c in shipped.columns:
        if c not in ("member", "seed", "status", "reason") and pd.api.types.is_float_dtype(shipped[c]):
            shipped[c] = [_sig(v, _FLOAT_DIGITS) for v in shipped[c]]
    _write_frame(out / "ensemble.csv", shipped)
    _write_text(out / "ensemble.json", json.dumps(provenance, indent=1) + "\n")
    return Ensemble(shipped, provenance)


# -- the results ------------------------------------------------------------------------------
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
        missing = [c for c in _REQUIRED if c not in members.columns]
        if missing:
            raise ValueError(f"members lacks the columns {missing} of an ensemble table.")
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
        if not 0 < level < 1:
            raise ValueError(f"level must lie between 0 and 1, got {level!r}.")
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
            (:func:`member_entries` of ``Study()``); default the values stored in the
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
            hold = [bool(condition(r)) for _, r in ok.iterrows()]
            count, members = int(sum(hold)), len(hold)
            text = getattr(condition, "__name__", "condition")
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


def _data_file(name: str) -> Path:
    return Path(str(resources.files("ssclib").joinpath("data", name)))


def load_ensemble(path: str | os.PathLike | None = None) -> Ensemble:
    """The shipped ensemble (``ssclib/data/ensemble.csv`` and ``ensemble.json``), or the one at
    ``path`` (a folder holding both, or the CSV file with its JSON beside it)."""
    if path is None:
        csv = _data_file("ensemble.csv")
    else:
        path = Path(path)
        csv = path / "ensemble.csv" if path.is_dir() else path
    if not csv.is_file():
        raise FileNotFoundError(f"no ensemble at {csv}; compute one with "
                                "`python -m ssclib ensemble --n 200 --out DIR`.")
    members = pd.read_csv(csv, keep_default_na=False, na_values=[""])
    members["reason"] = members["reason"].fillna("").astype(str)
    prov_path = csv.with_suffix(".json")
    provenance = json.loads(prov_path.read_text(encoding="utf-8")) if prov_path.is_file() else {}
    return Ensemble(members, provenance)


def ensemble_summary(study: Study | None = None, ensemble: Ensemble | None = None) -> pd.DataFrame:
    """The ``ensemble.csv`` table of ``python -m ssclib reproduce``: :meth:`Ensemble.summary` of
    the shipped ensemble with the book's values of ``study`` (default ``Study()``), recomputed
    from the study, not from the ensemble. Columns ``entry``, ``paper``, ``model``, ``median``,
    ``low``, ``high``, ``members``, ``paper inside``."""
    from .study import Study

    ensemble = load_ensemble() if ensemble is None else ensemble
    study = Study() if study is None else study
    return ensemble.summary(reference=member_entries(study))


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
    if "entry" not in summary.columns:
        summary = summary.reset_index()
    rows = summary[summary["entry"].str.startswith(prefix)]
    if rows.empty:
        raise ValueError(f"no entry of the summary starts with {prefix!r}.")
    rows = rows[rows["paper"].notna()].reset_index(drop=True)
    rows = rows.assign(inside=rows["paper inside"].map({True: "yes", False: "no"}))
    return rows[list(ENTRY_HEADINGS)]
