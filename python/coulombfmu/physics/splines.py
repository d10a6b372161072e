"""The interpolating bicubic spline of gridded data, on plain floats (the twin of ``fmus/native/numerics/splines.c``).

The spline is the tensor product of 1-D cubic splines with not-a-knot end conditions: on each axis the
interior knots are the data points but the second and the second to last, which is the interpolating
spline ``scipy.interpolate.RectBivariateSpline(..., kx=3, ky=3, s=0)`` computes (FITPACK's ``regrid``
places its knots so for s = 0, Dierckx, *Curve and Surface Fitting with Splines*, §5.3): the same
function, here built in a fixed order of operations so that the native twin gives the same bits.

Construction: the second derivatives of each 1-D spline from the tridiagonal system of the interior
points with the not-a-knot conditions substituted into its first and last rows (de Boor, *A Practical
Guide to Splines*, ch. IV), the cubic of each interval from them; along x for every grid column, then
along y for each of the four x-coefficients of every x-interval. Each cell then holds the 16 coefficients
of ``f = sum_kl A_kl t^k s^l`` (t, s from the cell's lower corner), which the evaluation and its
derivatives read.
"""

from __future__ import annotations


def not_a_knot(x: list[float], y: list[float]) -> list[tuple[float, float, float, float]]:
    """(a, b, c, d) of the cubic a + b t + c t^2 + d t^3 (t = x - x_i) on each interval [x_i, x_i+1];
    len(x) >= 4, x strictly increasing."""
    n = len(x)
    h = [x[i + 1] - x[i] for i in range(n - 1)]
    delta = [(y[i + 1] - y[i]) / h[i] for i in range(n - 1)]
    # rows k = 1 .. n-2 for M_k: lower, diagonal, upper, right-hand side
    lo, di, up, rhs = [0.0] * n, [0.0] * n, [0.0] * n, [0.0] * n
    for k in range(1, n - 1):
        lo[k], di[k], up[k] = h[k - 1], 2.0 * (h[k - 1] + h[k]), h[k]
        rhs[k] = 6.0 * (delta[k] - delta[k - 1])
    # not-a-knot: the third derivative continuous at x_1 and x_n-2 (M_0, M_n-1 substituted)
    a, b = h[0], h[1]
    di[1], up[1], rhs[1] = (a + b) * (a + 2.0 * b), b * b - a * a, rhs[1] * b
    a, b = h[n - 3], h[n - 2]
    lo[n - 2], di[n - 2], rhs[n - 2] = a * a - b * b, (a + b) * (2.0 * a + b), rhs[n - 2] * a
    for k in range(2, n - 1):                      # Thomas algorithm
        w = lo[k] / di[k - 1]
        di[k] = di[k] - w * up[k - 1]
        rhs[k] = rhs[k] - w * rhs[k - 1]
    M = [0.0] * n
    M[n - 2] = rhs[n - 2] / di[n - 2]
    for k in range(n - 3, 0, -1):
        M[k] = (rhs[k] - up[k] * M[k + 1]) / di[k]
    M[0] = ((h[0] + h[1]) * M[1] - h[0] * M[2]) / h[1]
    M[n - 1] = ((h[n - 3] + h[n - 2]) * M[n - 2] - h[n - 2] * M[n - 3]) / h[n - 3]
    return [(y[i], delta[i] - h[i] * (2.0 * M[i] + M[i + 1]) / 6.0, M[i] / 2.0, (M[i + 1] - M[i]) / (6.0 * h[i]))
            for i in range(n - 1)]


class BicubicSpline:
    """The interpolating bicubic spline of z[i][j] on the grid x[i] times y[j] (at least 4 points each)."""

    def __init__(self, x, y, z):
        self.x, self.y = [float(v) for v in x], [float(v) for v in y]
        nx, ny = len(self.x), len(self.y)
        if nx < 4 or ny < 4:
            raise ValueError(f"a bicubic spline needs at least 4 x 4 points (has {nx} x {ny})")
        columns = [not_a_knot(self.x, [float(z[i][j]) for i in range(nx)]) for j in range(ny)]
        # cell (i, j): A[k][l], k the power of t (x), l of s (y)
        self.cells = [[None] * (ny - 1) for _ in range(nx - 1)]
        for i in range(nx - 1):
            along_y = [not_a_knot(self.y, [columns[j][i][k] for j in range(ny)]) for k in range(4)]
            for j in range(ny - 1):
                self.cells[i][j] = [along_y[k][j] for k in range(4)]

    @staticmethod
    def _interval(grid: list[float], v: float) -> int:
        """The largest i with grid[i] <= v, within [0, len(grid) - 2] (bisection)."""
        lo, hi = 0, len(grid) - 2
        while lo < hi:
            mid = (lo + hi + 1) // 2
            if grid[mid] <= v:
                lo = mid
            else:
                hi = mid - 1
        return lo

    def evaluate(self, xq: float, yq: float) -> tuple[float, float, float, float, float, float]:
        """(f, f_x, f_y, f_xx, f_xy, f_yy) at (xq, yq) (inside the grid; outside it extrapolates the
        boundary cells' cubics)."""
        i, j = self._interval(self.x, xq), self._interval(self.y, yq)
        A = self.cells[i][j]
        t, s = xq - self.x[i], yq - self.y[j]
        pt, dt, ddt = (1.0, t, t * t, t * t * t), (0.0, 1.0, 2.0 * t, 3.0 * t * t), (0.0, 0.0, 2.0, 6.0 * t)
        ps, ds, dds = (1.0, s, s * s, s * s * s), (0.0, 1.0, 2.0 * s, 3.0 * s * s), (0.0, 0.0, 2.0, 6.0 * s)
        f = fx = fy = fxx = fxy = fyy = 0.0
        for k in range(4):
            row = A[k]
            g = row[0] * ps[0] + row[1] * ps[1] + row[2] * ps[2] + row[3] * ps[3]
            gs = row[0] * ds[0] + row[1] * ds[1] + row[2] * ds[2] + row[3] * ds[3]
            gss = row[0] * dds[0] + row[1] * dds[1] + row[2] * dds[2] + row[3] * dds[3]
            f += pt[k] * g
            fx += dt[k] * g
            fxx += ddt[k] * g
            fy += pt[k] * gs
            fxy += dt[k] * gs
            fyy += pt[k] * gss
        return f, fx, fy, fxx, fxy, fyy
