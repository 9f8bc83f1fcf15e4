"""Benchmark: the motion predictors apart from the loop, on the A-frame pulley of the shipped
supply vessel.

    python -m benchmarks.prediction [--quick] [--out-dir DIR]

For each sea state (Hs 1-4 m, Tp 6-14 s, head and beam seas; a wind sea with a swell; a
sea going from Hs 2 to 3.5 m over the 10 minutes) the MRU record of problems/aframe_mpc.yaml
(120 s of history, 1 cm / 1 cm/s / 2 cm/s^2 of white noise) is fed to every predictor one
sample at a time, as in the loop. At every 5th sample the prediction 0-5 s ahead is
compared with the true pulley heave: the RMS error per step ahead, divided by the true
heave's standard deviation (the rate's by the rate's). The time of every predict call is
taken with the predictors called in turn at each sample (paired). Perfect preview has no
error by construction and is left out.
Writes <out-dir>/prediction.{md,json,png} (``--quick``: 120 s, prediction_quick.*).
"""
import shutil
import sys
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from offshore_ocp.control.prediction import predictor_from_config
from offshore_ocp.devices.aframe import simulate as aframe_simulate
from offshore_ocp.io.config import load_config
from offshore_ocp.io.results import write_json

from .harness import arguments, environment, header_lines, load_average

ROOT = Path(__file__).resolve().parent.parent
PROBLEM = ROOT / "problems/aframe_mpc.yaml"
PREDICTORS = ("multistep", "kalman", "autoregressive")
HORIZON_S = 5.0
EVERY = 5                  # samples between the compared predictions
SHOWN_S = (0.1, 0.5, 1.0, 2.0, 3.0, 5.0)
# (name, sea_state keys changed); Tp 6-14 s and Hs 1-4 m, head (180 deg) and beam (90 deg) seas
CASES = [(f"Hs {hs:g} m, Tp {tp:g} s, {'head' if h == 180 else 'beam'}", {"hs": hs, "tp": tp, "heading_deg": h})
         for h in (180.0, 90.0) for hs, tp in ((1.0, 6.0), (2.5, 9.0), (4.0, 14.0))]
CASES += [("wind sea Hs 2 m, Tp 7 s + swell Hs 1.5 m, Tp 14 s, head",
           {"hs": 2.0, "tp": 7.0, "heading_deg": 180.0, "swell": {"hs": 1.5, "tp": 14.0}}),
          ("Hs 2 -> 3.5 m over 600 s, Tp 9 s, head",
           {"hs": 2.0, "tp": 9.0, "heading_deg": 180.0, "change": {"hs": 3.5, "duration_s": 600.0}})]
PLOTTED = (1, 4, 6, 7)


def case_config(base, changes, duration_s):
    sea = base.vessel.sea_state.model_dump()
    sea.update(changes)
    data = base.model_dump(mode="json")
    data["vessel"]["sea_state"] = sea
    data["closed_loop"]["duration_s"] = duration_s
    return type(base).model_validate(data)


def evaluate(cfg):
    """Normalised RMS errors (values and rates, per step ahead) and call times per predictor."""
    sc = aframe_simulate.scenario(cfg)
    mru = aframe_simulate.mru_record(cfg, sc)
    T, o, n = sc.period_s, mru.offset, int(round(HORIZON_S / sc.period_s))
    predictors = {p: predictor_from_config(cfg.closed_loop.mpc, T, (mru.position, mru.velocity), mru.measured, o, p)
                  for p in PREDICTORS}
    errors = {p: ([], []) for p in PREDICTORS}
    times = {p: [] for p in PREDICTORS}
    for k in range(sc.periods):
        for p, pred in predictors.items():
            t0 = time.perf_counter()
            values, rates = pred.predict(k, n)
            times[p].append(time.perf_counter() - t0)
            if k % EVERY == 0:
                errors[p][0].append(values[:, 2] - mru.position[o + k:o + k + n + 1, 2])
                errors[p][1].append(rates[:, 2] - mru.velocity[o + k:o + k + n + 1, 2])
    span = slice(o, o + sc.periods)
    scale = (np.std(mru.position[span, 2]), np.std(mru.velocity[span, 2]))
    out = {"heave_std_m": float(scale[0]), "heave_rate_std_m_s": float(scale[1]), "predictors": {}}
    for p in PREDICTORS:
        rms = [np.sqrt(np.mean(np.square(e), axis=0)) / s for e, s in zip(errors[p], scale)]
        t = np.asarray(times[p]) * 1e3
        out["predictors"][p] = {"value_error": rms[0].tolist(), "rate_error": rms[1].tolist(),
                                "call_ms": {"median": float(np.median(t)), "p99": float(np.percentile(t, 99)),
                                            "max": float(t.max())}}
    return out


def plot(results, path, T):
    fig, axes = plt.subplots(1, len(PLOTTED), figsize=(4.2 * len(PLOTTED), 3.6), sharey=True)
    for ax, i in zip(axes, PLOTTED):
        name, r = results[i]["case"], results[i]
        for p in PREDICTORS:
            e = np.asarray(r["predictors"][p]["value_error"])
            ax.semilogy(np.arange(1, e.size) * T, e[1:], label=p)
        ax.set_title(name, fontsize=8)
        ax.set_xlabel("prediction horizon [s]")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("RMS heave error / heave std [-]")
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def table(results, T):
    cols = " | ".join(f"{s:g} s" for s in SHOWN_S)
    lines = [f"| sea state | predictor | heave std [m] | error / std at {cols} | rate error / std at 1 s | "
             "call median / p99 [ms] |", "|---|---|---|" + "---|" * len(SHOWN_S) + "---|---|"]
    for r in results:
        for p in PREDICTORS:
            q = r["predictors"][p]
            e = [q["value_error"][int(round(s / T))] for s in SHOWN_S]
            lines.append(f"| {r['case']} | {p} | {r['heave_std_m']:.3f} | " + " | ".join(f"{x:.4f}" for x in e)
                         + f" | {q['rate_error'][int(round(1.0 / T))]:.4f} | "
                         f"{q['call_ms']['median']:.3f} / {q['call_ms']['p99']:.2f} |")
    return lines


def main():
    args, command = arguments("prediction.py", __doc__, "120 s instead of 10 minutes")
    base = load_config(PROBLEM)
    duration = 120.0 if args.quick else 600.0
    load0, start = load_average(), time.perf_counter()
    results = []
    for name, changes in CASES:
        r = {"case": name, "sea_state": changes, **evaluate(case_config(base, changes, duration))}
        results.append(r)
        best = min(PREDICTORS, key=lambda p: r["predictors"][p]["value_error"][10])
        print(f"{name}: best 1 s ahead {best} {r['predictors'][best]['value_error'][10]:.4f}", file=sys.stderr,
              flush=True)
    total = time.perf_counter() - start
    env = environment(command, load0, load_average())
    out = Path(args.out_dir) / ("prediction_quick" if args.quick else "prediction")
    out.parent.mkdir(parents=True, exist_ok=True)
    T = base.closed_loop.period_s
    write_json(out.with_suffix(".json"), {"environment": env, "problem": str(PROBLEM.relative_to(ROOT)),
                                          "duration_s": duration, "period_s": T, "every": EVERY,
                                          "mpc": base.closed_loop.mpc.model_dump(mode="json"), "cases": results})
    plot(results, out.with_suffix(".png"), T)
    if not args.quick:
        shutil.copy(out.with_suffix(".png"), ROOT / "docs/images/prediction.png")
    lines = ["# Motion prediction apart from the loop: A-frame pulley heave on the supply vessel", ""]
    lines += header_lines(env, total) + ["",
        f"{duration:g} s per sea state after 120 s of MRU history; MRU noise 1 cm / 1 cm/s / 2 cm/s^2; "
        f"predictions compared every {EVERY} samples; errors are RMS over the run divided by the true heave's "
        "(or heave rate's) standard deviation. Call times: every predict call (refits included), the "
        "predictors called in turn at each sample.", ""]
    lines += table(results, T) + ["", f"![error against horizon]({out.with_suffix('.png').name})", ""]
    out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    print(f"wrote {out}.md/.json/.png ({total:.0f} s)", file=sys.stderr)


if __name__ == "__main__":
    main()
