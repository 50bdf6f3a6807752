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


def plot_root_migration(stages, ax=None, linthresh=0.1, title=None, nyquist=None):
    """Roots of the same modes through successive stages (continuous, sampled, delayed, filtered).

    ``stages`` maps a label to a complex array of per-mode roots (1/s), all in the same mode
    order; a grey line joins each mode's roots from stage to stage, each stage gets its marker.
    The real axis is symmetric-log (``linthresh`` 1/s) so that the small real parts of the
    uncontrolled modes and the large ones of the controlled modes both show; the imaginary axis
    (rad/s) is logarithmic. ``nyquist`` (rad/s) draws the Nyquist frequency.
    """
    ax = _axes(ax, (7, 5))
    labels = list(stages)
    R = np.array([np.asarray(stages[k], dtype=complex) for k in labels])
    for j in range(R.shape[1]):
        ax.plot(R[:, j].real, np.abs(R[:, j].imag), color="0.75", lw=0.8, zorder=1)
    markers = "osD^vP*X"
    for i, lab in enumerate(labels):
        ax.plot(R[i].real, np.abs(R[i].imag), ls="none", marker=markers[i % len(markers)], ms=5,
                label=lab, zorder=2 + i, mfc="none" if i == 0 else None)
    ax.axvline(0, color="k", lw=0.8)
    if nyquist is not None:
        ax.axhline(nyquist, color="tab:red", ls="--", lw=0.8, label=f"Nyquist {nyquist:.0f} rad/s")
    ax.set_xscale("symlog", linthresh=linthresh)
    ax.set_yscale("log")
    ax.set_xlabel("real part (1/s, symmetric log scale)")
    ax.set_ylabel("imaginary part (rad/s)")
    if title:
        ax.set_title(title)
    ax.legend(fontsize=7, loc="lower right")
    return ax


def plot_series_error(errors, ax=None, marks=None, floor=1e-17):
    """Relative error of the truncated series for ``e^{A dt}`` against the step.

    ``errors`` maps a label to a :class:`ssclib.digital.SeriesError`; the plain series is drawn
    solid, the scaled one dashed. ``marks`` maps a label to a step (s) drawn as a vertical line
    (for example the paper's 0.001 s). Errors below ``floor`` (exact agreement) are drawn at it.
    """
    ax = _axes(ax, (7, 4.5))
    for i, (lab, err) in enumerate(errors.items()):
        color = f"C{i}"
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
    ax.legend(fontsize=7, loc="upper left")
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


def plot_stability_margins(margins, ax=None, linthresh=1e-3, title=None, styles=None):
    """Stability margin ``-Re(lambda)`` (1/s) of every structural mode, one marker per design.

    ``margins`` maps a label to the per-mode real parts (1/s, mode 1 first). Each label is drawn
    in the style of its design (``ssclib.style.design_style``), updated by ``styles[label]``
    if given (e.g. an open marker for a variant). The vertical axis is symmetric-log
    (``linthresh`` 1/s): a negative margin (an unstable mode) is drawn below zero, in the shaded
    band. The legend goes below the axes.
    """
    from .style import design_style

    ax = _axes(ax, (6.8, 4.0))
    labels = list(margins)
    n = len(np.asarray(margins[labels[0]]))
    modes = np.arange(1, n + 1)
    w = 0.6 / max(len(labels), 1)
    for i, lab in enumerate(labels):
        st = {**design_style(lab), **((styles or {}).get(lab, {}))}
        st["linestyle"] = "none"
        m = -np.asarray(margins[lab], dtype=float)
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


def plot_barrier_path(r, gains, reference=None, exact=None, closest=None, axes=None, entry_labels=None,
                      design="LQDRF"):
    """Interior-penalty path: each gain entry ``d_ij`` (lb-s/in.) against the multiplier ``r``.

    One panel per entry (``axes``: a flat sequence of as many axes as ``gains`` has columns).
    ``gains`` has one row per ``r`` (decreasing) and one column per free entry; the path is
    drawn in the style of ``design`` (``ssclib.style.design_style``); ``reference`` (the
    published gains, one per entry) as a dashed black line in the colour of the paper's values
    (``design_style('paper')``); ``exact`` (the exact optimum's entries) as a dotted line in
    the design's colour; ``closest`` (an ``r``) as a grey vertical line. ``r`` decreases to the
    right (log scale). Returns the axes; the legend is the caller's (the handles carry labels).
    """
    from matplotlib import ticker as mpl_ticker

    from .style import design_style

    r = np.asarray(r, float)
    G = np.asarray(gains, float)
    labels = entry_labels or [f"d{k}" for k in range(G.shape[1])]
    axes = np.atleast_1d(axes if axes is not None else plt.subplots(1, G.shape[1], figsize=(6.8, 2.4))[1]).ravel()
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


def plot_path_objective(paths, optimum, ax=None, closest=None, design="LQDRF"):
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


def plot_drf_gains(panels, entry_labels, axes=None, styles=None):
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
