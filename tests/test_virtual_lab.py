"""Tests of the virtual laboratory (ssclib.experiment, chapter 5) on a small structure."""

import functools

import numpy as np
import pytest

import ssclib
from ssclib.core import plant
from ssclib.digital import PC1000
from ssclib.experiment import (
    SignalChain,
    band_limited_noise,
    dfrf_h1_averaged,
    dfrf_single_period,
    frf_error,
    frf_theory,
    virtual_lab,
)
from ssclib.study import DIGITAL_DESIGNS, DRF_DESIGNS, VLAB_DESIGNS, Design, digital, drf, lq, published, vlab
from ssclib.study import lab as study_lab


def _beam(cantilever, n_el=4, zeta=0.02):
    """Cantilever of n_el 10-in. elements (w1..wn, t1..tn; the root is fixed), modal damping."""
    s = cantilever(n_el, L=10.0 * n_el, EI=2.0e4, rho=3.0e-3, tip_mass=0.0)
    return s.with_modal_damping(np.full(2 * n_el, zeta))


@pytest.fixture(scope="module")
def paper_chain(scenario):
    """The paper's signal chain (gain 6 and its calibration, RC filters, 1.35 dt delay):
    ``paper_chain(**changes)``."""
    return functools.partial(vlab.chain, scenario)


@pytest.fixture(scope="module")
def system(cantilever):
    s = _beam(cantilever)
    p = plant(s, ["w2", "w4"], ["w2", "w4"])
    Cd = p.displacement_rows(["w1", "w3"])
    D = np.diag([0.02, 0.03])
    return s, p, Cd, D


def _continuous_dfrf(p, Cd, D, f):
    A = p.A - p.B @ D @ p.C
    return frf_theory((A, p.B[:, [1]], Cd), f)[:, :, 0]


def test_ideal_lab_matches_continuous_theory(system):
    """No noise, no delay, no filters, a fast sampling rate: the virtual lab is the theory."""
    _, p, Cd, D = system
    dt = 1e-4
    ctrl = (-D, np.zeros((2, 0)), np.zeros((0, 2)), np.zeros((0, 0)))
    lab = virtual_lab((p.A, p.B, p.C), Cd, ctrl, dt, 1, chain=SignalChain.ideal())
    assert lab.is_stable()
    f = np.linspace(0.5, 60.0, 400)
    H_c = _continuous_dfrf(p, Cd, D, f)
    assert np.max(frf_error(lab.frf(f), H_c)) < 0.02
    # A simulated single-period measurement recovers the exact DFRF of the lab to rounding.
    fm, Hm, rec = dfrf_single_period(lab, 0.5, (0.5, 60.0), 1.0, seed=3)
    assert np.max(frf_error(Hm, lab.frf(fm))) < 1e-8
    assert np.max(frf_error(Hm, _continuous_dfrf(p, Cd, D, fm))) < 0.02


def test_delay_and_filters_shift_the_lab_from_theory(system, paper_chain):
    """The chain (1.35 dt delay, RC filters) changes the exact DFRF measurably at 2000 samples/s."""
    _, p, Cd, D = system
    pc = PC1000.from_rate_gain(D, 2000.0)
    ideal = virtual_lab((p.A, p.B, p.C), Cd, pc, pc.dt, 1, chain=SignalChain.ideal())
    real = virtual_lab((p.A, p.B, p.C), Cd, pc, pc.dt, 1, chain=paper_chain(sensor_filter_hz=50.0))
    f = np.linspace(1.0, 60.0, 100)
    assert np.max(frf_error(real.frf(f), ideal.frf(f))) > 1e-3


def test_same_seed_same_record(system, paper_chain):
    _, p, Cd, D = system
    pc = PC1000.from_rate_gain(D, 2000.0)
    lab = virtual_lab((p.A, p.B, p.C), Cd, pc, pc.dt, 1, chain=paper_chain())
    a = dfrf_single_period(lab, 1.0, (0.5, 40.0), 0.1, seed=7, probe_noise_rms=1e-4)
    b = dfrf_single_period(lab, 1.0, (0.5, 40.0), 0.1, seed=7, probe_noise_rms=1e-4)
    c = dfrf_single_period(lab, 1.0, (0.5, 40.0), 0.1, seed=8, probe_noise_rms=1e-4)
    np.testing.assert_array_equal(a[2].probes, b[2].probes)
    np.testing.assert_array_equal(a[1], b[1])
    assert not np.array_equal(a[2].probes, c[2].probes)


def test_periodic_state_is_periodic(system, paper_chain):
    _, p, Cd, D = system
    pc = PC1000.from_rate_gain(D, 2000.0)
    lab = virtual_lab((p.A, p.B, p.C), Cd, pc, pc.dt, 1, chain=paper_chain())
    e = band_limited_noise(2000, lab.fs, 0.5, 40.0, 1.0, seed=1)
    one = lab.run(e, x0="periodic").probes
    two = lab.run(np.tile(e, 2), x0=lab.periodic_state(e)).probes
    np.testing.assert_allclose(two[e.size:], one, rtol=1e-7, atol=1e-12 * np.abs(one).max())


def test_h1_estimate_in_the_lab_recovers_exact_dfrf(system, paper_chain):
    _, p, Cd, D = system
    pc = PC1000.from_rate_gain(D, 2000.0)
    lab = virtual_lab((p.A, p.B, p.C), Cd, pc, pc.dt, 1, chain=paper_chain())
    f, H, coh, _ = dfrf_h1_averaged(lab, 0.25, (2.0, 40.0), 1.0, seed=2, n_averages=16)
    exact = lab.frf(f)
    good = coh[:, 0] > 0.99
    assert good.mean() > 0.6
    assert np.median(frf_error(H[good, 0], exact[good, 0])) < 0.02


def test_miscalibrated_chain_changes_loop_gain(system):
    _, p, Cd, D = system
    pc = PC1000.from_rate_gain(D, 2000.0)
    cal = virtual_lab((p.A, p.B, p.C), Cd, pc, pc.dt, 1, chain=SignalChain.ideal())
    # a sensor amplifier of gain 6 without its 1/6 calibration: six times the rate gain
    gain = 6.0
    mis = virtual_lab((p.A, p.B, p.C), Cd, pc, pc.dt, 1, chain=SignalChain.ideal()._replace(sensor_amplifier=gain))
    six = virtual_lab((p.A, p.B, p.C), Cd, PC1000.from_rate_gain(gain * D, 2000.0), pc.dt, 1, chain=SignalChain.ideal())
    f = np.linspace(1.0, 40.0, 50)
    np.testing.assert_allclose(mis.frf(f), six.frf(f), rtol=1e-9)
    assert np.max(frf_error(mis.frf(f), cal.frf(f))) > 0.1


def test_bad_input(system, paper_chain):
    _, p, Cd, D = system
    pc = PC1000.from_rate_gain(D, 2000.0)
    with pytest.raises(ValueError, match="excitation_input"):
        virtual_lab((p.A, p.B, p.C), Cd, pc, pc.dt, 5)
    with pytest.raises(ValueError, match="excitation_entry"):
        virtual_lab((p.A, p.B, p.C), Cd, pc, pc.dt, 0, chain=SignalChain(excitation_entry="x"))
    lab = virtual_lab((p.A, p.B, p.C), Cd, pc, pc.dt, 0, chain=paper_chain())
    with pytest.raises(ValueError, match="seed"):
        lab.run(np.ones(10), probe_noise_rms=1e-3)
    unstable = virtual_lab((p.A, p.B, p.C), Cd, PC1000.from_rate_gain(-5 * D, 2000.0), pc.dt, 0, chain=paper_chain())
    with pytest.raises(ValueError, match="unstable"):
        unstable.periodic_state(np.ones(100))


# ---------------------------------------------------------------------------------------------
# The lab (chapter 5): the Fig. 5 features of the MFDRF loop with this project's DRF gains
# ---------------------------------------------------------------------------------------------

#: Acceptance of the reconstruction at the four features quoted for Fig. 5 (MFDRF, response at
#: grid point 6 due to excitation at 9): frequencies within 6 % of the paper's; theory magnitudes
#: within 20 % (a factor of two at the second peak); the simulated measurement within 15 % of
#: this project's theory. These are the independent acceptance limits set for the
#: reconstruction, typed in here on purpose: the library's FIG5_* criteria are checked against
#: them below, not the other way round.
FREQUENCY_TOL = 0.06
THEORY_RATIO = {"first peak": 1.2, "second peak": 2.0, "third peak": 1.2, "antiresonance": 1.2}
MEASUREMENT_TOL = 0.15
#: The aim for the theory: within 10 % of the paper's at every feature.
THEORY_AIM = 1.1


@pytest.fixture(scope="module")
def fig5_features(scenario):
    from ssclib.model import paper

    comp = vlab.feature_comparison(scenario, "MFDRF", "w6", "single", drf_source="model").set_index("feature")
    quoted = published.fig5().pivot(index="feature", columns="quantity", values="paper")
    return comp, quoted


def test_drf_source_selects_the_gain_of_the_theory(scenario):
    """The published Table 1 gain and the model's optimum give different DFRFs; the model's
    theory is that of its own gain."""
    f = np.linspace(1.0, 25.0, 60)
    H_model = vlab.dfrf_theory(scenario, "MFDRF", f)  # the chapter's default source
    H_paper = vlab.dfrf_theory(scenario, "MFDRF", f, drf_source="paper")
    assert np.max(frf_error(H_paper, H_model)) > 1e-3
    p = study_lab.models(scenario, scenario.vlab_higher_mode_damping).full
    A = p.A - p.B @ p.rate_gain(drf.gain(scenario, "MFDRF", "model")) @ p.C
    k = list(ssclib.model.lab.PAIRS).index(scenario.vlab_excitation)
    H_own = frf_theory((A, p.B[:, [k]], p.displacement_rows(scenario.vlab_probes)), f, time_unit=ssclib.core.TIME_UNIT_CS)[:, :, 0]
    np.testing.assert_allclose(H_model, H_own, rtol=1e-10)


def test_fig5_frequencies_within_6_percent(fig5_features):
    comp, quoted = fig5_features
    assert set(comp.index) == set(quoted.index) == set(THEORY_RATIO)
    err = (comp["theory f"] / quoted.loc[comp.index, "frequency"] - 1).abs()
    assert (err <= FREQUENCY_TOL).all(), err.to_dict()


def test_fig5_theory_magnitudes_against_the_paper(fig5_features):
    comp, quoted = fig5_features
    r = comp["theory |H|"] / quoted.loc[comp.index, "theory magnitude"]
    ratio = np.maximum(r, 1 / r)
    for feature, limit in THEORY_RATIO.items():
        assert ratio[feature] <= limit, (feature, ratio[feature])
    assert (ratio <= THEORY_AIM).all(), ratio.to_dict()


def test_fig5_measurement_within_15_percent_of_theory(scenario, fig5_features):
    comp, _ = fig5_features
    err = (comp["measured |H|"] / comp["theory |H|"] - 1).abs()
    assert (err <= MEASUREMENT_TOL).all(), err.to_dict()
    # each measured peak lies within a bin of the lab's exact one (the broad, noisy minimum of
    # the antiresonance is located less sharply)
    peaks = comp[comp["kind"] == "max"]
    assert ((peaks["measured f"] - peaks["lab exact f"]).abs() <= scenario.vlab_resolution_hz).all()


def test_fig5_table_and_criteria_agree_with_the_features(scenario, fig5_features):
    from ssclib.model import paper

    comp, quoted = fig5_features
    t = vlab.fig5_table(scenario).set_index(["feature", "quantity"])
    pub = published.fig5().set_index(["feature", "quantity"])
    np.testing.assert_array_equal(t.loc[pub.index, "paper"], pub["paper"])
    for f in comp.index:
        assert t.loc[(f, "frequency"), "model"] == comp.loc[f, "theory f"]
        assert t.loc[(f, "experiment magnitude"), "model"] == comp.loc[f, "measured |H|"]
    crit = vlab.fig5_criteria(scenario)
    assert crit["pass"].all()
    # the criteria of the library are no looser than the acceptance above
    assert scenario.fig5_frequency_tol <= FREQUENCY_TOL and scenario.fig5_measurement_tol <= MEASUREMENT_TOL
    assert all(dict(scenario.fig5_theory_tol)[f] <= v for f, v in THEORY_RATIO.items())


def test_virtual_lab_damping_stabilizes_every_law(scenario):
    """The spillover answer: the lab's higher-mode damping exceeds every stability threshold,
    and the digital LQG loop needs more than the continuous one."""
    z_c = lq.stabilizing_higher_mode_damping(scenario, "LQG")
    z_d = {d: digital.stabilizing_higher_mode_damping(scenario, d, drf_source=scenario.vlab_drf_source)
           for d in DIGITAL_DESIGNS}
    assert 0 < z_c < z_d["LQG"]
    assert max(z_d["MFDRF"], z_d["LQDRF"]) < z_d["LQG"]
    assert scenario.vlab_higher_mode_damping > max(z_d.values())
    for d in VLAB_DESIGNS:
        assert vlab.lab(scenario, d).is_stable()


# ---------------------------------------------------------------------------------------------
# The damping of modes 7-19 as a choice (chapter 5): candidates, thresholds, estimator errors
# ---------------------------------------------------------------------------------------------


def test_damping_multiples_are_of_the_measured_damping(scenario):
    from ssclib.model import paper

    measured = paper.open_loop_damping()[: scenario.n_modelled]
    np.testing.assert_allclose(vlab.damping_multiples(scenario, 0.02), 0.02 / measured, rtol=1e-14)
    # Table 4: RP -0.05 at 12 rad/s for mode 1, so its damping ratio is about 0.42 %
    assert vlab.damping_multiples(scenario, 0.02)[0] == pytest.approx(0.02 / (0.05 / np.hypot(0.05, 12.0)))
    for bad in (-0.01, np.nan):
        with pytest.raises(ValueError, match="zeta"):
            vlab.damping_multiples(scenario, bad)


@pytest.fixture(scope="module")
def thresholds(scenario):
    return vlab.stability_thresholds(scenario).set_index("design")


def test_stability_thresholds_agree_with_the_loops(scenario, thresholds):
    """Each threshold separates an unstable loop (just below) from a stable one (just above)."""
    t = thresholds
    assert t.loc["LQG", "continuous"] == lq.stabilizing_higher_mode_damping(scenario, "LQG")
    src = scenario.vlab_drf_source
    for d in DIGITAL_DESIGNS:
        assert t.loc[d, "virtual lab"] == digital.stabilizing_higher_mode_damping(scenario, d, drf_source=src)
        z = t.loc[d, "virtual lab"]
        assert z > 0
        assert not vlab.lab(scenario, d, higher_modes=z * (1 - 1e-3)).is_stable()
        assert vlab.lab(scenario, d, higher_modes=z * (1 + 1e-3)).is_stable()
    for d in DRF_DESIGNS:
        # positive definite colocated rate feedback: the continuous loop is stable without damping
        assert t.loc[d, "continuous"] == 0.0
        assert np.linalg.eigvals(vlab.theory_loop(scenario, d, 0.0).A).real.max() < 0
    with pytest.raises(ValueError, match="design"):
        vlab.stability_thresholds(scenario, designs=("open loop",))


def test_stability_by_damping_matches_the_thresholds(scenario, thresholds):
    z_lqg = thresholds.loc["LQG", "virtual lab"]
    z_drf = thresholds.loc[list(DRF_DESIGNS), "virtual lab"].max()
    zetas = [0.0, 0.5 * (z_drf + z_lqg), 2 * z_lqg]
    t = vlab.stability_by_damping(scenario, zetas)
    assert list(t["higher_modes"]) == zetas
    assert list(t["unstable"]) == ["MFDRF, LQDRF, LQG", "LQG", ""]
    for row in t.itertuples():
        for d in DIGITAL_DESIGNS:
            lab = vlab.lab(scenario, d, higher_modes=row.higher_modes)
            assert getattr(row, d) == pytest.approx(np.log(lab.spectral_radius()) / lab.dt, rel=1e-12)
            assert (getattr(row, d) < 0) == lab.is_stable()
    mult = vlab.damping_multiples(scenario, zetas[-1])
    assert t["least x measured"].iloc[-1] == mult.min() and t["most x measured"].iloc[-1] == mult.max()


def test_fig5_by_damping_column_of_the_scenario_is_the_fig5_table(scenario):
    z = scenario.vlab_higher_mode_damping
    t = vlab.fig5_by_damping(scenario, [0.0, z]).set_index(["feature", "quantity"])
    fig5 = vlab.fig5_table(scenario).set_index(["feature", "quantity"])
    comp = vlab.feature_comparison(scenario, "MFDRF", "w6").set_index("feature")
    col = f"{z:g}"
    for feature in comp.index:
        assert t.loc[(feature, "frequency"), col] == fig5.loc[(feature, "frequency"), "model"]
        assert t.loc[(feature, "theory magnitude"), col] == fig5.loc[(feature, "theory magnitude"), "model"]
        # the noise-free measurement: the lab's exact DFRF, located on the same fine grid
        assert t.loc[(feature, "experiment magnitude"), col] == pytest.approx(comp.loc[feature, "lab exact |H|"])
    # without damping the virtual lab's MFDRF loop is unstable: nothing to measure
    assert not vlab.lab(scenario, "MFDRF", higher_modes=0.0).is_stable()
    assert t.xs("experiment magnitude", level="quantity")["0"].isna().all()
    assert t.xs("theory magnitude", level="quantity")["0"].notna().all()
    np.testing.assert_array_equal(t["paper"].to_numpy(), fig5["paper"].loc[t.index].to_numpy())


def test_estimator_errors_are_the_measurements_errors(scenario):
    errors = vlab.estimator_errors(scenario, designs=("MFDRF",)).set_index("estimator")
    for method in ("single", "h1"):
        m = vlab.measurement(scenario, "MFDRF", method)
        assert vlab.measurement(scenario, Design.MFDRF, method) is m  # a member and its label: one result
        assert m.design == "MFDRF" and type(m.design) is str
        e = m.error("exact")[:, 1]
        assert errors.loc[method, "median vs exact %"] == pytest.approx(100 * np.median(e))
        assert errors.loc[method, "95th pct vs exact %"] == pytest.approx(100 * np.percentile(e, 95))
        assert errors.loc[method, "record s"] == m.seconds
    # the averaged H1 takes the longer record
    assert errors.loc["h1", "record s"] > errors.loc["single", "record s"]
    with pytest.raises(KeyError, match="probe"):
        vlab.estimator_errors(scenario, probe="w5")


def test_settling_errors_fall_with_settling(scenario):
    t = vlab.settling_errors(scenario, (0, 1))
    err = t["median vs exact %"].to_numpy()
    assert list(t["settling periods"]) == [0, 1, "steady state"]
    assert err[0] > err[1] > err[2]
    assert np.isnan(t["settling s"].iloc[-1])
    for bad in (-1, 1.5, True):
        with pytest.raises(ValueError, match="settle_periods"):
            vlab.settling_errors(scenario, (bad,))
