"""The optimal-control problem: model + horizon + drive representation + objective + constraints.

    ocp = Ocp(model, horizon=60.0, intervals=600)
    ocp.minimize_integral((ocp.y["load_z"] + 300) ** 2)
    ocp.bound(ocp.x["drum_speed"], -2.0, 2.0)
    result = ocp.solve(method="ipopt")

Expressions are built from the model's own symbols (``ocp.x``, ``ocp.u``, ``ocp.y``,
``ocp.t``). The problem holds no solver state; the transcriptions in
``multiple_shooting.py`` and ``single_shooting.py`` read it.
"""
import casadi as ca
import numpy as np

from .controls import PiecewiseConstant
from .interval import build_interval


class Bound:
    """lower <= expr <= upper along the trajectory."""

    def __init__(self, name, expr, lower, upper, scale):
        self.name, self.expr = name, expr
        self.lower = -np.inf if lower is None else float(lower)
        self.upper = np.inf if upper is None else float(upper)
        if self.lower > self.upper:
            raise ValueError(f"bound {name!r}: lower {self.lower} above upper {self.upper}")
        finite = [abs(v) for v in (self.lower, self.upper) if np.isfinite(v) and v != 0.0]
        self.scale = float(scale) if scale else (max(finite) if finite else 1.0)


class Ocp:
    """A continuous-time OCP on a uniform grid of shooting intervals."""

    def __init__(self, model, horizon, intervals, steps_per_interval=2):
        horizon, intervals, steps = float(horizon), int(intervals), int(steps_per_interval)
        if not horizon > 0:
            raise ValueError("horizon must be positive")
        if intervals < 1 or steps < 1:
            raise ValueError("intervals and steps_per_interval must be at least 1")
        self.model = model
        self.horizon, self.intervals, self.steps = horizon, intervals, steps
        self.x, self.u, self.y, self.p, self.t = model.x, model.u, model.y, model.p, model.t
        self.param_values = model.param_values.copy()
        self.interval_values = None   # len(p) x N: parameters that change per interval (a sampled motion)
        self.integrals, self.terminals, self.peaks, self.bounds = [], [], [], []
        self.residuals = []       # (name, sqrt(weight) r) of least-squares integrals
        self.x0 = model.x0.copy()
        self.free_initial = set()
        self.drive_functions = {name: PiecewiseConstant(intervals) for name in model.u.names}
        self.setup = None         # what the device built this problem from (its own typed object)
        self.source = None        # the problem file, when the problem came from one

    # ---- building the problem -------------------------------------------------------
    @property
    def interval_length(self):
        return self.horizon / self.intervals

    @property
    def grid(self):
        return np.linspace(0.0, self.horizon, self.intervals + 1)

    def parameter_matrix(self):
        """The model's parameters of every interval, len(p) x N: ``interval_values`` when
        set (a motion given as numbers per interval), else ``param_values`` in each."""
        if self.interval_values is not None:
            P = np.asarray(self.interval_values, dtype=float)
            if P.shape != (len(self.p), self.intervals):
                raise ValueError(f"interval_values must be {len(self.p)} x {self.intervals}, not {P.shape}")
            return P
        return np.repeat(self.param_values.reshape(-1, 1), self.intervals, axis=1)

    def sample_parameters(self, sampled):
        """Give the model's last parameters as numbers per interval (``sampled``, rows x N: a
        motion sampled on the grid); the ones above keep ``param_values`` in every interval."""
        sampled = np.atleast_2d(np.asarray(sampled, dtype=float))
        fixed = self.param_values[:len(self.p) - sampled.shape[0]]
        self.interval_values = np.vstack([np.repeat(fixed.reshape(-1, 1), self.intervals, axis=1), sampled])

    def parameters_at(self, t):
        """The parameter columns at the times ``t`` (the interval holding each; the horizon's
        end in the last)."""
        k = np.clip(np.floor(np.asarray(t, dtype=float) / self.interval_length + 1e-9).astype(int), 0,
                    self.intervals - 1)
        return self.parameter_matrix()[:, k]

    def minimize_integral(self, expr, weight=1.0, name=None):
        """Add weight * int_0^T expr dt."""
        self.integrals.append((name or f"integral{len(self.integrals)}", weight * expr))
        return self

    def minimize_least_squares(self, residual, weight=1.0, name=None):
        """Add weight * int_0^T |residual|^2 dt. Solving with ``hessian="gauss-newton"``
        approximates the Lagrangian's Hessian by 2 int J_r^T J_r dt from these residuals."""
        weight = float(weight)
        if weight < 0:
            raise ValueError(f"least-squares weight {weight}: must not be negative")
        r = ca.vec(residual)
        name = name or f"integral{len(self.integrals)}"
        self.integrals.append((name, weight * ca.sumsqr(r)))
        self.residuals.append((name, np.sqrt(weight) * r))
        return self

    def minimize_terminal(self, expr, weight=1.0, name=None):
        """Add weight * expr(T) (a function of the states and parameters)."""
        self.terminals.append((name or f"terminal{len(self.terminals)}", weight * expr))
        return self

    def minimize_peak(self, expr, weight=1.0, name=None):
        """Add weight * max_t |expr| (an epigraph variable in the NLP), as in (10.37.2)."""
        self.peaks.append((name or f"peak{len(self.peaks)}", expr, float(weight)))
        return self

    def bound(self, expr, lower=None, upper=None, name=None, scale=None):
        """Keep lower <= expr <= upper; a state or a piecewise-constant control becomes a
        variable bound, anything else a path constraint at every integration step."""
        self.bounds.append(Bound(name or f"bound{len(self.bounds)}", expr, lower, upper, scale))
        return self

    def initial_state(self, values=None, free=()):
        """Fix x(0) (dict by name or full vector); names in ``free`` are left to the optimiser."""
        if values is not None:
            if isinstance(values, dict):
                for name, v in values.items():
                    self.x0[self.x.index(name)] = float(v)
            else:
                values = np.asarray(values, dtype=float).reshape(-1)
                if values.size != self.model.nx:
                    raise ValueError(f"initial state needs {self.model.nx} values")
                self.x0 = values.copy()
        for name in free:
            self.x.index(name)
        self.free_initial = set(free)
        return self

    def set_drive(self, control, parametrisation):
        """Represent control ``control`` by a spline / harmonic / piecewise-constant drive."""
        self.u.index(control)
        if parametrisation.order and len(self.model.chains.get(control, ())) < parametrisation.order:
            raise ValueError(f"a drive of order {parametrisation.order} on {control!r} needs an "
                             f"integrator chain of that length in the model")
        self.drive_functions[control] = parametrisation
        return self

    # ---- pieces the transcriptions share -------------------------------------------
    def _symbol_kind(self, expr):
        """('x', i) or ('u', i) if expr is exactly a state or control symbol, else None."""
        for kind, syms in (("x", self.x), ("u", self.u)):
            for i in range(len(syms)):
                if ca.is_equal(expr, syms.vector[i]):
                    return kind, i
        return None

    def variable_bounds(self, as_path=False):
        """Split bounds: state bounds (arrays), pc-control bounds (dict), path Bounds.

        ``as_path=True`` makes every bound a path bound (single shooting checks them all
        along the simulated trajectory)."""
        xlo, xhi = np.full(self.model.nx, -np.inf), np.full(self.model.nx, np.inf)
        ulo, uhi = {}, {}
        path = []
        for b in self.bounds:
            kind = None if as_path else self._symbol_kind(b.expr)
            if kind and kind[0] == "x":
                i = kind[1]
                xlo[i], xhi[i] = max(xlo[i], b.lower), min(xhi[i], b.upper)
            elif kind and isinstance(self.drive_functions[self.u.names[kind[1]]], PiecewiseConstant):
                name = self.u.names[kind[1]]
                ulo[name] = max(ulo.get(name, -np.inf), b.lower)
                uhi[name] = min(uhi.get(name, np.inf), b.upper)
            else:
                path.append(b)
        return (xlo, xhi), (ulo, uhi), path

    def decision_layout(self):
        """[(control name, parametrisation, slice into theta)] in control order."""
        layout, start = [], 0
        for name in self.u.names:
            par = self.drive_functions[name]
            layout.append((name, par, slice(start, start + par.n_decisions)))
            start += par.n_decisions
        return layout

    @property
    def n_decisions(self):
        return sum(par.n_decisions for par in self.drive_functions.values())

    def interval_params(self, theta):
        """W (local sizes stacked x N) as an expression of the decision vector theta."""
        return ca.vertcat(*[par.interval_params(theta[sl]) for _, par, sl in self.decision_layout()])

    def control_law(self):
        layout = self.decision_layout()
        sizes = np.cumsum([0] + [par.local_size for _, par, _ in layout])

        def law(t0, tau, w):
            return ca.vertcat(*[par.local(t0, tau, w[int(sizes[i]):int(sizes[i + 1])])
                                for i, (_, par, _) in enumerate(layout)])
        return law, int(sizes[-1])

    def initial_state_expr(self, theta, free_values=None):
        """x(0) as an expression, and the equality residuals the drive must meet.

        Entries are the fixed values, the drive-given chain values (drum angle and speed at
        t = 0 of a spline or harmonic drive), ``free_values[i]`` for free states (the NLP's
        own x_0 in multiple shooting; the fixed value otherwise), and last the model's
        ``complete_initial`` (a load moving with the rope's end point, say). A chain value
        that meets a fixed (not free) initial value gives a residual to be driven to zero."""
        x0 = [ca.MX(v) for v in self.x0]
        if free_values is not None:
            for name in self.free_initial:
                i = self.x.index(name)
                x0[i] = free_values[i]
        residuals = []
        for name, par, sl in self.decision_layout():
            values = par.chain_initial(theta[sl])
            for state, value in zip(self.model.chains.get(name, ()), values):
                i = self.x.index(state)
                if state not in self.free_initial and ca.depends_on(value, theta):
                    residuals.append(value - self.x0[i])
                if ca.depends_on(value, theta) or state in self.free_initial:
                    x0[i] = value
                else:  # a constant of the drive (an anchored angle, a clamped start)
                    x0[i] = ca.MX(float(ca.Function("c", [theta], [value])(0)))
        x0 = ca.vertcat(*x0)
        if self.model.complete_initial is not None:
            fn, names = self.model.complete_initial
            completed = fn(x0)
            idx = [self.x.index(n) for n in names]
            x0 = ca.vertcat(*[completed[i] if i in idx else x0[i] for i in range(self.model.nx)])
        return x0, (ca.vertcat(*residuals) if residuals else ca.MX(0, 1))

    def functions(self, as_path=False):
        """(integrand, path, peak, terminal) Functions of (t, x, u, p) and the path Bounds."""
        m = self.model
        integrand = m.function("integrand", sum((e for _, e in self.integrals), ca.SX(0)))
        _, _, path = self.variable_bounds(as_path)
        path_f = m.function("path", ca.vertcat(*[b.expr for b in path]) if path else ca.SX(0, 1))
        peak_f = m.function("peaks", ca.vertcat(*[e for _, e, _ in self.peaks]) if self.peaks
                            else ca.SX(0, 1))
        terminal = m.function("terminal", sum((e for _, e in self.terminals), ca.SX(0)))
        return integrand, path_f, peak_f, terminal, path

    def residual_function(self):
        """The stacked least-squares residuals as a Function of (t, x, u, p)."""
        return self.model.function("residuals", ca.vertcat(*[r for _, r in self.residuals])
                                   if self.residuals else ca.SX(0, 1))

    def interval_function(self, steps=None, jit=False, as_path=False):
        integrand, path_f, peak_f, _, _ = self.functions(as_path)
        law, size = self.control_law()
        return build_interval(self.model, law, size, self.interval_length, steps or self.steps,
                              integrand, path_f, peak_f, self.residual_function(), jit=jit)

    # ---- solving --------------------------------------------------------------------
    def solve(self, method="ipopt", **options):
        """Solve; method 'ipopt' / 'sqp' (multiple shooting) or 'nelder-mead' (single shooting)."""
        from .solve import solve
        return solve(self, method, **options)

    def simulate(self, theta=None, steps=None, initial=None):
        """Simulate the drive theta (default: the idle drive, all decisions 0); ``initial``
        gives the start values of free initial states (default: ``self.x0``)."""
        from .single_shooting import simulate
        theta = np.zeros(self.n_decisions) if theta is None else np.asarray(theta, dtype=float)
        return simulate(self, theta, steps=steps, initial=initial)

    def replay(self, result, steps=None):
        """Re-simulate a result's drive from its own start state (free initial states
        included), e.g. at a finer step."""
        start = np.array([result.x[name][0] for name in self.x.names])
        return self.simulate(result.theta, steps=steps, initial=start)
