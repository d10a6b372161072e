"""physics/integrators.py: the carried-step DOP853 the FMUs integrate with, against closed forms
and scipy's DOP853 (whose tableau and step control it uses)."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from coulombfmu.physics.integrators import Dop853, Dop853Floats, IntegrationError


def oscillator(t, y):
    return np.array([y[1], -y[0]])


def oscillator_list(t, y):
    return [y[1], -y[0]]


@pytest.mark.parametrize("cls, fun, y0", [(Dop853, oscillator, np.array([1.0, 0.0])),
                                          (Dop853Floats, oscillator_list, [1.0, 0.0])])
def test_harmonic_oscillator_over_many_communication_steps(cls, fun, y0):
    """x'' = -x from (1, 0): x(t) = cos t, v = -sin t (closed form), in 100 calls of 0.5 s at rtol 1e-11:
    as accurate as scipy's DOP853 in one call (2.95e-11 here), with the step size carried between calls."""
    I, y, t = cls(1e-11, 1e-11), y0, 0.0
    for _ in range(100):
        y = I.integrate(fun, t, y, t + 0.5)
        t += 0.5
    assert abs(y[0] - math.cos(50.0)) < 5e-11 and abs(y[1] + math.sin(50.0)) < 1e-10
    ref = solve_ivp(oscillator, (0, 50), [1.0, 0.0], method="DOP853", rtol=1e-11, atol=1e-11)
    assert I.evaluations < 1.3 * ref.nfev                 # carried steps: no fresh start per call


def test_the_float_version_is_the_array_version():
    I, J = Dop853(1e-10, [1e-10, 1e-10]), Dop853Floats(1e-10, [1e-10, 1e-10])
    a, b = np.array([0.3, -0.2]), [0.3, -0.2]
    for k in range(20):
        a, b = I.integrate(oscillator, k * 0.7, a, (k + 1) * 0.7), J.integrate(oscillator_list, k * 0.7, b, (k + 1) * 0.7)
    assert np.allclose(a, b, rtol=1e-13, atol=1e-15) and I.steps == J.steps


def test_a_blow_up_is_reported():
    with pytest.raises(IntegrationError):
        Dop853(1e-10, 1e-10).integrate(lambda t, y: np.array([y[0] ** 2]), 0.0, np.array([1.0]), 2.0)   # y = 1/(1-t)
