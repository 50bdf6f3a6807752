"""Tests of ssclib.model.lab and ssclib.calibration: the reconstructed 19-DOF laboratory structure and its fit.

The published evidence comes from ssclib.paper (Table 4 open-loop roots, Table 1 DRF gains);
nothing published is typed in here.
"""

import dataclasses
import json
from importlib import resources

import numpy as np
import pandas as pd
import pytest
import scipy.linalg as sla

from ssclib.calibration import (
    PARAMETER_BOUNDS,
    bounds_report,
    drf_modal_roots,
    fit,
    fit_lab_parameters,
    fit_report,
    fit_residuals,
)
from ssclib.core import plant
from ssclib.model import lab, paper
from ssclib.study import published
from ssclib.model.lab import (
    HIGHER_MODE_DAMPING_TABLE3,
    PAIRS,
    REDUCED_DOF,
    LabParameters,
    build_lab_structure,
    damped_lab_structure,
    lab_damping_ratios,
    lab_parameters,
    lab_structure,
)

N_DOF = paper.value("n")
N_R = paper.value("n_R")
N_GRID = paper.value("beam elements") + 1


@pytest.fixture(scope="module")
def s():
    return lab_structure()


@pytest.fixture(scope="module")
def report():
    # the record array of the method layer, as the table a chapter makes of it
    return pd.DataFrame(fit_report(lab_parameters()))


def test_reports_are_read_only_record_arrays_with_the_table_columns():
    p = lab_parameters()
    rep, br, sens = fit_report(p), bounds_report(p), fit.fit_sensitivity(p)
    assert list(rep.dtype.names) == ["group", "quantity", "paper", "model", "error %"]
    assert list(br.dtype.names) == ["parameter", "lower", "value", "upper", "position", "at_bound"]
    assert list(sens.dtype.names) == ["parameter", "cost change +", "cost change -", "jacobian norm"]
    np.testing.assert_allclose(rep["error %"], 100 * (rep.model / rep.paper - 1), rtol=0, atol=0)
    for r in (rep, br, sens):
        assert not r.flags.writeable
        assert list(pd.DataFrame(r).columns) == list(r.dtype.names)


def stored_fit():
    text = (resources.files("ssclib") / "data" / "lab_parameters.json").read_text()
    return json.loads(text)["fit"]


# --------------------------------------------------------------------------------------------
# the structure
# --------------------------------------------------------------------------------------------


def test_dof_labels(s):
    assert s.n == N_DOF == 19
    expected = {f"w{i}" for i in range(1, N_GRID + 1)} | {f"t{i}" for i in range(1, N_GRID + 1)}
    assert set(s.dof_labels) == expected | {"crosspiece"}
    assert len(s.dof_labels) == len(set(s.dof_labels))
    assert set(PAIRS) <= set(s.dof_labels) and set(REDUCED_DOF) <= set(s.dof_labels)


def test_mass_and_stiffness_positive_definite(s):
    for name, A in (("M", s.M), ("K", s.K)):
        np.testing.assert_array_equal(A, A.T, err_msg=name)
        np.linalg.cholesky(A)  # raises if not positive definite
    # the cables hold it: no rigid modes
    w = s.modes().omega
    assert w[0] > 0.1 * w[1]
    lam = sla.eigh(s.K, s.M, eigvals_only=True)
    assert lam[0] > 1e-6 * lam[-1]
    assert s.C is None


def test_deterministic():
    a, b = lab_structure(), lab_structure()
    np.testing.assert_array_equal(a.M, b.M)
    np.testing.assert_array_equal(a.K, b.K)
    assert a.dof_labels == b.dof_labels
    np.testing.assert_array_equal(a.modes().Phi, b.modes().Phi)
    c = build_lab_structure(lab_parameters())
    np.testing.assert_array_equal(a.K, c.K)


def test_tensions_carry_the_weight(s):
    info = s.info
    p = lab_parameters()
    assert info["total_weight"] > 0
    expected = p.tension_bottom + info["total_weight"]
    np.testing.assert_allclose(info["tension_top"], expected, rtol=1e-14)


def test_parameters_vector_round_trip():
    p = lab_parameters()
    assert LabParameters.from_vector(p.to_vector()) == p
    assert LabParameters.names() == tuple(PARAMETER_BOUNDS)


# --------------------------------------------------------------------------------------------
# the stored fit against the paper (issue thresholds)
# --------------------------------------------------------------------------------------------


def test_frequencies_against_table4(s):
    omega_paper = published.table(4, wide=True)["open loop IP"].to_numpy(float)
    assert omega_paper.size == s.n
    err = s.modes().omega / omega_paper - 1
    assert np.abs(err[:6]).max() < 0.015
    assert np.abs(err).max() < 0.06


def test_fit_report_uses_the_paper(report):
    t4 = published.table(4, wide=True)
    freq = report[report["group"].str.startswith("frequency")]
    np.testing.assert_array_equal(freq["paper"].to_numpy(), t4["open loop IP"].to_numpy(float))
    for d in ("MFDRF", "LQDRF"):
        rows = report[report["quantity"].str.startswith(f"{d} RP")]
        np.testing.assert_array_equal(rows["paper"].to_numpy(), t4[f"{d} RP"].to_numpy(float)[:N_R])


def test_fit_report_model_values_are_the_structure_s(s, report):
    # independent of the report's own formulas: its model frequencies are those of the stored
    # structure, and its DRF roots those of drf_modal_roots on it
    freq = report[report["group"].str.startswith("frequency")]
    np.testing.assert_array_equal(freq["model"].to_numpy(), s.modes().omega)
    zeta = paper.open_loop_damping()[:N_R]
    for d in ("MFDRF", "LQDRF"):
        roots = drf_modal_roots(s, paper.table1(d), zeta)
        rows = report[report["quantity"].str.startswith(f"{d} RP")]
        np.testing.assert_array_equal(rows["model"].to_numpy(), roots.real)


def test_fit_report_thresholds(report):
    freq = report[report["group"].str.startswith("frequency")]["error %"].abs().to_numpy()
    assert freq.size == 19
    assert freq[:6].max() < 1.5
    assert freq.max() < 6.0
    rp = report[report["group"] == "DRF root"]
    assert len(rp) == 12
    assert rp["error %"].abs().max() < 25.0


def test_drf_roots_are_closed_loop_eigenvalues(s):
    # the roots fit_report compares are eigenvalues of the loop closed with Table 1's gains
    zeta = paper.open_loop_damping()[:6]
    z = np.zeros(s.n)
    z[:6] = zeta
    p = plant(s.with_modal_damping(z), PAIRS, PAIRS)
    omega = s.modes().omega
    for d in ("MFDRF", "LQDRF"):
        D = paper.table1(d)
        lam = np.linalg.eigvals(p.A - p.B @ D @ p.C)
        roots = drf_modal_roots(s, D, zeta)
        assert roots.size == 6
        for r in roots:
            assert np.abs(lam - r).min() < 1e-8 * abs(r)
        # each stays near its open-loop mode (light closed-loop damping)
        np.testing.assert_allclose(np.abs(roots), omega[:6], rtol=0.25)
        rp_paper = published.table(4, wide=True)[f"{d} RP"].to_numpy(float)[:6]
        np.testing.assert_allclose(roots.real, rp_paper, rtol=0.25)


def test_parameters_within_bounds():
    p = lab_parameters()
    for name in LabParameters.names():
        lo, hi = PARAMETER_BOUNDS[name]
        assert lo < hi
        assert lo <= getattr(p, name) <= hi, name
    br = bounds_report(p)
    assert list(br["parameter"]) == list(LabParameters.names())
    np.testing.assert_array_equal(br["value"], p.to_vector())
    assert ((br["position"] >= 0) & (br["position"] <= 1)).all()


def test_stored_cost_matches_parameters():
    r = fit_residuals(np.log(lab_parameters().to_vector()))
    np.testing.assert_allclose(0.5 * r @ r, stored_fit()["cost"], rtol=1e-9)


def test_stored_fit_is_local_minimum():
    p0 = lab_parameters()
    r0 = fit_residuals(np.log(p0.to_vector()))
    c0 = 0.5 * r0 @ r0
    fit = fit_lab_parameters(n_starts=0, x0=p0)
    assert fit.starts == 1 and fit.best_start == 0
    assert fit.cost <= c0 * (1 + 1e-12)
    assert (c0 - fit.cost) / c0 < 1e-6
    np.testing.assert_allclose(fit.parameters.to_vector(), p0.to_vector(), rtol=1e-3)


def test_fit_needs_a_start():
    with pytest.raises(ValueError, match="n_starts"):
        fit_lab_parameters(n_starts=0)


@pytest.mark.slow
def test_full_multistart_fit_reproduces_stored_parameters():
    # Slow by design: the full 32-start multistart fit takes one to two minutes. It is the
    # evidence that ssclib/data/lab_parameters.json is reproducible from the published data.
    stored = lab_parameters()
    fit = fit_lab_parameters()  # defaults: n_starts=32, seed=0
    assert fit.starts == stored_fit()["starts"]
    # The cost is the evidence (the same optimum to 1e-6); the parameters agree to 5e-4: the
    # flattest of them, the crosspiece clamp's inertia, moves by 2e-4 between library versions
    # and BLAS builds while the cost agrees to 1e-8 (the others to 2e-5).
    np.testing.assert_allclose(fit.cost, stored_fit()["cost"], rtol=1e-6)
    np.testing.assert_allclose(fit.parameters.to_vector(), stored.to_vector(), rtol=5e-4)


# --------------------------------------------------------------------------------------------
# inherent damping
# --------------------------------------------------------------------------------------------


def test_damping_ratios_from_table4():
    z_paper = paper.open_loop_damping()
    z = lab_damping_ratios()
    assert z.size == N_DOF
    np.testing.assert_array_equal(z[:6], z_paper[:6])
    assert np.all(z[:6] > 0)
    np.testing.assert_array_equal(z[6:], 0.0)
    # the paper's zeta = 0.001 of the higher modes (Table 3)
    z3 = paper.value("higher-mode damping Table 3")
    assert HIGHER_MODE_DAMPING_TABLE3 == z3
    z = lab_damping_ratios(higher_modes=z3)
    np.testing.assert_array_equal(z[:6], z_paper[:6])
    np.testing.assert_array_equal(z[6:], z3)


@pytest.mark.parametrize("bad", [-0.001, np.nan, np.inf])
def test_damping_ratios_bad_input(bad):
    with pytest.raises(ValueError, match="finite number >= 0"):
        lab_damping_ratios(higher_modes=bad)


def test_damping_ratios_need_the_modelled_modes():
    assert lab.N_R == N_R
    z = lab_damping_ratios(n_modes=N_R)
    np.testing.assert_array_equal(z, paper.open_loop_damping()[:N_R])
    with pytest.raises(ValueError, match=f"fewer than the n_R = {N_R}"):
        lab_damping_ratios(n_modes=N_R - 1)


def test_drf_modal_roots_default_to_the_modelled_modes(s):
    D = paper.table1("MFDRF")
    zeta = paper.open_loop_damping()[:N_R]
    assert drf_modal_roots(s, D, zeta).size == N_R
    np.testing.assert_array_equal(drf_modal_roots(s, D, zeta, n_modes=N_R + 2)[:N_R], drf_modal_roots(s, D, zeta))
    with pytest.raises(ValueError, match="rate gain D must be"):
        drf_modal_roots(s, D[:, :-1], zeta)


@pytest.mark.parametrize("bad", [np.nan, np.inf])
def test_fit_residuals_reject_non_finite_model_values(monkeypatch, bad):
    rows = [("frequency 7-19", "omega 7", 10.0, 11.0), ("DRF root", "MFDRF RP 1", -1.0, bad)]
    monkeypatch.setattr(fit, "_labelled_model_values", lambda p, data: rows)
    v = np.log(lab_parameters().to_vector())
    with pytest.raises(ValueError, match="'MFDRF RP 1' is (nan|inf)"):
        fit_residuals(v, data=fit.calibration_data())


def test_fit_residuals_of_the_stored_fit_are_finite():
    r = fit_residuals(np.log(lab_parameters().to_vector()))
    assert r.size == N_DOF + 4 * N_R and np.all(np.isfinite(r))


@pytest.mark.parametrize("higher", [0.0, HIGHER_MODE_DAMPING_TABLE3])
def test_damped_lab_structure(s, higher):
    d = damped_lab_structure(higher)
    modes = s.modes()
    Phi, w = modes.Phi, modes.omega
    np.testing.assert_allclose(
        Phi.T @ d.C @ Phi, np.diag(2 * lab_damping_ratios(higher) * w), atol=1e-10 * w.max()
    )
    np.testing.assert_array_equal(d.K, s.K)


# --------------------------------------------------------------------------------------------
# bad input
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("x", [-1.0, paper.value("beam length") + 1.0, np.nan])
def test_crosspiece_outside_beam(x):
    L = paper.value("beam length")
    with pytest.raises(ValueError, match=f"crosspiece position must lie on the beam \\(0 to {L:g} in"):
        dataclasses.replace(lab_parameters(), crosspiece_position=x)


def test_crosspiece_at_beam_ends_is_accepted():
    for x in (0.0, paper.value("beam length")):
        s = build_lab_structure(dataclasses.replace(lab_parameters(), crosspiece_position=x))
        np.linalg.cholesky(s.M)


# --------------------------------------------------------------------------------------------
# bad input: the parameters, the fit, the damping
# --------------------------------------------------------------------------------------------

POSITIVE = ("E_steel", "tension_bottom", "cable_length_top", "cable_length_bottom", "crosspiece_stiffness",
            "crosspiece_mass")
NONNEGATIVE = ("coil_mass", "cable_clamp_mass", "crosspiece_clamp_mass", "crosspiece_clamp_inertia")


def test_every_parameter_has_a_range():
    assert set(POSITIVE) | set(NONNEGATIVE) | {"crosspiece_position"} == set(LabParameters.names())


@pytest.mark.parametrize("name", POSITIVE + NONNEGATIVE)
@pytest.mark.parametrize("bad", [-1.0, np.nan, np.inf])
def test_lab_parameters_refuse_unphysical_values(name, bad):
    # a negative crosspiece inertia, for one, used to be ignored without a word
    with pytest.raises(ValueError, match=f"LabParameters.{name} must be a .*finite number"):
        dataclasses.replace(lab_parameters(), **{name: bad})


@pytest.mark.parametrize("name", POSITIVE)
def test_lab_parameters_refuse_zero_where_it_is_not_physical(name):
    with pytest.raises(ValueError, match=f"LabParameters.{name} must be a positive finite number, got 0"):
        dataclasses.replace(lab_parameters(), **{name: 0.0})


@pytest.mark.parametrize("name", NONNEGATIVE)
def test_lab_parameters_accept_zero_masses(name):
    p = dataclasses.replace(lab_parameters(), **{name: 0})
    assert getattr(p, name) == 0.0 and isinstance(getattr(p, name), float)
    np.linalg.cholesky(build_lab_structure(p).M)


@pytest.mark.parametrize("bad", ["29e6", None, True])
def test_lab_parameters_refuse_what_is_not_a_number(bad):
    with pytest.raises(TypeError, match="LabParameters.E_steel must be a real number"):
        dataclasses.replace(lab_parameters(), E_steel=bad)


def test_lab_parameters_from_vector_checks_its_length():
    v = lab_parameters().to_vector()
    assert LabParameters.from_vector(v[:-1]).crosspiece_clamp_inertia == 0.0
    with pytest.raises(ValueError, match="parameter vector v must have 11 entries .10 without the clamp inertia., got 9"):
        LabParameters.from_vector(v[:-2])
    with pytest.raises(ValueError, match="parameter vector v contains NaN"):
        LabParameters.from_vector(np.full(11, np.nan))


def test_model_functions_refuse_other_types():
    p = lab_parameters()
    with pytest.raises(TypeError, match="p must be LabParameters, got dict"):
        build_lab_structure(dataclasses.asdict(p))
    with pytest.raises(TypeError, match="p must be LabParameters, got ndarray"):
        fit_report(p.to_vector())
    with pytest.raises(TypeError, match="p must be LabParameters"):
        bounds_report(None)
    with pytest.raises(TypeError, match="n_modes must be an integer, got 7.5"):
        lab_damping_ratios(n_modes=7.5)  # used to be truncated to 7
    with pytest.raises(TypeError, match="higher_modes must be a real number"):
        lab_damping_ratios(higher_modes="0.001")


@pytest.mark.parametrize("kwargs, error, match", [
    ({"n_starts": 2.5}, TypeError, "n_starts must be an integer, got 2.5"),
    ({"n_starts": -1}, ValueError, "n_starts must be an integer >= 0"),
    ({"seed": 1.5}, TypeError, "seed must be an integer"),
    ({"x0": {"E_steel": 29e6}}, TypeError, "p must be LabParameters, got dict"),
    ({"progress": "yes"}, TypeError, "progress must be callable or None"),
])
def test_fit_arguments_checked_before_fitting(kwargs, error, match):
    with pytest.raises(error, match=match):
        fit_lab_parameters(**kwargs)


def test_fit_records_the_starts_it_skips(monkeypatch):
    # a start whose model is not physical is skipped: it counts in `starts` and is recorded with why
    import scipy.optimize

    calls = []

    def fake_least_squares(fun, v0, **kwargs):
        calls.append(v0)
        if len(calls) == 2:
            raise ValueError("the model value of 'omega 1' is nan (slack cable)")
        if len(calls) == 3:
            raise np.linalg.LinAlgError("singular matrix")
        return scipy.optimize.OptimizeResult(x=np.asarray(v0), cost=float(len(calls)), nfev=5)

    monkeypatch.setattr(scipy.optimize, "least_squares", fake_least_squares)
    seen = []
    f = fit_lab_parameters(n_starts=4, x0=lab_parameters(), progress=lambda k, n, c: seen.append((k, n, c)))
    assert f.starts == 5 and f.best_start == 0 and f.nfev == 15
    assert f.n_failed == 2
    assert f.failed_starts == ((1, "ValueError: the model value of 'omega 1' is nan (slack cable)"),
                               (2, "LinAlgError: singular matrix"))
    assert "2 of 5 failed and were skipped" in f.summary() and "start 1: ValueError" in f.summary()
    assert [k for k, _, _ in seen] == [1, 2, 3, 4, 5]  # progress after every start, failed ones too
    with pytest.raises(dataclasses.FrozenInstanceError):
        f.cost = 0.0


def test_fit_fails_with_every_reason_when_every_start_fails(monkeypatch):
    import scipy.optimize

    def failing(fun, v0, **kwargs):
        raise ValueError("not physical")

    monkeypatch.setattr(scipy.optimize, "least_squares", failing)
    with pytest.raises(RuntimeError, match="every start of the lab fit failed.*start 0: ValueError: not physical"):
        fit_lab_parameters(n_starts=0, x0=lab_parameters())


def test_fit_residuals_and_sensitivity_bad_arguments():
    v = np.log(lab_parameters().to_vector())
    with pytest.raises(ValueError, match="log-parameters v must have 11 entries, got 10"):
        fit_residuals(v[:-1])
    with pytest.raises(KeyError, match="data lacks omega"):
        fit_residuals(v, data={k: val for k, val in fit.calibration_data().items() if k != "omega"})
    with pytest.raises(TypeError, match="data must be a dict"):
        fit_residuals(v, data=[1, 2])
    with pytest.raises(ValueError, match=r"rel_step must lie in \(0, 1\)"):
        fit.fit_sensitivity(lab_parameters(), rel_step=0.0)
    with pytest.raises(ValueError, match=r"rtol must lie in \[0, 0.5\]"):
        bounds_report(lab_parameters(), rtol=-1e-3)
    with pytest.raises(TypeError, match="fit must be a LabFit"):
        fit.save_lab_parameters(lab_parameters())


def test_drf_modal_roots_bad_arguments(s):
    D = paper.table1("MFDRF")
    zeta = paper.open_loop_damping()[:N_R]
    with pytest.raises(TypeError, match="structure must be a Structure"):
        drf_modal_roots(None, D, zeta)
    with pytest.raises(ValueError, match="zeta_open must be >= 0"):
        drf_modal_roots(s, D, -zeta)
    with pytest.raises(ValueError, match="zeta_open must be >= 0, at most one per mode .19.; got 20"):
        drf_modal_roots(s, D, np.full(20, 0.01))
    with pytest.raises(ValueError, match="n_modes must be an integer between 1 and 19, got 20"):
        drf_modal_roots(s, D, zeta, n_modes=20)
    with pytest.raises(TypeError, match="n_modes must be an integer, got 6.0"):
        drf_modal_roots(s, D, zeta, n_modes=6.0)
