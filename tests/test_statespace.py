"""Tests of ssclib.core.statespace and ssclib.core.closedloop: the state space of Eqs. (2)-(5), the
design time unit (cs), the one loop-closing function, and the errors of bad input."""

import control
import numpy as np
import pytest
import scipy.linalg as sla

from ssclib.core import (
    TIME_UNIT_CS,
    ClosedLoop,
    Controller,
    Plant,
    Structure,
    feedback,
    first_order,
    plant,
    reduce_model,
    reduced_plant,
    system_matrices,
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


# --------------------------------------------------------------------------------------------
# bad input: the plant
# --------------------------------------------------------------------------------------------


def _plant_args(p, **change):
    args = dict(A=p.A, B=p.B, C=p.C, time_unit=p.time_unit, dof_labels=p.dof_labels, actuators=p.actuators,
                sensors=p.sensors)
    args.update(change)
    return args


@pytest.mark.parametrize("change, error, match", [
    ({"A": "nan"}, ValueError, "plant matrix A"),
    ({"time_unit": 0.0}, ValueError, r"time_unit \(seconds per time unit\) must be a positive finite number"),
    ({"time_unit": -0.01}, ValueError, "time_unit"),
    ({"time_unit": np.inf}, ValueError, "time_unit"),
    ({"time_unit": True}, TypeError, "time_unit .* must be a real number"),
    ({"time_unit": "0.01"}, TypeError, "time_unit .* must be a real number"),
    ({"dof_labels": ("w1",)}, ValueError, "has 8 DOF"),
    ({"actuators": ("w2",)}, ValueError, "1 actuator labels for 2 inputs"),
    ({"actuators": ("w2", "w9")}, KeyError, "plant actuators: unknown label.*'w9'"),
    ({"sensors": ("w4", "w3", 2)}, TypeError, "plant sensors must be strings"),
    ({"sensors": ("w4", "w4", "w2")}, ValueError, "plant sensors must be unique"),
])
def test_plant_refuses_bad_fields(p, change, error, match):
    if change.get("A") == "nan":
        A = np.array(p.A)
        A[0, 0] = np.nan
        change = {"A": A}
        match = "plant matrix A contains NaN"
    with pytest.raises(error, match=match):
        Plant(**_plant_args(p, **change))


def test_plant_function_bad_arguments(structure):
    with pytest.raises(TypeError, match="structure must be a Structure, got tuple"):
        plant((structure.M, structure.K), ACT, SEN)
    # True == 1.0, but a bool is no time unit: it used to give a plant in seconds
    with pytest.raises(TypeError, match="time_unit must be a real number, got True"):
        plant(structure, ACT, SEN, time_unit=True)
    with pytest.raises(ValueError, match="time_unit must be a positive finite number, got 0"):
        plant(structure, ACT, SEN, time_unit=0)
    with pytest.raises(ValueError, match="actuator labels must be unique"):
        plant(structure, ("w2", "w2"), SEN)
    # one label as a string is that label
    np.testing.assert_array_equal(plant(structure, "w2", "w4").B, plant(structure, ["w2"], ["w4"]).B)


def test_reduced_plant_bad_arguments(lab_reduced, structure):
    _, red, _ = lab_reduced
    with pytest.raises(TypeError, match="reduced must be a ReducedModel, got Structure"):
        reduced_plant(structure, PAIRS, PAIRS)
    with pytest.raises(ValueError, match="time_unit must be a positive finite number"):
        reduced_plant(red, PAIRS, PAIRS, time_unit=-1.0)


def test_first_order_refuses_vectors_and_empty_models():
    with pytest.raises(ValueError, match="m\\^-1 k must be an n x n matrix with n >= 1"):
        first_order([1.0], [2.0], [[1.0]])
    with pytest.raises(ValueError, match="m\\^-1 k must be an n x n matrix with n >= 1"):
        first_order(np.zeros((0, 0)), np.zeros((0, 0)), np.zeros((0, 1)))
    with pytest.raises(ValueError, match="m\\^-1 U n x n_c; got .*\\(2,\\)"):
        first_order(np.eye(2), np.eye(2), np.ones(2))


def test_rate_gain_and_per_second_bad_input(p):
    with pytest.raises(ValueError, match="rate gain D must be 2 x 3, got 3 x 3"):
        p.rate_gain(np.eye(3))
    with pytest.raises(ValueError, match="rate gain D must be a matrix"):
        p.rate_gain(1.0)
    with pytest.raises(ValueError, match="eigenvalues lam contains NaN"):
        p.per_second([1j, np.nan])
    with pytest.raises(TypeError, match="time unit must be a real number"):
        p.in_time_unit("cs")


def test_output_rows_bad_labels(p):
    with pytest.raises(TypeError, match="sensor DOF labels must be strings"):
        p.velocity_rows([1])
    with pytest.raises(TypeError, match="probe DOF labels must be a string or a sequence"):
        p.displacement_rows(None)
    np.testing.assert_array_equal(p.velocity_rows("w1"), p.velocity_rows(["w1"]))


# --------------------------------------------------------------------------------------------
# the loop-closing function
# --------------------------------------------------------------------------------------------


def test_feedback_agrees_with_python_control(p):
    # a dynamic controller (first-order filter on each sensor, then a gain) closed both ways
    rng = np.random.default_rng(1)
    ny, nu = p.C.shape[0], p.B.shape[1]
    ctrl = Controller(-3.0 * np.eye(ny), 3.0 * np.eye(ny), 0.2 * rng.standard_normal((nu, ny)), np.zeros((nu, ny)))
    ours = np.sort_complex(np.linalg.eigvals(feedback(p, ctrl).A))
    sys = control.ss(p.A, p.B, p.C, 0)
    theirs = np.sort_complex(control.feedback(sys, control.ss(ctrl.A, ctrl.B, ctrl.C, ctrl.D)).poles())
    assert_same_eigs(ours, theirs, rtol=1e-8)


@pytest.mark.parametrize("sign", [True, 1.5, "1", 0, 2])
def test_feedback_sign_must_be_plus_or_minus_one(p, sign):
    # True == 1 used to be taken as positive feedback
    with pytest.raises(ValueError, match="sign .* must be one of -1, 1"):
        feedback(p, np.zeros((2, 3)), sign=sign)


def test_feedback_bad_gains_and_plants(p):
    with pytest.raises(ValueError, match="feedback gain contains NaN"):
        feedback(p, np.full((2, 3), np.nan))
    with pytest.raises(ValueError, match="feedback gain must be numeric"):
        feedback(p, [["a", "b", "c"]] * 2)
    with pytest.raises(ValueError, match="the gain must be 2 x 3 .output feedback., got shape \\(3, 2\\)"):
        feedback(p, np.zeros((3, 2)))
    with pytest.raises(TypeError, match="state must be True or False, got 'yes'"):
        feedback(p, np.zeros((2, 16)), state="yes")
    with pytest.raises(ValueError, match="plant A contains NaN"):
        feedback((np.full((2, 2), np.nan), np.ones((2, 1)), np.ones((1, 2))), [[1.0]])
    with pytest.raises(ValueError, match="plant A must be square"):
        feedback((np.ones((2, 3)), np.ones((2, 1)), np.ones((1, 3))), [[1.0]])
    with pytest.raises(TypeError, match="the system must be an ssclib Plant"):
        feedback("plant", [[1.0]])
    with pytest.raises(ValueError, match="controller A must be square"):
        feedback(p, _FakeController(np.ones((2, 3))))


class _FakeController:
    """A system-like object with a non-square A (what a Controller refuses at construction)."""

    def __init__(self, A):
        self.A, self.B, self.C, self.D = A, np.zeros((2, 3)), np.zeros((2, 2)), np.zeros((2, 3))


def test_controller_and_closed_loop_check_their_matrices():
    with pytest.raises(ValueError, match="controller feedthrough D must be 1 x 2, got 2 x 2"):
        Controller(np.eye(1), np.ones((1, 2)), np.ones((1, 1)), np.ones((2, 2)))
    with pytest.raises(ValueError, match="closed-loop matrix A must be a square matrix"):
        ClosedLoop(np.ones((2, 3)), np.ones((2, 1)), np.ones((1, 2)), 2)
    with pytest.raises(ValueError, match="n_plant must be an integer between 0 and 2, got 3"):
        ClosedLoop(np.eye(2), np.ones((2, 1)), np.ones((1, 2)), 3)
    with pytest.raises(TypeError, match="n_plant must be an integer, got 2.0"):
        ClosedLoop(np.eye(2), np.ones((2, 1)), np.ones((1, 2)), 2.0)
    with pytest.raises(ValueError, match="sampling period dt must be a positive finite number"):
        ClosedLoop(np.eye(2), np.ones((2, 1)), np.ones((1, 2)), 2, dt=0.0)
    with pytest.raises(TypeError, match="feedthrough must be True or False"):
        system_matrices((np.eye(2), np.ones((2, 1)), np.ones((1, 2))), feedthrough=1)
