"""Schema pieces of ``ocp simulate`` that every device's closed loop shares."""
from typing import Literal

from pydantic import Field, model_validator

from .common import Strict


class PlantMismatchConfig(Strict):
    """How the simulated plant differs from the controller's model."""

    rope_stiffness_factor: float = Field(0.8, gt=0, le=10, description="plant EA / model EA")
    load_mass_factor: float = Field(1.1, gt=0, le=10, description="plant mass / model mass")


class MruNoiseConfig(Strict):
    """White noise on the motion reference unit's channels (seeded by the sea state's seed)."""

    position_m: float = Field(0.01, ge=0)
    velocity_m_s: float = Field(0.01, ge=0)
    acceleration_m_s2: float = Field(0.02, ge=0)
    angle_rad: float = Field(0.0005, ge=0, description="roll, pitch, yaw (devices fed the six DOFs)")
    angle_rate_rad_s: float = Field(0.0005, ge=0)


class MpcConfig(Strict):
    horizon_s: float = Field(3.0, gt=0, le=60, description="prediction horizon, s")
    steps_per_interval: int = Field(2, ge=1, le=20, description="RK4 steps per controller period")
    solver: Literal["ipopt", "fatrop", "sqp"] = Field(
        "sqp", description="sqp: CasADi sqpmethod with the qrqp QP solver")
    predictor: Literal["autoregressive", "perfect"] = "autoregressive"
    ar_order: int = Field(24, ge=1, le=200, description="AR model order (samples)")
    ar_window_s: float = Field(120.0, gt=0, description="fit window, s")
    ar_refit_s: float = Field(10.0, gt=0, description="refit every, s")
    hessian: Literal["exact", "gauss-newton"] = Field(
        "exact", description="gauss-newton: 2 J^T J of the stage residuals (convex SQP subproblems)")
    max_iter: int = Field(50, ge=1, le=1000)
    tol: float = Field(1e-6, gt=0)
    jit: bool = Field(False, description="compile the NLP functions (build +25-80 s, solves 1.5-2x faster)")


class ClosedLoopBase(Strict):
    """The loop's timing, the plant's mismatch and the MRU; a device adds its ``mpc``
    (with its cost weights) and its other controllers."""

    duration_s: float = Field(600.0, gt=0, le=36000)
    period_s: float = Field(0.1, gt=0, le=1, description="controller period (10 Hz)")
    substeps: int = Field(10, ge=1, le=100, description="plant RK4 steps per controller period")
    delay_s: float = Field(0.1, ge=0, description="measurement delay, a whole number of periods")
    history_s: float = Field(120.0, ge=0, description="MRU record before t = 0 (the predictor's first fit)")
    settle_s: float = Field(20.0, ge=0, description="start-up left out of the efficiency")
    plant: PlantMismatchConfig = PlantMismatchConfig()
    mru_noise: MruNoiseConfig = MruNoiseConfig()
    mpc: MpcConfig = MpcConfig()

    @model_validator(mode="after")
    def _whole_periods(self):
        for key in ("delay_s", "duration_s"):
            n = getattr(self, key) / self.period_s
            if abs(n - round(n)) > 1e-6 * max(n, 1):
                raise ValueError(f"{key}: {getattr(self, key)} s is not a whole number of periods "
                                 f"(period_s = {self.period_s} s)")
        n = self.mpc.horizon_s / self.period_s
        if abs(n - round(n)) > 1e-6 * max(n, 1) or round(n) < 1:
            raise ValueError(f"mpc.horizon_s: {self.mpc.horizon_s} s is not a whole number of "
                             f"periods (period_s = {self.period_s} s)")
        if self.settle_s >= self.duration_s:
            raise ValueError("settle_s: must be shorter than duration_s")
        if self.mpc.ar_window_s / self.period_s <= 2 * self.mpc.ar_order:
            raise ValueError(f"mpc.ar_window_s: {self.mpc.ar_window_s} s holds too few samples "
                             f"for an AR({self.mpc.ar_order}) fit")
        return self
