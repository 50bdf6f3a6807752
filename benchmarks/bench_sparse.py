"""Time the sparse assembly and the lowest modes of the lattice platform at 10^2 to 10^5 DOF.

Run from the top of the repository as
``PYTHONPATH=. python benchmarks/bench_sparse.py [--sizes 10000 100000] [--max-dof N] [--threads T] [--csv FILE]``.

For each size, the platform of :func:`ssclib.model.grid.space_grid` with about that many DOF
(:func:`ssclib.model.grid.bays_for_dof`), and for each stage

* ``assemble``: ``space_grid`` (element matrices, COO triplets, CSR, the checks of
  :class:`ssclib.core.sparse.SparseStructure`);
* ``modes_k40`` and ``modes_k220``: ``lowest_modes(k)`` with all its checks (residuals,
  M-orthonormality, Sturm count),

it runs the stage in a fresh Python process and records the wall time of the stage and the
peak resident memory of that process (``ru_maxrss``: the interpreter and numpy/scipy, about
100 MiB, included; the model is built in the process of a modes stage too). It prints one line
per (dof, stage) and, with ``--csv``, writes the rows with the columns ``dof``, ``stage``,
``seconds``, ``peak_mib`` and ``detail`` (for a modes stage: the largest relative residual and
the lowest and highest frequency in Hz). ``--threads T`` sets ``OPENBLAS_NUM_THREADS`` and
``OMP_NUM_THREADS`` of the child processes: ARPACK's orthogonalizations are thin matrix-vector
products, which threads slow down rather than speed up on a small or busy machine (measured on
2 cores under load: ``lowest_modes(40)`` at 10^4 DOF 0.4 s with one thread, 2 s with two). This
is a script, not a test: timings depend on the machine and its load.
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import subprocess
import sys

STAGES = ("assemble", "modes_k40", "modes_k220")

_CHILD = r"""
import json, resource, sys, time
import numpy as np
from ssclib.model.grid import bays_for_dof, space_grid
dof, stage = int(sys.argv[1]), sys.argv[2]
nx, ny = bays_for_dof(dof)
t = time.perf_counter()
s = space_grid(nx, ny)
seconds = time.perf_counter() - t
detail = ""
if stage.startswith("modes_k"):
    k = int(stage.removeprefix("modes_k"))
    t = time.perf_counter()
    m = s.lowest_modes(k)
    seconds = time.perf_counter() - t
    KP, MP = s.K @ m.Phi, s.M @ m.Phi
    rel = np.linalg.norm(KP - MP * m.omega**2, axis=0) / np.linalg.norm(KP, axis=0)
    detail = f"max residual {rel.max():.1e}; f = {m.hz[0]:.4f} .. {m.hz[-1]:.3f} Hz"
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
print(json.dumps({"dof": s.n, "stage": stage, "seconds": seconds, "peak_mib": peak, "detail": detail}))
"""


def run(dof: int, stage: str, threads: int | None = None) -> dict:
    """One stage at one size, in a fresh process; its JSON result."""
    env = dict(os.environ)
    if threads is not None:
        env["OPENBLAS_NUM_THREADS"] = env["OMP_NUM_THREADS"] = env["MKL_NUM_THREADS"] = str(threads)
    out = subprocess.run([sys.executable, "-c", _CHILD, str(dof), stage], capture_output=True, text=True,
                         check=True, env=env)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[100, 1000, 10_000, 100_000])
    parser.add_argument("--max-dof", type=int, default=None, help="leave out the sizes above N")
    parser.add_argument("--stages", nargs="+", default=list(STAGES), choices=STAGES)
    parser.add_argument("--threads", type=int, default=None, help="BLAS threads of the child processes")
    parser.add_argument("--csv", default=None, help="write the rows to this CSV file")
    args = parser.parse_args(argv)
    sizes = [n for n in args.sizes if args.max_dof is None or n <= args.max_dof]
    rows = []
    for n in sizes:
        for stage in args.stages:
            if stage == "modes_k220" and n < 1000:
                continue
            row = run(n, stage, args.threads)
            rows.append(row)
            print(f"{row['dof']:>7d} DOF  {stage:<11s} {row['seconds']:8.2f} s  {row['peak_mib']:7.0f} MiB  {row['detail']}",
                  flush=True)
    if args.csv:
        with open(args.csv, "w", newline="") as fh:
            writer = csv.DictWriter(fh, fieldnames=["dof", "stage", "seconds", "peak_mib", "detail"])
            writer.writeheader()
            writer.writerows(rows)


if __name__ == "__main__":
    main()
