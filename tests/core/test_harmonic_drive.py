"""Pseudo-harmonic drive function, offshore_ocp/drive_functions/harmonic.py, eq. (10.38.2).

phi(t) = A0 + sum_i A_i sin(w_i t + a_i), X = [A0, A1, w1, a1, A2, w2, a2, ...] (10.39.2).
"""
import casadi as ca
import numpy as np
import pytest

from offshore_ocp.drive_functions import PseudoHarmonic

# three harmonics with frequencies spread over a decade, so derivative scaling w^k matters
X_REF = np.array([0.3, 1.2, 0.5, 0.1, -0.7, 1.3, 2.0, 0.25, 4.0, -1.0])
T_REF = np.linspace(-2.0, 15.0, 73)


def by_hand(X, t, k=0):
    """Derivatives written out term by term (not via the phase shift trick in the library)."""
    A0 = X[0]
    out = np.full_like(t, A0 if k == 0 else 0.0, dtype=float)
    for i in range((len(X) - 1) // 3):
        A, w, a = X[1 + 3 * i: 4 + 3 * i]
        arg = w * t + a
        out += {0: A * np.sin(arg), 1: A * w * np.cos(arg), 2: -A * w**2 * np.sin(arg),
                3: -A * w**3 * np.cos(arg)}[k]
    return out


def test_sizes_and_split():
    h = PseudoHarmonic(3)
    assert h.n_params == 10
    A0, terms = h.split(X_REF)
    assert A0 == X_REF[0]
    assert terms == [tuple(X_REF[1:4]), tuple(X_REF[4:7]), tuple(X_REF[7:10])]


@pytest.mark.parametrize("bad", [0, -1])
def test_needs_a_harmonic(bad):
    with pytest.raises(ValueError):
        PseudoHarmonic(bad)


@pytest.mark.parametrize("k", [0, 1, 2, 3])
def test_numeric_value_and_derivatives_formula(k):
    # pure float arithmetic on both sides: agreement to a few ulps of values of order
    # sum |A| w^k <= 4 * 64, hence 1e-12 relative
    got = PseudoHarmonic(3).evaluate(X_REF, T_REF, k)
    ref = by_hand(X_REF, T_REF, k)
    assert got.shape == T_REF.shape
    assert np.allclose(got, ref, rtol=1e-12, atol=1e-12 * np.abs(ref).max())


def test_scalar_time_and_single_harmonic():
    h = PseudoHarmonic(1)
    X = [2.0, 0.5, np.pi, 0.0]                    # 2 + 0.5 sin(pi t)
    assert abs(h.evaluate(X, 0.5) - 2.5) < 1e-14  # sin(pi/2) = 1
    assert abs(h.evaluate(X, 0.0, 1) - 0.5 * np.pi) < 1e-14
    assert abs(h.evaluate(X, 0.5, 2) + 0.5 * np.pi**2) < 1e-13


def symbolic_derivatives(sym):
    """phi and the library's phi', phi'' in symbols of type sym (SX or MX), with the
    reference derivatives from CasADi's algorithmic differentiation of phi."""
    h = PseudoHarmonic(3)
    X = sym.sym("X", h.n_params)
    t = sym.sym("t")
    phi = h.evaluate(X, t, 0)
    d1 = h.evaluate(X, t, 1)
    d2 = h.evaluate(X, t, 2)
    ad1 = ca.jacobian(phi, t)
    ad2 = ca.jacobian(ad1, t)
    return ca.Function("f", [X, t], [phi, d1, d2, ad1, ad2])


@pytest.mark.parametrize("sym", [ca.SX, ca.MX])
def test_symbolic_matches_numeric_and_casadi_ad(sym):
    f = symbolic_derivatives(sym)
    for t in T_REF[::6]:
        phi, d1, d2, ad1, ad2 = (float(v) for v in f(X_REF, t))
        # AD is exact up to round-off on values of order <= 260: 1e-12 relative
        assert phi == pytest.approx(by_hand(X_REF, np.array([t]))[0], rel=1e-12, abs=1e-12)
        assert d1 == pytest.approx(ad1, rel=1e-12, abs=1e-11)
        assert d2 == pytest.approx(ad2, rel=1e-12, abs=1e-10)


def test_derivatives_wrt_parameters_match_ad():
    """The drive's derivative is also right as a function of the decision vector: the
    parameter Jacobian of phi' equals the time derivative of the parameter Jacobian of phi
    (mixed partials commute), which catches a wrong omega^k factor."""
    h = PseudoHarmonic(2)
    X = ca.SX.sym("X", h.n_params)
    t = ca.SX.sym("t")
    lhs = ca.jacobian(h.evaluate(X, t, 1), X)
    rhs = ca.jacobian(ca.jacobian(h.evaluate(X, t, 0), X), t).T
    f = ca.Function("f", [X, t], [lhs - rhs])
    for tv in (0.0, 1.7, 9.3):
        assert np.abs(np.asarray(f(X_REF[:7], tv))).max() < 1e-12


@pytest.mark.parametrize("k", [1, 2])
def test_derivatives_against_finite_differences(k):
    """Central differences of the (k-1)-th derivative with step d: truncation error
    d^2/6 * max|phi^(k+2)| ~ 1e-8 * 4^(k+2) and round-off eps*|phi|/d ~ 1e-12; a 1e-6
    relative tolerance on the scale of phi^(k) sits between them."""
    h = PseudoHarmonic(3)
    d = 1e-4
    fd = (h.evaluate(X_REF, T_REF + d, k - 1) - h.evaluate(X_REF, T_REF - d, k - 1)) / (2 * d)
    got = h.evaluate(X_REF, T_REF, k)
    assert np.allclose(got, fd, rtol=0, atol=1e-6 * np.abs(got).max())
    # second derivative also straight from values: (phi(t+d) - 2 phi(t) + phi(t-d)) / d^2
    if k == 2:
        d = 1e-3
        fd2 = (h.evaluate(X_REF, T_REF + d) - 2 * h.evaluate(X_REF, T_REF)
               + h.evaluate(X_REF, T_REF - d)) / d**2
        # truncation d^2/12 * |phi''''| ~ 2e-5, round-off 4 eps |phi| / d^2 ~ 1e-9
        assert np.allclose(got, fd2, rtol=0, atol=1e-4 * np.abs(got).max())


def test_mixed_symbolic_time_numeric_params():
    """Numeric X with a symbolic time (how the transcription evaluates a fixed drive)."""
    h = PseudoHarmonic(3)
    t = ca.MX.sym("t")
    f = ca.Function("f", [t], [h.evaluate(X_REF, t, 2)])
    vals = np.array([float(f(tv)) for tv in T_REF[::10]])
    assert np.allclose(vals, by_hand(X_REF, T_REF[::10], 2), rtol=1e-12, atol=1e-10)
