"""The common shape of every symbolic model.

A model is an explicit ODE ``xdot = rhs(t, x, u, p)`` over named states ``x``, named
controls ``u`` and named parameters ``p`` (with default values), plus named outputs
``y(t, x, u, p)`` (load position, rope tension, ...). Nothing here knows which
transcription or solver will use it.

``chains`` names the integrator chains a control drives: ``{"drum_acceleration":
("drum_speed", "drum_angle")}`` says d(drum_speed)/dt = drum_acceleration and
d(drum_angle)/dt = drum_speed. A drive written for the chain's last state (a spline
of the drum angle, say) then also fixes the chain's initial values.

``complete_initial`` (optional) is a pair (CasADi Function x0 -> x0, names of the states it
sets) that makes a start state consistent once the drive functions' initial values are known (a
load that starts moving with the rope's end point, say).
"""
import casadi as ca
import numpy as np


class Symbols:
    """Named access to the elements of a CasADi column vector: ``model.x["load_z"]``."""

    def __init__(self, vector, names):
        self.vector = vector
        self.names = tuple(names)
        if len(set(self.names)) != len(self.names):
            raise ValueError(f"duplicate names in {self.names}")
        if vector.numel() != len(self.names):
            raise ValueError(f"{vector.numel()} symbols but {len(self.names)} names")

    def __getitem__(self, name):
        return self.vector[self.index(name)]

    def __contains__(self, name):
        return name in self.names

    def __iter__(self):
        return iter(self.names)

    def __len__(self):
        return len(self.names)

    def index(self, name):
        try:
            return self.names.index(name)
        except ValueError:
            raise KeyError(f"{name!r} is not one of {list(self.names)}") from None


def _symbol_names(vector, default_prefix):
    names = []
    for i in range(vector.numel()):
        element = vector[i]
        names.append(element.name() if element.is_symbolic() else f"{default_prefix}{i}")
    return names


class Model:
    """Explicit ODE with named states, controls, parameters and outputs."""

    def __init__(self, name, t, x, u, p, xdot, state_names, control_names,
                 param_names=(), param_values=(), outputs=None, chains=None, x0=None,
                 complete_initial=None):
        self.name = name
        self.t = t
        self.x = Symbols(x, state_names)
        self.u = Symbols(u, control_names)
        self.p = Symbols(p, param_names)
        self.param_values = np.asarray(param_values, dtype=float).reshape(-1)
        if self.param_values.size != len(self.p):
            raise ValueError("one default value is needed for each parameter")
        self.xdot = xdot
        outputs = dict(outputs or {})
        self.y = dict(outputs)
        self.chains = dict(chains or {})
        for control, states in self.chains.items():
            self.u.index(control)
            for s in states:
                self.x.index(s)
        args = [t, x, u, p]
        self.rhs = ca.Function("rhs", args, [xdot], ["t", "x", "u", "p"], ["xdot"])
        self.output_names = tuple(outputs)
        y_stack = ca.vertcat(*outputs.values()) if outputs else ca.SX(0, 1)
        self.outputs = ca.Function("outputs", args, [y_stack], ["t", "x", "u", "p"], ["y"])
        self.x0 = np.zeros(len(self.x)) if x0 is None else np.asarray(x0, dtype=float)
        self.complete_initial = complete_initial
        if complete_initial is not None:
            fn, names = complete_initial
            for n in names:
                self.x.index(n)
            self.x0 = np.asarray(fn(self.x0), dtype=float).ravel()
        self.rest = None          # the device's description of the model at rest, if it has one

    @property
    def nx(self):
        return len(self.x)

    @property
    def nu(self):
        return len(self.u)

    @property
    def symbols(self):
        """(t, x, u, p) as the argument list of functions of the model's symbols."""
        return [self.t, self.x.vector, self.u.vector, self.p.vector]

    def function(self, name, expr):
        """A CasADi Function of (t, x, u, p) for an expression in the model's symbols."""
        return ca.Function(name, self.symbols, [expr])

    @classmethod
    def from_casadi(cls, x, u, xdot, p=None, outputs=None, t=None, name="custom",
                    state_names=None, control_names=None, param_names=None,
                    param_values=None, chains=None, x0=None):
        """Wrap a user's CasADi ODE. Names default to the symbols' own names."""
        t = ca.SX.sym("t") if t is None else t
        p = ca.SX(0, 1) if p is None else p
        if p.numel() and param_values is None:
            raise ValueError("from_casadi: param_values are needed when p is given")
        return cls(
            name, t, x, u, p, xdot,
            state_names or _symbol_names(x, "x"),
            control_names or _symbol_names(u, "u"),
            param_names or _symbol_names(p, "p"),
            () if param_values is None else param_values,
            outputs, chains, x0,
        )
