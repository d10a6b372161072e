"""physics/integrators.py: the carried-step DOP853 the FMUs integrate with, against closed forms
and scipy's DOP853 (whose tableau and step control it uses)."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from coulombfmu.physics.integrators import Dop853, IntegrationError


def oscillator(t, y):
    return np.array([y[1], -y[0]])


def oscillator_list(t, y):
    return [y[1], -y[0]]


def test_harmonic_oscillator_over_many_communication_steps():
    """x'' = -x from (1, 0): x(t) = cos t, v = -sin t (closed form), in 100 calls of 0.5 s at rtol 1e-11:
    as accurate as scipy's DOP853 in one call (2.95e-11 here), with the step size carried between calls."""
    I, y, t = Dop853(1e-11, 1e-11), [1.0, 0.0], 0.0
    for _ in range(100):
        y = I.integrate(oscillator_list, t, y, t + 0.5)
        t += 0.5
    assert abs(y[0] - math.cos(50.0)) < 5e-11 and abs(y[1] + math.sin(50.0)) < 1e-10
    ref = solve_ivp(oscillator, (0, 50), [1.0, 0.0], method="DOP853", rtol=1e-11, atol=1e-11)
    assert I.evaluations < 1.3 * ref.nfev                 # carried steps: no fresh start per call


def test_one_call_is_as_accurate_as_scipys_dop853():
    """One call from a fresh start: scipy's method (tableau, error norm and control) with Hairer's starting
    step on the plain norm, not scipy's RMS one; both land within the tolerance of the closed form
    (x = 0.3 cos t - 0.2 sin t; measured 1.4e-12 and 1.1e-12 at rtol 1e-10), in as many steps."""
    I = Dop853(1e-10, [1e-10, 1e-10])
    y = I.integrate(oscillator_list, 0.0, [0.3, -0.2], 20.0)
    ref = solve_ivp(oscillator, (0, 20.0), [0.3, -0.2], method="DOP853", rtol=1e-10, atol=1e-10)
    exact = [0.3 * math.cos(20.0) - 0.2 * math.sin(20.0), -0.3 * math.sin(20.0) - 0.2 * math.cos(20.0)]
    for got in (y, ref.y[:, -1]):
        assert max(abs(got[i] - exact[i]) for i in (0, 1)) < 1e-10 * 20.0 / 2   # rtol per unit time, 20 s
    assert abs(I.steps - (len(ref.t) - 1)) <= 2


def test_a_blow_up_is_reported():
    with pytest.raises(IntegrationError):
        Dop853(1e-10, 1e-10).integrate(lambda t, y: [y[0] ** 2], 0.0, [1.0], 2.0)   # y = 1/(1-t)
