"""The reconstruction of the laboratory structure: the fit of its unknown parameters to the
published frequencies and direct rate feedback roots (:mod:`ssclib.calibration.fit`).
"""

from .fit import (
    FIT_WEIGHTS,
    PARAMETER_BOUNDS,
    LabFit,
    bounds_report,
    calibration_data,
    drf_modal_roots,
    fit_lab_parameters,
    fit_report,
    fit_residuals,
    fit_sensitivity,
    save_lab_parameters,
)

__all__ = [
    "PARAMETER_BOUNDS",
    "FIT_WEIGHTS",
    "calibration_data",
    "drf_modal_roots",
    "fit_residuals",
    "LabFit",
    "fit_report",
    "bounds_report",
    "fit_lab_parameters",
    "fit_sensitivity",
    "save_lab_parameters",
]
