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

from .drf import BarrierCycle, lqdrf, mfdrf
from .drfdesign import DRFDesign, DRFOptions
from .drfproblem import diagonal_gain_estimate
from .lq import (
    KalmanResult,
    LQRResult,
    WeightSelection,
    kalman_alpha_shift,
    lqg_full_matrices,
    lqg_full_x0,
    lqr,
    observer_controller,
    reduced_lqg_matrices,
    reduced_lqg_x0,
    select_control_weight,
)
from .performance import (
    RateFeedbackIndex,
    UnstableLoopError,
    check_stable,
    lyapunov_cost_matrix,
    mode_shape_initial_conditions,
    quadratic_form,
    quadratic_index,
    rate_feedback_index,
    rate_feedback_index_and_gradient,
    rate_feedback_loop,
    strain_energy_weight,
)
from .ratefb import (
    GainParameterisation,
    check_gain_shape,
    check_positive_definite_gain,
    closed_loop_matrix,
    is_colocated,
    min_eigenvalue_and_gradient,
    smooth_abs,
)
from .sensitivity import damping_and_gradient, tracked_roots

__all__ = [
    "LQRResult",
    "KalmanResult",
    "lqr",
    "kalman_alpha_shift",
    "lqg_full_matrices",
    "lqg_full_x0",
    "observer_controller",
    "reduced_lqg_matrices",
    "reduced_lqg_x0",
    "WeightSelection",
    "select_control_weight",
    "UnstableLoopError",
    "check_stable",
    "lyapunov_cost_matrix",
    "quadratic_form",
    "quadratic_index",
    "RateFeedbackIndex",
    "rate_feedback_loop",
    "rate_feedback_index",
    "rate_feedback_index_and_gradient",
    "mode_shape_initial_conditions",
    "strain_energy_weight",
    "is_colocated",
    "check_gain_shape",
    "closed_loop_matrix",
    "check_positive_definite_gain",
    "GainParameterisation",
    "smooth_abs",
    "min_eigenvalue_and_gradient",
    "tracked_roots",
    "damping_and_gradient",
    "DRFOptions",
    "diagonal_gain_estimate",
    "DRFDesign",
    "mfdrf",
    "lqdrf",
    "BarrierCycle",
]
