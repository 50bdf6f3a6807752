"""The virtual laboratory of chapter 5: the simulated frequency-response measurements (Secs. IV-V).

The full structure under the emulated PC-1000 and the paper's signal chain (:func:`lab`),
the continuous theory of the closed loops (:func:`dfrf_theory`), the simulated
single-period and averaged ``H1`` measurements, the features of Fig. 5 and the acceptance
criteria of the reconstruction, and the stability of the virtual lab against the damping of
modes 7-19. Each result is a function of the scenario (``vlab.lab(scenario, Design.MFDRF)``).

Settings from the scenario: ``vlab_higher_mode_damping``, ``vlab_probes``,
``vlab_excitation``, ``vlab_resolution_hz``, ``vlab_band_hz``, ``vlab_excitation_rms``,
``vlab_probe_noise_rms``, ``vlab_seed``, ``vlab_h1_averages``, ``vlab_h1_overlap``,
``vlab_feature_step_hz``, ``vlab_drf_source``, the ``fig5_*`` bands and limits, and the
signal chain of chapter 4 (``sensor_amplifier``, ``sensor_filter_hz``, ``output_filter_hz``,
``pc1000_delay_steps``).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike
from scipy.optimize import brentq

from ..laws._validate import check_seed
from ..laws.ratefb import closed_loop_matrix
from ..core._checks import (
    as_vector,
    check_choice,
    check_count,
    check_nonnegative,
    check_positive,
    check_real,
    readonly,
)
from ..core.statespace import TIME_UNIT_CS
from ..experiment.frf import Bands, frf_error, frf_theory, peak_features
from ..experiment.simulate import MAX_RECORD_SAMPLES
from ..experiment.vlab import (
    SignalChain,
    VirtualLab,
    dfrf_h1_averaged,
    dfrf_single_period,
    virtual_lab,
)
from ..model import paper
from ..model.lab import PAIRS
from . import digital, drf, lq, published
from . import lab as study_lab
from .cache import cached
from .designs import DIGITAL_DESIGNS, VLAB_DESIGNS, Design, check_design, labels
from .lab import check_higher_modes
from .scenario import Scenario

__all__ = ["TheoryLoop", "VlabMeasurement", "chain", "lab", "theory_loop", "dfrf_theory", "dfrf_features",
           "measurement", "feature_comparison", "fig5_table", "fig5_criteria", "stability_sweep",
           "free_response", "damping_multiples", "stability_by_damping", "fig5_by_damping",
           "stability_thresholds", "estimator_errors", "settling_errors"]

@dataclass(frozen=True)
class TheoryLoop:
    """A continuous closed loop from the excitation (lb) to the probes (in.), in ``time_unit``.

    ``A``, ``B`` (the column of the excited actuator), ``C`` (probe displacement rows); a system
    :func:`ssclib.experiment.frf.frf_theory` takes as it is.
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    time_unit: float

    def __post_init__(self):
        for name in "ABC":
            object.__setattr__(self, name, readonly(getattr(self, name)))


@dataclass(frozen=True)
class VlabMeasurement:
    """A simulated DFRF measurement beside the theory, at the measured frequencies.

    Attributes
    ----------
    design, method : str
        Law, and ``'single'`` (the paper's single period) or ``'h1'`` (averaged ``H1``).
    f : ndarray
        Frequencies, Hz.
    H : ndarray, complex, shape (n_freq, 3)
        Estimated DFRFs at grid points 4, 6, 8 (in./lb).
    coherence : ndarray or None
        Ordinary coherence (``'h1'`` only).
    theory : ndarray, complex
        Continuous full-order theory (:func:`dfrf_theory`) at ``f``.
    exact : ndarray, complex
        Exact DFRF of the virtual lab (:meth:`ssclib.experiment.vlab.VirtualLab.frf`) at ``f``:
        what a noise-free, perfectly settled measurement gives.
    higher_modes : float
    seconds : float
        Simulated time, s.
    """

    design: str
    method: str
    f: np.ndarray
    H: np.ndarray
    coherence: np.ndarray | None
    theory: np.ndarray
    exact: np.ndarray
    higher_modes: float
    seconds: float

    def __post_init__(self):
        for name in ("f", "H", "coherence", "theory", "exact"):
            object.__setattr__(self, name, readonly(getattr(self, name)))

    def error(self, reference: str = "theory") -> np.ndarray:
        """Relative complex error per bin of the estimate against ``'theory'`` or ``'exact'``."""
        check_choice(reference, "reference", ("theory", "exact"))
        ref = {"theory": self.theory, "exact": self.exact}[reference]
        return frf_error(self.H, ref)


def _probe_index(scenario: Scenario, probe: str) -> int:
    """The column of ``probe`` among the scenario's probes; ``KeyError`` naming them otherwise."""
    probes = scenario.vlab_probes
    if probe not in probes:
        raise KeyError(f"probe must be one of {probes}, got {probe!r}.")
    return probes.index(probe)


def _defaults(scenario, higher_modes, drf_source):
    sc = scenario
    if drf_source is not None:
        check_choice(drf_source, "drf_source", ("model", "paper"))
    return (sc.vlab_higher_mode_damping if higher_modes is None else check_higher_modes(higher_modes),
            sc.vlab_drf_source if drf_source is None else drf_source)


def _scenario_chain(scenario):
    amp = scenario.sensor_amplifier
    return SignalChain(sensor_amplifier=amp, sensor_calibration=1.0 / amp, current_amplifier=1.0,
                       sensor_filter_hz=scenario.sensor_filter_hz, output_filter_hz=scenario.output_filter_hz,
                       delay_steps=scenario.pc1000_delay_steps, excitation_entry="analog")


def chain(scenario: Scenario, **changes: object) -> SignalChain:
    """The paper's signal chain (Sec. IV) as a :class:`ssclib.experiment.vlab.SignalChain`.

    Sensor amplifier 6, sensor RC corner and output smoothing of the scenario, delay 1.35
    sampling periods; calibrated gains (``sensor_calibration = 1/6``,
    ``current_amplifier = 1``). Keyword arguments change fields (checked:
    :meth:`ssclib.experiment.vlab.SignalChain.checked`).

    Examples
    --------
    >>> from ssclib.study import Scenario, vlab
    >>> c = vlab.chain(Scenario(), delay_steps=0.85)
    >>> c.sensor_amplifier, c.delay_steps, c.output_filter_hz
    (6.0, 0.85, 200.0)
    """
    out = _scenario_chain(scenario)._replace(**changes)
    out.checked()
    return out


def _excitation_index(scenario):
    return list(PAIRS).index(scenario.vlab_excitation)


def lab(scenario: Scenario, design: str, higher_modes: float | None = None, chain: SignalChain | None = None,
        drf_source: str | None = None, dt: float | None = None) -> VirtualLab:
    """The virtual laboratory for one law: the full structure under the emulated PC-1000.

    The 19-DOF structure (modes 1-6 with the measured damping of Table 4, modes 7-19 with
    ``higher_modes``, default the scenario's), the chain of :func:`chain` (or ``chain``), the
    controller of :func:`ssclib.study.digital.pc1000` (the open loop: a PC-1000 with a zero matrix at
    2000 samples/s), probes at grid points 4, 6, 8 and the excitation added to the command
    of the actuator at grid point 9 (:func:`ssclib.experiment.vlab.virtual_lab`).
    """
    design = check_design(design, VLAB_DESIGNS)
    higher_modes, drf_source = _defaults(scenario, higher_modes, drf_source)
    p = study_lab.models(scenario, higher_modes).full.in_time_unit(1.0)
    Cd = p.displacement_rows(scenario.vlab_probes)
    if chain is None:
        chain = _scenario_chain(scenario)
    elif not isinstance(chain, SignalChain):
        raise TypeError(f"chain must be an ssclib.experiment.SignalChain (or None), got {type(chain).__name__}.")
    else:
        chain.checked()
    if design is Design.OPEN_LOOP:
        dt = 1.0 / scenario.drf_rate_hz if dt is None else check_positive(dt, "sampling period dt (s)")
        nu, ny = p.B.shape[1], p.C.shape[0]
        ctrl = (np.zeros((nu, ny)), np.zeros((nu, 0)), np.zeros((0, ny)), np.zeros((0, 0)))
    else:
        dt = digital.dt(scenario, design) if dt is None else check_positive(dt, "sampling period dt (s)")
        ctrl = digital.pc1000(scenario, design, dt=dt, drf_source=drf_source)
    return virtual_lab(p, Cd, ctrl, dt, _excitation_index(scenario), chain=chain,
                       probe_labels=scenario.vlab_probes)


def theory_loop(scenario: Scenario, design: str, higher_modes: float | None = None,
                drf_source: str | None = None) -> TheoryLoop:
    """Continuous full-order closed loop from the excitation (lb) to the probes (in.).

    Open loop: the plant; DRF: ``A - B D C`` (Eq. 31); LQG: ``A_E`` of Eq. (21), the full
    plant with the reduced-model observer controller. All in the design unit cs.
    """
    design = check_design(design, VLAB_DESIGNS)
    higher_modes, drf_source = _defaults(scenario, higher_modes, drf_source)
    p = study_lab.models(scenario, higher_modes).full
    k = _excitation_index(scenario)
    Cd = p.displacement_rows(scenario.vlab_probes)
    if design is Design.OPEN_LOOP:
        A = p.A
    elif design is Design.LQG:
        A = lq.loop(scenario, Design.LQG, higher_modes).A_cl
    else:
        A = closed_loop_matrix(p, drf.gain(scenario, design, drf_source))
    extra = A.shape[0] - p.A.shape[0]
    B = np.vstack([p.B[:, [k]], np.zeros((extra, 1))])
    C = np.hstack([Cd, np.zeros((Cd.shape[0], extra))])
    return TheoryLoop(A, B, C, TIME_UNIT_CS)


def dfrf_theory(scenario: Scenario, design: str, freqs_hz: ArrayLike, higher_modes: float | None = None,
                drf_source: str | None = None) -> np.ndarray:
    """Theoretical DFRFs (in./lb) at grid points 4, 6, 8 due to excitation at 9: ``(n_freq, 3)``."""
    return frf_theory(theory_loop(scenario, design, higher_modes, drf_source), freqs_hz)[:, :, 0]


def dfrf_features(scenario: Scenario, f: ArrayLike, H: ArrayLike, bands: Bands | None = None) -> pd.DataFrame:
    """Peaks and antiresonance of one DFRF (:func:`ssclib.experiment.frf.peak_features`, bands
    of the scenario by default): a table with columns ``feature``, ``kind``, ``frequency``
    (Hz), ``magnitude`` (in./lb)."""
    feats = peak_features(f, H, scenario.fig5_bands if bands is None else bands)
    return pd.DataFrame({"feature": [x.name for x in feats], "kind": [x.kind for x in feats],
                         "frequency": [x.frequency for x in feats],
                         "magnitude": [x.magnitude for x in feats]})


@cached
def measurement(scenario: Scenario, design: str, method: str = "single", seed: int | None = None,
                higher_modes: float | None = None, drf_source: str | None = None,
                probe_noise_rms: float | None = None, rms: float | None = None,
                n_averages: int | None = None, settle_periods: int | None = None,
                chain: SignalChain | None = None,
                progress: bool | Callable[[float], None] | None = None) -> VlabMeasurement:
    """Simulate the DFRF measurement of one law in the virtual lab (every default from the
    scenario).

    ``method='single'``: :func:`ssclib.experiment.vlab.dfrf_single_period` (one period of
    periodic random excitation at 0.0840 Hz resolution, no window, no averaging; started in
    the periodic steady state unless ``settle_periods`` is given). ``method='h1'``:
    :func:`ssclib.experiment.vlab.dfrf_h1_averaged` (Gaussian noise, Hann window,
    ``n_averages`` segments with ``vlab_h1_overlap`` overlap, same resolution).
    """
    design = check_design(design, VLAB_DESIGNS)
    check_choice(method, "method", ("single", "h1"))
    sc = scenario
    higher_modes, drf_source = _defaults(scenario, higher_modes, drf_source)
    seed = sc.vlab_seed if seed is None else check_seed(seed)
    probe_noise_rms = sc.vlab_probe_noise_rms if probe_noise_rms is None else check_nonnegative(
        probe_noise_rms, "probe_noise_rms (in.)")
    rms = sc.vlab_excitation_rms if rms is None else check_positive(rms, "rms (lb)")
    n_averages = sc.vlab_h1_averages if n_averages is None else check_count(n_averages, "n_averages", 1)
    if settle_periods is not None:
        check_count(settle_periods, "settle_periods")
    vl = lab(scenario, design, higher_modes, chain, drf_source)
    if method == "single":
        f, H, rec = dfrf_single_period(vl, sc.vlab_resolution_hz, sc.vlab_band_hz, rms, seed, probe_noise_rms,
                                       settle_periods=settle_periods, progress=progress)
        coh = None
    elif method == "h1":
        f, H, coh, rec = dfrf_h1_averaged(vl, sc.vlab_resolution_hz, sc.vlab_band_hz, rms, seed, n_averages,
                                          probe_noise_rms, overlap=sc.vlab_h1_overlap, progress=progress)
    else:
        raise ValueError(f"method must be 'single' or 'h1', got {method!r}.")
    theory = dfrf_theory(scenario, design, f, higher_modes, drf_source)
    return VlabMeasurement(design.label, method, f, H, coh, theory, vl.frf(f), float(higher_modes),
                           float(rec.t.size / vl.fs))


def feature_comparison(scenario: Scenario, design: str = Design.MFDRF, probe: str = "w6", method: str = "single",
                       drf_source: str | None = None, f_step: float | None = None,
                       **kw: object) -> pd.DataFrame:
    """The Fig. 5 features of one DFRF: continuous theory, exact virtual lab and measurement.

    Columns ``feature``, ``kind``, then frequency (Hz) and magnitude (in./lb) of the theory on
    a fine grid (``f_step``, default the scenario's), of the virtual lab's exact DFRF on the
    same grid, and of the simulated measurement (on its 0.0840 Hz grid), and the magnitude
    errors of the measurement against theory and against the exact DFRF (%).
    """
    sc = scenario
    j = _probe_index(scenario, probe)
    _, drf_source = _defaults(scenario, None, drf_source)
    f_step = sc.vlab_feature_step_hz if f_step is None else check_positive(f_step, "f_step (Hz)")
    meas = measurement(scenario, design, method, drf_source=drf_source, **kw)
    lo, hi = sc.vlab_band_hz
    fine = np.arange(lo, hi, f_step)
    th = dfrf_features(scenario, fine, dfrf_theory(scenario, design, fine, meas.higher_modes, drf_source)[:, j])
    vl = lab(scenario, design, meas.higher_modes, kw.get("chain"), drf_source)
    ex = dfrf_features(scenario, fine, vl.frf(fine)[:, j])
    ms = dfrf_features(scenario, meas.f, meas.H[:, j])
    out = th[["feature", "kind"]].copy()
    out["theory f"], out["theory |H|"] = th["frequency"], th["magnitude"]
    out["lab exact f"], out["lab exact |H|"] = ex["frequency"], ex["magnitude"]
    out["measured f"], out["measured |H|"] = ms["frequency"], ms["magnitude"]
    out["measured vs theory %"] = 100 * (out["measured |H|"] / out["theory |H|"] - 1)
    out["measured vs exact %"] = 100 * (out["measured |H|"] / out["lab exact |H|"] - 1)
    return out


def fig5_table(scenario: Scenario, drf_source: str | None = None) -> pd.DataFrame:
    """The values quoted for Fig. 5 (MFDRF, response at grid point 6, excitation at 9).

    Tidy table ``feature``, ``quantity``, ``paper``, ``model``, ``unit``, ``error %``: the
    frequency and the theory magnitude from the continuous full-order theory, the experiment
    magnitude from the virtual lab's single-period measurement (:func:`feature_comparison`).
    """
    comp = feature_comparison(scenario, Design.MFDRF, "w6", "single", drf_source).set_index("feature")
    pub = published.fig5()
    col = {"frequency": "theory f", "theory magnitude": "theory |H|", "experiment magnitude": "measured |H|"}
    model = [float(comp.loc[r.feature, col[r.quantity]]) for r in pub.itertuples()]
    out = pub[["feature", "quantity", "paper"]].copy()
    out["model"] = model
    out["unit"] = pub["unit"]
    out["error %"] = 100.0 * (out["model"] / out["paper"] - 1.0)
    return out


def fig5_criteria(scenario: Scenario, drf_source: str | None = None) -> pd.DataFrame:
    """The acceptance criteria of the reconstruction at the four Fig. 5 features.

    Per feature (MFDRF, grid point 6, excitation at 9): ``frequency error %`` (theory against
    the paper, limit ``fig5_frequency_tol``), ``theory ratio`` (the larger of model/paper and
    paper/model of the theory magnitude, limit ``fig5_theory_tol``), ``measured vs theory
    %`` (the simulated measurement against this project's theory, limit
    ``fig5_measurement_tol``), and ``pass`` (all three within their limits).
    """
    sc = scenario
    t = fig5_table(scenario, drf_source)
    comp = feature_comparison(scenario, Design.MFDRF, "w6", "single", drf_source).set_index("feature")

    def get(quantity, col):
        return t[t["quantity"] == quantity].set_index("feature")[col]

    out = pd.DataFrame({"frequency error %": 100.0 * (get("frequency", "model") / get("frequency", "paper") - 1)})
    r = get("theory magnitude", "model") / get("theory magnitude", "paper")
    out["theory ratio"] = np.maximum(r, 1.0 / r)
    limits = dict(sc.fig5_theory_tol)
    out["theory ratio limit"] = [limits[f] for f in out.index]
    out["measured vs theory %"] = comp.loc[out.index, "measured vs theory %"]
    out["pass"] = ((out["frequency error %"].abs() <= 100 * sc.fig5_frequency_tol)
                   & (out["theory ratio"] <= out["theory ratio limit"])
                   & (out["measured vs theory %"].abs() <= 100 * sc.fig5_measurement_tol))
    return out.reset_index()


def stability_sweep(scenario: Scenario, zetas: ArrayLike, designs: Sequence[str] = DIGITAL_DESIGNS,
                    drf_source: str | None = None) -> pd.DataFrame:
    """Largest real part (1/s) of the virtual lab's loop and of the continuous loop against
    the damping ratio of modes 7-19.

    Long table ``higher_modes``, ``design``, ``loop`` (``'virtual lab'``: the sampled loop
    with the chain of :func:`chain`; ``'continuous'``: Eqs. 21/31), ``max real`` (1/s; the
    virtual lab's is ``ln(max |z|) / dt``) and ``stable``.
    """
    designs = digital.check_designs(designs, VLAB_DESIGNS)
    zetas = as_vector(zetas, "zetas (damping ratios of modes 7-19)", allow_empty=False)
    rows = []
    for z in zetas:
        for design in designs:
            vl = lab(scenario, design, float(z), drf_source=drf_source)
            re_lab = float(np.log(vl.spectral_radius()) / vl.dt)
            A = theory_loop(scenario, design, float(z), drf_source).A
            re_c = float(np.linalg.eigvals(A).real.max() / TIME_UNIT_CS)
            rows.append((float(z), str(design), "virtual lab", re_lab, re_lab < 0))
            rows.append((float(z), str(design), "continuous", re_c, re_c < 0))
    return pd.DataFrame(rows, columns=["higher_modes", "design", "loop", "max real", "stable"])


def free_response(scenario: Scenario, design: str = Design.LQG, higher_modes: float = 0.0, seconds: float = 20.0,
                  pulse_lb: float = 1.0, drf_source: str | None = None,
                  progress: bool | Callable[[float], None] | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Probe displacements after a one-sample force pulse at grid point 9 (in., ``(N, 3)``).

    Shows a spillover instability as a growing oscillation (or its decay with enough damping).

    Returns
    -------
    t : ndarray (N,), s
    d : ndarray (N, 3), in.
    """
    seconds = check_positive(seconds, "seconds")
    pulse_lb = check_real(pulse_lb, "pulse_lb")
    vl = lab(scenario, design, higher_modes, drf_source=drf_source)
    n = int(round(seconds * vl.fs))
    if n > MAX_RECORD_SAMPLES:
        raise ValueError(f"seconds = {seconds:g} s is {n} samples at {vl.fs:g} samples/s, more than "
                         f"MAX_RECORD_SAMPLES = {MAX_RECORD_SAMPLES:.0e}.")
    e = np.zeros(n)
    e[0] = pulse_lb
    rec = vl.run(e, progress=progress)
    return rec.t, rec.probes


# -- chapter 5: the damping of modes 7-19 as a choice, and the estimators' errors
def damping_multiples(scenario: Scenario, zeta: float) -> np.ndarray:
    """``zeta`` as multiples of the measured damping of modes 1-6 (Table 4).

    The measured damping ratios are ``-RP / |lambda|`` of the open-loop roots of Table 4
    (:func:`ssclib.model.paper.open_loop_damping`), modes 1 to ``n_modelled``; the result has
    one entry per mode.
    """
    z = float(zeta)
    if not (np.isfinite(z) and z >= 0):
        raise ValueError(f"zeta must be a finite damping ratio >= 0, got {zeta!r}.")
    return z / paper.open_loop_damping()[: scenario.n_modelled]


def stability_by_damping(scenario: Scenario, zetas: ArrayLike, designs: Sequence[str] = DIGITAL_DESIGNS,
                         drf_source: str | None = None) -> pd.DataFrame:
    """Which loops of the virtual lab are stable for candidate dampings of modes 7-19.

    One row per damping ratio: ``higher_modes``; ``least x measured`` and ``most x measured``
    (the value as multiples of the largest and of the smallest measured damping ratio of
    modes 1-6, :func:`damping_multiples`); per design the largest real part (1/s) of the
    virtual lab's sampled loop, ``ln(max |z|) / dt`` (negative: stable); and ``unstable``,
    the designs whose loop is unstable (``''`` if none).
    """
    designs = [check_design(d, VLAB_DESIGNS).label for d in designs]
    rows = []
    for z in np.atleast_1d(np.asarray(zetas, dtype=float)):
        mult = damping_multiples(scenario, z)
        row = {"higher_modes": float(z), "least x measured": float(mult.min()),
               "most x measured": float(mult.max())}
        for d in designs:
            vl = lab(scenario, d, float(z), drf_source=drf_source)
            row[d] = float(np.log(vl.spectral_radius()) / vl.dt)
        row["unstable"] = ", ".join(d for d in designs if row[d] >= 0)
        rows.append(row)
    return pd.DataFrame(rows)


def fig5_by_damping(scenario: Scenario, zetas: ArrayLike, drf_source: str | None = None) -> pd.DataFrame:
    """The Fig. 5 features (MFDRF, grid point 6) for candidate dampings of modes 7-19.

    Rows as :func:`ssclib.study.published.fig5` (``feature``, ``quantity``, ``unit``, ``paper``),
    then one column per damping ratio (named ``f"{zeta:g}"``): the frequency and the theory
    magnitude from the continuous theory (Eq. 31) with that damping, and for the experiment
    magnitude the virtual lab's exact DFRF (:meth:`ssclib.experiment.vlab.VirtualLab.frf`,
    what a noise-free settled measurement gives), located on the same fine grid
    (``vlab_feature_step_hz``); NaN where the virtual lab's loop is unstable (it has no
    steady state to measure).
    """
    sc = scenario
    j = sc.vlab_probes.index("w6")
    fine = np.arange(*sc.vlab_band_hz, sc.vlab_feature_step_hz)
    pub = published.fig5()
    out = pub[["feature", "quantity", "unit", "paper"]].copy()
    for z in np.atleast_1d(np.asarray(zetas, dtype=float)):
        th = dfrf_features(scenario, fine, dfrf_theory(scenario, Design.MFDRF, fine, float(z), drf_source)[:, j])
        th = th.set_index("feature")
        vl = lab(scenario, Design.MFDRF, float(z), drf_source=drf_source)
        ex = (dfrf_features(scenario, fine, vl.frf(fine)[:, j]).set_index("feature")
              if vl.is_stable() else None)
        col = []
        for r in pub.itertuples():
            if r.quantity == "frequency":
                col.append(float(th.loc[r.feature, "frequency"]))
            elif r.quantity == "theory magnitude":
                col.append(float(th.loc[r.feature, "magnitude"]))
            else:
                col.append(np.nan if ex is None else float(ex.loc[r.feature, "magnitude"]))
        out[f"{float(z):g}"] = col
    return out


def stability_thresholds(scenario: Scenario, designs: Sequence[str] = DIGITAL_DESIGNS, drf_source: str | None = None,
                         upper: float = 0.05, xtol: float = 1e-7) -> pd.DataFrame:
    """Smallest uniform damping ratio of modes 7-19 that stabilizes each law.

    Columns ``design``, ``continuous`` (the continuous full-order loop: Eq. 21 for LQG,
    :func:`ssclib.study.lq.stabilizing_higher_mode_damping`; Eq. 31 for the DRF laws, 0 when the loop is
    stable without damping, as ``D > 0`` guarantees for colocated rate feedback, Sec. II) and
    ``virtual lab`` (the sampled loop with the delay, the hold and the filters,
    :func:`ssclib.study.digital.stabilizing_higher_mode_damping`). A loop is stable for a damping above
    its threshold (the largest real part falls with the damping, see :func:`stability_sweep`).
    """
    _, drf_source = _defaults(scenario, None, drf_source)
    rows = []
    for d in designs:
        if d not in DIGITAL_DESIGNS:
            raise ValueError(f"design must be one of {labels(DIGITAL_DESIGNS)}, got {d!r}.")
        d = Design(d)
        if d is Design.LQG:
            cont = lq.stabilizing_higher_mode_damping(scenario, Design.LQG, upper=upper, xtol=xtol)
        else:
            def worst(z, d=d):
                return float(np.linalg.eigvals(theory_loop(scenario, d, z, drf_source).A).real.max())

            if worst(0.0) < 0:
                cont = 0.0
            elif worst(upper) >= 0:
                raise ValueError(f"{d}: the continuous loop is still unstable with higher-mode damping "
                                 f"{upper:g}; raise upper.")
            else:
                cont = float(brentq(worst, 0.0, upper, xtol=xtol))
        in_lab = digital.stabilizing_higher_mode_damping(scenario, d, drf_source=drf_source, upper=upper,
                                                         xtol=xtol)
        rows.append((str(d), float(cont), float(in_lab)))
    return pd.DataFrame(rows, columns=["design", "continuous", "virtual lab"])


def estimator_errors(scenario: Scenario, designs: Sequence[str] = VLAB_DESIGNS,
                     methods: Sequence[str] = ("single", "h1"), probe: str = "w6") -> pd.DataFrame:
    """Errors per frequency bin of the simulated measurements, one row per law and estimator.

    Columns ``law``, ``estimator`` (``'single'``: the paper's single period; ``'h1'``: averaged
    ``H1``), ``record s`` (simulated time, s), ``median vs exact %`` and ``95th pct vs exact %``
    (the relative complex error per bin against the lab's exact DFRF,
    :meth:`VlabMeasurement.error`), ``median vs theory %`` (the same against the continuous
    theory) and ``median |H| vs theory %`` (the magnitude alone against theory), at ``probe``.
    """
    j = _probe_index(scenario, probe)
    rows = []
    for d in designs:
        for method in methods:
            m = measurement(scenario, d, method)
            e_ex, e_th = m.error("exact")[:, j], m.error("theory")[:, j]
            e_mag = np.abs(np.abs(m.H[:, j]) / np.abs(m.theory[:, j]) - 1)
            rows.append((str(d), method, m.seconds, 100 * np.median(e_ex), 100 * np.percentile(e_ex, 95),
                         100 * np.median(e_th), 100 * np.median(e_mag)))
    return pd.DataFrame(rows, columns=["law", "estimator", "record s", "median vs exact %",
                                       "95th pct vs exact %", "median vs theory %", "median |H| vs theory %"])


def settling_errors(scenario: Scenario, settle_periods: Sequence[int] = (0, 1, 4), design: str = Design.OPEN_LOOP,
                    probe: str = "w6") -> pd.DataFrame:
    """Median error (%) of the single-period estimate against the lab's exact DFRF when the
    record starts ``k`` excitation periods after the excitation is switched on (the loop at
    rest before), and in the periodic steady state (last row).

    Columns ``settling periods`` (``k``, or ``'steady state'`` in the last row), ``settling
    s`` (``k`` times the period, s; NaN for the steady state) and ``median vs exact %``.
    """
    j = _probe_index(scenario, probe)
    rows = []
    for k in settle_periods:
        if isinstance(k, bool) or int(k) != k or k < 0:
            raise ValueError(f"settle_periods must be whole numbers >= 0, got {k!r}.")
        m = measurement(scenario, design, "single", settle_periods=int(k))
        rows.append((int(k), int(k) * m.seconds, 100 * float(np.median(m.error("exact")[:, j]))))
    m = measurement(scenario, design, "single")
    rows.append(("steady state", np.nan, 100 * float(np.median(m.error("exact")[:, j]))))
    return pd.DataFrame(rows, columns=["settling periods", "settling s", "median vs exact %"])
