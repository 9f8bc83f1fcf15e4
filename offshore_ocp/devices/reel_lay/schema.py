"""Schema of reel-lay problem files (section 10.4): pipe, reel, drive limits, controller."""
from typing import Literal

from pydantic import Field, StrictBool, model_validator

from ...schema.common import IpoptConfig, ProblemBase, Strict, VesselConfig
from ...schema.hull import HullConfig, RaoFileKeys
from ...schema.numbers import Count, Finite, bounded
from ...schema.operability import OperabilityConfig, check_operability
from .operability_names import CONTROLLERS, STATISTICS

# the items of the sweep's and the continuation's lists, in the ranges their validators state
SwayAmplitude = bounded(gt=0, le=15)
SwayPeriod = bounded(ge=2, le=30)
PowerFactor = bounded(gt=1, le=1000)


class PipeConfig(Strict):
    """Steel pipe (default 12.75 in x 19.1 mm: EA 3.79e9 N, 147 kg/m, 580 N/m submerged)."""

    outer_diameter: Finite = Field(0.3239, ge=0.02, le=2, description="pipe outer diameter, m")
    wall: Finite = Field(0.0191, ge=0.001, le=0.2, description="pipe wall thickness, m")
    youngs_modulus: Finite = Field(2.07e11, ge=1e9, le=1e12, description="steel Young's modulus, Pa")
    steel_density: Finite = Field(7850.0, ge=1000, le=20000, description="steel density, kg/m^3")
    extra_mass_per_length: Finite = Field(0.0, ge=0, le=10000, description="coating and contents, mass per length of "
                                                                           "pipe, kg/m")
    added_mass_coefficient: Finite = Field(1.0, ge=0, le=10, description="added mass coefficient Ca, normal "
                                                                         "direction, -")
    drag_normal: Finite = Field(1.0, ge=0, le=10, description="Morison drag coefficient Cd_n, normal direction, -")
    drag_tangential: Finite = Field(0.015, ge=0, le=1, description="Morison drag coefficient Cd_t, along the pipe, -")
    damping_ratio: Finite = Field(0.05, ge=0, lt=1, description="axial Kelvin-Voigt damping ratio per segment, -")

    @model_validator(mode="after")
    def _wall_fits(self):
        if 2 * self.wall >= self.outer_diameter:
            raise ValueError("wall: thicker than half the outer diameter")
        return self


class SeabedConfig(Strict):
    """The seabed: water depth and a soft contact under the lying pipe."""

    depth: Finite = Field(300.0, gt=10, le=4000, description="water depth, m")
    stiffness: Finite = Field(2.0e5, ge=1e3, le=1e9, description="contact stiffness per m of pipe, N/m per m")
    damping: Finite = Field(2.0e4, ge=0, le=1e8, description="vertical contact damping per m of pipe, N s/m per m")
    friction: Finite = Field(0.0, ge=0, le=1e8, description="linear horizontal friction per m of pipe (0: none), "
                                                            "N s/m per m")


class PipelineLayConfig(Strict):
    """The nominal lay from which the static catenary is found: the chain's discretisation,
    the top tension, the lying part and the ramp tip's depth."""

    segments: Count = Field(10, ge=4, le=200, description="number N of lumped-mass segments, -")
    top_tension_kN: Finite = Field(1300.0, gt=0, le=20000, description="nominal top tension, kN")
    lying_length: Finite = Field(200.0, ge=0, le=10000, description="pipe on the seabed up to the anchor, m")
    tip_depth: Finite = Field(3.0, ge=0, le=100, description="ramp tip below the still-water level, m")


class ReelConfig(Strict):
    """The rigid reel, its nominal lay speed and the operator's brake."""

    radius: Finite = Field(8.0, ge=1, le=30, description="winding radius r_R, m")
    inertia: Finite = Field(3.0e7, ge=1e4, le=1e10, description="moment of inertia J incl. the wound pipe, kg m^2")
    lay_speed_m_per_h: Finite = Field(2000.0, gt=0, le=20000, description="nominal lay speed, m/h")
    brake: Literal["constant", "friction"] = Field(
        "constant", description="constant: a constant moment whatever the reel's direction; friction: a friction "
                                "brake (cannot turn the reel backwards)")
    brake_slip_speed: Finite = Field(0.005, ge=1e-5, le=1, description="friction brake's slip speed, rad/s")


class RampTipConfig(Strict):
    """Where the ramp tip (the pipe's top) sits relative to the vessel's rotation centre."""

    aft: Finite = Field(30.0, ge=-500, le=500, description="tip aft of the vessel's rotation centre, m")
    above: Finite = Field(15.0, ge=-500, le=500, description="tip above the vessel's rotation centre, m")


class SwayingSeaConfig(RaoFileKeys):
    """The swaying in an irregular sea (ocp operability): the vessel's pitch from its RAO
    table in a JONSWAP sea (DNV-RP-C205); Hs, Tp, heading and seed are each case's. The
    reel file has no vessel block, so the other sea-state keys are here."""

    n_components: Count = Field(200, ge=200, le=2000, description="wave components, each a harmonic component of "
                                                                  "the swaying in the model's parameters, -")
    gamma: Finite | None = Field(None, ge=1, le=7, description="JONSWAP peak enhancement factor, -; null: DNV's "
                                                               "Tp/sqrt(Hs) rule")
    hull: HullConfig | None = Field(None, description="a hull whose RAOs Capytaine computes, instead of "
                                                      "rao_file; null: rao_file's table")

    @model_validator(mode="after")
    def _one_table(self):
        if self.hull is not None and self.rao_file is not None:
            raise ValueError("hull: give either a hull or rao_file, not both")
        return self


class SwayingConfig(Strict):
    """psi = A sin(2 pi t / T), ramped in over ramp_s; in an irregular sea (ocp
    operability) psi is the vessel's pitch instead, ramped in the same way."""

    amplitude_deg: Finite = Field(4.0, ge=0, le=15, description="swaying amplitude A, deg")
    period_s: Finite = Field(8.0, ge=2, le=30, description="swaying period T, s")
    ramp_s: Finite = Field(10.0, ge=0, le=3600, description="wave ramped in over this time, s")
    sea: SwayingSeaConfig = Field(SwayingSeaConfig(), description="the swaying in an irregular sea (ocp "
                                                                  "operability)")


class ReelDriveConfig(Strict):
    """The reel's electric drive: the frequency converter's limits and who holds the pipe."""

    power_kW: Finite = Field(670.0, gt=0, le=1e5, description="electric drive's power limit, kW")
    force_kN: Finite = Field(2000.0, gt=0, le=1e5, description="limit on the force through the drive structure, kN")
    reading: Literal["brake+drive", "all-electric"] = Field(
        "brake+drive", description="brake+drive: the brake holds the mean tension, the drive compensates; "
                                   "all-electric: the drive alone holds the pipe")


class KnowledgeConfig(Strict):
    """What the controller gets wrong (1.0 / 0.0: it knows exactly)."""

    inertia_factor: Finite = Field(1.0, gt=0.2, lt=5, description="the controller's reel inertia / the true one, -")
    geometry_factor: Finite = Field(1.0, gt=0.2, lt=5, description="the controller's ramp-tip lever / the true "
                                                                   "one, -")
    delay_s: Finite = Field(0.0, ge=0, le=2, description="measurement delay, s (whole controller periods)")


class ControllerConfig(Strict):
    """The active drive's controller: a PI on the reel speed with feedforward of the
    measured vessel motion."""

    rate_hz: Finite = Field(50.0, ge=5, le=1000, description="controller rate, Hz")
    bandwidth_rad_s: Finite = Field(2.0, gt=0, le=50, description="speed-loop crossover, rad/s")
    integral_ratio: Finite = Field(4.0, ge=0.1, le=1000, description="crossover / integral corner, -")
    payout_gain: Finite = Field(0.5, ge=0, le=10, description="pay-out position error -> speed reference, 1/s")
    min_speed_ratio: Finite = Field(0.15, ge=0, le=1, description="lowest reference / nominal speed (friction "
                                                                  "brake), -")
    knowledge: KnowledgeConfig = Field(KnowledgeConfig(), description="what the controller gets wrong")

    @model_validator(mode="after")
    def _delay_whole_periods(self):
        n = self.knowledge.delay_s * self.rate_hz
        if abs(n - round(n)) > 1e-6:
            raise ValueError(f"knowledge.delay_s: {self.knowledge.delay_s} s is not a whole number "
                             f"of controller periods (rate_hz = {self.rate_hz})")
        return self


class SweepConfig(Strict):
    """The seas of ``ocp sweep`` (Fig. 10.38): every amplitude with every period."""

    amplitudes_deg: list[SwayAmplitude] = Field([1.0, 2.0, 3.0, 4.0], min_length=2,
                                                       description="swaying amplitudes, each in (0, 15], deg")
    periods_s: list[SwayPeriod] = Field([6.0, 8.0, 10.0, 12.0], min_length=2,
                                                  description="swaying periods, each in [2, 30], s")

    @model_validator(mode="after")
    def _ranges(self):
        if any(not 0 < a <= 15 for a in self.amplitudes_deg):
            raise ValueError("amplitudes_deg: each must be in (0, 15]")
        if any(not 2 <= p <= 30 for p in self.periods_s):
            raise ValueError("periods_s: each must be in [2, 30]")
        return self


class ContinuationConfig(Strict):
    """The optimal drive by continuation in the power limit: solved first with the limit
    times each factor (in order, each from the previous solution, the file's Hessian), then
    with the file's limit and ``final_hessian``. For seas where the power limit binds."""

    power_factors: list[PowerFactor] = Field(min_length=1,
                                                        description="power limit factors, each > 1, decreasing, -")
    final_hessian: Literal["exact", "gauss-newton"] = Field(
        "exact", description="Hessian of the last solve, with the file's power limit")

    @model_validator(mode="after")
    def _factors(self):
        f = self.power_factors
        if any(v <= 1 for v in f) or any(a <= b for a, b in zip(f, f[1:])):
            raise ValueError("power_factors: each must be > 1, in decreasing order")
        return self


class ReelIpoptConfig(IpoptConfig):
    """The optimal drive's IPOPT settings; the defaults are the benchmark's (a file's
    ``ipopt:`` block that names only some keys keeps these for the rest)."""

    tol: Finite = Field(1e-6, ge=1e-14, lt=1, description="IPOPT's convergence tolerance (tol), -")
    max_iter: Count = Field(200, ge=1, le=100_000, description="iteration limit, -")
    hessian: Literal["exact", "gauss-newton"] = Field(
        "gauss-newton", description="gauss-newton: 2 J^T J of the least-squares objective; exact: the "
                                    "Lagrangian's Hessian")


class ReelSolverConfig(Strict):
    """What ``ocp solve`` runs: the closed loops, and optionally the optimal drive."""

    method: Literal["pid", "ipopt"] = Field("pid", description="pid: closed loops only; ipopt: also the optimal drive")
    threads: Count = Field(2, ge=1, le=64, description="threads evaluating the optimal drive's shooting intervals, -")
    jit: StrictBool = Field(False, description="compile the optimal drive's interval derivatives with the C compiler "
                                               "(cached on disk: only a model's first run compiles)")
    ipopt: ReelIpoptConfig = Field(ReelIpoptConfig(), description="IPOPT's options for the optimal drive")
    continuation: ContinuationConfig | None = Field(
        None, description="the optimal drive by continuation in the power limit; null: one solve with the file's "
                          "limits")
    contact_smoothing_m: Finite | None = Field(None, gt=0, le=0.5, description=(
        "seabed contact smoothing of the optimal drive's model, m (the drive found on the smoothed model is "
        "replayed on the plant); null: the plant's own contact (1 mm)"))


class ReelLayProblem(ProblemBase):
    """A problem file with ``device: reel_lay`` (section 10.4)."""

    device: Literal["reel_lay"] = Field(description="the device: reel_lay")
    horizon_s: Finite = Field(50.0, gt=0, le=600, description="simulated time, s")
    interval_s: Finite = Field(0.1, ge=0.001, le=10, description="length of one shooting interval of the optimal "
                                                                 "drive, s")
    steps_per_interval: Count = Field(4, ge=1, le=100, description="RK4 steps per interval (optimal drive), -")
    vessel: VesselConfig | None = Field(None, description="not used by reel_lay, must be absent or null: the "
                                                          "vessel's motion is vessel_swaying")
    pipe: PipeConfig = Field(PipeConfig(), description="the steel pipe")
    seabed: SeabedConfig = Field(SeabedConfig(), description="the seabed")
    pipeline: PipelineLayConfig = Field(PipelineLayConfig(), description="the nominal lay configuration")
    reel: ReelConfig = Field(ReelConfig(), description="the reel and its brake")
    ramp_tip: RampTipConfig = Field(RampTipConfig(), description="the ramp tip's position on the vessel")
    vessel_swaying: SwayingConfig = Field(SwayingConfig(), description="the vessel's swaying (its only motion)")
    drive: ReelDriveConfig = Field(ReelDriveConfig(), description="the reel's electric drive")
    controller: ControllerConfig = Field(ControllerConfig(), description="the active drive's controller")
    sweep: SweepConfig = Field(SweepConfig(), description="the seas of ocp sweep")
    solver: ReelSolverConfig = Field(ReelSolverConfig(), description="the solver")
    operability: OperabilityConfig | None = Field(
        None, description="the sea states, controllers (passive, active) and criteria of ocp operability; "
                          "null: none")

    @model_validator(mode="after")
    def _operability(self):
        check_operability(self.operability, CONTROLLERS, STATISTICS)
        return self

    @model_validator(mode="after")
    def _optimal_grid(self):
        if self.solver.method == "ipopt":
            check_optimal_grid(self)
        return self

    @model_validator(mode="after")
    def _no_vessel(self):
        if self.vessel is not None:
            raise ValueError("vessel: not used by reel_lay; the vessel's motion is vessel_swaying")
        if self.pipeline.tip_depth >= self.seabed.depth:
            raise ValueError("pipeline.tip_depth: the ramp tip must be above the seabed")
        return self


def check_optimal_grid(cfg):
    """The optimal drive starts from the closed loop sampled per shooting interval: the
    intervals must divide the loop's controller periods (ValueError naming the keys)."""
    periods = round(cfg.horizon_s * cfg.controller.rate_hz)
    if periods % cfg.intervals:
        raise ValueError(f"interval_s: the {cfg.intervals} shooting intervals of {cfg.interval_s:g} s must divide "
                         f"the closed loop's {periods} controller periods (horizon_s x controller.rate_hz) for "
                         "solver.method ipopt")
