"""Chapter 6's study layer: the refined lab beam and the three designs on any structure."""

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pandas as pd
import pytest

from ssclib import plots
from ssclib.model import grid
from ssclib.study import large


@pytest.fixture(scope="module")
def example():
    return grid.example_grid()


@pytest.fixture(scope="module")
def example_designs(example):
    settings = large.LargeSettings(zeta=0.005, k_design=20, n_scan=60, n_starts=2)
    return large.large_designs(example, list(example.info["ports"].values()), settings)


def test_refinement_of_one_is_the_books_model(study):
    """n_sub = 1 is the paper's 19-DOF model: the LQG spillover of chapter 2 and the MFDRF optimum
    of chapter 3, now by the modal path."""
    row = large.refinement(study, n_subs=(1,)).iloc[0]
    assert row["dof"] == 19
    assert row["LQG unstable modes"] == study.lq.loop("LQG").unstable_modes
    assert row["MFDRF gamma"] == pytest.approx(study.drf.design("MFDRF").objective, rel=1e-6)
    np.testing.assert_allclose([row[f"f{i}"] for i in range(1, 7)], study.models(0.0).modes.hz[:6],
                               rtol=1e-12)
    assert row["MFDRF unstable"] == 0


def test_refined_study_refines_only_the_structure(study):
    fine = large.refined_study(study, 2)
    assert fine.structure().n == 2 * (8 * 2 + 1) + 1
    assert fine.scenario.kalman_alpha == pytest.approx(study.lq.kalman_alpha())
    with pytest.raises(ValueError, match="n_sub"):
        large.refined_study(study, 0)
    with pytest.raises(TypeError, match="n_sub"):
        large.refined_study(study, 1.5)


def test_lab_modal_plant_with_all_modes_has_the_dense_roots(study):
    mp = large.lab_modal_plant(study)
    dense = np.linalg.eigvals(study.models(0.0).full.A)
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
        large.LargeSettings(zeta_floor=0.0)
    with pytest.raises(ValueError, match="k_design"):
        large.LargeSettings(n_controlled=6, k_design=4)
    with pytest.raises(TypeError, match="n_scan"):
        large.LargeSettings(n_scan=2.5)
    with pytest.raises(ValueError, match="zeta_unmodelled"):
        large.LargeSettings(zeta_unmodelled=-0.1)
    np.testing.assert_array_equal(large.LargeSettings(zeta=0.01, zeta_unmodelled=0.0, n_controlled=2).damping(4),
                                  [0.01, 0.01, 0.0, 0.0])


def test_large_designs_refuse_bad_input(example):
    with pytest.raises(KeyError):
        large.large_designs(example, ["no such dof"])
    with pytest.raises(ValueError, match="n_scan"):
        large.large_designs(example, list(example.info["ports"].values()), large.LargeSettings(n_scan=400))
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
