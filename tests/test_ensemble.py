"""The ensemble of plausible laboratory models (ssclib.study.ensemble, chapter 7).

The perturbation model (seeded, within the printed rounding), a member on the stored parameters
against the book's tables, the runner (resumable, atomic, failures counted, the Dask backend),
the summary and the question helper, the shipped results and the command line.
"""

from __future__ import annotations

import decimal
import os
import time
from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest

from ssclib import study
from ssclib.calibration import fit as calfit
from ssclib.cli import reproduce
from ssclib.cli.main import main
from ssclib.model import paper
from ssclib.study import published
from ssclib.model.lab import lab_parameters
from ssclib.study import ensemble as E
from ssclib.study import ensemble_files, ensemble_results, ensemble_targets


def fake_member(index, seed):
    """A member computed in no time: member 1 fails; the quantity grows with the index."""
    return {"member": index, "seed": seed, "status": "failed" if index == 1 else "ok",
            "reason": "fit: RuntimeError: no start converged" if index == 1 else "", "seconds": 0.01,
            "fit cost": 0.01, "fit nfev": 3, "lab E_steel": 3.0e7 + index, "table2 LQR mode 1": 0.6 + 0.01 * index}


# -- the perturbation model -------------------------------------------------------------------
def test_half_units_follow_the_last_printed_digit():
    D = decimal.Decimal
    np.testing.assert_allclose(E.half_units([D("0.0500"), D("-2.1"), D("-0.00008")]), [5e-5, 0.05, 5e-6])
    # a column printed as whole numbers (every entry ends in .0): unit 1
    np.testing.assert_allclose(E.half_units([D("12.0"), D("3622.0")]), [0.5, 0.5])
    # one decimal that is not always zero: a printed decimal
    np.testing.assert_allclose(E.half_units([D("12.0"), D("2.5")]), [0.05, 0.05])


def test_printed_half_units_of_the_calibration_targets():
    h = ensemble_targets.printed_half_units()
    np.testing.assert_array_equal(h["omega"], np.full(19, 0.5))  # Table 4 IP: whole rad/s
    for d in ("MFDRF", "LQDRF"):
        np.testing.assert_array_equal(h["drf_rp"][d], np.full(6, 0.05))  # one decimal in Table 4
        np.testing.assert_array_equal(h["drf_zeta"][d], np.full(6, 5e-5))  # four decimals in Table 2
        np.testing.assert_array_equal(h["D"][d], np.full((3, 3), 5e-5))  # four decimals in Table 1


def test_targets_are_seeded_and_a_member_does_not_depend_on_the_ensemble_size():
    a, b = ensemble_targets.member_targets(3), ensemble_targets.member_targets(3)
    for key in ("omega",):
        np.testing.assert_array_equal(a[key], b[key])
    assert not np.array_equal(a["omega"], ensemble_targets.member_targets(4)["omega"])
    assert not np.array_equal(a["omega"], ensemble_targets.member_targets(3, seed=7)["omega"])
    child = np.random.SeedSequence(ensemble_targets.ENSEMBLE_SEED).spawn(10)[3]
    np.testing.assert_array_equal(ensemble_targets.member_seed(ensemble_targets.ENSEMBLE_SEED, 3).generate_state(4), child.generate_state(4))
    with pytest.raises(ValueError, match="index must be an integer >= 0"):
        ensemble_targets.member_seed(1, -1)


def test_rounding_stays_within_half_a_unit_and_keeps_the_gains_symmetric():
    base = calfit.calibration_data()
    h = ensemble_targets.printed_half_units()
    model = ensemble_targets.Perturbation(bootstrap=False)
    moved = 0
    for k in range(20):
        t = model.targets(np.random.default_rng(k))
        assert np.all(np.abs(t["omega"] - base["omega"]) <= h["omega"])
        for d in ("MFDRF", "LQDRF"):
            assert np.all(np.abs(t["drf_rp"][d] - base["drf_rp"][d]) <= h["drf_rp"][d])
            assert np.all(np.abs(t["drf_zeta"][d] - base["drf_zeta"][d]) <= h["drf_zeta"][d])
            assert np.all(np.abs(t["D"][d] - base["D"][d]) <= h["D"][d] * (1 + 1e-12))
            np.testing.assert_array_equal(t["D"][d], t["D"][d].T)
        np.testing.assert_array_equal(t["zeta_open"], base["zeta_open"])  # measured damping: fixed
        moved += np.abs(t["omega"] - base["omega"]).max() > 0.25
    assert moved > 5  # the draws use the whole interval, not a fraction of it


def test_bootstrap_adds_the_fits_own_centred_residuals_per_group():
    base = calfit.calibration_data()
    res = ensemble_targets.fit_log_residuals()
    assert {k: v.size for k, v in res.items()} == {"frequency 1-6": 6, "frequency 7-19": 13, "DRF root": 12,
                                                   "DRF damping": 12}
    t = ensemble_targets.Perturbation(rounding=False, gains=False).targets(np.random.default_rng(0))
    centred = res["frequency 7-19"] - res["frequency 7-19"].mean()
    drawn = np.log(t["omega"][6:] / base["omega"][6:])
    assert all(np.isclose(centred, x, rtol=0, atol=1e-14).any() for x in drawn)
    drawn = np.log(np.concatenate([t["drf_rp"][d] / base["drf_rp"][d] for d in ("MFDRF", "LQDRF")]))
    centred = res["DRF root"] - res["DRF root"].mean()
    assert all(np.isclose(centred, x, rtol=0, atol=1e-14).any() for x in drawn)


def test_no_perturbation_gives_the_published_targets():
    t = ensemble_targets.Perturbation(rounding=False, bootstrap=False, gains=False).targets(np.random.default_rng(0))
    base = calfit.calibration_data()
    np.testing.assert_array_equal(t["omega"], base["omega"])
    np.testing.assert_array_equal(t["D"]["LQDRF"], base["D"]["LQDRF"])
    with pytest.raises(TypeError, match="rng must be a numpy.random.Generator"):
        ensemble_targets.Perturbation().targets(0)
    with pytest.raises(TypeError, match="rounding must be True or False"):
        ensemble_targets.Perturbation(rounding=1)


def test_the_fit_takes_the_perturbed_targets():
    data = ensemble_targets.member_targets(0)
    r = calfit.fit_residuals(np.log(lab_parameters().to_vector()), data)
    assert 0.5 * r @ r > E._stored_fit_cost()  # the stored parameters fit them worse than the paper's


# -- one member -------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def book_entries(scenario):
    return E.member_entries(scenario)


def test_a_member_on_the_stored_parameters_reproduces_the_books_tables(scenario, book_entries):
    got = book_entries.set_index("entry")["model"]
    assert not book_entries["entry"].duplicated().any()
    freq = study.tables.frequencies(scenario)
    np.testing.assert_array_equal([got[f"frequency mode {k} (Hz)"] for k in freq["mode"]],
                                  freq["model"] / (2 * np.pi))
    for n, key in ((2, "design"), (3, "design"), (4, "column"), (5, "design")):
        table = study.tables.compute(scenario, f"table{n}.csv")
        for label in published.table(n)[key].unique():
            rows = table[table[key] == label]
            np.testing.assert_array_equal([got[f"table{n} {label} mode {m}"] for m in rows["mode"]], rows["model"])
    t1 = study.tables.table1(scenario)
    np.testing.assert_array_equal([got[f"table1 {r.design} actuator {r.actuator} sensor {r.sensor}"]
                                   for r in t1.itertuples()], t1["model"])
    par = study.tables.parameters(scenario).set_index("name")["model"]
    assert got["parameter LQG stabilizing higher-mode damping"] == par["LQG stabilizing higher-mode damping"]
    assert got["parameter MFDRF gamma"] == study.drf.design(scenario, "MFDRF").gamma
    f5 = study.vlab.fig5_table(scenario)
    assert got["fig5 antiresonance experiment magnitude"] == float(
        f5[(f5.feature == "antiresonance") & (f5.quantity == "experiment magnitude")]["model"].iloc[0])
    rd = study.lq.table5_readings(scenario).set_index(["Q_R", "R"])["LQG/LQR mode 6"]
    np.testing.assert_equal(got["table5 reading Q_R modal, R 3 % rule: LQG/LQR mode 6"], rd[("modal", "3 % rule")])
    np.testing.assert_array_equal([got[f"LQG RP mode {k} (higher modes 0.001)"] for k in range(1, 20)],
                                  study.lq.loop(scenario, "LQG", 0.001).roots.real)
    # the paper column is the paper's
    p = book_entries.set_index("entry")["paper"]
    assert p["table5 LQG mode 6"] == 10675.0 and p["frequency mode 1 (Hz)"] == 12.0 / (2 * np.pi)
    assert np.isnan(p["table2 LQDRF (exact optimum) mode 1"])


def test_the_shipped_ensemble_holds_the_books_current_results(book_entries):
    """If this fails, a change of the model or the designs has made the shipped ensemble stale:
    recompute it (README, "The ensemble of plausible models")."""
    ref = ensemble_results.load_ensemble().reference().set_index("entry")
    fresh = book_entries.set_index("entry")
    assert set(fresh.index) <= set(ref.index), sorted(set(fresh.index) - set(ref.index))
    a, b = fresh["model"].to_numpy(), ref.loc[fresh.index, "model"].to_numpy()
    np.testing.assert_array_equal(np.isnan(a), np.isnan(b))
    np.testing.assert_allclose(a[~np.isnan(a)], b[~np.isnan(b)], rtol=1e-4, atol=1e-9)


def test_failures_are_results_with_their_reason(monkeypatch):
    def no_fit(**kw):
        raise RuntimeError("every start of the lab fit failed")

    monkeypatch.setattr(calfit, "fit_lab_parameters", no_fit)
    row = E.compute_member(0)
    assert row["status"] == "failed" and row["reason"] == "fit: RuntimeError: every start of the lab fit failed"
    assert row["seconds"] >= 0 and np.isnan(row["lab E_steel"])

    stored = lab_parameters()
    bad = SimpleNamespace(parameters=stored, cost=11 * E._stored_fit_cost(), nfev=5)  # what compute_member reads
    monkeypatch.setattr(calfit, "fit_lab_parameters", lambda **kw: bad)
    row = E.compute_member(0)
    assert row["status"] == "failed" and "not converged" in row["reason"] and row["reason"].startswith("fit:")
    assert row["lab E_steel"] == stored.E_steel  # what the fit gave is kept

    good = SimpleNamespace(parameters=stored, cost=E._stored_fit_cost(), nfev=5)
    monkeypatch.setattr(calfit, "fit_lab_parameters", lambda **kw: good)

    def infeasible(scenario):
        from ssclib.optim.multistart import OptimizationError

        raise OptimizationError("no start reached a feasible optimum")

    monkeypatch.setattr(E, "member_entries", infeasible)
    row = E.compute_member(0)
    assert row["status"] == "failed" and row["reason"] == (
        "study: OptimizationError: no start reached a feasible optimum")


# -- the runner -------------------------------------------------------------------------------
def test_run_ensemble_counts_failures_and_writes_one_row_per_member(tmp_path):
    ens = E.run_ensemble(tmp_path, n=4, compute=fake_member, n_jobs=1, progress=False, reference=False)
    assert sorted(p.name for p in (tmp_path / "members").iterdir()) == [f"member-000{i}.csv" for i in range(4)]
    assert ens.size == 4 and len(ens.ok) == 3
    assert ens.failures.to_dict("records") == [{"member": 1, "reason": "fit: RuntimeError: no start converged"}]
    prov = ens.provenance
    assert (prov["size"], prov["members ok"], prov["members failed"], prov["seed"]) == (4, 3, 1, ensemble_targets.ENSEMBLE_SEED)
    assert prov["failures"] == [{"member": 1, "reason": "fit: RuntimeError: no start converged"}]
    shipped = ensemble_results.load_ensemble(tmp_path)
    assert shipped.members["member"].tolist() == [0, 1, 2, 3]
    assert shipped.provenance["size"] == 4
    np.testing.assert_allclose(shipped.values("table2 LQR mode 1"), [0.6, 0.62, 0.63])  # failed one left out
    assert not [p for p in tmp_path.rglob("*") if p.name.endswith(".tmp")]


calls: list = []


def counted_member(index, seed):
    calls.append(index)
    if index == 2 and os.environ.get("SSCLIB_TEST_INTERRUPT") == "1":
        raise KeyboardInterrupt
    return fake_member(index, seed)


def test_run_ensemble_resumes_what_is_in_the_folder(tmp_path, monkeypatch):
    calls.clear()
    monkeypatch.setenv("SSCLIB_TEST_INTERRUPT", "1")
    with pytest.raises(KeyboardInterrupt):
        E.run_ensemble(tmp_path, n=4, compute=counted_member, n_jobs=1, progress=False, reference=False)
    assert sorted(p.name for p in (tmp_path / "members").iterdir()) == ["member-0000.csv", "member-0001.csv"]
    assert not (tmp_path / "ensemble.csv").exists()
    before = {p.name: p.read_bytes() for p in (tmp_path / "members").iterdir()}
    monkeypatch.setenv("SSCLIB_TEST_INTERRUPT", "0")
    calls.clear()
    ens = E.run_ensemble(tmp_path, n=4, compute=counted_member, n_jobs=1, progress=False, reference=False)
    assert sorted(calls) == [2, 3] and ens.size == 4
    assert all((tmp_path / "members" / k).read_bytes() == v for k, v in before.items())
    calls.clear()
    E.run_ensemble(tmp_path, n=5, compute=counted_member, n_jobs=1, progress=False, reference=False)
    assert calls == [4]  # a larger ensemble adds members; member i does not depend on n
    with pytest.raises(ValueError, match="members of the ensemble of seed 1990, not 7"):
        E.run_ensemble(tmp_path, n=5, seed=7, compute=counted_member, n_jobs=1, progress=False)


def test_a_member_is_written_whole_or_not_at_all(tmp_path, monkeypatch):
    original = pd.DataFrame.to_csv

    def full_disk(self, f, *a, **kw):
        if self["member"].iloc[0] == 1:
            f.write("member,se")
            raise OSError(28, "No space left on device")
        return original(self, f, *a, **kw)

    monkeypatch.setattr(pd.DataFrame, "to_csv", full_disk)
    with pytest.raises(OSError, match="No space left"):
        E.run_ensemble(tmp_path, n=3, compute=fake_member, n_jobs=1, progress=False, reference=False)
    names = sorted(p.name for p in (tmp_path / "members").iterdir())
    assert names == ["member-0000.csv"]  # no half-written member 1, no temporary file left
    assert pd.read_csv(tmp_path / "members" / "member-0000.csv")["member"].tolist() == [0]


def test_run_ensemble_refuses_bad_arguments_before_computing(tmp_path):
    (tmp_path / "f").write_text("")
    for kw, match in (({"n": 0}, "n .* must be an integer >= 1"), ({"n_jobs": 0}, "n_jobs must be a non-zero"),
                      ({"seed": -1}, "seed must be an integer >= 0"), ({"out": tmp_path / "f"}, "is a file")):
        args = {"out": tmp_path / "o", "n": 2, "compute": fake_member, "progress": False, **kw}
        with pytest.raises(ValueError, match=match):
            E.run_ensemble(**args)
    (tmp_path / "o" / "members").mkdir(parents=True)
    (tmp_path / "o" / "members" / "member-0003.csv").write_text("x\n1\n")
    with pytest.warns(ensemble_files.MemberFileWarning, match="member-0003.csv is invalid: its columns do not begin"):
        E.run_ensemble(tmp_path / "o", n=2, compute=fake_member, n_jobs=1, progress=False, reference=False)
    assert (tmp_path / "o" / "members" / "member-0003.csv.invalid").read_text() == "x\n1\n"


def test_the_same_run_goes_to_a_dask_cluster(tmp_path):
    joblib = pytest.importorskip("joblib")
    distributed = pytest.importorskip("dask.distributed")
    start = time.perf_counter()
    with distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=False,
                                  dashboard_address=None) as cluster, distributed.Client(cluster):
        with joblib.parallel_config(backend="dask"):
            ens = E.run_ensemble(tmp_path, n=2, compute=fake_member, progress=False, reference=False)
    assert ens.provenance["runs"][-1]["backend"] == "DaskDistributedBackend"
    assert ens.members["member"].tolist() == [0, 1] and ens.members["status"].tolist() == ["ok", "failed"]
    assert time.perf_counter() - start < 30


# -- the summary and the question helper ------------------------------------------------------
def synthetic(n=101):
    rows = [fake_member(i, 5) for i in range(n)]
    for r in rows:
        r["x"] = float(r["member"])
        r["y"] = np.nan if r["member"] % 2 else 1.0
    members = E.combine_members(rows)
    prov = {"seed": 5, "reference": {"x": [95.0, 50.0], "y": [None, 1.0], "table2 LQR mode 1": [0.5, 0.6]}}
    return ensemble_results.Ensemble(members, prov)


def test_summary_gives_median_band_and_whether_the_paper_lies_inside():
    ens = synthetic()
    s = ens.summary().set_index("entry")
    assert list(s.columns) == ["paper", "model", "median", "low", "high", "members", "paper inside"]
    x = s.loc["x"]  # members 0, 2, ..., 100 (member 1 failed)
    v = np.array([0.0] + list(range(2, 101)))
    assert (x["median"], x["low"], x["high"], x["members"]) == pytest.approx(
        (np.median(v), np.quantile(v, 0.025), np.quantile(v, 0.975), 100), rel=1e-12)
    assert x["paper"] == 95.0 and x["model"] == 50.0 and x["paper inside"] is True
    assert s.loc["table2 LQR mode 1", "paper inside"] is False  # 0.5 below every member
    assert s.loc["y", "members"] == 51 and s.loc["y", "paper inside"] is None  # blanks not counted
    assert s.loc["lab E_steel", "model"] == lab_parameters().E_steel
    with pytest.raises(ValueError, match="level must lie between 0 and 1"):
        ens.band("x", level=95)


def test_fraction_answers_a_question_in_one_call():
    ens = synthetic()
    f = ens.fraction("x >= 90")
    assert (f.count, f.members) == (11, 100) and f.value == 0.11 and f.low < 0.11 < f.high
    assert str(f).startswith("11 of 100 members (11 %; 95 % interval")
    g = ens.fraction(lambda m: m["x"] >= 90 and m["table2 LQR mode 1"] > 0)
    assert (g.count, g.members) == (11, 100)
    assert ens.fraction("y == 1").members == 51  # members without a value are left out
    with pytest.raises(KeyError, match="did you mean 'x'"):
        ens.fraction("xx > 1")
    with pytest.raises(ValueError, match="must read '<entry> <op> <number>'"):
        ens.fraction("x is large")
    with pytest.raises(TypeError, match="condition must be a string or a function"):
        ens.fraction(3)


def test_the_shipped_ensemble_answers_the_chapters_questions():
    ens = ensemble_results.load_ensemble()
    assert ens.size >= E.ENSEMBLE_SIZE and ens.provenance["seed"] == ensemble_targets.ENSEMBLE_SEED
    assert ens.provenance["members failed"] == len(ens.failures) == int((ens.members.status != "ok").sum())
    assert os.path.getsize(ensemble_results.data_file("ensemble.csv")) < 1_000_000
    f = ens.unstable_fraction(12, 0.001)
    col = ens.ok["LQG RP mode 12 (higher modes 0.001)"].to_numpy(float)
    assert f.count == int((col[np.isfinite(col)] >= 0).sum())
    assert ens.unstable_fraction(9).condition == "table4 LQG RP mode 9 >= 0"
    with pytest.raises(KeyError, match="higher-mode damping 0 and 0.001"):
        ens.unstable_fraction(12, 0.01)
    with pytest.raises(ValueError, match="mode must be a mode number 1-19"):
        ens.unstable_fraction(20)


def test_reproduce_writes_the_ensemble_summary(scenario, book_entries, monkeypatch):
    assert "ensemble.csv" in reproduce.load_all()
    table = E.ensemble_summary(scenario)
    assert list(table.columns)[:7] == ["entry", "paper", "model", "median", "low", "high", "members"]
    got = table.set_index("entry")
    ref = book_entries.set_index("entry")
    np.testing.assert_array_equal(got.loc[ref.index, "model"], ref["model"])
    assert got.loc["table2 LQR mode 3", "paper"] == published.table(2, wide=True)["LQR"][3]


# -- the command line -------------------------------------------------------------------------
def _one_error_line(capsys):
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: "), err
    return err[0]


def test_the_command_refuses_bad_usage_with_exit_2(tmp_path, capsys):
    (tmp_path / "f").write_text("")
    assert main(["ensemble", "--out", str(tmp_path / "f")]) == 2
    assert "is a file" in _one_error_line(capsys)
    assert main(["ensemble", "--out", str(tmp_path), "--n", "0"]) == 2
    assert "must be at least 1" in capsys.readouterr().err
    assert main(["ensemble", "--out", str(tmp_path), "--n-jobs", "0"]) == 2
    assert "must not be 0" in capsys.readouterr().err
    E.run_ensemble(tmp_path / "o", n=1, seed=3, compute=fake_member, n_jobs=1, progress=False, reference=False)
    assert main(["ensemble", "--out", str(tmp_path / "o")]) == 2
    assert "give --seed 3 to resume it" in _one_error_line(capsys)


def test_the_commands_help_states_the_books_defaults(capsys):
    assert main(["ensemble", "--help"]) == 0
    out = capsys.readouterr().out
    assert f"the book's, {E.ENSEMBLE_SIZE})" in out and f"the book's, {ensemble_targets.ENSEMBLE_SEED})" in out
    assert "resume" in out


def test_the_command_runs_and_resumes(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(E, "compute_member", fake_member)
    monkeypatch.setattr(E, "member_entries", lambda scenario: pd.DataFrame(columns=["entry", "paper", "model", "paper ±"]))
    assert main(["ensemble", "--out", str(tmp_path), "--n", "3", "--n-jobs", "1"]) == 0
    err = capsys.readouterr().err
    assert "2 of 3 members converged, 1 failed" in err and "member 1 failed: fit: RuntimeError" in err
    assert ensemble_results.load_ensemble(tmp_path).size == 3
    assert main(["ensemble", "--out", str(tmp_path), "--n", "3", "--n-jobs", "1"]) == 0
    assert "all were there already" in capsys.readouterr().err
    runs = ensemble_results.load_ensemble(tmp_path).provenance["runs"]
    assert [r["members computed"] for r in runs] == [3]  # the first run's record is kept
