"""Tests of ssclib.optim: multistart with the evidence of a local optimum, and the SUMT settings
and penalty functions, on a problem whose optimum is known, and the errors of bad input."""

import numpy as np
import pytest

from ssclib.optim import (
    OptimizationError,
    SUMTOptions,
    extended_penalty,
    max_violation,
    minimise_penalty_function,
    solve_multistart,
    optimum_evidence,
    penalty_multipliers,
    solve_local,
)


class Parabola:
    """``min t`` s.t. ``g0 = 2 - x >= 0`` (hard) and ``g1 = t - (x - 1)^2 - 0.5 >= 0``.

    The optimum is ``x = 1``, ``t = 0.5`` with ``g1`` active (multiplier 1) and ``g0`` not.
    Variables ``z = [x, t]``: one gain-like variable (``P = 1``) and the objective.
    """

    n_var, obj_index, P, n_hard = 2, 1, 1, 1
    names = ("x <= 2", "t above the parabola")
    free_indices = (0,)

    def __init__(self):
        self.nfev = self.njev = 0
        self.eager = False

    def _evaluate(self, z, grad):
        x, t = z
        g = np.array([2.0 - x, t - (x - 1.0) ** 2 - 0.5])
        jac = np.array([[-1.0, 0.0], [-2.0 * (x - 1.0), 1.0]]) if grad else None
        return g, jac

    def values(self, z):
        self.nfev += 1
        return self._evaluate(z, False)[0]

    def jacobian(self, z):
        self.njev += 1
        return self._evaluate(z, True)[1]

    def fd_jacobian(self, z, h=1e-6):
        return np.column_stack([(self.values(z + h * e) - self.values(z - h * e)) / (2 * h) for e in np.eye(2)])

    def objective_grad(self):
        return np.array([0.0, 1.0])

    def bounds(self):
        return [(None, None), (None, None)]

    def bound_constraints(self, z):
        return []

    def natural_objective(self, z):
        return float(z[1])

    def true_objective(self, z):
        return (z[0] - 1.0) ** 2 + 0.5

    def describe(self, z, i):
        return self.names[i]


def _starts(n=3):
    return [(Parabola(), np.array([x0, 5.0])) for x0 in np.linspace(-1.0, 1.8, n)]


@pytest.mark.parametrize("gradient", ["analytic", "fd"])
@pytest.mark.parametrize("method", ["SLSQP", "trust-constr"])
def test_multistart_finds_the_known_optimum(gradient, method):
    out = solve_multistart(lambda p, z: (p, z), _starts(), gradient, method, 1e-10, 200, 1e-8, 1e-6)
    np.testing.assert_allclose(out.z, [1.0, 0.5], atol=1e-4)
    assert out.failed_starts == [] and out.counts["nfev"] > 0
    ev = optimum_evidence(out.problem, out.z, active_tol=1e-6, n_samples=40, seed=0)
    assert ev["active"] == ("t above the parabola",)
    assert ev["multipliers"]["t above the parabola"] == pytest.approx(1.0, abs=1e-6)
    assert ev["kkt_residual"] < 1e-6 and ev["max_violation"] < 1e-8
    assert ev["local_improvement"] <= 1e-6 and ev["local_feasible"] == 40


def test_an_infeasible_problem_raises_optimization_error():
    class Infeasible(Parabola):
        names = ("x <= 2", "-1 - x^2 >= 0 (never met)", "t above the parabola")

        def _evaluate(self, z, grad):
            g, jac = super()._evaluate(z, grad)
            return np.array([g[0], -1.0 - z[0] ** 2, g[1]]), (None if jac is None else np.vstack([jac[0], [-2 * z[0], 0], jac[1]]))

    starts = [(Infeasible(), np.array([0.0, 1.0]))]
    with pytest.raises(OptimizationError, match="no feasible optimum from any of 1 starts"):
        solve_multistart(lambda p, z: (p, z), starts, "analytic", "SLSQP", 1e-8, 50, 1e-8, 1e-6)


@pytest.mark.parametrize("change, error, match", [
    ({"gradient": "exact"}, ValueError, "gradient must be one of 'analytic', 'fd'; got 'exact'"),
    ({"method": "bogus"}, ValueError, "method must be one of 'SLSQP', 'trust-constr'; got 'bogus'"),
    ({"tol": 0.0}, ValueError, "tol must be a positive finite number"),
    ({"tol": np.nan}, ValueError, "tol must be a positive finite number"),
    ({"maxiter": 2.5}, TypeError, "maxiter must be an integer, got 2.5"),
    ({"maxiter": 0}, ValueError, "maxiter must be an integer >= 1"),
    ({"z0": [0.0, np.nan]}, ValueError, "start z0 contains NaN"),
    ({"z0": [0.0]}, ValueError, "start z0 must have 2 entries, got 1"),
    ({"problem": object()}, TypeError, "problem must be a scaled design problem .* has no values, jacobian"),
])
def test_solve_local_bad_arguments(change, error, match):
    # gradient="exact" used to fall back to finite differences silently
    args = {"problem": Parabola(), "z0": [0.0, 5.0], "gradient": "analytic", "method": "SLSQP", "tol": 1e-8,
            "maxiter": 50}
    args.update(change)
    with pytest.raises(error, match=match):
        solve_local(**args)


def test_multistart_bad_arguments():
    ok = dict(gradient="analytic", method="SLSQP", tol=1e-8, maxiter=50, feas_tol=1e-8, screen_tol=1e-6)
    with pytest.raises(ValueError, match="starts must hold at least one"):
        solve_multistart(lambda p, z: (p, z), [], **ok)
    with pytest.raises(TypeError, match=r"starts\[0\] must be a \(problem, z0\) pair"):
        solve_multistart(lambda p, z: (p, z), [np.zeros(2)], **ok)
    with pytest.raises(TypeError, match=r"starts\[0\]\[0\] must be a scaled design problem"):
        solve_multistart(lambda p, z: (p, z), [(object(), np.zeros(2))], **ok)
    with pytest.raises(TypeError, match="make_problem must be callable"):
        solve_multistart(None, _starts(1), **ok)
    with pytest.raises(ValueError, match="feas_tol must be a positive finite number"):
        solve_multistart(lambda p, z: (p, z), _starts(1), **{**ok, "feas_tol": -1.0})


def test_evidence_and_violation_bad_arguments():
    p = Parabola()
    with pytest.raises(TypeError, match="n_samples must be an integer, got 10.0"):
        optimum_evidence(p, [1.0, 0.5], active_tol=1e-6, n_samples=10.0, seed=0)
    with pytest.raises(ValueError, match="active_tol must be a finite number >= 0"):
        optimum_evidence(p, [1.0, 0.5], active_tol=-1.0, n_samples=10, seed=0)
    with pytest.raises(TypeError, match="seed must be an integer"):
        optimum_evidence(p, [1.0, 0.5], active_tol=1e-6, n_samples=10, seed="0")
    with pytest.raises(ValueError, match="point z contains NaN"):
        max_violation(p, [np.nan, 0.0])
    assert max_violation(p, [1.0, 0.0]) == pytest.approx(0.5)


# --------------------------------------------------------------------------------------------
# SUMT
# --------------------------------------------------------------------------------------------


def test_extended_penalty_is_continuous_to_the_second_derivative_at_g0():
    g0 = 0.3
    below, above = extended_penalty([g0 * (1 - 1e-9)], g0), extended_penalty([g0 * (1 + 1e-9)], g0)
    for b, a in zip(below, above):
        np.testing.assert_allclose(b, a, rtol=1e-6)


def test_log_barrier_multipliers_and_the_minimiser_of_a_one_dimensional_barrier():
    # phi(z) = z - r log(z - 1): minimiser z = 1 + r, where mu g = r
    r = 0.01
    np.testing.assert_allclose(penalty_multipliers([r], r), [1.0])

    def evaluate(z, grad):
        g = np.array([z[0] - 1.0])
        if g[0] <= 0:
            return np.inf, None, None, g
        phi = z[0] - r * np.log(g[0])
        if not grad:
            return phi, None, None, g
        return phi, np.array([1.0 - r / g[0]]), np.array([[r / g[0] ** 2]]), g

    z, g, st = minimise_penalty_function(evaluate, np.array([3.0]), r, SUMTOptions(), lambda: (0, 0))
    assert st["converged"]
    # the decrement tolerance inner_tol r = 1e-11 with curvature r / g^2 = 100 bounds |z - z*| by 3e-7
    np.testing.assert_allclose(z, [1.0 + r], atol=3e-7)


@pytest.mark.parametrize("change, error, match", [
    ({"penalty": "quadratic"}, ValueError, "penalty must be one of 'log', 'extended'"),
    ({"extension": 1.0}, ValueError, r"extension must lie in \(0, 1\)"),
    ({"extension": "0.1"}, TypeError, "extension must be a real number"),
    ({"factor": 0.0}, ValueError, r"factor must lie in \(0, 1\)"),
    ({"r0": -1.0}, ValueError, "r0 must be a positive finite number"),
    ({"tol": np.nan}, ValueError, "tol must be a finite number >= 0"),
    ({"max_cycles": 2.5}, TypeError, "max_cycles must be an integer, got 2.5"),
    ({"max_cycles": 0}, ValueError, "max_cycles must be an integer >= 1"),
    ({"inner_tol": 0.0}, ValueError, "inner_tol must be a positive finite number"),
    ({"inner_maxiter": 10.0}, TypeError, "inner_maxiter must be an integer"),
    ({"start_margin": -0.1}, ValueError, "start_margin must be a finite number >= 0"),
    ({"r_values": (1.0, 1.0)}, ValueError, "r_values must be positive and strictly decreasing"),
    ({"r_values": (1.0, np.nan)}, ValueError, "r_values contains NaN"),
])
def test_sumt_options_bad_settings(change, error, match):
    with pytest.raises(error, match=match):
        SUMTOptions(**change)


def test_sumt_schedule_and_penalty_bad_arguments():
    with pytest.raises(TypeError, match="n_constraints must be an integer, got 3.5"):
        SUMTOptions().schedule(3.5)
    with pytest.raises(ValueError, match="the extended penalty's default r0 needs the start slacks"):
        SUMTOptions(penalty="extended").schedule(3)
    assert SUMTOptions(penalty="extended", max_cycles=2).schedule(2, [0.1, 0.1]) == pytest.approx([0.005, 0.0005])
    with pytest.raises(ValueError, match="slacks g contains NaN"):
        extended_penalty([np.nan], 1.0)
    with pytest.raises(ValueError, match="transition g0 must be a positive finite number"):
        extended_penalty([1.0], 0.0)
    with pytest.raises(ValueError, match="slacks g must be > 0 for the log barrier"):
        penalty_multipliers([0.5, -0.1], 0.1)
    with pytest.raises(ValueError, match="penalty multiplier r must be a positive finite number"):
        penalty_multipliers([0.5], 0.0)


def test_minimise_penalty_function_bad_arguments():
    def evaluate(z, grad):
        return 0.0, np.zeros(1), np.eye(1), np.ones(1)

    with pytest.raises(TypeError, match="opts must be SUMTOptions, got dict"):
        minimise_penalty_function(evaluate, np.zeros(1), 0.1, {}, lambda: (0, 0))
    with pytest.raises(TypeError, match="counter must be callable"):
        minimise_penalty_function(evaluate, np.zeros(1), 0.1, SUMTOptions(), None)
    with pytest.raises(ValueError, match="start zf must not be empty"):
        minimise_penalty_function(evaluate, [], 0.1, SUMTOptions(), lambda: (0, 0))
    with pytest.raises(OptimizationError, match="started at an infeasible point"):
        minimise_penalty_function(lambda z, g: (np.inf, None, None, None), np.zeros(1), 0.1, SUMTOptions(),
                                  lambda: (0, 0))


def test_a_failed_polishing_is_recorded_in_its_start():
    # the polishing of the best screened start fails: the winner is the next start, and the
    # failure is kept in the first one's summary instead of being dropped
    polished = []

    class Broken(Parabola):
        def values(self, z):
            raise ValueError("unstable trial loop")

    def make_problem(problem, z):
        polished.append(problem)
        return (Broken() if len(polished) == 1 else problem), z

    starts = [(Parabola(), np.array([0.0, 5.0])), (Parabola(), np.array([1.5, 5.0]))]
    clean = solve_multistart(lambda p, z: (p, z), starts, "analytic", "SLSQP", 1e-10, 200, 1e-8, 1e-3)
    assert clean.failed_polishes == [] and "polish_failed" not in clean.summaries[clean.start]
    out = solve_multistart(make_problem, starts, "analytic", "SLSQP", 1e-10, 200, 1e-8, 1e-3)
    assert len(polished) == 2
    first = [k for k, (pr, _) in enumerate(starts) if pr is polished[0]][0]
    assert [s_["start"] for s_ in out.failed_polishes] == [first]
    assert out.summaries[first]["polish_failed"] == "ValueError: unstable trial loop"
    assert out.start == 1 - first
    np.testing.assert_allclose(out.z, [1.0, 0.5], atol=1e-4)
