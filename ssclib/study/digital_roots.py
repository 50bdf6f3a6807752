"""The results of the sampled-data loops of chapter 4: their roots per mode, the reduced LQG
controller, and the checks of the laws' names and the loop settings (Sec. IV; Eqs. 11-13, 21,
37-42).

:class:`DigitalRoots` holds the roots of the sampled loop of the full structure and the
PC-1000 per structural mode, unfolded from ``z`` to the s plane (1/s);
:class:`LQGControllerDesign` the reduced LQG controller the PC-1000 runs (Eqs. 11-13, 21).
Made by the functions of :mod:`ssclib.study.digital` (:func:`ssclib.study.digital.loop`,
:func:`ssclib.study.digital.lqg_controller`). The
three laws are :data:`ssclib.study.designs.DIGITAL_DESIGNS`.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any
from dataclasses import dataclass

import numpy as np

from ..laws.lq import observer_controller
from ..core._checks import check_in_range, check_positive, readonly
from ..core.closedloop import Controller
from ..core.statespace import Plant
from ..digital.discretize import MAX_DELAY_STEPS
from ..digital.sampled import SampledClosedLoop
from .designs import DIGITAL_DESIGNS, Design, check_design, labels

__all__ = ["HOLD_LAG_STEPS", "LQGControllerDesign", "DigitalRoots"]

#: Average lag of a zero-order hold, in sampling periods (the alternative reading of the paper's
#: 1.35 dt as the total equivalent lag is a transport delay of ``1.35 - HOLD_LAG_STEPS``).
HOLD_LAG_STEPS = 0.5


def check_digital_design(design: Design | str) -> Design:
    """``design`` (one of :data:`~ssclib.study.designs.DIGITAL_DESIGNS` or its label) as a
    :class:`~ssclib.study.designs.Design`; ``ValueError`` naming the three laws otherwise."""
    return check_design(design, DIGITAL_DESIGNS)


def check_designs(designs: Sequence, allowed: Sequence = DIGITAL_DESIGNS) -> tuple:
    """A sequence of designs (members or labels of ``allowed``) as a tuple of
    :class:`~ssclib.study.designs.Design` members (a single name is refused: it would be read
    letter by letter)."""
    if isinstance(designs, str) or not isinstance(designs, Sequence):
        raise TypeError(f"designs must be a sequence of design names from {labels(allowed)}, got {designs!r}.")
    return tuple(check_design(d, allowed, "designs entries") for d in designs)


def check_corner(value: Any, default: float | None, name: str) -> float | None:
    """A filter corner (Hz): a positive number, None (no filter) or ``'default'`` (``default``)."""
    if isinstance(value, str):
        if value == "default":
            return default
        raise ValueError(f"{name} must be a corner frequency in Hz, None (no filter) or 'default', got {value!r}.")
    return None if value is None else check_positive(value, name)


@dataclass(frozen=True)
class LQGControllerDesign:
    """The reduced LQG controller (Eqs. 11-13, 21) in cs units.

    Attributes
    ----------
    reduced_plant : Plant
        The reduced plant (translations at grid points 1, 3, 5, 7, 9 and the crosspiece; sensors
        and actuators at 5, 7, 9).
    F : ndarray
        Its regulator gain (``Q = I, R = 0.22 I``).
    K : ndarray
        Its alpha-shift Kalman filter gain.
    """

    reduced_plant: Plant
    F: np.ndarray
    K: np.ndarray

    def __post_init__(self):
        object.__setattr__(self, "F", readonly(self.F))
        object.__setattr__(self, "K", readonly(self.K))

    @property
    def controller(self) -> Controller:
        """The observer-controller as a system (:func:`ssclib.laws.lq.observer_controller`)."""
        return observer_controller(self.reduced_plant, self.F, self.K)


@dataclass(frozen=True)
class DigitalRoots:
    """Roots of the sampled-data loop of the full structure and the PC-1000, per mode.

    Attributes
    ----------
    design : Design
    dt, delay : float
        Sampling period and transport delay, s.
    sensor_fc_hz, output_fc_hz : float or None
        Corner frequencies of the sensor and output RC filters (None: no filter).
    roots : ndarray of complex, shape (19,)
        Equivalent continuous root of each mode, 1/s: ``ln(z)/dt`` on the branch nearest the
        mode's continuous closed-loop root (``Im >= 0``). Its real part ``ln|z| / dt`` is
        unambiguous; for a mode above the Nyquist frequency the imaginary part is the unfolded
        one.
    apparent : ndarray of complex, shape (19,)
        The principal branch, ``|Im| <= pi/dt``: what the samples show (aliased for a mode
        above the Nyquist frequency ``pi/dt``).
    aliased : ndarray of bool, shape (19,)
        Modes whose root lies above the Nyquist frequency.
    content : ndarray, shape (19,)
        Modal content of the assigned roots (:func:`ssclib.core.tracking.associate_roots`).
    max_abs_z : float
        Largest ``|z|`` of all loop eigenvalues (plant, filters, delay line, controller).
    loop : SampledClosedLoop
    zero_eigenvalues : int
        Loop eigenvalues at ``z = 0`` (below the smallest positive float: the delay line of an
        integer delay). ``ln 0`` has no s-plane image, so for the assignment to modes they are
        given the real part ``ln(tiny) / dt`` (about ``-708 / dt``); they carry no structural
        motion and are not assigned to a mode (:attr:`roots`).
    """

    design: Design
    dt: float
    delay: float
    sensor_fc_hz: float | None
    output_fc_hz: float | None
    roots: np.ndarray
    apparent: np.ndarray
    aliased: np.ndarray
    content: np.ndarray
    max_abs_z: float
    loop: SampledClosedLoop
    zero_eigenvalues: int = 0

    @property
    def nyquist(self) -> float:
        """Nyquist frequency ``pi / dt``, rad/s."""
        return float(np.pi / self.dt)

    @property
    def is_stable(self) -> bool:
        """True when every eigenvalue of the loop lies inside the unit circle."""
        return bool(self.max_abs_z < 1.0)

    @property
    def max_real_part(self) -> float:
        """``ln(max |z|) / dt``: the largest real part of all loop roots, 1/s."""
        return float(np.log(self.max_abs_z) / self.dt)

    @property
    def unstable_modes(self) -> tuple:
        """Mode numbers (1-based) whose root has a real part >= 0."""
        return tuple(int(i) + 1 for i in np.flatnonzero(self.roots.real >= 0))


def unfold_root(s_apparent: complex, dt: float, reference: complex) -> complex:
    """Branch of ``ln z / dt`` (or of its conjugate) nearest ``reference``, with ``Im >= 0``."""
    w = 2 * np.pi / dt
    out = np.empty_like(s_apparent)
    for i, (s, ref) in enumerate(zip(s_apparent, reference)):
        cands = []
        for base in (s, np.conj(s)):
            k = np.round((abs(ref.imag) - base.imag) / w)
            cands.extend(base + 1j * (k + dk) * w for dk in (-1, 0, 1))
        cands = [c for c in cands if c.imag >= -1e-9]
        out[i] = min(cands, key=lambda c: abs(c.imag - abs(ref.imag)))
    return out


def check_delay_steps(delay_steps: float) -> float:
    return check_in_range(delay_steps, "delay_steps (sampling periods)", 0.0, MAX_DELAY_STEPS)
