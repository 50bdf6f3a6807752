"""Tests of ssclib.experiment: excitation, FRF estimators, simulation, theoretical FRFs, peaks."""

import control
import numpy as np
import pytest
import scipy.signal as ss

from ssclib.core import TIME_UNIT_CS, Structure, plant
from ssclib.experiment import (
    band_limited_noise,
    frf_discrete,
    frf_h1,
    frf_single_record,
    frf_theory,
    peak_features,
    samples_for_resolution,
    simulate_discrete,
)

# ---------------------------------------------------------------- small known systems


def two_dof(m=(1.0, 0.5), k=(400.0, 300.0), c=(1.0, 0.5)):
    """Two masses in a chain (ground-k1-m1-k2-m2): displacement of m1 due to a force on m2.

    State x = [v1, v2, q1, q2]; returns continuous A, B, C, D in seconds. With the default
    values the modes are at 2.38 and 5.22 Hz with damping ratios 1.7 % and 3.0 %.
    """
    M = np.diag(m)
    K = np.array([[k[0] + k[1], -k[1]], [-k[1], k[1]]])
    Cm = np.array([[c[0] + c[1], -c[1]], [-c[1], c[1]]])
    Minv = np.linalg.inv(M)
    A = np.block([[-Minv @ Cm, -Minv @ K], [np.eye(2), np.zeros((2, 2))]])
    B = np.vstack([Minv @ np.array([[0.0], [1.0]]), np.zeros((2, 1))])
    C = np.array([[0.0, 0.0, 1.0, 0.0]])
    return A, B, C, np.zeros((1, 1))


def zoh(A, B, C, D, fs):
    Ad, Bd, Cd, Dd, _ = ss.cont2discrete((A, B, C, D), 1.0 / fs, method="zoh")
    return Ad, Bd, Cd, Dd


def random_stable_discrete(n, m, p, seed, radius=0.995):
    rng = np.random.default_rng(seed)
    A = rng.standard_normal((n, n))
    A *= radius / np.abs(np.linalg.eigvals(A)).max()
    return A, rng.standard_normal((n, m)), rng.standard_normal((p, n)), rng.standard_normal((p, m))


FS = 200.0


# ---------------------------------------------------------------- excitation


def test_noise_same_seed_same_record_and_different_seed_differs():
    for kind in ("periodic", "random"):
        a = band_limited_noise(4096, FS, 1.0, 30.0, 2.0, seed=7, kind=kind)
        b = band_limited_noise(4096, FS, 1.0, 30.0, 2.0, seed=7, kind=kind)
        c = band_limited_noise(4096, FS, 1.0, 30.0, 2.0, seed=8, kind=kind)
        np.testing.assert_array_equal(a, b)
        assert np.abs(a - c).max() > 0.1
        assert np.sqrt(np.mean(a**2)) == pytest.approx(2.0, rel=1e-12)


def test_periodic_noise_is_flat_in_band_and_zero_outside():
    n = 2000
    x = band_limited_noise(n, FS, 2.0, 25.0, 1.0, seed=1)
    X = np.abs(np.fft.rfft(x))
    f = np.fft.rfftfreq(n, 1 / FS)
    band = (f >= 2.0) & (f <= 25.0)
    np.testing.assert_allclose(X[band], X[band][0], rtol=1e-10)
    assert X[~band].max() < 1e-10 * X[band].max()


def test_random_noise_is_band_limited():
    x = band_limited_noise(2**15, FS, 5.0, 20.0, 1.0, seed=3, kind="random")
    f, P = ss.welch(x, fs=FS, nperseg=1024)
    inside = P[(f > 7) & (f < 18)].mean()
    assert P[f > 60].max() < 1e-3 * inside
    assert P[(f > 0) & (f < 1)].max() < 1e-3 * inside


def test_samples_for_resolution_round_trip():
    assert samples_for_resolution(FS, FS / 2381) == 2381
    n = samples_for_resolution(2000.0, 0.07)  # fs / df is not an integer: nearest length
    assert abs(2000.0 / n - 0.07) <= min(abs(2000.0 / (n + d) - 0.07) for d in (-1, 1))


# ---------------------------------------------------------------- theoretical FRFs


@pytest.mark.filterwarnings("ignore::scipy.signal.BadCoefficients")
def test_frf_theory_matches_python_control_and_scipy():
    A, B, C, D = two_dof()
    C2 = np.vstack([C, [[0.0, 0.0, 0.0, 1.0]]])
    B2 = np.hstack([B, np.vstack([[1.0], [0.0], [0.0], [0.0]])])
    D2 = np.array([[0.0, 0.1], [0.2, 0.0]])
    f = np.linspace(0.1, 10.0, 500)
    H = frf_theory((A, B2, C2, D2), f)
    assert H.shape == (500, 2, 2)
    resp = control.ss(A, B2, C2, D2)(2j * np.pi * f)  # (n_out, n_in, n_f)
    np.testing.assert_allclose(H, np.moveaxis(resp, -1, 0), rtol=1e-9, atol=1e-12)
    _, h = ss.freqresp((A, B2[:, :1], C2[:1], D2[:1, :1]), w=2 * np.pi * f)
    np.testing.assert_allclose(H[:, 0, 0], h, rtol=1e-9)
    np.testing.assert_allclose(frf_theory((A, B2, C2, D2), f, method="solve"), H, rtol=1e-9)


def test_frf_theory_defective_matrix_uses_direct_solve():
    A = np.array([[-1.0, 1.0, 0.0], [0.0, -1.0, 1.0], [0.0, 0.0, -1.0]])  # Jordan block
    B = np.array([[0.0], [0.0], [1.0]])
    C = np.array([[1.0, 0.0, 0.0]])
    f = np.linspace(0.0, 2.0, 50)
    H = frf_theory((A, B, C), f)
    s = 2j * np.pi * f
    np.testing.assert_allclose(H[:, 0, 0], 1.0 / (s + 1.0) ** 3, rtol=1e-10)
    with pytest.raises(ValueError, match="diagonalizable"):
        frf_theory((A, B, C), f, method="eig")


def test_frf_theory_time_unit_of_a_plant_in_centiseconds():
    s = Structure(np.diag([1.0, 0.5]), np.array([[700.0, -300.0], [-300.0, 300.0]]), ("w1", "w2"),
                  C=np.array([[0.6, -0.2], [-0.2, 0.2]]))
    p_s = plant(s, ["w2"], ["w2"])
    p_cs = plant(s, ["w2"], ["w2"], time_unit=TIME_UNIT_CS)
    f = np.linspace(0.2, 10.0, 300)
    H_s = frf_theory((p_s.A, p_s.B, p_s.displacement_rows(["w1"])), f)
    H_cs = frf_theory((p_cs.A, p_cs.B, p_cs.displacement_rows(["w1"])), f, time_unit=TIME_UNIT_CS)
    np.testing.assert_allclose(H_cs, H_s, rtol=1e-10)
    # Without the time unit the same matrices describe a 100x slower system: a different FRF.
    assert np.abs(frf_theory((p_cs.A, p_cs.B, p_cs.displacement_rows(["w1"])), f) - H_s).max() > 1e-3


def test_discrete_frf_approaches_continuous_with_zoh_half_sample_delay():
    A, B, C, D = two_dof()
    fs = 5000.0
    f = np.linspace(0.1, 10.0, 200)
    Hd = frf_discrete(zoh(A, B, C, D, fs), f, fs)[:, 0, 0]
    Hc = frf_theory((A, B, C, D), f)[:, 0, 0] * np.exp(-1j * np.pi * f / fs)
    assert np.abs(Hd - Hc).max() < 1e-5 * np.abs(Hc).max()


# ---------------------------------------------------------------- FRF estimation


def test_h1_phase_convention_on_a_pure_delay():
    rng = np.random.default_rng(0)
    x = rng.standard_normal(20000)
    d = 3
    y = np.concatenate([np.zeros(d), x[:-d]])  # y[k] = x[k - d]
    f, H, coh = frf_h1(x, y, FS, nperseg=512)
    keep = (f > 0) & (f < 0.8 * FS / 2)
    np.testing.assert_allclose(np.abs(H[keep]), 1.0, atol=0.02)
    expected = np.exp(-2j * np.pi * f[keep] * d / FS)
    assert np.abs(np.angle(H[keep] / expected)).max() < np.deg2rad(1.0)
    assert coh[keep].min() > 0.95


def test_h1_recovers_a_lightly_damped_two_dof_system():
    A, B, C, D = two_dof()
    sysd = zoh(A, B, C, D, FS)
    u = np.random.default_rng(5).standard_normal(120000)
    y = simulate_discrete(sysd, u)
    f, H, coh = frf_h1(u, y[:, 0], FS, nperseg=4000)  # 0.05 Hz, 59 averages
    _, coh_scipy = ss.coherence(u, y[:, 0], fs=FS, nperseg=4000)
    np.testing.assert_allclose(coh, coh_scipy, atol=1e-12)
    exact = frf_discrete(sysd, f, FS)[:, 0, 0]
    good = (coh > 0.99) & (f > 0.3) & (f < 20.0)
    assert good.sum() > 0.8 * ((f > 0.3) & (f < 20.0)).sum()
    assert np.abs(np.abs(H[good]) / np.abs(exact[good]) - 1).max() < 0.03
    assert np.abs(np.angle(H[good] / exact[good])).max() < np.deg2rad(3.0)
    # The conjugated estimate (the known sign error of FRF codes) fails the same check.
    assert np.abs(np.angle(np.conj(H[good]) / exact[good])).max() > np.deg2rad(10.0)


def test_h1_multi_output_shapes():
    rng = np.random.default_rng(2)
    x = rng.standard_normal(4096)
    y = np.column_stack([2 * x, -x])
    f, H, coh = frf_h1(x, y, FS, nperseg=256)
    assert H.shape == coh.shape == (f.size, 2)
    np.testing.assert_allclose(H[1:], np.array([[2.0, -1.0]]).repeat(f.size - 1, 0), atol=1e-12)


def test_single_record_is_exact_for_periodic_excitation_in_steady_state():
    A, B, C, D = two_dof()
    sysd = zoh(A, B, C, D, FS)
    n = 2000  # one period = 10 s; resolution 0.1 Hz
    x = band_limited_noise(n, FS, 0.5, 30.0, 1.0, seed=11)
    y = simulate_discrete(sysd, np.tile(x, 12))[-n:]  # after 110 s the transient is < 1e-12
    f, H = frf_single_record(x, y[:, 0], FS)
    assert f[1] == pytest.approx(FS / n)
    band = (f >= 0.5) & (f <= 30.0)
    exact = frf_discrete(sysd, f[band], FS)[:, 0, 0]
    np.testing.assert_allclose(H[band], exact, rtol=1e-8)
    assert np.all(np.isnan(H[~band]))


def test_single_record_leaks_for_a_non_periodic_record():
    A, B, C, D = two_dof()
    sysd = zoh(A, B, C, D, FS)
    x = band_limited_noise(2000, FS, 0.5, 30.0, 1.0, seed=11, kind="random")
    y = simulate_discrete(sysd, x)
    f, H = frf_single_record(x, y[:, 0], FS)
    band = (f >= 1.0) & (f <= 20.0)
    exact = frf_discrete(sysd, f[band], FS)[:, 0, 0]
    assert np.abs(H[band] / exact - 1).max() > 0.1


# ---------------------------------------------------------------- simulation


@pytest.mark.parametrize("method", ["auto", "block", "modal", "loop"])
def test_simulate_matches_dlsim(method):
    Ad, Bd, Cd, Dd = random_stable_discrete(12, 2, 3, seed=4)
    rng = np.random.default_rng(9)
    u = rng.standard_normal((1003, 2))  # not a multiple of the block length
    x0 = rng.standard_normal(12)
    _, y_ref, x_ref = ss.dlsim((Ad, Bd, Cd, Dd, 1.0), u, x0=x0)
    y, x = simulate_discrete((Ad, Bd, Cd, Dd), u, x0=x0, return_states=True, method=method, block=16, segment=100)
    scale = np.abs(y_ref).max()
    assert np.abs(y - y_ref).max() < 1e-9 * scale
    assert np.abs(x - x_ref).max() < 1e-9 * np.abs(x_ref).max()
    y1 = simulate_discrete((Ad, Bd, Cd, Dd), u, x0=x0, method=method)
    assert np.abs(y1 - y_ref).max() < 1e-9 * scale


def test_simulate_lightly_damped_zoh_loop_matches_dlsim():
    A, B, C, D = two_dof(c=(0.02, 0.01))
    sysd = zoh(A, B, C, D, 2000.0)
    u = band_limited_noise(20000, 2000.0, 0.0, 50.0, 1.0, seed=0, kind="random")
    _, y_ref, _ = ss.dlsim(sysd + (1 / 2000.0,), u)
    y = simulate_discrete(sysd, u)
    assert np.abs(y - y_ref).max() < 1e-9 * np.abs(y_ref).max()


def test_simulate_non_diagonalizable_delay_chain():
    # A 2-sample delay of the input in front of a first-order lag: Jordan block at z = 0.
    Ad = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.1, 0.9]])
    Bd = np.array([[1.0], [0.0], [0.0]])
    Cd = np.array([[0.0, 0.0, 1.0]])
    u = np.random.default_rng(1).standard_normal(500)
    _, y_ref, _ = ss.dlsim((Ad, Bd, Cd, np.zeros((1, 1)), 1.0), u)
    np.testing.assert_allclose(simulate_discrete((Ad, Bd, Cd), u), y_ref, rtol=1e-12, atol=1e-14)
    with pytest.raises(ValueError, match="diagonalizable"):
        simulate_discrete((Ad, Bd, Cd), u, method="modal")


def test_simulate_progress_reporting(capsys):
    Ad, Bd, Cd, Dd = random_stable_discrete(4, 1, 1, seed=0)
    u = np.ones(1000)
    seen = []
    simulate_discrete((Ad, Bd, Cd, Dd), u, progress=seen.append)
    assert 8 <= len(seen) <= 12
    assert np.all(np.diff(seen) > 0) and seen[-1] == 1.0
    simulate_discrete((Ad, Bd, Cd, Dd), u, progress=True)
    lines = capsys.readouterr().out.strip().splitlines()
    assert 8 <= len(lines) <= 12 and lines[-1].endswith("100 %")


# ---------------------------------------------------------------- peaks and antiresonances


def test_peak_features_on_analytic_frfs():
    fn, zeta, k = 3.0, 0.02, 50.0
    f = np.arange(0.5, 6.0, 0.0840)
    r = f / fn
    H = 1.0 / (k * (1 - r**2 + 2j * zeta * r))
    f_peak = fn * np.sqrt(1 - 2 * zeta**2)
    mag_peak = 1.0 / (k * 2 * zeta * np.sqrt(1 - zeta**2))
    (peak,) = peak_features(f, H, {"peak": (2.0, 4.0, "max")})
    i = np.argmax(np.abs(H))
    assert peak.index == i
    assert abs(peak.frequency - f_peak) < abs(f[i] - f_peak)
    assert abs(peak.frequency - f_peak) < 0.1 * 0.084
    assert peak.magnitude == pytest.approx(mag_peak, rel=0.05)  # grid ~ 0.7 x bandwidth
    assert abs(peak.magnitude - mag_peak) < abs(np.abs(H[i]) - mag_peak)
    # Drive point of m2 in the 2-DOF chain: antiresonance where m1 alone on k1 + k2 resonates.
    m, kk = (1.0, 0.5), (400.0, 300.0)
    A, B, C, D = two_dof(m=m, k=kk, c=(0.01, 0.005))
    C_drive = np.array([[0.0, 0.0, 0.0, 1.0]])
    ff = np.arange(0.5, 8.0, 0.05)
    Hd = frf_theory((A, B, C_drive), ff)[:, 0, 0]
    Hx = frf_theory((A, B, C), ff)[:, 0, 0]
    f_anti = np.sqrt((kk[0] + kk[1]) / m[0]) / (2 * np.pi)
    feats = peak_features(ff, Hd, [("first peak", 1.0, 3.0, "max"), ("anti", 3.0, 5.0, "min")])
    assert [ft.name for ft in feats] == ["first peak", "anti"]
    assert abs(feats[1].frequency - f_anti) < 0.05
    for scale in ("db", "linear"):
        (p1,) = peak_features(ff, Hx, {"first": (1.0, 3.0, "max")}, scale=scale)
        assert abs(p1.frequency - ff[np.argmax(np.abs(Hx[ff < 3]))]) < 0.05


def test_peak_features_rejects_band_without_extremum():
    f = np.linspace(0, 10, 101)
    H = 1.0 / (1.0 + f)
    with pytest.raises(ValueError, match="no interior local max"):
        peak_features(f, H, {"none": (2.0, 8.0, "max")})
    with pytest.raises(ValueError, match="'max' or 'min'"):
        peak_features(f, H, {"bad": (2.0, 8.0, "peak")})


# ---------------------------------------------------------------- bad input


def test_bad_input_gives_clear_errors():
    A, B, C, D = two_dof()
    x = np.random.default_rng(0).standard_normal(1000)
    with pytest.raises(ValueError, match="Nyquist"):
        band_limited_noise(1000, FS, 1.0, 150.0, 1.0, seed=0)
    with pytest.raises(ValueError, match="f_low < f_high"):
        band_limited_noise(1000, FS, 10.0, 5.0, 1.0, seed=0)
    with pytest.raises(ValueError, match="kind"):
        band_limited_noise(1000, FS, 1.0, 5.0, 1.0, seed=0, kind="pink")
    with pytest.raises(ValueError, match="no FFT bin"):
        band_limited_noise(100, FS, 0.1, 0.5, 1.0, seed=0)
    with pytest.raises(ValueError, match="NaN"):
        frf_single_record(np.where(np.arange(1000) == 5, np.nan, x), x, FS)
    with pytest.raises(ValueError, match="n_samples"):
        frf_single_record(x, x[:999], FS)
    with pytest.raises(ValueError, match="1-D"):
        frf_h1(np.column_stack([x, x]), x, FS, nperseg=128)
    with pytest.raises(ValueError, match="nperseg"):
        frf_h1(x, x, FS, nperseg=2000)
    with pytest.raises(ValueError, match="zero"):
        frf_single_record(np.zeros(100), np.ones(100), FS)
    with pytest.raises(ValueError, match="square"):
        frf_theory((A[:3], B, C, D), [1.0])
    with pytest.raises(ValueError, match="B must have 4 rows"):
        frf_theory((A, B[:3], C, D), [1.0])
    with pytest.raises(ValueError, match="D must be"):
        frf_theory((A, B, C, np.zeros((2, 2))), [1.0])
    with pytest.raises(ValueError, match="NaN"):
        frf_theory((A, B, C, D), [1.0, np.nan])
    with pytest.raises(ValueError, match="time_unit"):
        frf_theory((A, B, C, D), [1.0], time_unit=0.0)
    with pytest.raises(ValueError, match="eigenvalue"):
        frf_theory((np.zeros((1, 1)), [[1.0]], [[1.0]]), [0.0])
    sysd = zoh(A, B, C, D, FS)
    with pytest.raises(ValueError, match=r"\(N, 1\)"):
        simulate_discrete(sysd, np.zeros((100, 2)))
    with pytest.raises(ValueError, match="x0 must have 4"):
        simulate_discrete(sysd, np.zeros(100), x0=np.zeros(3))
    with pytest.raises(ValueError, match="NaN"):
        simulate_discrete(sysd, np.full(100, np.nan))
    with pytest.raises(ValueError, match="method"):
        simulate_discrete(sysd, np.zeros(100), method="rk4")
    with pytest.raises(ValueError, match="unstable"):
        simulate_discrete(([[1e6]], [[1.0]], [[1.0]]), np.ones(200))
    with pytest.raises(ValueError, match="progress"):
        simulate_discrete(sysd, np.zeros(100), progress="yes")
