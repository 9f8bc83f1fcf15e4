"""Cubic spline through nodal values, offshore_ocp/drive_functions/spline.py, eqs. (10.8)-(10.11).

Tolerances: the spline is a linear map computed with one dense solve and a few
products, so quantities of order 1 carry round-off of order 1e-14; "exact" checks use
1e-10 (relative to the data's scale), which leaves four orders of magnitude for the
condition number of the small tridiagonal systems on unequal knots.
"""
import numpy as np
import pytest
import scipy.interpolate

from offshore_ocp.drive_functions import CubicSpline

EXACT = 1e-10  # round-off headroom, see the module docstring


def random_spline_data(seed, n=9, span=10.0):
    """Unequal knots (random gaps in [0.2, 2], shifted randomly) and nodal values."""
    rng = np.random.default_rng(seed)
    gaps = rng.uniform(0.2, 2.0, n - 1)          # ratios up to 10 between neighbouring segments
    knots = rng.uniform(-3, 3) + np.concatenate([[0.0], np.cumsum(gaps)])
    values = rng.normal(scale=2.0, size=n)
    return knots, values


END_PAIRS = [("natural", "natural"), ("clamped", "clamped"),
             ("natural", "clamped"), ("clamped", "natural")]
SCIPY_BC = {"natural": (2, 0.0), "clamped": (1, 0.0)}


def poly_eval(coef, knot, M_left, t, derivative=0):
    """Segment polynomial (10.9): a s^3 + b s^2 + c s + M_{i-1}, s = t - t_{i-1}."""
    a, b, c = coef
    s = t - knot
    if derivative == 0:
        return a * s**3 + b * s**2 + c * s + M_left
    if derivative == 1:
        return 3 * a * s**2 + 2 * b * s + c
    if derivative == 2:
        return 6 * a * s + 2 * b
    return 6 * a + 0.0 * s


@pytest.mark.parametrize("start,end", END_PAIRS)
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_interpolates_nodes(seed, start, end):
    knots, M = random_spline_data(seed)
    s = CubicSpline(knots, start=start, end=end)
    # at every knot, including both ends (the last knot uses the last segment's right end)
    assert np.allclose(s.evaluate(M, knots), M, rtol=0, atol=EXACT * np.abs(M).max())


@pytest.mark.parametrize("start,end", END_PAIRS)
@pytest.mark.parametrize("seed", [3, 4])
def test_continuity_at_interior_knots_from_coefficients(seed, start, end):
    """Left limit (previous segment's polynomial at its right end) vs right limit
    (next segment at s = 0) of M, M', M''. The third derivative must jump somewhere:
    otherwise the comparison could not tell continuous from discontinuous."""
    knots, M = random_spline_data(seed)
    s = CubicSpline(knots, start=start, end=end)
    C = s.coefficients(M)
    scale = np.abs(M).max()
    jumps3 = []
    for i in range(1, len(knots) - 1):
        for k in range(4):
            left = poly_eval(C[i - 1], knots[i - 1], M[i - 1], knots[i], k)
            right = poly_eval(C[i], knots[i], M[i], knots[i], k)
            if k < 3:
                # derivatives scale like M / h^k; the shortest segment is 0.2 long
                assert abs(left - right) <= EXACT * scale / 0.2**k, (i, k)
            else:
                jumps3.append(abs(left - right))
    assert max(jumps3) > 1e-3 * scale  # a generic cubic spline is not C3


@pytest.mark.parametrize("seed", [5, 6])
def test_continuity_at_interior_knots_from_evaluate(seed):
    """The same through evaluate() at knot -+ eps: a C^k function's k-th derivative moves by
    at most eps * max|M^(k+1)| across the knot; the third derivative is bounded by the
    data, so a 1e-6 * scale tolerance is loose for eps = 1e-9 yet catches any real jump,
    which is of order scale / h^k >= 0.1 * scale."""
    knots, M = random_spline_data(seed)
    s = CubicSpline(knots)
    eps = 1e-9
    scale = np.abs(M).max()
    interior = knots[1:-1]
    for k in range(3):
        left = s.evaluate(M, interior - eps, k)
        right = s.evaluate(M, interior + eps, k)
        assert np.allclose(left, right, rtol=0, atol=1e-6 * scale / 0.2**k), k


@pytest.mark.parametrize("seed", [7, 8])
def test_end_conditions(seed):
    knots, M = random_spline_data(seed)
    ends = knots[[0, -1]]
    scale = np.abs(M).max()
    natural = CubicSpline(knots, "natural", "natural")
    # M'' = 0 at both ends; second derivatives are of order scale / h^2 <= 25 scale
    assert np.allclose(natural.evaluate(M, ends, 2), 0.0, atol=EXACT * 25 * scale)
    clamped = CubicSpline(knots, "clamped", "clamped")
    assert np.allclose(clamped.evaluate(M, ends, 1), 0.0, atol=EXACT * 5 * scale)
    mixed = CubicSpline(knots, "natural", "clamped")
    assert abs(mixed.evaluate(M, ends[:1], 2)[0]) <= EXACT * 25 * scale
    assert abs(mixed.evaluate(M, ends[1:], 1)[0]) <= EXACT * 5 * scale
    # and the conditions are not met by accident: the natural spline's end slopes and
    # the clamped spline's end curvatures are generically far from zero
    assert np.abs(natural.evaluate(M, ends, 1)).max() > 1e-3 * scale
    assert np.abs(clamped.evaluate(M, ends, 2)).max() > 1e-3 * scale


@pytest.mark.parametrize("start,end", END_PAIRS)
@pytest.mark.parametrize("seed", [10, 11, 12])
def test_agrees_with_scipy(seed, start, end):
    """Same interpolation problem, independent implementation: value and derivatives 1..3
    agree to 1e-10 (scaled by the derivative's size, scale / h_min^k)."""
    knots, M = random_spline_data(seed)
    ours = CubicSpline(knots, start=start, end=end)
    ref = scipy.interpolate.CubicSpline(knots, M, bc_type=(SCIPY_BC[start], SCIPY_BC[end]))
    tt = np.linspace(knots[0], knots[-1], 997)     # not aligned with the knots
    scale = np.abs(M).max()
    for k in range(4):
        assert np.allclose(ours.evaluate(M, tt, k), ref(tt, k), rtol=0,
                           atol=EXACT * scale / 0.2**k), k


@pytest.mark.parametrize("start,end", END_PAIRS)
def test_coefficients_match_scipy_and_formula(start, end):
    knots, M = random_spline_data(13)
    s = CubicSpline(knots, start=start, end=end)
    C = s.coefficients(M)
    assert C.shape == (len(knots) - 1, 3)
    ref = scipy.interpolate.CubicSpline(knots, M, bc_type=(SCIPY_BC[start], SCIPY_BC[end]))
    # scipy stores the local power basis highest power first: rows 0..2 are a, b, c and
    # row 3 is M_{i-1}, exactly the form of (10.9)
    assert np.allclose(C, ref.c[:3].T, rtol=0, atol=EXACT * np.abs(M).max() / 0.2**3)
    assert np.allclose(ref.c[3], M[:-1], atol=EXACT)
    # rebuild the spline by (10.9) on a dense grid
    rng = np.random.default_rng(14)
    tt = np.sort(rng.uniform(knots[0], knots[-1], 500))
    idx = np.clip(np.searchsorted(knots, tt, side="right") - 1, 0, len(knots) - 2)
    for k in range(3):
        rebuilt = np.array([poly_eval(C[i], knots[i], M[i], t, k) for i, t in zip(idx, tt)])
        assert np.allclose(rebuilt, s.evaluate(M, tt, k), rtol=0,
                           atol=EXACT * np.abs(M).max() / 0.2**k), k


def test_natural_reproduces_linear_function():
    """A linear function has M'' = 0 everywhere, so it is the natural spline of its values."""
    knots, _ = random_spline_data(20)
    f = lambda t: 0.7 - 1.3 * t
    s = CubicSpline(knots, "natural", "natural")
    tt = np.linspace(knots[0], knots[-1], 301)
    scale = np.abs(f(knots)).max()
    assert np.allclose(s.evaluate(f(knots), tt), f(tt), rtol=0, atol=EXACT * scale)
    assert np.allclose(s.evaluate(f(knots), tt, 1), -1.3, rtol=0, atol=EXACT * scale / 0.2)


def test_clamped_reproduces_cubic_with_flat_ends():
    """f = 3 s^2 - 2 s^3 (s mapped to [0, 1]) is a cubic with f' = 0 at both ends: the clamped
    spline of its values must be f itself (uniqueness), on unequal knots."""
    knots = np.array([0.0, 0.1, 0.35, 0.4, 0.8, 1.0]) * 4.0 + 1.0
    s_of = lambda t: (t - knots[0]) / (knots[-1] - knots[0])
    f = lambda t: 3 * s_of(t) ** 2 - 2 * s_of(t) ** 3
    spline = CubicSpline(knots, "clamped", "clamped")
    tt = np.linspace(knots[0], knots[-1], 401)
    assert np.allclose(spline.evaluate(f(knots), tt), f(tt), rtol=0, atol=EXACT)
    assert np.allclose(spline.evaluate(f(knots), tt, 3), -12 / 4.0**3, rtol=0, atol=1e-8)
    # with natural ends the same data are NOT reproduced (f'' != 0 at the ends)
    natural = CubicSpline(knots)
    assert np.abs(natural.evaluate(f(knots), tt) - f(tt)).max() > 1e-3


def test_mixed_ends_reproduce_cubic():
    """f = t^3 - 3t on [0, 1]: f''(0) = 0 and f'(1) = 0, so a natural-start, clamped-end
    spline reproduces it."""
    knots = np.array([0.0, 0.15, 0.5, 0.6, 1.0])
    f = lambda t: t**3 - 3 * t
    s = CubicSpline(knots, "natural", "clamped")
    tt = np.linspace(0, 1, 201)
    assert np.allclose(s.evaluate(f(knots), tt), f(tt), rtol=0, atol=EXACT)


def test_sin_interpolation_error_is_fourth_order():
    """sin on [0, pi] has zero second derivative at both ends, so the natural end condition
    is consistent and the max error is O(h^4); the observed order between h and h/2 (and
    h/2, h/4) must exceed 3.5 (the asymptotic value is 4; 0.5 covers pre-asymptotics)."""
    tt = np.linspace(0, np.pi, 4001)
    errors = []
    for n in (8, 16, 32):
        knots = np.linspace(0, np.pi, n + 1)
        s = CubicSpline(knots)
        errors.append(np.abs(s.evaluate(np.sin(knots), tt) - np.sin(tt)).max())
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(orders > 3.5), orders
    assert np.all(orders < 4.5), orders   # not better than cubic interpolation can be


def test_basis_is_linear_map():
    """evaluate(M) = basis @ M, and the basis of a combination is the combination."""
    knots, M1 = random_spline_data(30)
    _, M2 = random_spline_data(31)
    s = CubicSpline(knots)
    tt = np.linspace(knots[0], knots[-1], 57)
    B = s.basis(tt)
    assert B.shape == (tt.size, knots.size)
    lhs = s.evaluate(2.0 * M1 - 3.0 * M2, tt)
    rhs = 2.0 * s.evaluate(M1, tt) - 3.0 * s.evaluate(M2, tt)
    assert np.allclose(lhs, rhs, rtol=0, atol=EXACT * 10)
    # the basis functions form a partition of unity (constants are reproduced)
    assert np.allclose(B.sum(axis=1), 1.0, rtol=0, atol=EXACT)


@pytest.mark.parametrize("knots", [[0.0, 1.0, 1.0, 2.0], [0.0, 2.0, 1.0], [1.0], [[0.0, 1.0]]])
def test_bad_knots_raise(knots):
    with pytest.raises(ValueError):
        CubicSpline(knots)


@pytest.mark.parametrize("kw", [{"start": "periodic"}, {"end": "not-a-knot"}, {"start": "Natural"}])
def test_bad_end_condition_raises(kw):
    with pytest.raises(ValueError):
        CubicSpline([0.0, 1.0, 2.0], **kw)


def test_bad_derivative_raises():
    s = CubicSpline([0.0, 1.0, 2.0])
    with pytest.raises(ValueError):
        s.basis([0.5], derivative=4)
