"""Figures the chapters share: the schematic of the structure, mode shapes, s-plane roots.

Each function draws on a matplotlib ``Axes`` it is given (or a new one) and returns the axes;
none sets a backend or calls ``show``.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

__all__ = ["draw_lab_schematic", "plot_mode_shapes", "plot_s_plane", "plot_s_plane_spillover"]


def _axes(ax, figsize):
    if ax is None:
        _, ax = plt.subplots(figsize=figsize)
    return ax


def draw_lab_schematic(params, ax=None, pairs=None, extra_sensors=None):
    """Side view of the laboratory structure (the paper's Figs. 1-2, redrawn).

    The beam hangs vertically with grid point 1 at the top; the cables run to the supports above
    and below; the crosspiece (seen end-on in the paper's out-of-plane motion, drawn here as a
    horizontal bar) is clamped at ``params.crosspiece_position``; colocated sensor/actuator
    pairs (default :data:`ssclib.lab.PAIRS`) and the extra sensors of the five-sensor LQG
    (default :data:`ssclib.lab.EXTRA_SENSORS`) are marked. Lengths come from
    :data:`ssclib.lab.GEOMETRY` (beam length, element count, crosspiece length).
    """
    from .model.lab import EXTRA_SENSORS, GEOMETRY, PAIRS

    pairs = PAIRS if pairs is None else tuple(pairs)
    extra_sensors = EXTRA_SENSORS if extra_sensors is None else tuple(extra_sensors)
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

    def grid_points(labels):
        return [int(lab[1:]) for lab in labels]

    for g in grid_points(pairs):
        ax.plot(2.5, y(spacing * (g - 1)), ">", color="tab:blue", ms=9)
    ax.plot([], [], ">", color="tab:blue", ms=9,
            label="sensor/actuator pairs " + ", ".join(map(str, grid_points(pairs))))
    for g in grid_points(extra_sensors):
        ax.plot(2.5, y(spacing * (g - 1)), "^", color="tab:green", ms=7)
    if len(extra_sensors):
        ax.plot([], [], "^", color="tab:green", ms=7,
                label="extra LQG sensors " + ", ".join(map(str, grid_points(extra_sensors))))
    ax.set_xlim(-half - 4, half + 4)
    ax.set_xlabel("in.")
    ax.set_ylabel("height relative to grid point 1 (in.)")
    ax.set_aspect("equal")
    ax.legend(loc="center left", bbox_to_anchor=(1.02, 0.5), fontsize=8, frameon=False)
    ax.set_title("Laboratory structure (side view, reconstructed proportions)")
    return ax


def plot_mode_shapes(structure, n_modes=6, axes=None, omega_paper=None):
    """Translations of the first ``n_modes`` mass-normalized modes along the beam (Fig. 2).

    Each mode is scaled to a maximum translation of 1; the crosspiece DOF is drawn as a marker
    at its clamp height, offset to the right.
    """
    from .model.lab import GEOMETRY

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


def plot_s_plane(root_sets, ax=None, xlim=None, ylabel="imaginary part (rad/s)"):
    """Scatter of closed-loop roots in the upper half s plane (1/s), one marker set per design.

    ``root_sets`` maps a label to a complex array (or a (array, style dict) pair).
    """
    ax = _axes(ax, (7, 5))
    for label, value in root_sets.items():
        roots, style = value if isinstance(value, tuple) else (value, {})
        r = np.asarray(roots)
        r = r[r.imag >= 0]
        ax.plot(r.real, r.imag, ls="none", label=label, **({"marker": "o"} | style))
    ax.axvline(0, color="k", lw=0.8)
    ax.set_xlabel("real part (1/s)")
    ax.set_ylabel(ylabel)
    if xlim is not None:
        ax.set_xlim(*xlim)
    ax.legend()
    return ax


def plot_s_plane_spillover(root_sets, ax=None, linthresh=0.01, title=None):
    """Closed-loop roots on a symmetric-log real axis and a log imaginary axis (1/s, rad/s).

    Spillover moves the roots of unmodelled modes to within a few thousandths of 1/s of the
    imaginary axis, or just across it: a linear real axis spanning the regulator's -14 1/s hides
    them. The real axis is linear within ``+-linthresh`` and logarithmic outside; the right half
    plane (unstable) is shaded. ``root_sets`` is as for :func:`plot_s_plane`.
    """
    ax = _axes(ax, (8, 5.5))
    for label, value in root_sets.items():
        roots, style = value if isinstance(value, tuple) else (value, {})
        r = np.asarray(roots)
        r = r[r.imag > 0]
        ax.plot(r.real, r.imag, ls="none", label=label, **({"marker": "o"} | style))
    ax.set_xscale("symlog", linthresh=linthresh)
    ax.set_yscale("log")
    lo, hi = ax.get_xlim()
    ax.axvspan(0, max(hi, 1.0), color="tab:red", alpha=0.08, lw=0)
    ax.set_xlim(lo, max(hi, 1.0))
    ax.axvline(0, color="k", lw=0.8)
    ax.set_xlabel(f"real part (1/s), symmetric log scale, linear within +-{linthresh:g}")
    ax.set_ylabel("imaginary part (rad/s)")
    if title:
        ax.set_title(title)
    ax.legend(loc="lower right", fontsize=8)
    return ax


__all__ += ["plot_root_migration", "plot_series_error"]


def plot_root_migration(stages, ax=None, linthresh=0.1, title=None, nyquist=None, color=None, marker="o"):
    """Roots of the same modes through successive stages (continuous, sampled, delayed, filtered).

    ``stages`` maps a label to a complex array of per-mode roots (1/s), all in the same mode
    order; a grey line joins each mode's roots from stage to stage. All stages are drawn in
    ``color`` and the last one with the filled ``marker`` (the design's colour and marker of
    ``ssclib.style.design_style``; default matplotlib's first colour and a circle); the
    earlier stages have an open circle, a plus, a cross, ... in turn. The real axis is
    symmetric-log (``linthresh`` 1/s) so that the small real parts of the uncontrolled modes and
    the large ones of the controlled modes both show; the imaginary axis (rad/s) is logarithmic.
    ``nyquist`` (rad/s) draws the Nyquist frequency. The right half plane is shaded.
    """
    ax = _axes(ax, (7, 5))
    color = "C0" if color is None else color
    labels = list(stages)
    R = np.array([np.asarray(stages[k], dtype=complex) for k in labels])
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


def plot_series_error(errors, ax=None, marks=None, floor=1e-17, legend=True):
    """Relative error of the truncated series for ``e^{A dt}`` against the step.

    ``errors`` maps a label to a :class:`ssclib.digital.SeriesError`; the plain series is drawn
    solid, the scaled one dashed, one colour per matrix (brown, cyan, ...: none of the designs'
    colours). ``marks`` maps a label to a step (s)
    drawn as a vertical dotted line (for example the paper's 0.001 s). Errors below ``floor``
    (exact agreement) are drawn at it. ``legend=False`` leaves the legend to the caller (for
    one legend of a figure: ``ax.get_legend_handles_labels()``).
    """
    ax = _axes(ax, (7, 4.5))
    colors = ("tab:brown", "tab:cyan", "tab:olive", "tab:pink")  # no design's colour: these are matrices
    for i, (lab, err) in enumerate(errors.items()):
        color = colors[i % len(colors)]
        ax.loglog(err.dt, np.clip(err.plain, floor, None), "-", color=color, label=f"{lab}: plain series")
        ax.loglog(err.dt, np.clip(err.scaled, floor, None), "--", color=color,
                  label=f"{lab}: scaling and squaring")
    for lab, dt in (marks or {}).items():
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


def plot_dfrf_pairs(rows, probe_index=1, axes=None, fmax=30.0):
    """Fig. 5 layout: one row per law, simulated measurement (left) beside theory (right).

    ``rows`` maps a law's label to an object with ``f`` (Hz), ``H`` (measured, ``(n_freq,
    n_probes)``) and ``theory`` (same shape), e.g. :class:`ssclib.study.VlabMeasurement`.
    Magnitudes in in./lb on a logarithmic axis; ``probe_index`` selects the probe (1: grid
    point 6). Returns the axes array.
    """
    n = len(rows)
    if axes is None:
        _, axes = plt.subplots(n, 2, figsize=(10, 2.3 * n), sharex=True, sharey=True, squeeze=False)
    letters = "abcdefghijklmnop"
    for i, (label, m) in enumerate(rows.items()):
        for j, (H, kind) in enumerate(((m.H, "simulated measurement"), (m.theory, "theory"))):
            ax = axes[i, j]
            ax.semilogy(m.f, np.abs(H[:, probe_index]), lw=0.9, color="tab:blue" if j == 0 else "k")
            ax.set_title(f"{letters[2 * i + j]}) {label}: {kind}", fontsize=9)
            ax.set_xlim(0, fmax)
            ax.grid(True, which="both", lw=0.3)
            if j == 0:
                ax.set_ylabel("|DFRF| (in./lb)")
    for ax in axes[-1]:
        ax.set_xlabel("frequency (Hz)")
    return axes


__all__ += ["plot_stability_margins", "plot_barrier_path"]


def plot_stability_margins(margins, ax=None, linthresh=1e-3, title=None):
    """Stability margin ``-Re(lambda)`` (1/s) of every structural mode, one marker per design.

    ``margins`` maps a label to the per-mode real parts (1/s, mode 1 first). The vertical axis
    is symmetric-log (``linthresh`` 1/s): a negative margin (an unstable mode) is drawn below
    zero, in the shaded band.
    """
    ax = _axes(ax, (8, 4.5))
    markers = "osD^v"
    labels = list(margins)
    n = len(np.asarray(margins[labels[0]]))
    modes = np.arange(1, n + 1)
    w = 0.6 / max(len(labels), 1)
    for i, lab in enumerate(labels):
        m = -np.asarray(margins[lab], dtype=float)
        ax.plot(modes + (i - (len(labels) - 1) / 2) * w, m, ls="none", marker=markers[i % len(markers)],
                ms=5, label=lab)
    ax.set_yscale("symlog", linthresh=linthresh)
    lo = ax.get_ylim()[0]
    ax.axhspan(min(lo, -linthresh), 0, color="tab:red", alpha=0.08, lw=0)
    ax.axhline(0, color="k", lw=0.8)
    ax.axvline(6.5, color="0.6", ls=":", lw=1)
    ax.set_xticks(modes)
    ax.set_xlabel("mode (modelled 1-6 | unmodelled 7-19)")
    ax.set_ylabel("stability margin -Re(lambda) (1/s, symlog)")
    if title:
        ax.set_title(title)
    ax.legend(fontsize=8)
    return ax


def plot_barrier_path(r, gains, beta, reference=None, exact=None, axes=None, entry_labels=None):
    """Interior-penalty path: gains ``d_ij`` and objective ``beta`` against the multiplier ``r``.

    ``gains`` has one row per ``r`` and one column per free gain entry (lb-s/in.); ``reference``
    (e.g. the published gains) and ``exact`` (the exact optimum) are drawn as dashed and dotted
    lines in each entry's colour; ``beta`` (index, design time unit) goes on the second axes
    with ``exact`` optimum's value if given as ``(gains, beta)``.
    """
    if axes is None:
        _, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    ax, bx = axes
    r = np.asarray(r, float)
    G = np.asarray(gains, float)
    labels = entry_labels or [f"d{k}" for k in range(G.shape[1])]
    for k in range(G.shape[1]):
        (ln,) = ax.plot(r, G[:, k], marker=".", label=labels[k])
        if reference is not None:
            ax.axhline(reference[k], color=ln.get_color(), ls="--", lw=0.9)
        if exact is not None:
            ax.axhline(exact[0][k], color=ln.get_color(), ls=":", lw=0.9)
    ax.set_xscale("log")
    ax.invert_xaxis()
    ax.set_xlabel("penalty multiplier r (fraction of the start objective)")
    ax.set_ylabel("gain (lb-s/in)")
    ax.set_title("gains along the path" + (" (dashed: Table 1" if reference is not None else "")
                 + ("; dotted: exact optimum" if exact is not None else "")
                 + (")" if reference is not None or exact is not None else ""))
    ax.legend(fontsize=7, ncol=2)
    bx.plot(r, beta, marker=".", color="k", label="beta on the path")
    if exact is not None:
        bx.axhline(exact[1], color="tab:green", ls=":", label="exact optimum")
    bx.set_xscale("log")
    bx.invert_xaxis()
    bx.set_xlabel("penalty multiplier r (fraction of the start objective)")
    bx.set_ylabel("beta = max J_i (index, cs)")
    bx.set_title("objective along the path")
    bx.legend(fontsize=8)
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
