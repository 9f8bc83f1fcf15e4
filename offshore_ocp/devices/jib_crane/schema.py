"""Schema of jib-crane problem files (section 10.3: crane with the auxiliary system)."""
import math
from typing import Literal

from pydantic import Field, StrictBool, model_validator

from ...schema.closed_loop import ClosedLoopBase, MpcConfig, MultistepConfig
from ...schema.common import (
    BoxSectionConfig,
    Elevation,
    MaterialConfig,
    OcpSolverConfig,
    ProblemBase,
    Strict,
    Vec3,
)
from ...schema.numbers import Count, Finite
from ...schema.operability import OperabilityConfig, check_closed_loop_duration, check_operability


class JibRopeConfig(Strict):
    """The hoist rope from the drum over the jib tip G and along the auxiliary element."""

    EA: Finite = Field(1.0e8, ge=1e5, le=1e11, description="hoist rope axial stiffness EA, N")
    damping_ratio: Finite = Field(0.05, ge=0, lt=1, description="damping ratio of the rope-load axial mode, "
                                                                "of critical, -")


class JibLoadConfig(Strict):
    """The load on the hoist rope."""

    mass: Finite = Field(1.0e4, ge=10, le=1e7, description="load mass, kg")
    depth: Elevation = Field(-20.0, description="z of the load at rest at t = 0 (z up), m")


class JibCraneConfig(Strict):
    """The crane of section 10.3: a rigid jib on a pedestal, the auxiliary element hung
    from its tip, the drum, the rope and the load."""

    jib_length: Finite = Field(14.0, ge=1, le=200, description="jib length d of (10.52), m")
    luffing_angle_deg: Finite = Field(50.0, gt=-90, lt=90, description="luffing angle psi, deg")
    slewing_angle_deg: Finite = Field(0.0, ge=-360, le=360, description="slewing angle phi, deg")
    pedestal: Vec3 = Field((0.0, 0.0, 1.025), description="jib foot in deck axes, m")
    element_length: Finite = Field(5.0, ge=0.1, le=100, description="length L_D of the auxiliary element, m")
    drum_radius: Finite = Field(0.5, ge=0.05, le=10, description="drum radius r_B, m")
    rope: JibRopeConfig = Field(JibRopeConfig(), description="the hoist rope")
    load: JibLoadConfig = Field(JibLoadConfig(), description="the load")
    drag: Finite = Field(1.6e4, ge=0, le=1e8, description="horizontal linear drag on the load (our reading of the "
                                                          "document's F, T), N s/m")


class JibLimitsConfig(Strict):
    """Drive limits for multiple shooting; null switches one off."""

    drives_start_at_rest: StrictBool = Field(False, description="drive rates 0 at t = 0; false: free (stabilisation "
                                                                "already running)")
    rope_speed: Finite | None = Field(2.5, gt=0, le=20, description="bound on the rope speed |r_B alpha'|, m/s; "
                                                                    "null: none")
    rope_acceleration: Finite | None = Field(2.5, gt=0, le=50, description="bound on the rope acceleration "
                                                                           "|r_B alpha''|, m/s^2; null: none")
    element_angle_deg: Finite | None = Field(30.0, gt=0, lt=90, description="bound on the element's tilts |theta|, "
                                                                            "|gamma|, deg; null: none")
    element_rate_deg_s: Finite | None = Field(20.0, gt=0, le=360, description="bound on the tilt rates |theta'|, "
                                                                              "|gamma'|, deg/s; null: none")
    element_acceleration_deg_s2: Finite | None = Field(20.0, gt=0, le=3600,
                                                       description="bound on the tilt accelerations |theta''|, "
                                                                   "|gamma''|, deg/s^2; null: none")
    min_tension_fraction: Finite | None = Field(0.1, ge=0, lt=1, description="lower bound on the rope tension, a "
                                                                             "fraction of the load's weight m g, -; "
                                                                             "null: none")


class JibNelderMeadConfig(Strict):
    """The document's method (10.60)-(10.71): the IK drive functions' Fourier series, refined by
    Nelder-Mead within the bounds (10.66)."""

    harmonics: Count = Field(4, ge=1, le=12, description="harmonics n of (10.60), the same for the three drives, -")
    max_evaluations: Count = Field(20000, ge=10, le=1_000_000, description="cap on objective evaluations, -")
    penalty: Finite = Field(1e3, gt=0, le=1e9, description="penalty weight on bound violations, times the idle "
                                                           "objective, -")
    amplitude_bound_factor: Finite = Field(2.0, gt=1, le=100, description="(10.66): |A| <= factor x |A_initial| + "
                                                                          "margin, -")
    frequency_bound_fraction: Finite = Field(0.1, gt=0, lt=1, description="(10.66): omega within +- this fraction "
                                                                          "of the initial, -")
    phase_bound_rad: Finite = Field(math.pi / 2, gt=0, le=math.pi, description="(10.66): phase within +- this of the "
                                                                               "initial, rad")


class ElementConfig(Strict):
    """The auxiliary element as a rigid body."""

    mass: Finite = Field(500.0, ge=1, le=1e6, description="mass of the auxiliary element, kg")
    inertia: Finite | None = Field(None, gt=0, le=1e9, description="moment of inertia about its centre of mass, kg "
                                                                   "m^2; null: m L_D^2 / 12")
    com_fraction: Finite = Field(0.5, ge=0, le=1, description="centre of mass along the element from the hinge, "
                                                              "a fraction of L_D, -")


class PedestalConfig(Strict):
    """The pedestal, rigid on the deck (it adds to the base reactions only)."""

    mass: Finite = Field(0.0, ge=0, le=1e7, description="pedestal mass, kg")
    com: Vec3 | None = Field(None, description="pedestal centre of mass in deck axes, m; null: half the jib "
                                               "foot's height")


class DriveSpringConfig(Strict):
    """One kinematic drive's parallel spring and damper."""

    stiffness: Finite = Field(ge=1e3, le=1e12, description="spring stiffness, N m/rad")
    damping: Finite = Field(ge=0, le=1e11, description="damper, N m s/rad")


class DriveSpringsConfig(Strict):
    """Kinematic driving through a parallel spring and damper (Table 10.1)."""

    slewing: DriveSpringConfig = Field(DriveSpringConfig(stiffness=2.0e9, damping=3.9e7),
                                       description="the slewing drive phi")
    luffing: DriveSpringConfig = Field(DriveSpringConfig(stiffness=2.0e9, damping=5.4e7),
                                       description="the luffing drive psi")
    drum: DriveSpringConfig = Field(DriveSpringConfig(stiffness=2.0e8, damping=1.5e6),
                                    description="the drum drive alpha")
    theta: DriveSpringConfig = Field(DriveSpringConfig(stiffness=2.0e9, damping=5.8e6),
                                     description="the element's radial tilt theta")
    gamma: DriveSpringConfig = Field(DriveSpringConfig(stiffness=2.0e9, damping=5.8e6),
                                     description="the element's tangential tilt gamma")


# the cantilever mode shapes lose their orthogonality to rounding past 20 (1e-5 at 20, 0.5 % at
# 24; from 26 the shapes overflow): cosh(beta x) of the high modes swamps their other terms
MAX_MODES = 20


class FlexibleJibConfig(Strict):
    """The full model (Table 10.1) on which ``ocp verify`` replays the drive functions."""

    modes: Count = Field(4, ge=2, le=MAX_MODES, description="cantilever modes m of the jib, m/2 per bending plane "
                                                            "(even), -")
    section: BoxSectionConfig = Field(BoxSectionConfig(width=0.6, height=0.6, wall=0.016),
                                      description="the jib's steel box section")
    material: MaterialConfig = Field(MaterialConfig(), description="the jib's material")
    element: ElementConfig = Field(ElementConfig(), description="the auxiliary element")
    drum_inertia: Finite = Field(200.0, ge=1, le=1e7, description="drum moment of inertia J_B, kg m^2")
    pedestal: PedestalConfig = Field(PedestalConfig(), description="the pedestal")
    drives: DriveSpringsConfig = Field(DriveSpringsConfig(), description="the five drives' springs and dampers")
    time_step_s: Finite = Field(0.0025, ge=1e-4, le=0.05, description="Newmark time step, s")

    @model_validator(mode="after")
    def _even_modes(self):
        if self.modes % 2:
            raise ValueError("modes: must be even (m/2 per bending plane)")
        return self


class JibSolverConfig(OcpSolverConfig):
    """How ``ocp solve`` finds the jib crane's drives."""

    method: Literal["ipopt", "sqp", "nelder-mead", "ik"] = Field(
        "ipopt", description="ipopt or sqp (multiple shooting; sqp: CasADi's sqpmethod with qrqp), "
                             "nelder-mead (the document's method) or ik (quasi-static inverse kinematics)")
    nelder_mead: JibNelderMeadConfig = Field(JibNelderMeadConfig(), description="Nelder-Mead's options")


class JibMpcWeightsConfig(Strict):
    """Stage cost: sum of (value / scale)^2 at every node."""

    load_position_m: Finite = Field(0.01, ge=1e-4, le=1e4, description="load position error scale (each axis), m")
    rope_paid_out_m: Finite = Field(1.0, ge=1e-4, le=1e4, description="rope paid out (drum angle x radius) scale, m")
    element_angle_rad: Finite = Field(1.0, ge=1e-4, le=1e4, description="element tilts theta, gamma scale, rad")
    rope_acceleration_m_s2: Finite = Field(2.0, ge=1e-4, le=1e4, description="rope acceleration scale, m/s^2")
    element_acceleration_rad_s2: Finite = Field(0.2, ge=1e-4, le=1e4,
                                                description="element tilt acceleration scale, rad/s^2")


class JibMpcConfig(MpcConfig):
    """The jib crane's MPC: the shared options, its own horizon and its stage cost's weights."""

    # the load's horizontal answer to the rope's end is its pendulum overdamped by the drag,
    # whose slow mode has a time constant of about 4 s (docs/closed-loop.md): a horizon that
    # ends before the load has answered chases it with the element from limit to limit
    horizon_s: Finite = Field(4.0, gt=0, le=60, description="prediction horizon, a whole number of controller "
                                                            "periods, s; at least the load's slow swing "
                                                            "time constant (about 4 s)")
    steps_per_interval: Count = Field(1, ge=1, le=20, description="RK4 steps per controller period, -")
    weights: JibMpcWeightsConfig = Field(JibMpcWeightsConfig(), description="the stage cost's scales")
    # the six DOFs are responses to one sea: each DOF's regressor takes 2 s of the others'
    multistep: MultistepConfig = Field(MultistepConfig(cross_order=20), description="the multistep predictor")


class JibPidConfig(Strict):
    """Feedforward (quasi-static IK on the measured deck motion) + PID on the load's position
    (``--controller pid``). Gains: metres of correction per metre of error (kp), per metre
    second (ki, 1/s), per metre/second (kd, s)."""

    z_kp: Finite = Field(1.0, ge=0, le=100, description="vertical loop: proportional gain, -")
    z_ki: Finite = Field(0.2, ge=0, le=100, description="vertical loop: integral gain, 1/s")
    horizontal_kp: Finite = Field(1.0, ge=0, le=100, description="radial and tangential loops: proportional gain, -")
    horizontal_ki: Finite = Field(0.2, ge=0, le=100, description="radial and tangential loops: integral gain, 1/s")
    horizontal_kd: Finite = Field(0.0, ge=0, le=100, description="radial and tangential loops: derivative gain, s")
    z_filter_rad_s: Finite | None = Field(None, gt=0, le=1000, description="corner of a low-pass on the z measurement, "
                                                                           "rad/s; null: no filter")
    servo_bandwidth_rad_s: Finite = Field(4.0, gt=0, le=30, description="bandwidth of the drives' position "
                                                                        "servos, rad/s")


class JibClosedLoopConfig(ClosedLoopBase):
    """``ocp simulate``: the MPC, the feedforward + PID or the open-loop drive against a
    mismatched plant."""

    mru_filter_s: Finite | None = Field(
        1.0, ge=0.01, le=100, description="time constant of the complementary filter of the MRU's values with its "
                                          "rates, s; null: raw values")
    mpc: JibMpcConfig = Field(JibMpcConfig(), description="the model predictive controller")
    pid: JibPidConfig = Field(JibPidConfig(), description="the feedforward + PID controller (--controller pid)")


class JibCraneProblem(ProblemBase):
    """A problem file with ``device: jib_crane`` (section 10.3)."""

    device: Literal["jib_crane"] = Field(description="the device: jib_crane")
    horizon_s: Finite = Field(20.0, gt=0, le=3600, description="horizon t_k, s")
    interval_s: Finite = Field(0.05, ge=0.001, le=10, description="length of one shooting interval, s; the horizon "
                                                                  "must hold a whole number")
    jib_crane: JibCraneConfig = Field(JibCraneConfig(), description="the crane, rope and load")
    limits: JibLimitsConfig = Field(JibLimitsConfig(), description="the drive limits")
    solver: JibSolverConfig = Field(JibSolverConfig(), description="the solver")
    full_model: FlexibleJibConfig | None = Field(
        None, description="the full model that ocp verify replays the drive functions on; null: none "
                          "(ocp verify needs it)")
    closed_loop: JibClosedLoopConfig = Field(JibClosedLoopConfig(), description="the closed loop of ocp simulate")
    operability: OperabilityConfig | None = Field(
        None, description="the sea states, controllers and criteria of ocp operability; null: none")

    @model_validator(mode="after")
    def _operability(self):
        from .operability_names import CONTROLLERS, STATISTICS
        check_operability(self.operability, CONTROLLERS, STATISTICS)
        if self.operability is not None:
            _check_operability_runs(self)
        return self

    @model_validator(mode="after")
    def _load_below_jib(self):
        j = self.jib_crane
        tip_z = j.pedestal[2] + j.jib_length * math.sin(math.radians(j.luffing_angle_deg))
        if j.load.depth >= tip_z - j.element_length:
            raise ValueError("jib_crane.load.depth: the load must hang below the auxiliary element's end")
        return self


def _check_operability_runs(problem):
    """What every case's closed loop needs, refused when the file is read rather than in
    each case: the drive limits, and a duration of whole periods past the start-up."""
    c = problem.closed_loop
    for key in ("rope_speed", "rope_acceleration", "element_angle_deg", "element_rate_deg_s",
                "element_acceleration_deg_s2"):
        if getattr(problem.limits, key) is None:
            raise ValueError(f"limits.{key}: ocp operability needs the drive limit (null switches it off)")
    check_closed_loop_duration(problem.operability, c)
