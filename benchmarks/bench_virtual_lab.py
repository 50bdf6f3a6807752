"""Speed of the virtual laboratory: simulated seconds per wall-clock second.

The MFDRF closed loop of the full 19-DOF lab structure under the emulated PC-1000 at 2000
samples/s (1.35 dt delay, sensor and output RC filters; 50 states) and the LQG loop at 1000
samples/s (62 states) are driven by band-limited random excitation at grid point 9 with probe
noise, through ssclib.study.vlab.lab and VirtualLab.run. The aim is at least 100 times real time.

Run: python benchmarks/bench_virtual_lab.py [--seconds 120] [--repeat 3]
"""

from __future__ import annotations

import argparse
import time

from ssclib import study
from ssclib.study import Scenario
from ssclib.experiment import band_limited_noise


def bench(scenario, design, seconds, repeat):
    sc = scenario
    lab = study.vlab.lab(scenario, design)
    n = int(round(seconds * lab.fs))
    e = band_limited_noise(n, lab.fs, *sc.vlab_band_hz, sc.vlab_excitation_rms, seed=0, kind="random")
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        lab.run(e, probe_noise_rms=sc.vlab_probe_noise_rms, seed=1)
        best = min(best, time.perf_counter() - t0)
    return lab, best


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seconds", type=float, default=120.0, help="simulated seconds per run")
    ap.add_argument("--repeat", type=int, default=3, help="runs per law (the best is reported)")
    args = ap.parse_args()
    scenario = Scenario()
    for design in ("MFDRF", "LQG"):
        lab, wall = bench(scenario, design, args.seconds, args.repeat)
        print(f"{design:6s} {lab.fs:6.0f} samples/s, {lab.Phi.shape[0]} states: "
              f"{args.seconds:.0f} s simulated in {wall:.3f} s wall = {args.seconds / wall:7.0f} x real time")


if __name__ == "__main__":
    main()
