"""Closed-loop root association by eigenvector content (ssclib.modes)."""

import numpy as np
import pytest
import scipy.linalg as sla

from ssclib.core import Assembler, Structure, plant
from ssclib.core.tracking import associate_roots, damping_ratio, track_modes


def chain(n=4, masses=None, k=100.0):
    """A grounded spring-mass chain of n DOF named w1..wn."""
    asm = Assembler()
    labels = [f"w{i + 1}" for i in range(n)]
    for lab in labels:
        asm.add_dof(lab)
    masses = np.linspace(1.0, 2.0, n) if masses is None else masses
    for lab, m in zip(labels, masses):
        asm.add_mass(lab, m)
    asm.add_spring(labels[0], None, k)
    for a, b in zip(labels[:-1], labels[1:]):
        asm.add_spring(a, b, k)
    return Structure(asm.M, asm.K, labels)


def modal_roots(omega, zeta):
    return -zeta * omega + 1j * omega * np.sqrt(1 - zeta**2)


@pytest.mark.parametrize("zeta", [0.0, 0.02])
def test_open_loop_roots_are_the_modal_roots_in_mode_order(zeta):
    s = chain()
    modes = s.modes()
    z = np.full(s.n, zeta)
    p = plant(s.with_modal_damping(z) if zeta else s, ["w1"], ["w1"])
    tr = track_modes(p.A, modes.Phi)
    np.testing.assert_allclose(tr.roots, modal_roots(modes.omega, z), rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(tr.zeta, z, atol=1e-9)
    np.testing.assert_allclose(tr.omega, modes.omega, rtol=1e-9)
    np.testing.assert_allclose(tr.content, 1.0, atol=1e-9)
    assert tr.min_content > 0.999
    assert tr.other_roots.size == 0


def test_result_does_not_depend_on_the_order_of_the_eigenvalues():
    s = chain(5).with_modal_damping([0.01] * 5)
    modes = s.modes()
    p = plant(s, ["w2"], ["w2"])
    lam, V = sla.eig(p.A)
    ref = associate_roots(lam, V, modes.Phi)
    rng = np.random.default_rng(0)
    for _ in range(5):
        perm = rng.permutation(lam.size)
        tr = associate_roots(lam[perm], V[:, perm], modes.Phi)
        np.testing.assert_allclose(tr.roots, ref.roots, rtol=1e-12)
        np.testing.assert_array_equal(perm[tr.index], ref.index)
    np.testing.assert_allclose(ref.roots, modal_roots(modes.omega, np.full(5, 0.01)), rtol=1e-9)


def test_light_rate_feedback_follows_first_order_perturbation():
    s = chain(4)
    modes = s.modes()
    p = plant(s, ["w2", "w4"], ["w2", "w4"])
    d = 0.05
    D = d * np.array([[1.0, 0.2], [0.2, 0.8]])
    A_cl = p.A - p.B @ D @ p.C
    tr = track_modes(A_cl, modes.Phi)
    U = s.load_matrix(["w2", "w4"])
    c = np.einsum("ij,ik,kl,lj->j", modes.Phi, U @ D @ U.T, np.eye(s.n), modes.Phi)
    predicted = 1j * modes.omega - c / 2  # first-order: modal damping phi^T U D U^T phi
    err = np.abs(tr.roots - predicted)
    assert np.all(err < 10 * (d**2) * modes.omega.max())  # second-order remainder
    assert np.all(np.diff(tr.omega) > 0)  # well separated: mode order kept
    np.testing.assert_allclose(tr.zeta, c / (2 * modes.omega), rtol=0.05)
    assert tr.min_content > 0.99


def test_observer_roots_go_to_other_roots():
    s = chain(3).with_modal_damping([0.01] * 3)
    modes = s.modes()
    p = plant(s, ["w1", "w3"], ["w1", "w3"])
    n2 = p.n_states
    F = sla.solve_continuous_are(p.A, p.B, np.eye(n2), np.eye(2))
    F = p.B.T @ F
    Pe = sla.solve_continuous_are(p.A.T, p.C.T, np.eye(n2), 0.1 * np.eye(2))
    K = Pe @ p.C.T / 0.1
    A_bar = np.block([[p.A - p.B @ F, p.B @ F], [np.zeros((n2, n2)), p.A - K @ p.C]])
    tr = track_modes(A_bar, modes.Phi)
    reg = np.linalg.eigvals(p.A - p.B @ F)
    obs = np.linalg.eigvals(p.A - K @ p.C)
    for r in tr.roots:
        assert np.min(np.abs(reg - r)) < 1e-8
    assert tr.other_roots.size == np.sum(obs.imag >= 0)
    for r in tr.other_roots:
        assert np.min(np.abs(obs - r)) < 1e-8
    # the same loop in [x; xhat] coordinates
    Tm = np.block([[np.eye(n2), np.zeros((n2, n2))], [np.eye(n2), -np.eye(n2)]])
    tr2 = track_modes(Tm @ A_bar @ np.linalg.inv(Tm), modes.Phi)
    np.testing.assert_allclose(np.sort_complex(tr2.roots), np.sort_complex(tr.roots), rtol=1e-8)
    # content is the modal purity of the structural motion, whatever the controller coordinates
    assert tr.min_content > 0.9 and tr2.min_content > 0.9
    np.testing.assert_allclose(tr.plant_fraction, 1.0, atol=1e-9)  # e = 0 for regulator roots
    assert np.all(tr2.plant_fraction < 0.9)  # xhat = x: half the eigenvector is the observer
    assert np.all(tr.runner_up < tr.plant_fraction * tr.content)


def two_mode_crossing(shift):
    """Two closely spaced modes (1.00, 1.05) in physical coordinates; feedback stiffens mode 1
    by ``shift`` (modal stiffness) with a weak coupling, so its frequency crosses mode 2's."""
    th = 0.4
    Phi = np.array([[np.cos(th), -np.sin(th)], [np.sin(th), np.cos(th)]])  # M = I
    w = np.array([1.0, 1.05])
    Km = np.diag(w**2) + np.array([[shift, 0.002], [0.002, 0.0]])
    Cm = np.diag([0.01, 0.012])
    K = Phi @ Km @ Phi.T
    C = Phi @ Cm @ Phi.T
    A = np.block([[-C, -K], [np.eye(2), np.zeros((2, 2))]])
    return A, Phi, Km


@pytest.mark.parametrize("shift", [0.0, 0.05, 0.15, 0.2])
def test_closely_spaced_modes_that_cross_are_tracked_by_content(shift):
    A, Phi, Km = two_mode_crossing(shift)
    tr = track_modes(A, Phi)
    # mode 1's root is near sqrt(1 + shift) even where it lies above mode 2's
    np.testing.assert_allclose(tr.omega, np.sqrt(np.diag(Km)), rtol=0.01)
    assert tr.min_content > 0.9
    if shift >= 0.2:
        assert tr.omega[0] > tr.omega[1]  # sorting by frequency would swap them


def test_min_content_flags_the_mixed_roots_at_the_crossing():
    A, Phi, Km = two_mode_crossing(1.05**2 - 1.0)  # the uncoupled frequencies coincide
    tr = track_modes(A, Phi)
    assert tr.min_content < 0.9
    far = track_modes(*two_mode_crossing(0.3)[:2])
    assert far.min_content > 0.99


def test_overdamped_mode_gets_a_real_pair():
    w, z = 2.0, 1.5
    Phi = np.array([[1.0, 0.0], [0.0, 1.0]])
    A = np.block([[-np.diag([2 * z * w, 0.02]), -np.diag([w**2, 9.0])], [np.eye(2), np.zeros((2, 2))]])
    tr = track_modes(A, Phi)
    assert tr.roots[0].imag == 0
    assert tr.partner_index[0] >= 0 and tr.partner_index[1] == -1
    np.testing.assert_allclose([tr.omega[0], tr.zeta[0]], [w, z], rtol=1e-9)
    np.testing.assert_allclose(tr.roots[1], modal_roots(3.0, 0.01 / 3.0), rtol=1e-9)
    assert tr.other_roots.size == 0


def test_rectangular_phi_tracks_a_subset_with_the_mass_matrix():
    s = chain(5).with_modal_damping([0.01] * 5)
    modes = s.modes()
    p = plant(s, ["w1"], ["w1"])
    tr = track_modes(p.A, modes.Phi[:, :2], n_dof=5, M=s.M)
    np.testing.assert_allclose(tr.omega, modes.omega[:2], rtol=1e-9)
    assert tr.other_roots.size == 3
    np.testing.assert_allclose(np.sort(np.abs(tr.other_roots)), modes.omega[2:], rtol=1e-9)


def test_damping_ratio_and_bad_input():
    assert damping_ratio(-1 + 0j) == pytest.approx(1.0)
    assert damping_ratio(0j) == 0.0
    np.testing.assert_allclose(damping_ratio([-0.1 + 1j, 0.1 + 1j]), [0.1 / np.hypot(0.1, 1)] * 2 * np.array([1, -1]))
    with pytest.raises(ValueError, match="NaN"):
        track_modes(np.full((4, 4), np.nan), np.eye(2))
    with pytest.raises(ValueError, match="states"):
        track_modes(np.eye(2), np.eye(2))
    with pytest.raises(ValueError, match="square"):
        track_modes(np.ones((4, 3)), np.eye(2))
    with pytest.raises(ValueError, match="mass-normalized"):
        track_modes(np.eye(4), np.eye(2), M=2 * np.eye(2))


def test_tracking_arrays_are_read_only():
    s = chain()
    modes = s.modes()
    p = plant(s.with_modal_damping(np.full(s.n, 0.02)), ["w1"], ["w1"])
    tr = track_modes(p.A - p.B @ (0.5 * p.C), modes.Phi, M=s.M)
    for name in ("roots", "zeta", "omega", "content", "plant_fraction", "runner_up", "eigvecs",
                 "index", "other_roots", "other_index", "partner_index", "eigenvalues", "scores",
                 "candidate_index"):
        arr = getattr(tr, name)
        assert isinstance(arr, np.ndarray) and not arr.flags.writeable, name
    with pytest.raises(ValueError, match="read-only"):
        tr.zeta *= 2
    roots = np.array(tr.roots)
    roots[0] = 0.0  # a copy may be changed freely; the result stays as computed
    assert tr.roots[0] != 0.0


def test_complex_modal_matrix_is_rejected():
    s = chain(3)
    modes = s.modes()
    lam, V = sla.eig(plant(s, ["w1"], ["w1"]).A)
    with pytest.raises(ValueError, match="modal matrix Phi must be real"):
        associate_roots(lam, V, modes.Phi * (1 + 1j))


def test_n_dof_must_be_an_integer():
    # int(2.5) used to truncate to 2 without a word
    s = chain(3)
    lam, V = sla.eig(plant(s, ["w1"], ["w1"]).A)
    with pytest.raises(TypeError, match="n_dof must be an integer, got 2.5"):
        associate_roots(lam, V, s.modes().Phi, n_dof=2.5)
    with pytest.raises(ValueError, match="n_dof must be an integer >= 1, got 0"):
        track_modes(plant(s, ["w1"], ["w1"]).A, s.modes().Phi, n_dof=0)
    assert associate_roots(lam, V, s.modes().Phi, n_dof=np.int64(3)).n_modes == 3


@pytest.mark.parametrize("bad, match", [([1j, np.nan], "roots lam contains NaN"), (["a"], "roots lam must be numeric")])
def test_damping_ratio_refuses_nan_and_non_numbers(bad, match):
    # NaN used to come back as a NaN damping ratio
    with pytest.raises(ValueError, match=match):
        damping_ratio(bad)


def test_associate_roots_bad_eigenpairs():
    with pytest.raises(ValueError, match="eigenvalues and eigvecs must be numeric"):
        associate_roots(["a", "b"], np.eye(2), np.eye(1))
    with pytest.raises(ValueError, match="eigvecs must be 2 x 2 for 2 eigenvalues"):
        associate_roots([1j, -1j], np.eye(3), np.eye(1))
    with pytest.raises(ValueError, match="omega_open needs one frequency per column of Phi"):
        associate_roots([1j, -1j], np.eye(2), np.eye(1), omega_open=[1.0, 2.0])


def test_mode_tracking_checks_its_per_mode_arrays():
    s = chain(3)
    tr = track_modes(plant(s, ["w1"], ["w1"]).A, s.modes().Phi)
    fields = {f: getattr(tr, f) for f in tr.__dataclass_fields__}
    with pytest.raises(ValueError, match="per-mode arrays of a ModeTracking must have one length"):
        type(tr)(**{**fields, "zeta": fields["zeta"][:2]})
