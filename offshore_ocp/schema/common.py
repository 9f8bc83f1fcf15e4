"""Schema pieces shared by every device: units, vessel motion, drives, solver options."""
import math
from typing import Literal

from pydantic import Field, StrictBool, field_validator, model_validator

from .base import Strict
from .hull import HullConfig, RaoFileKeys
from .numbers import Count, Finite, bounded
from .windows import WindowsConfig

# a point of the vessel, at rest: no vessel reaches 1 km from its origin
ShipCoordinate = bounded(ge=-1000, le=1000)
Vec3 = tuple[ShipCoordinate, ShipCoordinate, ShipCoordinate]
# a height above the water line (z up): from the deepest trench to 1 km up
Elevation = bounded(ge=-11000, le=1000)
# a point hanging from the vessel: x, y near it, z anywhere from the seafloor up
HangingPoint = tuple[ShipCoordinate, ShipCoordinate, Elevation]
# a wave frequency: 0.01 rad/s is a 10 min period, 20 rad/s a 0.3 s ripple
WaveFrequency = bounded(ge=0.01, le=20)
# the items of an operability study's grid, in the ranges of sea_state's keys
WaveHeight = bounded(gt=0, le=20)
PeakPeriod = bounded(ge=2, le=30)
Heading = bounded(ge=-360, le=360)
Seed = bounded(Count, ge=0, le=2**32 - 1)
# the most shooting intervals a horizon may hold: a finer grid is a typo
MAX_STEPS = 100_000


class Harmonic(Strict):
    """One term a sin(omega t + phase) of a pseudo-harmonic series (10.43)."""

    amplitude: Finite | None = Field(
        None, ge=-30, le=30, description="amplitude a (of a translation or an angle; an angle's within +-pi/2), "
                                         "m or rad; null: amplitude_deg instead")
    amplitude_deg: Finite | None = Field(
        None, ge=-90, le=90, description="amplitude a of an angle (roll, pitch, yaw only), deg; "
                                         "null: amplitude instead")
    period_s: Finite | None = Field(None, ge=0.1, le=1000, description="period 2 pi / omega, s; null: omega_rad_s "
                                                                       "instead")
    omega_rad_s: Finite | None = Field(None, ge=0.006, le=63, description="angular frequency omega, rad/s; null: "
                                                                          "period_s instead")
    phase: Finite | None = Field(None, ge=-7, le=7, description="phase, rad; null: phase_deg, or 0 if that is "
                                                                "null too")
    phase_deg: Finite | None = Field(None, ge=-360, le=360, description="phase, deg; null: phase, or 0 if that "
                                                                        "is null too")

    @model_validator(mode="after")
    def _one_of_each(self):
        if (self.amplitude is None) == (self.amplitude_deg is None):
            raise ValueError("give exactly one of amplitude, amplitude_deg")
        if (self.period_s is None) == (self.omega_rad_s is None):
            raise ValueError("give exactly one of period_s, omega_rad_s")
        if self.phase is not None and self.phase_deg is not None:
            raise ValueError("give at most one of phase, phase_deg")
        return self

    @property
    def omega(self):
        return self.omega_rad_s if self.omega_rad_s is not None else 2 * math.pi / self.period_s

    def amplitude_si(self):
        return self.amplitude if self.amplitude is not None else math.radians(self.amplitude_deg)

    def phase_si(self):
        if self.phase_deg is not None:
            return math.radians(self.phase_deg)
        return self.phase or 0.0


class VesselMotionConfig(Strict):
    """Pseudo-harmonic deck motion, eq. (10.40)/(10.43): a list of terms per DOF."""

    surge: list[Harmonic] = Field([], description="terms of the surge x_c (x aft), amplitudes in m")
    sway: list[Harmonic] = Field([], description="terms of the sway y_c, amplitudes in m")
    heave: list[Harmonic] = Field([], description="terms of the heave z_c (z up), amplitudes in m")
    roll: list[Harmonic] = Field([], description="terms of the roll angle, amplitudes in rad or deg")
    pitch: list[Harmonic] = Field([], description="terms of the pitch angle, amplitudes in rad or deg")
    yaw: list[Harmonic] = Field([], description="terms of the yaw angle, amplitudes in rad or deg")

    @model_validator(mode="after")
    def _degrees_only_for_angles(self):
        for dof in ("surge", "sway", "heave"):
            if any(h.amplitude_deg is not None for h in getattr(self, dof)):
                raise ValueError(f"{dof}: amplitude_deg is for angles; translations take amplitude in m")
        # an angle's amplitude in rad within amplitude_deg's +-90 deg
        for dof in ("roll", "pitch", "yaw"):
            if any(h.amplitude is not None and abs(h.amplitude) > math.pi / 2 for h in getattr(self, dof)):
                raise ValueError(f"{dof}: an amplitude of an angle must be within +-pi/2 rad (+-90 deg)")
        return self


class SwellConfig(Strict):
    """A swell on top of the wind sea (DNV-RP-C205 3.5.7, two-peak seas): a second JONSWAP sea with
    its own phases, through the same RAO table, n_components and discretisation."""

    hs: Finite = Field(gt=0, le=20, description="significant wave height of the swell, m")
    tp: Finite = Field(ge=2, le=30, description="spectral peak period of the swell (its frequency range "
                                                "[0.5, 4] x 2 pi / tp), s")
    heading_deg: Finite | None = Field(None, ge=-360, le=360, description="direction of the swell relative to "
                                                                          "the vessel, as sea_state.heading_deg, "
                                                                          "deg; null: the wind sea's heading_deg")
    gamma: Finite | None = Field(None, ge=1, le=7, description="JONSWAP peak enhancement factor of the swell, -; "
                                                               "null: DNV's Tp/sqrt(Hs) rule")
    spreading_s: Finite | None = Field(None, gt=0, le=100, description="cos-2s directional spreading exponent s "
                                                                       "of the swell, -; null: long-crested")


class SeaChangeConfig(Strict):
    """A sea that changes during the run: from sea_state's (hs, tp) at t = 0 to these at t = duration_s,
    an energy-preserving crossfade of two independently drawn seas."""

    hs: Finite = Field(gt=0, le=20, description="significant wave height at t = duration_s, m")
    tp: Finite | None = Field(None, ge=2, le=30, description="spectral peak period at t = duration_s, s; "
                                                             "null: sea_state.tp")
    duration_s: Finite = Field(gt=0, le=86400, description="time the change takes (at least the simulated time: "
                                                           "past it the sea turns back), s")


class SeaStateConfig(RaoFileKeys):
    """An irregular sea (JONSWAP, DNV-RP-C205) acting on the vessel through its RAOs."""

    hs: Finite = Field(gt=0, le=20, description="significant wave height Hs, m")
    tp: Finite = Field(ge=2, le=30, description="spectral peak period Tp, s")
    heading_deg: Finite = Field(180.0, ge=-360, le=360, description="wave direction relative to the vessel, deg "
                                                                    "(MSS convention: 0 following, 90 waves "
                                                                    "travelling to starboard, 180 head sea)")
    seed: Count = Field(ge=0, le=2**32 - 1, description="seed of the random phases and of the MRU noise (the same "
                                                        "seed gives the same sea), -")
    gamma: Finite | None = Field(None, ge=1, le=7, description="JONSWAP peak enhancement factor, -; "
                                                               "null: DNV's Tp/sqrt(Hs) rule")
    n_components: Count = Field(200, ge=200, le=2000, description="number of wave components, -")
    spreading_s: Finite | None = Field(None, gt=0, le=100, description="cos-2s directional spreading exponent s, -; "
                                                                       "null: long-crested")
    omega_range_rad_s: tuple[WaveFrequency, WaveFrequency] | None = Field(
        None, description="[low, high] wave frequency range, rad/s; null: [0.5, 4] x 2 pi / tp")
    discretisation: Literal["perturbed", "equal_energy"] = Field(
        "perturbed", description="perturbed: a random frequency in each of equal cells; equal_energy: cells of "
                                 "equal spectral energy")
    min_amplitude: Finite = Field(0.0, ge=0, le=1, description="components of a DOF smaller than this are dropped, "
                                                               "m or rad")
    swell: SwellConfig | None = Field(None, description="a swell on top of this wind sea, its phases from seed "
                                                        "(two JONSWAP peaks); null: the wind sea alone")
    change: SeaChangeConfig | None = Field(None, description="the sea changing during the run, from (hs, tp) "
                                                             "to change's; null: a stationary sea")

    @model_validator(mode="after")
    def _range(self):
        r = self.omega_range_rad_s
        if r is not None and not 0 < r[0] < r[1]:
            raise ValueError("omega_range_rad_s: needs 0 < low < high")
        return self

    @model_validator(mode="after")
    def _one_mix(self):
        if self.swell is not None and self.change is not None:
            raise ValueError("swell and change: give one of them, not both")
        return self


class VesselConfig(Strict):
    """Vessel motion: pseudo-harmonic series per DOF (10.40), or an irregular sea state."""

    motion: VesselMotionConfig = Field(VesselMotionConfig(), description="pseudo-harmonic series per DOF (10.43)")
    sea_state: SeaStateConfig | None = Field(
        None, description="an irregular sea through the vessel's RAOs, instead of motion; null: the motion series")
    hull: HullConfig | None = Field(None, description="a hull whose RAOs Capytaine computes, for sea_state "
                                                      "(instead of its rao_file) and ocp vessel; null: "
                                                      "sea_state.rao_file's table")

    @model_validator(mode="after")
    def _one_source(self):
        m = self.motion
        if self.sea_state is not None and any(getattr(m, d) for d in
                                              ("surge", "sway", "heave", "roll", "pitch", "yaw")):
            raise ValueError("give either motion series or a sea_state, not both")
        if self.hull is not None and self.sea_state is not None and self.sea_state.rao_file is not None:
            raise ValueError("hull: give either a hull or sea_state.rao_file, not both")
        return self


def check_study_sea(vessel):
    """An operability study sets Hs, Tp, heading and seed per case: it takes a swell (the file's, on
    every case's wind sea) but refuses a sea that changes during the run."""
    sea = None if vessel is None else vessel.sea_state
    if sea is not None and sea.change is not None:
        raise ValueError("vessel.sea_state.change: an operability study runs stationary seas (each case its "
                         "own Hs and Tp); remove change")


class SplineDriveConfig(Strict):
    """A drive angle as a cubic spline through nodal values (10.38.1)."""

    nodes: Count = Field(61, ge=3, le=MAX_STEPS + 1, description="nodal values M_0..M_p incl. both ends (10.11), "
                                                                 "-; nodes - 1 must divide the shooting intervals")
    start: Literal["natural", "clamped"] = Field(
        "natural", description="end condition at t = 0 (10.10.4)/(10.10.5): natural (second derivative 0) or "
                               "clamped (first derivative 0); a drum that starts at rest forces clamped")
    end: Literal["natural", "clamped"] = Field(
        "natural", description="end condition at the horizon's end: natural (second derivative 0) or clamped "
                               "(first derivative 0)")


class HarmonicDriveConfig(Strict):
    """A drive angle as a pseudo-harmonic series (10.38.2); the frequencies start at the
    vessel motion's."""

    harmonics: Count = Field(2, ge=1, le=20, description="number of sines s, -")
    amplitude_guess: Finite = Field(0.5, ge=-1000, le=1000, description="starting amplitude of each sine, rad")


class IpoptConfig(Strict):
    """IPOPT's options for the optimal control problem."""

    tol: Finite = Field(1e-8, ge=1e-14, lt=1, description="IPOPT's convergence tolerance (tol), -")
    max_iter: Count = Field(1000, ge=1, le=100_000, description="iteration limit, -")
    linear_solver: Literal["mumps"] = Field("mumps", description="IPOPT's linear solver")
    hessian: Literal["exact", "gauss-newton"] = Field(
        "exact", description="exact: the Lagrangian's Hessian; gauss-newton: 2 J^T J of least-squares objectives "
                             "(cheaper per iteration; the reel-lay optimal drive uses it)")
    path_curvature: StrictBool = Field(
        False, description="gauss-newton only: add the path limits' own curvature in (x, u) "
                           "(about 25 % more time per iteration)")

    @model_validator(mode="after")
    def _curvature_with_gauss_newton(self):
        if self.path_curvature and self.hessian != "gauss-newton":
            raise ValueError("path_curvature: only with hessian gauss-newton (the exact Hessian "
                             "has the curvature already)")
        return self



class OcpSolverConfig(Strict):
    """The options ``ocp solve`` shares across devices whose main job is one OCP."""

    threads: Count = Field(2, ge=1, le=64, description="threads evaluating the shooting intervals, -")
    jit: StrictBool = Field(False, description="compile the interval derivatives with the C compiler: a faster "
                                               "solve; the first run of a model compiles (seconds), later runs load "
                                               "the compiled code from the disk cache (docs/methods.md)")
    ipopt: IpoptConfig = Field(IpoptConfig(), description="IPOPT's options")

class BoxSectionConfig(Strict):
    """Rectangular steel box section of a beam (defaults are set where it is used)."""

    width: Finite = Field(ge=0.01, le=10, description="outer width, m")
    height: Finite = Field(ge=0.01, le=10, description="outer height, m")
    wall: Finite = Field(ge=0.001, le=1, description="wall thickness, m")

    @model_validator(mode="after")
    def _wall_fits(self):
        if 2 * self.wall >= min(self.width, self.height):
            raise ValueError("wall: thicker than half the section")
        return self


class MaterialConfig(Strict):
    """Elastic material of a flexible structure (steel by default)."""

    E: Finite = Field(2.1e11, ge=1e9, le=1e12, description="Young's modulus, Pa")
    G: Finite = Field(8.1e10, ge=1e8, le=1e12, description="shear modulus, Pa")
    density: Finite = Field(7850.0, ge=500, le=25000, description="density, kg/m^3")
    damping_ratio: Finite = Field(0.02, ge=0, lt=1, description="structural damping ratio of the first mode, -")


class ProblemBase(Strict):
    """Keys every problem file has: the device, the horizon and its grid, the vessel."""

    device: str = Field(description="the device this file describes")
    name: str = Field("", description="one-line title (plots, summaries)")
    horizon_s: Finite = Field(60.0, gt=0, le=3600, description="horizon t_k, s")
    interval_s: Finite = Field(0.1, ge=0.001, le=10, description="length of one shooting interval, s; the horizon "
                                                                 "must hold a whole number")
    steps_per_interval: Count = Field(2, ge=1, le=100, description="RK4 steps per shooting interval, -")
    vessel: VesselConfig = Field(VesselConfig(), description="the vessel's motion")
    windows: WindowsConfig | None = Field(None, description="the weather windows of ocp windows; null: none")

    @field_validator("name")
    @classmethod
    def _one_line(cls, v):
        if "\n" in v:
            raise ValueError("name must be one line")
        return v

    @property
    def intervals(self):
        return int(round(self.horizon_s / self.interval_s))

    @model_validator(mode="after")
    def _study_sea(self):
        if getattr(self, "operability", None) is not None:
            check_study_sea(self.vessel)
        return self

    @model_validator(mode="after")
    def _grid(self):
        if self.horizon_s < self.interval_s:
            raise ValueError(f"horizon_s: {self.horizon_s} s is shorter than one interval "
                             f"(interval_s = {self.interval_s} s)")
        n = self.horizon_s / self.interval_s
        if abs(n - round(n)) > 1e-6 * n:
            raise ValueError(f"horizon_s: {self.horizon_s} s is not a whole number of "
                             f"intervals of {self.interval_s} s")
        if round(n) > MAX_STEPS:
            raise ValueError(f"horizon_s: {round(n)} intervals of {self.interval_s} s, more than {MAX_STEPS}")
        return self
