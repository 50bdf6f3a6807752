"""Bad input to the large-structure API: the modal path (``ssclib.laws.modal``, ``modal_checks``,
``spillover``, ``placement``), the large designs (``ssclib.study.large``, ``large_rules``) and the
sparse structure (its constructor and ``lowest_modes``).

Each argument is probed by hypothesis with values of the wrong kind (strings, bools, None,
lists), NaN and inf, negative or zero counts, wrong shapes, unknown labels and out-of-range
settings. A call either returns (and then the input was valid) or raises a TypeError,
ValueError or KeyError whose message names the argument, in under 400 characters; any other
exception (a raw numpy, scipy or attribute error) fails the test. The structures are small (the
lattice platform of 2 by 2 bays, 27 DOF) and built once per module; no test runs an
optimisation.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
import scipy.sparse as sp
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ssclib.core.sparse import SparseStructure
from ssclib.core.structure import Modes
from ssclib.laws.modal import ModalPlant, modal_plant
from ssclib.laws.modal_checks import dense_counterpart, modal_convergence, modal_damping_and_gradient, modal_roots
from ssclib.laws.placement import check_dof_labels, modal_participation, propose_pairs, translation_dofs
from ssclib.laws.spillover import reduced_modal_lqg, spillover_scan
from ssclib.model.grid import space_grid
from ssclib.study.large_rules import LargeSettings, pair_reach, ray_damping
from ssclib.study.large import (
    benchmark_facts,
    large_designs,
    large_lqdrf,
    large_lqg,
    large_mfdrf,
    large_modal_plant,
    stored_benchmark,
)

_FEW = settings(max_examples=25, deadline=None, derandomize=True,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])

NAN, INF = float("nan"), float("inf")

# values of the wrong kind or out of range, for any argument
_junk = st.one_of(st.none(), st.booleans(), st.text(max_size=3),
                  st.sampled_from([NAN, INF, -INF, 0, -1, 0.0, -1.0, 1e300]),
                  st.integers(-10**6, 10**6), st.floats(allow_nan=True, allow_infinity=True),
                  st.lists(st.integers(-3, 3), max_size=2), st.just(object()))


def _refused_well(exc: BaseException, *names: str) -> None:
    msg = str(exc)
    assert isinstance(exc, (TypeError, ValueError, KeyError)), repr(exc)
    assert any(n in msg for n in names), msg
    assert len(msg) < 400, msg


def _outcome(call, valid: bool, *names: str):
    """Run ``call``: a valid input returns, an invalid one raises a specific error naming one of
    ``names``; any other exception propagates and fails the test."""
    try:
        out = call()
    except (TypeError, ValueError, KeyError) as exc:
        assert not valid, f"valid input refused: {exc}"
        _refused_well(exc, *names)
        return None
    assert valid, f"invalid input accepted, returned {type(out).__name__}"
    return out


def _real(v) -> bool:
    return isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, (bool, np.bool_)) \
        and math.isfinite(float(v))


def _count(v, low: int, high: float = math.inf) -> bool:
    return isinstance(v, (int, np.integer)) and not isinstance(v, (bool, np.bool_)) and low <= v <= high


def _in(v, low, high, low_open=False, high_open=False) -> bool:
    if not _real(v):
        return False
    x = float(v)
    return (x > low if low_open else x >= low) and (x < high if high_open else x <= high)


def _index_list(v, size: int) -> bool:
    """A non-empty sequence of distinct integer indices in ``0 .. size - 1``."""
    if isinstance(v, (str, bytes)) or not isinstance(v, (list, tuple)) or not v:
        return False
    return all(_count(j, 0, size - 1) for j in v) and len(set(v)) == len(v)


_indices = st.one_of(_junk,
                     st.lists(st.one_of(st.integers(-2, 60), st.floats(-1, 10), st.text(max_size=1)), max_size=4),
                     st.lists(st.integers(0, 5), min_size=1, max_size=3))


# ------------------------------------------------------------------ the structures, built once


@pytest.fixture(scope="module")
def grid():
    """The platform of 2 x 2 bays (27 DOF, 9 with mass), its 12 lowest modes, two corner pairs
    and their modal plant (12 modes plus 2 residual pseudo-modes)."""
    s = space_grid(2)
    modes = s.lowest_modes(8)
    ports = [s.info["ports"]["corner_00"], s.info["ports"]["corner_10"]]
    return s, modes, ports, modal_plant(s, modes, ports, ports, 0.01)


@pytest.fixture(scope="module")
def small():
    """Settings of a tiny design and its design model (6 modes plus residual)."""
    return LargeSettings(n_controlled=2, k_design=6, n_scan=6, k_scan=8, n_starts=1)


@pytest.fixture(scope="module")
def design_model(grid, small):
    s, modes, ports, _ = grid
    return large_modal_plant(s, modes, ports, small, k=6)


# ------------------------------------------------------------------ the bugs the probes found


def test_modal_plant_of_rigid_body_modes_only_is_checked_not_refused_as_another_structure(grid):
    s, modes, ports, _ = grid
    assert modes.omega[0] == 0.0  # the platform of 2 x 2 bays has a zero mode
    # once: "mode 1 is not a mode of this structure" (K phi = 0 divided by omega_max = 0)
    mp = modal_plant(s, modes.lowest(1), ports, ports, 0.01, residual=False)
    assert mp.n_retained == 1 and mp.n_residual == 0
    # with the residual, K + s M at s = 0 is singular: said so, never a division by zero
    with pytest.raises(ValueError, match=r"shift \(\(rad/s\)\^2\) must be > 0"):
        modal_plant(s, modes.lowest(1), ports, ports, 0.01)
    with pytest.raises(ValueError, match="shift"):
        modal_plant(s, modes, ports, ports, 0.01, shift=0.0)
    assert modal_plant(s, modes.lowest(1), ports, ports, 0.01, shift=1.0).n_residual == 2
    # another structure's modes are still refused
    other = space_grid(3)
    wrong = Modes(modes.omega, other.lowest_modes(8).Phi[:27])
    with pytest.raises(ValueError, match="not a mode of this structure"):
        modal_plant(s, wrong, ports, ports, 0.01)


def test_modal_plant_unknown_label_names_the_argument_with_close_matches(grid):
    s, modes, ports, _ = grid
    close = r"actuator labels: unknown label\(s\) 'w1_2x'; there are 27 labels; close: 'w1_2'"
    with pytest.raises(KeyError, match=close):
        modal_plant(s, modes, ["w1_2x"], ports, 0.01)
    with pytest.raises(KeyError, match="sensor labels"):
        modal_plant(s, modes, ports, ["nope"], 0.01)


def test_sparse_structure_refuses_complex_sparse_matrices():
    K = sp.csr_array(np.array([[2.0, -1.0], [-1.0, 2.0]]))
    with pytest.raises(ValueError, match="mass matrix M must be a real numeric matrix"):
        SparseStructure(sp.identity(2, dtype=complex, format="csr"), K, ("a", "b"))
    with pytest.raises(ValueError, match="stiffness matrix K must be a real numeric matrix"):
        SparseStructure(sp.identity(2, format="csr"), K * (1 + 1j), ("a", "b"))


def test_placement_labels_of_the_wrong_kind_name_the_argument(grid):
    s, modes, ports, _ = grid
    with pytest.raises(TypeError, match="labels must be the structure"):
        translation_dofs("w0_0")  # once split into characters
    with pytest.raises(TypeError, match="labels must be"):
        translation_dofs(5)
    with pytest.raises(TypeError, match="labels must be strings"):
        modal_participation(modes, list(range(s.n)), ports)
    with pytest.raises(TypeError, match="labels must be the structure or a sequence"):
        propose_pairs(modes, 2, labels=5)
    assert translation_dofs(s) == translation_dofs(s.dof_labels)


def test_large_functions_refuse_objects_of_the_wrong_kind_by_name(grid, small, design_model):
    s, modes, ports, mp = grid
    for call, match in (
            (lambda: large_modal_plant(s, "modes", ports, small), "modes must be an ssclib Modes"),
            (lambda: large_modal_plant("s", modes, ports, small), "structure must be a Structure"),
            (lambda: large_lqg(s, modes, ports, design_model.plant, small), "modal must be a ModalPlant"),
            (lambda: large_lqg(s, None, ports, design_model, small), "modes must be an ssclib Modes"),
            (lambda: large_lqg(s, modes, ports, design_model, small, notes="x"), "notes must be a list"),
            (lambda: large_mfdrf(design_model.plant, small), "modal must be a ModalPlant"),
            (lambda: large_lqdrf(design_model.plant, 1.0, small), "modal must be a ModalPlant"),
            (lambda: large_designs("s", ports, small), "structure must be a Structure"),
            (lambda: large_designs(s, ports, small, progress="yes"), "progress must be True or False"),
            (lambda: pair_reach(s, "modes", ports), "modes must be an ssclib Modes"),
            (lambda: pair_reach(object(), modes, ports), "structure must be a Structure"),
            (lambda: ray_damping(design_model.plant, [0], 0.03), "modal must be a ModalPlant"),
            (lambda: benchmark_facts("bench.csv"), "bench must be a pandas DataFrame"),
            (lambda: benchmark_facts(pd.DataFrame({"dof": [1]})), "missing: stage, seconds, peak_mib")):
        with pytest.raises(TypeError if "must be a" in match or "True or" in match else ValueError, match=match):
            call()
    assert benchmark_facts(stored_benchmark())["mf100k"] > 0


def test_large_lqg_refuses_actuators_other_than_the_design_models(grid, small, design_model):
    s, modes, ports, _ = grid
    # once: "LQG: the alpha-shift rule has no solution" (a DesignTargetError about the filter)
    with pytest.raises(ValueError, match="must be those of design_model"):
        large_lqg(s, modes, [ports[0], "w1_1"], design_model, small)


def test_ray_damping_refuses_floors_out_of_range_instead_of_answering_zero(design_model):
    # once: [0.] for mode 50 of a model of 6, as for a mode no pair moves
    with pytest.raises(ValueError, match=r"floors \(0-based modes\) must lie in 0..5"):
        ray_damping(design_model, [50], 0.03)
    with pytest.raises(ValueError, match="zeta_floor"):
        ray_damping(design_model, [0], NAN)
    assert ray_damping(design_model, [1], 0.03).shape == (1,)


def test_pair_reach_refuses_a_bad_reach_tol_instead_of_marking_every_mode(grid):
    s, modes, ports, _ = grid
    for tol in (NAN, -1.0, 2.0):
        with pytest.raises(ValueError, match="reach_tol"):
            pair_reach(s, modes, ports, 3, tol)
    with pytest.raises(TypeError, match="reach_tol"):
        pair_reach(s, modes, ports, 3, "a")


# ------------------------------------------------------------------ ssclib.laws.modal


@_FEW
@given(zeta=st.one_of(_junk, st.floats(0.0, 0.99), st.sampled_from([[0.01] * 8, [0.01] * 3, [0.01, NAN] * 4, []])),
       rz=st.one_of(st.just(0.0), _junk, st.floats(0.0, 0.99)),
       tu=st.one_of(st.just(1.0), _junk, st.floats(1e-3, 1e3)),
       residual=st.one_of(st.booleans(), _junk),
       shift=st.one_of(st.none(), _junk, st.floats(0.5, 100.0)))
def test_modal_plant_scalars_refused_by_name_or_accepted(grid, zeta, rz, tu, residual, shift):
    s, modes, ports, _ = grid
    ok_zeta = (_in(zeta, 0, 1, high_open=True) or (isinstance(zeta, list) and len(zeta) >= 8
                                                    and all(_in(z, 0, 1, high_open=True) for z in zeta)))
    ok_shift = shift is None or (_real(shift) and (shift > 0 or (shift == 0 and residual is False)))
    valid = (ok_zeta and _in(rz, 0, 1, high_open=True) and _in(tu, 0, math.inf, low_open=True)
             and isinstance(residual, bool) and ok_shift)
    out = _outcome(lambda: modal_plant(s, modes, ports, ports, zeta, residual=residual, residual_zeta=rz, shift=shift,
                                       time_unit=tu),
                   valid, "zeta", "residual", "time_unit", "shift")
    if out is not None:
        assert isinstance(out, ModalPlant) and np.all(np.isfinite(out.plant.A))


_labels = st.one_of(_junk, st.sampled_from(["w0_0", "w1_1", "tx0_0", "zz", "", "W0_0"]),
                    st.lists(st.sampled_from(["w0_0", "w2_2", "w1_1", "tx1_1", "ty0_0", "nope", "", 3]), max_size=3))


@_FEW
@given(acts=_labels, sens=_labels)
def test_modal_plant_labels_refused_by_name_or_accepted(grid, acts, sens):
    s, modes, _, _ = grid
    known, massless = set(s.dof_labels), set(s.massless)

    def ok(v):
        if isinstance(v, str):
            return v in known
        return isinstance(v, list) and all(isinstance(x, str) and x in known for x in v) and len(set(v)) == len(v)

    def named(v):
        return {v} if isinstance(v, str) else set(v)

    valid = ok(acts) and ok(sens) and not (named(acts) & massless and named(sens) & massless)
    _outcome(lambda: modal_plant(s, modes, acts, sens, 0.01), valid, "actuator", "sensor")


@_FEW
@given(which=st.sampled_from(["structure", "modes"]), bad=st.one_of(_junk, st.sampled_from(["M", (1, 2)])))
def test_modal_plant_objects_of_the_wrong_kind(grid, which, bad):
    s, modes, ports, _ = grid
    args = {"structure": s, "modes": modes} | {which: bad}
    _outcome(lambda: modal_plant(args["structure"], args["modes"], ports, ports, 0.01), False, which)


# ------------------------------------------------------------------ ssclib.laws.modal_checks, spillover

_gains = st.one_of(_junk, st.sampled_from([np.eye(3), np.ones(2), np.full((2, 2), NAN), [[0.1, INF], [0, 0.1]],
                                           [["a", "b"], ["c", "d"]], np.zeros((2, 0))]),
                   st.floats(-1, 1).map(lambda x: np.array([[0.1, x], [x, 0.1]])))


def _ok_gain(D) -> bool:
    try:
        a = np.asarray(D, dtype=float)
    except (TypeError, ValueError):
        return False
    return a.shape == (2, 2) and bool(np.all(np.isfinite(a))) and not isinstance(D, (str, bool))


@_FEW
@given(D=_gains, modes=_indices, n_modes=st.one_of(_junk, st.integers(1, 8)))
def test_modal_checks_and_scan_refuse_gains_modes_and_counts_by_name(grid, D, modes, n_modes):
    _, _, _, mp = grid
    _outcome(lambda: modal_roots(mp, D), _ok_gain(D), "rate gain D")
    _outcome(lambda: modal_damping_and_gradient(mp, D, modes), _ok_gain(D) and _index_list(modes, 8),
             "rate gain D", "modes (0-based retained modes)")
    _outcome(lambda: spillover_scan(mp, np.eye(2) * 0.1, n_modes), _count(n_modes, 1, 8), "n_modes")
    if not _ok_gain(D):
        _outcome(lambda: spillover_scan(mp, D, 3), False, "rate gain D")


@_FEW
@given(k=st.one_of(st.none(), _junk, st.integers(1, 4)), checked=_indices)
def test_modal_convergence_refuses_k_and_checked_by_name(grid, k, checked):
    s, modes, ports, _ = grid
    kk = 4 if k is None else k
    valid = (k is None or _count(k, 1, 4)) and _index_list(checked, kk if _count(kk, 1, 4) else 0)
    if not _count(kk, 1, 4):
        valid = False
    _outcome(lambda: modal_convergence(s, modes, ports, ports, 0.01, 0.1 * np.eye(2), checked, k=k), valid,
             "k (retained modes)", "2 k", "checked modes")


def test_modal_checks_refuse_objects_of_the_wrong_kind(grid):
    s, modes, ports, mp = grid
    with pytest.raises(TypeError, match="modal must be a ModalPlant"):
        modal_roots(mp.plant, np.eye(2))
    with pytest.raises(TypeError, match="structure must have M, K"):
        dense_counterpart("s", mp)
    with pytest.raises(ValueError, match="of 27 DOF, not 48"):
        dense_counterpart(space_grid(3), mp)
    c = modal_convergence(s, modes, ports, ports, 0.01, 0.1 * np.eye(2), [0, 1])
    for tol in (NAN, -1.0, 0.0):
        with pytest.raises(ValueError, match="tol"):
            c.converged(tol)


@_FEW
@given(n_r=st.one_of(_junk, st.integers(1, 8), st.lists(st.integers(-1, 9), min_size=0, max_size=3)),
       alpha=st.one_of(st.just(0.1), _junk, st.floats(1e-3, 1.0)),
       ratio=st.one_of(st.just(3.0), _junk), xtol=st.one_of(st.just(1e-12), _junk))
def test_reduced_modal_lqg_refuses_counts_and_settings_by_name(grid, n_r, alpha, ratio, xtol):
    _, _, _, mp = grid
    if _count(n_r, 1, 8):
        n = int(n_r)
    elif isinstance(n_r, list) and n_r and all(_count(j, 0, 7) for j in n_r) and len(set(n_r)) == len(n_r):
        n = len(n_r)
    else:
        n = None
    if n is None:  # the weights do not matter: the count is refused first
        n = 1
        valid_n = False
    else:
        valid_n = True
    # alpha given: the ratio and xtol of the rule are still checked
    valid = valid_n and _in(alpha, 0, math.inf, low_open=True) and _in(ratio, 0, math.inf, low_open=True) \
        and _in(xtol, 0, math.inf, low_open=True)
    try:
        out = reduced_modal_lqg(mp, n_r, np.eye(2 * n), np.eye(2), np.eye(2 * n), np.eye(2), alpha=alpha, ratio=ratio,
                                alpha_xtol=xtol)
    except (TypeError, ValueError) as exc:
        _refused_well(exc, "n_reduced", "alpha", "ratio", "xtol")
        # the rule's settings are used only when alpha is not given: their check may come later
        assert not valid or "ratio" in str(exc) or "xtol" in str(exc), exc
    else:
        assert valid_n and _in(alpha, 0, math.inf, low_open=True), "invalid input accepted"
        assert out.n_reduced == n


def test_reduced_modal_lqg_refuses_weights_of_the_wrong_shape(grid):
    _, _, _, mp = grid
    for Q, R, W, V, match in ((np.eye(3), np.eye(2), np.eye(4), np.eye(2), "state weight Q"),
                              (np.eye(4), -np.eye(2), np.eye(4), np.eye(2), "control weight R"),
                              (np.eye(4), np.eye(2), np.full((4, 4), NAN), np.eye(2), "process noise W"),
                              (np.eye(4), np.eye(2), np.eye(4), np.eye(3), "measurement noise V")):
        with pytest.raises(ValueError, match=match):
            reduced_modal_lqg(mp, 2, Q, R, W, V, alpha=0.1)
    for bracket, widen, match in (((1.0, 0.1), None, "bracket"), ("ab", None, "bracket"),
                                  ((1e-3, 1.0), (0.1, 0.5), "widen_to")):
        with pytest.raises((TypeError, ValueError), match=match):
            reduced_modal_lqg(mp, 2, np.eye(4), np.eye(2), np.eye(4), np.eye(2), bracket=bracket, widen_to=widen)


# ------------------------------------------------------------------ ssclib.laws.placement


@_FEW
@given(pairs=_labels, cands=st.one_of(st.none(), _labels))
def test_modal_participation_refuses_labels_by_name(grid, pairs, cands):
    s, modes, _, _ = grid
    known = set(s.dof_labels)

    def ok(v):
        if isinstance(v, str):
            return v in known
        return isinstance(v, list) and bool(v) and all(isinstance(x, str) and x in known for x in v) \
            and len(set(v)) == len(v)

    out = _outcome(lambda: modal_participation(modes, s, pairs, cands), ok(pairs) and (cands is None or ok(cands)),
                   "pairs", "candidates")
    if out is not None:
        assert out.shape == (8,) and np.all((out >= 0) & (out <= 1))


@_FEW
@given(k_pairs=st.one_of(_junk, st.integers(1, 9)),
       target=st.one_of(st.none(), _junk, st.integers(1, 8), st.lists(st.integers(-1, 10), max_size=3)))
def test_propose_pairs_refuses_counts_and_targets_by_name(grid, k_pairs, target):
    s, modes, _, _ = grid
    ok_target = (target is None or _count(target, 1, 8)
                 or (isinstance(target, list) and bool(target) and all(_count(j, 1, 8) for j in target)))
    out = _outcome(lambda: propose_pairs(modes, k_pairs, target, labels=s), _count(k_pairs, 1, 9) and ok_target,
                   "k_pairs", "target_modes")
    if out is not None:
        assert len(out) == k_pairs and set(out) <= set(translation_dofs(s))


@_FEW
@given(labels=_labels)
def test_check_dof_labels_refuses_by_name(grid, labels):
    s, _, _, _ = grid
    known = set(s.dof_labels)
    valid = (labels in known) if isinstance(labels, str) else (
        isinstance(labels, list) and bool(labels) and all(isinstance(x, str) and x in known for x in labels)
        and len(set(labels)) == len(labels))
    _outcome(lambda: check_dof_labels(labels, "pairs", s.dof_labels), valid, "pairs")


# ------------------------------------------------------------------ ssclib.study.large_rules: LargeSettings

_COUNTS = {"n_controlled": (1, 40), "k_design": (6, math.inf), "n_scan": (6, math.inf), "lq_r_grid": (2, math.inf),
           "max_dropped": (0, math.inf), "n_starts": (1, math.inf), "maxiter": (1, math.inf),
           "local_samples": (0, math.inf)}
_RATIOS = {"zeta_floor": (True, True), "zeta": (False, True), "reach_tol": (False, True)}
_POSITIVE = ("time_unit", "lq_r_xtol", "kalman_ratio", "kalman_w", "kalman_v", "alpha_xtol", "tol", "screen_tol",
             "feas_tol", "active_tol")
_OPTIONAL = {"zeta_unmodelled": lambda v: _in(v, 0, 1, high_open=True), "lq_r": lambda v: _in(v, 0, math.inf, True),
             "time_budget": lambda v: _in(v, 0, math.inf, True), "sigma": _real,
             "k_scan": lambda v: _count(v, 200)}


def _setting_ok(name, v) -> bool:
    if name in _COUNTS:
        return _count(v, *_COUNTS[name])
    if name in _RATIOS:
        return _in(v, 0, 1, *_RATIOS[name])
    if name in _POSITIVE:
        return _in(v, 0, math.inf, low_open=True)
    if name in _OPTIONAL:
        return v is None or _OPTIONAL[name](v)
    if name == "accept_unpolished":
        return isinstance(v, bool)
    raise AssertionError(name)


@_FEW
@given(name=st.sampled_from(sorted([*_COUNTS, *_RATIOS, *_POSITIVE, *_OPTIONAL, "accept_unpolished"])),
       value=st.one_of(_junk, st.integers(0, 300), st.floats(0.0, 1.0)))
def test_large_settings_scalars_refused_by_name_or_kept(name, value):
    out = _outcome(lambda: LargeSettings(**{name: value}), _setting_ok(name, value), name)
    if out is not None:
        assert getattr(out, name) == value


@pytest.mark.parametrize("name, value, ok", [
    ("lq_r_bounds", (1e-3, 1e3), True), ("lq_r_bounds", (1.0, 0.1), False), ("lq_r_bounds", (0.0, 1.0), False),
    ("lq_r_bounds", (NAN, 1.0), False), ("lq_r_bounds", "ab", False), ("lq_r_bounds", (1, 2, 3), False),
    ("lq_r_widen_to", None, True), ("lq_r_widen_to", (1e-3, 1.0), False), ("lq_r_widen_to", (1e-20, INF), False),
    ("alpha_bracket", (1e-2, 0.5), True), ("alpha_bracket", (-1.0, 1.0), False), ("alpha_bracket", 0.5, False),
    ("alpha_widen_to", (0.1, 10.0), False), ("alpha_widen_to", None, True), ("q_bounds", (1.0, 0.5), False),
    ("q_bounds", None, False), ("q_bounds", (1e-6, 1.0), True)])
def test_large_settings_brackets(name, value, ok):
    _outcome(lambda: LargeSettings(**{name: value}), ok, name)


def test_large_settings_relations_named():
    for kw, match in (({"k_design": 5}, r"k_design \(5\) must be at least n_controlled \(6\)"),
                      ({"n_scan": 5}, r"n_scan \(5\) must be at least n_controlled"),
                      ({"k_scan": 199}, r"k_scan \(199\) must be at least n_scan \(200\)")):
        with pytest.raises(ValueError, match=match):
            LargeSettings(**kw)


# ------------------------------------------------------------------ ssclib.study.large, large_rules


@_FEW
@given(k=st.one_of(st.none(), _junk, st.integers(1, 8)), settings_=st.one_of(st.none(), _junk, st.just({})),
       acts=_labels)
def test_large_modal_plant_refuses_by_name_or_builds(grid, small, k, settings_, acts):
    s, modes, _, _ = grid
    known = set(s.dof_labels) - set(s.massless)
    ok_acts = (acts in known) if isinstance(acts, str) else (
        isinstance(acts, list) and bool(acts) and all(isinstance(x, str) and x in known for x in acts)
        and len(set(acts)) == len(acts))
    # k = 1 keeps the zero mode only: its residual needs a shift (refused, naming it)
    valid = (k is None or _count(k, 2, 8)) and settings_ is None and ok_acts
    out = _outcome(lambda: large_modal_plant(s, modes, acts, settings_, k=k), valid,
                   "k (modes retained)", "settings", "actuators", "shift", "sensor")
    if out is not None:
        assert out.n_retained == (8 if k is None else k)


@_FEW
@given(controlled=_indices)
def test_large_lqg_refuses_controlled_modes_by_name(grid, small, design_model, controlled):
    s, modes, ports, _ = grid
    if controlled is None or _index_list(controlled, small.n_controlled):  # valid: covered by test_study_large
        return
    _outcome(lambda: large_lqg(s, modes, ports, design_model, small, controlled=controlled), False, "controlled")


@_FEW
@given(which=st.sampled_from(["floors", "initial", "keep"]), value=_indices)
def test_large_lqdrf_and_mfdrf_refuse_mode_lists_by_name(design_model, small, which, value):
    size = design_model.size  # 6 modes + 2 residual
    if which == "keep":
        bad = not _index_list(value, size) or not {0, 1} <= set(value)  # the default floors must be kept
    else:
        bad = not _index_list(value, size)
    if value is None or not bad:  # valid (None: the default): the design runs, covered by test_study_large
        return
    _outcome(lambda: large_lqdrf(design_model, 1.0, small, **{which: value}), False, which)
    if which == "floors":
        _outcome(lambda: large_mfdrf(design_model, small, floors=value), False, "floors")


@_FEW
@given(r=st.one_of(_junk, st.floats(-1.0, 0.0)),
       settings_=st.one_of(_junk, st.just({})).filter(lambda v: v is not None))  # None: the defaults, valid
def test_large_drf_designs_refuse_weight_and_settings_by_name(design_model, r, settings_):
    _outcome(lambda: large_lqdrf(design_model, r, settings_), False, "r (control weight)", "settings")
    _outcome(lambda: large_mfdrf(design_model, settings_), False, "settings")


@_FEW
@given(acts=_labels, settings_=st.one_of(st.none(), _junk))
def test_large_designs_refuses_before_any_computation(grid, acts, settings_):
    s, _, _, _ = grid
    # the platform's 27 DOF are fewer than the default scan basis of 250: every call is refused
    _outcome(lambda: large_designs(s, acts, settings_), False, "actuators", "settings", "scan fewer modes")


@_FEW
@given(n_modes=st.one_of(st.none(), _junk, st.integers(1, 8)), tol=st.one_of(st.just(1e-3), _junk, st.floats(0, 1)),
       acts=_labels)
def test_pair_reach_refuses_by_name_or_answers(grid, n_modes, tol, acts):
    s, modes, _, _ = grid
    known = set(s.dof_labels)
    ok_acts = (acts in known) if isinstance(acts, str) else (
        isinstance(acts, list) and bool(acts) and all(isinstance(x, str) and x in known for x in acts)
        and len(set(acts)) == len(acts))
    valid = ok_acts and (n_modes is None or _count(n_modes, 1, 8)) and _in(tol, 0, 1, high_open=True)
    out = _outcome(lambda: pair_reach(s, modes, acts, n_modes, tol), valid, "actuators", "n_modes", "reach_tol")
    if out is not None:
        assert len(out) == (8 if n_modes is None else n_modes)
        assert set(out["reached"]) <= {"yes", "no"}


@_FEW
@given(floors=_indices, zf=st.one_of(st.just(0.03), _junk, st.floats(0, 1)))
def test_ray_damping_refuses_by_name_or_answers(design_model, floors, zf):
    valid = _index_list(floors, design_model.n_retained) and _in(zf, 0, 1, low_open=True, high_open=True)
    out = _outcome(lambda: ray_damping(design_model, floors, zf), valid, "floors", "zeta_floor")
    if out is not None:
        assert out.shape == (len(floors),) and np.all(out >= 0)


# ------------------------------------------------------------------ ssclib.core.sparse


_matrices = st.sampled_from(["identity", "complex", "nan", "inf", "rect", "1d", "str", "none", "3x3 list", "asym",
                             "2x2", "neg", "empty"])


def _matrix(kind: str):
    I3 = sp.identity(3, format="csr")
    return {"identity": I3, "complex": I3 * (1 + 0j), "nan": I3 * NAN, "inf": I3 * INF,
            "rect": sp.csr_array(np.ones((3, 2))), "1d": np.ones(3), "str": "M", "none": None,
            "3x3 list": np.eye(3).tolist(), "asym": sp.csr_array(np.triu(np.ones((3, 3)))), "2x2": sp.identity(2),
            "neg": -I3, "empty": sp.csr_array((0, 0))}[kind]


@_FEW
@given(m=_matrices, k=_matrices, labels=st.one_of(_labels, st.just(["a", "b", "c"]), st.just(("a", "a", "b"))),
       info=st.one_of(st.just({}), st.none(), st.lists(st.integers(), max_size=1)))
def test_sparse_structure_refuses_matrices_labels_and_info_by_name(m, k, labels, info):
    ok_m = m in ("identity", "3x3 list")
    ok_k = k in ("identity", "3x3 list", "neg")  # definiteness is lowest_modes' check, not the constructor's
    ok_labels = isinstance(labels, (list, tuple)) and len(labels) == 3 and len(set(labels)) == 3 \
        and all(isinstance(x, str) and x for x in labels)
    valid = ok_m and ok_k and ok_labels and isinstance(info, dict)
    _outcome(lambda: SparseStructure(_matrix(m), _matrix(k), labels, info if info is not None else None), valid,
             "mass matrix M", "stiffness matrix K", "DOF labels", "info")


@_FEW
@given(k=st.one_of(_junk, st.integers(1, 9), st.just(np.int64(3))),
       sigma=st.one_of(st.none(), _junk, st.just(-1e-3)),
       rtol=st.one_of(st.just(1e-5), _junk, st.floats(1e-8, 1.0)), sturm=st.one_of(st.booleans(), _junk))
def test_lowest_modes_refuses_by_name_or_answers(grid, k, sigma, rtol, sturm):
    s = grid[0]
    valid = _count(k, 1, s.n_finite) and (sigma is None or _real(sigma)) and _in(rtol, 0, 1, low_open=True) \
        and isinstance(sturm, bool)
    try:
        out = s.lowest_modes(k, sigma, rtol=rtol, sturm_check=sturm)
    except (TypeError, ValueError) as exc:
        # a finite shift above omega_1^2, or a tolerance too tight for the solver, is refused by name
        assert not valid or ("sigma" in str(exc) or "rtol" in str(exc) or "residual" in str(exc)), exc
        _refused_well(exc, "number of modes k", "sigma", "rtol", "sturm_check", "residual")
    else:
        assert valid, "invalid input accepted"
        assert out.omega.size == k and np.all(np.isfinite(out.Phi))


# ------------------------------------------------------------------ ssclib.study.large: the lab beam refined


def test_refinement_functions_refuse_what_is_not_a_scenario(scenario):
    from ssclib.study.refinement import lab_modal_plant, refined_scenario, refinement

    # once: AttributeError ('str' object has no attribute 'with_changes')
    for call in (lambda: refined_scenario("study", 2), lambda: lab_modal_plant(None), lambda: refinement(3, (1,))):
        with pytest.raises(TypeError, match="scenario must be an ssclib.study.Scenario"):
            call()


@_FEW
@given(n_subs=st.one_of(_junk, st.just(()), st.lists(st.one_of(st.integers(-1, 3), st.floats(0, 3)), max_size=3)),
       n_scan=st.one_of(st.just(10), _junk), k_design=st.one_of(st.just(8), _junk),
       progress=st.one_of(st.just(False), _junk))
def test_refinement_refuses_its_arguments_before_any_design(scenario, n_subs, n_scan, k_design, progress):
    from ssclib.study.refinement import refinement

    valid = (isinstance(n_subs, (list, tuple)) and bool(n_subs) and all(_count(s, 1) for s in n_subs)
             and _count(n_scan, 1) and _count(k_design, 6) and isinstance(progress, bool))
    if valid:  # a valid call designs (chapter 6 and test_study_large run it)
        return
    # once: an int n_subs raised "'int' object is not iterable", () returned an empty table, a
    # bad entry was found only after the designs of the entries before it
    _outcome(lambda: refinement(scenario, n_subs, n_scan, k_design, progress), False,
             "n_subs", "n_scan", "k_design", "progress")


@_FEW
@given(k=st.one_of(st.none(), _junk, st.integers(1, 19)), hm=st.one_of(st.just(0.0), _junk, st.floats(0, 0.9)),
       n_sub=st.one_of(_junk, st.integers(1, 3)))
def test_lab_modal_plant_and_refined_scenario_refuse_by_name(scenario, k, hm, n_sub):
    from ssclib.study.refinement import lab_modal_plant, refined_scenario

    out = _outcome(lambda: lab_modal_plant(scenario, k, hm), (k is None or _count(k, 1)) and _in(hm, 0, 1, high_open=True),
                   "k must", "higher_modes")
    if out is not None:
        assert out.n_retained == (19 if k is None else min(k, 19))
    if not _count(n_sub, 1):
        _outcome(lambda: refined_scenario(scenario, n_sub), False, "n_sub")


# ------------------------------------------------------------------ LargeDesigns: its methods' arguments


@pytest.fixture(scope="module")
def designs(grid, small):
    """A LargeDesigns of the platform's scans (its designs are not needed by the checks tested)."""
    from ssclib.study.large import LargeDesigns

    s, modes, ports, mp = grid
    scan = spillover_scan(mp, 0.1 * np.eye(2), 6)
    scans = {d: scan for d in ("open loop", "LQG", "MFDRF", "LQDRF")}
    return LargeDesigns(s.n, tuple(ports), small, modes.omega, modes, None, None, None, 1.0, scans, {})


@_FEW
@given(width=st.one_of(_junk, st.integers(20, 200)),
       design=st.one_of(_junk, st.sampled_from(["LQG", "mfdrf", "MFDRF"])),
       scans=st.one_of(_junk, st.just({}), st.just({"open loop": 1})))
def test_large_designs_methods_refuse_by_name(designs, width, design, scans):
    out = _outcome(lambda: designs.report(width), _count(width, 20), "width")
    if out is not None:
        assert max(len(line) for line in out.splitlines()) <= width
    if design != "MFDRF":  # 'LQG' has no rate gain
        _outcome(lambda: designs.gain(design), False, "rate gains are those of 'MFDRF' and 'LQDRF'")
    if scans is not None:
        _outcome(lambda: designs.table(scans), False, "scans")
    assert len(designs.table()) == 4
