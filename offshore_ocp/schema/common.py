"""Schema pieces shared by every device: units, vessel motion, drives, solver options."""
import math
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator


class Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


Vec3 = tuple[float, float, float]


class Harmonic(Strict):
    """One term a sin(omega t + phase) of a pseudo-harmonic series (10.43)."""

    amplitude: float | None = Field(None, description="m for translations, rad for angles")
    amplitude_deg: float | None = Field(None, description="deg, angles only")
    period_s: float | None = Field(None, gt=0)
    omega_rad_s: float | None = Field(None, gt=0)
    phase: float | None = Field(None, description="rad")
    phase_deg: float | None = None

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

    surge: list[Harmonic] = []
    sway: list[Harmonic] = []
    heave: list[Harmonic] = []
    roll: list[Harmonic] = []
    pitch: list[Harmonic] = []
    yaw: list[Harmonic] = []

    @model_validator(mode="after")
    def _degrees_only_for_angles(self):
        for dof in ("surge", "sway", "heave"):
            if any(h.amplitude_deg is not None for h in getattr(self, dof)):
                raise ValueError(f"{dof}: amplitude_deg is for angles; translations take amplitude in m")
        return self


class SeaStateConfig(Strict):
    """An irregular sea (JONSWAP, DNV-RP-C205) acting on the vessel through its RAOs."""

    hs: float = Field(gt=0, le=20, description="significant wave height, m")
    tp: float = Field(ge=2, le=30, description="peak period, s")
    heading_deg: float = Field(180.0, description="MSS convention: 0 following, 90 waves to starboard, 180 head sea")
    seed: int = Field(ge=0, description="random phases; the same seed gives the same sea")
    gamma: float | None = Field(None, ge=1, le=7, description="peak enhancement; null: DNV's Tp/sqrt(Hs) rule")
    n_components: int = Field(200, ge=200, le=2000)
    spreading_s: float | None = Field(None, gt=0, le=100, description="cos-2s exponent; null: long-crested")
    rao_file: str | None = Field(None, description="RAO CSV (relative to the problem file); null: the shipped supply vessel")
    rao_axes: Literal["mss", "fwd-port-up"] = "mss"
    omega_range_rad_s: tuple[float, float] | None = Field(None, description="null: [0.5, 4] x 2 pi / tp")
    discretisation: Literal["perturbed", "equal_energy"] = "perturbed"
    min_amplitude: float = Field(0.0, ge=0, description="drop components smaller than this, m or rad")

    @model_validator(mode="after")
    def _range(self):
        r = self.omega_range_rad_s
        if r is not None and not 0 < r[0] < r[1]:
            raise ValueError("omega_range_rad_s: needs 0 < low < high")
        return self


class VesselConfig(Strict):
    """Vessel motion: pseudo-harmonic series per DOF (10.40), or an irregular sea state."""

    motion: VesselMotionConfig = VesselMotionConfig()
    sea_state: SeaStateConfig | None = None

    @model_validator(mode="after")
    def _one_source(self):
        m = self.motion
        if self.sea_state is not None and any(getattr(m, d) for d in
                                              ("surge", "sway", "heave", "roll", "pitch", "yaw")):
            raise ValueError("give either motion series or a sea_state, not both")
        return self


class SplineConfig(Strict):
    nodes: int = Field(61, ge=3, description="nodal values M_0..M_p incl. both ends (10.11)")
    start: Literal["natural", "clamped"] = "natural"
    end: Literal["natural", "clamped"] = "natural"



class HarmonicConfig(Strict):
    harmonics: int = Field(2, ge=1, le=20)
    amplitude_guess: float = Field(0.5, description="starting amplitude of each sine, rad")



class IpoptConfig(Strict):
    tol: float = Field(1e-8, gt=0)
    max_iter: int = Field(1000, ge=1)
    linear_solver: Literal["mumps"] = "mumps"
    hessian: Literal["exact", "gauss-newton"] = Field(
        "exact", description="gauss-newton: 2 J^T J of least-squares objectives (cheaper per "
                             "iteration; the reel-lay optimal drive uses it)")
    path_curvature: bool = Field(
        False, description="gauss-newton only: add the path limits' own curvature in (x, u) "
                           "(about 25 % more time per iteration)")

    @model_validator(mode="after")
    def _curvature_with_gauss_newton(self):
        if self.path_curvature and self.hessian != "gauss-newton":
            raise ValueError("path_curvature: only with hessian gauss-newton (the exact Hessian "
                             "has the curvature already)")
        return self




class BoxSectionConfig(Strict):
    """Rectangular steel box section of a beam (defaults are set where it is used)."""

    width: float = Field(gt=0, description="m")
    height: float = Field(gt=0, description="m")
    wall: float = Field(gt=0, description="wall thickness, m")

    @model_validator(mode="after")
    def _wall_fits(self):
        if 2 * self.wall >= min(self.width, self.height):
            raise ValueError("wall: thicker than half the section")
        return self


class MaterialConfig(Strict):
    E: float = Field(2.1e11, gt=0, description="Young's modulus, Pa")
    G: float = Field(8.1e10, gt=0, description="shear modulus, Pa")
    density: float = Field(7850.0, gt=0, description="kg/m^3")
    damping_ratio: float = Field(0.02, ge=0, lt=1, description="structural damping of the first mode")


class ProblemBase(Strict):
    """Keys every problem file has: the device, the horizon and its grid, the vessel."""

    device: str
    name: str = ""
    horizon_s: float = Field(60.0, gt=0, description="t_k, s")
    interval_s: float = Field(0.1, gt=0, description="length of one shooting interval, s")
    steps_per_interval: int = Field(2, ge=1, le=100, description="RK4 steps per interval")
    vessel: VesselConfig = VesselConfig()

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
    def _grid(self):
        if self.horizon_s < self.interval_s:
            raise ValueError(f"horizon_s: {self.horizon_s} s is shorter than one interval "
                             f"(interval_s = {self.interval_s} s)")
        n = self.horizon_s / self.interval_s
        if abs(n - round(n)) > 1e-6 * n:
            raise ValueError(f"horizon_s: {self.horizon_s} s is not a whole number of "
                             f"intervals of {self.interval_s} s")
        return self
