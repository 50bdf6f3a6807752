"""The digital implementation (Section IV, Eqs. 37-42).

* :mod:`ssclib.digital.series`: the paper's 15-term matrix exponential and its integral;
* :mod:`ssclib.digital.discretize`: zero-order hold with delay, the z-to-s map, the pole check;
* :mod:`ssclib.digital.pc1000`: the PC-1000 controller and the RC filters;
* :mod:`ssclib.digital.sampled`: the sampled-data closed loop.
"""

from .discretize import (
    MAX_DELAY_MATRIX_BYTES,
    MAX_DELAY_STEPS,
    AliasingWarning,
    DelayedZOH,
    PoleCheck,
    map_to_s,
    pole_check,
    zoh,
    zoh_with_delay,
)
from .pc1000 import (
    PC1000,
    PC1000_INPUTS,
    PC1000_OUTPUTS,
    PC1000_RATE_RANGE,
    PC1000_STATES,
    first_order_lowpass,
)
from .sampled import SampledClosedLoop, closed_loop_roots_s, sampled_closed_loop
from .series import (
    SeriesAccuracyWarning,
    SeriesError,
    expm_series,
    expm_series_scaled,
    integral_of_expm,
    integral_of_expm_eq39,
    series_error,
)

__all__ = [
    "SeriesAccuracyWarning",
    "expm_series",
    "expm_series_scaled",
    "SeriesError",
    "series_error",
    "integral_of_expm",
    "integral_of_expm_eq39",
    "AliasingWarning",
    "MAX_DELAY_STEPS",
    "MAX_DELAY_MATRIX_BYTES",
    "zoh",
    "DelayedZOH",
    "zoh_with_delay",
    "map_to_s",
    "PoleCheck",
    "pole_check",
    "PC1000_INPUTS",
    "PC1000_OUTPUTS",
    "PC1000_STATES",
    "PC1000_RATE_RANGE",
    "first_order_lowpass",
    "PC1000",
    "SampledClosedLoop",
    "sampled_closed_loop",
    "closed_loop_roots_s",
]
