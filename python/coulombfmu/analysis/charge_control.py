"""Charge-control laws flown by the ChargeController FMU (one home; the FMU maps variables to these).

1. Constant potentials (e.g. a static equilibrium of :mod:`static_formations`).
2. Open-loop periodic feed-forward (seed 004 Eq. 26/28): Q~ as a function of the
   measured separation (or of time), split into equal-magnitude potentials by Eq. 14.
3. Two-craft Coulomb tether separation control: feedback linearization of the
   separation dynamics with a PD law, after Natarajan and Schaub, "Linear dynamics
   and stability analysis of a two-craft Coulomb tether formation" (JGCD 29(4), 2006),
   whose radial-tether equilibrium charge product this reduces to at zero error.
   For separation L of a radial tether, with reduced mass mu = m1 m2/(m1 + m2),
   ``mu L'' = 3 mu W^2 L + k_c Q12 f(L)/L^2`` with ``f = (1 + L/lambda_D) e^{-L/lambda_D}``
   (seed 004 Eq. 5 along the line), so the command
   ``Q12 = mu L^2 (-3 W^2 L - K_p (L - L_ref) - K_d L') / (k_c f(L))``
   gives ``e'' + K_d e' + K_p e = 0``. At e = 0 it is the equilibrium product
   ``-3 mu W^2 L^3 / (k_c f)`` (attraction). Potentials saturate at +/-V_max.
4. The E-Glider 2D controller of seed 002 §3.1: three parallel PIDs give the
   wanted accelerations (s_X'', s_R'', theta''); Eq. 3.5 is inverted for
   (dQ, S_q) and Eq. 3.6-3.7 give (dQ, q1, q2); inside the dead band |R| < R_DB
   the simplified law of Eq. 3.8 is used (printed there as ``m s_R''/E_X`` for dQ;
   on the axis only s_X is controllable by dQ E_X, so ``m s_X''/E_X`` is used);
   Q saturates, and (q1, q2) are scaled together to keep the direction of S_q.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..constants import K_COULOMB
from .periodic_orbits import PeriodicOrbit


def split_charge_product(Q12: float, radius1: float, radius2: float, V_max: float,
                         k_c: float = K_COULOMB) -> tuple[float, float, bool]:
    """Equal-magnitude charges q1 = sqrt|Q12| >= 0, q2 = sign(Q12) q1, as potentials (seed 004 Eq. 1, 14),
    saturated at V_max. ``k_c`` must be the constant the product was formed with."""
    q = math.sqrt(abs(Q12))
    V1, V2 = k_c * q / radius1, math.copysign(k_c * q / radius2, Q12) if Q12 != 0 else 0.0
    peak = max(abs(V1), abs(V2))
    if peak > V_max:
        s = V_max / peak
        return V1 * s, V2 * s, True
    return V1, V2, False


def feed_forward_potentials(orbit: PeriodicOrbit, r1: np.ndarray, r2: np.ndarray, t: float,
                            schedule: str, V_max: float) -> tuple[float, float, float, bool]:
    """Law 2: (V1, V2, Q~, saturated); Q~ from the craft-1 distance to the CM, M_r1 |r1 - r2|, or from time."""
    sysm = orbit.system
    if schedule == "time":
        Qt = orbit.Q_schedule(sysm.omega * t)
    else:
        Qt = orbit.Q_of_r(sysm.M * float(np.linalg.norm(np.asarray(r1) - np.asarray(r2))))
    Q12 = Qt * sysm.omega**2 / sysm.k_c              # Eq. 11 inverted
    # The orbit was designed with the seed's k_c (8.99e9); the craft feel the physical constant
    # (ElectrostaticForce: q = R V / K_COULOMB, F = K_COULOMB q1 q2 / d^2 ...). The design force
    # k_c Q12 / d^2 needs the physical product K_COULOMB q1 q2 = k_c Q12.
    V1, V2, sat = split_charge_product(Q12 * sysm.k_c / K_COULOMB, sysm.R_sc, sysm.R_sc, V_max)
    return V1, V2, Qt, sat


@dataclass(frozen=True)
class TetherGains:
    L_ref: float = 25.0
    Kp: float = (10 * 7.2921e-5) ** 2      # natural frequency 10 W
    Kd: float = 2 * 10 * 7.2921e-5         # critically damped


def tether_charge_product(L: float, L_dot: float, m1: float, m2: float, omega: float, debye: float,
                          g: TetherGains) -> float:
    """Law 3: the commanded charge product q1 q2 [C^2] (see module docstring)."""
    mu = m1 * m2 / (m1 + m2)
    f = (1.0 + L / debye) * math.exp(-L / debye)
    accel = -3.0 * omega**2 * L - g.Kp * (L - g.L_ref) - g.Kd * L_dot
    return mu * L**2 * accel / (K_COULOMB * f)


def tether_potentials(r1, v1, r2, v2, m1, m2, radius1, radius2, omega, debye, g: TetherGains, V_max):
    d = np.asarray(r2, float) - np.asarray(r1, float)
    L = float(np.linalg.norm(d))
    L_dot = float(d @ (np.asarray(v2, float) - np.asarray(v1, float))) / L
    Q12 = tether_charge_product(L, L_dot, m1, m2, omega, debye, g)
    V1, V2, sat = split_charge_product(Q12, radius1, radius2, V_max)
    return V1, V2, Q12, sat


@dataclass(frozen=True)
class EGliderParams:
    mass: float = 1.0
    inertia: float = 0.1            # I_mz [kg m^2]
    arm: float = 1.0                # L: electrodes at L/2 from the centre
    Q0: float = 0.0                 # equilibrium net charge [C]
    target: tuple[float, float, float] = (0.0, 0.0, 0.0)   # (X0, R0, theta0)
    kp: tuple[float, float, float] = (1e-4, 1e-4, 1e-3)
    ki: tuple[float, float, float] = (1e-7, 0.0, 0.0)      # integral on X only (seed 002 §3.1.3)
    kd: tuple[float, float, float] = (2e-2, 2e-2, 6e-2)
    integral_limit: float = 100.0   # anti-windup bound on the X error integral [m s]
    Q_max: float = 1e-5
    q_max: float = 1e-5
    deadband: float = 1.0           # R_DB [m]


def eglider_accelerations(err, err_dot, integral, p: EGliderParams) -> np.ndarray:
    """The three parallel PIDs of seed 002 §3.1.3: wanted (s_X'', s_R'', theta'')."""
    return -(np.asarray(p.kp) * err + np.asarray(p.ki) * integral + np.asarray(p.kd) * err_dot)


def eglider_charges(accel: np.ndarray, s: np.ndarray, theta: float, E: np.ndarray, G: np.ndarray,
                    p: EGliderParams) -> tuple[float, float, float, bool]:
    """Seed 002 Eq. 3.5-3.8: (Q, q1, q2, saturated) producing the wanted accelerations."""
    ax, ar, ath = accel
    E = np.asarray(E, float)
    G = np.asarray(G, float)
    if abs(s[1]) < p.deadband:                                   # Eq. 3.8 (see module docstring)
        dQ = p.mass * ax / E[0]
        S = np.array([0.0, p.inertia * ath / E[0]])
    else:                                                         # Eq. 3.5 inverted
        M = np.array([[E[0] / p.mass, G[0, 0] / p.mass, G[0, 1] / p.mass],
                      [E[1] / p.mass, G[1, 0] / p.mass, G[1, 1] / p.mass],
                      [0.0, -E[1] / p.inertia, E[0] / p.inertia]])
        dQ, Sx, Sr = np.linalg.solve(M, [ax, ar, ath])
        S = np.array([Sx, Sr])
    c, sn = math.cos(theta), math.sin(theta)
    q1 = (c * S[0] + sn * S[1]) / p.arm                            # Eq. 3.7, R(-theta) S / L
    q2 = (-sn * S[0] + c * S[1]) / p.arm
    Q = p.Q0 + dQ
    sat = False
    if abs(Q) > p.Q_max:
        Q, sat = math.copysign(p.Q_max, Q), True
    peak = max(abs(q1), abs(q2))
    if peak > p.q_max:                                            # direction-preserving saturation
        q1, q2, sat = q1 * p.q_max / peak, q2 * p.q_max / peak, True
    return Q, q1, q2, sat


def eglider_dipole(q1: float, q2: float, theta: float, arm: float) -> np.ndarray:
    """S_q in the global (X, R) axes from the differential charges (seed 002 Eq. 3.6)."""
    c, s = math.cos(theta), math.sin(theta)
    return arm * np.array([c * q1 - s * q2, s * q1 + c * q2])
