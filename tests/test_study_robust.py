"""The robustness measures of the book's designs (ssclib.study.robust, chapter 8)."""

from __future__ import annotations

import numpy as np
import pytest

from ssclib.study import Design, lq, robust


def test_rate_feedback_and_lqr_have_margins_and_the_reduced_lqg_has_none(scenario):
    for d in ("LQR", "MFDRF", "LQDRF"):
        dm = robust.margins(scenario, d)
        assert dm.stable and 1.0 < dm.multiloop < 2.5, d
        assert np.all(dm.loops >= dm.multiloop - 1e-9)
    lqg = robust.margins(scenario, "LQG")
    assert not lqg.stable and lqg.multiloop == 0.0
    assert robust.margins(scenario, Design.LQG) is lqg  # a member and its label: one result
    # damping the unmodelled modes enough stabilizes it (chapter 2), and it then has a margin
    assert robust.margins(scenario, "LQG", 0.005).multiloop > 0.1


def test_the_input_loop_closes_into_the_chapter_2_loop(scenario):
    loop = robust.input_loop(scenario, "LQG")
    ours = np.sort_complex(np.linalg.eigvals(loop.closed_loop_matrix()))
    ref = np.sort_complex(np.linalg.eigvals(lq.loop(scenario, "LQG").A_cl) / 0.01)
    np.testing.assert_allclose(ours, ref, rtol=1e-8, atol=1e-6)


def test_first_order_prediction_finds_the_spillover_modes(scenario):
    t = robust.mode_by_mode(scenario, "LQG")
    predicted = tuple(t["mode"][t["first-order RP (1/s)"] > 0])
    assert predicted == lq.loop(scenario, "LQG").unstable_modes
    # rate feedback moves every unmodelled mode left (M is positive real)
    assert (robust.mode_by_mode(scenario, "MFDRF")["first-order RP (1/s)"] < 0).all()


def test_small_gain_needs_damping_and_passivity_needs_colocation(scenario):
    assert not robust.small_gain(scenario, "LQG", 0.001).certified
    assert not robust.small_gain(scenario, "MFDRF", 0.0).certified  # undamped modes: infinite peaks
    assert robust.small_gain(scenario, "MFDRF", 0.02).certified
    assert robust.passivity(scenario).passive
    assert not robust.passivity(scenario, ("w3", "w5", "w7")).passive


def test_sampled_loops_with_the_delay(scenario):
    dm = robust.sampled_margins(scenario, "MFDRF", None, 0.001)
    assert dm.stable and 0.0 < dm.multiloop < 1.0
    assert not robust.sampled_margins(scenario, "LQG", None, 0.001).stable
    with pytest.raises(ValueError, match="design"):
        robust.sampled_loop(scenario, "LQR")


def test_a_highlighted_table_is_the_same_html_on_every_run():
    import pandas as pd

    from ssclib.notebook import show

    df = pd.DataFrame({"mode": [1, 2], "RP (1/s)": [-1.0, 0.5]})
    a, b = (show(df, highlight={"RP (1/s)": lambda v: v > 0})._repr_html_() for _ in range(2))
    assert a == b and "font-weight: bold" in a
    other = show(df.assign(mode=[3, 4]), highlight={"RP (1/s)": lambda v: v > 0})._repr_html_()
    assert other.split("#T_")[1][:8] != a.split("#T_")[1][:8]


def test_the_shipped_tuned_designs_have_their_stored_norms(scenario):
    from ssclib.robust import hinfnorm
    from ssclib.study import robust_designs as rd

    t = robust.load_tuned()
    A, B1, B2, C1, C2, D11, D12, D21 = rd.rate_gain_plant(scenario)
    D = t["rate"]["D"]
    assert np.allclose(D, D.T) and np.linalg.eigvalsh(D).min() > 0
    h = hinfnorm(A - B2 @ D @ C2, B1, C1, D11)
    assert h.norm == pytest.approx(t["rate"]["hinf"], rel=1e-6)
    wr = rd.robust_weight_rule(scenario, t["settings"].robust_zeta)
    assert wr == pytest.approx(t["robust_weight"], rel=1e-9)
    hb = hinfnorm(*rd.order_closed_loop(rd.order_plant(scenario, wr), t["order"]))
    assert hb.norm == pytest.approx(t["order"]["hinf"], rel=1e-6)
    # the tuned rate gain beats MFDRF on the objective it was tuned for, with 19 stable modes
    assert robust.performance(scenario, "H∞ rate gain") < 0.5 * robust.performance(scenario, "MFDRF")
    assert robust.input_loop(scenario, "H∞ 12-state").is_stable


def test_the_performance_index_is_about_the_amplification_of_the_least_damped_mode(scenario):
    z = robust.tracking(scenario, "MFDRF").zeta[:6]
    assert robust.performance(scenario, "MFDRF") == pytest.approx(1 / (2 * z.min()), rel=0.5)
    assert robust.performance(scenario, "LQG") == np.inf


def test_the_chapter_table_is_tidy_and_complete(scenario):
    from ssclib.study.robust import ALL_DESIGNS, robust_table, robust_wide

    t = robust_table(scenario)
    assert list(t.columns) == ["design", "quantity", "paper", "model"]
    assert set(t.design) == set(ALL_DESIGNS) and t.paper.isna().all()
    w = robust_wide(t)
    assert w.loc["stable, 7-19 undamped", "LQG"] == "no"
    assert w.loc["stable with delay, 0.001", "MFDRF"] == "yes"
    assert w.loc["small gain passes, 0.001", "LQR"] == "–"


@pytest.mark.slow
def test_retuning_reaches_the_shipped_designs(scenario):
    from ssclib.study import robust_designs as rd

    t = robust.load_tuned()
    res = rd.tune(scenario, t["settings"], n_jobs=2)
    assert res[robust.TUNED_DESIGNS[0]].hinf == pytest.approx(t["rate"]["hinf"], rel=0.01)
    assert res[robust.TUNED_DESIGNS[1]].hinf == pytest.approx(t["order"]["hinf"], rel=0.01)
