"""The jib crane's inverse-kinematics feedforward, in CasADi operations: from the motion
reference unit's reading of the vessel's six DOFs (values and rates, ``delay`` periods old),
the drive angles and rates that hold the load still at its rest position r_L0.

1. The DOFs are extrapolated over the delay with their measured rates, q(t_k) ~ q_m + d T q'_m
   (d the periods the reading lags, fewer while the loop starts).
2. The quasi-static inverse kinematics of (10.55) at that deck position: a fixed number of
   Newton steps (10.56) from the previous period's angles (``ik.py``), each a 3 x 3 solve.
   An iterate that is not finite is dropped for the previous angles (and logged).
3. The angles' rates from the implicit function theorem, -J^-1 dg/dt.

The reading comes in as sensor channels of the loop engine (``SENSORS``: the MRU's values
and rates of the six DOFs at the period's sample), delayed with the measurement.
"""
import casadi as ca

from ...motion.dof_input import DOFS
from .ik import ik_functions

SENSORS = tuple(f"measured_{d}" for d in DOFS) + tuple(f"measured_{d}_rate" for d in DOFS)


def finite(v):
    """1 when every entry of ``v`` is finite (0 for NaN too)."""
    ok = ca.SX(1)
    for i in range(v.numel()):
        ok = ca.logic_and(ok, ca.fabs(v[i]) < ca.inf)
    return ok


class IkFeedforward:
    """``feedforward(lag, m, q_prev) -> (angles, rates, failed)``: ``lag`` the time the
    reading is extrapolated over (s), ``m`` the ``SENSORS`` channels by name, ``q_prev`` the
    previous period's angles (drum, theta, gamma); ``failed`` is 1 when the Newton iterate
    was not finite and ``q_prev`` was kept."""

    def __init__(self, params, dof_input, newton_iterations=3):
        self.residual, self.rate, self.r_L0 = ik_functions(params, dof_input)
        self.newton_iterations = int(newton_iterations)

    def __call__(self, lag, m, q_prev):
        values = ca.vertcat(*[m[f"measured_{d}"] for d in DOFS])
        rates = ca.vertcat(*[m[f"measured_{d}_rate"] for d in DOFS])
        dofs = values + lag * rates
        inputs = ca.vertcat(dofs, rates, dofs, rates)       # the DOFs at both ends of the interval
        q = q_prev
        for _ in range(self.newton_iterations):
            g, J, _, _ = self.residual(0.0, q, inputs)
            q = q - ca.solve(J, g)
        ok = finite(q)
        q = ca.if_else(ok, q, q_prev)
        return q, self.rate(0.0, q, inputs), 1.0 - ok
