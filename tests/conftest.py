"""Models the test modules share, as fixtures.

* ``cantilever``: a builder of small cantilever beams (analytic checks of the elements, the
  plant, the virtual lab);
* ``study``: the book's :class:`ssclib.study.Study`, one for the whole session (its designs are
  computed once);
* ``models``: its laboratory plants with the paper's zero higher-mode damping.
"""

import pytest

from ssclib.core import Assembler, Structure, beam_element
from ssclib.study import Study


def build_cantilever(n=4, L=3.0, EI=2.0, rho=0.4, tip_mass=0.3, spring=None):
    """Cantilever beam (clamped at node 0) with a tip mass and, optionally, a grounded spring
    at mid-span; DOF ``w1, t1, ..., wn, tn``."""
    asm = Assembler()
    for i in range(1, n + 1):
        asm.add_dof(f"w{i}")
        asm.add_dof(f"t{i}")
    h = L / n
    for e in range(n):
        k, m = beam_element(h, EI, rho)
        lab = [None, None] if e == 0 else [f"w{e}", f"t{e}"]
        asm.add(lab + [f"w{e + 1}", f"t{e + 1}"], k, m)
    asm.add_mass(f"w{n}", tip_mass)
    if spring is not None:
        asm.add_spring(f"w{n // 2}", None, spring)
    return Structure(asm.M, asm.K, tuple(asm.labels))


@pytest.fixture(scope="session")
def cantilever():
    """The builder :func:`build_cantilever` (call it with the beam's data)."""
    return build_cantilever


@pytest.fixture(scope="session")
def study():
    """The book's study, shared by every test of the session."""
    return Study()


@pytest.fixture(scope="session")
def models(study):
    """The lab plants of the paper (zero damping in modes 7-19)."""
    return study.models(0.0)
