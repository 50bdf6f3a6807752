"""Lab-level tests of the digital implementation (chapter 4): PC-1000 matrices, Eq. (42), the
sampled-data loop of the 19-DOF structure with delay and filters."""

import numpy as np
import pytest
import scipy.linalg as sla

import ssclib
import ssclib.study.digital
import ssclib.study.drf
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

SOURCES = ["paper", "model"]


# ------------------------------------------------------------------ the coefficient matrices


@pytest.mark.parametrize("source", SOURCES)
@pytest.mark.parametrize("design", ["MFDRF", "LQDRF"])
def test_drf_matrix_holds_minus_D_only(study, design, source):
    F = study.digital.matrix(design, drf_source=source)
    D = study.drf.gain(design, source)
    assert F.shape == (48, 48)
    assert np.array_equal(F[:3, :3], -D)
    rest = F.copy()
    rest[:3, :3] = 0.0
    assert not rest.any()


@pytest.mark.parametrize("design", ["MFDRF", "LQDRF"])
def test_drf_matrix_default_is_the_project_gain(study, design):
    F = study.digital.matrix(design)
    D = study.drf.design(design).D
    np.testing.assert_array_equal(F[:3, :3], -D)
    assert np.all(np.linalg.eigvalsh(D) > 0)  # Eq. (25) needs D > 0
    rest = F.copy()
    rest[:3, :3] = 0.0
    assert not rest.any()
    assert study.digital.pc1000(design).rate_hz == study.scenario.drf_rate_hz


@pytest.mark.parametrize("design", ["MFDRF", "LQDRF", "LQG"])
def test_registered_controller_files_are_the_matrices(study, design):
    F = study.tables.compute(f"pc1000_{design}.csv")
    np.testing.assert_array_equal(F, study.digital.matrix(design))


def test_published_drf_matrix_is_table1(study):
    F = study.digital.matrix("LQDRF", drf_source="paper")
    assert np.array_equal(-F[:3, :3], paper.table1("LQDRF"))


def test_lqg_matrix_blocks_follow_eqs_38_to_41(study):
    c = study.digital.lqg_controller()
    A_R, B_R, C_R, F_R, K_R = c.reduced_plant.A, c.reduced_plant.B, c.reduced_plant.C, c.F, c.K
    np.testing.assert_array_equal(c.controller.A, A_R - K_R @ C_R - B_R @ F_R)  # Eq. (41)
    F = study.digital.matrix("LQG")
    n = A_R.shape[0]
    o, i = PC1000_OUTPUTS, PC1000_INPUTS
    h = study.scenario.lqg_dt / TIME_UNIT_CS
    At = A_R - B_R @ F_R - K_R @ C_R
    assert not F[:o, :i].any()  # F11 = 0
    np.testing.assert_array_equal(F[:3, i:i + n], -F_R)  # Eq. (38)
    np.testing.assert_allclose(F[o:o + n, i:i + n], sla.expm(At * h), rtol=0, atol=1e-12)  # Eq. (40)
    np.testing.assert_allclose(F[o:o + n, :3], integral_of_expm(At, h) @ K_R * TIME_UNIT_CS,
                               rtol=1e-9, atol=1e-14)  # Eq. (39), y in in./s
    used = np.zeros_like(F, bool)
    used[:3, i:i + n] = used[o:o + n, :3] = used[o:o + n, i:i + n] = True
    assert not F[~used].any()


def test_matrix_csv_round_trip(study, tmp_path):
    pc = study.digital.pc1000("LQG")
    path = tmp_path / "pc1000_LQG.csv"
    pc.to_csv(path)
    back = np.loadtxt(path, delimiter=",")
    assert back.shape == (48, 48)
    np.testing.assert_array_equal(back, study.digital.matrix("LQG"))
    assert PC1000.from_csv(path, 1000.0).n_states == 2 * len(lab.REDUCED_DOF)


# ------------------------------------------------------------------ Eq. (42)


def test_pole_check_meets_three_digits(study):
    chk = study.digital.pole_check()
    assert chk.agree(3, parts=True)
    assert chk.continuous.size == 2 * len(lab.REDUCED_DOF)


def test_pole_check_fails_for_a_coarse_unscaled_series(study):
    # at 1/20 s a 4-term series is far from the exponential: the check must notice
    good = study.digital.pole_check(dt=0.001, n_terms=15).min_digits
    with pytest.warns(SeriesAccuracyWarning):
        bad = study.digital.pole_check(dt=0.05, method="series", n_terms=4)
    assert good > 6
    assert bad.min_digits < 3


# ------------------------------------------------------------------ the sampled-data loop


def test_lqg_zoh_loop_modes_1_to_6_within_10_percent(study):
    ideal = study.digital.loop("LQG", delay_steps=0.0, sensor_fc_hz=None, output_fc_hz=None)
    cont = study.lq.loop("LQG").roots
    pub = paper.table(4, wide=True)["LQG RP"].to_numpy(float)
    re = ideal.roots.real[:6]
    np.testing.assert_allclose(re, cont.real[:6], rtol=0.10)
    np.testing.assert_allclose(re, pub[:6], rtol=0.10)
    np.testing.assert_allclose(ideal.roots.imag[:6], cont.imag[:6], rtol=0.10)


@pytest.mark.parametrize("source", SOURCES)
@pytest.mark.parametrize("design", ["MFDRF", "LQDRF"])
def test_drf_ideal_loop_close_to_continuous_and_stable(study, design, source):
    ideal = study.digital.loop(design, delay_steps=0.0, sensor_fc_hz=None, output_fc_hz=None,
                                 drf_source=source)
    cont = study.digital.continuous_roots(design, source)
    assert ideal.is_stable
    np.testing.assert_allclose(ideal.roots.real[:6], cont.real[:6], rtol=0.02)
    # the hold's half-sample lag takes damping from the highest modes, never adds to it there
    assert np.all(ideal.roots.real[14:] > cont.real[14:])
    assert ideal.content.min() > 0.5


def test_emulator_reproduces_the_loop_matrix(study):
    """Step the PC-1000 emulator against a zero-order-hold plant: same states as Phi_cl^k."""
    m = study.models()
    ps = m.full.in_time_unit(1.0)
    pc = study.digital.pc1000("LQG")
    loop = study.digital.loop("LQG", delay_steps=0.0, sensor_fc_hz=None, output_fc_hz=None).loop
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


def test_delay_readings_order_the_lag_of_the_top_modes(study):
    kw = dict(sensor_fc_hz=None, output_fc_hz=None, drf_source="paper")
    ideal = study.digital.loop("MFDRF", delay_steps=0.0, **kw).roots.real
    alt = study.digital.loop("MFDRF", delay_steps=study.scenario.pc1000_delay_steps - ssclib.study.digital.HOLD_LAG_STEPS,
                               **kw).roots.real
    full = study.digital.loop("MFDRF", **kw).roots.real
    top = slice(15, 19)
    assert np.all(ideal[top] < alt[top]) and np.all(alt[top] < full[top])
    # 1.35 dt: one whole step and a fraction
    assert study.digital.loop("MFDRF", **kw).loop.hold.m == int(study.scenario.pc1000_delay_steps)


def test_aliasing_at_1000_but_not_2000_samples_per_second(study):
    m = study.models()
    at1000 = study.digital.loop("LQG", delay_steps=0.0, sensor_fc_hz=None, output_fc_hz=None)
    assert tuple(np.flatnonzero(at1000.aliased) + 1) == tuple(np.flatnonzero(m.modes.omega > np.pi / 1e-3) + 1)
    assert at1000.aliased[17] and at1000.aliased[18]
    assert np.all(np.abs(at1000.apparent.imag) <= at1000.nyquist + 1e-9)
    np.testing.assert_allclose(at1000.roots.imag, study.lq.loop("LQG").roots.imag, rtol=0.05)
    at2000 = study.digital.loop("MFDRF", drf_source="paper")
    assert not at2000.aliased.any()


@pytest.mark.parametrize("source", SOURCES)
def test_stabilizing_damping_is_a_threshold(study, source):
    z = study.digital.stabilizing_higher_mode_damping("MFDRF", drf_source=source, xtol=1e-8)
    assert 0 < z < 0.01
    kw = dict(drf_source=source)
    assert study.digital.loop("MFDRF", higher_modes=z * 1.05, **kw).is_stable
    assert not study.digital.loop("MFDRF", higher_modes=z * 0.95, **kw).is_stable


# ------------------------------------------------------------------ the lag rule


def test_phase_lag_is_delay_hold_and_filters(study):
    dt, fc = 1e-3, 50.0
    w = 2 * np.pi * fc
    steps = study.scenario.pc1000_delay_steps + ssclib.study.digital.HOLD_LAG_STEPS
    assert study.digital.phase_lag_deg(w, dt) == pytest.approx(np.degrees(w * steps * dt))
    # an RC filter adds 45 degrees at its corner
    assert study.digital.phase_lag_deg(w, dt, corners_hz=[fc]) - study.digital.phase_lag_deg(w, dt) \
        == pytest.approx(45.0)
    assert study.digital.phase_lag_deg(0.0, dt, corners_hz=[fc, 2 * fc]) == 0.0


def test_lag_crossing_of_a_pure_delay_is_analytic(study):
    dt = 1 / study.scenario.drf_rate_hz
    steps = study.scenario.pc1000_delay_steps + ssclib.study.digital.HOLD_LAG_STEPS
    for deg in (90.0, 270.0):
        assert study.digital.lag_crossing_hz(dt, deg) == pytest.approx(deg / 360 / (steps * dt), rel=1e-9)
    corners = (study.scenario.sensor_filter_hz, study.scenario.output_filter_hz)
    f = study.digital.lag_crossing_hz(dt, 90.0, corners_hz=corners)
    assert f < study.digital.lag_crossing_hz(dt, 90.0)  # filters lower the limit
    assert study.digital.phase_lag_deg(2 * np.pi * f, dt, corners_hz=corners) == pytest.approx(90.0)


@pytest.mark.parametrize("case", ["delay", "delay + filters"])
@pytest.mark.parametrize("design", ["MFDRF", "LQDRF"])
def test_lag_rule_names_the_unstable_drf_modes(study, design, case):
    steps, fs, fo = study.digital.cases[case]
    dt = study.digital.dt(design)
    omega = study.models().modes.omega
    rule = study.digital.rate_feedback_destabilized(omega, dt, steps, [f for f in (fs, fo) if f is not None])
    loop = study.digital.loop(design, delay_steps=steps, sensor_fc_hz=fs, output_fc_hz=fo)
    assert loop.unstable_modes == tuple(int(m) for m in np.flatnonzero(rule) + 1)
    assert not rule[:study.scenario.n_modelled].any()  # the controlled modes keep their damping


def test_mode_numbers_text():
    assert ssclib.study.mode_numbers_text(()) == "none"
    assert ssclib.study.mode_numbers_text([8]) == "8"
    assert ssclib.study.mode_numbers_text((7, 8)) == "7 and 8"
    assert ssclib.study.mode_numbers_text((18, 9, 10)) == "9, 10 and 18"
    assert ssclib.study.mode_numbers_text(range(10, 17)) == "10-16"
    assert ssclib.study.mode_numbers_text((7, 8, 10, 15, 16, 17)) == "7, 8, 10 and 15-17"


def test_bad_input_is_refused(study):
    with pytest.raises(ValueError, match="design"):
        study.digital.loop("PID")
    with pytest.raises(ValueError, match="delay_steps"):
        study.digital.loop("LQG", delay_steps=-1)
    with pytest.raises(ValueError, match="samples/s"):
        study.digital.pc1000("MFDRF", dt=1e-4, drf_source="paper")
    with pytest.raises(ValueError, match="omega"):
        study.digital.phase_lag_deg(-1.0, 1e-3)
    with pytest.raises(ValueError, match="dt"):
        study.digital.phase_lag_deg(1.0, 0.0)
    with pytest.raises(ValueError, match="corner"):
        study.digital.phase_lag_deg(1.0, 1e-3, corners_hz=[0.0])
    with pytest.raises(ValueError, match="delay_steps"):
        study.digital.lag_crossing_hz(1e-3, 90.0, delay_steps=np.nan)


def test_digital_roots_table_hands_out_copies(study):
    t = study.digital.roots_table()
    first = float(t.loc[0, "model"])
    t.loc[0, "model"] = first + 1.0
    assert study.digital.roots_table().loc[0, "model"] == first


def test_pole_check_uses_the_controller_matrix_of_eq_41(study):
    c = study.digital.lqg_controller()
    A_R, B_R, C_R, F_R, K_R = c.reduced_plant.A, c.reduced_plant.B, c.reduced_plant.C, c.F, c.K
    pc = study.digital.pc1000("LQG")
    np.testing.assert_allclose(pc.info["A_tilde"], A_R - B_R @ F_R - K_R @ C_R, rtol=0, atol=1e-12)
    np.testing.assert_allclose(np.sort_complex(study.digital.pole_check().continuous),
                               np.sort_complex(np.linalg.eigvals(A_R - B_R @ F_R - K_R @ C_R) / TIME_UNIT_CS),
                               rtol=1e-10)


# ------------------------------------------------------------------ the tables of chapter 4


def test_controllers_table_describes_the_programs(study):
    t = study.digital.controllers_table().set_index("design")
    for d in ssclib.study.DIGITAL_DESIGNS:
        pc = study.digital.pc1000(d)
        assert t.loc[d, "nonzero"] == np.count_nonzero(pc.matrix)
        assert t.loc[d, "rate"] == pytest.approx(1 / study.digital.dt(d))
    assert t.loc["MFDRF", "nonzero"] == np.count_nonzero(study.drf.gain("MFDRF"))
    assert t.loc["LQG", "states"] == 2 * len(lab.REDUCED_DOF)
    assert (t.loc[["MFDRF", "LQDRF"], "states"] == 0).all()


def test_drf_gain_table_holds_both_gains(study):
    t = study.digital.drf_gain_table()
    for d in ("MFDRF", "LQDRF"):
        rows = t[t.design == d]
        np.testing.assert_array_equal(rows[["book 5", "book 7", "book 9"]].to_numpy(), study.drf.gain(d))
        np.testing.assert_array_equal(rows[["Table 1 5", "Table 1 7", "Table 1 9"]].to_numpy(), paper.table1(d))
        ratio = np.linalg.svd(study.drf.gain(d), compute_uv=False)[0] / np.linalg.svd(paper.table1(d),
                                                                                      compute_uv=False)[0]
        assert study.digital.gain_norm_ratio(d) == pytest.approx(ratio, rel=1e-12)
    with pytest.raises(ValueError, match="design"):
        study.digital.gain_norm_ratio("LQG")


def test_series_term_norms_follow_the_series(study):
    A = study.digital.series_matrices()["structure A (Eq. 3)"]
    dt = 0.01
    norms = study.digital.series_term_norms(dt, n_terms=12)
    assert norms.size == 12 and norms[0] == 1.0
    assert norms[1] == pytest.approx(np.linalg.norm(A * dt, 1))
    k = np.arange(12)
    bound = np.array([norms[1] ** j / np.prod(np.arange(1, j + 1)) for j in k])  # submultiplicative
    assert np.all(norms <= bound * (1 + 1e-9))
    # each term is at most the previous one times ||A dt|| / k, so they fall once k > ||A dt||
    c = study.digital.series_term_norms(study.scenario.lqg_dt, 15, "controller")
    assert np.all(c[2:] <= c[1:-1] * c[1] / np.arange(2, 15) * (1 + 1e-12))
    assert np.all(np.diff(c[int(np.ceil(c[1])):]) < 0)
    with pytest.raises(ValueError, match="matrix"):
        study.digital.series_term_norms(dt, matrix="plant")
    with pytest.raises(ValueError, match="n_terms"):
        study.digital.series_term_norms(dt, n_terms=2.5)


def test_series_errors_are_those_of_series_error(study):
    dts = [1e-4, 1e-3, 1e-2]
    for label, e in study.digital.series_errors(dts).items():
        ref = ssclib.digital.series_error(study.digital.series_matrices()[label], dts, study.scenario.series_terms)
        np.testing.assert_array_equal(e.plain, ref.plain)
    e = study.digital.series_errors(dts)["structure A (Eq. 3)"]
    assert e.plain[-1] > 1e-3 and e.scaled.max() < 1e-9  # the plain series fails, the scaled one not


def test_pole_check_table_rows_and_cap(study):
    t = study.digital.pole_check_table()
    chk = study.digital.pole_check()
    assert len(t) == int(np.sum(chk.continuous.imag >= 0))
    assert (t[["digits RP", "digits IP"]] >= 3).all().all()  # the paper's check
    capped = study.digital.pole_check_table(cap_digits=2)
    assert (capped[["digits RP", "digits IP"]] == 2).all().all()
    np.testing.assert_allclose(t["discrete RP"], t["continuous RP"], rtol=1e-6)


def test_ideal_lqg_table_is_the_loop(study):
    t = study.digital.ideal_lqg_table()
    ideal = study.digital.loop("LQG", delay_steps=0.0, sensor_fc_hz=None, output_fc_hz=None)
    np.testing.assert_array_equal(t["sampled RP"], ideal.roots.real[:6])
    np.testing.assert_array_equal(t["continuous RP"], study.digital.continuous_roots("LQG").real[:6])
    np.testing.assert_allclose(t["vs continuous %"], 100 * (t["sampled RP"] / t["continuous RP"] - 1))


def test_roots_wide_and_unstable_modes_agree_with_the_loops(study):
    unst = study.digital.unstable_modes()
    for d in ssclib.study.DIGITAL_DESIGNS:
        w = study.digital.roots_wide(d).set_index("mode")
        np.testing.assert_array_equal(w["continuous"], study.digital.continuous_roots(d).real)
        for case, (steps, fs, fo) in study.digital.cases.items():
            loop = study.digital.loop(d, delay_steps=steps, sensor_fc_hz=fs, output_fc_hz=fo)
            np.testing.assert_array_equal(w[case], loop.roots.real)
            assert unst.loc[d, case] == loop.unstable_modes
    # "stable for any positive definite D": the continuous and the ideal DRF loops lose no mode
    for d in ("MFDRF", "LQDRF"):
        assert unst.loc[d, "continuous"] == () and unst.loc[d, "ideal"] == ()
    assert unst.loc["LQG", "continuous"] == study.lq.loop("LQG").unstable_modes


def test_lag_table_is_the_lag_formula(study):
    t = study.digital.lag_table()
    dt, steps = study.digital.dt("MFDRF"), study.scenario.pc1000_delay_steps
    omega = 2 * np.pi * t["frequency"].to_numpy()
    np.testing.assert_allclose(t["lag delay"], np.degrees(omega * (steps + ssclib.study.digital.HOLD_LAG_STEPS) * dt))
    assert (t["lag filters"] > t["lag delay"]).all()
    feeds = np.cos(np.radians(t["lag filters"])) < 0
    assert ((t["rule"] == "feeds") == feeds).all()


def test_lag_rule_check_rows(study):
    r = study.digital.lag_rule_check().set_index("case")
    assert list(r.index) == list(study.digital.cases)
    assert r.loc["ideal", "lag rule"] == ()  # the hold alone lags less than 90 degrees at mode 19
    for case, row in r.iterrows():
        assert row["agree"] == (row["lag rule"] == row["MFDRF"] == row["LQDRF"])


def test_stabilizing_damping_table_shares_the_cache(study):
    t = study.digital.stabilizing_damping_table()
    assert (t.loc[["MFDRF", "LQDRF"], ["continuous", "ideal"]] == 0).all().all()
    assert t.loc["LQG", "continuous"] == study.lq.stabilizing_higher_mode_damping("LQG")
    for d in ssclib.study.DIGITAL_DESIGNS:
        assert t.loc[d, "delay + filters"] == study.digital.stabilizing_higher_mode_damping(d)
    steps, fs, fo = study.digital.cases["delay 0.85 + filters"]
    assert t.loc["LQG", "delay 0.85 + filters"] == study.digital.stabilizing_higher_mode_damping(
        "LQG", delay_steps=steps, sensor_fc_hz=fs, output_fc_hz=fo)


def test_last_modes_to_stabilize(study):
    z = study.digital.stabilizing_higher_mode_damping("LQG")
    last = study.digital.last_modes_to_stabilize("LQG")
    assert last and set(last) <= set(study.digital.loop("LQG").unstable_modes)
    assert study.digital.loop("LQG", higher_modes=1.02 * z).is_stable
    with pytest.raises(ValueError, match="fraction"):
        study.digital.last_modes_to_stabilize("LQG", fraction=1.0)


def test_drf_source_comparison_is_the_loops(study):
    t = study.digital.drf_source_comparison().set_index(["design", "D"])
    for (d, src), row in t.iterrows():
        assert row["unstable"] == study.digital.loop(d, drf_source=src).unstable_modes
        assert row["damping needed"] == study.digital.stabilizing_higher_mode_damping(d, drf_source=src)
        assert row["change"] >= 0


def test_sensor_filter_decay_tends_to_the_unfiltered_loop(study):
    t = study.digital.sensor_filter_decay([20.0, 1e6])
    assert set(t["mode"]) == set(range(1, 7))
    np.testing.assert_allclose(t["percent"], 100 * t["real"] / t["continuous"])
    for d in ssclib.study.DIGITAL_DESIGNS:
        far = t.query("design == @d and fc == 1e6")["real"].to_numpy()
        np.testing.assert_allclose(far, study.digital.loop(d, sensor_fc_hz=None).roots.real[:6], rtol=1e-3)
    # a corner at 20 Hz costs the sixth mode some of its decay rate under every law
    assert (t.query("fc == 20 and mode == 6")["percent"] < 100).all()


def test_sampling_rate_decay_is_the_rate_sweep(study):
    t = study.digital.sampling_rate_decay([250.0, 2000.0])
    for d in ssclib.study.DRF_DESIGNS:
        at = t.query("design == @d and rate == 2000")["real"].to_numpy()
        np.testing.assert_allclose(at, study.digital.loop(d, dt=1 / 2000).roots.real[:6])
        # the slower the rate, the longer the delay: mode 6 keeps less of its damping
        m6 = t.query("design == @d and mode == 6").set_index("rate")["percent"]
        assert m6[250.0] < m6[2000.0]


def test_stabilizing_damping_vs_sensor_filter(study):
    t = study.digital.stabilizing_damping_vs_sensor_filter([50.0, 100.0])
    assert list(t.columns) == list(ssclib.study.DIGITAL_DESIGNS)
    for d in t.columns:
        assert t.loc[100.0, d] == study.digital.stabilizing_higher_mode_damping(d)
    with pytest.raises(ValueError, match="corner"):
        study.digital.stabilizing_damping_vs_sensor_filter([0.0])


def test_aliased_modes_lie_above_the_nyquist_frequency(study):
    omega = study.models().modes.omega
    t = study.digital.aliased_modes([250.0, 1000.0, 2000.0]).set_index("rate")
    for rate, row in t.iterrows():
        assert row["nyquist"] == pytest.approx(np.pi * rate)
        assert row["modes"] == tuple(int(m) for m in np.flatnonzero(omega > np.pi * rate) + 1)
    assert t.loc[2000.0, "modes"] == ()
    assert set(t.loc[1000.0, "modes"]) <= set(t.loc[250.0, "modes"])


def test_aliasing_table_folds_the_top_modes(study):
    t = study.digital.aliasing_table()
    nyq = np.pi / study.scenario.lqg_dt
    assert (t["apparent"] <= nyq + 1e-9).all()
    np.testing.assert_array_equal(t["aliased"], t["open loop"] > nyq)
    folded = t[t["aliased"]]
    np.testing.assert_allclose(folded["apparent"], 2 * nyq - folded["open loop"], rtol=0.01)
    with pytest.raises(ValueError, match="modes"):
        study.digital.aliasing_table(modes=(20,))


def test_migration_stages_are_the_roots(study):
    st = study.digital.migration_stages("MFDRF")
    assert list(st) == ["continuous", "ideal", "delay", "delay + filters"]
    np.testing.assert_allclose(st["continuous"], study.digital.continuous_roots("MFDRF"))
    np.testing.assert_allclose(st["delay + filters"], study.digital.loop("MFDRF").roots)
    with pytest.raises(ValueError, match="stages"):
        study.digital.migration_stages("MFDRF", stages=("continuous", "analog"))


def test_chapter4_plots_use_the_design_styles(study):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import to_hex

    from ssclib import plots, style

    decay = study.digital.sensor_filter_decay([50.0, 100.0])
    fig, axes = plt.subplots(2, 3)
    handles, labels = plots.plot_decay_panels(decay, "fc", axes, chosen=100.0)
    for d in ssclib.study.DIGITAL_DESIGNS:
        h = handles[labels.index(d)]
        assert to_hex(h.get_color()) == to_hex(style.design_style(d)["color"])
        assert h.get_marker() == style.design_style(d)["marker"]
    need = study.digital.stabilizing_damping_vs_sensor_filter([50.0, 100.0])
    ax = plots.plot_damping_needed(need, reference=0.001, chosen=100.0)
    styled = {ln.get_label(): ln for ln in ax.lines}
    assert to_hex(styled["LQG"].get_color()) == to_hex(style.design_style("LQG")["color"])
    ax = plots.plot_root_migration(study.digital.migration_stages("LQG"), color=style.design_style("LQG")["color"],
                                   marker=style.design_style("LQG")["marker"])
    last = [ln for ln in ax.lines if ln.get_label() == "delay + filters"][0]
    assert last.get_marker() == style.design_style("LQG")["marker"]
    plt.close("all")


def test_lqg_controller_gain_is_the_frequency_response(study):
    c = study.digital.lqg_controller()
    F, K, At = c.F, c.K, c.controller.A
    H0 = F @ np.linalg.solve(-At, K) * TIME_UNIT_CS  # at omega = 0, lb per in./s
    assert study.digital.lqg_controller_gain(0.0)[0] == pytest.approx(np.linalg.norm(H0, 2), rel=1e-10)
    w = 2 * np.pi * 10.0
    Hw = F @ np.linalg.solve(1j * w * TIME_UNIT_CS * np.eye(At.shape[0]) - At, K) * TIME_UNIT_CS
    assert study.digital.lqg_controller_gain([w])[0] == pytest.approx(np.linalg.norm(Hw, 2), rel=1e-10)
    # a strictly proper controller rolls off: far above its poles the gain falls like 1/omega
    g = study.digital.lqg_controller_gain([1e4, 1e5])
    assert g[1] == pytest.approx(g[0] / 10, rel=0.05)
    with pytest.raises(ValueError, match="omega"):
        study.digital.lqg_controller_gain(-1.0)
