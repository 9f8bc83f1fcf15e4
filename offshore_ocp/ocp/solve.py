"""One entry point for every solution method; names the valid ones when one is wrong."""
from .multiple_shooting import SOLVER_OPTIONS, solve_multiple_shooting
from .single_shooting import solve_nelder_mead

METHODS = tuple(SOLVER_OPTIONS) + ("nelder-mead",)


def solve(ocp, method="ipopt", **options):
    if method == "nelder-mead":
        return solve_nelder_mead(ocp, **options)
    if method in SOLVER_OPTIONS:
        return solve_multiple_shooting(ocp, solver=method, **options)
    raise ValueError(f"method {method!r}: expected one of {', '.join(METHODS)}")
