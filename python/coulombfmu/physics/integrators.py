"""The embedded Runge-Kutta the FMUs integrate with: Dormand-Prince 8(5,3) (DOP853, Hairer,
Norsett & Wanner, Solving ODEs I, §II.5 and §II.10) with its step size carried from one call to the
next, so that a communication step pays for the steps the motion needs and not for a fresh start.

The tableau is scipy's (``scipy.integrate._ivp.dop853_coefficients``), the error norm and step
control those of ``scipy.integrate.DOP853`` (safety 0.9, factors 0.2-10, error exponent -1/8), so
the accuracy at a tolerance is the one ``solve_ivp(method="DOP853")`` gives. The last step of a call
is shortened to land on its end time; the next call starts from the step size the controller
chose before that shortening.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate._ivp import dop853_coefficients as _dop

_N = _dop.N_STAGES
_A = _dop.A[:_N, :_N]
_B = _dop.B
_C = _dop.C[:_N]
_E3, _E5 = _dop.E3, _dop.E5
_A_ROWS = [_A[s, :s].copy() for s in range(_N)]
SAFETY, MIN_FACTOR, MAX_FACTOR, EXPONENT = 0.9, 0.2, 10.0, -1.0 / 8.0


class IntegrationError(RuntimeError):
    """The step size fell below what double precision resolves, or the solution is not finite."""


class Dop853:
    """``integrate(fun, t0, y0, t1, args)``: y(t1) of ``y' = fun(t, y, *args)`` to ``rtol``/``atol``."""

    def __init__(self, rtol: float, atol, max_step: float = math.inf):
        self.rtol = float(rtol)
        self.atol = np.asarray(atol, dtype=float)
        self.max_step = max_step
        self.h: float | None = None          # the step the controller proposes next
        self.steps = 0                        # accepted steps (for benchmarks)
        self.evaluations = 0

    def _initial_step(self, fun, t0, y0, f0, args, span) -> float:
        """Hairer's starting step (Solving ODEs I, §II.4): from the sizes of y, y' and y''."""
        scale = self.atol + np.abs(y0) * self.rtol
        d0, d1 = np.linalg.norm(y0 / scale), np.linalg.norm(f0 / scale)
        h0 = 1e-6 if d0 < 1e-5 or d1 < 1e-5 else 0.01 * d0 / d1
        h0 = min(h0, span)
        f1 = fun(t0 + h0, y0 + h0 * f0, *args)
        self.evaluations += 1
        d2 = np.linalg.norm((f1 - f0) / scale) / h0
        h1 = max(1e-6, h0 * 1e-3) if d1 <= 1e-15 and d2 <= 1e-15 else (0.01 / max(d1, d2)) ** (1.0 / 8.0)
        return min(100 * h0, h1, span)

    def integrate(self, fun, t0: float, y0, t1: float, args: tuple = ()):
        y = self._state(y0)
        t = float(t0)
        f = fun(t, y, *args)
        self.evaluations += 1
        if self.h is None:
            self.h = self._first_step(fun, t, y, f, args, t1 - t)
        while t < t1:
            proposed = self.h
            h = min(proposed, self.max_step)
            last = h >= t1 - t
            if last:
                h = t1 - t
            y, f, h_used, h_next = self._advance(fun, t, y, f, h, args)
            rejected = h_used < h
            last = last and not rejected          # a rejected last step falls short of t1: go on
            t = t1 if last else t + h_used
            h = h_used
            # a step shortened to land on t1 leaves the controller's proposal for the next call
            self.h = max(h_next, proposed) if last and h < proposed and not rejected else h_next
        return y

    def _state(self, y0):
        return np.asarray(y0, dtype=float)

    def _first_step(self, fun, t, y, f, args, span) -> float:
        return self._initial_step(fun, t, y, f, args, span)

    def _advance(self, fun, t, y, f, h, args):
        """One accepted step from (t, y), trying h first and smaller after rejections:
        (y, f, the step taken, the step proposed next)."""
        rejected = False
        while True:
            if h < 10 * abs(math.nextafter(t, math.inf) - t):
                raise IntegrationError(f"the step size fell to {h:.3g} s at t = {t:.9g} s")
            y_new, f_new, e5, e3 = self._try(fun, t, y, f, h, args)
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

    def _try(self, fun, t, y, f, h, args):
        """The 12 stages of one step of size h: (y(t + h), y'(t + h), |err5|^2, |err3|^2) scaled."""
        K = np.empty((_N + 1, len(y)))
        K[0] = f
        for s in range(1, _N):
            K[s] = fun(t + _C[s] * h, y + h * (_A_ROWS[s] @ K[:s]), *args)
        y_new = y + h * (_B @ K[:_N])
        f_new = fun(t + h, y_new, *args)
        K[_N] = f_new
        scale = self.atol + np.maximum(np.abs(y), np.abs(y_new)) * self.rtol
        err5 = (_E5 @ K) / scale
        err3 = (_E3 @ K) / scale
        return y_new, f_new, float(err5 @ err5), float(err3 @ err3)


class Dop853Floats(Dop853):
    """The same method and step control on lists of Python floats, for small systems whose
    right-hand side is written on floats (the attitude: 7 states): numpy's per-call overhead
    there costs more than the arithmetic. ``fun(t, y, *args)`` takes and returns lists."""

    _stages = [[(j, float(a)) for j, a in enumerate(_A_ROWS[s]) if a != 0.0] for s in range(_N)]
    _b = [(j, float(b)) for j, b in enumerate(_B) if b != 0.0]
    _e5 = [(j, float(e)) for j, e in enumerate(_E5) if e != 0.0]
    _e3 = [(j, float(e)) for j, e in enumerate(_E3) if e != 0.0]
    _c = [float(c) for c in _C]

    def _state(self, y0):
        self._atol = self.atol.tolist() if self.atol.ndim else [float(self.atol)] * len(y0)
        return [float(x) for x in y0]

    def _first_step(self, fun, t, y, f, args, span) -> float:
        return self._initial_step(lambda tt, yy, *a: np.array(fun(tt, list(yy), *a)), t, np.array(y),
                                  np.array(f), args, span)

    def _combine(self, y, h, K, pairs):
        n = len(y)
        acc = [0.0] * n
        for j, a in pairs:
            k = K[j]
            for i in range(n):
                acc[i] += a * k[i]
        return [y[i] + h * acc[i] for i in range(n)]

    def _try(self, fun, t, y, f, h, args):
        n, rtol, atol = len(y), self.rtol, self._atol
        K = [f]
        for s in range(1, _N):
            K.append(fun(t + self._c[s] * h, self._combine(y, h, K, self._stages[s]), *args))
        y_new = self._combine(y, h, K, self._b)
        f_new = fun(t + h, y_new, *args)
        K.append(f_new)
        e5 = e3 = 0.0
        for i in range(n):
            scale = atol[i] + max(abs(y[i]), abs(y_new[i])) * rtol
            a5 = sum(e * K[j][i] for j, e in self._e5) / scale
            a3 = sum(e * K[j][i] for j, e in self._e3) / scale
            e5 += a5 * a5
            e3 += a3 * a3
        return y_new, f_new, e5, e3
