"""The experiment (Sections IV-V) repeated on a model.

* :mod:`ssclib.experiment.frf`: exact and estimated frequency responses, the Fig. 5 features;
* :mod:`ssclib.experiment.simulate`: excitation records and fast discrete simulation;
* :mod:`ssclib.experiment.vlab`: the virtual laboratory and its DFRF measurements.
"""

from . import frf, simulate, vlab
from .frf import *  # noqa: F403
from .simulate import *  # noqa: F403
from .vlab import *  # noqa: F403

__all__ = [*frf.__all__, *simulate.__all__, *vlab.__all__]
