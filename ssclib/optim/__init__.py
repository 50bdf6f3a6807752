"""Optimizers of the design problems, independent of what they design.

* :mod:`ssclib.optim.multistart`: deterministic multistart with the evidence of a local optimum
  (active set, multipliers, KKT residual);
* :mod:`ssclib.optim.sumt`: sequential unconstrained minimisation with the log barrier or
  NEWSUMT-A's extended interior penalty (the paper's optimizer, Sec. II).
"""

from .multistart import (
    MultistartResult,
    OptimizationError,
    max_violation,
    multistart,
    optimum_evidence,
    solve_local,
)
from .sumt import (
    PENALTIES,
    SUMTOptions,
    extended_penalty,
    minimise_penalty_function,
    penalty_multipliers,
)

__all__ = [
    "OptimizationError",
    "MultistartResult",
    "solve_local",
    "max_violation",
    "multistart",
    "optimum_evidence",
    "SUMTOptions",
    "PENALTIES",
    "extended_penalty",
    "penalty_multipliers",
    "minimise_penalty_function",
]
