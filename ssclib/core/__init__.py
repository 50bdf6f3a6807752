"""The structure and its state space: the bottom layer of the package.

* :mod:`ssclib.core.elements`: beam, string, planar frame and grillage elements (Section III);
* :mod:`ssclib.core.assembly`: global matrices over named degrees of freedom;
* :mod:`ssclib.core.structure`: a structure's ``M``, ``K``, ``C``, its modes and modal damping (Eq. 1);
* :mod:`ssclib.core.sparse`: large structures with sparse ``M``, ``K`` and their lowest modes;
* :mod:`ssclib.core.reduction`: the reduced model of Eqs. (6)-(8);
* :mod:`ssclib.core.statespace`: the plant of Eqs. (2)-(5) and the design time unit;
* :mod:`ssclib.core.closedloop`: the one function that closes every loop;
* :mod:`ssclib.core.tracking`: closed-loop roots assigned to structural modes;

Nothing here imports from another subpackage of ssclib.
"""

from . import assembly, closedloop, elements, reduction, sparse, statespace, structure, tracking
from .assembly import *  # noqa: F403
from .closedloop import *  # noqa: F403
from .elements import *  # noqa: F403
from .reduction import *  # noqa: F403
from .sparse import *  # noqa: F403
from .statespace import *  # noqa: F403
from .structure import *  # noqa: F403
from .tracking import *  # noqa: F403

__all__ = [*assembly.__all__, *closedloop.__all__, *elements.__all__, *reduction.__all__, *sparse.__all__, *statespace.__all__, *structure.__all__, *tracking.__all__]
