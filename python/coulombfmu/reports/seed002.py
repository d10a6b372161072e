"""Seed 002 (Corradino, E-Glider): the Mars blimp numbers (Eq. 2.1-2.18), the Kepler solver
(Appendix A2) and the §3.1 2D charge controller in closed loop on an analytic plant.
:func:`compute` returns rows and data; :func:`render` draws the response figure."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

from ..analysis import charging_figures as cf
from ..control import eglider
from ..physics import kepler
from .figures import figure
from .results import Config, Rendered, Section, make

#: the analytic plant of the E-Glider response (the thesis's PIC fields are not available)
ASTEROID = {"radius_m": 1000.0, "density_kg_m3": 2000.0, "G": 6.674e-11}
REFERENCE_POINT = np.array([800.0, 800.0])     # (X, R) from the asteroid's centre [m]
FIELD_MAGNITUDE = 1.0                          # |E0| at the reference point [V/m]
FIELD_GRADIENT = np.array([[-0.5, 0.2], [0.2, 0.5]])   # symmetric, trace-free [V/m^2]
START_OFFSET = np.array([10.0, -8.0, 0.3])     # X [m], R [m], theta [rad]


def compute(cfg: Config) -> Section:
    sec = Section("002")
    _mars_and_kepler(sec)
    res = eglider_response(quick=cfg.quick)
    sec.data["eglider"] = res
    e0 = np.linalg.norm(res["initial_error"][:2])
    sec.rows.append(make("002.sec3_1.pid_converges", "002", "§3.1, Fig. 3.4", "final/initial position error of the "
                         "2D PID", 0.01, max(np.linalg.norm(res["err"][-1, :2]) / e0, 1e-6), "1", None,
                         "converges from the offset start (seed: 'few to no oscillations'); bound: 1 % of the initial "
                         "offset", kind="upper"))
    sec.rows.append(make("002.eq2_4.hover_q_over_m", "002", "Eq. 2.4, §2.3.1", "hovering charge-to-mass ratio", None,
                         res["hover_q_over_m"], "C/kg", None, "the PIC field data are not available; ours is Eq. 2.4 "
                         f"with the documented analytic field ({ASTEROID['radius_m'] / 1e3:g} km, "
                         f"{ASTEROID['density_kg_m3']:g} kg/m3 asteroid, {FIELD_MAGNITUDE:g} V/m at "
                         f"{np.linalg.norm(REFERENCE_POINT):.0f} m)", reproducible=False))
    return sec


def _mars_and_kepler(sec: Section) -> None:
    m = cf.mars_blimp()
    bound = m["breakdown_areal_mass_bound_kg_per_m2"]
    rows = [("002.eq2_12.q_over_m", "Eq. 2.12", "Mars levitation charge-to-mass ratio", 7.8e-3,
             m["q_over_m_C_per_kg"], "C/kg", 0.01, ""),
            ("002.eq2_1.mars_debye", "Eq. 2.1, §2.5.2", "Debye length at 10 km on Mars", 0.015,
             m["debye_length_m"], "m", 0.05, ""),
            ("002.eq2_13.jsat", "Eq. 2.13", "negative-ion saturation current density", 2.5e-8,
             m["J_sat_A_per_m2"], "A/m2", 0.02, ""),
            ("002.eq2_17.p_over_m", "Eq. 2.17", "power per mass of the Mars blimp", 0.33,
             m["power_per_mass_W_per_kg"], "W/kg", 0.03, ""),
            ("002.eq2_18.areal_mass", "Eq. 2.18", "breakdown bound on M/R^2", 7.5e-6, bound, "kg/m2", 0.1,
             "our value follows from the thesis's own Eq. 2.15 with V_BR = 1 kV; the printed bound is "
             f"{bound / 7.5e-6:.0f}x smaller")]
    for rid, where, quantity, pub, ours, unit, tol, note in rows:
        sec.rows.append(make(rid, "002", where, quantity, pub, ours, unit, tol, note))
    worst = max(abs(kepler.eccentric_anomaly(M, e) - e * math.sin(kepler.eccentric_anomaly(M, e)) - M)
                for e in (0.0, 0.5, 0.9, 0.99) for M in np.linspace(-math.pi, math.pi, 201))
    sec.rows.append(make("002.a2.kepler_residual", "002", "Appendix A2", "Kepler residual |E - e sin E - M|, e <= 0.99",
                         1e-12, max(worst, 1e-17), "rad", None, "requirement: below 1e-12 (ours is the worst over a "
                         "grid)", kind="upper"))


def eglider_response(quick: bool = False) -> dict:
    """Closed loop of the seed 002 §3.1 controller on a documented analytic plant.

    Plant (2D, X axial, R radial, inertial as in §3.1.2): the :data:`ASTEROID`; the reference
    point :data:`REFERENCE_POINT` (off the axis, where seed 002 notes Eq. 3.5 is singular); a
    local field ``E(s) = E0 + G (s - s0)`` with |E0| = :data:`FIELD_MAGNITUDE` pointing away from
    the asteroid (so that the equilibrium charge of Eq. 2.4 alone balances gravity) and the
    gradient :data:`FIELD_GRADIENT` of near-surface photoelectron-sheath order. Q0 from Eq. 2.4
    (no SRP); electrodes at L/2 = 0.5 m; charges limited to 5 Q0 and 0.05 C.
    """
    a = ASTEROID
    GM = a["G"] * a["density_kg_m3"] * 4 / 3 * math.pi * a["radius_m"] ** 3
    s0, Gf = REFERENCE_POINT, FIELD_GRADIENT
    g0 = -GM * s0 / np.linalg.norm(s0) ** 3
    E0 = -g0 / np.linalg.norm(g0) * FIELD_MAGNITUDE
    m, I, arm = 1.0, 0.1, 1.0
    Q0 = float(-m * (g0 @ E0) / (E0 @ E0))        # Eq. 2.4 along the field: Q0 E0 + m g0 = 0
    p = eglider.EGliderParams(mass=m, inertia=I, arm=arm, Q0=Q0, target=(s0[0], s0[1], 0.0),
                              kp=(4e-4, 4e-4, 4e-3), ki=(1e-7, 0.0, 0.0), kd=(4e-2, 4e-2, 0.12),
                              Q_max=abs(Q0) * 5, q_max=0.05, deadband=1.0)
    dt, t_end = 1.0, 1500.0 if quick else 1800.0
    x = np.concatenate((s0 + START_OFFSET[:2], [START_OFFSET[2], 0.0, 0.0, 0.0]))   # X, R, theta, rates
    integ, rows = 0.0, []
    for k in range(int(t_end / dt)):
        s, th = x[0:2], x[2]
        err = np.array([s[0] - s0[0], s[1] - s0[1], th])
        integ = min(max(integ + err[0] * dt, -p.integral_limit), p.integral_limit)
        acc = eglider.eglider_accelerations(err, x[3:6], np.array([integ, 0, 0]), p)
        Q, q1, q2, _ = eglider.eglider_charges(acc, s, th, E0 + Gf @ (s - s0), Gf, p)
        S = eglider.eglider_dipole(q1, q2, th, arm)

        def rhs(t, y):
            EE = E0 + Gf @ (y[0:2] - s0)
            acc_s = -GM * y[0:2] / np.linalg.norm(y[0:2]) ** 3 + (Q * EE + Gf @ S) / m
            return np.concatenate((y[3:6], [acc_s[0], acc_s[1], (S[1] * EE[0] - S[0] * EE[1]) / I]))
        x = solve_ivp(rhs, (0, dt), x, rtol=1e-9, atol=1e-12).y[:, -1]
        rows.append(((k + 1) * dt, x[0] - s0[0], x[1] - s0[1], x[2], Q, q1, q2))
    t, ex, er, eth, Q, q1, q2 = np.array(rows).T
    return {"t": t, "err": np.column_stack((ex, er, eth)), "Q": Q, "q1": q1, "q2": q2,
            "hover_q_over_m": Q0 / m, "initial_error": START_OFFSET.copy()}


def render(sec: Section, out: Path) -> Rendered:
    r = Rendered()
    res = sec.data["eglider"]
    with figure(out, "002_fig3_4_eglider", r, "Seed 002 Fig. 3.4-style response of the 2D E-Glider charge controller "
                "(Eq. 3.5-3.8, PID) from an offset start, in an analytic field model (uniform field plus constant "
                "gradient balancing gravity at the reference; the thesis's PIC fields are not available).") as fig:
        ax1, ax2 = fig.add_subplot(121), fig.add_subplot(122)
        minutes = res["t"] / 60
        ax1.plot(minutes, res["err"][:, 0], label="X error [m]")
        ax1.plot(minutes, res["err"][:, 1], label="R error [m]")
        ax1.plot(minutes, np.degrees(res["err"][:, 2]), label="theta error [deg]")
        ax1.set(xlabel="time [min]", ylabel="state error [m] / [deg]")
        ax1.legend(fontsize=7)
        for key in ("Q", "q1", "q2"):
            ax2.plot(minutes, res[key] * 1e6, label=f"{key} [uC]")
        ax2.set(xlabel="time [min]", ylabel="commanded charge [uC]")
        ax2.legend(fontsize=7)
    return r
