"""Bad input to ssclib.study: the scenario's fields and the arguments of the chapters' functions
(``study.lq``, ``study.drf``, ``study.digital``, ``study.vlab``) raise specific errors naming the
argument and, for options and labels, listing the allowed values. Every error here is raised
before a design is computed (the session's scenario supplies the cached models)."""

import dataclasses

import numpy as np
import pytest

from ssclib.model.lab import lab_parameters
from ssclib.optim.sumt import SUMTOptions
from ssclib import study
from ssclib.study import Scenario, mode_numbers_text

# ---------------------------------------------------------------- the scenario


@pytest.mark.parametrize("changes, error, match", [
    # kinds: strings, bools and floats where numbers or counts are needed, lists where tuples are
    ({"lq_r": "0.22"}, TypeError, "lq_r"),
    ({"zeta_l": True}, TypeError, "zeta_l"),
    ({"n_m": 2.5}, TypeError, "n_m"),
    ({"n_m": 6.0}, TypeError, "n_m"),
    ({"mfdrf_starts": np.float64(20)}, TypeError, "mfdrf_starts"),
    ({"series_terms": "15"}, TypeError, "series_terms"),
    ({"vlab_seed": 1.5}, TypeError, "vlab_seed"),
    ({"vlab_probes": ["w4", "w6"]}, TypeError, "vlab_probes"),
    ({"vlab_band_hz": [0.25, 30.0]}, TypeError, "vlab_band_hz"),
    ({"lqdrf_n_f_checks": [3, 9]}, TypeError, "lqdrf_n_f_checks"),
    ({"lab": {}}, TypeError, "lab"),
    ({"lqdrf_sumt": {}}, TypeError, "lqdrf_sumt"),
    ({"vlab_excitation": 9}, TypeError, "vlab_excitation"),
    # ranges
    ({"lq_r": 0.0}, ValueError, "lq_r"),
    ({"lq_target_zeta": 1.0}, ValueError, "lq_target_zeta"),
    ({"zeta_l": -0.03}, ValueError, "zeta_l"),
    ({"kalman_alpha": 0.0}, ValueError, "kalman_alpha"),
    ({"kalman_alpha": np.nan}, ValueError, "kalman_alpha"),
    ({"kalman_w": -1e-4}, ValueError, "kalman_w"),
    ({"kalman_v": 0.0}, ValueError, "kalman_v"),
    ({"higher_mode_damping_table3": 1.0}, ValueError, "higher_mode_damping_table3"),
    ({"vlab_higher_mode_damping": -0.02}, ValueError, "vlab_higher_mode_damping"),
    ({"n_modelled": 5}, ValueError, "n_modelled must be 6"),
    ({"n_m": 0}, ValueError, "n_m"),
    ({"n_m": 20}, ValueError, "n_m"),
    ({"lqdrf_n_f": 0}, ValueError, "lqdrf_n_f"),
    ({"lqdrf_n_f_checks": (3, 3)}, ValueError, "lqdrf_n_f_checks"),
    ({"lqdrf_n_f_checks": (6, 9)}, ValueError, "lqdrf_n_f_checks"),
    ({"lqdrf_q_lower": 1e3}, ValueError, "lqdrf_q_lower, lqdrf_q_upper"),
    ({"mfdrf_starts": 0}, ValueError, "mfdrf_starts"),
    ({"drf_rate_hz": 5000.0}, ValueError, "drf_rate_hz"),
    ({"lqg_dt": 1e-5}, ValueError, "lqg_dt"),
    ({"pc1000_delay_steps": -1.0}, ValueError, "pc1000_delay_steps"),
    ({"pc1000_delay_steps": 1e6}, ValueError, "pc1000_delay_steps"),
    ({"sensor_filter_hz": np.inf}, ValueError, "sensor_filter_hz"),
    ({"vlab_band_hz": (30.0, 0.25)}, ValueError, "vlab_band_hz"),
    ({"vlab_band_hz": (-1.0, 30.0)}, ValueError, "vlab_band_hz"),
    ({"vlab_h1_overlap": 1.0}, ValueError, "vlab_h1_overlap"),
    ({"vlab_h1_averages": 0}, ValueError, "vlab_h1_averages"),
    ({"vlab_seed": -1}, ValueError, "vlab_seed"),
    ({"fig5_frequency_tol": 0.0}, ValueError, "fig5_frequency_tol"),
    # options, labels and structured fields
    ({"table5_r": "0.5"}, ValueError, "table5_r must be one of 'rule', '0.22'"),
    ({"vlab_drf_source": "table"}, ValueError, "vlab_drf_source must be one of 'model', 'paper'"),
    ({"vlab_probes": ("w4", "w10")}, KeyError, "vlab_probes: unknown label"),
    ({"vlab_probes": ("w4", "w4")}, ValueError, "vlab_probes"),
    ({"vlab_probes": ()}, ValueError, "vlab_probes"),
    ({"vlab_excitation": "w4"}, KeyError, "known: w5, w7, w9"),
    ({"fig5_bands": ()}, TypeError, "fig5_bands"),
    ({"fig5_bands": (("first peak", 1.2, 2.6),)}, TypeError, "fig5_bands"),
    ({"fig5_bands": (("first peak", 2.6, 1.2, "max"),)}, ValueError, "fig5_bands band 'first peak'"),
    ({"fig5_bands": (("first peak", 1.2, 2.6, "peak"),)}, ValueError, "kind"),
    ({"fig5_theory_tol": (("first peak", 1.2),)}, ValueError, "fig5_theory_tol"),
    ({"fig5_theory_tol": (("first peak", 0.5), ("second peak", 2.0), ("third peak", 1.2),
                          ("antiresonance", 1.2))}, ValueError, "fig5_theory_tol ratio of 'first peak'"),
    ({"fig5_theory_tol": (("fourth peak", 1.2),)}, KeyError, "fig5_theory_tol names"),
    ({"beam_elements_per_bay": 0}, ValueError, "beam_elements_per_bay"),
    ({"beam_elements_per_bay": 2.5}, TypeError, "beam_elements_per_bay"),
])
def test_scenario_fields_are_checked(changes, error, match):
    with pytest.raises(error, match=match):
        Scenario().replace(**changes)


def test_scenario_accepts_changed_valid_settings_and_reports_them():
    sc = Scenario().replace(mfdrf_starts=4, vlab_probes=("w2", "w6"), kalman_alpha=0.2,
                            lqdrf_sumt=SUMTOptions(tol=1e-4), lab=dataclasses.replace(lab_parameters()))
    assert sc.changed() == {"mfdrf_starts": 4, "vlab_probes": ("w2", "w6"), "kalman_alpha": 0.2,
                            "lqdrf_sumt": SUMTOptions(tol=1e-4)}
    with pytest.raises(TypeError, match="unexpected keyword argument 'bogus'"):
        Scenario().replace(bogus=1)
    with pytest.raises(KeyError, match="settings: lab, beam_elements_per_bay, n_modelled"):
        Scenario().source("bogus")


# ---------------------------------------------------------------- the study and its models


@pytest.mark.parametrize("higher_modes, error", [("0", TypeError), (True, TypeError), ([0.1], TypeError),
                                                  (-0.1, ValueError), (1.5, ValueError), (np.nan, ValueError)])
def test_higher_mode_damping(scenario, higher_modes, error):
    for call in (study.lab.structure, study.lab.models, study.lab.build_models):
        with pytest.raises(error, match="higher_modes"):
            call(scenario, higher_modes)


@pytest.mark.parametrize("call", [lambda x: study.lq.loop(x, "LQG"), lambda x: study.drf.design(x, "MFDRF"),
                                  lambda x: study.tables.compute(x, "table1.csv"), study.lab.models])
def test_the_study_needs_a_scenario(call):
    with pytest.raises(TypeError, match="Scenario"):
        call({})


# ---------------------------------------------------------------- study.lq


@pytest.mark.parametrize("call, error, match", [
    (lambda s: study.lq.state_weight(s, "unit", study.lab.models(s)), ValueError, "weight must be one of 'identity', 'energy'"),
    (lambda s: study.lq.state_weight(s, "identity", "m"), TypeError, "models"),
    (lambda s: study.lq.state_weight(s, "identity", study.lab.models(s), reduced="yes"), TypeError, "reduced"),
    (lambda s: study.lq.r_value(s, 0.22, "unit"), ValueError, "weight"),
    (lambda s: study.lq.r_value(s, "0.22", "identity"), ValueError, "control weight r"),
    (lambda s: study.lq.r_value(s, -1.0, "identity"), ValueError, "control weight r"),
    (lambda s: study.lq.r_value(s, True, "identity"), ValueError, "control weight r"),
    (lambda s: study.lq.regulator(s, "half"), ValueError, "model must be one of 'full', 'reduced'"),
    (lambda s: study.lq.regulator(s, "full", higher_modes="0"), TypeError, "higher_modes"),
    (lambda s: study.lq.kalman(s, "reduced3"), ValueError, "model must be one of 'full', 'reduced', 'reduced5'"),
    (lambda s: study.lq.loop(s, "LQR2"), ValueError, "design must be one of 'LQR', 'LQG full', 'LQG', 'LQG 5-sensor'"),
    (lambda s: study.lq.loop(s, "LQR", weight="w"), ValueError, "weight"),
    (lambda s: study.lq.loop(s, "LQR", 1.5), ValueError, "higher_modes"),
    (lambda s: study.lq.loop_matrices(s, "LQR", "m"), TypeError, "models"),
    (lambda s: study.lq.loop_matrices(s, "LQR", study.lab.models(s), cached=1), TypeError, "cached"),
    (lambda s: study.lq.stabilizing_higher_mode_damping(s, "LQX"), ValueError, "design"),
    (lambda s: study.lq.stabilizing_higher_mode_damping(s, "LQG", upper=1.0), ValueError, "upper"),
    (lambda s: study.lq.stabilizing_higher_mode_damping(s, "LQG", xtol=0.0), ValueError, "xtol"),
    (lambda s: study.lq.table5_margin_sweep(s, "a"), ValueError, "margins"),
    (lambda s: study.lq.table5_margin_sweep(s, [-1.0]), ValueError, "margins"),
])
def test_lq_arguments(scenario, call, error, match):
    with pytest.raises(error, match=match):
        call(scenario)


# ---------------------------------------------------------------- study.drf


@pytest.mark.parametrize("call, error, match", [
    (lambda s: study.drf.gain(s, "LQR"), KeyError, "DRF designs are"),
    (lambda s: study.drf.gain(s, "MFDRF", "table"), ValueError, "source must be one of 'model', 'paper'"),
    (lambda s: study.drf.design(s, "LQR"), KeyError, "MFDRF"),
    (lambda s: study.drf.variant(s, "LQDRF (n_f = 4)"), KeyError, "LQDRF \\(n_f = 3\\)"),
    (lambda s: study.drf.gains(s, "yes"), TypeError, "published"),
    (lambda s: study.drf.tracking(s, np.eye(2)), ValueError, "rate gain D"),
    (lambda s: study.drf.tracking(s, np.eye(3), -1.0), ValueError, "higher_modes"),
    (lambda s: study.drf.index(s, np.eye(3), q=-1.0), ValueError, "state-weight scale q"),
    (lambda s: study.drf.index(s, np.eye(3), q="1"), TypeError, "state-weight scale q"),
    (lambda s: study.drf.index(s, np.eye(3), weight="x"), ValueError, "weight"),
    (lambda s: study.drf.gain_distance(np.eye(2)), ValueError, "rate gain D must be 3 x 3"),
    (lambda s: study.drf.gain_distance("x"), ValueError, "rate gain D"),
    (lambda s: study.drf.barrier_path(s, per_cycle=0), ValueError, "per_cycle"),
    (lambda s: study.drf.barrier_path(s, per_cycle=2.5), TypeError, "per_cycle"),
    (lambda s: study.drf.barrier_path(s, cycles=0), ValueError, "cycles"),
    (lambda s: study.drf.path_r_values(s, cycles=True), TypeError, "cycles"),
    (lambda s: study.drf.barrier_path(s, penalty="quad"), ValueError, "penalty must be one of 'log', 'extended'"),
    (lambda s: study.drf.path_closest_to_table1(s, "quad"), ValueError, "penalty"),
    (lambda s: study.drf.path_closest_to_table1(s, "log", 0.0), ValueError, "step"),
    (lambda s: study.drf.stopping_sensitivity(s, [-1.0]), ValueError, "tols"),
    (lambda s: study.drf.stopping_sensitivity(s, "a"), ValueError, "tols"),
])
def test_drf_arguments(scenario, call, error, match):
    with pytest.raises(error, match=match):
        call(scenario)


# ---------------------------------------------------------------- study.digital


@pytest.mark.parametrize("call, error, match", [
    (lambda s: study.digital.dt(s, "LQR"), ValueError, "design must be one of 'MFDRF', 'LQDRF', 'LQG'"),
    (lambda s: study.digital.pc1000(s, "MFDRF", dt="0.001"), TypeError, "dt"),
    (lambda s: study.digital.pc1000(s, "MFDRF", method="pade"), ValueError, "method must be one of 'series', 'expm'"),
    (lambda s: study.digital.pc1000(s, "LQG", n_terms=2.5), TypeError, "n_terms"),
    (lambda s: study.digital.matrix(s, "MFDRF", "x"), ValueError, "source"),
    (lambda s: study.digital.loop(s, "MFDRF", delay_steps=-1.0), ValueError, "delay_steps"),
    (lambda s: study.digital.loop(s, "MFDRF", delay_steps=1e6), ValueError, "delay_steps"),
    (lambda s: study.digital.loop(s, "MFDRF", delay_steps="1.35"), TypeError, "delay_steps"),
    (lambda s: study.digital.loop(s, "MFDRF", sensor_fc_hz="100"), ValueError, "sensor_fc_hz"),
    (lambda s: study.digital.loop(s, "MFDRF", output_fc_hz="none"), ValueError, "output_fc_hz"),
    (lambda s: study.digital.loop(s, "MFDRF", output_fc_hz=0.0), ValueError, "output_fc_hz"),
    (lambda s: study.digital.loop(s, "MFDRF", higher_modes=-1.0), ValueError, "higher_modes"),
    (lambda s: study.digital.sensor_filter_sensitivity(s, [100.0], designs="MFDRF"), TypeError, "designs"),
    (lambda s: study.digital.sensor_filter_sensitivity(s, [100.0], designs=("X",)), ValueError, "designs entries"),
    (lambda s: study.digital.sensor_filter_sensitivity(s, []), ValueError, "fc_values"),
    (lambda s: study.digital.sampling_rate_sweep(s, [0.0]), ValueError, "sampling rate"),
    (lambda s: study.digital.stabilizing_higher_mode_damping(s, "MFDRF", upper=-1.0), ValueError, "upper"),
    (lambda s: study.digital.stabilizing_higher_mode_damping(s, "MFDRF", xtol=-1.0), ValueError, "xtol"),
    (lambda s: study.digital.phase_lag_deg(s, [-1.0], 0.001), ValueError, "omega"),
    (lambda s: study.digital.phase_lag_deg(s, "a", 0.001), ValueError, "omega"),
    (lambda s: study.digital.phase_lag_deg(s, [1.0], 0.001, corners_hz="a"), ValueError, "corners_hz"),
    (lambda s: study.digital.phase_lag_deg(s, [1.0], 0.001, corners_hz=[0.0]), ValueError, "corner"),
    (lambda s: study.digital.lag_crossing_hz(s, 0.001, np.nan), ValueError, "lag_deg"),
])
def test_digital_arguments(scenario, call, error, match):
    with pytest.raises(error, match=match):
        call(scenario)


# ---------------------------------------------------------------- study.vlab


@pytest.mark.parametrize("call, error, match", [
    (lambda s: study.vlab.chain(s, bogus=1), ValueError, "bogus"),
    (lambda s: study.vlab.chain(s, delay_steps="x"), TypeError, "delay_steps"),
    (lambda s: study.vlab.lab(s, "LQR"), ValueError, "design must be one of 'open loop', 'MFDRF', 'LQDRF', 'LQG'"),
    (lambda s: study.vlab.lab(s, "MFDRF", chain="x"), TypeError, "chain"),
    (lambda s: study.vlab.lab(s, "MFDRF", dt=0.0), ValueError, "dt"),
    (lambda s: study.vlab.lab(s, "MFDRF", drf_source="x"), ValueError, "source"),
    (lambda s: study.vlab.theory_loop(s, "x"), ValueError, "design"),
    (lambda s: study.vlab.dfrf_features(s, np.linspace(0, 10, 11), np.ones(11), bands=5), TypeError, "bands"),
    (lambda s: study.vlab.measurement(s, "MFDRF", method="h2"), ValueError, "method must be one of 'single', 'h1'"),
    (lambda s: study.vlab.measurement(s, "X"), ValueError, "design"),
    (lambda s: study.vlab.measurement(s, "MFDRF", seed=1.5), TypeError, "seed"),
    (lambda s: study.vlab.measurement(s, "MFDRF", rms=-1.0), ValueError, "rms"),
    (lambda s: study.vlab.measurement(s, "MFDRF", probe_noise_rms=-1.0), ValueError, "probe_noise_rms"),
    (lambda s: study.vlab.measurement(s, "MFDRF", method="h1", n_averages=2.5), TypeError, "n_averages"),
    (lambda s: study.vlab.measurement(s, "MFDRF", settle_periods=2.5), TypeError, "settle_periods"),
    (lambda s: study.vlab.feature_comparison(s, probe="w5"), KeyError, "probe must be one of"),
    (lambda s: study.vlab.feature_comparison(s, f_step=0.0), ValueError, "f_step"),
    (lambda s: study.vlab.stability_sweep(s, [-1.0]), ValueError, "higher_modes"),
    (lambda s: study.vlab.stability_sweep(s, [0.01], designs=("X",)), ValueError, "designs entries"),
    (lambda s: study.vlab.stability_sweep(s, [], designs=("MFDRF",)), ValueError, "zetas"),
    (lambda s: study.vlab.free_response(s, seconds=0.0), ValueError, "seconds"),
    (lambda s: study.vlab.free_response(s, seconds=1e12), ValueError, "MAX_RECORD_SAMPLES"),
    (lambda s: study.vlab.free_response(s, pulse_lb=np.nan), ValueError, "pulse_lb"),
    (lambda s: study.tables.compute(s, "table9.csv"), KeyError, "table1.csv"),
])
def test_vlab_and_table_arguments(scenario, call, error, match):
    with pytest.raises(error, match=match):
        call(scenario)


def test_mode_numbers_text_refuses_fractions_not_whole_floats():
    assert mode_numbers_text([7.0, 8]) == "7 and 8"
    with pytest.raises(ValueError, match="mode numbers"):
        mode_numbers_text([2.5])
    with pytest.raises(TypeError, match="mode numbers"):
        mode_numbers_text(["7"])
