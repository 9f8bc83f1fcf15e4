"""What every receding-horizon controller shares: the layout of its decision variables
stage by stage, w = [x_0, u_0, x_1, u_1, ..., x_N], the split of the model's parameters
into fixed ones and per-interval inputs (the predicted motion), the bounds, the first
guess and the shift of a plan by one interval.

Both the NLP controller (``control/mpc.py``, one NLP solved per sample) and the real-time
iteration (``control/rti.py``, one QP per sample) are built on it.
"""
import casadi as ca
import numpy as np

from ..ocp.interval import rk4_interval


def interval_function(model, h, steps):
    """SX Function (x, u, p) -> x after ``steps`` RK4 steps over <0, h> with u held."""
    x = ca.SX.sym("x", model.nx)
    u = ca.SX.sym("u", model.nu)
    p = ca.SX.sym("p", len(model.p))
    return rk4_interval("F", lambda t, s: model.rhs(t, s, u, p), h, steps, {"x": x, "u": u, "p": p}, x)


class HorizonLayout:
    """N intervals of length h on ``model``; ``stage_inputs`` name the parameters that
    change per interval; bounds {name: (lo, hi)} on states and controls."""

    def __init__(self, model, intervals, interval, stage_inputs, steps=1, state_bounds=None,
                 control_bounds=None):
        if int(intervals) < 1 or int(steps) < 1 or not interval > 0:
            raise ValueError("intervals and steps must be >= 1, interval > 0")
        self.model, self.N, self.h = model, int(intervals), float(interval)
        names = list(model.p.names)
        for n in stage_inputs:
            if n not in names:
                raise KeyError(f"stage input {n!r} is not a parameter of {model.name}")
        self.n_params = len(names)
        self.stage_index = np.array([names.index(n) for n in stage_inputs], dtype=int)
        self.fixed_index = np.array([i for i in range(len(names)) if i not in self.stage_index], dtype=int)
        self.fixed_values = np.asarray(model.param_values, dtype=float)[self.fixed_index]
        self.nx, self.nu, self.nd = model.nx, model.nu, self.stage_index.size
        self.F = interval_function(model, self.h, int(steps))
        self.stride = self.nu + self.nx
        self.nw = self.nx + self.N * self.stride
        self._bounds(state_bounds or {}, control_bounds or {})

    def _bounds(self, state_bounds, control_bounds):
        nx, nu, model = self.nx, self.nu, self.model
        xlo, xhi = np.full(nx, -np.inf), np.full(nx, np.inf)
        for n, (lo, hi) in state_bounds.items():
            i = model.x.index(n)
            xlo[i], xhi[i] = lo, hi
        ulo, uhi = np.full(nu, -np.inf), np.full(nu, np.inf)
        for n, (lo, hi) in control_bounds.items():
            i = model.u.index(n)
            ulo[i], uhi[i] = lo, hi
        self.x_bounds, self.u_bounds = (xlo, xhi), (ulo, uhi)
        stage_lo, stage_hi = np.r_[ulo, xlo], np.r_[uhi, xhi]
        self.lbw = np.r_[np.full(nx, -np.inf), np.tile(stage_lo, self.N)]   # x_0 is set by the measurement
        self.ubw = np.r_[np.full(nx, np.inf), np.tile(stage_hi, self.N)]

    def parameter_matrix(self, D, pf):
        """The model's parameters per interval (n_params x N) from the stage inputs D
        (nd x N) and the fixed values pf, symbolic (SX or MX)."""
        P = type(D)(self.n_params, self.N)
        P[self.fixed_index.tolist(), :] = ca.repmat(pf, 1, self.N)
        P[self.stage_index.tolist(), :] = D
        return P

    def split(self, w):
        """States (nx x N+1) and controls (nu x N) of a symbolic w."""
        nx, nu, N = self.nx, self.nu, self.N
        stages = ca.reshape(w[nx:], self.stride, N)
        return ca.horzcat(w[:nx], stages[nu:, :]), stages[:nu, :]

    def model_params(self, fixed_values, stage_values):
        """The model's whole parameter vector from its fixed values and one interval's inputs."""
        p = np.empty(self.fixed_index.size + self.stage_index.size)
        p[self.fixed_index] = fixed_values
        p[self.stage_index] = stage_values
        return p

    def initial_guess(self, x_hat, stage_values, fixed_values):
        """The first solve's start: zero controls and the states they give (a rollout of
        the model over the horizon with this solve's inputs)."""
        nu = self.nu
        w, x = [x_hat], x_hat
        for k in range(self.N):
            x = np.asarray(self.F(x, np.zeros(nu), self.model_params(fixed_values, stage_values[:, k]))).ravel()
            if not np.all(np.isfinite(x)):
                x = w[-1]
            w += [np.zeros(nu), x]
        return np.concatenate(w)

    def shift(self, w):
        """A plan one interval on, its last (u, x) repeated."""
        return np.r_[w[self.stride:], w[-self.stride:]]   # [x_1, u_1, ..., x_N, u_{N-1}, x_N]

    def check_stage_values(self, stage_values):
        d = np.asarray(stage_values, dtype=float)
        if d.shape != (self.nd, self.N):
            raise ValueError(f"stage_values must be {self.nd} x {self.N}, not {d.shape}")
        return d

    def trajectories(self, w):
        """States (nx x N+1) and controls (nu x N) of a numeric w."""
        nx, nu, s = self.nx, self.nu, self.stride
        xs = np.column_stack([w[:nx]] + [w[nx + k * s + nu: nx + (k + 1) * s] for k in range(self.N)])
        us = np.column_stack([w[nx + k * s: nx + k * s + nu] for k in range(self.N)])
        return xs, us
