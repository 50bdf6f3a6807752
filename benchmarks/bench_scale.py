"""Cost of each stage of the paper's designs against the number of DOF, 10^2 to 10^5 (chapter 6).

The structure is the lattice platform of :func:`ssclib.model.grid.space_grid` (its six ports as
colocated force actuators and velocity sensors, modal damping 0.005 on the controlled modes and
none on the others, the paper's zero), at about 100, 300, 1,000, 2,000, 5,000, 10,000, 30,000
and 100,000 DOF (``bays_for_dof``; the DOF column is the platform's exact count). Stages per
size, each timed by wall clock:

* ``assemble``: the sparse ``M`` and ``K`` (``space_grid``);
* ``modes``: the lowest ``k = 250`` modes (the scan basis of the 200 scanned) by shift-invert
  Lanczos, checked
  (``SparseStructure.lowest_modes``): the scan's modes, whose first 40 are also what the design
  needs;
* ``mfdrf``: the whole MFDRF design (Eqs. 27-28) from the structure: its own lowest 40 modes,
  the modal plant of 40 modes plus the static residual, the optimisation with 4 starts
  (``ssclib.study.large``: ``large_modal_plant``, ``large_mfdrf``);
* ``lqg_spillover``: the reduced-model LQG (6 modes, the paper's rule for ``R``; ``large_lqg``),
  the modal plant of the 200 modes of ``modes`` plus the residual, and the spillover scan of
  the LQG over those 200 modes (the modes' time is in ``modes``, not here);
* ``eval_modal``: at the MFDRF gain, one evaluation of the 6 constrained damping ratios with
  their gradient on that 200-mode plant (``modal_damping_and_gradient``; best of 3);
* ``eval_dense``: the same evaluation on the dense ``2 n``-state plant
  (``dense_counterpart``, ``damping_and_gradient``), up to ``--dense-max`` DOF (2,000). Its
  seconds are the evaluation alone; its peak memory includes building the dense plant.

Up to 400 DOF fewer modes exist: the scan takes ``n // 2`` modes and the design ``min(40, n // 2)``.

At each dense size the modal and dense paths are also compared side by side, at the same gain
and in the same run: the constrained damping ratios and their gradient, and the scanned
closed-loop roots (rate feedback and LQG) of the lowest 6, 50, 100 and 200 modes against the
roots of the dense closed loop associated with the same open-loop modes. Those numbers and the
speed-up ``eval_dense / eval_modal`` go to a second CSV (``dof, quantity, value``; default
``<csv stem>_agreement.csv`` beside ``--csv``).

Peak memory: each size runs in a fresh Python process (unless ``--in-process``), and before
each stage the process's peak resident set size is reset to its current one (``echo 5 >
/proc/self/clear_refs``, Linux >= 4.0), so ``peak_mib`` is the process's peak RSS during that
stage: everything resident, the interpreter and libraries and what earlier stages of the size
still hold included, and every C and Fortran allocation (SuperLU, ARPACK, LAPACK) counted. Where
the reset is refused it falls back to ``ru_maxrss`` (monotone over the size's process) and says
so. ``tracemalloc`` is not used for the CSV: it sees numpy's buffers but not SuperLU's factors or
ARPACK's and LAPACK's work arrays; ``--tracemalloc`` prints its per-stage peak beside the RSS
for comparison.

The BLAS thread count is the environment's (``OPENBLAS_NUM_THREADS``, ``OMP_NUM_THREADS``);
``--threads N`` sets both for the per-size processes. Timings depend on the machine and its load.

Run from the repository root::

    python benchmarks/bench_scale.py --max-dof 100000 --csv benchmarks/results/bench_scale.csv \\
        --threads 1 --plot /tmp/bench_scale.png

``--plot FILE`` draws seconds against DOF per stage (log-log) from the CSV
(:func:`ssclib.plots.large.plot_scaling`); with ``--plot-only`` it only draws an existing CSV.

Every argument is checked before the first size is measured: a ``--max-dof`` or ``--sizes``
that leaves nothing to measure, a count below 1, a ``--csv``, ``--agreement-csv`` or ``--plot``
that cannot be written (its folder cannot be created, or a folder is in its place) end at once
with ``error: ...`` and exit status 2. The CSVs are rewritten after every size, each whole (a
temporary file renamed into place). Ctrl-C and SIGTERM stop the run alike: the size being
measured (and its process) is abandoned, the CSVs keep the sizes measured, and the exit status
is 130 (Ctrl-C) or 143 (SIGTERM); a size that fails ends the run with exit status 1.
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
import tracemalloc
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from ssclib.laws.modal_checks import dense_counterpart, modal_damping_and_gradient  # noqa: E402
from ssclib.laws.sensitivity import damping_and_gradient  # noqa: E402
from ssclib.laws.spillover import spillover_scan  # noqa: E402
from ssclib.core.closedloop import feedback  # noqa: E402
from ssclib.core.tracking import track_modes  # noqa: E402
from ssclib.model.grid import GRID_ZETA, bays_for_dof, space_grid  # noqa: E402
from ssclib.study.large import large_lqg, large_mfdrf, large_modal_plant  # noqa: E402
from ssclib.study.large_rules import LargeSettings  # noqa: E402

#: Target sizes (DOF); the platform's exact count is near each.
SIZES = (100, 300, 1000, 2000, 5000, 10000, 30000, 100000)
#: The stages, in the order they run.
STAGES = ("assemble", "modes", "mfdrf", "lqg_spillover", "eval_modal", "eval_dense")
#: Largest DOF of the dense evaluation (a 2 n x 2 n eigen-decomposition with left vectors).
DENSE_MAX = 2000
#: Modes scanned and modes of the DRF design model (where the structure has enough).
N_SCAN, K_DESIGN = 200, 40
#: The lowest scanned modes over which the roots are compared.
ROOT_GROUPS = (6, 50, 100, 200)
COLUMNS = ("dof", "stage", "seconds", "peak_mib")
AGREEMENT_COLUMNS = ("dof", "quantity", "value")


# -- peak memory per stage -----------------------------------------------------------------------
class StageMemory:
    """Peak resident memory of this process during a stage (MiB).

    :meth:`reset` sets the kernel's high-water mark (``VmHWM``) to the current RSS by writing 5
    to ``/proc/self/clear_refs``; :meth:`peak` reads ``VmHWM``. Without that file (not Linux,
    or refused) :meth:`peak` is ``ru_maxrss``, the peak since the process started, and
    :attr:`per_stage` is False.
    """

    def __init__(self, trace: bool = False) -> None:
        self.per_stage = self._clear()
        self.trace = trace
        if trace:
            tracemalloc.start()

    @staticmethod
    def _clear() -> bool:
        try:
            with open("/proc/self/clear_refs", "w") as f:
                f.write("5")
            return True
        except OSError:
            return False

    @staticmethod
    def _status(key: str) -> float | None:
        try:
            with open("/proc/self/status") as f:
                for line in f:
                    if line.startswith(key + ":"):
                        return float(line.split()[1]) / 1024.0  # kB -> MiB
        except OSError:
            pass
        return None

    def current(self) -> float:
        """Resident memory now (MiB); ``ru_maxrss`` where ``/proc`` is missing."""
        rss = self._status("VmRSS")
        return self.peak() if rss is None else rss

    def reset(self) -> None:
        if self.per_stage:
            self.per_stage = self._clear()
        if self.trace:
            tracemalloc.reset_peak()

    def peak(self) -> float:
        hwm = self._status("VmHWM") if self.per_stage else None
        if hwm is not None:
            return hwm
        return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0  # kB on Linux

    def traced_peak(self) -> float | None:
        """``tracemalloc``'s peak since :meth:`reset` (MiB), when tracing."""
        return tracemalloc.get_traced_memory()[1] / 2**20 if self.trace else None


# -- one size ------------------------------------------------------------------------------------
def settings_for(n_dof: int, n_starts: int = 4, n_scan: int = N_SCAN, k_design: int = K_DESIGN) -> LargeSettings:
    """The designs' settings at ``n_dof``: ``n_scan`` and ``k_design`` capped at ``n_dof // 2``,
    six controlled modes with the platform's damping, the others undamped."""
    scan = min(n_scan, n_dof // 2)
    return LargeSettings(n_controlled=6, zeta=GRID_ZETA, zeta_unmodelled=0.0, k_design=min(k_design, scan),
                         n_scan=scan, n_starts=n_starts)


def _rel(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs(a - b) / np.abs(b)))


def compare_paths(structure: Any, scan_model: Any, modes: Any, D: np.ndarray, lqg: Any,
                  z_modal: np.ndarray, g_modal: np.ndarray, z_dense: np.ndarray, g_dense: np.ndarray,
                  dense: Any, n_scan: int) -> dict:
    """Modal against dense at one gain: damping ratios, gradient, scanned roots (rate feedback
    ``D`` and the LQG) of the lowest ``n_scan`` modes (the scan's plant has more, its
    ``scan_basis``). Relative differences; roots ``|d lambda| / |lambda|``."""
    out = {"damping ratios max rel diff": _rel(z_modal, z_dense),
           "gradient max diff / max": float(np.abs(g_modal - g_dense).max() / np.abs(g_dense).max())}
    M = structure.M.toarray()
    omega_tu = modes.omega[:n_scan] * dense.time_unit
    for name, ctrl in (("rate feedback", dense.rate_gain(D)), ("LQG", lqg.controller)):
        tr = track_modes(feedback(dense, ctrl).A, modes.Phi[:, :n_scan], structure.n, M=M, omega_open=omega_tu)
        roots_dense = dense.per_second(tr.roots)
        scan = spillover_scan(scan_model, D if name == "rate feedback" else lqg.controller, n_scan)
        for n_low in ROOT_GROUPS:
            if n_low <= n_scan:
                out[f"{name} roots lowest {n_low} max rel diff"] = _rel(scan.roots[:n_low], roots_dense[:n_low])
        out[f"{name} zeta max abs diff"] = float(np.abs(scan.zeta - tr.zeta).max())
        unstable_dense = tuple(int(i) + 1 for i in np.flatnonzero(roots_dense.real > 1e-10 * np.abs(roots_dense)))
        out[f"{name} unstable modes modal"] = len(scan.unstable_modes)
        out[f"{name} unstable modes dense"] = len(unstable_dense)
        out[f"{name} unstable modes same"] = int(unstable_dense == scan.unstable_modes)
    return out


def run_size(target_dof: int, *, dense_max: int = DENSE_MAX, n_starts: int = 4, n_scan: int = N_SCAN,
             k_design: int = K_DESIGN, trace: bool = False,
             progress: Callable[[str], None] | None = print) -> tuple[list[dict], dict]:
    """Every stage at one size of the platform.

    Returns
    -------
    rows : list of dict
        ``dof``, ``stage``, ``seconds``, ``peak_mib``, one per stage run.
    agreement : dict
        Modal against dense (:func:`compare_paths`) and ``speed-up eval_dense / eval_modal``;
        empty above ``dense_max``.
    """
    mem = StageMemory(trace)
    say = progress or (lambda _: None)
    rows: list[dict] = []
    baseline = mem.current()

    def record(n: int, stage: str, seconds: float, note: str = "") -> None:
        peak = mem.peak()
        rows.append({"dof": n, "stage": stage, "seconds": seconds, "peak_mib": round(peak, 1)})
        traced = mem.traced_peak()
        extra = "" if traced is None else f" (tracemalloc {traced:7.1f} MiB)"
        say(f"{n:>7d} DOF  {stage:<14s}{seconds:10.3f} s  peak {peak:8.1f} MiB{extra}  {note}".rstrip())

    mem.reset()
    t0 = time.perf_counter()
    s = space_grid(*bays_for_dof(target_dof))
    t = time.perf_counter() - t0
    n = s.n
    st = settings_for(n, n_starts, n_scan, k_design)
    ports = list(s.info["ports"].values())
    record(n, "assemble", t, f"{s.info['bays'][0]} x {s.info['bays'][1]} bays, nnz(K) {s.K.nnz}")

    mem.reset()
    t0 = time.perf_counter()
    modes = s.lowest_modes(st.scan_basis)
    record(n, "modes", time.perf_counter() - t0, f"k = {st.scan_basis}, up to {modes.hz[-1]:.3g} Hz")

    mem.reset()
    t0 = time.perf_counter()
    design_modes = s.lowest_modes(st.k_design)
    design_model = large_modal_plant(s, design_modes, ports, st, st.k_design)
    mf = large_mfdrf(design_model, st)
    record(n, "mfdrf", time.perf_counter() - t0,
           f"k = {st.k_design} + {design_model.n_residual} residual, {st.n_starts} starts, gamma {mf.objective:.4g}")

    mem.reset()
    t0 = time.perf_counter()
    scan_model = large_modal_plant(s, modes, ports, st, st.scan_basis)
    lqg, _ = large_lqg(s, modes, ports, design_model, st)
    lqg_scan = spillover_scan(scan_model, lqg.controller, st.n_scan)
    record(n, "lqg_spillover", time.perf_counter() - t0,
           f"{len(lqg_scan.unstable_modes)} of {lqg_scan.n_modes} modes unstable")

    mem.reset()
    D, controlled = mf.D, range(st.n_controlled)
    t_modal = np.inf
    for _ in range(3):
        t0 = time.perf_counter()
        z_m, g_m = modal_damping_and_gradient(scan_model, D, controlled)
        t_modal = min(t_modal, time.perf_counter() - t0)
    record(n, "eval_modal", t_modal, f"{scan_model.plant.n_states} states")

    agreement: dict = {}
    if n <= dense_max:
        mem.reset()
        dense = dense_counterpart(s, scan_model)
        M = s.M.toarray()
        t0 = time.perf_counter()
        z_d, g_d = damping_and_gradient(dense, D, modes.Phi, controlled, M=M)
        t_dense = time.perf_counter() - t0
        record(n, "eval_dense", t_dense, f"{dense.n_states} states")
        del M
        agreement = compare_paths(s, scan_model, modes, D, lqg, z_m, g_m, z_d, g_d, dense, st.n_scan)
        agreement["speed-up eval_dense / eval_modal"] = t_dense / t_modal
        for q, v in agreement.items():
            say(f"{n:>7d} DOF  {q}: {v:.3g}")
    if not mem.per_stage:
        say("peak memory: ru_maxrss (the process's peak so far; the per-stage reset was refused)")
    say(f"{n:>7d} DOF  resident at start {baseline:.0f} MiB")
    return rows, agreement


# -- the sizes, each in its own process -----------------------------------------------------------
def _child(target: int, args: argparse.Namespace, env: dict) -> tuple[list[dict], dict]:
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "rows.json"
        cmd = [sys.executable, str(Path(__file__).resolve()), "--one-size", str(target), "--rows-out", str(out),
               "--dense-max", str(args.dense_max), "--n-starts", str(args.n_starts), "--n-scan", str(args.n_scan),
               "--k-design", str(args.k_design)]
        if args.tracemalloc:
            cmd.append("--tracemalloc")
        subprocess.run(cmd, check=True, env=env, cwd=ROOT)
        data = json.loads(out.read_text())
    return data["rows"], data["agreement"]


def write_csv(path: Path, columns: Sequence[str], rows: Sequence[dict]) -> None:
    """Write the rows to ``path`` whole: a temporary file in its folder, renamed into place."""
    import io

    from ssclib.fileio import replace_into_place, write_bytes_temporary

    path.parent.mkdir(parents=True, exist_ok=True)
    buf = io.StringIO(newline="")
    w = csv.DictWriter(buf, fieldnames=list(columns))
    w.writeheader()
    w.writerows(rows)
    replace_into_place(write_bytes_temporary(path, buf.getvalue().encode()), path)


def plot(csv_file: Path, png_file: Path) -> None:
    """Seconds against DOF per stage (log-log) from a CSV of this script, to ``png_file``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import pandas as pd

    from ssclib.plots.large import plot_scaling

    bench = pd.read_csv(csv_file, comment="#")
    fig, ax = plt.subplots(figsize=(7, 4))
    plot_scaling(bench, ax=ax, stages=[s for s in STAGES if s in set(bench["stage"])])
    ax.set_title("bench_scale: lattice platform, one run")
    fig.tight_layout()
    png_file.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(png_file, dpi=120)
    plt.close(fig)


def _count(minimum: int) -> Callable[[str], int]:
    def parse(text: str) -> int:
        try:
            v = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"must be a whole number, got {text!r}") from None
        if v < minimum:
            raise argparse.ArgumentTypeError(f"must be at least {minimum}, got {v}")
        return v

    parse.__name__ = "count"
    return parse


def _sizes(text: str) -> tuple[int, ...]:
    from ssclib.model.grid import MAX_GRID_DOF

    try:
        sizes = tuple(int(x) for x in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be whole numbers separated by commas, got {text!r}") from None
    bad = [v for v in sizes if not 12 <= v <= MAX_GRID_DOF]
    if bad:
        raise argparse.ArgumentTypeError(f"every size must be between 12 (one bay) and {MAX_GRID_DOF} DOF, got {bad[0]}")
    return sizes


def _writable(path: Path, option: str) -> str | None:
    """Why ``path`` cannot be written (created with its folders), or None: checked before measuring."""
    if path.is_dir():
        return f"{option} {path} is a folder; give a file name"
    folder = path.parent
    while not folder.exists():
        folder = folder.parent
    if not folder.is_dir():
        return f"{option} {path}: {folder} is a file, not a folder"
    if not os.access(folder, os.W_OK | os.X_OK):
        return f"{option} {path}: no permission to write in {folder}"
    if folder == path.parent:
        try:  # the permission bits are not all (read-only file systems, ACLs): try it
            probe = folder / f".bench_scale.{os.getpid()}.probe"
            os.close(os.open(probe, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
            probe.unlink()
        except OSError as exc:
            return f"{option} {path}: cannot write in {folder} ({exc.strerror or exc})"
    return None


def _check(ap: argparse.ArgumentParser, a: argparse.Namespace) -> None:
    """Refuse (exit 2, one line) what would fail or measure nothing, before the first size."""
    if a.plot_only:
        if a.csv is None or a.plot is None:
            ap.error("--plot-only needs --csv (to read) and --plot (to draw)")
        if not a.csv.is_file():
            ap.error(f"--csv {a.csv} does not exist (or is not a file); --plot-only draws an existing CSV")
    else:
        measured = [s for s in a.sizes if s <= a.max_dof]
        if not measured:
            ap.error(f"--max-dof {a.max_dof} leaves none of the sizes {list(a.sizes)} to measure; give "
                     f"--max-dof >= {min(a.sizes)} or other --sizes")
    outputs = [("--plot", a.plot)] if a.plot_only else [
        ("--csv", a.csv), ("--agreement-csv", a.agreement_csv), ("--plot", a.plot)]
    for option, path in outputs:
        why = None if path is None else _writable(path, option)
        if why:
            ap.error(why)


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    ap.add_argument("--max-dof", type=_count(12), default=SIZES[-1], help="largest target size (DOF), >= 12")
    ap.add_argument("--sizes", type=_sizes, default=SIZES,
                    help="comma-separated target sizes (DOF), default %(default)s")
    ap.add_argument("--csv", type=Path, default=None, help="write dof, stage, seconds, peak_mib rows here")
    ap.add_argument("--agreement-csv", type=Path, default=None,
                    help="modal vs dense agreement (default <csv stem>_agreement.csv)")
    ap.add_argument("--dense-max", type=_count(0), default=DENSE_MAX, help="largest DOF of eval_dense")
    ap.add_argument("--n-starts", type=_count(1), default=4, help="starts of the MFDRF multistart")
    ap.add_argument("--n-scan", type=_count(1), default=N_SCAN, help="modes scanned (capped at DOF // 2)")
    ap.add_argument("--k-design", type=_count(1), default=K_DESIGN, help="modes of the DRF design model (capped as --n-scan)")
    ap.add_argument("--threads", type=_count(1), default=None,
                    help="OPENBLAS_NUM_THREADS and OMP_NUM_THREADS of the per-size processes")
    ap.add_argument("--in-process", action="store_true", help="run every size in this process")
    ap.add_argument("--tracemalloc", action="store_true", help="also print tracemalloc's peak per stage")
    ap.add_argument("--plot", type=Path, default=None, help="draw seconds vs DOF (log-log) to this PNG")
    ap.add_argument("--plot-only", action="store_true", help="only draw --plot from an existing --csv")
    ap.add_argument("--one-size", type=_count(12), default=None, help=argparse.SUPPRESS)
    ap.add_argument("--rows-out", type=Path, default=None, help=argparse.SUPPRESS)
    return ap


def main(argv: Sequence[str] | None = None) -> tuple[list[dict], list[dict]]:
    """Run the benchmark; return the rows and the agreement rows. A usage error exits (status 2)."""
    ap = _parser()
    a = ap.parse_args(argv)
    if a.one_size is not None:  # a per-size process
        rows, agreement = run_size(a.one_size, dense_max=a.dense_max, n_starts=a.n_starts, n_scan=a.n_scan,
                                   k_design=a.k_design, trace=a.tracemalloc)
        if a.rows_out is not None:
            a.rows_out.write_text(json.dumps({"rows": rows, "agreement": agreement}))
        return rows, []
    if a.agreement_csv is None and a.csv is not None:
        a.agreement_csv = a.csv.with_name(a.csv.stem + "_agreement.csv")
    _check(ap, a)
    if a.plot_only:
        plot(a.csv, a.plot)
        return [], []
    agreement_csv = a.agreement_csv
    env = dict(os.environ)
    if a.threads is not None:
        env["OPENBLAS_NUM_THREADS"] = env["OMP_NUM_THREADS"] = str(a.threads)
    print(f"bench_scale: sizes {[s for s in a.sizes if s <= a.max_dof]}, OPENBLAS_NUM_THREADS="
          f"{env.get('OPENBLAS_NUM_THREADS', 'unset')}, OMP_NUM_THREADS={env.get('OMP_NUM_THREADS', 'unset')}, "
          f"{'one process' if a.in_process else 'one process per size'}", flush=True)
    rows, agree = [], []
    for target in (s for s in a.sizes if s <= a.max_dof):
        if a.in_process:
            r, ag = run_size(target, dense_max=a.dense_max, n_starts=a.n_starts, n_scan=a.n_scan,
                             k_design=a.k_design, trace=a.tracemalloc, progress=lambda m: print(m, flush=True))
        else:
            r, ag = _child(target, a, env)
        rows += r
        agree += [{"dof": r[0]["dof"], "quantity": q, "value": v} for q, v in ag.items()]
        if a.csv is not None:  # after every size, so an interrupted run keeps what it measured
            write_csv(a.csv, COLUMNS, rows)
            if agree:
                write_csv(agreement_csv, AGREEMENT_COLUMNS, agree)
    if a.plot is not None:
        if a.csv is not None:
            plot(a.csv, a.plot)
        else:
            with tempfile.TemporaryDirectory() as tmp:
                write_csv(Path(tmp) / "bench.csv", COLUMNS, rows)
                plot(Path(tmp) / "bench.csv", a.plot)
    return rows, agree


def cli(argv: Sequence[str] | None = None) -> int:
    """The script's exit status: 0 done, 1 a size failed, 2 usage error, 130 Ctrl-C, 143 SIGTERM."""
    from ssclib.fileio import interrupt_exit_code, sigterm_as_interrupt

    try:
        with sigterm_as_interrupt():
            main(argv)
    except SystemExit as exc:  # argparse: usage errors (2), --help (0)
        return exc.code if isinstance(exc.code, int) else 2
    except KeyboardInterrupt as exc:
        code = interrupt_exit_code(exc)
        what = "stopped by SIGTERM" if code == 143 else "interrupted"
        print(f"error: bench_scale {what}; the CSVs hold the sizes measured before", file=sys.stderr)
        return code
    except subprocess.CalledProcessError as exc:
        print(f"error: a size failed in its process (exit status {exc.returncode}, its error above); "
              "the CSVs hold the sizes measured before", file=sys.stderr)
        return 1
    except (OSError, ValueError) as exc:
        print(f"error: bench_scale failed: {type(exc).__name__}: {exc}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(cli())
