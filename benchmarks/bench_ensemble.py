"""Time of one ensemble member and the speed-up of two workers over one (chapter 7).

Runs a few members of the book's ensemble (``ssclib.study.ensemble.compute_member``) into
temporary folders, first with one worker (``n_jobs=1``, in this process), then with two
(joblib's ``loky`` processes), and prints the wall-clock times. Usage:

    .venv/bin/python benchmarks/bench_ensemble.py [N_MEMBERS]

Set ``OMP_NUM_THREADS=1`` to compare one BLAS thread per worker in both cases (joblib limits the
threads of its worker processes to one per core by itself).
"""

import sys
import tempfile
import time

from ssclib.study.ensemble import run_ensemble


def timed(n, n_jobs):
    with tempfile.TemporaryDirectory() as out:
        start = time.perf_counter()
        ens = run_ensemble(out, n=n, n_jobs=n_jobs, progress=False, reference=False)
        wall = time.perf_counter() - start
    cpu = ens.members["cpu seconds"].median()
    return wall, cpu, int((ens.members["status"] == "ok").sum())


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 4
    w1, c1, ok1 = timed(n, 1)
    print(f"{n} members, 1 worker:  {w1:6.1f} s wall ({w1 / n:.1f} s per member; {c1:.1f} s cpu per member; {ok1} ok)")
    w2, c2, ok2 = timed(n, 2)
    print(f"{n} members, 2 workers: {w2:6.1f} s wall ({w2 / n:.1f} s per member; {c2:.1f} s cpu per member; {ok2} ok)")
    print(f"speed-up {w1 / w2:.2f}")


if __name__ == "__main__":
    main()
