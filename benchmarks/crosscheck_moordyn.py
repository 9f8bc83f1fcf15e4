"""Benchmark: the reel-lay pipeline and the A-frame rope against MoorDyn v2.

    python -m benchmarks.crosscheck_moordyn [--quick] [--out-dir DIR]

Pipeline: the reference lay of problems/reel_lay.yaml with the passive case's top path
prescribed (benchmarks/moordyn_lines.py), 50 s, both codes at 20 / 40 / 80 / 160
segments (the project also at the file's 10): static top tension, touchdown, dynamic top
tension range and the RMS difference of the top tension series; MoorDyn's time step
halved; MoorDyn with the pipe's bending stiffness and with seabed friction, which the
project's pipe has not. Rope: problems/aframe_heave.yaml with the drum idle, 60 s, the load
depth's amplitude and RMS difference, MoorDyn at 5 / 10 / 20 segments, its time step and
line mass halved. The comparison resolution is 40 segments (pipeline) and 10 (rope).
Writes <out-dir>/crosscheck_moordyn.{md,png} (``--quick``: up to 40 segments, no
sensitivity runs, crosscheck_moordyn_quick.*). Needs the ``[crosscheck]`` extra.
"""
import sys
import tempfile
import time
from importlib.metadata import version
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

ROOT = Path(__file__).resolve().parent.parent
from . import moordyn_lines as ml  # noqa: E402
from .harness import arguments, environment, header_lines, load_average  # noqa: E402

PIPE_COMPARED = 40
ROPE_COMPARED = 10
# the crosscheck's targets: (limit, unit of the shown difference)
PIPE_TARGETS = {"static_top_tension_rel": 0.01, "tension_range_rel": 0.05, "tension_rms_diff_over_range": 0.05}
ROPE_TARGETS = {"load_amplitude_rel": 0.02, "load_rms_diff_m": 0.05}
LONG_STATIC = "static solve to TmaxIC 1000 s, threshIC 1e-8"


def log(msg):
    print(msg, file=sys.stderr, flush=True)


def timed(fn, *args, **kw):
    start = time.perf_counter()
    out = fn(*args, **kw)
    out.runtime_s = time.perf_counter() - start
    return out


# ----------------------------------------------------------------------------- runs

def pipe_runs(case, folder, quick):
    """{(code, segments, variant): PipeResult}."""
    runs = {}
    project_n = (10, 20, 40) if quick else (10, 20, 40, 80, 160)
    moordyn_n = (20, 40) if quick else (20, 40, 80, 160)
    for n in project_n:
        runs["project", n, ""] = timed(ml.project_pipe, case, n)
        log(f"project {n}: range {runs['project', n, ''].tension_range / 1e3:.1f} kN")
    for n in moordyn_n:
        runs["MoorDyn", n, ""] = timed(ml.moordyn_pipe, case, n, folder)
        log(f"MoorDyn {n}: range {runs['MoorDyn', n, ''].tension_range / 1e3:.1f} kN")
    if quick:
        return runs
    for n in (40, 80):
        runs["MoorDyn", n, "dtM / 2"] = timed(ml.moordyn_pipe, case, n, folder, dtm=0.5 * ml.PIPE_DTM_S)
    for n in (40, 80, 160):
        runs["MoorDyn", n, "EI"] = timed(ml.moordyn_pipe, case, n, folder, bending=True)
        log(f"MoorDyn {n} with EI: range {runs['MoorDyn', n, 'EI'].tension_range / 1e3:.1f} kN")
    runs["MoorDyn", 40, "friction 0.5"] = timed(ml.moordyn_pipe, case, 40, folder,
                                                options={"FrictionCoefficient": "0.5"})
    for n in (40, 160):       # MoorDyn's static solve run further (TmaxIC 300 s, threshIC 1e-6 by default)
        runs["MoorDyn", n, LONG_STATIC] = timed(ml.moordyn_pipe, case, n, folder, dynamic=False,
                                                options={"TmaxIC": "1000", "threshIC": "1e-8"})
    return runs


def rope_runs(case, folder, quick):
    runs = {("project", 1, ""): timed(ml.project_rope, case)}
    for n in ((5, 10) if quick else (5, 10, 20)):
        runs["MoorDyn", n, ""] = timed(ml.moordyn_rope, case, n, folder)
        log(f"rope MoorDyn {n}: amplitude {runs['MoorDyn', n, ''].load_amplitude:.4f} m")
    if not quick:
        n = ROPE_COMPARED
        runs["MoorDyn", n, "dtM / 2"] = timed(ml.moordyn_rope, case, n, folder,
                                              dtm=0.5 * ml.rope_dtm(case, n))
        runs["MoorDyn", n, "line mass / 2"] = timed(ml.moordyn_rope, case, n, folder,
                                                    mass_per_length=0.5 * ml.ROPE_MASS_PER_LENGTH)
    return runs


# ----------------------------------------------------------------------------- tables

def verdict(value, limit):
    return "met" if abs(value) <= limit else "**missed**"


def pipe_matching(case):
    lt, opts = ml.pipe_line_type(case), ml.pipe_options(case, ml.Stepping.at_most(ml.PIPE_DTM_S, 2))
    p, sb = case.pipe, case.seabed
    rows = [("outer diameter (buoyancy, added mass, drag)", f"D = {p.outer_diameter} m", f"d = {lt.d} m"),
            ("mass per length (steel, empty)", f"{p.mass_per_length:.2f} kg/m", f"Mass/m = {lt.mass_per_length:.2f}"),
            ("submerged weight", f"{p.submerged_weight:.1f} N/m", "(Mass/m - rho pi d^2/4) g"),
            ("EA", f"{p.EA:.4g} N", f"{lt.EA:.4g} N"),
            ("axial damping", f"zeta = {p.damping_ratio} per segment, c = 2 zeta sqrt(EA m)",
             f"BA = {lt.BA:g} (c = {-lt.BA:g} sqrt(EA m))"),
            ("bending stiffness", "none", "EI = 0 (and the steel's 4.41e7 N m^2 as a sensitivity)"),
            ("added mass", f"Ca = {p.Ca} normal, none along", f"Can = {lt.Can}, Cat = {lt.Cat}"),
            ("drag", f"Cd_n = {p.Cd_n} on D, Cd_t = {p.Cd_t} on pi D, per half segment",
             f"Cd = {lt.Cdn}, CdAx = {lt.Cdt}, per node"),
            ("seabed stiffness", f"{sb.stiffness:g} N/m per m", f"kBot = {opts['kBot']} Pa/m (x d)"),
            ("seabed damping", f"{sb.damping:g} N s/m per m, vertical", f"cBot = {opts['cBot']} Pa s/m (x d)"),
            ("seabed friction", f"{sb.friction:g} (linear, off)", "FrictionCoefficient = 0 (0.5 as a sensitivity)"),
            ("water, gravity", f"depth {sb.depth:g} m, rho {p.water_density:g}, g {p.g}",
             f"WtrDpth {opts['WtrDpth']}, rho {opts['rho']}, g {opts['g']}"),
            ("time integration", "CVODES (BDF), rtol = atol = 1e-8", f"RK4, dtM = {ml.PIPE_DTM_S:g} s"),
            ("static solution", "Newton on the free nodes", "MoorDyn's stationary solve (TmaxIC 300 s, 1e-6)")]
    return ["| | project (`devices/reel_lay/pipeline.py`) | MoorDyn |", "|---|---|---|"] + [
        f"| {a} | {b} | {c} |" for a, b, c in rows]


def pipe_comparison_table(case, runs):
    pr, md = runs["project", PIPE_COMPARED, ""], runs["MoorDyn", PIPE_COMPARED, ""]
    c = ml.pipe_comparison(case, pr, md)
    cat = ml.elastic_catenary(case)
    rows = [
        ("static top tension (top segment)", f"{pr.static_top_tension / 1e3:.2f} kN",
         f"{md.static_top_tension / 1e3:.2f} kN", f"{100 * c['static_top_tension_rel']:+.4f} %", "1 %",
         verdict(c["static_top_tension_rel"], PIPE_TARGETS["static_top_tension_rel"])),
        (f"static top force (elastic catenary {cat['top_tension'] / 1e3:.2f} kN)",
         f"{pr.top_force(case) / 1e3:.2f} kN", f"{md.top_force(case) / 1e3:.2f} kN",
         f"{100 * (md.top_force(case) / pr.top_force(case) - 1):+.4f} %", "-", "-"),
        (f"touchdown x (elastic catenary {cat['touchdown_x']:.2f} m)", f"{pr.touchdown(case):.2f} m",
         f"{md.touchdown(case):.2f} m", f"{c['touchdown_diff_m']:+.3f} m", "- (none given)", "-"),
        ("dynamic top tension range", f"{pr.tension_range / 1e3:.1f} kN", f"{md.tension_range / 1e3:.1f} kN",
         f"{100 * c['tension_range_rel']:+.3f} %", "5 %",
         verdict(c["tension_range_rel"], PIPE_TARGETS["tension_range_rel"])),
        ("RMS difference of the top tension", "", f"{ml.rms(md.top_tension, pr.top_tension) / 1e3:.2f} kN",
         f"{100 * c['tension_rms_diff_over_range']:.3f} % of the range", "5 % of the range",
         verdict(c["tension_rms_diff_over_range"], PIPE_TARGETS["tension_rms_diff_over_range"]))]
    return ["| figure | project | MoorDyn | difference | target | |", "|---|---|---|---|---|---|"] + [
        "| " + " | ".join(r) + " |" for r in rows]


def pipe_convergence_table(case, runs):
    lines = ["| segments | code | static top tension [kN] | top force [kN] | touchdown [m] | tension range [kN] | "
             "RMS vs the finest, same code [kN] | range, MoorDyn / project - 1 | RMS difference / range | "
             "runtime [s] |", "|---|---|---|---|---|---|---|---|---|---|"]
    finest = {code: max(n for c, n, v in runs if c == code and not v) for code in ("project", "MoorDyn")}
    for n in sorted({n for _, n, v in runs if not v}):
        for code in ("project", "MoorDyn"):
            r = runs.get((code, n, ""))
            if r is None:
                continue
            ref = runs[code, finest[code], ""]
            self_rms = "-" if n == finest[code] else f"{ml.rms(r.top_tension, ref.top_tension) / 1e3:.2f}"
            cross, rms_cross = "", ""
            if code == "MoorDyn" and ("project", n, "") in runs:
                c = ml.pipe_comparison(case, runs["project", n, ""], r)
                cross = f"{100 * c['tension_range_rel']:+.3f} %"
                rms_cross = f"{100 * c['tension_rms_diff_over_range']:.3f} %"
            lines.append(f"| {n} | {code} | {r.static_top_tension / 1e3:.2f} | {r.top_force(case) / 1e3:.2f} | "
                         f"{r.touchdown(case):.2f} | {r.tension_range / 1e3:.1f} | {self_rms} | {cross} | "
                         f"{rms_cross} | {r.runtime_s:.1f} |")
    return lines


def richardson(runs, code):
    """The range extrapolated from the three finest resolutions (order from their ratios)."""
    ns = sorted(n for c, n, v in runs if c == code and not v)[-3:]
    if len(ns) < 3 or ns[0] < 40:          # coarser than that the range does not converge monotonically
        return None
    r = [runs[code, n, ""].tension_range for n in ns]
    ratio = (r[1] - r[0]) / (r[2] - r[1])
    if ratio <= 1:
        return None
    order = np.log(ratio) / np.log(ns[1] / ns[0])
    return r[2] + (r[2] - r[1]) / ((ns[2] / ns[1]) ** order - 1), order


def pipe_sensitivity_table(case, runs):
    lines = ["| MoorDyn run | segments | static top tension [kN] | touchdown [m] | range [kN] | range vs the "
             "project, same segments | RMS vs the project / range | RMS vs MoorDyn's own default run |",
             "|---|---|---|---|---|---|---|---|"]
    for (code, n, variant), r in runs.items():
        if code != "MoorDyn" or not variant:
            continue
        base = runs["MoorDyn", n, ""]
        if r.top_tension is None:
            project = runs["project", n, ""]
            lines.append(f"| {variant} | {n} | {r.static_top_tension / 1e3:.3f} (default "
                         f"{base.static_top_tension / 1e3:.3f}; project {project.static_top_tension / 1e3:.3f}) | "
                         f"{r.touchdown(case):.3f} (default {base.touchdown(case):.3f}; project "
                         f"{project.touchdown(case):.3f}) | | | | |")
            continue
        pr = runs["project", n, ""]
        lines.append(f"| {variant} | {n} | {r.static_top_tension / 1e3:.2f} | {r.touchdown(case):.2f} | "
                     f"{r.tension_range / 1e3:.1f} | {100 * (r.tension_range / pr.tension_range - 1):+.2f} % | "
                     f"{100 * ml.rms(r.top_tension, pr.top_tension) / pr.tension_range:.2f} % | "
                     f"{ml.rms(r.top_tension, base.top_tension) / 1e3:.3f} kN |")
    return lines


def rope_matching(case):
    p, lt = case.params, ml.rope_line_type(case, ml.ROPE_MASS_PER_LENGTH)
    rows = [("rope", f"drum -> pulley -> load, unstretched l0 = {p.unstretched_length:.3f} m "
                     f"(\\|HS\\| = {case.upper_length:.3f} m over the pulley)",
             f"pulley -> load, UnstrLen = l0 - \\|HS\\| = {case.hanging_length:.3f} m"),
            ("stiffness", f"EA / l0, EA = {p.rope_EA:.5g} N", f"EA = {lt.EA:.5g} N (EA / UnstrLen = EA / l0)"),
            ("damping", f"d_R = {p.rope_damping:g} N s/m on the stretch rate",
             f"BA = d_R UnstrLen = {lt.BA:.5g} N s (BA / l per segment, in series: d_R)"),
            ("rope mass", "none", f"{ml.ROPE_MASS_PER_LENGTH:g} kg/m, neutrally buoyant (d = {lt.d:.4f} m), "
                                  "Cd = Ca = CdAx = CaAx = 0"),
            ("load", f"point, {p.load_mass:g} kg, no buoyancy, added mass or drag",
             f"Free point, Mass {p.load_mass:g}, Volume 0, CdA 0, Ca 0"),
            ("pulley", "vessel.motion: surge 1 m / 6 s, heave 2 m / 12 s, from t = 0",
             f"Coupled point on the same path, the rig {ml.ROPE_SUBMERGED_M:g} m deeper"),
            ("drum", "idle (at rest): the rope length at the pulley is constant", "-"),
            ("time integration", "CVODES, rtol = atol = 1e-10", "RK4, dtM: half its stability limit")]
    return ["| | project (`devices/aframe/model.py`) | MoorDyn |", "|---|---|---|"] + [
        f"| {a} | {b} | {c} |" for a, b, c in rows]


def rope_table(runs):
    pr = runs["project", 1, ""]
    lines = ["| MoorDyn run | segments | load amplitude [m] (project "
             f"{pr.load_amplitude:.4f}) | amplitude difference | target | | RMS difference [mm] | target | | "
             "runtime [s] |", "|---|---|---|---|---|---|---|---|---|---|"]
    for (code, n, variant), r in runs.items():
        if code != "MoorDyn":
            continue
        c = ml.rope_comparison(pr, r)
        lines.append(f"| {variant or 'default'} | {n} | {r.load_amplitude:.4f} | "
                     f"{100 * c['load_amplitude_rel']:+.3f} % | 2 % | "
                     f"{verdict(c['load_amplitude_rel'], ROPE_TARGETS['load_amplitude_rel'])} | "
                     f"{1e3 * c['load_rms_diff_m']:.2f} | 50 | "
                     f"{verdict(c['load_rms_diff_m'], ROPE_TARGETS['load_rms_diff_m'])} | {r.runtime_s:.1f} |")
    return lines


# ----------------------------------------------------------------------------- figure

def plot(pipe, rope, path):
    """Top tension of both codes (and at the finest resolution), their difference against the
    discretisation's, and the rope's load depth."""
    fig, ax = plt.subplots(3, 1, figsize=(10, 10), gridspec_kw={"height_ratios": [2.2, 1.2, 2.2]})
    finest = max(n for c, n, v in pipe if c == "MoorDyn" and not v)
    styles = [("project", PIPE_COMPARED, dict(color="C0", lw=2.2)),
              ("MoorDyn", PIPE_COMPARED, dict(color="C3", lw=1.0, ls="--"))]
    if finest != PIPE_COMPARED:
        styles += [("project", finest, dict(color="C2", lw=2.2, alpha=0.6)),
                   ("MoorDyn", finest, dict(color="k", lw=0.8, ls=":"))]
    for code, n, style in styles:
        r = pipe.get((code, n, ""))
        if r is not None:
            ax[0].plot(r.t, r.top_tension / 1e3, label=f"{code}, {n} segments", **style)
    ax[0].set_ylabel("top tension [kN]")
    ax[0].set_title("reel-lay pipeline, the passive case's top path (A = 4 deg, T = 8 s)")
    ax[0].legend(loc="lower left", fontsize=8, ncol=2)
    pr, md = pipe["project", PIPE_COMPARED, ""], pipe["MoorDyn", PIPE_COMPARED, ""]
    ax[1].plot(md.t, (md.top_tension - pr.top_tension) / 1e3, color="C3", lw=1.0,
               label=f"MoorDyn - project, {PIPE_COMPARED} segments")
    fine = pipe.get(("project", finest, ""))
    if fine is not None and finest != PIPE_COMPARED:
        ax[1].plot(fine.t, (fine.top_tension - pr.top_tension) / 1e3, color="C2", lw=1.0,
                   label=f"project, {finest} - {PIPE_COMPARED} segments")
    ax[1].set_ylabel("difference [kN]")
    ax[1].legend(loc="lower left", fontsize=8, ncol=2)
    pr, md = rope["project", 1, ""], rope["MoorDyn", ROPE_COMPARED, ""]
    ax[2].plot(pr.t, pr.load_z, color="C0", lw=2.2, label="project (massless rope)")
    ax[2].plot(md.t, md.load_z, color="C3", lw=1.0, ls="--", label=f"MoorDyn, {ROPE_COMPARED} segments")
    ax[2].set_ylabel("load depth z [m]")
    ax[2].set_xlabel("t [s]")
    ax[2].set_title("A-frame rope and load, drum idle (problems/aframe_heave.yaml)")
    twin = ax[2].twinx()
    twin.plot(md.t, 1e3 * (md.load_z - pr.load_z), color="0.5", lw=0.8)
    twin.set_ylabel("MoorDyn - project [mm] (grey)", color="0.4")
    ax[2].legend(loc="lower left", fontsize=8)
    for a in ax:
        a.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


# ----------------------------------------------------------------------------- report

def report(env, total, pipe_case, pipe, rope_case, rope):
    pr, md = pipe["project", PIPE_COMPARED, ""], pipe["MoorDyn", PIPE_COMPARED, ""]
    lines = ["# The reel-lay pipeline and the A-frame rope against MoorDyn", ""]
    lines += header_lines(env, total)
    lines += [f"- MoorDyn: {env['moordyn']} (pip `moordyn`, the v2 C++ core through its Python API)", ""]
    lines += ["## Pipeline", "",
              "The reference lay of `problems/reel_lay.yaml` (12.75 in x 19.1 mm pipe, 300 m of water, "
              f"{pipe_case.lay.pipe.cfg.length:.2f} m of pipe, nominal top tension 1300 kN: "
              f"{pipe_case.lay.T0 / 1e3:.1f} kN in the top segment at the file's {pipe_case.lay.pipe.N} segments), "
              "50 s of "
              "swaying A = 4 deg, T = 8 s ramped in over 10 s. The boundary condition of both codes is the "
              "**passive case's top path**, prescribed: the ramp tip less the reel's excess pay-out along the "
              "static top tangent, from the file's passive closed loop (constant brake). With the top held at "
              "the ramp tip instead, the project's linear segments would go deep into compression, which "
              "MoorDyn's lines (tension only) cannot follow. Top tension: the top segment's axial force, "
              "stiffness and damping (what the reel feels), sampled at 50 Hz in both codes.", "",
              "### How the models are matched", ""]
    lines += pipe_matching(pipe_case)
    lines += ["", "Differences that remain: the project puts drag on each half segment with that segment's "
              "tangent and added mass on the normal of the mean tangent, MoorDyn both on a node's tangent "
              "through its two neighbours; the project smooths |v| (1 mm/s) and the seabed contact (1 mm); "
              "MoorDyn's lines take no compression (here the tension never falls below "
              f"{min(pr.top_tension.min(), md.top_tension.min()) / 1e3:.0f} kN); MoorDyn's static solve is a "
              "pseudo-transient relaxation stopped by its threshold.", "",
              f"### At {PIPE_COMPARED} segments, both codes", ""]
    lines += pipe_comparison_table(pipe_case, pipe)
    lines += ["", "### Convergence in segments", ""]
    lines += pipe_convergence_table(pipe_case, pipe)
    extra = []
    for code in ("project", "MoorDyn"):
        limit = richardson(pipe, code)
        if limit is not None:
            extra.append(f"{code} {limit[0] / 1e3:.1f} kN (order {limit[1]:.2f})")
    if extra:
        lines += ["", "Tension range extrapolated from the three finest resolutions (Richardson): "
                  + "; ".join(extra) + "."]
    if ("project", 80, "") in pipe:
        p10, p80 = pipe["project", 10, ""], pipe["project", 80, ""]
        lines += ["", f"The two codes differ at equal segment counts by far less than either changes with the "
                  f"segment count: from {PIPE_COMPARED} to 80 segments the range moves "
                  f"{100 * (p80.tension_range / pr.tension_range - 1):+.1f} % (project), the cross-code "
                  f"difference at {PIPE_COMPARED} is "
                  f"{100 * ml.pipe_comparison(pipe_case, pr, md)['tension_range_rel']:+.3f} %. The tolerances of "
                  "`tests/crosscheck/test_moordyn_pipeline.py` are set between the two: below the change from "
                  "40 to 80 segments (static top tension, range, RMS) or from 20 to 40 (touchdown), and well "
                  "above the equal-count differences. On this path the file's 10 segments give a range "
                  f"{100 * (p10.tension_range / p80.tension_range - 1):+.1f} % off the 80-segment one (both "
                  "codes agree there too: it is the discretisation, not the model)."]
    sensitivity = pipe_sensitivity_table(pipe_case, pipe)
    if len(sensitivity) > 2:
        lines += ["", "### What the project's pipe leaves out, and MoorDyn's numerics", ""] + sensitivity
    lines += ["", "## A-frame rope", "",
              "The rope and load of `problems/aframe_heave.yaml` with the drum idle, 60 s of the file's pulley "
              "motion from the static start. MoorDyn has no pulley: its line hangs from the pulley, with the "
              "length and EA that give the project's rope stiffness and zero-tension length.", ""]
    lines += rope_matching(rope_case)
    lines += [""] + rope_table(rope)
    lines += ["", "Segments and time step change nothing measurable; halving the line's mass halves the "
              "difference: it is the inertia MoorDyn's line must have, and the project's massless rope is "
              "MoorDyn's limit.", "",
              f"![both codes]({Path(env['figure']).name})", ""]
    return lines


def main():
    args, command = arguments("crosscheck_moordyn.py", __doc__, "up to 40 segments, no sensitivity runs")
    load0, start = load_average(), time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="crosscheck_moordyn_") as folder:
        pipe_case = ml.pipe_case()
        pipe = pipe_runs(pipe_case, folder, args.quick)
        rope_case = ml.rope_case()
        rope = rope_runs(rope_case, folder, args.quick)
    total = time.perf_counter() - start
    out = Path(args.out_dir) / ("crosscheck_moordyn_quick" if args.quick else "crosscheck_moordyn")
    out.parent.mkdir(parents=True, exist_ok=True)
    env = environment(command, load0, load_average())
    env.update(moordyn=version("moordyn"), figure=str(out.with_suffix(".png")))
    plot(pipe, rope, out.with_suffix(".png"))
    out.with_suffix(".md").write_text("\n".join(report(env, total, pipe_case, pipe, rope_case, rope)) + "\n")
    log(f"wrote {out}.md/.png ({total:.0f} s)")


if __name__ == "__main__":
    main()
