"""Tests of ssclib.core.elements and ssclib.core.assembly: beam and string elements, Hermite shapes and the named-DOF assembler.

Every check is against a closed form: the taut string, the pinned-pinned beam under axial
force (and its Euler buckling load), the free-free beam, and the polynomial fields the
elements reproduce exactly.
"""

import numpy as np
import pytest
import scipy.linalg as sla
from numpy.polynomial import Polynomial
from scipy.optimize import brentq

from ssclib.core import Assembler, beam_element, hermite_shape, string_element

# arbitrary consistent units for the convergence studies
L_TOT, EI, RHO, TENSION = 2.0, 3.0, 0.5, 7.0


# --------------------------------------------------------------------------------------------
# model builders
# --------------------------------------------------------------------------------------------


def taut_string(n, L=L_TOT, T=TENSION, rho=RHO):
    """Fixed-fixed string of ``n`` elements: interior DOF w1..w(n-1), ends fixed (None)."""
    asm = Assembler()
    for i in range(1, n):
        asm.add_dof(f"w{i}")
    lab = [None] + [f"w{i}" for i in range(1, n)] + [None]
    for e in range(n):
        k, m = string_element(L / n, T, rho)
        asm.add([lab[e], lab[e + 1]], k, m)
    return asm


def pinned_beam(n, N=0.0, L=L_TOT):
    """Pinned-pinned beam of ``n`` elements under axial force ``N`` (tension positive)."""
    asm = Assembler()
    for i in range(n + 1):
        if 0 < i < n:
            asm.add_dof(f"w{i}")
        asm.add_dof(f"t{i}")
    w = [None] + [f"w{i}" for i in range(1, n)] + [None]
    for e in range(n):
        k, m = beam_element(L / n, EI, RHO, axial_force=N)
        asm.add([w[e], f"t{e}", w[e + 1], f"t{e + 1}"], k, m)
    return asm


def free_beam(n, L=L_TOT):
    """Free-free beam of ``n`` elements."""
    asm = Assembler()
    for i in range(n + 1):
        asm.add_dof(f"w{i}")
        asm.add_dof(f"t{i}")
    for e in range(n):
        k, m = beam_element(L / n, EI, RHO)
        asm.add([f"w{e}", f"t{e}", f"w{e + 1}", f"t{e + 1}"], k, m)
    return asm


def eigenvalues(asm):
    return sla.eigh(asm.K, asm.M, eigvals_only=True)


def free_free_beta_L(n_roots):
    """Roots of cos(bL) cosh(bL) = 1 (written cos x - 1/cosh x = 0 for conditioning)."""
    f = lambda x: np.cos(x) - 1.0 / np.cosh(x)  # noqa: E731
    return np.array(
        [brentq(f, k * np.pi, (k + 1) * np.pi, xtol=1e-14) for k in range(1, n_roots + 1)]
    )


def cubic_dofs(p, L):
    """Nodal values [w1, theta1, w2, theta2] of the polynomial field ``p`` on [0, L]."""
    dp = p.deriv()
    return np.array([p(0.0), dp(0.0), p(L), dp(L)])


# --------------------------------------------------------------------------------------------
# taut string
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("n", [4, 8, 16, 32])
def test_taut_string_converges_from_above(n):
    k = np.arange(1, 4)
    exact = k * np.pi / L_TOT * np.sqrt(TENSION / RHO)
    omega = np.sqrt(eigenvalues(taut_string(n))[:3])
    rel = omega / exact - 1
    # consistent mass: Rayleigh-Ritz upper bounds, error ~ (k pi / n)^2 / 24
    assert np.all(rel > 0)
    assert np.all(rel < (k * np.pi / n) ** 2 / 12)


def test_taut_string_matches_discrete_closed_form():
    # linear elements with consistent mass: omega^2 = 6 T / (rho h^2) (1 - cos t) / (2 + cos t)
    n = 10
    h = L_TOT / n
    t = np.arange(1, n) * np.pi / n
    exact = 6 * TENSION / (RHO * h**2) * (1 - np.cos(t)) / (2 + np.cos(t))
    np.testing.assert_allclose(eigenvalues(taut_string(n)), exact, rtol=1e-11)


def test_taut_string_error_decreases_with_refinement():
    exact = np.pi / L_TOT * np.sqrt(TENSION / RHO)
    errs = [np.sqrt(eigenvalues(taut_string(n))[0]) - exact for n in (4, 8, 16)]
    assert errs[0] > errs[1] > errs[2] > 0
    # second-order convergence: halving h quarters the error
    np.testing.assert_allclose(errs[1] / errs[2], 4.0, rtol=0.02)


# --------------------------------------------------------------------------------------------
# pinned-pinned beam with axial force
# --------------------------------------------------------------------------------------------


def pinned_exact(k, N, L=L_TOT):
    return (k * np.pi / L) ** 4 * EI / RHO + (k * np.pi / L) ** 2 * N / RHO


P_CR = np.pi**2 * EI / L_TOT**2


@pytest.mark.parametrize("N", [0.0, 5.0, 50.0, -0.5 * P_CR])
@pytest.mark.parametrize("n", [4, 8, 16])
def test_pinned_beam_with_axial_force(n, N):
    k = np.arange(1, 4)
    lam = eigenvalues(pinned_beam(n, N))[:3]
    rel = lam / pinned_exact(k, N) - 1
    assert np.all(rel > 0), "consistent FE frequencies are upper bounds"
    # cubic elements: eigenvalue error ~ (k / n)^4
    assert np.all(rel < 0.3 * (k / n) ** 4)


def test_tension_stiffens_compression_softens():
    n = 8
    lam0 = eigenvalues(pinned_beam(n, 0.0))[:3]
    assert np.all(eigenvalues(pinned_beam(n, 10.0))[:3] > lam0)
    assert np.all(eigenvalues(pinned_beam(n, -0.5 * P_CR))[:3] < lam0)


def test_buckling_load_drives_first_frequency_to_zero():
    n = 32
    lam0 = eigenvalues(pinned_beam(n, 0.0))[0]
    # closed form: omega_1^2(N) / omega_1^2(0) = 1 + N / P_cr
    for frac in (0.9, 0.99, 0.999):
        ratio = eigenvalues(pinned_beam(n, -frac * P_CR))[0] / lam0
        np.testing.assert_allclose(ratio, 1 - frac, rtol=1e-3)
    # past the buckling load the stiffness is no longer positive definite
    assert np.linalg.eigvalsh(pinned_beam(n, -1.001 * P_CR).K).min() < 0
    assert np.linalg.eigvalsh(pinned_beam(n, -0.999 * P_CR).K).min() > 0


def test_fe_buckling_load_is_upper_bound_of_euler_load():
    n = 8
    ke = pinned_beam(n, 0.0).K
    kg = pinned_beam(n, -1.0).K - ke  # geometric stiffness per unit compression
    p_fe = sla.eigh(ke, -kg, eigvals_only=True)[0]
    assert 0 < p_fe / P_CR - 1 < 0.3 * (1 / n) ** 4


# --------------------------------------------------------------------------------------------
# free-free beam
# --------------------------------------------------------------------------------------------


def test_free_free_roots_are_roots():
    bl = free_free_beta_L(4)
    np.testing.assert_allclose(np.cos(bl) * np.cosh(bl), 1.0, atol=1e-8)
    # they tend to (k + 1/2) pi
    assert np.all(np.abs(bl - (np.arange(1, 5) + 0.5) * np.pi) < 0.02)


@pytest.mark.parametrize("n", [4, 8, 16, 32])
def test_free_free_beam(n):
    lam = eigenvalues(free_beam(n))
    # two rigid-body modes
    assert np.all(np.abs(lam[:2]) < 1e-8 * lam[2])
    bl = free_free_beta_L(4)
    exact = bl**2 / L_TOT**2 * np.sqrt(EI / RHO)
    omega = np.sqrt(lam[2:6])
    rel = omega / exact - 1
    assert np.all(rel > 0)
    assert np.all(rel < 0.2 * (bl / (np.pi * n)) ** 4)


def test_free_free_rigid_modes_are_translation_and_rotation():
    n = 4
    asm = free_beam(n)
    x = np.linspace(0, L_TOT, n + 1)
    translation = np.ravel(np.column_stack([np.ones(n + 1), np.zeros(n + 1)]))
    rotation = np.ravel(np.column_stack([x, np.ones(n + 1)]))
    np.testing.assert_allclose(asm.K @ translation, 0, atol=1e-10)
    np.testing.assert_allclose(asm.K @ rotation, 0, atol=1e-10)
    # total mass and rotary inertia about the end are exact (linear field is reproduced)
    np.testing.assert_allclose(translation @ asm.M @ translation, RHO * L_TOT, rtol=1e-13)
    np.testing.assert_allclose(rotation @ asm.M @ rotation, RHO * L_TOT**3 / 3, rtol=1e-13)


# --------------------------------------------------------------------------------------------
# element matrices
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("L", [0.3, 1.0, 10.0])
def test_beam_element_matrices(L):
    k, m = beam_element(L, EI, RHO)
    np.testing.assert_array_equal(k, k.T)
    np.testing.assert_array_equal(m, m.T)
    np.linalg.cholesky(m)  # positive definite
    lam, vec = np.linalg.eigh(k)
    scale = lam.max()
    assert np.sum(np.abs(lam) < 1e-12 * scale) == 2
    assert np.all(lam > -1e-12 * scale)
    # the null space is rigid translation and rotation about the first node
    rigid = np.array([[1.0, 0.0, 1.0, 0.0], [0.0, 1.0, L, 1.0]]).T
    np.testing.assert_allclose(k @ rigid, 0, atol=1e-12 * scale * L)
    null = vec[:, np.abs(lam) < 1e-12 * scale]
    # rigid modes span the same space as the numerical null space
    assert np.linalg.matrix_rank(np.column_stack([null, rigid]), tol=1e-8) == 2


def test_beam_element_tension_leaves_one_zero_mode():
    L = 2.0
    k, _ = beam_element(L, EI, RHO, axial_force=4.0)
    lam = np.linalg.eigvalsh(k)
    assert np.sum(np.abs(lam) < 1e-12 * lam.max()) == 1  # rotation is resisted by tension
    np.testing.assert_allclose(k @ [1.0, 0.0, 1.0, 0.0], 0, atol=1e-12)
    # energy of a rigid rotation w = x: N/2 int w'^2 = N L / 2
    r = np.array([0.0, 1.0, L, 1.0])
    np.testing.assert_allclose(r @ k @ r, 4.0 * L, rtol=1e-13)


def test_beam_element_energies_of_cubic_field():
    L, N = 1.7, -2.5
    p = Polynomial([0.3, -1.1, 0.7, 2.0])  # a cubic w(x)
    q = cubic_dofs(p, L)
    k, m = beam_element(L, EI, RHO, axial_force=N)
    ke, _ = beam_element(L, EI, RHO)

    def integral(poly):
        P = poly.integ()
        return P(L) - P(0.0)

    np.testing.assert_allclose(q @ ke @ q, EI * integral(p.deriv(2) ** 2), rtol=1e-12)
    np.testing.assert_allclose(q @ (k - ke) @ q, N * integral(p.deriv() ** 2), rtol=1e-12)
    np.testing.assert_allclose(q @ m @ q, RHO * integral(p**2), rtol=1e-12)


def test_string_element_matrices():
    L, T, rho = 3.0, 2.0, 0.4
    k, m = string_element(L, T, rho)
    np.testing.assert_array_equal(k, k.T)
    np.testing.assert_array_equal(m, m.T)
    np.linalg.cholesky(m)
    lam = np.linalg.eigvalsh(k)
    np.testing.assert_allclose(lam, [0.0, 2 * T / L], atol=1e-14)
    np.testing.assert_allclose(k @ [1.0, 1.0], 0.0, atol=1e-14)
    # the linear field: mass rho L, and the energy of w = x is T L
    np.testing.assert_allclose(np.ones(2) @ m @ np.ones(2), rho * L, rtol=1e-14)
    q = np.array([0.0, L])
    np.testing.assert_allclose(q @ k @ q, T * L, rtol=1e-14)
    # a massless string has a zero mass matrix
    np.testing.assert_array_equal(string_element(L, T, 0.0)[1], np.zeros((2, 2)))


# --------------------------------------------------------------------------------------------
# Hermite shapes
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("xi", [0.0, 0.1, 0.37, 0.5, 0.8, 1.0])
def test_hermite_shape_reproduces_rigid_motion_and_cubic(xi):
    L = 2.5
    N = hermite_shape(xi, L)
    assert N @ [1.0, 0.0, 1.0, 0.0] == pytest.approx(1.0, abs=1e-14)
    a, b = 0.4, -1.3
    assert N @ [a, b, a + b * L, b] == pytest.approx(a + b * xi * L, abs=1e-14)
    p = Polynomial([0.2, 0.5, -0.9, 1.4])
    assert N @ cubic_dofs(p, L) == pytest.approx(p(xi * L), abs=1e-12)


def test_hermite_shape_at_nodes():
    np.testing.assert_array_equal(hermite_shape(0.0, 3.0), [1, 0, 0, 0])
    np.testing.assert_array_equal(hermite_shape(1.0, 3.0), [0, 0, 1, 0])


@pytest.mark.parametrize("xi", [-0.01, 1.01, np.nan])
def test_hermite_shape_outside_element(xi):
    with pytest.raises(ValueError, match="xi"):
        hermite_shape(xi, 1.0)


@pytest.mark.parametrize("xi, node", [(0.0, "w1"), (1.0, "w2")])
def test_mass_with_hermite_shape_at_node_equals_lumped_mass(xi, node):
    labels = ["w1", "t1", "w2", "t2"]

    def asm_with(add):
        asm = Assembler()
        for lab in labels:
            asm.add_dof(lab)
        k, m = beam_element(2.0, EI, RHO)
        asm.add(labels, k, m)
        add(asm)
        return asm.M

    shaped = asm_with(lambda a: a.add_mass(labels, 0.7, shape=hermite_shape(xi, 2.0)))
    lumped = asm_with(lambda a: a.add_mass(node, 0.7))
    np.testing.assert_allclose(shaped, lumped, atol=1e-15)
    assert not np.allclose(lumped, asm_with(lambda a: None))


# --------------------------------------------------------------------------------------------
# Assembler
# --------------------------------------------------------------------------------------------


def _three_dof():
    asm = Assembler()
    for lab in ("a", "b", "c"):
        asm.add_dof(lab)
    return asm


def test_assembler_fixed_dof_dropped():
    asm = _three_dof()
    k, m = string_element(2.0, 3.0, 0.6)
    asm.add(["b", None], k, m)
    K, M = asm.K, asm.M
    assert K.shape == M.shape == (3, 3)
    expected_K = np.zeros((3, 3))
    expected_K[1, 1] = k[0, 0]
    expected_M = np.zeros((3, 3))
    expected_M[1, 1] = m[0, 0]
    np.testing.assert_array_equal(K, expected_K)
    np.testing.assert_array_equal(M, expected_M)


def test_assembler_scatters_and_adds():
    asm = _three_dof()
    k, m = string_element(1.0, 2.0, 0.3)
    asm.add(["a", "b"], k, m)
    asm.add(["b", "c"], k, m)
    np.testing.assert_allclose(asm.K, 2.0 * np.array([[1, -1, 0], [-1, 2, -1], [0, -1, 1]]))
    np.testing.assert_allclose(asm.M, 0.3 / 6 * np.array([[2, 1, 0], [1, 4, 1], [0, 1, 2]]))
    # stiffness without mass adds nothing to M
    asm.add(["a", "c"], np.eye(2))
    np.testing.assert_allclose(asm.M, 0.3 / 6 * np.array([[2, 1, 0], [1, 4, 1], [0, 1, 2]]))
    assert asm.K[0, 0] == pytest.approx(3.0)


def test_assembler_spring_block():
    asm = _three_dof()
    asm.add_spring("a", "c", 5.0)
    expected = np.zeros((3, 3))
    expected[np.ix_([0, 2], [0, 2])] = 5.0 * np.array([[1, -1], [-1, 1]])
    np.testing.assert_array_equal(asm.K, expected)
    np.testing.assert_array_equal(asm.M, np.zeros((3, 3)))


def test_assembler_grounded_spring_and_lumped_mass():
    asm = _three_dof()
    asm.add_spring("b", None, 4.0)
    asm.add_mass("c", 0.25)
    np.testing.assert_array_equal(asm.K, np.diag([0.0, 4.0, 0.0]))
    np.testing.assert_array_equal(asm.M, np.diag([0.0, 0.0, 0.25]))


def test_assembler_spring_with_shape():
    labels = ["w1", "t1", "w2", "t2"]
    asm = Assembler()
    for lab in labels + ["x"]:
        asm.add_dof(lab)
    Nc = hermite_shape(0.3, 2.0)
    asm.add_spring(labels, "x", 3.0, shape_a=Nc)
    g = np.concatenate([Nc, [-1.0]])
    np.testing.assert_allclose(asm.K, 3.0 * np.outer(g, g), rtol=1e-15)


def test_assembler_repeated_label_in_one_element_accumulates():
    labels = ["w1", "t1", "w2", "t2"]
    asm = Assembler()
    for lab in labels:
        asm.add_dof(lab)
    Nc = hermite_shape(0.3, 2.0)
    asm.add_spring(labels, "w2", 3.0, shape_a=Nc)  # spring from x = 0.3 L to node 2
    g = Nc - np.array([0.0, 0.0, 1.0, 0.0])
    np.testing.assert_allclose(asm.K, 3.0 * np.outer(g, g), atol=1e-14)


def test_assembler_duplicate_label_rejected():
    asm = _three_dof()
    with pytest.raises(ValueError, match="exists already"):
        asm.add_dof("b")


@pytest.mark.parametrize("label, error", [("", ValueError), (None, TypeError), (3, TypeError)])
def test_assembler_bad_label(label, error):
    with pytest.raises(error, match="non-empty string"):
        Assembler().add_dof(label)


def test_assembler_unknown_label():
    asm = _three_dof()
    with pytest.raises(KeyError, match="'z'"):
        asm.add(["a", "z"], np.eye(2))
    with pytest.raises(KeyError, match="'z'"):
        asm.add_mass("z", 1.0)
    with pytest.raises(KeyError, match="'z'"):
        asm.add_spring("a", "z", 1.0)
    with pytest.raises(KeyError):
        asm.index("z")
    assert asm.index("c") == 2


def test_assembler_shape_mismatch():
    asm = _three_dof()
    with pytest.raises(ValueError, match="2 x 2 for 2 labels"):
        asm.add(["a", "b"], np.eye(3))
    with pytest.raises(ValueError, match="NaN"):
        asm.add(["a", "b"], np.array([[1.0, np.nan], [np.nan, 1.0]]))


# --------------------------------------------------------------------------------------------
# bad inputs
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "args, match",
    [
        ((0.0, 1.0, 1.0), "length"),
        ((-1.0, 1.0, 1.0), "length"),
        ((np.nan, 1.0, 1.0), "length"),
        ((1.0, 0.0, 1.0), "EI"),
        ((1.0, -2.0, 1.0), "EI"),
        ((1.0, np.inf, 1.0), "EI"),
        ((1.0, 1.0, 0.0), "mass per length"),
        ((1.0, 1.0, -1.0), "mass per length"),
        ((1.0, 1.0, np.nan), "mass per length"),
    ],
)
def test_beam_element_bad_input(args, match):
    with pytest.raises(ValueError, match=match):
        beam_element(*args)


def test_beam_element_nan_axial_force():
    with pytest.raises(ValueError, match="axial force"):
        beam_element(1.0, 1.0, 1.0, axial_force=np.nan)


@pytest.mark.parametrize(
    "args, match",
    [
        ((0.0, 1.0, 1.0), "length"),
        ((-1.0, 1.0, 1.0), "length"),
        ((1.0, 0.0, 1.0), "tension"),  # slack string
        ((1.0, -3.0, 1.0), "tension"),
        ((1.0, np.nan, 1.0), "tension"),
        ((1.0, 1.0, -0.1), "mass per length"),
        ((1.0, 1.0, np.nan), "mass per length"),
    ],
)
def test_string_element_bad_input(args, match):
    with pytest.raises(ValueError, match=match):
        string_element(*args)


def test_hermite_shape_bad_length():
    with pytest.raises(ValueError, match="length"):
        hermite_shape(0.5, 0.0)


@pytest.mark.parametrize("mass", [-1.0, np.nan])
def test_lumped_mass_bad_input(mass):
    with pytest.raises(ValueError, match="mass"):
        _three_dof().add_mass("a", mass)


@pytest.mark.parametrize("k", [0.0, -1.0, np.nan])
def test_spring_bad_stiffness(k):
    with pytest.raises(ValueError, match="spring stiffness"):
        _three_dof().add_spring("a", "b", k)


@pytest.mark.parametrize("bad", [True, "1.0", None, 1 + 1j, np.ones(2)])
@pytest.mark.parametrize(
    "call, name",
    [
        (lambda v: beam_element(v, 1.0, 1.0), "beam element length"),
        (lambda v: beam_element(1.0, v, 1.0), "EI"),
        (lambda v: beam_element(1.0, 1.0, v), "mass per length"),
        (lambda v: beam_element(1.0, 1.0, 1.0, axial_force=v), "axial force"),
        (lambda v: string_element(v, 1.0, 1.0), "string length"),
        (lambda v: string_element(1.0, v, 1.0), "string tension"),
        (lambda v: string_element(1.0, 1.0, v), "string mass per length"),
        (lambda v: hermite_shape(v, 1.0), "xi"),
        (lambda v: hermite_shape(0.5, v), "element length"),
        (lambda v: _three_dof().add_mass("a", v), "lumped mass"),
        (lambda v: _three_dof().add_spring("a", "b", v), "spring stiffness"),
    ],
)
def test_element_arguments_that_are_not_real_numbers(call, name, bad):
    # a bool, a string, None, a complex number or an array is refused, not converted
    with pytest.raises(TypeError, match=f"{name} must be a real number"):
        call(bad)


@pytest.mark.parametrize("xi, match", [(-0.1, r"lie in \[0, 1\]"), (1.5, r"lie in \[0, 1\]"),
                                       (np.nan, "be a finite number")])
def test_hermite_shape_outside_the_element(xi, match):
    with pytest.raises(ValueError, match=f"xi must {match}"):
        hermite_shape(xi, 1.0)


def test_assembler_labels_given_as_a_string_are_refused():
    # list("ab") would be ['a', 'b']: a string where a sequence of labels is wanted is an error
    asm = _three_dof()
    with pytest.raises(TypeError, match="element labels must be a sequence of labels.*not the string 'ab'"):
        asm.add("ab", np.eye(2))
    with pytest.raises(TypeError, match="element labels must be strings"):
        asm.add(["a", 2], np.eye(2))
    with pytest.raises(TypeError, match="label .*must be a degree-of-freedom label"):
        asm.add_mass(["a"], 1.0)
    with pytest.raises(TypeError, match="label_a must be a degree-of-freedom label"):
        asm.add_spring(["a"], "b", 1.0)
    with pytest.raises(TypeError, match="label_b must be a degree-of-freedom label or None"):
        asm.add_spring("a", 3, 1.0)


@pytest.mark.parametrize("bad, error, match", [(["a", "a"], ValueError, "must be unique"),
                                               ([""], ValueError, "must be non-empty"),
                                               ([1], TypeError, "must be strings")])
def test_assembler_initial_labels_checked(bad, error, match):
    with pytest.raises(error, match=f"degree-of-freedom labels {match}"):
        Assembler(labels=bad)


def test_assembler_shape_vectors_checked():
    asm = _three_dof()
    with pytest.raises(ValueError, match="shape must have 2 entries, got 3"):
        asm.add_mass(["a", "b"], 1.0, shape=[0.5, 0.5, 0.0])
    with pytest.raises(ValueError, match="shape_a must have 2 entries, got 1"):
        asm.add_spring(["a", "b"], "c", 1.0, shape_a=[1.0])
    with pytest.raises(ValueError, match="shape contains NaN"):
        asm.add_mass(["a", "b"], 1.0, shape=[np.nan, 0.5])
    with pytest.raises(ValueError, match="element stiffness k must be numeric"):
        asm.add(["a", "b"], [["x", "y"], ["z", "w"]])
    with pytest.raises(ValueError, match="element stiffness k must be a square matrix"):
        asm.add(["a", "b"], np.ones(2))
    # nothing was added by the refused calls
    np.testing.assert_array_equal(asm.K, np.zeros((3, 3)))
    np.testing.assert_array_equal(asm.M, np.zeros((3, 3)))
