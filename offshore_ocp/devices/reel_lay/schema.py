"""Schema of reel-lay problem files (section 10.4): pipe, reel, drive limits, controller."""
from typing import Literal

from pydantic import Field, model_validator

from ...schema.common import IpoptConfig, ProblemBase, Strict, VesselConfig


class PipeConfig(Strict):
    """Steel pipe (default 12.75 in x 19.1 mm: EA 3.79e9 N, 147 kg/m, 580 N/m submerged)."""

    outer_diameter: float = Field(0.3239, gt=0, le=2, description="m")
    wall: float = Field(0.0191, gt=0, description="m")
    youngs_modulus: float = Field(2.07e11, gt=0, description="Pa")
    steel_density: float = Field(7850.0, gt=0, description="kg/m^3")
    extra_mass_per_length: float = Field(0.0, ge=0, description="coating / contents, kg/m")
    added_mass_coefficient: float = Field(1.0, ge=0, description="Ca, normal direction")
    drag_normal: float = Field(1.0, ge=0, description="Cd_n")
    drag_tangential: float = Field(0.015, ge=0, description="Cd_t")
    damping_ratio: float = Field(0.05, ge=0, lt=1, description="axial Kelvin-Voigt damping per segment")

    @model_validator(mode="after")
    def _wall_fits(self):
        if 2 * self.wall >= self.outer_diameter:
            raise ValueError("wall: thicker than half the outer diameter")
        return self


class SeabedConfig(Strict):
    depth: float = Field(300.0, gt=10, le=4000, description="water depth, m")
    stiffness: float = Field(2.0e5, gt=0, description="N/m per m of pipe")
    damping: float = Field(2.0e4, ge=0, description="N s/m per m of pipe, vertical")
    friction: float = Field(0.0, ge=0, description="linear horizontal friction, N s/m per m")


class PipelineConfig(Strict):
    segments: int = Field(10, ge=4, le=200, description="N lumped-mass segments")
    top_tension_kN: float = Field(1300.0, gt=0, description="nominal top tension, kN")
    lying_length: float = Field(200.0, ge=0, description="pipe on the seabed up to the anchor, m")
    tip_depth: float = Field(3.0, ge=0, description="ramp tip below the still-water level, m")


class ReelConfig(Strict):
    radius: float = Field(8.0, gt=0, description="winding radius r_R, m")
    inertia: float = Field(3.0e7, gt=0, description="J incl. the wound pipe, kg m^2")
    lay_speed_m_per_h: float = Field(2000.0, gt=0, le=20000)
    brake: Literal["constant", "friction"] = Field("constant", description="constant moment, or a friction brake")
    brake_slip_speed: float = Field(0.005, gt=0, description="friction brake's slip speed, rad/s")


class RampTipConfig(Strict):
    aft: float = Field(30.0, description="tip aft of the vessel's rotation centre, m")
    above: float = Field(15.0, description="tip above the rotation centre, m")


class SwayingConfig(Strict):
    """psi = A sin(2 pi t / T), ramped in over ramp_s."""

    amplitude_deg: float = Field(4.0, ge=0, le=15)
    period_s: float = Field(8.0, ge=2, le=30)
    ramp_s: float = Field(10.0, ge=0, description="wave ramped in over this time, s")


class DriveConfig(Strict):
    power_kW: float = Field(670.0, gt=0, description="electric drive's power limit, kW")
    force_kN: float = Field(2000.0, gt=0, description="force through the drive structure, kN")
    reading: Literal["brake+drive", "all-electric"] = "brake+drive"


class KnowledgeConfig(Strict):
    """What the controller gets wrong (1.0 / 0.0: it knows exactly)."""

    inertia_factor: float = Field(1.0, gt=0.2, lt=5)
    geometry_factor: float = Field(1.0, gt=0.2, lt=5)
    delay_s: float = Field(0.0, ge=0, le=2, description="measurement delay, s (whole controller periods)")


class ControllerConfig(Strict):
    rate_hz: float = Field(50.0, ge=5, le=1000)
    bandwidth_rad_s: float = Field(2.0, gt=0, le=50, description="speed-loop crossover")
    integral_ratio: float = Field(4.0, gt=0, description="crossover / integral corner")
    payout_gain: float = Field(0.5, ge=0, le=10, description="pay-out position error -> speed reference, 1/s")
    min_speed_ratio: float = Field(0.15, ge=0, le=1, description="lowest reference / nominal speed (friction brake)")
    knowledge: KnowledgeConfig = KnowledgeConfig()

    @model_validator(mode="after")
    def _delay_whole_periods(self):
        n = self.knowledge.delay_s * self.rate_hz
        if abs(n - round(n)) > 1e-6:
            raise ValueError(f"knowledge.delay_s: {self.knowledge.delay_s} s is not a whole number "
                             f"of controller periods (rate_hz = {self.rate_hz})")
        return self


class SweepConfig(Strict):
    amplitudes_deg: list[float] = Field([1.0, 2.0, 3.0, 4.0], min_length=2)
    periods_s: list[float] = Field([6.0, 8.0, 10.0, 12.0], min_length=2)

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

    power_factors: list[float] = Field(min_length=1, description="each > 1, decreasing")
    final_hessian: Literal["exact", "gauss-newton"] = "exact"

    @model_validator(mode="after")
    def _factors(self):
        f = self.power_factors
        if any(v <= 1 for v in f) or any(a <= b for a, b in zip(f, f[1:])):
            raise ValueError("power_factors: each must be > 1, in decreasing order")
        return self


class ReelIpoptConfig(IpoptConfig):
    """The optimal drive's IPOPT settings; the defaults are the benchmark's (a file's
    ``ipopt:`` block that names only some keys keeps these for the rest)."""

    tol: float = Field(1e-6, gt=0)
    max_iter: int = Field(200, ge=1)
    hessian: Literal["exact", "gauss-newton"] = Field(
        "gauss-newton", description="the objective is least squares; exact: about 230 s on the reference sea")


class ReelSolverConfig(Strict):
    method: Literal["pid", "ipopt"] = Field("pid", description="pid: closed loops only; ipopt: also the optimal drive")
    threads: int = Field(2, ge=1, le=64)
    jit: bool = False
    ipopt: ReelIpoptConfig = ReelIpoptConfig()
    continuation: ContinuationConfig | None = Field(None, description="null: one solve with the file's limits")
    contact_smoothing_m: float | None = Field(None, gt=0, le=0.5, description=(
        "seabed contact smoothing of the optimal drive's model, m; null: the plant's own "
        "(1 mm). Otherwise the drive is found on the smoothed model and replayed on the plant"))


class ReelLayProblem(ProblemBase):
    """A problem file with ``device: reel_lay`` (section 10.4)."""

    device: Literal["reel_lay"]
    horizon_s: float = Field(50.0, gt=0, le=600, description="simulated time, s")
    interval_s: float = Field(0.1, gt=0, description="optimal drive: one shooting interval, s")
    steps_per_interval: int = Field(4, ge=1, le=100, description="RK4 steps per interval (optimal drive)")
    vessel: VesselConfig | None = Field(None, description="not used: see vessel_swaying")
    pipe: PipeConfig = PipeConfig()
    seabed: SeabedConfig = SeabedConfig()
    pipeline: PipelineConfig = PipelineConfig()
    reel: ReelConfig = ReelConfig()
    ramp_tip: RampTipConfig = RampTipConfig()
    vessel_swaying: SwayingConfig = SwayingConfig()
    drive: DriveConfig = DriveConfig()
    controller: ControllerConfig = ControllerConfig()
    sweep: SweepConfig = SweepConfig()
    solver: ReelSolverConfig = ReelSolverConfig()

    @model_validator(mode="after")
    def _no_vessel(self):
        if self.vessel is not None:
            raise ValueError("vessel: not used by reel_lay; the vessel's motion is vessel_swaying")
        if self.pipeline.tip_depth >= self.seabed.depth:
            raise ValueError("pipeline.tip_depth: the ramp tip must be above the seabed")
        return self
