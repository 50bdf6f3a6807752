"""Bad input to ssclib.study: the scenario's fields and the arguments of the chapters' namespaces
(``study.lq``, ``study.drf``, ``study.digital``, ``study.vlab``) raise specific errors naming the
argument and, for options and labels, listing the allowed values. Every error here is raised
before a design is computed (the book's study of the session fixture supplies the cached models)."""

import dataclasses

import numpy as np
import pytest

from ssclib.model.lab import lab_parameters
from ssclib.optim.sumt import SUMTOptions
from ssclib.study import Scenario, Study, mode_numbers_text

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
def test_higher_mode_damping(study, higher_modes, error):
    for call in (study.structure, study.models, study.build_models):
        with pytest.raises(error, match="higher_modes"):
            call(higher_modes)


def test_study_needs_a_scenario():
    with pytest.raises(TypeError, match="scenario"):
        Study({})


# ---------------------------------------------------------------- study.lq


@pytest.mark.parametrize("call, error, match", [
    (lambda s: s.lq.state_weight("unit", s.models()), ValueError, "weight must be one of 'identity', 'energy'"),
    (lambda s: s.lq.state_weight("identity", "m"), TypeError, "models"),
    (lambda s: s.lq.state_weight("identity", s.models(), reduced="yes"), TypeError, "reduced"),
    (lambda s: s.lq.r_value(0.22, "unit"), ValueError, "weight"),
    (lambda s: s.lq.r_value("0.22", "identity"), ValueError, "control weight r"),
    (lambda s: s.lq.r_value(-1.0, "identity"), ValueError, "control weight r"),
    (lambda s: s.lq.r_value(True, "identity"), ValueError, "control weight r"),
    (lambda s: s.lq.regulator("half"), ValueError, "model must be one of 'full', 'reduced'"),
    (lambda s: s.lq.regulator("full", higher_modes="0"), TypeError, "higher_modes"),
    (lambda s: s.lq.kalman("reduced3"), ValueError, "model must be one of 'full', 'reduced', 'reduced5'"),
    (lambda s: s.lq.loop("LQR2"), ValueError, "design must be one of 'LQR', 'LQG full', 'LQG', 'LQG 5-sensor'"),
    (lambda s: s.lq.loop("LQR", weight="w"), ValueError, "weight"),
    (lambda s: s.lq.loop("LQR", 1.5), ValueError, "higher_modes"),
    (lambda s: s.lq.loop_matrices("LQR", "m"), TypeError, "models"),
    (lambda s: s.lq.loop_matrices("LQR", s.models(), cached=1), TypeError, "cached"),
    (lambda s: s.lq.stabilizing_higher_mode_damping("LQX"), ValueError, "design"),
    (lambda s: s.lq.stabilizing_higher_mode_damping("LQG", upper=1.0), ValueError, "upper"),
    (lambda s: s.lq.stabilizing_higher_mode_damping("LQG", xtol=0.0), ValueError, "xtol"),
    (lambda s: s.lq.table5_margin_sweep("a"), ValueError, "margins"),
    (lambda s: s.lq.table5_margin_sweep([-1.0]), ValueError, "margins"),
])
def test_lq_arguments(study, call, error, match):
    with pytest.raises(error, match=match):
        call(study)


# ---------------------------------------------------------------- study.drf


@pytest.mark.parametrize("call, error, match", [
    (lambda s: s.drf.gain("LQR"), KeyError, "DRF designs are"),
    (lambda s: s.drf.gain("MFDRF", "table"), ValueError, "source must be one of 'model', 'paper'"),
    (lambda s: s.drf.design("LQR"), KeyError, "MFDRF"),
    (lambda s: s.drf.variant("LQDRF (n_f = 4)"), KeyError, "LQDRF \\(n_f = 3\\)"),
    (lambda s: s.drf.gains("yes"), TypeError, "published"),
    (lambda s: s.drf.tracking(np.eye(2)), ValueError, "rate gain D"),
    (lambda s: s.drf.tracking(np.eye(3), -1.0), ValueError, "higher_modes"),
    (lambda s: s.drf.index(np.eye(3), q=-1.0), ValueError, "state-weight scale q"),
    (lambda s: s.drf.index(np.eye(3), q="1"), TypeError, "state-weight scale q"),
    (lambda s: s.drf.index(np.eye(3), weight="x"), ValueError, "weight"),
    (lambda s: s.drf.gain_distance(np.eye(2)), ValueError, "rate gain D must be 3 x 3"),
    (lambda s: s.drf.gain_distance("x"), ValueError, "rate gain D"),
    (lambda s: s.drf.barrier_path(per_cycle=0), ValueError, "per_cycle"),
    (lambda s: s.drf.barrier_path(per_cycle=2.5), TypeError, "per_cycle"),
    (lambda s: s.drf.barrier_path(cycles=0), ValueError, "cycles"),
    (lambda s: s.drf.path_r_values(cycles=True), TypeError, "cycles"),
    (lambda s: s.drf.barrier_path(penalty="quad"), ValueError, "penalty must be one of 'log', 'extended'"),
    (lambda s: s.drf.path_closest_to_table1("quad"), ValueError, "penalty"),
    (lambda s: s.drf.path_closest_to_table1("log", 0.0), ValueError, "step"),
    (lambda s: s.drf.stopping_sensitivity([-1.0]), ValueError, "tols"),
    (lambda s: s.drf.stopping_sensitivity("a"), ValueError, "tols"),
])
def test_drf_arguments(study, call, error, match):
    with pytest.raises(error, match=match):
        call(study)


# ---------------------------------------------------------------- study.digital


@pytest.mark.parametrize("call, error, match", [
    (lambda s: s.digital.dt("LQR"), ValueError, "design must be one of 'MFDRF', 'LQDRF', 'LQG'"),
    (lambda s: s.digital.pc1000("MFDRF", dt="0.001"), TypeError, "dt"),
    (lambda s: s.digital.pc1000("MFDRF", method="pade"), ValueError, "method must be one of 'series', 'expm'"),
    (lambda s: s.digital.pc1000("LQG", n_terms=2.5), TypeError, "n_terms"),
    (lambda s: s.digital.matrix("MFDRF", "x"), ValueError, "source"),
    (lambda s: s.digital.loop("MFDRF", delay_steps=-1.0), ValueError, "delay_steps"),
    (lambda s: s.digital.loop("MFDRF", delay_steps=1e6), ValueError, "delay_steps"),
    (lambda s: s.digital.loop("MFDRF", delay_steps="1.35"), TypeError, "delay_steps"),
    (lambda s: s.digital.loop("MFDRF", sensor_fc_hz="100"), ValueError, "sensor_fc_hz"),
    (lambda s: s.digital.loop("MFDRF", output_fc_hz="none"), ValueError, "output_fc_hz"),
    (lambda s: s.digital.loop("MFDRF", output_fc_hz=0.0), ValueError, "output_fc_hz"),
    (lambda s: s.digital.loop("MFDRF", higher_modes=-1.0), ValueError, "higher_modes"),
    (lambda s: s.digital.sensor_filter_sensitivity([100.0], designs="MFDRF"), TypeError, "designs"),
    (lambda s: s.digital.sensor_filter_sensitivity([100.0], designs=("X",)), ValueError, "designs entries"),
    (lambda s: s.digital.sensor_filter_sensitivity([]), ValueError, "fc_values"),
    (lambda s: s.digital.sampling_rate_sweep([0.0]), ValueError, "sampling rate"),
    (lambda s: s.digital.stabilizing_higher_mode_damping("MFDRF", upper=-1.0), ValueError, "upper"),
    (lambda s: s.digital.stabilizing_higher_mode_damping("MFDRF", xtol=-1.0), ValueError, "xtol"),
    (lambda s: s.digital.phase_lag_deg([-1.0], 0.001), ValueError, "omega"),
    (lambda s: s.digital.phase_lag_deg("a", 0.001), ValueError, "omega"),
    (lambda s: s.digital.phase_lag_deg([1.0], 0.001, corners_hz="a"), ValueError, "corners_hz"),
    (lambda s: s.digital.phase_lag_deg([1.0], 0.001, corners_hz=[0.0]), ValueError, "corner"),
    (lambda s: s.digital.lag_crossing_hz(0.001, np.nan), ValueError, "lag_deg"),
])
def test_digital_arguments(study, call, error, match):
    with pytest.raises(error, match=match):
        call(study)


# ---------------------------------------------------------------- study.vlab


@pytest.mark.parametrize("call, error, match", [
    (lambda s: s.vlab.chain(bogus=1), ValueError, "bogus"),
    (lambda s: s.vlab.chain(delay_steps="x"), TypeError, "delay_steps"),
    (lambda s: s.vlab.lab("LQR"), ValueError, "design must be one of 'open loop', 'MFDRF', 'LQDRF', 'LQG'"),
    (lambda s: s.vlab.lab("MFDRF", chain="x"), TypeError, "chain"),
    (lambda s: s.vlab.lab("MFDRF", dt=0.0), ValueError, "dt"),
    (lambda s: s.vlab.lab("MFDRF", drf_source="x"), ValueError, "source"),
    (lambda s: s.vlab.theory_loop("x"), ValueError, "design"),
    (lambda s: s.vlab.dfrf_features(np.linspace(0, 10, 11), np.ones(11), bands=5), TypeError, "bands"),
    (lambda s: s.vlab.measurement("MFDRF", method="h2"), ValueError, "method must be one of 'single', 'h1'"),
    (lambda s: s.vlab.measurement("X"), ValueError, "design"),
    (lambda s: s.vlab.measurement("MFDRF", seed=1.5), TypeError, "seed"),
    (lambda s: s.vlab.measurement("MFDRF", rms=-1.0), ValueError, "rms"),
    (lambda s: s.vlab.measurement("MFDRF", probe_noise_rms=-1.0), ValueError, "probe_noise_rms"),
    (lambda s: s.vlab.measurement("MFDRF", method="h1", n_averages=2.5), TypeError, "n_averages"),
    (lambda s: s.vlab.measurement("MFDRF", settle_periods=2.5), TypeError, "settle_periods"),
    (lambda s: s.vlab.feature_comparison(probe="w5"), KeyError, "probe must be one of"),
    (lambda s: s.vlab.feature_comparison(f_step=0.0), ValueError, "f_step"),
    (lambda s: s.vlab.stability_sweep([-1.0]), ValueError, "higher_modes"),
    (lambda s: s.vlab.stability_sweep([0.01], designs=("X",)), ValueError, "designs entries"),
    (lambda s: s.vlab.stability_sweep([], designs=("MFDRF",)), ValueError, "zetas"),
    (lambda s: s.vlab.free_response(seconds=0.0), ValueError, "seconds"),
    (lambda s: s.vlab.free_response(seconds=1e12), ValueError, "MAX_RECORD_SAMPLES"),
    (lambda s: s.vlab.free_response(pulse_lb=np.nan), ValueError, "pulse_lb"),
    (lambda s: s.tables.compute("table9.csv"), KeyError, "table1.csv"),
])
def test_vlab_and_table_arguments(study, call, error, match):
    with pytest.raises(error, match=match):
        call(study)


def test_mode_numbers_text_refuses_fractions_not_whole_floats():
    assert mode_numbers_text([7.0, 8]) == "7 and 8"
    with pytest.raises(ValueError, match="mode numbers"):
        mode_numbers_text([2.5])
    with pytest.raises(TypeError, match="mode numbers"):
        mode_numbers_text(["7"])
