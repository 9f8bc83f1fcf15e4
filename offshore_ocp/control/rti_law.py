"""The real-time iteration (``control/rti.py``) as a law of the loop engine
(``control/loop_engine.py``): one period of the MPC in CasADi operations, so that the MPC
runs compiled and batched like the PID.

One period, from what the law is given:

    1. the delayed state estimate x (the plant's states ``delay`` periods old) is carried to
       now with the controller's model and the commands it has itself applied since (its
       memory holds the last ``delay`` commands);
    2. the RTI's memory is started from x and the motion on the first period (a rollout
       with zero controls), and prepared (the linearisation at the shifted plan);
    3. the feedback phase solves the QP; a QP that fails leaves the prepared plan;
    4. the drives' limiter is applied to the first control.

The motion over the delay and the horizon comes in as the law's inputs per period (the
predictor's output is made from the MRU's record alone, so it is an input of the loop,
computed by :func:`prediction_columns`): ``delay`` flags of the carry steps that apply,
the motion of the ``delay`` carry intervals and of the horizon's N intervals.
"""
import casadi as ca
import numpy as np

from ..ocp.compile_cache import compiled as compiled_function


class RtiLaw:
    """``step(t, m, memory, inputs) -> (command, next memory, [QP ok, raw command])``.

    ``rti``: a :class:`~offshore_ocp.control.rti.RealTimeIteration`; ``step_model``: the
    Function (x, u, p) -> x over one period of the delay carry-forward; ``limiter``: the
    Function (x, u) -> command; ``state_names``: the measured names of the model's states,
    in order; ``compile``: evaluate the phases as C built through the compile cache."""

    symbol = ca.MX
    log_names = ("qp_ok", "raw_command")

    def __init__(self, rti, step_model, limiter, state_names, delay_periods, compile=False):
        L = rti.layout
        self.layout, self.fixed_values = L, np.asarray(rti.fixed_values, float)
        self.state_names, self.delay = tuple(state_names), int(delay_periods)
        f = rti.functions
        pieces = {"start": f["start"], "prepare": f["prepare"], "qp_data": f["qp_data"], "finish": f["finish"],
                  "step_model": step_model, "limiter": limiter}
        if compile:
            pieces = {name: compiled_function(fn, ("-O2",)) for name, fn in pieces.items()}
        self.f, self.qp = pieces, f["qp"]
        self.sizes = (L.nw, L.nw, L.N * L.nx, L.nd * L.N, self.delay * L.nu, 1)
        self.n_state = int(sum(self.sizes))
        self.n_inputs = self.delay + L.nd * (self.delay + L.N)

    def initial_state(self):
        return np.zeros(self.n_state)

    def _params(self, column):
        """The model's parameters for one interval's motion ``column`` (symbolic)."""
        L = self.layout
        entries = [None] * L.n_params
        for j, i in enumerate(L.fixed_index):
            entries[i] = ca.MX(float(self.fixed_values[j]))
        for j, i in enumerate(L.stage_index):
            entries[i] = column[j]
        return ca.vertcat(*entries)

    def _carry(self, x, history, mask, motion):
        """x carried over the delay's periods whose flag is set, with the commands applied then."""
        nu = self.layout.nu
        for i in range(self.delay):
            moved = self.f["step_model"](x, history[i * nu:(i + 1) * nu], self._params(motion[:, i]))
            x = ca.if_else(mask[i] > 0.5, moved, x)
        return x

    def step(self, t, m, memory, inputs):
        L, d, f = self.layout, self.delay, self.f
        w, lam_x, lam_a, D_bar, history, started = ca.vertsplit(memory, np.cumsum((0,) + self.sizes).tolist())
        mask = inputs[:d]
        motion = ca.reshape(inputs[d:], L.nd, d + L.N)
        pf = ca.DM(self.fixed_values)
        x = self._carry(ca.vertcat(*[m[n] for n in self.state_names]), history, mask, motion)
        D = motion[:, d:]
        first = started < 0.5
        wbar = ca.if_else(first, f["start"](x, D, pf), w, True)
        D_bar = ca.if_else(first, ca.vec(D), D_bar)
        D_bar = ca.reshape(D_bar, L.nd, L.N)
        Jr, Jg, H, r, c, Rd, Gd = f["prepare"](wbar, D_bar, pf)
        g, b, lo, hi = f["qp_data"](x, D, D_bar, wbar, Jr, r, c, Rd, Gd)
        sol = self.qp(h=H, g=g, a=Jg, lba=b, uba=b, lbx=lo, ubx=hi, x0=ca.DM.zeros(L.nw), lam_x0=lam_x,
                      lam_a0=lam_a)
        u, ok, _, w_next, lx, la, D_next = f["finish"](wbar, D, lam_x, lam_a, Jg, b, lo, hi, sol["x"],
                                                       sol["lam_x"], sol["lam_a"])
        command = f["limiter"](x, u)
        history_next = ca.vertcat(history[L.nu:, 0], command) if d else history
        memory_next = ca.vertcat(w_next, lx, la, ca.vec(D_next), history_next, 1.0)
        return command, memory_next, ca.vertcat(ok, u)


def predictions(predictor, seen, n):
    """(values, rates) of ``predictor`` at each sample of ``seen``, len(seen) x (n + 1) x
    channels: at once where the predictor can (``predict_many``), else one by one."""
    many = getattr(predictor, "predict_many", None)
    if many is not None:
        return many(seen, n)
    pairs = [predictor.predict(int(k), n) for k in seen]
    return np.stack([v for v, _ in pairs]), np.stack([r for _, r in pairs])


def prediction_columns(predictor, inputs_from, n_periods, delay_periods, horizon):
    """The law's inputs of every period (rows x n): what ``MpcController`` asks of the
    predictor at period k (the motion from sample max(k - delay, 0) over delay + N
    intervals), laid out as :class:`RtiLaw` reads it."""
    d, N, n = int(delay_periods), int(horizon), int(n_periods)
    seen = np.maximum(np.arange(n) - d, 0)
    values, rates = predictions(predictor, seen, d + N)
    columns = None
    for k in range(n):
        motion = inputs_from(values[k], rates[k])        # intervals seen .. seen + d + N - 1
        rows = motion.shape[0]
        if columns is None:
            columns = np.zeros((d + rows * (d + N), n))
        lag = k - seen[k]                                # carry steps that apply (the last ones)
        columns[d - lag:d, k] = 1.0
        carry = np.zeros((rows, d))
        carry[:, d - lag:] = motion[:, :lag]
        columns[d:d + rows * d, k] = carry.ravel(order="F")
        columns[d + rows * d:, k] = motion[:, lag:lag + N].ravel(order="F")
    return columns


