"""Tests of ssclib._checks: the shared input validation (read-only results, relative
semidefiniteness, complex input, symmetry, matrix shapes)."""

import numpy as np
import pytest

from ssclib.core._checks import (
    as_matrix,
    as_square,
    check_finite,
    check_positive_definite,
    check_positive_semidefinite,
    check_symmetric,
    readonly,
)

# --------------------------------------------------------------------------------------------
# readonly
# --------------------------------------------------------------------------------------------


def test_readonly_blocks_in_place_changes():
    a = np.arange(6.0).reshape(2, 3)
    r = readonly(a)
    assert not r.flags.writeable
    with pytest.raises(ValueError, match="read-only"):
        r *= 2
    with pytest.raises(ValueError, match="read-only"):
        r[0, 0] = 1.0
    np.testing.assert_array_equal(r, np.arange(6.0).reshape(2, 3))


def test_readonly_copies_so_the_callers_array_stays_writable_and_detached():
    a = np.eye(3)
    r = readonly(a)
    assert a.flags.writeable
    a[0, 0] = 5.0  # the caller may go on using its own array ...
    assert r[0, 0] == 1.0  # ... without changing the stored copy


def test_readonly_copies_a_view_of_a_writable_array():
    base = np.zeros(4)
    view = base[:2]
    view.setflags(write=False)
    r = readonly(view)
    base[0] = 3.0
    assert r[0] == 0.0


def test_readonly_keeps_an_owned_read_only_array():
    a = np.ones(3)
    a.setflags(write=False)
    assert readonly(a) is a


def test_readonly_several_arrays_none_and_dtypes():
    F, S, poles, C = readonly([[1.0, 2.0]], np.eye(2), np.array([-1 + 2j, -1 - 2j]), None)
    assert C is None
    assert F.shape == (1, 2) and not F.flags.writeable
    assert not S.flags.writeable
    assert poles.dtype == complex and not poles.flags.writeable
    assert isinstance(readonly(np.eye(2)), np.ndarray)


# --------------------------------------------------------------------------------------------
# check_finite and complex input
# --------------------------------------------------------------------------------------------


def test_check_finite_returns_float():
    out = check_finite([1, 2, 3], "x")
    assert out.dtype == float
    np.testing.assert_array_equal(out, [1.0, 2.0, 3.0])


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_check_finite_rejects_nan_and_inf(bad):
    with pytest.raises(ValueError, match="x contains NaN or infinite"):
        check_finite([1.0, bad], "x")


def test_check_finite_rejects_complex_instead_of_dropping_the_imaginary_part():
    with pytest.raises(ValueError, match="gain D must be real.*imaginary part 2"):
        check_finite(np.array([1.0, 3.0 + 2.0j]), "gain D")


def test_check_finite_accepts_complex_with_zero_imaginary_part():
    out = check_finite(np.array([1.0 + 0j, -2.0 + 0j]), "x")
    assert out.dtype == float
    np.testing.assert_array_equal(out, [1.0, -2.0])


def test_check_finite_complex_ok_keeps_the_imaginary_part():
    z = np.array([-1.0 + 2.0j, -1.0 - 2.0j])
    out = check_finite(z, "poles", complex_ok=True)
    assert out.dtype == complex
    np.testing.assert_array_equal(out, z)
    with pytest.raises(ValueError, match="NaN"):
        check_finite(np.array([1.0 + 1j * np.nan]), "poles", complex_ok=True)
    # real input stays real
    assert check_finite([1.0], "x", complex_ok=True).dtype == float


def test_check_finite_rejects_non_numeric():
    with pytest.raises(ValueError, match="numeric"):
        check_finite(["a", "b"], "x")


def test_matrix_helpers_reject_complex():
    A = np.eye(2) * (1 + 1j)
    with pytest.raises(ValueError, match="must be real"):
        as_square(A, "A")
    with pytest.raises(ValueError, match="must be real"):
        as_matrix(A, "A")


# --------------------------------------------------------------------------------------------
# symmetry and definiteness
# --------------------------------------------------------------------------------------------


def test_check_symmetric_symmetrizes_within_tolerance():
    A = np.array([[2.0, 1.0], [1.0 + 1e-12, 3.0]])
    S = check_symmetric(A, "A")
    np.testing.assert_array_equal(S, S.T)
    np.testing.assert_allclose(S[0, 1], 1.0 + 0.5e-12, rtol=0, atol=1e-15)


def test_check_symmetric_rejects_asymmetry_relative_to_the_largest_entry():
    A = np.array([[2.0, 1.0], [1.1, 3.0]])
    with pytest.raises(ValueError, match=r"A must be symmetric.*3\.33e-02"):
        check_symmetric(A, "A")
    # the test is relative: the same shape scaled by 1e-20 fails the same way
    with pytest.raises(ValueError, match="symmetric"):
        check_symmetric(1e-20 * A, "A")
    # and a loose tolerance accepts it
    check_symmetric(A, "A", rtol=0.1)


def test_check_symmetric_zero_and_empty_matrices():
    np.testing.assert_array_equal(check_symmetric(np.zeros((3, 3)), "Z"), 0.0)
    assert check_symmetric(np.zeros((0, 0)), "E").shape == (0, 0)


@pytest.mark.parametrize("bad", [np.ones(3), np.ones((2, 3)), np.ones((2, 2, 2))])
def test_check_symmetric_rejects_non_square(bad):
    with pytest.raises(ValueError, match="square"):
        check_symmetric(bad, "A")


@pytest.mark.parametrize("scale", [1e-10, 1.0, 1e10])
def test_psd_rejects_negative_definite_at_any_scale(scale):
    # a relative test: -1e-10 I is as indefinite as -I
    with pytest.raises(ValueError, match="positive semidefinite"):
        check_positive_semidefinite(-scale * np.eye(3), "Q")


@pytest.mark.parametrize("scale", [1e-10, 1.0, 1e10])
def test_psd_rejects_a_small_negative_eigenvalue_relative_to_the_largest(scale):
    Q = scale * np.diag([1.0, 0.5, -1e-6])
    with pytest.raises(ValueError, match="smallest eigenvalue"):
        check_positive_semidefinite(Q, "Q")


@pytest.mark.parametrize("scale", [1e-10, 1.0, 1e10])
def test_psd_accepts_rounding_noise_relative_to_the_largest(scale):
    Q = scale * np.diag([1.0, 0.5, -1e-12])
    out = check_positive_semidefinite(Q, "Q")
    np.testing.assert_array_equal(out, Q)


def test_psd_accepts_zero_and_singular_matrices():
    check_positive_semidefinite(np.zeros((2, 2)), "Q")
    v = np.array([[1.0], [2.0]])
    check_positive_semidefinite(v @ v.T, "Q")
    assert check_positive_semidefinite(np.zeros((0, 0)), "Q").shape == (0, 0)


def test_positive_definite():
    check_positive_definite(np.diag([1e-12, 1.0]), "M")
    with pytest.raises(ValueError, match="positive definite; its smallest eigenvalue is 0"):
        check_positive_definite(np.diag([0.0, 1.0]), "M")


# --------------------------------------------------------------------------------------------
# as_matrix
# --------------------------------------------------------------------------------------------


def test_as_matrix_returns_a_float_matrix():
    out = as_matrix([[1, 2, 3]], "B", 1, 3)
    assert out.dtype == float and out.shape == (1, 3)
    assert as_matrix(np.ones((2, 5)), "B").shape == (2, 5)
    assert as_matrix(np.ones((2, 5)), "B", rows=2).shape == (2, 5)
    assert as_matrix(np.ones((2, 5)), "B", cols=5).shape == (2, 5)


@pytest.mark.parametrize(
    "shape, rows, cols, message",
    [
        ((3,), None, None, "B must be a matrix, got shape"),
        ((2, 2, 2), None, None, "B must be a matrix"),
        ((2, 3), 3, None, "B must be 3 x any, got 2 x 3"),
        ((2, 3), None, 2, "B must be any x 2, got 2 x 3"),
        ((2, 3), 2, 4, "B must be 2 x 4, got 2 x 3"),
    ],
)
def test_as_matrix_shape_errors(shape, rows, cols, message):
    with pytest.raises(ValueError, match=message):
        as_matrix(np.ones(shape), "B", rows, cols)


def test_as_matrix_rejects_nan():
    with pytest.raises(ValueError, match="B contains NaN"):
        as_matrix([[1.0, np.nan]], "B")
