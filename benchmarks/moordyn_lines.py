"""The project's reel-lay pipeline and A-frame rope as MoorDyn v2 lines, run side by side.

The single home of the crosscheck's cases, for ``tests/crosscheck/`` and
``benchmarks/crosscheck_moordyn.py`` alike. MoorDyn's input files go into a folder the caller
gives (a pytest ``tmp_path`` or a temporary folder), never into the repository.

**Pipeline.** The reference lay of ``problems/reel_lay.yaml``. With the pipe's top held at
the ramp tip the project's linear segments go deep into compression (the tip moves about
2 m along the pipe each wave), which a cable code cannot follow, so both codes get the
**passive case's top path** as a prescribed point: the ramp tip moved by the swaying less
the reel's excess pay-out ``delta(t)`` along the static top tangent, from the file's
passive closed loop (constant brake; its model and rate). ``delta`` is a cubic B-spline
through that run's 50 Hz samples and the top's velocity the spline's derivative, so the
path is the same smooth function in both codes. The project's side is
``Pipeline.simulate`` (CVODES) on that path; at the file's segment count it reproduces
the reel run's top tension, which a test checks.

**Rope.** ``problems/aframe_heave.yaml`` with the drum idle: the project's rope is a
massless spring-damper from the drum over the pulley to a point load, with no water
forces. MoorDyn has no pulley, so its line hangs from the pulley (a prescribed point) to
a free point of the load's mass, with the unstretched length and EA that give the
project's rope stiffness ``EA / l0`` and zero-tension length. A MoorDyn line needs mass:
a light one, neutrally buoyant (its diameter set so that its displaced water weighs what
it does) with no drag or added mass, so that it adds inertia but no weight; the whole rig
is placed ``ROPE_SUBMERGED_M`` deeper so that the line is under water everywhere, and the
load's depth is shifted back. The load point has no volume, drag or added mass.
"""
import contextlib
import dataclasses
import functools
import os
import sys
from dataclasses import dataclass
from pathlib import Path

import casadi as ca
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
REEL_PROBLEM = ROOT / "problems" / "reel_lay.yaml"
AFRAME_PROBLEM = ROOT / "problems" / "aframe_heave.yaml"

PIPE_DURATION_S = 50.0      # the reel results' horizon
ROPE_DURATION_S = 60.0      # the A-frame file's horizon
SAMPLE_S = 0.02             # output period of both codes (the reel loop's 50 Hz)
PIPE_DTM_S = 1e-3           # MoorDyn's RK4 step for the pipe (halving it changes nothing; benchmark)
ROPE_MASS_PER_LENGTH = 2.0  # kg/m, MoorDyn's stand-in for the massless rope (0.6 % of the load)
ROPE_SUBMERGED_M = 50.0     # the rope rig in MoorDyn is this much deeper (the pulley is 13 m up)


# ----------------------------------------------------------------------------- MoorDyn

@dataclass(frozen=True)
class LineType:
    """A row of MoorDyn's LINE TYPES: ``BA`` in N s (> 0) or minus a damping ratio (< 0);
    ``Cdn``/``Can`` normal, ``Cdt``/``Cat`` tangential, all on the diameter ``d``."""

    name: str
    d: float
    mass_per_length: float
    EA: float
    BA: float
    EI: float
    Cdn: float
    Can: float
    Cdt: float
    Cat: float


@dataclass(frozen=True)
class Point:
    """A row of MoorDyn's POINTS: ``kind`` Fixed, Coupled (prescribed) or Free."""

    kind: str
    position: tuple
    mass: float = 0.0
    volume: float = 0.0
    CdA: float = 0.0
    Ca: float = 0.0


def input_file(title, line_type, points, length, segments, options):
    """MoorDyn v2 input text: one line type, points 1 and 2, one line from 1 to 2."""
    lt = line_type
    rows = ["--------------------- MoorDyn Input File ---------------------", title,
            "----------------------- LINE TYPES ---------------------------",
            "TypeName Diam Mass/m EA BA/-zeta EI Cd Ca CdAx CaAx",
            "(name) (m) (kg/m) (N) (N-s/-) (N-m^2) (-) (-) (-) (-)",
            " ".join([lt.name] + [f"{v:.12g}" for v in (lt.d, lt.mass_per_length, lt.EA, lt.BA, lt.EI,
                                                         lt.Cdn, lt.Can, lt.Cdt, lt.Cat)]),
            "---------------------- POINTS --------------------------------",
            "ID Type X Y Z Mass Volume CdA Ca",
            "(#) (-) (m) (m) (m) (kg) (m^3) (m^2) (-)"]
    for i, p in enumerate(points, 1):
        rows.append(" ".join([str(i), p.kind] + [f"{v:.12g}" for v in (*p.position, p.mass, p.volume,
                                                                        p.CdA, p.Ca)]))
    rows += ["---------------------- LINES ---------------------------------",
             "ID LineType AttachA AttachB UnstrLen NumSegs LineOutputs",
             "(#) (name) (#) (#) (m) (-) (-)",
             f"1 {lt.name} 1 2 {length:.12g} {int(segments)} -",
             "---------------------- OPTIONS -------------------------------"]
    rows += [f"{value} {name}" for name, value in options.items()]
    rows.append("------------------------- need this line ----------------------")
    return "\n".join(rows) + "\n"


@contextlib.contextmanager
def quiet():
    """MoorDyn's C++ core prints its banner and log to the process's stdout: send it to
    /dev/null (pytest captures the descriptor anyway; the benchmark's table would drown)."""
    sys.stdout.flush()
    saved = os.dup(1)
    with open(os.devnull, "w") as null:
        os.dup2(null.fileno(), 1)
        try:
            yield
        finally:
            os.dup2(saved, 1)
            os.close(saved)


def run_moordyn(text, folder, name, times, positions, every, record):
    """Write ``text`` to ``folder/name.txt``, initialise MoorDyn (its static solve) with the
    coupled point at ``positions[0]``, step it along ``positions`` at ``times`` and call
    ``record(system)`` at t = 0 and after every ``every`` steps; returns the records.

    Each step gets the position at its start and the secant velocity to the next sample,
    so the point's path (MoorDyn extrapolates linearly inside a step) is continuous."""
    import moordyn

    path = Path(folder) / f"{name}.txt"
    path.write_text(text)
    positions = np.asarray(positions, float)
    with quiet():
        system = moordyn.Create(str(path))
        try:
            moordyn.Init(system, positions[0].tolist(), [0.0, 0.0, 0.0])
            rows = [record(system)]
            for k in range(len(times) - 1):
                h = times[k + 1] - times[k]
                velocity = (positions[k + 1] - positions[k]) / h
                moordyn.Step(system, positions[k].tolist(), velocity.tolist(), float(times[k]), float(h))
                if (k + 1) % every == 0:
                    rows.append(record(system))
        finally:
            moordyn.Close(system)
    return rows


def line_nodes(system):
    import moordyn
    line = moordyn.GetLine(system, 1)
    return np.array([moordyn.GetLineNodePos(line, i) for i in range(moordyn.GetLineN(line) + 1)])


def top_tension_vector(system):
    """The top segment's axial force (stiffness + internal damping), MoorDyn's own getter."""
    import moordyn
    line = moordyn.GetLine(system, 1)
    return np.array(moordyn.GetLineNodeTen(line, moordyn.GetLineN(line)))


def rms(a, b):
    return float(np.sqrt(np.mean((np.asarray(a) - np.asarray(b)) ** 2)))


@dataclass(frozen=True)
class Stepping:
    """MoorDyn's time grid: ``every`` hand-overs of the coupled point per output sample of
    ``SAMPLE_S``, ``per_step`` RK4 steps of ``dtm`` per hand-over (whole numbers, so the
    samples fall on both codes' common grid and MoorDyn never takes a remainder step)."""

    dtm: float
    step_s: float
    every: int

    @classmethod
    def at_most(cls, dtm, per_step):
        every = int(np.ceil(SAMPLE_S / (per_step * dtm) - 1e-9))
        step_s = SAMPLE_S / every
        return cls(step_s / per_step, step_s, every)

    @property
    def option(self):
        """``dtM`` for the input file: a hair above ``dtm``, so that a hand-over is exactly
        ``per_step`` steps and never one more of a rounding error's length."""
        return f"{self.dtm * (1.0 + 1e-9):.15g}"

    def times(self, duration_s):
        return np.arange(int(round(duration_s / SAMPLE_S)) * self.every + 1) * self.step_s


# ----------------------------------------------------------------------------- pipeline

@dataclass
class PipeCase:
    """The reference lay, the passive run that sets the top's path, and the path itself
    (``path(t) -> (x, z, vx, vz)``, a CasADi Function of SX-able time)."""

    lay: object
    reel_run: object
    path: object

    @property
    def pipe(self):
        return self.lay.pipe.cfg.pipe

    @property
    def seabed(self):
        return self.lay.pipe.cfg.seabed

    def config(self, segments):
        """The lay's pipeline with ``segments`` segments: length and top are the file's (they
        come from the catenary, not from the discretisation)."""
        return dataclasses.replace(self.lay.pipe.cfg, n_segments=int(segments))

    def samples(self, t):
        return np.asarray(self.path.map(len(t))(np.asarray(t, float))).T


@functools.lru_cache(maxsize=1)
def pipe_case(duration_s=PIPE_DURATION_S):
    """The file's passive closed loop (a little longer than ``duration_s``, for the
    spline's end) and the top path it gives."""
    from offshore_ocp.devices.reel_lay.problem import lay_from_config, loop_from_config
    from offshore_ocp.devices.reel_lay.reel import tip_kinematics, vessel_motion
    from offshore_ocp.io.config import load_config

    cfg = load_config(REEL_PROBLEM)
    lay = lay_from_config(cfg)
    run = loop_from_config(cfg, lay, t_end=duration_s + 1.0).run(
        "passive", [(cfg.vessel_swaying.amplitude_deg, cfg.vessel_swaying.period_s)])[0]
    delta = ca.interpolant("excess_payout", "bspline", [run.t], run.y["excess_payout"])
    t = ca.SX.sym("t")
    r = lay.reel
    psi, dpsi, _ = vessel_motion(t, r.amplitude_deg, r.period, r.ramp_s)
    x, z, vx, vz = tip_kinematics(psi, dpsi, lay.centre, r.tip_aft, r.tip_above)
    d = delta(t)
    rate = ca.jacobian(d, t)
    t0 = lay.t0
    top = ca.vertcat(x - d * t0[0], z - d * t0[1], vx - rate * t0[0], vz - rate * t0[1])
    return PipeCase(lay, run, ca.Function("top_path", [t], [top]))


@dataclass
class PipeResult:
    """One code's run: the static lay (nodes from the anchor, (x, z)), its top segment's
    tension vector (x, z), and the top segment's axial tension every ``SAMPLE_S``."""

    code: str
    segments: int
    static_nodes: np.ndarray
    static_top_vector: np.ndarray
    t: np.ndarray = None
    top_tension: np.ndarray = None
    probe: object = None

    @property
    def static_top_tension(self):
        return float(np.hypot(*self.static_top_vector))

    @property
    def horizontal_tension(self):
        return float(abs(self.static_top_vector[0]))

    def top_force(self, case):
        """The force on the top point: the top segment's tension plus the submerged weight of
        its half segment (the elastic catenary's top tension in the limit)."""
        half = 0.5 * case.pipe.submerged_weight * case.config(self.segments).length / self.segments
        return float(np.hypot(self.static_top_vector[0], abs(self.static_top_vector[1]) + half))

    def touchdown(self, case):
        return touchdown(self.static_nodes, self.horizontal_tension, case)

    @property
    def tension_range(self):
        return float(self.top_tension.max() - self.top_tension.min())


def resting_height(case):
    """Where the lying pipe rests: ``w / k_soil`` below the seabed line (both contacts)."""
    return -case.seabed.depth - case.pipe.submerged_weight / case.seabed.stiffness


def touchdown(nodes, H, case, above=1.0):
    """Touchdown x from the first node (from the anchor) more than ``above`` m over the
    resting height, through the catenary ``dz = a (cosh(dx / a) - 1)``, ``a = H / w``: the
    same post-processing for both codes' nodes (the lumped chain's nodes lie on it)."""
    dz = nodes[:, 1] - resting_height(case)
    j = int(np.argmax(dz > above))
    a = H / case.pipe.submerged_weight
    return float(nodes[j, 0] - a * np.arccosh(1.0 + dz[j] / a))


def elastic_catenary(case):
    """The analytic limit: the elastic catenary of the lay's length between the anchor and
    the top, over the lying pipe's resting height (frictionless seabed)."""
    from offshore_ocp.devices.reel_lay.pipeline import elastic_catenary_from_length
    cfg = case.lay.pipe.cfg
    return elastic_catenary_from_length(cfg.length, cfg.top[0], cfg.top[1] - resting_height(case),
                                        case.pipe.submerged_weight, case.pipe.EA)


def project_pipe(case, segments, dynamic=True, duration_s=PIPE_DURATION_S):
    """The project's lumped-mass pipeline: static Newton solve, then CVODES on the path."""
    from offshore_ocp.devices.reel_lay.pipeline import Pipeline

    pl = Pipeline(case.config(segments))
    st = pl.solve_static()
    q = st["q"]
    tension = st["top_segment_tension"]
    d = st["nodes"][-1] - st["nodes"][-2]
    out = PipeResult("project", int(segments), st["nodes"], tension * d / np.linalg.norm(d))
    if dynamic:
        out.t, _, out.top_tension = pl.simulate(q, np.zeros_like(q), lambda s: ca.vertsplit(case.path(s)),
                                                duration_s, dt=SAMPLE_S, rtol=1e-8, atol=1e-8)
    return out


def pipe_line_type(case, bending=False):
    """The pipe as a MoorDyn line type, parameter by parameter the project's:

    * diameter: the outer one, on which the project puts buoyancy, added mass and both drags
      (MoorDyn takes all four on the diameter given);
    * mass per length: the project's structural mass (steel + ``extra_mass_per_length``);
    * EA; bending stiffness 0 (the project has none) or the pipe's steel EI;
    * internal damping: the project's dashpot per segment is ``2 zeta sqrt(k m_seg)`` =
      ``2 zeta sqrt(EA m)``, MoorDyn's for ``BA = -zeta_MD`` is ``zeta_MD sqrt(EA m)``: so
      ``BA = -2 zeta`` (both per segment, so equal at equal segment counts);
    * added mass: ``Can = Ca`` normal, ``Cat = 0`` (the project has none along the pipe);
    * drag: ``Cdn = Cd_n`` on ``D`` and ``Cdt = Cd_t`` on ``pi D``, the conventions of both."""
    p = case.pipe
    d_in = p.outer_diameter - 2.0 * p.wall
    EI = p.youngs_modulus * np.pi / 64.0 * (p.outer_diameter ** 4 - d_in ** 4) if bending else 0.0
    return LineType("pipe", p.outer_diameter, p.mass_per_length, p.EA, -2.0 * p.damping_ratio, EI,
                    p.Cd_n, p.Ca, p.Cd_t, 0.0)


def pipe_options(case, grid):
    """Seabed per metre of pipe in the project, per area in MoorDyn (``kBot d l``): divide by
    ``D``; no seabed friction (the project's is 0); its g, rho and depth."""
    p, sb = case.pipe, case.seabed
    if sb.friction:
        raise ValueError("the project's seabed has friction; MoorDyn's is Coulomb, not matched here")
    return {"dtM": grid.option, "tScheme": "RK4", "g": f"{p.g:.12g}", "rho": f"{p.water_density:.12g}",
            "WtrDpth": f"{sb.depth:.12g}", "kBot": f"{sb.stiffness / p.outer_diameter:.12g}",
            "cBot": f"{sb.damping / p.outer_diameter:.12g}", "FrictionCoefficient": "0",
            # MoorDyn's static solve stops when its residual stops falling by 1e-6 per s
            "TmaxIC": "300", "threshIC": "1e-6", "dtIC": "1.0", "disableOutput": "1", "writeLog": "0"}


def pipe_input(case, segments, grid, bending=False, options=None):
    """The lay as a MoorDyn file; ``options`` override :func:`pipe_options` (studies only)."""
    cfg = case.config(segments)
    points = [Point("Fixed", (0.0, 0.0, -case.seabed.depth)), Point("Coupled", (cfg.top[0], 0.0, cfg.top[1]))]
    return input_file("reel-lay pipeline, problems/reel_lay.yaml", pipe_line_type(case, bending), points,
                      cfg.length, segments, {**pipe_options(case, grid), **(options or {})})


def moordyn_pipe(case, segments, folder, dynamic=True, dtm=PIPE_DTM_S, per_step=2, bending=False,
                 duration_s=PIPE_DURATION_S, probe=None, options=None):
    """MoorDyn's line on the same path: its static solve, then its RK4 at (at most) ``dtm``,
    the coupled point handed over every ``per_step`` steps (:class:`Stepping`).
    ``probe(system)``, if given, is called on the static system; its answer is ``.probe``.
    ``options``: MoorDyn options to override (seabed friction, the static solve's length)."""
    grid = Stepping.at_most(dtm, per_step)
    every = grid.every
    t = grid.times(duration_s) if dynamic else np.zeros(1)
    top = case.samples(t)
    xyz = np.column_stack([top[:, 0], np.zeros(len(t)), top[:, 1]])
    first = {}

    def record(system):
        if not first:
            first["nodes"] = line_nodes(system)[:, [0, 2]]
            first["probe"] = probe(system) if probe else None
        return top_tension_vector(system)

    name = f"pipe_{segments}{'_EI' if bending else ''}"
    rows = np.array(run_moordyn(pipe_input(case, segments, grid, bending, options), folder, name, t, xyz, every,
                                record))
    out = PipeResult("MoorDyn", int(segments), first["nodes"], rows[0, [0, 2]], probe=first["probe"])
    if dynamic:
        out.t = t[::every]
        out.top_tension = np.linalg.norm(rows, axis=1)
    return out


def pipe_comparison(case, project, moordyn):
    """The compared figures, MoorDyn against the project (same path, same t)."""
    n = min(len(project.t), len(moordyn.t))
    if not np.allclose(project.t[:n], moordyn.t[:n]):
        raise ValueError("the two runs are not sampled at the same times")
    return {"static_top_tension_rel": moordyn.static_top_tension / project.static_top_tension - 1.0,
            "touchdown_diff_m": moordyn.touchdown(case) - project.touchdown(case),
            "tension_range_rel": moordyn.tension_range / project.tension_range - 1.0,
            "tension_rms_diff_over_range": rms(moordyn.top_tension[:n], project.top_tension[:n])
            / project.tension_range}


# ----------------------------------------------------------------------------- rope

@dataclass
class RopeCase:
    """The A-frame file's rope and load, its pulley motion, and what MoorDyn's line is given."""

    params: object            # AFrameParameters
    motion: object            # VesselMotion of the file
    upper_length: float       # |HS|, the drum-to-pulley span (no mass, constant)

    @property
    def hanging_length(self):
        """MoorDyn's unstretched line: the rope's unstretched length less the span over the
        pulley, so that its tension is zero where the project's is."""
        return self.params.unstretched_length - self.upper_length

    @property
    def line_EA(self):
        """EA of MoorDyn's shorter line giving the project's rope stiffness EA / l0."""
        return self.params.rope_EA * self.hanging_length / self.params.unstretched_length

    def pulley(self, t):
        """Pulley position and velocity (n x 3 each) at times ``t``."""
        s = ca.SX.sym("t")
        f = ca.Function("pulley", [s], [self.motion.point(s, self.params.pulley),
                                        self.motion.point_velocity(s, self.params.pulley)])
        r, v = f.map(len(t))(np.asarray(t, float))
        return np.asarray(r).T, np.asarray(v).T


@functools.lru_cache(maxsize=1)
def rope_case():
    from offshore_ocp.devices.aframe.problem import parameters
    from offshore_ocp.io.config import load_config
    from offshore_ocp.motion.vessel import vessel_motion

    cfg = load_config(AFRAME_PROBLEM)
    params = parameters(cfg)
    upper = float(np.linalg.norm(np.subtract(params.pulley, params.drum_centre)))
    return RopeCase(params, vessel_motion(cfg), upper)


@dataclass
class RopeResult:
    code: str
    segments: int
    t: np.ndarray
    load_z: np.ndarray
    rope_tension: np.ndarray

    @property
    def load_amplitude(self):
        """Half the load depth's peak-to-peak over the run."""
        return float(0.5 * (self.load_z.max() - self.load_z.min()))


def project_rope(case, duration_s=ROPE_DURATION_S):
    """The project's A-frame model with the drum idle (zero drum acceleration from rest),
    integrated by CVODES from the load's static start."""
    from offshore_ocp.devices.aframe.model import aframe_model

    model = aframe_model(case.params, case.motion)
    tau = ca.SX.sym("tau")
    x = ca.SX.sym("x", model.nx)
    p = model.param_values
    ode = ca.vertcat(model.rhs(tau, x, 0.0, p), 1.0)
    F = ca.integrator("F", "cvodes", {"x": ca.vertcat(x, tau), "ode": ode}, 0.0, SAMPLE_S,
                      {"abstol": 1e-10, "reltol": 1e-10})
    t = np.arange(0.0, duration_s + 0.5 * SAMPLE_S, SAMPLE_S)
    xs = np.empty((len(t), model.nx))
    xa = np.r_[model.x0, 0.0]
    for k in range(len(t)):
        if k:
            xa = np.asarray(F(x0=xa)["xf"]).ravel()
        xs[k] = xa[:-1]
    Y = np.asarray(model.outputs.map(len(t))(t, xs.T, 0.0, p))
    names = model.output_names
    return RopeResult("project", 1, t, Y[names.index("load_z")], Y[names.index("rope_tension")])


def rope_line_type(case, mass_per_length, water_density=1025.0):
    """The rope in MoorDyn: the stiffness-matched EA; ``BA`` in N s such that ``N`` segments in
    series give the project's rope damping ``d_R`` on the whole stretch rate (``BA / l_seg``
    per segment, ``N`` of them in series: ``BA / l``); no bending; neutrally buoyant
    (``rho_w pi d^2 / 4`` = the mass per length) and no drag or added mass."""
    d = float(np.sqrt(4.0 * mass_per_length / (np.pi * water_density)))
    return LineType("rope", d, mass_per_length, case.line_EA, case.params.rope_damping * case.hanging_length,
                    0.0, 0.0, 0.0, 0.0, 0.0)


def rope_dtm(case, segments, mass_per_length=ROPE_MASS_PER_LENGTH):
    """Half RK4's stability limit (2.785 on the real axis) of the line's stiffest mode: with a
    light line the per-segment damping ``d_R N`` on node masses ``m l / N`` is overdamped and
    decays at about ``4 d_R N^2 / (m l)`` (faster than the axial modes oscillate)."""
    rate = 4.0 * case.params.rope_damping * segments ** 2 / (mass_per_length * case.hanging_length)
    return 0.5 * 2.785 / rate


def rope_input(case, segments, grid, mass_per_length=ROPE_MASS_PER_LENGTH):
    p = case.params
    down = np.array([0.0, 0.0, ROPE_SUBMERGED_M])
    points = [Point("Coupled", tuple(np.subtract(p.pulley, down))),
              Point("Free", tuple(np.subtract(p.load_start, down)), mass=p.load_mass)]
    options = {"dtM": grid.option, "tScheme": "RK4", "g": f"{p.gravity:.12g}", "rho": "1025",
               "WtrDpth": "2000", "TmaxIC": "100", "threshIC": "1e-7", "dtIC": "0.5",
               "disableOutput": "1", "writeLog": "0"}
    return input_file("A-frame rope and load, problems/aframe_heave.yaml, drum idle",
                      rope_line_type(case, mass_per_length), points, case.hanging_length, segments, options)


def moordyn_rope(case, segments, folder, dtm=None, mass_per_length=ROPE_MASS_PER_LENGTH,
                 duration_s=ROPE_DURATION_S, per_step=5):
    """MoorDyn's line from the moving pulley to the free load point, RK4 at (at most)
    ``dtm`` (default :func:`rope_dtm`), the pulley handed over every ``per_step`` steps."""
    import moordyn

    grid = Stepping.at_most(rope_dtm(case, segments, mass_per_length) if dtm is None else dtm, per_step)
    every = grid.every
    t = grid.times(duration_s)
    pulley = case.pulley(t)[0] - [0.0, 0.0, ROPE_SUBMERGED_M]

    def record(system):
        load = moordyn.GetPoint(system, 2)
        return [moordyn.GetPointPos(load)[2] + ROPE_SUBMERGED_M, np.linalg.norm(top_tension_vector(system))]

    name = f"rope_{segments}_{mass_per_length:g}"
    rows = np.array(run_moordyn(rope_input(case, segments, grid, mass_per_length), folder, name, t, pulley,
                                every, record))
    return RopeResult("MoorDyn", int(segments), t[::every], rows[:, 0], rows[:, 1])


def rope_comparison(project, moordyn):
    n = min(len(project.t), len(moordyn.t))
    return {"load_amplitude_rel": moordyn.load_amplitude / project.load_amplitude - 1.0,
            "load_rms_diff_m": rms(moordyn.load_z[:n], project.load_z[:n])}
