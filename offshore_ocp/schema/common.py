"""Schema pieces shared by every device: units, vessel motion, drives, solver options."""
import math
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator


class Strict(BaseModel):
    """Base of every block of a problem file: unknown keys are refused, values are immutable."""

    model_config = ConfigDict(extra="forbid", frozen=True)


Vec3 = tuple[float, float, float]


class Harmonic(Strict):
    """One term a sin(omega t + phase) of a pseudo-harmonic series (10.43)."""

    amplitude: float | None = Field(
        None, description="amplitude a (of a translation or an angle), m or rad; null: amplitude_deg instead")
    amplitude_deg: float | None = Field(
        None, ge=-90, le=90, description="amplitude a of an angle (roll, pitch, yaw only), deg; "
                                         "null: amplitude instead")
    period_s: float | None = Field(None, gt=0, description="period 2 pi / omega, s; null: omega_rad_s instead")
    omega_rad_s: float | None = Field(None, gt=0, description="angular frequency omega, rad/s; null: period_s instead")
    phase: float | None = Field(None, description="phase, rad; null: phase_deg, or 0 if that is null too")
    phase_deg: float | None = Field(None, description="phase, deg; null: phase, or 0 if that is null too")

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
        return self


class SwellConfig(Strict):
    """A swell on top of the wind sea (DNV-RP-C205 3.5.7, two-peak seas): a second JONSWAP sea with
    its own phases, through the same RAO table, n_components and discretisation."""

    hs: float = Field(gt=0, le=20, description="significant wave height of the swell, m")
    tp: float = Field(ge=2, le=30, description="spectral peak period of the swell (its frequency range "
                                               "[0.5, 4] x 2 pi / tp), s")
    heading_deg: float | None = Field(None, ge=-360, le=360, description="direction of the swell relative to "
                                                                         "the vessel, as sea_state.heading_deg, "
                                                                         "deg; null: the wind sea's heading_deg")
    gamma: float | None = Field(None, ge=1, le=7, description="JONSWAP peak enhancement factor of the swell, -; "
                                                              "null: DNV's Tp/sqrt(Hs) rule")
    spreading_s: float | None = Field(None, gt=0, le=100, description="cos-2s directional spreading exponent s "
                                                                      "of the swell, -; null: long-crested")


class SeaChangeConfig(Strict):
    """A sea that changes during the run: from sea_state's (hs, tp) at t = 0 to these at t = duration_s,
    an energy-preserving crossfade of two independently drawn seas."""

    hs: float = Field(gt=0, le=20, description="significant wave height at t = duration_s, m")
    tp: float | None = Field(None, ge=2, le=30, description="spectral peak period at t = duration_s, s; "
                                                            "null: sea_state.tp")
    duration_s: float = Field(gt=0, description="time the change takes (at least the simulated time: past it "
                                                "the sea turns back), s")


class SeaStateConfig(Strict):
    """An irregular sea (JONSWAP, DNV-RP-C205) acting on the vessel through its RAOs."""

    hs: float = Field(gt=0, le=20, description="significant wave height Hs, m")
    tp: float = Field(ge=2, le=30, description="spectral peak period Tp, s")
    heading_deg: float = Field(180.0, ge=-360, le=360, description="wave direction relative to the vessel, deg "
                                                                  "(MSS convention: 0 following, 90 waves "
                                                                  "travelling to starboard, 180 head sea)")
    seed: int = Field(ge=0, description="seed of the random phases and of the MRU noise (the same seed gives "
                                        "the same sea), -")
    gamma: float | None = Field(None, ge=1, le=7, description="JONSWAP peak enhancement factor, -; "
                                                              "null: DNV's Tp/sqrt(Hs) rule")
    n_components: int = Field(200, ge=200, le=2000, description="number of wave components, -")
    spreading_s: float | None = Field(None, gt=0, le=100, description="cos-2s directional spreading exponent s, -; "
                                                                      "null: long-crested")
    rao_file: str | None = Field(None, description="RAO table, a CSV file (relative to the problem file) with the "
                                                   "shipped table's columns; null: the shipped 83 m supply vessel")
    rao_axes: Literal["mss", "fwd-port-up"] = Field(
        "mss", description="axes of rao_file: mss (x forward, y starboard, z down) or fwd-port-up (x forward, "
                           "y port, z up)")
    omega_range_rad_s: tuple[float, float] | None = Field(
        None, description="[low, high] wave frequency range, rad/s; null: [0.5, 4] x 2 pi / tp")
    discretisation: Literal["perturbed", "equal_energy"] = Field(
        "perturbed", description="perturbed: a random frequency in each of equal cells; equal_energy: cells of "
                                 "equal spectral energy")
    min_amplitude: float = Field(0.0, ge=0, description="components of a DOF smaller than this are dropped, "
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

    @model_validator(mode="after")
    def _one_source(self):
        m = self.motion
        if self.sea_state is not None and any(getattr(m, d) for d in
                                              ("surge", "sway", "heave", "roll", "pitch", "yaw")):
            raise ValueError("give either motion series or a sea_state, not both")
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

    nodes: int = Field(61, ge=3, description="nodal values M_0..M_p incl. both ends (10.11), -; nodes - 1 must "
                                             "divide the shooting intervals")
    start: Literal["natural", "clamped"] = Field(
        "natural", description="end condition at t = 0 (10.10.4)/(10.10.5): natural (second derivative 0) or "
                               "clamped (first derivative 0); a drum that starts at rest forces clamped")
    end: Literal["natural", "clamped"] = Field(
        "natural", description="end condition at the horizon's end: natural (second derivative 0) or clamped "
                               "(first derivative 0)")


class HarmonicDriveConfig(Strict):
    """A drive angle as a pseudo-harmonic series (10.38.2); the frequencies start at the
    vessel motion's."""

    harmonics: int = Field(2, ge=1, le=20, description="number of sines s, -")
    amplitude_guess: float = Field(0.5, description="starting amplitude of each sine, rad")


class IpoptConfig(Strict):
    """IPOPT's options for the optimal control problem."""

    tol: float = Field(1e-8, gt=0, lt=1, description="IPOPT's convergence tolerance (tol), -")
    max_iter: int = Field(1000, ge=1, description="iteration limit, -")
    linear_solver: Literal["mumps"] = Field("mumps", description="IPOPT's linear solver")
    hessian: Literal["exact", "gauss-newton"] = Field(
        "exact", description="exact: the Lagrangian's Hessian; gauss-newton: 2 J^T J of least-squares objectives "
                             "(cheaper per iteration; the reel-lay optimal drive uses it)")
    path_curvature: bool = Field(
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

    threads: int = Field(2, ge=1, le=64, description="threads evaluating the shooting intervals, -")
    jit: bool = Field(False, description="compile the interval derivatives with the C compiler: a faster "
                                         "solve; the first run of a model compiles (seconds), later runs load "
                                         "the compiled code from the disk cache (docs/methods.md)")
    ipopt: IpoptConfig = Field(IpoptConfig(), description="IPOPT's options")

class BoxSectionConfig(Strict):
    """Rectangular steel box section of a beam (defaults are set where it is used)."""

    width: float = Field(gt=0, description="outer width, m")
    height: float = Field(gt=0, description="outer height, m")
    wall: float = Field(gt=0, description="wall thickness, m")

    @model_validator(mode="after")
    def _wall_fits(self):
        if 2 * self.wall >= min(self.width, self.height):
            raise ValueError("wall: thicker than half the section")
        return self


class MaterialConfig(Strict):
    """Elastic material of a flexible structure (steel by default)."""

    E: float = Field(2.1e11, gt=0, description="Young's modulus, Pa")
    G: float = Field(8.1e10, gt=0, description="shear modulus, Pa")
    density: float = Field(7850.0, gt=0, description="density, kg/m^3")
    damping_ratio: float = Field(0.02, ge=0, lt=1, description="structural damping ratio of the first mode, -")


class ProblemBase(Strict):
    """Keys every problem file has: the device, the horizon and its grid, the vessel."""

    device: str = Field(description="the device this file describes")
    name: str = Field("", description="one-line title (plots, summaries)")
    horizon_s: float = Field(60.0, gt=0, description="horizon t_k, s")
    interval_s: float = Field(0.1, gt=0, description="length of one shooting interval, s; the horizon must hold "
                                                     "a whole number")
    steps_per_interval: int = Field(2, ge=1, le=100, description="RK4 steps per shooting interval, -")
    vessel: VesselConfig = Field(VesselConfig(), description="the vessel's motion")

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
        return self
