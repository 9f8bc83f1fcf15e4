"""The real-time rows the closed-loop benchmarks (mpc_aframe.py, mpc_jib_crane.py) share:
the MPC as sqp-rti with each QP solver, in Python and compiled (``ocp codegen``'s step
through CasADi's ``external``, and the generated ``replay`` program timing itself in C on
the Python run's record), the sqp with each QP solver, and the step budget, side by side
with the plain sqp MPC in the same run.

``run(solver, qp_solver, predictor, compiled=None, keep_record=False, max_step_ms=None,
duration_s=None)`` is the device's closed loop -> (result, summary); ``metric(summary)`` its
figure of merit (A-frame efficiency, jib crane error ratio to idle).
"""
import re
import subprocess
import tempfile
from pathlib import Path

from offshore_ocp.control.codegen import build, write_sources
from offshore_ocp.control.compiled_mpc import load_compiled

SHORT_S = 120.0     # the QP solvers too slow for 10 minutes of samples run this long

# (solver, QP solver, predictor, how: python | compiled | budget=<ms> | short)
CASES = ([("sqp-rti", "hpipm", p, how) for p in ("autoregressive", "perfect") for how in ("python", "compiled")]
         + [("sqp", "qrqp", "autoregressive", "budget=15"), ("sqp-rti", "hpipm", "autoregressive", "budget=2")]
         + [("sqp", "qrqp", "autoregressive", "short"), ("sqp-rti", "hpipm", "autoregressive", "short")]
         + [("sqp-rti", q, "autoregressive", "short") for q in ("qrqp", "osqp", "daqp")]
         + [("sqp", q, "autoregressive", "short") for q in ("osqp", "daqp")]
         + [("fatrop", None, "autoregressive", "short"), ("ipopt", None, "autoregressive", "short")])


def realtime_option(parser):
    parser.add_argument("--realtime", action="store_true",
                        help="the plain sqp MPC and the real-time table only (into *_realtime.*): the other "
                             "controllers' rows are left as the full run wrote them")


def cases(all_cases, args):
    """A benchmark's own rows: all of them, or with --realtime the noisy-MRU sqp's (the
    reference)."""
    return [c for c in all_cases if not args.realtime or (c[:2] == ("mpc", "sqp") and (len(c) < 4 or c[3]))]


def suffix(args):
    return ("_quick" if args.quick else "") + ("_realtime" if args.realtime else "")


def device_run(cfg, simulate, **motion):
    """The ``run`` of :func:`run_cases` for a device's ``simulate`` and its motion record
    (``mru=`` for the A-frame, ``rec=`` for the jib crane)."""
    def run(solver, qp_solver, predictor, compiled=None, keep_record=False, max_step_ms=None, duration_s=None):
        c = cfg.closed_loop
        c = c.model_copy(update={"duration_s": duration_s or c.duration_s,
                                 "mpc": c.mpc.model_copy(update={"max_step_ms": max_step_ms})})
        return simulate(cfg.model_copy(update={"closed_loop": c}), "mpc", solver, predictor, qp_solver=qp_solver,
                        compiled=compiled, keep_record=keep_record, **motion)
    return run


def replay_times(out_dir, record_path):
    """The replay program's own per-phase times (us) on a record: {phase: {median, p99, max}}."""
    done = subprocess.run([str(Path(out_dir) / "replay"), str(record_path)], capture_output=True, text=True,
                          check=True)
    found = {}
    for phase, med, p99, mx in re.findall(r"(\w+): median ([\d.]+) us, p99 ([\d.]+) us, max ([\d.]+) us",
                                          done.stderr):
        found[phase] = {"median": float(med) / 1e3, "p99": float(p99) / 1e3, "max": float(mx) / 1e3}
    worst = re.search(r"largest \|command - recorded command\| ([\d.e+-]+)", done.stderr)
    found["largest_command_difference"] = float(worst.group(1)) if worst else None
    return found


def _times(s):
    return s.get("feedback_time_ms", s.get("solve_time_ms"))


def _row(solver, qp, predictor, how, s, metric, duration_s):
    return {"solver": solver, "qp_solver": s.get("qp_solver", qp), "predictor": predictor, "how": how,
            "metric": metric(s), "latency_ms": _times(s), "preparation_ms": s.get("preparation_time_ms"),
            "iterations": s["iterations"], "failed_solves": s["failed_solves"], "budget_cuts": s["budget_cuts"],
            "limits_violated": s["limits_violated"], "duration_s": duration_s}


def run_cases(run, controller, metric, duration_s, progress=print, skip=()):
    """Every case's row but those in ``skip``; ``controller(qp_solver)`` -> (RealTimeIteration,
    limiter) for codegen; ``duration_s`` the full runs' length."""
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        step = Path(tmp) / "step"
        rti, limit = controller("hpipm")
        write_sources(rti, limit, step, {})
        build(step)
        phases = load_compiled(step, rti, limit)
        for solver, qp, predictor, how in (c for c in CASES if c not in skip):
            kwargs = {"max_step_ms": float(how.split("=")[1])} if how.startswith("budget") else {}
            length = min(SHORT_S, duration_s) if how == "short" else duration_s
            result, s = run(solver, qp, predictor, compiled=phases if how == "compiled" else None,
                            keep_record=how == "python" and solver == "sqp-rti", duration_s=length, **kwargs)
            rows.append(_row(solver, qp, predictor, how, s, metric, length))
            if how == "python" and solver == "sqp-rti":
                record = Path(tmp) / f"{predictor}.txt"
                result.controller_record.write(record)
                c = replay_times(step, record)
                rows.append({**rows[-1], "how": "C replay", "latency_ms": c["feedback"],
                             "preparation_ms": c["preparation"], "iterations": None,
                             "largest_command_difference": c["largest_command_difference"]})
            progress(f"{solver} {qp or ''} {predictor} {how}: {metric(s):.4f}, latency median "
                     f"{_times(s)['median']:.3f} ms")
    return rows


def _cell(t, key):
    return "-" if not t else f"{t[key]:.3f}"


def table(rows, metric_name, metric_format, reference, targets):
    """Markdown lines; ``reference[(predictor, duration)]`` the sqp's metric there;
    ``targets(row)`` -> a note on the row's latency against its targets ('' if none)."""
    lines = [f"| solver | QP solver | predictor | run as | length [s] | {metric_name} | vs sqp | "
             "latency median [ms] | p99 [ms] | max [ms] | preparation median [ms] | QP/NLP iterations "
             "(median/max) | failed | budget cuts | targets |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        ref = reference.get((r["predictor"], round(r["duration_s"])))
        delta = "-" if ref is None else f"{metric_format(r['metric'] - ref, signed=True)}"
        it = r["iterations"]
        its = "-" if it is None or it["max"] < 0 else f"{it['median']:g}/{it['max']}"
        lines.append(
            f"| {r['solver']} | {r['qp_solver'] or '-'} | {r['predictor']} | {r['how']} | {r['duration_s']:g} | "
            f"{metric_format(r['metric'])} | {delta} | {_cell(r['latency_ms'], 'median')} | "
            f"{_cell(r['latency_ms'], 'p99')} | {_cell(r['latency_ms'], 'max')} | "
            f"{_cell(r['preparation_ms'], 'median')} | {its} | "
            f"{r['failed_solves']} | {r['budget_cuts']} | {targets(r)} |")
    return lines


def section(rt_rows, full_reference, metric_name, metric_format, targets):
    """The real-time section's lines: each row against the plain sqp MPC over the same length
    (``full_reference[(predictor, length)]`` for the full runs, the 120 s sqp row for the
    short ones) and against ``targets``: {"compiled": (median, p99) ms, "python": (median,
    p99) ms or None, "within": the largest metric difference to the sqp}."""
    reference = dict(full_reference)
    reference.update({(r["predictor"], round(r["duration_s"])): r["metric"] for r in rt_rows
                      if r["solver"] == "sqp" and r["how"] == "short" and r["qp_solver"] == "qrqp"})

    def verdict(r):
        kind = "python" if r["how"] == "python" else "compiled"
        if r["solver"] != "sqp-rti" or r["how"] not in ("python", "C replay", "compiled") or not targets.get(kind):
            return ""
        median, p99 = targets[kind]
        t = r["latency_ms"]
        ref = reference.get((r["predictor"], round(r["duration_s"])))
        close = ref is not None and abs(r["metric"] - ref) <= targets["within"] * (1 + 1e-9)
        return (f"median < {median:g} ms {'met' if t['median'] < median else 'MISSED'}; p99 < {p99:g} ms "
                f"{'met' if t['p99'] < p99 else 'MISSED'}; {metric_name} within "
                f"{metric_format(targets['within'], signed=True)} {'met' if close else 'MISSED'}")
    return (["## Real-time iteration, every solver x QP solver", "",
             "Latency: the feedback phase of sqp-rti (measurement in, command out: the residuals carried to the "
             "new motion, the QP, the limiter), the whole solve for the others. 'compiled': the generated step "
             "through CasADi's external in this loop; 'C replay': the generated replay program timing itself "
             "in C on the Python run's record (its commands against the recorded ones: "
             "largest_command_difference in the JSON). 'short': the QP solvers too slow for the full length, "
             f"run for {SHORT_S:g} s against the sqp over the same {SHORT_S:g} s. 'budget=B': "
             "closed_loop.mpc.max_step_ms = B.", ""]
            + table(rt_rows, metric_name, metric_format, reference, verdict))
