"""Benchmark: one A-frame MPC step (problems/aframe_mpc.yaml, closed_loop.mpc) in offshore_ocp's
RecedingHorizon (solver ipopt) and in do-mpc (pip ``do-mpc``), the same NLP, step by step.

    python -m benchmarks.peers_mpc [--quick] [--steps N] [--out-dir DIR]

The same NLP in both: do-mpc's discrete-time model whose right-hand side is the project's
own interval function F (``interval_function``: 2 RK4 steps per 0.1 s interval, SX, called
symbolically), the pulley motion per interval as do-mpc's time-varying parameters (tvp),
the fixed parameters as constants; lterm |r(x_k, u_k, d_k)|^2, mterm |r(x_N, 0, d_{N-1})|^2
(tvp at stage N set to d_{N-1}); no rterm; the drum-speed bound on x_1..x_N, the drum
acceleration bound on u; x_0 = x_hat as an equality. IPOPT with the project's options
(tol, max_iter, warm_start_init_point, mu_init 1e-3, adaptive mu, expand). The sequence of
x_hat and motion previews is recorded from a short closed loop (``ocp simulate``, mpc, ipopt,
autoregressive predictor; the last samples, after settle_s). Both get the project's first
guess (a zero-control rollout);
then each warm-starts its own way: offshore_ocp from its last solution shifted by one
interval, do-mpc from its last solution unshifted (its design), both with the multipliers.
Steps solved in turn (A B A B ...). Solve time: wall time of the solver call
(RecedingHorizon.solve's own timer; do-mpc's make_step timed around it, and IPOPT's
t_wall_total). Then, untimed, the same steps at IPOPT tol 1e-10: the first controls' agreement.
Writes <out-dir>/peers_mpc.{md,json} (``--quick``: 20 steps, peers_mpc_quick.*).
"""
import statistics
import sys
import time
from pathlib import Path

import casadi as ca
import numpy as np

from offshore_ocp.devices.aframe import simulate as aframe_simulate
from offshore_ocp.devices.aframe.simulate import receding_horizon
from offshore_ocp.io.config import load_config
from offshore_ocp.io.results import write_json

from .harness import arguments, environment, header_lines, load_average

ROOT = Path(__file__).resolve().parent.parent
PROBLEM = ROOT / "problems/aframe_mpc.yaml"


def options(ap):
    ap.add_argument("--steps", type=int, default=50)


def record_sequence(cfg, steps):
    """x_hat and the motion preview (nd x N) of each of ``steps`` closed-loop samples."""
    c = cfg.closed_loop
    dur = c.settle_s + (steps + 1) * c.period_s   # the samples after the settling time
    cfg = cfg.model_copy(update={"closed_loop": c.model_copy(update={
        "duration_s": dur, "mpc": c.mpc.model_copy(update={"solver": "ipopt", "hessian": "exact"})})})
    run, _ = aframe_simulate.simulate(cfg, "mpc", "ipopt", "autoregressive", keep_record=True)
    rec = run.controller_record
    L = rec.layout
    rows = np.asarray(rec.rows)[-steps:]
    xs = rows[:, :L.nx]
    ds = [r[L.nx:L.nx + L.nd * L.N].reshape(L.nd, L.N, order="F") for r in rows]
    return cfg, xs, ds


class DoMpc:
    def __init__(self, horizon, residual_fn, m):
        import do_mpc
        t0 = time.perf_counter()
        L = horizon.layout
        self.L = L
        model = do_mpc.model.Model("discrete", "SX")
        x = model.set_variable("_x", "x", shape=(L.nx, 1))
        u = model.set_variable("_u", "u", shape=(L.nu, 1))
        d = model.set_variable("_tvp", "d", shape=(L.nd, 1))
        P = ca.SX(L.n_params, 1)
        P[L.fixed_index.tolist()] = ca.DM(L.fixed_values)
        P[L.stage_index.tolist()] = d
        model.set_rhs("x", L.F(x, u, P))
        model.setup()
        mpc = do_mpc.controller.MPC(model)
        ipopt = {"print_level": 0, "sb": "yes", "max_iter": int(m.max_iter), "tol": float(m.tol),
                 "warm_start_init_point": "yes", "mu_init": 1e-3, "warm_start_bound_push": 1e-6,
                 "warm_start_mult_bound_push": 1e-6, "mu_strategy": "adaptive"}
        mpc.set_param(n_horizon=L.N, t_step=L.h, n_robust=0, store_full_solution=False,
                      nlpsol_opts={"expand": True, "print_time": False, "record_time": True,
                                   **{f"ipopt.{k}": v for k, v in ipopt.items()}})
        mpc.settings.supress_ipopt_output()
        mpc.settings.nlpsol_opts.update({"ipopt.print_level": 0, "print_time": False})
        lterm = ca.sumsqr(residual_fn(0, x, u, P))
        mterm = ca.sumsqr(residual_fn(0, x, ca.DM.zeros(L.nu), P))
        mpc.set_objective(lterm=lterm, mterm=mterm)
        xlo, xhi = L.x_bounds
        ulo, uhi = L.u_bounds
        mpc.bounds["lower", "_x", "x"] = xlo
        mpc.bounds["upper", "_x", "x"] = xhi
        mpc.bounds["lower", "_u", "u"] = ulo
        mpc.bounds["upper", "_u", "u"] = uhi
        self.tvp = mpc.get_tvp_template()
        self.preview = np.zeros((L.nd, L.N))

        def tvp_fun(t_now):
            for k in range(L.N + 1):
                self.tvp["_tvp", k, "d"] = self.preview[:, min(k, L.N - 1)]
            return self.tvp
        mpc.set_tvp_fun(tvp_fun)
        mpc.setup()
        self.mpc = mpc
        self.build_time_s = time.perf_counter() - t0
        self.solve_times, self.ipopt_times, self.iterations, self.statuses = [], [], [], []
        self.first = True

    def solve(self, x_hat, d, guess):
        self.preview = np.asarray(d, dtype=float)
        if self.first:                            # the project's first guess
            xs, us = self.L.trajectories(guess)
            for k in range(self.L.N + 1):
                self.mpc.opt_x_num["_x", k, 0, -1] = xs[:, k]
            for k in range(self.L.N):
                self.mpc.opt_x_num["_u", k, 0] = us[:, k]
            self.mpc.x0 = x_hat
            self.mpc.flags["set_initial_guess"] = True
            self.first = False
        t0 = time.perf_counter()
        u0 = self.mpc.make_step(np.asarray(x_hat, dtype=float).reshape(-1, 1))
        self.solve_times.append(time.perf_counter() - t0)
        st = self.mpc.solver_stats
        self.ipopt_times.append(float(st.get("t_wall_total", np.nan)))
        self.iterations.append(int(st.get("iter_count", -1)))
        self.statuses.append(str(st.get("return_status")))
        return np.asarray(u0).ravel()


def stats(times, iters, statuses, build):
    t = np.asarray(times) * 1e3
    return {"median_ms": float(np.median(t)), "p95_ms": float(np.percentile(t, 95)), "max_ms": float(t.max()),
            "iterations_median": float(statistics.median(iters)), "iterations_max": int(max(iters)),
            "build_time_s": float(build), "statuses": sorted(set(statuses))}


TIGHT_TOL = 1e-10


def run_pair(cfg, xs, ds):
    """Both controllers built on cfg, the steps solved in turn (A B A B); (A, B, u0s, agreement)."""
    A = receding_horizon(cfg, solver="ipopt")
    m = cfg.closed_loop.mpc
    model, params = aframe_simulate.controller_model(cfg)     # the residual of receding_horizon
    y, w = model.y, m.weights
    residual = ca.vertcat((y["load_z"] - cfg.target_depth) / w.load_depth_m,
                          y["drum_angle"] * params.drum_radius / w.rope_paid_out_m,
                          y["rope_acceleration"] / w.rope_acceleration_m_s2)
    B = DoMpc(A, model.function("residual", ca.vec(residual)), m)
    uA, uB, rel = [], [], []
    for i, (x_hat, d) in enumerate(zip(xs, ds)):
        guess = A.layout.initial_guess(x_hat, d, A.fixed_values) if i == 0 else None
        ua, _ = A.solve(x_hat, d)
        ub = B.solve(x_hat, d, guess)
        uA.append(ua), uB.append(ub)
        rel.append(float(np.max(np.abs(ua - ub)) / max(np.max(np.abs(ua)), 1e-8)))
    agree = {"tol": float(m.tol), "max_rel_diff_u0": float(max(rel)), "median_rel_diff_u0": float(np.median(rel)),
             "max_abs_diff_u0": float(np.max(np.abs(np.asarray(uA) - np.asarray(uB)))),
             "statuses": sorted(set(A.statuses) | set(B.statuses))}
    return A, B, uA, uB, agree


def main():
    args, command = arguments("peers_mpc.py", __doc__, "20 steps", extra=options)
    steps = 20 if args.quick else args.steps
    cfg0 = load_config(PROBLEM)
    load_rec = load_average()
    cfg, xs, ds = record_sequence(cfg0, steps)
    print(f"recorded {len(xs)} steps", file=sys.stderr, flush=True)
    load0, start = load_average(), time.perf_counter()
    import do_mpc
    A, B, uA, uB, agree = run_pair(cfg, xs, ds)
    total = time.perf_counter() - start
    # the same NLP? solved tightly (tol 1e-10), the first controls must agree far closer (untimed)
    c = cfg.closed_loop
    tight = cfg.model_copy(update={"closed_loop": c.model_copy(update={
        "mpc": c.mpc.model_copy(update={"tol": TIGHT_TOL, "max_iter": 500})})})
    *_, agree_tight = run_pair(tight, xs, ds)
    env = environment(command, load0, load_average())
    env["load_average_before_recording"] = load_rec
    env["do_mpc"] = do_mpc.__version__
    sa = stats(A.solve_times, A.iterations, A.statuses, A.build_time_s)
    sb = stats(B.solve_times, B.iterations, B.statuses, B.build_time_s)
    sb["ipopt_t_wall_total_median_ms"] = float(np.median(B.ipopt_times) * 1e3)
    sb["ipopt_t_wall_total_p95_ms"] = float(np.percentile(B.ipopt_times, 95) * 1e3)
    m, L = cfg.closed_loop.mpc, A.layout
    sizes = {"offshore_ocp": {"n_w": int(A.nlp["x"].numel()), "n_g": int(A.nlp["g"].numel())},
             "do_mpc": {"n_w": int(B.mpc.S.size1_in("x0")), "n_g": int(B.mpc.S.size1_in("lbg"))}}
    out = Path(args.out_dir) / ("peers_mpc" + ("_quick" if args.quick else ""))
    out.parent.mkdir(parents=True, exist_ok=True)
    write_json(out.with_suffix(".json"), {
        "environment": env, "problem": str(PROBLEM.relative_to(ROOT)), "steps": len(xs),
        "horizon": {"intervals": L.N, "interval_s": L.h, "rk4_steps": int(m.steps_per_interval),
                    "nx": L.nx, "nu": L.nu, "nd": L.nd, "tol": float(m.tol), "max_iter": int(m.max_iter)},
        "offshore_ocp": sa, "do_mpc": sb, "agreement": agree, "agreement_tight_tol": agree_tight, "nlp_sizes": sizes,
        "per_step": {"offshore_ocp_ms": [t * 1e3 for t in A.solve_times],
                     "do_mpc_ms": [t * 1e3 for t in B.solve_times],
                     "offshore_ocp_iter": A.iterations, "do_mpc_iter": B.iterations,
                     "u0_offshore_ocp": [u.tolist() for u in uA], "u0_do_mpc": [u.tolist() for u in uB]}})
    lines = ["# One A-frame MPC step: offshore_ocp (RecedingHorizon, ipopt) vs do-mpc, the same NLP", ""]
    lines += header_lines(env, total) + [f"- do-mpc {do_mpc.__version__}",
                                         f"- load average before recording the sequence: {load_rec}", ""]
    lines += [f"{len(xs)} MPC steps of {PROBLEM.relative_to(ROOT)} (N = {L.N} intervals of {L.h:g} s, "
              f"{m.steps_per_interval} RK4 steps each, nx {L.nx}, nu {L.nu}, {L.nd} motion inputs per interval; "
              f"IPOPT tol {m.tol:g}, exact Hessian, MUMPS), x_hat and previews from a {len(xs)}-sample closed loop; "
              "solved in turn A B A B. NLP sizes (variables, constraints): offshore_ocp "
              f"{sizes['offshore_ocp']['n_w']}, {sizes['offshore_ocp']['n_g']}; do-mpc {sizes['do_mpc']['n_w']}, "
              f"{sizes['do_mpc']['n_g']}.", "",
              "| tool | build [s] | median [ms] | p95 [ms] | max [ms] | iterations median (max) | status |",
              "|---|---|---|---|---|---|---|"]
    for name, s in (("offshore_ocp RecedingHorizon", sa), ("do-mpc make_step", sb)):
        lines.append(f"| {name} | {s['build_time_s']:.2f} | {s['median_ms']:.1f} | {s['p95_ms']:.1f} | "
                     f"{s['max_ms']:.1f} | {s['iterations_median']:g} ({s['iterations_max']}) | "
                     f"{', '.join(s['statuses'])} |")
    lines += ["", f"do-mpc's IPOPT call alone (t_wall_total): median {sb['ipopt_t_wall_total_median_ms']:.1f} ms, "
              f"p95 {sb['ipopt_t_wall_total_p95_ms']:.1f} ms.", "",
              f"First controls: max relative difference {agree['max_rel_diff_u0']:.2e} (median "
              f"{agree['median_rel_diff_u0']:.2e}, max absolute {agree['max_abs_diff_u0']:.2e} rad/s^2); "
              f"both to IPOPT tol {agree['tol']:g}. "
              "The same steps again with "
              f"tol {TIGHT_TOL:g} (untimed check that the NLPs are the same): max relative difference "
              f"{agree_tight['max_rel_diff_u0']:.2e} (median {agree_tight['median_rel_diff_u0']:.2e}; statuses "
              f"{', '.join(agree_tight['statuses'])}).", "",
              "Differences by design: the warm start (offshore_ocp shifts its last solution by one interval; "
              "do-mpc reuses it unshifted) and do-mpc's per-step Python overhead (its structures, tvp function, "
              "aux expressions and data log)."]
    out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
