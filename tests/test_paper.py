"""Typed once, checked once: the published numbers must agree with each other and with the text.

Each consistency check is a function of the raw data dictionary, so the same check is run on the
data file and on a copy with one deliberate typo, which it must catch.
"""

from __future__ import annotations

import copy

import numpy as np
import pandas as pd
import pytest

from ssclib.core._checks import check_positive_definite
from ssclib.model import paper
from ssclib.study import published

# --- consistency checks on a raw data dictionary -------------------------------------------------


def _cols(data, n):
    return {k: np.asarray(v, dtype=float) for k, v in data["tables"][str(n)]["columns"].items()}


def check_table1(data):
    """Both published D are symmetric positive definite (guaranteed stability, Sec. II)."""
    for name, D in data["tables"]["1"]["designs"].items():
        check_positive_definite(np.asarray(D, dtype=float), f"Table 1 {name}")


def check_table4_open_loop(data):
    """Open-loop IP strictly ascending; the full-design filter keeps the frequencies (within 1)."""
    t4 = _cols(data, 4)
    ip = t4["open loop IP"]
    assert np.all(np.diff(ip) > 0), "open-loop IP not ascending"
    np.testing.assert_allclose(t4["LQG full filter IP"], ip, atol=1.0)


# Tolerance for zeta ~= -RP / omega_open: observed worst case is 4.6 % (MFDRF mode 1). Printed RP
# has one or two significant digits (-0.9 carries +-5.6 %), and light damping shifts the
# closed-loop frequency by a few percent; 10 % holds with margin and still catches a sign flip or
# a transposed digit (0.0304 -> 0.0403 is 33 %).
RP_TOL = 0.10


def check_damping_vs_roots(data, designs, modes):
    """Table 2 damping ratio times open-loop frequency matches -RP of Table 4 (first six modes)."""
    t2, t4 = _cols(data, 2), _cols(data, 4)
    idx = np.asarray(modes) - 1
    for design, column in designs.items():
        predicted = t2[design][idx] * t4["open loop IP"][idx]
        np.testing.assert_allclose(
            -t4[column][idx], predicted, rtol=RP_TOL, err_msg=f"{design} vs Table 4 {column}"
        )


DRF = {"MFDRF": "MFDRF RP", "LQDRF": "LQDRF RP"}
LQ = {"LQR": "LQG full regulator RP", "LQG": "LQG RP", "LQG 5-sensor": "LQG 5-sensor RP"}


@pytest.fixture
def data():
    return copy.deepcopy(paper._raw())


# --- the data file passes every check ------------------------------------------------------------


def test_table1_symmetric_positive_definite(data):
    check_table1(data)
    for design in ("MFDRF", "LQDRF"):
        D = paper.table1(design)
        assert D.shape == (3, 3)
        np.testing.assert_array_equal(D, D.T)


def test_table4_frequencies(data):
    check_table4_open_loop(data)


def test_drf_damping_matches_roots(data):
    check_damping_vs_roots(data, DRF, range(1, 7))


def test_lq_damping_matches_roots_modes_2_to_6(data):
    # Also confirms the sign of the recovered '~5.9' (mode 2, LQG RP): zeta = 0.1881 > 0.
    check_damping_vs_roots(data, LQ, range(2, 7))


def test_lq_mode1_is_stiffened():
    # Mode 1 is excluded above: the LQ regulators (zeta ~ 0.6) stiffen it, so the closed-loop
    # |lambda| = -RP / zeta is well above the open-loop 12 rad/s (about 23 rad/s for LQR).
    t2, t4 = published.table(2, wide=True), published.table(4, wide=True)
    omega_open = t4.loc[1, "open loop IP"]
    for design, column in LQ.items():
        omega_closed = -t4.loc[1, column] / t2.loc[1, design]
        assert omega_closed > 1.5 * omega_open


def test_lqg_full_filter_faster_than_regulator():
    t4 = published.table(4, wide=True)
    ratio = t4["LQG full filter RP"].abs().min() / t4["LQG full regulator RP"].abs().max()
    assert round(ratio) == paper.value("Kalman filter to regulator real-part ratio")


def test_open_loop_roots_and_damping():
    lam = paper.open_loop_roots()
    assert lam.shape == (19,) and np.iscomplexobj(lam)
    zeta = paper.open_loop_damping()
    n_R = paper.value("n_R")
    assert np.all(zeta[:n_R] > 0) and np.all(zeta[:n_R] < 0.01)  # light inherent damping
    np.testing.assert_array_equal(zeta[n_R:], 0.0)  # higher modes undamped (Sec. III)
    assert not np.any(np.signbit(zeta))
    np.testing.assert_allclose(zeta, -lam.real / np.abs(lam))


def test_quoted_open_loop_frequencies_match_table4():
    f = paper.open_loop_roots().imag / (2 * np.pi)
    assert abs(f[0] - paper.value("open-loop frequency mode 1")) < 0.05
    assert abs(f[1] - paper.value("open-loop frequency mode 2")) < 0.05


def test_spillover_modes_match_text():
    t4 = published.table(4, wide=True)
    unstable = tuple(t4.index[t4["LQG RP"] > 0])
    assert unstable == paper.value("LQG spillover modes")
    for column in ("LQG full regulator RP", "LQG full filter RP", "MFDRF RP", "LQDRF RP"):
        assert (t4[column] < 0).all(), column


def test_damping_constraints_met():
    t2 = published.table(2, wide=True)
    zeta_L = paper.value("zeta_L")
    for design in ("LQR", "MFDRF", "LQDRF"):
        assert (t2[design] >= zeta_L).all(), design  # Eqs. (28), (34); LQR 'just achieves 3%'
    assert ((t2 > 0) & (t2 < 1)).all().all()


def test_table2_text_statements():
    t2 = published.table(2, wide=True)
    loss = 1 - t2["LQG"] / t2["LQR"]
    assert loss.idxmax() == 2 and loss.max() <= 0.20  # 'up to 20% (mode 2)'
    assert (t2["LQR"] > t2["MFDRF"]).all()
    assert list(t2.index[t2["LQR"] <= t2["LQDRF"]]) == [5]  # 'with the exception of mode 5'


def test_lqr_is_the_minimum_index():
    # LQR is optimal for every initial condition: it must be the smallest entry of each row.
    # This also confirms the resolution of Table 3's garbled header.
    for n in (3, 5):
        t = published.table(n, wide=True)
        assert (t.idxmin(axis=1) == "LQR").all(), n


def test_table3_text_statements():
    t3 = published.table(3, wide=True)
    ratio = t3["LQG 5-sensor"] / t3["LQG"]
    assert abs(ratio[5] - 1 - paper.value("Table 3 5-sensor mode 5 deterioration")) < 0.015
    assert abs(1 - ratio[6] - paper.value("Table 3 5-sensor mode 6 improvement")) < 0.015
    assert list(t3.index[t3["LQDRF"] >= t3["MFDRF"]]) == [5]  # 'all but the fifth mode'


def test_table5_text_statements():
    t5 = published.table(5, wide=True)
    loss = t5["LQDRF"] / t5["LQR"] - 1
    assert loss.idxmax() == paper.value("Table 5 LQDRF largest loss mode")
    assert abs(loss.max() - paper.value("Table 5 LQDRF largest loss")) < 0.005
    assert (t5["LQG full model"] / t5["LQR"] - 1).max() < paper.value(
        "Table 5 LQG full model loss bound"
    )


def test_mfdrf_gamma():
    D = paper.table1("MFDRF")
    row_sums = np.abs(D).sum(axis=1)
    assert paper.mfdrf_gamma() == pytest.approx(row_sums.max())
    assert paper.mfdrf_gamma() == pytest.approx(abs(D[0, 0]))  # actuator 5 has one gain only
    # LQDRF gains are 'substantially larger' (Sec. III): every row sum exceeds gamma.
    assert (np.abs(paper.table1("LQDRF")).sum(axis=1) > row_sums).all()


# --- shapes, labels, errors ----------------------------------------------------------------------

SHAPES = {1: (18, 4), 2: (30, 3), 3: (30, 3), 4: (171, 3), 5: (24, 3)}
KEYS = {1: ["design", "actuator", "sensor"], 2: ["mode", "design"], 3: ["mode", "design"],
        4: ["mode", "column"], 5: ["mode", "design"]}


@pytest.mark.parametrize("n", range(1, 6))
def test_table_shapes(n):
    t = published.table(n)
    assert t.shape == SHAPES[n]
    assert list(t.columns) == KEYS[n] + ["paper"]
    assert not t.isna().any().any()
    assert not t.duplicated(KEYS[n]).any()
    if n > 1:
        assert sorted(t["mode"].unique()) == list(range(1, 20 if n == 4 else 7))


def test_labels_match_contract():
    assert list(published.table(2, wide=True).columns) == list(paper.TABLE2_DESIGNS)
    assert list(published.table(3, wide=True).columns) == list(paper.TABLE2_DESIGNS)
    assert list(published.table(4, wide=True).columns) == list(paper.TABLE4_COLUMNS)
    assert list(published.table(5, wide=True).columns) == list(paper.TABLE5_DESIGNS)
    assert set(published.table(1)["design"]) == {"MFDRF", "LQDRF"}


def test_long_and_wide_agree():
    long = published.table(4)
    wide = long.pivot(index="mode", columns="column", values="paper")
    pd.testing.assert_frame_equal(
        wide[list(paper.TABLE4_COLUMNS)], published.table(4, wide=True), check_names=False
    )


def test_fig5():
    f = published.fig5()
    assert f.shape[0] == 12 and not f.isna().any().any()
    assert f.groupby("feature").size().eq(3).all() and f["feature"].nunique() == 4
    assert set(f["quantity"]) == {"frequency", "theory magnitude", "experiment magnitude"}
    freq = f[f["quantity"] == "frequency"]["paper"]
    assert freq.is_monotonic_increasing
    assert paper._raw()["fig5"]["excitation_grid_point"] == paper.value("excitation grid point")


def test_errors():
    with pytest.raises(KeyError, match="Known names:.*LQR R"):
        paper.value("LQR Rho")
    with pytest.raises(KeyError, match="MFDRF"):
        paper.table1("LQR")
    with pytest.raises(ValueError, match="Tables 1 to 5"):
        published.table(6)


def test_returns_copies():
    paper.table1("MFDRF")[0, 0] = 99.0
    assert paper.table1("MFDRF")[0, 0] != 99.0
    paper.fact("DFRF grid points")["value"].append(10)
    assert paper.value("DFRF grid points") == (4, 6, 8)


def test_stated_facts_consistent():
    v = paper.value
    assert v("beam elements") * v("beam element length") == v("beam length")
    assert v("n") == 2 * (v("beam elements") + 1) + int(v("reduced model includes crosspiece"))
    assert v("n_R") == len(v("reduced model translation grid points")) + 1
    assert v("n_c") == v("n_s") == len(v("sensor/actuator grid points"))
    assert tuple(paper._raw()["tables"]["1"]["grid_points"]) == v("sensor/actuator grid points")
    spacing = v("beam element length")
    assert tuple((g - 1) * spacing for g in v("LQG extra sensor grid points")) == v(
        "LQG extra sensor distance from top"
    )
    assert v("PC-1000 matrix order") == v("PC-1000 input channels") + v("PC-1000 states")
    assert v("PC-1000 matrix order") == v("PC-1000 output channels") + v("PC-1000 states")
    lo, hi = v("PC-1000 sampling rate range")
    assert lo <= 1 / v("LQG sampling period") <= hi and v("DRF sampling rate") == hi
    assert v("excitation grid point") in v("sensor/actuator grid points")
    assert v("LQDRF n_f") == v("n_m") == v("comparison initial conditions")
    facts = published.facts()
    assert facts["name"].is_unique and (facts["source"].str.len() > 10).all()


# --- the checks can fail -------------------------------------------------------------------------


def test_checks_catch_typos(data):
    bad = copy.deepcopy(data)
    bad["tables"]["1"]["designs"]["LQDRF"][0][1] = -0.0261  # sign typo, breaks symmetry
    with pytest.raises(ValueError, match="symmetric"):
        check_table1(bad)

    bad = copy.deepcopy(data)
    bad["tables"]["1"]["designs"]["MFDRF"][2][2] = 0.0022  # dropped digit, indefinite
    with pytest.raises(ValueError, match="positive definite"):
        check_table1(bad)

    bad = copy.deepcopy(data)
    bad["tables"]["4"]["columns"]["LQG RP"][1] = 5.9  # the '~5.9' read as +5.9
    with pytest.raises(AssertionError):
        check_damping_vs_roots(bad, LQ, range(2, 7))

    bad = copy.deepcopy(data)
    bad["tables"]["2"]["columns"]["MFDRF"][1] = 0.0403  # transposed digits
    with pytest.raises(AssertionError):
        check_damping_vs_roots(bad, DRF, range(1, 7))

    bad = copy.deepcopy(data)
    ip = bad["tables"]["4"]["columns"]["open loop IP"]
    ip[3], ip[4] = ip[4], ip[3]
    with pytest.raises(AssertionError):
        check_table4_open_loop(bad)


@pytest.mark.parametrize("n", [2.5, 2.0, True, "2", None])
def test_table_number_must_be_an_integer(n):
    with pytest.raises(TypeError, match="table number n must be an integer"):
        published.table(n)


@pytest.mark.parametrize("n", [0, 6, -1])
def test_table_number_out_of_range(n):
    with pytest.raises(ValueError, match="The paper has Tables 1 to 5"):
        published.table(n)


def test_names_must_be_strings():
    with pytest.raises(TypeError, match="wide must be True or False, got 'yes'"):
        published.table(2, wide="yes")
    with pytest.raises(TypeError, match=r"design must be a string, got \['MFDRF'\]"):
        paper.table1(["MFDRF"])
    with pytest.raises(TypeError, match="fact name must be a string, got 3"):
        paper.fact(3)
    with pytest.raises(TypeError, match="fact name must be a string"):
        paper.value(("LQR R",))
    assert published.table(np.int64(2)).equals(published.table(2))
