"""Monolithic references: a system's equations as one scipy ODE, built from the same physics functions.

The co-simulation of a system must converge to these as the communication step shrinks
(verification step 3 of DESIGN.md).
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

from ..analysis import charge_control as cc
from ..physics import cw
from ..physics import electrostatics as es
from ..physics import plasma
from .systems import N_GEO


def two_craft_tether(t_end: float, L0: float = 25.1, rtol: float = 1e-12) -> np.ndarray:
    """TwoCraftTether as one ODE: CW for both craft, the law-3 charge product split into +/-V
    (PlasmaCharging tracks V_cmd with a 1 ms time constant, taken as exact here), q = R V / k_c and
    the shielded point-charge force with the average-GEO Debye length. Returns [r1, v1, r2, v2] at t_end."""
    lam = plasma.debye_length(plasma.load_environment("geo_average"))
    A, B = cw.system_matrices(N_GEO)
    g = cc.TetherGains(25.0)

    def rhs(t, y):
        r1, v1, r2, v2 = y[0:3], y[3:6], y[6:9], y[9:12]
        V1, V2, _, _ = cc.tether_potentials(r1, v1, r2, v2, 150.0, 150.0, 1.0, 1.0, N_GEO, lam, g, 50e3)
        F = es.point_charge_forces(np.array([r1, r2]), es.sphere_charge(np.array([V1, V2]), 1.0), lam)
        return np.concatenate((A @ y[0:6] + B @ (F[0] / 150.0), A @ y[6:12] + B @ (F[1] / 150.0)))

    y0 = np.zeros(12)
    y0[0], y0[6] = -12.5, L0 - 12.5
    sol = solve_ivp(rhs, (0, t_end), y0, method="DOP853", rtol=rtol, atol=rtol)
    return sol.y[:, -1]
