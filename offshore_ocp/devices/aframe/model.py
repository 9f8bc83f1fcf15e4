"""Simplified A-frame: rigid frame, flexible tension-only rope, load as a particle.

Eqs. (10.40)-(10.42). The frame is rigid and fixed to the deck, so the drum centre H
and the pulley S are ship-fixed points moved by T_D(t) of (10.41). The rope runs from
the drum over the pulley to the load L; its stretch is (10.42)

    Delta_R = |HS| + |SL| - l_0 + r_H phi_H,

so a positive drum angle hauls rope in. The rope is a spring-damper in series along
SL with stiffness c_R = EA / l, l = l_0 - r_H phi_H the unstretched length paid out,
and damping d_R; it only pulls: S = max(0, c_R Delta_R + d_R Delta_R') (slack switch).
The drum is driven kinematically: its acceleration is the control.
Lagrange's equations for T, V, D of (10.42) give Newton's law for the load particle:

    m_L r_L'' = S (r_S - r_L)/|r_S - r_L| - m_L g e_z.

No water damping and no rope mass, as in the document.
"""
from dataclasses import dataclass

import casadi as ca
import numpy as np

from ...models.model import Model

GRAVITY = 9.81

STATE_NAMES = ("load_x", "load_y", "load_z", "load_vx", "load_vy", "load_vz",
               "drum_angle", "drum_speed")
CONTROL_NAMES = ("drum_acceleration",)
PARAM_NAMES = ("load_mass", "rope_EA", "rope_damping")


@dataclass(frozen=True)
class AFrameParameters:
    """Geometry (ship frame at rest = inertial frame, x aft, z up) and rope/load data, SI."""

    pulley: tuple = (5.0, 0.0, 13.0)
    drum_centre: tuple = (-12.0, 0.0, 4.0)
    drum_radius: float = 1.0
    rope_EA: float = 5.0265e8
    rope_damping: float = 1.557e4
    load_mass: float = 1.0e5
    load_start: tuple = (5.0, 0.0, -300.0)
    gravity: float = GRAVITY

    @property
    def geometric_length(self):
        """|HS| + |SL| at t = 0 with the load at its start position."""
        H, S, L = (np.asarray(v, dtype=float) for v in (self.drum_centre, self.pulley, self.load_start))
        return float(np.linalg.norm(S - H) + np.linalg.norm(S - L))

    @property
    def unstretched_length(self):
        """l_0 that holds the load in static equilibrium at its start: EA (L - l_0)/l_0 = m g."""
        return self.geometric_length / (1.0 + self.load_mass * self.gravity / self.rope_EA)

    @property
    def rope_stiffness(self):
        """c_R = EA / l_0 at the start."""
        return self.rope_EA / self.unstretched_length

    @property
    def static_stretch(self):
        """m g / c_R: the stretch holding the load at rest."""
        return self.load_mass * self.gravity / self.rope_stiffness

    @property
    def natural_frequency(self):
        """Undamped angular frequency of the load bouncing on the rope, sqrt(c_R / m_L), rad/s."""
        return float(np.sqrt(self.rope_stiffness / self.load_mass))

    @property
    def damping_ratio(self):
        return self.rope_damping / (2.0 * np.sqrt(self.rope_stiffness * self.load_mass))


def aframe_model(params: AFrameParameters, motion) -> Model:
    """Build the symbolic simplified A-frame for given parameters and vessel motion.

    ``motion``: a vessel motion of time (``point``, ``point_velocity``), or a
    :class:`~offshore_ocp.motion.pulley_input.PulleyInput`, whose 12 symbols become
    parameters after the physical ones (the model's t is then the time in an interval)."""
    t = ca.SX.sym("t")
    x = ca.vertcat(*[ca.SX.sym(n) for n in STATE_NAMES])
    u = ca.vertcat(*[ca.SX.sym(n) for n in CONTROL_NAMES])
    p = ca.vertcat(*[ca.SX.sym(n) for n in PARAM_NAMES])
    param_names, param_values = PARAM_NAMES, [params.load_mass, params.rope_EA, params.rope_damping]
    inputs = getattr(motion, "symbols", None)
    if inputs is not None:
        p = ca.vertcat(p, inputs)
        param_names = PARAM_NAMES + tuple(motion.names)
        param_values = param_values + list(motion.default_values)
    load_mass, rope_EA, rope_damping = p[0], p[1], p[2]
    r_load, v_load = x[0:3], x[3:6]
    drum_angle, drum_speed = x[6], x[7]
    r_H = params.drum_radius
    l_0 = params.unstretched_length

    drum_centre = motion.point(t, params.drum_centre)
    pulley = motion.point(t, params.pulley)
    pulley_velocity = motion.point_velocity(t, params.pulley)
    drum_velocity = motion.point_velocity(t, params.drum_centre)

    upper = pulley - drum_centre                      # H -> S, constant for a rigid frame
    upper_length = ca.norm_2(upper)
    span = pulley - r_load                            # L -> S
    span_length = ca.norm_2(span)
    direction = span / span_length
    stretch = upper_length + span_length - l_0 + r_H * drum_angle           # Delta_R (10.42)
    stretch_rate = (ca.dot(upper, pulley_velocity - drum_velocity) / upper_length
                    + ca.dot(direction, pulley_velocity - v_load) + r_H * drum_speed)
    paid_out = l_0 - r_H * drum_angle
    stiffness = rope_EA / paid_out                                          # c_R = EA / l
    tension_raw = stiffness * stretch + rope_damping * stretch_rate
    tension = ca.fmax(0.0, tension_raw)                                     # the rope never pushes
    acc = tension * direction / load_mass - ca.vertcat(0, 0, params.gravity)
    xdot = ca.vertcat(v_load, acc, drum_speed, u[0])

    outputs = {
        "load_x": r_load[0], "load_y": r_load[1], "load_z": r_load[2],
        "rope_tension": tension, "rope_tension_raw": tension_raw,
        "rope_stretch": stretch, "rope_stiffness": stiffness,
        "rope_speed": r_H * drum_speed, "rope_acceleration": r_H * u[0],
        "drum_angle": drum_angle, "drum_speed": drum_speed, "drum_acceleration": u[0],
        "pulley_x": pulley[0], "pulley_y": pulley[1], "pulley_z": pulley[2],
    }
    x0 = np.array([*params.load_start, 0.0, 0.0, 0.0, 0.0, 0.0])
    return Model("aframe", t, x, u, p, xdot, STATE_NAMES, CONTROL_NAMES, param_names,
                 param_values, outputs,
                 chains={"drum_acceleration": ("drum_speed", "drum_angle")}, x0=x0)
