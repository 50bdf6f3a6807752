"""Figures of chapter 4 (the digital implementation): the series exponential and the decay rates.

The error and the terms of the truncated series for ``e^{A dt}`` (Eqs. 39-40, Sec. IV), and the
decay rates of modes 1-6 and the damping modes 7-19 need for a stable sampled loop against a
setting of the PC-1000's chain (sensor filter corner, sampling rate; Eqs. 37-42).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from numpy.typing import ArrayLike

from ..core._checks import check_positive
from ._common import get_axes, check_mapping

__all__ = ["plot_series_error", "plot_series_terms", "plot_decay_panels", "plot_damping_needed"]


def plot_series_error(errors: Mapping[str, Any], ax: Axes | None = None, marks: Mapping[str, float] | None = None,
                      floor: float = 1e-17, legend: bool = True) -> Axes:
    """Relative error of the truncated series for ``e^{A dt}`` against the step.

    ``errors`` maps a label to a :class:`ssclib.digital.SeriesError`; the plain series is drawn
    solid, the scaled one dashed, one colour per matrix (brown, cyan, ...: none of the designs'
    colours). ``marks`` maps a label to a step (s)
    drawn as a vertical dotted line (for example the paper's 0.001 s). Errors below ``floor``
    (exact agreement) are drawn at it. ``legend=False`` leaves the legend to the caller (for
    one legend of a figure: ``ax.get_legend_handles_labels()``).

    Raises
    ------
    TypeError
        ``errors`` (or ``marks``) is not a dict, an entry has no ``dt``, ``plain`` and
        ``scaled``; ``ax`` not an Axes.
    ValueError
        ``errors`` empty; ``floor`` or a mark not finite and > 0.
    """
    for lab, err in check_mapping(errors, "errors").items():
        if not all(hasattr(err, a) for a in ("dt", "plain", "scaled")):
            raise TypeError(f"errors[{lab!r}] must be a SeriesError (dt, plain, scaled), got {type(err).__name__}.")
    if marks is not None and not isinstance(marks, Mapping):
        raise TypeError(f"marks must be a dict of label -> step (s) or None, got {type(marks).__name__}.")
    marks = {lab: check_positive(dt, f"marks[{lab!r}] (s)") for lab, dt in (marks or {}).items()}
    floor = check_positive(floor, "floor")
    ax = get_axes(ax, (7, 4.5))
    colors = ("tab:brown", "tab:cyan", "tab:olive", "tab:pink")  # no design's colour: these are matrices
    for i, (lab, err) in enumerate(errors.items()):
        color = colors[i % len(colors)]
        ax.loglog(err.dt, np.clip(err.plain, floor, None), "-", color=color, label=f"{lab}: plain series")
        ax.loglog(err.dt, np.clip(err.scaled, floor, None), "--", color=color,
                  label=f"{lab}: scaling and squaring")
    for lab, dt in marks.items():
        ax.axvline(dt, color="k", lw=0.8, ls=":")
        ax.annotate(lab, (dt, 0.5), xycoords=("data", "axes fraction"), rotation=90, fontsize=8,
                    xytext=(3, 0), textcoords="offset points")
    ax.set_xlabel("time step dt (s)")
    ax.set_ylabel("relative error vs scipy.linalg.expm")
    ax.set_ylim(floor / 2, 1e3)
    if legend:
        ax.legend(fontsize=8, loc="upper left")
    return ax


def plot_series_terms(term_norms: Mapping[str, ArrayLike], n_terms: int, ax: Axes | None = None) -> Axes:
    """1-norms of the terms ``(A dt)^k / k!`` of the exponential series against ``k``.

    ``term_norms`` maps a label (a step, say) to the norms of terms ``0, 1, ...``; ``n_terms``
    (the paper's 15) marks the last term the truncated series keeps with a dotted line. Lines
    are shades of viridis, dark to light in the order of ``term_norms``.
    """
    ax = get_axes(ax, (7, 4.5))
    shades = plt.cm.viridis(np.linspace(0.15, 0.8, max(len(term_norms), 1)))
    for i, (lab, norms) in enumerate(term_norms.items()):
        norms = np.asarray(norms, float)
        ax.semilogy(np.arange(norms.size), norms, "o-", ms=3, color=shades[i], label=lab)
    ax.axvline(n_terms - 1, color="k", ls=":", lw=0.8, label=f"last of the {n_terms} terms kept")
    ax.set_xlabel("term k")
    ax.set_ylabel("1-norm of (A dt)^k / k!")
    ax.legend(fontsize=8)
    return ax


def plot_decay_panels(decay: pd.DataFrame, key: str, axes: Sequence[Axes] | np.ndarray, chosen: float | None = None,
                      chosen_label: str | None = None, xlabel: str | None = None, log_x: bool = True,
                      ticks: ArrayLike | None = None) -> tuple[list[Artist], list[str]]:
    """Decay rate of each controlled mode against a setting, one panel per mode, one line per design.

    ``decay`` is a long table with columns ``key`` (the setting: a filter corner in Hz, a
    sampling rate), ``design``, ``mode`` and ``percent`` (decay rate as a share of the
    continuous loop's, :func:`ssclib.study.digital.sensor_filter_decay`). Each
    design has its colour, marker and line style (``ssclib.style.design_style``); the
    continuous design (100 %) and the stability limit (0 %) are drawn as horizontal lines and a
    ``chosen`` value of the setting as a vertical dotted line. ``axes`` holds one axes per mode;
    ``ticks`` are the setting's values to label (default all of them). Returns the legend handles
    and labels (for one legend of the figure).
    """
    from ..style import design_style

    values = np.sort(decay[key].unique()) if ticks is None else np.asarray(ticks, float)
    for ax, mode in zip(np.ravel(axes), np.sort(decay["mode"].unique())):
        for design in decay["design"].unique():
            d = decay[(decay["design"] == design) & (decay["mode"] == mode)].sort_values(key)
            ax.plot(d[key], d["percent"], ms=4, label=design, **design_style(design))
        ax.axhline(100, color="0.4", lw=0.8, ls="-.", label="continuous loop (100 %)")
        ax.axhline(0, color="k", lw=0.8, label="stability limit (0 %)")
        if chosen is not None:
            ax.axvline(chosen, color="k", ls=":", lw=1.0, label=chosen_label or f"chosen {chosen:g}")
        if log_x:
            ax.set_xscale("log")
            ax.set_xticks(values)
            ax.set_xticklabels([f"{v:g}" for v in values])
            ax.xaxis.set_minor_formatter(plt.NullFormatter())
        ax.set_title(f"mode {mode}")
        if xlabel:
            ax.set_xlabel(xlabel)
    return np.ravel(axes)[0].get_legend_handles_labels()


def plot_damping_needed(need: pd.DataFrame, ax: Axes | None = None, chosen: float | None = None,
                        chosen_label: str | None = None, reference: float | None = None,
                        reference_label: str | None = None, xlabel: str | None = None,
                        ylabel: str = "damping ratio of the higher modes") -> Axes:
    """The damping ratio modes 7-19 need for a stable loop against a setting, one line per design.

    ``need`` is a table indexed by the setting with one column per design (as
    :func:`ssclib.study.digital.stabilizing_damping_vs_sensor_filter` returns);
    each design in its ``ssclib.style.design_style``. ``reference`` (a damping ratio, e.g.
    the paper's low estimate 0.001) is a horizontal dashed line, ``chosen`` a vertical dotted one.
    """
    from ..style import design_style

    ax = get_axes(ax, (7, 3.5))
    for design in need.columns:
        ax.plot(need.index, need[design], ms=4, label=design, **design_style(design))
    if reference is not None:
        ax.axhline(reference, color="0.4", ls="--", lw=0.9, label=reference_label or f"{reference:g}")
    if chosen is not None:
        ax.axvline(chosen, color="k", ls=":", lw=1.0, label=chosen_label or f"chosen {chosen:g}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xticks(need.index)
    ax.set_xticklabels([f"{v:g}" for v in need.index])
    ax.xaxis.set_minor_formatter(plt.NullFormatter())
    ax.set_ylabel(ylabel)
    if xlabel:
        ax.set_xlabel(xlabel)
    ax.legend(fontsize=8, loc="center left", bbox_to_anchor=(1.01, 0.5), frameon=False)
    return ax
