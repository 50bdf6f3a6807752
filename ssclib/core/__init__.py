"""The structure and its state space: the bottom layer of the package.

* :mod:`ssclib.core.elements`: beam, string and appendage elements (Section III);
* :mod:`ssclib.core.assembly`: global matrices over named degrees of freedom;
* :mod:`ssclib.core.structure`: a structure's ``M``, ``K``, ``C``, its modes and modal damping (Eq. 1);
* :mod:`ssclib.core.reduction`: the reduced model of Eqs. (6)-(8);
* :mod:`ssclib.core.statespace`: the plant of Eqs. (2)-(5) and the design time unit;
* :mod:`ssclib.core.closedloop`: the one function that closes every loop;
* :mod:`ssclib.core.tracking`: closed-loop roots assigned to structural modes;

Nothing here imports from another subpackage of ssclib.
"""

from .assembly import Assembler
from .closedloop import ClosedLoop, Controller, feedback, system_matrices
from .elements import beam_element, hermite_shape, string_element
from .reduction import ReducedModel, reduce_model, reduced_stiffness, retained_stiffness
from .statespace import TIME_UNIT_CS, Plant, first_order, plant, reduced_plant
from .structure import Modes, Structure, modal_damping_matrix
from .tracking import ModeTracking, associate_roots, damping_ratio, track_modes

__all__ = [
    "beam_element",
    "string_element",
    "hermite_shape",
    "Assembler",
    "Modes",
    "Structure",
    "modal_damping_matrix",
    "ReducedModel",
    "reduce_model",
    "reduced_stiffness",
    "retained_stiffness",
    "TIME_UNIT_CS",
    "Plant",
    "plant",
    "reduced_plant",
    "first_order",
    "Controller",
    "ClosedLoop",
    "feedback",
    "system_matrices",
    "ModeTracking",
    "track_modes",
    "associate_roots",
    "damping_ratio",
]
