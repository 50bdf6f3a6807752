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

from ..model import paper
from ..model.lab import LabParameters, lab_parameters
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
    """

    # -- the model
    lab: LabParameters = field(default_factory=lab_parameters, metadata={
        "source": "fitted", "unit": "in, lb, s",
        "note": "the unknown parameters of the laboratory structure, fitted to the published "
                "frequencies and rate-feedback roots (chapter 1, data/lab_parameters.json)"})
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
                "study.lq.kalman_alpha()); a number overrides the rule"})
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
        "modes 1-6; bolted, clamped and cable-suspended steel commonly has 1-3 %")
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
        if not isinstance(self.lab, LabParameters):
            raise TypeError(f"lab must be an ssclib.model.lab.LabParameters, got {type(self.lab).__name__}.")
        for f in fields(self):
            v = getattr(self, f.name)
            if isinstance(v, (float, np.floating)) and not np.isfinite(v):
                raise ValueError(f"scenario field {f.name} must be finite, got {v!r}.")
        if self.kalman_alpha is not None and not (np.isfinite(self.kalman_alpha) and self.kalman_alpha > 0):
            raise ValueError(f"scenario field kalman_alpha must be None (the paper's rule) or > 0, got "
                             f"{self.kalman_alpha!r}.")
        positive = ("lq_r", "lq_target_zeta", "kalman_ratio", "kalman_v", "zeta_l", "lqdrf_q_lower",
                    "drf_rate_hz", "lqg_dt", "output_filter_hz", "sensor_filter_hz", "vlab_resolution_hz",
                    "vlab_excitation_rms", "vlab_feature_step_hz", "sensor_amplifier")
        for name in positive:
            if not getattr(self, name) > 0:
                raise ValueError(f"scenario field {name} must be > 0, got {getattr(self, name)!r}.")
        for name in ("kalman_w", "higher_mode_damping_table3", "table5_higher_modes", "vlab_higher_mode_damping",
                     "pc1000_delay_steps", "vlab_probe_noise_rms"):
            if not getattr(self, name) >= 0:
                raise ValueError(f"scenario field {name} must be >= 0, got {getattr(self, name)!r}.")
        if not self.lqdrf_q_lower < self.lqdrf_q_upper:
            raise ValueError("lqdrf_q_lower must be below lqdrf_q_upper.")
        if self.table5_r not in ("rule", "0.22"):
            raise ValueError(f"table5_r must be 'rule' or '0.22', got {self.table5_r!r}.")
        if self.vlab_drf_source not in ("model", "paper"):
            raise ValueError(f"vlab_drf_source must be 'model' or 'paper', got {self.vlab_drf_source!r}.")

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

    def replace(self, **changes) -> "Scenario":
        """A copy with ``changes`` (field names as keywords); unknown names raise ``TypeError``."""
        return dataclasses.replace(self, **changes)

    def changed(self) -> dict:
        """The settings that differ from the book's defaults, ``{name: value}``."""
        base = Scenario(lab=self.lab)
        out = {f.name: getattr(self, f.name) for f in fields(self)
               if f.name != "lab" and getattr(self, f.name) != getattr(base, f.name)}
        if self.lab != lab_parameters():
            out["lab"] = self.lab
        return out
