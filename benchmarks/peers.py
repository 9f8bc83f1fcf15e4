"""Benchmark: the A-frame reference OCP (problems/aframe_heave.yaml) in offshore_ocp and in
rockit (the `[bench]` extra: rockit-meco), side by side.

    python -m benchmarks.peers [--quick] [--rounds N] [--out-dir DIR]
    python -m benchmarks.peers --one TOOL      (one fresh run; prints its figures as JSON)

The same NLP in both tools. It uses the project's own right-hand side (``aframe_model``,
the vessel's harmonic motion (10.43)) on the same grid: 600 multiple-shooting intervals of
0.1 s, 2 RK4 steps each. The objective is Omega1 (10.37.1), integrated by the same RK4 as
a quadrature. The limits are the file's: rope speed and acceleration, and a taut rope.
The load starts as given, with the drum at rest. IPOPT runs with MUMPS and tol 1e-8.
The only differences are the ones each tool has by design:
- where the path limits are checked: offshore_ocp at every RK4 step's start and at the
  horizon's end; rockit at the control grid's nodes;
- nothing else: rockit gets offshore_ocp's initial guess (the states of a rollout with the
  drum idle, one matrix for ``set_initial``; computing it counts in rockit's build).

Tools, each in a fresh process, called in turn (A B C A B C ...) for ``--rounds`` rounds
(5 by default), medians reported:
- ``offshore_ocp``: ``load_problem`` + ``Ocp.solve`` (build = problem file to solver
  ready, solve = the IPOPT call);
- ``rockit``: rockit's Ocp with MultipleShooting(N=600, M=2, intg="rk"), the NLP in MX
  as rockit builds it, made into a Function by ``to_function`` (build) and called (solve);
- ``rockit-sx``: the same with IPOPT's ``expand: True`` (the NLP expanded to SX at the
  build: a slower build, a faster solve).
Writes <out-dir>/peers.{md,json} (``--quick``: 2 rounds, peers_quick.*).
"""
import json
import statistics
import sys
import time
from pathlib import Path

from .harness import FreshRunError, arguments, environment, fresh_run, header_lines, load_average

ROOT = Path(__file__).resolve().parent.parent
PROBLEM = ROOT / "problems/aframe_heave.yaml"
TOOLS = ("offshore_ocp", "rockit", "rockit-sx")
IPOPT = {"ipopt.tol": 1e-8, "ipopt.max_iter": 1000, "ipopt.print_level": 0, "ipopt.sb": "yes",
         "print_time": False}


def run_offshore_ocp():
    start = time.perf_counter()
    from offshore_ocp import load_problem
    from offshore_ocp.ocp.multiple_shooting import MultipleShooting
    ocp = load_problem(PROBLEM)
    ms = MultipleShooting(ocp, "ipopt")
    built = time.perf_counter()
    result = ms.solve()
    done = time.perf_counter()
    return {"objective": float(result.objective), "build_s": built - start + result.stats["build_time_s"]
            - ms.build_time_s, "solve_s": result.stats["solve_time_s"], "total_s": done - start,
            "iterations": int(result.stats["iterations"]), "status": result.stats["status"]}


def rockit_problem(expand):
    """rockit's Ocp of the same problem (module notes)."""
    import casadi as ca
    from rockit import MultipleShooting, Ocp

    from offshore_ocp.devices.aframe.model import aframe_model
    from offshore_ocp.devices.aframe.problem import parameters
    from offshore_ocp.io.config import load_config
    from offshore_ocp.motion.vessel import vessel_motion
    cfg = load_config(PROBLEM)
    params = parameters(cfg)
    model = aframe_model(params, vessel_motion(cfg))
    p = ca.DM(model.param_values)
    ocp = Ocp(T=cfg.horizon_s)
    x = ocp.state(model.nx)
    u = ocp.control(model.nu)
    ocp.set_der(x, model.rhs(ocp.t, x, u, p))
    y = dict(zip(model.output_names, ca.vertsplit(model.outputs(ocp.t, x, u, p))))
    ocp.add_objective(ocp.integral((y["load_z"] - cfg.target_depth) ** 2))
    ocp.subject_to(ocp.at_t0(x) == ca.DM(model.x0))
    lim, r = cfg.limits, params.drum_radius
    ocp.subject_to(-lim.rope_acceleration / r <= (u <= lim.rope_acceleration / r))
    ocp.subject_to(-lim.rope_speed / r <= (x[model.x.index("drum_speed")] <= lim.rope_speed / r))
    ocp.subject_to(y["rope_tension_raw"] >= lim.min_rope_tension)
    ocp.set_initial(x, idle_rollout(model, cfg))
    ocp.method(MultipleShooting(N=cfg.intervals, M=cfg.steps_per_interval, intg="rk"))
    ocp.solver("ipopt", {**IPOPT, "expand": bool(expand)})
    return ocp


def idle_rollout(model, cfg):
    """The states at the grid's nodes with the drum idle (offshore_ocp's initial guess), an
    nx x (N + 1) matrix: one RK4 rollout of the project's right-hand side."""
    import casadi as ca
    import numpy as np

    from offshore_ocp.ocp.interval import rk4_step
    p = ca.DM(model.param_values)
    u = ca.DM.zeros(model.nu)
    dt = cfg.interval_s / cfg.steps_per_interval

    def f(t, x):
        return model.rhs(t, x, u, p)
    x, nodes = ca.DM(model.x0), [np.asarray(model.x0, dtype=float)]
    for k in range(cfg.intervals):
        for j in range(cfg.steps_per_interval):
            x = rk4_step(f, (k * cfg.steps_per_interval + j) * dt, x, dt)
        nodes.append(np.asarray(x).ravel())
    return np.column_stack(nodes)


def run_rockit(expand):
    """rockit's figures; its NLP is built through ``to_function`` (the transcription and
    the solver, with the expansion to SX for rockit-sx), which its ``solve`` would
    otherwise do inside the solve."""
    start = time.perf_counter()
    ocp = rockit_problem(expand)
    ocp._transcribe()
    solve = ocp.to_function("solve", [], [ocp._method.opti.f])
    built = time.perf_counter()
    out = solve()
    done = time.perf_counter()
    objective = float(list(out.values())[0]) if isinstance(out, dict) else float(out)
    stats = solve.stats()
    return {"objective": objective, "build_s": built - start, "solve_s": done - built,
            "total_s": done - start, "iterations": stats.get("iter_count"),
            "status": stats.get("return_status", "unknown")}


def one(tool):
    if tool == "offshore_ocp":
        return run_offshore_ocp()
    return run_rockit(expand=tool == "rockit-sx")


def fresh(tool):
    """One run in a fresh interpreter: its figures."""
    try:
        return fresh_run("peers", ["--one", tool])[0]
    except FreshRunError as err:
        raise RuntimeError(f"{tool}: {err}") from None


def median_row(tool, runs):
    keys = ("build_s", "solve_s", "total_s")
    return {"tool": tool, **{k: statistics.median(r[k] for r in runs) for k in keys},
            "objective": runs[0]["objective"], "iterations": runs[0]["iterations"],
            "status": runs[0]["status"], "runs": runs}


def main():
    if "--one" in sys.argv:
        print(json.dumps(one(sys.argv[sys.argv.index("--one") + 1])))
        return

    def extra(ap):
        ap.add_argument("--rounds", type=int, default=5, help="runs per tool, in turn (default 5)")
        ap.add_argument("--one", choices=TOOLS, help=argparse_hidden())
    args, command = arguments("peers.py", __doc__, "2 rounds", extra=extra)
    rounds = 2 if args.quick else args.rounds
    load0, start = load_average(), time.perf_counter()
    runs = {t: [] for t in TOOLS}
    for k in range(rounds):
        for tool in TOOLS:
            runs[tool].append(fresh(tool))
            r = runs[tool][-1]
            print(f"round {k + 1} {tool}: objective {r['objective']:.6f}, build {r['build_s']:.2f} s, "
                  f"solve {r['solve_s']:.2f} s, total {r['total_s']:.2f} s", file=sys.stderr, flush=True)
    rows = [median_row(t, runs[t]) for t in TOOLS]
    total = time.perf_counter() - start
    env = environment(command, load0, load_average())
    write(args.out_dir, "peers_quick" if args.quick else "peers", env, rows, rounds, total)


def argparse_hidden():
    import argparse
    return argparse.SUPPRESS


def write(out_dir, name, env, rows, rounds, total):
    from offshore_ocp.io.results import write_json
    out = Path(out_dir) / name
    out.parent.mkdir(parents=True, exist_ok=True)
    try:
        from importlib.metadata import version
        rockit_version = version("rockit-meco")
    except Exception:  # the version is provenance, not a requirement
        rockit_version = "unknown"
    env = {**env, "rockit_meco": rockit_version}
    write_json(out.with_suffix(".json"), {"environment": env, "problem": str(PROBLEM.relative_to(ROOT)),
                                          "rounds": rounds, "ipopt": IPOPT, "tools": rows})
    ours = rows[0]
    lines = ["# The A-frame reference OCP in offshore_ocp and in rockit", ""] + header_lines(env, total) + [
        f"- rockit-meco {rockit_version}", "",
        f"problems/aframe_heave.yaml: 600 intervals x 2 RK4 steps, Omega1, the file's limits, IPOPT (MUMPS, tol "
        f"1e-8). Each tool in a fresh process, in turn, {rounds} rounds; medians. Build: from the problem to "
        "the solver ready; solve: the IPOPT call; total: the process's work end to end (the imports excluded, "
        "but rockit's build includes importing rockit, about 0.45 s).", "",
        "| tool | objective | iterations | build [s] | solve [s] | total [s] | total / offshore_ocp's |",
        "|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['tool']} | {r['objective']:.6f} | {r['iterations'] or '-'} | {r['build_s']:.2f} | "
                     f"{r['solve_s']:.2f} | {r['total_s']:.2f} | {r['total_s'] / ours['total_s']:.2f} |")
    best = min(rows[1:], key=lambda r: r["total_s"])
    lines += ["", f"offshore_ocp end to end against rockit's best ({best['tool']}): "
              f"{best['total_s'] / ours['total_s']:.2f}x faster; solve against rockit-sx's solve: "
              f"{rows[2]['solve_s'] / ours['solve_s']:.2f}x."]
    out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    print(f"wrote {out}.md/.json ({total:.0f} s)", file=sys.stderr)


if __name__ == "__main__":
    main()
