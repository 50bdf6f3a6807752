"""The names of the study's designs: an enum for the paper's designs, a frozen dataclass for the
LQDRF checks of chapter 3. A design's ``label`` is what the tables and figures show; nothing
parses a label back.

:class:`Design` is a :class:`enum.StrEnum`: ``Design.LQG == "LQG"``, so a caller may pass the
label as a string (``lq.loop(scenario, "LQG")``) and a table that holds a member writes its label.

Examples
--------
>>> from ssclib.study.designs import Design, LQDRFVariant
>>> Design.LQG_5_SENSOR.label
'LQG 5-sensor'
>>> Design("MFDRF") is Design.MFDRF
True
>>> LQDRFVariant(exact=True).label, LQDRFVariant(n_f=2).label, LQDRFVariant(4, exact=True).label
('LQDRF (exact optimum)', 'LQDRF (n_f = 2)', 'LQDRF (exact optimum, n_f = 4)')
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

from ..core._checks import check_choice

__all__ = ["Design", "LQDRFVariant", "LQ_DESIGNS", "DRF_DESIGNS", "DIGITAL_DESIGNS", "VLAB_DESIGNS",
           "labels", "check_design", "design_named"]


class Design(enum.StrEnum):
    """A design of the paper's study; its value is its label."""

    OPEN_LOOP = "open loop"
    LQR = "LQR"            #: full-state LQR on the full model (Eqs. 9-13)
    LQG_FULL = "LQG full"  #: LQR with the full-order Kalman filter
    LQG = "LQG"            #: the reduced-order LQG controller of the paper (Eqs. 14-24)
    LQG_5_SENSOR = "LQG 5-sensor"  #: the reduced LQG with the two extra sensors at grid points 1, 3
    MFDRF = "MFDRF"        #: minimum-force direct rate feedback (Eqs. 31-34)
    LQDRF = "LQDRF"        #: LQ direct rate feedback (Eqs. 35-37)

    @property
    def label(self) -> str:
        """The name the tables and figures show."""
        return self.value


#: The LQ designs of chapter 2, in the tables' order.
LQ_DESIGNS = (Design.LQR, Design.LQG_FULL, Design.LQG, Design.LQG_5_SENSOR)
#: The direct rate feedback designs of chapter 3.
DRF_DESIGNS = (Design.MFDRF, Design.LQDRF)
#: The designs of the digital controller (chapter 4).
DIGITAL_DESIGNS = (Design.MFDRF, Design.LQDRF, Design.LQG)
#: The loops of the virtual laboratory (chapter 5).
VLAB_DESIGNS = (Design.OPEN_LOOP,) + DIGITAL_DESIGNS


def labels(designs: tuple) -> tuple[str, ...]:
    """The labels of ``designs`` (members or labels), in order."""
    return tuple(str(d) for d in designs)  # a Design's str() is its label


def check_design(design: Design | str, allowed: tuple, name: str = "design") -> Design:
    """``design`` (a :class:`Design` of ``allowed`` or its label) as the member; ``ValueError``
    naming the argument ``name`` and the allowed labels otherwise."""
    check_choice(design, name, labels(allowed))
    return Design(design)


def design_named(design: Design | str, allowed: tuple, what: str = "design") -> Design:
    """:func:`check_design` for a look-up: ``KeyError`` naming the allowed labels."""
    try:
        return check_design(design, allowed)
    except (ValueError, TypeError):
        raise KeyError(f"{what}s are {labels(allowed)}; got {design!r}.") from None


@dataclass(frozen=True)
class LQDRFVariant:
    """An LQDRF check of chapter 3: the design with ``n_f`` initial conditions in its index
    (Eq. 36; ``None``: the scenario's ``lqdrf_n_f``), solved by the interior penalty
    (``exact=False``) or polished to the exact optimum, its KKT point (``exact=True``)."""

    n_f: int | None = None
    exact: bool = False

    @property
    def label(self) -> str:
        """The name the tables show."""
        if self.n_f is None:
            return "LQDRF (exact optimum)" if self.exact else "LQDRF"
        if self.exact:
            return f"LQDRF (exact optimum, n_f = {self.n_f})"
        return f"LQDRF (n_f = {self.n_f})"
