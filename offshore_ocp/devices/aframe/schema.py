"""Schema of A-frame problem files (section 10.2)."""
from typing import Literal

from pydantic import Field, StrictBool, model_validator

from ...schema.closed_loop import ClosedLoopBase, MpcConfig
from ...schema.common import (
    BoxSectionConfig,
    Elevation,
    HangingPoint,
    HarmonicDriveConfig,
    MaterialConfig,
    OcpSolverConfig,
    ProblemBase,
    SplineDriveConfig,
    Strict,
    Vec3,
)
from ...schema.numbers import Count, Finite
from ...schema.operability import OperabilityConfig, check_closed_loop_duration, check_operability


class RopeConfig(Strict):
    """The hoist rope from the drum over the pulley to the load: a linear spring-damper
    c_R = EA / l, l the unstretched length paid out."""

    EA: Finite = Field(5.0265e8, ge=1e5, le=1e11, description="rope axial stiffness EA, N")
    damping: Finite = Field(1.557e4, ge=0, le=1e8, description="rope damping d_R, N s/m")


class LoadConfig(Strict):
    """The load hanging from the rope."""

    mass: Finite = Field(1.0e5, gt=0, le=1e7, description="load mass, kg")
    start: HangingPoint = Field((5.0, 0.0, -300.0), description="load position at t = 0 (at rest, static "
                                                                "equilibrium), m")


class AFrameConfig(Strict):
    """The simplified A-frame (10.2): a rigid frame with the pulley, the drum on the deck,
    the rope and the load. Frame: x aft, z up, z = 0 at the water line."""

    pulley: Vec3 = Field((5.0, 0.0, 13.0), description="pulley centre S, ship frame at rest, m")
    drum_centre: Vec3 = Field((-12.0, 0.0, 4.0), description="drum centre H, ship frame at rest, m")
    drum_radius: Finite = Field(1.0, ge=0.05, le=10, description="drum radius r_H, m")
    rope: RopeConfig = Field(RopeConfig(), description="the hoist rope")
    load: LoadConfig = Field(LoadConfig(), description="the load")

    @model_validator(mode="after")
    def _load_below_pulley(self):
        if self.load.start[2] >= self.pulley[2]:
            raise ValueError("load.start must hang below the pulley")
        return self


class FullAFrameConfig(Strict):
    """The RFEM A-frame (10.15)-(10.36) on which optimised drive functions are verified.

    The frame is one beam A_L -> leg top L -> leg top R -> A_R; the pulley sits at the
    middle of the top beam (it must be aframe.pulley)."""

    hinge_left: Vec3 = Field((0.0, -4.0, 3.0), description="deck hinge A_L of the left leg, m")
    hinge_right: Vec3 = Field((0.0, 4.0, 3.0), description="deck hinge A_R of the right leg, m")
    leg_top_left: Vec3 = Field((5.0, -4.0, 13.0), description="top of the left leg, m")
    leg_top_right: Vec3 = Field((5.0, 4.0, 13.0), description="top of the right leg, m")
    servo_deck_left: Vec3 = Field((-6.0, -4.0, 3.0), description="servomotor S_L, deck end, m")
    servo_deck_right: Vec3 = Field((-6.0, 4.0, 3.0), description="servomotor S_R, deck end, m")
    servo_leg_left: Vec3 = Field((2.5, -4.0, 8.0), description="servomotor S_L, leg end (on the leg's centreline), m")
    servo_leg_right: Vec3 = Field((2.5, 4.0, 8.0), description="servomotor S_R, leg end (on the leg's centreline), m")
    section: BoxSectionConfig = Field(BoxSectionConfig(width=0.8, height=0.8, wall=0.02),
                                      description="the frame's steel box section")
    material: MaterialConfig = Field(MaterialConfig(), description="the frame's material")
    elements_per_beam: Count = Field(10, ge=1, le=200, description="spring-damping elements per straight beam "
                                                                   "(3 beams), -")
    time_step_s: Finite = Field(0.005, ge=1e-4, le=0.1, description="Newmark time step, s")
    drift_control: Literal["projection", "baumgarte", "none"] = Field(
        "projection", description="how the constraints' drift is held: projection, baumgarte or none")
    baumgarte_rate: Finite = Field(20.0, ge=0.01, le=1000, description="Baumgarte stabilisation rate (drift_control: "
                                                                       "baumgarte), 1/s")

    @model_validator(mode="after")
    def _a_frame_that_stands(self):
        """Beams and servomotors of a length, the hinges apart, the frame a plane, each
        servomotor's leg end on its leg: otherwise the frame's constraints are singular."""
        check_frame_geometry(self)
        return self


#: points closer than this are one point for the frame's geometry, m
SAME_POINT_M = 1e-3


def _distance(a, b):
    return sum((x - y) ** 2 for x, y in zip(a, b)) ** 0.5


def _off_segment(point, start, end):
    """Distance of ``point`` from the segment start-end."""
    d = [e - s for s, e in zip(start, end)]
    w = [p - s for s, p in zip(start, point)]
    t = max(0.0, min(1.0, sum(a * b for a, b in zip(w, d)) / sum(a * a for a in d)))
    return _distance(point, [s + t * a for s, a in zip(start, d)])


def check_frame_geometry(fm):
    """ValueError naming the keys of a frame that cannot stand (see FullAFrameConfig)."""
    pairs = [("hinge_left", "hinge_right", "the two deck hinges at one point"),
             ("hinge_left", "leg_top_left", "the left leg has no length"),
             ("hinge_right", "leg_top_right", "the right leg has no length"),
             ("leg_top_left", "leg_top_right", "the top beam has no length"),
             ("servo_deck_left", "servo_leg_left", "the left servomotor has no length"),
             ("servo_deck_right", "servo_leg_right", "the right servomotor has no length")]
    for a, b, what in pairs:
        gap = _distance(getattr(fm, a), getattr(fm, b))
        if gap < SAME_POINT_M:
            raise ValueError(f"{a} and {b}: {what} ({gap:.3g} m apart; at least {SAME_POINT_M * 1e3:g} mm)")
    leg = [t - h for h, t in zip(fm.hinge_left, fm.leg_top_left)]
    top = [r - left for left, r in zip(fm.leg_top_left, fm.leg_top_right)]
    normal = [leg[1] * top[2] - leg[2] * top[1], leg[2] * top[0] - leg[0] * top[2], leg[0] * top[1] - leg[1] * top[0]]
    if _distance(normal, (0, 0, 0)) < SAME_POINT_M * _distance(leg, (0, 0, 0)) * _distance(top, (0, 0, 0)):
        raise ValueError("hinge_left, leg_top_left and leg_top_right: on one line; the frame spans no plane")
    for side in ("left", "right"):
        end = getattr(fm, f"servo_leg_{side}")
        off = _off_segment(end, getattr(fm, f"hinge_{side}"), getattr(fm, f"leg_top_{side}"))
        if off > 1e-6:
            raise ValueError(f"servo_leg_{side}: {list(end)} is not on the {side} leg's centreline "
                             f"(hinge_{side} to leg_top_{side}; {off:.3g} m off)")


class LimitsConfig(Strict):
    """Drive limits; null switches a limit off."""

    drum_starts_at_rest: StrictBool = Field(True, description="drum speed 0 at t = 0; false leaves it free")
    rope_speed: Finite | None = Field(2.0, gt=0, le=20, description="bound on the rope speed |r_H phi_H'|, m/s; "
                                                                    "null: none")
    rope_acceleration: Finite | None = Field(1.0, gt=0, le=50, description="bound on the rope acceleration |r_H "
                                                                           "phi_H''|, m/s^2; null: none")
    min_rope_tension: Finite | None = Field(0.0, ge=0, le=1e8, description="lower bound on the rope tension c Delta + "
                                                                           "d Delta' (the slack-rope constraint), N; "
                                                                           "null: none")


class ObjectiveConfig(Strict):
    """What the optimal drive minimises: the load's depth error h (10.37)."""

    kind: Literal["omega1", "omega2"] = Field(
        "omega1", description="omega1: integral of the squared depth error (10.37.1); omega2: its peak (10.37.2)")
    omega1_weight_in_omega2: Finite = Field(
        1.0, ge=0, le=1e6, description="weight of Omega1 added to Omega2 (Omega2 alone is degenerate), 1/(m s)")
    drive_acceleration_weight: Finite = Field(0.0, ge=0, le=1e6, description="weight w of w int (r_H phi'')^2 dt "
                                                                             "added to the objective, s^3")


class DriveFunctionConfig(Strict):
    """How the drum angle is represented: piecewise-constant acceleration (multiple
    shooting default), a cubic spline of the angle (10.38.1), or pseudo-harmonic (10.38.2)."""

    kind: Literal["piecewise_constant", "spline", "harmonic"] = Field(
        "piecewise_constant", description="piecewise_constant (drum acceleration per interval), spline (10.38.1) "
                                          "or harmonic (10.38.2)")
    spline: SplineDriveConfig = Field(SplineDriveConfig(), description="the spline drive (kind: spline)")
    harmonic: HarmonicDriveConfig = Field(HarmonicDriveConfig(), description="the harmonic drive (kind: harmonic)")


class NelderMeadConfig(Strict):
    """The document's method: Nelder-Mead over a spline or harmonic drive's parameters."""

    drive: Literal["spline", "harmonic"] = Field(
        "harmonic", description="drive Nelder-Mead optimises when drive.kind is piecewise_constant")
    spline: SplineDriveConfig = Field(SplineDriveConfig(nodes=13), description="its spline drive")
    harmonic: HarmonicDriveConfig = Field(HarmonicDriveConfig(), description="its harmonic drive")
    max_evaluations: Count = Field(20000, ge=10, le=1_000_000, description="cap on objective evaluations, -")
    penalty: Finite = Field(1e3, gt=0, le=1e9, description="penalty weight on bound violations, times the idle "
                                                           "objective, -")


class SolverConfig(OcpSolverConfig):
    """How ``ocp solve`` solves the A-frame's optimal control problem."""

    method: Literal["ipopt", "sqp", "nelder-mead"] = Field(
        "ipopt", description="ipopt or sqp (multiple shooting; sqp: CasADi's sqpmethod with qrqp), "
                             "or nelder-mead (the document's method)")
    nelder_mead: NelderMeadConfig = Field(NelderMeadConfig(), description="Nelder-Mead's options")


class AFrameMpcWeightsConfig(Strict):
    """Stage cost: sum of (value / scale)^2 at every node; a scale is what one unit of cost is worth."""

    load_depth_m: Finite = Field(0.01, ge=1e-4, le=1e4, description="load depth error scale, m")
    rope_paid_out_m: Finite = Field(1.0, ge=1e-4, le=1e4, description="rope paid out (drum angle x radius) scale, m")
    rope_acceleration_m_s2: Finite = Field(20.0, ge=1e-4, le=1e4, description="rope acceleration scale, m/s^2")


class AFrameMpcConfig(MpcConfig):
    """The A-frame's MPC: the shared options and its stage cost's weights."""

    weights: AFrameMpcWeightsConfig = Field(AFrameMpcWeightsConfig(), description="the stage cost's scales")


class PidConfig(Strict):
    """Feedforward of the pulley's motion + PID on the load depth + inner speed loop."""

    kp: Finite = Field(0.02, ge=0, le=100, description="proportional gain: rope speed per depth error, 1/s")
    ki: Finite = Field(0.0, ge=0, le=100, description="integral gain: rope speed per integrated depth error, 1/s^2")
    kd: Finite = Field(0.0, ge=0, le=100, description="derivative gain: rope speed per depth error rate, -")
    speed_gain: Finite = Field(10.0, gt=0, le=1000, description="inner speed loop: drum acceleration per speed error, "
                                                                "1/s")


class ClosedLoopConfig(ClosedLoopBase):
    """``ocp simulate``: a controller in closed loop with a mismatched plant in the file's sea."""

    mpc: AFrameMpcConfig = Field(AFrameMpcConfig(), description="the model predictive controller")
    pid: PidConfig = Field(PidConfig(), description="the feedforward + PID controller (--controller pid)")


def rope_limits_given(limits):
    """Every operability case runs the drum in closed loop: it needs the drive's limits."""
    for key in ("rope_speed", "rope_acceleration"):
        if getattr(limits, key) is None:
            raise ValueError(f"limits.{key}: ocp operability needs the drive limit (null switches it off)")


class AFrameProblem(ProblemBase):
    """A problem file with ``device: aframe`` (section 10.2)."""

    device: Literal["aframe"] = Field(description="the device: aframe")
    target_depth: Elevation = Field(-300.0, description="target load depth h of (10.37) (z up, 0 at the water line), m")
    aframe: AFrameConfig = Field(AFrameConfig(), description="the simplified A-frame, rope and load")
    limits: LimitsConfig = Field(LimitsConfig(), description="the drive limits")
    objective: ObjectiveConfig = Field(ObjectiveConfig(), description="the objective")
    drive: DriveFunctionConfig = Field(DriveFunctionConfig(), description="the drum drive's representation")
    solver: SolverConfig = Field(SolverConfig(), description="the solver")
    full_model: FullAFrameConfig | None = Field(
        None, description="the RFEM frame that ocp verify replays the drive on; null: none (ocp verify needs it)")
    closed_loop: ClosedLoopConfig = Field(ClosedLoopConfig(), description="the closed loop of ocp simulate")
    operability: OperabilityConfig | None = Field(
        None, description="the sea states, controllers and criteria of ocp operability; null: none")

    @model_validator(mode="after")
    def _operability(self):
        from .operability_names import CONTROLLERS, STATISTICS
        check_operability(self.operability, CONTROLLERS, STATISTICS)
        check_closed_loop_duration(self.operability, self.closed_loop)
        if self.operability is not None:
            rope_limits_given(self.limits)
        return self

    @model_validator(mode="after")
    def _pulley_on_top_beam(self):
        fm = self.full_model
        if fm is not None:
            middle = [(a + b) / 2 for a, b in zip(fm.leg_top_left, fm.leg_top_right)]
            if max(abs(m - p) for m, p in zip(middle, self.aframe.pulley)) > 1e-6:
                raise ValueError(f"full_model: the top beam's middle {middle} must be aframe.pulley "
                                 f"{list(self.aframe.pulley)}")
        return self
