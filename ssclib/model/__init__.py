"""The paper's data and its laboratory structure.

* :mod:`ssclib.model.paper`: the published tables and stated facts (one data file);
* :mod:`ssclib.model.lab`: the laboratory structure's geometry, its unknown parameters and its
  19-DOF model (Section III).

Above :mod:`ssclib.core`, below the control methods. The fit of the unknown parameters, which
closes a rate feedback loop, is :mod:`ssclib.calibration`.
"""

from . import paper
from .lab import (
    EXTRA_SENSORS,
    GEOMETRY,
    GRID_LABELS,
    HIGHER_MODE_DAMPING_TABLE3,
    N_R,
    PAIRS,
    REDUCED_DOF,
    G,
    LabParameters,
    build_lab_structure,
    damped_lab_structure,
    lab_damping_ratios,
    lab_parameters,
    lab_structure,
)

__all__ = [
    "paper",
    "G",
    "GEOMETRY",
    "GRID_LABELS",
    "PAIRS",
    "EXTRA_SENSORS",
    "REDUCED_DOF",
    "N_R",
    "LabParameters",
    "build_lab_structure",
    "lab_parameters",
    "lab_structure",
    "HIGHER_MODE_DAMPING_TABLE3",
    "lab_damping_ratios",
    "damped_lab_structure",
]
