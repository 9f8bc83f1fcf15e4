"""Benchmark: box hulls' RAOs computed with Capytaine, their heave and roll resonances against
the textbook, and the cost of the BEM.

    python -m benchmarks.hull_capytaine [--quick] [--out-dir DIR]

The box of the tests (30 x 10 x 3 m, centre of gravity 0.5 m below the waterline, 61
frequencies 0.1-1.6 rad/s, headings every 45 deg) on the tests' coarse mesh (2 m panels) and
two finer ones (1 m, 0.67 m); then a barge of the size a problem file would use (90 x 24 x 5 m,
centre of gravity 2 m above the waterline) with the schema's defaults (panels, 40 frequencies
0.2-2 rad/s, headings every 15 deg).

Heave: computed = the peak of |heave RAO| in beam seas (a parabola through the largest value and
its neighbours) and the zero of the real part of the heave dynamic stiffness F3 / X3 (the
table's heave, the run's excitation); analytic = 2 pi sqrt((m + a33) / (rho g A_wp)), a33 of the
run at that frequency. Roll: computed = the peak of |roll RAO| in beam seas; analytic = 2 pi
sqrt((I44 + A44) / (rho g V GM)), GM = KB + BM - KG, I44 = m (0.35 B)^2 and A44 about the
centre of gravity. Time per BEM solve: the solver's time over the radiation and diffraction
problems (each frequency's influence matrices are built once, for its first problem).
Writes <out-dir>/hull_capytaine.{md,json} (``--quick``: the coarse box only, hull_capytaine_quick.*).
"""
import importlib.metadata
import math
import sys
import time
from pathlib import Path

import numpy as np

from offshore_ocp.io.results import write_json
from offshore_ocp.motion import hull_bem
from offshore_ocp.motion.hull_periods import matrix_about, natural_frequency, refined_peak
from offshore_ocp.motion.rao import long_wave_check
from offshore_ocp.schema.hull import HullConfig

from .harness import arguments, environment, header_lines, load_average

G, RHO = hull_bem.GRAVITY, 1025.0
TEST_GRID = {"omega_range_rad_s": (0.1, 1.6), "n_omegas": 61, "heading_step_deg": 45.0}
BOX = {"length": 30.0, "beam": 10.0, "draft": 3.0}
CASES = [(f"box 30 x 10 x 3 m, {size:.2g} m panels", HullConfig(box=BOX, centre_of_gravity=(0.0, 0.0, -0.5),
                                                             panel_size=size, **TEST_GRID))
         for size in (2.0, 1.0, 2.0 / 3.0)]
WARM_UP = HullConfig(box={"length": 12.0, "beam": 6.0, "draft": 2.0}, panel_size=2.0, n_omegas=2,
                     heading_step_deg=90.0)
CASES.append(("barge 90 x 24 x 5 m, schema defaults", HullConfig(box={"length": 90.0, "beam": 24.0, "draft": 5.0},
                                                                centre_of_gravity=(0.0, 0.0, 2.0))))


def resonances(hull, ds, table):
    b = hull.box
    m, volume, area = RHO * b.length * b.beam * b.draft, b.length * b.beam * b.draft, b.length * b.beam
    omegas = table.omegas
    beam_sea = list(table.headings_deg).index(90.0)
    added = ds["added_mass"].sel(influenced_dof=list(hull_bem.CAPYTAINE_DOFS),
                                 radiating_dof=list(hull_bem.CAPYTAINE_DOFS)).values
    heave_analytic = 2 * math.pi / natural_frequency(omegas, added[:, 2, 2], RHO * G * area, m)
    heave = table.values[2, beam_sea]
    force = ds["excitation_force"].sel(influenced_dof="Heave").sel(wave_direction=math.pi / 2, method="nearest")
    stiffness = (force.values / np.conj(-heave)).real
    k = int(np.flatnonzero((stiffness[:-1] > 0) & (stiffness[1:] <= 0))[0])
    crossing = omegas[k] + (omegas[k + 1] - omegas[k]) * stiffness[k] / (stiffness[k] - stiffness[k + 1])
    zg = hull.centre_of_gravity[2]
    gm = b.draft / 2 + b.beam**2 / (12 * b.draft) - (b.draft + zg)
    a44 = matrix_about(added, hull.centre_of_gravity)[:, 3, 3]
    roll_analytic = 2 * math.pi / natural_frequency(omegas, a44, RHO * G * volume * gm, m * (0.35 * b.beam) ** 2)
    roll = np.abs(table.values[3, beam_sea])
    return {"heave_analytic_s": heave_analytic, "heave_peak_s": 2 * math.pi / refined_peak(omegas, np.abs(heave)),
            "heave_peak_rao": float(np.abs(heave).max()), "heave_crossing_s": 2 * math.pi / crossing,
            "gm_m": gm, "roll_analytic_s": roll_analytic, "roll_peak_s": 2 * math.pi / refined_peak(omegas, roll),
            "roll_peak_rao_deg_per_m": math.degrees(float(roll.max())),
            "c44_over_rho_g_v_gm": float(ds["hydrostatic_stiffness"].values[3, 3] / (RHO * G * volume * gm))}


def run(name, hull):
    timer = {}
    solve = hull_bem.solve_problems

    def timed(*args, **kwargs):
        t0 = time.perf_counter()
        results = solve(*args, **kwargs)
        timer["bem_s"], timer["problems"] = time.perf_counter() - t0, len(results)
        return results
    hull_bem.solve_problems = timed
    try:
        t0 = time.perf_counter()
        ds = hull_bem.hull_hydrodynamics(hull)
        table = hull_bem.rao_table_of(ds, hull)
        total = time.perf_counter() - t0
    finally:
        hull_bem.solve_problems = solve
    check = long_wave_check(table)
    out = {"case": name, "hull": hull.model_dump(mode="json"), "panels": ds.attrs["panels"],
           "panels_per_side": hull_bem.box_panels(hull.box, hull.panel_size), "frequencies": int(table.omegas.size),
           "headings_computed": int(ds.sizes["wave_direction"]), "total_s": total, **timer,
           "per_solve_ms": 1e3 * timer["bem_s"] / timer["problems"],
           "long_wave_heave_project": [check["heave_project_amplitude_range"],
                                       check["heave_project_max_abs_phase_rad"]],
           **resonances(hull, ds, table)}
    print(f"{name}: {out['panels']} panels, {total:.0f} s", file=sys.stderr, flush=True)
    return out


def rel(a, b):
    return f"{100 * (a - b) / b:+.2f} %"


def table_lines(results):
    lines = ["| case | panels (hull + lid) | nx, ny, nz | BEM problems | BEM time [s] | per frequency [s] | "
             "per solve [ms] | "
             "heave T analytic [s] | peak [s] (diff) | stiffness zero [s] (diff) | max heave RAO | GM [m] | "
             "roll T analytic [s] | peak [s] (diff) | max roll RAO [deg/m] |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in results:
        lines.append(
            f"| {r['case']} | {r['panels']} | {', '.join(map(str, r['panels_per_side']))} | {r['problems']} | "
            f"{r['bem_s']:.1f} | {r['bem_s'] / r['frequencies']:.2f} | {r['per_solve_ms']:.1f} | "
            f"{r['heave_analytic_s']:.3f} | "
            f"{r['heave_peak_s']:.3f} ({rel(r['heave_peak_s'], r['heave_analytic_s'])}) | "
            f"{r['heave_crossing_s']:.3f} ({rel(r['heave_crossing_s'], r['heave_analytic_s'])}) | "
            f"{r['heave_peak_rao']:.2f} | {r['gm_m']:.3f} | {r['roll_analytic_s']:.3f} | "
            f"{r['roll_peak_s']:.3f} ({rel(r['roll_peak_s'], r['roll_analytic_s'])}) | "
            f"{r['roll_peak_rao_deg_per_m']:.1f} |")
    return lines


def main():
    args, command = arguments("hull_capytaine.py", __doc__, "the coarse box only")
    cases = CASES[:1] if args.quick else CASES
    load0, start = load_average(), time.perf_counter()
    t0 = time.perf_counter()
    hull_bem.hull_hydrodynamics(WARM_UP)          # Capytaine tabulates its Green function once per process
    warm_up = time.perf_counter() - t0
    results = [run(name, hull) for name, hull in cases]
    total = time.perf_counter() - start
    env = environment(command, load0, load_average())
    env["capytaine"] = importlib.metadata.version("capytaine")
    out = Path(args.out_dir) / ("hull_capytaine_quick" if args.quick else "hull_capytaine")
    out.parent.mkdir(parents=True, exist_ok=True)
    write_json(out.with_suffix(".json"), {"environment": env, "warm_up_s": warm_up, "cases": results})
    amplitude = max(abs(r["long_wave_heave_project"][0][k] - 1) for r in results for k in (0, 1))
    phase = max(r["long_wave_heave_project"][1] for r in results)
    lines = ["# Hull RAOs computed with Capytaine: box resonances against the textbook, BEM cost", ""]
    lines += header_lines(env, total) + [f"- Capytaine {env['capytaine']}", "",
        "Rigid-body DOFs about the origin on the waterline; a lid on the waterplane (irregular frequencies); "
        "hydrostatics with 2 x 2 Gauss points per panel; roll damping 5 % of critical added to the radiation "
        f"damping (constant, at the roll natural frequency). Times after a warm-up run ({warm_up:.1f} s: "
        "Capytaine's import and its Green function tabulation, once per process). Periods: computed against "
        "analytic, the analytic added mass (a33, A44 about the centre of gravity) from the same run; peaks "
        "refined by a parabola through the largest value of |RAO| in beam seas and its neighbours. The zero "
        "of the heave dynamic stiffness equals the analytic period by construction, up to the linear "
        "interpolation of a33: it checks the assembly (C33 = rho g A_wp, the mass, the table's heave against "
        "the excitation), not the physics; the peak is the end-to-end check (shifted from the undamped period"
        " by the damping and by the excitation's variation with frequency).", "",
        f"Long-wave check: in the project frame (z up) the heave RAO at the lowest frequency is 1 within "
        f"{amplitude:.1e} in amplitude and {phase:.1e} rad in phase, every heading, every case.", ""]
    lines += table_lines(results) + [""]
    out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    print(f"wrote {out}.md/.json ({total:.0f} s)", file=sys.stderr)


if __name__ == "__main__":
    main()
