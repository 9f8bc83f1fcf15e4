"""Schema of jib-crane problem files (section 10.3: crane with the auxiliary system)."""
import math
from typing import Literal

from pydantic import Field, model_validator

from ...schema.closed_loop import ClosedLoopBase, MpcConfig
from ...schema.common import BoxSectionConfig, IpoptConfig, MaterialConfig, ProblemBase, Strict, Vec3


class JibRopeConfig(Strict):
    EA: float = Field(1.0e8, gt=0, description="hoist rope axial stiffness, N")
    damping_ratio: float = Field(0.05, ge=0, lt=1, description="of critical, rope-load axial mode")


class JibLoadConfig(Strict):
    mass: float = Field(1.0e4, gt=0, description="kg")
    depth: float = Field(-20.0, description="z of the load at rest at t = 0, m")


class JibCraneConfig(Strict):
    jib_length: float = Field(14.0, gt=0, description="d of (10.52), m")
    luffing_angle_deg: float = Field(50.0, gt=-90, lt=90, description="psi, deg")
    slewing_angle_deg: float = Field(0.0, description="phi, deg")
    pedestal: Vec3 = Field((0.0, 0.0, 1.025), description="jib foot in deck axes, m")
    element_length: float = Field(5.0, gt=0, description="L_D, the auxiliary element, m")
    drum_radius: float = Field(0.5, gt=0, description="r_B, m")
    rope: JibRopeConfig = JibRopeConfig()
    load: JibLoadConfig = JibLoadConfig()
    drag: float = Field(1.6e4, ge=0, description="horizontal linear drag on the load, N s/m (our F, T)")


class JibLimitsConfig(Strict):
    """Drive limits for multiple shooting; null switches one off."""

    drives_start_at_rest: bool = Field(False, description="drive rates 0 at t = 0; false: free (stabilisation already running)")
    rope_speed: float | None = Field(2.5, gt=0, description="|r_B alpha'|, m/s")
    rope_acceleration: float | None = Field(2.5, gt=0, description="|r_B alpha''|, m/s^2")
    element_angle_deg: float | None = Field(30.0, gt=0, lt=90, description="|theta|, |gamma|, deg")
    element_rate_deg_s: float | None = Field(20.0, gt=0, description="|theta'|, |gamma'|, deg/s")
    element_acceleration_deg_s2: float | None = Field(20.0, gt=0, description="|theta''|, |gamma''|, deg/s^2")
    min_tension_fraction: float | None = Field(0.1, ge=0, lt=1, description="rope tension >= this x m g")


class JibNelderMeadConfig(Strict):
    harmonics: int = Field(4, ge=1, le=12, description="n of (10.60), the same for the three drives")
    max_evaluations: int = Field(20000, ge=10)
    penalty: float = Field(1e3, gt=0, description="penalty weight on bound violations, times the idle objective")
    amplitude_bound_factor: float = Field(2.0, gt=1, description="(10.66): |A| <= factor x |A_initial| + margin")
    frequency_bound_fraction: float = Field(0.1, gt=0, lt=1, description="(10.66): omega within +- this fraction")
    phase_bound_rad: float = Field(math.pi / 2, gt=0, description="(10.66): phase within +- this of the initial")


class ElementConfig(Strict):
    mass: float = Field(500.0, gt=0, description="auxiliary element, kg")
    inertia: float | None = Field(None, gt=0, description="about its hinge's centre of mass, kg m^2; null: m L_D^2 / 12")
    com_fraction: float = Field(0.5, ge=0, le=1, description="centre of mass along the element, from the hinge")


class PedestalConfig(Strict):
    mass: float = Field(0.0, ge=0, description="kg")
    com: Vec3 | None = Field(None, description="deck axes, m")


class DriveSpringConfig(Strict):
    stiffness: float = Field(gt=0, description="N m/rad")
    damping: float = Field(ge=0, description="N m s/rad")


class DriveSpringsConfig(Strict):
    """Kinematic driving through a parallel spring and damper (Table 10.1)."""

    slewing: DriveSpringConfig = DriveSpringConfig(stiffness=2.0e9, damping=3.9e7)
    luffing: DriveSpringConfig = DriveSpringConfig(stiffness=2.0e9, damping=5.4e7)
    drum: DriveSpringConfig = DriveSpringConfig(stiffness=2.0e8, damping=1.5e6)
    theta: DriveSpringConfig = DriveSpringConfig(stiffness=2.0e9, damping=5.8e6)
    gamma: DriveSpringConfig = DriveSpringConfig(stiffness=2.0e9, damping=5.8e6)


class FlexibleJibConfig(Strict):
    """The basic model (Table 10.1) on which ``ocp verify`` replays the drives."""

    modes: int = Field(4, ge=2, le=40, description="m cantilever modes of the jib, m/2 per bending plane (even)")
    section: BoxSectionConfig = BoxSectionConfig(width=0.6, height=0.6, wall=0.016)
    material: MaterialConfig = MaterialConfig()
    element: ElementConfig = ElementConfig()
    drum_inertia: float = Field(200.0, gt=0, description="kg m^2")
    pedestal: PedestalConfig = PedestalConfig()
    drives: DriveSpringsConfig = DriveSpringsConfig()
    time_step_s: float = Field(0.0025, gt=0, le=0.05, description="Newmark step, s")

    @model_validator(mode="after")
    def _even_modes(self):
        if self.modes % 2:
            raise ValueError("modes: must be even (m/2 per bending plane)")
        return self


class JibSolverConfig(Strict):
    method: Literal["ipopt", "sqpmethod", "nelder-mead", "ik"] = "ipopt"
    threads: int = Field(2, ge=1, le=64)
    jit: bool = False
    ipopt: IpoptConfig = IpoptConfig()
    nelder_mead: JibNelderMeadConfig = JibNelderMeadConfig()


class JibMpcWeightsConfig(Strict):
    """Stage cost: sum of (value / scale)^2 at every node."""

    load_position_m: float = Field(0.01, gt=0, description="load position error scale (each axis), m")
    rope_paid_out_m: float = Field(1.0, gt=0, description="drum angle x radius scale, m")
    element_angle_rad: float = Field(1.0, gt=0, description="theta, gamma scale, rad")
    rope_acceleration_m_s2: float = Field(2.0, gt=0, description="m/s^2")
    element_acceleration_rad_s2: float = Field(0.2, gt=0, description="rad/s^2")


class JibMpcConfig(MpcConfig):
    horizon_s: float = Field(2.0, gt=0, le=60, description="prediction horizon, s")
    steps_per_interval: int = Field(1, ge=1, le=20, description="RK4 steps per controller period")
    weights: JibMpcWeightsConfig = JibMpcWeightsConfig()


class JibPidConfig(Strict):
    """Feedforward (quasi-static IK on the measured deck motion) + PID on the load's position
    (``--controller pid``). Gains: metres of correction per metre of error (kp), per metre
    second (ki, 1/s), per metre/second (kd, s)."""

    z_kp: float = Field(1.0, ge=0)
    z_ki: float = Field(0.2, ge=0)
    horizontal_kp: float = Field(1.0, ge=0)
    horizontal_ki: float = Field(0.2, ge=0)
    horizontal_kd: float = Field(0.0, ge=0)
    z_filter_rad_s: float | None = Field(None, gt=0, description="low-pass on the z measurement; null: none")
    servo_bandwidth_rad_s: float = Field(4.0, gt=0, le=30, description="drive position servo")


class JibClosedLoopConfig(ClosedLoopBase):
    """``ocp simulate``: the MPC, the feedforward + PID or the open-loop drive against a
    mismatched plant."""

    mru_filter_s: float | None = Field(
        1.0, gt=0, description="complementary filter of the MRU's values with its rates (time constant, s); null: raw")
    mpc: JibMpcConfig = JibMpcConfig()
    pid: JibPidConfig = JibPidConfig()


class JibCraneProblem(ProblemBase):
    """A problem file with ``device: jib_crane`` (section 10.3)."""

    device: Literal["jib_crane"]
    horizon_s: float = Field(20.0, gt=0, description="t_k, s")
    interval_s: float = Field(0.05, gt=0, description="length of one shooting interval, s")
    jib_crane: JibCraneConfig = JibCraneConfig()
    limits: JibLimitsConfig = JibLimitsConfig()
    solver: JibSolverConfig = JibSolverConfig()
    full_model: FlexibleJibConfig | None = None
    closed_loop: JibClosedLoopConfig = JibClosedLoopConfig()

    @model_validator(mode="after")
    def _load_below_jib(self):
        j = self.jib_crane
        tip_z = j.pedestal[2] + j.jib_length * math.sin(math.radians(j.luffing_angle_deg))
        if j.load.depth >= tip_z - j.element_length:
            raise ValueError("jib_crane.load.depth: the load must hang below the auxiliary element's end")
        return self
