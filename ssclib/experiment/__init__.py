"""The experiment (Sections IV-V) repeated on a model.

* :mod:`ssclib.experiment.frf`: exact and estimated frequency responses, the Fig. 5 features;
* :mod:`ssclib.experiment.simulate`: excitation records and fast discrete simulation;
* :mod:`ssclib.experiment.vlab`: the virtual laboratory and its DFRF measurements.
"""

from .frf import (
    Feature,
    frf_discrete,
    frf_error,
    frf_h1,
    frf_single_record,
    frf_theory,
    peak_features,
)
from .simulate import MAX_RECORD_SAMPLES, band_limited_noise, samples_for_resolution, simulate_discrete
from .vlab import (
    LabRecord,
    SignalChain,
    VirtualLab,
    dfrf_h1_averaged,
    dfrf_single_period,
    virtual_lab,
)

__all__ = [
    "frf_theory",
    "frf_discrete",
    "frf_single_record",
    "frf_h1",
    "Feature",
    "peak_features",
    "frf_error",
    "MAX_RECORD_SAMPLES",
    "samples_for_resolution",
    "band_limited_noise",
    "simulate_discrete",
    "SignalChain",
    "LabRecord",
    "VirtualLab",
    "virtual_lab",
    "dfrf_single_period",
    "dfrf_h1_averaged",
]
