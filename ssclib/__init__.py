"""ssclib: structural vibration control of a cable-suspended beam, after the paper
"Analytical and Experimental Investigation of Output Feedback vs Linear Quadratic Regulator".

Inches, pounds and seconds at the public boundary; the paper's design time unit of 10^-2 s is
:data:`ssclib.core.statespace.TIME_UNIT_CS`, converted explicitly by
:meth:`ssclib.core.statespace.Plant.in_time_unit`.

The subpackages follow the paper and the flow of data, each using only those before it:

* :mod:`ssclib.core`: elements, assembly, structure, reduction (Eqs. 1-8), the plant
  (Eqs. 2-5), the one loop-closing function, mode tracking;
* :mod:`ssclib.model`: the paper's published data and the laboratory structure (Section III);
* :mod:`ssclib.optim`: multistart with KKT evidence, the SUMT interior penalty;
* :mod:`ssclib.control`: LQR, Kalman filter and LQG (Eqs. 9-24), performance indices, direct
  rate feedback and its MFDRF and LQDRF designs (Eqs. 25-36);
* :mod:`ssclib.calibration`: the reconstruction of the laboratory structure;
* :mod:`ssclib.digital`: the PC-1000 and the sampled-data loop (Eqs. 37-42);
* :mod:`ssclib.experiment`: frequency responses, simulation and the virtual laboratory
  (Sections IV-V);
* :mod:`ssclib.study`: the paper's study as one object, :class:`ssclib.study.Study` of a
  :class:`ssclib.study.Scenario`;
* :mod:`ssclib.cli` and :mod:`ssclib.reproduce`: ``python -m ssclib reproduce``.

:mod:`ssclib.plots` and :mod:`ssclib.notebook` serve the book's chapters.
"""

from .core import (
    TIME_UNIT_CS,
    Assembler,
    Modes,
    Plant,
    ReducedModel,
    Structure,
    beam_element,
    feedback,
    hermite_shape,
    modal_damping_matrix,
    plant,
    reduce_model,
    reduced_plant,
    string_element,
)
from .model.lab import lab_structure
from .study import Scenario, Study

__version__ = "0.2.0"

__all__ = [
    "Assembler",
    "beam_element",
    "hermite_shape",
    "string_element",
    "lab_structure",
    "TIME_UNIT_CS",
    "Plant",
    "plant",
    "reduced_plant",
    "feedback",
    "Modes",
    "ReducedModel",
    "Structure",
    "modal_damping_matrix",
    "reduce_model",
    "Scenario",
    "Study",
]
