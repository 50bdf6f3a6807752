"""The paper's two controller structures tuned by structured H-infinity (chapter 8).

Both designs minimize the same performance channel, stated once
(:func:`ssclib.study.robust.performance_channel`):

* disturbance ``w``: a unit *modal* force on each of modes 1-6, the force distribution
  ``f = M Phi_6 w`` (it excites mode ``k`` alone: ``eta_k'' + ... = w_k``, and none of modes
  7-19, which are orthogonal to it). Forces at the actuators themselves would be cancelled by a
  large colocated gain, which would then look ideal while only clamping the structure at three
  points;
* output ``z``: the modal displacements scaled by their static deflection,
  ``z_k = omega_k^2 eta_k``. Its transfer from ``w_k`` is 1 at zero frequency and ``1 / (2
  zeta_k)`` at the resonance, so ``||T_zw||_inf`` is about ``1 / (2 min zeta_k)``, the dynamic
  amplification of the least damped of modes 1-6: the H-infinity form of the paper's "damping
  in the first six modes". A rate gain cannot change a static deflection, so an unscaled
  displacement would be dominated by mode 1's static compliance.

Then

* (a) **H-infinity rate gain** (the MFDRF structure, :func:`rate_gain_plant`): ``u = -D y``
  with ``D`` symmetric 3 x 3 on the colocated velocities, tuned on the *full* 19-mode plant
  (modes 7-19 undamped, as in the paper's analysis), so every mode must be stable in the
  optimization (``spectral abscissa < -margin``);
* (b) **H-infinity 12-state controller** (the reduced LQG's order, :func:`order_plant`): tuned
  on the six-mode modal model with a robustness channel for the unmodelled modes: an additive
  uncertainty at the plant's output enters the measured velocities (``w_Delta``) and the
  controller output is weighted by ``W(s) = w_r s^2 / (s^2 + sqrt(2) omega_c s + omega_c^2)``,
  a second-order high-pass with its corner ``omega_c`` at the geometric mean of the
  frequencies of modes 6 and 7, so that ``||W M||_inf`` is a small-gain condition on the
  transfer ``M`` the unmodelled modes see above the band of modes 1-6. It is then closed on
  the full plant. The two channels are stacked, ``||[T_zw; W M]||_inf``: the design lowers
  the amplification of modes 1-6 as far as it can while ``sigma_max(W M)`` stays below it.
  (Scaling the performance channel by ``2 zeta_L``, so that a norm below 1 would mean "3 %
  damping and the small-gain test passed", gives a norm near 1.7 here: the two requirements
  cannot both be met by this structure on this model, and the optimizer then trades the
  damping of mode 4 against the robustness channel.)

Optimizing takes about half a minute; :func:`tune` computes both and
``ssclib/data/robust_tuned.json`` ships the result (:func:`ssclib.study.robust.load_tuned`; the
measures of :mod:`ssclib.study.robust` take the designs from it), which chapter 8 checks in
sight. ``tests/test_study_robust.py`` retunes (slow) and compares.
"""

from __future__ import annotations

import json
from dataclasses import asdict
from pathlib import Path

import numpy as np

from ..core._checks import check_positive
from ..robust.certificates import modal_velocity_system
from . import drf, lab, robust
from .designs import Design
from .robust import TUNED_DESIGNS, TunedSettings, performance_channel
from .scenario import Scenario

__all__ = [
    "rate_gain_plant",
    "order_plant",
    "robust_weight_rule",
    "order_closed_loop",
    "tune",
    "write_tuned",
]


def rate_gain_plant(scenario: Scenario, higher_modes: float = 0.0) -> tuple:
    """The generalized plant of design (a): the full plant in seconds, ``w`` modal forces,
    ``z`` scaled modal displacements, ``y`` the colocated velocities, ``u = K y`` (``K = -D``)."""
    ps = lab.models(scenario, higher_modes).full.in_time_unit(1.0)
    B1, C1 = performance_channel(scenario)
    k = B1.shape[1]
    return ps.A, B1, ps.B, C1, ps.C, np.zeros((k, k)), np.zeros((k, 3)), np.zeros((3, k))


def order_plant(scenario: Scenario, robust_weight: float) -> tuple:
    """The generalized plant of design (b) on the six-mode modal model (module docstring).

    States ``[eta'; eta]`` of modes 1-6 and the 2 x 3 states of ``W``; ``w = [modal forces (6);
    w_Delta (3)]``, ``z = [omega^2 eta (6); W u (3)]``, ``y = velocities + w_Delta``.
    """
    wr = check_positive(robust_weight, "robust_weight")
    k = scenario.n_modelled
    wn, z, b = robust.modal_data(scenario, 0.0)
    A6, B6, C6 = modal_velocity_system(wn[:k], z[:k], b[:k])
    wc = float(np.sqrt(wn[k - 1] * wn[k]))
    Aw1 = np.array([[0.0, 1.0], [-wc**2, -np.sqrt(2) * wc]])
    Aw, Bw = np.kron(np.eye(3), Aw1), np.kron(np.eye(3), [[0.0], [1.0]])
    Cw, Dw = np.kron(np.eye(3), wr * np.array([[-wc**2, -np.sqrt(2) * wc]])), wr * np.eye(3)
    n6, N = 2 * k, 2 * k + 6
    A = np.zeros((N, N))
    A[:n6, :n6], A[n6:, n6:] = A6, Aw
    B1 = np.zeros((N, k + 3))
    B1[:k, :k] = np.eye(k)
    B2 = np.vstack([B6, Bw])
    C1 = np.zeros((k + 3, N))
    C1[:k, k:n6] = np.diag(wn[:k] ** 2)
    C1[k:, n6:] = Cw
    D12 = np.vstack([np.zeros((k, 3)), Dw])
    C2 = np.hstack([C6, np.zeros((3, 6))])
    D21 = np.hstack([np.zeros((3, k)), np.eye(3)])
    return A, B1, B2, C1, C2, np.zeros((k + 3, k + 3)), D12, D21


def order_closed_loop(plant: tuple, order: dict) -> tuple:
    """``(A, B, C, D)`` from ``w`` to ``z`` of a generalized plant closed by a state-space
    controller ``xk' = Ak xk + Bk y``, ``u = Ck xk + Dk y`` (``order``: the mapping of
    :func:`load_tuned`), ``D22 = 0``."""
    A, B1, B2, C1, C2, D11, D12, D21 = plant
    Ak, Bk, Ck, Dk = (np.asarray(order[k]) for k in ("Ak", "Bk", "Ck", "Dk"))
    Acl = np.block([[A + B2 @ Dk @ C2, B2 @ Ck], [Bk @ C2, Ak]])
    Bcl = np.vstack([B1 + B2 @ Dk @ D21, Bk @ D21])
    Ccl = np.hstack([C1 + D12 @ Dk @ C2, D12 @ Ck])
    return Acl, Bcl, Ccl, D11 + D12 @ Dk @ D21


def robust_weight_rule(scenario: Scenario, zeta: float | None = None, spare: float = 1.1) -> float:
    """``spare`` times the largest ``sigma_max(Delta(j omega))`` of modes 7-19 with damping
    ``zeta`` (default the paper's Table 3 value), on a grid that holds every mode's frequency."""
    zeta = scenario.higher_mode_damping_table3 if zeta is None else zeta
    wn, _, _ = robust.modal_data(scenario, zeta)
    k = scenario.n_modelled
    w = np.unique(np.concatenate([np.geomspace(wn[k - 1], 2 * wn[-1], 4000), wn[k:]]))
    _, Dl = robust.split(scenario, w, zeta)
    return float(spare * np.linalg.norm(Dl, ord=2, axis=(1, 2)).max())


def tune(scenario: Scenario, settings: TunedSettings | None = None, n_jobs: int | None = 1) -> dict:
    """Both designs by :func:`ssclib.robust.hinfstruct.hinfstruct` (about half a minute): name -> result."""
    from ..robust.hinfstruct import Order, StaticGain, hinfstruct

    s = TunedSettings() if settings is None else settings
    mask = None if s.rate_structure == "symmetric" else np.eye(3, dtype=bool)
    a = hinfstruct(*rate_gain_plant(scenario), structure=StaticGain(3, 3, symmetric=True, mask=mask),
                   n_starts=s.n_starts, seed=s.seed, init=-drf.gain(scenario, Design.MFDRF), n_jobs=n_jobs,
                   margin=s.margin, maxit=s.maxit)
    _, Kc = robust.controller(scenario, Design.LQG)
    wr = robust_weight_rule(scenario, s.robust_zeta) if s.robust_weight is None else s.robust_weight
    b = hinfstruct(*order_plant(scenario, wr), structure=Order(s.order), n_starts=s.n_starts,
                   seed=s.seed, init=(Kc.A, Kc.B, -Kc.C, -Kc.D), n_jobs=n_jobs, margin=s.margin, maxit=s.maxit)
    return {TUNED_DESIGNS[0]: a, TUNED_DESIGNS[1]: b, "settings": s, "robust_weight": wr}


def write_tuned(results: dict, path: str | Path) -> None:
    """Write the results of :func:`tune` as JSON (gains, norms, settings)."""
    a, b = results[TUNED_DESIGNS[0]], results[TUNED_DESIGNS[1]]
    out = {
        "settings": asdict(results["settings"]),
        "robust_weight": results["robust_weight"],
        "rate": {"D": (-a.K).tolist(), "hinf": a.hinf, "peak_frequency": a.peak_frequency,
                 "stopped": a.stopped},
        "order": {"Ak": b.Ak.tolist(), "Bk": b.Bk.tolist(), "Ck": b.Ck.tolist(), "Dk": b.Dk.tolist(),
                  "hinf": b.hinf, "peak_frequency": b.peak_frequency, "stopped": b.stopped},
    }
    Path(path).write_text(json.dumps(out, indent=1) + "\n", encoding="utf-8")
