"""The reference systems of ``ssp/``, defined once as code.

``tools/make_systems.py`` writes ``ssp/<System>/SystemStructure.ssd`` and its
``resources/*.ssv`` from these definitions (a test checks the committed files
are current); ``coulombfmu build`` packs them with the FMUs into
``build/ssp/<System>.ssp``. A *catalog* maps FMU name -> {variable: (causality,
type)} and is read from the built FMUs or the slave classes.
"""

from __future__ import annotations

import math

import numpy as np

from ..analysis.periodic_orbits import TABLE2, in_plane_orbit
from ..analysis.static_formations import OMEGA_GEO_SEED001, formation_positions, solve_equilibrium
from ..constants import MU_EARTH, R_GEO
from .ssd import Component, Connection, SspError, System, cast_value

N_GEO = math.sqrt(MU_EARTH / R_GEO**3)
XYZ = (1, 2, 3)
ENV_SIGNALS = [f"{v}[{k}]" for v in ("n_e", "T_e", "n_i", "T_i") for k in (1, 2)] + ["lambda_D", "sunlit", "j_ph", "T_ph"]


class SystemBuilder:
    def __init__(self, name: str, description: str, stop: float, step: float, catalog: dict):
        self.system = System(name, {}, [], 0.0, stop, step, description)
        self.catalog = catalog

    def _var(self, fmu: str, var: str) -> tuple[str, str]:
        try:
            return self.catalog[fmu][var]
        except KeyError:
            raise SspError(f"system {self.system.name}: {fmu} has no variable {var!r}") from None

    def add(self, name: str, fmu: str, **params) -> "SystemBuilder":
        comp = Component(name, f"resources/{fmu}.fmu")
        for key, value in params.items():
            var = key.replace("__", ".")
            causality, t = self._var(fmu, var)
            if causality not in ("parameter", "input"):
                raise SspError(f"system {self.system.name}: {name}.{var} is an {causality}, not settable")
            comp.parameters[var] = (t, cast_value(t, value, f"system {self.system.name}: {name}.{var}"))
        self.system.components[name] = comp
        return self

    def connect(self, a: str, a_var: str, b: str, b_var: str) -> "SystemBuilder":
        ca, cb = self.system.components[a], self.system.components[b]
        ka, ta = self._var(ca.fmu_name, a_var)
        kb, tb = self._var(cb.fmu_name, b_var)
        ca.connectors[a_var] = (ka, ta)
        cb.connectors[b_var] = (kb, tb)
        self.system.connections.append(Connection(a, a_var, b, b_var))
        return self

    def connect_vector(self, a, a_base, b, b_base, n=3):
        for i in range(1, n + 1):
            self.connect(a, f"{a_base}[{i}]", b, f"{b_base}[{i}]")
        return self


def vec_params(prefix: str, values) -> dict:
    return {f"{prefix}[{i + 1}]": float(v) for i, v in enumerate(values)}


def two_craft_tether(catalog: dict) -> System:
    b = SystemBuilder("TwoCraftTether", "Two craft in GEO held on a 25 m radial Coulomb tether by separation "
                      "feedback (ChargeController law 3), starting 10 cm long; point charges with Debye shielding.",
                      86400.0, 10.0, catalog)
    b.add("env", "PlasmaEnvironment", environment="geo_average")
    for k, x0 in ((1, -12.5), (2, 12.6)):
        b.add(f"craft{k}", "OrbitalPropagator", model=1, mass=150.0, mean_motion=N_GEO, **{"r0[1]": x0})
        b.add(f"att{k}", "Attitude")
        b.add(f"chg{k}", "PlasmaCharging", mode=2, radius=1.0)
    b.add("coulomb", "ElectrostaticForce", model=1, n_bodies=2, attitude_frame=2)
    b.add("control", "ChargeController", law=3, L_ref=25.0, V_max=50e3, mean_motion=N_GEO)
    for k in (1, 2):
        c, a, body = f"craft{k}", f"att{k}", f"body[{k}]"
        b.connect_vector(c, "r", "coulomb", f"{body}.r").connect_vector(c, "r", "control", f"{body}.r")
        b.connect_vector(c, "v", "control", f"{body}.v").connect_vector(c, "R_N", a, "R_N")
        b.connect_vector(a, "q", "coulomb", f"{body}.q", 4)
        b.connect_vector("coulomb", f"{body}.F", c, "F").connect_vector("coulomb", f"{body}.L", a, "L")
        b.connect("control", f"V_cmd[{k}]", f"chg{k}", "V_cmd").connect(f"chg{k}", "V", "coulomb", f"{body}.V")
        for s in ENV_SIGNALS:
            b.connect("env", s, f"chg{k}", s)
    b.connect("craft1", "theta", "coulomb", "theta")
    b.connect("env", "lambda_D", "coulomb", "lambda_D").connect("env", "lambda_D", "control", "lambda_D")
    return b.system


def three_craft_static(catalog: dict) -> System:
    P = formation_positions("3x", 10.0)
    eq = solve_equilibrium(P, 150.0, OMEGA_GEO_SEED001)
    V = eq.potentials(1.0)
    b = SystemBuilder("ThreeCraftStatic", "The seed 001 three-craft x-axis static Coulomb formation (L = 10 m, "
                      "150 kg, 1 m spheres) flown open loop with the minimum-norm equilibrium potentials.",
                      7200.0, 10.0, catalog)
    for k in range(3):
        b.add(f"craft{k}", "OrbitalPropagator", model=1, mass=150.0, mean_motion=OMEGA_GEO_SEED001,
              **vec_params("r0", P[k]))
    b.add("coulomb", "ElectrostaticForce", model=1, n_bodies=3, debye_shielding=False,
          **{f"body[{k + 1}].r[1]": P[k][0] for k in range(3)})
    b.add("control", "ChargeController", law=1, **vec_params("V_const", V))
    for k in range(3):
        body = f"body[{k + 1}]"
        b.connect_vector(f"craft{k}", "r", "coulomb", f"{body}.r").connect_vector("coulomb", f"{body}.F", f"craft{k}", "F")
        b.connect("control", f"V_cmd[{k + 1}]", "coulomb", f"{body}.V")
    return b.system


def periodic_in_plane(catalog: dict) -> System:
    w = TABLE2["omega"]
    orbit = in_plane_orbit("B", 20.0, 2.4 * 3600)
    X = orbit.state(0.0)
    r0, v0 = X[:3], w * X[3:]
    b = SystemBuilder("PeriodicInPlane", "Seed 004 case B in-plane periodic Coulomb formation (A_x = 20 m, "
                      "t_p = 2.4 h) flown open loop with the Eq. 26 feed-forward, propagated in inertial "
                      "two-body dynamics with SRP and a varying Debye length (seed 004 §6-7).", 172800.0, 60.0, catalog)
    b.add("env", "PlasmaEnvironment", debye_model=1, mean_motion=w, lambda_mean=TABLE2["lambda_d"])
    for k, s in ((1, 1.0), (2, -1.0)):
        b.add(f"craft{k}", "OrbitalPropagator", model=4, mass=TABLE2["m"], mean_motion=w, srp_area=math.pi,
              **vec_params("r0", s * r0), **vec_params("v0", s * v0))
    b.add("coulomb", "ElectrostaticForce", model=1, n_bodies=2)
    b.add("control", "ChargeController", law=2, pp_case=2, pp_Ax=20.0, pp_period=2.4 * 3600, pp_schedule=2,
          mean_motion=w, V_max=1e6, pp_lambda_D=TABLE2["lambda_d"])
    for k in (1, 2):
        body = f"body[{k}]"
        b.connect_vector(f"craft{k}", "r", "coulomb", f"{body}.r").connect_vector(f"craft{k}", "r", "control", f"{body}.r")
        b.connect_vector(f"craft{k}", "v", "control", f"{body}.v")
        b.connect_vector("coulomb", f"{body}.F", f"craft{k}", "F")
        b.connect("control", f"V_cmd[{k}]", "coulomb", f"{body}.V")
    b.connect("env", "lambda_D", "coulomb", "lambda_D")
    return b.system


def charging_transient(catalog: dict) -> System:
    b = SystemBuilder("ChargingTransient", "Seed 001 Fig. 12: a 1 m diameter craft in the average GEO plasma "
                      "charged from 0 to 6 kV with a 200 mW emitter.", 0.03, 1e-3, catalog)
    b.add("env", "PlasmaEnvironment", environment="geo_average")
    b.add("chg", "PlasmaCharging", mode=2, radius=0.5, P_max=0.2, V_cmd=6000.0)
    for s in ENV_SIGNALS:
        b.connect("env", s, "chg", s)
    return b.system


def electrostatic_despin(catalog: dict) -> System:
    m, R, h = 100.0, 0.5, 3.0
    I_broad, I_axis = m * (3 * R**2 + h**2) / 12, m * R**2 / 2
    b = SystemBuilder("ElectrostaticDespin", "A 3 m x 1 m cylinder (SMSM) spinning near a 1 m sphere 15 m away, "
                      "both at +20 kV: the seed 000 Eq. 61-68 sin(2 theta) torque slows the spin and turns "
                      "it into a libration about the axis-perpendicular attitude.", 20000.0, 10.0, catalog)
    b.add("coulomb", "ElectrostaticForce", model=2, n_bodies=2, attitude_frame=1, debye_shielding=False,
          **{"body[1].geometry": "sphere_d1m", "body[2].geometry": "cylinder_3x1_smsm", "body[1].r[1]": 0.0,
             "body[2].r[1]": 15.0, "body[1].V": 20e3, "body[2].V": 20e3})
    b.add("att", "Attitude", **{"J[1,1]": I_broad, "J[2,2]": I_axis, "J[3,3]": I_broad, "omega0[3]": 3e-4})
    b.connect_vector("att", "q", "coulomb", "body[2].q", 4).connect_vector("coulomb", "body[2].L", "att", "L")
    return b.system


SYSTEMS = {"TwoCraftTether": two_craft_tether, "ThreeCraftStatic": three_craft_static,
           "PeriodicInPlane": periodic_in_plane, "ChargingTransient": charging_transient,
           "ElectrostaticDespin": electrostatic_despin}


def catalog_from_slaves(slaves: dict) -> dict:
    """{fmu: {var: (causality, type)}} from slave classes (``fmi.build.load_slave_class``)."""
    return {name: {v.name: (v.causality, v.type) for v in cls.variables} for name, cls in slaves.items()}


def catalog_from_fmus(paths) -> dict:
    from fmpy import read_model_description
    out = {}
    for p in paths:
        md = read_model_description(str(p))
        out[md.modelName] = {v.name: (v.causality, v.type) for v in md.modelVariables}
    return out
