"""The modal path against the dense path on a tensioned pinned beam chain (scipy.sparse).

Prints, for a chain of about 2,000 DOF: one evaluation of the constrained damping ratios with
their gradient by the modal path (``eval_modal``) and by the dense 2n closed loop
(``eval_dense``), their agreement, the agreement of the scanned closed-loop roots, the
convergence check; then an MFDRF design on a chain of about 10,000 DOF (modes by ``eigsh``)
end to end. ``--csv FILE`` also writes rows ``dof, stage, seconds, peak_mib``.

Run from the repository root: ``python benchmarks/bench_modal.py [--dense-dof 2000] [--big-dof 10000]``.
"""

from __future__ import annotations

import argparse
import csv
import resource
import sys
import time
from pathlib import Path

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from ssclib.control import (  # noqa: E402
    DRFOptions,
    damping_and_gradient,
    dense_counterpart,
    mfdrf,
    modal_convergence,
    modal_damping_and_gradient,
    modal_plant,
    spillover_scan,
)
from ssclib.core import Modes, beam_element  # noqa: E402
from ssclib.core.sparse import csc_for_superlu  # noqa: E402
from ssclib.core.tracking import track_modes  # noqa: E402


class Chain:
    """A pinned-pinned tensioned beam of ``n_el`` elements (DOF ``w1..w{n-1}``, ``t0..t{n}``)."""

    def __init__(self, n_el: int, L: float = 100.0, EI: float = 1.0e3, rho: float = 1.0e-4, tension: float = 10.0):
        h = L / n_el
        k, m = beam_element(h, EI, rho, tension)
        labels = [f"w{i}" for i in range(1, n_el)] + [f"t{i}" for i in range(n_el + 1)]
        self.dof_labels = tuple(labels)
        self._pos = {lab: i for i, lab in enumerate(labels)}
        rows, cols, kv, mv = [], [], [], []
        for e in range(n_el):
            dofs = [self._pos.get(f"w{e}", -1), self._pos[f"t{e}"], self._pos.get(f"w{e + 1}", -1), self._pos[f"t{e + 1}"]]
            for a in range(4):
                for b in range(4):
                    if dofs[a] >= 0 and dofs[b] >= 0:
                        rows.append(dofs[a]); cols.append(dofs[b]); kv.append(k[a, b]); mv.append(m[a, b])
        n = len(labels)
        self.K = sp.csr_array(sp.coo_array((kv, (rows, cols)), shape=(n, n)))
        self.M = sp.csr_array(sp.coo_array((mv, (rows, cols)), shape=(n, n)))
        self.n = n
        self.n_el = n_el

    def index(self, labels):
        if isinstance(labels, str):
            return self._pos[labels]
        return [self._pos[lab] for lab in labels]

    def pairs(self, fractions=(0.13, 0.37, 0.61, 0.83)):
        return [f"w{max(1, int(round(f * self.n_el)))}" for f in fractions]

    def lowest_modes(self, k: int) -> Modes:
        lam, V = spla.eigsh(csc_for_superlu(self.K), k=k, M=csc_for_superlu(self.M), sigma=0.0, which="LM")
        order = np.argsort(lam)
        return Modes(np.sqrt(np.clip(lam[order], 0, None)), V[:, order])

    def dense_modes(self) -> Modes:
        lam, V = sla.eigh(self.K.toarray(), self.M.toarray())
        return Modes(np.sqrt(np.clip(lam, 0, None)), V)


def peak_mib() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def timed(fn, repeat=1):
    best = np.inf
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t)
    return out, best


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dense-dof", type=int, default=2000)
    ap.add_argument("--big-dof", type=int, default=10000)
    ap.add_argument("--k", type=int, default=200, help="retained modes of the modal path")
    ap.add_argument("--csv", type=Path, default=None)
    a = ap.parse_args(argv)
    rows = []

    chain = Chain(a.dense_dof // 2)
    pairs = chain.pairs()
    n_m = 6
    zeta = np.r_[np.full(n_m, 0.005), np.zeros(2 * a.k)]
    D = np.diag([0.02, 0.015, 0.02, 0.01]) + 0.002
    modes2k, t_modes = timed(lambda: chain.lowest_modes(2 * a.k))
    rows.append((chain.n, "modes", t_modes, peak_mib()))
    modes = Modes(modes2k.omega[: a.k], modes2k.Phi[:, : a.k])
    mp, t_build = timed(lambda: modal_plant(chain, modes, pairs, pairs, zeta))
    rows.append((chain.n, "modal_plant", t_build, peak_mib()))
    (zm, gm), t_modal = timed(lambda: modal_damping_and_gradient(mp, D, range(n_m)), repeat=5)
    rows.append((chain.n, "eval_modal", t_modal, peak_mib()))
    dense = dense_counterpart(chain, mp)
    Md = chain.M.toarray()
    dmodes = chain.dense_modes()
    print(f"{chain.n} DOF: eigsh vs eigh, lowest {2 * a.k} frequencies: "
          f"{np.max(np.abs(modes2k.omega - dmodes.omega[:2 * a.k]) / dmodes.omega[:2 * a.k]):.1e}")
    (zd, gd), t_dense = timed(lambda: damping_and_gradient(dense, D, dmodes.Phi[:, : a.k], range(n_m), M=Md))
    rows.append((chain.n, "eval_dense", t_dense, peak_mib()))
    print(f"eval_modal {t_modal * 1e3:.1f} ms ({mp.plant.n_states} states), eval_dense {t_dense:.2f} s "
          f"({dense.n_states} states): {t_dense / t_modal:.0f}x")
    print(f"constrained damping ratios: max rel. difference {np.max(np.abs(zm - zd) / np.abs(zd)):.1e}, "
          f"gradient {np.abs(gm - gd).max() / np.abs(gd).max():.1e}")
    # scanned roots: the dense loop tracked on the same lowest modes
    scan = spillover_scan(mp, D, n_modes=a.k)
    A_cl = dense.A - dense.B @ dense.rate_gain(D) @ dense.C
    trd = track_modes(A_cl, dmodes.Phi[:, : a.k], M=Md, omega_open=dmodes.omega[: a.k])
    rel = np.abs(scan.roots - trd.roots) / np.abs(trd.roots)
    for n_low in (20, 50, 100, a.k):
        print(f"scanned roots, lowest {n_low}: max rel. difference {rel[:n_low].max():.1e}")
    print(scan.summary())
    for kk in (10, 25, 50, 100):
        c = modal_convergence(chain, modes2k, pairs, pairs, zeta, D, range(n_m), k=kk)
        print(f"convergence check k = {kk} -> {2 * kk}: change {c.change:.1e}")

    big = Chain(a.big_dof // 2)
    pb = big.pairs()
    t0 = time.perf_counter()
    mb = big.lowest_modes(40)
    t_m = time.perf_counter() - t0
    mpb = modal_plant(big, mb, pb, pb, np.r_[np.full(n_m, 0.005), np.zeros(40)])
    eye = np.eye(mpb.size)
    d = mfdrf(mpb.plant, eye, 0.05, range(n_m), M=eye, options=DRFOptions(n_starts=4))
    t_all = time.perf_counter() - t0
    rows.append((big.n, "mfdrf", t_all, peak_mib()))
    print(f"MFDRF on {big.n} DOF (40 modes + {mpb.n_residual} residual, 4 starts): modes {t_m:.2f} s, "
          f"total {t_all:.2f} s, gamma {d.gamma:.4g}, zeta {np.round(d.zeta, 4).tolist()}")
    if a.csv:
        with open(a.csv, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["dof", "stage", "seconds", "peak_mib"])
            w.writerows(rows)


if __name__ == "__main__":
    main()
