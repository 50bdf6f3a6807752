"""The reconstruction of the laboratory structure: a fit of its unknown parameters to the
published evidence (Tables 1, 2 and 4), and the evidence of that fit.

:func:`fit_lab_parameters` fits :class:`ssclib.model.lab.LabParameters` within physical bounds
(:data:`PARAMETER_BOUNDS`) to the 19 open-loop frequencies of Table 4 and to the closed-loop
roots and damping of modes 1-6 under the published direct rate feedback gains of Table 1
(Eqs. 25-26, 31): :func:`calibration_data` lists the targets, :func:`fit_residuals` the weighted
log-ratio residuals. No LQ result of the paper is used: Tables 2-5's LQ columns validate the model.
The stored fit is written by :func:`save_lab_parameters`.

The fit sits above the control methods in the package (it closes the rate feedback loop of
:mod:`ssclib.control.ratefb`); the structure it fits (:mod:`ssclib.model.lab`) sits below them.
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass

import numpy as np

from ..control.ratefb import closed_loop_matrix
from ..core.statespace import plant
from ..core.structure import Structure
from ..core.tracking import track_modes
from ..model import paper
from ..model.lab import (
    GEOMETRY,
    N_R,
    PAIRS,
    G,
    LabParameters,
    _data_path,
    build_lab_structure,
)

__all__ = [
    "PARAMETER_BOUNDS",
    "FIT_WEIGHTS",
    "calibration_data",
    "drf_modal_roots",
    "fit_residuals",
    "LabFit",
    "fit_report",
    "bounds_report",
    "fit_lab_parameters",
    "fit_sensitivity",
    "save_lab_parameters",
]


def _crosspiece_bounds():
    """Bounds of the crosspiece's spring and mass from cantilever theory (both arms)."""
    g = GEOMETRY
    E_al = 10.0e6
    I = g["crosspiece_width"] * g["crosspiece_thickness"] ** 3 / 12
    rho = g["aluminium_weight_density"] * g["crosspiece_width"] * g["crosspiece_thickness"] / G
    half = g["crosspiece_length"] / 2
    # free arm length between (half - 2 in. clamp) and the half length; tip magnets 0.02-0.5 lb each
    k_lo = 2 * 3 * E_al * I / half**3
    k_hi = 2 * 3 * E_al * I / (half - 2.0) ** 3
    m_lo = 2 * (0.02 / G + 33 / 140 * rho * (half - 2.0))
    m_hi = 2 * (0.5 / G + 33 / 140 * rho * half)
    return (0.7 * k_lo, 1.3 * k_hi), (m_lo, m_hi)


_kc, _mc = _crosspiece_bounds()


#: Physical bounds of the fitted parameters (same order as :class:`LabParameters`).
PARAMETER_BOUNDS = {
    "E_steel": (27.0e6, 31.0e6),
    "tension_bottom": (0.5, 150.0),
    "cable_length_top": (2.0, 80.0),
    "cable_length_bottom": (2.0, 80.0),
    "coil_mass": (0.005 / G, 0.5 / G),
    "cable_clamp_mass": (0.005 / G, 0.5 / G),
    "crosspiece_position": (1.0, 79.0),
    "crosspiece_clamp_mass": (0.01 / G, 1.5 / G),
    "crosspiece_stiffness": _kc,
    "crosspiece_mass": _mc,
    "crosspiece_clamp_inertia": (1e-7, 0.02),
}


#: Residual weights: the n_R = 6 modelled modes count three times as much as the higher modes.
FIT_WEIGHTS = {f"frequency 1-{N_R}": 3.0, f"frequency {N_R + 1}-19": 1.0, "DRF root": 1.0, "DRF damping": 1.0}


def calibration_data() -> dict:
    """The published numbers the reconstruction is fitted to (and nothing from the LQ designs).

    * the 19 open-loop frequencies (Table 4, open loop IP, rad/s);
    * the measured open-loop damping of modes 1-6 (Table 4, open loop RP), used as inherent damping;
    * the published DRF gains (Table 1) with their closed-loop real parts of modes 1-6 (Table 4,
      MFDRF and LQDRF columns, 1/s) and damping ratios (Table 2, MFDRF and LQDRF columns).

    The LQR and LQG columns of Tables 2-5 are deliberately left out: they validate the model.
    """
    t4 = paper.table(4, wide=True)
    t2 = paper.table(2, wide=True)
    return {
        "omega": t4["open loop IP"].to_numpy(float),
        "zeta_open": paper.open_loop_damping()[:N_R],
        "D": {d: paper.table1(d) for d in ("MFDRF", "LQDRF")},
        "drf_rp": {d: t4[f"{d} RP"].to_numpy(float)[:N_R] for d in ("MFDRF", "LQDRF")},
        "drf_zeta": {d: t2[d].to_numpy(float)[:N_R] for d in ("MFDRF", "LQDRF")},
    }


def drf_modal_roots(structure: Structure, D, zeta_open, n_modes=None):
    """Closed-loop roots (1/s) of modes ``1..n_modes`` under ``u = -D qdot`` at the pairs.

    The structure gets the inherent damping ``zeta_open`` (modes beyond it undamped); the loop
    is :func:`ssclib.drf.closed_loop_matrix` (Eqs. 25-26) in seconds, and its roots are
    associated to modes by eigenvector content (:func:`ssclib.modes.track_modes`).
    ``n_modes`` defaults to ``n_R`` (:data:`N_R`).
    """

    n_modes = N_R if n_modes is None else int(n_modes)
    modes = structure.modes()
    zeta = np.zeros(structure.n)
    zeta[: len(zeta_open)] = zeta_open
    s = structure.with_modal_damping(zeta)
    p = plant(s, PAIRS, PAIRS)
    A_cl = closed_loop_matrix(p, D)
    tr = track_modes(A_cl, modes.Phi, M=structure.M, omega_open=modes.omega)
    return tr.roots[:n_modes]


def _labelled_model_values(p: LabParameters, data: dict):
    """(group, label, paper, model) rows of every calibration quantity for parameters ``p``."""
    s = build_lab_structure(p)
    w = s.modes().omega
    rows = []
    low, high = f"frequency 1-{N_R}", f"frequency {N_R + 1}-19"
    for i, (wp, wm) in enumerate(zip(data["omega"], w), start=1):
        rows.append((low if i <= N_R else high, f"omega {i}", wp, wm))
    for d in ("MFDRF", "LQDRF"):
        r = drf_modal_roots(s, data["D"][d], data["zeta_open"])
        for i in range(N_R):
            rows.append(("DRF root", f"{d} RP {i + 1}", data["drf_rp"][d][i], r[i].real))
        for i in range(N_R):
            rows.append(("DRF damping", f"{d} zeta {i + 1}", data["drf_zeta"][d][i], -r[i].real / abs(r[i])))
    return rows


def fit_residuals(v, data=None) -> np.ndarray:
    """Weighted log-ratio residuals ``w * ln(model / paper)`` at log-parameters ``v``.

    Raises
    ------
    ValueError
        A model value is NaN or infinite (a model that is not physical at ``v``).
    """
    data = calibration_data() if data is None else data
    p = LabParameters.from_vector(np.exp(v))
    rows = _labelled_model_values(p, data)
    out = []
    for group, label, paper_v, model_v in rows:
        if not np.isfinite(model_v):
            raise ValueError(
                f"the model value of {label!r} is {model_v} at parameters {p}; "
                "the model is not physical there (check the parameter bounds)."
            )
        ratio = model_v / paper_v
        out.append(FIT_WEIGHTS[group] * (np.log(ratio) if ratio > 0 else -10.0 + ratio))
    return np.array(out)


@dataclass
class LabFit:
    """Result of :func:`fit_lab_parameters` with its evidence.

    Attributes
    ----------
    parameters : LabParameters
    cost : float
        Half the sum of squared weighted residuals.
    residuals : pandas.DataFrame
        Every calibration quantity: group, label, paper, model, relative error.
    bounds : pandas.DataFrame
        Each parameter against its bounds, with ``at_bound`` flags.
    starts : int
        Number of starting points tried; ``best_start`` the one that won.
    nfev : int
        Residual evaluations of all starts together.
    """

    parameters: LabParameters
    cost: float
    residuals: object
    bounds: object
    starts: int
    best_start: int
    nfev: int


def fit_report(p: LabParameters, data=None):
    """Residual table of parameters ``p`` against the calibration data (a DataFrame)."""
    import pandas as pd

    data = calibration_data() if data is None else data
    rows = _labelled_model_values(p, data)
    df = pd.DataFrame(rows, columns=["group", "quantity", "paper", "model"])
    df["error %"] = 100 * (df["model"] / df["paper"] - 1)
    return df


def bounds_report(p: LabParameters, rtol=1e-3):
    """Each parameter with its bounds; ``at_bound`` when within ``rtol`` (in log) of one."""
    import pandas as pd

    rows = []
    for name in LabParameters.names():
        lo, hi = PARAMETER_BOUNDS[name]
        v = getattr(p, name)
        pos = (np.log(v) - np.log(lo)) / (np.log(hi) - np.log(lo))
        at = "lower" if pos < rtol else "upper" if pos > 1 - rtol else ""
        rows.append((name, lo, v, hi, pos, at))
    return pd.DataFrame(rows, columns=["parameter", "lower", "value", "upper", "position", "at_bound"])


def fit_lab_parameters(n_starts=32, seed=0, x0=None, progress=None, data=None) -> LabFit:
    """Fit the unknown parameters to the calibration data (reproducible multistart).

    Nonlinear least squares (``scipy.optimize.least_squares``, trust-region reflective) in the
    logarithms of the parameters, within :data:`PARAMETER_BOUNDS`, from ``n_starts`` starting
    points drawn by a seeded Sobol sequence over the log-bounds (plus ``x0`` if given). The
    residuals are :func:`fit_residuals`.

    Parameters
    ----------
    n_starts : int
        Number of quasi-random starting points.
    seed : int
        Seed of the scrambled Sobol sequence: the same seed gives the same fit.
    x0 : LabParameters, optional
        An extra starting point tried first (for instance the stored fit).
    progress : callable, optional
        Called as ``progress(k, n, best_cost)`` after each start.
    data : dict, optional
        The targets, in the form of :func:`calibration_data` (the default); the ensemble of
        plausible models (:mod:`ssclib.study.ensemble`) passes perturbed ones.
    """
    from scipy.optimize import least_squares
    from scipy.stats import qmc

    data = calibration_data() if data is None else data
    names = LabParameters.names()
    lo = np.log([PARAMETER_BOUNDS[n][0] for n in names])
    hi = np.log([PARAMETER_BOUNDS[n][1] for n in names])
    starts = []
    if x0 is not None:
        starts.append(np.clip(np.log(x0.to_vector()), lo, hi))
    if n_starts > 0:
        u = qmc.Sobol(len(names), scramble=True, seed=seed).random(n_starts)
        starts.extend(lo + u * (hi - lo))
    if not starts:
        raise ValueError("fit_lab_parameters needs n_starts >= 1 or a starting point x0.")
    best, best_k, nfev = None, -1, 0
    for k, v0 in enumerate(starts):
        try:
            sol = least_squares(fit_residuals, v0, bounds=(lo, hi), args=(data,), x_scale=1.0)
        except (ValueError, np.linalg.LinAlgError):
            continue  # a start whose model is not physical (e.g. slack cable): skip it
        nfev += sol.nfev
        if best is None or sol.cost < best.cost:
            best, best_k = sol, k
        if progress is not None:
            progress(k + 1, len(starts), best.cost)
    if best is None:
        raise RuntimeError("every start of the lab fit failed; check the bounds and the data.")
    p = LabParameters.from_vector(np.exp(best.x))
    return LabFit(p, float(best.cost), fit_report(p, data), bounds_report(p), len(starts), best_k, nfev)


def fit_sensitivity(p: LabParameters, rel_step=0.05):
    """How sensitive the fit is to each parameter.

    For each parameter, the change of the fit cost when it alone moves by ``+-rel_step``
    (relative), and the column norm of the weighted residual Jacobian in log-parameters (the
    first-order effect of a 1 % change, in % of residual). Returns a DataFrame.
    """
    import pandas as pd

    data = calibration_data()
    v = np.log(p.to_vector())
    r0 = fit_residuals(v, data)
    c0 = 0.5 * r0 @ r0
    rows = []
    for i, name in enumerate(LabParameters.names()):
        dv = np.zeros_like(v)
        dv[i] = np.log1p(rel_step)
        rp = fit_residuals(v + dv, data)
        rm = fit_residuals(v - dv, data)
        jac = (rp - rm) / (2 * dv[i])
        rows.append((name, 0.5 * rp @ rp - c0, 0.5 * rm @ rm - c0, np.linalg.norm(jac)))
    return pd.DataFrame(rows, columns=["parameter", "cost change +", "cost change -", "jacobian norm"])


def save_lab_parameters(fit: LabFit, path=None) -> None:
    """Write the fitted parameters (and the fit's cost) to the package data file."""
    path = _data_path() if path is None else path
    payload = {
        "description": "Reconstructed parameters of the laboratory structure (inches, pounds, seconds); "
        "written by ssclib.lab.save_lab_parameters from ssclib.lab.fit_lab_parameters.",
        "fit": {"cost": fit.cost, "starts": fit.starts, "best_start": fit.best_start, "weights": FIT_WEIGHTS},
        "parameters": asdict(fit.parameters),
    }
    with open(path, "w") as fh:
        json.dump(payload, fh, indent=2)
        fh.write("\n")
