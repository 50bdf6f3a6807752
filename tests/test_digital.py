"""Tests of the digital implementation (Eqs. 37-42): series, hold, delay, PC-1000, sampled loop."""

import math
import warnings

import numpy as np
import pytest
import scipy.linalg as sla
import scipy.signal as sig

from ssclib.core import TIME_UNIT_CS, Structure, plant
from ssclib.digital import (
    PC1000,
    AliasingWarning,
    SeriesAccuracyWarning,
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

DT = 1e-3


# ---------------------------------------------------------------- fixtures


def _observer_like(seed=0, omegas=(12.0, 30.0, 55.0, 59.0, 91.0, 143.0), sigma=40.0):
    """12-state matrix with poles -sigma +- i omega (a Kalman filter near -40 1/s), non-normal."""
    rng = np.random.default_rng(seed)
    A0 = sla.block_diag(*[np.array([[-sigma, w], [-w, -sigma]]) for w in omegas])
    T = np.eye(A0.shape[0]) + 0.3 * rng.standard_normal(A0.shape)
    return T @ A0 @ np.linalg.inv(T)


def _chain(n=3):
    """Spring-mass chain in lb, in, s with light modal-like damping."""
    m = np.diag(np.linspace(0.01, 0.02, n))
    k = 50.0 * (2 * np.eye(n) - np.eye(n, k=1) - np.eye(n, k=-1))
    k[-1, -1] = 50.0
    return Structure(m, k, [f"w{i + 1}" for i in range(n)], C=0.002 * k)


def _lqg(p, q=1.0, r=0.22):
    """LQG gains designed as in the paper in the time unit cs (Q = q I, R = r I, unit noise),
    returned for the plant in seconds: (A, B, C, F, K) with u = -F xhat, xhat' = ... + K y."""
    tu = TIME_UNIT_CS
    pc = p.in_time_unit(tu)
    A, B, C = pc.A, pc.B, pc.C
    n = A.shape[0]
    P = sla.solve_continuous_are(A, B, q * np.eye(n), r * np.eye(B.shape[1]))
    Fc = B.T @ P / r
    S_ = sla.solve_continuous_are(A.T, C.T, np.eye(n), np.eye(C.shape[0]))
    Kc = S_ @ C.T
    # back to seconds: x_cs = S x_s with S = diag(tu I, I); u = -Fc S x_s; K_s = S^-1 Kc
    S = np.diag(np.r_[np.full(p.n_dof, tu), np.ones(p.n_dof)])
    return p.A, p.B, p.C, Fc @ S, np.linalg.solve(S, Kc)


@pytest.fixture(scope="module")
def small_plant():
    s = _chain(3)
    return plant(s, actuators=["w1", "w3"], sensors=["w1", "w3"])


# ---------------------------------------------------------------- matrix exponential


def test_series_agrees_with_expm_for_small_steps():
    A = _observer_like()
    for dt in (1e-4, 1e-3):
        E = expm_series(A * dt, 15)
        assert np.linalg.norm(E - sla.expm(A * dt), 1) / np.linalg.norm(sla.expm(A * dt), 1) < 1e-14


def test_series_counts_terms():
    A = np.array([[0.3]])
    for n in (1, 2, 5):
        expected = sum(0.3**k / math.factorial(k) for k in range(n))
        assert expm_series(A, n, warn_tol=None)[0, 0] == pytest.approx(expected, rel=1e-15)


def test_plain_series_fails_for_large_steps_and_warns_while_scaled_agrees():
    A = _observer_like()
    big = A * 0.2  # ||A dt||_1 ~ 170
    with pytest.warns(SeriesAccuracyWarning):
        E = expm_series(big, 15)
    ref = sla.expm(big)
    assert not np.isfinite(E).all() or np.linalg.norm(E - ref, 1) > 1e3 * np.linalg.norm(ref, 1)
    Es = expm_series_scaled(big, 15)
    assert np.linalg.norm(Es - ref, 1) / np.linalg.norm(ref, 1) < 1e-10
    # the classic case of cancellation: e^{-30}
    with pytest.warns(SeriesAccuracyWarning):
        assert abs(expm_series(np.array([[-30.0]]))[0, 0] - np.exp(-30)) > 1.0
    assert expm_series_scaled(np.array([[-30.0]]))[0, 0] == pytest.approx(np.exp(-30), rel=1e-12)


def test_scaled_series_balances_a_badly_scaled_matrix():
    A = _observer_like() * DT
    T = np.diag(10.0 ** np.arange(-6, 6))  # states in very different units
    Ab = T @ A @ np.linalg.inv(T)
    assert np.linalg.norm(Ab, 1) > 1e6
    ref = T @ sla.expm(A) @ np.linalg.inv(T)
    err = lambda E: np.abs(np.linalg.inv(T) @ (E - ref) @ T).max()  # noqa: E731
    assert err(expm_series_scaled(Ab)) < 1e-14
    assert err(expm_series_scaled(Ab, balance=False)) > 10 * err(expm_series_scaled(Ab))


def test_no_warning_where_series_is_accurate():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        expm_series(_observer_like() * DT)


def test_series_error_sweep():
    A = _observer_like()
    dts = np.logspace(-4, -0.5, 15)
    se = series_error(A, dts, 15)
    assert se.plain[0] < 1e-14 and se.scaled.max() < 1e-11
    assert se.plain[-1] > 1.0  # broken down at the largest step
    bk = se.breakdown_norm(1e-10)
    assert 1.0 < bk < se.norm[-1]
    assert np.all(np.diff(se.norm) > 0) and np.allclose(se.radius, np.abs(np.linalg.eigvals(A)).max() * dts)
    assert np.isnan(series_error(A, [1e-4], 15).breakdown_norm(1e-10))


# ---------------------------------------------------------------- integral and hold


def test_integral_of_expm_forms_agree_and_singular_case():
    A = _observer_like()
    G = integral_of_expm(A, DT)
    assert np.allclose(integral_of_expm_eq39(A, DT), G, rtol=1e-12, atol=1e-18)
    assert np.allclose(integral_of_expm_eq39(A, DT, method="series"), G, rtol=1e-10, atol=1e-18)
    # by quadrature (Simpson) on a fine grid
    s = np.linspace(0, DT, 201)
    vals = np.array([sla.expm(A * si) for si in s])
    from scipy.integrate import simpson

    assert np.allclose(simpson(vals, x=s, axis=0), G, rtol=1e-9, atol=1e-15)
    # singular A: integrator plus rigid body
    Z = np.array([[0.0, 0.0], [1.0, 0.0]])
    assert np.allclose(integral_of_expm(Z, 0.5), [[0.5, 0.0], [0.125, 0.5]])
    with pytest.raises(ValueError, match="singular"):
        integral_of_expm_eq39(Z, 0.5)


def test_zoh_matches_cont2discrete(small_plant):
    A, B, C = small_plant.A, small_plant.B, small_plant.C
    D = np.zeros((C.shape[0], B.shape[1]))
    for dt in (1e-3, 5e-3):
        Ad, Bd = zoh(A, B, dt)
        Ad2, Bd2, *_ = sig.cont2discrete((A, B, C, D), dt, method="zoh")
        assert np.allclose(Ad, Ad2, rtol=1e-12, atol=1e-14)
        assert np.allclose(Bd, Bd2, rtol=1e-12, atol=1e-14)


def test_delay_zero_and_one_step(small_plant):
    A, B = small_plant.A, small_plant.B
    Ad, Bd = zoh(A, B, DT)
    d0 = zoh_with_delay(A, B, DT, 0.0)
    assert d0.n_shift == 0 and np.allclose(d0.Phi, Ad) and np.allclose(d0.Gamma, Bd)
    d1 = zoh_with_delay(A, B, DT, DT)
    n, m = B.shape
    assert d1.n_shift == 1 and d1.m == 1 and d1.frac == 0.0
    assert np.allclose(d1.Phi, np.block([[Ad, Bd], [np.zeros((m, n)), np.zeros((m, m))]]))
    assert np.allclose(d1.Gamma, np.vstack([np.zeros((n, m)), np.eye(m)]))
    delay = 1.35 * DT
    d = zoh_with_delay(A, B, DT, delay)
    whole = math.floor(delay / DT)  # whole sampling periods of the delay; the rest is fractional
    assert (d.m, d.n_shift) == (whole, whole + 1) and d.frac == pytest.approx(delay - whole * DT)
    assert np.allclose(d.B1 + d.B0, Bd)  # the two parts of the hold integral add up
    assert d.shift_slice(2) == slice(n + m, n + 2 * m)


def _fine_delayed_response(A, B, dt, delay, U, n_sub):
    """State at the sampling instants of x' = A x + B u(t - delay) with u a stair of U, by
    stepping with a substep h = dt/n_sub on which the delayed input is constant."""
    h = dt / n_sub
    lag = delay / h
    assert abs(lag - round(lag)) < 1e-9, "delay must be a whole number of substeps"
    lag = int(round(lag))
    Ah, Bh = sig.cont2discrete((A, B, np.eye(A.shape[0]), np.zeros((A.shape[0], B.shape[1]))), h)[:2]
    x = np.zeros(A.shape[0])
    X = [x]
    for j in range(len(U) * n_sub):
        i = j - lag  # substep index of the input being applied
        u = U[i // n_sub] if i >= 0 else np.zeros(B.shape[1])
        x = Ah @ x + Bh @ u
        if (j + 1) % n_sub == 0:
            X.append(x)
    return np.array(X)


@pytest.mark.parametrize("factor", [0.5, 1.35, 2.7])
def test_fractional_delay_against_fine_simulation(small_plant, factor):
    A, B = small_plant.A, small_plant.B
    dt = 2e-3
    rng = np.random.default_rng(1)
    U = rng.standard_normal((30, B.shape[1]))
    Xf = _fine_delayed_response(A, B, dt, factor * dt, U, n_sub=20)
    d = zoh_with_delay(A, B, dt, factor * dt)
    w = np.zeros(d.Phi.shape[0])
    for k, u in enumerate(U):
        assert np.allclose(w[d.plant_slice], Xf[k], rtol=1e-9, atol=1e-12 * np.abs(Xf).max())
        w = d.Phi @ w + d.Gamma @ u


def test_lowpass_filter():
    A, B, C, D = first_order_lowpass(200.0, 3, gain=2.0)
    assert A.shape == (3, 3)
    wc = 2 * np.pi * 200.0
    H = [(C @ np.linalg.solve(1j * w * np.eye(3) - A, B) + D)[0, 0] for w in (1e-3, wc, 64 * wc)]
    assert np.allclose((C @ np.linalg.solve(1j * wc * np.eye(3) - A, B))[0, 1:], 0)  # channels independent
    assert abs(H[0]) == pytest.approx(2.0, rel=1e-9)
    assert abs(H[1]) == pytest.approx(2.0 / np.sqrt(2), rel=1e-12)
    assert 20 * np.log10(abs(H[2]) / 2.0) == pytest.approx(-6.02 * 6, abs=0.05)  # 6 octaves
    with pytest.raises(ValueError):
        first_order_lowpass(-1.0, 3)
    with pytest.raises(ValueError):
        first_order_lowpass(200.0, 0)


# ---------------------------------------------------------------- the PC-1000


def test_from_rate_gain_holds_only_minus_D():
    D = np.array([[3.0, 0.5, 0.1], [0.5, 2.0, 0.2], [0.1, 0.2, 1.0]])
    pc = PC1000.from_rate_gain(D)
    F = pc.matrix
    assert F.shape == (48, 48) and pc.rate_hz == 2000.0
    assert np.array_equal(F[:3, :3], -D)
    rest = F.copy()
    rest[:3, :3] = 0
    assert not rest.any()
    assert (pc.n_inputs, pc.n_outputs, pc.n_states) == (3, 3, 0)
    y = np.array([0.1, -0.2, 0.3])
    assert np.allclose(pc.step(y), -D @ y, rtol=1e-15, atol=0)
    assert pc.step(np.r_[y, np.zeros(13)], full=True).shape == (16,)
    assert pc.discrete_poles().size == 0


def test_lqg_emulator_against_dlsim(small_plant):
    A, B, C, F, K = _lqg(small_plant)
    pc = PC1000.from_lqg((A, B, C), F, K, DT)
    F11, F12, F21, F22 = pc.used_blocks()
    assert pc.n_states == A.shape[0] and not F11.any() and np.array_equal(F12, -F)
    rng = np.random.default_rng(3)
    Y = rng.standard_normal((60, C.shape[0]))
    U = pc.run(Y)
    _, Ud, _ = sig.dlsim((F22, F21, F12, F11, DT), Y)
    assert np.allclose(U, Ud, rtol=1e-12, atol=1e-12 * np.abs(Ud).max())
    # step keeps the state: continuing a record equals running it whole
    pc.reset()
    U1 = pc.run(Y[:25])
    U2 = pc.run(Y[25:], reset=False)
    assert np.allclose(np.vstack([U1, U2]), U)
    # observer in the first slots only, the rest of F zero
    Fm = pc.matrix.copy()
    nx, ny, nu = A.shape[0], C.shape[0], B.shape[1]
    Fm[:nu, 16:16 + nx] = 0
    Fm[16:16 + nx, :ny] = 0
    Fm[16:16 + nx, 16:16 + nx] = 0
    assert not Fm.any()


def test_lqg_series_and_expm_and_time_unit(small_plant):
    A, B, C, F, K = _lqg(small_plant)
    a = PC1000.from_lqg((A, B, C), F, K, DT, method="series")
    b = PC1000.from_lqg((A, B, C), F, K, DT, method="expm")
    assert np.allclose(a.matrix, b.matrix, rtol=1e-11, atol=1e-14)
    # the same controller expressed in the design unit cs (S = diag(tu I, I) on the state)
    tu = TIME_UNIT_CS
    pcs = small_plant.in_time_unit(tu)
    n = small_plant.n_dof
    S = np.diag(np.r_[np.full(n, tu), np.ones(n)])
    Fc, Kc = F @ np.linalg.inv(S), S @ K
    c = PC1000.from_lqg(pcs, Fc, Kc, DT)
    Y = np.random.default_rng(4).standard_normal((40, C.shape[0]))
    assert np.allclose(c.run(Y), a.run(Y), rtol=1e-10, atol=1e-12)
    assert np.allclose(np.sort_complex(c.continuous_poles()), np.sort_complex(a.continuous_poles()))


def test_csv_round_trip(tmp_path, small_plant):
    A, B, C, F, K = _lqg(small_plant)
    pc = PC1000.from_lqg((A, B, C), F, K, DT)
    path = tmp_path / "pc.csv"
    pc.to_csv(path)
    text = path.read_text().splitlines()
    assert len(text) == 48 and all(len(line.split(",")) == 48 for line in text)
    back = PC1000.from_csv(path, pc.rate_hz)
    assert np.array_equal(back.matrix, pc.matrix)
    assert (back.n_inputs, back.n_outputs, back.n_states) == (pc.n_inputs, pc.n_outputs, pc.n_states)


def test_controller_poles_match_continuous_design(small_plant):
    A, B, C, F, K = _lqg(small_plant)
    pc = PC1000.from_lqg((A, B, C), F, K, DT)
    At = pc.info["A_tilde"]
    chk = pole_check(np.linalg.eigvals(At), pc.discrete_poles(), DT)
    assert chk.agree(3) and chk.min_digits > 9


def test_pole_check_random_stable_system():
    rng = np.random.default_rng(7)
    n = 10
    A = rng.standard_normal((n, n)) * 30
    A -= (np.abs(np.linalg.eigvals(A).real).max() + 5) * np.eye(n)
    sc = np.linalg.eigvals(A)
    z = np.linalg.eigvals(expm_series(A * DT, 15))
    chk = pole_check(sc, z, DT)
    assert chk.agree(3) and chk.agree(3, parts=True)
    assert chk.digits.shape == (n,)
    # a crude discretization (forward Euler at a coarse step) must fail the check
    z_bad = np.linalg.eigvals(np.eye(n) + A * 0.02)
    assert not pole_check(sc, z_bad, 0.02).agree(3)


def test_map_to_s_aliasing():
    dt = DT
    s_true = np.array([-0.5 + 3366.0j, -0.5 - 3366.0j])  # above Nyquist pi/dt = 3142 rad/s
    z = np.exp(s_true * dt)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AliasingWarning)
        s0 = map_to_s(z, dt)
    assert np.all(np.abs(s0.imag) <= np.pi / dt) and not np.allclose(s0, s_true)
    assert np.allclose(map_to_s(z, dt, near=[-1 + 3300j, -1 - 3300j]), s_true)
    with pytest.warns(AliasingWarning):
        map_to_s(np.exp(np.array([3000j]) * dt), dt)
    chk = pole_check(s_true, z[::-1], dt)
    assert np.allclose(chk.discrete_s, chk.continuous) and chk.min_digits > 10
    with pytest.raises(ValueError, match="z = 0"):
        map_to_s([0.0], dt)


# ---------------------------------------------------------------- sampled-data closed loop


def test_sampled_loop_matches_discrete_design(small_plant):
    A, B, C, F, K = _lqg(small_plant)
    pc = PC1000.from_lqg((A, B, C), F, K, DT)
    loop = sampled_closed_loop((A, B, C), pc, DT)
    Ad, Bd = zoh(A, B, DT)
    F11, F12, F21, F22 = pc.used_blocks()
    expected = np.block([[Ad + Bd @ F11 @ C, Bd @ F12], [F21 @ C, F22]])
    assert np.allclose(loop.Phi_cl, expected, rtol=1e-13, atol=1e-15)
    # the same from the used blocks instead of the emulator
    assert np.allclose(sampled_closed_loop((A, B, C), pc.used_blocks(), DT).Phi_cl, loop.Phi_cl)
    # close to the continuous loop of Eq. (21) at 1000 samples/s
    AE = np.block([[A, -B @ F], [K @ C, A - K @ C - B @ F]])
    sE = np.linalg.eigvals(AE)
    s = loop.roots_s(near=sE)
    chk = pole_check(sE, np.exp(s * DT), DT)
    assert chk.min_digits > 2.0
    parts = loop.split(np.arange(loop.Phi_cl.shape[0]))
    assert parts["plant"].size == A.shape[0] and parts["controller"].size == A.shape[0]
    assert parts["delay"].size == 0 and parts["sensor_filter"].size == 0


def test_sampled_rate_feedback_loop_approaches_continuous(small_plant):
    A, B, C = small_plant.A, small_plant.B, small_plant.C
    D = np.diag([0.3, 0.2])
    pc = PC1000.from_rate_gain(D, 2000.0)
    sc = np.linalg.eigvals(A - B @ D @ C)
    r = closed_loop_roots_s(sampled_closed_loop((A, B, C), pc, pc.dt).Phi_cl, pc.dt)
    chk = pole_check(sc, np.exp(r * pc.dt), pc.dt)
    assert chk.min_digits > 1.5
    # a delay of 1.35 dt adds two past outputs per channel (m = 1 and a fraction) and moves the
    # structural roots only slightly at 2000 samples/s; the extra roots are fast (|z| < 0.5)
    loop_d = sampled_closed_loop((A, B, C), pc, pc.dt, delay=1.35 * pc.dt)
    assert loop_d.Phi_cl.shape[0] == A.shape[0] + 2 * B.shape[1]
    z = np.linalg.eigvals(loop_d.Phi_cl)
    slow = z[np.abs(z) > 0.5]
    assert slow.size == len(sc) and np.all(np.abs(z[np.abs(z) <= 0.5]) < 0.2)
    chk_d = pole_check(sc, slow, pc.dt)
    assert chk_d.min_digits > 1.5
    assert np.abs(chk_d.discrete_s - chk.discrete_s).max() > 1e-3 * np.abs(sc).min()


def test_sampled_loop_with_filters_delay_gains_against_fine_simulation(small_plant):
    """Closed loop with sensor filter, output filter, gains and delay 1.35 dt, simulated with
    the emulator in the loop on a fine substep grid, versus Phi_cl^k w0."""
    A, B, C = small_plant.A, small_plant.B, small_plant.C
    A_, B_, C_, F, K = _lqg(small_plant)
    rate = 250.0
    dt = 1 / rate
    pc = PC1000.from_lqg((A_, B_, C_), F, K, dt, method="expm")
    ny, nu, n = C.shape[0], B.shape[1], A.shape[0]
    sf = first_order_lowpass(60.0, ny)
    of = first_order_lowpass(200.0, nu)
    gs, ga = 6.0, np.array([0.5, 0.25])
    # the controller's gains are scaled so that the chain has the design's loop gain
    F11, F12, F21, F22 = pc.used_blocks()
    ctrl = (F11, np.diag(1 / ga) @ F12, F21 / gs, F22)
    pc2 = PC1000.from_blocks(*ctrl, rate)
    delay = 1.35 * dt
    loop = sampled_closed_loop((A, B, C), pc2, dt, delay=delay, sensor_filter=sf, output_filter=of,
                               sensor_gain=gs, actuator_gain=ga)
    # fine simulation with an independently assembled continuous system z = [x; xs; xo]
    As, Bs, Cs, _ = sf
    Ao, Bo, Co, _ = of
    Z = np.zeros
    Ac = np.block([
        [A, Z((n, ny)), B @ np.diag(ga) @ Co],
        [Bs @ (gs * C), As, Z((ny, nu))],
        [Z((nu, n)), Z((nu, ny)), Ao],
    ])
    Bc = np.vstack([Z((n, nu)), Z((ny, nu)), Bo])
    n_sub = 20
    h = dt / n_sub
    Ah, Bh = zoh(Ac, Bc, h)
    lag = int(round(delay / h))
    x0 = np.zeros(n)
    x0[n // 2] = 0.01  # an initial displacement
    z = np.r_[x0, Z(ny + nu)]
    pc2.reset()
    outputs = []  # controller outputs by sample index
    traj = [z.copy()]
    steps = 40
    for j in range(steps * n_sub):
        if j % n_sub == 0:
            y = Cs @ z[n:n + ny]
            outputs.append(pc2.step(y))
        i = j - lag
        u = outputs[i // n_sub] if i >= 0 else Z(nu)
        z = Ah @ z + Bh @ u
        if (j + 1) % n_sub == 0:
            traj.append(z.copy())
    w = np.zeros(loop.Phi_cl.shape[0])
    w[:n] = x0
    scale = np.abs(np.array(traj)).max()
    for k in range(steps):
        zc = w[: n + ny + nu]
        assert np.allclose(zc, traj[k], rtol=1e-7, atol=1e-9 * scale), k
        w = loop.Phi_cl @ w
    assert loop.split(w)["delay"].size == 2 * nu


# ---------------------------------------------------------------- bad input


def test_bad_inputs(small_plant):
    D = np.eye(3)
    with pytest.raises(ValueError, match="2 to 2000"):
        PC1000.from_rate_gain(D, 2500)
    with pytest.raises(ValueError, match="2 to 2000"):
        PC1000.from_rate_gain(D, 1)
    with pytest.raises(ValueError, match="16"):
        PC1000.from_rate_gain(np.eye(20))
    with pytest.raises(ValueError, match="NaN"):
        PC1000.from_rate_gain(np.full((3, 3), np.nan))
    rng = np.random.default_rng(0)
    n = 40
    A = -np.eye(n) + 0.01 * rng.standard_normal((n, n))
    B, C = rng.standard_normal((n, 3)), rng.standard_normal((3, n))
    with pytest.raises(ValueError, match="32"):
        PC1000.from_lqg((A, B, C), np.zeros((3, n)), np.zeros((n, 3)), DT)
    A, B, C, F, K = _lqg(small_plant)
    with pytest.raises(ValueError, match="2 to 2000"):
        PC1000.from_lqg((A, B, C), F, K, 1 / 2500)
    with pytest.raises(ValueError, match="method"):
        PC1000.from_lqg((A, B, C), F, K, DT, method="tustin")
    bad = A.copy()
    bad[0, 0] = np.nan
    with pytest.raises(ValueError, match="NaN"):
        PC1000.from_lqg((bad, B, C), F, K, DT)
    with pytest.raises(ValueError, match="B_R must be"):
        PC1000.from_lqg((A, B[:-1], C), F, K, DT)
    pc = PC1000.from_lqg((A, B, C), F, K, DT)
    with pytest.raises(ValueError, match="channels"):
        pc.step(np.ones(5))
    with pytest.raises(ValueError, match="NaN"):
        pc.step(np.array([np.nan, 0.0]))
    with pytest.raises(ValueError, match="delay"):
        zoh_with_delay(A, B, DT, -1e-3)
    with pytest.raises(ValueError, match="samples every"):
        sampled_closed_loop((A, B, C), pc, 2 * DT)
    with pytest.raises(ValueError, match="sensors"):
        sampled_closed_loop((A, B, C[:1]), pc, DT)
    with pytest.raises(ValueError, match="positive"):
        zoh(A, B, 0.0)
    with pytest.raises(ValueError, match="48"):
        PC1000(np.zeros((16, 16)), 1000)
