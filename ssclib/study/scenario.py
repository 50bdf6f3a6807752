"""The settings of the paper's study, each tagged with where it comes from.

A :class:`Scenario` holds every number the chapters' designs depend on beyond the generic
methods: the reconstructed laboratory model, the LQ weights, the Kalman filter's margin and
noise, the damping floors of the direct rate feedback designs, the sampling rates and filters of
the digital controller, the settings of the virtual laboratory. Each field is tagged:

* ``paper``: stated in the paper (read from :mod:`ssclib.model.paper`, with the sentence it
  comes from);
* ``choice``: a choice of this book where the paper is silent, with the reason;
* ``fitted``: the reconstruction of :mod:`ssclib.calibration` (the laboratory parameters).

:meth:`Scenario.source` and :meth:`Scenario.describe` give a field's tag and reason, and
:meth:`Scenario.table` all of them, so a chapter can show where a value comes from where it uses
it. A scenario is immutable: :meth:`Scenario.replace` makes a changed copy (for an exercise, or
a member of the ensemble of plausible models).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field, fields

import numpy as np
import pandas as pd

from ..laws._validate import check_damping_ratio, check_interval
from ..core._checks import (
    describe_value,
    check_choice,
    check_count,
    check_in_range,
    check_labels,
    check_nonnegative,
    check_positive,
    check_real,
)
from ..digital.discretize import MAX_DELAY_STEPS
from ..digital.pc1000 import PC1000_RATE_RANGE
from ..model import paper
from ..model.lab import GRID_LABELS, PAIRS, REDUCED_DOF, LabParameters, lab_parameters
from ..optim.sumt import SUMTOptions

__all__ = ["SOURCES", "Scenario"]

#: The tags of a setting.
SOURCES = ("paper", "choice", "fitted")


def _from_paper(fact: str, unit: str = "", convert=float, note: str = ""):
    """A field whose default is the paper's stated fact ``fact``."""
    src = paper.fact(fact)["source"]
    return field(default_factory=lambda: convert(paper.value(fact)),
                 metadata={"source": "paper", "unit": unit or paper.fact(fact)["unit"], "note": note or src,
                           "fact": fact})


def _choice(default, unit: str, note: str):
    if isinstance(default, (list, dict)):
        raise TypeError("a setting must be immutable (use a tuple)")
    return field(default=default, metadata={"source": "choice", "unit": unit, "note": note})


def _grid_labels(points) -> tuple:
    return tuple(f"w{int(g)}" for g in np.atleast_1d(points))


@dataclass(frozen=True)
class Scenario:
    """The settings of the paper's study (see the module docstring for the tags).

    Every field can be changed with :meth:`replace`; the defaults are the book's. Units are
    those of each field's ``unit`` (:meth:`table`).

    Every field is checked when the scenario is made (``__post_init__``): a value of the
    wrong kind (a string or a bool where a number is needed, a float where a count is needed,
    a list where a tuple is needed) raises ``TypeError``, a value out of its range or an unknown
    option ``ValueError``, an unknown grid point ``KeyError``; each message names the field.

    Examples
    --------
    >>> sc = Scenario()
    >>> sc.source("zeta_l"), sc.zeta_l, sc.n_m
    ('paper', 0.03, 6)
    >>> sc.replace(mfdrf_starts=4).changed()
    {'mfdrf_starts': 4}
    >>> sc.replace(n_m=2.5)
    Traceback (most recent call last):
    ...
    TypeError: scenario field n_m must be an integer, got 2.5 (float).
    >>> sc.replace(vlab_excitation="w4")
    Traceback (most recent call last):
    ...
    KeyError: "scenario field vlab_excitation: unknown label(s) 'w4'; known: w5, w7, w9"
    """

    # -- the model
    lab: LabParameters = field(default_factory=lab_parameters, metadata={
        "source": "fitted", "unit": "in, lb, s",
        "note": "the unknown parameters of the laboratory structure, fitted to the published "
                "frequencies and rate-feedback roots (chapter 1, data/lab_parameters.json)"})
    beam_elements_per_bay: int = _choice(
        1, "elements per 10-in. bay",
        "1: the paper's model, eight 10-in. beam elements (Sec. III); more refine the beam "
        "(chapter 6) with the grid points, masses, crosspiece and cables unchanged")
    n_modelled: int = _from_paper("n_R", convert=int)
    # -- chapter 2: LQR, Kalman filter, LQG
    lq_r: float = _from_paper("LQR R")
    lq_target_zeta: float = _from_paper(
        "zeta_L", note="Sec. III: R 'selected to just achieve 3% damping in the first six vibration modes'")
    kalman_ratio: float = _from_paper(
        "Kalman filter to regulator real-part ratio",
        note="Sec. III: the alpha shift makes 'the real parts of the filter poles about three times "
             "larger than the real parts of the regulator poles'; the rule that sets the alpha shift")
    kalman_alpha: float | None = field(default=None, metadata={
        "source": "paper", "unit": "1/cs",
        "note": "None: set by the paper's rule (the slowest real part of the full-order filter is "
                "kalman_ratio times the fastest of the full-order regulator, "
                "ssclib.study.lq.kalman_alpha); a number overrides the rule"})
    kalman_w: float = _choice(1e-4, "1 (times I)", "process-noise intensity on every state; the paper: "
                              "'the noise matrices had an insignificant influence'")
    kalman_v: float = _choice(1.0, "1 (times I)", "measurement-noise intensity")
    higher_mode_damping_table3: float = _from_paper("higher-mode damping Table 3")
    table5_higher_modes: float = _choice(
        0.001, "1 (damping ratio)", "the paper does not say; the indices differ by less than 0.5 % "
        "between 0 and 0.001")
    table5_r: str = _choice(
        "rule", "", "the control weight with the energy Q of Eq. (36) is not stated: 'rule' re-selects "
        "r by the paper's 3 % rule, '0.22' keeps R = 0.22 I")
    # -- chapter 3: direct rate feedback
    zeta_l: float = _from_paper("zeta_L")
    n_m: int = _from_paper("n_m", convert=int)
    lqdrf_n_f: int = _from_paper("LQDRF n_f", convert=int)
    lqdrf_n_f_checks: tuple = _from_paper("LQDRF n_f checks", convert=lambda v: tuple(int(k) for k in v))
    lqdrf_q_lower: float = _from_paper(
        "LQDRF q", note="Sec. III: 'the optimum value of q was 0.0001'; every index grows with q, so "
        "the optimum q is the lower end of the search: read as that lower bound")
    lqdrf_q_upper: float = _choice(1e2, "1", "upper end of the search for q (never reached)")
    mfdrf_starts: int = _choice(
        20, "starts", "the diagonal estimate, its 8 coupling sign patterns, then seeded random "
        "ones; the better of the two local optima is reached from the sign-pattern starts")
    lqdrf_sumt: SUMTOptions = _choice(
        SUMTOptions(), "", "the interior-penalty settings (r0 = 0.1/m, factor 0.1, stop at a relative "
        "change of beta <= 1e-3), fixed before any comparison with the paper")
    # -- chapter 4: digital implementation
    drf_rate_hz: float = _from_paper("DRF sampling rate")
    lqg_dt: float = _from_paper("LQG sampling period")
    pc1000_delay_steps: float = _from_paper("PC-1000 delay")
    output_filter_hz: float = _from_paper("output smoothing filter corner")
    sensor_filter_hz: float = _choice(
        100.0, "Hz", "the paper names the corner f_c without a value; 100 Hz passes the controlled "
        "band (below about 23 Hz, lag at mode 6 near 13 degrees) and cuts radio-frequency noise")
    series_terms: int = _from_paper("exponential series terms", convert=int)
    sensor_amplifier: float = _from_paper("sensor amplifier gain")
    # -- chapter 5: the virtual laboratory
    vlab_higher_mode_damping: float = _choice(
        0.02, "1 (damping ratio)", "damping of modes 7-19 in the virtual lab: the paper measured only "
        "modes 1-6, and observed its LQG experiment stable, which needs more damping "
        "than that in 7-19 (chapter 5 computes the threshold); chosen above that threshold, "
        "knowing the observation, so the virtual lab cannot confirm it")
    vlab_probes: tuple = _from_paper("DFRF grid points", convert=_grid_labels)
    vlab_excitation: str = _from_paper("excitation grid point", convert=lambda v: f"w{int(v)}")
    vlab_resolution_hz: float = _from_paper("frequency resolution")
    vlab_band_hz: tuple = _choice((0.25, 30.0), "Hz", "excited band; the Fig. 5 features lie between "
                                  "1.7 and 20 Hz")
    vlab_excitation_rms: float = _choice(0.05, "lb rms", "displacements of a few thousandths of an inch")
    vlab_probe_noise_rms: float = _choice(1e-4, "in. rms", "white noise of each proximity probe (0.1 mil)")
    vlab_seed: int = _choice(1989, "", "seed of the chapter's records")
    vlab_h1_averages: int = _choice(8, "segments", "Hann-windowed segments of the averaged H1 estimate")
    vlab_h1_overlap: float = _choice(0.5, "1 (fraction)", "overlap of the H1 segments")
    vlab_feature_step_hz: float = _choice(0.002, "Hz", "grid on which the theory's features are located")
    vlab_drf_source: str = _choice("model", "", "gains of the DRF laws in the virtual lab: 'model' (this "
                                   "book's optimum) or 'paper' (Table 1, which the experiment ran)")
    fig5_bands: tuple = _choice(
        (("first peak", 1.2, 2.6, "max"), ("second peak", 4.0, 6.5, "max"),
         ("third peak", 7.0, 10.5, "max"), ("antiresonance", 15.0, 24.0, "min")),
        "Hz", "bands of the four Fig. 5 features (MFDRF, grid point 6), one extremum each")
    fig5_frequency_tol: float = _choice(0.06, "1 (fraction)", "feature frequencies within 6 % of the paper's")
    fig5_theory_tol: tuple = _choice(
        (("first peak", 1.2), ("second peak", 2.0), ("third peak", 1.2), ("antiresonance", 1.2)),
        "1 (ratio)", "largest model/paper ratio of the theory magnitude; a factor of two at the second "
        "peak, close to a node of mode 2 at grid point 6")
    fig5_measurement_tol: float = _choice(0.15, "1 (fraction)", "the simulated measurement within 15 % "
                                          "of the theory at each feature")

    def __post_init__(self):
        """Check every field (see the class docstring); nothing is changed."""
        def name(field_name):
            return f"scenario field {field_name}"

        if not isinstance(self.lab, LabParameters):
            raise TypeError(f"{name('lab')} must be an ssclib.model.lab.LabParameters, got {type(self.lab).__name__}.")
        if not isinstance(self.lqdrf_sumt, SUMTOptions):
            raise TypeError(f"{name('lqdrf_sumt')} must be an ssclib.optim.sumt.SUMTOptions, got "
                            f"{type(self.lqdrf_sumt).__name__}.")
        for f in fields(self):  # settings are immutable: tuples, never lists or dicts
            if isinstance(getattr(self, f.name), (list, dict, set, np.ndarray)):
                raise TypeError(f"{name(f.name)} must be immutable (a tuple), got {describe_value(getattr(self, f.name))}.")
        n_modes = len(GRID_LABELS) * 2 + 1  # the DOF (and modes) of the laboratory structure
        check_count(self.beam_elements_per_bay, name("beam_elements_per_bay"), 1)
        if check_count(self.n_modelled, name("n_modelled"), 1) != len(REDUCED_DOF):
            raise ValueError(f"{name('n_modelled')} must be {len(REDUCED_DOF)}, the number of DOF of the reduced "
                             f"model ({', '.join(REDUCED_DOF)}), got {self.n_modelled}.")
        for field_name in ("n_m", "lqdrf_n_f"):
            check_count(getattr(self, field_name), name(field_name), 1, n_modes)
        for field_name in ("mfdrf_starts", "series_terms", "vlab_h1_averages"):
            check_count(getattr(self, field_name), name(field_name), 1)
        check_count(self.vlab_seed, name("vlab_seed"), 0)
        for field_name in ("lq_r", "kalman_ratio", "kalman_v", "lqdrf_q_lower", "output_filter_hz",
                           "sensor_filter_hz", "sensor_amplifier", "vlab_resolution_hz", "vlab_excitation_rms",
                           "vlab_feature_step_hz", "fig5_frequency_tol", "fig5_measurement_tol"):
            check_positive(getattr(self, field_name), name(field_name))
        for field_name in ("kalman_w", "vlab_probe_noise_rms"):
            check_nonnegative(getattr(self, field_name), name(field_name))
        for field_name in ("lq_target_zeta", "zeta_l"):
            check_in_range(getattr(self, field_name), name(field_name), 0.0, 1.0, low_open=True, high_open=True)
        for field_name in ("higher_mode_damping_table3", "table5_higher_modes", "vlab_higher_mode_damping"):
            check_damping_ratio(getattr(self, field_name), name(field_name))
        if self.kalman_alpha is not None:
            check_positive(self.kalman_alpha, f"{name('kalman_alpha')} (None: the paper's rule)")
        check_interval((self.lqdrf_q_lower, self.lqdrf_q_upper), "scenario fields (lqdrf_q_lower, lqdrf_q_upper)")
        checks = self.lqdrf_n_f_checks
        if not isinstance(checks, tuple):
            raise TypeError(f"{name('lqdrf_n_f_checks')} must be a tuple of integers, got {describe_value(checks)}.")
        for k in checks:
            check_count(k, f"{name('lqdrf_n_f_checks')} entries", 1, n_modes)
        if len(set(checks)) != len(checks) or self.lqdrf_n_f in checks:
            raise ValueError(f"{name('lqdrf_n_f_checks')} must be distinct numbers other than lqdrf_n_f = "
                             f"{self.lqdrf_n_f}, got {checks!r}.")
        lo, hi = PC1000_RATE_RANGE
        check_in_range(self.drf_rate_hz, f"{name('drf_rate_hz')} (samples/s of the PC-1000)", lo, hi)
        check_in_range(self.lqg_dt, f"{name('lqg_dt')} (s, a PC-1000 period)", 1.0 / hi, 1.0 / lo)
        check_in_range(self.pc1000_delay_steps, f"{name('pc1000_delay_steps')} (sampling periods)", 0.0,
                       MAX_DELAY_STEPS)
        check_choice(self.table5_r, name("table5_r"), ("rule", "0.22"))
        check_choice(self.vlab_drf_source, name("vlab_drf_source"), ("model", "paper"))
        check_labels(self.vlab_probes, name("vlab_probes"), GRID_LABELS + ("crosspiece",))
        if not isinstance(self.vlab_probes, tuple):
            raise TypeError(f"{name('vlab_probes')} must be a tuple of grid points, got {describe_value(self.vlab_probes)}.")
        if not isinstance(self.vlab_excitation, str):
            raise TypeError(f"{name('vlab_excitation')} must be a grid point label, got {describe_value(self.vlab_excitation)}.")
        check_labels(self.vlab_excitation, name("vlab_excitation"), PAIRS)
        if not isinstance(self.vlab_band_hz, tuple):
            raise TypeError(f"{name('vlab_band_hz')} must be a tuple (f_low, f_high), got {describe_value(self.vlab_band_hz)}.")
        check_interval(self.vlab_band_hz, f"{name('vlab_band_hz')} (Hz)", 0.0)
        check_in_range(self.vlab_h1_overlap, name("vlab_h1_overlap"), 0.0, 1.0, high_open=True)
        band_names = self._check_fig5_bands()
        self._check_fig5_theory_tol(band_names)

    def _check_fig5_bands(self) -> tuple:
        """``fig5_bands``: a tuple of ``(name, f_low, f_high, 'max' or 'min')`` with distinct
        names and ``f_low < f_high``; returns the names."""
        what = "scenario field fig5_bands"
        bands = self.fig5_bands
        if not isinstance(bands, tuple) or not bands:
            raise TypeError(f"{what} must be a non-empty tuple of (name, f_low, f_high, kind), got {describe_value(bands)}.")
        for b in bands:
            if not isinstance(b, tuple) or len(b) != 4 or not isinstance(b[0], str):
                raise TypeError(f"{what} entries must be tuples (name, f_low, f_high, kind), got {describe_value(b)}.")
            check_interval(b[1:3], f"{what} band {b[0]!r} (f_low, f_high) in Hz", 0.0)
            check_choice(b[3], f"{what} band {b[0]!r} kind", ("max", "min"))
        names = tuple(b[0] for b in bands)
        check_labels(names, f"{what} names")
        return names

    def _check_fig5_theory_tol(self, band_names: tuple) -> None:
        """``fig5_theory_tol``: a tuple of ``(band name, ratio >= 1)``, one for every Fig. 5 band."""
        what = "scenario field fig5_theory_tol"
        tol = self.fig5_theory_tol
        if not isinstance(tol, tuple) or not all(isinstance(t, tuple) and len(t) == 2 for t in tol):
            raise TypeError(f"{what} must be a tuple of (band name, ratio) pairs, got {describe_value(tol)}.")
        names = check_labels(tuple(t[0] for t in tol), f"{what} names", band_names)
        missing = [b for b in band_names if b not in names]
        if missing:
            raise ValueError(f"{what} must give a ratio for every band of fig5_bands; missing: {', '.join(missing)}.")
        for band, ratio in tol:
            if check_real(ratio, f"{what} ratio of {band!r}") < 1:
                raise ValueError(f"{what} ratio of {band!r} must be >= 1 (a largest model/paper ratio), got {ratio!r}.")

    # -- provenance
    @classmethod
    def _field(cls, name: str):
        for f in fields(cls):
            if f.name == name:
                return f
        raise KeyError(f"the scenario has no setting {name!r}; settings: {', '.join(f.name for f in fields(cls))}.")

    def source(self, name: str) -> str:
        """Where the setting ``name`` comes from: ``'paper'``, ``'choice'`` or ``'fitted'``."""
        return self._field(name).metadata["source"]

    def describe(self, name: str) -> str:
        """One line for a chapter: the value, its unit and where it comes from, and why."""
        f = self._field(name)
        v = getattr(self, name)
        unit = f" {f.metadata['unit']}" if f.metadata["unit"] and not f.metadata["unit"].startswith("1") else ""
        return f"{name} = {v!r}{unit} ({f.metadata['source']}: {f.metadata['note']})"

    def table(self) -> pd.DataFrame:
        """Every setting: ``name``, ``value``, ``unit``, ``source`` and ``note`` (the sentence of
        the paper or the reason for the choice). The laboratory parameters are one row."""
        rows = []
        for f in fields(self):
            v = getattr(self, f.name)
            shown = "fitted parameters (see chapter 1)" if f.name == "lab" else v
            rows.append((f.name, shown, f.metadata["unit"], f.metadata["source"], f.metadata["note"]))
        return pd.DataFrame(rows, columns=["name", "value", "unit", "source", "note"])

    def replace(self, **changes: object) -> "Scenario":
        """A copy with ``changes`` (field names as keywords); unknown names raise ``TypeError``."""
        return dataclasses.replace(self, **changes)

    def changed(self) -> dict[str, object]:
        """The settings that differ from the book's defaults, ``{name: value}``."""
        base = Scenario(lab=self.lab)
        out = {f.name: getattr(self, f.name) for f in fields(self)
               if f.name != "lab" and getattr(self, f.name) != getattr(base, f.name)}
        if self.lab != lab_parameters():
            out["lab"] = self.lab
        return out
