"""The QP solvers the MPC's SQP iterations run on, with the options that make each quiet,
bounded and accurate enough to be compared with the others.

- ``hpipm``: the structure-exploiting interior point (Riccati recursion per stage) of
  acados. CasADi's interface must be told the stage dimensions (N, nx, nu, ng): without
  them it guesses them from the sparsity and can return a wrong step while reporting
  success, so a set-up without the structure is refused.
- ``qrqp``: CasADi's own active-set solver on a sparse QR factorisation (self-contained C
  when generated).
- ``osqp``: ADMM (first order); polished to an active-set solution so its step is
  comparable with the others'.
- ``daqp``: a dense dual active-set solver (meant for condensed QPs; on the sparse horizon
  QP it is slow, kept for comparison).
"""
from dataclasses import dataclass

QP_SOLVERS = ("hpipm", "qrqp", "osqp", "daqp")


@dataclass(frozen=True)
class OcpStructure:
    """Stage dimensions of an optimal-control QP: N intervals, nx states at every node,
    nu controls on every interval, no general constraints (bounds only)."""

    N: int
    nx: int
    nu: int

    def hpipm_options(self):
        return {"N": self.N, "nx": [self.nx] * (self.N + 1), "nu": [self.nu] * self.N + [0],
                "ng": [0] * (self.N + 1)}


def qp_solver_options(name, structure=None, max_iter=100):
    """CasADi ``conic`` options for ``name`` (one of QP_SOLVERS); ``structure`` an
    :class:`OcpStructure`, required by hpipm."""
    if name not in QP_SOLVERS:
        raise ValueError(f"qp_solver {name!r}: expected one of {', '.join(QP_SOLVERS)}")
    common = {"error_on_fail": False}
    if name == "hpipm":
        if structure is None:
            raise ValueError("qp_solver 'hpipm' needs the OCP structure (N, nx, nu, ng per stage): "
                             "without it CasADi's hpipm can return a wrong step and report success")
        # speed_abs, the fastest of hpipm's modes, to residuals of 1e-6: one QP per sample of
        # a linearisation needs no more (the A-frame's loop keeps its efficiency, one
        # iteration fewer than at hpipm's 1e-8: benchmarks/results/mpc_aframe.md)
        tol = {f"res_{k}_max": 1e-6 for k in "gbdm"}
        return {**common, **structure.hpipm_options(),
                "hpipm": {"iter_max": int(max_iter), "mode": "speed_abs", **tol}}
    if name == "qrqp":
        return {**common, "print_iter": False, "print_header": False, "print_info": False,
                "max_iter": int(max_iter)}
    if name == "osqp":
        # to 1e-6, then polished: the active set's KKT solution, exact where osqp found the set
        return {**common, "osqp": {"verbose": False, "eps_abs": 1e-6, "eps_rel": 1e-6,
                                   "max_iter": 40 * int(max_iter), "polishing": True}}
    # the Gauss-Newton Hessian is only semidefinite: daqp's proximal-point iterations make
    # the QP strictly convex for it
    return {**common, "daqp": {"iter_limit": 10 * int(max_iter), "eps_prox": 1e-4}}
