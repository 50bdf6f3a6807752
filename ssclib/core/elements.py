"""Finite elements of beam, cable and appendage structures (Section III of the paper).

Units are the caller's, consistently; the laboratory structure uses inches, pounds and seconds
(mass in lb-s^2/in). The elements are those the paper's model is built from:

* :func:`beam_element`: the Euler-Bernoulli beam element with translation and rotation at each
  node, its consistent mass matrix and its geometric stiffness from a constant axial force;
* :func:`string_element`: the string-in-tension element (a cable), with its own consistent mass;
* :func:`hermite_shape`: the beam's cubic shape functions, to attach lumped masses and springs
  between nodes (the crosspiece clamp).

They are assembled over named degrees of freedom by :class:`ssclib.core.assembly.Assembler`.
"""

from __future__ import annotations

import numpy as np

from ._checks import check_in_range, check_nonnegative, check_positive, check_real

__all__ = [
    "beam_element",
    "string_element",
    "hermite_shape",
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
