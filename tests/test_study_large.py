"""Chapter 6's study layer: the refined lab beam and the three designs on any structure."""

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pandas as pd
import pytest

from ssclib import plots
from ssclib.model import grid
from ssclib import study
from ssclib.study import large, large_rules, refinement


@pytest.fixture(scope="module")
def example():
    return grid.example_grid()


@pytest.fixture(scope="module")
def example_designs(example):
    settings = large_rules.LargeSettings(zeta=0.005, k_design=20, n_scan=60, n_starts=2)
    return large.large_designs(example, list(example.info["ports"].values()), settings)


def test_refinement_of_one_is_the_books_model(scenario):
    """n_sub = 1 is the paper's 19-DOF model: the LQG spillover of chapter 2 and the MFDRF optimum
    of chapter 3, now by the modal path."""
    row = refinement.refinement(scenario, n_subs=(1,)).iloc[0]
    assert row["dof"] == 19
    assert row["LQG unstable modes"] == study.lq.loop(scenario, "LQG").unstable_modes
    assert row["MFDRF gamma"] == pytest.approx(study.drf.design(scenario, "MFDRF").objective, rel=1e-6)
    np.testing.assert_allclose([row[f"f{i}"] for i in range(1, 7)], study.lab.models(scenario, 0.0).modes.hz[:6],
                               rtol=1e-12)
    assert row["MFDRF unstable"] == 0


def test_refined_scenario_refines_only_the_structure(scenario):
    fine = refinement.refined_scenario(scenario, 2)
    assert study.lab.structure(fine).n == 2 * (8 * 2 + 1) + 1
    assert fine.kalman_alpha == pytest.approx(study.lq.kalman_alpha(scenario))
    with pytest.raises(ValueError, match="n_sub"):
        refinement.refined_scenario(scenario, 0)
    with pytest.raises(TypeError, match="n_sub"):
        refinement.refined_scenario(scenario, 1.5)


def test_lab_modal_plant_with_all_modes_has_the_dense_roots(scenario):
    mp = refinement.lab_modal_plant(scenario)
    dense = np.linalg.eigvals(study.lab.models(scenario, 0.0).full.A)
    modal = np.linalg.eigvals(mp.plant.A)
    for part in (np.real, np.imag):  # the same spectrum: each part sorted alike
        np.testing.assert_allclose(np.sort(part(modal)), np.sort(part(dense)), rtol=1e-9, atol=1e-12)
    assert mp.n_residual == 0


def test_large_designs_meet_their_floors_and_the_guarantee(example_designs):
    t = example_designs.table().set_index("design")
    floor = example_designs.settings.zeta_floor
    for d in ("MFDRF", "LQDRF"):
        assert t.loc[d, "controlled zeta min"] >= floor - 1e-6
        assert t.loc[d, "guarantee"] == "yes"
        assert t.loc[d, "unstable"] == 0
        assert np.all(np.linalg.eigvalsh(0.5 * (example_designs.gain(d) + example_designs.gain(d).T)) > 0)
    assert t.loc["LQG", "controlled zeta min"] == pytest.approx(floor, abs=2e-3)
    assert t.loc["open loop", "controlled zeta min"] == pytest.approx(0.005, rel=1e-9)
    assert list(t.index) == ["open loop", *large.LARGE_DESIGNS]


def test_rescan_with_the_same_damping_gives_the_same_scans(example, example_designs):
    again = example_designs.rescan(example, example_designs.settings.zeta)
    for d, s in example_designs.scans.items():
        np.testing.assert_allclose(again[d].roots, s.roots, rtol=1e-10)
    zero = example_designs.rescan(example, 0.0)
    assert np.all(zero["open loop"].zeta[example_designs.settings.n_controlled:] < 1e-9)


def test_settings_are_checked():
    with pytest.raises(ValueError, match="zeta_floor"):
        large_rules.LargeSettings(zeta_floor=0.0)
    with pytest.raises(ValueError, match="k_design"):
        large_rules.LargeSettings(n_controlled=6, k_design=4)
    with pytest.raises(TypeError, match="n_scan"):
        large_rules.LargeSettings(n_scan=2.5)
    with pytest.raises(ValueError, match="zeta_unmodelled"):
        large_rules.LargeSettings(zeta_unmodelled=-0.1)
    np.testing.assert_array_equal(large_rules.LargeSettings(zeta=0.01, zeta_unmodelled=0.0, n_controlled=2).damping(4),
                                  [0.01, 0.01, 0.0, 0.0])


def test_large_designs_refuse_bad_input(example):
    with pytest.raises(KeyError):
        large.large_designs(example, ["no such dof"])
    with pytest.raises(ValueError, match="n_scan"):
        large.large_designs(example, list(example.info["ports"].values()), large_rules.LargeSettings(n_scan=400))
    with pytest.raises(TypeError, match="LargeSettings"):
        large.large_designs(example, list(example.info["ports"].values()), {"n_scan": 10})


def test_benchmark_facts_read_the_nearest_sizes():
    bench = pd.DataFrame({"dof": [2100, 2100, 9900, 99000, 99000], "seconds": [0.01, 5.0, 10.0, 40.0, 1.0],
                          "stage": ["eval_modal", "eval_dense", "mfdrf", "mfdrf", "modes"],
                          "peak_mib": [1, 2, 3, 900, 950]})
    f = large.benchmark_facts(bench)
    assert f["eval_dense"] / f["eval_modal"] == pytest.approx(500)
    assert f["growth"] == pytest.approx(4.0)
    assert f["peak100k"] == 950
    with pytest.raises(KeyError, match="mfdrf"):
        large.benchmark_facts(bench[bench["stage"] != "mfdrf"])


def test_stored_benchmark_has_every_stage():
    bench = large.stored_benchmark()
    assert {"dof", "stage", "seconds", "peak_mib"} <= set(bench.columns)
    assert {"mfdrf", "eval_modal", "eval_dense"} <= set(bench["stage"])
    assert large.benchmark_facts(bench)["eval_dense"] > 0


def test_plots_of_chapter_6(example_designs):
    ax = plots.plot_spillover_damping(example_designs.scans, example_designs.settings.n_controlled)
    assert ax.get_xlabel() == "open-loop frequency (Hz)" and len(ax.get_lines()) >= 4
    bench = pd.DataFrame({"dof": [100, 1000, 100, 1000], "stage": ["a", "a", "b", "b"], "seconds": [1, 10, 2, 20]})
    ax = plots.plot_scaling(bench)
    assert ax.get_ylabel() == "time (s)"
    with pytest.raises(KeyError, match="stage"):
        plots.plot_scaling(bench, stages=["c"])
    with pytest.raises(KeyError):
        plots.plot_refinement(pd.DataFrame({"dof": [1]}))


# -- designs on any structure: reach of the pairs, stated rules, explanations ---------------------
def _two_chains(n=10, ratio=1.7):
    """Two grounded chains that do not touch: pairs on chain a cannot reach chain b's modes."""
    from ssclib.core import Structure

    K1 = 2 * np.eye(n) - np.eye(n, k=1) - np.eye(n, k=-1)
    K = np.block([[K1, np.zeros((n, n))], [np.zeros((n, n)), ratio * K1]])
    return Structure(np.eye(2 * n), K, tuple(f"a{i}" for i in range(n)) + tuple(f"b{i}" for i in range(n)))


_SMALL = dict(n_controlled=4, k_design=8, n_scan=12, n_starts=1, local_samples=20, time_unit=1.0)


def test_modes_out_of_reach_are_left_out_and_said_so():
    s = _two_chains()
    st = large_rules.LargeSettings(zeta_unmodelled=0.0, **_SMALL)
    d = large.large_designs(s, ["a9", "a6"], st)
    out = d.reach.loc[d.reach["reached"] == "no", "mode"].tolist()
    assert out and all(d.reach["participation"].iloc[j - 1] < 1e-12 for j in out)
    assert d.floors["MFDRF"] == d.floors["LQDRF"] == d.floors["LQG"] == tuple(
        m for m in range(1, 5) if m not in out)
    assert any("out of reach" in n and f"mode {out[0]}" in n for n in d.notes)
    assert any(n.startswith("LQDRF:") and "left out of its index" in n for n in d.notes)
    for k in ("MFDRF", "LQDRF"):
        des = d.mfdrf if k == "MFDRF" else d.lqdrf
        assert np.all(des.zeta >= st.zeta_floor - 1e-6)
    assert d.lqg.n_reduced == 4 - len(out)
    assert "lowest 12 modes scanned" in d.report()


def test_no_reached_mode_stops_with_the_participation():
    s = _two_chains()
    with pytest.raises(large_rules.DesignTargetError, match="no controlled mode is within reach") as err:
        large.large_designs(s, "a0", large_rules.LargeSettings(reach_tol=0.999, **_SMALL))
    assert err.value.design == "pairs" and err.value.reach is not None and len(str(err.value)) < 600


def test_unreachable_target_kept_stops_the_lqg_rule_with_an_explanation():
    s = _two_chains()
    with pytest.raises(large_rules.DesignTargetError, match="LQG: the control-weight rule") as err:
        large.large_designs(s, ["a9"], large_rules.LargeSettings(reach_tol=0.0, **_SMALL))
    assert "participation 0.0e+00" in str(err.value) and err.value.modes


def test_drf_without_a_feasible_gain_drops_the_violated_floor_or_stops():
    s = _two_chains()
    st = large_rules.LargeSettings(reach_tol=0.0, max_dropped=2, **_SMALL)
    modes = s.modes().lowest(st.scan_basis)
    dm = large.large_modal_plant(s, modes, ["a9"], st, st.k_design)
    reach = large_rules.pair_reach(s, modes, ["a9"], st.n_controlled, st.reach_tol)
    out = [j for j in range(4) if reach["participation"].iloc[j] < 1e-12]
    notes = []
    d = large_rules.with_drops("MFDRF", lambda fl: large.large_mfdrf(dm, st, fl), list(range(4)), reach, st, notes)
    assert set(d.modes).isdisjoint(out) and len(notes) == len(out)
    assert all("was dropped" in n for n in notes)
    with pytest.raises(large_rules.DesignTargetError, match="MFDRF: no feasible gain.*least reached"):
        large_rules.with_drops("MFDRF", lambda fl: large.large_mfdrf(dm, st, fl), list(range(4)), reach,
                          large_rules.LargeSettings(reach_tol=0.0, max_dropped=0, **_SMALL), [])


def test_brackets_are_settings_and_widen_geometrically(example):
    ports = list(example.info["ports"].values())
    base = dict(zeta=0.005, k_design=12, n_scan=20, n_starts=1, local_samples=20)
    d = large.large_designs(example, ports, large_rules.LargeSettings(lq_r_bounds=(1e-3, 1e-1), alpha_bracket=(2.0, 3.0),
                                                                      **base))
    assert any("control weight" in n and "widened" in n for n in d.notes)
    assert any("alpha shift" in n and "widened" in n for n in d.notes)
    with pytest.raises(large_rules.DesignTargetError, match="control-weight rule"):
        large.large_designs(example, ports, large_rules.LargeSettings(lq_r_bounds=(1e-3, 1e-1), lq_r_widen_to=None, **base))
    with pytest.raises(ValueError, match="lq_r_widen_to"):
        large_rules.LargeSettings(lq_r_bounds=(1e-4, 1e4), lq_r_widen_to=(1e-2, 1e8))
    with pytest.raises(ValueError, match="alpha_bracket"):
        large_rules.LargeSettings(alpha_bracket=(1.0, 0.1))
    o = large_rules.LargeSettings(maxiter=50, time_budget=5.0, tol=1e-10).drf_options()
    assert (o.maxiter, o.time_budget, o.tol, o.accept_unpolished) == (50, 5.0, 1e-10, True)
    assert large_rules.LargeSettings(active_tol=1e-5).drf_options().active_tol == 1e-5
    with pytest.raises(ValueError, match="active_tol"):
        large_rules.LargeSettings(active_tol=0.0)


def test_the_shift_of_the_modes_is_passed_through(example):
    seen = []

    class Wrapped:
        M, K, dof_labels, info = example.M, example.K, example.dof_labels, example.info

        def index(self, labels):
            return example.index(labels)

        def lowest_modes(self, k, sigma=None):
            seen.append(sigma)
            return example.lowest_modes(k, sigma=sigma)

    st = large_rules.LargeSettings(zeta=0.005, k_design=12, n_scan=20, n_starts=1, local_samples=20, sigma=-1e-3)
    large.large_designs(Wrapped(), list(example.info["ports"].values()), st)
    assert seen == [-1e-3]


def test_a_single_label_is_one_pair_and_unknown_labels_are_summarized(example):
    st = large_rules.LargeSettings(zeta=0.005, n_controlled=2, k_design=8, n_scan=12, n_starts=1, local_samples=20)
    d = large.large_designs(example, "w0_0", st)
    assert d.actuators == ("w0_0",)
    with pytest.raises(KeyError) as err:
        large.large_designs(example, ["w0_0", "w0_00"], st)
    assert "300 labels" in str(err.value) and "'w0_0'" in str(err.value) and len(str(err.value)) < 300
    with pytest.raises(TypeError, match="actuators"):
        large.large_designs(example, 5, st)


def test_a_failed_polish_is_accepted_with_its_evidence_and_said_so(example, monkeypatch):
    from scipy.optimize import OptimizeResult

    from ssclib.optim import multistart

    real = multistart.solve_local

    def polish_fails(problem, z0, gradient, method, tol, maxiter):
        if tol < 1e-9:  # the tight polish
            return np.asarray(z0, float), OptimizeResult(x=z0, success=False, status=8, nit=1,
                                                         message="Positive directional derivative for linesearch")
        return real(problem, z0, gradient, method, tol, maxiter)

    monkeypatch.setattr(multistart, "solve_local", polish_fails)
    ports = list(example.info["ports"].values())
    st = large_rules.LargeSettings(zeta=0.005, k_design=12, n_scan=20, n_starts=2, local_samples=20, feas_tol=1e-4)
    d = large.large_designs(example, ports, st)
    for des in (d.mfdrf, d.lqdrf):
        assert des.info["polish"].startswith("not polished") and "Positive directional" in des.info["polish"]
        assert "KKT residual" in des.fallback_summary() and np.isfinite(des.kkt_residual)
    assert any(n.startswith("MFDRF: not polished") for n in d.notes)
    dm = large.large_modal_plant(example, d.modes, ports, st, st.k_design)
    from ssclib.optim.multistart import OptimizationError
    with pytest.raises(OptimizationError, match="polishing"):
        large.large_mfdrf(dm, large_rules.LargeSettings(zeta=0.005, k_design=12, n_scan=20, n_starts=2,
                                                        accept_unpolished=False))


def test_a_time_budget_skips_the_remaining_starts(example):
    ports = list(example.info["ports"].values())
    st = large_rules.LargeSettings(zeta=0.005, k_design=12, n_scan=20, n_starts=3, local_samples=20, time_budget=1e-6)
    m = example.lowest_modes(st.scan_basis)
    d = large.large_mfdrf(large.large_modal_plant(example, m, ports, st, st.k_design), st)
    assert "2 start(s) skipped" in d.info["polish"]
    assert sum(s["message"].startswith("not screened") for s in d.starts) == 2


def test_table_and_scans_say_what_they_cover(example_designs):
    t = example_designs.table()
    assert t.attrs["coverage"].startswith("the lowest 60 modes scanned (")
    s = example_designs.scans["LQG"]
    assert "of the lowest 60 modes scanned" in s.summary() and "not scanned" in s.summary()
    assert s.n_basis == example_designs.settings.scan_basis and s.n_residual == 6
    assert t.set_index("design").loc["LQG", "max real part"] == pytest.approx(s.roots.real.max())


def test_a_floor_beyond_what_rate_feedback_gives_is_dropped_by_the_ray_probe():
    """One dashpot at the end of a chain gives each mode at most about 6 % damping: a 10 % floor
    cannot be met; the probe says so and the rule drops the floor it names."""
    from ssclib.core import Structure

    n = 10
    K = 2 * np.eye(n) - np.eye(n, k=1) - np.eye(n, k=-1)
    s = Structure(np.eye(n), K, tuple(f"a{i}" for i in range(n)))
    st = large_rules.LargeSettings(n_controlled=3, k_design=8, n_scan=8, n_starts=1, local_samples=20, zeta_floor=0.1,
                                   max_dropped=1)
    modes = s.modes().lowest(st.scan_basis)
    dm = large.large_modal_plant(s, modes, ["a9"], st, st.k_design)
    ray = large_rules.ray_damping(dm, range(3), st.zeta_floor)
    assert np.all((ray > 0.03) & (ray < 0.08))
    reach = large_rules.pair_reach(s, modes, ["a9"], 3)
    notes = []
    with pytest.raises(large_rules.DesignTargetError, match="gets at most zeta"):
        large_rules.with_drops("MFDRF", lambda fl: large.large_mfdrf(dm, st, fl), [0, 1, 2], reach, st, notes,
                          probe=lambda fl: large_rules.ray_damping(dm, fl, st.zeta_floor))
    assert len(notes) == 1 and "along the diagonal gain's ray" in notes[0]
    assert f"mode {int(np.argmin(ray)) + 1} " in notes[0]
