"""The control laws of the paper and their evaluation (Section II).

* :mod:`ssclib.control.lq`: LQR, the alpha-shift Kalman filter, the full and reduced LQG loops
  (Eqs. 9-24);
* :mod:`ssclib.control.performance`: quadratic performance indices by Lyapunov equations
  (Eqs. 10, 17-19, 22-24, 29-36);
* :mod:`ssclib.control.ratefb`: direct rate feedback, its closed loop and stability guarantee
  (Eqs. 25-28, 31);
* :mod:`ssclib.control.sensitivity`: tracked damping ratios and their exact gradients;
* :mod:`ssclib.control.drfdesign`: the options of the MFDRF/LQDRF designs and their result;
* :mod:`ssclib.control.drfproblem`: the scaled MFDRF/LQDRF problem and its starts;
* :mod:`ssclib.control.drf`: the MFDRF (Eqs. 27-28) and LQDRF (Eqs. 33-35) designs.
"""

from . import drf, drfdesign, drfproblem, lq, performance, ratefb, sensitivity
from .drf import *  # noqa: F403
from .drfdesign import *  # noqa: F403
from .drfproblem import *  # noqa: F403
from .lq import *  # noqa: F403
from .performance import *  # noqa: F403
from .ratefb import *  # noqa: F403
from .sensitivity import *  # noqa: F403

__all__ = [*drf.__all__, *drfdesign.__all__, *drfproblem.__all__, *lq.__all__, *performance.__all__, *ratefb.__all__, *sensitivity.__all__]
