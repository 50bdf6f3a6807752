"""The modal path (ssclib.laws.modal) and the spillover scan (ssclib.laws.spillover).

Agreement with the dense path: on the lab structure (all 19 modes, no residual) the MFDRF and
LQDRF optima and the reduced-LQG spillover; on tensioned beam chains built with scipy.sparse, the
constrained damping ratios and the scanned closed-loop roots against the dense 2n loop.
"""

import numpy as np
import pytest
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ssclib import study
from ssclib.laws import (
    DRFOptions,
    damping_and_gradient,
    dense_counterpart,
    kalman_alpha_for_ratio,
    lqdrf,
    mfdrf,
    modal_convergence,
    modal_damping_and_gradient,
    modal_plant,
    modal_roots,
    observer_controller,
    reduced_modal_lqg,
    spillover_scan,
)
from ssclib.core import TIME_UNIT_CS, Modes, Plant, Structure, beam_element
from ssclib.core.sparse import csc_for_superlu
from ssclib.core.tracking import track_modes
from ssclib.model.lab import PAIRS, lab_damping_ratios


class Chain:
    """Pinned-pinned tensioned beam of ``n_el`` elements in scipy.sparse (DOF w1..w{n-1}, t0..tn)."""

    def __init__(self, n_el, L=100.0, EI=1.0e3, rho=1.0e-4, tension=10.0):
        k, m = beam_element(L / n_el, EI, rho, tension)
        labels = [f"w{i}" for i in range(1, n_el)] + [f"t{i}" for i in range(n_el + 1)]
        self.dof_labels = tuple(labels)
        self._pos = {lab: i for i, lab in enumerate(labels)}
        rows, cols, kv, mv = [], [], [], []
        for e in range(n_el):
            dofs = [self._pos.get(f"w{e}", -1), self._pos[f"t{e}"], self._pos.get(f"w{e + 1}", -1), self._pos[f"t{e + 1}"]]
            for a in range(4):
                for b in range(4):
                    if dofs[a] >= 0 and dofs[b] >= 0:
                        rows.append(dofs[a]); cols.append(dofs[b]); kv.append(k[a, b]); mv.append(m[a, b])
        n = len(labels)
        self.K = sp.csr_array(sp.coo_array((kv, (rows, cols)), shape=(n, n)))
        self.M = sp.csr_array(sp.coo_array((mv, (rows, cols)), shape=(n, n)))
        self.n = n
        self.pairs = [f"w{max(1, int(round(f * n_el)))}" for f in (0.13, 0.37, 0.61, 0.83)]

    def index(self, labels):
        return self._pos[labels] if isinstance(labels, str) else [self._pos[lab] for lab in labels]

    def lowest_modes(self, k):
        # C-int indices: scipy 1.11's SuperLU (inside shift-invert) refuses 64-bit ones
        lam, V = spla.eigsh(csc_for_superlu(self.K), k=k, M=csc_for_superlu(self.M), sigma=0.0)
        o = np.argsort(lam)
        return Modes(np.sqrt(lam[o]), V[:, o])

    def dense_modes(self):
        lam, V = sla.eigh(self.K.toarray(), self.M.toarray())
        return Modes(np.sqrt(np.clip(lam, 0, None)), V)


D_CHAIN = np.diag([0.02, 0.015, 0.02, 0.01]) + 0.002  # lb-s/in., symmetric positive definite
ZETA_CHAIN = np.r_[np.full(6, 0.005), np.zeros(400)]  # modes 1-6 damped, the rest not (as the paper)


@pytest.fixture(scope="module")
def chain400():
    c = Chain(200)
    return c, c.lowest_modes(100), c.dense_modes()


@pytest.fixture(scope="module")
def lab_modal(models):
    s = models.structure
    return modal_plant(s, models.modes, PAIRS, PAIRS, lab_damping_ratios(0.0, s.n), residual=False,
                       time_unit=TIME_UNIT_CS)


# -- the Plant in modal coordinates


def test_plant_modal_coordinates_name_physical_ports(lab_modal):
    p = lab_modal.plant
    assert p.coordinates == "modal" and p.actuators == PAIRS and p.dof_labels[0] == "mode 1"
    assert p.in_time_unit(1.0).coordinates == "modal"
    with pytest.raises(KeyError):  # physical coordinates still need the ports among the DOF
        Plant(p.A, p.B, p.C, p.time_unit, p.dof_labels, p.actuators, p.sensors)
    with pytest.raises(ValueError, match="coordinates"):
        Plant(p.A, p.B, p.C, p.time_unit, p.dof_labels, p.actuators, p.sensors, coordinates="nodal")


def test_lab_modal_plant_has_the_dense_roots(models, lab_modal):
    def by_frequency(lam):
        return lam[np.lexsort((lam.real, np.round(lam.imag, 8)))]

    lam_d = by_frequency(np.linalg.eigvals(models.full.A))
    lam_m = by_frequency(np.linalg.eigvals(lab_modal.plant.A))
    assert np.max(np.abs(lam_d - lam_m)) < 1e-9 * np.abs(lam_d).max()


# -- the residual correction


def test_residual_makes_the_static_response_at_the_actuators_exact(chain400):
    c, modes, _ = chain400
    few = Modes(modes.omega[:8], modes.Phi[:, :8])
    exact = spla.splu(csc_for_superlu(c.K)).solve(np.eye(c.n)[:, c.index(c.pairs)])[c.index(c.pairs)]
    for residual, agree in ((True, True), (False, False)):
        mp = modal_plant(c, few, c.pairs, c.pairs, 0.01, residual=residual)
        W = mp.basis()[c.index(c.pairs)]
        flex = W @ (W / mp.omega**2).T
        assert (np.abs(flex - exact).max() < 1e-9 * np.abs(exact).max()) == agree
    assert mp.n_residual == 0
    mp = modal_plant(c, few, c.pairs, c.pairs, 0.01)
    W = mp.basis()
    assert mp.n_residual == 4 and mp.is_residual.sum() == 4
    assert np.abs(W.T @ (c.M @ W) - np.eye(12)).max() < 1e-10  # M-orthonormal basis
    G = W.T @ (c.K @ W)
    assert np.abs(G - np.diag(mp.omega**2)).max() < 1e-8 * mp.omega.max() ** 2  # Ritz: K-diagonal
    assert np.all(mp.residual_omega > modes.omega[7])


def test_all_modes_leave_no_residual(models):
    mp = modal_plant(models.structure, models.modes, PAIRS, PAIRS, 0.0)
    assert mp.n_residual == 0 and mp.size == 19


def test_rigid_body_mode_uses_a_shift():
    # free-free chain of three masses: K singular
    K = np.array([[1.0, -1.0, 0.0], [-1.0, 2.0, -1.0], [0.0, -1.0, 1.0]])
    s = Structure(np.eye(3), K, ("a", "b", "c"))
    m = s.modes()
    mp = modal_plant(s, Modes(m.omega[:2], m.Phi[:, :2]), ["a"], ["a"], 0.0)
    assert mp.shift > 0 and mp.n_residual == 1
    assert abs(mp.residual_omega[0] - m.omega[2]) < 1e-9  # the one left-out mode, recovered
    with pytest.raises(ValueError, match="singular|positive definite"):
        modal_plant(s, Modes(m.omega[:2], m.Phi[:, :2]), ["a"], ["a"], 0.0, shift=0.0)


# -- the lab structure: the modal path with all modes gives the dense optima


def test_lab_mfdrf_modal_equals_dense(scenario, models, lab_modal):
    dense = study.drf.design(scenario, "MFDRF")
    eye = np.eye(lab_modal.size)
    sc = scenario
    modal = mfdrf(lab_modal.plant, eye, sc.zeta_l, study.drf.modes(scenario), M=eye, options=DRFOptions(n_starts=sc.mfdrf_starts))
    assert abs(modal.gamma - dense.gamma) < 1e-8 * dense.gamma
    # the six entries of D are fixed by five active constraints only: independent solves end
    # ~1e-7 apart along the flat direction; started at the dense optimum the modal solve stays
    from_dense = mfdrf(lab_modal.plant, eye, sc.zeta_l, study.drf.modes(scenario), M=eye,
                       options=DRFOptions(start=dense.D, n_starts=1))
    assert np.abs(from_dense.D - dense.D).max() < 1e-8 * np.abs(dense.D).max()
    assert abs(from_dense.gamma - dense.gamma) < 1e-8 * dense.gamma
    # one evaluation of the constraints agrees to rounding
    z1, g1 = damping_and_gradient(models.full, dense.D, models.modes.Phi, study.drf.modes(scenario), M=models.structure.M)
    z2, g2 = modal_damping_and_gradient(lab_modal, dense.D, study.drf.modes(scenario))
    assert np.abs(z1 - z2).max() < 1e-11 and np.abs(g1 - g2).max() < 1e-10 * np.abs(g1).max()


def test_lab_lqdrf_beta_modal_equals_dense(scenario, models, lab_modal):
    sc = scenario
    p = models.full
    opts = DRFOptions(method="SLSQP", n_starts=2, local_samples=0)
    R = sc.lq_r * np.eye(3)
    dense = lqdrf(p, models.modes.Phi, sc.zeta_l, np.eye(38), R, study.drf.modes(scenario), x0=models.x0[:, : sc.lqdrf_n_f],
                  q_bounds=(sc.lqdrf_q_lower, sc.lqdrf_q_upper), M=models.structure.M, options=opts)
    eye = np.eye(lab_modal.size)
    Qm = lab_modal.modal_weight(np.eye(38))
    x0m = lab_modal.modal_state(models.x0[:, : sc.lqdrf_n_f], models.structure.M)
    modal = lqdrf(lab_modal.plant, eye, sc.zeta_l, Qm, R, study.drf.modes(scenario), x0=x0m,
                  q_bounds=(sc.lqdrf_q_lower, sc.lqdrf_q_upper), M=eye, options=opts)
    # beta is determined; D is not (the objective is flat along the gain): compare beta and q
    assert abs(modal.objective - dense.objective) < 1e-8 * dense.objective
    assert abs(modal.q - dense.q) < 1e-8 * dense.q


def test_lab_lqg_scan_reproduces_the_study(scenario, models, lab_modal):
    reg, kf = study.lq.regulator(scenario, "reduced"), study.lq.kalman(scenario, "reduced")
    scan = spillover_scan(lab_modal, observer_controller(models.reduced_plant, reg.F, kf.K), n_modes=19)
    loop = study.lq.loop(scenario, "LQG")
    assert scan.unstable_modes == loop.unstable_modes == (9, 10, 12, 14, 17, 18, 19)
    ref = loop.tracking.roots / TIME_UNIT_CS
    assert np.max(np.abs(scan.roots - ref) / np.abs(ref)) < 1e-9
    assert scan.guaranteed is None and not scan.is_stable and "7 of the lowest 19" in scan.summary()


def test_lab_rate_feedback_scan_is_guaranteed(scenario, lab_modal):
    scan = spillover_scan(lab_modal, study.drf.design(scenario, "MFDRF").D, n_modes=19)
    assert scan.guaranteed and scan.is_stable and scan.unstable_modes == ()
    assert not spillover_scan(lab_modal, -np.eye(3) * 0.01, n_modes=19).guaranteed


def test_alpha_rule_on_the_lab_matches_the_study(scenario, models):
    p = models.full
    sc = scenario
    fastest = float(study.lq.regulator_tracking(scenario, 0.0).roots.real.min())
    a = kalman_alpha_for_ratio(p, sc.kalman_w * np.eye(38), sc.kalman_v * np.eye(3), fastest, sc.kalman_ratio,
                               slowest=lambda A_f: float(models.track(A_f).roots.real.max()))
    assert a == study.lq.kalman_alpha(scenario)


# -- a 400-DOF chain against the dense 2n loop


def test_chain_modal_damping_agrees_with_dense(chain400):
    c, modes, dmodes = chain400
    mp = modal_plant(c, modes, c.pairs, c.pairs, ZETA_CHAIN)
    dense = dense_counterpart(c, mp)
    zm, gm = modal_damping_and_gradient(mp, D_CHAIN, range(6))
    zd, gd = damping_and_gradient(dense, D_CHAIN, dmodes.Phi[:, :100], range(6), M=c.M.toarray())
    assert np.max(np.abs(zm - zd) / zd) < 1e-6
    assert np.abs(gm - gd).max() < 1e-6 * np.abs(gd).max()


def test_chain_scan_agrees_with_dense(chain400):
    c, modes, dmodes = chain400
    mp = modal_plant(c, modes, c.pairs, c.pairs, ZETA_CHAIN)
    scan = spillover_scan(mp, D_CHAIN, n_modes=50)
    dense = dense_counterpart(c, mp)
    A_cl = dense.A - dense.B @ dense.rate_gain(D_CHAIN) @ dense.C
    ref = track_modes(A_cl, dmodes.Phi[:, :100], M=c.M.toarray(), omega_open=dmodes.omega[:100]).roots[:50]
    assert np.max(np.abs(scan.roots - ref) / np.abs(ref)) < 1e-6
    assert scan.guaranteed and scan.unstable_modes == () and scan.n_modes == 50
    tr = modal_roots(mp, D_CHAIN)
    assert np.allclose(mp.plant.per_second(tr.roots[:50]), scan.roots, rtol=0, atol=0)


def test_convergence_check_flags_a_small_basis(chain400):
    c, modes, _ = chain400
    small = modal_convergence(c, modes, c.pairs, c.pairs, ZETA_CHAIN, D_CHAIN, range(6), k=6)
    big = modal_convergence(c, modes, c.pairs, c.pairs, ZETA_CHAIN, D_CHAIN, range(6), k=30)
    assert not small.converged(1e-6) and big.converged(1e-6)
    assert small.k == 6 and small.roots_2k.shape == (6,) and small.change > 1e3 * big.change


def test_reduced_modal_lqg_spills_over(chain400):
    c, modes, _ = chain400
    mp = modal_plant(c, modes, c.pairs, c.pairs, ZETA_CHAIN, time_unit=TIME_UNIT_CS)
    lqg = reduced_modal_lqg(mp, 6, np.eye(12), 0.22 * np.eye(4), 1e-2 * np.eye(12), np.eye(4))
    pr = lqg.reduced_plant
    reg = np.linalg.eigvals(pr.A - pr.B @ lqg.F).real.min()
    filt = np.linalg.eigvals(pr.A - lqg.K @ pr.C).real.max()
    assert abs(filt / reg - 3.0) < 1e-8  # the paper's rule, on the design model
    scan = spillover_scan(mp, lqg.controller, n_modes=100)
    assert scan.controller == "dynamic" and scan.roots.shape == (100,)
    assert np.all(scan.zeta[:6] > 0.005)  # the modelled modes are damped by the controller


# -- bad input


def test_bad_input(chain400, lab_modal, models):
    c, modes, _ = chain400
    with pytest.raises(TypeError, match="M, K"):
        modal_plant(object(), modes, c.pairs, c.pairs, 0.0)
    with pytest.raises(TypeError, match="Modes"):
        modal_plant(c, modes.Phi, c.pairs, c.pairs, 0.0)
    with pytest.raises(ValueError, match="one row per DOF"):
        modal_plant(models.structure, modes, PAIRS, PAIRS, 0.0)
    with pytest.raises(ValueError, match=r"\[0, 1\)"):
        modal_plant(c, modes, c.pairs, c.pairs, 1.5)
    with pytest.raises(ValueError, match="one per retained"):
        modal_plant(c, modes, c.pairs, c.pairs, [0.01, 0.02])
    with pytest.raises(KeyError):
        modal_plant(c, modes, ["nowhere"], ["nowhere"], 0.0)
    with pytest.raises(ValueError, match="residual_zeta"):
        modal_plant(c, modes, c.pairs, c.pairs, 0.0, residual_zeta=np.nan)
    bad = Chain(10)
    bad.K = bad.K + sp.csr_array(([1.0], ([0], [1])), shape=bad.K.shape)
    with pytest.raises(ValueError, match="symmetric"):
        modal_plant(bad, bad.dense_modes(), ["w1"], ["w1"], 0.0)
    with pytest.raises(TypeError, match="ModalPlant"):
        spillover_scan(models.full, np.eye(3))
    with pytest.raises(ValueError, match="n_modes"):
        spillover_scan(lab_modal, np.eye(3), n_modes=20)
    with pytest.raises(TypeError, match="n_modes"):
        spillover_scan(lab_modal, np.eye(3), n_modes=5.0)
    with pytest.raises(ValueError, match="rate gain D"):
        spillover_scan(lab_modal, np.eye(2), n_modes=19)
    with pytest.raises(ValueError, match="2 k"):
        modal_convergence(c, modes, c.pairs, c.pairs, 0.0, D_CHAIN, range(6), k=60)
    with pytest.raises(ValueError, match="checked"):
        modal_convergence(c, modes, c.pairs, c.pairs, 0.0, D_CHAIN, [40], k=30)
    with pytest.raises(ValueError, match="modes"):
        modal_damping_and_gradient(lab_modal, np.eye(3), [19])
    with pytest.raises(ValueError, match="rows"):
        lab_modal.modal_state(np.zeros(5), models.structure.M)
    with pytest.raises(ValueError, match="n_reduced"):
        reduced_modal_lqg(lab_modal, 0, np.eye(2), np.eye(3), np.eye(2), np.eye(3))
    with pytest.raises(ValueError, match="regulator_fastest"):
        kalman_alpha_for_ratio(models.full, np.eye(38), np.eye(3), 0.1)


@pytest.mark.slow
def test_platform_of_1000_dof_agrees_with_dense():
    """The lattice platform (better conditioned than a long refined chain): damping ratios,
    their gradient and the scanned roots of the lowest 100 modes by the modal path (200 modes and
    the residual) against the dense 2n-state loop, at a rate gain."""
    from ssclib.model.grid import space_grid

    g = space_grid(18, 17)
    assert 1000 <= g.n <= 1100
    ports = list(g.info["ports"].values())[:4]
    D = np.diag([0.02, 0.015, 0.02, 0.01]) + 0.002
    zeta = np.r_[np.full(6, 0.005), np.zeros(194)]
    modes = g.lowest_modes(200)
    mp = modal_plant(g, modes, ports, ports, zeta)
    dense = dense_counterpart(g, mp)
    dmodes = g.to_structure().modes()
    zm, gm = modal_damping_and_gradient(mp, D, range(6))
    zd, gd = damping_and_gradient(dense, D, dmodes.Phi[:, :200], range(6), M=g.M.toarray())
    assert np.max(np.abs(zm - zd) / zd) < 1e-8
    assert np.max(np.abs(gm - gd)) < 1e-7 * np.max(np.abs(gd))
    scan = spillover_scan(mp, D, n_modes=200)
    A_cl = dense.A - dense.B @ dense.rate_gain(D) @ dense.C
    ref = track_modes(A_cl, dmodes.Phi[:, :200], M=g.M.toarray(), omega_open=dmodes.omega[:200]).roots
    assert np.max(np.abs(scan.roots[:100] - ref[:100]) / np.abs(ref[:100])) < 1e-6


def test_scan_states_the_modes_it_covers(lab_modal, scenario):
    scan = spillover_scan(lab_modal, study.drf.design(scenario, "MFDRF").D, n_modes=10)
    lo, hi = scan.hz_range
    assert scan.n_modes == 10 and lo == pytest.approx(scan.omega[0] / (2 * np.pi))
    assert scan.coverage == f"the lowest 10 modes scanned ({lo:.3g}-{hi:.3g} Hz)"  # below 1 kHz
    assert "of the lowest 10 modes scanned" in scan.summary() and f"above {hi:.3g} Hz not scanned" in scan.summary()
    assert scan.max_real_part_scanned == pytest.approx(scan.roots.real.max())
    assert scan.n_basis == lab_modal.n_retained
