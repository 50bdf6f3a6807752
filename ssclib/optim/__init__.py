"""Optimizers of the design problems, independent of what they design.

* :mod:`ssclib.optim.multistart`: deterministic multistart with the evidence of a local optimum
  (active set, multipliers, KKT residual);
* :mod:`ssclib.optim.sumt`: sequential unconstrained minimisation with the log barrier or
  NEWSUMT-A's extended interior penalty (the paper's optimizer, Sec. II).
"""

from . import multistart, sumt
from .multistart import *  # noqa: F403
from .sumt import *  # noqa: F403

__all__ = [*multistart.__all__, *sumt.__all__]
