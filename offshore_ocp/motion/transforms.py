"""Homogeneous transforms of the ship deck, eq. (10.41).

The deck frame {D} is moved by the surge/sway/heave translation (x_c, y_c, z_c)
and rotated by roll phi (about x), pitch theta (about y) and yaw psi (about z)
in the order R = Rz(psi) Ry(theta) Rx(phi), which is the matrix of (10.41).
Every function works on floats, numpy arrays and CasADi symbols alike.
"""
import casadi as ca


def deck_rotation(roll, pitch, yaw):
    """Rotation part of T_D in (10.41) as a 3x3 CasADi matrix."""
    cf, sf = ca.cos(roll), ca.sin(roll)
    ct, st = ca.cos(pitch), ca.sin(pitch)
    cp, sp = ca.cos(yaw), ca.sin(yaw)
    return ca.vertcat(
        ca.horzcat(cp * ct, cp * st * sf - sp * cf, cp * st * cf + sp * sf),
        ca.horzcat(sp * ct, sp * st * sf + cp * cf, sp * st * cf - cp * sf),
        ca.horzcat(-st, ct * sf, ct * cf),
    )


def deck_transform(surge, sway, heave, roll, pitch, yaw):
    """Full 4x4 homogeneous transform T_D of (10.41)."""
    rot = deck_rotation(roll, pitch, yaw)
    top = ca.horzcat(rot, ca.vertcat(surge, sway, heave))
    return ca.vertcat(top, ca.horzcat(0, 0, 0, 1))
