"""Dynamic-performance figures of a reel-drive run (section 10.4.2).

* (10.73) ``delta_omega_E = (omega_max - omega_min) / omega_0 * 100 %``;
* (10.74) ``delta_U_F``: the largest deviation of the axial force from its value at
  t = 0. The printed formula reads ``max{U0 - max U, |U0 - min U|}``; its first term is
  negative whenever the force rises, so it is read as ``max{max U - U0, U0 - min U}``
  (the "peak change" the text describes);
* the drive's peak power ``max |M_drive omega|`` and moment ``max |M_drive|``, and the
  time during which the drive sat on a limit (power or force).
"""
import numpy as np


def delta_omega_pct(omega, omega0):
    """(10.73), in percent of the nominal reel speed."""
    omega = np.asarray(omega, float)
    return float((omega.max() - omega.min()) / omega0 * 100.0)


def delta_force(force, force0=None):
    """(10.74) as read above: the largest deviation from the value at t = 0 (or ``force0``)."""
    force = np.asarray(force, float)
    U0 = force[0] if force0 is None else force0
    return float(max(force.max() - U0, U0 - force.min()))


def time_at_limits(moment, lo, hi, dt, tol=1.0):
    """Seconds the applied drive moment sat within ``tol`` N m of a limit."""
    moment, lo, hi = (np.asarray(a, float) for a in (moment, lo, hi))
    return float(np.count_nonzero((moment >= hi - tol) | (moment <= lo + tol)) * dt)


def reel_metrics(y, omega0, dt):
    """The figures above from the model outputs ``y`` (dict of arrays) sampled every ``dt``."""
    return {"delta_omega_E_pct": delta_omega_pct(y["reel_speed"], omega0),
            "delta_U_F_kN": delta_force(y["top_tension"]) / 1e3,
            "peak_power_kW": float(np.abs(y["drive_power"]).max()) / 1e3,
            "peak_moment_kNm": float(np.abs(y["drive_moment"]).max()) / 1e3,
            "peak_structure_force_kN": float(np.abs(y["structure_force"]).max()) / 1e3,
            "time_at_limits_s": time_at_limits(y["drive_moment"], y["drive_moment_min"],
                                               y["drive_moment_max"], dt),
            "tension_rms_deviation_kN": float(np.sqrt(np.mean((np.asarray(y["top_tension"])
                                                               - y["top_tension"][0]) ** 2))) / 1e3,
            "tension_min_kN": float(np.min(y["top_tension"])) / 1e3,
            "tension_max_kN": float(np.max(y["top_tension"])) / 1e3,
            "reel_speed_min": float(np.min(y["reel_speed"])),
            "reel_speed_max": float(np.max(y["reel_speed"]))}
