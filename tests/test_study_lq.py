"""The paper's LQ designs on the laboratory structure (ssclib.designs, chapter 2).

Gains are checked against python-control and scipy; loops against their definitions; the
published numbers (from ssclib.paper) against the agreement the reconstruction must reach.
"""

import control
import numpy as np
import pytest
import scipy.linalg as sla

import ssclib
import ssclib.study.digital
import ssclib.study.drf
from ssclib.laws.performance import UnstableLoopError
from ssclib.model import paper
from ssclib.study import Design, Scenario, lab, lq, published


@pytest.fixture(scope="module")
def models(scenario):
    return lab.models(scenario, 0.0)


def _rel(model, published):
    return np.abs(np.asarray(model, float) / np.asarray(published, float) - 1.0)


# --- gains against python-control and scipy ---------------------------------------------------


def test_lqr_gain_matches_python_control_and_scipy(scenario, models):
    p = models.full
    N = p.n_states
    R = scenario.lq_r * np.eye(3)
    reg = lq.regulator(scenario, "full")
    K, S, _ = control.lqr(p.A, p.B, np.eye(N), R, method="scipy")
    np.testing.assert_allclose(reg.F, K, rtol=1e-7, atol=1e-9 * np.abs(K).max())
    np.testing.assert_allclose(reg.S, S, rtol=1e-7, atol=1e-9 * np.abs(S).max())
    S2 = sla.solve_continuous_are(p.A, p.B, np.eye(N), R)
    np.testing.assert_allclose(reg.S, S2, rtol=1e-7, atol=1e-9 * np.abs(S2).max())


@pytest.mark.parametrize("model", ["full", "reduced", "reduced5"])
def test_kalman_gain_matches_python_control_on_shifted_plant(scenario, models, model):
    p = {"full": models.full, "reduced": models.reduced_plant, "reduced5": models.reduced_plant5}[model]
    N, ns = p.n_states, p.C.shape[0]
    kf = lq.kalman(scenario, model)
    As = p.A + lq.kalman_alpha(scenario) * np.eye(N)
    L, P, _ = control.lqe(As, np.eye(N), p.C, scenario.kalman_w * np.eye(N), scenario.kalman_v * np.eye(ns), method="scipy")
    np.testing.assert_allclose(kf.K, L, rtol=1e-6, atol=1e-9 * np.abs(L).max())
    Pe = sla.solve_continuous_are(As.T, p.C.T, scenario.kalman_w * np.eye(N), scenario.kalman_v * np.eye(ns))
    np.testing.assert_allclose(kf.Pe, Pe, rtol=1e-6, atol=1e-9 * np.abs(Pe).max())
    # every filter pole left of -alpha
    assert np.linalg.eigvals(p.A - kf.K @ p.C).real.max() < -lq.kalman_alpha(scenario)


def test_filter_poles_near_minus_40_per_second(scenario):
    """Held-out validation: the alpha shift comes from the paper's three-times rule, not from
    Table 4's filter column, which the model's filter roots then meet within 15 %."""
    t4 = lq.table4(scenario)
    rp = t4.loc[t4.column == "LQG full filter RP", "model"].to_numpy()
    alpha_s = lq.kalman_alpha(scenario) / ssclib.core.TIME_UNIT_CS
    assert np.all(rp < -alpha_s)
    pub = published.table(4, wide=True)["LQG full filter RP"].to_numpy()
    # near the published -40 1/s: within 15 % of every published filter root
    assert _rel(rp, pub).max() < 0.15


def test_the_alpha_shift_follows_the_papers_three_times_rule(scenario):
    """The rule of Sec. III: the slowest filter real part is three times the fastest regulator's."""
    published = float(paper.value("Kalman filter to regulator real-part ratio"))
    assert lq.filter_regulator_ratio(scenario) == pytest.approx(published, rel=1e-9)
    # the rule is what sets alpha: a scenario with alpha given keeps it, and misses the ratio
    other = scenario.replace(kalman_alpha=0.2)
    assert lq.kalman_alpha(other) == 0.2
    assert abs(lq.filter_regulator_ratio(other) - published) > 0.1
    # with little process noise the filter mirrors the lightly damped poles about -alpha
    rp = lq.filter_tracking(scenario).roots.real
    assert np.all(np.abs(rp / (-2 * lq.kalman_alpha(scenario)) - 1) < 0.02)


# --- loops against their definitions ------------------------------------------------------------


@pytest.mark.parametrize("design", ["LQG", "LQG 5-sensor"])
def test_reduced_controller_on_reduced_plant_is_the_designed_loop(scenario, models, design):
    """On the reduced plant, A_E has the separation-principle roots: regulator U filter."""
    from ssclib.laws.lq import reduced_lqg_matrices

    five = design == "LQG 5-sensor"
    pr = models.reduced_plant5 if five else models.reduced_plant
    reg = lq.regulator(scenario, "reduced")
    kf = lq.kalman(scenario, "reduced5" if five else "reduced")
    A_E, _ = reduced_lqg_matrices(pr, pr, reg.F, kf.K,
                                  np.eye(pr.n_states), scenario.lq_r * np.eye(3))
    got = np.sort_complex(np.linalg.eigvals(A_E))
    want = np.sort_complex(np.concatenate([reg.poles, kf.poles]))
    np.testing.assert_allclose(got, want, rtol=1e-6, atol=1e-8)


def test_reduced_stiffness_gives_modal_frequencies(models):
    red = models.reduced
    kR = ssclib.core.reduced_stiffness(red)
    np.testing.assert_allclose(red.Phi_R.T @ kR @ red.Phi_R, np.diag(red.omega**2), rtol=1e-8,
                               atol=1e-8 * red.omega.max() ** 2)
    mR = np.linalg.inv(red.Phi_R).T @ np.linalg.inv(red.Phi_R)
    np.testing.assert_allclose(np.linalg.solve(mR, kR), red.MinvK, rtol=1e-7, atol=1e-6 * np.abs(red.MinvK).max())


def test_zero_damping_reduced_lqg_index_is_an_unstable_loop_error(scenario):
    with pytest.raises(UnstableLoopError, match="not asymptotically stable"):
        lq.index(scenario, "LQG", 0.0)


def test_lqr_index_equals_riccati_form(scenario, models):
    reg = lq.regulator(scenario, "full")
    J = lq.index(scenario, "LQR")
    np.testing.assert_allclose(J, np.einsum("ik,ij,jk->k", models.x0, reg.S, models.x0), rtol=1e-8)


def test_bad_arguments_are_value_errors(scenario):
    with pytest.raises(ValueError, match="design must be"):
        lq.loop(scenario, "LQX")
    with pytest.raises(ValueError, match="weight must be"):
        lq.loop(scenario, "LQR", weight="energetic")
    with pytest.raises(ValueError, match="control weight r"):
        lq.regulator(scenario, "full", r=-1.0)


def test_stabilizing_damping_brackets_the_instability(scenario):
    z = lq.stabilizing_higher_mode_damping(scenario, "LQG")
    assert 0 < z < 0.01
    assert not lq.loop(scenario, "LQG", 0.999 * z).tracking.is_stable
    assert lq.loop(scenario, "LQG", 1.001 * z).tracking.is_stable


# --- agreement with the paper (the chapter's 'must' thresholds) ------------------------------


def test_rule_r_between_015_and_030(scenario):
    sel = lq.control_weight_rule(scenario, "identity")
    assert 0.15 < sel.r < 0.30
    assert sel.min_zeta == pytest.approx(scenario.lq_target_zeta, abs=1e-6)


def test_table2_damping(scenario):
    t2 = lq.table2(scenario)
    for design, tol in (("LQR", 0.08), ("LQG", 0.12), ("LQG 5-sensor", 0.12)):
        rows = t2[t2.design == design]
        assert len(rows) == 6
        assert _rel(rows.model, rows.paper).max() < tol, design


def test_table4_regulator_roots_modes_1_to_6(scenario):
    t4 = lq.table4(scenario)
    rows = t4[(t4.column == "LQG full regulator RP") & (t4["mode"] <= 6)]
    assert _rel(rows.model, rows.paper).max() < 0.08


def test_table3_lqr_indices(scenario):
    t3 = lq.table3(scenario)
    rows = t3[t3.design == "LQR"]
    e = _rel(rows.model, rows.paper)
    assert np.median(e) <= 0.10 and e.max() <= 0.35


def test_spillover_with_zero_higher_mode_damping(scenario):
    loop = lq.loop(scenario, "LQG", 0.0)
    unstable = loop.unstable_modes
    assert unstable and all(7 <= m <= 19 for m in unstable)
    assert np.all(loop.tracking.roots[:6].real < 0)


def test_table5_energy_weight(scenario):
    t5 = lq.table5(scenario)
    lqr = t5[t5.design == "LQR"].model.to_numpy()
    full = t5[t5.design == "LQG full model"].model.to_numpy()
    assert _rel(full, lqr).max() <= 0.06
    e = _rel(lqr, t5[t5.design == "LQR"].paper)
    assert np.median(e) <= 0.15 and e.max() <= 0.45


@pytest.mark.xfail(reason="the reconstruction's reduced LQG with the energy weight loses only "
                          "about 3 % in mode 6, the paper about 790 % (see chapter 2)", strict=True)
def test_table5_reduced_lqg_mode6_deteriorates(scenario):
    t5 = lq.table5(scenario)
    J6 = t5[(t5["mode"] == 6)].set_index("design").model
    assert J6["LQG"] >= 3 * J6["LQR"]


def test_retained_stiffness_partition_and_guyan(models):
    s, kept = models.structure, list(models.reduced.dof_labels)
    r = s.index(kept)
    np.testing.assert_array_equal(ssclib.core.retained_stiffness(s, kept, "partition"), s.K[np.ix_(r, r)])
    # Guyan: a static load at the retained DOF gives the full model's retained displacements.
    f = np.arange(1.0, len(r) + 1)
    F = np.zeros(s.n)
    F[r] = f
    u = np.linalg.solve(s.K, F)[r]
    kg = ssclib.core.retained_stiffness(s, kept, "guyan")
    np.testing.assert_allclose(kg @ u, f, rtol=1e-8, atol=1e-10 * np.abs(f).max())
    with pytest.raises(ValueError, match="partition' or 'guyan"):
        ssclib.core.retained_stiffness(s, kept, "modal")


def test_table5_readings_no_stable_reading_deteriorates_like_the_paper(scenario):
    t = lq.table5_readings(scenario)
    assert len(t) == len(ssclib.study.TABLE5_REDUCED_WEIGHTS) * 2
    stable = t[t.note == ""]
    assert len(stable) >= 1 and stable["LQG mode 6"].notna().all()
    assert (stable["LQG/LQR mode 6"] < 3).all()
    assert t.loc[t.note != "", "LQG mode 6"].isna().all()
    assert t.loc[t.note != "", "note"].str.startswith("unstable (mode").all()
    # the current reading (modal k_R, the 3 % rule's r) is the LQG model column of Table 5
    t5 = lq.table5(scenario)
    lqg = t5[t5.design == "LQG"].sort_values("mode").model.to_numpy()
    row = t[(t.Q_R == "modal") & (t.R == "3 % rule")]
    assert len(row) == 1
    np.testing.assert_allclose(row[[f"LQG mode {i}" for i in range(1, 7)]].to_numpy().ravel(), lqg, rtol=1e-12)
    lqr6 = t5[(t5.design == "LQR") & (t5["mode"] == 6)].model.item()
    assert row["LQR mode 6"].item() == pytest.approx(lqr6, rel=1e-12)
    # the Q = I, R = 0.22 I reading is the reference of the spillover ratio
    ref = t[(t.Q_R == "identity") & (t.R == f"{scenario.lq_r:g} I")]
    assert ref["spillover / Q = I"].item() == pytest.approx(1.0, rel=1e-12)


def test_table5_margin_sweep_finds_the_boundary_and_a_growing_loss(scenario):
    margins = (1e-1, 1e-3, 1e-5, 1e-6)
    sw = lq.table5_margin_sweep(scenario, margins)
    rb = sw.attrs["r_boundary"]
    z = scenario.table5_higher_modes
    spill = lambda r: lq.loop(scenario, "LQG", z, "energy", float(r)).roots.real[scenario.n_modelled:].max()
    # the boundary separates the two readings of R: unstable at 0.22, stable at the rule's r
    assert scenario.lq_r < rb < lq.control_weight_rule(scenario, "energy").r
    assert spill(rb * (1 - 1e-6)) > 0 > spill(rb * (1 + 1e-6))
    # each row is at its margin, on the stable side of the boundary
    np.testing.assert_allclose([spill(r) for r in sw["r"]], -np.array(margins), rtol=1e-6, atol=1e-12)
    assert (sw["r"] > rb).all() and np.all(np.diff(sw["r"]) < 0)
    # the LQR ratios are 1 by construction of the columns; the reduced LQG loses more as the
    # margin shrinks, without bound
    cols = [f"LQG/LQR mode {i}" for i in range(1, 7)]
    worst = sw[cols].max(axis=1).to_numpy()
    assert np.all(np.diff(worst) > 0) and worst[0] < 1.25 and worst[-1] > 3
    # the LQR column is not the paper's anywhere in this range
    assert (sw["LQR median error %"] > 15).all()
    with pytest.raises(ValueError, match="positive"):
        lq.table5_margin_sweep(scenario, (1e-3, 0.0))


def test_table5_readings_returns_a_copy(scenario):
    t = lq.table5_readings(scenario)
    t.loc[:, "r"] = -1.0
    assert (lq.table5_readings(scenario)["r"] > 0).all()


def test_tables_have_contract_form(scenario):
    for f, key in ((lq.table2, "design"), (lq.table3, "design"), (lq.table4, "column"),
                   (lq.table5, "design")):
        df = f(scenario)
        assert list(df.columns[:4]) == ["mode", key, "paper", "model"]
    t4 = lq.table4(scenario)
    assert set(t4.column) == set(paper.TABLE4_COLUMNS[:7]) and t4["mode"].nunique() == 19
    pr = lq.parameters(scenario).set_index("name")
    assert pr.loc["LQR R", "paper"] == paper.value("LQR R")
    assert pr.loc["Kalman alpha shift", "model"] == pytest.approx(lq.kalman_alpha(scenario) / ssclib.core.TIME_UNIT_CS)


def test_cached_loop_arrays_are_read_only(scenario):
    loop = lq.loop(scenario, "LQR")
    A0 = loop.A_cl.copy()
    for a in (loop.A_cl, loop.Q_cl, loop.x0, lab.models(scenario).x0):
        assert not a.flags.writeable
        with pytest.raises(ValueError):
            a[0, 0] += 1.0
    np.testing.assert_array_equal(lq.loop(scenario, "LQR").A_cl, A0)


def test_loop_matrices_reuse_the_cached_designs(scenario, models):
    """The cached full-order loop and the uncached path of the bisection give the same matrices."""
    for design in ("LQR", "LQG full"):
        cached = lq.loop_matrices(scenario, design, models, "identity", None)
        fresh = lq.loop_matrices(scenario, design, models, "identity", None, cached=False)
        for a, b in zip(cached, fresh):
            np.testing.assert_array_equal(a, b)


# --- chapter 2's summaries and figures --------------------------------------------------------


def test_paper_beside_model_lays_out_paper_and_model_per_label():
    import pandas as pd

    from ssclib.study.lq import paper_beside_model

    tidy = pd.DataFrame({"mode": [1, 2, 1, 2, 1, 2], "design": ["A", "A", "B", "B", "C", "C"],
                         "paper": [1.0, 2.0, 3.0, np.nan, np.nan, np.nan],
                         "model": [1.5, 2.5, 3.5, 4.5, 5.5, np.nan]})
    wide = paper_beside_model(tidy, "design", "1/s")
    # a label without any paper value keeps its model column only
    assert list(wide.columns) == ["mode", "A, paper (1/s)", "A, model (1/s)", "B, paper (1/s)",
                                  "B, model (1/s)", "C, model (1/s)"]
    np.testing.assert_array_equal(wide["B, model (1/s)"], [3.5, 4.5])
    assert np.isnan(wide.loc[1, "B, paper (1/s)"]) and np.isnan(wide.loc[1, "C, model (1/s)"])
    assert list(paper_beside_model(tidy, "design", labels=["C", "A"]).columns) == [
        "mode", "C, model", "A, paper", "A, model"]
    with pytest.raises(KeyError, match="no rows with design"):
        paper_beside_model(tidy, "design", labels=["D"])
    with pytest.raises(KeyError, match="no columns"):
        paper_beside_model(tidy.drop(columns="paper"), "design")


def test_paper_beside_model_keeps_the_published_values(scenario):
    from ssclib.study.lq import paper_beside_model

    wide = paper_beside_model(lq.table2(scenario), "design")
    pub = published.table(2, wide=True)
    np.testing.assert_array_equal(wide["LQR, paper"], pub["LQR"].to_numpy())
    np.testing.assert_array_equal(wide["LQR, model"], lq.loop(scenario, "LQR").zeta[:6])


def test_settings_are_the_scenarios_with_their_tags(scenario):
    from ssclib.study.lq import LQ_SETTINGS

    t = lq.settings(scenario)
    assert list(t.columns) == ["setting", "value", "tag", "note"]
    assert tuple(t["setting"]) == LQ_SETTINGS
    for name, tag in zip(t["setting"], t["tag"]):
        assert tag == scenario.source(name)
    values = dict(zip(t["setting"], t["value"]))
    assert values["kalman_alpha"] == "None" and values["lq_r"] == "0.22"
    assert values["n_modelled"].startswith("6 ")


def test_kalman_noise_sweep_alpha_dominates(scenario):
    """The rule holds the ratio at every noise level; alpha barely moves (the paper's claim)."""
    sw = lq.kalman_noise_sweep(scenario, (1e-2, 1.0, 1e2))
    assert sw["W (times I)"].to_numpy() == pytest.approx(scenario.kalman_w * np.array([1e-2, 1.0, 1e2]))
    row = sw.iloc[1]
    assert row["alpha (1/s)"] == pytest.approx(lq.kalman_alpha(scenario) / ssclib.core.TIME_UNIT_CS, rel=1e-12)
    np.testing.assert_allclose(sw["filter/regulator ratio"], scenario.kalman_ratio, rtol=1e-8)
    assert sw["alpha (1/s)"].max() / sw["alpha (1/s)"].min() - 1 < 0.02
    # every filter pole left of -alpha; more process noise, faster fastest poles
    assert (sw["slowest filter RP (1/s)"] < -sw["alpha (1/s)"]).all()
    assert np.all(np.diff(sw["fastest filter RP (1/s)"]) < 0)
    with pytest.raises(ValueError, match="factors must be positive"):
        lq.kalman_noise_sweep(scenario, (1.0, 0.0))


def test_table4_agreement_matches_table4(scenario):
    agree = lq.table4_agreement(scenario).set_index(["column", "modes"])
    assert len(agree) == 8
    t4 = lq.table4(scenario)
    rows = t4[(t4.column == "LQG RP") & (t4["mode"] >= 7)]
    e = _rel(rows.model, rows.paper) * 100
    assert agree.loc[("LQG RP", "7-19"), "largest |error| (%)"] == pytest.approx(e.max(), rel=1e-12)
    assert agree.loc[("LQG RP", "7-19"), "median |error| (%)"] == pytest.approx(np.median(e), rel=1e-12)


def test_spillover_summary_names_the_unstable_modes(scenario):
    from ssclib.study import mode_numbers_text

    t = lq.spillover_summary(scenario).set_index("design")
    assert t.loc["LQR", "unstable modes, model"] == "none" and t.loc["LQR", "unstable modes, paper"] == "none"
    assert t.loc["LQG", "unstable modes, model"] == mode_numbers_text(lq.loop(scenario, "LQG").unstable_modes)
    # the signs of the paper's Table 4 column give the modes its text names
    assert t.loc["LQG", "unstable modes, paper"] == mode_numbers_text(paper.value("LQG spillover modes"))
    assert t.loc["LQG", "largest RP of 7-19, model (1/s)"] > 0 > t.loc["LQR", "largest RP of 7-19, model (1/s)"]


def test_higher_mode_damping_sweep_crosses_zero_at_the_threshold(scenario):
    sw = lq.higher_mode_damping_sweep(scenario)
    for d in ("LQG", "LQG 5-sensor"):
        rows = sw[sw.design == d]
        z0 = lq.stabilizing_higher_mode_damping(scenario, d)
        assert (rows.loc[rows.damping < z0, "largest RP (1/s)"] > 0).all()
        assert (rows.loc[rows.damping > z0, "largest RP (1/s)"] < 0).all()
    # a damping ratio zeta moves the least stable root (mode 9) left by about zeta * omega_9
    rows = sw[sw.design == "LQG"]
    assert set(rows["least stable mode"]) == {9}
    slope = np.polyfit(rows.damping, rows["largest RP (1/s)"], 1)[0]
    assert slope == pytest.approx(-lab.models(scenario).modes.omega[8], rel=0.02)
    with pytest.raises(ValueError, match="dampings must be"):
        lq.higher_mode_damping_sweep(scenario, [0.001, -0.001])
    with pytest.raises(ValueError, match="designs must be"):
        lq.higher_mode_damping_sweep(scenario, [0.001], designs=("LQX",))


def test_table5_other_reading_leaves_the_unstable_reduced_lqg_blank(scenario):
    other = lq.table5(scenario.replace(table5_r="0.22"))
    lqg = other[other.design == "LQG"]
    assert lqg.model.isna().all() and lqg.note.str.startswith("unstable (mode").all()
    # its LQR column is the book's extra 'R = 0.22 I' design, and the book's main one its extra
    mine = lq.table5(scenario)
    a = other[other.design == "LQR"].sort_values("mode").model.to_numpy()
    b = mine[mine.design == "LQR (R = 0.22 I)"].sort_values("mode").model.to_numpy()
    np.testing.assert_allclose(a, b, rtol=1e-12)
    c = other[other.design == "LQR (R = 3 % rule)"].sort_values("mode").model.to_numpy()
    np.testing.assert_allclose(c, mine[mine.design == "LQR"].sort_values("mode").model, rtol=1e-12)


def test_spillover_figure_draws_each_design_in_its_style(scenario):
    from matplotlib.colors import same_color
    from matplotlib.figure import Figure

    from ssclib import plots, style

    ax = Figure().subplots()
    roots = {d: lq.loop(scenario, d).roots for d in ("LQR", "LQG", "LQG 5-sensor")}
    plots.plot_s_plane_spillover(roots, ax=ax)
    lines = {ln.get_label(): ln for ln in ax.get_lines()}
    for d in roots:
        st = style.design_style(d)
        assert same_color(lines[d].get_color(), st["color"]) and lines[d].get_marker() == st["marker"]
        assert lines[d].get_linestyle() == "None"
    labels = ax.get_legend_handles_labels()[1]
    assert set(roots) <= set(labels) and "unstable half plane" in labels


def test_spillover_classification_sorts_the_unmodelled_modes(scenario):
    """Recomputed from the loops and the paper's Table 4: each class is what its name says."""
    cls = lq.spillover_classification(scenario, 0.05)
    n_r = scenario.n_modelled
    assert list(cls.index) == list(range(n_r + 1, 20)) and cls.attrs["clear"] == 0.05
    pub4 = published.table(4, wide=True)
    rp = np.column_stack([lq.loop(scenario, "LQG").roots.real, pub4["LQG RP"],
                          lq.loop(scenario, "LQG 5-sensor").roots.real, pub4["LQG 5-sensor RP"]])[n_r:]
    np.testing.assert_array_equal(cls.iloc[:, :4].to_numpy(), rp)
    np.testing.assert_array_equal(cls["largest |RP| (1/s)"], np.abs(rp).max(axis=1))
    want = np.where((rp > 0.05).all(axis=1), "clearly unstable",
                    np.where((rp < -0.05).all(axis=1), "clearly stable",
                             np.where((np.abs(rp) <= 0.05).all(axis=1), "near the axis", "mixed")))
    np.testing.assert_array_equal(cls["class"], want)
    # the clearly unstable modes are unstable in the model and in the paper, with both sensor sets
    clearly = set(cls.index[cls["class"] == "clearly unstable"])
    assert clearly and clearly <= set(lq.loop(scenario, "LQG").unstable_modes) & set(
        lq.loop(scenario, "LQG 5-sensor").unstable_modes) & set(paper.value("LQG spillover modes"))
    # a band wider than every real part puts every mode near the axis; a narrow one none
    wide = lq.spillover_classification(scenario, 1.01 * np.abs(rp).max())
    assert (wide["class"] == "near the axis").all()
    assert not (lq.spillover_classification(scenario, 1e-6)["class"] == "near the axis").any()
    for bad in (0.0, -0.05, np.nan):
        with pytest.raises(ValueError, match="clear"):
            lq.spillover_classification(scenario, bad)


def test_modelled_mode_shift_is_the_reduced_designs_own(scenario, models, monkeypatch):
    """Modes 1-6 of the reduced LQG sit at the reduced regulator's roots, not the full one's."""
    from ssclib.core import TIME_UNIT_CS

    sh = lq.modelled_mode_shift(scenario)
    assert list(sh.index) == list(range(1, 7))
    pr = models.reduced_plant
    ev = np.linalg.eigvals(pr.A - pr.B @ lq.regulator(scenario, "reduced").F)
    ev = ev[ev.imag > 0]
    np.testing.assert_allclose(sh["reduced regulator RP (1/s)"], ev[np.argsort(ev.imag)].real / TIME_UNIT_CS,
                               rtol=1e-9)
    np.testing.assert_array_equal(sh["LQG RP, model (1/s)"], lq.loop(scenario, "LQG").roots.real[:6])
    pub4 = published.table(4, wide=True).loc[1:6]
    np.testing.assert_allclose(sh["LQG vs regulator, paper (%)"],
                               100 * _rel(pub4["LQG RP"], pub4["LQG full regulator RP"]), rtol=1e-12)
    # the chapter's claim: within 2 % of the reduced regulator, more than 10 % off the full one
    assert sh["LQG vs reduced regulator (%)"].max() < 2
    assert sh["LQG vs regulator, model (%)"].max() > 10
    # a reduced regulator with a real pole cannot be matched to the modes by frequency
    real = lq.regulator(scenario, "reduced")
    pairs = real.poles[real.poles.imag > 0][1:]  # one pair made two real poles
    fake = type(real)(real.F, real.S, np.concatenate([pairs, pairs.conj(), [-1.0, -2.0]]))
    monkeypatch.setattr(lq, "regulator", lambda *a, **k: fake)
    with pytest.raises(ValueError, match="complex pole pairs"):
        lq.modelled_mode_shift(scenario)


def test_a_design_is_a_member_or_its_label(scenario):
    """``Design.LQG`` and ``"LQG"`` are one design and one cached loop; the loop holds the member."""
    loop = lq.loop(scenario, Design.LQG)
    assert lq.loop(scenario, "LQG") is loop
    assert loop.design is Design.LQG and loop.design.label == "LQG"
    np.testing.assert_array_equal(lq.index(scenario, Design.LQR), lq.index(scenario, "LQR"))
    sw = lq.higher_mode_damping_sweep(scenario, [0.001], designs=(Design.LQG, "LQG 5-sensor"))
    assert list(sw["design"]) == ["LQG", "LQG 5-sensor"] and all(type(d) is str for d in sw["design"])
    assert lq.stabilizing_higher_mode_damping(scenario, Design.LQG) == lq.stabilizing_higher_mode_damping(
        scenario, "LQG")
    with pytest.raises(ValueError, match="design must be one of 'LQR', 'LQG full', 'LQG', 'LQG 5-sensor'"):
        lq.loop(scenario, Design.MFDRF)
