"""An ensemble of plausible laboratory models, and how sure each conclusion of the book is (chapter 7).

The book rests on one reconstruction of the laboratory structure (:mod:`ssclib.calibration`):
the parameter set that fits the published frequencies and rate-feedback roots best. Others fit
them about as well. An ensemble member is a refit of the same calibration (same parameters,
bounds and weights, warm-started from the stored fit) to targets perturbed by their
uncertainty, and every result of the book recomputed on it with the chapters' own code
(:func:`member_entries`, the functions of the chapters). The spread of a result
over the members says how far it depends on the choice of the reconstruction.

Perturbed targets (:class:`~ssclib.study.ensemble_targets.Perturbation`)
------------------------------------------------------------------------
The uncertainty of the targets: the rounding of the published numbers (Tables 1, 2 and 4) to
their last printed digit and a residual bootstrap of the stored fit's misfit, drawn for every
member from its own seed (:mod:`ssclib.study.ensemble_targets`).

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
stopped can be resumed: the members already in the folder are skipped. Each member file is
checked on resume (its columns, every value a number, its status ``ok`` or ``failed``, its seed
and the run's settings); an invalid one is named in a :class:`~ssclib.study.ensemble_files.MemberFileWarning`, moved aside
as ``member-0007.csv.invalid`` and computed again, never counted. One run at a time writes into
a folder: a second one is refused (:class:`~ssclib.study.ensemble_files.EnsembleLocked`, the lock file
``DIR/.ensemble.lock`` holding the first run's process id). Then the combined
``ensemble.csv`` (one row per member, one column per quantity) and its provenance
``ensemble.json`` are written the same way. The same run goes to a cluster through joblib's Dask
backend: ``with joblib.parallel_config(backend="dask"):`` around :func:`run_ensemble`, with a
``dask.distributed.Client`` connected (README, "The ensemble of plausible models").

The results (:class:`~ssclib.study.ensemble_results.Ensemble`)
--------------------------------------------------------------
The ensemble of the book ships as ``ssclib/data/ensemble.csv`` with ``ensemble.json``
(:func:`~ssclib.study.ensemble_results.load_ensemble`).
:meth:`~ssclib.study.ensemble_results.Ensemble.summary` gives every entry's median and central 95 %
band beside the paper and the book's model; :meth:`~ssclib.study.ensemble_results.Ensemble.fraction` answers a new question of
the members in one call (:mod:`ssclib.study.ensemble_results`).

The ensemble is four modules, one concern each:

* :mod:`ssclib.study.ensemble_targets`: the perturbed calibration targets of a member;
* this module: a member's entries and its computation (:func:`member_entries`,
  :func:`compute_member`), the resumable parallel run (:func:`run_ensemble`) and the summary
  of ``python -m ssclib reproduce`` (:func:`ensemble_summary`);
* :mod:`ssclib.study.ensemble_files`: the member files and the provenance the run writes;
* :mod:`ssclib.study.ensemble_results`: :class:`~ssclib.study.ensemble_results.Ensemble`,
  :func:`~ssclib.study.ensemble_results.load_ensemble`,
  :func:`~ssclib.study.ensemble_results.entry_rows`.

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

import datetime
import json
import os
import platform
import sys
import time
import traceback
from collections.abc import Callable, Mapping
from pathlib import Path

import numpy as np
import pandas as pd

from ..model.lab import LabParameters
from . import published
from .ensemble_files import (
    check_layout,
    check_settings,
    combine_members,
    git_commit,
    member_path,
    previous_runs,
    run_lock,
    scan_members,
    set_aside,
    shutdown_workers,
    round_significant,
    column_statistic,
    library_versions,
    write_frame,
    write_text,
)
from .ensemble_results import (
    REQUIRED_COLUMNS,
    META_COLUMNS,
    Ensemble,
    load_ensemble,
)
from .ensemble_targets import (
    ENSEMBLE_SEED,
    Perturbation,
    decimal_half_unit,
    half_units,
    printed_paper,
    member_seed,
    member_targets,
)
from . import lq, tables
from .designs import Design
from .scenario import Scenario

__all__ = [
    "ENSEMBLE_SIZE",
    "MAX_COST_RATIO",
    "MAX_ENSEMBLE_SIZE",
    "member_entries",
    "compute_member",
    "run_ensemble",
    "ensemble_summary",
]

#: Number of members of the book's ensemble.
ENSEMBLE_SIZE = 200
#: The largest ensemble :func:`run_ensemble` computes (a larger ``n`` is a mistake, refused).
MAX_ENSEMBLE_SIZE = 100_000
#: A member whose refit ends above this multiple of the stored fit's cost has not converged.
MAX_COST_RATIO = 10.0

_FLOAT_DIGITS = 6  # significant digits of the shipped quantities


class _PaperRounding:
    """Half a unit of the last printed digit of each published value of an entry."""

    def __init__(self) -> None:
        raw = printed_paper()
        self.tables = raw["tables"]
        self.fig5 = raw["fig5"]["features"]
        self.values = raw["values"]

    def column(self, n: int, label: str, mode: int) -> float:
        cols = self.tables[str(n)]["columns"]
        return float(half_units(cols[label])[mode - 1]) if label in cols else np.nan

    def gain(self, design: str, actuator: int, sensor: int) -> float:
        designs, gp = self.tables["1"]["designs"], self.tables["1"]["grid_points"]
        if design not in designs:
            return np.nan
        return decimal_half_unit(designs[design][gp.index(actuator)][gp.index(sensor)])

    def parameter(self, name: str) -> float:
        if name.startswith("MFDRF") and name.endswith("gamma"):  # a row sum of three printed gains
            return float(np.max(np.sum(half_units(np.ravel(self.tables["1"]["designs"]["MFDRF"])).reshape(3, 3), 1)))
        v = self.values.get(name, {}).get("value")
        return decimal_half_unit(v)


def member_entries(scenario: Scenario) -> pd.DataFrame:
    """Every result of the book that the ensemble follows, for one scenario: ``entry``, ``paper``,
    ``model`` and ``paper ±`` (half a unit of the paper's last printed digit, the rounding
    of :mod:`ssclib.study.ensemble_targets`; blank without a paper value).

    All from the study's own functions, the code of the chapters (:mod:`ssclib.study.tables`,
    :mod:`ssclib.study.lq`). Entries are named after the table, the design and the mode
    (the reproduction contract's ``ensemble.csv``):

    * ``frequency mode k (Hz)``: the 19 natural frequencies (paper: Table 4 IP / 2 pi);
    * ``table1 D actuator a sensor s``: the gains of ``MFDRF``, ``LQDRF`` and
      ``LQDRF (exact optimum)`` (lb-s/in.);
    * ``table2 D mode k``, ``table3 D mode k``, ``table5 D mode k``: the paper's designs and
      ``LQDRF (exact optimum)``; ``table4 C mode k``: the paper's columns and
      ``LQDRF (exact optimum) RP`` (1/s);
    * ``fig5 F Q``: the Fig. 5 features (``first peak frequency`` ...; Hz, in./lb), the
      experiment magnitude from the virtual lab's single-period measurement;
    * ``parameter N``: every row of :func:`ssclib.study.tables.parameters` (``LQR R`` is the 3 % rule's
      ``r``, ``LQG stabilizing higher-mode damping`` the smallest damping of modes 7-19 that
      stabilizes the reduced LQG, ``MFDRF gamma``, ``LQDRF beta`` ...);
    * ``table5 reading Q_R X, R Y: LQG/LQR mode 6``: the mode-6 ratio under each reading of
      chapter 2 (:func:`ssclib.study.lq.table5_readings`);
    * ``LQG RP mode k (higher modes 0.001)``: the reduced LQG's roots with the Table 3 damping
      (1/s); with zero damping they are ``table4 LQG RP mode k``.

    Blank (NaN) where the study has no value (an index of a loop that is unstable).
    """
    pr = _PaperRounding()
    rows = []
    two_pi = 2 * np.pi

    freq = tables.frequencies(scenario)
    for r in freq.itertuples(index=False):
        rows.append((f"frequency mode {r.mode} (Hz)", r.paper / two_pi, r.model / two_pi,
                     pr.column(4, "open loop IP", int(r.mode)) / two_pi))
    t1 = tables.table1(scenario)
    for r in t1.itertuples(index=False):
        rows.append((f"table1 {r.design} actuator {r.actuator} sensor {r.sensor}", r.paper, r.model,
                     pr.gain(r.design, int(r.actuator), int(r.sensor))))
    exact = "LQDRF (exact optimum)"
    for n, key in ((2, "design"), (3, "design"), (4, "column"), (5, "design")):
        df = tables.compute(scenario, f"table{n}.csv")
        keep = set(published.table(n)[key]) | {exact, exact + " RP"}
        df = df[df[key].isin(keep)]
        for mode, label, p, m in zip(df["mode"], df[key], df["paper"], df["model"]):
            rows.append((f"table{n} {label} mode {int(mode)}", p, m, pr.column(n, label, int(mode))))
    f5 = tables.fig5(scenario)
    for r in f5.itertuples(index=False):
        rows.append((f"fig5 {r.feature} {r.quantity}", r.paper, r.model,
                     decimal_half_unit(pr.fig5[r.feature][r.quantity])))
    par = tables.parameters(scenario)
    for r in par.itertuples(index=False):
        rows.append((f"parameter {r.name}", r.paper, r.model, pr.parameter(r.name)))
    rd = lq.table5_readings(scenario)
    for q_r, r_label, ratio in zip(rd["Q_R"], rd["R"], rd["LQG/LQR mode 6"]):
        rows.append((f"table5 reading Q_R {q_r}, R {r_label}: LQG/LQR mode 6", np.nan, ratio, np.nan))
    z3 = scenario.higher_mode_damping_table3
    rp = lq.loop(scenario, Design.LQG, z3).roots.real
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

    The targets are :func:`~ssclib.study.ensemble_targets.member_targets` ``(index, seed, perturbation)``; the fit is
    :func:`ssclib.calibration.fit.fit_lab_parameters` with ``n_starts=0`` from the stored fit
    (``x0``), the bounds and weights of chapter 1; the results are :func:`member_entries` of
    ``Scenario(lab=fitted)``.

    Returns
    -------
    dict
        The member's row: :data:`~ssclib.study.ensemble_results.META_COLUMNS` (``status`` ``'ok'`` or ``'failed'``, ``reason``
        the stage and one-line error of a failure, ``seconds`` of wall-clock time), the fitted
        parameters as ``lab <name>`` (blank if the fit failed) and every entry of
        :func:`member_entries` (blank for a failed member). A failure never raises: it is a
        result, counted by :class:`~ssclib.study.ensemble_results.Ensemble`. Only Ctrl-C (``KeyboardInterrupt``) propagates.

    Raises
    ------
    ValueError, TypeError
        Before anything is computed: ``index`` or ``seed`` not an integer in ``[0, 2**63)``,
        ``perturbation`` not a :class:`~ssclib.study.ensemble_targets.Perturbation`, ``max_cost_ratio`` not a finite number >= 1.
    """
    from ..calibration.fit import fit_lab_parameters
    from ..model.lab import LabParameters, lab_parameters
    member_seed(seed, index)  # a caller's mistake raises; only the computation's failures are rows
    if perturbation is not None and not isinstance(perturbation, Perturbation):
        raise TypeError(f"perturbation must be a Perturbation or None, got {type(perturbation).__name__}.")
    if isinstance(max_cost_ratio, bool) or not isinstance(max_cost_ratio, (int, float, np.integer, np.floating)) \
            or not 1.0 <= max_cost_ratio < np.inf:
        raise ValueError(f"max_cost_ratio must be a finite number >= 1 (a multiple of the stored fit's cost), "
                         f"got {max_cost_ratio!r}.")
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
        entries = member_entries(Scenario(lab=fit.parameters))
        row.update(zip(entries["entry"], entries["model"]))
    except KeyboardInterrupt:
        raise
    except Exception as exc:  # noqa: BLE001 - a failed member is a result, reported with its reason
        row["status"] = "failed"
        where = stage
        if stage == "study":  # the innermost method of the study that raised
            here = os.path.dirname(os.path.abspath(__file__))
            # the study's modules, not this one nor those split from it (ensemble_*.py)
            names = [f.name for f in traceback.extract_tb(exc.__traceback__)
                     if os.path.dirname(os.path.abspath(f.filename)) == here
                     and not os.path.basename(f.filename).startswith("ensemble")]
            where = f"study ({names[-1]})" if names else "study"
        row["reason"] = f"{where}: {_one_line(exc)}"
    row["seconds"] = time.perf_counter() - start
    row["cpu seconds"] = time.process_time() - cpu
    return row


_COMPUTE_MEMBER = compute_member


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
        Number of members, 1 to :data:`MAX_ENSEMBLE_SIZE`.
    seed : int
        Seed of the ensemble (:func:`~ssclib.study.ensemble_targets.member_seed`); a folder holding members of another seed is
        refused.
    n_jobs : int, optional
        Parallel workers of :class:`joblib.Parallel`: ``None`` uses the active
        ``joblib.parallel_config`` (all local cores with the default ``loky`` backend),
        ``-1`` all cores, ``1`` no parallelism. Under ``joblib.parallel_config(backend="dask")``
        with a ``dask.distributed.Client`` the members are computed on its cluster.
    compute : callable, optional
        ``compute(index, seed) -> row``, a mapping with at least ``member``, ``seed``,
        ``status`` and ``reason`` (the other :data:`~ssclib.study.ensemble_results.META_COLUMNS` are blank if missing); default
        :func:`compute_member`. It must be picklable for process-based backends.
    progress : bool
        Show a ``tqdm`` progress bar on stderr.
    reference : bool
        Store the book's own values (:func:`member_entries` of ``Scenario()``) in the provenance,
        so that a later change of the book's results shows (``tests/test_ensemble.py``).

    Returns
    -------
    Ensemble

    Warns
    -----
    MemberFileWarning
        A member file in the folder is invalid (cut short, empty, binary, a value that is not
        a number, a status other than ``ok`` and ``failed``, another member's number or
        another seed): it is named, renamed to ``member-NNNN.csv.invalid`` and computed again.

    Raises
    ------
    ValueError
        Bad ``n``, ``seed`` or ``n_jobs``, an ``out`` or ``out/members`` that is a file, an
        ``out/ensemble.csv`` or ``ensemble.json`` that is a folder, a folder whose member files
        are all of another seed, or were computed with other settings; before anything is
        computed.
    EnsembleLocked
        (a ``ValueError``) Another run is computing into ``out``: its lock file
        ``out/.ensemble.lock`` names a process that is running. A lock left by a process that
        no longer exists is taken over.
    KeyboardInterrupt
        On Ctrl-C (or SIGTERM turned into one, :func:`ssclib.fileio.sigterm_as_interrupt`):
        the worker processes are shut down, the members written so far stay, and the same
        call resumes.
    """
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or not 1 <= n <= MAX_ENSEMBLE_SIZE:
        raise ValueError(f"n (the number of members) must be an integer >= 1 and <= {MAX_ENSEMBLE_SIZE:,} "
                         f"(MAX_ENSEMBLE_SIZE), got {str(n)[:40]}.")
    member_seed(seed, 0)  # checks the seed
    if n_jobs is not None and (isinstance(n_jobs, bool) or not isinstance(n_jobs, (int, np.integer)) or n_jobs == 0
                               or abs(n_jobs) > 1024):
        raise ValueError(f"n_jobs must be a non-zero integer between -1024 and 1024 (-1: all cores) or None, "
                         f"got {str(n_jobs)[:40]}.")
    compute = compute_member if compute is None else compute
    if not callable(compute):
        raise TypeError(f"compute must be callable as compute(index, seed), got {type(compute).__name__}.")
    out = Path(out)
    check_layout(out)
    scan_members(out / "members", seed)  # all of another seed: refused before the folder is touched
    settings = {
        "seed": int(seed),
        "compute": f"{getattr(compute, '__module__', '?')}.{getattr(compute, '__qualname__', repr(compute))}",
        "perturbation": Perturbation().describe() if compute is compute_member else None,
        "max cost ratio": MAX_COST_RATIO,
    }
    out.mkdir(parents=True, exist_ok=True)
    with run_lock(out):
        return _run_locked(out, int(n), int(seed), n_jobs, compute, progress, reference, settings)


def _run_locked(out: Path, n: int, seed: int, n_jobs, compute, progress: bool, reference: bool,
                settings: dict) -> Ensemble:
    import joblib
    from tqdm.auto import tqdm

    folder = out / "members"
    # the columns every member of the book's computation begins with (another compute: its own)
    head = (*META_COLUMNS, *(f"lab {n}" for n in LabParameters.names())) if compute is _COMPUTE_MEMBER else ()
    done, invalid = scan_members(folder, seed, head)
    check_settings(out, settings, bool(done))
    set_aside(invalid)
    folder.mkdir(parents=True, exist_ok=True)
    todo = [i for i in range(n) if i not in done]

    start = time.perf_counter()
    backend = None
    with tqdm(total=n, initial=n - len(todo), desc="ensemble", unit="member", file=sys.stderr,
              disable=not progress, dynamic_ncols=True) as bar:
        if todo:
            par = joblib.Parallel(n_jobs=n_jobs, return_as="generator_unordered")
            backend = type(joblib.parallel.get_active_backend()[0]).__name__
            try:
                for row in par(joblib.delayed(compute)(i, seed) for i in todo):
                    row = dict(row)
                    missing = [c for c in REQUIRED_COLUMNS if c not in row]
                    if missing:
                        raise ValueError(f"compute returned a row without {missing} for a member.")
                    write_frame(member_path(folder, row["member"]), pd.DataFrame([row]))
                    done[int(row["member"])] = row
                    bar.update(1)
                    if row["status"] != "ok":
                        bar.write(f"member {row['member']} failed: {row['reason']}", file=sys.stderr)
            except KeyboardInterrupt:
                shutdown_workers()  # no worker process is left computing after Ctrl-C or SIGTERM
                raise
    elapsed = time.perf_counter() - start

    members = combine_members([done[i] for i in range(n)])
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
        "versions": library_versions(),
        "git commit": git_commit(),
        "machine": {"platform": platform.platform(), "cpus": os.cpu_count()},
        "perturbation": Perturbation().describe() if compute is compute_member else "as computed by "
                        + getattr(compute, "__qualname__", repr(compute)),
        "max cost ratio": MAX_COST_RATIO,
        "stored fit cost": _stored_fit_cost(),
        "seconds per member": {k: column_statistic(members, c, k) for c, k in (("seconds", "median"), ("seconds", "mean"),
                                                                   ("cpu seconds", "median cpu"))},
        "runs": previous_runs(out) + ([{"date": datetime.datetime.now(datetime.timezone.utc).isoformat(
            timespec="seconds"), "members computed": len(todo), "wall seconds": elapsed, "n_jobs": n_jobs,
            "backend": backend, "cpus": os.cpu_count()}] if todo else []),
        "float format": f"{_FLOAT_DIGITS} significant digits",
        "layout": "wide: one row per member; columns " + ", ".join(META_COLUMNS)
                  + ", 'lab <parameter>' (fitted parameters, in, lb, s), then one column per entry "
                  "of ssclib.study.ensemble.member_entries; a blank is a value the member does not have",
    }
    if reference:
        ref = member_entries(Scenario())
        provenance["reference"] = {r[0]: [None if np.isnan(v) else float(v) for v in r[1:]]
                                   for r in ref[["entry", "paper", "model", "paper ±"]].itertuples(index=False)}
    shipped = members.copy()
    for c in shipped.columns:
        if c not in ("member", "seed", "status", "reason") and pd.api.types.is_float_dtype(shipped[c]):
            shipped[c] = [round_significant(v, _FLOAT_DIGITS) for v in shipped[c]]
    write_frame(out / "ensemble.csv", shipped)
    write_text(out / "ensemble.json", json.dumps(provenance, indent=1) + "\n")
    return Ensemble(shipped, provenance)


def ensemble_summary(scenario: Scenario | None = None, ensemble: Ensemble | None = None) -> pd.DataFrame:
    """The ``ensemble.csv`` table of ``python -m ssclib reproduce``: :meth:`~ssclib.study.ensemble_results.Ensemble.summary` of
    the shipped ensemble with the book's values of ``scenario`` (default ``Scenario()``),
    recomputed from the study, not from the ensemble. Columns ``entry``, ``paper``, ``model``, ``median``,
    ``low``, ``high``, ``members``, ``paper inside``."""
    if ensemble is not None and not isinstance(ensemble, Ensemble):
        raise TypeError(f"ensemble must be an Ensemble (load_ensemble) or None, got {type(ensemble).__name__}.")
    if scenario is not None and not isinstance(scenario, Scenario):
        raise TypeError(f"scenario must be a Scenario or None, got {type(scenario).__name__}.")
    ensemble = load_ensemble() if ensemble is None else ensemble
    scenario = Scenario() if scenario is None else scenario
    return ensemble.summary(reference=member_entries(scenario))
