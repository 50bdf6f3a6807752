"""Figures of chapter 5 (the virtual laboratory): Fig. 5 and the stability sweep.

The paper's Fig. 5 layout (Sec. V: the measured driving-point frequency responses of the
colocated pairs beside theory, one row per law) and the largest real part of the continuous and
the sampled loops against the damping ratio of modes 7-19, and an animation of the impulse
responses of one colocated pair under several laws. Frequencies in Hz, responses in in./lb.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.axes import Axes

from ..core._checks import check_count, check_positive
from ._common import check_mapping
from .animation import AnimationHTML, animate

__all__ = ["plot_dfrf_pairs", "plot_stability_sweep", "animate_responses"]


def plot_dfrf_pairs(rows: Mapping[str, Any], probe_index: int = 1, axes: np.ndarray | None = None,
                    fmax: float = 30.0, paper_marks: Mapping[str, Any] | None = None) -> np.ndarray:
    """Fig. 5 layout: one row per law, simulated measurement (left) beside theory (right).

    ``rows`` maps a law's label to an object with ``f`` (Hz), ``H`` (measured, ``(n_freq,
    n_probes)``) and ``theory`` (same shape), e.g. :class:`ssclib.study.VlabMeasurement`.
    Magnitudes in in./lb on a logarithmic axis, each law in its colour and line style
    (``ssclib.style.design_style``); ``probe_index`` selects the probe (1: grid point 6).
    ``paper_marks`` maps a law's label to a table indexed by feature with columns
    ``frequency`` (Hz), ``experiment magnitude`` and ``theory magnitude`` (in./lb), the values
    the paper quotes (the pivot of :func:`ssclib.study.published.fig5`): drawn in the paper's style
    on the measurement and on the theory panel of that law, with a legend. Returns the axes
    array.

    Raises
    ------
    TypeError
        ``rows`` is not a dict, an entry has no ``f``, ``H`` and ``theory``; ``probe_index``
        not an integer.
    ValueError
        ``rows`` empty or holding more than 8 laws; ``probe_index`` not a column of ``H``;
        ``fmax`` not finite and > 0; ``axes`` not ``len(rows)`` x 2.
    """
    from ..style import design_style, figsize

    rows = check_mapping(rows, "rows")
    if len(rows) > 8:
        raise ValueError(f"rows can hold at most 8 laws (panels a-p), got {len(rows)}.")
    fmax = check_positive(fmax, "fmax (Hz)")
    probe_index = check_count(probe_index, "probe_index")
    for label, m in rows.items():
        if not all(hasattr(m, a) for a in ("f", "H", "theory")):
            raise TypeError(f"rows[{label!r}] must have f, H and theory (a VlabMeasurement), got {type(m).__name__}.")
        for H, what in ((m.H, "H"), (m.theory, "theory")):
            if np.ndim(H) != 2 or not probe_index < np.shape(H)[1]:
                raise ValueError(
                    f"probe_index must be a column of rows[{label!r}].{what} (shape {np.shape(H)}), got {probe_index}."
                )
    if axes is not None and np.shape(axes) != (len(rows), 2):
        raise ValueError(f"axes must be an array of {len(rows)} x 2 Axes, got shape {np.shape(axes)}.")
    n = len(rows)
    if axes is None:
        _, axes = plt.subplots(n, 2, figsize=figsize(1.75 * n + 0.4), sharex=True, sharey=True,
                               squeeze=False)
    letters = "abcdefghijklmnop"
    marks = paper_marks or {}
    for i, (label, m) in enumerate(rows.items()):
        style = design_style(label)
        for j, (H, kind, quoted) in enumerate(((m.H, "measurement", "experiment magnitude"),
                                               (m.theory, "theory", "theory magnitude"))):
            ax = axes[i, j]
            ax.semilogy(m.f, np.abs(H[:, probe_index]), lw=0.9, color=style["color"],
                        linestyle=style["linestyle"], label=f"{label}, {kind}")
            ax.set_title(f"{letters[2 * i + j]}) {label}: {kind}", fontsize=9)
            ax.set_xlim(0, fmax)
            ax.grid(True, which="both", lw=0.3)
            if label in marks:
                q = marks[label]
                ax.plot(q["frequency"], q[quoted], ls="none", marker=design_style("paper")["marker"],
                        color=design_style("paper")["color"], ms=6, mew=1.2,
                        label=f"paper, {'experiment' if j == 0 else 'theory'} (Sec. V)")
                ax.legend(fontsize=8, loc="upper right")
            if j == 0:
                ax.set_ylabel("|DFRF| (in./lb)")
    for ax in axes[-1]:
        ax.set_xlabel("frequency (Hz)")
    return axes


def plot_stability_sweep(sweep: pd.DataFrame, thresholds: pd.DataFrame | None = None,
                         marks: Mapping[str, float] | None = None,
                         axes: Sequence[Axes] | np.ndarray | None = None,
                         ylim: tuple[float, float] = (-6.0, 4.0),
                         linthresh: float | None = 1e-3) -> Sequence[Axes] | np.ndarray:
    """Largest real part of each loop against the damping ratio of modes 7-19.

    Two panels: the continuous loops (left) and the virtual lab's sampled loops (right), each
    design in its colour and line style (``ssclib.style.design_style``); LQDRF is drawn as
    a wide pale line under MFDRF, so that the two stay visible where they coincide.

    Parameters
    ----------
    sweep : pandas.DataFrame
        Long table of :func:`ssclib.study.vlab.stability_sweep` (columns
        ``higher_modes``, ``design``, ``loop``, ``max real`` in 1/s).
    thresholds : pandas.DataFrame, optional
        :func:`ssclib.study.vlab.stability_thresholds` (columns ``design``,
        ``continuous``, ``virtual lab``): each threshold is drawn with the design's marker on the
        zero line of its panel (a threshold of 0, a loop stable without damping, is not drawn).
    marks : mapping, optional
        ``{label: damping ratio}`` drawn as vertical lines in both panels (e.g. the paper's
        0.001 and the virtual lab's choice), each in the legend.
    axes : pair of Axes, optional
    ylim : pair of float
        Limits of the real part, 1/s.
    linthresh : float or None
        The damping axis is symmetric-log, linear from 0 to ``linthresh`` and logarithmic
        beyond, so that thresholds near 0.001 and near 0.01 both show; None: a linear axis.

    Returns
    -------
    axes : pair of Axes
        One legend for both, below the panels.
    """
    from matplotlib.lines import Line2D

    from ..style import design_style, figsize

    if axes is None:
        _, axes = plt.subplots(1, 2, figsize=figsize(3.6), sharey=True)
    loops = ("continuous", "virtual lab")
    designs = list(dict.fromkeys(sweep["design"]))
    vline_styles = [dict(color="0.35", ls=":", lw=1.2), dict(color="0.35", ls="-.", lw=1.0),
                    dict(color="0.6", ls="--", lw=1.0), dict(color="0.6", ls=(0, (1, 3)), lw=1.2)]
    handles = []
    for d in designs:
        st = design_style(d)
        wide = d == "LQDRF"
        handles.append(Line2D([], [], color=st["color"], ls=st["linestyle"], marker=st["marker"],
                              lw=2.6 if wide else 1.3, alpha=0.55 if wide else 1.0, mfc="none",
                              label=f"{d} (marker: threshold)"))
    for ax, loop in zip(axes, loops):
        for d in designs:
            st = design_style(d)
            g = sweep[(sweep["design"] == d) & (sweep["loop"] == loop)].sort_values("higher_modes")
            wide = d == "LQDRF"
            ax.plot(g["higher_modes"], g["max real"], color=st["color"], ls=st["linestyle"],
                    lw=2.6 if wide else 1.3, alpha=0.55 if wide else 1.0, zorder=1 if wide else 2)
            if thresholds is not None:
                z = float(thresholds.set_index("design").loc[d, loop])
                if z > 0:
                    ax.plot(z, 0.0, ls="none", marker=st["marker"], mfc="none", mew=1.5, ms=7,
                            color=st["color"], zorder=3)
        for k, (label, z) in enumerate((marks or {}).items()):
            ax.axvline(z, **vline_styles[k % len(vline_styles)])
        ax.axhline(0, color="k", lw=0.8)
        ax.set_ylim(*ylim)
        if linthresh is not None:
            ax.set_xscale("symlog", linthresh=linthresh, linscale=0.6)
            ax.set_xlim(0, float(sweep["higher_modes"].max()))
        ax.set_title({"continuous": "continuous loops (Eqs. 21, 31)",
                      "virtual lab": "virtual lab (sampled loops)"}[loop])
        ax.set_xlabel("damping ratio of modes 7-19")
    for k, label in enumerate(marks or {}):
        handles.append(Line2D([], [], label=label, **vline_styles[k % len(vline_styles)]))
    axes[0].set_ylabel("largest real part of the loop (1/s)")
    axes[0].figure.legend(handles=handles, loc="lower center", ncol=2, fontsize=8, frameon=False,
                          bbox_to_anchor=(0.5, -0.02))
    axes[0].figure.tight_layout(rect=(0, 0.2, 1, 1))
    return axes


def animate_responses(t: np.ndarray, responses: Mapping[str, np.ndarray], n_frames: int = 24,
                      styles: Mapping[str, dict] | None = None, ylabel: str = "response",
                      dpi: int = 60) -> AnimationHTML:
    """Time responses drawn as they unfold: one panel per law, the trace growing frame by frame.

    Parameters
    ----------
    t : ndarray, shape (N,)
        Time, s.
    responses : mapping
        ``{label: y}`` with ``y`` of shape ``(N,)``, one panel each (same vertical scale).
    n_frames : int
        Frames of the animation (at least 2); frame ``k`` shows ``t <= t_end k / (n_frames - 1)``.
    styles : mapping, optional
        ``{label: matplotlib keyword arguments}`` of each trace (colour, line style).
    ylabel : str
        Label of the vertical axes, with its unit.
    dpi : int
        Resolution of the frames.

    Returns
    -------
    AnimationHTML
        The offline player (:func:`ssclib.plots.animation.animate`).

    Raises
    ------
    ValueError
        A response whose length differs from ``t``, or no response.
    """
    t = np.asarray(t, float)
    responses = check_mapping(responses, "responses")
    if not responses:
        raise ValueError("responses must name at least one law.")
    ys = {k: np.asarray(v, float) for k, v in responses.items()}
    for k, y in ys.items():
        if y.shape != t.shape:
            raise ValueError(f"response {k!r} has shape {y.shape}, but t has {t.shape}.")
    n_frames = check_count(n_frames, "n_frames")
    styles = dict(styles or {})
    top = 1.1 * max(np.abs(y).max() for y in ys.values())
    fig, axes = plt.subplots(len(ys), 1, figsize=(5.6, 1.5 + 1.2 * len(ys)), sharex=True,
                             squeeze=False)
    lines = []
    for ax, (k, y) in zip(axes[:, 0], ys.items()):
        (ln,) = ax.plot(t[:1], y[:1], lw=0.8, **styles.get(k, {}))
        lines.append((ln, y))
        ax.set_xlim(t[0], t[-1])
        ax.set_ylim(-top, top)
        ax.set_title(k, fontsize=9)
        ax.set_ylabel(ylabel, fontsize=8)
        ax.grid(True, lw=0.3)
    axes[-1, 0].set_xlabel("time (s)")
    fig.tight_layout()
    ends = np.linspace(0, t.size - 1, n_frames).astype(int)

    def update(k):
        for ln, y in lines:
            ln.set_data(t[:ends[k] + 1], y[:ends[k] + 1])
        return [ln for ln, _ in lines]

    return animate(fig, update, range(n_frames), dpi=dpi, interval=150, default_mode="once")
