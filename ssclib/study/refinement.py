"""Chapter 6 (a): the lab beam of Sec. III refined from its eight 10-in. elements to hundreds.

The scenario's ``beam_elements_per_bay`` refines the beam with the grid points, lumped masses,
crosspiece and cables unchanged; on each refined model the controllers are designed as in
chapters 2-3, the reduced LQG (Eqs. 20-24) and MFDRF (Eqs. 27-28), and scanned over the lowest
modes by the modal path (:mod:`ssclib.laws.modal`, :mod:`ssclib.laws.spillover`). Re-exported
by :mod:`ssclib.study.large`.

Units: inches, pounds, seconds; frequencies in Hz, roots in 1/s; the designs in cs.
"""

from __future__ import annotations

import time
from collections.abc import Sequence

import numpy as np
import pandas as pd

from ..laws.drf import mfdrf
from ..laws.drfdesign import DRFOptions
from ..laws.modal import ModalPlant, modal_plant
from ..laws.spillover import spillover_scan
from ..core._checks import check_bool, check_count
from ..core.statespace import TIME_UNIT_CS
from ..model.lab import PAIRS, lab_damping_ratios
from ..optim.multistart import OptimizationError
from . import digital, drf, lab, lq
from .scenario import Scenario

__all__ = ["refined_scenario", "lab_modal_plant", "refinement"]


def _check_scenario(scenario: Scenario) -> Scenario:
    if not isinstance(scenario, Scenario):
        raise TypeError(f"scenario must be an ssclib.study.Scenario, got {type(scenario).__name__}.")
    return scenario


def refined_scenario(scenario: Scenario, n_sub: int) -> Scenario:
    """``scenario`` with the lab beam refined into ``n_sub`` elements per 10-in. bay.

    The controller's settings are held at the book's: the alpha shift of the Kalman filters is
    the one the paper's rule gives on the 19-DOF model (:func:`ssclib.study.lq.kalman_alpha`),
    so that only the structure changes with ``n_sub``.

    Raises
    ------
    TypeError, ValueError
        ``scenario`` is not a Scenario; ``n_sub`` is not an integer >= 1.
    """
    scenario = _check_scenario(scenario)
    n_sub = check_count(n_sub, "n_sub", 1)
    return scenario.replace(beam_elements_per_bay=n_sub, kalman_alpha=lq.kalman_alpha(scenario))


def lab_modal_plant(scenario: Scenario, k: int | None = None, higher_modes: float = 0.0) -> ModalPlant:
    """The modal plant (cs units) of the lowest ``k`` modes of the scenario's lab structure, with
    the static residual of the rest when ``k`` is below the number of DOF; pairs at grid points
    5, 7, 9; modal damping of :func:`ssclib.model.lab.lab_damping_ratios` (``higher_modes``
    beyond mode 6)."""
    m = lab.models(_check_scenario(scenario), higher_modes)
    n = m.structure.n
    k = n if k is None else min(check_count(k, "k", 1), n)
    zeta = lab_damping_ratios(higher_modes, n)[:k]
    return modal_plant(m.structure, m.modes.lowest(k), PAIRS, PAIRS, zeta, residual=k < n,
                       time_unit=TIME_UNIT_CS)


def refinement(scenario: Scenario, n_subs: Sequence[int] = (1, 2, 4, 8, 16, 32), n_scan: int = 200,
               k_design: int = 24, progress: bool = False) -> pd.DataFrame:
    """The lab beam refined: frequencies, the reduced LQG's spillover and the MFDRF optimum.

    For each ``n_sub`` the reduced model (Eqs. 6-8), its LQG controller (chapter 2: ``Q = I``,
    ``R = 0.22 I``, the alpha shift held at the book's) and the MFDRF design (Eqs. 27-28: modes
    1-6 at least ``zeta_l``) are made on the refined model, and both are scanned on its lowest
    ``n_scan`` modes (all of them when fewer) by :func:`ssclib.laws.spillover.spillover_scan`,
    with no damping beyond mode 6 (the paper's model).

    Parameters
    ----------
    scenario : Scenario
    n_subs : sequence of int
        Beam elements per 10-in. bay (1: the paper's eight elements).
    n_scan : int
        Modes scanned.
    k_design : int
        Modes (plus the static residual) of the MFDRF design model.

    The first model's MFDRF design has the scenario's ``mfdrf_starts``; each refined model
    starts from the optimum of the one before (a continuation in ``n_sub``: the refined models
    differ little, and a fresh multistart can end in another of the close local optima), and
    falls back to the full multistart when that start fails (``MFDRF start`` says which).
    progress : bool
        Print one line per model as it is done.

    Returns
    -------
    pandas.DataFrame
        One row per ``n_sub``: ``n_sub``, ``elements``, ``dof``, ``f1``-``f6`` (Hz), ``modes
        scanned``, ``LQG unstable`` (count), ``LQG unstable modes`` (tuple), ``LQG max real part``
        (1/s), ``LQG least zeta`` (the most negative closed-loop damping ratio: to first order the
        inherent damping the unstable modes would need), ``MFDRF gamma`` (lb), ``MFDRF D``
        (3 x 3, lb-s/in.), ``MFDRF start``, ``MFDRF unstable`` (count), ``seconds``.
    """
    scenario = _check_scenario(scenario)
    if isinstance(n_subs, (str, bytes)) or not isinstance(n_subs, (Sequence, np.ndarray)):
        raise TypeError(f"n_subs must be a sequence of integers >= 1, got {type(n_subs).__name__}.")
    if len(n_subs) == 0:
        raise ValueError("n_subs must hold at least one refinement (elements per bay), got none.")
    n_subs = [check_count(s, "n_subs entries (elements per bay)", 1) for s in n_subs]
    n_scan = check_count(n_scan, "n_scan", 1)
    k_design = check_count(k_design, "k_design", 6)
    progress = check_bool(progress, "progress")
    rows, D_prev = [], None
    for s in n_subs:
        t0 = time.perf_counter()
        st = refined_scenario(scenario, s)
        m = lab.models(st, 0.0)
        n = m.structure.n
        scan_model = lab_modal_plant(st, n_scan)
        lqg = spillover_scan(scan_model, digital.lqg_controller(st).controller, min(n_scan, n))
        design_model = lab_modal_plant(st, k_design)
        eye = np.eye(design_model.size)
        mf, how = None, "multistart"
        if D_prev is not None:
            try:
                mf = mfdrf(design_model.plant, eye, st.zeta_l, drf.modes(st), M=eye,
                           options=DRFOptions(n_starts=1, start=D_prev))
                how = "continuation"
            except OptimizationError:
                mf = None
        if mf is None:
            mf = mfdrf(design_model.plant, eye, st.zeta_l, drf.modes(st), M=eye,
                       options=DRFOptions(n_starts=st.mfdrf_starts))
        D_prev = mf.D
        mf_scan = spillover_scan(scan_model, mf.D, min(n_scan, n))
        row = {"n_sub": int(s), "elements": 8 * int(s), "dof": n}
        row.update({f"f{i + 1}": float(m.modes.hz[i]) for i in range(6)})
        row.update({"modes scanned": lqg.n_modes, "LQG unstable": len(lqg.unstable_modes),
                    "LQG unstable modes": lqg.unstable_modes, "LQG max real part": lqg.max_real_part,
                    "LQG least zeta": float(lqg.zeta.min()), "MFDRF gamma": float(mf.objective),
                    "MFDRF D": mf.D, "MFDRF start": how, "MFDRF unstable": len(mf_scan.unstable_modes),
                    "seconds": time.perf_counter() - t0})
        rows.append(row)
        if progress:
            print(f"n_sub {s}: {n} DOF, LQG {len(lqg.unstable_modes)} of {lqg.n_modes} modes unstable, "
                  f"{row['seconds']:.1f} s", flush=True)
    return pd.DataFrame(rows)
