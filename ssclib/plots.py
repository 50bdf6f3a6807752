"""Figures the chapters share: the schematic of the structure, mode shapes, s-plane roots.

Each function draws on a matplotlib ``Axes`` it is given (or a new one) and returns the axes;
none sets a backend or calls ``show``.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from typing import TYPE_CHECKING, Any

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from numpy.typing import ArrayLike

from .core._checks import as_vector, check_count, check_finite, check_labels, check_positive

if TYPE_CHECKING:
    from .core.structure import Structure
    from .model.lab import LabParameters

__all__ = ["draw_lab_schematic", "plot_mode_shapes", "plot_s_plane", "plot_s_plane_spillover"]


def _axes(ax: Axes | None, figsize: tuple[float, float]) -> Axes:
    if ax is None:
        _, ax = plt.subplots(figsize=figsize)
    elif not isinstance(ax, Axes):
        raise TypeError(f"ax must be a matplotlib Axes or None, got {type(ax).__name__}.")
    return ax


def _mapping(value: Any, name: str) -> Mapping:
    """``value`` if it is a non-empty mapping of labels to data, else ``TypeError``/``ValueError``."""
    if not isinstance(value, Mapping):
        raise TypeError(f"{name} must be a dict of label -> data, got {type(value).__name__}.")
    if not value:
        raise ValueError(f"{name} must not be empty.")
    return value


def _root_sets(root_sets: Any) -> list[tuple[str, np.ndarray, dict]]:
    """``(label, roots, style)`` of each entry of a ``root_sets`` dict (see :func:`plot_s_plane`)."""
    out = []
    for label, value in _mapping(root_sets, "root_sets").items():
        roots, style = value if isinstance(value, tuple) else (value, {})
        if not isinstance(style, Mapping):
            raise TypeError(f"root_sets[{label!r}]: the style must be a dict, got {type(style).__name__}.")
        out.append((label, as_vector(roots, f"root_sets[{label!r}]", complex_ok=True).astype(complex), dict(style)))
    return out


def draw_lab_schematic(params: LabParameters, ax: Axes | None = None, pairs: Iterable[str] | None = None,
                       extra_sensors: Iterable[str] | None = None) -> Axes:
    """Side view of the laboratory structure (the paper's Figs. 1-2, redrawn).

    The beam hangs vertically with grid point 1 at the top; the cables run to the supports above
    and below; the crosspiece (seen end-on in the paper's out-of-plane motion, drawn here as a
    horizontal bar) is clamped at ``params.crosspiece_position``; colocated sensor/actuator
    pairs (default :data:`ssclib.model.lab.PAIRS`) and the extra sensors of the five-sensor LQG
    (default :data:`ssclib.model.lab.EXTRA_SENSORS`) are marked. Lengths come from
    :data:`ssclib.model.lab.GEOMETRY` (beam length, element count, crosspiece length).

    Raises
    ------
    TypeError
        ``params`` is not :class:`~ssclib.model.lab.LabParameters`, ``ax`` not an Axes.
    KeyError
        A pair or sensor is not a grid-point translation ``w1`` ... ``w9``.
    """
    from .model.lab import EXTRA_SENSORS, GEOMETRY, PAIRS, LabParameters, grid_points

    if not isinstance(params, LabParameters):
        raise TypeError(f"params must be LabParameters, got {type(params).__name__}.")
    pairs = PAIRS if pairs is None else tuple(pairs)
    extra_sensors = EXTRA_SENSORS if extra_sensors is None else tuple(extra_sensors)
    pair_points = grid_points(pairs, "pairs")
    extra_points = grid_points(extra_sensors, "extra_sensors")
    ax = _axes(ax, (5, 7))
    L = float(GEOMETRY["beam_length"])
    n_el = int(GEOMETRY["n_elements"])
    spacing = L / n_el
    half = float(GEOMETRY["crosspiece_length"]) / 2
    y = lambda x: -x  # noqa: E731  (depth below the top of the beam, in.)
    top, bot = params.cable_length_top, params.cable_length_bottom
    ax.plot([0, 0], [y(0), y(L)], color="0.2", lw=4, solid_capstyle="butt",
            label=f"steel beam {L:g} in.")
    for dx in (-3, 3):
        ax.plot([0, dx], [y(0), top], color="tab:brown", lw=1.2)
        ax.plot([0, dx], [y(L), y(L) - bot], color="tab:brown", lw=1.2)
    ax.plot([], [], color="tab:brown", lw=1.2, label="cables (strings in tension)")
    ax.fill_between([-6, 6], top, top + 2, color="0.8", hatch="//", edgecolor="0.5")
    ax.fill_between([-6, 6], y(L) - bot - 2, y(L) - bot, color="0.8", hatch="//", edgecolor="0.5")
    for i in range(n_el + 1):
        ax.plot(0, y(spacing * i), "o", color="k", ms=4)
        ax.annotate(str(i + 1), (0, y(spacing * i)), xytext=(-14, -3), textcoords="offset points",
                    fontsize=8)
    xc = params.crosspiece_position
    ax.plot([-half, half], [y(xc), y(xc)], color="tab:gray", lw=3,
            label=f"aluminium crosspiece {2 * half:g} in.")
    ax.plot([-half, half], [y(xc), y(xc)], "s", color="tab:red", ms=6, label="magnets (crosspiece mass)")

    for g in pair_points:
        ax.plot(2.5, y(spacing * (g - 1)), ">", color="tab:blue", ms=9)
    ax.plot([], [], ">", color="tab:blue", ms=9,
            label="sensor/actuator pairs " + ", ".join(map(str, pair_points)))
    for g in extra_points:
        ax.plot(2.5, y(spacing * (g - 1)), "^", color="tab:green", ms=7)
    if len(extra_points):
        ax.plot([], [], "^", color="tab:green", ms=7,
                label="extra LQG sensors " + ", ".join(map(str, extra_points)))
    ax.set_xlim(-half - 4, half + 4)
    ax.set_xlabel("in.")
    ax.set_ylabel("height relative to grid point 1 (in.)")
    ax.set_aspect("equal")
    ax.legend(loc="center left", bbox_to_anchor=(1.02, 0.5), fontsize=8, frameon=False)
    ax.set_title("Laboratory structure (side view, reconstructed proportions)")
    return ax


def plot_mode_shapes(structure: Structure, n_modes: int = 6, axes: ArrayLike | None = None,
                     omega_paper: ArrayLike | None = None) -> np.ndarray | Axes:
    """Translations of the first ``n_modes`` mass-normalized modes along the beam (Fig. 2).

    Each mode is scaled to a maximum translation of 1; the crosspiece DOF is drawn as a marker
    at its clamp height, offset to the right. ``omega_paper`` (rad/s, at least ``n_modes``)
    adds the published frequencies to the titles.

    Raises
    ------
    TypeError
        ``structure`` is not a Structure, ``n_modes`` not an integer.
    ValueError
        ``n_modes`` not 1 to ``structure.n``; fewer than ``n_modes`` axes or ``omega_paper``
        values; a structure without the lab's crosspiece position.
    KeyError
        The structure lacks a DOF of the lab structure.
    """
    from .core.structure import Structure
    from .model.lab import GEOMETRY

    if not isinstance(structure, Structure):
        raise TypeError(f"structure must be a Structure, got {type(structure).__name__}.")
    n_modes = check_count(n_modes, "n_modes", 1, structure.n)
    if omega_paper is not None:
        omega_paper = as_vector(omega_paper, "omega_paper")
        if omega_paper.size < n_modes:
            raise ValueError(f"omega_paper must give at least n_modes = {n_modes} frequencies, got {omega_paper.size}.")
    if axes is not None and np.atleast_1d(axes).size < n_modes:
        raise ValueError(f"axes must hold at least n_modes = {n_modes} axes, got {np.atleast_1d(axes).size}.")
    modes = structure.modes()
    n_nodes = GEOMETRY["n_elements"] + 1
    w_idx = structure.index([f"w{i}" for i in range(1, n_nodes + 1)])
    c_idx = structure.index("crosspiece")
    if "parameters" not in structure.info:
        raise ValueError("plot_mode_shapes needs a lab structure (its info holds the crosspiece position).")
    xc = structure.info["parameters"]["crosspiece_position"]
    if axes is None:
        _, axes = plt.subplots(1, n_modes, figsize=(2.0 * n_modes, 4.2), sharey=True)
    depth = -(GEOMETRY["beam_length"] / GEOMETRY["n_elements"]) * np.arange(n_nodes)
    for j, ax in enumerate(np.atleast_1d(axes)[:n_modes]):
        phi = modes.Phi[:, j]
        scale = np.abs(phi[w_idx + [c_idx]]).max()
        ax.axvline(0, color="0.85", lw=1)
        ax.plot(phi[w_idx] / scale, depth, "o-", color="tab:blue", ms=3)
        ax.plot(phi[c_idx] / scale, -xc, "s", color="tab:red", ms=6)
        title = f"mode {j + 1}\n{modes.hz[j]:.2f} Hz"
        if omega_paper is not None:
            title += f" ({omega_paper[j] / (2 * np.pi):.2f})"
        ax.set_title(title, fontsize=9)
        ax.set_xlim(-1.3, 1.3)
        ax.set_xlabel("translation (max 1)")
    np.atleast_1d(axes)[0].set_ylabel("height relative to grid point 1 (in.)")
    return axes


def plot_s_plane(root_sets: Mapping[str, Any], ax: Axes | None = None, xlim: tuple[float, float] | None = None,
                 ylabel: str = "imaginary part (rad/s)") -> Axes:
    """Scatter of closed-loop roots in the upper half s plane (1/s), one marker set per design.

    ``root_sets`` maps a label to a complex array (or a (array, style dict) pair).

    Raises
    ------
    TypeError
        ``root_sets`` is not a dict, a style not a dict, ``ax`` not an Axes.
    ValueError
        ``root_sets`` is empty, roots are not finite, ``xlim`` is not two finite numbers.
    """
    sets = _root_sets(root_sets)
    if xlim is not None:
        xlim = tuple(as_vector(xlim, "xlim", 2))
    ax = _axes(ax, (7, 5))
    for label, r, style in sets:
        r = r[r.imag >= 0]
        ax.plot(r.real, r.imag, ls="none", label=label, **({"marker": "o"} | style))
    ax.axvline(0, color="k", lw=0.8)
    ax.set_xlabel("real part (1/s)")
    ax.set_ylabel(ylabel)
    if xlim is not None:
        ax.set_xlim(*xlim)
    ax.legend()
    return ax


def plot_s_plane_spillover(root_sets: Mapping[str, Any], ax: Axes | None = None, linthresh: float = 0.01,
                           title: str | None = None) -> Axes:
    """Closed-loop roots on a symmetric-log real axis and a log imaginary axis (1/s, rad/s).

    Spillover moves the roots of unmodelled modes to within a few thousandths of 1/s of the
    imaginary axis, or just across it: a linear real axis spanning the regulator's -14 1/s hides
    them. The real axis is linear within ``+-linthresh`` and logarithmic outside; the right half
    plane (unstable) is shaded. ``root_sets`` maps a label to a complex array of roots, or to a
    pair (array, matplotlib keyword arguments); a label naming a design of
    ``ssclib.style.DESIGN_STYLES`` (``'LQR'``, ``'LQG 5-sensor'``, ``'open loop'`` ...) is
    drawn in that design's colour and marker (``ssclib.style.design_style``), which the
    keyword arguments may override. Roots with a positive imaginary part are drawn.

    Raises
    ------
    TypeError, ValueError
        As :func:`plot_s_plane`; ``linthresh`` not finite and > 0.
    """
    from .style import design_style, figsize

    sets = _root_sets(root_sets)
    linthresh = check_positive(linthresh, "linthresh")
    ax = _axes(ax, figsize(4.8))
    for label, r, kw in sets:
        try:
            style = design_style(label)
        except KeyError:
            style = {"marker": "o"}
        style = {**style, **kw, "linestyle": "none"}
        r = r[r.imag > 0]
        ax.plot(r.real, r.imag, label=label, **style)
    ax.set_xscale("symlog", linthresh=linthresh)
    ax.set_yscale("log")
    lo, hi = ax.get_xlim()
    ax.axvspan(0, max(hi, 1.0), color="tab:red", alpha=0.08, lw=0, label="unstable half plane")
    ax.set_xlim(lo, max(hi, 1.0))
    ax.axvline(0, color="k", lw=0.8)
    ax.set_xlabel(f"real part (1/s), symmetric log scale, linear within \u00b1{linthresh:g}")
    ax.set_ylabel("imaginary part (rad/s)")
    if title:
        ax.set_title(title)
    ax.legend(loc="lower right", fontsize=8)
    return ax


__all__ += ["plot_root_migration", "plot_series_error"]


def plot_root_migration(stages: Mapping[str, ArrayLike], ax: Axes | None = None, linthresh: float = 0.1,
                        title: str | None = None, nyquist: float | None = None,
                        color: str | None = None, marker: str = "o") -> Axes:
    """Roots of the same modes through successive stages (continuous, sampled, delayed, filtered).

    ``stages`` maps a label to a complex array of per-mode roots (1/s), all in the same mode
    order; a grey line joins each mode's roots from stage to stage. All stages are drawn in
    ``color`` and the last one with the filled ``marker`` (the design's colour and marker of
    ``ssclib.style.design_style``; default matplotlib's first colour and a circle); the
    earlier stages have an open circle, a plus, a cross, ... in turn. The real axis is
    symmetric-log (``linthresh`` 1/s) so that the small real parts of the uncontrolled modes and
    the large ones of the controlled modes both show; the imaginary axis (rad/s) is logarithmic.
    ``nyquist`` (rad/s) draws the Nyquist frequency. The right half plane is shaded.

    Raises
    ------
    TypeError
        ``stages`` is not a dict, ``ax`` not an Axes.
    ValueError
        ``stages`` empty, its root arrays not finite or not all of one length; ``linthresh``
        or ``nyquist`` not finite and > 0.
    """
    labels = list(_mapping(stages, "stages"))
    rows = [as_vector(stages[k], f"stages[{k!r}]", complex_ok=True).astype(complex) for k in labels]
    if len({r.size for r in rows}) > 1:
        raise ValueError(f"stages must give the same modes at every stage; got {[r.size for r in rows]} roots.")
    linthresh = check_positive(linthresh, "linthresh")
    if nyquist is not None:
        nyquist = check_positive(nyquist, "nyquist (rad/s)")
    ax = _axes(ax, (7, 5))
    color = "C0" if color is None else color
    R = np.array(rows)
    for j in range(R.shape[1]):
        ax.plot(R[:, j].real, np.abs(R[:, j].imag), color="0.75", lw=0.8, zorder=1)
    markers = "o+x1234"
    last = len(labels) - 1
    for i, lab in enumerate(labels):
        m = marker if i == last else markers[i % len(markers)]
        ax.plot(R[i].real, np.abs(R[i].imag), ls="none", marker=m, ms=5 if i == last else 6,
                color=color, mfc=color if i == last else "none", label=lab, zorder=2 + i)
    ax.axvline(0, color="k", lw=0.8)
    if nyquist is not None:
        ax.axhline(nyquist, color="0.3", ls="--", lw=0.8, label=f"Nyquist {nyquist:.0f} rad/s")
    ax.set_xscale("symlog", linthresh=linthresh)
    ax.set_yscale("log")
    lo, hi = ax.get_xlim()
    lo = min(lo, 1.5 * float(R.real.min()))  # room for the markers at the left edge
    ax.axvspan(0, hi, color="0.5", alpha=0.12, lw=0)
    ax.set_xlim(lo, hi)
    ax.set_xlabel(f"real part (1/s), linear within +-{linthresh:g}, logarithmic beyond")
    ax.set_ylabel("imaginary part (rad/s)")
    if title:
        ax.set_title(title)
    ax.legend(fontsize=8, loc="center left", bbox_to_anchor=(1.01, 0.5), frameon=False)
    return ax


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
    for lab, err in _mapping(errors, "errors").items():
        if not all(hasattr(err, a) for a in ("dt", "plain", "scaled")):
            raise TypeError(f"errors[{lab!r}] must be a SeriesError (dt, plain, scaled), got {type(err).__name__}.")
    if marks is not None and not isinstance(marks, Mapping):
        raise TypeError(f"marks must be a dict of label -> step (s) or None, got {type(marks).__name__}.")
    marks = {lab: check_positive(dt, f"marks[{lab!r}] (s)") for lab, dt in (marks or {}).items()}
    floor = check_positive(floor, "floor")
    ax = _axes(ax, (7, 4.5))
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


__all__ += ["plot_dfrf_pairs"]


def plot_dfrf_pairs(rows: Mapping[str, Any], probe_index: int = 1, axes: np.ndarray | None = None,
                    fmax: float = 30.0, paper_marks: Mapping[str, Any] | None = None) -> np.ndarray:
    """Fig. 5 layout: one row per law, simulated measurement (left) beside theory (right).

    ``rows`` maps a law's label to an object with ``f`` (Hz), ``H`` (measured, ``(n_freq,
    n_probes)``) and ``theory`` (same shape), e.g. :class:`ssclib.study.VlabMeasurement`.
    Magnitudes in in./lb on a logarithmic axis, each law in its colour and line style
    (``ssclib.style.design_style``); ``probe_index`` selects the probe (1: grid point 6).
    ``paper_marks`` maps a law's label to a table indexed by feature with columns
    ``frequency`` (Hz), ``experiment magnitude`` and ``theory magnitude`` (in./lb), the values
    the paper quotes (the pivot of :func:`ssclib.model.paper.fig5`): drawn in the paper's style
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
    from .style import design_style, figsize

    rows = _mapping(rows, "rows")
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


__all__ += ["plot_stability_margins", "plot_barrier_path"]


def plot_stability_margins(margins: Mapping[str, ArrayLike], ax: Axes | None = None,
                           linthresh: float = 1e-3, title: str | None = None,
                           styles: Mapping[str, Mapping[str, Any]] | None = None) -> Axes:
    """Stability margin ``-Re(lambda)`` (1/s) of every structural mode, one marker per design.

    ``margins`` maps a label to the per-mode real parts (1/s, mode 1 first). Each label is drawn
    in the style of its design (``ssclib.style.design_style``), updated by ``styles[label]``
    if given (e.g. an open marker for a variant). The vertical axis is symmetric-log
    (``linthresh`` 1/s): a negative margin (an unstable mode) is drawn below zero, in the shaded
    band. The legend goes below the axes.

    Raises
    ------
    TypeError
        ``margins`` is not a dict, ``ax`` not an Axes.
    ValueError
        ``margins`` empty, its arrays not finite real vectors of one length; ``linthresh`` not
        finite and > 0.
    KeyError
        A label that names no design of ``ssclib.style.DESIGN_STYLES``.
    """
    from .style import design_style

    labels = list(_mapping(margins, "margins"))
    values = {lab: as_vector(margins[lab], f"margins[{lab!r}]") for lab in labels}
    if len({v.size for v in values.values()}) > 1:
        raise ValueError("margins must give one value per mode for every design; got "
                         f"{[v.size for v in values.values()]}.")
    linthresh = check_positive(linthresh, "linthresh")
    ax = _axes(ax, (6.8, 4.0))
    n = values[labels[0]].size
    modes = np.arange(1, n + 1)
    w = 0.6 / max(len(labels), 1)
    for i, lab in enumerate(labels):
        st = {**design_style(lab), **((styles or {}).get(lab, {}))}
        st["linestyle"] = "none"
        m = -values[lab]
        ax.plot(modes + (i - (len(labels) - 1) / 2) * w, m, label=lab, **st)
    ax.set_yscale("symlog", linthresh=linthresh)
    lo = ax.get_ylim()[0]
    ax.axhspan(min(lo, -linthresh), 0, color="tab:red", alpha=0.08, lw=0, label="unstable (margin below 0)")
    ax.axhline(0, color="k", lw=0.8)
    ax.axvline(6.5, color="0.6", ls=":", lw=1)
    ax.set_xticks(modes)
    ax.set_xlabel("mode (modelled 1-6 | unmodelled 7-19)")
    ax.set_ylabel("margin -Re(λ) (1/s, symlog)")
    if title:
        ax.set_title(title)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=2, frameon=False)
    return ax


def plot_barrier_path(r: ArrayLike, gains: ArrayLike, reference: ArrayLike | None = None,
                      exact: ArrayLike | None = None, closest: float | None = None,
                      axes: Any = None, entry_labels: Iterable[str] | None = None,
                      design: str = "LQDRF") -> np.ndarray:
    """Interior-penalty path: each gain entry ``d_ij`` (lb-s/in.) against the multiplier ``r``.

    One panel per entry (``axes``: a flat sequence of as many axes as ``gains`` has columns).
    ``gains`` has one row per ``r`` (decreasing) and one column per free entry; the path is
    drawn in the style of ``design`` (``ssclib.style.design_style``); ``reference`` (the
    published gains, one per entry) as a dashed black line in the colour of the paper's values
    (``design_style('paper')``); ``exact`` (the exact optimum's entries) as a dotted line in
    the design's colour; ``closest`` (an ``r``) as a grey vertical line. ``r`` decreases to the
    right (log scale). Returns the axes; the legend is the caller's (the handles carry labels).

    Raises
    ------
    ValueError
        ``r`` not positive and finite; ``gains`` not one row per ``r``; ``reference``,
        ``exact`` or ``entry_labels`` not one per gain entry; fewer ``axes`` than entries.
    KeyError
        ``design`` names no design of ``ssclib.style.DESIGN_STYLES``.
    """
    from matplotlib import ticker as mpl_ticker

    from .style import design_style

    r = as_vector(r, "penalty multipliers r", allow_empty=False)
    if np.any(r <= 0):
        raise ValueError("penalty multipliers r must be > 0 (they are drawn on a log axis).")
    G = check_finite(gains, "gains")
    if G.ndim != 2 or G.shape[0] != r.size:
        raise ValueError(f"gains must have one row per r ({r.size}) and one column per entry, "
                         f"got shape {G.shape}.")
    if reference is not None:
        reference = as_vector(reference, "reference", G.shape[1])
    if exact is not None:
        exact = as_vector(exact, "exact (the optimum's entries)", G.shape[1])
    labels = list(entry_labels) if entry_labels else [f"d{k}" for k in range(G.shape[1])]
    if len(labels) != G.shape[1]:
        raise ValueError(f"entry_labels must name the {G.shape[1]} gain entries, got {len(labels)}.")
    if axes is None:
        axes = plt.subplots(1, G.shape[1], figsize=(6.8, 2.4))[1]
    axes = np.atleast_1d(axes).ravel()
    if len(axes) < G.shape[1]:
        raise ValueError(f"plot_barrier_path needs {G.shape[1]} axes (one per gain entry), got {len(axes)}.")
    st = design_style(design)
    paper_color = design_style("paper")["color"]
    for k, ax in enumerate(axes[: G.shape[1]]):
        ax.plot(r, G[:, k], color=st["color"], marker=st["marker"], ms=3, lw=1.2, label=f"{design} path")
        if reference is not None:
            ax.axhline(reference[k], color=paper_color, ls="--", lw=1.0, label="Table 1 (paper)")
        if exact is not None:
            ax.axhline(exact[k], color=st["color"], ls=":", lw=1.2, label="exact optimum")
        if closest is not None:
            ax.axvline(closest, color="0.5", ls=":", lw=0.9, label="closest to Table 1")
        ax.set_xscale("log")
        ax.set_xlim(r.max() * 1.5, r.min() / 1.5)
        ax.set_title(labels[k])
        ax.xaxis.set_major_locator(mpl_ticker.LogLocator(numticks=4))
    return axes


# -- chapter 3 (direct rate feedback)
__all__ += ["plot_path_objective", "plot_drf_gains"]


def plot_path_objective(paths: Mapping[str, tuple[ArrayLike, ArrayLike]], optimum: float,
                        ax: Axes | None = None, closest: float | None = None,
                        design: str = "LQDRF") -> Axes:
    """How far the interior-penalty paths are from the optimum: ``100 (beta / beta* - 1)`` (%)
    against the multiplier ``r``, both on log scales, ``r`` decreasing to the right.

    ``paths`` maps a label to ``(r, beta)`` arrays (e.g. the log barrier and the extended
    penalty); ``optimum`` is ``beta*`` of the exact optimum. The first path is drawn in the
    style of ``design`` (``ssclib.style.design_style``), the others in its colour with
    dashed lines and open markers of other shapes. ``closest`` (an ``r``) is drawn as a grey
    vertical line. On these axes a path that approaches as ``r`` has slope 1, one that
    approaches as ``sqrt(r)`` slope 1/2.
    """
    from .style import design_style

    ax = _axes(ax, (6.8, 3.4))
    st = design_style(design)
    markers = [st["marker"], "s", "^", "v"]
    for i, (lab, (r, beta)) in enumerate(paths.items()):
        excess = 100.0 * (np.asarray(beta, float) / float(optimum) - 1.0)
        kw = {"color": st["color"], "marker": markers[i % len(markers)], "ms": 4,
              "linestyle": st["linestyle"] if i == 0 else "--", "mfc": None if i == 0 else "none"}
        ax.plot(np.asarray(r, float), excess, label=lab, **kw)
    if closest is not None:
        ax.axvline(closest, color="0.5", ls=":", lw=0.9, label="closest to Table 1 (log barrier)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.invert_xaxis()
    ax.set_xlabel("penalty multiplier r (fraction of the start objective)")
    ax.set_ylabel("β above the exact optimum (%)")
    ax.legend(loc="lower left", frameon=False)
    return ax


def plot_drf_gains(panels: Mapping[str, Mapping[str, ArrayLike]], entry_labels: Sequence[str],
                   axes: Any = None, styles: Mapping[str, Mapping[str, Any]] | None = None
                   ) -> np.ndarray:
    """The entries of direct rate feedback gains side by side (Table 1), one panel per design.

    ``panels`` maps a panel title to ``{label: entries}`` (the free entries of a gain in
    lb-s/in., in the order of ``entry_labels``). A label is drawn as markers in the style of its
    design (``ssclib.style.design_style``; ``'paper'`` for the published values), updated by
    ``styles[label]`` if given; the labels of a panel are offset side by side, and the second
    label of a design gets open markers unless ``styles`` says otherwise. Each panel's legend
    goes below it. Returns the axes.
    """
    from .style import design_style

    if axes is None:
        _, axes = plt.subplots(1, len(panels), figsize=(6.8, 3.6), sharey=True)
    axes = np.atleast_1d(axes)
    x = np.arange(len(entry_labels))
    for ax, (title, sets) in zip(axes, panels.items()):
        w = 0.5 / max(len(sets), 1)
        seen = set()
        for i, (lab, vals) in enumerate(sets.items()):
            base = "paper" if lab == "paper" else next(k for k in ("MFDRF", "LQDRF") if lab.startswith(k))
            kw = {**design_style(lab), "linestyle": "none", "ms": 6}
            if base in seen:
                kw["mfc"] = "none"
            seen.add(base)
            kw.update((styles or {}).get(lab, {}))
            ax.plot(x + (i - (len(sets) - 1) / 2) * w, np.asarray(vals, float), label=lab, **kw)
        ax.axhline(0, color="k", lw=0.6)
        ax.set_xticks(x)
        ax.set_xticklabels(entry_labels)
        ax.set_title(title)
        ax.set_xlabel("gain entry")
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.2), frameon=False)
    axes[0].set_ylabel("gain (lb-s/in.)")
    return axes


# -- chapter 2 (LQG control and spillover)

__all__ += ["plot_filter_real_parts", "plot_damping_sweep"]


def plot_filter_real_parts(model, published, alpha, ax=None):
    """Real parts of the full-order Kalman filter's roots per mode (Table 4's filter column).

    ``model`` and ``published`` are the real parts (1/s) of modes 1, 2, ... of the model's filter
    (drawn in the style of ``'LQG full'``) and of the paper's (``'paper'`` style); ``alpha`` is
    the alpha shift (1/s), drawn as the bound ``-alpha`` that every filter pole lies left of and
    as ``-2 alpha``, near which a filter with little process noise puts them.
    """
    from .style import design_style, figsize

    ax = _axes(ax, figsize(3.2))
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


def plot_damping_sweep(sweep, thresholds=None, paper_damping=None, ax=None):
    """Largest real part of reduced LQG loops against the damping ratio of modes 7-19.

    ``sweep`` is :meth:`ssclib.study.lq.LQDesigns.higher_mode_damping_sweep` (columns
    ``damping``, ``design``, ``largest RP (1/s)``); each design in its style of
    ``ssclib.style.design_style``. ``thresholds`` maps a design to its smallest stabilizing
    damping (marked on the zero line); ``paper_damping`` (the paper's 0.001) is drawn as a
    vertical line. The unstable region (real part >= 0) is shaded.
    """
    from .style import design_style, figsize

    ax = _axes(ax, figsize(3.4))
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


# -- chapter 5 (the virtual laboratory): stability against the damping of modes 7-19
__all__ += ["plot_stability_sweep"]


def plot_stability_sweep(sweep, thresholds=None, marks=None, axes=None, ylim=(-6.0, 4.0), linthresh=1e-3):
    """Largest real part of each loop against the damping ratio of modes 7-19.

    Two panels: the continuous loops (left) and the virtual lab's sampled loops (right), each
    design in its colour and line style (``ssclib.style.design_style``); LQDRF is drawn as
    a wide pale line under MFDRF, so that the two stay visible where they coincide.

    Parameters
    ----------
    sweep : pandas.DataFrame
        Long table of :meth:`ssclib.study.vlab.VirtualLabStudy.stability_sweep` (columns
        ``higher_modes``, ``design``, ``loop``, ``max real`` in 1/s).
    thresholds : pandas.DataFrame, optional
        :meth:`ssclib.study.vlab.VirtualLabStudy.stability_thresholds` (columns ``design``,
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

    from .style import design_style, figsize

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


# -- chapter 4: the digital implementation

__all__ += ["plot_series_terms", "plot_decay_panels", "plot_damping_needed"]


def plot_series_terms(term_norms, n_terms, ax=None):
    """1-norms of the terms ``(A dt)^k / k!`` of the exponential series against ``k``.

    ``term_norms`` maps a label (a step, say) to the norms of terms ``0, 1, ...``; ``n_terms``
    (the paper's 15) marks the last term the truncated series keeps with a dotted line. Lines
    are shades of viridis, dark to light in the order of ``term_norms``.
    """
    ax = _axes(ax, (7, 4.5))
    shades = plt.cm.viridis(np.linspace(0.15, 0.8, max(len(term_norms), 1)))
    for i, (lab, norms) in enumerate(term_norms.items()):
        norms = np.asarray(norms, float)
        ax.semilogy(np.arange(norms.size), norms, "o-", ms=3, color=shades[i], label=lab)
    ax.axvline(n_terms - 1, color="k", ls=":", lw=0.8, label=f"last of the {n_terms} terms kept")
    ax.set_xlabel("term k")
    ax.set_ylabel("1-norm of (A dt)^k / k!")
    ax.legend(fontsize=8)
    return ax


def plot_decay_panels(decay, key, axes, chosen=None, chosen_label=None, xlabel=None, log_x=True, ticks=None):
    """Decay rate of each controlled mode against a setting, one panel per mode, one line per design.

    ``decay`` is a long table with columns ``key`` (the setting: a filter corner in Hz, a
    sampling rate), ``design``, ``mode`` and ``percent`` (decay rate as a share of the
    continuous loop's, :meth:`ssclib.study.digital.DigitalDesigns.sensor_filter_decay`). Each
    design has its colour, marker and line style (``ssclib.style.design_style``); the
    continuous design (100 %) and the stability limit (0 %) are drawn as horizontal lines and a
    ``chosen`` value of the setting as a vertical dotted line. ``axes`` holds one axes per mode;
    ``ticks`` are the setting's values to label (default all of them). Returns the legend handles
    and labels (for one legend of the figure).
    """
    from .style import design_style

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


def plot_damping_needed(need, ax=None, chosen=None, chosen_label=None, reference=None, reference_label=None,
                        xlabel=None, ylabel="damping ratio of the higher modes"):
    """The damping ratio modes 7-19 need for a stable loop against a setting, one line per design.

    ``need`` is a table indexed by the setting with one column per design (as
    :meth:`ssclib.study.digital.DigitalDesigns.stabilizing_damping_vs_sensor_filter` returns);
    each design in its ``ssclib.style.design_style``. ``reference`` (a damping ratio, e.g.
    the paper's low estimate 0.001) is a horizontal dashed line, ``chosen`` a vertical dotted one.
    """
    from .style import design_style

    ax = _axes(ax, (7, 3.5))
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
