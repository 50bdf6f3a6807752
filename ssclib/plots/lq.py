"""Figures of chapter 2 (LQG control and spillover): the Kalman filter and the damping sweep.

The real parts of the full-order alpha-shift Kalman filter's roots against Table 4 (Eq. 11,
Sec. III), and the largest real part of the reduced LQG loops (Eqs. 20-24) against the damping
ratio of modes 7-19, still (:func:`plot_damping_sweep`) or as the roots moving with that damping
(:func:`animate_damping_roots`). Real parts in 1/s.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping

import numpy as np
import pandas as pd
from matplotlib.axes import Axes
from numpy.typing import ArrayLike

from ._common import get_axes
from .animation import AnimationHTML

__all__ = ["plot_filter_real_parts", "plot_damping_sweep", "animate_damping_roots"]


def plot_filter_real_parts(model: ArrayLike, published: ArrayLike, alpha: float,
                           ax: Axes | None = None) -> Axes:
    """Real parts of the full-order Kalman filter's roots per mode (Table 4's filter column).

    ``model`` and ``published`` are the real parts (1/s) of modes 1, 2, ... of the model's filter
    (drawn in the style of ``'LQG full'``) and of the paper's (``'paper'`` style); ``alpha`` is
    the alpha shift (1/s), drawn as the bound ``-alpha`` that every filter pole lies left of and
    as ``-2 alpha``, near which a filter with little process noise puts them.
    """
    from ..style import design_style, figsize

    ax = get_axes(ax, figsize(3.2))
    modes = np.arange(1, len(model) + 1)
    ax.plot(modes, published, label="paper (Table 4)", **design_style("paper"))
    ax.plot(modes, model, label="model", **design_style("LQG full", linestyle="none", ms=7))
    ax.axhline(-alpha, color="0.4", ls=":", lw=1, label=f"-alpha = {-alpha:.1f} 1/s")
    ax.axhline(-2 * alpha, color="0.4", ls="--", lw=1, label=f"-2 alpha = {-2 * alpha:.1f} 1/s")
    ax.set_xticks(modes)
    ax.set_xlabel("mode")
    ax.set_ylabel("filter real part (1/s)")
    ax.legend(fontsize=8, ncol=2, loc="center right")
    return ax


def plot_damping_sweep(sweep: pd.DataFrame, thresholds: Mapping[str, float] | None = None,
                       paper_damping: float | None = None, ax: Axes | None = None) -> Axes:
    """Largest real part of reduced LQG loops against the damping ratio of modes 7-19.

    ``sweep`` is :func:`ssclib.study.lq.higher_mode_damping_sweep` (columns
    ``damping``, ``design``, ``largest RP (1/s)``); each design in its style of
    ``ssclib.style.design_style``. ``thresholds`` maps a design to its smallest stabilizing
    damping (marked on the zero line); ``paper_damping`` (the paper's 0.001) is drawn as a
    vertical line. The unstable region (real part >= 0) is shaded.
    """
    from ..style import design_style, figsize

    ax = get_axes(ax, figsize(3.4))
    for d, rows in sweep.groupby("design", sort=False):
        ax.plot(rows["damping"], rows["largest RP (1/s)"], label=d, **design_style(d))
    for d, z in (thresholds or {}).items():
        st = design_style(d)
        ax.plot([z], [0.0], marker="o", color=st["color"], mfc="white", ms=7, linestyle="none",
                label=f"{d} stable above {z:.5f}")
    if paper_damping is not None:
        ax.axvline(paper_damping, color="k", ls=":", lw=1, label=f"paper's Table 3 damping {paper_damping:g}")
    lo, hi = ax.get_ylim()
    ax.axhspan(0, max(hi, 0.1), color="tab:red", alpha=0.08, lw=0, label="unstable")
    ax.set_ylim(lo, max(hi, 0.1))
    ax.axhline(0, color="k", lw=0.8)
    ax.set_xlabel("damping ratio of modes 7-19")
    ax.set_ylabel("largest real part (1/s)")
    ax.legend(fontsize=8)
    return ax


def animate_damping_roots(frames: Iterable[tuple[float, ArrayLike]], n_modelled: int = 6,
                          linthresh: float = 0.01, dpi: int = 64) -> AnimationHTML:
    """The roots of a loop's structural modes as the damping of the unmodelled modes changes.

    ``frames`` is a sequence of pairs ``(zeta, roots)``: the damping ratio given to the modes
    above ``n_modelled`` and the closed-loop root of each structural mode (1/s, mode order, as
    :func:`ssclib.core.tracking.track_modes` assigns them) of the reduced LQG loop of
    Eqs. (20)-(24) on that plant. Each frame draws the roots in the upper s plane with a
    symmetric-log real axis (linear within ``linthresh``, as
    :func:`ssclib.plots.roots.plot_s_plane_spillover`): the modelled modes in grey, the
    unmodelled ones blue when stable and red when unstable, the title naming the damping (in %)
    and the unstable modes. Made by :func:`ssclib.plots.animation.animate`.

    Raises
    ------
    ValueError
        Fewer than two frames, roots that are not finite or of different counts, a damping
        ratio not in [0, 1).
    """
    import matplotlib.pyplot as plt

    from ..core._checks import check_positive
    from ..style import figsize
    from .animation import animate

    linthresh = check_positive(linthresh, "linthresh")
    frames = [(float(z), np.asarray(r, dtype=complex)) for z, r in frames]
    if len(frames) < 2:
        raise ValueError(f"frames must hold at least 2 (damping, roots) pairs, got {len(frames)}.")
    n = frames[0][1].size
    for z, r in frames:
        if r.shape != (n,) or not np.all(np.isfinite(r)):
            raise ValueError(f"every frame needs {n} finite roots (one per mode); damping {z:g} has {r.size}.")
        if not 0.0 <= z < 1.0:
            raise ValueError(f"a damping ratio must be in [0, 1), got {z!r}.")
    allr = np.concatenate([r for _, r in frames])
    fig, ax = plt.subplots(figsize=figsize(3.6))
    ax.set_xscale("symlog", linthresh=linthresh)
    ax.set_yscale("log")
    lo = min(allr.real.min() * 1.3, -1.0)
    hi = max(allr.real.max() * 1.3, 1.0)
    ax.axvspan(0, hi, color="tab:red", alpha=0.08, lw=0, label="unstable half plane")
    ax.set_xlim(lo, hi)
    ax.set_ylim(np.abs(allr.imag).min() * 0.7, np.abs(allr.imag).max() * 1.4)
    ax.axvline(0, color="k", lw=0.8)
    modelled = ax.plot([], [], "o", color="0.6", ms=5, label=f"modes 1-{n_modelled}")[0]
    stable = ax.plot([], [], "o", color="tab:blue", ms=6, label="unmodelled, stable")[0]
    unstable = ax.plot([], [], "X", color="tab:red", ms=8, label="unmodelled, unstable")[0]
    ax.set_xlabel(f"real part (1/s), symmetric log scale, linear within \u00b1{linthresh:g}")
    ax.set_ylabel("imaginary part (rad/s)")
    ax.legend(loc="lower right", fontsize=8)  # the unstable roots are of high frequency
    title = ax.set_title("", fontsize=9)

    def update(k):
        z, r = frames[k]
        hi_r = r[n_modelled:]
        bad = hi_r.real >= 0
        modelled.set_data(r[:n_modelled].real, np.abs(r[:n_modelled].imag))
        stable.set_data(hi_r[~bad].real, np.abs(hi_r[~bad].imag))
        unstable.set_data(hi_r[bad].real, np.abs(hi_r[bad].imag))
        names = ", ".join(str(n_modelled + 1 + i) for i in np.flatnonzero(bad)) or "none"
        title.set_text(f"damping of modes {n_modelled + 1}-{n}: {100 * z:.2f} %; unstable: {names}")

    update(0)
    fig.tight_layout()
    return animate(fig, update, range(len(frames)), interval=250, dpi=dpi, default_mode="once")
