"""The digital implementation of chapter 4: the three laws on the PC-1000 (Eqs. 37-42).

Every result is a function of a :class:`~ssclib.study.scenario.Scenario`
(``digital.loop(scenario, Design.LQG)``):

* the PC-1000 programmed with the MFDRF, LQDRF and reduced LQG laws and its coefficient
  matrices (:func:`pc1000`, :func:`matrix`), the paper's check of the discretization (Eq. 42,
  :func:`pole_check`);
* the sampled-data loop of the full structure with the controller's delay and the RC filters and
  its roots per mode against the continuous ones (:func:`loop`, :func:`roots_table`), and the
  damping the higher modes need for a stable loop (:func:`stabilizing_higher_mode_damping`);
* the phase-lag rule for rate feedback through the digital chain (:func:`phase_lag_deg`,
  :func:`rate_feedback_destabilized`);
* the tables and sweeps of chapter 4: the PC-1000 programs, the series exponential, the roots
  per law and configuration, the lag rule, the decay rates against the sensor filter and the
  sampling rate.

Settings from the scenario: ``drf_rate_hz``, ``lqg_dt``, ``pc1000_delay_steps``,
``output_filter_hz``, ``sensor_filter_hz``, ``series_terms``. A design is a
:class:`~ssclib.study.designs.Design` of :data:`~ssclib.study.designs.DIGITAL_DESIGNS` or its
label; the tables show the labels. The results of the loops
(:class:`~ssclib.study.digital_roots.DigitalRoots`,
:class:`~ssclib.study.digital_roots.LQGControllerDesign`) are in :mod:`ssclib.study.digital_roots`.
Real parts in 1/s, frequencies in Hz or rad/s as named, gains in lb-s/in.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd
import scipy.linalg as sla
from numpy.typing import ArrayLike
from scipy.optimize import brentq

from ..core._checks import (
    as_vector,
    check_choice,
    check_count,
    check_finite,
    check_in_range,
    check_positive,
)
from ..core.statespace import TIME_UNIT_CS, plant
from ..core.tracking import associate_roots, damping_ratio
from ..digital.discretize import PoleCheck, pole_check as _pole_check
from ..digital.pc1000 import PC1000, first_order_lowpass
from ..digital.sampled import sampled_closed_loop
from ..digital.series import series_error
from ..model import paper
from ..model.lab import PAIRS
from . import drf, lab, lq, published
from .cache import cached
from .designs import DIGITAL_DESIGNS, DRF_DESIGNS, Design
from .digital_roots import (
    HOLD_LAG_STEPS,
    DigitalRoots,
    LQGControllerDesign,
    check_corner,
    check_delay_steps,
    check_designs,
    check_digital_design,
    unfold_root,
)
from .scenario import Scenario

__all__ = [
    "cases", "dt", "lqg_controller", "pc1000", "matrix", "pole_check", "continuous_roots", "loop",
    "roots_table", "sensor_filter_sensitivity", "sampling_rate_sweep", "stabilizing_higher_mode_damping",
    "phase_lag_deg", "lag_crossing_hz", "rate_feedback_destabilized",
    "controllers_table", "drf_gain_table", "gain_norm_ratio", "series_matrices", "series_errors",
    "series_term_norms", "pole_check_table", "ideal_lqg_table", "roots_wide", "unstable_modes", "lag_table",
    "lag_rule_check", "stabilizing_damping_table", "last_modes_to_stabilize", "drf_source_comparison",
    "sensor_filter_decay", "sampling_rate_decay", "stabilizing_damping_vs_sensor_filter", "aliased_modes",
    "aliasing_table", "migration_stages", "lqg_controller_gain",
]


# ---------------------------------------------------------------- the PC-1000 and its loops


def cases(scenario: Scenario) -> dict[str, tuple[float, float | None, float | None]]:
    """Configurations of :func:`roots_table`: label -> (delay in steps, sensor fc, output fc)."""
    d = scenario.pc1000_delay_steps
    return {
        "ideal": (0.0, None, None),
        "delay": (d, None, None),
        "delay 0.85": (d - HOLD_LAG_STEPS, None, None),
        "delay + filters": (d, scenario.sensor_filter_hz, scenario.output_filter_hz),
        "delay 0.85 + filters": (d - HOLD_LAG_STEPS, scenario.sensor_filter_hz, scenario.output_filter_hz),
    }


def dt(scenario: Scenario, design: Design | str) -> float:
    """Sampling period the paper used for ``design``, s: 1/2000 for the DRF laws, 0.001 for LQG.

    Examples
    --------
    >>> from ssclib.study import Design, Scenario, digital
    >>> digital.dt(Scenario(), Design.MFDRF), digital.dt(Scenario(), "LQG")
    (0.0005, 0.001)
    """
    return _paper_dt(scenario, check_digital_design(design))


def _paper_dt(scenario: Scenario, design: Design) -> float:
    return scenario.lqg_dt if design is Design.LQG else 1.0 / scenario.drf_rate_hz


def lqg_controller(scenario: Scenario) -> LQGControllerDesign:
    """The reduced LQG design (cs units): its reduced plant, ``F_R`` of
    ``lq.regulator(scenario, 'reduced')`` (``Q = I, R = 0.22 I``) and ``K_R`` of
    ``lq.kalman(scenario, 'reduced')``."""
    p = lab.models(scenario, 0.0).reduced_plant
    return LQGControllerDesign(p, lq.regulator(scenario, "reduced").F, lq.kalman(scenario, "reduced").K)


def pc1000(scenario: Scenario, design: Design | str, dt: float | None = None, drf_source: str = "model",
           method: str = "series", n_terms: int | None = None) -> PC1000:
    """The PC-1000 programmed with one of the three laws (Eq. 37).

    * ``'MFDRF'``, ``'LQDRF'``: ``-D`` in the 3 x 3 block of ``F11`` (Eq. 25), all else zero
      (:meth:`ssclib.digital.pc1000.PC1000.from_rate_gain`); ``D`` in lb-s/in. from
      ``drf.gain(scenario, design, drf_source)``.
    * ``'LQG'``: the reduced LQG controller integrated over one step, Eqs. (38)-(41)
      (:meth:`ssclib.digital.pc1000.PC1000.from_lqg`), with the matrix boundary in physical
      units (``y`` in in./s, ``u`` in lb; the observer state stays in cs units).

    Parameters
    ----------
    scenario : Scenario
    design : {'MFDRF', 'LQDRF', 'LQG'}
        A :class:`~ssclib.study.designs.Design` or its label.
    dt : float, optional
        Sampling period, s; default :func:`dt` (the paper's).
    drf_source : {'model', 'paper'}
        Gain of the DRF laws: this project's optimum or the published Table 1.
    method : {'series', 'expm'}
        Matrix exponential of Eqs. (39)-(40): the paper's truncated series or
        :func:`scipy.linalg.expm`.
    n_terms : int, optional
        Terms of the series (default the paper's 15).
    """
    design = check_digital_design(design)
    check_choice(method, "method", ("series", "expm"))
    dt = _paper_dt(scenario, design) if dt is None else check_positive(dt, "sampling period dt (s)")
    n_terms = scenario.series_terms if n_terms is None else check_count(n_terms, "n_terms", 1)
    if design is Design.LQG:
        c = lqg_controller(scenario)
        return PC1000.from_lqg(c.reduced_plant, c.F, c.K, dt, n_terms=n_terms, method=method)
    return PC1000.from_rate_gain(drf.gain(scenario, design, drf_source), 1.0 / dt)


def matrix(scenario: Scenario, design: Design | str, drf_source: str = "model") -> np.ndarray:
    """48 x 48 coefficient matrix of Eq. (37) for ``pc1000_<design>.csv``.

    Rows ``[u_k; xhat_{k+1}]``, columns ``[y_k; xhat_k]``; ``y`` in in./s, ``u`` in lb;
    channels 1-3 are the pairs at grid points 5, 7, 9. The DRF matrices hold ``-D`` in the
    3 x 3 block of ``F11`` and zeros elsewhere; the LQG matrix is for 0.001 s, by the paper's
    15-term series, the observer in state slots 1-12.
    """
    return np.array(pc1000(scenario, design, drf_source=drf_source).matrix)


def pole_check(scenario: Scenario, dt: float | None = None, method: str = "series",
               n_terms: int | None = None) -> PoleCheck:
    """The paper's check of its discretization (Eq. 42) for the LQG controller.

    The eigenvalues ``z`` of ``F22`` mapped by ``s = ln(z) / dt`` against the continuous
    controller poles ``eig(A~_R)`` (Eq. 41), both in 1/s, matched pairwise
    (:func:`ssclib.digital.discretize.pole_check`). The paper reports agreement to three
    significant digits or more at 1000 samples/s.
    """
    dt = scenario.lqg_dt if dt is None else dt
    pc = pc1000(scenario, Design.LQG, dt=dt, method=method, n_terms=n_terms)
    s_cont = np.linalg.eigvals(pc.info["A_tilde"]) / TIME_UNIT_CS
    return _pole_check(s_cont, pc.discrete_poles(), pc.dt)


def continuous_roots(scenario: Scenario, design: Design | str, drf_source: str = "model",
                     higher_modes: float = 0.0) -> np.ndarray:
    """Root of each of the 19 modes (1/s) of the continuous loop of ``design`` on the full plant.

    DRF: ``A - B D C`` (Eq. 31); LQG: ``A_E`` of Eq. (21) (``lq.loop(scenario, Design.LQG)``).
    """
    design = check_digital_design(design)
    if design is Design.LQG:
        return lq.loop(scenario, Design.LQG, higher_modes).roots
    return drf.tracking(scenario, drf.gain(scenario, design, drf_source), higher_modes).roots / TIME_UNIT_CS


@cached
def loop(scenario: Scenario, design: Design | str, dt: float | None = None, delay_steps: float | None = None,
         sensor_fc_hz: float | str | None = "default", output_fc_hz: float | str | None = "default",
         drf_source: str = "model", higher_modes: float = 0.0, method: str = "series") -> DigitalRoots:
    """Sampled-data loop of the full 19-DOF structure with the emulated PC-1000, per mode.

    The structure (in seconds) with the sensor RC filters and the output smoothing filters is
    discretized exactly under the zero-order hold with the transport delay
    ``delay_steps * dt`` (:func:`ssclib.digital.sampled.sampled_closed_loop`), and closed with
    the controller of :func:`pc1000`. The chain gains (sensor amplifier, current amplifier,
    coil constants) are taken as calibrated: unit gain from the velocity to the controller's
    ``y`` in in./s and from ``u`` in lb to the force. Roots are assigned to the 19 modes by
    eigenvector content (:func:`ssclib.core.tracking.associate_roots`) and unfolded to the
    branch nearest the continuous closed-loop root of the mode.

    Parameters
    ----------
    scenario : Scenario
    design : {'MFDRF', 'LQDRF', 'LQG'}
        A :class:`~ssclib.study.designs.Design` or its label.
    dt : float, optional
        Sampling period, s (default: the paper's, :func:`dt`). The LQG controller is
        discretized anew for each ``dt`` (Eqs. 38-41).
    delay_steps : float, optional
        Transport delay in sampling periods (default the measured 1.35; 0 for the ideal loop).
    sensor_fc_hz, output_fc_hz : float, None or 'default'
        RC corner frequencies, Hz; ``None`` leaves the filter out, ``'default'`` is the
        scenario's.
    drf_source : {'model', 'paper'}
    higher_modes : float
        Damping ratio of modes 7-19 of the structure (0 in the paper's analysis).
    method : {'series', 'expm'}
        Exponential used for the LQG controller matrix.
    """
    design = check_digital_design(design)
    sensor_fc_hz = check_corner(sensor_fc_hz, scenario.sensor_filter_hz, "sensor_fc_hz")
    output_fc_hz = check_corner(output_fc_hz, scenario.output_filter_hz, "output_fc_hz")
    dt = _paper_dt(scenario, design) if dt is None else check_positive(dt, "sampling period dt (s)")
    steps = check_delay_steps(scenario.pc1000_delay_steps if delay_steps is None else delay_steps)
    m = lab.models(scenario, higher_modes)
    ps = m.full.in_time_unit(1.0)
    ctrl = pc1000(scenario, design, dt=dt, drf_source=drf_source, method=method)
    ny, nu = ps.C.shape[0], ps.B.shape[1]
    sf = None if sensor_fc_hz is None else first_order_lowpass(sensor_fc_hz, ny)
    of = None if output_fc_hz is None else first_order_lowpass(output_fc_hz, nu)
    closed = sampled_closed_loop(ps, ctrl, dt, delay=steps * dt, sensor_filter=sf,
                                 output_filter=of, sensor_gain=1.0, actuator_gain=1.0)
    z, V = sla.eig(closed.Phi_cl)
    mag = np.abs(z)
    floor = np.finfo(float).tiny
    s = (np.log(np.maximum(mag, floor)) + 1j * np.angle(z)) / dt  # z = 0: ln(tiny), counted below
    tr = associate_roots(s, V, m.modes.Phi, M=m.structure.M, omega_open=m.modes.omega)
    zero = np.flatnonzero(mag < floor)
    if np.intersect1d(zero, tr.index).size:
        raise ValueError(f"{design}: a loop eigenvalue at z = 0 was assigned to a structural mode; the sampled "
                         "loop has no s-plane root for it.")
    ref = continuous_roots(scenario, design, drf_source, higher_modes)
    roots = unfold_root(tr.roots, dt, ref)
    return DigitalRoots(
        design=design, dt=dt, delay=steps * dt,
        sensor_fc_hz=None if sensor_fc_hz is None else float(sensor_fc_hz),
        output_fc_hz=None if output_fc_hz is None else float(output_fc_hz),
        roots=roots, apparent=tr.roots, aliased=np.abs(roots.imag) > np.pi / dt,
        content=tr.content, max_abs_z=float(mag.max()), loop=closed, zero_eigenvalues=int(zero.size),
    )


@cached
def roots_table(scenario: Scenario, drf_source: str = "model", higher_modes: float = 0.0) -> pd.DataFrame:
    """Real part of every mode's root (1/s) for the three laws, continuous and digital.

    Long table: ``mode`` (1-19), ``design``, ``case`` (``'continuous'`` or a key of
    :func:`cases`: the ideal sampled loop, with the 1.35 dt transport delay, with the
    alternative 0.85 dt, and each with the sensor and 200 Hz output filters), ``paper`` (the
    published Table 4 real part, for the continuous case), ``model`` (real part, 1/s),
    ``imag`` (imaginary part, 1/s), ``aliased`` and ``stable loop``. Each law at the paper's
    sampling rate.
    """
    t4 = published.table(4, wide=True)
    pcol = {Design.MFDRF: "MFDRF RP", Design.LQDRF: "LQDRF RP", Design.LQG: "LQG RP"}
    rows = []
    for design in DIGITAL_DESIGNS:
        cont = continuous_roots(scenario, design, drf_source, higher_modes)
        for i, r in enumerate(cont):
            rows.append((i + 1, design.label, "continuous", float(t4[pcol[design]].iloc[i]), r.real, r.imag,
                         False, True))
        for case, (d, fs, fo) in cases(scenario).items():
            res = loop(scenario, design, delay_steps=d, sensor_fc_hz=fs, output_fc_hz=fo,
                       drf_source=drf_source, higher_modes=higher_modes)
            for i, r in enumerate(res.roots):
                rows.append((i + 1, design.label, case, np.nan, r.real, r.imag, bool(res.aliased[i]),
                             res.is_stable))
    return pd.DataFrame(rows, columns=["mode", "design", "case", "paper", "model", "imag", "aliased",
                                       "stable loop"])


def sensor_filter_sensitivity(scenario: Scenario, fc_values: ArrayLike,
                              designs: Sequence[Design | str] = DIGITAL_DESIGNS, drf_source: str = "model",
                              higher_modes: float = 0.0) -> pd.DataFrame:
    """Real part of each mode's root (1/s) against the sensor RC corner frequency.

    Long table ``fc`` (Hz), ``design``, ``mode``, ``real`` (1/s), ``zeta`` and ``stable
    loop``; the loop has the 1.35 dt delay and the 200 Hz output filters at the paper's
    sampling rates.
    """
    designs = check_designs(designs)
    fc_values = as_vector(fc_values, "fc_values (Hz)", allow_empty=False)
    rows = []
    for fc in fc_values:
        for design in designs:
            res = loop(scenario, design, sensor_fc_hz=float(fc), drf_source=drf_source, higher_modes=higher_modes)
            z = damping_ratio(res.roots)
            for i, r in enumerate(res.roots):
                rows.append((float(fc), design.label, i + 1, r.real, float(z[i]), res.is_stable))
    return pd.DataFrame(rows, columns=["fc", "design", "mode", "real", "zeta", "stable loop"])


def sampling_rate_sweep(scenario: Scenario, rates_hz: ArrayLike, designs: Sequence[Design | str] = DIGITAL_DESIGNS,
                        drf_source: str = "model", higher_modes: float = 0.0) -> pd.DataFrame:
    """Real part of each mode's root (1/s) against the sampling rate (samples/s).

    Long table ``rate`` (samples/s), ``design``, ``mode``, ``real`` (1/s), ``aliased``,
    ``stable loop``. The delay scales with the period (``delay_steps * dt``); the LQG
    controller is discretized at each rate; filters as in the scenario.
    """
    designs = check_designs(designs)
    rates_hz = as_vector(rates_hz, "rates_hz (samples/s)", allow_empty=False)
    rows = []
    for rate in rates_hz:
        rate = check_positive(rate, "sampling rate (samples/s)")
        for design in designs:
            res = loop(scenario, design, dt=1.0 / rate, drf_source=drf_source, higher_modes=higher_modes)
            for i, r in enumerate(res.roots):
                rows.append((rate, design.label, i + 1, r.real, bool(res.aliased[i]), res.is_stable))
    return pd.DataFrame(rows, columns=["rate", "design", "mode", "real", "aliased", "stable loop"])


def stabilizing_higher_mode_damping(scenario: Scenario, design: Design | str, delay_steps: float | None = None,
                                    sensor_fc_hz: float | str | None = "default",
                                    output_fc_hz: float | str | None = "default",
                                    drf_source: str = "model", upper: float = 0.05,
                                    xtol: float = 1e-7) -> float:
    """Smallest uniform damping ratio of modes 7-19 that makes the digital loop stable.

    The digital counterpart of :func:`ssclib.study.lq.stabilizing_higher_mode_damping`: the
    controller is unchanged (the DRF gain and the reduced LQG do not depend on modes 7-19), only
    the plant's damping grows. Bisection on ``max |z| - 1`` between 0 and ``upper``; 0 if the
    loop is stable already. Cached on the resolved settings, so the defaults and the same
    values given explicitly share one computation.

    Raises
    ------
    ValueError
        If the loop is still unstable at ``upper``.
    """
    design = check_digital_design(design)
    sensor_fc_hz = check_corner(sensor_fc_hz, scenario.sensor_filter_hz, "sensor_fc_hz")
    output_fc_hz = check_corner(output_fc_hz, scenario.output_filter_hz, "output_fc_hz")
    steps = check_delay_steps(scenario.pc1000_delay_steps if delay_steps is None else delay_steps)
    upper = check_in_range(upper, "upper (damping ratio)", 0.0, 1.0, low_open=True, high_open=True)
    xtol = check_positive(xtol, "xtol")
    return _stabilizing_damping(scenario, design, steps, None if sensor_fc_hz is None else float(sensor_fc_hz),
                                None if output_fc_hz is None else float(output_fc_hz), drf_source,
                                float(upper), float(xtol))


@cached
def _stabilizing_damping(scenario, design, steps, sensor_fc_hz, output_fc_hz, drf_source, upper, xtol):
    step = dt(scenario, design)
    ctrl = pc1000(scenario, design, drf_source=drf_source)
    ny = nu = len(PAIRS)
    sf = None if sensor_fc_hz is None else first_order_lowpass(sensor_fc_hz, ny)
    of = None if output_fc_hz is None else first_order_lowpass(output_fc_hz, nu)

    def worst(z):
        ps = plant(lab.structure(scenario, z), PAIRS, PAIRS, 1.0)
        closed = sampled_closed_loop(ps, ctrl, step, delay=steps * step, sensor_filter=sf, output_filter=of)
        return float(np.abs(np.linalg.eigvals(closed.Phi_cl)).max()) - 1.0

    if worst(0.0) < 0:
        return 0.0
    if worst(upper) >= 0:
        raise ValueError(f"{design}: the digital loop is still unstable with higher-mode damping {upper:g}; "
                         "raise upper.")
    return float(brentq(worst, 0.0, upper, xtol=xtol))


# ---------------------------------------------------------------- the lag rule


def phase_lag_deg(scenario: Scenario, omega: ArrayLike, dt: float, delay_steps: float | None = None,
                  corners_hz: ArrayLike = ()) -> np.ndarray:
    """Phase lag (degrees) of the digital signal chain at ``omega`` (rad/s).

    The transport delay ``delay_steps * dt`` (default the scenario's 1.35 dt), the
    zero-order hold's average lag ``HOLD_LAG_STEPS * dt`` and one single-stage RC filter for
    each corner frequency in ``corners_hz`` (Hz): ``omega (delay_steps + 1/2) dt + sum_f
    arctan(omega / (2 pi f))``. For a colocated rate feedback a lag ``phi`` at a mode's
    frequency scales the damping the feedback adds by about ``cos(phi)``
    (:func:`rate_feedback_destabilized`).

    Examples
    --------
    At 2000 samples/s, without filters, the 1.35-step delay and the hold lag 1.85 dt: 16.65
    degrees at 50 Hz.

    >>> import numpy as np
    >>> from ssclib.study import Scenario, digital
    >>> round(float(digital.phase_lag_deg(Scenario(), 2 * np.pi * 50.0, 0.0005)), 6)
    16.65
    """
    w = check_finite(omega, "omega (rad/s)")
    if np.any(w < 0):
        raise ValueError(f"omega must be finite frequencies >= 0 in rad/s, got {omega!r}.")
    dt = check_positive(dt, "sampling period dt (s)")
    steps = check_delay_steps(scenario.pc1000_delay_steps if delay_steps is None else delay_steps)
    corners = [check_positive(f, "filter corner frequency (Hz)")
               for f in as_vector(corners_hz, "corners_hz (Hz)")]
    lag = w * (steps + HOLD_LAG_STEPS) * dt + sum(np.arctan(w / (2 * np.pi * f)) for f in corners)
    return np.degrees(lag)


def lag_crossing_hz(scenario: Scenario, dt: float, lag_deg: float = 90.0, delay_steps: float | None = None,
                    corners_hz: ArrayLike = ()) -> float:
    """Frequency (Hz) at which :func:`phase_lag_deg` reaches ``lag_deg`` degrees.

    Between the 90- and 270-degree crossings a colocated rate feedback through the digital
    chain adds energy to a mode instead of removing it, so the continuous guarantee "stable
    for any positive definite D" holds only below the 90-degree crossing.
    """
    dt = check_positive(dt, "sampling period dt (s)")
    target = check_positive(lag_deg, "lag_deg (degrees)")

    def excess(w):
        return float(phase_lag_deg(scenario, w, dt, delay_steps, corners_hz)) - target

    hi = np.pi / dt
    while excess(hi) < 0:  # the lag grows without bound with the delay and the hold
        hi *= 2.0
    return float(brentq(excess, 0.0, hi, xtol=1e-9)) / (2 * np.pi)


def rate_feedback_destabilized(scenario: Scenario, omega: ArrayLike, dt: float, delay_steps: float | None = None,
                               corners_hz: ArrayLike = ()) -> np.ndarray:
    """Which frequencies ``omega`` (rad/s) a colocated rate feedback destabilizes, by the lag rule.

    A lag ``phi`` of the chain (:func:`phase_lag_deg`) turns the damping force ``-D v`` into
    ``-D v cos(phi)`` plus a stiffness-like part, so a lightly damped mode loses damping to
    the feedback where ``cos(phi) < 0``. Returns a boolean array; an estimate, to be compared
    with the eigenvalues of the sampled loop (:func:`loop`).
    """
    return np.cos(np.radians(phase_lag_deg(scenario, omega, dt, delay_steps, corners_hz))) < 0


# ---------------------------------------------------------------- the tables and sweeps of chapter 4


def controllers_table(scenario: Scenario, drf_source: str = "model") -> pd.DataFrame:
    """The three PC-1000 programs of :func:`pc1000` (Eq. 37), one row each.

    Columns ``design``, ``law`` (the program), ``rate`` (samples/s), ``inputs``, ``outputs``,
    ``states`` (channels and state slots in use) and ``nonzero`` (non-zero entries of the 48 x
    48 matrix).
    """
    rows = []
    for d in DIGITAL_DESIGNS:
        pc = pc1000(scenario, d, drf_source=drf_source)
        rows.append((d.label, pc.info.get("law", "custom"), pc.rate_hz, pc.n_inputs, pc.n_outputs, pc.n_states,
                     int(np.count_nonzero(pc.matrix))))
    return pd.DataFrame(rows, columns=["design", "law", "rate", "inputs", "outputs", "states", "nonzero"])


def drf_gain_table(scenario: Scenario) -> pd.DataFrame:
    """The DRF gains written into ``F11`` (this book's optimum) beside the published Table 1.

    One row per design and actuator (grid points 5, 7, 9); columns ``design``, ``actuator``
    (grid point), ``book 5``, ``book 7``, ``book 9`` (the book's ``D``, lb-s/in., by sensor
    grid point) and ``Table 1 5``, ``Table 1 7``, ``Table 1 9``.
    """
    points = [int(p[1:]) for p in PAIRS]
    rows = []
    for d in DRF_DESIGNS:
        book, pub = drf.gain(scenario, d, "model"), paper.table1(d.label)
        for i, g in enumerate(points):
            rows.append((d.label, g, *book[i], *pub[i]))
    cols = ["design", "actuator"] + [f"book {g}" for g in points] + [f"Table 1 {g}" for g in points]
    return pd.DataFrame(rows, columns=cols)


def gain_norm_ratio(scenario: Scenario, design: Design | str) -> float:
    """``||D_book||_2 / ||D_Table 1||_2``: the largest singular value of this book's DRF gain
    over that of the published one (Table 1)."""
    if design not in DRF_DESIGNS:
        raise ValueError(f"design must be 'MFDRF' or 'LQDRF', got {design!r}.")
    design = Design(design)
    return float(np.linalg.norm(drf.gain(scenario, design, "model"), 2) / np.linalg.norm(paper.table1(design.label), 2))


def series_matrices(scenario: Scenario) -> dict:
    """The two matrices whose exponential chapter 4 needs, in 1/s: the LQG controller matrix
    ``A~_R = A_R - B_R F_R - K_R C_R`` (Eq. 41) and the full structure's ``A`` (Eq. 3)."""
    return {"controller A~_R (Eq. 41)": lqg_controller(scenario).controller.A / TIME_UNIT_CS,
            "structure A (Eq. 3)": lab.models(scenario).full.in_time_unit(1.0).A}


def series_errors(scenario: Scenario, dt_values: ArrayLike, n_terms: int | None = None) -> dict:
    """Error of the truncated series for ``e^{A dt}`` (Eqs. 39-40) against the step, for
    both :func:`series_matrices`: label -> :class:`ssclib.digital.series.SeriesError`
    (:func:`ssclib.digital.series.series_error`; ``n_terms`` default the paper's 15)."""
    n = scenario.series_terms if n_terms is None else n_terms
    return {k: series_error(A, dt_values, n) for k, A in series_matrices(scenario).items()}


def series_term_norms(scenario: Scenario, dt: float, n_terms: int = 40, matrix: str = "structure") -> np.ndarray:
    """1-norms of the terms ``(A dt)^k / k!``, ``k = 0 .. n_terms - 1``, of the exponential
    series (the paper's evaluation of Eqs. 39-40), for the structure's ``A`` or the
    controller's ``A~_R`` (``matrix='structure'`` or ``'controller'``; ``dt`` in s).

    The terms grow while ``k`` is below about ``||A dt||`` and fall only after it: a fixed
    number of terms fails once the step is large.
    """
    dt = check_positive(dt, "time step dt (s)")
    if matrix not in ("structure", "controller"):
        raise ValueError(f"matrix must be 'structure' or 'controller', got {matrix!r}.")
    if isinstance(n_terms, (bool, np.bool_)) or int(n_terms) != n_terms or n_terms < 1:
        raise ValueError(f"n_terms must be a whole number >= 1, got {n_terms!r}.")
    A = series_matrices(scenario)["structure A (Eq. 3)" if matrix == "structure" else "controller A~_R (Eq. 41)"]
    Adt = A * dt
    term, norms = np.eye(Adt.shape[0]), [1.0]
    for k in range(1, int(n_terms)):
        term = term @ Adt / k
        norms.append(float(np.linalg.norm(term, 1)))
    return np.array(norms)


def pole_check_table(scenario: Scenario, cap_digits: float = 10.0) -> pd.DataFrame:
    """The paper's check of Eq. (42) as a table: one row per controller pole with ``Im >= 0``.

    Columns ``continuous RP``, ``continuous IP`` (the eigenvalues of ``A~_R``, 1/s, rad/s),
    ``discrete RP``, ``discrete IP`` (the eigenvalues of ``F22`` mapped by ``s = ln z / dt``)
    and ``digits RP``, ``digits IP``: agreeing significant digits, whole digits, capped at
    ``cap_digits`` (beyond about 10 the agreement of two doubles is rounding noise).
    """
    chk = pole_check(scenario)
    up = chk.continuous.imag >= 0
    cap = float(cap_digits)
    return pd.DataFrame({
        "continuous RP": chk.continuous.real[up], "continuous IP": chk.continuous.imag[up],
        "discrete RP": chk.discrete_s.real[up], "discrete IP": chk.discrete_s.imag[up],
        "digits RP": np.minimum(np.floor(chk.digits_real[up]), cap),
        "digits IP": np.minimum(np.floor(chk.digits_imag[up]), cap),
    })


def ideal_lqg_table(scenario: Scenario) -> pd.DataFrame:
    """Modes 1-6 of the LQG controller at the paper's 0.001 s closed around the exact
    zero-order-hold model of the structure (no delay, no filters) against the continuous
    reduced LQG (Eq. 21) and Table 4.

    Columns ``mode``, ``paper RP`` (Table 4), ``continuous RP``, ``sampled RP`` (1/s),
    ``continuous IP``, ``sampled IP`` (rad/s), ``vs continuous %`` and ``vs paper %``
    (the sampled real part against each).
    """
    n6 = scenario.n_modelled
    ideal = loop(scenario, Design.LQG, delay_steps=0.0, sensor_fc_hz=None, output_fc_hz=None)
    cont = continuous_roots(scenario, Design.LQG)
    pub = published.table(4, wide=True)["LQG RP"].to_numpy(float)[:n6]
    df = pd.DataFrame({"mode": np.arange(1, n6 + 1), "paper RP": pub, "continuous RP": cont.real[:n6],
                       "sampled RP": ideal.roots.real[:n6], "continuous IP": cont.imag[:n6],
                       "sampled IP": ideal.roots.imag[:n6]})
    df["vs continuous %"] = 100 * (df["sampled RP"] / df["continuous RP"] - 1)
    df["vs paper %"] = 100 * (df["sampled RP"] / df["paper RP"] - 1)
    return df


def roots_wide(scenario: Scenario, design: Design | str, drf_source: str = "model") -> pd.DataFrame:
    """:func:`roots_table` of one law as one row per mode: ``mode``, ``paper`` (Table 4),
    ``continuous`` and one column per configuration of :func:`cases` (real parts, 1/s)."""
    label = check_digital_design(design).label
    t = roots_table(scenario, drf_source=drf_source).query("design == @label")
    wide = t.pivot_table(index="mode", columns="case", values="model")[["continuous", *cases(scenario)]]
    wide.insert(0, "paper", t.query("case == 'continuous'").set_index("mode")["paper"])
    wide.columns.name = None
    return wide.reset_index()


def unstable_modes(scenario: Scenario, drf_source: str = "model") -> pd.DataFrame:
    """The structural modes whose root has a real part >= 0, per law and configuration.

    Index ``design``; columns ``continuous`` and the keys of :func:`cases`; each entry a
    tuple of mode numbers (empty: every mode stable). Modes 7-19 undamped, as in the paper's
    analysis.
    """
    t = roots_table(scenario, drf_source=drf_source)
    columns = ["continuous", *cases(scenario)]
    labels = [d.label for d in DIGITAL_DESIGNS]
    out = pd.DataFrame(index=pd.Index(labels, name="design"), columns=columns, dtype=object)
    for d in labels:
        for c in columns:
            r = t.query("design == @d and case == @c")
            out.loc[d, c] = tuple(int(m) for m in r.loc[r["model"] >= 0, "mode"])
    return out


def lag_table(scenario: Scenario, dt: float | None = None, delay_steps: float | None = None) -> pd.DataFrame:
    """Phase lag of the digital chain at each mode's natural frequency (:func:`phase_lag_deg`).

    Columns ``mode``, ``frequency`` (Hz), ``lag delay`` (delay and hold, degrees), ``lag
    filters`` (with the scenario's sensor and output filters, degrees) and ``rule`` (the lag
    rule with the filters, :func:`rate_feedback_destabilized`: ``'feeds'`` where the lag lies
    between 90 and 270 degrees after whole turns, ``'damps'`` elsewhere). ``dt`` defaults
    to the DRF laws' period.
    """
    dt = _paper_dt(scenario, Design.MFDRF) if dt is None else check_positive(dt, "sampling period dt (s)")
    omega = lab.models(scenario).modes.omega
    corners = (scenario.sensor_filter_hz, scenario.output_filter_hz)
    feeds = rate_feedback_destabilized(scenario, omega, dt, delay_steps, corners)
    return pd.DataFrame({"mode": np.arange(1, omega.size + 1), "frequency": omega / (2 * np.pi),
                         "lag delay": phase_lag_deg(scenario, omega, dt, delay_steps),
                         "lag filters": phase_lag_deg(scenario, omega, dt, delay_steps, corners),
                         "rule": np.where(feeds, "feeds", "damps")})


def lag_rule_check(scenario: Scenario, drf_source: str = "model") -> pd.DataFrame:
    """The lag rule against the eigenvalues of the sampled DRF loops, per configuration.

    One row per key of :func:`cases`: ``case``, ``lag rule`` (modes the rule says the rate
    feedback destabilizes), ``MFDRF``, ``LQDRF`` (unstable modes of the sampled loops, at
    the DRF rate) and ``agree`` (both loops lose exactly the modes the rule names).
    """
    step = dt(scenario, Design.MFDRF)
    omega = lab.models(scenario).modes.omega
    unst = unstable_modes(scenario, drf_source)
    rows = []
    for c, (steps, fs, fo) in cases(scenario).items():
        hit = rate_feedback_destabilized(scenario, omega, step, steps, [f for f in (fs, fo) if f is not None])
        rule = tuple(int(m) for m in np.flatnonzero(hit) + 1)
        lost = {d: unst.loc[d.label, c] for d in DRF_DESIGNS}
        rows.append((c, rule, lost[Design.MFDRF], lost[Design.LQDRF], all(rule == u for u in lost.values())))
    return pd.DataFrame(rows, columns=["case", "lag rule", "MFDRF", "LQDRF", "agree"])


def stabilizing_damping_table(scenario: Scenario, drf_source: str = "model", xtol: float = 1e-7) -> pd.DataFrame:
    """Smallest damping ratio of modes 7-19 for a stable loop, per law and configuration.

    Index ``design``; columns ``continuous`` (0 for the DRF laws, whose continuous loop is
    stable for any ``D > 0``; :func:`ssclib.study.lq.stabilizing_higher_mode_damping` for LQG)
    and the keys of :func:`cases` (:func:`stabilizing_higher_mode_damping`).
    """
    rows = []
    for d in DIGITAL_DESIGNS:
        row = {"design": d.label,
               "continuous": lq.stabilizing_higher_mode_damping(scenario, d) if d is Design.LQG else 0.0}
        for c, (steps, fs, fo) in cases(scenario).items():
            row[c] = stabilizing_higher_mode_damping(scenario, d, delay_steps=steps, sensor_fc_hz=fs,
                                                     output_fc_hz=fo, drf_source=drf_source, xtol=xtol)
        rows.append(row)
    return pd.DataFrame(rows).set_index("design")


def last_modes_to_stabilize(scenario: Scenario, design: Design | str, drf_source: str = "model",
                            fraction: float = 0.98) -> tuple:
    """The modes still unstable at ``fraction`` of the stabilizing higher-mode damping of the
    loop with delay and filters: the last to become stable as the damping grows."""
    if not 0 < fraction < 1:
        raise ValueError(f"fraction must lie between 0 and 1, got {fraction!r}.")
    z = stabilizing_higher_mode_damping(scenario, design, drf_source=drf_source)
    return loop(scenario, design, higher_modes=fraction * z, drf_source=drf_source).unstable_modes


def drf_source_comparison(scenario: Scenario, xtol: float = 1e-7) -> pd.DataFrame:
    """The DRF loops with delay and filters, for this book's gains and the published ones.

    One row per design and source: ``design``, ``D`` (``'model'`` or ``'paper'``),
    ``unstable`` (tuple of modes), ``change`` (largest change of the real parts of modes 1-6
    against the continuous loop, %) and ``damping needed`` (the stabilizing higher-mode
    damping ratio).
    """
    n6 = scenario.n_modelled
    rows = []
    for d in DRF_DESIGNS:
        for src in ("model", "paper"):
            r, c = loop(scenario, d, drf_source=src), continuous_roots(scenario, d, src)
            rows.append((d.label, src, r.unstable_modes,
                         float(np.abs(100 * (r.roots.real[:n6] / c.real[:n6] - 1)).max()),
                         stabilizing_higher_mode_damping(scenario, d, drf_source=src, xtol=xtol)))
    return pd.DataFrame(rows, columns=["design", "D", "unstable", "change", "damping needed"])


def _decay_percent(scenario: Scenario, table: pd.DataFrame, key: str, drf_source: str) -> pd.DataFrame:
    t = table[table["mode"] <= scenario.n_modelled].copy()
    cont = {d: continuous_roots(scenario, d, drf_source).real for d in t["design"].unique()}
    t["continuous"] = [cont[d][m - 1] for d, m in zip(t["design"], t["mode"])]
    t["percent"] = 100 * t["real"] / t["continuous"]
    return t[[key, "design", "mode", "real", "continuous", "percent"]].reset_index(drop=True)


def sensor_filter_decay(scenario: Scenario, fc_values: ArrayLike, drf_source: str = "model") -> pd.DataFrame:
    """Decay rates of modes 1-6 against the sensor filter corner, as a share of the continuous
    loop's.

    Long table ``fc`` (Hz), ``design``, ``mode``, ``real`` (real part with the 1.35 dt delay
    and the output filters, 1/s), ``continuous`` (1/s) and ``percent`` (``100 real /
    continuous``: 100 is the continuous design, 0 the stability limit), from
    :func:`sensor_filter_sensitivity`.
    """
    return _decay_percent(scenario, sensor_filter_sensitivity(scenario, fc_values, drf_source=drf_source), "fc",
                          drf_source)


def sampling_rate_decay(scenario: Scenario, rates_hz: ArrayLike, drf_source: str = "model") -> pd.DataFrame:
    """Decay rates of modes 1-6 against the sampling rate, as a share of the continuous loop's.

    Long table ``rate`` (samples/s), ``design``, ``mode``, ``real`` (1/s, delay of 1.35
    periods and the filters; LQG rediscretized at each rate), ``continuous`` and
    ``percent``, from :func:`sampling_rate_sweep`.
    """
    return _decay_percent(scenario, sampling_rate_sweep(scenario, rates_hz, drf_source=drf_source), "rate",
                          drf_source)


def stabilizing_damping_vs_sensor_filter(scenario: Scenario, fc_values: ArrayLike, drf_source: str = "model",
                                         xtol: float = 1e-7) -> pd.DataFrame:
    """:func:`stabilizing_higher_mode_damping` (delay and output filters) against the sensor
    filter corner: index ``fc`` (Hz), one column per law."""
    fcs = [check_positive(f, "sensor filter corner (Hz)") for f in np.atleast_1d(fc_values)]
    return pd.DataFrame({d.label: [stabilizing_higher_mode_damping(scenario, d, sensor_fc_hz=f, drf_source=drf_source,
                                                                   xtol=xtol) for f in fcs]
                         for d in DIGITAL_DESIGNS}, index=pd.Index(fcs, name="fc"))


def aliased_modes(scenario: Scenario, rates_hz: ArrayLike) -> pd.DataFrame:
    """Modes whose natural frequency lies above the Nyquist frequency ``pi * rate``.

    Columns ``rate`` (samples/s), ``nyquist`` (rad/s) and ``modes`` (tuple of mode numbers).
    """
    omega = lab.models(scenario).modes.omega
    rows = []
    for r in np.atleast_1d(rates_hz):
        r = check_positive(r, "sampling rate (samples/s)")
        rows.append((r, np.pi * r, tuple(int(m) for m in np.flatnonzero(omega > np.pi * r) + 1)))
    return pd.DataFrame(rows, columns=["rate", "nyquist", "modes"])


def aliasing_table(scenario: Scenario, modes: Sequence[int] = (17, 18, 19), drf_source: str = "model") -> pd.DataFrame:
    """The top modes at the LQG's rate (``lqg_dt``), with delay and filters.

    Columns ``mode``, ``open loop`` (natural frequency, rad/s), ``apparent`` (the frequency
    the samples show, rad/s: folded for a mode above the Nyquist frequency), ``aliased``,
    ``LQG continuous``, ``LQG sampled``, ``MFDRF continuous`` and ``MFDRF sampled`` (real
    parts, 1/s; MFDRF run at the LQG's rate, which the paper did not do).
    """
    idx = np.asarray(modes, int) - 1
    m = lab.models(scenario)
    n = m.structure.n
    if idx.size == 0 or idx.min() < 0 or idx.max() >= n:
        raise ValueError(f"modes must be mode numbers between 1 and {n}, got {modes!r}.")
    lqg = loop(scenario, Design.LQG)
    mf = loop(scenario, Design.MFDRF, dt=scenario.lqg_dt, drf_source=drf_source)
    return pd.DataFrame({
        "mode": idx + 1, "open loop": m.modes.omega[idx],
        "apparent": np.abs(lqg.apparent.imag[idx]), "aliased": lqg.aliased[idx],
        "LQG continuous": continuous_roots(scenario, Design.LQG).real[idx], "LQG sampled": lqg.roots.real[idx],
        "MFDRF continuous": continuous_roots(scenario, Design.MFDRF, drf_source).real[idx],
        "MFDRF sampled": mf.roots.real[idx]})


def migration_stages(scenario: Scenario, design: Design | str, drf_source: str = "model",
                     stages: Sequence[str] = ("continuous", "ideal", "delay", "delay + filters")
                     ) -> dict[str, np.ndarray]:
    """The root of every mode (complex, 1/s) at successive stages of the implementation, from
    :func:`roots_table`: ``{stage: array of 19 roots}`` for ``'continuous'`` and keys of
    :func:`cases` (for :func:`ssclib.plots.plot_root_migration`)."""
    label = check_digital_design(design).label
    known = cases(scenario)
    unknown = [c for c in stages if c != "continuous" and c not in known]
    if unknown:
        raise ValueError(f"stages must be 'continuous' or keys of cases {list(known)}, got {unknown}.")
    t = roots_table(scenario, drf_source=drf_source).query("design == @label")
    out = {}
    for c in stages:
        r = t[t["case"] == c].sort_values("mode")
        out[c] = (r["model"] + 1j * r["imag"]).to_numpy()
    return out


def lqg_controller_gain(scenario: Scenario, omega: ArrayLike) -> np.ndarray:
    """Largest singular value of the continuous reduced LQG controller's frequency response,
    lb per in./s, at ``omega`` (rad/s): ``sigma_max(F_R (j omega I - A~_R)^-1 K_R)`` (Eqs. 11-12,
    41), the force the controller commands per unit sensor velocity at that frequency."""
    w = np.atleast_1d(np.asarray(omega, dtype=float))
    if not np.all(np.isfinite(w)) or np.any(w < 0):
        raise ValueError(f"omega must be finite frequencies >= 0 in rad/s, got {omega!r}.")
    c = lqg_controller(scenario).controller  # cs units: y in in./cs, u in lb
    eye = np.eye(c.A.shape[0])
    out = [np.linalg.svd(c.C @ np.linalg.solve(1j * wi * TIME_UNIT_CS * eye - c.A, c.B) + c.D,
                         compute_uv=False)[0] * TIME_UNIT_CS for wi in w]
    return np.array(out)
