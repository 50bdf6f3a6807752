"""Tests of ssclib.core.statespace: the state space of Eqs. (2)-(5) and the design time unit (cs)."""

import control
import numpy as np
import pytest
import scipy.linalg as sla

from ssclib.core import (
    TIME_UNIT_CS,
    Structure,
    first_order,
    plant,
    reduce_model,
    reduced_plant,
)
from ssclib.model.lab import (
    PAIRS,
    REDUCED_DOF,
    damped_lab_structure,
    lab_damping_ratios,
)

ZETA = np.array([0.03, 0.01, 0.05])
ACT = ("w2", "w4")
SEN = ("w4", "w3", "w2")


@pytest.fixture(scope="module")
def structure(cantilever):
    return cantilever().with_modal_damping(ZETA)


@pytest.fixture(scope="module")
def p(structure):
    return plant(structure, ACT, SEN)


def damped_modal_eigenvalues(structure, zeta):
    """-zeta w +- j w sqrt(1 - zeta^2) of every mode (zeta zero beyond those given)."""
    w = structure.modes().omega
    z = np.zeros(w.size)
    z[: len(zeta)] = zeta
    up = -z * w + 1j * w * np.sqrt(1 - z**2)
    return np.concatenate([up, up.conj()])


def sort_eig(lam):
    return lam[np.lexsort((lam.imag, np.round(lam.real, 9)))]


def assert_same_eigs(a, b, rtol=1e-9):
    a, b = np.asarray(a), np.asarray(b)
    assert a.shape == b.shape
    # match each eigenvalue of a to the nearest of b, one to one
    b = list(b)
    scale = max(np.abs(a).max(), 1.0)
    for x in a:
        k = int(np.argmin(np.abs(np.array(b) - x)))
        assert abs(b[k] - x) < rtol * scale, (x, b[k])
        b.pop(k)


# --------------------------------------------------------------------------------------------
# Eqs. (3)-(5): layout, velocities first
# --------------------------------------------------------------------------------------------


def test_state_space_layout(structure, p):
    n = structure.n
    MinvK = sla.solve(structure.M, structure.K)
    MinvC = sla.solve(structure.M, structure.C)
    MinvU = sla.solve(structure.M, structure.load_matrix(ACT))
    assert p.A.shape == (2 * n, 2 * n) and p.B.shape == (2 * n, 2) and p.C.shape == (3, 2 * n)
    np.testing.assert_allclose(p.A[:n, :n], -MinvC, atol=1e-12 * np.abs(MinvC).max())
    np.testing.assert_allclose(p.A[:n, n:], -MinvK, rtol=1e-10, atol=1e-12 * np.abs(MinvK).max())
    np.testing.assert_array_equal(p.A[n:, :n], np.eye(n))
    np.testing.assert_array_equal(p.A[n:, n:], np.zeros((n, n)))
    np.testing.assert_allclose(p.B[:n], MinvU, rtol=1e-10, atol=1e-12 * np.abs(MinvU).max())
    np.testing.assert_array_equal(p.B[n:], np.zeros((n, 2)))
    # sensors read velocities (first half of x), in the order given
    expected_C = np.zeros((3, 2 * n))
    for i, lab in enumerate(SEN):
        expected_C[i, structure.index(lab)] = 1.0
    np.testing.assert_array_equal(p.C, expected_C)
    assert p.time_unit == 1.0 and p.n_dof == n and p.n_states == 2 * n
    assert p.actuators == ACT and p.sensors == SEN and p.dof_labels == structure.dof_labels


def test_eigenvalues_are_damped_modal_eigenvalues(structure, p):
    assert_same_eigs(np.linalg.eigvals(p.A), damped_modal_eigenvalues(structure, ZETA))


def test_undamped_structure_has_imaginary_eigenvalues(structure):
    s = structure
    s0 = Structure(s.M, s.K, s.dof_labels)
    lam = np.linalg.eigvals(plant(s0, ACT, SEN).A)
    assert np.all(np.abs(lam.real) < 1e-8 * np.abs(lam).max())


def test_first_order_bad_shapes():
    with pytest.raises(ValueError, match="n x n"):
        first_order(np.eye(2), np.eye(3), np.ones((3, 1)))
    with pytest.raises(ValueError, match="NaN"):
        first_order(np.eye(2), np.full((2, 2), np.nan), np.ones((2, 1)))


# --------------------------------------------------------------------------------------------
# time unit
# --------------------------------------------------------------------------------------------


def test_in_time_unit_scales_eigenvalues(p):
    pc = p.in_time_unit(TIME_UNIT_CS)
    assert pc.time_unit == TIME_UNIT_CS
    lam_s = np.linalg.eigvals(p.A)
    lam_cs = np.linalg.eigvals(pc.A)
    assert_same_eigs(lam_cs, TIME_UNIT_CS * lam_s)
    assert_same_eigs(pc.per_second(lam_cs), lam_s)
    np.testing.assert_allclose(p.per_second(lam_s), lam_s)  # seconds: identity


def test_in_time_unit_round_trip(p):
    back = p.in_time_unit(0.01).in_time_unit(1.0)
    np.testing.assert_allclose(back.A, p.A, rtol=1e-13, atol=1e-13 * np.abs(p.A).max())
    np.testing.assert_allclose(back.B, p.B, rtol=1e-13, atol=1e-13 * np.abs(p.B).max())
    np.testing.assert_allclose(back.C, p.C, rtol=1e-13)
    assert back.time_unit == 1.0
    # units compose: 1 -> 0.1 -> 0.01 equals 1 -> 0.01
    two = p.in_time_unit(0.1).in_time_unit(0.01)
    one = p.in_time_unit(0.01)
    np.testing.assert_allclose(two.A, one.A, rtol=1e-13, atol=1e-14)
    np.testing.assert_allclose(two.B, one.B, rtol=1e-13, atol=1e-14)
    np.testing.assert_allclose(two.C, one.C, rtol=1e-13)


def test_plant_time_unit_argument(structure, p):
    pc = plant(structure, ACT, SEN, time_unit=TIME_UNIT_CS)
    ref = p.in_time_unit(TIME_UNIT_CS)
    np.testing.assert_array_equal(pc.A, ref.A)
    np.testing.assert_array_equal(pc.B, ref.B)
    np.testing.assert_array_equal(pc.C, ref.C)


def test_frequency_response_in_cs(p):
    # y' = tu y (velocity per cs) and s' = tu s, so G'(tu s) = tu G(s)
    tu = TIME_UNIT_CS
    pc = p.in_time_unit(tu)
    for s in (3.0j, 17.0j, 2.0 + 40.0j):
        G = p.C @ np.linalg.solve(s * np.eye(p.n_states) - p.A, p.B)
        Gc = pc.C @ np.linalg.solve(tu * s * np.eye(pc.n_states) - pc.A, pc.B)
        np.testing.assert_allclose(Gc, tu * G, rtol=1e-10, atol=1e-14 * np.abs(G).max())


def test_rate_feedback_same_in_seconds_and_cs(structure):
    # colocated pairs with a positive definite rate gain D (lb-s/in), u = -D y
    p = plant(structure, ACT, ACT)
    D = np.array([[0.03, 0.01], [0.01, 0.02]])
    lam_s = np.linalg.eigvals(p.A - p.B @ p.rate_gain(D) @ p.C)
    np.testing.assert_array_equal(p.rate_gain(D), D)
    pc = p.in_time_unit(TIME_UNIT_CS)
    np.testing.assert_allclose(pc.rate_gain(D), D / TIME_UNIT_CS)
    lam_cs = np.linalg.eigvals(pc.A - pc.B @ pc.rate_gain(D) @ pc.C)
    assert_same_eigs(pc.per_second(lam_cs), lam_s)
    # the feedback does something, so the test can tell a wrong gain conversion
    lam_wrong = np.linalg.eigvals(pc.A - pc.B @ D @ pc.C)
    assert np.abs(np.sort_complex(pc.per_second(lam_wrong)) - np.sort_complex(lam_s)).max() > 1e-3
    # colocated rate feedback adds damping to every mode
    lam_open = damped_modal_eigenvalues(structure, ZETA)
    assert np.all(lam_s.real < 0)
    assert np.sort(lam_s.real).max() < np.sort(lam_open.real).max()


@pytest.mark.parametrize("tu", [0.0, -0.01, np.nan])
def test_in_time_unit_bad_input(p, tu):
    with pytest.raises(ValueError, match="time unit"):
        p.in_time_unit(tu)


def test_rate_gain_nan(p):
    with pytest.raises(ValueError, match="NaN"):
        p.rate_gain([[np.nan]])


# --------------------------------------------------------------------------------------------
# python-control, output rows, labels
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("tu", [1.0, TIME_UNIT_CS])
def test_to_statespace(p, tu):
    q = p.in_time_unit(tu)
    sys = q.to_statespace()
    assert isinstance(sys, control.StateSpace)
    np.testing.assert_array_equal(sys.A, q.A)
    np.testing.assert_array_equal(sys.B, q.B)
    np.testing.assert_array_equal(sys.C, q.C)
    np.testing.assert_array_equal(sys.D, np.zeros((len(SEN), len(ACT))))
    assert sys.isctime()


def test_velocity_and_displacement_rows(structure, p):
    n = structure.n
    V = p.velocity_rows(["w1"])
    X = p.displacement_rows(["w1", "t4"])
    assert V.shape == (1, 2 * n) and V[0, structure.index("w1")] == 1.0 and V.sum() == 1.0
    assert X[0, n + structure.index("w1")] == 1.0 and X[1, n + structure.index("t4")] == 1.0
    assert X.sum() == 2.0
    # displacement is the integral of velocity: X A = V on the displacement rows
    np.testing.assert_array_equal(X[:1] @ p.A, V)


def test_unknown_sensor_label(structure, p):
    with pytest.raises(KeyError, match="'w7'.*not in the model"):
        plant(structure, ACT, ("w1", "w7"))
    with pytest.raises(KeyError, match="'w7'"):
        p.velocity_rows(["w7"])


def test_unknown_actuator_label(structure):
    with pytest.raises(KeyError, match="'w7'"):
        plant(structure, ("w7",), SEN)


def test_unknown_displacement_label(p):
    with pytest.raises(KeyError, match="'w7'"):
        p.displacement_rows(["w7"])


# --------------------------------------------------------------------------------------------
# reduced plant on the lab structure
# --------------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def lab_reduced():
    s = damped_lab_structure()
    zeta = lab_damping_ratios()[: len(REDUCED_DOF)]
    return s, reduce_model(s, REDUCED_DOF, zeta), zeta


def test_reduced_plant_eigenvalues(lab_reduced):
    s, red, zeta = lab_reduced
    pr = reduced_plant(red, PAIRS, PAIRS)
    assert pr.A.shape == (12, 12) and pr.B.shape == (12, 3) and pr.C.shape == (3, 12)
    w = s.modes().omega[:6]
    up = -zeta * w + 1j * w * np.sqrt(1 - zeta**2)
    assert_same_eigs(np.linalg.eigvals(pr.A), np.concatenate([up, up.conj()]), rtol=1e-10)
    # the full plant has the same six modes among its 19
    pf = plant(s, PAIRS, PAIRS)
    lam_f = np.linalg.eigvals(pf.A)
    for x in up:
        assert np.abs(lam_f - x).min() < 1e-8 * abs(x)


def test_reduced_plant_in_cs(lab_reduced):
    _, red, _ = lab_reduced
    pr = reduced_plant(red, PAIRS, PAIRS)
    pc = reduced_plant(red, PAIRS, PAIRS, time_unit=TIME_UNIT_CS)
    np.testing.assert_array_equal(pc.A, pr.in_time_unit(TIME_UNIT_CS).A)
    assert_same_eigs(pc.per_second(np.linalg.eigvals(pc.A)), np.linalg.eigvals(pr.A))


def test_reduced_plant_unknown_sensor(lab_reduced):
    _, red, _ = lab_reduced
    with pytest.raises(KeyError, match="'w2'"):
        reduced_plant(red, PAIRS, ("w2",))


def test_reduced_plant_unknown_actuator(lab_reduced):
    _, red, _ = lab_reduced
    with pytest.raises(KeyError, match="'w2'"):
        reduced_plant(red, ("w2",), PAIRS)


# --------------------------------------------------------------------------------------------
# stored arrays are read-only
# --------------------------------------------------------------------------------------------


def test_plant_matrices_are_read_only(p):
    for name in ("A", "B", "C"):
        arr = getattr(p, name)
        assert not arr.flags.writeable, name
        with pytest.raises(ValueError, match="read-only"):
            arr *= 2
    q = p.in_time_unit(TIME_UNIT_CS)
    assert not (q.A.flags.writeable or q.B.flags.writeable or q.C.flags.writeable)


def test_plant_keeps_a_copy_of_the_callers_matrices(p):
    A, B, C = np.array(p.A), np.array(p.B), np.array(p.C)
    q = type(p)(A, B, C, p.time_unit, list(p.dof_labels), list(p.actuators), list(p.sensors))
    A[0, 0] += 1.0
    assert A.flags.writeable
    assert q.A[0, 0] == p.A[0, 0]
    assert q.dof_labels == p.dof_labels and isinstance(q.actuators, tuple)
