"""The RTI's QP solvers on QPs recorded in the A-frame's closed loop, against a reference
solved here: the KKT system on the active set that osqp's polishing finds, certified by
its primal feasibility and the signs of its bound multipliers."""
import casadi as ca
import numpy as np
import pytest

from offshore_ocp.control.qp_solvers import OcpStructure, qp_solver_options
from offshore_ocp.control.rti import FEASIBILITY_TOL
from offshore_ocp.devices.aframe import simulate as aframe_simulate
from offshore_ocp.io.config import load_config
from tests.conftest import PROBLEMS


@pytest.fixture(scope="module")
def recorded_qps():
    """Every fifth QP of 20 s of the A-frame's sqp-rti loop, and the QP's structure."""
    cfg = load_config(PROBLEMS / "aframe_mpc.yaml")
    cfg = cfg.model_copy(update={"closed_loop": cfg.closed_loop.model_copy(update={"duration_s": 30.0})})
    sc = aframe_simulate.scenario(cfg)
    mru = aframe_simulate.mru_record(cfg, sc)
    ctrl = aframe_simulate.mpc_controller(cfg, sc, mru, "sqp-rti")
    ctrl.horizon.qp_log = []
    aframe_simulate.run(sc, ctrl, mru)
    L = ctrl.horizon.layout
    return ctrl.horizon.qp_log[::5], OcpStructure(L.N, L.nx, L.nu), L.nu, L.nx


def _arrays(qp):
    return {k: np.asarray(ca.DM(v).full()) for k, v in qp.items()}


def certified_reference(qp, guess):
    """x solving the KKT system with the bounds active at ``guess`` held; None unless it is
    feasible and every held bound's multiplier has the sign of a minimum."""
    a = _arrays(qp)
    H, g, A, b = a["h"], a["g"].ravel(), a["a"], a["lba"].ravel()
    lo, hi = a["lbx"].ravel(), a["ubx"].ravel()
    finite = np.isfinite(lo) & np.isfinite(hi)
    bound = np.maximum(np.abs(np.where(finite, lo, 0.0)), np.abs(np.where(finite, hi, 0.0)))
    scale = np.maximum(1.0, bound)
    at_lo = np.abs(guess - lo) <= 1e-7 * scale
    at_hi = np.abs(guess - hi) <= 1e-7 * scale
    held = np.flatnonzero(at_lo | at_hi)
    n, m = H.shape[0], A.shape[0] + held.size
    E = np.vstack([A, np.eye(n)[held]])
    K = np.block([[H, E.T], [E, np.zeros((m, m))]])
    rhs = np.r_[-g, b, np.where(at_lo[held], lo[held], hi[held])]
    sol = np.linalg.solve(K, rhs)
    x, lam = sol[:n], sol[n + A.shape[0]:]
    free = lo[held] != hi[held]
    signs_ok = np.all(np.where(at_lo[held], lam, -lam)[free] <= 1e-6 * np.abs(lam).max(initial=1.0))
    feasible = np.all(x >= lo - 1e-8 * scale) and np.all(x <= hi + 1e-8 * scale)
    return x if signs_ok and feasible else None


def _objective(qp, x):
    a = _arrays(qp)
    return 0.5 * x @ a["h"] @ x + a["g"].ravel() @ x


def _solve(name, structure, qps):
    q0 = qps[0]
    solver = ca.conic("qp", name, {"h": q0["h"].sparsity(), "a": q0["a"].sparsity()},
                      qp_solver_options(name, structure))
    return [np.asarray(solver(**qp)["x"]).ravel() for qp in qps]


@pytest.fixture(scope="module")
def references(recorded_qps):
    qps, structure, _, _ = recorded_qps
    polished = _solve("osqp", structure, qps)
    refs = [certified_reference(qp, x) for qp, x in zip(qps, polished)]
    assert sum(r is not None for r in refs) >= 0.9 * len(refs), "too few QPs certified"
    return refs


# (relative objective difference, first-control difference in rad/s^2) each solver holds,
# about ten times the worst measured here: hpipm stops at residuals of 1e-6 on KKT systems
# of condition ~1e9 (worst 1e-4 in the objective and 7.7e-3 rad/s^2 in the first control,
# median 4e-7), daqp's proximal iterations leave a little (1.6e-5), osqp's polished step is
# the active set's KKT solution
TOLERANCES = {"hpipm": (1e-3, 5e-2), "osqp": (1e-5, 1e-5), "daqp": (1e-5, 2e-4)}


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(TOLERANCES))
def test_step_agrees_with_the_certified_reference(name, recorded_qps, references):
    qps, structure, nu, nx = recorded_qps
    rel_f, du = TOLERANCES[name]
    for qp, x, ref in zip(qps, _solve(name, structure, qps), references):
        if ref is None:
            continue
        f, f_ref = _objective(qp, x), _objective(qp, ref)
        assert abs(f - f_ref) <= rel_f * max(abs(f_ref), 1.0), (name, f, f_ref)
        assert np.abs(x[nx:nx + nu] - ref[nx:nx + nu]).max() <= du, name


@pytest.mark.slow
def test_qrqp_breaking_its_bounds_is_caught(recorded_qps, references):
    """qrqp reports success on these QPs while its steps break their bounds (measured: by
    up to 23 rad/s^2 on the A-frame); the RTI's feasibility check is what keeps such a step
    off the drive."""
    qps, structure, _, _ = recorded_qps
    broken = 0
    for qp, x in zip(qps, _solve("qrqp", structure, qps)):
        a = _arrays(qp)
        worst = max(np.abs(a["a"] @ x - a["lba"].ravel()).max(), (a["lbx"].ravel() - x).max(),
                    (x - a["ubx"].ravel()).max())
        broken += worst > FEASIBILITY_TOL
    assert broken > 0, "qrqp solved every recorded QP: drop this test's premise and compare it like the others"


def test_hpipm_without_the_stage_structure_is_refused():
    with pytest.raises(ValueError, match="needs the OCP structure"):
        qp_solver_options("hpipm")
    options = qp_solver_options("hpipm", OcpStructure(30, 8, 1))
    assert options["nx"] == [8] * 31 and options["nu"] == [1] * 30 + [0] and options["N"] == 30


def test_an_unknown_qp_solver_names_the_valid_ones():
    with pytest.raises(ValueError, match="hpipm, qrqp, osqp, daqp"):
        qp_solver_options("gurobi")
