"""Tests of ssclib.study.drf (chapter 3): the DRF designs on the lab structure, as functions of the
scenario."""

from __future__ import annotations

import numpy as np
import pytest

from ssclib import laws
from ssclib.study import DRF_DESIGNS, Design, LQDRFVariant, drf, lab, published
from ssclib.laws.performance import rate_feedback_index
from ssclib.model import paper


@pytest.fixture(scope="module")
def mf(scenario):
    return drf.design(scenario, "MFDRF")


@pytest.fixture(scope="module")
def lq(scenario):
    return drf.design(scenario, "LQDRF")


def test_mfdrf_reproduces_table1_and_gamma(scenario, mf):
    gamma_paper = paper.mfdrf_gamma()
    assert abs(mf.gamma / gamma_paper - 1) < 0.10  # must: within 10 %
    assert np.abs(mf.D - paper.table1("MFDRF")).max() < 0.015
    np.testing.assert_array_equal(mf.D, mf.D.T)
    assert mf.max_violation < 1e-7 and mf.kkt_residual < 1e-5
    assert {"zeta mode 6", "row w5 force"} <= set(mf.active)
    # the better of the two local optima is found by more than one start
    s = drf.start_summary(scenario)
    assert s["gamma"].min() == pytest.approx(mf.objective, rel=1e-5)
    assert (np.isclose(s["gamma"], s["gamma"].min(), rtol=1e-4)).sum() >= 2


@pytest.mark.parametrize("design", DRF_DESIGNS)
def test_designs_meet_the_floors_and_stabilise_all_19_modes(scenario, design):
    d = drf.design(scenario, design)
    laws.check_positive_definite_gain(d.D)
    tr = drf.tracking(scenario, d.D)
    assert tr.roots.shape == (19,)
    assert np.all(tr.zeta[:6] >= scenario.zeta_l * (1 - 1e-6))
    # the guarantee: the ideal structure (no damping in modes 7-19) is stable in every mode
    assert tr.roots.real.max() < 0
    assert tr.eigenvalues.real.max() < 0


def test_lqdrf_interior_design_q_and_path(scenario, lq):
    assert lq.method == "interior-penalty"
    assert lq.q == pytest.approx((scenario.lqdrf_q_lower, scenario.lqdrf_q_upper)[0])
    assert len(lq.path) >= 2
    ex = drf.variant(scenario, "LQDRF (exact optimum)")
    assert ex.method == "SLSQP" and ex.kkt_residual < 1e-5
    # the interior point is feasible and above the exact optimum, by less than the SUMT tolerance
    assert ex.objective <= lq.objective <= ex.objective * (1 + scenario.lqdrf_sumt.tol)
    # LQDRF gains larger than MFDRF: the largest actuator force ratio and the norm
    mf = drf.design(scenario, "MFDRF")
    assert np.abs(lq.D).sum(1).max() > mf.gamma
    assert np.linalg.norm(lq.D) > np.linalg.norm(mf.D)


@pytest.mark.slow
def test_both_penalty_functions_end_at_the_exact_optimum_with_the_standard_settings(scenario):
    ex = drf.variant(scenario, "LQDRF (exact optimum)")
    ext = drf.extended_design(scenario)
    assert ext.method == "interior-penalty" and ext.info["sumt"].penalty == "extended"
    assert all(c.extended == 0 for c in ext.path)  # every cycle minimiser in the 1/g region
    assert ex.objective <= ext.objective <= ex.objective * (1 + scenario.lqdrf_sumt.tol)
    cmp = drf.penalty_comparison(scenario).set_index(["penalty", "point"])
    assert list(cmp.index.get_level_values(0).unique()) == list(drf.LQDRF_PENALTY_PATHS)
    Dp = paper.table1("LQDRF")
    for pen in drf.LQDRF_PENALTY_PATHS:
        close, stop = cmp.loc[(pen, "closest to Table 1")], cmp.loc[(pen, "standard stop")]
        # the standard stop is the optimum's gain; the path comes closer to Table 1 earlier,
        # at a larger beta (a point further inside)
        assert stop["beta above optimum %"] <= 100 * scenario.lqdrf_sumt.tol
        assert close["max |D - D_Table1|"] < stop["max |D - D_Table1|"]
        assert close["beta above optimum %"] > stop["beta above optimum %"]
        assert close["r"] > stop["r"]
        # the closest point is the nearest cycle of the drawn path, and a refinement between its
        # neighbours is at least as close
        path = drf.barrier_path(scenario, pen).path
        assert close["max |D - D_Table1|"] == pytest.approx(min(np.abs(c.D - Dp).max() for c in path), abs=1e-15)
    refined = drf.path_closest_to_table1(scenario, "log", step=0.1)
    assert drf.gain_distance(refined.D) <= cmp.loc[("log", "closest to Table 1"), "max |D - D_Table1|"] + 1e-12
    # the extended penalty keeps the path further inside: same r, larger beta
    lg = drf.barrier_path(scenario, "log").path
    xt = drf.barrier_path(scenario, "extended").path
    common = {c.r: c.beta for c in lg}
    pairs = [(common[c.r], c.beta) for c in xt if c.r in common]
    assert len(pairs) == len(xt) >= 3 and all(b_ext > b_log for b_log, b_ext in pairs)
    # and it approaches the optimum more slowly: as sqrt(r) against r
    best = drf.variant(scenario, "LQDRF (exact optimum)").objective

    def slope(cycles):
        return np.polyfit(np.log([c.r for c in cycles]), np.log([c.beta / best - 1 for c in cycles]), 1)[0]

    assert 0.8 < slope(lg) < 1.2 and 0.3 < slope(xt) < 0.7


def test_path_grid_contains_the_standard_schedule_and_reproduces_the_design(scenario, lq):
    per_cycle, cycles = drf.LQDRF_PENALTY_PATHS["log"]
    r = np.array(drf.path_r_values(scenario, per_cycle, cycles))
    assert r.size == per_cycle * (cycles - 1) + 1 and np.all(np.diff(r) < 0)
    n_con = len(drf.modes(scenario)) + 1 + scenario.lqdrf_n_f
    np.testing.assert_allclose(r[::per_cycle], scenario.lqdrf_sumt.schedule(n_con)[:cycles], rtol=1e-14)
    # the design's own cycles are the path's points at the same r (the minimiser depends on r only)
    agree = drf.path_schedule_agreement(scenario)
    assert agree["gain"] < 1e-5 and agree["beta"] < 1e-6 and agree["zeta"] < 1e-4
    # so the stopping rule read off the path stops where the design stopped
    stop = drf.stopping_sensitivity(scenario, tols=(scenario.lqdrf_sumt.tol,)).iloc[0]
    assert stop["cycle"] == len(lq.path) and stop["r"] == pytest.approx(lq.info["r"], rel=1e-12)
    assert stop["beta"] == pytest.approx(lq.objective, rel=1e-6)
    with pytest.raises(ValueError, match="per_cycle"):
        drf.path_r_values(scenario, 0)
    with pytest.raises(ValueError, match="penalty"):
        drf.barrier_path(scenario, "quadratic")


def test_start_optima_group_every_feasible_start(scenario, mf):
    s = drf.start_summary(scenario)
    opt = drf.start_optima(scenario)
    assert opt["starts"].sum() == s["feasible"].sum() == len(mf.starts) - mf.info["failed_starts"]
    assert opt["gamma"].is_monotonic_increasing
    assert opt["gamma"].iloc[0] == pytest.approx(mf.objective, rel=1e-4)
    named = sorted(int(k) for ks in opt["start numbers"] for k in ks.split(", "))
    assert named == sorted(s.loc[s.feasible, "start"].tolist())
    assert len(opt) >= 2  # the better optimum and at least one other


def test_evidence_and_active_constraints(scenario, mf):
    ev = drf.evidence(scenario, "MFDRF").set_index("check")["result"]
    assert ev["largest constraint violation"].startswith("below") and ev["KKT residual"].startswith("below")
    assert ev["sampled neighbourhood"].endswith("none better")
    act = drf.active_constraints(scenario, "MFDRF")
    assert tuple(act["constraint"]) == mf.active and (act["multiplier"] >= 0).all()
    assert drf.active_text(scenario, "MFDRF").startswith("the damping floors of modes ")
    assert drf.constraint_text(("force", "w7")) == "force bound of the actuator at grid point 7"
    assert drf.constraint_text(("index", 5)) == "index of mode 6 equal to β"
    with pytest.raises(ValueError, match="unknown constraint kind"):
        drf.constraint_text(("row", "w7"))
    # every constraint has its kind, the damping floors with their mode numbers
    assert set(mf.constraint_kinds) == set(mf.constraints)
    assert [k for c, (kind, k) in mf.constraint_kinds.items() if kind == "damping"] == [m + 1 for m in mf.modes]
    ip = drf.evidence(scenario, "LQDRF").set_index("check")["result"]  # the interior point has no active set
    assert "perturbed KKT residual" in ip.index and "KKT residual" not in ip.index
    assert drf.active_text(scenario, "LQDRF") == "q at its lower bound"


def test_comparison_tables_carry_the_paper_and_model_columns(scenario):
    t2 = drf.comparison(scenario, 2)
    assert list(t2.columns) == ["mode"] + list(drf.COMPARISON_COLUMNS)
    np.testing.assert_array_equal(t2["MFDRF paper"], published.table(2, wide=True)["MFDRF"].to_numpy())
    tidy = drf.table2(scenario)
    np.testing.assert_array_equal(t2["LQDRF, Table 1 D"], tidy[tidy.design == "LQDRF (published D)"].model)
    t4 = drf.comparison(scenario, 4, exact=False)
    assert len(t4) == 19 and "LQDRF exact optimum" not in t4.columns
    t5 = drf.comparison(scenario, 5)
    assert not any(c.startswith("MFDRF") for c in t5.columns)
    assert any(c.startswith("LQDRF model, R = ") for c in t5.columns)
    with pytest.raises(ValueError, match="table_no"):
        drf.comparison(scenario, 1)
    with pytest.raises(ValueError, match="'paper' or 'model'"):
        drf.paper_and_model(tidy, "design", {"x": ("MFDRF", "both")})
    with pytest.raises(KeyError, match="no rows"):
        drf.paper_and_model(tidy, "design", {"x": ("LQG", "model")})


def test_stability_and_root_tables(scenario):
    st = drf.stability_table(scenario)
    assert st["stable"].all() and (st["largest real part"] < 0).all()
    assert set(st["gain"]) >= {"MFDRF", "LQDRF", "MFDRF (Table 1 gain)", "LQDRF (Table 1 gain)"}
    err = drf.root_errors(scenario).set_index("gain")
    assert err["stable"].all()
    assert err.loc["MFDRF", "largest 1-6"] < 5.0  # the MFDRF roots of modes 1-6 within a few per cent


def test_exact_gradients_agree_with_finite_differences(scenario):
    g = drf.gradient_check(scenario, repeat=1)
    assert len(g) == 2 and (g["difference"] < 1e-5).all()
    assert (g["evaluations"] == 2 * len(drf.entries(scenario))).all()


def test_nf_checks_are_kkt_points_and_below_the_interior_designs(scenario):
    nf = drf.nf_sensitivity(scenario)
    assert sorted(set(nf.n_f)) == sorted((scenario.lqdrf_n_f,) + scenario.lqdrf_n_f_checks)
    for n_f in scenario.lqdrf_n_f_checks:
        ex = drf.variant(scenario, LQDRFVariant(n_f, exact=True))
        ip = drf.variant(scenario, LQDRFVariant(n_f))
        assert ex.kkt_residual < 1e-5 and ex.max_violation < 1e-9
        assert ex.objective <= ip.objective <= ex.objective * (1 + scenario.lqdrf_sumt.tol)
    only = drf.nf_sensitivity(scenario, ["exact optimum"], n_f_values=[3])
    assert list(only.n_f) == [3] and list(only.method) == ["exact optimum"]
    with pytest.raises(ValueError, match="methods"):
        drf.nf_sensitivity(scenario, "exact optimum")
    with pytest.raises(ValueError, match="n_f_values"):
        drf.nf_sensitivity(scenario, n_f_values=[4])


def test_settings_and_entries(scenario):
    t = drf.settings(scenario)
    assert tuple(t["name"]) == drf.SETTINGS and set(t["source"]) <= {"paper", "choice"}
    assert t.set_index("name").loc["lqdrf_sumt", "value"].startswith("log penalty")
    assert drf.entries(scenario) == ("d55", "d57", "d59", "d77", "d79", "d99")
    D = np.arange(9.0).reshape(3, 3)
    np.testing.assert_array_equal(drf.free_entries(D), [0, 1, 2, 4, 5, 8])


def test_table_rows_follow_the_contract(scenario):
    t1 = drf.table1(scenario)
    assert set(t1.design) == {"MFDRF", "LQDRF", "LQDRF (exact optimum)"}
    assert set(t1.actuator) == {5, 7, 9} and t1.actuator.dtype.kind == "i"
    assert t1[t1.design == "MFDRF"].paper.notna().all()
    t2 = drf.table2(scenario)
    assert {"MFDRF", "LQDRF", "MFDRF (published D)", "LQDRF (published D)"} <= set(t2.design)
    pub = published.table(2)
    for d in DRF_DESIGNS:
        got = t2[t2.design == f"{d} (published D)"].paper.to_numpy()
        np.testing.assert_array_equal(got, pub[pub.design == d].paper.to_numpy())
    t4 = drf.table4(scenario)
    assert set(t4.loc[t4["mode"] <= 19, "column"]) >= {"MFDRF RP", "LQDRF RP"}
    assert len(t4[t4.column == "MFDRF RP"]) == 19
    assert (t4.model < 0).all()
    t5 = drf.table5(scenario)
    assert len(t5[t5.design == "LQDRF"]) == 6 and t5[t5.design == "LQDRF"].paper.notna().all()
    par = drf.parameters(scenario).set_index("name")
    assert par.loc["MFDRF gamma", "paper"] == pytest.approx(paper.mfdrf_gamma())
    assert par.loc["LQDRF q", "paper"] == pytest.approx(paper.value("LQDRF q"))


def test_table3_comparisons(scenario, mf):
    t3 = drf.table3(scenario)
    J = t3.pivot(index="mode", columns="design", values="model")
    # an index of a DRF loop recomputed independently: Lyapunov with Q = I, R = 0.22 I
    m = lab.models(scenario, scenario.higher_mode_damping_table3)
    Jm = rate_feedback_index(m.full, mf.D, np.eye(38), scenario.lq_r * np.eye(3), m.x0, 1.0)
    np.testing.assert_allclose(J["MFDRF"].to_numpy(), Jm, rtol=1e-10)
    # the published LQDRF gain beats the published MFDRF gain in modes 1-4 and 6, as in the paper
    for k in (1, 2, 3, 4, 6):
        assert J.loc[k, "LQDRF (published D)"] <= J.loc[k, "MFDRF (published D)"]


def test_variants_are_named_by_lqdrf_variant_or_its_label(scenario):
    vs = drf.variants(scenario)
    assert all(isinstance(v, LQDRFVariant) for v in vs)
    checks = scenario.lqdrf_n_f_checks
    assert tuple(v.label for v in vs) == (
        "LQDRF (exact optimum)", *(f"LQDRF (n_f = {k})" for k in checks),
        *(f"LQDRF (exact optimum, n_f = {k})" for k in checks))
    for v in vs:  # a variant and its label are one design, computed once
        assert drf.variant(scenario, v.label) is drf.variant(scenario, v)
    # the designs themselves: a member, its label or the plain variant
    assert drf.variant(scenario, Design.LQDRF) is drf.design(scenario, "LQDRF")
    assert drf.variant(scenario, LQDRFVariant()) is drf.design(scenario, Design.LQDRF)
    assert drf.variant(scenario, "MFDRF") is drf.design(scenario, Design.MFDRF)
    np.testing.assert_array_equal(drf.gain(scenario, Design.MFDRF), drf.gain(scenario, "MFDRF"))
    assert list(drf.gains(scenario)) == ["MFDRF", "LQDRF", "LQDRF (exact optimum)", "MFDRF (published D)",
                                         "LQDRF (published D)"]
    assert all(type(k) is str for k in drf.gains(scenario))  # labels, as the tables show them


def test_bad_names(scenario):
    with pytest.raises(KeyError):
        drf.design(scenario, "LQG")
    with pytest.raises(KeyError, match="MFDRF"):
        drf.design(scenario, Design.LQG)
    with pytest.raises(KeyError):
        drf.variant(scenario, "LQDRF (n_f = 4)")
    with pytest.raises(KeyError, match="LQDRF \\(n_f = 3\\)"):
        drf.variant(scenario, LQDRFVariant(4))
    with pytest.raises(KeyError, match="DRF variants"):
        drf.variant(scenario, LQDRFVariant(scenario.lqdrf_n_f))  # the design's n_f is LQDRFVariant()
    with pytest.raises(KeyError, match="DRF variants"):
        drf.variant(scenario, 3)
