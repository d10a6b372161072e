"""ChargeController: potential (or charge) commands from measured states, four control laws.

Laws, sources and limits: README.md beside this file. The laws live in
``coulombfmu.analysis.charge_control`` (with the orbit families of
``coulombfmu.analysis.periodic_orbits``); this file maps variables to them.
"""

import math

import numpy as np

from coulombfmu.analysis import charge_control as cc
from coulombfmu.analysis.periodic_orbits import (InadmissibleOrbit, TwoCraft, full_state_orbit,
                                                 in_plane_orbit)
from coulombfmu.constants import MU_EARTH, R_GEO
from coulombfmu.fmi import Fmi2Slave, FmuError, Variable, matrix, vector

N_GEO = math.sqrt(MU_EARTH / R_GEO**3)
MAX_CRAFT = 8
EG = cc.EGliderParams()

VARIABLES = [
    Variable("law", "parameter", "Integer", start=1,
             choices={1: "constant potentials", 2: "periodic feed-forward (seed 004)",
                      3: "Coulomb tether separation feedback", 4: "E-Glider 2D PID (seed 002 §3.1)"},
             description="control law"),
    Variable("V_max", "parameter", unit="V", start=50e3, min=0.0, exclusive=True,
             description="potential limit of every craft (laws 2, 3)"),
    *vector("V_const", MAX_CRAFT, "parameter", "law 1: constant potential of craft b", "V"),
    Variable("mass1", "parameter", unit="kg", start=150.0, min=0.0, exclusive=True, description="mass of craft 1"),
    Variable("mass2", "parameter", unit="kg", start=150.0, min=0.0, exclusive=True, description="mass of craft 2"),
    Variable("radius1", "parameter", unit="m", start=1.0, min=0.0, exclusive=True, description="radius of craft 1"),
    Variable("radius2", "parameter", unit="m", start=1.0, min=0.0, exclusive=True, description="radius of craft 2"),
    Variable("mean_motion", "parameter", unit="rad/s", start=N_GEO, min=0.0, exclusive=True,
             description="mean motion of the reference orbit (laws 2, 3)"),
    Variable("pp_case", "parameter", "Integer", start=2, choices={1: "case A (+ root)", 2: "case B (- root)"},
             description="law 2: seed 004 Eq. 25 root"),
    Variable("pp_Ax", "parameter", unit="m", start=20.0, min=0.0, exclusive=True, description="law 2: amplitude A_x"),
    Variable("pp_period", "parameter", unit="s", start=8640.0, min=0.0, exclusive=True,
             description="law 2, in-plane orbits: relative-orbit period t_p"),
    Variable("pp_Az", "parameter", unit="m", start=0.0, min=0.0,
             description="law 2: amplitude A_z (0 for the in-plane family)"),
    Variable("pp_Bz", "parameter", start=2.0, description="law 2, full-state orbits: B_z (even integer)"),
    Variable("pp_lambda_D", "parameter", unit="m", start=180.0, min=0.0, exclusive=True,
             description="law 2: nominal Debye length the feed-forward is designed for (seed 004 Table 2)"),
    Variable("pp_schedule", "parameter", "Integer", start=1,
             choices={1: "from the measured separation", 2: "from time"}, description="law 2: Q~ schedule"),
    Variable("L_ref", "parameter", unit="m", start=25.0, min=0.0, exclusive=True, description="law 3: separation"),
    Variable("Kp", "parameter", unit="1/s2", start=cc.TetherGains().Kp, min=0.0, description="law 3: proportional gain"),
    Variable("Kd", "parameter", unit="1/s", start=cc.TetherGains().Kd, min=0.0, description="law 3: derivative gain"),
    Variable("eg_mass", "parameter", unit="kg", start=EG.mass, min=0.0, exclusive=True, description="law 4: mass"),
    Variable("eg_inertia", "parameter", unit="kg.m2", start=EG.inertia, min=0.0, exclusive=True,
             description="law 4: moment of inertia I_mz"),
    Variable("eg_arm", "parameter", unit="m", start=EG.arm, min=0.0, exclusive=True,
             description="law 4: electrode span L"),
    Variable("eg_Q0", "parameter", unit="C", start=EG.Q0, description="law 4: equilibrium net charge"),
    *vector("eg_target", 3, "parameter", "law 4: reference (X, R) [m] and theta [rad]"),
    *vector("eg_kp", 3, "parameter", "law 4: proportional gains (X, R, theta)", "1/s2", start=list(EG.kp)),
    *vector("eg_ki", 3, "parameter", "law 4: integral gains (X, R, theta)", "1/s3", start=list(EG.ki)),
    *vector("eg_kd", 3, "parameter", "law 4: derivative gains (X, R, theta)", "1/s", start=list(EG.kd)),
    Variable("eg_integral_limit", "parameter", unit="1", start=EG.integral_limit, min=0.0,
             description="law 4: anti-windup bound on the X error integral [m s]"),
    Variable("eg_Q_max", "parameter", unit="C", start=EG.Q_max, min=0.0, exclusive=True, description="law 4: |Q| limit"),
    Variable("eg_q_max", "parameter", unit="C", start=EG.q_max, min=0.0, exclusive=True, description="law 4: |q1|, |q2| limit"),
    Variable("eg_deadband", "parameter", unit="m", start=EG.deadband, min=0.0, description="law 4: dead band R_DB"),
    *vector("body[1].r", 3, "input", "position of craft 1, in H", "m", start=[-12.5, 0.0, 0.0]),
    *vector("body[1].v", 3, "input", "velocity of craft 1, in H", "m/s"),
    *vector("body[2].r", 3, "input", "position of craft 2, in H", "m", start=[12.5, 0.0, 0.0]),
    *vector("body[2].v", 3, "input", "velocity of craft 2, in H", "m/s"),
    Variable("lambda_D", "input", unit="m", start=180.0, description="measured Debye length (law 3)"),
    *vector("s", 2, "input", "law 4: E-Glider position (X axial, R radial)", "m"),
    *vector("s_dot", 2, "input", "law 4: E-Glider velocity (X, R)", "m/s"),
    Variable("theta", "input", unit="rad", start=0.0, description="law 4: E-Glider attitude angle"),
    Variable("theta_dot", "input", unit="rad/s", start=0.0, description="law 4: E-Glider angular rate"),
    *vector("E", 2, "input", "law 4: local electric field (X, R)", "V/m", start=[1.0, 0.0]),
    *matrix("G", 2, 2, "input", "law 4: local field gradient dE_i/ds_j (X, R)", "V/m2",
            start=[[0.0, 0.0], [0.0, 0.0]]),
    *vector("V_cmd", MAX_CRAFT, "output", "commanded potential of craft b", "V"),
    *vector("charge_cmd", 3, "output", "law 4: commanded charges (Q, q1, q2)", "C"),
    Variable("Q12", "output", unit="C2", description="laws 2, 3: commanded charge product q1 q2"),
    Variable("saturated", "output", "Boolean", description="a limit clipped the command"),
]


class ChargeController(Fmi2Slave):
    variables = VARIABLES
    summary = ("Charge-control laws: constant potentials, seed 004 periodic feed-forward, Coulomb tether "
               "separation feedback, and the seed 002 E-Glider 2D PID.")
    experiment = (0.0, 86400.0, 10.0)
    direct_feedthrough = True

    def initialize(self):
        p = self.values
        self.law = p["law"]
        self.state = np.zeros(1)   # law 4: integral of the X error [m s]
        if self.law == 2:
            sysm = TwoCraft(p["mass1"], p["mass2"], p["pp_lambda_D"], p["mean_motion"], R_sc=p["radius1"])
            case = "A" if p["pp_case"] == 1 else "B"
            try:
                self.orbit = (full_state_orbit(case, p["pp_Ax"], p["pp_Az"], p["pp_Bz"], sysm) if p["pp_Az"] > 0
                              else in_plane_orbit(case, p["pp_Ax"], p["pp_period"], sysm))
            except InadmissibleOrbit as exc:
                self.fail(f"the periodic orbit requested by pp_case, pp_Ax, pp_Az, pp_Bz is inadmissible: {exc}")
        if self.law == 4:
            self.eg = cc.EGliderParams(p["eg_mass"], p["eg_inertia"], p["eg_arm"], p["eg_Q0"],
                                       tuple(self.vec("eg_target", 3)), tuple(self.vec("eg_kp", 3)),
                                       tuple(self.vec("eg_ki", 3)), tuple(self.vec("eg_kd", 3)),
                                       p["eg_integral_limit"], p["eg_Q_max"], p["eg_q_max"], p["eg_deadband"])
        self.time = 0.0

    def _eglider_errors(self):
        tgt = np.asarray(self.eg.target)
        state = np.array([self.values["s[1]"], self.values["s[2]"], self.values["theta"]])
        rates = np.array([self.values["s_dot[1]"], self.values["s_dot[2]"], self.values["theta_dot"]])
        return state - tgt, rates

    def evaluate(self):
        p = self.values
        V = np.zeros(MAX_CRAFT)
        sat, Q12, charges = False, 0.0, (0.0, 0.0, 0.0)
        if self.law == 1:
            V = self.vec("V_const", MAX_CRAFT)
        elif self.law in (2, 3):
            r1, r2 = self.vec("body[1].r", 3), self.vec("body[2].r", 3)
            if not np.linalg.norm(r2 - r1) > 0:
                raise FmuError("body[1].r and body[2].r coincide: the separation is zero (valid range: > 0)")
            if self.law == 2:
                V[0], V[1], Qt, sat = cc.feed_forward_potentials(
                    self.orbit, r1, r2, self.time, "separation" if p["pp_schedule"] == 1 else "time", p["V_max"])
                Q12 = Qt * self.orbit.system.omega**2 / self.orbit.system.k_c
            else:
                if not p["lambda_D"] > 0:
                    raise FmuError(f"lambda_D = {p['lambda_D']!r} m is invalid: valid range is (0, inf)")
                g = cc.TetherGains(p["L_ref"], p["Kp"], p["Kd"])
                V[0], V[1], Q12, sat = cc.tether_potentials(
                    r1, self.vec("body[1].v", 3), r2, self.vec("body[2].v", 3), p["mass1"], p["mass2"],
                    p["radius1"], p["radius2"], p["mean_motion"], p["lambda_D"], g, p["V_max"])
        else:
            err, rates = self._eglider_errors()
            E = self.vec("E", 2)
            if not np.linalg.norm(E) > 0:
                raise FmuError("E = [0, 0] V/m is invalid: the E-Glider law needs a non-zero local field")
            accel = cc.eglider_accelerations(err, rates, np.array([self.state[0], 0.0, 0.0]), self.eg)
            try:
                *charges, sat = cc.eglider_charges(accel, self.vec("s", 2), p["theta"], E, self.mat("G", 2, 2), self.eg)
            except np.linalg.LinAlgError:
                raise FmuError("the E-Glider control matrix (seed 002 Eq. 3.5) is singular for this field and "
                               "gradient; increase eg_deadband") from None
        self.set_vec("V_cmd", V)
        self.set_vec("charge_cmd", charges)
        p["Q12"] = float(Q12)
        p["saturated"] = bool(sat)

    def step(self, t, h):
        if self.law == 4:
            err, _ = self._eglider_errors()
            lim = self.eg.integral_limit
            self.state = np.array([min(max(self.state[0] + err[0] * h, -lim), lim)])
        self.time = t + h
        self.evaluate()
