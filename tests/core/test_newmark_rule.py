"""The average-acceleration Newmark rule, the one home of the step both the RFEM A-frame
and the flexible jib crane take: exact for a constant acceleration, and energy-conserving
on an undamped linear oscillator (the rule is the trapezoidal one on q and q')."""
import numpy as np
import pytest

from offshore_ocp.rfem.newmark import ConstrainedNewmark, newmark_predictor, newmark_update


def test_a_constant_acceleration_is_integrated_exactly():
    q, v, a, h = np.array([0.3, -1.0]), np.array([2.0, 0.5]), np.array([-9.81, 1.5]), 0.01
    q1, v1 = newmark_update(*newmark_predictor(q, v, a, h), a, h)
    np.testing.assert_allclose(q1, q + h * v + h * h / 2 * a, rtol=0, atol=1e-15)
    np.testing.assert_allclose(v1, v + h * a, rtol=0, atol=1e-15)


def test_the_undamped_oscillator_keeps_its_energy():
    """m q'' + k q = 0 over 100 periods at 20 steps a period: the rule is implicit and its
    energy m v^2 + k q^2 is a conserved quadratic invariant (to rounding)."""
    m, k, h = 2.0, 50.0, 2 * np.pi / 5.0 / 20
    q, v = np.array([0.1]), np.array([0.0])
    a = -k / m * q
    energy = m * v @ v + k * q @ q
    for _ in range(2000):
        qp, vp = newmark_predictor(q, v, a, h)
        a = -k * qp / (m + k * h * h / 4)          # m a + k (q* + h^2/4 a) = 0
        q, v = newmark_update(qp, vp, a, h)
    assert m * v @ v + k * q @ q == pytest.approx(energy, rel=1e-10)


def test_the_constrained_stepper_takes_the_same_step():
    """One unconstrained DOF through ConstrainedNewmark equals the rule by hand."""
    m, k, h = 2.0, 50.0, 0.01
    stepper = ConstrainedNewmark(np.array([[m]]), np.zeros((1, 1)), np.array([[k]]), np.zeros((1, 0)), h,
                                 drift_control="none")
    q, v = np.array([0.1]), np.array([0.3])
    a = -k / m * q
    q1, v1, a1, _, _ = stepper.step(h, q, v, a, lambda t, q, v: np.zeros(1))
    qp, vp = newmark_predictor(q, v, a, h)
    a_hand = -k * qp / (m + k * h * h / 4)
    q_hand, v_hand = newmark_update(qp, vp, a_hand, h)
    np.testing.assert_allclose(np.r_[q1, v1, a1], np.r_[q_hand, v_hand, a_hand], rtol=1e-12)
