"""Command line: ``python -m ssclib ensemble --n 200 --out DIR [--seed S] [--n-jobs J]``.

Argument checks, the run and its exit codes; the members are computed by
:func:`ssclib.study.ensemble.run_ensemble`. The exit codes are those of ``reproduce``
(:func:`ssclib.cli.main.main`): 0 success (failed members are results: counted, listed in
``ensemble.json`` and summarised on stderr), 1 the run failed (a member's row or a file could not
be written), 2 a usage error found before anything is computed (also: another run is computing
into the same folder), 130 interrupted by Ctrl-C, 143 stopped by SIGTERM (in both cases the
worker processes are shut down, the members written so far stay and the same command resumes).
"""

from __future__ import annotations

import argparse
import sys
import traceback

__all__ = ["DESCRIPTION", "add_parser", "run"]

DESCRIPTION = """\
Compute the ensemble of plausible laboratory models of chapter 7 into DIR (created if missing):
each member refits the calibration of chapter 1 to targets perturbed within their printed
rounding and the fit's own residual scatter, then recomputes the book's results on it.

  DIR/members/member-NNNN.csv   one row per member, written as soon as it is done
  DIR/ensemble.csv              all members, one row each (written when all are done)
  DIR/ensemble.json             its provenance: seed, size, versions, date, time per member,
                                failed members with their reasons

The run resumes: members already in DIR/members are skipped, so an interrupted run is finished
by the same command. Each member file is checked first (its columns, every value a number, its
status ok or failed, its seed); an invalid one is named in a warning, renamed to
member-NNNN.csv.invalid and computed again. One run at a time: a run holds the lock file
DIR/.ensemble.lock (its process id) and a second run into DIR is refused; the lock of a run
that was killed is taken over. Members run in parallel (joblib, all cores by default) with a progress
bar on stderr; one member takes some seconds. The shipped ensemble of the book is
ssclib/data/ensemble.csv with ensemble.json (copy them there to replace it).

Exit status: 0 success (failed members are results, counted in ensemble.json), 1 the run
failed (a file could not be written), 2 usage error, found before anything is computed (a bad
--n or --n-jobs, an --out or DIR/members that is a file, a DIR/ensemble.csv that is a folder, a
DIR holding members of another seed, another run computing into DIR), 130 interrupted (Ctrl-C),
143 stopped by SIGTERM (in both cases the members written so far stay, no worker is left).
"""


_MAX_N = 100_000  # ssclib.study.ensemble.MAX_ENSEMBLE_SIZE (not imported here: a fast --help)


def _positive_int(text: str) -> int:
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a whole number, got {text!r}") from None
    if v < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {v}")
    if v > _MAX_N:
        raise argparse.ArgumentTypeError(f"must be at most {_MAX_N:,}, got {text[:30]}")
    return v


def _seed(text: str) -> int:
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a whole number >= 0, got {text!r}") from None
    if v < 0:
        raise argparse.ArgumentTypeError(f"must be >= 0, got {v}")
    if v >= 2**63:
        raise argparse.ArgumentTypeError(f"must be below 2**63, got {text[:30]}")
    return v


def _n_jobs(text: str) -> int:
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a whole number (-1: all cores), got {text!r}") from None
    if v == 0:
        raise argparse.ArgumentTypeError("must not be 0 (1: one process, -1: all cores)")
    if abs(v) > 1024:
        raise argparse.ArgumentTypeError(f"must be between -1024 and 1024 (processes), got {text[:30]}")
    return v


def add_parser(commands: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Add the ``ensemble`` command to the sub-parsers ``commands`` of the main parser."""
    p = commands.add_parser(
        "ensemble",
        help="compute the ensemble of plausible laboratory models (chapter 7)",
        description=DESCRIPTION,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--out", metavar="DIR", required=True, help="output folder (created if missing)")
    # the defaults are the book's (ssclib.study.ensemble.ENSEMBLE_SIZE and ENSEMBLE_SEED), filled
    # in by run(): importing the study here would slow down `python -m ssclib --help`
    p.add_argument("--n", type=_positive_int, default=None,
                   help="number of members (default: the book's, 200)")
    p.add_argument("--seed", type=_seed, default=None,
                   help="seed of the ensemble (default: the book's, 1990)")
    p.add_argument("--n-jobs", type=_n_jobs, default=-1, dest="n_jobs",
                   help="parallel worker processes (default -1: all cores)")
    p.add_argument("--traceback", action="store_true", help="show the full traceback when the run fails")
    return p


def _fail(args, message: str, code: int) -> int:
    if getattr(args, "traceback", False):
        traceback.print_exc()
    print("error: " + " ".join(str(message).split()), file=sys.stderr)
    return code


def _done_count(out) -> int:
    from pathlib import Path

    folder = Path(out) / "members"
    return len(list(folder.glob("member-*.csv"))) if folder.is_dir() else 0


def _show_warning(message, category, filename, lineno, file=None, line=None) -> None:
    print("warning: " + " ".join(str(message).split()), file=sys.stderr)


def run(args: argparse.Namespace) -> int:
    """Run ``python -m ssclib ensemble`` with the parsed ``args``; return the exit code."""
    import warnings

    from ..fileio import interrupt_exit_code, sigterm_as_interrupt

    with warnings.catch_warnings():
        warnings.showwarning = _show_warning
        warnings.simplefilter("always", UserWarning)
        try:
            with sigterm_as_interrupt():
                return _run(args)
        except KeyboardInterrupt as exc:  # a signal before or after the run itself
            from ..study.ensemble_files import shutdown_workers

            shutdown_workers()
            return _fail(args, "interrupted" if interrupt_exit_code(exc) == 130 else "stopped by SIGTERM",
                         interrupt_exit_code(exc))


def _run(args) -> int:
    from pathlib import Path

    from ..fileio import interrupt_exit_code
    from ..study import ensemble, ensemble_files, ensemble_targets
    from .reproduce import prepare_out_dir, check_out_dir

    n = ensemble.ENSEMBLE_SIZE if args.n is None else args.n
    seed = ensemble_targets.ENSEMBLE_SEED if args.seed is None else args.seed
    try:
        out = check_out_dir(args.out, argument="--out")
        ensemble_files.check_layout(Path(out))  # DIR/members a file, DIR/ensemble.csv a folder
        ensemble_files.scan_members(Path(out) / "members", seed)  # another seed: refused now
        prepare_out_dir(Path(out))  # created (as the run would) and a file can be made in it
    except (TypeError, ValueError) as exc:
        return _fail(args, str(exc), 2)
    hint = "" if args.traceback else " (--traceback shows where)"
    n_runs = len(ensemble_files.previous_runs(Path(out)))
    try:
        ens = ensemble.run_ensemble(out, n=n, seed=seed, n_jobs=args.n_jobs)
    except KeyboardInterrupt as exc:
        ensemble_files.shutdown_workers()
        what = "interrupted" if interrupt_exit_code(exc) == 130 else "stopped by SIGTERM"
        return _fail(args, f"{what}; {_done_count(out)} member(s) are in {out}/members, and the same "
                           "command resumes the run", interrupt_exit_code(exc))
    except ValueError as exc:
        return _fail(args, str(exc), 2)
    except Exception as exc:  # noqa: BLE001 - one line, the traceback on request
        return _fail(args, f"the ensemble run failed: {type(exc).__name__}: {exc}{hint}", 1)
    prov = ens.provenance
    last = prov["runs"][-1] if prov["runs"] and len(prov["runs"]) > n_runs else None
    median = prov["seconds per member"]["median"]
    line = (f"wrote {out}/ensemble.csv and ensemble.json: {prov['members ok']} of {ens.size} members "
            f"converged, {prov['members failed']} failed"
            + (f"; {median:.1f} s per member (median)" if median is not None else "")
            + (f"; {last['members computed']} computed now in {last['wall seconds']:.0f} s" if last
               else "; all were there already"))
    print(line, file=sys.stderr)
    for f in prov["failures"]:
        print(f"  member {f['member']} failed: {f['reason']}", file=sys.stderr)
    return 0
