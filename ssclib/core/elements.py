"""Finite elements of beam, cable and appendage structures (Section III of the paper).

Units are the caller's, consistently; the laboratory structure uses inches, pounds and seconds
(mass in lb-s^2/in). The elements are those the paper's model is built from:

* :func:`beam_element`: the Euler-Bernoulli beam element with translation and rotation at each
  node, its consistent mass matrix and its geometric stiffness from a constant axial force;
* :func:`string_element`: the string-in-tension element (a cable), with its own consistent mass;
* :func:`hermite_shape`: the beam's cubic shape functions, to attach lumped masses and springs
  between nodes (the crosspiece clamp).

and, for structures beyond the laboratory (large lattices of members, the paper's motivating
"large space structure"):

* :func:`frame_element`: the planar frame member, axial (bar) plus Euler-Bernoulli bending, with
  DOF ``u, w, theta`` per node at any angle in the plane;
* :func:`grillage_element`: the member of a flat grid loaded out of its plane, bending plus
  St-Venant torsion, with DOF ``w, theta_x, theta_y`` per node at any angle in the grid's plane.

Both are the standard displacement-method members (for example Przemieniecki, *Theory of Matrix
Structural Analysis*, 1968, chapters 5 and 11; Weaver and Johnston, *Structural Dynamics by
Finite Elements*, 1987), with consistent mass matrices.

They are assembled over named degrees of freedom by :class:`ssclib.core.assembly.Assembler`.
"""

from __future__ import annotations

import numpy as np

from ._checks import check_in_range, check_nonnegative, check_positive, check_real

__all__ = [
    "beam_element",
    "string_element",
    "hermite_shape",
    "frame_element",
    "grillage_element",
]


def beam_element(length: float, EI: float, mass_per_length: float,
                 axial_force: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Stiffness and consistent mass of a 2-node Euler-Bernoulli beam element.

    Degrees of freedom are ``[w1, theta1, w2, theta2]`` with ``theta = dw/dx``.

    Parameters
    ----------
    length : float
        Element length (in), > 0.
    EI : float
        Bending stiffness (lb-in^2), > 0.
    mass_per_length : float
        Mass per unit length (lb-s^2/in^2), > 0.
    axial_force : float, optional
        Constant axial force over the element (lb), tension positive. It adds the geometric
        stiffness ``N/(30 L) [[36, 3L, -36, 3L], ...]`` (tension stiffens, compression softens).

    Returns
    -------
    k, m : ndarray, shape (4, 4)
        Element stiffness (elastic plus geometric) and consistent mass matrices.

    Raises
    ------
    TypeError
        An argument is not a real number.
    ValueError
        ``length``, ``EI`` or ``mass_per_length`` is not finite and > 0, or ``axial_force`` is
        not finite.

    Examples
    --------
    A 10-in. element of a steel strip 2 x 1/8 in. (``EI`` about 9,440 lb-in^2, 1.83e-4
    lb-s^2/in^2): ``12 EI / L^3`` and ``4 EI / L`` on the diagonal.

    >>> k, m = beam_element(10.0, 9440.0, 1.83e-4)
    >>> round(float(k[0, 0]), 2), round(float(k[1, 1]), 1)
    (113.28, 3776.0)
    >>> k, _ = beam_element(10.0, 9440.0, 1.83e-4, axial_force=30.0)   # tension stiffens
    >>> round(float(k[0, 0]), 2)
    116.88
    """
    L = check_positive(length, "beam element length")
    EI = check_positive(EI, "beam bending stiffness EI")
    rho = check_positive(mass_per_length, "beam mass per length")
    N = check_real(axial_force, "beam axial force")
    ke = EI / L**3 * np.array(
        [
            [12.0, 6 * L, -12.0, 6 * L],
            [6 * L, 4 * L**2, -6 * L, 2 * L**2],
            [-12.0, -6 * L, 12.0, -6 * L],
            [6 * L, 2 * L**2, -6 * L, 4 * L**2],
        ]
    )
    kg = N / (30.0 * L) * np.array(
        [
            [36.0, 3 * L, -36.0, 3 * L],
            [3 * L, 4 * L**2, -3 * L, -(L**2)],
            [-36.0, -3 * L, 36.0, -3 * L],
            [3 * L, -(L**2), -3 * L, 4 * L**2],
        ]
    )
    me = rho * L / 420.0 * np.array(
        [
            [156.0, 22 * L, 54.0, -13 * L],
            [22 * L, 4 * L**2, 13 * L, -3 * L**2],
            [54.0, 13 * L, 156.0, -22 * L],
            [-13 * L, -3 * L**2, -22 * L, 4 * L**2],
        ]
    )
    return ke + kg, me


def string_element(length: float, tension: float, mass_per_length: float) -> tuple[np.ndarray, np.ndarray]:
    """Stiffness and consistent mass of a 2-node string in tension (a cable).

    Degrees of freedom are the transverse displacements ``[w1, w2]`` of its ends.

    Parameters
    ----------
    length : float
        String length (in), > 0.
    tension : float
        Tension (lb), > 0: a slack string has no transverse stiffness.
    mass_per_length : float
        Mass per unit length (lb-s^2/in^2), >= 0.

    Returns
    -------
    k, m : ndarray, shape (2, 2)
        ``T/L [[1, -1], [-1, 1]]`` and ``rho L / 6 [[2, 1], [1, 2]]``.

    Raises
    ------
    TypeError
        An argument is not a real number.
    ValueError
        ``length`` or ``tension`` is not finite and > 0, or ``mass_per_length`` is negative or
        not finite.

    Examples
    --------
    >>> k, m = string_element(20.0, 10.0, 0.0)
    >>> k
    array([[ 0.5, -0.5],
           [-0.5,  0.5]])
    """
    L = check_positive(length, "string length")
    T = check_positive(tension, "string tension")
    rho = check_nonnegative(mass_per_length, "string mass per length")
    k = T / L * np.array([[1.0, -1.0], [-1.0, 1.0]])
    m = rho * L / 6.0 * np.array([[2.0, 1.0], [1.0, 2.0]])
    return k, m


def hermite_shape(xi: float, length: float) -> np.ndarray:
    """Cubic Hermite shape functions of the beam element at ``xi = x / L`` in [0, 1].

    ``w(x) = N @ [w1, theta1, w2, theta2]``; used to attach a mass or a spring between nodes.

    Parameters
    ----------
    xi : float
        Position along the element as a fraction of its length, in [0, 1].
    length : float
        Element length (in), > 0.

    Returns
    -------
    ndarray, shape (4,)
        ``N`` at ``xi``.

    Raises
    ------
    TypeError
        An argument is not a real number.
    ValueError
        ``xi`` is outside [0, 1] or ``length`` is not finite and > 0.

    Examples
    --------
    Half way along, the translation is the mean of the nodes' and the rotations weigh in by
    ``+-L / 8``:

    >>> hermite_shape(0.5, 10.0)
    array([ 0.5 ,  1.25,  0.5 , -1.25])
    """
    xi = check_in_range(xi, "xi", 0.0, 1.0)
    L = check_positive(length, "element length")
    return np.array(
        [
            1 - 3 * xi**2 + 2 * xi**3,
            L * (xi - 2 * xi**2 + xi**3),
            3 * xi**2 - 2 * xi**3,
            L * (-(xi**2) + xi**3),
        ]
    )


def _rotate(k: np.ndarray, m: np.ndarray, R: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``T^T k T`` and ``T^T m T`` for ``T = blockdiag(R, R)`` (local = ``T`` @ global), exactly
    symmetric."""
    T = np.zeros((6, 6))
    T[:3, :3] = R
    T[3:, 3:] = R
    kg, mg = T.T @ k @ T, T.T @ m @ T
    return 0.5 * (kg + kg.T), 0.5 * (mg + mg.T)


def frame_element(length: float, angle: float, EA: float, EI: float,
                  mass_per_length: float) -> tuple[np.ndarray, np.ndarray]:
    """Stiffness and consistent mass of a 2-node planar frame member at any angle in its plane.

    Degrees of freedom are ``[u1, w1, theta1, u2, w2, theta2]`` in global axes ``x, z``: ``u``
    along ``x``, ``w`` along ``z``, ``theta`` the rotation of the cross section, positive from
    ``x`` towards ``z`` (``theta = dw/dx`` for a member along ``x``). The member runs from node 1
    at the angle ``angle`` to the ``x`` axis. In its own axes it is a bar (``EA``, linear shape
    functions, mass ``rho L / 6 [[2, 1], [1, 2]]``) and an Euler-Bernoulli beam (``EI``,
    Hermite cubics, the mass of :func:`beam_element`); rotary inertia and shear are neglected.

    Parameters
    ----------
    length : float
        Member length (in), > 0.
    angle : float
        Angle of the member from the ``x`` axis towards ``z`` (rad), finite.
    EA : float
        Axial stiffness (lb), > 0.
    EI : float
        Bending stiffness (lb-in^2), > 0.
    mass_per_length : float
        Mass per unit length (lb-s^2/in^2), > 0.

    Returns
    -------
    k, m : ndarray, shape (6, 6)
        Element stiffness and consistent mass in global axes (symmetric).

    Raises
    ------
    TypeError
        An argument is not a real number.
    ValueError
        ``length``, ``EA``, ``EI`` or ``mass_per_length`` is not finite and > 0, or ``angle``
        is not finite.

    Examples
    --------
    Along ``x`` the axial stiffness is ``EA / L``; turned by 90 degrees it acts along ``z``:

    >>> k, m = frame_element(10.0, 0.0, 3.0e7, 9440.0, 1.83e-4)
    >>> float(k[0, 0]), round(float(k[1, 1]), 2)
    (3000000.0, 113.28)
    >>> k90, _ = frame_element(10.0, np.pi / 2, 3.0e7, 9440.0, 1.83e-4)
    >>> round(float(k90[1, 1])), round(float(k90[0, 0]), 2)
    (3000000, 113.28)
    """
    L = check_positive(length, "frame member length")
    a = check_real(angle, "frame member angle")
    EA = check_positive(EA, "frame axial stiffness EA")
    EI = check_positive(EI, "frame bending stiffness EI")
    rho = check_positive(mass_per_length, "frame mass per length")
    kb, mb = beam_element(L, EI, rho)
    k = np.zeros((6, 6))
    m = np.zeros((6, 6))
    ax, bd = [0, 3], [1, 2, 4, 5]
    k[np.ix_(ax, ax)] = EA / L * np.array([[1.0, -1.0], [-1.0, 1.0]])
    m[np.ix_(ax, ax)] = rho * L / 6.0 * np.array([[2.0, 1.0], [1.0, 2.0]])
    k[np.ix_(bd, bd)] = kb
    m[np.ix_(bd, bd)] = mb
    c, s = np.cos(a), np.sin(a)
    R = np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])
    return _rotate(k, m, R)


def grillage_element(length: float, angle: float, EI: float, GJ: float, mass_per_length: float,
                     polar_inertia_per_length: float) -> tuple[np.ndarray, np.ndarray]:
    """Stiffness and consistent mass of a 2-node grillage member (a flat grid loaded out of plane).

    Degrees of freedom are ``[w1, theta_x1, theta_y1, w2, theta_x2, theta_y2]``: ``w`` the
    displacement normal to the grid's ``x, y`` plane (along ``z``), ``theta_x`` and
    ``theta_y`` the rotations about the ``x`` and ``y`` axes (right-hand rule, so a member
    along ``x`` has ``theta_y = -dw/dx`` and twists by ``theta_x``). The member runs from node
    1 at the angle ``angle`` to the ``x`` axis, in the grid's plane. In its own axes it is an
    Euler-Bernoulli beam bending out of the plane (``EI``, Hermite cubics, consistent mass) and a
    shaft in St-Venant torsion (``GJ``, linear twist, consistent polar inertia
    ``I_p L / 6 [[2, 1], [1, 2]]``); rotary inertia in bending and shear are neglected.

    Parameters
    ----------
    length : float
        Member length (in), > 0.
    angle : float
        Angle of the member from the ``x`` axis towards ``y`` (rad), finite.
    EI : float
        Bending stiffness out of the plane (lb-in^2), > 0.
    GJ : float
        Torsional stiffness (lb-in^2), > 0.
    mass_per_length : float
        Mass per unit length (lb-s^2/in^2), > 0.
    polar_inertia_per_length : float
        Mass polar moment of inertia per unit length about the member's axis (lb-s^2, that is
        lb-s^2/in^2 times in^2), >= 0: the density times the polar moment of area of the
        section.

    Returns
    -------
    k, m : ndarray, shape (6, 6)
        Element stiffness and consistent mass in the grid's axes (symmetric).

    Raises
    ------
    TypeError
        An argument is not a real number.
    ValueError
        ``length``, ``EI``, ``GJ`` or ``mass_per_length`` is not finite and > 0, ``angle`` is
        not finite, or ``polar_inertia_per_length`` is negative or not finite.

    Examples
    --------
    Along ``x``, the torsional stiffness ``GJ / L`` sits on ``theta_x``; along ``y`` (90
    degrees) it sits on ``theta_y``, and the bending ``4 EI / L`` moves to ``theta_x``:

    >>> k, m = grillage_element(100.0, 0.0, 2.0e6, 1.5e6, 1.0e-4, 1.0e-4)
    >>> float(k[1, 1]), float(k[2, 2])
    (15000.0, 80000.0)
    >>> k90, _ = grillage_element(100.0, np.pi / 2, 2.0e6, 1.5e6, 1.0e-4, 1.0e-4)
    >>> round(float(k90[1, 1])), round(float(k90[2, 2]))
    (80000, 15000)
    """
    L = check_positive(length, "grillage member length")
    a = check_real(angle, "grillage member angle")
    EI = check_positive(EI, "grillage bending stiffness EI")
    GJ = check_positive(GJ, "grillage torsional stiffness GJ")
    rho = check_positive(mass_per_length, "grillage mass per length")
    Ip = check_nonnegative(polar_inertia_per_length, "grillage polar inertia per length")
    kb, mb = beam_element(L, EI, rho)
    S = np.diag([1.0, -1.0, 1.0, -1.0])  # [w, dw/dx] -> [w, theta_y] per node: theta_y = -dw/dx
    kb, mb = S @ kb @ S, S @ mb @ S
    k = np.zeros((6, 6))
    m = np.zeros((6, 6))
    tor, bd = [1, 4], [0, 2, 3, 5]
    k[np.ix_(tor, tor)] = GJ / L * np.array([[1.0, -1.0], [-1.0, 1.0]])
    m[np.ix_(tor, tor)] = Ip * L / 6.0 * np.array([[2.0, 1.0], [1.0, 2.0]])
    k[np.ix_(bd, bd)] = kb
    m[np.ix_(bd, bd)] = mb
    c, s = np.cos(a), np.sin(a)
    # local [w, theta_x', theta_y'] from global [w, theta_x, theta_y]: the rotation vector turns
    R = np.array([[1.0, 0.0, 0.0], [0.0, c, s], [0.0, -s, c]])
    return _rotate(k, m, R)
