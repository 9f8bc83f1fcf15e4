"""Schema of A-frame problem files (section 10.2)."""
from typing import Literal

from pydantic import Field, model_validator

from ...schema.closed_loop import ClosedLoopBase, MpcConfig
from ...schema.common import (
    BoxSectionConfig,
    HarmonicConfig,
    IpoptConfig,
    MaterialConfig,
    ProblemBase,
    SplineConfig,
    Strict,
    Vec3,
)


class RopeConfig(Strict):
    EA: float = Field(5.0265e8, gt=0, description="axial stiffness E*A, N")
    damping: float = Field(1.557e4, ge=0, description="rope damping d_R, N s/m")


class LoadConfig(Strict):
    mass: float = Field(1.0e5, gt=0, description="kg")
    start: Vec3 = Field((5.0, 0.0, -300.0), description="load position at t = 0 (static equilibrium), m")


class AFrameConfig(Strict):
    pulley: Vec3 = Field((5.0, 0.0, 13.0), description="pulley centre S, ship frame at rest, m")
    drum_centre: Vec3 = Field((-12.0, 0.0, 4.0), description="drum centre H, m")
    drum_radius: float = Field(1.0, gt=0, description="m")
    rope: RopeConfig = RopeConfig()
    load: LoadConfig = LoadConfig()

    @model_validator(mode="after")
    def _load_below_pulley(self):
        if self.load.start[2] >= self.pulley[2]:
            raise ValueError("load.start must hang below the pulley")
        return self


class FullAFrameConfig(Strict):
    """The RFEM A-frame (10.15)-(10.36) on which optimised drives are verified.

    The frame is one beam A_L -> leg top L -> leg top R -> A_R; the pulley sits at the
    middle of the top beam (it must be aframe.pulley)."""

    hinge_left: Vec3 = Field((0.0, -4.0, 3.0), description="A_L on the deck, m")
    hinge_right: Vec3 = Field((0.0, 4.0, 3.0), description="A_R, m")
    leg_top_left: Vec3 = Field((5.0, -4.0, 13.0), description="m")
    leg_top_right: Vec3 = Field((5.0, 4.0, 13.0), description="m")
    servo_deck_left: Vec3 = Field((-6.0, -4.0, 3.0), description="servomotor S_L deck end, m")
    servo_deck_right: Vec3 = Field((-6.0, 4.0, 3.0), description="m")
    servo_leg_left: Vec3 = Field((2.5, -4.0, 8.0), description="servomotor S_L leg end, m")
    servo_leg_right: Vec3 = Field((2.5, 4.0, 8.0), description="m")
    section: BoxSectionConfig = BoxSectionConfig(width=0.8, height=0.8, wall=0.02)
    material: MaterialConfig = MaterialConfig()
    elements_per_beam: int = Field(10, ge=1, le=200, description="spring-damping elements per straight beam")
    time_step_s: float = Field(0.005, gt=0, le=0.1, description="Newmark step, s")
    drift_control: Literal["projection", "baumgarte", "none"] = "projection"
    baumgarte_rate: float = Field(20.0, gt=0, description="1/s, for drift_control: baumgarte")


class LimitsConfig(Strict):
    """Drive limits; null switches a limit off."""

    drum_starts_at_rest: bool = Field(True, description="drum speed 0 at t = 0; false leaves it free")
    rope_speed: float | None = Field(2.0, gt=0, description="|r_H phi_H'| bound, m/s")
    rope_acceleration: float | None = Field(1.0, gt=0, description="|r_H phi_H''| bound, m/s^2")
    min_rope_tension: float | None = Field(0.0, ge=0, description="lower bound on c Delta + d Delta', N")


class ObjectiveConfig(Strict):
    kind: Literal["omega1", "omega2"] = "omega1"
    omega1_weight_in_omega2: float = Field(
        1.0, ge=0, description="weight (1/(m s)) of Omega1 added to Omega2; Omega2 alone is degenerate")
    drive_acceleration_weight: float = Field(0.0, ge=0, description="weight of int (r_H phi'')^2 dt, s^3")


class DriveConfig(Strict):
    """How the drum angle is represented: piecewise-constant acceleration (multiple
    shooting default), a cubic spline of the angle (10.38.1), or pseudo-harmonic (10.38.2)."""

    kind: Literal["piecewise_constant", "spline", "harmonic"] = "piecewise_constant"
    spline: SplineConfig = SplineConfig()
    harmonic: HarmonicConfig = HarmonicConfig()


class NelderMeadConfig(Strict):
    drive: Literal["spline", "harmonic"] = Field("harmonic", description="drive used when the drive.kind is piecewise_constant")
    spline: SplineConfig = SplineConfig(nodes=13)
    harmonic: HarmonicConfig = HarmonicConfig()
    max_evaluations: int = Field(20000, ge=10)
    penalty: float = Field(1e3, gt=0, description="penalty weight on bound violations, times the idle objective")


class SolverConfig(Strict):
    method: Literal["ipopt", "sqpmethod", "nelder-mead"] = "ipopt"
    threads: int = Field(2, ge=1, le=64, description="threads evaluating the shooting intervals")
    jit: bool = Field(False, description="compile the interval function with the C compiler")
    ipopt: IpoptConfig = IpoptConfig()
    nelder_mead: NelderMeadConfig = NelderMeadConfig()


class AFrameMpcWeightsConfig(Strict):
    """Stage cost: sum of (value / scale)^2 at every node; a scale is what one unit of cost is worth."""

    load_depth_m: float = Field(0.01, gt=0, description="load depth error scale, m")
    rope_paid_out_m: float = Field(1.0, gt=0, description="rope paid out (drum angle x radius) scale, m")
    rope_acceleration_m_s2: float = Field(20.0, gt=0, description="rope acceleration scale, m/s^2")


class AFrameMpcConfig(MpcConfig):
    weights: AFrameMpcWeightsConfig = AFrameMpcWeightsConfig()


class PidConfig(Strict):
    """Feedforward of the pulley's motion + PID on the load depth + inner speed loop."""

    kp: float = Field(0.02, ge=0, description="rope speed per depth error, 1/s")
    ki: float = Field(0.0, ge=0, description="1/s^2")
    kd: float = Field(0.0, ge=0, description="-")
    speed_gain: float = Field(10.0, gt=0, description="drum acceleration per speed error, 1/s")


class ClosedLoopConfig(ClosedLoopBase):
    """``ocp simulate``: a controller in closed loop with a mismatched plant in the file's sea."""

    mpc: AFrameMpcConfig = AFrameMpcConfig()
    pid: PidConfig = PidConfig()


class AFrameProblem(ProblemBase):
    """A problem file with ``device: aframe`` (section 10.2)."""

    device: Literal["aframe"]
    target_depth: float = Field(-300.0, description="h of (10.37), m (z up, 0 at the water line)")
    aframe: AFrameConfig = AFrameConfig()
    limits: LimitsConfig = LimitsConfig()
    objective: ObjectiveConfig = ObjectiveConfig()
    drive: DriveConfig = DriveConfig()
    solver: SolverConfig = SolverConfig()
    full_model: FullAFrameConfig | None = None
    closed_loop: ClosedLoopConfig = ClosedLoopConfig()

    @model_validator(mode="after")
    def _pulley_on_top_beam(self):
        fm = self.full_model
        if fm is not None:
            middle = [(a + b) / 2 for a, b in zip(fm.leg_top_left, fm.leg_top_right)]
            if max(abs(m - p) for m, p in zip(middle, self.aframe.pulley)) > 1e-6:
                raise ValueError(f"full_model: the top beam's middle {middle} must be aframe.pulley "
                                 f"{list(self.aframe.pulley)}")
        return self
