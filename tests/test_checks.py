"""Tests of ssclib.core._checks: the shared input validation (read-only results, relative
semidefiniteness, complex input, symmetry, matrix shapes, scalars, counts, choices, labels)."""

import numpy as np
import pytest

from ssclib.core._checks import (
    as_matrix,
    as_square,
    as_vector,
    check_bool,
    check_callable,
    check_choice,
    check_count,
    check_finite,
    check_in_range,
    check_labels,
    check_nonnegative,
    check_positive,
    check_positive_definite,
    check_positive_semidefinite,
    check_real,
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


@pytest.mark.parametrize("bad", [[True, False], ["1.0", "2.0"], [None, 1.0], [[1.0, 2.0], [3.0]]])
def test_check_finite_rejects_bools_strings_none_and_ragged(bad):
    with pytest.raises(ValueError, match="x must be numeric"):
        check_finite(bad, "x")


# --------------------------------------------------------------------------------------------
# scalars: check_real, check_positive, check_nonnegative, check_in_range
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("good, expected", [(2, 2.0), (2.5, 2.5), (np.float32(0.5), 0.5), (np.int64(3), 3.0),
                                            (np.array(1.5), 1.5), (-4.0, -4.0)])
def test_check_real_accepts_real_numbers(good, expected):
    out = check_real(good, "x")
    assert type(out) is float and out == expected


@pytest.mark.parametrize("bad", [True, np.bool_(False), "1.0", None, 1 + 2j, np.array([1.0, 2.0]), [1.0]])
@pytest.mark.parametrize("check", [check_real, check_positive, check_nonnegative])
def test_scalar_checks_refuse_what_is_not_a_real_number(check, bad):
    with pytest.raises(TypeError, match="gain must be a real number"):
        check(bad, "gain")


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
@pytest.mark.parametrize("check", [check_real, check_positive, check_nonnegative])
def test_scalar_checks_refuse_nan_and_inf(check, bad):
    with pytest.raises(ValueError, match="gain must be a .*finite number"):
        check(bad, "gain")


@pytest.mark.parametrize("bad", [0.0, -1e-300, -3])
def test_check_positive_refuses_zero_and_negative(bad):
    with pytest.raises(ValueError, match="time_unit must be a positive finite number"):
        check_positive(bad, "time_unit")


def test_check_nonnegative_accepts_zero_and_refuses_negative():
    assert check_nonnegative(0, "pd_floor") == 0.0
    assert str(check_nonnegative(-0.0, "pd_floor")) == "0.0"
    with pytest.raises(ValueError, match=r"pd_floor must be a finite number >= 0, got -1"):
        check_nonnegative(-1, "pd_floor")


@pytest.mark.parametrize(
    "value, low, high, lo_open, hi_open, message",
    [
        (0.0, 0.0, 1.0, True, True, r"factor must lie in \(0, 1\), got 0.0"),
        (1.0, 0.0, 1.0, False, True, r"factor must lie in \[0, 1\), got 1.0"),
        (1.5, 0.0, 1.0, False, False, r"factor must lie in \[0, 1\], got 1.5"),
        (-1.0, 0.0, None, False, False, r"factor must lie in \[0, inf\), got -1.0"),
        (2.0, None, 1.0, False, False, r"factor must lie in \(-inf, 1\], got 2.0"),
    ],
)
def test_check_in_range_bounds(value, low, high, lo_open, hi_open, message):
    with pytest.raises(ValueError, match=message):
        check_in_range(value, "factor", low, high, low_open=lo_open, high_open=hi_open)


def test_check_in_range_accepts_the_closed_bounds():
    assert check_in_range(0, "xi", 0.0, 1.0) == 0.0
    assert check_in_range(1, "xi", 0.0, 1.0) == 1.0
    assert check_in_range(0.5, "xi", 0.0, 1.0, low_open=True, high_open=True) == 0.5


# --------------------------------------------------------------------------------------------
# counts, flags, choices, labels, callables, vectors
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("good", [0, 3, np.int32(3), np.int64(7), np.array(4)])
def test_check_count_accepts_integers(good):
    out = check_count(good, "n")
    assert type(out) is int and out == int(good)


@pytest.mark.parametrize("bad", [2.5, 2.0, np.float64(3.0), True, np.bool_(True), "3", None, [3]])
def test_check_count_refuses_non_integers_instead_of_truncating(bad):
    with pytest.raises(TypeError, match="n_starts must be an integer, got"):
        check_count(bad, "n_starts")


def test_check_count_range():
    assert check_count(1, "n_starts", minimum=1) == 1
    with pytest.raises(ValueError, match="n_starts must be an integer >= 1, got 0"):
        check_count(0, "n_starts", minimum=1)
    with pytest.raises(ValueError, match="n_modes must be an integer between 1 and 19, got 20"):
        check_count(20, "n_modes", minimum=1, maximum=19)


@pytest.mark.parametrize("bad", [0, 1, "yes", None, np.array([True])])
def test_check_bool_refuses_what_is_not_a_bool(bad):
    with pytest.raises(TypeError, match="wide must be True or False"):
        check_bool(bad, "wide")


def test_check_bool_accepts_bools():
    assert check_bool(np.bool_(True), "wide") is True
    assert check_bool(False, "wide") is False


def test_check_choice():
    assert check_choice("guyan", "method", ("partition", "guyan")) == "guyan"
    assert check_choice(-1, "sign", (-1, 1)) == -1
    assert check_choice(np.int64(1), "sign", (-1, 1)) == 1
    with pytest.raises(ValueError, match=r"method must be one of 'partition', 'guyan'; got 'guyen' \(did you mean 'guyan'\?\)"):
        check_choice("guyen", "method", ("partition", "guyan"))


@pytest.mark.parametrize("bad", [True, "1", 1.5, None, np.array([1, -1])])
def test_check_choice_refuses_lookalikes(bad):
    with pytest.raises(ValueError, match="sign must be one of -1, 1; got"):
        check_choice(bad, "sign", (-1, 1))


def test_check_labels():
    assert check_labels("w5", "sensors") == ("w5",)
    assert check_labels(iter(["w5", "w7"]), "sensors", {"w5", "w7"}) == ("w5", "w7")
    assert check_labels([], "sensors", allow_empty=True) == ()
    assert check_labels(["w5", "w5"], "x", unique=False) == ("w5", "w5")


@pytest.mark.parametrize(
    "bad, error, message",
    [
        (5, TypeError, "sensors must be a string or a sequence of strings"),
        ([5], TypeError, "sensors must be strings, got 5"),
        (["w5", ""], ValueError, "sensors must be non-empty strings"),
        ([], ValueError, "sensors must name at least one label"),
        (["w5", "w7", "w5"], ValueError, "sensors must be unique; repeated: w5"),
        (["w5", "w4"], KeyError, "sensors: unknown label.*'w4'; known: w5, w7"),
    ],
)
def test_check_labels_errors(bad, error, message):
    with pytest.raises(error, match=message):
        check_labels(bad, "sensors", ("w5", "w7"))


def test_check_callable():
    assert check_callable(print, "progress") is print
    assert check_callable(None, "progress", optional=True) is None
    with pytest.raises(TypeError, match="progress must be callable or None, got 3"):
        check_callable(3, "progress", optional=True)
    with pytest.raises(TypeError, match="progress must be callable, got None"):
        check_callable(None, "progress")


def test_as_vector():
    np.testing.assert_array_equal(as_vector(2.0, "zeta"), [2.0])
    assert as_vector([1, 2], "zeta", 2).dtype == float
    assert as_vector([1j], "poles", complex_ok=True).dtype == complex
    with pytest.raises(ValueError, match="zeta must be a vector"):
        as_vector(np.ones((2, 2)), "zeta")
    with pytest.raises(ValueError, match="zeta must have 3 entries, got 2"):
        as_vector([1, 2], "zeta", 3)
    with pytest.raises(ValueError, match="zeta must not be empty"):
        as_vector([], "zeta", allow_empty=False)
    with pytest.raises(ValueError, match="zeta contains NaN"):
        as_vector([np.nan], "zeta")
