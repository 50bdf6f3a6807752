"""Tests of ssclib.designs.drf (chapter 3): the DRF designs on the lab structure."""

from __future__ import annotations

import numpy as np
import pytest

import ssclib
import ssclib.study.digital
import ssclib.study.drf
from ssclib import control
from ssclib.control.performance import rate_feedback_index
from ssclib.model import paper


@pytest.fixture(scope="module")
def mf(study):
    return study.drf.design("MFDRF")


@pytest.fixture(scope="module")
def lq(study):
    return study.drf.design("LQDRF")


def test_mfdrf_reproduces_table1_and_gamma(study, mf):
    gamma_paper = paper.mfdrf_gamma()
    assert abs(mf.gamma / gamma_paper - 1) < 0.10  # must: within 10 %
    assert np.abs(mf.D - paper.table1("MFDRF")).max() < 0.015
    np.testing.assert_array_equal(mf.D, mf.D.T)
    assert mf.max_violation < 1e-7 and mf.kkt_residual < 1e-5
    assert {"zeta mode 6", "row w5 force"} <= set(mf.active)
    # the better of the two local optima is found by more than one start
    s = study.drf.start_summary()
    assert s["gamma"].min() == pytest.approx(mf.objective, rel=1e-5)
    assert (np.isclose(s["gamma"], s["gamma"].min(), rtol=1e-4)).sum() >= 2


@pytest.mark.parametrize("design", ssclib.study.DRF_DESIGNS)
def test_designs_meet_the_floors_and_stabilise_all_19_modes(study, design):
    d = study.drf.design(design)
    control.check_positive_definite_gain(d.D)
    tr = study.drf.tracking(d.D)
    assert tr.roots.shape == (19,)
    assert np.all(tr.zeta[:6] >= study.scenario.zeta_l * (1 - 1e-6))
    # the guarantee: the ideal structure (no damping in modes 7-19) is stable in every mode
    assert tr.roots.real.max() < 0
    assert tr.eigenvalues.real.max() < 0


def test_lqdrf_interior_design_q_and_path(study, lq):
    assert lq.method == "interior-penalty"
    assert lq.q == pytest.approx((study.scenario.lqdrf_q_lower, study.scenario.lqdrf_q_upper)[0])
    assert len(lq.path) >= 2
    ex = study.drf.variant("LQDRF (exact optimum)")
    assert ex.method == "SLSQP" and ex.kkt_residual < 1e-5
    # the interior point is feasible and above the exact optimum, by less than the SUMT tolerance
    assert ex.objective <= lq.objective <= ex.objective * (1 + study.scenario.lqdrf_sumt.tol)
    # LQDRF gains larger than MFDRF: the largest actuator force ratio and the norm
    mf = study.drf.design("MFDRF")
    assert np.abs(lq.D).sum(1).max() > mf.gamma
    assert np.linalg.norm(lq.D) > np.linalg.norm(mf.D)


@pytest.mark.slow
def test_both_penalty_functions_end_at_the_exact_optimum_with_the_standard_settings(study):
    ex = study.drf.variant("LQDRF (exact optimum)")
    ext = study.drf.extended_design()
    assert ext.method == "interior-penalty" and ext.info["sumt"].penalty == "extended"
    assert all(c.extended == 0 for c in ext.path)  # every cycle minimiser in the 1/g region
    assert ex.objective <= ext.objective <= ex.objective * (1 + study.scenario.lqdrf_sumt.tol)
    cmp = study.drf.penalty_comparison().set_index(["penalty", "point"])
    assert list(cmp.index.get_level_values(0).unique()) == list(ssclib.study.drf.LQDRF_PENALTY_PATHS)
    for pen in ssclib.study.drf.LQDRF_PENALTY_PATHS:
        close, stop = cmp.loc[(pen, "closest to Table 1")], cmp.loc[(pen, "standard stop")]
        # the standard stop is the optimum's gain; the path comes closer to Table 1 earlier,
        # at a larger beta (a point further inside)
        assert stop["beta above optimum %"] <= 100 * study.scenario.lqdrf_sumt.tol
        assert close["max |D - D_Table1|"] < stop["max |D - D_Table1|"]
        assert close["beta above optimum %"] > stop["beta above optimum %"]
        assert close["r"] > stop["r"]
        # the refined closest point is at least as close as every cycle of the coarse path
        coarse = study.drf.barrier_path(decades=ssclib.study.drf.LQDRF_PENALTY_PATHS[pen], penalty=pen).path
        Dp = paper.table1("LQDRF")
        assert close["max |D - D_Table1|"] <= min(np.abs(c.D - Dp).max() for c in coarse) + 1e-12
    # the extended penalty keeps the path further inside: same r, larger beta
    lg = study.drf.barrier_path(decades=ssclib.study.drf.LQDRF_PENALTY_PATHS["log"], penalty="log").path
    xt = study.drf.barrier_path(decades=ssclib.study.drf.LQDRF_PENALTY_PATHS["extended"], penalty="extended").path
    common = {c.r: c.beta for c in lg}
    pairs = [(common[c.r], c.beta) for c in xt if c.r in common]
    assert len(pairs) >= 10 and all(b_ext > b_log for b_log, b_ext in pairs)


def test_table_rows_follow_the_contract(study):
    t1 = study.drf.table1()
    assert set(t1.design) == {"MFDRF", "LQDRF", "LQDRF (exact optimum)"}
    assert set(t1.actuator) == {5, 7, 9} and t1.actuator.dtype.kind == "i"
    assert t1[t1.design == "MFDRF"].paper.notna().all()
    t2 = study.drf.table2()
    assert {"MFDRF", "LQDRF", "MFDRF (published D)", "LQDRF (published D)"} <= set(t2.design)
    pub = paper.table(2)
    for d in ssclib.study.DRF_DESIGNS:
        got = t2[t2.design == f"{d} (published D)"].paper.to_numpy()
        np.testing.assert_array_equal(got, pub[pub.design == d].paper.to_numpy())
    t4 = study.drf.table4()
    assert set(t4.loc[t4["mode"] <= 19, "column"]) >= {"MFDRF RP", "LQDRF RP"}
    assert len(t4[t4.column == "MFDRF RP"]) == 19
    assert (t4.model < 0).all()
    t5 = study.drf.table5()
    assert len(t5[t5.design == "LQDRF"]) == 6 and t5[t5.design == "LQDRF"].paper.notna().all()
    par = study.drf.parameters().set_index("name")
    assert par.loc["MFDRF gamma", "paper"] == pytest.approx(paper.mfdrf_gamma())
    assert par.loc["LQDRF q", "paper"] == pytest.approx(paper.value("LQDRF q"))


def test_table3_comparisons(study, mf):
    t3 = study.drf.table3()
    J = t3.pivot(index="mode", columns="design", values="model")
    # an index of a DRF loop recomputed independently: Lyapunov with Q = I, R = 0.22 I
    m = study.models(study.scenario.higher_mode_damping_table3)
    Jm = rate_feedback_index(m.full, mf.D, np.eye(38), study.scenario.lq_r * np.eye(3), m.x0, 1.0)
    np.testing.assert_allclose(J["MFDRF"].to_numpy(), Jm, rtol=1e-10)
    # the published LQDRF gain beats the published MFDRF gain in modes 1-4 and 6, as in the paper
    for k in (1, 2, 3, 4, 6):
        assert J.loc[k, "LQDRF (published D)"] <= J.loc[k, "MFDRF (published D)"]


def test_bad_names(study):
    with pytest.raises(KeyError):
        study.drf.design("LQG")
    with pytest.raises(KeyError):
        study.drf.variant("LQDRF (n_f = 4)")
