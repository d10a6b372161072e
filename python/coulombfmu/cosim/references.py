"""Monolithic references: a system's equations as one scipy ODE, built from the same physics functions.

The co-simulation of a system must converge to these as the communication step shrinks
(verification step 3 of DESIGN.md), at the order of the coupling: first for the zero-order hold,
second for the midpoint extrapolation (``cosim.master``); tests/test_systems.py checks both at
three steps. Each function mirrors its system in ``cosim/systems.py`` and the FMUs' defaults; a
parameter that drifts between them shows up as an error floor in those tests.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp

from ..analysis import charge_control as cc
from ..analysis.periodic_orbits import TABLE2, TwoCraft, in_plane_orbit
from ..analysis.static_formations import OMEGA_GEO_SEED001, formation_positions, solve_equilibrium
from ..constants import MU_EARTH, SOLAR_FLUX_1AU
from ..physics import charging, cw, plasma, rigid_body
from ..physics import electrostatics as es
from ..physics import relative_motion as rm
from ..physics.body_models import load_body_model
from ..physics.environment_model import LocalTimeDebye
from ..physics.interaction import MsmModel, PointChargeModel
from ..physics.rotations import dcm_from_quaternion
from ..physics.srp import SUN_DIRECTION_SEED004, srp_force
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


def three_craft_static(t_end: float, dx1: float = 0.0, rtol: float = 1e-12) -> np.ndarray:
    """ThreeCraftStatic as one ODE: CW at the seed 001 rate for three 150 kg craft, the minimum-norm
    equilibrium potentials held constant (law 1) and unshielded point charges of 1 m spheres
    (``PointChargeModel``, as ElectrostaticForce model 1). ``dx1`` offsets craft 1 along x (the
    system's perturbation ``craft1.r0[1]``). Returns the positions (3 x 3) at t_end."""
    P = formation_positions("3x", 10.0)
    V = solve_equilibrium(P, 150.0, OMEGA_GEO_SEED001).potentials(1.0)
    charges = PointChargeModel([load_body_model("sphere_r1m")] * 3)
    A, B = cw.system_matrices(OMEGA_GEO_SEED001)
    eye = [np.eye(3)] * 3

    def rhs(t, y):
        X = y.reshape(3, 6)
        F = charges.evaluate(X[:, 0:3], eye, V, np.inf).F_W
        return np.concatenate([A @ X[k] + B @ (F[k] / 150.0) for k in range(3)])

    y0 = np.zeros(18)
    for k in range(3):
        y0[6 * k: 6 * k + 3] = P[k]
    y0[6] += dx1    # craft1 is the second body of the formation (craft0, craft1, craft2)
    sol = solve_ivp(rhs, (0, t_end), y0, method="DOP853", rtol=rtol, atol=rtol * 1e-3)
    return sol.y[:, -1].reshape(3, 6)[:, 0:3]


def periodic_in_plane(t_end: float, rtol: float = 1e-12) -> np.ndarray:
    """PeriodicInPlane as one ODE: both craft as Encke deviations from the circular reference
    (OrbitalPropagator model 4) with SRP, the Eq. 26 feed-forward potentials on the time schedule
    (ChargeController law 2), the local-time Debye model (PlasmaEnvironment debye_model 1) and the
    shielded point-charge force in H of two 1 m spheres. Returns r1, r2 in H (2 x 3)."""
    w = TABLE2["omega"]
    m = TABLE2["m"]
    orbit = in_plane_orbit("B", 20.0, 2.4 * 3600, TwoCraft(m, m, TABLE2["lambda_d"], w, R_sc=1.0))
    radius = rm.ChiefOrbit(MU_EARTH, w).semi_major_axis
    debye = LocalTimeDebye(TABLE2["lambda_d"])
    a_srp = srp_force(math.pi, 1.3, SUN_DIRECTION_SEED004, SOLAR_FLUX_1AU) / m
    charges = PointChargeModel([load_body_model("sphere_r1m")] * 2)
    eye = [np.eye(3)] * 2

    def rhs(t, y):
        C_NH = rm.hill_dcm_NH(w * t)
        r_H = np.array([C_NH.T @ y[0:3], C_NH.T @ y[6:9]])
        V1, V2, _, _ = cc.feed_forward_potentials(orbit, r_H[0], r_H[1], t, "time", 1e6)
        F = charges.evaluate(r_H, eye, np.array([V1, V2]), debye(w * t)).F_W
        return np.concatenate([rm.encke_rhs(t, y[6 * k: 6 * k + 6], MU_EARTH, radius, w, 0.0,
                                            lambda tau, k=k: C_NH @ F[k] / m + a_srp) for k in range(2)])

    X = orbit.state(0.0)
    r0, v0 = X[:3], w * X[3:]
    y0 = np.concatenate([np.concatenate(rm.hill_to_inertial(s * r0, s * v0, 0.0, w)) for s in (1.0, -1.0)])
    sol = solve_ivp(rhs, (0, t_end), y0, method="DOP853", rtol=rtol, atol=rtol * 1e-3)
    C_HN = rm.hill_dcm_NH(w * t_end).T
    return np.array([C_HN @ sol.y[0:3, -1], C_HN @ sol.y[6:9, -1]])


def charging_transient(times: np.ndarray, rtol: float = 1e-10) -> np.ndarray:
    """ChargingTransient as one ODE: the potential of a 0.5 m sphere (vacuum capacitance) in the
    average GEO plasma under potential command 6 kV with a 200 mW emitter (PlasmaCharging mode 2
    from a constant PlasmaEnvironment). Returns V at ``times``."""
    env = plasma.load_environment("geo_average")
    col = plasma.Collector(1, 0.5)
    C = plasma.sphere_capacitance_vacuum(0.5)
    em = charging.Emitter(P_max=0.2)
    lam = plasma.debye_length(env)

    def rhs(t, y):
        return [charging.charging_rhs(y[0], env, col, C, em, 2, 6000.0, True, lam)[0]]

    sol = solve_ivp(rhs, (0.0, float(times[-1])), [0.0], method="Radau", t_eval=times, rtol=rtol, atol=1e-6)
    return sol.y[0]


def electrostatic_despin(t_end: float, rtol: float = 1e-11) -> np.ndarray:
    """ElectrostaticDespin as one ODE: the cylinder's attitude (quaternion N->B, body rate) under the
    MSM torque from the 1 m sphere 15 m away, both at +20 kV, vacuum. Returns [q, omega] at t_end."""
    m, R, h = 100.0, 0.5, 3.0
    J = np.diag([m * (3 * R**2 + h**2) / 12, m * R**2 / 2, m * (3 * R**2 + h**2) / 12])
    J_inv = np.linalg.inv(J)
    model = MsmModel([load_body_model("sphere_d1m"), load_body_model("cylinder_3x1_smsm")], shielding=False)
    positions = np.array([[0.0, 0.0, 0.0], [15.0, 0.0, 0.0]])
    V = np.array([20e3, 20e3])

    def rhs(t, y):
        q = y[0:4] / np.linalg.norm(y[0:4])
        L = model.evaluate(positions, [np.eye(3), dcm_from_quaternion(q)], V, np.inf).L_B[1]
        return rigid_body.attitude_rhs(q, y[4:7], J, J_inv, L)

    y0 = np.array([1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 3e-4])
    sol = solve_ivp(rhs, (0, t_end), y0, method="DOP853", rtol=rtol, atol=rtol * 1e-3)
    return sol.y[:, -1]
