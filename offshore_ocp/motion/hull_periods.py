"""Natural periods of a hull from its hydrodynamic coefficients, and the peaks of its RAOs:
what a computed hull is checked against (heave from the waterplane, roll from the metacentric
height)."""
import math

import numpy as np


def natural_frequency(omegas, added, stiffness, inertia, iterations=200):
    """w solving w^2 (inertia + added(w)) = stiffness, the added mass interpolated on ``omegas``."""
    w = math.sqrt(stiffness / inertia)
    for _ in range(iterations):
        w = math.sqrt(stiffness / (inertia + np.interp(w, omegas, added)))
    return w


def refined_peak(omegas, amplitude):
    """The frequency of the largest amplitude on an even grid, refined by a parabola through
    its neighbours."""
    k = int(np.argmax(amplitude))
    y0, y1, y2 = amplitude[k - 1:k + 2]
    return omegas[k] + 0.5 * (y0 - y2) / (y0 - 2 * y1 + y2) * (omegas[1] - omegas[0])


def matrix_about(matrix, point):
    """6 x 6 matrices (..., 6, 6) about the origin, expressed about ``point``: the origin's
    motion is the point's plus r x theta."""
    x, y, z = point
    shift = np.eye(6)
    shift[:3, 3:] = [[0, -z, y], [z, 0, -x], [-y, x, 0]]
    return shift.T @ matrix @ shift
