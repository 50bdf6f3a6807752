"""The colocated H-infinity rate gain on a large structure (ssclib.study.robust_large), on a
platform of a few hundred DOF."""

import numpy as np
import pytest

from ssclib.model.grid import bays_for_dof, space_grid
from ssclib.robust import hinfnorm
from ssclib.study.large import large_modal_plant
from ssclib.study.large_rules import LargeSettings
from ssclib.study.robust_large import (PlatformHinfSettings, platform_hinf, platform_performance_plant,
                                       stored_platform_hinf, write_platform_hinf)

SMALL = PlatformHinfSettings(dof=300, large=LargeSettings(zeta=0.005, zeta_unmodelled=0.0, k_design=12,
                                                           n_scan=30, n_starts=1), maxit=120, n_random=1)


@pytest.fixture(scope="module")
def small():
    structure = space_grid(*bays_for_dof(SMALL.dof))
    return structure, platform_hinf(structure, settings=SMALL)


def test_the_tuned_gain_is_the_best_start_and_its_norm_is_the_closed_loops(small):
    structure, res = small
    assert res.D.shape == (6, 6) and np.allclose(res.D, res.D.T)
    assert np.allclose(res.eigenvalues, np.linalg.eigvalsh(res.D))
    assert res.positive_definite == bool(res.eigenvalues[0] > 0)
    assert res.hinf == pytest.approx(res.starts["hinf"].min())
    assert list(res.starts["start"]) == ["MFDRF", "uniform", "random 1"]
    modes = structure.lowest_modes(SMALL.large.scan_basis)
    A, B1, B2, C1, C2, D11, *_ = platform_performance_plant(
        large_modal_plant(structure, modes, res.actuators, SMALL.large, SMALL.large.k_design))
    assert hinfnorm(A - B2 @ res.D @ C2, B1, C1, D11).norm == pytest.approx(res.hinf, rel=1e-6)
    assert res.spectral_abscissa < -SMALL.margin
    assert res.hinf < res.mfdrf_hinf  # the tuning improves on its start from MFDRF


def test_the_scan_covers_the_asked_modes_and_agrees_with_the_gain(small):
    _, res = small
    assert res.scan.n_modes == SMALL.large.n_scan
    assert res.least_zeta_designed == pytest.approx(res.scan.zeta[:6].min())
    assert res.scan.guaranteed == res.positive_definite
    if res.positive_definite:  # Eq. (31): colocated and positive definite, every mode stable
        assert res.scan.unstable_modes == ()
    t = res.table().set_index("quantity")["value"]
    assert t["modes scanned"] == SMALL.large.n_scan and t["hinf"] == res.hinf
    assert set(res.seconds) == {"modes", "plants", "mfdrf", "hinfstruct", "scan", "total"}


def test_written_files_read_back(small, tmp_path):
    _, res = small
    paths = write_platform_hinf(res, tmp_path)
    assert [p.name for p in paths] == ["bench_hinf_platform.csv", "bench_hinf_platform_gain.csv",
                                       "bench_hinf_platform_starts.csv"]
    import pandas as pd

    D = pd.read_csv(paths[1], index_col="pair")
    assert list(D.index) == list(res.actuators) and np.allclose(D.to_numpy(), res.D)


def test_the_shipped_run_is_consistent():
    run = stored_platform_hinf()
    v, D = run["values"], run["D"].to_numpy()
    assert v["dof"] > 9000 and v["modes scanned"] == 200
    assert np.allclose(D, D.T)
    assert np.linalg.eigvalsh(D)[0] == pytest.approx(v["D min eigenvalue"], rel=1e-6)
    assert bool(v["positive definite"]) == (np.linalg.eigvalsh(D)[0] > 0)


def test_bad_settings_are_clear_errors():
    with pytest.raises(ValueError, match="margin"):
        PlatformHinfSettings(margin=-1.0)
    with pytest.raises(TypeError, match="LargeSettings"):
        PlatformHinfSettings(large={"k_design": 40})
    with pytest.raises(TypeError, match="PlatformHinfSettings"):
        platform_hinf(space_grid(4), settings=LargeSettings())
    with pytest.raises(ValueError, match="scan basis"):
        platform_hinf(space_grid(2), settings=SMALL)
