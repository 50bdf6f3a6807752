"""The digital implementation (Section IV, Eqs. 37-42).

* :mod:`ssclib.digital.series`: the paper's 15-term matrix exponential and its integral;
* :mod:`ssclib.digital.discretize`: zero-order hold with delay, the z-to-s map, the pole check;
* :mod:`ssclib.digital.pc1000`: the PC-1000 controller and the RC filters;
* :mod:`ssclib.digital.sampled`: the sampled-data closed loop.
"""

from . import discretize, pc1000, sampled, series
from .discretize import *  # noqa: F403
from .pc1000 import *  # noqa: F403
from .sampled import *  # noqa: F403
from .series import *  # noqa: F403

__all__ = [*discretize.__all__, *pc1000.__all__, *sampled.__all__, *series.__all__]
