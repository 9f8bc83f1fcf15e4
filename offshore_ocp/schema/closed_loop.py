"""Schema pieces of ``ocp simulate`` that every device's closed loop shares."""
from typing import Literal

from pydantic import Field, StrictBool, model_validator

from .common import Strict
from .numbers import Count, Finite


class PlantMismatchConfig(Strict):
    """How the simulated plant differs from the controller's model."""

    rope_stiffness_factor: Finite = Field(0.8, ge=0.1, le=10, description="plant rope EA / model rope EA, -")
    load_mass_factor: Finite = Field(1.1, ge=0.1, le=10, description="plant load mass / model load mass, -")


class MruNoiseConfig(Strict):
    """White noise on the motion reference unit's channels (seeded by the sea state's seed)."""

    position_m: Finite = Field(0.01, ge=0, le=1, description="standard deviation of the position noise, m")
    velocity_m_s: Finite = Field(0.01, ge=0, le=1, description="standard deviation of the velocity noise, m/s")
    acceleration_m_s2: Finite = Field(0.02, ge=0, le=2, description="standard deviation of the acceleration noise, "
                                                                    "m/s^2")
    angle_rad: Finite = Field(0.0005, ge=0, le=0.1, description="standard deviation of the roll, pitch and yaw noise "
                                                                "(devices fed the six DOFs), rad")
    angle_rate_rad_s: Finite = Field(0.0005, ge=0, le=0.1, description="standard deviation of the angle rates' noise "
                                                                       "(devices fed the six DOFs), rad/s")


class MultistepConfig(Strict):
    """Direct multi-step least squares on the MRU's values, rates (and accelerations)."""

    order: Count | None = Field(None, ge=4, le=60, description="samples of each record in the regressor; null: "
                                                               "half the motion's mean zero-crossing period, -")
    cross_order: Count = Field(0, ge=0, le=60, description="samples of each other channel's records in a channel's "
                                                           "regressor (a vessel's DOFs answer the same waves); 0: "
                                                           "every channel on its own, -")
    window_s: Finite = Field(300.0, ge=1, le=3600, description="length of the record fitted to (shorter at the "
                                                               "start: the MRU's history), s")
    refit_s: Finite = Field(10.0, ge=0.01, le=600, description="time between refits, s")


class KalmanConfig(Strict):
    """Kalman filter and prediction on damped oscillators identified from the MRU spectrum."""

    modes: Count = Field(12, ge=1, le=64, description="oscillators per channel, -")
    window_s: Finite = Field(300.0, ge=1, le=3600, description="length of the record the spectrum is taken "
                                                               "from, s")
    refit_s: Finite = Field(10.0, ge=0.01, le=600, description="time between identifications, s")
    burn_in_s: Finite = Field(60.0, ge=0.1, le=3600, description="record the filter is run over from rest after "
                                                                 "an identification, s")


class AutoregressiveConfig(Strict):
    """AR(p) per channel fitted for the one-step error: the reference predictor."""

    order: Count = Field(24, ge=1, le=200, description="AR model order, samples")
    window_s: Finite = Field(120.0, ge=1, le=3600, description="length of the record the AR model is fitted to, s")
    refit_s: Finite = Field(10.0, ge=0.01, le=600, description="time between AR refits, s")


class MpcConfig(Strict):
    """The model predictive controller: multiple shooting over a receding horizon, one
    interval per controller period, the vessel motion from a predictor."""

    horizon_s: Finite = Field(3.0, gt=0, le=60, description="prediction horizon, a whole number of controller "
                                                            "periods, s")
    steps_per_interval: Count = Field(2, ge=1, le=20, description="RK4 steps per controller period, -")
    solver: Literal["sqp", "sqp-rti", "fatrop", "ipopt"] = Field(
        "sqp", description="sqp (CasADi's sqpmethod, SQP to convergence every sample), sqp-rti (one Gauss-Newton "
                           "SQP iteration per sample, prepared before the measurement: the real-time iteration), "
                           "fatrop (structure-exploiting interior point) or ipopt")
    qp_solver: Literal["hpipm", "qrqp", "osqp", "daqp"] | None = Field(
        None, description="QP solver of sqp and sqp-rti: hpipm (Riccati interior point, sqp-rti only), qrqp, "
                          "osqp or daqp; null: hpipm for sqp-rti, qrqp for sqp")
    qp_max_iter: Count = Field(100, ge=1, le=10000, description="iteration limit of sqp-rti's QP solver, -")
    max_step_ms: Finite | None = Field(
        None, gt=0, le=60000, description="per-step time budget: ipopt and sqp stop at the iteration that would "
                                          "overrun it, sqp-rti applies its prepared plan when the feedback phase "
                                          "overruns it; null: no budget (not with fatrop), ms")
    predictor: Literal["multistep", "kalman", "autoregressive", "perfect"] = Field(
        "multistep", description="the motion over the horizon: multistep (direct multi-step least squares on every "
                                 "measured MRU channel), kalman (a Kalman filter on damped oscillators identified "
                                 "from the recent MRU spectrum), autoregressive (AR per channel fitted for the "
                                 "one-step error, the reference) or perfect (the true future, an upper bound)")
    multistep: MultistepConfig = Field(MultistepConfig(), description="the multistep predictor")
    kalman: KalmanConfig = Field(KalmanConfig(), description="the kalman predictor")
    autoregressive: AutoregressiveConfig = Field(AutoregressiveConfig(), description="the autoregressive predictor")
    hessian: Literal["exact", "gauss-newton"] = Field(
        "exact", description="exact, or gauss-newton: 2 J^T J of the stage residuals (convex SQP subproblems); "
                             "fatrop always runs on the exact one")
    max_iter: Count = Field(50, ge=1, le=1000, description="iteration limit per solve, -")
    tol: Finite = Field(1e-6, ge=1e-14, lt=1, description="the solver's convergence tolerance, -")
    jit: StrictBool = Field(False, description="compile the NLP functions with the C compiler (a longer "
                                               "build, faster solves)")


#: plant RK4 steps of one closed loop (duration / period x substeps): each keeps a row of the
#: trajectories (about 25 numbers), so 10 million steps are about 2 GB
MAX_PLANT_STEPS = 10_000_000


class ClosedLoopBase(Strict):
    """The loop's timing, the plant's mismatch and the MRU; a device adds its ``mpc``
    (with its cost weights) and its other controllers."""

    duration_s: Finite = Field(600.0, gt=0, le=36000, description="simulated time, a whole number of periods, s")
    period_s: Finite = Field(0.1, ge=0.001, le=1, description="controller period (0.1 s: 10 Hz), s")
    substeps: Count = Field(10, ge=1, le=100, description="plant RK4 steps per controller period, -")
    delay_s: Finite = Field(0.1, ge=0, le=10, description="measurement delay, a whole number of periods, s")
    history_s: Finite = Field(120.0, ge=0, le=36000, description="MRU record before t = 0 (the predictor's first "
                                                                 "fit), s")
    settle_s: Finite = Field(20.0, ge=0, le=36000, description="start-up left out of the efficiency and the errors, s")
    plant: PlantMismatchConfig = Field(PlantMismatchConfig(), description="how the plant differs from the "
                                                                          "controller's model")
    mru_noise: MruNoiseConfig = Field(MruNoiseConfig(), description="noise on the motion reference unit")
    mpc: MpcConfig = Field(MpcConfig(), description="the model predictive controller")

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
        steps = round((self.duration_s + self.history_s) / self.period_s) * self.substeps
        if steps > MAX_PLANT_STEPS:
            raise ValueError(f"duration_s: (duration_s + history_s) / period_s x substeps = {steps:,} plant steps, "
                             f"more than {MAX_PLANT_STEPS:,} (about 2 GB of trajectories)")
        m = self.mpc
        if m.qp_solver is not None and m.solver not in ("sqp", "sqp-rti"):
            raise ValueError(f"mpc.qp_solver: applies to solver sqp or sqp-rti, not {m.solver}")
        if m.qp_solver == "hpipm" and m.solver == "sqp":
            raise ValueError("mpc.qp_solver: hpipm needs the stage layout of sqp-rti's QPs; use solver sqp-rti")
        if m.max_step_ms is not None and m.solver == "fatrop":
            raise ValueError("mpc.max_step_ms: fatrop cannot be stopped at a deadline; use sqp, sqp-rti or ipopt")
        ar = self.mpc.autoregressive
        if ar.window_s / self.period_s <= 2 * ar.order:
            raise ValueError(f"mpc.autoregressive.window_s: {ar.window_s} s holds too few samples "
                             f"for an AR({ar.order}) fit")
        return self
