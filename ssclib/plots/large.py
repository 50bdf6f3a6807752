"""Figures of chapter 6: the paper's methods beyond the laboratory.

The spillover of a controller over the lowest few hundred modes of a large structure (the
closed-loop damping of each mode, Secs. II-III, Eqs. 20-31), the lab beam as its model is
refined, and the cost of each stage against the number of degrees of freedom
(``benchmarks/bench_scale.py``).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd
from matplotlib.axes import Axes

from ..style import design_style
from ._common import get_axes, check_mapping

__all__ = ["plot_spillover_damping", "plot_refinement", "plot_scaling", "plot_frame_modes"]


def plot_spillover_damping(scans: Mapping[str, Any], n_controlled: int, ax: Axes | None = None,
                           floor: float = 1e-5) -> Axes:
    """Closed-loop damping ratio of every scanned mode against its frequency, one line per design.

    Parameters
    ----------
    scans : mapping
        ``{design: SpilloverScan}`` (:func:`ssclib.laws.spillover.spillover_scan`); each
        design is drawn in its book style.
    n_controlled : int
        The controlled modes (shaded).
    ax : Axes, optional
    floor : float
        Damping ratios below it (zero, negative: unstable) are drawn on a symmetric-log axis,
        linear within ``+-floor``.

    Returns
    -------
    Axes

    Raises
    ------
    TypeError
        ``scans`` is not a mapping.
    ValueError
        ``scans`` is empty.
    """
    scans = check_mapping(scans, "scans")
    if not scans:
        raise ValueError("scans must hold at least one design.")
    ax = get_axes(ax, (7, 3.6))
    for name, s in scans.items():
        hz = np.asarray(s.omega) / (2 * np.pi)
        ax.plot(hz, s.zeta, lw=1.0, ms=2.5, label=name, **design_style(name))
    first = next(iter(scans.values()))
    hz = np.asarray(first.omega) / (2 * np.pi)
    ax.axvspan(hz[0] * 0.9, hz[n_controlled - 1] * 1.05, color="0.9", zorder=0, label="controlled modes")
    ax.axhline(0.0, color="k", lw=0.6)
    ax.set_xscale("log")
    ax.set_yscale("symlog", linthresh=floor)
    lowest = min(float(np.min(s.zeta)) for s in scans.values())
    top = max(float(np.max(s.zeta)) for s in scans.values())
    ax.set_ylim(min(-floor, 2 * lowest), 2 * top)  # the unstable side only as far as it is used
    ax.set_xlabel("open-loop frequency (Hz)")
    ax.set_ylabel("closed-loop damping ratio")
    ax.legend(fontsize=8, ncol=3, loc="upper right")
    ax.grid(True, which="major", lw=0.3)
    return ax


def plot_refinement(table: pd.DataFrame, axes: Sequence[Axes] | None = None) -> Sequence[Axes]:
    """The lab beam refined (:func:`ssclib.study.refinement.refinement`): the reduced LQG's unstable
    modes, and the damping they need and the MFDRF optimum relative to the 19-DOF model's.

    Parameters
    ----------
    table : pandas.DataFrame
        The refinement table (columns ``dof``, ``LQG unstable``, ``LQG least zeta``,
        ``MFDRF gamma``).
    axes : two Axes, optional

    Returns
    -------
    the two Axes

    Raises
    ------
    KeyError
        A column is missing.
    """
    need = ["dof", "LQG unstable", "modes scanned", "LQG least zeta", "MFDRF gamma"]
    missing = [c for c in need if c not in table]
    if missing:
        raise KeyError(f"the refinement table lacks {missing}.")
    if axes is None:
        import matplotlib.pyplot as plt

        _, axes = plt.subplots(1, 2, figsize=(7, 3.0))
    a, b = axes
    dof = table["dof"].to_numpy()
    a.plot(dof, table["LQG unstable"], label="unstable", **design_style("LQG"))
    a.plot(dof, table["modes scanned"], color="0.5", lw=0.8, ls=":", label="modes scanned")
    a.set_xscale("log")
    a.set_yscale("log")
    a.set_xlabel("degrees of freedom")
    a.set_ylabel("modes (count)")
    a.legend(fontsize=8)
    need_z = -table["LQG least zeta"].to_numpy()
    b.plot(dof, need_z / need_z[0], label="LQG: damping needed", **design_style("LQG"))
    g = table["MFDRF gamma"].to_numpy()
    b.plot(dof, g / g[0], label=r"MFDRF: $\gamma$", **design_style("MFDRF"))
    b.set_xscale("log")
    b.set_xlabel("degrees of freedom")
    b.set_ylabel("relative to the 19-DOF model")
    b.legend(fontsize=8)
    for ax in axes:
        ax.grid(True, which="major", lw=0.3)
    return axes


def plot_scaling(bench: pd.DataFrame, ax: Axes | None = None,
                 stages: Sequence[str] | None = None) -> Axes:
    """Seconds of each stage against the number of DOF (log-log), from ``bench_scale.py``'s CSV.

    Parameters
    ----------
    bench : pandas.DataFrame
        Columns ``dof``, ``stage``, ``seconds``.
    ax : Axes, optional
    stages : sequence of str, optional
        The stages to draw, in order; default all, in the order they appear.

    Returns
    -------
    Axes

    Raises
    ------
    KeyError
        A column or a stage is missing.
    """
    for c in ("dof", "stage", "seconds"):
        if c not in bench:
            raise KeyError(f"the benchmark table lacks the column {c!r}.")
    stages = list(dict.fromkeys(bench["stage"])) if stages is None else list(stages)
    unknown = [s for s in stages if s not in set(bench["stage"])]
    if unknown:
        raise KeyError(f"no stage {unknown} in the benchmark table; it has {sorted(set(bench['stage']))}.")
    ax = get_axes(ax, (7, 3.6))
    markers = "osD^vP*X"
    for i, s in enumerate(stages):
        rows = bench[bench["stage"] == s].sort_values("dof")
        ax.plot(rows["dof"], rows["seconds"], marker=markers[i % len(markers)], ms=4, lw=1.0, label=s)
    d = np.array([bench["dof"].min(), bench["dof"].max()], dtype=float)
    t = bench["seconds"].median()
    ax.plot(d, t * d / d[0], color="0.6", lw=0.6, ls="--", label="linear in the DOF")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("degrees of freedom")
    ax.set_ylabel("time (s)")
    ax.legend(fontsize=8, ncol=2)
    ax.grid(True, which="major", lw=0.3)
    return ax


def plot_frame_modes(structure: Any, modes: Any, pairs: Sequence[str], n_modes: int = 4,
                     axes: Sequence[Axes] | None = None, scale: float = 0.12) -> Sequence[Axes]:
    """The lowest mode shapes of a planar frame (:func:`ssclib.model.tower.tower_frame`), with the
    pairs marked.

    Each panel draws the undeformed frame (grey), the mode's deflected joints joined floor by
    floor and column by column, and the pair DOF as triangles pointing along their direction
    (``u``: horizontal, ``w``: vertical) at their joints.

    Parameters
    ----------
    structure : SparseStructure
        A frame with DOF ``u<i>_<j>``, ``w<i>_<j>`` (and ``t<i>_<j>``), floors ``i`` from 1 and
        column lines ``j`` from 0, with ``info['stories']`` and ``info['bays']``.
    modes : Modes
        Its modes (at least ``n_modes``).
    pairs : sequence of str
        The pair DOF.
    n_modes : int
        Panels, one per mode.
    axes : sequence of Axes, optional
        At least ``n_modes``.
    scale : float
        Largest deflection drawn, as a fraction of the frame's height.

    Returns
    -------
    sequence of Axes

    Raises
    ------
    KeyError
        ``structure.info`` lacks ``stories`` or ``bays``.
    ValueError
        Fewer modes than ``n_modes``, or fewer axes.
    """
    import matplotlib.pyplot as plt

    ns, nb = int(structure.info["stories"]), int(structure.info["bays"])
    if modes.omega.size < n_modes:
        raise ValueError(f"n_modes = {n_modes} but only {modes.omega.size} modes given.")
    if axes is None:
        _, axes = plt.subplots(1, n_modes, figsize=(1.6 * n_modes, 4.0), sharey=True)
    axes = list(np.atleast_1d(axes))
    if len(axes) < n_modes:
        raise ValueError(f"{n_modes} axes needed, got {len(axes)}.")
    pos = {lab: i for i, lab in enumerate(structure.dof_labels)}
    width, height = nb + 0.0, ns * 0.5  # drawing units: bays of 1, stories of 0.5
    X0 = np.tile(np.arange(nb + 1.0), (ns + 1, 1))
    Z0 = np.repeat(np.arange(ns + 1.0)[:, None] * 0.5, nb + 1, axis=1)
    for k, ax in enumerate(axes[:n_modes]):
        phi = np.asarray(modes.Phi[:, k])
        U, W = np.zeros_like(X0), np.zeros_like(Z0)
        for i in range(1, ns + 1):
            for j in range(nb + 1):
                U[i, j], W[i, j] = phi[pos[f"u{i}_{j}"]], phi[pos[f"w{i}_{j}"]]
        big = max(np.abs(U).max(), np.abs(W).max(), np.finfo(float).tiny)
        X, Z = X0 + U / big * scale * height, Z0 + W / big * scale * height
        for grid_x, grid_z, style in ((X0, Z0, {"color": "0.8", "lw": 0.6}), (X, Z, {"color": "C0", "lw": 0.9})):
            ax.plot(grid_x, grid_z, **style)
            ax.plot(grid_x[1:].T, grid_z[1:].T, **style)
        for p in pairs:
            kind, (i, j) = p[0], map(int, p[1:].split("_"))
            ax.plot(X0[i, j], Z0[i, j], marker=">" if kind == "u" else "^", color="C3", ms=7, ls="none")
        ax.set_title(f"mode {k + 1}\n{modes.hz[k]:.2f} Hz", fontsize=9)
        ax.set_xlim(-0.6 * width - 0.5, 1.6 * width + 0.5)
        ax.set_aspect("equal")
        ax.axis("off")
    return axes
