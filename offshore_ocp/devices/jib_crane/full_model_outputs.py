"""The flexible jib crane's outputs (``full_model.py``): the recorded quantities as one CasADi
function of the state, and what a run derives from them (tip deflections, reactions,
energy)."""
import casadi as ca
import numpy as np

from .full_model_energies import DRIVE_NAMES
from .full_model_kinematics import base_reactions

BASE_NAMES = ("x", "y", "z", "roll", "pitch", "yaw")
REACTION_NAMES = ("F_x", "F_y", "F_z", "M_x", "M_y", "M_z")


def output_functions(crane, s, energy, momenta):
    """The recorded outputs, the static rows of the equations, and the element end D."""
    n = crane.n
    mom, H, M_W = momenta
    tip_world = ca.mtimes(s.R_B, s.deflection)
    outs = ca.vertcat(s.rL, s.r_D, s.r_G, s.tension, s.tension_raw, s.stretch, tip_world,
                      s.qdrv - s.cmd, base_reactions(crane, s), energy, s.EA_, s.vL, mom, H, M_W,
                      ca.cross(s.p_D, s.EA_[0:3]))
    crane._out_names = (["load_x", "load_y", "load_z", "D_x", "D_y", "D_z", "G_x", "G_y", "G_z",
                        "rope_tension", "rope_tension_raw", "rope_stretch",
                        "tip_dx", "tip_dy", "tip_dz"]
                       + [f"error_{nm}" for nm in DRIVE_NAMES] + list(REACTION_NAMES)
                       + ["kinetic_energy", "potential_energy", "drive_spring_energy", "rope_energy",
                          "rope_stiffness_power"]
                       + [f"R_gen_{nm}" for nm in BASE_NAMES] + ["load_vx", "load_vy", "load_vz"]
                       + [f"{k}_{c}" for k in ("momentum", "angular_momentum", "weight_moment",
                                               "reaction_transfer") for c in "xyz"])
    crane._outputs = ca.Function("outputs", [s.q, s.v, s.a, s.base, s.drv, s.par], [ca.cse(outs)])
    crane._static_rows = ca.Function("static", [s.q, s.base, s.drv, s.par],
                                    [ca.substitute(s.En, ca.vertcat(s.v, s.a), ca.DM.zeros(2 * n))])
    crane._rD = ca.Function("rD", [s.q, s.v, s.base, s.par],
                           [s.r_D, s.d(s.r_D), ca.jtimes(s.r_D, s.q, s.v), s.span, s.rho])


def run_outputs(crane, out, Q, drv):
    """Add to a run's outputs ``out`` (recorded states Q (k, 8 + m), drive commands drv
    (k, 10)) the commands, the tip deflections, the modal coordinates, the reactions and the
    energy."""
    for j, nm in enumerate(("drum", "theta", "gamma")):
        out[f"command_{nm}"] = drv[:, [2, 4, 3][j]]
    out["tip_deflection"] = np.sqrt(out["tip_dx"]**2 + out["tip_dy"]**2 + out["tip_dz"]**2)
    h2 = crane.half
    out["tip_transverse"] = Q[:, 2:2 + h2].sum(axis=1)        # along e3 (luffing plane), m
    out["tip_lateral"] = Q[:, 2 + h2:2 + 2 * h2].sum(axis=1)  # along e2 (slewing plane), m
    s = crane.static_outputs
    out["tip_deflection_dynamic"] = np.sqrt((out["tip_dx"] - s["tip_dx"])**2 + (out["tip_dy"] - s["tip_dy"])**2
                                            + (out["tip_dz"] - s["tip_dz"])**2)
    out["modal_coordinates"] = Q[:, crane.i_modes]
    out["reactions"] = np.column_stack([out[nm] for nm in REACTION_NAMES])
    out["energy"] = (out["kinetic_energy"] + out["potential_energy"] + out["drive_spring_energy"]
                     + out["rope_energy"])
    return out
