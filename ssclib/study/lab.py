"""The laboratory models of one scenario: the structure and the plants every design uses.

:func:`structure` and :func:`models` are the first functions of the study; every chapter's
results (:mod:`ssclib.study.lq`, :mod:`ssclib.study.drf`, ...) start from them.

Units: the plants are in the paper's design time unit
(:data:`ssclib.core.statespace.TIME_UNIT_CS`, 10^-2 s), as the paper's ``Q = I, R = 0.22 I``
are; frequencies in rad/s.

Examples
--------
>>> from ssclib.study import Scenario, lab
>>> round(float(lab.structure(Scenario()).modes().hz[0]), 2)
1.9
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ..core._checks import readonly
from ..core.reduction import ReducedModel, reduce_model
from ..core.statespace import TIME_UNIT_CS, Plant, plant, reduced_plant
from ..core.structure import Modes, Structure
from ..core.tracking import ModeTracking, track_modes
from ..laws._validate import check_damping_ratio
from ..laws.performance import mode_shape_initial_conditions
from ..model.lab import EXTRA_SENSORS, PAIRS, REDUCED_DOF, build_lab_structure, lab_damping_ratios
from .cache import cached
from .scenario import Scenario

__all__ = ["LabModels", "structure", "build_models", "models", "check_higher_modes"]


@dataclass(frozen=True)
class LabModels:
    """The lab structure and the plants every design uses, for one damping of modes 7-19.

    Attributes
    ----------
    structure : Structure
        19-DOF structure with the inherent damping of
        :func:`ssclib.model.lab.lab_damping_ratios`.
    higher_modes : float
        Damping ratio of modes 7-19 (0 as in the paper's analysis, 0.001 for Table 3).
    modes : Modes
        Its undamped, mass-normalized modes (frequencies in rad/s).
    full : Plant
        Full-order plant (Eqs. 2-5) in cs, actuators and sensors at grid points 5, 7, 9.
    full5 : Plant
        The same with five sensors (grid points 5, 7, 9, 1, 3).
    reduced : ReducedModel
        Reduced model of Eqs. (6)-(8) (translations at 1, 3, 5, 7, 9 and the crosspiece).
    reduced_plant, reduced_plant5 : Plant
        Reduced plants in cs with three and five sensors.
    x0 : ndarray, shape (38, n_R)
        Initial conditions ``[0; phi_i]`` of modes 1-6 with a maximum translation of 1 in.
    """

    structure: Structure
    higher_modes: float
    modes: Modes
    full: Plant
    full5: Plant
    reduced: ReducedModel
    reduced_plant: Plant
    reduced_plant5: Plant
    x0: np.ndarray

    def __post_init__(self):
        object.__setattr__(self, "x0", readonly(self.x0))

    @property
    def omega_cs(self) -> np.ndarray:
        """Open-loop frequencies in rad/cs (for :func:`ssclib.core.tracking.track_modes`)."""
        return self.modes.omega * TIME_UNIT_CS

    def track(self, A_cl: ArrayLike) -> ModeTracking:
        """Closed-loop roots of ``A_cl`` (cs units, full-plant state first) per structural mode."""
        return track_modes(A_cl, self.modes.Phi, M=self.structure.M, omega_open=self.omega_cs)


def check_higher_modes(value: float) -> float:
    """The damping ratio of modes 7-19: a finite float in ``[0, 1)``."""
    return check_damping_ratio(value, "higher_modes (damping ratio of modes 7-19)")


@cached
def undamped_structure(scenario: Scenario) -> Structure:
    """The lab structure of ``scenario``'s parameters, undamped (Sec. III; chapter 1)."""
    return build_lab_structure(scenario.lab, scenario.beam_elements_per_bay)


def structure(scenario: Scenario, higher_modes: float | None = None) -> Structure:
    """The lab structure of ``scenario``'s parameters; undamped for ``None``, otherwise with the
    inherent damping of :func:`ssclib.model.lab.lab_damping_ratios` (modes 1-6 measured, modes
    7-19 ``higher_modes``, a damping ratio in ``[0, 1)``)."""
    if higher_modes is not None:
        higher_modes = check_higher_modes(higher_modes)
    s = undamped_structure(scenario)
    if higher_modes is None:
        return s
    return s.with_modal_damping(lab_damping_ratios(higher_modes, s.n))


def build_models(scenario: Scenario, higher_modes: float = 0.0) -> LabModels:
    """The plants of :class:`LabModels` for one damping of modes 7-19, built anew (uncached: for
    a search over the damping); :func:`models` is the cached one."""
    higher_modes = check_higher_modes(higher_modes)
    n_r = scenario.n_modelled
    s = structure(scenario, higher_modes)
    modes = s.modes()
    sensors5 = PAIRS + EXTRA_SENSORS
    red = reduce_model(s, REDUCED_DOF, lab_damping_ratios(0.0, s.n)[:n_r])
    trans = [i for i, lab in enumerate(s.dof_labels) if not lab.startswith("t")]
    return LabModels(
        structure=s,
        higher_modes=float(higher_modes),
        modes=modes,
        full=plant(s, PAIRS, PAIRS, TIME_UNIT_CS),
        full5=plant(s, PAIRS, sensors5, TIME_UNIT_CS),
        reduced=red,
        reduced_plant=reduced_plant(red, PAIRS, PAIRS, TIME_UNIT_CS),
        reduced_plant5=reduced_plant(red, PAIRS, sensors5, TIME_UNIT_CS),
        x0=mode_shape_initial_conditions(modes.Phi, trans, n_r),
    )


@cached
def _cached_models(scenario: Scenario, higher_modes: float) -> LabModels:
    return build_models(scenario, higher_modes)


def models(scenario: Scenario, higher_modes: float = 0.0) -> LabModels:
    """The lab plants of the paper with damping ``higher_modes`` in modes 7-19 (cached).

    Raises
    ------
    TypeError
        ``higher_modes`` is not a real number (a string, a bool).
    ValueError
        ``higher_modes`` is not a damping ratio in ``[0, 1)``.
    """
    return _cached_models(scenario, check_higher_modes(higher_modes))
