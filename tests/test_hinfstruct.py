"""Structured H-infinity synthesis on problems with known answers, its gradients and bad input."""

import os
import subprocess
import sys
from pathlib import Path

import control
import numpy as np
import pytest
import scipy.linalg
import scipy.optimize as so
import slycot

import ssclib

from ssclib import study
from ssclib.optim.multistart import OptimizationError
from ssclib.robust.hinfstruct import (
    Order,
    StaticGain,
    _augment,
    _basis,
    _Problem,
    closed_loop,
    hinfstruct,
    hinfstruct_ss,
)
from ssclib.robust.compleib import compleib, compleib_names
from ssclib.robust.hinfnorm import hinfnorm


def first_order(copies=1):
    """``x' = -x + w + u``, ``z = (x, u)``, ``y = x``, ``copies`` decoupled times.

    With ``u = k x``: ``T(s) = (1, k)^T / (s + 1 - k)``, whose norm ``sqrt(1 + k^2) / (1 - k)``
    (at zero frequency) is least at ``k = -1``: ``||T|| = 1 / sqrt(2)``.
    """
    I = np.eye(copies)
    C1 = np.kron(I, [[1.0], [0.0]])
    D12 = np.kron(I, [[0.0], [1.0]])
    return -I, I, I, C1, I, np.zeros((2 * copies, copies)), D12, np.zeros((copies, copies))


def test_siso_first_order_static_optimum_is_analytic():
    r = hinfstruct(*first_order(), n_starts=3, seed=1)
    assert r.K[0, 0] == pytest.approx(-1.0, abs=1e-5)
    assert r.hinf == pytest.approx(1 / np.sqrt(2), rel=1e-8)
    assert r.peak_frequency == 0.0
    assert r.spectral_abscissa == pytest.approx(-2.0, abs=1e-4)
    assert len(r.starts) == 3 and r.stopped and r.iterations >= 1
    assert r.Ak is None


def test_decoupled_plant_with_a_diagonal_mask_and_with_ties():
    plant = first_order(2)
    diag = StaticGain(2, 2, mask=np.eye(2, dtype=bool))
    r = hinfstruct(*plant, structure=diag, n_starts=2, seed=0)
    assert r.K[0, 1] == 0.0 and r.K[1, 0] == 0.0
    np.testing.assert_allclose(np.diag(r.K), [-1.0, -1.0], atol=1e-4)
    assert r.hinf == pytest.approx(1 / np.sqrt(2), rel=1e-7)
    tied = StaticGain(2, 2, ties=np.array([[0, -1], [-1, 0]]))
    r2 = hinfstruct(*plant, structure=tied, n_starts=2, seed=0)
    assert r2.K[0, 0] == r2.K[1, 1] and r2.K[0, 1] == 0.0
    assert r2.hinf == pytest.approx(1 / np.sqrt(2), rel=1e-7)


def test_symmetric_gain_is_symmetric_and_no_worse_than_a_structured_one():
    rng = np.random.default_rng(4)
    n = 4
    A = -np.eye(n) + 0.3 * rng.standard_normal((n, n))
    B2 = rng.standard_normal((n, 2))
    plant = (A, rng.standard_normal((n, 2)), B2, np.vstack([np.eye(n), np.zeros((2, n))]), B2.T,
             None, np.vstack([np.zeros((n, 2)), np.eye(2)]), None)
    sym = hinfstruct(*plant, structure=StaticGain(2, 2, symmetric=True), n_starts=3, seed=2)
    np.testing.assert_array_equal(sym.K, sym.K.T)
    free = hinfstruct(*plant, n_starts=3, seed=2)
    assert free.hinf <= sym.hinf * (1 + 1e-6)  # the free gain has more freedom


def _random_problem(rng, n=5, nw=2, nu=2, nz=3, ny=2, structure=None):
    while True:
        A = rng.standard_normal((n, n)) - 3.0 * np.eye(n)
        if np.max(np.linalg.eigvals(A).real) < -0.5:
            break
    plant = (A, rng.standard_normal((n, nw)), rng.standard_normal((n, nu)), rng.standard_normal((nz, n)),
             rng.standard_normal((ny, n)), 0.3 * rng.standard_normal((nz, nw)),
             0.3 * rng.standard_normal((nz, nu)), 0.3 * rng.standard_normal((ny, nw)))
    if isinstance(structure, Order):
        nk = structure.n
        labels = np.arange((nk + nu) * (nk + ny)).reshape(nk + nu, nk + ny)
        return _Problem(_augment(plant, nk), _basis(labels), labels.shape, 1e-6, 1e-12), plant
    labels = np.arange(nu * ny).reshape(nu, ny)
    return _Problem(plant, _basis(labels), labels.shape, 1e-6, 1e-12), plant


@pytest.mark.parametrize("structure", [None, Order(2)])
def test_norm_gradient_matches_finite_differences(structure):
    rng = np.random.default_rng(7)
    prob, _ = _random_problem(rng, structure=structure)
    nk = structure.n if structure else 0
    theta = 0.05 * rng.standard_normal(prob.P.shape[1])
    if nk:  # a stable controller block
        K = prob.K(theta)
        K[:nk, :nk] -= 2.0 * np.eye(nk)
        theta = K.ravel()
    f, g, alpha, w = prob.hinf(theta)
    assert np.isfinite(f) and np.isfinite(w)  # a finite peak (unique: the check below holds)
    fd = np.empty_like(theta)
    for i in range(theta.size):
        e = np.zeros_like(theta)
        e[i] = 1e-6
        fd[i] = (prob.hinf(theta + e)[0] - prob.hinf(theta - e)[0]) / 2e-6
    np.testing.assert_allclose(g, fd, rtol=1e-4, atol=1e-6 * np.abs(fd).max())


def test_abscissa_gradient_matches_finite_differences():
    rng = np.random.default_rng(8)
    prob, _ = _random_problem(rng)
    theta = 0.1 * rng.standard_normal(prob.P.shape[1])
    a, g = prob.abscissa(theta)
    fd = np.array([(prob.abscissa(theta + e)[0] - prob.abscissa(theta - e)[0]) / 2e-7
                   for e in 1e-7 * np.eye(theta.size)])
    np.testing.assert_allclose(g, fd, rtol=1e-4, atol=1e-7)


def test_dynamic_controller_is_no_worse_than_static_and_stays_above_full_order_bound():
    # a lightly damped mode with a non-colocated sensor: dynamics help
    A = np.array([[0.0, 1.0, 0.0], [-4.0, -0.04, 1.0], [0.0, 0.0, -5.0]])
    B1 = np.array([[0.0], [1.0], [0.0]])
    B2 = np.array([[0.0], [0.0], [5.0]])
    C1 = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 0.0]])
    D12 = np.array([[0.0], [0.3]])
    C2 = np.array([[1.0, 0.0, 0.0]])
    D21 = np.array([[0.1]])
    plant = (A, B1, B2, C1, C2, None, D12, D21)
    static = hinfstruct(*plant, n_starts=3, seed=0)
    dyn = hinfstruct(*plant, structure=Order(2), n_starts=4, seed=0)
    assert dyn.hinf <= static.hinf * (1 + 1e-6)
    assert dyn.Ak.shape == (2, 2) and dyn.Bk.shape == (2, 1) and dyn.Ck.shape == (1, 2)
    P = control.ss(A, np.hstack([B1, B2]), np.vstack([C1, C2]),
                   np.block([[np.zeros((2, 1)), D12], [D21, np.zeros((1, 1))]]))
    _, _, gam_full, _ = control.hinfsyn(P, 1, 1)
    assert dyn.hinf >= gam_full * (1 - 1e-3)
    # the reported norm is the norm of the returned controller's closed loop
    Ak, Bk, Ck, Dk = dyn.Ak, dyn.Bk, dyn.Ck, dyn.Dk
    Acl = np.block([[A + B2 @ Dk @ C2, B2 @ Ck], [Bk @ C2, Ak]])
    Bcl = np.vstack([B1 + B2 @ Dk @ D21, Bk @ D21])
    Ccl = np.hstack([C1 + D12 @ Dk @ C2, D12 @ Ck])
    Dcl = D12 @ Dk @ D21
    assert hinfnorm(Acl, Bcl, Ccl, Dcl).norm == pytest.approx(dyn.hinf, rel=1e-8)
    sp = hinfstruct(*plant, structure=Order(1, strictly_proper=True), n_starts=2, seed=0)
    assert np.all(sp.Dk == 0.0)


def test_statespace_entry_point_and_closed_loop():
    plant = first_order()
    A, B1, B2, C1, C2, D11, D12, D21 = plant
    P = control.ss(A, np.hstack([B1, B2]), np.vstack([C1, C2]), np.block([[D11, D12], [D21, np.zeros((1, 1))]]))
    r = hinfstruct_ss(P, 1, 1, n_starts=2, seed=0)
    assert r.hinf == pytest.approx(1 / np.sqrt(2), rel=1e-8)
    assert control.norm(r.closed_loop(), p="inf", method="slycot") == pytest.approx(r.hinf, rel=1e-6)
    P22 = control.ss(P.A, P.B, P.C, P.D + np.block([[np.zeros((2, 2))], [np.array([[0.0, 1.0]])]]))
    with pytest.raises(ValueError, match="D22"):
        hinfstruct_ss(P22, 1, 1)


def test_parallel_starts_give_the_serial_result():
    plant = first_order(2)
    a = hinfstruct(*plant, n_starts=3, seed=5, n_jobs=1)
    b = hinfstruct(*plant, n_starts=3, seed=5, n_jobs=2)
    np.testing.assert_allclose(a.start_values, b.start_values, rtol=1e-12)


def test_bad_input():
    plant = first_order()
    unstab = ([[1.0]], [[1.0]], [[0.0]], [[1.0]], [[1.0]], None, [[1.0]], None)  # u does not act
    with pytest.raises(OptimizationError, match="no start of 2 stabilized"):
        hinfstruct(*unstab, n_starts=2, seed=0, maxit=30)
    with pytest.raises(ValueError, match="B2 must be 1 x any"):
        hinfstruct(plant[0], plant[1], np.ones((2, 1)), *plant[3:])
    with pytest.raises(ValueError, match="NaN"):
        hinfstruct(plant[0], [[np.nan]], *plant[2:])
    with pytest.raises(ValueError, match="2 x 2 gain but the plant has 1 controls"):
        hinfstruct(*plant, structure=StaticGain(2, 2))
    with pytest.raises(ValueError, match="symmetric StaticGain needs"):
        StaticGain(2, 3, symmetric=True)
    with pytest.raises(TypeError, match="structure must be"):
        hinfstruct(*plant, structure="diagonal")
    with pytest.raises(ValueError, match="no free parameter"):
        hinfstruct(*plant, structure=StaticGain(1, 1, mask=np.zeros((1, 1), bool)))
    with pytest.raises(ValueError, match="n_starts"):
        hinfstruct(*plant, n_starts=0)


def test_closed_loop_formula():
    rng = np.random.default_rng(3)
    prob, plant = _random_problem(rng)
    K = rng.standard_normal((2, 2))
    Acl, Bcl, Ccl, Dcl = closed_loop(*plant, K)
    A, B1, B2, C1, C2, D11, D12, D21 = plant
    np.testing.assert_allclose(Acl, A + B2 @ K @ C2)
    np.testing.assert_allclose(Dcl, D11 + D12 @ K @ D21)
    np.testing.assert_allclose(Bcl, B1 + B2 @ K @ D21)
    np.testing.assert_allclose(Ccl, C1 + D12 @ K @ C2)


# --------------------------------------------------------------------------- COMPleib plants
def _slicot_norm(plant, K):
    """``||T||_inf`` of the loop closed by ``K`` by SLICOT AB13DD (``inf`` if unstable)."""
    return _ab13dd(*closed_loop(*plant, K))


def _ab13dd(A, B, C, D):
    """``||C (sI - A)^-1 B + D||_inf`` by SLICOT AB13DD (``inf`` if ``A`` is not stable)."""
    if np.max(np.linalg.eigvals(A).real) >= 0:
        return np.inf
    n, m, p = A.shape[0], B.shape[1], C.shape[0]
    jobd = "D" if np.any(D) else "Z"
    return slycot.ab13dd("C", "I", "N", jobd, n, m, p, A, np.eye(n), B, C, D, tol=1e-10)[0]


def test_compleib_data_file():
    assert set(compleib_names()) == {"AC2", "AC4", "AC7", "AC15", "AC17", "HE1", "HE4", "REA1"}
    # (n, nu, ny) as COMPleib.m defines them
    dims = {"AC2": (5, 3, 3), "AC4": (4, 1, 2), "AC7": (9, 1, 2), "AC15": (4, 2, 3), "AC17": (4, 1, 2),
            "HE1": (4, 2, 1), "HE4": (8, 4, 6), "REA1": (4, 2, 3)}
    for name, (n, nu, ny) in dims.items():
        p = compleib(name)
        assert p.A.shape == (n, n) and p.B2.shape == (n, nu) and p.C2.shape == (ny, n)
        assert p.origin and not p.A.flags.writeable
        # published static optima (HIFOO and hinfstruct) exist for AC15 and HE4 only
        assert (len(p.published) == 2) == (name in ("AC15", "HE4"))
        for v in p.published:
            assert v.hinf > 0 and v.method and "NeurIPS 2023" in v.reported_in and "github.com" in v.read_from
        assert p.best_published == min((v.hinf for v in p.published), default=None)
    # all but AC15 and AC17 are not asymptotically stable open loop (AC2 has an eigenvalue at
    # zero): the stabilization phase is exercised
    assert sum(np.max(np.linalg.eigvals(compleib(k).A).real) >= 0 for k in dims) == 6
    with pytest.raises(KeyError, match="AC4"):
        compleib("AC99")


@pytest.mark.parametrize("name", ["AC4", "AC7", "AC17"])
def test_compleib_two_gain_problems_reach_the_exhaustive_search_optimum(name):
    p = compleib(name)
    r = hinfstruct(*p.matrices, n_starts=3, seed=0)
    assert r.spectral_abscissa < 0
    assert _slicot_norm(p.matrices, r.K) == pytest.approx(r.hinf, rel=1e-6)
    # independent of hinfstruct's norm and optimizer: a 41 x 41 grid of gains over a box three
    # times the size of the gain found, by SLICOT's norm, the best three polished by Nelder-Mead
    R = 3.0 * np.abs(r.K).max()
    grid = np.linspace(-R, R, 41)
    vals = np.array([[_slicot_norm(p.matrices, np.array([[a, b]])) for b in grid] for a in grid])
    best = np.inf
    for i in np.argsort(vals.ravel())[:3]:
        x0 = np.array([grid[i // 41], grid[i % 41]])
        res = so.minimize(lambda x: _slicot_norm(p.matrices, x.reshape(1, 2)), x0, method="Nelder-Mead",
                          options=dict(xatol=1e-10, fatol=1e-12, maxiter=4000))
        best = min(best, res.fun)
    assert abs(r.hinf - best) / best < 0.01
    assert r.hinf <= best * (1 + 1e-4)


@pytest.mark.parametrize("name", ["AC2", "HE1"])
def test_compleib_multigain_problems_reach_a_repeatable_optimum(name):
    p = compleib(name)
    r = hinfstruct(*p.matrices, n_starts=4, seed=1)
    vals = np.sort(r.start_values)
    assert r.spectral_abscissa < 0
    assert vals[1] <= vals[0] * (1 + 1e-3)  # two starts end at the same value
    assert _slicot_norm(p.matrices, r.K) == pytest.approx(r.hinf, rel=1e-6)
    if name == "AC2":  # a bounded optimum: no small change of the gain lowers the norm
        rng = np.random.default_rng(0)
        for _ in range(30):
            dK = 1e-3 * np.abs(r.K).max() * rng.standard_normal(r.K.shape)
            assert _slicot_norm(p.matrices, r.K + dK) >= r.hinf * (1 - 1e-7)


def test_compleib_rea1_has_several_local_optima_and_the_least_is_returned():
    # a nonconvex problem: the starts end at different local minima
    p = compleib("REA1")
    r = hinfstruct(*p.matrices, n_starts=10, seed=1)
    vals = r.start_values
    assert r.hinf == pytest.approx(vals.min(), rel=1e-9)
    assert vals.max() > vals.min() * 1.02  # at least two distinct local optima
    assert _slicot_norm(p.matrices, r.K) == pytest.approx(r.hinf, rel=1e-6)


def _state_feedback_bound(p):
    """The optimal H-infinity norm with the whole state measured, a lower bound for every output
    feedback (static or dynamic): bisection on the stabilizing solution ``X >= 0`` of
    ``A'X + XA + C1'C1 - X (B2 (D12'D12)^-1 B2' - B1 B1' / g^2) X = 0`` (``D11 = 0``,
    ``C1'D12 = 0``), by SciPy's Riccati solver with the indefinite weight ``diag(-g^2 I, D12'D12)``.
    Returns the bound and the state-feedback gain at 1 % above it."""
    assert not p.D11.any() and not (p.C1.T @ p.D12).any()
    B, R2 = np.hstack([p.B1, p.B2]), p.D12.T @ p.D12

    def riccati(g):
        R = np.block([[-g**2 * np.eye(p.B1.shape[1]), np.zeros((p.B1.shape[1], R2.shape[0]))],
                      [np.zeros((R2.shape[0], p.B1.shape[1])), R2]])
        try:
            X = scipy.linalg.solve_continuous_are(p.A, B, p.C1.T @ p.C1, R)
        except (np.linalg.LinAlgError, ValueError):
            return None
        return X if np.linalg.eigvalsh((X + X.T) / 2).min() >= -1e-9 * np.abs(X).max() else None

    lo, hi = 1e-6, 1e6
    assert riccati(hi) is not None
    for _ in range(80):
        mid = np.sqrt(lo * hi)
        lo, hi = (lo, mid) if riccati(mid) is not None else (mid, hi)
    F = -np.linalg.solve(R2, p.B2.T @ riccati(1.01 * lo))
    return lo, F


@pytest.mark.parametrize("name, kwargs", [
    ("AC15", dict(n_starts=4, seed=0)),
    # the optimum's gains are large (entries near 100): random starts of that size find it
    ("HE4", dict(n_starts=3, seed=0, start_scale=20.0, maxit=1000)),
])
def test_compleib_reaches_the_published_static_optimum(name, kwargs):
    # AC15, HE4: HIFOO's and MATLAB hinfstruct's static optima of Table 1 of Guo et al.
    # (NeurIPS 2023), read from the paper's repository; u = K y there as here
    p = compleib(name)
    r = hinfstruct(*p.matrices, **kwargs)
    assert r.spectral_abscissa < 0
    assert _slicot_norm(p.matrices, r.K) == pytest.approx(r.hinf, rel=1e-6)
    for v in p.published:
        assert abs(r.hinf / v.hinf - 1) <= 0.01, (v.method, v.hinf, r.hinf)
    # D21 = 0: hinfsyn's rank condition fails, so the lower bound is the state-feedback optimum,
    # checked by closing its gain (the norm at 1 % above the bound is at most that level)
    bound, F = _state_feedback_bound(p)
    Ccl = p.C1 + p.D12 @ F
    assert _ab13dd(p.A + p.B2 @ F, p.B1, Ccl, np.zeros((Ccl.shape[0], p.B1.shape[1]))) <= 1.01 * bound
    assert r.hinf >= bound * (1 - 1e-6)


_HINFSYN = """
import numpy as np, control
from ssclib.robust.compleib import compleib
p = compleib("{name}")
nz, ny, nu = p.C1.shape[0], p.C2.shape[0], p.B2.shape[1]
P = control.ss(p.A, np.hstack([p.B1, p.B2]), np.vstack([p.C1, p.C2]),
               np.block([[p.D11, p.D12], [p.D21, np.zeros((ny, nu))]]))
print(control.hinfsyn(P, ny, nu)[2])
"""


@pytest.mark.slow
def test_compleib_ac4_stays_above_the_full_order_hinfsyn_optimum():
    # hinfsyn's rank conditions (D12 full column rank, D21 full row rank) hold for AC4 only of
    # the shipped problems; it runs in a subprocess with a timeout (it can hang on others)
    p = compleib("AC4")
    assert np.linalg.matrix_rank(p.D12) == p.D12.shape[1] and np.linalg.matrix_rank(p.D21) == p.D21.shape[0]
    env = dict(os.environ, PYTHONPATH=str(Path(ssclib.__file__).parents[1]))
    try:
        out = subprocess.run([sys.executable, "-c", _HINFSYN.format(name="AC4")], capture_output=True,
                             text=True, timeout=180, env=env, check=True)
    except subprocess.TimeoutExpired:
        pytest.skip("control.hinfsyn did not return within 180 s")
    gam_full = float(out.stdout.strip().splitlines()[-1])
    static = hinfstruct(*p.matrices, n_starts=3, seed=0)
    dyn = hinfstruct(*p.matrices, structure=Order(2), n_starts=4, seed=0)
    assert static.hinf >= dyn.hinf * (1 - 1e-6)
    assert dyn.hinf >= gam_full * (1 - 1e-4)
    assert static.hinf >= gam_full * (1 - 1e-4)


@pytest.mark.slow
def test_lab_size_colocated_design(scenario):
    # the laboratory's size: 19 modes (38 states), 3 colocated force actuators and velocity
    # sensors; w = forces at the actuators, z = the displacements there and the weighted forces
    P = study.lab.models(scenario, 0.02).full
    A, B, C = np.array(P.A), np.array(P.B), np.array(P.C)
    Cd = np.array(P.displacement_rows(["w5", "w7", "w9"]))
    open_loop = hinfnorm(A, B, Cd).norm
    rho = 0.1 * open_loop / np.linalg.norm(B, 2)
    C1 = np.vstack([Cd, np.zeros((3, 38))])
    D12 = np.vstack([np.zeros((3, 3)), rho * np.eye(3)])
    for structure in (StaticGain(3, 3, symmetric=True), StaticGain(3, 3, mask=np.eye(3, dtype=bool))):
        r = hinfstruct(A, B, B, C1, C, None, D12, None, structure=structure, n_starts=4, seed=0, n_jobs=2)
        assert r.hinf < 0.8 * open_loop
        assert np.max(np.linalg.eigvals(A + B @ r.K @ C).real) < 0  # every one of the 19 modes
        assert np.isclose(r.start_values, r.hinf, rtol=1e-4).sum() >= 2
        assert r.elapsed < 60.0  # about 5 s on the book's 2-core machine
