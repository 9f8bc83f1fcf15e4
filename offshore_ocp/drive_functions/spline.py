"""Cubic spline through nodal values, eqs. (10.8)-(10.11).

On each segment <t_{i-1}, t_i> the spline is
    M^(i)(t) = a_i (t - t_{i-1})^3 + b_i (t - t_{i-1})^2 + c_i (t - t_{i-1}) + M_{i-1}     (10.9)
with the interpolation and C1/C2 continuity conditions (10.10.1)-(10.10.3) and one end
condition at each end, (10.10.4)/(10.10.5): ``"clamped"`` (first derivative zero) or
``"natural"`` (second derivative zero).

The spline is linear in its nodal values M = [M_0 ... M_p] (10.11), so everything here is
a *basis matrix* B with ``M(t) = B(t) @ M``; that works for numbers and CasADi symbols.
"""
import numpy as np

END_CONDITIONS = ("natural", "clamped")


class CubicSpline:
    """Cubic spline on fixed knots, linear in its nodal values."""

    def __init__(self, knots, start="natural", end="natural"):
        knots = np.asarray(knots, dtype=float)
        if knots.ndim != 1 or knots.size < 2 or np.any(np.diff(knots) <= 0):
            raise ValueError("spline knots must be at least two strictly increasing times")
        for name, cond in (("start", start), ("end", end)):
            if cond not in END_CONDITIONS:
                raise ValueError(f"spline {name} condition {cond!r}: expected one of {END_CONDITIONS}")
        self.knots = knots
        self.start = start
        self.end = end
        self._moments = self._moment_matrix()

    @property
    def n_nodes(self):
        return self.knots.size

    def _moment_matrix(self):
        """Matrix S with m = S @ M, m the second derivatives at the knots.

        The C1 condition (10.10.3) at interior knots plus the two end conditions give a
        tridiagonal system A m = R M, solved once for all nodal values.
        """
        h = np.diff(self.knots)
        n = self.n_nodes
        A = np.zeros((n, n))
        R = np.zeros((n, n))
        for i in range(1, n - 1):
            A[i, i - 1] = h[i - 1] / 6.0
            A[i, i] = (h[i - 1] + h[i]) / 3.0
            A[i, i + 1] = h[i] / 6.0
            R[i, i - 1] = 1.0 / h[i - 1]
            R[i, i] = -1.0 / h[i - 1] - 1.0 / h[i]
            R[i, i + 1] = 1.0 / h[i]
        if self.start == "natural":
            A[0, 0] = 1.0
        else:  # M'(t_0) = 0: (M_1 - M_0)/h_0 - h_0 (2 m_0 + m_1)/6 = 0
            A[0, 0], A[0, 1] = h[0] / 3.0, h[0] / 6.0
            R[0, 0], R[0, 1] = -1.0 / h[0], 1.0 / h[0]
        if self.end == "natural":
            A[-1, -1] = 1.0
        else:  # M'(t_p) = 0: (M_p - M_{p-1})/h + h (m_{p-1} + 2 m_p)/6 = 0
            A[-1, -2], A[-1, -1] = h[-1] / 6.0, h[-1] / 3.0
            R[-1, -2], R[-1, -1] = 1.0 / h[-1], -1.0 / h[-1]
        return np.linalg.solve(A, R)

    def segment_index(self, t):
        """Index i of the segment <t_i, t_{i+1}) holding each t (right limit at knots)."""
        idx = np.searchsorted(self.knots, np.asarray(t, dtype=float), side="right") - 1
        return np.clip(idx, 0, self.n_nodes - 2)

    def basis(self, t, derivative=0):
        """Matrix B (len(t) x n_nodes) with d^k M / dt^k (t) = B @ M, k = derivative (0..3)."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        idx = self.segment_index(t)
        h = np.diff(self.knots)[idx]
        a = self.knots[idx + 1] - t  # distance to the right knot
        b = t - self.knots[idx]      # distance to the left knot
        n = self.n_nodes
        rows = np.arange(t.size)
        # M(t) = (a M_i + b M_{i+1})/h + (a^3 - h^2 a) m_i/(6h) + (b^3 - h^2 b) m_{i+1}/(6h)
        if derivative == 0:
            cy = (a / h, b / h)
            cm = ((a**3 - h**2 * a) / (6 * h), (b**3 - h**2 * b) / (6 * h))
        elif derivative == 1:
            cy = (-1.0 / h, 1.0 / h)
            cm = ((-3 * a**2 + h**2) / (6 * h), (3 * b**2 - h**2) / (6 * h))
        elif derivative == 2:
            cy = (0.0 * h, 0.0 * h)
            cm = (a / h, b / h)
        elif derivative == 3:
            cy = (0.0 * h, 0.0 * h)
            cm = (-1.0 / h, 1.0 / h)
        else:
            raise ValueError("derivative must be 0, 1, 2 or 3")
        direct = np.zeros((t.size, n))
        direct[rows, idx] += cy[0]
        direct[rows, idx + 1] += cy[1]
        via_moments = np.zeros((t.size, n))
        via_moments[rows, idx] += cm[0]
        via_moments[rows, idx + 1] += cm[1]
        return direct + via_moments @ self._moments

    def evaluate(self, nodal_values, t, derivative=0):
        """Spline (or its derivative) at times t for numeric nodal values."""
        return self.basis(t, derivative) @ np.asarray(nodal_values, dtype=float)

    def coefficients(self, nodal_values):
        """The (a_i, b_i, c_i) of (10.9) for each segment, as an array (p x 3)."""
        M = np.asarray(nodal_values, dtype=float)
        left = self.knots[:-1]
        c = self.basis(left, 1) @ M
        b = self.basis(left, 2) @ M / 2.0
        a = self.basis(left, 3) @ M / 6.0
        return np.column_stack([a, b, c])
