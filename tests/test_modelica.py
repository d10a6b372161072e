"""The Modelica library models/CoulombFMU against the FMUs, the physics and the SSP systems.

Compiled and simulated with rumoca 0.10.2 (a test dependency); the MSL subset the library uses is in
tests/modelica/ (test scaffolding: users load the real MSL 4.0). Tolerances are justified where
they are set; models/README.md has the comparison table these tests measure.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

from coulombfmu.cosim.master import run_system
from coulombfmu.cosim.systems import SYSTEMS
from coulombfmu.cosim.systems.electrostatic_despin import Spec as DespinSpec
from coulombfmu.packaging.modelica import BODY_MODELS_FILE, body_models_order, body_models_package
from coulombfmu.packaging.systems import build_systems

from modelica_harness import (FmuVariables, LIBRARY, harness_source, modelica_name, series, session, simulate,
                              typed)

ROOT = Path(__file__).resolve().parents[1]
COMPONENTS = ["OrbitalPropagator", "Attitude", "ElectrostaticForce", "PlasmaEnvironment", "PlasmaCharging",
              "ChargeController", "EGliderController", "AirlessBody", "FieldForce"]
EXAMPLES = ["TwoCraftTether", "ThreeCraftStatic", "PeriodicInPlane", "ChargingTransient", "ElectrostaticDespin",
            "EGliderHover"]


@pytest.fixture(scope="module")
def mo():
    return session()


@pytest.fixture(scope="module")
def ssp_paths(fmu_paths):
    return {p.stem: p for p in build_systems(ROOT, log=lambda *_: None)}


# -- the library's structure ---------------------------------------------------------------------

def classes_in(package_file: Path) -> list[str]:
    """Top-level class and constant names declared inside a package.mo (one nesting level)."""
    text = package_file.read_text()
    body = text.split("\n", 2)[2]
    return re.findall(r"^  (?:(?:partial |final |encapsulated )*(?:model|function|package|record|connector|block|type)"
                      r"|constant [\w.]+) (\w+)", body, flags=re.M)


@pytest.mark.parametrize("folder", ["", "Interfaces", "Functions", "BodyModels", "Components", "Examples"])
def test_every_package_folder_has_package_mo_and_a_complete_package_order(folder):
    path = LIBRARY / folder
    assert (path / "package.mo").is_file() and (path / "package.order").is_file()
    order = (path / "package.order").read_text().split()
    files = sorted(p.stem for p in path.glob("*.mo") if p.name != "package.mo")
    subdirs = sorted(p.name for p in path.iterdir() if p.is_dir())
    assert sorted(order) == sorted(files + subdirs + classes_in(path / "package.mo")), folder


def test_body_models_are_the_library_ones():
    # the generated CoulombFMU.BodyModels must carry exactly the spheres the FMU reads by name
    assert BODY_MODELS_FILE.read_text() == body_models_package(), "run tools/make_modelica_body_models.py"
    assert (BODY_MODELS_FILE.parent / "package.order").read_text() == body_models_order()


def test_every_class_is_documented():
    for path in LIBRARY.rglob("*.mo"):
        text = path.read_text()
        if path.parent.name == "BodyModels":
            continue   # generated data, documented once in its package annotation
        n_classes = len(re.findall(r"^\s*end (?!if;|for;|when;|while;)\w+;", text, flags=re.M))
        assert text.count("Documentation(info=") >= n_classes, f"{path}: a class without Documentation"


def declared_parameters(component: str) -> list[str]:
    text = (LIBRARY / "Components" / f"{component}.mo").read_text()
    public = text.split("protected", 1)[0]
    return re.findall(r"^\s*parameter [\w.]+ ('?\w+'?)", public, flags=re.M)


@pytest.mark.parametrize("component", COMPONENTS)
def test_no_unused_parameters(component):
    text = (LIBRARY / "Components" / f"{component}.mo").read_text()
    for p in declared_parameters(component):
        uses = len(re.findall(rf"(?<![\w.']){re.escape(p)}(?![\w'])", text))
        assert uses >= 2, f"{component}.{p} is declared but never used"


# -- the interface: names, causalities, units, ranges and defaults of the FMU ---------------------

#: FMU variables the Modelica component does not have, and why (models/README.md says the same)
FMU_ONLY = {
    "tolerance": "the tool's solver tolerance applies",
    "max_internal_steps": "the tool's solver has its own limits",
    "environment": "a data-file name: the populations are parameters (env_n_e, ...)",
    "distance_au": "only the solar_wind data file uses it",
    "mutual_capacitance": "FMU only",
    "msm_solver": "the direct solve (the FMU's default) is what Modelica does",
    "geometry": "a data-file name: the spheres are parameter arrays (sphere_position, ...)",
    **{name: "spherical-harmonics gravity from a coefficient file: FMU only (the point mass here)"
       for name in ("body_gravity_file", "body_gravity_degree", "body_rotation_rate", "body_rotation_axis",
                    "body_rotation_angle0", "gravity_file", "gravity_degree", "rotation_rate", "rotation_axis",
                    "rotation_angle0")},
    "field_file": "a grid file: the grid field (AirlessBody field_model 1, FieldForce method 2) is FMU only",
    "field_decay_length": "the grid's far-field decay: FMU only",
}
#: Modelica parameters with no FMU counterpart (they replace the FMU's file names)
MODELICA_ONLY = {"env_n_e", "env_T_e", "env_n_i", "env_T_i", "env_j_ph", "env_T_ph",
                 "n_spheres", "sphere_body", "sphere_position", "sphere_radius"}

#: ElectrostaticForce's interface is checked with 3 of its up to 8 bodies: the arrays have n_bodies
#: elements, and rumoca's compile time grows steeply with n_bodies (8 bodies: about 6 minutes)
INTERFACE_BODIES = 3


def interface_model(mo, component):
    fmu = FmuVariables.read(component)
    params, extra = {}, ""
    if component == "ElectrostaticForce":
        params = {"n_bodies": INTERFACE_BODIES}
        extra = "sphere_position=[0.0, 0, 0; 10, 0, 0; 20, 0, 0]"      # apart, with the body inputs all at 0
        fmu.groups = {b: g for b, g in fmu.groups.items()
                      if not re.match(r"body\[(\d+)\]", b) or int(b[5:b.index("]")]) <= INTERFACE_BODIES}
    src = harness_source(component, f"Interface{component}", fmu, params, {}, modelica_only=extra)
    return fmu, mo.loads(src, model=f"Interface{component}")


@pytest.mark.parametrize("component", COMPONENTS)
def test_variables_units_ranges_and_defaults_are_the_fmus(mo, component):
    fmu, m = interface_model(mo, component)
    assert m.structure().is_balanced
    info = {}
    for view in ("parameters", "algebraics", "outputs", "states"):
        for v in getattr(m, view):
            info[v.name[2:]] = (view, v)
    result_names = set(m.simulate(t=(0.0, 1.0), dt=1.0).names)
    checked = 0
    for base, group in fmu.groups.items():
        leaf = base.rsplit(".", 1)[-1]
        if leaf in FMU_ONLY:
            continue
        name = modelica_name(base)
        sample = next(iter(group.values()))
        if sample.type == "Boolean" and sample.causality == "output":
            assert f"c.{name}" in result_names, f"{component}: output {base} missing"
            continue
        assert name in info, f"{component}: FMU variable {base} has no Modelica counterpart"
        view, v = info[name]
        want_view = {"parameter": "parameters", "output": "outputs", "input": "algebraics"}[sample.causality]
        assert view == want_view or (want_view == "outputs" and view == "states"), (base, view)
        dims = fmu.dims(base)
        assert list(v.dims) == dims, (base, v.dims, dims)
        assert (v.unit or None) == (sample.unit or None), (base, v.unit, sample.unit)
        if sample.causality == "parameter":
            if sample.type in ("Real", "Integer") and sample.min is not None:
                assert v.min == float(sample.min), (base, v.min, sample.min)
            if sample.type in ("Real", "Integer") and sample.max is not None:
                assert v.max == float(sample.max), (base, v.max, sample.max)
            if v.value is not None and sample.start is not None and base != "n_bodies":   # the harness sets n_bodies
                assert v.value == pytest.approx(float(typed(sample, sample.start)), rel=1e-15), (base, v.value, sample.start)
        checked += 1
    assert checked >= 8
    fmu_names = {b.rsplit(".", 1)[-1] for b in fmu.groups}
    extra = {p.strip("'") for p in declared_parameters(component)} - fmu_names - MODELICA_ONLY
    assert not extra, f"{component}: parameters that the FMU does not have: {extra}"


# -- functions against python/coulombfmu/physics ---------------------------------------------------

def test_functions_equal_the_python_physics(mo):
    from coulombfmu.constants import MU_EARTH, R_GEO
    from coulombfmu.control import charge_control as cc
    from coulombfmu.control import eglider
    from coulombfmu.physics import kepler, msm, plasma, rigid_body, rotations
    from coulombfmu.physics import electrostatics as es
    from coulombfmu.physics import relative_motion as rm
    from coulombfmu.physics.environment_model import LocalTimeDebye
    src = """model F
  import F = CoulombFMU.Functions;
  Real C = F.sphereCapacitance(0.7);
  Real w1 = F.pairForceWeight(1e-6, -2e-6, 25.0, 180.0, 1, true);
  Real w2 = F.pairForceWeight(1e-6, -2e-6, 25.0, 180.0, 2, true);
  Real Cq[3, 3] = F.quaternionToDCM({0.9, 0.1, 0.2, 0.3});
  Real qd[4] = F.quaternionRate({0.9, 0.1, -0.2, 0.3}, {0.01, -0.02, 0.03});
  Real dg[3] = F.differentialGravity({10.0, -5.0, 1.0}, {42164137.0, 0.0, 0.0}, 3.986004418e14);
  Real gg[3] = F.gravityGradientTorque({4e7, 1e7, 1e6}, 3.986004418e14, [60.0, 1, 2; 1, 50, 3; 2, 3, 40]);
  Real nu = F.trueAnomaly(4.0, 0.3);
  Real nu2 = F.trueAnomaly(2.5, 0.95);
  Real lam = F.debyeLength({780000.0, 310000.0, 190000.0, 390000.0}, {550.0, 8680.0, 800.0, 15800.0});
  Real Ip = F.plasmaCurrent(1000.0, {780000.0, 310000.0}, {550.0, 8680.0}, {190000.0, 390000.0}, {800.0, 15800.0}, true, 2e-5, 2.0, 180.0);
  Real In = F.plasmaCurrent(-3000.0, {780000.0, 310000.0}, {550.0, 8680.0}, {190000.0, 390000.0}, {800.0, 15800.0}, false, 2e-5, 2.0, 180.0);
  Real I2 = F.plasmaCurrent(500.0, {780000.0, 310000.0}, {550.0, 8680.0}, {190000.0, 390000.0}, {800.0, 15800.0}, false, 0.0, 2.0, 180.0, 2, 0.5, {1.0, 1.0, 1.0}, 1e-4, 10.0, 3.0);
  Real I3 = F.plasmaCurrent(500.0, {780000.0, 310000.0}, {550.0, 8680.0}, {190000.0, 390000.0}, {800.0, 15800.0}, false, 0.0, 2.0, 180.0, 3, 0.5, {1.0, 2.0, 0.5}, 1e-4, 10.0, 0.0);
  Real I4 = F.plasmaCurrent(500.0, {780000.0, 310000.0}, {550.0, 8680.0}, {190000.0, 390000.0}, {800.0, 15800.0}, false, 0.0, 2.0, 180.0, 4, 0.5, {1.0, 1.0, 1.0}, 1e-4, 10.0, 0.0);
  Real Q12 = F.tetherChargeProduct(25.1, 0.002, 150.0, 120.0, 7.29e-5, 180.0, 25.0, 5e-7, 1.4e-3);
  Real V[2] = F.splitChargeProduct(-1e-9, 1.0, 2.0, 5e4);
  Real lt = F.localTimeDebye(1.3, 2.0, 180.0, {-0.25, 0.08, 0.03}, {0.05, -0.03, 0.01}, -0.05);
  Real ch[3] = F.egliderCharges({1e-3, 2e-3, 1e-4}, {10.0, 5.0}, 0.3, {1.0, 0.5}, [0.01, 0.002; 0.003, 0.02], 1.0, 0.1, 1.0, 1e-6, 1e-3, 1e-3, 1.0);
  Real x[3] = F.solveLinear([0.0, 1, 0; 1, 3, 1; 2, 1, 4], {1.0, 2, 3});
  Real FL[2, 6] = F.msmForceTorque([0.0, 0, 0; 0, 1, 0; 10, 0, 0.5], {1e-6, 2e-6, -1e-6}, {1, 1, 2}, [0.0, 0.5, 0; 10, 0, 0], 100.0, 1, true);
  Real Acw[6, 6] = F.cwSystemMatrix(7.2921e-5);
  Real S[3, 3] = F.msmElastance([0.0, 0, 0; 0, 1, 0; 10, 0, 0.5], {0.5, 0.5, 1.0}, {1, 1, 2}, 100.0, true);
  Real pg[3];
  Real pG[3, 3];
  Real yphi;
  Real yE[3];
  Real yG[3, 3];
  Real mQ;
  Real mS[3];
  Real mI[3, 3];
  Real fF[3];
  Real fL[3];
equation
  (pg, pG) = F.pointMassGravity({-1300.0, 700.0, 400.0}, 559.1);
  (yphi, yE, yG) = F.yukawaSheath({-57.0, 8.0, 3.0}, -10.0, 50.0, 10.0);
  (mQ, mS, mI) = F.chargeMoments([1.0, 0, 0; -1, 0.5, 0; 0, 0.2, 1.5], {1e-6, -2e-6, 3e-6});
  (fF, fL) = F.fieldMomentsForceTorque(mQ, mS, mI, {0.003, -0.001, 0.002},
    [2e-5, 1e-6, -3e-6; 1e-6, -1e-5, 2e-6; -3e-6, 2e-6, -1e-5], F.quaternionToDCM({0.9, 0.1, -0.2, 0.3}));
end F;"""
    r = mo.loads(src, model="F").simulate(t=(0.0, 1.0), dt=1.0)
    got = lambda n: float(r[n][0])
    vec = lambda n, k: np.array([got(f"{n}[{i}]") for i in range(1, k + 1)])
    geo = plasma.load_environment("geo_average")
    expect = {
        "C": es.sphere_capacitance(0.7),
        "w1": es.pair_force_weight(1e-6, -2e-6, 25.0, 180.0, "gradient"),
        "w2": es.pair_force_weight(1e-6, -2e-6, 25.0, 180.0, "king"),
        "nu": kepler.true_anomaly(4.0, 0.3) % (2 * math.pi),
        "nu2": kepler.true_anomaly(2.5, 0.95) % (2 * math.pi),
        "lam": plasma.debye_length(geo),
        "Ip": plasma.plasma_current(1000.0, geo, plasma.Collector(1, 1.0), True, 180.0),
        "In": plasma.plasma_current(-3000.0, geo, plasma.Collector(1, 1.0), False, 180.0),
        "I2": plasma.plasma_current(500.0, geo, plasma.Collector(2, 0.5, flow_factor=3.0), False, 180.0),
        "I3": plasma.plasma_current(500.0, geo, plasma.Collector(3, 0.5, (1.0, 2.0, 0.5)), False, 180.0),
        "I4": plasma.plasma_current(500.0, geo, plasma.Collector(4, 0.5, wire=(1e-4, 10.0)), False, 180.0),
        "Q12": cc.tether_charge_product(25.1, 0.002, 150.0, 120.0, 7.29e-5, 180.0, cc.TetherGains(25.0, 5e-7, 1.4e-3)),
        "lt": LocalTimeDebye()(1.3, 2.0),
    }
    # the same formulas in double precision, evaluated in another order: agreement to a few ulps
    # (1e-12 relative); the GEO photo current density of the data file is the 2e-5 used above
    for name, value in expect.items():
        if name.startswith("nu"):
            assert got(name) % (2 * math.pi) == pytest.approx(value, rel=1e-12), name
        else:
            assert got(name) == pytest.approx(value, rel=1e-12), name
    q = np.array([0.9, 0.1, 0.2, 0.3])
    assert np.allclose([[got(f"Cq[{i},{j}]") for j in (1, 2, 3)] for i in (1, 2, 3)],
                       rotations.dcm_from_quaternion(q), rtol=0, atol=1e-15)
    assert np.allclose(vec("qd", 4), rotations.quaternion_rate([0.9, 0.1, -0.2, 0.3], [0.01, -0.02, 0.03]), atol=1e-18)
    assert np.allclose(vec("dg", 3), rm.differential_gravity([10.0, -5.0, 1.0], [R_GEO, 0, 0], MU_EARTH), rtol=1e-12, atol=0)
    J = np.array([[60.0, 1, 2], [1, 50, 3], [2, 3, 40]])
    R_B = np.array([4e7, 1e7, 1e6])
    gg = rigid_body.gravity_gradient_torque(rigid_body.gravity_gradient_tensor(R_B, MU_EARTH), J)
    assert np.allclose(vec("gg", 3), gg, rtol=1e-9, atol=1e-12 * np.abs(gg).max())   # Eq. 4.44 vs 3 mu/R^5 R x JR
    V1, V2, _ = cc.split_charge_product(-1e-9, 1.0, 2.0, 5e4)
    assert vec("V", 2) == pytest.approx([V1, V2], rel=1e-12)
    p = eglider.EGliderParams(1.0, 0.1, 1.0, 1e-6, Q_max=1e-3, q_max=1e-3, deadband=1.0)
    Q, q1, q2, _ = eglider.eglider_charges(np.array([1e-3, 2e-3, 1e-4]), np.array([10.0, 5.0]), 0.3,
                                           np.array([1.0, 0.5]), np.array([[0.01, 0.002], [0.003, 0.02]]), p)
    assert vec("ch", 3) == pytest.approx([Q, q1, q2], rel=1e-10)       # Cramer against numpy's LU
    assert vec("x", 3) == pytest.approx(np.linalg.solve([[0.0, 1, 0], [1, 3, 1], [2, 1, 4]], [1.0, 2, 3]), rel=1e-14)
    centres = np.array([[0.0, 0, 0], [0, 1, 0], [10, 0, 0.5]])
    F, L = msm.body_forces_torques(centres, np.array([1e-6, 2e-6, -1e-6]), np.array([0, 0, 1]),
                                   np.array([[0.0, 0.5, 0], [10, 0, 0]]), 100.0)
    FL = np.array([[got(f"FL[{b},{k}]") for k in range(1, 7)] for b in (1, 2)])
    assert np.allclose(FL[:, :3], F, rtol=1e-12, atol=1e-12 * np.abs(F).max())
    assert np.allclose(FL[:, 3:], L, rtol=1e-12, atol=1e-12 * np.abs(L).max())
    from coulombfmu.physics import cw
    assert np.allclose([[got(f"Acw[{i},{j}]") for j in range(1, 7)] for i in range(1, 7)],
                       cw.system_matrices(7.2921e-5)[0], rtol=1e-15, atol=0)   # n^2 against n*n
    S = msm.elastance_matrix(centres, np.array([0.5, 0.5, 1.0]), 100.0)
    S[0, 1] = S[1, 0] = msm.elastance_matrix(centres[:2], np.array([0.5, 0.5]))[0, 1]   # self block unshielded
    assert np.allclose([[got(f"S[{i},{j}]") for j in (1, 2, 3)] for i in (1, 2, 3)], S, rtol=5e-13, atol=0)  # 4.4e-14
    from coulombfmu.physics import airless_body as ab
    from coulombfmu.physics import field_force as ff
    mat = lambda n: np.array([[got(f"{n}[{i},{j}]") for j in (1, 2, 3)] for i in (1, 2, 3)])
    g0, G0 = ab.point_mass_gravity(np.array([-1300.0, 700.0, 400.0]), 559.1)
    assert vec("pg", 3) == pytest.approx(g0, rel=1e-13) and np.allclose(mat("pG"), G0, rtol=1e-12, atol=1e-15 * np.abs(G0).max())
    phi0, E0, Ge0 = ab.yukawa_sheath(np.array([-57.0, 8.0, 3.0]), -10.0, 50.0, 10.0)
    assert got("yphi") == pytest.approx(phi0, rel=1e-13) and vec("yE", 3) == pytest.approx(E0, rel=1e-12)
    assert np.allclose(mat("yG"), Ge0, rtol=1e-12, atol=1e-13 * np.abs(Ge0).max())
    m = ff.charge_moments(np.array([[1.0, 0, 0], [-1, 0.5, 0], [0, 0.2, 1.5]]), np.array([1e-6, -2e-6, 3e-6]))
    assert got("mQ") == pytest.approx(m.Q, rel=1e-14) and vec("mS", 3) == pytest.approx(m.q, rel=1e-13)
    assert np.allclose(mat("mI"), m.QT, rtol=1e-13, atol=1e-20)
    Fp, Lp = ff.moments_force_torque(m, np.array([0.003, -0.001, 0.002]),
                                     np.array([[2e-5, 1e-6, -3e-6], [1e-6, -1e-5, 2e-6], [-3e-6, 2e-6, -1e-5]]),
                                     rotations.dcm_from_quaternion(np.array([0.9, 0.1, -0.2, 0.3])))
    assert vec("fF", 3) == pytest.approx(Fp, rel=1e-12, abs=1e-12 * np.abs(Fp).max())
    assert vec("fL", 3) == pytest.approx(Lp, rel=1e-12, abs=1e-12 * np.abs(Lp).max())


# -- every component against its FMU, driven with the same parameters and constant inputs ----------

def vector(name, values):
    return {f"{name}[{i}]": float(x) for i, x in enumerate(values, start=1)}


def fly_fmu(load, component, params, inputs, h, n, outputs):
    fmu = load(component)
    fmu.initialize({**params, **inputs})
    out = [fmu.get(outputs)]
    for k in range(n):
        fmu.step(k * h, h)
        out.append(fmu.get(outputs))
    return np.array(out, dtype=float)


def outputs_of(component, *bases):
    fmu = FmuVariables.read(component)
    return [v.name for b in bases for v in fmu.groups[b].values()]


X0 = {**vector("r0", (12.0, -7.0, 3.0)), **vector("v0", (2e-3, -1.5e-3, 5e-4))}
ORBIT_OUT = ("r", "v", "R_N", "V_N", "theta")
GEO = {"n_e[1]": 780000.0, "n_e[2]": 310000.0, "T_e[1]": 550.0, "T_e[2]": 8680.0, "n_i[1]": 190000.0,
       "n_i[2]": 390000.0, "T_i[1]": 800.0, "T_i[2]": 15800.0, "lambda_D": 179.45288621205378, "sunlit": 1.0,
       "j_ph": 2e-5, "T_ph": 2.0}
QUAT = vector("body[2].q", np.array([0.9, 0.1, 0.2, 0.3]) / np.linalg.norm([0.9, 0.1, 0.2, 0.3]))
TWO_BODIES = {**vector("body[1].r", (-12.5, 0.3, 0.0)), **vector("body[2].r", (12.6, -0.4, 1.0)),
              "body[1].V": 20e3, "body[2].V": -15e3, "lambda_D": 180.0, "theta": 0.4, **QUAT}

# (label, component, parameters, inputs, step, steps, outputs, rtol, atol, solver). Tolerances:
# - integrated states: both sides integrate the same ODE at <= 1e-10 relative tolerance (the FMU's
#   embedded DOP853 at its default 1e-11/1e-12, rumoca's rk-like at 1e-10), model 1's FMU exactly;
#   a few hundred steps accumulate < 1e-8 relative: rtol 1e-8 with an absolute floor per quantity.
# - algebraic outputs (forces, commands, environment): the same formulas in double precision,
#   1e-12 relative (the MSM solve: Cholesky in the FMU, Gaussian elimination here).
COMPONENT_CASES = [
    ("op_cw", "OrbitalPropagator", {"model": 1, **X0}, vector("F", (1e-4, 2e-4, -1e-4)), 60.0, 60, ORBIT_OUT,
     1e-8, 1e-8, "rk-like"),
    ("op_circular", "OrbitalPropagator", {"model": 2, **X0}, vector("F", (1e-4, 2e-4, -1e-4)), 60.0, 60, ORBIT_OUT,
     1e-8, 1e-8, "rk-like"),
    ("op_eccentric", "OrbitalPropagator", {"model": 3, "eccentricity": 0.1, "M0": 0.5, **X0},
     vector("F", (1e-4, 2e-4, -1e-4)), 60.0, 60, ORBIT_OUT[:4], 1e-8, 1e-8, "rk-like"),
    ("op_inertial_srp", "OrbitalPropagator", {"model": 4, "M0": 0.3, "srp_area": math.pi, **X0},
     vector("F", (1e-4, 2e-4, -1e-4)), 60.0, 60, ORBIT_OUT, 1e-8, 1e-8, "rk-like"),
    ("op_small_body_srp", "OrbitalPropagator", {"model": 5, "mu": 1.32712440018e20, "mean_motion": 1.6e-7,
                                                "eccentricity": 0.1, "M0": 0.5, "mass": 10.0, "srp_area": 1.0,
                                                **vector("r0", (-1500.0, 100.0, 50.0)),
                                                **vector("v0", (0.0, 0.6, 0.05))},
     vector("F", (1e-7, 0.0, 0.0)), 120.0, 60, ORBIT_OUT[:4], 1e-8, 1e-7, "rk-like"),   # atol: 1e-10 x the 1.5 km orbit
    ("att_tumble_gg", "Attitude", {**{f"J[{i},{j}]": v for (i, j), v in {(1, 1): 60.0, (2, 2): 50.0, (3, 3): 40.0,
                                   (1, 2): 1.0, (2, 1): 1.0, (1, 3): -2.0, (3, 1): -2.0}.items()},
                                   **vector("omega0", (0.01, -0.02, 0.03)), "gravity_gradient": True},
     {**vector("L", (1e-4, 0.0, -2e-4)), **vector("R_N", (4e7, 1e7, 1e6))}, 10.0, 60,
     ("q", "omega", "C_BN", "H_N", "energy"), 1e-8, 1e-10, "rk-like"),
    ("ef_points", "ElectrostaticForce", {"model": 1, "attitude_frame": 2}, TWO_BODIES, 1.0, 1,
     ("body[1].F", "body[2].F", "body[1].Q", "body[2].Q"), 1e-12, 0.0, "rk-like"),
    ("ef_points_king_vacuum", "ElectrostaticForce", {"model": 1, "point_law": 2, "debye_shielding": False},
     TWO_BODIES, 1.0, 1, ("body[1].F", "body[2].F"), 1e-12, 0.0, "rk-like"),
    ("ef_three_points", "ElectrostaticForce", {"model": 1, "n_bodies": 3},
     {**TWO_BODIES, **vector("body[3].r", (0.0, 9.0, -2.0)), "body[3].V": 5e3}, 1.0, 1,
     ("body[1].F", "body[2].F", "body[3].F", "body[3].Q"), 1e-12, 0.0, "rk-like"),
    ("ef_msm_vmsm3", "ElectrostaticForce", {"model": 2, "attitude_frame": 2, "body[2].geometry": "cylinder_3x1_vmsm3"},
     TWO_BODIES, 1.0, 1, ("body[1].F", "body[2].F", "body[1].L", "body[2].L", "body[1].Q", "body[2].Q",
                          "body[2].dipole"), 1e-11, 1e-20, "rk-like"),
    ("ef_afm2_vmsm3", "ElectrostaticForce", {"model": 3, "attitude_frame": 2, "body[2].geometry": "cylinder_3x1_vmsm3"},
     TWO_BODIES, 1.0, 1, ("body[1].F", "body[2].F", "body[1].L", "body[2].L", "body[1].Q", "body[2].Q",
                          "body[2].dipole"), 1e-11, 1e-20, "rk-like"),
    ("ef_afm1_three", "ElectrostaticForce", {"model": 3, "afm_order": 1, "n_bodies": 3,
                                             "body[2].geometry": "cylinder_3x1_vmsm3"},
     {**TWO_BODIES, **vector("body[3].r", (0.0, 9.0, -2.0)), "body[3].V": 5e3}, 1.0, 1,
     ("body[1].F", "body[2].F", "body[3].F", "body[2].L", "body[3].Q", "body[2].dipole"), 1e-11, 1e-19, "rk-like"),
    # body[2].L[1] ~ 0 by symmetry: its round-off is ~1e-14 of |L| ~ 5e-7 N m (measured 1.05e-20 N m, native)
    ("env_local_time_eclipse", "PlasmaEnvironment", {"debye_model": 1, "Kp": 2.0, "M0": 0.7, "mean_motion": 1e-3,
                                                      "eclipse_start": 100.0, "eclipse_duration": 50.0,
                                                      "eclipse_period": 300.0}, {}, 7.0, 80,
     ("lambda_D", "sunlit", "j_ph", "n_e", "T_i"), 1e-12, 0.0, "rk-like"),
    ("env_constant", "PlasmaEnvironment", {}, {}, 60.0, 3, ("lambda_D", "sunlit", "j_ph", "n_i", "T_e"),
     1e-13, 0.0, "rk-like"),
    ("chg_power_limited", "PlasmaCharging", {"mode": 2, "radius": 0.5, "P_max": 0.2}, {**GEO, "V_cmd": 6000.0},
     1e-3, 30, ("V", "Q", "I_plasma", "P_beam"), 1e-6, 1e-12, "bdf"),
    ("chg_current_sheath", "PlasmaCharging", {"mode": 1, "radius": 1.0, "sheath_capacitance": True,
                                              "collection_model": 2, "flow_factor": 3.0},
     {**GEO, "I_cmd": 2e-5}, 1e-3, 20, ("V", "C", "I_plasma", "I_beam", "mdot"), 1e-6, 1e-12, "bdf"),
    ("ctl_constant", "ChargeController", {"law": 1, **vector("V_const", (1e3, -2e3, 3e3))},
     {**vector("body[1].r", (1.0, 0, 0)), **vector("body[2].r", (2.0, 0, 0))}, 10.0, 2, ("V_cmd",), 1e-15, 0.0,
     "rk-like"),
    ("ctl_tether", "ChargeController", {"law": 3, "body[2].mass": 120.0, "body[2].radius": 2.0},
     {**vector("body[1].r", (-12.5, 0.1, 0)), **vector("body[2].r", (12.7, 0, 0.2)),
      **vector("body[2].v", (1e-3, -2e-4, 0)), "lambda_D": 179.45}, 10.0, 2, ("V_cmd", "Q12", "separation"),
     1e-12, 0.0, "rk-like"),
    ("ctl_periodic_time", "ChargeController", {"law": 2, "pp_schedule": 2, "mean_motion": 7.2593e-5, "V_max": 1e6},
     {**vector("body[1].r", (20.0, 0, 0)), **vector("body[2].r", (-20.0, 0, 0))}, 300.0, 10, ("V_cmd", "Q12"),
     1e-12, 0.0, "rk-like"),
    ("ctl_periodic_full_state", "ChargeController", {"law": 2, "pp_Az": 5.0, "pp_Bz": 2.0, "pp_case": 1,
                                                     "mean_motion": 7.2593e-5, "V_max": 1e6},
     {**vector("body[1].r", (20.0, 1.0, 0)), **vector("body[2].r", (-20.0, 0, 0.5))}, 300.0, 2, ("V_cmd", "Q12"),
     1e-10, 0.0, "rk-like"),
    ("eglider_with_clamp", "EGliderController", {**vector("target", (0.0, 10.0, 0.0)), "Q_max": 1e-3, "q_max": 1e-3},
     {**vector("s", (1.0, 11.0)), **vector("s_dot", (0.0, 0.01)), "theta": 0.1, "theta_dot": 0.002,
      **vector("E", (1.0, 0.2)), "G[1,1]": 0.01, "G[2,2]": 0.02}, 5.0, 30, ("charge_cmd",), 1e-12, 0.0,
     "rk-like"),
    # the attitude from a quaternion N->B turned 0.3 rad about z from W, W at 1.2 rad
    ("eglider_attitude_quaternion", "EGliderController", {"attitude_input": 2, **vector("target", (0.0, 10.0, 0.0)),
                                                          "Q_max": 1e-3, "q_max": 1e-3},
     {**vector("s", (1.0, 11.0)), **vector("s_dot", (0.0, 0.01)), **vector("q", (math.cos(0.75), 0, 0, math.sin(0.75))),
      **vector("omega", (0.0, 0.0, 0.003)), "frame_theta": 1.2, "frame_rate": 1e-3,
      **vector("E", (1.0, 0.2)), "G[1,1]": 0.01, "G[2,2]": 0.02}, 5.0, 30, ("charge_cmd",), 1e-12, 0.0,
     "rk-like"),
    ("airless_eccentric_sheath", "AirlessBody", {"orbit_eccentricity": 0.2, "orbit_M0": 0.5, "radius": 50.0,
                                                 "sheath_length": 10.0, "mu": 0.077},
     vector("r", (-57.0, 8.0, 3.0)), 3600.0, 4,
     ("g", "G_g", "phi", "E", "G_e", "sunlit", "solar_flux", "sun_distance", "frame_rate", "frame_acceleration"),
     1e-11, 0.0, "rk-like"),
    ("airless_shadow_no_field", "AirlessBody", {"field_model": 0}, vector("r", (1500.0, 300.0, -200.0)), 1.0, 1,
     ("g", "G_g", "E", "sunlit", "sun_dir"), 1e-13, 0.0, "rk-like"),
    ("ff_msm_inertial_attitude", "FieldForce", {"attitude_frame": 2},
     {**vector("E", (0.003, -0.001, 0.002)), "G_e[1,1]": 2e-5, "G_e[1,2]": 1e-6, "G_e[2,1]": 1e-6, "G_e[2,2]": -1e-5,
      "G_e[3,3]": -1e-5, **vector("q", np.array([0.9, 0.1, -0.2, 0.3]) / np.linalg.norm([0.9, 0.1, -0.2, 0.3])),
      "theta": 0.7, "V": -2000.0}, 1.0, 1, ("F", "L", "Q", "S_q"), 1e-11, 1e-21, "rk-like"),   # S_q ~ 0 by symmetry:
    # its round-off is 1e-16 of |q| |p| ~ 2e-7 C m
    ("ff_eglider_electrodes", "FieldForce", {"charge_model": 2, "arm": 2.0},
     {**vector("E", (0.5, 0.02, 0.0)), "G_e[1,1]": 0.07, "G_e[1,2]": 0.01, "G_e[2,1]": 0.01, "G_e[2,2]": -0.03,
      "G_e[3,3]": -0.04, **vector("q", (math.cos(0.2), 0.0, 0.0, math.sin(0.2))), "Q_net": -4e-5,
      **vector("q_diff", (1e-6, -3e-6))}, 1.0, 1, ("F", "L", "Q", "S_q"), 1e-12, 1e-25, "rk-like"),
    ("chg_charge_command", "PlasmaCharging", {"mode": 3, "radius": 0.5, "capacitance": 1e-10},
     {**GEO, "Q_cmd": -3e-7}, 1e-3, 30, ("V", "Q", "I_plasma", "P_beam"), 1e-6, 1e-12, "bdf"),
]


@pytest.mark.parametrize("case", COMPONENT_CASES, ids=[c[0] for c in COMPONENT_CASES])
def test_component_agrees_with_its_fmu(mo, load, case):
    label, component, params, inputs, h, n, bases, rtol, atol, solver = case
    outputs = outputs_of(component, *bases)
    fmu_params = dict(params)
    mo_params = {k: v for k, v in params.items() if not k.endswith("geometry")}
    expected = fly_fmu(load, component, fmu_params, inputs, h, n, outputs)
    got = fly_modelica_case(mo, component, mo_params, inputs, h, n, outputs, label, solver,
                            geometry=params.get("body[2].geometry"))
    err = np.abs(got - expected)
    bound = atol + rtol * np.abs(expected)
    worst = int(np.argmax((err - bound).max(axis=0)))
    assert np.all(err <= bound), f"{outputs[worst]}: max difference {err[:, worst].max():.3g}"


def fly_modelica_case(mo, component, params, inputs, h, n, outputs, label, solver, geometry=None):
    spheres = ""
    if geometry is not None:
        # body 2 a three-sphere library body model (its spheres from CoulombFMU.BodyModels), the others
        # the default sphere_r1m
        others = list(range(3, int(params.get("n_bodies", 2)) + 1))
        ones = "".join(", {1.0}" for _ in others)
        spheres = (f"n_spheres={4 + len(others)}, sphere_body={{{', '.join(map(str, [1, 2, 2, 2] + others))}}}, "
                   f"sphere_position=cat(1, zeros(1, 3), CoulombFMU.BodyModels.{geometry}.position"
                   f"{''.join(', zeros(1, 3)' for _ in others)}), "
                   f"sphere_radius=cat(1, {{1.0}}, CoulombFMU.BodyModels.{geometry}.radius{ones})")
    name = f"H_{label}"
    src = harness_source(component, name, FmuVariables.read(component), params, inputs, modelica_only=spheres)
    r = simulate(mo, src, name, n * h, h, solver)
    times = np.arange(n + 1) * h
    return np.column_stack([series(r, f"c.{modelica_name(o)}", times) for o in outputs])


# -- every example against its SSP system ----------------------------------------------------------

def example_model(mo, name, modification=""):
    label = f"Run{name}{abs(hash(modification)) % 10**8 if modification else ''}"
    m = mo.loads(f"model {label}\n  extends CoulombFMU.Examples.{name}{modification};\nend {label};\n", model=label)
    assert m.structure().is_balanced
    return m


def simulate_example(m, stop, step, solver="rk-like", rtol=1e-10):
    import rumoca
    return m.simulate(t=(0.0, stop), config=rumoca.SimConfig(solver=solver, dt=step, rtol=rtol, atol=rtol * 1e-2))


@pytest.mark.parametrize("name", EXAMPLES)
def test_example_experiment_and_parameters_are_the_ssp_systems(mo, name):
    from coulombfmu.cosim.ssd import read_ssd
    system = read_ssd(ROOT / "ssp" / name / "SystemStructure.ssd")
    text = (LIBRARY / "Examples" / f"{name}.mo").read_text()
    exp = re.search(r"experiment\(StartTime=([\d.e+-]+), StopTime=([\d.e+-]+), Interval=([\d.e+-]+)", text)
    assert exp and [float(x) for x in exp.groups()] == [system.start_time, system.stop_time, system.step_size]
    if name == "ElectrostaticDespin":
        m = example_model(mo, name, DESPIN_VMSM3)   # the full SMSM model does not compile here in reasonable time
    else:
        m = example_model(mo, name)
    params = {p.name: p for p in m.parameters}
    compared = 0
    for comp, c in system.components.items():
        assert any(p.startswith(f"{comp}.") for p in params), f"{name}: no instance {comp}"
        for pname, (_, value) in c.parameters.items():
            key = f"{comp}.{modelica_name(pname)}"
            if key in params and params[key].value is not None:
                v = value if not isinstance(value, bool) else float(value)
                assert params[key].value == pytest.approx(float(v), rel=1e-15), (key, params[key].value, value)
                compared += 1
    assert compared >= 2


DESPIN_VMSM3 = ("(coulomb(n_spheres=4, sphere_body=cat(1, fill(1, 1), fill(2, 3)), "
                "sphere_position=cat(1, CoulombFMU.BodyModels.sphere_d1m.position, "
                "CoulombFMU.BodyModels.cylinder_3x1_vmsm3.position), "
                "sphere_radius=cat(1, CoulombFMU.BodyModels.sphere_d1m.radius, "
                "CoulombFMU.BodyModels.cylinder_3x1_vmsm3.radius)))")


def craft_positions(values, comps):
    return np.array([[values(f"{c}.r[{i}]") for i in (1, 2, 3)] for c in comps])


def coupled_check(mo_final, ssp_final, ref, floor):
    """The example is the system without coupling error: it agrees with the monolithic reference to
    `floor` (the integrators' accuracy); its difference from the co-simulation is then the
    co-simulation's own coupling error (|ssp - ref|, which the master's convergence tests show to be
    the ZOH/extrapolation error of the communication step) give or take that floor, by the triangle
    inequality (which is why that is returned, not asserted: it cannot fail once to_ref <= floor)."""
    to_ref = np.abs(mo_final - ref).max()
    to_ssp = np.abs(mo_final - ssp_final).max()
    coupling = np.abs(ssp_final - ref).max()
    assert to_ref <= floor, (to_ref, floor)
    return to_ref, to_ssp, coupling


def ssp_positions(final, comps):
    return np.array([[final[c][f"r[{i}]"] for i in (1, 2, 3)] for c in comps])


def run_two_craft_tether(mo, ssp_paths):
    """One hour (the settling transient; every further hour costs the same). The reference takes
    PlasmaCharging's 1 ms tracking as exact; the 1 ms lag of a potential that changes by ~1 kV per
    100 s moves the craft by ~1e-7 m over the hour: floor 1e-6 m."""
    T = 3600.0
    r = simulate_example(example_model(mo, "TwoCraftTether"), T, 10.0, solver="bdf")
    ref = SYSTEMS["TwoCraftTether"].reference(T)
    ssp = run_system(ssp_paths["TwoCraftTether"], stop=T, progress=False).final
    comps = ("craft1", "craft2")
    return "craft r at 1 h [m]", craft_positions(lambda n: float(r[n][-1]), comps), ssp_positions(ssp, comps), \
        np.array([ref[0:3], ref[6:9]]), 1e-6


def run_three_craft_static(mo, ssp_paths):
    """Perturbed by 1 mm so that the unstable equilibrium departs (as the convergence test does). CW
    and unshielded point charges at rtol 1e-10 in both one-ODE integrations over 2 h: floor 1e-9 m."""
    T = 7200.0
    r = simulate_example(example_model(mo, "ThreeCraftStatic", "(craft1(r0={10.001, 0.0, 0.0}))"), T, 10.0)
    comps = ("craft0", "craft1", "craft2")
    ssp = run_system(ssp_paths["ThreeCraftStatic"], stop=T, overrides=["craft1.r0[1]=10.001"], progress=False).final
    return "craft r at 2 h [m]", craft_positions(lambda n: float(r[n][-1]), comps), ssp_positions(ssp, comps), \
        SYSTEMS["ThreeCraftStatic"].reference(T, dx1=1e-3), 1e-9


def run_periodic_in_plane(mo, ssp_paths, coupling="zoh"):
    """One period of the relative orbit (8640 s). Encke deviations integrated at rtol 1e-10 in both
    one-ODE solutions: floor 1e-7 m."""
    T = 8640.0
    r = simulate_example(example_model(mo, "PeriodicInPlane"), T, 60.0)
    comps = ("craft1", "craft2")
    ssp = run_system(ssp_paths["PeriodicInPlane"], stop=T, progress=False, coupling=coupling).final
    return f"craft r at 8640 s [m], {coupling}", craft_positions(lambda n: float(r[n][-1]), comps), \
        ssp_positions(ssp, comps), SYSTEMS["PeriodicInPlane"].reference(T), 1e-7


def run_charging_transient(mo, ssp_paths):
    """Constant environment: no coupling error (the FMU is exact to 1e-8 of the command). rumoca's BDF
    at rtol 1e-10 on a 6 kV state leaves ~1e-6 V per step, a few tens of steps: floor 1e-4 V."""
    times = np.array([0.005, 0.01, 0.02, 0.03])
    r = simulate_example(example_model(mo, "ChargingTransient"), 0.03, 1e-3, solver="bdf")
    ssp = [run_system(ssp_paths["ChargingTransient"], stop=t, progress=False).final["chg"]["V"] for t in times]
    return "chg V at 5, 10, 20, 30 ms [V]", series(r, "chg.V", times), np.array(ssp), \
        SYSTEMS["ChargingTransient"].reference(times), 1e-4


def run_despin(mo, ssp_paths):
    """The 157-sphere SMSM model is too slow for rumoca (models/README.md): the same example with the
    3-sphere volume model of the cylinder, and the SSP system with that geometry. Quaternion of a
    4000 s libration at rtol 1e-10 in both one-ODE integrations: floor 1e-8."""
    T = 4000.0
    r = simulate_example(example_model(mo, "ElectrostaticDespin", DESPIN_VMSM3), T, 10.0)
    ssp = run_system(ssp_paths["ElectrostaticDespin"], stop=T, progress=False,
                     overrides=["coulomb.body[2].geometry=cylinder_3x1_vmsm3"]).final["att"]
    ref = SYSTEMS["ElectrostaticDespin"].reference(T, spec=DespinSpec(cylinder="cylinder_3x1_vmsm3"))[:4]
    return "att q at 4000 s (vmsm3 cylinder)", np.array([float(r[f"att.q[{i}]"][-1]) for i in (1, 2, 3, 4)]), \
        np.array([ssp[f"q[{i}]"] for i in (1, 2, 3, 4)]), ref, 1e-8


def run_eglider_hover(mo, ssp_paths):
    """The whole 3 h experiment. The reference takes the charges as realised at once; PlasmaCharging's
    1 ms loop (power-limited at 10 W in the first 0.1 s) moves the glider by ~1e-5 m at 30 min, decaying
    with the closed loop to 4e-7 m at 3 h (measured): floor 2e-6 m."""
    T = 10800.0
    r = simulate_example(example_model(mo, "EGliderHover"), T, 2.0, solver="bdf")
    ssp = run_system(ssp_paths["EGliderHover"], stop=T, progress=False).final
    ref = SYSTEMS["EGliderHover"].reference(np.array([0.0, T]))[-1]
    return "glider r at 3 h [m]", craft_positions(lambda n: float(r[n][-1]), ("glider",)), \
        ssp_positions(ssp, ("glider",)), ref[0:3][None, :], 2e-6


EXAMPLE_RUNS = {
    "TwoCraftTether": run_two_craft_tether,
    "ThreeCraftStatic": run_three_craft_static,
    "PeriodicInPlane": run_periodic_in_plane,
    "PeriodicInPlane/extrapolate": lambda mo, ssp: run_periodic_in_plane(mo, ssp, "extrapolate"),
    "ChargingTransient": run_charging_transient,
    "ElectrostaticDespin": run_despin,
    "EGliderHover": run_eglider_hover,
}


@pytest.mark.parametrize("name", sorted(EXAMPLE_RUNS))
def test_example_agrees_with_its_ssp_system(mo, ssp_paths, name):
    _, got, ssp, ref, floor = EXAMPLE_RUNS[name](mo, ssp_paths)
    coupled_check(got, ssp, ref, floor)
