"""Simplified offshore jib crane with the auxiliary stabilising system (Table 10.1, Fig. 10.18).

The hoist rope runs from the jib tip G along a stiff element of length L_D to its end D,
then to the load L. Tilting the element by theta (radial, in the jib's vertical plane) and
gamma (tangential) moves D; turning the drum by alpha pays rope in or out. In the jib-tip
frame {G} of (10.52), whose z' axis points down, D is (10.50)

    z'_D = L_D cos(theta) cos(gamma) / sqrt(1 - sin^2(theta) sin^2(gamma)),
    x'_D = z'_D tan(theta),  y'_D = z'_D tan(gamma),

and r_D = T_P(t) T_G r'_D with T_P the pedestal frame on the moving deck (R_P of (10.51),
the deck rotation of (10.41); the pedestal's jib foot at ``pedestal`` in deck axes) and
T_G the constant jib transform (10.52) for slewing angle phi and luffing angle psi.

Newton's law for the load particle (Table 10.1):

    m_L r_L'' = S (r_D - r_L) / L_DL + F + m_L g,
    S = c_l (L_DL + L_D - L_0 + alpha r_B) + b_l (L_DL' + alpha' r_B),  c_l = E A / (L_0 - alpha r_B)

(Table 10.1 writes the damping term with L_DL where its rate is meant, and z_D - y_L for
z_D - z_L in L_DL; both corrected here). The rope only pulls (S >= 0). F is a linear
horizontal drag on the load, our reading of the document's hydrodynamic F and T.
The three drives are kinematic: their accelerations are the controls. The load starts
at its rest position r_L0 (drives at zero) moving with the rope's end D, the rope neither
stretching nor slackening: v_L = v_D + r_B alpha' e, e the unit vector from L to D (with
the drives idle that is the velocity of D).
"""
from dataclasses import dataclass

import casadi as ca
import numpy as np

from ...models.model import Model
from ...motion import deck_rotation
from ...motion.pulley_input import motion_inputs

GRAVITY = 9.81
STATE_NAMES = ("load_x", "load_y", "load_z", "load_vx", "load_vy", "load_vz",
               "drum_angle", "drum_speed", "theta", "theta_rate", "gamma", "gamma_rate")
CONTROL_NAMES = ("drum_acceleration", "theta_acceleration", "gamma_acceleration")
PARAM_NAMES = ("load_mass", "rope_EA", "rope_damping", "drag")
CHAINS = {"drum_acceleration": ("drum_speed", "drum_angle"),
          "theta_acceleration": ("theta_rate", "theta"),
          "gamma_acceleration": ("gamma_rate", "gamma")}


@dataclass(frozen=True)
class JibCraneParameters:
    jib_length: float = 14.0                 # d, m
    luffing_angle: float = np.radians(50.0)  # psi, rad
    slewing_angle: float = 0.0               # phi, rad
    pedestal: tuple = (0.0, 0.0, 1.025)      # jib foot in deck axes, m
    element_length: float = 5.0              # L_D, m
    drum_radius: float = 0.5                 # r_B, m
    rope_EA: float = 1.0e8                   # N
    rope_damping_ratio: float = 0.05         # of critical, rope-load axial mode
    load_mass: float = 1.0e4                 # kg
    load_depth: float = -20.0                # z of the load at rest at t = 0, m
    drag: float = 1.6e4                      # horizontal linear drag, N s/m
    gravity: float = GRAVITY

    def jib_transform(self):
        """T_G of (10.52): rotation (z' down) and the jib tip G in pedestal axes."""
        c, s = np.cos(self.slewing_angle), np.sin(self.slewing_angle)
        d, cp, sp = self.jib_length, np.cos(self.luffing_angle), np.sin(self.luffing_angle)
        rot = np.array([[c, s, 0.0], [s, -c, 0.0], [0.0, 0.0, -1.0]])
        tip = np.array([d * cp * c, d * cp * s, d * sp])
        return rot, tip


def element_end(theta, gamma, length):
    """r'_D of (10.50) in the jib-tip frame {G} (z' down)."""
    st, sg = ca.sin(theta), ca.sin(gamma)
    z = length * ca.cos(theta) * ca.cos(gamma) / ca.sqrt(1 - st**2 * sg**2)
    return ca.vertcat(z * ca.tan(theta), z * ca.tan(gamma), z)


@dataclass(frozen=True)
class JibCraneRest:
    """The crane at rest, as the model was built around it."""

    r_L0: np.ndarray            # the load's rest position (and the goal's target), m
    r_D0: np.ndarray            # the rope's upper end D at rest, m
    L0: float                   # unstretched rope length, m
    rope_stiffness: float       # c0 = EA / L0, N/m
    rope_damping: float         # b0, N s/m
    start_state: object         # with motion inputs: Function inputs -> consistent start state; else None


def point_D(params, motion, t, theta, gamma):
    """Inertial position of D: r_D = T_P(t) T_G r'_D (10.50)-(10.52)."""
    surge, sway, heave, roll, pitch, yaw = motion.dof(t)
    R_P = deck_rotation(roll, pitch, yaw)
    rot_G, tip = params.jib_transform()
    r_pedestal = ca.vertcat(surge, sway, heave) + ca.mtimes(R_P, ca.DM(params.pedestal))
    local = ca.DM(tip) + ca.mtimes(ca.DM(rot_G), element_end(theta, gamma, params.element_length))
    return r_pedestal + ca.mtimes(R_P, local)


def rest_geometry(params, motion):
    """(r_D(0), r_L0, L_0, c_l, b_l) with the drives at zero and the load hanging at rest
    (for a motion given as inputs: at its default inputs, the vessel at rest for a ``DofInput``,
    at the OCP's start for a sampled sea, ``SampledDofMotion``)."""
    t = ca.SX.sym("t")
    symbols, at_rest = motion_inputs(motion)
    rD = ca.Function("rD", [t, *symbols], [point_D(params, motion, t, 0.0, 0.0)])
    r_D0 = np.asarray(rD(0.0, *at_rest)).ravel()
    r_L0 = np.array([r_D0[0], r_D0[1], params.load_depth])
    span = r_D0[2] - params.load_depth
    if span <= 0:
        raise ValueError("the load must hang below the element's end D")
    weight = params.load_mass * params.gravity
    L0 = (span + params.element_length) / (1.0 + weight / params.rope_EA)   # c_l * stretch = m g
    c = params.rope_EA / L0
    b = 2.0 * params.rope_damping_ratio * np.sqrt(c * params.load_mass)
    return r_D0, r_L0, L0, c, b


def jib_crane_model(params: JibCraneParameters, motion) -> Model:
    """``motion``: a vessel motion of time, or a :class:`~offshore_ocp.motion.dof_input.DofInput`
    whose 24 symbols become parameters after the physical ones (t is then local to an interval),
    or a :class:`~offshore_ocp.motion.sampled_dofs.SampledDofMotion` (its 25 symbols likewise,
    t the OCP's own)."""
    t = ca.SX.sym("t")
    x = ca.vertcat(*[ca.SX.sym(n) for n in STATE_NAMES])
    u = ca.vertcat(*[ca.SX.sym(n) for n in CONTROL_NAMES])
    p = ca.vertcat(*[ca.SX.sym(n) for n in PARAM_NAMES])
    inputs = getattr(motion, "symbols", None)
    load_mass, rope_EA, rope_damping, drag = p[0], p[1], p[2], p[3]
    r_L, v_L = x[0:3], x[3:6]
    alpha, alpha_rate, theta, theta_rate, gamma, gamma_rate = x[6], x[7], x[8], x[9], x[10], x[11]
    r_D0, r_L0, L0, c0, b0 = rest_geometry(params, motion)

    r_D = point_D(params, motion, t, theta, gamma)
    v_D = (ca.jacobian(r_D, t) + ca.jacobian(r_D, theta) * theta_rate
           + ca.jacobian(r_D, gamma) * gamma_rate)
    span = r_D - r_L
    L_DL = ca.norm_2(span)
    e = span / L_DL
    r_B = params.drum_radius
    stiffness = rope_EA / (L0 - alpha * r_B)
    stretch = L_DL + params.element_length - L0 + alpha * r_B
    stretch_rate = ca.dot(e, v_D - v_L) + alpha_rate * r_B
    tension_raw = stiffness * stretch + rope_damping * stretch_rate
    tension = ca.fmax(0.0, tension_raw)
    drag_force = -drag * ca.vertcat(v_L[0], v_L[1], 0.0)
    acc = (tension * e + drag_force) / load_mass - ca.vertcat(0, 0, params.gravity)
    xdot = ca.vertcat(v_L, acc, alpha_rate, u[0], theta_rate, u[1], gamma_rate, u[2])
    deviation = r_L - ca.DM(r_L0)
    outputs = {
        "load_x": r_L[0], "load_y": r_L[1], "load_z": r_L[2],
        "D_x": r_D[0], "D_y": r_D[1], "D_z": r_D[2],
        "rope_tension": tension, "rope_tension_raw": tension_raw,
        "dynamic_coefficient": tension / (load_mass * params.gravity),          # eta (10.58)
        "goal_integrand": ca.sumsqr(deviation),                                 # of (10.59)
        "drum_angle": alpha, "theta": theta, "gamma": gamma,
        "drum_speed": alpha_rate, "theta_rate": theta_rate, "gamma_rate": gamma_rate,
        "drum_acceleration": u[0], "theta_acceleration": u[1], "gamma_acceleration": u[2],
        "rope_speed": r_B * alpha_rate,
    }
    # consistent start: the load at r_L0 moving with the rope's end D, the rope neither
    # stretching nor slackening: v_L = v_D + r_B alpha' e (with the drives idle, v_L = v_D)
    x0 = np.concatenate([r_L0, np.zeros(9)])
    names, values = PARAM_NAMES, [params.load_mass, params.rope_EA, b0, params.drag]
    # completed at t = 0 with the motion's default inputs (a DofInput: the vessel at rest; a
    # sampled sea: its first interval), the inputs the rest geometry was taken at
    x0s = ca.SX.sym("x0", len(STATE_NAMES))
    at, values_at = ca.vertcat(t, x), ca.vertcat(0.0, x0s)
    start = None
    if inputs is not None:      # the start is the one of the first interval's inputs
        p = ca.vertcat(p, inputs)
        names, values = names + tuple(motion.names), values + list(motion.default_values)
        at, values_at = ca.vertcat(at, inputs), ca.vertcat(values_at, ca.DM(motion.default_values))
        # the load hanging as at rest, translated with D at tau = 0, moving with it (drives idle)
        idle = ca.vertcat(t, x[6:])
        D0, vD0 = (ca.substitute(v, idle, ca.DM.zeros(idle.shape[0])) for v in (r_D, v_D))
        start = ca.Function("start_state", [inputs], [ca.vertcat(ca.DM(r_L0) + D0 - ca.DM(r_D0), vD0,
                                                                 ca.DM.zeros(6))])
    vL0 = ca.substitute(v_D + r_B * alpha_rate * e, at, values_at)
    complete = (ca.Function("complete_initial", [x0s], [ca.vertcat(x0s[0:3], vL0, x0s[6:])]),
                ("load_vx", "load_vy", "load_vz"))
    model = Model("jib_crane", t, x, u, p, xdot, STATE_NAMES, CONTROL_NAMES, names,
                  values, outputs, chains=CHAINS, x0=x0, complete_initial=complete)
    model.rest = JibCraneRest(r_L0, r_D0, L0, c0, b0, start)
    return model
