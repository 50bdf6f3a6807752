"""The reconstruction of the laboratory structure: a fit of its unknown parameters to the
published evidence (Tables 1, 2 and 4), and the evidence of that fit.

:func:`fit_lab_parameters` fits :class:`ssclib.model.lab.LabParameters` within physical bounds
(:data:`PARAMETER_BOUNDS`) to the 19 open-loop frequencies of Table 4 and to the closed-loop
roots and damping of modes 1-6 under the published direct rate feedback gains of Table 1
(Eqs. 25-26, 31): :func:`calibration_data` lists the targets, :func:`fit_residuals` the weighted
log-ratio residuals. No LQ result of the paper is used: Tables 2-5's LQ columns validate the model.
The stored fit is written by :func:`save_lab_parameters`.

The fit sits above the control methods in the package (it closes the rate feedback loop of
:mod:`ssclib.laws.ratefb`); the structure it fits (:mod:`ssclib.model.lab`) sits below them.
"""

from __future__ import annotations

import json
import os
from collections.abc import Callable, Mapping
from dataclasses import asdict, dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from ..laws.ratefb import closed_loop_matrix
from ..core._checks import (
    as_matrix,
    as_vector,
    check_callable,
    check_count,
    check_in_range,
)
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
    data_path,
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


def _crosspiece_bounds() -> tuple[tuple[float, float], tuple[float, float]]:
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

    Examples
    --------
    >>> data = calibration_data()
    >>> sorted(data), data["omega"].size, data["D"]["LQDRF"].shape
    (['D', 'drf_rp', 'drf_zeta', 'omega', 'zeta_open'], 19, (3, 3))
    """
    return {
        "omega": paper.column(4, "open loop IP"),
        "zeta_open": paper.open_loop_damping()[:N_R],
        "D": {d: paper.table1(d) for d in ("MFDRF", "LQDRF")},
        "drf_rp": {d: paper.column(4, f"{d} RP")[:N_R] for d in ("MFDRF", "LQDRF")},
        "drf_zeta": {d: paper.column(2, d)[:N_R] for d in ("MFDRF", "LQDRF")},
    }


def drf_modal_roots(structure: Structure, D: ArrayLike, zeta_open: ArrayLike,
                    n_modes: int | None = None) -> np.ndarray:
    """Closed-loop roots (1/s) of modes ``1..n_modes`` under ``u = -D qdot`` at the pairs.

    The structure gets the inherent damping ``zeta_open`` (modes beyond it undamped); the loop
    is :func:`ssclib.laws.ratefb.closed_loop_matrix` (Eqs. 25-26) in seconds, and its roots
    are associated to modes by eigenvector content (:func:`ssclib.core.tracking.track_modes`).
    ``n_modes`` defaults to ``n_R`` (:data:`~ssclib.model.lab.N_R`).

    Parameters
    ----------
    structure : Structure
        A structure with the sensor/actuator pairs :data:`~ssclib.model.lab.PAIRS` (the lab's).
    D : array_like, shape (3, 3)
        Rate gains (lb-s/in), actuators by rows, sensors by columns.
    zeta_open : array_like
        Inherent damping ratios (>= 0) of the lowest modes, at most one per mode.
    n_modes : int, optional
        Number of modes whose roots are returned, 1 to ``structure.n``.

    Returns
    -------
    ndarray of complex, shape (n_modes,)

    Raises
    ------
    TypeError
        ``structure`` is not a Structure, ``n_modes`` not an integer.
    ValueError
        ``D`` not a finite 3 x 3 matrix; ``zeta_open`` negative, not finite or longer than the
        number of modes; ``n_modes`` out of range.
    KeyError
        The structure has no DOF of the pairs.

    Examples
    --------
    >>> from ssclib.model.lab import lab_structure
    >>> r = drf_modal_roots(lab_structure(), paper.table1("MFDRF"), paper.open_loop_damping()[:N_R])
    >>> r.size, bool(np.all(r.real < 0))
    (6, True)
    """
    if not isinstance(structure, Structure):
        raise TypeError(f"structure must be a Structure, got {type(structure).__name__}.")
    as_matrix(D, "rate gain D", len(PAIRS), len(PAIRS))
    zeta_open = as_vector(zeta_open, "inherent damping ratios zeta_open")
    if np.any(zeta_open < 0) or zeta_open.size > structure.n:
        raise ValueError(
            f"inherent damping ratios zeta_open must be >= 0, at most one per mode ({structure.n}); "
            f"got {zeta_open.size} ratios, smallest {zeta_open.min() if zeta_open.size else 0.0:g}."
        )
    n_modes = N_R if n_modes is None else check_count(n_modes, "n_modes", 1, structure.n)
    modes = structure.modes()
    zeta = np.zeros(structure.n)
    zeta[: len(zeta_open)] = zeta_open
    s = structure.with_modal_damping(zeta)
    p = plant(s, PAIRS, PAIRS)
    A_cl = closed_loop_matrix(p, D)
    tr = track_modes(A_cl, modes.Phi, M=structure.M, omega_open=modes.omega)
    return tr.roots[:n_modes]


_DATA_KEYS = ("omega", "zeta_open", "D", "drf_rp", "drf_zeta")


def _check_data(data: object) -> dict:
    """``data`` as :func:`calibration_data` returns it, or a ``KeyError`` naming what is missing."""
    if not isinstance(data, Mapping):
        raise TypeError(f"data must be a dict like calibration_data() returns, got {type(data).__name__}.")
    missing = [k for k in _DATA_KEYS if k not in data]
    if missing:
        raise KeyError(f"data lacks {', '.join(missing)}; it must have the keys of calibration_data(): "
                       f"{', '.join(_DATA_KEYS)}")
    return data


def _check_parameters(p: object) -> LabParameters:
    if not isinstance(p, LabParameters):
        raise TypeError(f"p must be LabParameters, got {type(p).__name__}.")
    return p


def _labelled_model_values(p: LabParameters, data: dict) -> list[tuple]:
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


def fit_residuals(v: ArrayLike, data: dict | None = None) -> np.ndarray:
    """Weighted log-ratio residuals ``w * ln(model / paper)`` at log-parameters ``v``.

    Parameters
    ----------
    v : array_like, shape (11,)
        Natural logarithms of the parameters, in the order of :meth:`~ssclib.model.lab.LabParameters.names`.
    data : dict, optional
        The targets, :func:`calibration_data` (read if omitted).

    Raises
    ------
    ValueError
        ``v`` is not a finite vector of one entry per parameter (or gives a parameter outside
        its physical range); a model value is NaN or infinite (a model that is not physical at
        ``v``).
    KeyError
        ``data`` lacks a key of :func:`calibration_data`.
    """
    data = calibration_data() if data is None else _check_data(data)
    v = as_vector(v, "log-parameters v", len(LabParameters.names()))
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


@dataclass(frozen=True, eq=False)
class LabFit:
    """Result of :func:`fit_lab_parameters` with its evidence.

    Attributes
    ----------
    parameters : LabParameters
    cost : float
        Half the sum of squared weighted residuals.
    residuals : numpy record array
        Every calibration quantity (:func:`fit_report`): group, quantity, paper, model, error %.
    bounds : numpy record array
        Each parameter against its bounds, with ``at_bound`` flags (:func:`bounds_report`).
    starts : int
        Number of starting points tried, failed ones included; ``best_start`` the one that won.
    nfev : int
        Residual evaluations of the starts that finished.
    failed_starts : tuple of (int, str)
        The starts that were skipped, each with its index and why (the error its model raised,
        for instance a parameter set that is not physical); they count in ``starts``.
    """

    parameters: LabParameters
    cost: float
    residuals: np.ndarray
    bounds: np.ndarray
    starts: int
    best_start: int
    nfev: int
    failed_starts: tuple = field(default=())

    @property
    def n_failed(self) -> int:
        """Number of starts that failed (``len(failed_starts)``)."""
        return len(self.failed_starts)

    def summary(self) -> str:
        """One line on the fit: the best start, its cost, and how many starts failed and why.

        Examples
        --------
        >>> from ssclib.model.lab import lab_parameters
        >>> fit = fit_lab_parameters(n_starts=0, x0=lab_parameters())
        >>> print(fit.summary())  # doctest: +ELLIPSIS
        best of 1 start(s): start 0, cost 0.0...; no start failed
        """
        line = f"best of {self.starts} start(s): start {self.best_start}, cost {self.cost:.6g}"
        if not self.failed_starts:
            return line + "; no start failed"
        why = "; ".join(f"start {k}: {msg}" for k, msg in self.failed_starts)
        return line + f"; {self.n_failed} of {self.starts} failed and were skipped ({why})"


def records(rows: list[tuple], fields: list[tuple[str, str]]) -> np.recarray:
    """``rows`` as a NumPy record array with the named ``fields`` (name, dtype): the tables of
    this module, pandas-free; ``pandas.DataFrame(r)`` makes a table of one with the same
    column names."""
    r = np.rec.array(np.array([tuple(row) for row in rows], dtype=fields))
    r.flags.writeable = False
    return r


def fit_report(p: LabParameters, data: dict | None = None) -> np.recarray:
    """Residual table of parameters ``p`` against the calibration data (a record array).

    Fields ``group``, ``quantity``, ``paper``, ``model``, ``error %`` (``pandas.DataFrame(r)``
    makes a table of it).

    Raises
    ------
    TypeError
        ``p`` is not :class:`~ssclib.model.lab.LabParameters`.
    KeyError
        ``data`` lacks a key of :func:`calibration_data`.

    Examples
    --------
    >>> from ssclib.model.lab import lab_parameters
    >>> report = fit_report(lab_parameters())
    >>> len(report), list(report.dtype.names)
    (43, ['group', 'quantity', 'paper', 'model', 'error %'])
    """
    _check_parameters(p)
    data = calibration_data() if data is None else _check_data(data)
    rows = [(g, q, pv, mv, 100 * (mv / pv - 1)) for g, q, pv, mv in _labelled_model_values(p, data)]
    return records(rows, [("group", object), ("quantity", object), ("paper", float), ("model", float),
                          ("error %", float)])


def bounds_report(p: LabParameters, rtol: float = 1e-3) -> np.recarray:
    """Each parameter with its bounds; ``at_bound`` when within ``rtol`` (in log) of one.

    A record array with fields ``parameter``, ``lower``, ``value``, ``upper``, ``position``
    (0 at the lower bound, 1 at the upper, in log) and ``at_bound`` (``"lower"``, ``"upper"`` or
    ``""``).

    Raises
    ------
    TypeError
        ``p`` is not :class:`~ssclib.model.lab.LabParameters`, ``rtol`` not a number.
    ValueError
        ``rtol`` outside [0, 0.5].

    Examples
    --------
    >>> from ssclib.model.lab import lab_parameters
    >>> b = bounds_report(lab_parameters())
    >>> len(b), bool((b["at_bound"] == "").all())
    (11, True)
    """
    _check_parameters(p)
    rtol = check_in_range(rtol, "rtol", 0.0, 0.5)
    rows = []
    for name in LabParameters.names():
        lo, hi = PARAMETER_BOUNDS[name]
        v = getattr(p, name)
        pos = (np.log(v) - np.log(lo)) / (np.log(hi) - np.log(lo))
        at = "lower" if pos < rtol else "upper" if pos > 1 - rtol else ""
        rows.append((name, lo, v, hi, pos, at))
    return records(rows, [("parameter", object), ("lower", float), ("value", float), ("upper", float),
                          ("position", float), ("at_bound", object)])


def fit_lab_parameters(n_starts: int = 32, seed: int = 0, x0: LabParameters | None = None,
                       progress: Callable[[int, int, float], object] | None = None,
                       data: Mapping | None = None) -> LabFit:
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
        Called as ``progress(k, n, best_cost)`` after each start (``best_cost`` is ``inf``
        while no start has finished).
    data : dict, optional
        The targets, in the form of :func:`calibration_data` (the default); the ensemble of
        plausible models (:mod:`ssclib.study.ensemble`) passes perturbed ones.

    Returns
    -------
    LabFit
        A start whose model is not physical somewhere on its path (the solver then raises) is
        skipped; it counts in ``LabFit.starts`` and is listed with its message in
        ``LabFit.failed_starts`` (see :meth:`LabFit.summary`).

    Raises
    ------
    TypeError
        ``n_starts`` or ``seed`` not an integer, ``x0`` not LabParameters, ``progress`` not
        callable.
    ValueError
        ``n_starts`` or ``seed`` < 0, or no start at all (``n_starts=0`` without ``x0``).
    RuntimeError
        Every start failed (the message gives each one's reason).
    """
    from scipy.optimize import least_squares
    from scipy.stats import qmc

    n_starts = check_count(n_starts, "n_starts")
    seed = check_count(seed, "seed")
    if x0 is not None:
        _check_parameters(x0)
    check_callable(progress, "progress", optional=True)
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
    failed = []
    for k, v0 in enumerate(starts):
        try:
            sol = least_squares(fit_residuals, v0, bounds=(lo, hi), args=(data,), x_scale=1.0)
        except (ValueError, np.linalg.LinAlgError) as exc:
            # a start whose model is not physical (e.g. slack cable): skipped, and recorded
            failed.append((k, f"{type(exc).__name__}: {exc}"))
        else:
            nfev += sol.nfev
            if best is None or sol.cost < best.cost:
                best, best_k = sol, k
        if progress is not None:
            progress(k + 1, len(starts), np.inf if best is None else best.cost)
    if best is None:
        why = "; ".join(f"start {k}: {msg}" for k, msg in failed)
        raise RuntimeError(f"every start of the lab fit failed; check the bounds and the data ({why}).")
    p = LabParameters.from_vector(np.exp(best.x))
    return LabFit(p, float(best.cost), fit_report(p, data), bounds_report(p), len(starts), best_k, nfev,
                  tuple(failed))


def fit_sensitivity(p: LabParameters, rel_step: float = 0.05) -> np.recarray:
    """How sensitive the fit is to each parameter.

    For each parameter, the change of the fit cost when it alone moves by ``+-rel_step``
    (relative), and the column norm of the weighted residual Jacobian in log-parameters (the
    first-order effect of a 1 % change, in % of residual). Returns a record array with fields
    ``parameter``, ``cost change +``, ``cost change -``, ``jacobian norm``.

    Raises
    ------
    TypeError
        ``p`` is not :class:`~ssclib.model.lab.LabParameters`, ``rel_step`` not a number.
    ValueError
        ``rel_step`` outside (0, 1).
    """
    _check_parameters(p)
    rel_step = check_in_range(rel_step, "rel_step", 0.0, 1.0, low_open=True, high_open=True)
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
    return records(rows, [("parameter", object), ("cost change +", float), ("cost change -", float),
                          ("jacobian norm", float)])


def save_lab_parameters(fit: LabFit, path: str | os.PathLike | None = None) -> None:
    """Write the fitted parameters (and the fit's cost) to the package data file (or ``path``).

    Raises
    ------
    TypeError
        ``fit`` is not a :class:`LabFit`, ``path`` not a path.
    """
    if not isinstance(fit, LabFit):
        raise TypeError(f"fit must be a LabFit, got {type(fit).__name__}.")
    if path is not None and not isinstance(path, (str, os.PathLike)):
        raise TypeError(f"path must be a file path or None, got {type(path).__name__}.")
    path = data_path() if path is None else path
    payload = {
        "description": "Reconstructed parameters of the laboratory structure (inches, pounds, seconds); "
        "written by ssclib.calibration.save_lab_parameters from ssclib.calibration.fit_lab_parameters.",
        "fit": {"cost": fit.cost, "starts": fit.starts, "best_start": fit.best_start, "weights": FIT_WEIGHTS},
        "parameters": asdict(fit.parameters),
    }
    with open(path, "w") as fh:
        json.dump(payload, fh, indent=2)
        fh.write("\n")
