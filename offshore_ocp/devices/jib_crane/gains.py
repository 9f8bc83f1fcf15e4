"""Loop design for the jib crane's three controllers: drive sensitivities from the
geometry, the loops' natural frequencies, gain rules and linearised margins."""
import math
from dataclasses import dataclass

import casadi as ca
import numpy as np

from ...motion.pulley_input import motion_inputs
from .model import point_D


# ---- geometry: sensitivities and frequencies ----------------------------------------------
def drive_sensitivities(params, motion):
    """Axes and sensitivities of the three loops at the rest configuration (t = 0, drives 0).

    Returns radial/tangential unit vectors (horizontal; at slewing phi e_r = (cos phi,
    sin phi, 0), e_t = (-sin phi, cos phi, 0)), the Jacobian d r_D / d(theta, gamma) (3x2)
    and the scalar sensitivities s_theta = e_r . d r_D/d theta, s_gamma = e_t . d r_D/d gamma
    (m/rad) and s_alpha = d z_L / d alpha = r_B (1 + m g / EA) (m/rad).
    """
    t, th, ga = ca.SX.sym("t"), ca.SX.sym("th"), ca.SX.sym("ga")
    rD = point_D(params, motion, t, th, ga)
    symbols, at_rest = motion_inputs(motion)         # a DofInput: the vessel at rest
    J = np.asarray(ca.Function("J", [t, th, ga, *symbols],
                               [ca.jacobian(rD, ca.vertcat(th, ga))])(0.0, 0.0, 0.0, *at_rest))
    phi = params.slewing_angle
    e_r = np.array([math.cos(phi), math.sin(phi), 0.0])
    e_t = np.array([-math.sin(phi), math.cos(phi), 0.0])
    s_alpha = params.drum_radius * (1.0 + params.load_mass * params.gravity / params.rope_EA)
    return {"radial": e_r, "tangential": e_t, "jacobian": J,
            "theta": float(e_r @ J[:, 0]), "gamma": float(e_t @ J[:, 1]), "drum_angle": s_alpha}


def loop_frequencies(model, params):
    """Pendulum frequency sqrt(g / l) (l = |r_D0 - r_L0|), the drag rate d = drag / m, and the
    rope-load axial frequency sqrt(c_l / m) with its damping ratio, of the rest configuration."""
    rest = model.rest
    length = float(np.linalg.norm(np.asarray(rest.r_D0) - np.asarray(rest.r_L0)))
    m = params.load_mass
    w_a = math.sqrt(rest.rope_stiffness / m)
    return {"pendulum_length_m": length, "pendulum_rad_s": math.sqrt(params.gravity / length),
            "drag_rate_1_s": params.drag / m, "axial_rad_s": w_a,
            "axial_damping_ratio": rest.rope_damping / (2.0 * math.sqrt(rest.rope_stiffness * m))}


@dataclass(frozen=True)
class LoopGains:
    """Gains of one loop in metres of correction per metre of load error (kp), per metre
    second (ki, 1/s) and per metre/second of load velocity (kd, s)."""

    kp: float
    ki: float = 0.0
    kd: float = 0.0
    derivative_filter: float = None     # Tf, s (None: PID's default kd / (10 kp))

    def as_dict(self):
        return {"kp": self.kp, "ki": self.ki, "kd": self.kd, "derivative_filter": self.derivative_filter}


@dataclass(frozen=True)
class GainRule:
    """The tuning rules (see :func:`rule_gains`)."""

    p_factor: float = 2.5          # P: closed-loop pendulum frequency = p_factor w_p
    pid_factor: float = 1.5        # PID: triple closed-loop pole at -pid_factor w_p
    z_kp: float = 1.0              # drum loop proportional gain
    z_ki_factor: float = 0.25      # drum loop ki = z_ki_factor w_a (PI corner ki/kp = w_a / 4)
    z_filter_factor: float = 0.25  # z measurement low-pass at z_filter_factor w_a


def rule_gains(freqs, kind, rule=GainRule()):
    """Gains by the rules, from :func:`loop_frequencies`.

    Horizontal loops (radial, tangential): the load is a damped pendulum driven by the
    rope's end, x_L / x_D = w_p^2 / (s^2 + d s + w_p^2). With u = x_D correction:

    - P: s^2 + d s + w_p^2 (1 + kp) puts the closed-loop natural frequency at k w_p for
      kp = k^2 - 1 (k = ``p_factor``);
    - PID: s^3 + (d + w_p^2 kd) s^2 + w_p^2 (1 + kp) s + w_p^2 ki = (s + k w_p)^3 for
      kp = 3 k^2 - 1, ki = k^3 w_p, kd = (3 k w_p - d) / w_p^2 (k = ``pid_factor``).

    Drum loop (z): the load follows the rope length through the rope-load axial mode
    (w_a, lightly damped), which a stiff winch servo would excite: the z measurement is
    low-passed (critically damped, 2nd order) at ``z_filter_factor`` w_a and the loop is
    kept well below w_a: P kp = ``z_kp``; PID: kp = ``z_kp``, ki = ``z_ki_factor`` w_a and
    no derivative (a derivative would amplify the rope resonance).
    """
    wp, d, wa = freqs["pendulum_rad_s"], freqs["drag_rate_1_s"], freqs["axial_rad_s"]
    if kind == "p":
        k = rule.p_factor
        h = LoopGains(k ** 2 - 1.0)
        z = LoopGains(rule.z_kp)
    elif kind == "pid":
        k = rule.pid_factor
        h = LoopGains(3 * k ** 2 - 1.0, k ** 3 * wp, max(0.0, (3 * k * wp - d) / wp ** 2))
        z = LoopGains(rule.z_kp, rule.z_ki_factor * wa, 0.0)
    else:
        raise ValueError(f"kind {kind!r}: expected 'p' or 'pid'")
    return {"radial": h, "tangential": h, "z": z, "z_filter_rad_s": rule.z_filter_factor * wa}


def linear_margins(freqs, gains, servo_bandwidth, period, delay=0.0, frequencies=(0.52, 1.04, 1.56),
                   correction_rate=True):
    """Gain and phase margins of the linearised loops and the disturbance attenuation
    |1 / (1 + L(j w))| at the wave frequencies.

    Horizontal: L = C(s) S(s) G_p(s) e^{-s (T/2 + delay)}, G_p the damped pendulum;
    z: L = C(s) S(s) A(s) F(s) e^{-s (T/2 + delay)}, A the rope-load axial mode and F the
    measurement filter; S = (w_s^2 + 2 w_s s e^{-sT/2}) / (s + w_s)^2 the servo's response to
    the corrections with their backward-difference rate (w_s^2 / (s + w_s)^2 without it),
    T/2 the zero-order hold's delay.
    """
    w = np.logspace(-3, 3, 60001)
    s = 1j * w
    wp, d = freqs["pendulum_rad_s"], freqs["drag_rate_1_s"]
    wa, za = freqs["axial_rad_s"], freqs["axial_damping_ratio"]
    out = {}
    for axis in ("radial", "z"):
        g = gains[axis]
        ws = servo_bandwidth["theta" if axis == "radial" else "drum_angle"] \
            if isinstance(servo_bandwidth, dict) else servo_bandwidth
        tf = g.derivative_filter if g.derivative_filter is not None else (g.kd / (10 * g.kp) if g.kp else 0.0)
        C = g.kp + g.ki / s + g.kd * s / (1 + tf * s)
        # servo: a = w^2 (r - q) + 2 w (rho - q'), rho the corrections' backward-difference
        # rate ~ s e^{-sT/2} r (or 0 when the corrections are a plain staircase)
        rho = s * np.exp(-s * period / 2) if correction_rate else 0.0
        S = (ws ** 2 + 2 * ws * rho) / (s + ws) ** 2
        E = np.exp(-s * (period / 2 + delay))
        if axis == "radial":
            P = wp ** 2 / (s ** 2 + d * s + wp ** 2)
        else:
            wf = gains.get("z_filter_rad_s")
            F = 1.0 if wf is None else wf ** 2 / (s + wf) ** 2
            P = (wa ** 2 + 2 * za * wa * s) / (s ** 2 + 2 * za * wa * s + wa ** 2) * F
        L = C * S * P * E
        mag, ph = np.abs(L), np.unwrap(np.angle(L))
        cross = np.where(np.diff(np.sign(ph + np.pi)) != 0)[0]
        gm = float(min(1.0 / mag[i] for i in cross)) if cross.size else math.inf
        unit = np.where(np.diff(np.sign(mag - 1.0)) != 0)[0]
        pm = float(min(np.degrees(np.pi + ph[i]) for i in unit)) if unit.size else math.inf
        att = [float(abs(1.0 / (1.0 + np.interp(f, w, L.real) + 1j * np.interp(f, w, L.imag))))
               for f in frequencies]
        out["horizontal" if axis == "radial" else "z"] = {
            "gain_margin": gm, "phase_margin_deg": pm,
            "max_sensitivity": float(np.max(1.0 / np.abs(1.0 + L))),
            "attenuation_at_rad_s": dict(zip([float(f) for f in frequencies], att))}
    return out


