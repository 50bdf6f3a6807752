"""Bad input to ssclib.digital: each class of mistake raises a specific error naming the argument,
before anything large is allocated or anything overflows."""

import time

import numpy as np
import pytest

from ssclib.digital import (
    MAX_DELAY_MATRIX_BYTES,
    MAX_DELAY_STEPS,
    PC1000,
    closed_loop_roots_s,
    expm_series,
    expm_series_scaled,
    first_order_lowpass,
    integral_of_expm,
    integral_of_expm_eq39,
    map_to_s,
    pole_check,
    sampled_closed_loop,
    series_error,
    zoh,
    zoh_with_delay,
)

A = np.array([[0.0, 1.0], [-4.0, -0.1]])  # a lightly damped mode at 2 rad/s
B = np.array([[0.0], [1.0]])
C = np.array([[0.0, 1.0]])


# ---------------------------------------------------------------- the known cases of issue 11


def test_zoh_with_a_step_that_overflows_raises_instead_of_returning_inf():
    unstable = -A  # growth rate 0.05/s: e^(0.05 dt) overflows for dt = 1e5 s
    with pytest.raises(ValueError, match="time step dt = 1e\\+05 is too long"):
        zoh(unstable, B, 1e5)
    with pytest.raises(ValueError, match="time step dt"):
        integral_of_expm(unstable, 1e5)
    Ad, _ = zoh(A, B, 1e5)  # a stable A over a long step decays: finite and valid
    assert np.all(np.isfinite(Ad)) and np.abs(Ad).max() < 1e-100


def test_zoh_with_delay_refuses_a_delay_that_needs_a_huge_shift_register():
    t0 = time.perf_counter()
    with pytest.raises(ValueError, match="MAX_DELAY_STEPS = 10000"):
        zoh_with_delay(A, B, 0.01, 1e3)  # 1e5 periods: once a 74.5 GiB allocation
    assert time.perf_counter() - t0 < 1.0
    assert MAX_DELAY_STEPS == 10_000
    # within the step limit but over the memory bound: 16 inputs and 9000 periods
    with pytest.raises(ValueError, match="MAX_DELAY_MATRIX_BYTES"):
        zoh_with_delay(-np.eye(2), np.ones((2, 16)), 1.0, 9000.0)
    n_aug = 2 + 9000 * 16
    assert 8 * n_aug**2 > MAX_DELAY_MATRIX_BYTES
    # the paper's delay is fine
    assert zoh_with_delay(A, B, 0.0005, 1.35 * 0.0005).n_shift == 2


@pytest.mark.parametrize("delay, error", [(-1e-3, ValueError), (np.nan, ValueError), ("x", TypeError),
                                           (True, TypeError), ([0.1], TypeError)])
def test_delay(delay, error):
    with pytest.raises(error, match="delay"):
        zoh_with_delay(A, B, 0.01, delay)


def test_delayed_zoh_shift_slice_index():
    d = zoh_with_delay(A, B, 0.01, 0.0135)
    with pytest.raises(TypeError, match="j"):
        d.shift_slice(1.5)
    with pytest.raises(ValueError, match="j must be in 1..2"):
        d.shift_slice(3)


# ---------------------------------------------------------------- the series


@pytest.mark.parametrize("n_terms, error", [(2.5, TypeError), (15.0, TypeError), (True, TypeError),
                                             ("15", TypeError), (0, ValueError)])
def test_series_term_count(n_terms, error):
    for call in (lambda: expm_series(A * 0.01, n_terms), lambda: expm_series_scaled(A, n_terms),
                 lambda: integral_of_expm_eq39(A, 0.01, "expm", n_terms),
                 lambda: series_error(A, [0.01], n_terms)):
        with pytest.raises(error, match="n_terms"):
            call()


@pytest.mark.parametrize("call, error, match", [
    (lambda: expm_series(A * 0.01, 15, np.nan), ValueError, "warn_tol"),
    (lambda: expm_series(A * 0.01, 15, -1.0), ValueError, "warn_tol"),
    (lambda: expm_series(A * 0.01, 15, "x"), TypeError, "warn_tol"),
    (lambda: expm_series_scaled(A, 15, np.nan), ValueError, "theta"),
    (lambda: expm_series_scaled(A, 15, 0.5, "no"), TypeError, "balance"),
    (lambda: series_error(A, [0.1]).breakdown_norm(np.nan), ValueError, "tol"),
    (lambda: series_error(A, []), ValueError, "dt_values"),
    (lambda: series_error(A, [-1.0]), ValueError, "dt_values"),
    (lambda: series_error(A, [[0.1, 0.2]]), ValueError, "dt_values"),
    (lambda: integral_of_expm(A, "0.1"), TypeError, "dt"),
    (lambda: integral_of_expm(A, True), TypeError, "dt"),
    (lambda: integral_of_expm(A, 0.0), ValueError, "dt"),
    (lambda: integral_of_expm_eq39(A, 0.1, method="pade"), ValueError, "method"),
    (lambda: integral_of_expm_eq39(np.zeros((2, 2)), 0.1), ValueError, "singular"),
])
def test_series_arguments(call, error, match):
    with pytest.raises(error, match=match):
        call()


# ---------------------------------------------------------------- the z-to-s map and the pole check


@pytest.mark.parametrize("call, error, match", [
    (lambda: map_to_s("abc", 0.1), ValueError, "discrete poles z"),
    (lambda: map_to_s([np.nan], 0.1), ValueError, "discrete poles z"),
    (lambda: map_to_s([0.0], 0.1), ValueError, "z = 0"),
    (lambda: map_to_s([0.5], 0.1, near="a"), ValueError, "near"),
    (lambda: map_to_s([0.5], 0.1, near=[]), ValueError, "near"),
    (lambda: map_to_s([0.5], 0.1, warn="no"), TypeError, "warn"),
    (lambda: map_to_s([0.5], "0.1"), TypeError, "dt"),
    (lambda: pole_check("ab", [0.5, 0.4], 0.1), ValueError, "continuous_poles"),
    (lambda: pole_check([-1.0], [np.inf], 0.1), ValueError, "discrete_poles"),
    (lambda: pole_check([-1.0, -2.0], [0.5], 0.1), ValueError, "pair up"),
    (lambda: pole_check([-1.0], [0.9], 0.1).agree(np.nan), ValueError, "digits"),
    (lambda: pole_check([-1.0], [0.9], 0.1).agree("3"), TypeError, "digits"),
    (lambda: pole_check([-1.0], [0.9], 0.1).agree(3, parts=1), TypeError, "parts"),
    (lambda: closed_loop_roots_s([0.5], 0.1), ValueError, "Phi_cl"),
])
def test_map_and_pole_check_arguments(call, error, match):
    with pytest.raises(error, match=match):
        call()


# ---------------------------------------------------------------- the PC-1000 and its filters


@pytest.mark.parametrize("kw, error, match", [
    ({"fc_hz": 0.0}, ValueError, "fc_hz"),
    ({"fc_hz": "100"}, TypeError, "fc_hz"),
    ({"n_channels": 2.5}, TypeError, "n_channels"),
    ({"n_channels": 2.0}, TypeError, "n_channels"),
    ({"n_channels": True}, TypeError, "n_channels"),
    ({"n_channels": 0}, ValueError, "n_channels"),
    ({"gain": np.nan}, ValueError, "filter gain"),
    ({"gain": "1"}, TypeError, "filter gain"),
    ({"gain": [1.0, 2.0]}, TypeError, "filter gain"),
])
def test_first_order_lowpass_arguments(kw, error, match):
    args = {"fc_hz": 100.0, "n_channels": 2, **kw}
    with pytest.raises(error, match=match):
        first_order_lowpass(**args)


F = np.zeros((48, 48))
F[0, 0] = -1.0


@pytest.mark.parametrize("call, error, match", [
    (lambda: PC1000(F, "2000"), TypeError, "rate_hz"),
    (lambda: PC1000(F, True), TypeError, "rate_hz"),
    (lambda: PC1000(F, 0.0), ValueError, "2 to 2000"),
    (lambda: PC1000(F, np.nan), ValueError, "rate_hz"),
    (lambda: PC1000(F, 2000, n_inputs=2.5), TypeError, "n_inputs"),
    (lambda: PC1000(F, 2000, n_outputs=-1), ValueError, "n_outputs"),
    (lambda: PC1000(F, 2000, n_inputs=0), ValueError, "n_inputs = 0, but the matrix uses 1 input"),
    (lambda: PC1000(F, 2000, info=[1, 2]), TypeError, "info"),
    (lambda: PC1000(np.zeros((3, 3)), 2000), ValueError, "48 x 48"),
    (lambda: PC1000.from_rate_gain([1.0, 2.0]), ValueError, "rate gain D"),
    (lambda: PC1000.from_blocks(np.eye(2), np.ones((3, 1)), np.ones((1, 2)), np.ones((1, 1)), 2000), ValueError, "F12"),
    (lambda: PC1000.from_blocks(np.eye(2), np.ones((2, 1)), np.ones((2, 1)), np.ones((1, 1)), 2000), ValueError, "F21"),
    (lambda: PC1000.from_blocks(np.eye(2), np.ones((2, 1)), np.ones((1, 2)), np.ones((1, 2)), 2000), ValueError, "F22"),
    (lambda: PC1000.from_blocks(np.eye(2), np.ones((2, 1)), np.ones((1, 2)), "a", 2000), ValueError, "F22"),
])
def test_pc1000_construction(call, error, match):
    with pytest.raises(error, match=match):
        call()


def _lqg_blocks():
    return (A, B, C), np.array([[1.0, 1.0]]), np.array([[1.0], [1.0]])


@pytest.mark.parametrize("kw, error, match", [
    ({"dt": 0.0}, ValueError, "dt"),
    ({"dt": "0.001"}, TypeError, "dt"),
    ({"dt": 1.0}, ValueError, "2 to 2000"),
    ({"method": "tustin"}, ValueError, "method"),
    ({"n_terms": 2.5}, TypeError, "n_terms"),
    ({"n_terms": 2.5, "method": "expm"}, TypeError, "n_terms"),
])
def test_pc1000_from_lqg_arguments(kw, error, match):
    sys, F_R, K_R = _lqg_blocks()
    args = {"dt": 0.001, **kw}
    with pytest.raises(error, match=match):
        PC1000.from_lqg(sys, F_R, K_R, **args)


def test_pc1000_step_and_run_flags():
    pc = PC1000.from_rate_gain(np.eye(2))
    with pytest.raises(TypeError, match="full"):
        pc.step([1.0, 2.0], full="no")
    with pytest.raises(TypeError, match="reset"):
        pc.run(np.ones((3, 2)), reset=0)
    with pytest.raises(ValueError, match="Y must be n_steps x channels"):
        pc.run(np.ones((2, 2, 2)))


# ---------------------------------------------------------------- the sampled loop


@pytest.fixture(scope="module")
def pc100():
    return PC1000.from_rate_gain([[0.1]], 100.0)


@pytest.mark.parametrize("kw, error, match", [
    ({"delay": "x"}, TypeError, "delay"),
    ({"delay": -1.0}, ValueError, "delay"),
    ({"delay": 1e3}, ValueError, "MAX_DELAY_STEPS"),
    ({"sensor_gain": "x"}, ValueError, "sensor_gain"),
    ({"actuator_gain": [1.0, 2.0]}, ValueError, "actuator_gain"),
    ({"sensor_filter": 5}, TypeError, "sensor_filter"),
    ({"sensor_filter": (1, 2, 3)}, ValueError, "sensor_filter"),
    ({"output_filter": first_order_lowpass(10.0, 2)}, ValueError, "output_filter"),
])
def test_sampled_closed_loop_arguments(pc100, kw, error, match):
    with pytest.raises(error, match=match):
        sampled_closed_loop((A, B, C), pc100, 0.01, **kw)


def test_sampled_closed_loop_controller_kind(pc100):
    with pytest.raises(TypeError, match="controller"):
        sampled_closed_loop((A, B, C), "pc", 0.01)
    with pytest.raises(ValueError, match="controller"):
        sampled_closed_loop((A, B, C), (1, 2, 3), 0.01)
    loop = sampled_closed_loop((A, B, C), pc100, 0.01)
    with pytest.raises(ValueError, match="w must have 2 rows"):
        loop.split([1.0])
    assert set(loop.split(np.zeros(2))) == set(loop.slices)
