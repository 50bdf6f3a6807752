"""Today's robustness measures of the book's designs (chapter 8), each a function of the scenario
(``robust.margins(scenario, Design.LQG)``).

Every loop is broken at the plant input of the full 19-mode laboratory model, in seconds
(:class:`ssclib.robust.margins.InputLoop`): the full-state LQR (``u = -F x``), the reduced LQG
of Eqs. (20)-(21) (its observer-controller designed on the six-mode reduced model, three
colocated velocity sensors), and the MFDRF and LQDRF rate gains (``u = -D y``). The sampled
loops of chapter 4 (the PC-1000 with its 1.35-period delay, the zero-order hold and the RC
filters) are broken at the controller output ``u_k``, before the delay, on the unit circle.

The small-gain and mode-by-mode analyses split the full plant's colocated velocity transfer
matrix into its modes 1-6 (``G_6``, the design model written in modes) and the additive
uncertainty ``Delta`` of modes 7-19 (:mod:`ssclib.robust.certificates`).

The two designs tuned by structured H-infinity enter as they ship
(``ssclib/data/robust_tuned.json``, :func:`load_tuned`), with the performance channel they
minimize (:func:`performance_channel`); their tuning is :mod:`ssclib.study.robust_designs`.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from importlib import resources

import numpy as np
import pandas as pd

from ..core._checks import check_choice, check_positive
from ..core.closedloop import Controller
from ..core.statespace import TIME_UNIT_CS
from ..core.tracking import ModeTracking
from ..robust.certificates import (
    PassivityCheck,
    SmallGainTest,
    first_order_mode_roots,
    modal_velocity_response,
    modal_velocity_system,
    passivity_check,
    small_gain_test,
)
from ..robust.margins import DiskMargins, InputLoop, disk_margins, frequency_grid, loop_at_input
from . import digital, drf, lab, lq
from .cache import cached
from .designs import DIGITAL_DESIGNS, Design
from .scenario import Scenario

__all__ = ["ROBUST_DESIGNS", "SAMPLED_DESIGNS", "TUNED_DESIGNS", "ALL_DESIGNS", "BAND", "TunedSettings",
           "load_tuned", "tuned_controller", "performance_channel", "controller_in_seconds", "modal_data",
           "controller", "input_loop", "grid", "margins", "tracking", "performance", "sampled_dt",
           "sampled_loop", "sampled_margins", "split", "seen_by_delta", "small_gain", "small_gain_threshold",
           "mode_by_mode", "passivity", "robust_table", "robust_wide"]

#: The book's designs whose loops chapter 8 measures (continuous, full 19-mode plant).
ROBUST_DESIGNS = (Design.LQR, Design.LQG, Design.MFDRF, Design.LQDRF)
#: The laws of chapter 4 on the PC-1000.
SAMPLED_DESIGNS = DIGITAL_DESIGNS
#: Names of the two designs tuned by structured H-infinity in tables and figures
#: (:mod:`ssclib.study.robust_designs`).
TUNED_DESIGNS = ("H∞ rate gain", "H∞ 12-state")
#: The book's designs and the two tuned ones.
ALL_DESIGNS = ROBUST_DESIGNS + TUNED_DESIGNS
#: Frequency band of the margins, rad/s: below mode 1 to above mode 19 (3719 rad/s).
BAND = (1.0, 2.0e4)


def controller_in_seconds(controller: Controller, time_unit: float) -> Controller:
    """A controller written in a time unit of ``time_unit`` seconds (inputs velocities per that
    unit), rewritten in seconds: ``(A / tu, B, C, D tu)``.

    The state keeps its meaning; a velocity input in in./s is ``tu`` times smaller in in./unit,
    so ``B`` and ``D`` absorb the factor, and ``A`` becomes a rate per second.
    """
    tu = float(time_unit)
    return Controller(controller.A / tu, controller.B, controller.C, controller.D * tu)


def _check(design, designs, name="design"):
    check_choice(design, name, tuple(str(d) for d in designs))


# -- the two tuned designs as they ship
_DATA = "data/robust_tuned.json"


@dataclass(frozen=True)
class TunedSettings:
    """The choices of the two tuned designs (each with its reason in the docstring of
    :mod:`ssclib.study.robust_designs`).

    Attributes
    ----------
    rate_structure : {'symmetric', 'diagonal'}
        The pattern of ``D`` in (a): symmetric as the paper's MFDRF gains, or decentralized.
    robust_weight : float or None
        ``w_r``, the high-frequency level of ``W(s)`` in (b), in (in./s)/lb like the
        uncertainty: ``||W M||_inf < 1`` asks ``sigma_max(M) < 1 / w_r`` above ``omega_c``.
        ``None``: by :func:`ssclib.study.robust_designs.robust_weight_rule`, the largest peak of
        ``sigma_max(Delta)`` of modes 7-19 damped ``robust_zeta``, with 10 % to spare, so that a
        design with ``||W M||_inf < 1`` passes the small-gain test at the peaks of every
        unmodelled mode.
    robust_zeta : float
        The damping of modes 7-19 the robustness channel is sized for: 0.01, about what the
        reduced LQG needs with the PC-1000's delay and filters (chapter 4, 0.011). The paper's
        low estimate 0.001 (Table 3) asks a ten times smaller ``M`` above mode 6, which a
        12-state controller tuned on six modes does not reach (the norm stays near 10).
    order : int
        Order of the controller (b): the reduced LQG's 12.
    n_starts, seed, maxit : int
        Starts of :func:`ssclib.robust.hinfstruct.hinfstruct` (start 0 from the paper's design: MFDRF's gain for
        (a), the reduced LQG for (b)), their seed and the iterations per start.
    margin : float
        Spectral abscissa every closed loop must be below, 1/s.
    """

    rate_structure: str = "symmetric"
    robust_weight: float | None = None
    robust_zeta: float = 0.01
    order: int = 12
    n_starts: int = 2
    seed: int = 1
    maxit: int = 300
    margin: float = 1e-3

    def __post_init__(self):
        check_choice(self.rate_structure, "rate_structure", ("symmetric", "diagonal"))
        if self.robust_weight is not None:
            check_positive(self.robust_weight, "robust_weight")


def load_tuned() -> dict:
    """The shipped tuned designs: ``settings`` (a :class:`TunedSettings`), the ``robust_weight``
    used, ``rate`` (``D`` in
    lb-s/in., ``hinf``) and ``order`` (``Ak, Bk, Ck, Dk`` in seconds, ``u = Ck xk + Dk y``)."""
    raw = json.loads(resources.files("ssclib").joinpath(_DATA).read_text(encoding="utf-8"))
    rate = dict(raw["rate"], D=np.array(raw["rate"]["D"]))
    order = dict(raw["order"], **{k: np.array(raw["order"][k]) for k in ("Ak", "Bk", "Ck", "Dk")})
    return {"settings": TunedSettings(**raw["settings"]), "robust_weight": raw["robust_weight"],
            "rate": rate, "order": order}


def tuned_controller(design: str) -> np.ndarray | Controller:
    """The negative-feedback controller of a tuned design in seconds: ``D`` (lb-s/in.) for the
    rate gain, a :class:`~ssclib.core.closedloop.Controller` ``(Ak, Bk, -Ck, -Dk)`` for the
    12-state controller."""
    check_choice(design, "design", TUNED_DESIGNS)
    t = load_tuned()
    if design == TUNED_DESIGNS[0]:
        return t["rate"]["D"]
    o = t["order"]
    return Controller(o["Ak"], o["Bk"], -o["Ck"], -o["Dk"])


def performance_channel(scenario: Scenario) -> tuple[np.ndarray, np.ndarray]:
    """``(B1, C1)`` of the performance channel on the full plant in seconds (the docstring of
    :mod:`ssclib.study.robust_designs`): ``B1 = [M^-1 M Phi_6; 0] = [Phi_6; 0]`` (38 x 6) and
    ``C1 = [0, Omega_6^2 Phi_6^T M]`` (6 x 38)."""
    m = lab.models(scenario, 0.0)
    n, k = m.full.n_dof, scenario.n_modelled
    Phi, wn, M = m.modes.Phi[:, :k], m.modes.omega[:k], m.structure.M
    B1 = np.vstack([Phi, np.zeros((n, k))])
    C1 = np.hstack([np.zeros((k, n)), (wn**2)[:, None] * (Phi.T @ M)])
    return B1, C1


# -- the modal split of the plant
def modal_data(scenario: Scenario, higher_modes: float = 0.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(omega_n, zeta, b)`` of the 19 modes: rad/s, damping ratios, and the
    mass-normalized shapes at the three actuator/sensor pairs (19 x 3).

    The structure's damping is modal (``Phi^T C Phi`` diagonal), so the velocity transfer
    matrix is exactly the modal sum of :func:`ssclib.robust.certificates.modal_velocity_response`.
    """
    m = lab.models(scenario, higher_modes)
    Phi, wn = m.modes.Phi, m.modes.omega
    Cm = Phi.T @ m.structure.C @ Phi
    zeta = np.diag(Cm) / (2 * wn)
    idx = [m.structure.dof_labels.index(label) for label in m.full.actuators]
    return wn, np.maximum(zeta, 0.0), Phi[idx, :].T


# -- the controllers in seconds
def controller(scenario: Scenario, design: str) -> tuple:
    """``(plant (A, B, C) in seconds, controller)`` of a design's loop on the full plant.

    LQR: ``C = I`` and the gain ``F`` converted to the state in seconds; LQG: the
    observer-controller in seconds (:func:`controller_in_seconds`); MFDRF, LQDRF: the rate
    gain ``D`` in lb-s/in.
    """
    _check(design, ALL_DESIGNS)
    m = lab.models(scenario, 0.0)
    ps = m.full.in_time_unit(1.0)
    tu = m.full.time_unit
    if design == Design.LQR:
        F = lq.regulator(scenario, "full").F
        n = m.full.n_dof
        S = np.concatenate([np.full(n, tu), np.ones(n)])  # x_cs = S x_s
        return (ps.A, ps.B, np.eye(ps.A.shape[0])), F * S[None, :]
    if design == Design.LQG:
        c = digital.lqg_controller(scenario).controller
        return (ps.A, ps.B, ps.C), controller_in_seconds(c, tu)
    if design in TUNED_DESIGNS:
        return (ps.A, ps.B, ps.C), tuned_controller(design)
    return (ps.A, ps.B, ps.C), drf.gain(scenario, design)


def input_loop(scenario: Scenario, design: str, higher_modes: float = 0.0) -> InputLoop:
    """The loop ``L = K G`` at the plant input of the full plant, seconds.

    The controller never changes with ``higher_modes`` (the damping of modes 7-19 of the
    plant): the designs are those of chapters 2 and 3.
    """
    _check(design, ALL_DESIGNS)
    (A, B, C), K = controller(scenario, design)
    if higher_modes:
        ps = lab.models(scenario, higher_modes).full.in_time_unit(1.0)
        A = ps.A
    return loop_at_input((A, B, C), K, time_unit=1.0, label=str(design))


def grid(scenario: Scenario, loop: InputLoop, band: tuple = BAND) -> np.ndarray:
    """A frequency grid (rad/s) that resolves the open- and closed-loop poles of ``loop``."""
    poles = np.concatenate([np.linalg.eigvals(loop.A), np.linalg.eigvals(loop.closed_loop_matrix())])
    hi = band[1] if loop.dt is None else min(band[1], np.pi / loop.dt)
    return frequency_grid(poles, band[0], hi, time_unit=loop.time_unit, dt=loop.dt)


@cached
def margins(scenario: Scenario, design: str, higher_modes: float = 0.0, skew: float = 0.0) -> DiskMargins:
    """Disk margins (loop-at-a-time and multiloop) of a design at the plant input (cached)."""
    loop = input_loop(scenario, design, higher_modes)
    return disk_margins(loop, grid(scenario, loop), skew)


# -- closed-loop roots and the performance channel
@cached
def tracking(scenario: Scenario, design: str, higher_modes: float = 0.0) -> ModeTracking:
    """Closed-loop root of each of the 19 modes (cs, :class:`ssclib.core.tracking.ModeTracking`).

    The loop of :func:`input_loop` (seconds) is written in cs (``x_cs = S x_s`` with
    ``S = diag(tu I, I)`` on the plant, the controller's state unchanged) and tracked by
    eigenvector content as in chapters 2 and 3.
    """
    m = lab.models(scenario, higher_modes)
    A = input_loop(scenario, design, higher_modes).closed_loop_matrix()
    tu, n = m.full.time_unit, m.full.n_dof
    T = np.concatenate([np.full(n, tu), np.ones(A.shape[0] - n)])
    return m.track(tu * (T[:, None] * A / T[None, :]))


@cached
def performance(scenario: Scenario, design: str, higher_modes: float = 0.0) -> float:
    """``||T_zw||_inf`` of the performance channel (:func:`performance_channel`)
    of a design's loop on the full plant: about ``1 / (2 min zeta)`` of modes 1-6; ``inf``
    for an unstable loop. Exact, by :func:`ssclib.robust.hinfnorm`."""
    from ..robust.hinfnorm import hinfnorm

    loop = input_loop(scenario, design, higher_modes)
    if not loop.is_stable:
        return float("inf")
    B1, C1 = performance_channel(scenario)
    nc = loop.A.shape[0] - B1.shape[0]
    Bw = np.vstack([B1, np.zeros((nc, B1.shape[1]))])
    Cz = np.hstack([C1, np.zeros((C1.shape[0], nc))])
    return float(hinfnorm(loop.closed_loop_matrix(), Bw, Cz, np.zeros((Cz.shape[0], Bw.shape[1]))).norm)


# -- the sampled loops of chapter 4
def _pc1000_blocks(scenario: Scenario, design: str, dt: float) -> tuple:
    """``(F11, F12, F21, F22)`` of the PC-1000 (positive sign, Eq. 37) for a design at ``dt``."""
    from ..digital.pc1000 import PC1000

    if design in SAMPLED_DESIGNS:
        return digital.pc1000(scenario, design, dt=dt).used_blocks()
    K = tuned_controller(design)
    if design == TUNED_DESIGNS[0]:
        return PC1000.from_rate_gain(K, 1.0 / dt).used_blocks()
    from ..digital.discretize import zoh

    Ad, Bd = zoh(K.A, K.B, dt)  # the controller's states held over a period
    return -K.D, -K.C, Bd, Ad


def sampled_dt(scenario: Scenario, design: str) -> float:
    """Sampling period of a design on the PC-1000, s: the DRF rate for static gains, the
    LQG period for dynamic controllers (chapter 4)."""
    static = design in (Design.MFDRF, Design.LQDRF, TUNED_DESIGNS[0])
    return 1.0 / scenario.drf_rate_hz if static else scenario.lqg_dt


def sampled_loop(scenario: Scenario, design: str, delay_steps: float | None = None, higher_modes: float = 0.0) -> InputLoop:
    """The sampled loop of chapter 4 at the controller output ``u_k`` (before the delay).

    The discrete plant is the structure with its sensor and output RC filters under the
    zero-order hold with the transport delay (``delay_steps`` periods, default the measured
    1.35), as :func:`ssclib.study.digital.loop` builds it; the controller is
    the PC-1000's used blocks (a tuned 12-state controller discretized by the zero-order
    hold at the LQG period), whose positive sign ``u_k = F11 y_k + F12 xhat_k`` is turned
    into the negative-feedback convention of :func:`ssclib.robust.margins.loop_at_input`.
    """
    from ..digital.pc1000 import first_order_lowpass
    from ..digital.sampled import sampled_closed_loop

    _check(design, SAMPLED_DESIGNS + TUNED_DESIGNS)
    sc = scenario
    dt = sampled_dt(scenario, design)
    steps = sc.pc1000_delay_steps if delay_steps is None else float(delay_steps)
    ps = lab.models(scenario, higher_modes).full.in_time_unit(1.0)
    blocks = _pc1000_blocks(scenario, design, dt)
    lp = sampled_closed_loop(ps, blocks, dt, delay=steps * dt,
                             sensor_filter=first_order_lowpass(sc.sensor_filter_hz, 3),
                             output_filter=first_order_lowpass(sc.output_filter_hz, 3))
    Nw = lp.hold.Phi.shape[0]
    F11, F12, F21, F22 = blocks
    K = -F11 if F22.size == 0 else Controller(F22, F21, -F12, -F11)
    return loop_at_input((lp.hold.Phi, lp.hold.Gamma, lp.C_y[:, :Nw]), K, dt=dt, label=f"{design} (sampled)")


@cached
def sampled_margins(scenario: Scenario, design: str, delay_steps: float | None = None, higher_modes: float = 0.0,
                    skew: float = 0.0) -> DiskMargins:
    """Disk margins of a sampled loop up to its Nyquist frequency (cached)."""
    loop = sampled_loop(scenario, design, delay_steps, higher_modes)
    return disk_margins(loop, grid(scenario, loop), skew)


# -- small gain against modes 7-19
def split(scenario: Scenario, omega: np.ndarray, higher_modes: float = 0.0,
          n_modelled: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """``(G_6(j w), Delta(j w))``: modes 1..n and n+1..19 of the colocated velocity response."""
    n = scenario.n_modelled if n_modelled is None else int(n_modelled)
    wn, z, b = modal_data(scenario, higher_modes)
    G6 = modal_velocity_response(omega, wn[:n], z[:n], b[:n])
    Dl = modal_velocity_response(omega, wn[n:], z[n:], b[n:])
    return G6, Dl


def seen_by_delta(scenario: Scenario, design: str, omega: np.ndarray) -> tuple[np.ndarray, bool]:
    """``(M(j omega), nominal stable)``: the controller seen from the unmodelled modes,
    ``M = K (I + G_6 K)^-1`` (seconds, lb per in./s), and the stability of ``(G_6, K)``."""
    _check(design, ALL_DESIGNS[1:])
    n = scenario.n_modelled
    wn, z, b = modal_data(scenario, 0.0)
    _, K = controller(scenario, design)
    nominal = loop_at_input(modal_velocity_system(wn[:n], z[:n], b[:n]), K, time_unit=1.0)
    if isinstance(K, Controller):
        Kw = _controller_response(K, omega)
    else:
        Kw = np.broadcast_to(K, (omega.size, *K.shape))
    G6 = modal_velocity_response(omega, wn[:n], z[:n], b[:n])
    M = np.linalg.solve(np.eye(3) + np.swapaxes(G6 @ Kw, 1, 2), np.swapaxes(Kw, 1, 2))
    return np.swapaxes(M, 1, 2), nominal.is_stable


@cached
def small_gain(scenario: Scenario, design: str, higher_modes: float = 0.0) -> SmallGainTest:
    """The small-gain test of modes 7-19 (damping ``higher_modes``) against a design (cached).

    The grid holds every mode's frequency exactly, where an undamped mode's ``Delta`` is
    infinite: with ``higher_modes = 0`` it is evaluated a relative ``1e-9`` off the mode.
    """
    wn, z, _ = modal_data(scenario, higher_modes)
    w = frequency_grid(np.concatenate([-z * wn + 1j * wn * np.sqrt(1 - z**2)]), *BAND, width=8.0)
    w = np.unique(np.concatenate([w, wn * (1 + 1e-9)]))
    w = w[np.min(np.abs(w[:, None] - wn[None, :]), axis=1) > 0]
    M, stable = seen_by_delta(scenario, design, w)
    _, Dl = split(scenario, w, higher_modes)
    return small_gain_test(Dl, M, w, stable)


@cached
def small_gain_threshold(scenario: Scenario, design: str, lo: float = 1e-4, hi: float = 0.5) -> float:
    """The smallest uniform damping of modes 7-19 at which the small-gain test certifies a
    design (bisection on ``log zeta``, 3 significant digits); ``inf`` if not even at ``hi``,
    ``nan`` if the nominal loop is unstable."""
    if not small_gain(scenario, design, hi).nominal_stable:
        return float("nan")
    if not small_gain(scenario, design, hi).certified:
        return float("inf")
    a, b = np.log(lo), np.log(hi)
    while b - a > 1e-3:
        c = 0.5 * (a + b)
        a, b = (a, c) if _small_gain_peak(scenario, design, float(np.exp(c))) < 1.0 else (c, b)
    return float(np.exp(b))


def _small_gain_peak(scenario: Scenario, design, zeta):
    wn, z, _ = modal_data(scenario, zeta)
    w = frequency_grid(-z * wn + 1j * wn * np.sqrt(1 - z**2), *BAND, width=8.0)
    M, _ = seen_by_delta(scenario, design, w)
    _, Dl = split(scenario, w, zeta)
    return small_gain_test(Dl, M, w, True).peak


@cached
def mode_by_mode(scenario: Scenario, design: str) -> pd.DataFrame:
    """Modes 7-19 under a design: the first-order root, the closed-loop root, and the
    damping each needs by the small-gain test and by the first-order phase test.

    Columns: ``mode``, ``omega (rad/s)``, ``|c M b|`` and ``Re c M b`` at the mode (lb-s/in.
    per unit mass), ``first-order RP (1/s)`` with no damping in modes 7-19,
    ``closed-loop RP (1/s)`` of the full loop (chapter 2's roots for the LQG), ``zeta small
    gain`` = ``|c M b| / (2 omega)`` and ``zeta first order`` = ``max(0, -Re c M b / (2 omega))``.
    """
    n = scenario.n_modelled
    wn, _, b = modal_data(scenario, 0.0)
    M, _ = seen_by_delta(scenario, design, wn[n:])
    q = np.einsum("ky,kuy,ku->k", b[n:], M, b[n:])
    fo = first_order_mode_roots(M, wn[n:], np.zeros(wn.size - n), b[n:])
    actual = tracking(scenario, design).roots[n:] / TIME_UNIT_CS
    return pd.DataFrame({
        "mode": np.arange(n + 1, wn.size + 1), "omega (rad/s)": wn[n:], "|c M b|": np.abs(q),
        "Re c M b": q.real, "first-order RP (1/s)": fo.real, "closed-loop RP (1/s)": actual.real,
        "zeta small gain": np.abs(q) / (2 * wn[n:]),
        "zeta first order": np.maximum(0.0, -q.real / (2 * wn[n:])),
    })


# -- passivity
@cached
def passivity(scenario: Scenario, sensors: tuple | None = None, higher_modes: float = 0.0) -> PassivityCheck:
    """Positive realness of the lab's velocity transfer matrix from the three actuators to
    three sensors (default the colocated ones at grid points 5, 7, 9), all 19 modes."""
    m = lab.models(scenario, higher_modes)
    wn, z, b = modal_data(scenario, higher_modes)
    if sensors is None:
        c = b
    else:
        idx = [m.structure.dof_labels.index(label) for label in sensors]
        c = m.modes.Phi[idx, :].T
    w = grid(scenario, loop_at_input(modal_velocity_system(wn, z, b), np.eye(3)))
    w = w[np.min(np.abs(w[:, None] - wn[None, :]), axis=1) > 1e-7 * w]
    return passivity_check(modal_velocity_response(w, wn, z, b, c), w)


def _controller_response(K: Controller, omega: np.ndarray) -> np.ndarray:
    """``Cc (j w I - Ac)^-1 Bc + Dc`` of a continuous controller in seconds."""
    from ..robust.margins import frequency_response

    return frequency_response(K.A, K.B, K.C, K.D, omega)


def _word(flag) -> str:
    return "yes" if flag else "no"


def robust_table(scenario: Scenario) -> pd.DataFrame:
    """Chapter 8's table: every design of the book and the two tuned ones, tidy.

    Columns ``design``, ``quantity``, ``paper`` (blank: the paper has none of these measures)
    and ``model``. Quantities (modes 7-19 undamped, as in the paper's analysis, unless stated):
    the damping ratio of each of modes 1-6 and the least of them, the performance index
    ``||T_zw||_inf`` (:func:`performance`), the least damping of modes 7-19, the
    multiloop disk margin with its gain (dB) and phase (deg) margins, the smallest
    loop-at-a-time disk margin, the small-gain peak and
    certificate against modes 7-19 damped 0.001 (Table 3's estimate) and the smallest damping
    of modes 7-19 from which small gain certifies ("small gain certifies from"), and whether
    the sampled loop with the 1.35-period delay and the filters of chapter 4 is stable with
    that damping ("stable with delay, 0.001").
    Entries that do not apply are blank (the LQR has no unmodelled modes and no PC-1000 program).
    """
    z3 = scenario.higher_mode_damping_table3
    n = scenario.n_modelled
    rows = []
    for d in ALL_DESIGNS:
        zeta = tracking(scenario, d).zeta
        dm = margins(scenario, d)
        g_lo, g_hi, phi = dm.gain_phase()
        vals = [(f"damping mode {i + 1}", zeta[i]) for i in range(n)]
        vals += [("least damping, modes 1-6", zeta[:n].min()), ("performance ||T_zw||_inf", performance(scenario, d)),
                 ("least damping, modes 7-19", zeta[n:].min()), ("stable, 7-19 undamped", _word(dm.stable)),
                 ("multiloop disk margin", dm.multiloop), ("one-loop disk margin", float(dm.loops.min())), ("disk gain margin (dB)", dm.gain_margin_db() if dm.stable else 0.0),
                 ("disk phase margin (deg)", phi if dm.stable else 0.0)]
        if d == Design.LQR:
            vals += [("small-gain peak, 0.001", np.nan), ("small gain passes, 0.001", ""),
                     ("small gain certifies from", np.nan),
                     ("stable with delay, 0.001", "")]
        else:
            sg = small_gain(scenario, d, z3)
            samp = sampled_loop(scenario, d, None, z3)
            vals += [("small-gain peak, 0.001", sg.peak), ("small gain passes, 0.001", _word(sg.certified)),
                     ("small gain certifies from", small_gain_threshold(scenario, d)),
                     ("stable with delay, 0.001", _word(samp.is_stable))]
        rows += [(str(d), q, np.nan, v) for q, v in vals]
    return pd.DataFrame(rows, columns=["design", "quantity", "paper", "model"])


#: Decimals of the quantities of :func:`robust_table` in the chapter's wide table (first match).
_DIGITS = {"modes 7-19": 5, "damping": 3, "performance": 2, "disk margin": 2, "(dB)": 1, "(deg)": 0,
           "peak": 1, "from": 4}


def robust_wide(table: pd.DataFrame) -> pd.DataFrame:
    """:func:`robust_table` as text, one row per quantity and one column per design, numbers
    rounded for reading (damping ratios 3-4 decimals, margins 2, dB 1, degrees 0), blank
    where a quantity does not apply, ``inf`` for an unbounded index."""
    def fmt(q, v):
        if isinstance(v, str):
            return v if v else "–"
        if not np.isfinite(v):
            return "–" if np.isnan(v) else "inf"
        digits = next((d for key, d in _DIGITS.items() if key in q), 3)
        s = f"{v:.{digits}f}"
        return s[1:] if s.startswith("-") and float(s) == 0 else s
    wide = table.assign(text=[fmt(q, v) for q, v in zip(table.quantity, table.model)])
    out = wide.pivot(index="quantity", columns="design", values="text")
    return out.loc[list(dict.fromkeys(table.quantity)), list(dict.fromkeys(table.design))]
