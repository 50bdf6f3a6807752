"""Bad input to ssclib.experiment: each class of mistake raises a specific error naming the argument."""

import numpy as np
import pytest

from ssclib.digital import PC1000
from ssclib.experiment import (
    MAX_RECORD_SAMPLES,
    SignalChain,
    VirtualLab,
    band_limited_noise,
    dfrf_h1_averaged,
    dfrf_single_period,
    frf_discrete,
    frf_error,
    frf_h1,
    frf_single_record,
    frf_theory,
    peak_features,
    samples_for_resolution,
    simulate_discrete,
    virtual_lab,
)

A0 = np.array([[0.0, 1.0], [-4.0, 0.0]])  # undamped: poles at +-2j rad/s
A = np.array([[0.0, 1.0], [-4.0, -0.1]])
B = np.array([[0.0], [1.0]])
C = np.array([[1.0, 0.0]])


# ---------------------------------------------------------------- the known case of issue 11


@pytest.mark.parametrize("method", ["eig", "solve", "auto"])
def test_an_undamped_pole_raises_the_same_error_with_every_method(method):
    # 1/pi Hz is 2 rad/s, exactly on the pole: "eig" once returned 5.6e14 there
    with pytest.raises(ValueError, match="a frequency coincides with an eigenvalue of A"):
        frf_theory((A0, B, C), [0.5, 1 / np.pi], method=method)


def test_frequencies_next_to_an_undamped_pole_agree_between_methods():
    f = [0.2, 1 / np.pi * (1 + 1e-6), 0.5]
    np.testing.assert_allclose(frf_theory((A0, B, C), f, method="eig"), frf_theory((A0, B, C), f, method="solve"),
                               rtol=1e-8)


def test_a_discrete_pole_on_the_unit_circle_is_refused_too():
    for method in ("eig", "solve"):
        with pytest.raises(ValueError, match="coincides with an eigenvalue"):
            frf_discrete(([[1.0]], [[1.0]], [[1.0]]), [0.0], 10.0, method=method)


# ---------------------------------------------------------------- frequency responses


x = np.random.default_rng(0).standard_normal(64)


@pytest.mark.parametrize("call, error, match", [
    (lambda: frf_theory((A, B, C), [1.0], method="bogus"), ValueError, "method"),
    (lambda: frf_theory((A, B, C), [1.0], time_unit="1"), TypeError, "time_unit"),
    (lambda: frf_theory((A, B, C), "a"), ValueError, "freqs_hz"),
    (lambda: frf_theory((A, B, C), np.ones((2, 2))), ValueError, "freqs_hz"),
    (lambda: frf_discrete((A * 0.1, B, C), [1.0], "10"), TypeError, "fs"),
    (lambda: frf_single_record(x, x, 10.0, rtol=-1.0), ValueError, "rtol"),
    (lambda: frf_single_record(x, x, 10.0, rtol=1.0), ValueError, "rtol"),
    (lambda: frf_single_record(x, x, True), TypeError, "fs"),
    (lambda: frf_h1(x, x, 10.0, 16.0), TypeError, "nperseg"),
    (lambda: frf_h1(x, x, 10.0, "16"), TypeError, "nperseg"),
    (lambda: frf_h1(x, x, 10.0, 2), ValueError, "nperseg"),
    (lambda: frf_h1(x, x, 10.0, 16, noverlap=2.5), TypeError, "noverlap"),
    (lambda: frf_h1(x, x, 10.0, 16, noverlap=-1), ValueError, "noverlap"),
    (lambda: frf_h1(x, x, 10.0, 16, noverlap=16), ValueError, "noverlap"),
    (lambda: frf_h1(x, x, 10.0, 16, detrend="quadratic"), ValueError, "detrend"),
    (lambda: frf_error("abc", "abd"), TypeError, "H_est"),
    (lambda: frf_error(np.ones(3), np.ones(4)), ValueError, "same shape"),
    (lambda: frf_error(np.ones(3), np.zeros(3)), ValueError, "H_ref is zero"),
])
def test_frf_arguments(call, error, match):
    with pytest.raises(error, match=match):
        call()


f10 = np.linspace(0.0, 10.0, 101)
H10 = 1 / (1 - (f10 / 5) ** 2 + 0.1j * f10 / 5)


@pytest.mark.parametrize("bands, error, match", [
    (5, TypeError, "bands"),
    ("abc", TypeError, "bands"),
    ([("a", 1.0)], ValueError, "band 'a'"),
    ([5], TypeError, "each band"),
    ({"a": (1.0, 9.0, "peak")}, ValueError, "band 'a'"),
    ({"a": ("x", 9.0, "max")}, TypeError, "band 'a' f_low"),
    ({"a": (1.0, np.nan, "max")}, ValueError, "band 'a' f_high"),
    ({"a": (9.0, 1.0, "max")}, ValueError, "band 'a'"),
])
def test_peak_feature_bands(bands, error, match):
    with pytest.raises(error, match=match):
        peak_features(f10, H10, bands)


def test_peak_features_needs_a_numeric_frf():
    with pytest.raises(TypeError, match="H must be a numeric"):
        peak_features(f10, ["a"] * 101, {"p": (3.0, 7.0, "max")})
    (p,) = peak_features(f10, H10, {"p": (3.0, 7.0, "max")})
    assert p.frequency == pytest.approx(5.0, abs=0.05)


# ---------------------------------------------------------------- records and simulation


@pytest.mark.parametrize("kw, error, match", [
    ({"n_samples": 64.0}, TypeError, "n_samples"),
    ({"n_samples": 3}, ValueError, "n_samples"),
    ({"n_samples": 10**13}, ValueError, "n_samples"),
    ({"seed": None}, TypeError, "seed"),
    ({"seed": 1.5}, TypeError, "seed"),
    ({"seed": "abc"}, TypeError, "seed"),
    ({"seed": -1}, ValueError, "seed"),
    ({"f_low": "a"}, TypeError, "f_low"),
    ({"f_low": True}, TypeError, "f_low"),
    ({"f_high": np.nan}, ValueError, "f_high"),
    ({"kind": "white"}, ValueError, "kind"),
    ({"rms": 0.0}, ValueError, "rms"),
])
def test_band_limited_noise_arguments(kw, error, match):
    args = {"n_samples": 64, "fs": 10.0, "f_low": 1.0, "f_high": 2.0, "rms": 1.0, "seed": 0, **kw}
    with pytest.raises(error, match=match):
        band_limited_noise(**args)


def test_band_limited_noise_takes_a_seed_sequence_and_repeats():
    ss = np.random.SeedSequence(7)
    np.testing.assert_array_equal(band_limited_noise(64, 10.0, 1.0, 2.0, 1.0, ss),
                                  band_limited_noise(64, 10.0, 1.0, 2.0, 1.0, np.random.SeedSequence(7)))


def test_samples_for_resolution_bounds():
    with pytest.raises(TypeError, match="fs"):
        samples_for_resolution("2000", 0.084)
    with pytest.raises(ValueError, match="MAX_RECORD_SAMPLES"):
        samples_for_resolution(2000.0, 2000.0 / (10 * MAX_RECORD_SAMPLES))
    assert samples_for_resolution(2000.0, 0.084) == 23810


@pytest.mark.parametrize("kw, error, match", [
    ({"block": 2.5}, TypeError, "block"),
    ({"block": 0}, ValueError, "block"),
    ({"segment": 0}, ValueError, "segment"),
    ({"segment": 2.5}, TypeError, "segment"),
    ({"return_states": "no"}, TypeError, "return_states"),
    ({"method": "rk4"}, ValueError, "method"),
    ({"progress": "yes"}, ValueError, "progress"),
])
def test_simulate_discrete_arguments(kw, error, match):
    with pytest.raises(error, match=match):
        simulate_discrete((A * 0.1, B, C), np.ones(5), **kw)


# ---------------------------------------------------------------- the virtual lab


@pytest.fixture(scope="module")
def lab_parts():
    pc = PC1000.from_rate_gain([[0.1]], 100.0)
    return (A, B, np.array([[0.0, 1.0]])), np.array([[1.0, 0.0]]), pc


@pytest.mark.parametrize("chain, error, match", [
    ("x", TypeError, "chain"),
    ({}, TypeError, "chain"),
    (SignalChain(delay_steps="x"), TypeError, "delay_steps"),
    (SignalChain(delay_steps=1e6), ValueError, "delay_steps"),
    (SignalChain(sensor_amplifier="6"), TypeError, "sensor_amplifier"),
    (SignalChain(sensor_amplifier=np.nan), ValueError, "sensor_amplifier"),
    (SignalChain(current_amplifier=0.0), ValueError, "current_amplifier"),
    (SignalChain(sensor_calibration=[1, 2]), TypeError, "sensor_calibration"),
    (SignalChain(sensor_filter_hz=0.0), ValueError, "sensor_filter_hz"),
    (SignalChain(output_filter_hz="200"), TypeError, "output_filter_hz"),
    (SignalChain(excitation_entry="bogus"), ValueError, "excitation_entry"),
])
def test_virtual_lab_chain(lab_parts, chain, error, match):
    sys, Cp, pc = lab_parts
    with pytest.raises(error, match=match):
        virtual_lab(sys, Cp, pc, 0.01, 0, chain=chain)


@pytest.mark.parametrize("kw, error, match", [
    ({"excitation_input": 1.0}, TypeError, "excitation_input"),
    ({"excitation_input": True}, TypeError, "excitation_input"),
    ({"excitation_input": 1}, ValueError, "excitation_input"),
    ({"dt": "0.01"}, TypeError, "dt"),
    ({"probe_labels": "a"}, TypeError, "probe_labels"),
    ({"probe_labels": [3]}, TypeError, "probe_labels"),
    ({"probe_labels": ["a", "b"]}, ValueError, "probe labels"),
])
def test_virtual_lab_arguments(lab_parts, kw, error, match):
    sys, Cp, pc = lab_parts
    args = {"dt": 0.01, "excitation_input": 0, **kw}
    with pytest.raises(error, match=match):
        virtual_lab(sys, Cp, pc, args.pop("dt"), args.pop("excitation_input"), **args)


@pytest.fixture(scope="module")
def lab(lab_parts):
    sys, Cp, pc = lab_parts
    return virtual_lab(sys, Cp, pc, 0.01, 0)


@pytest.mark.parametrize("kw, error, match", [
    ({"settle": 2.5}, TypeError, "settle"),
    ({"settle": "3"}, TypeError, "settle"),
    ({"settle": -1}, ValueError, "settle"),
    ({"probe_noise_rms": "0.1", "seed": 1}, TypeError, "probe_noise_rms"),
    ({"probe_noise_rms": 0.1}, ValueError, "seed"),
    ({"probe_noise_rms": 0.1, "seed": "x"}, TypeError, "seed"),
    ({"x0": "steady"}, ValueError, "x0"),
])
def test_lab_run_arguments(lab, kw, error, match):
    with pytest.raises(error, match=match):
        lab.run(np.ones(64), **kw)


def test_lab_run_refuses_an_excitation_that_is_not_one_record(lab):
    with pytest.raises(ValueError, match="excitation"):
        lab.run(np.ones((4, 4)))
    with pytest.raises(ValueError, match="excitation"):
        lab.run([])
    assert lab.run(np.ones((8, 1))).probes.shape == (8, 1)


@pytest.mark.parametrize("call, error, match", [
    (lambda lab: dfrf_single_period("lab", 1.0, (1.0, 20.0), 1.0, 0), TypeError, "lab"),
    (lambda lab: dfrf_single_period(lab, 1.0, 5.0, 1.0, 0), TypeError, "f_band"),
    (lambda lab: dfrf_single_period(lab, 1.0, (1.0, 2.0, 3.0), 1.0, 0), TypeError, "f_band"),
    (lambda lab: dfrf_single_period(lab, 1.0, (1.0, 60.0), 1.0, 0), ValueError, "f_band"),
    (lambda lab: dfrf_single_period(lab, 1.0, (1.0, 20.0), 1.0, None), TypeError, "seed"),
    (lambda lab: dfrf_single_period(lab, 1.0, (1.0, 20.0), 1.0, 0, settle_periods=2.5), TypeError, "settle_periods"),
    (lambda lab: dfrf_h1_averaged(lab, 1.0, (1.0, 20.0), 1.0, 0, n_averages=2.5), TypeError, "n_averages"),
    (lambda lab: dfrf_h1_averaged(lab, 1.0, (1.0, 20.0), 1.0, 0, n_averages=0), ValueError, "n_averages"),
    (lambda lab: dfrf_h1_averaged(lab, 1.0, (1.0, 20.0), 1.0, 0, overlap="0.5"), TypeError, "overlap"),
    (lambda lab: dfrf_h1_averaged(lab, 1.0, (1.0, 20.0), 1.0, 0, overlap=1.0), ValueError, "overlap"),
    (lambda lab: dfrf_h1_averaged(lab, 1.0, (1.0, 200.0), 1.0, 0), ValueError, "f_band"),
    (lambda lab: VirtualLab(1, 2, 3, 4, 5, 6), TypeError, "loop"),
])
def test_measurement_arguments(lab, call, error, match):
    with pytest.raises(error, match=match):
        call(lab)
