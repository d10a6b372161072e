"""The embedded Runge-Kutta the FMUs integrate with: Dormand-Prince 8(5,3) (DOP853, Hairer,
Norsett & Wanner, Solving ODEs I, §II.5 and §II.10) with its step size carried from one call to the
next, so that a communication step pays for the steps the motion needs and not for a fresh start.

The tableau is scipy's (``scipy.integrate._ivp.dop853_coefficients``), the error norm and step
control those of ``scipy.integrate.DOP853`` (safety 0.9, factors 0.2-10, error exponent -1/8), so
the accuracy at a tolerance is the one ``solve_ivp(method="DOP853")`` gives. The last step of a call
is shortened to land on its end time; the next call starts from the step size the controller
chose before that shortening.

It works on lists of Python floats and sums in a fixed order written out below (no numpy, whose BLAS
kernel and SIMD loops round differently on different CPUs): the steps it takes and the bits it gives
are the same everywhere, and the native twin (``fmus/native/numerics/dop853.c``, whose tableau
``coulombfmu build`` writes from this module's) takes the same steps and gives the same bits.
"""

from __future__ import annotations

import math

from scipy.integrate._ivp import dop853_coefficients as _dop

from .floats import solve3

_N = _dop.N_STAGES
_A = _dop.A[:_N, :_N]
_B = _dop.B
_C = _dop.C[:_N]
_E3, _E5 = _dop.E3, _dop.E5
_A_ROWS = [_A[s, :s].copy() for s in range(_N)]
SAFETY, MIN_FACTOR, MAX_FACTOR, EXPONENT = 0.9, 0.2, 10.0, -1.0 / 8.0


class IntegrationError(RuntimeError):
    """The step size fell below what double precision resolves, the solution is not finite, or more than
    ``max_steps`` steps were needed."""


class RegionLeft(Exception):
    """The solution left the region the equations hold in (``outside(y)`` became true): ``t`` is the first
    time outside, bisected to 2^-40 of the step that left it, and ``y`` the state there."""

    def __init__(self, t: float, y: list):
        super().__init__(f"left the region at t = {t:.9g} s")
        self.t, self.y = t, y


#: the region is checked at EVENT_SAMPLES points of each accepted step (the cubic Hermite interpolant of its
#: ends, the end itself last), so that a solution cannot cross it between two steps' ends; a crossing is then
#: bisected EVENT_BISECTIONS times (the time to 2^-40 of the step), every trial an RK step from the step's start
EVENT_SAMPLES = 16
EVENT_BISECTIONS = 40


#: the tableau without its zeros, as (index, coefficient) pairs of floats: a zero coefficient is skipped
#: rather than multiplied (the native twin reads these same lists, see coulombfmu.packaging.native)
STAGES = [[(j, float(a)) for j, a in enumerate(_A_ROWS[s]) if a != 0.0] for s in range(_N)]
WEIGHTS = [(j, float(b)) for j, b in enumerate(_B) if b != 0.0]
ERROR5 = [(j, float(e)) for j, e in enumerate(_E5) if e != 0.0]
ERROR3 = [(j, float(e)) for j, e in enumerate(_E3) if e != 0.0]
NODES = [float(c) for c in _C]


def _scaled_norm(v, scale) -> float:
    """sqrt(sum (v_i / scale_i)^2), summed in index order."""
    acc = 0.0
    for x, s in zip(v, scale):
        q = x / s
        acc += q * q
    return math.sqrt(acc)


class Dop853:
    """``integrate(fun, t0, y0, t1, args)``: y(t1) of ``y' = fun(t, y, *args)`` to ``rtol``/``atol``;
    ``fun`` takes and returns lists of floats. ``max_steps``: the accepted steps one ``integrate`` may take
    (0: no limit)."""

    def __init__(self, rtol: float, atol, max_step: float = math.inf, max_steps: int = 0):
        self.rtol = float(rtol)
        self.atol = [float(a) for a in atol] if isinstance(atol, (list, tuple)) or hasattr(atol, "__len__") else float(atol)
        self.max_step = max_step
        self.max_steps = int(max_steps)
        self.h: float | None = None          # the step the controller proposes next
        self.steps = 0                        # accepted steps (for benchmarks)
        self.evaluations = 0

    def integrate(self, fun, t0: float, y0, t1: float, args: tuple = (), outside=None):
        """y(t1); with ``outside``, checked after every accepted step: :class:`RegionLeft` when true."""
        y = [float(x) for x in y0]
        atol = self.atol if isinstance(self.atol, list) else [self.atol] * len(y)
        t = float(t0)
        f = fun(t, y, *args)
        self.evaluations += 1
        if self.h is None:
            self.h = self._initial_step(fun, t, y, f, args, t1 - t, atol)
        taken = 0
        while t < t1:
            if self.max_steps > 0 and taken >= self.max_steps:
                raise IntegrationError(f"{taken} internal steps from t = {float(t0):.9g} s did not reach t = "
                                       f"{float(t1):.9g} s (max_internal_steps = {self.max_steps}): the motion "
                                       "needs smaller steps than that at this tolerance")
            proposed = self.h
            h = min(proposed, self.max_step)
            last = h >= t1 - t
            if last:
                h = t1 - t
            y_start, f_start = y, f
            y, f, h_used, h_next = self._advance(fun, t, y, f, h, args, atol)
            taken += 1
            if outside is not None:
                self._check_region(fun, t, y_start, f_start, y, f, h_used, args, atol, outside)
            rejected = h_used < h
            last = last and not rejected          # a rejected last step falls short of t1: go on
            t = t1 if last else t + h_used
            h = h_used
            # a step shortened to land on t1 leaves the controller's proposal for the next call
            self.h = max(h_next, proposed) if last and h < proposed and not rejected else h_next
        return y

    def _check_region(self, fun, t, y0, f0, y1, f1, h, args, atol, outside) -> None:
        """:class:`RegionLeft` if the step (t, y0, f0) -> (t + h, y1, f1) left the region (the native twin's
        left_region, sample for sample): an interpolated point outside that no RK step confirms is not a
        crossing."""
        n = len(y0)
        for k in range(1, EVENT_SAMPLES + 1):
            s = k / EVENT_SAMPLES
            if k == EVENT_SAMPLES:
                ys = list(y1)
            else:
                h00, h10 = 2 * s * s * s - 3 * s * s + 1, s * s * s - 2 * s * s + s
                h01, h11 = -2 * s * s * s + 3 * s * s, s * s * s - s * s
                ys = [h00 * y0[i] + h10 * h * f0[i] + h01 * y1[i] + h11 * h * f1[i] for i in range(n)]
            if not outside(ys):
                continue
            lo, hi = (k - 1) / EVENT_SAMPLES * h, s * h
            found, y_hit = k == EVENT_SAMPLES, ys
            for _ in range(EVENT_BISECTIONS):
                mid = 0.5 * (lo + hi)
                y_mid = self._try(fun, t, y0, f0, mid, args, atol)[0]
                self.evaluations += _N
                if outside(y_mid):
                    hi, y_hit, found = mid, y_mid, True
                else:
                    lo = mid
            if found:
                raise RegionLeft(t + hi, y_hit)

    def _initial_step(self, fun, t0, y0, f0, args, span, atol) -> float:
        """Hairer's starting step (Solving ODEs I, §II.4): from the sizes of y, y' and y''."""
        n = len(y0)
        scale = [atol[i] + abs(y0[i]) * self.rtol for i in range(n)]
        d0, d1 = _scaled_norm(y0, scale), _scaled_norm(f0, scale)
        h0 = 1e-6 if d0 < 1e-5 or d1 < 1e-5 else 0.01 * d0 / d1
        h0 = min(h0, span)
        f1 = fun(t0 + h0, [y0[i] + h0 * f0[i] for i in range(n)], *args)
        self.evaluations += 1
        d2 = _scaled_norm([f1[i] - f0[i] for i in range(n)], scale) / h0
        h1 = max(1e-6, h0 * 1e-3) if d1 <= 1e-15 and d2 <= 1e-15 else (0.01 / max(d1, d2)) ** (1.0 / 8.0)
        return min(100 * h0, h1, span)

    def _advance(self, fun, t, y, f, h, args, atol):
        """One accepted step from (t, y), trying h first and smaller after rejections:
        (y, f, the step taken, the step proposed next)."""
        rejected = False
        while True:
            if h < 10 * abs(math.nextafter(t, math.inf) - t):
                raise IntegrationError(f"the step size fell to {h:.3g} s at t = {t:.9g} s")
            y_new, f_new, e5, e3 = self._try(fun, t, y, f, h, args, atol)
            self.evaluations += _N
            norm = 0.0 if e5 == 0 and e3 == 0 else h * e5 / math.sqrt((e5 + 0.01 * e3) * len(y))
            if not math.isfinite(norm):
                raise IntegrationError(f"non-finite derivative at t = {t:.9g} s")
            if norm < 1.0:
                factor = MAX_FACTOR if norm == 0 else min(MAX_FACTOR, SAFETY * norm ** EXPONENT)
                if rejected:
                    factor = min(1.0, factor)
                self.steps += 1
                return y_new, f_new, h, h * factor
            h *= max(MIN_FACTOR, SAFETY * norm ** EXPONENT)
            rejected = True

    @staticmethod
    def _combine(y, h, K, pairs):
        n = len(y)
        acc = [0.0] * n
        for j, a in pairs:
            k = K[j]
            for i in range(n):
                acc[i] += a * k[i]
        return [y[i] + h * acc[i] for i in range(n)]

    def _try(self, fun, t, y, f, h, args, atol):
        """The 12 stages of one step of size h: (y(t + h), y'(t + h), |err5|^2, |err3|^2) scaled."""
        n, rtol = len(y), self.rtol
        K = [f]
        for s in range(1, _N):
            K.append(fun(t + NODES[s] * h, self._combine(y, h, K, STAGES[s]), *args))
        y_new = self._combine(y, h, K, WEIGHTS)
        f_new = fun(t + h, y_new, *args)
        K.append(f_new)
        e5 = e3 = 0.0
        for i in range(n):
            scale = atol[i] + max(abs(y[i]), abs(y_new[i])) * rtol
            a5 = 0.0
            for j, e in ERROR5:
                a5 += e * K[j][i]
            a3 = 0.0
            for j, e in ERROR3:
                a3 += e * K[j][i]
            a5 /= scale
            a3 /= scale
            e5 += a5 * a5
            e3 += a3 * a3
        return y_new, f_new, e5, e3


# -- Radau IIA for one stiff state -----------------------------------------------------------------------

_S6 = 6.0 ** 0.5
#: the three-stage Radau IIA collocation method of order 5 (Hairer & Wanner, Solving ODEs II, §IV.5, Table 5.6)
RADAU_A = [[(88.0 - 7.0 * _S6) / 360.0, (296.0 - 169.0 * _S6) / 1800.0, (-2.0 + 3.0 * _S6) / 225.0],
           [(296.0 + 169.0 * _S6) / 1800.0, (88.0 + 7.0 * _S6) / 360.0, (-2.0 - 3.0 * _S6) / 225.0],
           [(16.0 - _S6) / 36.0, (16.0 + _S6) / 36.0, 1.0 / 9.0]]
#: the error estimate of RADAU5 (ibid. §IV.8, Eq. 8.20; scipy's Radau uses the same): (h f0 + E.Z)/(MU - h J)
RADAU_E = [(-13.0 - 7.0 * _S6) / 3.0, (-13.0 + 7.0 * _S6) / 3.0, -1.0 / 3.0]
RADAU_MU = 3.0 + 3.0 ** (2.0 / 3.0) - 3.0 ** (1.0 / 3.0)
RADAU_NEWTON_MAXITER = 6


class Radau5Scalar:
    """``integrate(f, y0, span)``: y(span) of the autonomous scalar ODE ``y' = f(y)``, stiff or not.

    Three-stage Radau IIA (order 5, L-stable) with simplified Newton iterations on the 3x3 collocation
    system, the Jacobian f'(y) by a forward difference at each step's start, Hairer's error estimate and
    step control (the rules of scipy's ``Radau``, whose ``solve_ivp(method="Radau")`` the tests compare
    with), and the step size carried from one call to the next. The twin of ``fmus/native/numerics/radau.c``, the
    same operations in the same order, so that the charging loop (:mod:`charging`) is one method in both
    flavors.
    """

    SAFETY, MIN_FACTOR, MAX_FACTOR = 0.9, 0.2, 10.0

    def __init__(self, rtol: float, atol: float, max_steps: int = 0):
        self.rtol, self.atol = float(rtol), float(atol)
        self.max_steps = int(max_steps)               # accepted steps one integrate may take (0: no limit)
        self.newton_tol = max(10.0 * 2.220446049250313e-16 / self.rtol, min(0.03, self.rtol ** 0.5))
        self.h: float | None = None
        self.steps = 0
        self.evaluations = 0
        # Hairer's FACCON (RADAU5): the last converged Newton's contraction rate / (1 - rate), raised to 0.8 at
        # each use; with it a step whose first correction is already below the tolerance converges at once
        self.faccon: float | None = None

    def _initial_step(self, f, y: float, fy: float, span: float) -> float:
        """Hairer's starting step (Solving ODEs I, §II.4) for order 5."""
        scale = self.atol + abs(y) * self.rtol
        d0, d1 = abs(y) / scale, abs(fy) / scale
        h0 = 1e-6 if d0 < 1e-5 or d1 < 1e-5 else 0.01 * d0 / d1
        h0 = min(h0, span)
        f1 = f(y + h0 * fy)
        self.evaluations += 1
        d2 = abs(f1 - fy) / scale / h0
        h1 = max(1e-6, h0 * 1e-3) if d1 <= 1e-15 and d2 <= 1e-15 else (0.01 / max(d1, d2)) ** (1.0 / 6.0)
        return min(100 * h0, h1, span)

    def _collocation(self, f, y: float, h: float, J: float, scale: float):
        """Simplified Newton on Z_i = h sum_j A_ij f(y + Z_j): (converged, iterations, Z)."""
        A = RADAU_A
        M = [[(1.0 if i == j else 0.0) - h * J * A[i][j] for j in range(3)] for i in range(3)]
        Z = [0.0, 0.0, 0.0]
        norm_old, rate = None, None
        for k in range(RADAU_NEWTON_MAXITER):
            F = [f(y + Z[0]), f(y + Z[1]), f(y + Z[2])]
            self.evaluations += 3
            if not all(map(math.isfinite, F)):
                return False, k + 1, Z
            R = [-Z[i] + h * (A[i][0] * F[0] + A[i][1] * F[1] + A[i][2] * F[2]) for i in range(3)]
            try:
                dZ = solve3(M, R)
            except ZeroDivisionError:           # a singular Newton matrix: not converged (h is halved)
                return False, k + 1, Z
            acc = 0.0
            for d in dZ:
                q = d / scale
                acc += q * q
            dz_norm = math.sqrt(acc / 3.0)
            if norm_old is not None:
                rate = dz_norm / norm_old
            if rate is not None and (rate >= 1.0 or rate ** (RADAU_NEWTON_MAXITER - k) / (1.0 - rate) * dz_norm
                                     > self.newton_tol):
                return False, k + 1, Z
            Z = [Z[0] + dZ[0], Z[1] + dZ[1], Z[2] + dZ[2]]
            if k == 0 and self.faccon is not None:
                # at an equilibrium the first correction is round-off, and a second one only measures round-off's
                # ratio (often >= 1: "diverging"): the contraction rate of the last step decides instead
                self.faccon = max(self.faccon, 2.220446049250313e-16) ** 0.8
                if self.faccon * dz_norm < self.newton_tol:
                    return True, k + 1, Z
            if dz_norm == 0.0:
                return True, k + 1, Z
            if rate is not None and rate / (1.0 - rate) * dz_norm < self.newton_tol:
                self.faccon = rate / (1.0 - rate)
                return True, k + 1, Z
            norm_old = dz_norm
        return False, RADAU_NEWTON_MAXITER, Z

    def _step(self, f, t: float, y: float, fy: float, h: float):
        """One accepted step from (t, y) trying h first: (y_new, f(y_new), the step taken, the step proposed next)."""
        delta = 1.4901161193847656e-08 * max(abs(y), self.atol / self.rtol)      # sqrt(eps) relative
        J = (f(y + delta) - fy) / delta
        self.evaluations += 1
        rejected = False
        while True:
            if h < 10 * abs(math.nextafter(t, math.inf) - t):
                raise IntegrationError(f"the step size fell to {h:.3g} s at t = {t:.9g} s")
            scale = self.atol + abs(y) * self.rtol
            converged, n_iter, Z = self._collocation(f, y, h, J, scale)
            if not converged:
                h *= 0.5
                rejected = True
                continue
            y_new = y + Z[2]
            EZ = RADAU_E[0] * Z[0] + RADAU_E[1] * Z[1] + RADAU_E[2] * Z[2]
            denominator = RADAU_MU - h * J
            error = (h * fy + EZ) / denominator
            scale = self.atol + max(abs(y), abs(y_new)) * self.rtol
            error_norm = abs(error) / scale
            if rejected and error_norm > 1.0:
                error = (h * f(y + error) + EZ) / denominator
                self.evaluations += 1
                error_norm = abs(error) / scale
            safety = self.SAFETY * (2 * RADAU_NEWTON_MAXITER + 1) / (2 * RADAU_NEWTON_MAXITER + n_iter)
            if not math.isfinite(error_norm):
                raise IntegrationError(f"non-finite derivative at t = {t:.9g} s")
            if error_norm > 1.0:
                h *= max(self.MIN_FACTOR, safety * error_norm ** -0.25)
                rejected = True
                continue
            factor = self.MAX_FACTOR if error_norm == 0.0 else min(self.MAX_FACTOR, safety * error_norm ** -0.25)
            if rejected:
                factor = min(1.0, factor)
            self.steps += 1
            f_new = f(y_new)
            self.evaluations += 1
            return y_new, f_new, h, h * factor

    def integrate(self, f, y0: float, span: float) -> float:
        """y(span) from y(0) = y0 (f takes and returns a float)."""
        y, t, t1 = float(y0), 0.0, float(span)
        fy = f(y)
        self.evaluations += 1
        if self.h is None:
            self.h = self._initial_step(f, y, fy, t1)
        taken = 0
        while t < t1:
            if self.max_steps > 0 and taken >= self.max_steps:
                raise IntegrationError(f"{taken} internal steps did not cover the {t1:.9g} s step (max_internal_steps = "
                                       f"{self.max_steps}): the potential needs smaller steps than that at this "
                                       "tolerance")
            taken += 1
            proposed = self.h
            h = proposed
            last = h >= t1 - t
            if last:
                h = t1 - t
            y, fy, h_used, h_next = self._step(f, t, y, fy, h)
            rejected = h_used < h
            last = last and not rejected
            t = t1 if last else t + h_used
            self.h = max(h_next, proposed) if last and h_used < proposed and not rejected else h_next
        return y
