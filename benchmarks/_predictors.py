"""The predictor comparison of the closed-loop benchmarks (``--predictors``): the MPC with
every predictor in the file's sea and in the device's other seas, the figure of merit per
row, and the predictor's own time per step."""
import sys

from offshore_ocp.control.prediction import PREDICTORS

from .harness import header_lines

PREDICTION_MS = 0.5          # target: the predictor's median time per step


def predictors_option(ap):
    ap.add_argument("--predictors", action="store_true",
                    help="only the MPC (sqp) with every predictor, in each sea of the benchmark")


def with_sea(cfg, changes):
    """``cfg`` with ``vessel.sea_state`` keys changed (None: as it is)."""
    if not changes:
        return cfg
    data = cfg.model_dump(mode="json")
    data["vessel"]["sea_state"].update(changes)
    return type(cfg).model_validate(data)


def run_predictors(seas, simulate, record_of, figures):
    """Rows of the MPC (sqp) with every predictor in every sea: ``seas`` [(name, cfg)],
    ``record_of(cfg)`` the motion record keyword, ``figures(summary)`` the row's figures."""
    rows = []
    for sea, cfg in seas:
        record = record_of(cfg)
        for predictor in PREDICTORS:
            _, s = simulate(cfg, "mpc", "sqp", predictor, **record)
            row = {"sea": sea, "predictor": predictor, **figures(s),
                   "prediction_time_ms": s["prediction_time_ms"], "solve_time_ms": s["solve_time_ms"],
                   "failed_solves": s["failed_solves"], "limits_violated": s["limits_violated"]}
            rows.append(row)
            print(f"{sea}, {predictor}: " + ", ".join(f"{k} {v:.4f}" for k, v in figures(s).items()
                                                       if isinstance(v, float)),
                  file=sys.stderr, flush=True)
    return rows


def best(rows, sea, key, larger_is_better):
    """The best predictor's row in ``sea`` (perfect preview left out)."""
    own = [r for r in rows if r["sea"] == sea and r["predictor"] != "perfect"]
    return (max if larger_is_better else min)(own, key=lambda r: r[key])


def table(rows, header, cell):
    """Markdown rows: sea, predictor, the device's cells, prediction and solve times."""
    lines = ["| sea | predictor | " + header + " | limits | prediction median / p99 [ms] | "
             "solve median / p99 [ms] | failed solves |",
             "|---|---|" + "---|" * (header.count("|") + 1) + "---|---|---|---|"]
    for r in rows:
        p, t = r["prediction_time_ms"], r["solve_time_ms"]
        mark = " (met)" if p["median"] < PREDICTION_MS else " (MISSED)"
        lines.append(f"| {r['sea']} | {r['predictor']} | {cell(r)} | "
                     f"{'VIOLATED' if r['limits_violated'] else 'kept'} | {p['median']:.3f}{mark} / {p['p99']:.2f} | "
                     f"{t['median']:.2f} / {t['p99']:.2f} | {r['failed_solves']} |")
    return lines


def study_lines(title, env, total_s, cfg, noise, sea, measured):
    """The head of a predictor study's page: title, provenance, the loop's setting
    (``noise``, ``sea``: the device's words for its MRU noise and sea; ``measured``: what
    is measured over t >= settle_s)."""
    c = cfg.closed_loop
    return [f"# {title} ({c.duration_s:g} s, {1 / c.period_s:g} Hz)", ""] + header_lines(env, total_s) + [
        "", f"MPC sqp (Gauss-Newton), horizon {c.mpc.horizon_s:g} s; plant rope stiffness "
        f"x{c.plant.rope_stiffness_factor:g}, load mass x{c.plant.load_mass_factor:g}; delay {c.delay_s:g} s; "
        f"MRU noise {noise}; {sea}; {measured} over t >= {c.settle_s:g} s. Prediction time: the predictor's "
        "call per step (target median < 0.5 ms).", ""]
