"""The controller and the plant of a loop engine (``control/loop_engine.py``) as two FMU
components that, connected in a fixed-step co-simulation, give the engine's numbers.

A fixed-step master moves every connection by one step: what the plant outputs at t_k
reaches the controller's inputs for its step from t_k, and the command the controller
outputs at t_{k+1} drives the plant over <t_{k+1}, t_{k+2}>. The controller FMU therefore
computes at its step from t_k the engine's command of period k + 1, which sees the
measurement of period k + 1 - delay: its buffer holds the last ``delay`` measurements as
the engine's does, and a delay of at least one period is needed (with none, the command
would depend on the measurement of its own instant: an algebraic loop between the FMUs).

Controller: state [t, law memory, buffer of delay measurements (oldest first)];
``init`` (m_0) fills the buffer with m_0 and gives u_0 as the engine does (the law sees
m_0 until m_d); ``step`` (m_k) appends m_k and gives u_{k+1} at t_{k+1}.

Plant: state x; ``init`` gives the measurement at t = 0 (with u = 0, as the engine's first
measurement) and its outputs; ``step`` integrates the period with the command held (RK4,
``substeps``) and gives the measurement and outputs at t_{k+1} with that command. Column k
of its table is the engine's column of period k: the plant's motion inputs, then the MRU's
channels as measured.
"""
import casadi as ca
import numpy as np

from ..control.period_step import period_step_function


def read_names(law, names, n_state, sym):
    """The measured ``names`` the law's command or memory depends on, in order."""
    m = sym.sym("m", len(names))
    c = sym.sym("c", n_state)
    u, c_next, _ = law.step(sym(0.0), dict(zip(names, ca.vertsplit(m))), c)
    depends = ca.Function("depends", [m, c], [ca.vertcat(u, c_next)])
    sparsity = depends.sparsity_jac(0, 0)
    used = {int(j) for j in sparsity.get_col()} if sparsity.nnz() else set()
    return tuple(n for j, n in enumerate(names) if j in used)


def controller_functions(identifier, law, names, par, period, delay):
    """(init, step) of ``law`` (built on the parameter symbols ``par``) reading ``names``."""
    sym = getattr(law, "symbol", ca.SX)
    nm, d, nc = len(names), int(delay), int(law.n_state)
    if d < 1:
        raise ValueError("closed_loop.delay_s: the controller FMU needs a delay of at least one period "
                         "(a fixed-step co-simulation delays every connection by one step)")
    m = sym.sym("m", nm)
    t = sym.sym("t")
    c = sym.sym("c", nc)
    buf = sym.sym("buf", nm * d)
    seen = dict(zip(names, ca.vertsplit(buf[:nm])))
    u, c_next, _ = law.step(t, seen, c)
    law_step = ca.Function("law_step", [t, buf, c, par], [ca.vertcat(u), c_next])

    buf0 = ca.repmat(m, d, 1)
    u0, c1 = law_step(0.0, buf0, ca.DM(law.initial_state()), par)
    empty = sym.sym("column", 0)
    init = ca.Function(f"{identifier}_init", [m, par, empty], [ca.vertcat(period, c1, buf0), u0],
                       ["inputs", "parameters", "column"], ["state", "outputs"])

    state = sym.sym("state", 1 + nc + nm * d)
    t_now, mem, old = state[0], state[1:1 + nc], state[1 + nc:]
    pushed = ca.vertcat(old[nm:], m)
    u1, c2 = law_step(t_now, pushed, mem, par)
    step = ca.Function(f"{identifier}_step", [state, m, par, empty, sym.sym("next_column", 0)],
                       [ca.vertcat(t_now + period, c2, pushed), u1],
                       ["state", "inputs", "parameters", "column", "next_column"], ["next_state", "outputs"])
    return init, step, 1 + nc + nm * d


def plant_functions(identifier, model, period, substeps, measured, n_sensors, n_inputs, fixed, x0, extra):
    """(init, step) of the plant ``model`` whose last ``n_inputs`` parameters are per-period
    inputs (its time local to the period), ``fixed`` the others' values; the outputs are the
    ``measured`` states/outputs, the ``n_sensors`` MRU channels of the column, then the
    model's outputs named in ``extra``."""
    step_plant = period_step_function(model, period, substeps)
    ni, ns = int(n_inputs), int(n_sensors)
    x = ca.SX.sym("x", model.nx)
    u = ca.SX.sym("u", model.nu)
    col = ca.SX.sym("column", ni + ns)
    col_next = ca.SX.sym("next_column", ni + ns)
    par = ca.SX.sym("parameters", 0)
    fixed = ca.DM(np.asarray(fixed, float))

    def outputs(xq, uq, column):
        p = ca.vertcat(fixed, column[:ni])
        y = model.outputs(0.0, xq, uq, p)
        index = {n: i for i, n in enumerate(model.output_names)}
        states = [xq[model.x.index(n)] if n in model.x else y[index[n]] for n in measured]
        return ca.vertcat(*states, column[ni:ni + ns], *[y[index[n]] for n in extra])

    x_next = step_plant(0.0, x, u, ca.vertcat(fixed, col[:ni]))[0]
    x0 = ca.DM(np.asarray(x0, float))
    init = ca.Function(f"{identifier}_init", [u, par, col], [x0, outputs(x0, ca.DM.zeros(model.nu), col)],
                       ["inputs", "parameters", "column"], ["state", "outputs"])
    step = ca.Function(f"{identifier}_step", [x, u, par, col, col_next], [x_next, outputs(x_next, u, col_next)],
                       ["state", "inputs", "parameters", "column", "next_column"], ["next_state", "outputs"])
    return init, step, model.nx


def table_functions(identifier, n_rows):
    """(init, step) of a component that outputs its table's column k at t_k (a replay)."""
    col = ca.SX.sym("column", n_rows)
    col_next = ca.SX.sym("next_column", n_rows)
    none = ca.SX.sym("inputs", 0)
    init = ca.Function(f"{identifier}_init", [none, ca.SX.sym("parameters", 0), col], [ca.SX(0, 1), col],
                       ["inputs", "parameters", "column"], ["state", "outputs"])
    step = ca.Function(f"{identifier}_step", [ca.SX.sym("state", 0), none, ca.SX.sym("parameters", 0), col, col_next],
                       [ca.SX(0, 1), col_next], ["state", "inputs", "parameters", "column", "next_column"],
                       ["next_state", "outputs"])
    return init, step, 0
