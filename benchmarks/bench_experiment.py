"""Speed of ssclib.experiment.simulate_discrete: simulated seconds per wall-clock second.

A random, stable, lightly damped ~60-state sampled closed loop at 2000 samples/s (28 structural
modes from 1.9 Hz up, zero-order-hold discretized; three colocated velocity sensors through a
first-order filter and a one-sample controller delay; excitation at one actuator; three
displacement outputs) is driven by 60 s of band-limited noise. Each method is timed and checked
against scipy.signal.dlsim.

Run: python benchmarks/bench_experiment.py [--seconds 60] [--repeat 3]
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import scipy.linalg as sla
import scipy.signal as ss

from ssclib.experiment import band_limited_noise, frf_theory, simulate_discrete

FS = 2000.0


def random_closed_loop(n_modes=28, fs=FS, seed=1):
    """(Ad, Bd, Cd, Dd) of a random stable sampled closed loop; 2 n_modes + 6 states."""
    rng = np.random.default_rng(seed)
    w = 2 * np.pi * 1.9 * (600 / 1.9) ** np.linspace(0, 1, n_modes) ** 1.3
    zeta = rng.uniform(0.002, 0.02, n_modes)
    phi_act = rng.standard_normal((n_modes, 3))  # mode shapes at the 3 sensor/actuator points
    phi_out = rng.standard_normal((n_modes, 3))  # mode shapes at the 3 displacement probes
    n = n_modes
    A = np.block([[-np.diag(2 * zeta * w), -np.diag(w**2)], [np.eye(n), np.zeros((n, n))]])
    B = np.vstack([phi_act, np.zeros((n, 3))])
    Cv = np.hstack([phi_act.T, np.zeros((3, n))])
    Cq = np.hstack([np.zeros((3, n)), phi_out.T])
    dt = 1.0 / fs
    M = sla.expm(np.block([[A, B], [np.zeros((3, 2 * n + 3))]]) * dt)
    Ap, Bp = M[: 2 * n, : 2 * n], M[: 2 * n, 2 * n :]
    a = np.exp(-2 * np.pi * 200.0 * dt)  # 200 Hz first-order filter on the measurements
    gain = 0.05
    while True:
        Dg = gain * np.eye(3)
        Acl = np.block(
            [
                [Ap, np.zeros((2 * n, 3)), -Bp @ Dg],
                [(1 - a) * Cv, a * np.eye(3), np.zeros((3, 3))],
                [np.zeros((3, 2 * n)), np.eye(3), np.zeros((3, 3))],
            ]
        )
        if np.abs(np.linalg.eigvals(Acl)).max() < 1 - 1e-6:
            break
        gain /= 2
    Bcl = np.vstack([Bp[:, 2:3], np.zeros((6, 1))])
    Ccl = np.hstack([Cq, np.zeros((3, 6))])
    return Acl, Bcl, Ccl, np.zeros((3, 1))


def timed(fn, repeat):
    best, out = np.inf, None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=60.0, help="simulated time, s")
    ap.add_argument("--repeat", type=int, default=3, help="best of this many runs")
    args = ap.parse_args(argv)

    Ad, Bd, Cd, Dd = random_closed_loop()
    N = int(round(args.seconds * FS))
    u = band_limited_noise(N, FS, 0.0, 50.0, 1.0, seed=0, kind="random")[:, None]
    lam, V = np.linalg.eig(Ad)
    print(
        f"closed loop: {Ad.shape[0]} states, {Bd.shape[1]} input, {Cd.shape[0]} outputs, "
        f"spectral radius {np.abs(lam).max():.6f}, eigenvector cond {np.linalg.cond(V):.1e}"
    )
    print(f"record: {N} samples = {args.seconds:g} s at {FS:g} samples/s; best of {args.repeat}")

    t_ref, (_, y_ref, _) = timed(lambda: ss.dlsim((Ad, Bd, Cd, Dd, 1 / FS), u), args.repeat)
    scale = np.abs(y_ref).max()
    rows = [("scipy.signal.dlsim", t_ref, 0.0)]
    cases = [
        ("loop (numpy matvec)", dict(method="loop")),
        ("block L=16", dict(method="block", block=16)),
        ("block L=64", dict(method="block", block=64)),
        ("block L=256", dict(method="block", block=256)),
        ("modal (lfilter per mode)", dict(method="modal")),
        ("auto", dict(method="auto")),
        ("auto + states", dict(method="auto", return_states=True)),
    ]
    for name, kw in cases:
        t, out = timed(lambda: simulate_discrete((Ad, Bd, Cd, Dd), u, **kw), args.repeat)
        y = out[0] if isinstance(out, tuple) else out
        rows.append((name, t, np.abs(y - y_ref).max() / scale))
    print(f"{'method':28s} {'wall s':>8s} {'x real time':>12s} {'max rel err vs dlsim':>22s}")
    for name, t, err in rows:
        print(f"{name:28s} {t:8.3f} {args.seconds / t:12.0f} {err:22.1e}")

    f = np.linspace(0.05, 50, 2000)
    A = np.block([[np.zeros((25, 25)), np.eye(25)], [-np.diag(np.linspace(10, 300, 25) ** 2), -0.02 * np.eye(25)]])
    B = np.vstack([np.zeros((25, 1)), np.ones((25, 1))])
    C = np.hstack([np.ones((3, 25)), np.zeros((3, 25))])
    for method in ("eig", "solve"):
        t, _ = timed(lambda: frf_theory((A, B, C), f, method=method), args.repeat)
        print(f"frf_theory 50 states, 2000 frequencies, method={method!r}: {1e3 * t:.1f} ms")


if __name__ == "__main__":
    main()
