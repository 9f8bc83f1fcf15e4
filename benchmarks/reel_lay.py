"""Benchmark: passive brake vs active reel drive (section 10.4): the Fig. 10.38 sweep, the
document's ">3x" claim with controller errors, the readings of the power budget, and
convergence in the number of pipe segments.

    python -m benchmarks.reel_lay [--quick]

1. Sweep A in {1,2,3,4} deg x T in {6,8,10,12} s, passive and active (32 runs of 50 s at
   50 Hz): time of the whole ``sweep`` (median of 5, build included). Target: < 10 s.
2. Reference sea (4 deg, 8 s): passive, active, speed PI only; the active drive with the
   controller's inertia +10 %, ramp lever -10 %, 0.1 s delay, one at a time and together.
3. Readings: brake+drive (default) and all-electric (no brake) in calm water and at 4 deg;
   the friction brake instead of the constant moment.
4. Segments N = 10, 20, 40: nominal tension, delta U_F and delta omega_E, passive/active.
Writes benchmarks/results/reel_lay.{md,json} (``--quick``: 1 repeat, *_quick.*).
"""
import argparse
import statistics
import sys
import time
from pathlib import Path

import yaml

from offshore_ocp.devices.reel_lay import problem as reel_lay
from offshore_ocp.devices.reel_lay.drive import ControllerKnowledge
from offshore_ocp.devices.reel_lay.loop import ReelLoop
from offshore_ocp.devices.reel_lay.reel import DriveLimits, ReelLay, ReelProperties
from offshore_ocp.devices.reel_lay.sweep import sweep
from offshore_ocp.io.config import parse_config
from offshore_ocp.io.results import write_json

from .harness import environment, header_lines, load_average

ROOT = Path(__file__).resolve().parent.parent
SWEEP_TARGET_S = 10.0
REF = [(4.0, 8.0)]
KEYS = ("delta_U_F_kN", "delta_omega_E_pct", "peak_power_kW", "peak_moment_kNm", "time_at_limits_s",
        "tension_min_kN", "tension_max_kN", "reel_speed_min", "reel_speed_max")


def cfg_from_file():
    return parse_config(yaml.safe_load((ROOT / "problems/reel_lay.yaml").read_text()))


def pick(run):
    return {k: run.metrics[k] for k in KEYS}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args()
    load0, start = load_average(), time.perf_counter()
    cfg = cfg_from_file()
    out = {}

    # 1. the sweep, timed as `ocp sweep` does it (lay, loops, both modes)
    times, table = [], None
    for _ in range(1 if args.quick else 5):
        t0 = time.perf_counter()
        table, _ = sweep(cfg)
        times.append(time.perf_counter() - t0)
    out["sweep"] = {"times_s": times, "median_s": statistics.median(times), "target_s": SWEEP_TARGET_S,
                    "table": table}
    print(f"sweep median {statistics.median(times):.2f} s", file=sys.stderr, flush=True)

    # 2. the reference sea and the controller's errors
    lay = reel_lay.lay_from_config(cfg)
    loop = reel_lay.loop_from_config(cfg, lay)
    ref = {m: pick(loop.run(m, REF)[0]) for m in ("passive", "active", "velocity")}
    errors = {"inertia +10%": ControllerKnowledge(1.1, 1.0, 0.0),
              "ramp lever -10%": ControllerKnowledge(1.0, 0.9, 0.0),
              "0.1 s delay": ControllerKnowledge(1.0, 1.0, 0.1),
              "all three": ControllerKnowledge(1.1, 0.9, 0.1)}
    for name, k in errors.items():
        ref[f"active, {name}"] = pick(loop.run("active", REF, k)[0])
    out["reference"] = ref

    # 3. readings and brakes
    readings = {}
    electric = ReelLay(lay.reel, lay.pipe, limits=DriveLimits(reading="all-electric"))
    el = ReelLoop(electric, t_end=50.0)
    readings["all-electric, calm"] = pick(el.run("active", [(0.0, 8.0)])[0])
    readings["all-electric, 4 deg 8 s"] = pick(el.run("active", REF)[0])
    friction = ReelLay(ReelProperties(**{**lay.reel.__dict__, "brake": "friction"}), lay.pipe)
    fr = ReelLoop(friction, t_end=50.0)
    for m in ("passive", "active"):
        readings[f"friction brake, {m}, 4 deg 8 s"] = pick(fr.run(m, REF)[0])
        readings[f"friction brake, {m}, 2 deg 8 s"] = pick(fr.run(m, [(2.0, 8.0)])[0])
    out["readings"] = readings

    # 4. segments
    conv = {}
    for n in (10, 20, 40):
        lay_n = ReelLay(n_segments=n, reel=lay.reel)
        loop_n = ReelLoop(lay_n, t_end=50.0)
        conv[n] = {"nominal_tension_kN": lay_n.T0 / 1e3, "rk4_substeps": loop_n.substeps,
                   "passive": pick(loop_n.run("passive", REF)[0]),
                   "active": pick(loop_n.run("active", REF)[0])}
    out["segments"] = conv
    total = time.perf_counter() - start
    env = environment(" ".join(["python", "benchmarks/reel_lay.py"] + sys.argv[1:]), load0, load_average())
    out["environment"] = env
    name = "reel_lay_quick" if args.quick else "reel_lay"
    write_json(ROOT / "benchmarks/results" / f"{name}.json", out)
    (ROOT / "benchmarks/results" / f"{name}.md").write_text(report(out, env, total))
    print(f"wrote benchmarks/results/{name}.md/.json ({total:.0f} s)", file=sys.stderr)


def report(out, env, total):
    s = out["sweep"]
    t = s["table"]
    met = "met" if s["median_s"] < s["target_s"] else "missed"
    L = ["# Reel drive: passive brake vs active compensation (section 10.4)", ""] + header_lines(env, total)
    L += ["", f"## Sweep (Fig. 10.38): {t['cases']} seas x passive/active, 50 s each at 50 Hz", "",
          f"Whole sweep (lay, build, 32 runs): median {s['median_s']:.2f} s over {len(s['times_s'])} "
          f"(runs {', '.join(f'{v:.2f}' for v in s['times_s'])} s). Target < {s['target_s']:.0f} s: {met}.", "",
          "delta U_F [kN] passive / active (reduction):", "",
          "| A [deg] \\ T [s] | " + " | ".join(f"{p:g}" for p in t["periods_s"]) + " |",
          "|---|" + "---|" * len(t["periods_s"])]
    for i, a in enumerate(t["amplitudes_deg"]):
        L.append(f"| {a:g} | " + " | ".join(
            f"{t['passive']['delta_U_F_kN'][i][j]:.0f} / {t['active']['delta_U_F_kN'][i][j]:.0f} "
            f"({t['force_reduction'][i][j]:.1f}x)" for j in range(len(t["periods_s"]))) + " |")
    L += ["", "delta omega_E [%] passive / active:", "",
          "| A [deg] \\ T [s] | " + " | ".join(f"{p:g}" for p in t["periods_s"]) + " |",
          "|---|" + "---|" * len(t["periods_s"])]
    for i, a in enumerate(t["amplitudes_deg"]):
        L.append(f"| {a:g} | " + " | ".join(
            f"{t['passive']['delta_omega_E_pct'][i][j]:.0f} / {t['active']['delta_omega_E_pct'][i][j]:.0f}"
            for j in range(len(t["periods_s"]))) + " |")
    L += ["", f"Cases below the 3x claim: {t['cases_below_3x'] or 'none'}.", ""]

    def table(title, rows):
        out_ = ["", f"## {title}", "",
                "| case | delta U_F [kN] | delta omega_E [%] | tension min..max [kN] | reel speed min..max [rad/s] | "
                "peak power [kW] | peak moment [kN m] | at limits [s] |",
                "|---|---|---|---|---|---|---|---|"]
        for name, m in rows.items():
            out_.append(f"| {name} | {m['delta_U_F_kN']:.1f} | {m['delta_omega_E_pct']:.0f} | "
                        f"{m['tension_min_kN']:.0f}..{m['tension_max_kN']:.0f} | "
                        f"{m['reel_speed_min']:.3f}..{m['reel_speed_max']:.3f} | {m['peak_power_kW']:.0f} | "
                        f"{m['peak_moment_kNm']:.0f} | {m['time_at_limits_s']:.1f} |")
        return out_
    ref = out["reference"]
    L += table("Reference sea, A = 4 deg, T = 8 s (brake+drive, constant brake)", ref)
    p = ref["passive"]["delta_U_F_kN"]
    L += ["", "Reduction of delta U_F, passive / active: " + ", ".join(
        f"{k.removeprefix('active, ') if k != 'active' else 'exact'} {p / m['delta_U_F_kN']:.2f}x"
        for k, m in ref.items() if k.startswith("active")) + "."]
    L += table("Readings of the power budget, and the friction brake", out["readings"])
    L += ["", "## Segments (reference sea)", "",
          "| N | RK4 substeps | nominal tension [kN] | passive delta U_F [kN] | passive delta omega_E [%] | active "
          "delta U_F [kN] | active delta omega_E [%] |",
          "|---|---|---|---|---|---|---|"]
    for n, c in out["segments"].items():
        L.append(f"| {n} | {c['rk4_substeps']} | {c['nominal_tension_kN']:.1f} | {c['passive']['delta_U_F_kN']:.1f} | "
                 f"{c['passive']['delta_omega_E_pct']:.1f} | {c['active']['delta_U_F_kN']:.1f} | "
                 f"{c['active']['delta_omega_E_pct']:.1f} |")
    return "\n".join(L) + "\n"


if __name__ == "__main__":
    main()
