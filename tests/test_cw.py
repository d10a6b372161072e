"""Closed-form CW solution (physics/cw.py) against an independent matrix exponential."""

import math

import numpy as np
import pytest
from scipy.linalg import expm

from coulombfmu.constants import MU_EARTH, R_GEO
from coulombfmu.physics import cw

N = math.sqrt(MU_EARTH / R_GEO**3)


@pytest.mark.parametrize("t", [1e-3, 1.0, 60.0, 3600.0, 43200.0, 86164.0])
def test_stm_and_forced_response_equal_augmented_matrix_exponential(t):
    # Independent truth: X' = A X + B a with a constant gives
    # exp([[A, B], [0, 0]] t) = [[Phi, Gamma], [0, I]]. The exponential is taken
    # in dimensionless form (time n t, velocity / n, acceleration / n^2) so its
    # entries are O(1) and expm keeps ~1e-14 relative accuracy.
    A, B = cw.system_matrices(N)
    S = np.diag([1, 1, 1, N, N, N])           # X = S X_dimensionless
    M = np.zeros((9, 9))
    M[:6, :6] = np.linalg.inv(S) @ A @ S / N
    M[:6, 6:] = np.linalg.inv(S) @ B * N       # a = n^2 a_dimensionless
    E = expm(M * N * t)
    # Compare in the dimensionless form, against the largest entry: expm's error
    # is absolute at ~1e-15 of its norm (it is not accurate in tiny entries).
    phi = np.linalg.inv(S) @ cw.stm(N, t) @ S
    gamma = np.linalg.inv(S) @ cw.forced_response(N, t) * N**2
    assert np.max(np.abs(phi - E[:6, :6])) <= 1e-13 * np.max(np.abs(E[:6, :6]))
    assert np.max(np.abs(gamma - E[:6, 6:])) <= 1e-13 * np.max(np.abs(E[:6, 6:]))


def test_stm_composes():
    # Phi(t1 + t2) = Phi(t2) Phi(t1): the group property of a state transition matrix.
    assert np.allclose(cw.stm(N, 5000.0) @ cw.stm(N, 7000.0), cw.stm(N, 12000.0), rtol=1e-12, atol=1e-12)


def test_bounded_ellipse_is_2_to_1_and_periodic():
    X0 = cw.bounded_ellipse_state(10.0, N)
    T = 2 * math.pi / N
    ts = np.linspace(0, T, 721)
    X = np.array([cw.propagate(X0, N, t) for t in ts])
    assert np.allclose(X[-1], X0, atol=1e-9)
    assert math.isclose(np.ptp(X[:, 1]) / np.ptp(X[:, 0]), 2.0, rel_tol=1e-5)
