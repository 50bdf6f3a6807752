"""Lab-level tests of the digital implementation (chapter 4): PC-1000 matrices, Eq. (42), the
sampled-data loop of the 19-DOF structure with delay and filters."""

import numpy as np
import pytest
import scipy.linalg as sla

from ssclib import study
import ssclib
from ssclib.core import TIME_UNIT_CS
from ssclib.digital import (
    PC1000,
    PC1000_INPUTS,
    PC1000_OUTPUTS,
    SeriesAccuracyWarning,
    integral_of_expm,
    zoh,
)
from ssclib.model import lab, paper
from ssclib.study import Design, Scenario, published
from ssclib.study import digital as study_digital
from ssclib.study.digital_roots import HOLD_LAG_STEPS
from ssclib.study import drf as study_drf
from ssclib.study import lab as study_lab
from ssclib.study import lq as study_lq

SOURCES = ["paper", "model"]


# ------------------------------------------------------------------ the coefficient matrices


@pytest.mark.parametrize("source", SOURCES)
@pytest.mark.parametrize("design", ["MFDRF", "LQDRF"])
def test_drf_matrix_holds_minus_D_only(scenario, design, source):
    F = study_digital.matrix(scenario, design, drf_source=source)
    D = study_drf.gain(scenario, design, source)
    assert F.shape == (48, 48)
    assert np.array_equal(F[:3, :3], -D)
    rest = F.copy()
    rest[:3, :3] = 0.0
    assert not rest.any()


@pytest.mark.parametrize("design", ["MFDRF", "LQDRF"])
def test_drf_matrix_default_is_the_project_gain(scenario, design):
    F = study_digital.matrix(scenario, design)
    D = study_drf.design(scenario, design).D
    np.testing.assert_array_equal(F[:3, :3], -D)
    assert np.all(np.linalg.eigvalsh(D) > 0)  # Eq. (25) needs D > 0
    rest = F.copy()
    rest[:3, :3] = 0.0
    assert not rest.any()
    assert study_digital.pc1000(scenario, design).rate_hz == scenario.drf_rate_hz


@pytest.mark.parametrize("design", ["MFDRF", "LQDRF", "LQG"])
def test_registered_controller_files_are_the_matrices(scenario, design):
    F = study.tables.compute(scenario, f"pc1000_{design}.csv")
    np.testing.assert_array_equal(F, study_digital.matrix(scenario, design))


def test_published_drf_matrix_is_table1(scenario):
    F = study_digital.matrix(scenario, "LQDRF", drf_source="paper")
    assert np.array_equal(-F[:3, :3], paper.table1("LQDRF"))


def test_lqg_matrix_blocks_follow_eqs_38_to_41(scenario):
    c = study_digital.lqg_controller(scenario)
    A_R, B_R, C_R, F_R, K_R = c.reduced_plant.A, c.reduced_plant.B, c.reduced_plant.C, c.F, c.K
    np.testing.assert_array_equal(c.controller.A, A_R - K_R @ C_R - B_R @ F_R)  # Eq. (41)
    F = study_digital.matrix(scenario, "LQG")
    n = A_R.shape[0]
    o, i = PC1000_OUTPUTS, PC1000_INPUTS
    h = scenario.lqg_dt / TIME_UNIT_CS
    At = A_R - B_R @ F_R - K_R @ C_R
    assert not F[:o, :i].any()  # F11 = 0
    np.testing.assert_array_equal(F[:3, i:i + n], -F_R)  # Eq. (38)
    np.testing.assert_allclose(F[o:o + n, i:i + n], sla.expm(At * h), rtol=0, atol=1e-12)  # Eq. (40)
    np.testing.assert_allclose(F[o:o + n, :3], integral_of_expm(At, h) @ K_R * TIME_UNIT_CS,
                               rtol=1e-9, atol=1e-14)  # Eq. (39), y in in./s
    used = np.zeros_like(F, bool)
    used[:3, i:i + n] = used[o:o + n, :3] = used[o:o + n, i:i + n] = True
    assert not F[~used].any()


def test_matrix_csv_round_trip(scenario, tmp_path):
    pc = study_digital.pc1000(scenario, "LQG")
    path = tmp_path / "pc1000_LQG.csv"
    pc.to_csv(path)
    back = np.loadtxt(path, delimiter=",")
    assert back.shape == (48, 48)
    np.testing.assert_array_equal(back, study_digital.matrix(scenario, "LQG"))
    assert PC1000.from_csv(path, 1000.0).n_states == 2 * len(lab.REDUCED_DOF)


# ------------------------------------------------------------------ Eq. (42)


def test_pole_check_meets_three_digits(scenario):
    chk = study_digital.pole_check(scenario)
    assert chk.agree(3, parts=True)
    assert chk.continuous.size == 2 * len(lab.REDUCED_DOF)


def test_pole_check_fails_for_a_coarse_unscaled_series(scenario):
    # at 1/20 s a 4-term series is far from the exponential: the check must notice
    good = study_digital.pole_check(scenario, dt=0.001, n_terms=15).min_digits
    with pytest.warns(SeriesAccuracyWarning):
        bad = study_digital.pole_check(scenario, dt=0.05, method="series", n_terms=4)
    assert good > 6
    assert bad.min_digits < 3


# ------------------------------------------------------------------ the sampled-data loop


def test_lqg_zoh_loop_modes_1_to_6_within_10_percent(scenario):
    ideal = study_digital.loop(scenario, "LQG", delay_steps=0.0, sensor_fc_hz=None, output_fc_hz=None)
    cont = study_lq.loop(scenario, "LQG").roots
    pub = published.table(4, wide=True)["LQG RP"].to_numpy(float)
    re = ideal.roots.real[:6]
    np.testing.assert_allclose(re, cont.real[:6], rtol=0.10)
    np.testing.assert_allclose(re, pub[:6], rtol=0.10)
    np.testing.assert_allclose(ideal.roots.imag[:6], cont.imag[:6], rtol=0.10)


@pytest.mark.parametrize("source", SOURCES)
@pytest.mark.parametrize("design", ["MFDRF", "LQDRF"])
def test_drf_ideal_loop_close_to_continuous_and_stable(scenario, design, source):
    ideal = study_digital.loop(scenario, design, delay_steps=0.0, sensor_fc_hz=None, output_fc_hz=None,
                               drf_source=source)
    cont = study_digital.continuous_roots(scenario, design, source)
    assert ideal.is_stable
    np.testing.assert_allclose(ideal.roots.real[:6], cont.real[:6], rtol=0.02)
    # the hold's half-sample lag takes damping from the highest modes, never adds to it there
    assert np.all(ideal.roots.real[14:] > cont.real[14:])
    assert ideal.content.min() > 0.5


def test_emulator_reproduces_the_loop_matrix(scenario):
    """Step the PC-1000 emulator against a zero-order-hold plant: same states as Phi_cl^k."""
    m = study_lab.models(scenario)
    ps = m.full.in_time_unit(1.0)
    pc = study_digital.pc1000(scenario, "LQG")
    loop = study_digital.loop(scenario, "LQG", delay_steps=0.0, sensor_fc_hz=None, output_fc_hz=None).loop
    Ad, Bd = zoh(ps.A, ps.B, pc.dt)
    x = np.zeros(ps.A.shape[0])
    x[m.structure.n:] = m.x0[m.structure.n:, 0]  # mode 1 shape
    pc.reset()
    w = np.concatenate([x, np.zeros(12)])
    for _ in range(50):
        u = pc.step(ps.C @ x)
        x = Ad @ x + Bd @ u
        w = loop.Phi_cl @ w
    np.testing.assert_allclose(x, w[:x.size], rtol=0, atol=1e-10 * np.abs(x).max())
    np.testing.assert_allclose(pc.state[:12], w[x.size:], rtol=0, atol=1e-10 * np.abs(w[x.size:]).max())


def test_delay_readings_order_the_lag_of_the_top_modes(scenario):
    kw = dict(sensor_fc_hz=None, output_fc_hz=None, drf_source="paper")
    ideal = study_digital.loop(scenario, "MFDRF", delay_steps=0.0, **kw).roots.real
    alt = study_digital.loop(scenario, "MFDRF", delay_steps=scenario.pc1000_delay_steps - HOLD_LAG_STEPS,
                             **kw).roots.real
    full = study_digital.loop(scenario, "MFDRF", **kw).roots.real
    top = slice(15, 19)
    assert np.all(ideal[top] < alt[top]) and np.all(alt[top] < full[top])
    # 1.35 dt: one whole step and a fraction
    assert study_digital.loop(scenario, "MFDRF", **kw).loop.hold.m == int(scenario.pc1000_delay_steps)


def test_aliasing_at_1000_but_not_2000_samples_per_second(scenario):
    m = study_lab.models(scenario)
    at1000 = study_digital.loop(scenario, "LQG", delay_steps=0.0, sensor_fc_hz=None, output_fc_hz=None)
    assert tuple(np.flatnonzero(at1000.aliased) + 1) == tuple(np.flatnonzero(m.modes.omega > np.pi / 1e-3) + 1)
    assert at1000.aliased[17] and at1000.aliased[18]
    assert np.all(np.abs(at1000.apparent.imag) <= at1000.nyquist + 1e-9)
    np.testing.assert_allclose(at1000.roots.imag, study_lq.loop(scenario, "LQG").roots.imag, rtol=0.05)
    at2000 = study_digital.loop(scenario, "MFDRF", drf_source="paper")
    assert not at2000.aliased.any()


@pytest.mark.parametrize("source", SOURCES)
def test_stabilizing_damping_is_a_threshold(scenario, source):
    z = study_digital.stabilizing_higher_mode_damping(scenario, "MFDRF", drf_source=source, xtol=1e-8)
    assert 0 < z < 0.01
    kw = dict(drf_source=source)
    assert study_digital.loop(scenario, "MFDRF", higher_modes=z * 1.05, **kw).is_stable
    assert not study_digital.loop(scenario, "MFDRF", higher_modes=z * 0.95, **kw).is_stable


# ------------------------------------------------------------------ the lag rule


def test_phase_lag_is_delay_hold_and_filters(scenario):
    dt, fc = 1e-3, 50.0
    w = 2 * np.pi * fc
    steps = scenario.pc1000_delay_steps + HOLD_LAG_STEPS
    assert study_digital.phase_lag_deg(scenario, w, dt) == pytest.approx(np.degrees(w * steps * dt))
    # an RC filter adds 45 degrees at its corner
    assert study_digital.phase_lag_deg(scenario, w, dt, corners_hz=[fc]) - study_digital.phase_lag_deg(scenario, w, dt) \
        == pytest.approx(45.0)
    assert study_digital.phase_lag_deg(scenario, 0.0, dt, corners_hz=[fc, 2 * fc]) == 0.0


def test_lag_crossing_of_a_pure_delay_is_analytic(scenario):
    dt = 1 / scenario.drf_rate_hz
    steps = scenario.pc1000_delay_steps + HOLD_LAG_STEPS
    for deg in (90.0, 270.0):
        assert study_digital.lag_crossing_hz(scenario, dt, deg) == pytest.approx(deg / 360 / (steps * dt), rel=1e-9)
    corners = (scenario.sensor_filter_hz, scenario.output_filter_hz)
    f = study_digital.lag_crossing_hz(scenario, dt, 90.0, corners_hz=corners)
    assert f < study_digital.lag_crossing_hz(scenario, dt, 90.0)  # filters lower the limit
    assert study_digital.phase_lag_deg(scenario, 2 * np.pi * f, dt, corners_hz=corners) == pytest.approx(90.0)


@pytest.mark.parametrize("case", ["delay", "delay + filters"])
@pytest.mark.parametrize("design", ["MFDRF", "LQDRF"])
def test_lag_rule_names_the_unstable_drf_modes(scenario, design, case):
    steps, fs, fo = study_digital.cases(scenario)[case]
    dt = study_digital.dt(scenario, design)
    omega = study_lab.models(scenario).modes.omega
    rule = study_digital.rate_feedback_destabilized(scenario, omega, dt, steps, [f for f in (fs, fo) if f is not None])
    loop = study_digital.loop(scenario, design, delay_steps=steps, sensor_fc_hz=fs, output_fc_hz=fo)
    assert loop.unstable_modes == tuple(int(m) for m in np.flatnonzero(rule) + 1)
    assert not rule[:scenario.n_modelled].any()  # the controlled modes keep their damping


def test_mode_numbers_text():
    assert ssclib.study.mode_numbers_text(()) == "none"
    assert ssclib.study.mode_numbers_text([8]) == "8"
    assert ssclib.study.mode_numbers_text((7, 8)) == "7 and 8"
    assert ssclib.study.mode_numbers_text((18, 9, 10)) == "9, 10 and 18"
    assert ssclib.study.mode_numbers_text(range(10, 17)) == "10-16"
    assert ssclib.study.mode_numbers_text((7, 8, 10, 15, 16, 17)) == "7, 8, 10 and 15-17"


def test_bad_input_is_refused(scenario):
    with pytest.raises(ValueError, match="design"):
        study_digital.loop(scenario, "PID")
    with pytest.raises(ValueError, match="delay_steps"):
        study_digital.loop(scenario, "LQG", delay_steps=-1)
    with pytest.raises(ValueError, match="samples/s"):
        study_digital.pc1000(scenario, "MFDRF", dt=1e-4, drf_source="paper")
    with pytest.raises(ValueError, match="omega"):
        study_digital.phase_lag_deg(scenario, -1.0, 1e-3)
    with pytest.raises(ValueError, match="dt"):
        study_digital.phase_lag_deg(scenario, 1.0, 0.0)
    with pytest.raises(ValueError, match="corner"):
        study_digital.phase_lag_deg(scenario, 1.0, 1e-3, corners_hz=[0.0])
    with pytest.raises(ValueError, match="delay_steps"):
        study_digital.lag_crossing_hz(scenario, 1e-3, 90.0, delay_steps=np.nan)


def test_digital_roots_table_hands_out_copies(scenario):
    t = study_digital.roots_table(scenario)
    first = float(t.loc[0, "model"])
    t.loc[0, "model"] = first + 1.0
    assert study_digital.roots_table(scenario).loc[0, "model"] == first


def test_pole_check_uses_the_controller_matrix_of_eq_41(scenario):
    c = study_digital.lqg_controller(scenario)
    A_R, B_R, C_R, F_R, K_R = c.reduced_plant.A, c.reduced_plant.B, c.reduced_plant.C, c.F, c.K
    pc = study_digital.pc1000(scenario, "LQG")
    np.testing.assert_allclose(pc.info["A_tilde"], A_R - B_R @ F_R - K_R @ C_R, rtol=0, atol=1e-12)
    np.testing.assert_allclose(np.sort_complex(study_digital.pole_check(scenario).continuous),
                               np.sort_complex(np.linalg.eigvals(A_R - B_R @ F_R - K_R @ C_R) / TIME_UNIT_CS),
                               rtol=1e-10)


# ------------------------------------------------------------------ the tables of chapter 4


def test_controllers_table_describes_the_programs(scenario):
    t = study_digital.controllers_table(scenario).set_index("design")
    for d in ssclib.study.DIGITAL_DESIGNS:
        pc = study_digital.pc1000(scenario, d)
        assert t.loc[d, "nonzero"] == np.count_nonzero(pc.matrix)
        assert t.loc[d, "rate"] == pytest.approx(1 / study_digital.dt(scenario, d))
    assert t.loc["MFDRF", "nonzero"] == np.count_nonzero(study_drf.gain(scenario, "MFDRF"))
    assert t.loc["LQG", "states"] == 2 * len(lab.REDUCED_DOF)
    assert (t.loc[["MFDRF", "LQDRF"], "states"] == 0).all()


def test_drf_gain_table_holds_both_gains(scenario):
    t = study_digital.drf_gain_table(scenario)
    for d in ("MFDRF", "LQDRF"):
        rows = t[t.design == d]
        np.testing.assert_array_equal(rows[["book 5", "book 7", "book 9"]].to_numpy(), study_drf.gain(scenario, d))
        np.testing.assert_array_equal(rows[["Table 1 5", "Table 1 7", "Table 1 9"]].to_numpy(), paper.table1(d))
        ratio = np.linalg.svd(study_drf.gain(scenario, d), compute_uv=False)[0] / np.linalg.svd(paper.table1(d),
                                                                                      compute_uv=False)[0]
        assert study_digital.gain_norm_ratio(scenario, d) == pytest.approx(ratio, rel=1e-12)
    with pytest.raises(ValueError, match="design"):
        study_digital.gain_norm_ratio(scenario, "LQG")


def test_series_term_norms_follow_the_series(scenario):
    A = study_digital.series_matrices(scenario)["structure A (Eq. 3)"]
    dt = 0.01
    norms = study_digital.series_term_norms(scenario, dt, n_terms=12)
    assert norms.size == 12 and norms[0] == 1.0
    assert norms[1] == pytest.approx(np.linalg.norm(A * dt, 1))
    k = np.arange(12)
    bound = np.array([norms[1] ** j / np.prod(np.arange(1, j + 1)) for j in k])  # submultiplicative
    assert np.all(norms <= bound * (1 + 1e-9))
    # each term is at most the previous one times ||A dt|| / k, so they fall once k > ||A dt||
    c = study_digital.series_term_norms(scenario, scenario.lqg_dt, 15, "controller")
    assert np.all(c[2:] <= c[1:-1] * c[1] / np.arange(2, 15) * (1 + 1e-12))
    assert np.all(np.diff(c[int(np.ceil(c[1])):]) < 0)
    with pytest.raises(ValueError, match="matrix"):
        study_digital.series_term_norms(scenario, dt, matrix="plant")
    with pytest.raises(ValueError, match="n_terms"):
        study_digital.series_term_norms(scenario, dt, n_terms=2.5)


def test_series_errors_are_those_of_series_error(scenario):
    dts = [1e-4, 1e-3, 1e-2]
    for label, e in study_digital.series_errors(scenario, dts).items():
        ref = ssclib.digital.series_error(study_digital.series_matrices(scenario)[label], dts, scenario.series_terms)
        np.testing.assert_array_equal(e.plain, ref.plain)
    e = study_digital.series_errors(scenario, dts)["structure A (Eq. 3)"]
    assert e.plain[-1] > 1e-3 and e.scaled.max() < 1e-9  # the plain series fails, the scaled one not


def test_pole_check_table_rows_and_cap(scenario):
    t = study_digital.pole_check_table(scenario)
    chk = study_digital.pole_check(scenario)
    assert len(t) == int(np.sum(chk.continuous.imag >= 0))
    assert (t[["digits RP", "digits IP"]] >= 3).all().all()  # the paper's check
    capped = study_digital.pole_check_table(scenario, cap_digits=2)
    assert (capped[["digits RP", "digits IP"]] == 2).all().all()
    np.testing.assert_allclose(t["discrete RP"], t["continuous RP"], rtol=1e-6)


def test_ideal_lqg_table_is_the_loop(scenario):
    t = study_digital.ideal_lqg_table(scenario)
    ideal = study_digital.loop(scenario, "LQG", delay_steps=0.0, sensor_fc_hz=None, output_fc_hz=None)
    np.testing.assert_array_equal(t["sampled RP"], ideal.roots.real[:6])
    np.testing.assert_array_equal(t["continuous RP"], study_digital.continuous_roots(scenario, "LQG").real[:6])
    np.testing.assert_allclose(t["vs continuous %"], 100 * (t["sampled RP"] / t["continuous RP"] - 1))


def test_roots_wide_and_unstable_modes_agree_with_the_loops(scenario):
    unst = study_digital.unstable_modes(scenario)
    for d in ssclib.study.DIGITAL_DESIGNS:
        w = study_digital.roots_wide(scenario, d).set_index("mode")
        np.testing.assert_array_equal(w["continuous"], study_digital.continuous_roots(scenario, d).real)
        for case, (steps, fs, fo) in study_digital.cases(scenario).items():
            loop = study_digital.loop(scenario, d, delay_steps=steps, sensor_fc_hz=fs, output_fc_hz=fo)
            np.testing.assert_array_equal(w[case], loop.roots.real)
            assert unst.loc[d, case] == loop.unstable_modes
    # "stable for any positive definite D": the continuous and the ideal DRF loops lose no mode
    for d in ("MFDRF", "LQDRF"):
        assert unst.loc[d, "continuous"] == () and unst.loc[d, "ideal"] == ()
    assert unst.loc["LQG", "continuous"] == study_lq.loop(scenario, "LQG").unstable_modes


def test_lag_table_is_the_lag_formula(scenario):
    t = study_digital.lag_table(scenario)
    dt, steps = study_digital.dt(scenario, "MFDRF"), scenario.pc1000_delay_steps
    omega = 2 * np.pi * t["frequency"].to_numpy()
    np.testing.assert_allclose(t["lag delay"], np.degrees(omega * (steps + HOLD_LAG_STEPS) * dt))
    assert (t["lag filters"] > t["lag delay"]).all()
    feeds = np.cos(np.radians(t["lag filters"])) < 0
    assert ((t["rule"] == "feeds") == feeds).all()


def test_lag_rule_check_rows(scenario):
    r = study_digital.lag_rule_check(scenario).set_index("case")
    assert list(r.index) == list(study_digital.cases(scenario))
    assert r.loc["ideal", "lag rule"] == ()  # the hold alone lags less than 90 degrees at mode 19
    for case, row in r.iterrows():
        assert row["agree"] == (row["lag rule"] == row["MFDRF"] == row["LQDRF"])


def test_stabilizing_damping_table_shares_the_cache(scenario):
    t = study_digital.stabilizing_damping_table(scenario)
    assert (t.loc[["MFDRF", "LQDRF"], ["continuous", "ideal"]] == 0).all().all()
    assert t.loc["LQG", "continuous"] == study_lq.stabilizing_higher_mode_damping(scenario, "LQG")
    for d in ssclib.study.DIGITAL_DESIGNS:
        assert t.loc[d, "delay + filters"] == study_digital.stabilizing_higher_mode_damping(scenario, d)
    steps, fs, fo = study_digital.cases(scenario)["delay 0.85 + filters"]
    assert t.loc["LQG", "delay 0.85 + filters"] == study_digital.stabilizing_higher_mode_damping(scenario, 
        "LQG", delay_steps=steps, sensor_fc_hz=fs, output_fc_hz=fo)


def test_last_modes_to_stabilize(scenario):
    z = study_digital.stabilizing_higher_mode_damping(scenario, "LQG")
    last = study_digital.last_modes_to_stabilize(scenario, "LQG")
    assert last and set(last) <= set(study_digital.loop(scenario, "LQG").unstable_modes)
    assert study_digital.loop(scenario, "LQG", higher_modes=1.02 * z).is_stable
    with pytest.raises(ValueError, match="fraction"):
        study_digital.last_modes_to_stabilize(scenario, "LQG", fraction=1.0)


def test_drf_source_comparison_is_the_loops(scenario):
    t = study_digital.drf_source_comparison(scenario).set_index(["design", "D"])
    for (d, src), row in t.iterrows():
        assert row["unstable"] == study_digital.loop(scenario, d, drf_source=src).unstable_modes
        assert row["damping needed"] == study_digital.stabilizing_higher_mode_damping(scenario, d, drf_source=src)
        assert row["change"] >= 0


def test_sensor_filter_decay_tends_to_the_unfiltered_loop(scenario):
    t = study_digital.sensor_filter_decay(scenario, [20.0, 1e6])
    assert set(t["mode"]) == set(range(1, 7))
    np.testing.assert_allclose(t["percent"], 100 * t["real"] / t["continuous"])
    for d in ssclib.study.DIGITAL_DESIGNS:
        far = t.query("design == @d and fc == 1e6")["real"].to_numpy()
        np.testing.assert_allclose(far, study_digital.loop(scenario, d, sensor_fc_hz=None).roots.real[:6], rtol=1e-3)
    # a corner at 20 Hz costs the sixth mode some of its decay rate under every law
    assert (t.query("fc == 20 and mode == 6")["percent"] < 100).all()


def test_sampling_rate_decay_is_the_rate_sweep(scenario):
    t = study_digital.sampling_rate_decay(scenario, [250.0, 2000.0])
    for d in ssclib.study.DRF_DESIGNS:
        at = t.query("design == @d and rate == 2000")["real"].to_numpy()
        np.testing.assert_allclose(at, study_digital.loop(scenario, d, dt=1 / 2000).roots.real[:6])
        # the slower the rate, the longer the delay: mode 6 keeps less of its damping
        m6 = t.query("design == @d and mode == 6").set_index("rate")["percent"]
        assert m6[250.0] < m6[2000.0]


def test_stabilizing_damping_vs_sensor_filter(scenario):
    t = study_digital.stabilizing_damping_vs_sensor_filter(scenario, [50.0, 100.0])
    assert list(t.columns) == list(ssclib.study.DIGITAL_DESIGNS)
    for d in t.columns:
        assert t.loc[100.0, d] == study_digital.stabilizing_higher_mode_damping(scenario, d)
    with pytest.raises(ValueError, match="corner"):
        study_digital.stabilizing_damping_vs_sensor_filter(scenario, [0.0])


def test_aliased_modes_lie_above_the_nyquist_frequency(scenario):
    omega = study_lab.models(scenario).modes.omega
    t = study_digital.aliased_modes(scenario, [250.0, 1000.0, 2000.0]).set_index("rate")
    for rate, row in t.iterrows():
        assert row["nyquist"] == pytest.approx(np.pi * rate)
        assert row["modes"] == tuple(int(m) for m in np.flatnonzero(omega > np.pi * rate) + 1)
    assert t.loc[2000.0, "modes"] == ()
    assert set(t.loc[1000.0, "modes"]) <= set(t.loc[250.0, "modes"])


def test_aliasing_table_folds_the_top_modes(scenario):
    t = study_digital.aliasing_table(scenario)
    nyq = np.pi / scenario.lqg_dt
    assert (t["apparent"] <= nyq + 1e-9).all()
    np.testing.assert_array_equal(t["aliased"], t["open loop"] > nyq)
    folded = t[t["aliased"]]
    np.testing.assert_allclose(folded["apparent"], 2 * nyq - folded["open loop"], rtol=0.01)
    with pytest.raises(ValueError, match="modes"):
        study_digital.aliasing_table(scenario, modes=(20,))


def test_migration_stages_are_the_roots(scenario):
    st = study_digital.migration_stages(scenario, "MFDRF")
    assert list(st) == ["continuous", "ideal", "delay", "delay + filters"]
    np.testing.assert_allclose(st["continuous"], study_digital.continuous_roots(scenario, "MFDRF"))
    np.testing.assert_allclose(st["delay + filters"], study_digital.loop(scenario, "MFDRF").roots)
    with pytest.raises(ValueError, match="stages"):
        study_digital.migration_stages(scenario, "MFDRF", stages=("continuous", "analog"))


def test_chapter4_plots_use_the_design_styles(scenario):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import to_hex

    from ssclib import plots, style

    decay = study_digital.sensor_filter_decay(scenario, [50.0, 100.0])
    fig, axes = plt.subplots(2, 3)
    handles, labels = plots.plot_decay_panels(decay, "fc", axes, chosen=100.0)
    for d in ssclib.study.DIGITAL_DESIGNS:
        h = handles[labels.index(d)]
        assert to_hex(h.get_color()) == to_hex(style.design_style(d)["color"])
        assert h.get_marker() == style.design_style(d)["marker"]
    need = study_digital.stabilizing_damping_vs_sensor_filter(scenario, [50.0, 100.0])
    ax = plots.plot_damping_needed(need, reference=0.001, chosen=100.0)
    styled = {ln.get_label(): ln for ln in ax.lines}
    assert to_hex(styled["LQG"].get_color()) == to_hex(style.design_style("LQG")["color"])
    ax = plots.plot_root_migration(study_digital.migration_stages(scenario, "LQG"), color=style.design_style("LQG")["color"],
                                   marker=style.design_style("LQG")["marker"])
    last = [ln for ln in ax.lines if ln.get_label() == "delay + filters"][0]
    assert last.get_marker() == style.design_style("LQG")["marker"]
    plt.close("all")


def test_lqg_controller_gain_is_the_frequency_response(scenario):
    c = study_digital.lqg_controller(scenario)
    F, K, At = c.F, c.K, c.controller.A
    H0 = F @ np.linalg.solve(-At, K) * TIME_UNIT_CS  # at omega = 0, lb per in./s
    assert study_digital.lqg_controller_gain(scenario, 0.0)[0] == pytest.approx(np.linalg.norm(H0, 2), rel=1e-10)
    w = 2 * np.pi * 10.0
    Hw = F @ np.linalg.solve(1j * w * TIME_UNIT_CS * np.eye(At.shape[0]) - At, K) * TIME_UNIT_CS
    assert study_digital.lqg_controller_gain(scenario, [w])[0] == pytest.approx(np.linalg.norm(Hw, 2), rel=1e-10)
    # a strictly proper controller rolls off: far above its poles the gain falls like 1/omega
    g = study_digital.lqg_controller_gain(scenario, [1e4, 1e5])
    assert g[1] == pytest.approx(g[0] / 10, rel=0.05)
    with pytest.raises(ValueError, match="omega"):
        study_digital.lqg_controller_gain(scenario, -1.0)


def test_a_design_is_a_member_or_its_label(scenario):
    assert study_digital.loop(scenario, Design.MFDRF) is study_digital.loop(scenario, "MFDRF")
    assert study_digital.loop(scenario, "LQG").design is Design.LQG
    assert study_digital.dt(Scenario(), Design.LQG) == scenario.lqg_dt
    t = study_digital.controllers_table(scenario)
    assert [type(d) for d in t["design"]] == [str] * 3  # the tables show the labels
    assert list(t["design"]) == ["MFDRF", "LQDRF", "LQG"]
