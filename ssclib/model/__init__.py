"""The paper's data and its laboratory structure.

* :mod:`ssclib.model.paper`: the published tables and stated facts (one data file);
* :mod:`ssclib.model.lab`: the laboratory structure's geometry, its unknown parameters and its
  19-DOF model (Section III), and its beam refined (``n_sub`` elements per bay);
* :mod:`ssclib.model.grid`: a flat lattice platform of 10^2 to 10^5 DOF, the large space
  structure the paper's methods were invented for.

Above :mod:`ssclib.core`, below the control methods. The fit of the unknown parameters, which
closes a rate feedback loop, is :mod:`ssclib.calibration`.
"""

from . import grid, lab, paper
from .grid import *  # noqa: F403
from .lab import *  # noqa: F403

__all__ = ["paper", *lab.__all__, *grid.__all__]
