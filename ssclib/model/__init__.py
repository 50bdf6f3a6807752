"""The paper's data and its laboratory structure.

* :mod:`ssclib.model.paper`: the published tables and stated facts (one data file);
* :mod:`ssclib.model.lab`: the laboratory structure's geometry, its unknown parameters and its
  19-DOF model (Section III).

Above :mod:`ssclib.core`, below the control methods. The fit of the unknown parameters, which
closes a rate feedback loop, is :mod:`ssclib.calibration`.
"""

from . import lab, paper
from .lab import *  # noqa: F403

__all__ = ["paper", *lab.__all__]
