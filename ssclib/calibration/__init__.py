"""The reconstruction of the laboratory structure: the fit of its unknown parameters to the
published frequencies and direct rate feedback roots (:mod:`ssclib.calibration.fit`).
"""

from . import fit
from .fit import *  # noqa: F403

__all__ = [*fit.__all__]
