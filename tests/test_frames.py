"""Tests of the planar frame and grillage members of ssclib.core.elements and of the sparse
build of ssclib.core.assembly.

Every check is against a closed form (cantilever tip deflection and rotation, axial and
torsional stiffness, the frequencies of simply supported, clamped and fixed-free members), an
invariant (rigid-body modes in the null space, symmetry, the eigenvalues of a frame turned in
its plane) or the dense build of the same contributions.
"""

import numpy as np
import pytest
import scipy.linalg as sla

from ssclib.core import Assembler, frame_element, grillage_element

L_TOT, EA, EI, GJ, RHO, IP = 3.0, 5.0e3, 2.0, 1.5, 0.4, 0.03
ANGLES = (0.0, 0.3, np.pi / 2, 2.2, -1.0)


def _frame_rigid(a, L=1.0):
    """Rigid-body motions of a frame member from (0, 0) at angle ``a``: u, w, rotation."""
    x2, z2 = L * np.cos(a), L * np.sin(a)
    return np.array([[1, 0, 0, 1, 0, 0], [0, 1, 0, 0, 1, 0], [0, 0, 1, -z2, x2, 1]], float).T


def _grillage_rigid(a, L=1.0):
    """Rigid-body motions of a grillage member from (0, 0) at angle ``a``: w, about x, about y."""
    x2, y2 = L * np.cos(a), L * np.sin(a)
    return np.array([[1, 0, 0, 1, 0, 0], [0, 1, 0, y2, 1, 0], [0, 0, 1, -x2, 0, 1]], float).T


@pytest.mark.parametrize("a", ANGLES)
def test_frame_symmetric_rigid_modes_and_mass(a):
    k, m = frame_element(1.3, a, EA, EI, RHO)
    assert np.array_equal(k, k.T) and np.array_equal(m, m.T)
    R = _frame_rigid(a, 1.3)
    assert np.abs(k @ R).max() < 1e-10 * np.abs(k).max()
    lam = np.linalg.eigvalsh(k)
    assert np.sum(np.abs(lam) < 1e-9 * lam.max()) == 3 and lam.min() > -1e-9 * lam.max()
    # translations carry the member's mass rho L in any direction
    assert np.allclose([R[:, 0] @ m @ R[:, 0], R[:, 1] @ m @ R[:, 1]], RHO * 1.3, rtol=1e-13)
    assert np.all(np.linalg.eigvalsh(m) > 0)


@pytest.mark.parametrize("a", ANGLES)
def test_grillage_symmetric_rigid_modes_and_mass(a):
    k, m = grillage_element(1.3, a, EI, GJ, RHO, IP)
    assert np.array_equal(k, k.T) and np.array_equal(m, m.T)
    R = _grillage_rigid(a, 1.3)
    assert np.abs(k @ R).max() < 1e-12 * np.abs(k).max()
    lam = np.linalg.eigvalsh(k)
    assert np.sum(np.abs(lam) < 1e-9 * lam.max()) == 3 and lam.min() > -1e-9 * lam.max()
    assert np.isclose(R[:, 0] @ m @ R[:, 0], RHO * 1.3, rtol=1e-13)
    # a rigid rotation about the member's own axis: the polar inertia I_p L
    c, s = np.cos(a), np.sin(a)
    twist = np.array([0, c, s, 0, c, s])
    assert np.isclose(twist @ m @ twist, IP * 1.3, rtol=1e-13)
    assert np.all(np.linalg.eigvalsh(m) > 0)


def frame_member(n, a, L=L_TOT, fixed=("u0", "w0", "t0")):
    """A straight member of ``n`` frame elements at angle ``a``; ``fixed`` DOF are dropped."""
    asm = Assembler()
    lab = {}
    for i in range(n + 1):
        for d in ("u", "w", "t"):
            name = f"{d}{i}"
            lab[name] = None if name in fixed else name
            if lab[name]:
                asm.add_dof(name)
    k, m = frame_element(L / n, a, EA, EI, RHO)
    asm.add_elements([[lab[f"{d}{i}"] for i in (e, e + 1) for d in "uwt"] for e in range(n)], k, m)
    return asm


def grillage_member(n, a, L=L_TOT, fixed=("w0", "x0", "y0")):
    asm = Assembler()
    lab = {}
    for i in range(n + 1):
        for d in ("w", "x", "y"):
            name = f"{d}{i}"
            lab[name] = None if name in fixed else name
            if lab[name]:
                asm.add_dof(name)
    k, m = grillage_element(L / n, a, EI, GJ, RHO, IP)
    asm.add_elements([[lab[f"{d}{i}"] for i in (e, e + 1) for d in "wxy"] for e in range(n)], k, m)
    return asm


@pytest.mark.parametrize("a", ANGLES)
def test_frame_cantilever_tip_deflection_rotation_and_axial_stiffness(a):
    n, P = 4, 0.7
    asm = frame_member(n, a)
    K = asm.K
    c, s = np.cos(a), np.sin(a)
    iu, iw, it = asm.index(f"u{n}"), asm.index(f"w{n}"), asm.index(f"t{n}")
    f = np.zeros(asm.K.shape[0])
    f[[iu, iw]] = P * np.array([-s, c])  # transverse to the member
    q = np.linalg.solve(K, f)
    transverse, axial = -s * q[iu] + c * q[iw], c * q[iu] + s * q[iw]
    assert np.isclose(transverse, P * L_TOT**3 / (3 * EI), rtol=1e-10)
    assert np.isclose(q[it], P * L_TOT**2 / (2 * EI), rtol=1e-10)
    assert abs(axial) < 1e-10 * transverse
    f[:] = 0.0
    f[[iu, iw]] = P * np.array([c, s])  # along the member
    q = np.linalg.solve(K, f)
    assert np.isclose(c * q[iu] + s * q[iw], P * L_TOT / EA, rtol=1e-10)


@pytest.mark.parametrize("a", ANGLES)
def test_grillage_cantilever_tip_deflection_rotation_and_twist(a):
    n, P, T = 4, 0.7, 0.2
    asm = grillage_member(n, a)
    K = asm.K
    c, s = np.cos(a), np.sin(a)
    iw, ix, iy = asm.index(f"w{n}"), asm.index(f"x{n}"), asm.index(f"y{n}")
    f = np.zeros(K.shape[0])
    f[iw] = P
    q = np.linalg.solve(K, f)
    assert np.isclose(q[iw], P * L_TOT**3 / (3 * EI), rtol=1e-10)
    # the slope dw/ds along the member is minus the rotation about the member's normal (-s, c)
    slope = -(-s * q[ix] + c * q[iy])
    assert np.isclose(slope, P * L_TOT**2 / (2 * EI), rtol=1e-10)
    f[:] = 0.0
    f[[ix, iy]] = T * np.array([c, s])  # a torque about the member's axis
    q = np.linalg.solve(K, f)
    assert np.isclose(c * q[ix] + s * q[iy], T * L_TOT / GJ, rtol=1e-10)
    assert abs(q[iw]) < 1e-12


def _rel_err(n_list, build, exact, k):
    out = []
    for n in n_list:
        asm = build(n)
        lam = sla.eigh(asm.K, asm.M, eigvals_only=True)[:k]
        out.append(np.abs(np.sqrt(lam) / exact[:k] - 1))
    return np.array(out)


def test_frame_simply_supported_member_frequencies_converge():
    a = 0.7
    j = np.arange(1, 4)
    exact = (j * np.pi / L_TOT) ** 2 * np.sqrt(EI / RHO)  # pinned-pinned bending
    assert np.sqrt(EA / RHO) * np.pi / L_TOT > 1.5 * exact[2]  # the first axial mode lies above
    err = _rel_err((4, 8, 16, 32), lambda n: frame_member(n, a, fixed=("u0", "w0", f"u{n}", f"w{n}")), exact, 3)
    assert np.all(err[1:] < err[:-1] / 10)  # fourth-order convergence of the frequencies
    assert err[-1].max() < 1e-5


def test_frame_fixed_free_bar_axial_frequencies():
    # a frame member with very stiff bending: the lowest modes are the bar's, (2j - 1) pi / 2L c
    global EI
    saved, EI = EI, 1e9
    try:
        j = np.arange(1, 3)
        exact = (2 * j - 1) * np.pi / (2 * L_TOT) * np.sqrt(EA / RHO)
        err = _rel_err((8, 32), lambda n: frame_member(n, 1.1), exact, 2)
    finally:
        EI = saved
    assert np.all(err[1] < err[0] / 10) and err[1].max() < 1e-3


def test_grillage_clamped_member_and_torsion_frequencies_converge():
    # along x: bending uses w and theta_y, torsion theta_x; each is isolated by fixing the other
    bl = np.array([4.730040745, 7.853204624])  # clamped-clamped beta_j L
    exact = (bl / L_TOT) ** 2 * np.sqrt(EI / RHO)

    def bending(n):
        return grillage_member(n, 0.0, fixed=("w0", "y0", f"w{n}", f"y{n}", *[f"x{i}" for i in range(n + 1)]))

    err = _rel_err((4, 8, 16, 32), bending, exact, 2)
    assert np.all(err[1:] < err[:-1] / 10) and err[-1].max() < 1e-5
    j = np.arange(1, 3)
    exact_t = (2 * j - 1) * np.pi / (2 * L_TOT) * np.sqrt(GJ / IP)  # fixed-free shaft

    def torsion(n):
        return grillage_member(n, 0.0, fixed=("x0", *[f"w{i}" for i in range(n + 1)], *[f"y{i}" for i in range(n + 1)]))

    err = _rel_err((8, 32), torsion, exact_t, 2)
    assert np.all(err[1] < err[0] / 10) and err[1].max() < 1e-3


def _portal(rot, kind):
    """An irregular planar frame (or grid) of 5 members turned by ``rot`` in its plane."""
    nodes = np.array([[0.0, 0.0], [0.0, 2.0], [1.5, 2.4], [3.0, 2.0], [3.0, 0.0]])
    c, s = np.cos(rot), np.sin(rot)
    nodes = nodes @ np.array([[c, s], [-s, c]])
    members = [(0, 1), (1, 2), (2, 3), (3, 4), (1, 3)]
    dofs = "uwt" if kind == "frame" else "wxy"
    asm = Assembler([f"{d}{i}" for i in range(1, 4) for d in dofs])
    lab = lambda i: [None] * 3 if i in (0, 4) else [f"{d}{i}" for d in dofs]  # noqa: E731
    for i, j in members:
        dx = nodes[j] - nodes[i]
        L, a = np.hypot(*dx), np.arctan2(dx[1], dx[0])
        if kind == "frame":
            k, m = frame_element(L, a, EA, EI, RHO)
        else:
            k, m = grillage_element(L, a, EI, GJ, RHO, IP)
        asm.add(lab(i) + lab(j), k, m)
    return asm


@pytest.mark.parametrize("kind", ["frame", "grillage"])
@pytest.mark.parametrize("rot", [np.pi / 2, 0.37])
def test_turned_structure_has_the_same_eigenvalues(kind, rot):
    ref = _portal(0.0, kind)
    new = _portal(rot, kind)
    lam0 = sla.eigh(ref.K, ref.M, eigvals_only=True)
    lam1 = sla.eigh(new.K, new.M, eigvals_only=True)
    assert np.allclose(lam1, lam0, rtol=1e-11)
    assert np.all(lam0 > 0)


@pytest.mark.parametrize("kwargs, match", [
    (dict(length=0.0), "length"), (dict(angle=np.nan), "angle"), (dict(EA=-1.0), "EA"),
    (dict(EI=np.inf), "EI"), (dict(mass_per_length=0.0), "mass per length")])
def test_frame_bad_input(kwargs, match):
    args = dict(length=1.0, angle=0.0, EA=1.0, EI=1.0, mass_per_length=1.0) | kwargs
    with pytest.raises(ValueError, match=match):
        frame_element(**args)
    with pytest.raises(TypeError):
        frame_element("1", 0.0, 1.0, 1.0, 1.0)


@pytest.mark.parametrize("kwargs, match", [
    (dict(length=-1.0), "length"), (dict(angle=np.inf), "angle"), (dict(GJ=0.0), "GJ"),
    (dict(EI=np.nan), "EI"), (dict(polar_inertia_per_length=-1.0), "polar inertia")])
def test_grillage_bad_input(kwargs, match):
    args = dict(length=1.0, angle=0.0, EI=1.0, GJ=1.0, mass_per_length=1.0, polar_inertia_per_length=0.0) | kwargs
    with pytest.raises(ValueError, match=match):
        grillage_element(**args)
    with pytest.raises(TypeError):
        grillage_element(1.0, None, 1.0, 1.0, 1.0, 1.0)


# --------------------------------------------------------------------------------------------
# sparse assembly
# --------------------------------------------------------------------------------------------


def test_sparse_build_equals_the_dense_one():
    asm = _portal(0.3, "grillage")
    asm.add_dof("extra")
    asm.add_mass("extra", 0.5)
    asm.add_spring(["w1", "x1", "y1"], "extra", 2.0, shape_a=[0.5, 0.1, -0.2])
    asm.add_mass(["w2", "w3"], 0.3, shape=[0.4, 0.6])
    asm.add_spring("w2", None, 4.0)
    M, K = asm.sparse_matrices()
    assert M.format == "csr" and K.format == "csr"
    assert np.allclose(K.toarray(), asm.K, rtol=0, atol=1e-14 * np.abs(asm.K).max())
    assert np.allclose(M.toarray(), asm.M, rtol=0, atol=1e-14 * np.abs(asm.M).max())
    # no explicit zeros stored for fixed DOF or for the massless springs
    assert np.all(K.data != 0) and np.all(M.data != 0)


def test_add_elements_equals_one_add_per_element():
    one, block = frame_member(5, 0.4), Assembler(list(frame_member(5, 0.4).labels))
    k, m = frame_element(L_TOT / 5, 0.4, EA, EI, RHO)
    lab = {f"{d}{i}": (None if i == 0 else f"{d}{i}") for i in range(6) for d in "uwt"}
    rows = [[lab[f"{d}{i}"] for i in (e, e + 1) for d in "uwt"] for e in range(5)]
    block.add_elements(rows, np.broadcast_to(k, (5, 6, 6)), np.broadcast_to(m, (5, 6, 6)))
    assert np.array_equal(one.K, block.K) and np.array_equal(one.M, block.M)


def test_add_elements_bad_input():
    asm = Assembler(["a", "b"])
    with pytest.raises(TypeError, match="table of labels"):
        asm.add_elements("ab", np.eye(2))
    with pytest.raises(ValueError, match="same number"):
        asm.add_elements([["a", "b"], ["a"]], np.eye(2))
    with pytest.raises(ValueError, match="2 x 2 x 2"):
        asm.add_elements([["a", "b"], ["b", None]], np.ones((3, 2, 2)))
    with pytest.raises(ValueError, match="NaN"):
        asm.add_elements([["a", "b"]], np.full((2, 2), np.nan))
    with pytest.raises(KeyError, match="'c'"):
        asm.add_elements([["a", "c"]], np.eye(2))


def test_label_look_up_is_by_name():
    asm = Assembler([f"q{i}" for i in range(5000)])
    assert asm.index("q4321") == 4321 and asm.add_dof("r") == 5000
    with pytest.raises(ValueError, match="exists already"):
        asm.add_dof("q17")
    with pytest.raises(KeyError, match="no degree of freedom named 'z'"):
        asm.index("z")
