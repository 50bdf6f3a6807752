"""Chapter 6: the paper's methods beyond the laboratory (Secs. I-III at 10^2 to 10^5 DOF).

The paper expects the advantage of direct rate feedback to be "more dramatic for real-life
systems for which the ratio of the numbers of modeled to unmodeled modes is much smaller"
(Sec. III). Two ways to get there:

* :func:`ssclib.study.refinement.refinement`: the lab beam of Sec. III refined from its eight 10-in. elements to several
  hundred (the scenario's ``beam_elements_per_bay``), the controllers designed as in chapters 2-3
  on each refined model: the frequencies, the reduced LQG's unstable modes (Eqs. 20-24) and the
  MFDRF optimum (Eqs. 27-28) as the model approaches the continuum;
* :func:`large_designs`: the paper's three designs (reduced-model LQG, MFDRF, LQDRF) on any
  structure with colocated force actuators and velocity sensors, dense or sparse (a
  :class:`ssclib.core.sparse.SparseStructure` of 10^4-10^5 DOF), by the modal path of
  :mod:`ssclib.laws.modal` (the lowest modes by shift-invert Lanczos, a static residual
  correction for the rest) and the spillover scan of :mod:`ssclib.laws.spillover`.

Units: inches, pounds, seconds; frequencies in Hz or rad/s as named, roots in 1/s. The designs
run in the time unit of :class:`LargeSettings` (an explicit conversion, as the paper's cs).
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
import pandas as pd

from ..core._checks import check_bool, check_count, check_positive, readonly
from ..core.structure import Modes
from ..laws.drf import lqdrf, mfdrf
from ..laws.drfdesign import DRFDesign
from ..laws.lq import lqr, select_control_weight
from ..laws._validate import check_indices
from ..laws.modal import ModalPlant, check_modal, modal_plant
from ..laws.placement import check_dof_labels, modal_participation
from ..laws.spillover import ReducedLQG, SpilloverScan, first_modes, reduced_modal_lqg, spillover_scan
from ..optim._threads import one_blas_thread
from .designs import Design
from .large_rules import (
    DesignTargetError,
    check_modes_given,
    check_structure_like,
    LargeSettings,
    describe_modes,
    lqdrf_keep,
    reached_modes,
    with_drops,
    pair_reach,
    ray_damping,
)

__all__ = ["LARGE_DESIGNS", "LargeDesigns", "large_designs", "large_modal_plant", "large_lqg", "large_mfdrf",
           "large_lqdrf", "stored_benchmark", "benchmark_facts"]

#: The designs of :func:`large_designs`, in the order of the book's tables.
#: The designs of chapter 6, in the tables' order (the paper's three; the tables add the open loop).
LARGE_DESIGNS = (Design.LQG, Design.MFDRF, Design.LQDRF)



@one_blas_thread
def _modes_of(structure: Any, k: int, sigma: float | None = None) -> Modes:
    """The lowest ``k`` modes: by shift-invert Lanczos for a sparse structure (shift ``sigma``,
    passed through to ``lowest_modes``), ``eigh`` for a dense one. On one BLAS thread: measured
    at 15,111 DOF and 250 modes on the shared 2-core machine, 16 s with one thread, 51 s with
    two."""
    if hasattr(structure, "lowest_modes"):
        return structure.lowest_modes(k) if sigma is None else structure.lowest_modes(k, sigma=sigma)
    return structure.modes().lowest(k)


@dataclass(frozen=True)
class LargeDesigns:
    """The three designs of :func:`large_designs` on one structure, with their scans.

    Attributes
    ----------
    n_dof : int
        Degrees of freedom of the structure.
    actuators : tuple of str
        The colocated pairs.
    settings : LargeSettings
    omega : ndarray
        The scanned modes' frequencies (rad/s).
    modes : Modes
        The lowest ``settings.scan_basis`` modes of the structure.
    lqg : ReducedLQG
    mfdrf, lqdrf : DRFDesign
    lq_r : float
        The control weight of LQG and LQDRF (design time unit).
    scans : dict
        :class:`ssclib.laws.spillover.SpilloverScan` per design (``LARGE_DESIGNS``) and
        ``'open loop'``.
    seconds : dict
        Wall time per stage: ``modes``, ``plants``, and each design (s).
    reach : pandas.DataFrame
        The controlled modes' participation at the pairs (:func:`~ssclib.study.large_rules.pair_reach`).
    floors : dict
        1-based modes each design targets: ``'LQG'`` (its reduced model), ``'MFDRF'`` and
        ``'LQDRF'`` (their damping floors).
    notes : tuple of str
        Each rule applied to reach a target (a mode left out, a bracket widened, a point
        accepted unpolished), in words; empty when every target was met as set.
    """

    n_dof: int
    actuators: tuple
    settings: LargeSettings
    omega: np.ndarray
    modes: Modes = field(repr=False)
    lqg: ReducedLQG
    mfdrf: DRFDesign
    lqdrf: DRFDesign
    lq_r: float
    scans: dict = field(repr=False)
    seconds: dict = field(repr=False)
    reach: pd.DataFrame | None = field(default=None, repr=False)
    floors: dict = field(default_factory=dict, repr=False)
    notes: tuple = ()

    def gain(self, design: str) -> np.ndarray:
        """The rate gain ``D`` (lb-s/in.) of ``'MFDRF'`` or ``'LQDRF'``."""
        if design not in (Design.MFDRF, Design.LQDRF):
            raise KeyError(f"rate gains are those of 'MFDRF' and 'LQDRF', got {design!r}.")
        return (self.mfdrf if design == Design.MFDRF else self.lqdrf).D

    def report(self, width: int = 88) -> str:
        """What the designs did besides meeting their targets as set (one paragraph per rule
        applied) and what the scans cover, wrapped to ``width`` characters."""
        import textwrap

        width = check_count(width, "width (characters)", 20)
        cover = self.scans["open loop"].coverage
        lines = list(self.notes) or ["every target met as set"]
        lines.append(f"scans: {cover}; the modes above them are not covered")
        return "\n".join(textwrap.fill(ln, width, subsequent_indent="  ") for ln in lines)

    def rescan(self, structure: Any, zeta_unmodelled: float) -> dict:
        """The scans again with another damping of the unmodelled modes (the designs unchanged).

        Parameters
        ----------
        structure : Structure or SparseStructure
            The structure the designs were made on.
        zeta_unmodelled : float
            Damping ratio of the modes beyond ``n_controlled`` and of the residual.

        Returns
        -------
        dict
            :class:`ssclib.laws.spillover.SpilloverScan` per design and ``'open loop'``.
        """
        st = replace(self.settings, zeta_unmodelled=zeta_unmodelled)
        model = modal_plant(structure, self.modes, self.actuators, self.actuators, st.damping(self.modes.omega.size),
                            residual=True, residual_zeta=st.residual_damping, time_unit=st.time_unit)
        return _scans(model, st.n_scan, self.lqg, self.mfdrf.D, self.lqdrf.D)

    def table(self, scans: dict | None = None) -> pd.DataFrame:
        """One row per design: the least damping of the controlled modes and of the other scanned
        ones, the unstable modes among the scanned ones, the largest real part of their roots,
        the rate-feedback guarantee and the design time; ``scans`` of :meth:`rescan` instead of
        the design's own. The numbers speak for the lowest ``n_scan`` modes scanned only
        (``table().attrs['coverage']`` says which)."""
        n_c = self.settings.n_controlled
        scans = self.scans if scans is None else scans
        if not isinstance(scans, dict):
            raise TypeError(f"scans must be the dict of rescan(), got {type(scans).__name__}.")
        missing = [d for d in ("open loop",) + LARGE_DESIGNS if not isinstance(scans.get(d), SpilloverScan)]
        if missing:
            raise KeyError(f"scans must hold a SpilloverScan for 'open loop', 'LQG', 'MFDRF' and 'LQDRF' (those of "
                           f"rescan()); missing or not a scan: {', '.join(repr(str(d)) for d in missing)}.")
        rows = []
        for d in ("open loop",) + LARGE_DESIGNS:
            s = scans[d]
            rows.append({"design": str(d), "controlled zeta min": float(s.zeta[:n_c].min()),
                         "unmodelled zeta min": float(s.zeta[n_c:].min()) if s.n_modes > n_c else np.nan,
                         "unstable": len(s.unstable_modes), "scanned": s.n_modes,
                         "max real part": s.max_real_part_scanned,
                         "guarantee": "-" if d in ("open loop", "LQG") else ("yes" if s.guaranteed else "no"),
                         "seconds": self.seconds.get(d, np.nan)})
        out = pd.DataFrame(rows)
        out.attrs["coverage"] = scans["open loop"].coverage
        return out


def _scans(model: ModalPlant, n: int, lqg: ReducedLQG, D_mf: np.ndarray, D_lq: np.ndarray) -> dict:
    zero = np.zeros((len(model.plant.actuators), len(model.plant.sensors)))
    return {Design.OPEN_LOOP.label: spillover_scan(model, zero, n), Design.LQG.label: spillover_scan(model, lqg.controller, n),
            Design.MFDRF.label: spillover_scan(model, D_mf, n), Design.LQDRF.label: spillover_scan(model, D_lq, n)}


def _settings(settings: LargeSettings | None) -> LargeSettings:
    st = LargeSettings() if settings is None else settings
    if not isinstance(st, LargeSettings):
        raise TypeError(f"settings must be a LargeSettings, got {type(st).__name__}.")
    return st


def _actuators(structure: Any, actuators: Any) -> tuple[str, ...]:
    return check_dof_labels(actuators, "actuators", check_structure_like(structure))


def large_modal_plant(structure: Any, modes: Modes, actuators: Sequence[str],
                      settings: LargeSettings | None = None, k: int | None = None) -> ModalPlant:
    """The modal plant of :func:`large_designs` (step 1): the lowest ``k`` of ``modes`` with
    the static residual of the rest, the damping and the time unit of ``settings``.

    Parameters
    ----------
    structure : Structure or SparseStructure
        Mass and stiffness (in., lb, s) with named DOF.
    modes : Modes
        The lowest modes of ``structure`` (rad/s), at least ``k``.
    actuators : str or sequence of str
        DOF of the colocated force actuators and velocity sensors (one label or several).
    settings : LargeSettings, optional
    k : int, optional
        Modes retained, between 1 and the number of ``modes`` (default all of them):
        ``settings.k_design`` for the DRF design model, ``settings.scan_basis`` for the scans.

    Returns
    -------
    ssclib.laws.modal.ModalPlant
        In ``settings.time_unit`` seconds per unit.

    Raises
    ------
    TypeError
        ``structure`` not structure-like, ``modes`` not a Modes, ``settings`` not a
        :class:`LargeSettings`; ``k`` not an integer.
    ValueError
        ``k`` out of range; as :func:`ssclib.laws.modal.modal_plant`.
    KeyError
        An actuator is not a DOF of ``structure``.

    Examples
    --------
    >>> from ssclib.model.grid import space_grid
    >>> s = space_grid(6)
    >>> mp = large_modal_plant(s, s.lowest_modes(12), list(s.info["ports"].values()), k=8)
    >>> mp.n_retained, mp.n_residual
    (8, 6)
    """
    st = _settings(settings)
    modes = check_modes_given(modes)
    k = modes.omega.size if k is None else check_count(k, "k (modes retained)", 1, modes.omega.size)
    acts = _actuators(structure, actuators)
    return modal_plant(structure, modes.lowest(k), acts, acts, st.damping(k), residual=True,
                       residual_zeta=st.residual_damping, time_unit=st.time_unit)


@one_blas_thread
def large_lqg(structure: Any, modes: Modes, actuators: Sequence[str], design_model: ModalPlant,
              settings: LargeSettings | None = None, controlled: Sequence[int] | None = None,
              notes: list | None = None) -> tuple[ReducedLQG, float]:
    """The reduced-model LQG of :func:`large_designs` (step 2, Eqs. 9-24) and its control weight.

    LQR with ``Q = I`` on the controlled modes and ``R = r I``, ``r`` by the paper's rule (the
    largest that gives the controlled modes ``zeta_floor``,
    :func:`ssclib.laws.lq.select_control_weight`, in ``settings.lq_r_bounds``, widened
    geometrically up to ``settings.lq_r_widen_to``) unless ``settings.lq_r`` is given; the
    alpha-shift Kalman filter ``kalman_ratio`` times faster
    (:func:`ssclib.laws.spillover.reduced_modal_lqg` on ``design_model``, alpha in
    ``settings.alpha_bracket`` widened up to ``settings.alpha_widen_to``).

    Parameters
    ----------
    structure, modes, actuators
        As :func:`large_modal_plant` (at least ``n_controlled`` modes).
    design_model : ssclib.laws.modal.ModalPlant
        Of :func:`large_modal_plant` (its first ``n_controlled`` modes are the LQG's model).
    settings : LargeSettings, optional
    controlled : sequence of int, optional
        0-based modes of the reduced model (default the first ``n_controlled``; :func:`large_designs`
        passes those the pairs reach).
    notes : list, optional
        Receives one sentence per rule applied (a bracket widened).

    Returns
    -------
    lqg : ssclib.laws.spillover.ReducedLQG
    r : float
        The control weight, in the design time unit.

    Raises
    ------
    TypeError
        ``settings`` is not a :class:`LargeSettings`, ``modes`` not a Modes, ``design_model`` not
        a ModalPlant, ``notes`` not a list; ``controlled`` not a sequence of integers.
    ValueError
        ``actuators`` not those of ``design_model``; ``controlled`` empty, repeated or out of
        ``0 .. n_controlled - 1``.
    ssclib.study.large_rules.DesignTargetError
        No weight meets the rule, or no alpha the filter's, in their widened brackets: the
        message says which, with the modes' participation at the pairs.

    Examples
    --------
    >>> from ssclib.model.grid import space_grid
    >>> s = space_grid(6)
    >>> ports, m = list(s.info["ports"].values()), s.lowest_modes(12)
    >>> lqg, r = large_lqg(s, m, ports, large_modal_plant(s, m, ports))
    >>> lqg.n_reduced, r > 0
    (6, True)
    """
    st = _settings(settings)
    acts = _actuators(structure, actuators)
    modes = check_modes_given(modes)
    design_model = check_modal(design_model)
    if acts != tuple(design_model.plant.actuators):
        raise ValueError(f"actuators {acts} must be those of design_model, {tuple(design_model.plant.actuators)}.")
    nc, n_in = st.n_controlled, len(acts)
    if modes.omega.size < nc:
        raise ValueError(f"modes must hold at least n_controlled = {nc} modes, got {modes.omega.size}.")
    sel = list(range(nc)) if controlled is None else [int(j) for j in check_indices(
        controlled, "controlled (0-based controlled modes)", nc)]
    if notes is not None and not isinstance(notes, list):
        raise TypeError(f"notes must be a list (the notes are appended to it), got {type(notes).__name__}.")
    notes = [] if notes is None else notes
    n_r = len(sel)
    Q_lqg, W = np.eye(2 * n_r), st.kalman_w * np.eye(2 * n_r)
    V = st.kalman_v * np.eye(n_in)

    def stop(what: str, exc: Exception) -> DesignTargetError:
        reach = pair_reach(structure, modes, acts, nc, st.reach_tol)
        least = [int(j) + 1 for j in sorted(sel, key=lambda j: reach["participation"].iloc[j])[:2]]
        return DesignTargetError(f"LQG: {what} has no solution ({str(exc).rstrip('.')}); least reached: "
                                 f"{describe_modes(reach, least)}.", "LQG", least, reach)

    if st.lq_r is None:
        red = modal_plant(structure, modes.lowest(nc), acts, acts, st.damping(nc), residual=False,
                          time_unit=st.time_unit).plant
        red = first_modes(red, np.array(sel))

        def zeta_of(r):  # the regulator's damping of the controlled modes
            lam = np.linalg.eigvals(red.A - red.B @ lqr(red, Q_lqg, r * np.eye(n_in)).F)
            lam = lam[lam.imag > 0]
            return -lam.real / np.abs(lam)
        try:
            w = select_control_weight(zeta_of, st.zeta_floor, st.lq_r_bounds, st.lq_r_grid, st.lq_r_xtol,
                                      widen_to=st.lq_r_widen_to)
        except ValueError as exc:
            raise stop("the control-weight rule", exc) from None
        r = w.r
        if tuple(w.r_bounds) != tuple(float(b) for b in st.lq_r_bounds):
            notes.append(f"LQG: no control weight in r in [{st.lq_r_bounds[0]:g}, {st.lq_r_bounds[1]:g}] gives "
                         f"zeta_floor; the bracket was widened geometrically to [{w.r_bounds[0]:.3g}, "
                         f"{w.r_bounds[1]:.3g}] (r = {r:.3g}).")
    else:
        r = float(st.lq_r)
    try:
        lqg = reduced_modal_lqg(design_model, sel, Q_lqg, r * np.eye(n_in), W, V, ratio=st.kalman_ratio,
                                bracket=st.alpha_bracket, widen_to=st.alpha_widen_to, alpha_xtol=st.alpha_xtol)
    except ValueError as exc:
        raise stop("the alpha-shift rule", exc) from None
    a_lo, a_hi = st.alpha_bracket
    if not a_lo <= lqg.alpha <= a_hi:
        notes.append(f"LQG: no alpha shift in [{a_lo:g}, {a_hi:g}] gives a filter {st.kalman_ratio:g} times "
                     f"faster; the bracket was widened geometrically (alpha = {lqg.alpha:.3g} per time unit).")
    return lqg, r


def large_mfdrf(design_model: ModalPlant, settings: LargeSettings | None = None,
                floors: Sequence[int] | None = None) -> DRFDesign:
    """The MFDRF design of :func:`large_designs` (step 3, Eqs. 27-28) on its design model.

    Floors ``zeta_floor`` on the first ``n_controlled`` modes (or on ``floors``), ``n_starts``
    starts and the solver settings of ``settings.drf_options()``, ``Phi = M = I`` of the modal
    plant's size.

    Parameters
    ----------
    design_model : ssclib.laws.modal.ModalPlant
        Of :func:`large_modal_plant` (``k = settings.k_design``).
    settings : LargeSettings, optional
    floors : sequence of int, optional
        0-based modes with damping floors (default the first ``n_controlled``).

    Returns
    -------
    ssclib.laws.drfdesign.DRFDesign
        ``D`` in lb-s/in.

    Raises
    ------
    TypeError, ValueError
        ``design_model`` not a ModalPlant, ``settings`` not a :class:`LargeSettings`; ``floors``
        not distinct indices of the model's modes.
    ssclib.optim.multistart.OptimizationError
        No start reached a feasible optimum (:func:`large_designs` then applies its rule).

    Examples
    --------
    >>> import numpy as np
    >>> from ssclib.model.grid import space_grid
    >>> s = space_grid(4)
    >>> st = LargeSettings(n_controlled=2, k_design=6, n_scan=6, n_starts=1)
    >>> d = large_mfdrf(large_modal_plant(s, s.lowest_modes(6), list(s.info["ports"].values()), st), st)
    >>> bool(np.all(d.zeta >= 0.03 - 1e-6))
    True
    """
    st = _settings(settings)
    design_model = check_modal(design_model)
    eye = np.eye(design_model.size)
    fl = range(st.n_controlled) if floors is None else check_indices(floors, "floors (0-based modes)",
                                                                       design_model.size).tolist()
    return mfdrf(design_model.plant, eye, st.zeta_floor, fl, M=eye, options=st.drf_options())


def large_lqdrf(design_model: ModalPlant, r: float, settings: LargeSettings | None = None,
                floors: Sequence[int] | None = None, initial: Sequence[int] | None = None,
                keep: Sequence[int] | None = None) -> DRFDesign:
    """The LQDRF design of :func:`large_designs` (step 3, Eqs. 33-35) on its design model.

    ``Q`` twice the energy (``diag(I, Omega^2)`` in modal coordinates, design time unit), ``R =
    r I``, the mode-shape initial conditions of the controlled modes, floors ``zeta_floor``.

    Parameters
    ----------
    design_model : ssclib.laws.modal.ModalPlant
        As :func:`large_mfdrf`.
    r : float
        The control weight (the LQG's, from :func:`large_lqg`), > 0.
    settings : LargeSettings, optional
    floors, initial : sequence of int, optional
        0-based modes with damping floors and with mode-shape initial conditions (default the
        first ``n_controlled`` for both).
    keep : sequence of int, optional
        0-based coordinates of the design model the index is taken over (default all);
        :func:`large_designs` leaves out the undamped modes the pairs cannot reach.

    Returns
    -------
    ssclib.laws.drfdesign.DRFDesign

    Raises
    ------
    TypeError, ValueError
        ``design_model`` not a ModalPlant, ``settings`` not a :class:`LargeSettings`; ``r`` not a
        finite number > 0; ``keep``, ``floors`` or ``initial`` not distinct indices of the
        model's modes, or ``floors`` and ``initial`` not among ``keep``.
    ssclib.optim.multistart.OptimizationError
        No start reached a feasible optimum.

    Examples
    --------
    >>> import numpy as np
    >>> from ssclib.model.grid import space_grid
    >>> s = space_grid(4)
    >>> st = LargeSettings(n_controlled=2, k_design=6, n_scan=6, n_starts=1)
    >>> d = large_lqdrf(large_modal_plant(s, s.lowest_modes(6), list(s.info["ports"].values()), st), 1.0, st)
    >>> bool(np.all(d.zeta >= 0.03 - 1e-6))
    True
    """
    st = _settings(settings)
    design_model = check_modal(design_model)
    r = check_positive(r, "r (control weight)")
    size = design_model.size
    keep = list(range(size)) if keep is None else sorted(int(j) for j in check_indices(keep, "keep (0-based modes)",
                                                                                        size))
    pos = {j: i for i, j in enumerate(keep)}

    def kept(values, name):
        idx = [int(j) for j in check_indices(range(st.n_controlled) if values is None else values, name, size)]
        out = [j for j in idx if j not in pos]
        if out:
            raise ValueError(f"{name} must be among the modes kept (keep), got {out[:5]} outside them.")
        return [pos[j] for j in idx]

    fl = kept(floors, "floors (0-based modes)")
    ini = kept(initial, "initial (0-based modes)")
    plant = design_model.plant if len(keep) == design_model.size else first_modes(design_model.plant, np.array(keep))
    k = len(keep)
    eye = np.eye(k)
    n_in = len(design_model.plant.actuators)
    omega_tu = design_model.omega[keep] * st.time_unit
    Q = np.diag(np.concatenate([np.ones(k), omega_tu ** 2]))
    if ini == list(range(st.n_controlled)):
        x0: Any = st.n_controlled
    else:  # the same mode-shape initial conditions, of the chosen modes: [0; e_j] in modal coordinates
        x0 = np.zeros((2 * k, len(ini)))
        x0[[k + i for i in ini], range(len(ini))] = 1.0
    return lqdrf(plant, eye, st.zeta_floor, Q, r * np.eye(n_in), fl, x0=x0, M=eye, q_bounds=st.q_bounds,
                 options=st.drf_options())


def large_designs(structure: Any, actuators: str | Sequence[str], settings: LargeSettings | None = None,
                  progress: bool = False) -> LargeDesigns:
    """The paper's three designs on a structure of any size, by the modal path, and their scans.

    1. The lowest ``scan_basis`` modes (shift-invert Lanczos with the shift ``sigma`` for a
       sparse structure, ``eigh`` for a dense one); modal plants
       (:func:`ssclib.laws.modal.modal_plant`) in the design time unit: one of ``k_design``
       modes for the DRF designs, one of ``scan_basis`` modes for the scans, both with the
       static residual of the modes left out.
    2. Reach: the controlled modes' participation at the pairs (:func:`~ssclib.study.large_rules.pair_reach`). A mode
       below ``reach_tol`` is out of reach: it is left out of every design's targets (the
       LQG's reduced model, the damping floors, LQDRF's initial conditions), and said so in
       :attr:`LargeDesigns.notes`; when no controlled mode is reached the designs stop with
       :class:`~ssclib.study.large_rules.DesignTargetError`.
    3. LQG (Eqs. 9-24): LQR with ``Q = I`` on the reached controlled modes and ``R = r I``
       (the paper's rule for ``r`` unless given), the alpha-shift Kalman filter three times
       faster (:func:`ssclib.laws.spillover.reduced_modal_lqg`); each rule's bracket widened
       geometrically up to its limit when it holds no solution (stated in the notes).
    4. MFDRF (Eqs. 27-28) and LQDRF (Eqs. 33-35: ``Q`` twice the energy, ``diag(I, Omega^2)``
       in modal coordinates, the same ``R``, the reached modes' mode-shape initial
       conditions), floors ``zeta_floor`` on the reached controlled modes. LQDRF leaves out of
       its index the undamped modes of the design model out of reach (their index would be
       infinite whatever the gain). A design with no feasible gain drops one floor and tries
       again, at most ``max_dropped`` times, then stops with :class:`~ssclib.study.large_rules.DesignTargetError`: the
       floor of a mode no pair moves, else of the mode that gets the least damping (below the
       floor) along the ray of the first-order diagonal gain (:func:`~ssclib.study.large_rules.ray_damping`), else the
       most violated one. A polish that fails is replaced by the best feasible point
       (``accept_unpolished``), with its KKT evidence in the design.
    5. Each design scanned on the ``n_scan`` lowest modes
       (:func:`ssclib.laws.spillover.spillover_scan`); the scans say which modes they cover.

    The time of steps 3-5 grows with the modes kept (``k_design``, ``scan_basis``), not with
    the DOF; ``maxiter`` (and ``time_budget``) cap the optimisations.

    Parameters
    ----------
    structure : Structure or SparseStructure
        Mass and stiffness (in., lb, s) with named DOF.
    actuators : str or sequence of str
        DOF of the colocated force actuators and velocity sensors: one label (a string, never
        split into characters) or several.
    settings : LargeSettings, optional
    progress : bool
        Print one line per stage as it ends.

    Returns
    -------
    LargeDesigns

    Raises
    ------
    TypeError
        ``structure`` not structure-like; ``actuators`` not a label or a sequence of labels;
        ``settings`` not a LargeSettings; ``progress`` not a bool.
    KeyError
        An actuator is not a DOF of ``structure`` (the message gives the number of labels and
        a few close matches).
    ValueError
        Fewer DOF than scanned modes.
    DesignTargetError
        A target cannot be met by the rules above; the message names the modes and their
        participation at the pairs.
    """
    st = _settings(settings)
    acts = _actuators(structure, actuators)
    progress = check_bool(progress, "progress")
    n = int(structure.M.shape[0])
    if n <= st.scan_basis:
        raise ValueError(f"the structure has {n} DOF; scan fewer modes than that (n_scan={st.n_scan}, "
                         f"scan basis {st.scan_basis}).")
    seconds, notes = {}, []
    floors = {}

    def lap(name, t0):
        seconds[name] = time.perf_counter() - t0
        if progress:
            print(f"{name}: {seconds[name]:.1f} s", flush=True)

    t0 = time.perf_counter()
    modes = _modes_of(structure, st.scan_basis, st.sigma)
    lap("modes", t0)
    t0 = time.perf_counter()
    labels = tuple(structure.dof_labels)
    reach = pair_reach(structure, modes, acts, st.n_controlled, st.reach_tol)
    reached = reached_modes(reach, st.n_controlled)
    out = [j + 1 for j in range(st.n_controlled) if j not in reached]
    if not reached:
        raise DesignTargetError(f"no controlled mode is within reach of the pairs (participation below reach_tol "
                                f"{st.reach_tol:g}): {describe_modes(reach, out)}. Move or add pairs "
                                "(ssclib.laws.placement.propose_pairs).", "pairs", out, reach)
    if out:
        notes.append(f"out of reach of the pairs (participation below reach_tol {st.reach_tol:g}): "
                     f"{describe_modes(reach, out)}; left out of the LQG's reduced model, the damping floors "
                     "and LQDRF's initial conditions.")
    scan_model = large_modal_plant(structure, modes, acts, st, st.scan_basis)
    design_model = large_modal_plant(structure, modes, acts, st, st.k_design)
    part_design = np.concatenate([modal_participation(design_model.modes, labels, acts),
                                  np.ones(design_model.n_residual)])
    lap("plants", t0)
    t0 = time.perf_counter()
    lqg, r = large_lqg(structure, modes, acts, design_model, st, reached, notes)
    floors["LQG"] = tuple(j + 1 for j in reached)
    lap("LQG", t0)
    t0 = time.perf_counter()
    probe = lambda fl: ray_damping(design_model, fl, st.zeta_floor)  # noqa: E731 - the drop rule's probe
    mf = with_drops("MFDRF", lambda fl: large_mfdrf(design_model, st, fl), reached, reach, st, notes,
                     probe=probe)
    floors["MFDRF"] = tuple(m + 1 for m in mf.modes)
    if mf.info.get("polish"):
        notes.append(f"MFDRF: {mf.info['polish']} (KKT residual {mf.kkt_residual:.1e}).")
    lap("MFDRF", t0)
    t0 = time.perf_counter()
    keep = lqdrf_keep(design_model, part_design, st)
    gone = [j + 1 for j in range(design_model.size) if j not in keep]
    if gone:
        shown = ", ".join(map(str, gone[:8])) + (" ..." if len(gone) > 8 else "")
        notes.append(f"LQDRF: {len(gone)} undamped mode(s) of the design model out of reach of the pairs "
                     f"(participation below {st.reach_tol:g}: modes {shown}) left out of its index, which they "
                     "would make infinite whatever the gain.")
    pos = {j: i for i, j in enumerate(keep)}
    lq = with_drops("LQDRF", lambda fl: large_lqdrf(design_model, r, st, fl, reached, keep),
                     reached, reach, st, notes, probe=probe)
    floors["LQDRF"] = tuple(keep[m] + 1 for m in lq.modes)
    if lq.info.get("polish"):
        notes.append(f"LQDRF: {lq.info['polish']} (KKT residual {lq.kkt_residual:.1e}).")
    del pos
    lap("LQDRF", t0)
    t0 = time.perf_counter()
    scans = _scans(scan_model, st.n_scan, lqg, mf.D, lq.D)
    lap("scans", t0)
    return LargeDesigns(n_dof=n, actuators=acts, settings=st, omega=readonly(np.array(scans["LQG"].omega)),
                        modes=modes, lqg=lqg, mfdrf=mf, lqdrf=lq, lq_r=r, scans=scans, seconds=seconds,
                        reach=reach, floors=floors, notes=tuple(notes))


# -- the stored benchmark -----------------------------------------------------------------------
def stored_benchmark() -> pd.DataFrame:
    """The run of ``benchmarks/bench_scale.py`` that ships with the package
    (``ssclib/data/bench_scale.csv``: ``dof``, ``stage``, ``seconds``, ``peak_mib``; its machine
    and command in ``benchmarks/results/README.md``)."""
    from importlib import resources

    with resources.files("ssclib").joinpath("data", "bench_scale.csv").open() as f:
        return pd.read_csv(f, comment="#")


def _at(bench: pd.DataFrame, stage: str, dof: float) -> pd.Series:
    rows = bench[bench["stage"] == stage]
    if rows.empty:
        raise KeyError(f"the benchmark has no stage {stage!r}; it has {sorted(set(bench['stage']))}.")
    return rows.iloc[int(np.argmin(np.abs(np.log(rows["dof"].to_numpy(float) / dof))))]


def benchmark_facts(bench: pd.DataFrame) -> dict:
    """The numbers chapter 6 quotes from a benchmark table: one evaluation by each path near
    2,000 DOF (s), the MFDRF design near 10,000 and at the largest size (s), its growth between
    them, and the peak memory at the largest size (MiB)."""
    if not isinstance(bench, pd.DataFrame):
        raise TypeError(f"bench must be a pandas DataFrame (stored_benchmark()), got {type(bench).__name__}.")
    missing = [c for c in ("dof", "stage", "seconds", "peak_mib") if c not in bench.columns]
    if missing or bench.empty:
        raise ValueError(f"bench must be a benchmark table with columns dof, stage, seconds, peak_mib and rows; "
                         f"missing: {', '.join(missing) or 'rows'}.")
    top = float(bench["dof"].max())
    mf10, mf_top = _at(bench, "mfdrf", 1e4), _at(bench, "mfdrf", top)
    return {"eval_modal": float(_at(bench, "eval_modal", 2e3)["seconds"]),
            "eval_dense": float(_at(bench, "eval_dense", 2e3)["seconds"]),
            "mf10k": float(mf10["seconds"]), "mf100k": float(mf_top["seconds"]),
            "growth": float(mf_top["seconds"] / mf10["seconds"]),
            "peak100k": float(bench.loc[bench["dof"] == top, "peak_mib"].max())}
