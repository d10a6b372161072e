"""The FMI 2.0 contract of every FMU under careless or hostile use: messages that survive earlier
warnings, ranges that exclude values the equations cannot take, inputs checked at the step, the
call sequence enforced, and MSM accepting every configuration whose spheres do not overlap
(Basilisk's msmForceTorque truth case)."""

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException

from coulombfmu.constants import K_COULOMB

from conftest import init_failure, sequence_failure

FATAL, DISCARD, ERROR = 4, 2, 3
ROOT = Path(__file__).resolve().parents[1]
EXE = Path(sys.executable).parent / "coulombfmu"


def test_the_fatal_message_survives_an_earlier_warning(load):
    """q0 = [1e200, 0, 0, 0]: the normalization warning used to clear the pending error, and the host
    saw "[Fatal] unknown error"."""
    fmu = load("Attitude", "att")
    with pytest.raises(FMICallException) as info:
        fmu.initialize({"q0[1]": 1e200})
    assert info.value.status == init_failure(fmu)
    assert "q0 = [1e+200, 0.0, 0.0, 0.0] is invalid" in fmu.messages() and "unknown error" not in fmu.messages()


@pytest.mark.parametrize("name, params, expected", [
    ("OrbitalPropagator", {"mean_motion": 1e300}, "mean_motion = 1e+300 rad/s is invalid: valid range is (0, 1)"),
    ("PlasmaEnvironment", {"environment": "solar_wind", "distance_au": 1e-300},
     "distance_au = 1e-300 is invalid: valid range is [0.01, 100]"),
    ("PlasmaCharging", {"capacitance": 1e-300}, "capacitance = 1e-300 F is invalid: valid range is 0 (from the "
                                                "radius) or [1e-15, 1]"),
    ("ChargeController", {"mean_motion": 1e300}, "mean_motion = 1e+300 rad/s is invalid: valid range is (0, 1)"),
])
def test_values_the_equations_cannot_take_are_outside_the_range(load, name, params, expected):
    fmu = load(name, "bad")
    with pytest.raises(FMICallException) as info:
        fmu.initialize(params)
    assert info.value.status == init_failure(fmu) and expected in fmu.messages(), fmu.messages()


def test_a_geometry_with_too_many_spheres_is_refused(load, tmp_path):
    from coulombfmu.physics.body_models import MAX_SPHERES, fibonacci_sphere
    big = tmp_path / "big.json"
    pts = fibonacci_sphere(MAX_SPHERES + 1, 10.0)
    big.write_text(json.dumps({"name": "big", "spheres": [{"position": list(p), "radius": 0.01} for p in pts]}))
    fmu = load("ElectrostaticForce", "big")
    with pytest.raises(FMICallException):
        fmu.initialize({"model": 2, "body[1].geometry": str(big)})
    assert f"{MAX_SPHERES + 1} spheres, more than the {MAX_SPHERES}" in fmu.messages()


def test_a_nan_input_at_initialization_is_discarded_at_the_step(load):
    fmu = load("PlasmaCharging", "chg")
    fmu.initialize({"V_cmd": math.nan})                           # initialization succeeds ...
    assert "V_cmd = nan" in fmu.messages()                          # ... with a warning naming the input
    outputs = [v.name for v in fmu.md.modelVariables if v.causality == "output" and v.type == "Real"]
    assert all(math.isfinite(x) for x in fmu.get(outputs))
    with pytest.raises(FMICallException) as info:                   # and the step is discarded
        fmu.step(0.0, 1e-3)
    assert info.value.status == DISCARD and "non-finite input: V_cmd = nan" in fmu.messages(DISCARD)


def test_an_unknown_value_reference_is_named_and_the_host_goes_on(load):
    probe = load("PlasmaEnvironment", "probe")
    n, debye_model = len(probe.md.modelVariables), probe.vr["debye_model"]
    for bad, message in [
            (99999, f"getReal: value reference 99999 is not a variable of this FMU (valid range: 0 to {n - 1}"),
            (debye_model, f"getReal: value reference {debye_model} is debye_model, an Integer variable, not a Real "
                          "(use the Integer functions)")]:
        fmu = load("PlasmaEnvironment", f"env{bad}")
        fmu.initialize()
        with pytest.raises(FMICallException) as info:
            fmu.slave.getReal([bad])
        assert message in fmu.messages()
        if fmu.flavor == "python":              # pythonfmu 0.7.0 can only say fmi2Fatal: no further call
            assert info.value.status == FATAL
            fmu.fatal = True
            continue
        assert info.value.status == ERROR
        fmu.step(0.0, 60.0)                     # the instance still works ...
        assert math.isfinite(fmu.get(["lambda_D"])[0])


def test_the_call_sequence_is_enforced(load):
    fmu = load("OrbitalPropagator", "seq")
    fmu.initialize({"r0[1]": 10.0})
    if fmu.flavor == "native":                                    # a fixed parameter after initialization:
        with pytest.raises(FMICallException) as info:             # fmi2Error, nothing changed
            fmu.slave.setReal([fmu.vr["mass"]], [999.0])
        assert info.value.status == ERROR
    else:                                                         # pythonfmu logs and ignores it
        fmu.slave.setReal([fmu.vr["mass"]], [999.0])
    assert "mass is a fixed parameter" in fmu.messages(ERROR)
    fmu.step(0.0, 10.0)
    with pytest.raises(FMICallException) as info:                 # a communication point that jumps back
        fmu.step(0.0, 10.0)
    assert info.value.status == sequence_failure(fmu) and \
        "communication point 0 s is not where the last step ended (10 s)" in fmu.messages(ERROR)
    fmu.step(10.0, 10.0)
    fmu.slave.terminate()
    with pytest.raises(FMICallException) as info:                 # doStep after fmi2Terminate
        fmu.slave.doStep(20.0, 10.0)
    assert info.value.status == sequence_failure(fmu) and \
        ("after fmi2Terminate" if fmu.flavor == "python" else "fmi2DoStep called in state terminated") \
        in fmu.messages(ERROR)
    fmu.slave.freeInstance()
    fmu.fatal = True                                              # already freed: the fixture must not close it


def mrp_to_quaternion(s):
    s = np.asarray(s, float)
    n2 = s @ s
    return np.concatenate(([(1 - n2) / (1 + n2)], 2 * s / (1 + n2)))


def test_msm_matches_basilisk_s_three_body_truth_case(load, tmp_path):
    """Basilisk 2.x src/simulation/dynamics/msmForceTorque/_UnitTest/test_msmForceTorque.py: three
    bodies 20.4 m apart whose bounding spheres overlap (radii summing to 28.3 m) but whose spheres do
    not. Truth values are Basilisk's, computed with k_c = 8.99e9: forces and torques scale as 1/k_c
    at prescribed potentials, so they are rescaled to the physical constant; the truth is printed to
    six digits, hence 1e-4 as in Basilisk's own test."""
    spheres = [[1., 2., 3.], [4., 5., 6.], [14., 5., 6.]]
    radii = [1., 2., 1.5]
    geoms = []
    for b, n in enumerate((2, 3, 2)):
        g = tmp_path / f"body{b}.json"
        g.write_text(json.dumps({"name": f"b{b}", "spheres": [{"position": p, "radius": r}
                                                              for p, r in zip(spheres[:n], radii[:n])]}))
        geoms.append(g)
    r = [[10., 2., 3.], [-10., -2., 3.], [1., 1., 0.]]
    sigma = [[0.1, 0.2, 0.3], [-0.1, 0.2, 0.3], [0.1, 0.2, -0.3]]
    V = [30000., -10000., 20000.]
    F_truth = np.array([[6.48179e-05, 0.00147205, 0.000924806], [0.00107182, -0.000240543, 0.000110224],
                        [-0.00113664, -0.00123151, -0.00103503]]) * 8.99e9 / K_COULOMB
    L_truth = np.array([[-0.00268192, 0.00295288, -0.000603687], [0.00688387, -0.00209438, -0.00647544],
                        [0.00581629, 0.007876, -0.00986612]]) * 8.99e9 / K_COULOMB
    params = {"model": 2, "n_bodies": 3, "attitude_frame": 1, "debye_shielding": False}
    for b in range(3):
        params[f"body[{b + 1}].geometry"] = str(geoms[b])
        params.update({f"body[{b + 1}].r[{i + 1}]": r[b][i] for i in range(3)})
        params.update({f"body[{b + 1}].q[{i + 1}]": float(x) for i, x in enumerate(mrp_to_quaternion(sigma[b]))})
        params[f"body[{b + 1}].V"] = V[b]
    fmu = load("ElectrostaticForce", "bsk")
    fmu.initialize(params)
    fmu.step(0.0, 1.0)
    F = np.array([fmu.get([f"body[{b}].F[{i}]" for i in (1, 2, 3)]) for b in (1, 2, 3)])
    L = np.array([fmu.get([f"body[{b}].L[{i}]" for i in (1, 2, 3)]) for b in (1, 2, 3)])
    assert np.allclose(F, F_truth, rtol=1e-4, atol=0) and np.allclose(L, L_truth, rtol=1e-4, atol=0), (F, L)


def test_afm_refuses_bodies_inside_each_other_s_bounding_sphere_with_the_reason(load):
    fmu = load("ElectrostaticForce", "afm")
    params = {"model": 3, "body[1].geometry": "cylinder_3x1_smsm", "body[2].geometry": "cylinder_3x1_smsm",
              "body[2].r[1]": 2.5}
    if fmu.flavor == "native":            # the force cannot be computed from these inputs: fmi2Error at once
        with pytest.raises(FMICallException) as info:
            fmu.initialize(params)
        assert info.value.status == ERROR and "valid only outside its bounding sphere" in fmu.messages(ERROR)
        return
    fmu.initialize(params)                # pythonfmu: a warning, then the step is discarded
    with pytest.raises(FMICallException) as info:
        fmu.step(0.0, 1.0)
    assert info.value.status == DISCARD and "valid only outside its bounding sphere" in fmu.messages(DISCARD)


def test_results_do_not_depend_on_the_blas_thread_count(fmu_paths, tmp_path):
    """ElectrostaticDespin (MSM, 157 spheres) differed by 5.6e-16 between 1 and 2 OpenBLAS threads:
    the command line pins BLAS to one thread, so a run is bit-identical whatever the environment says."""
    from coulombfmu.packaging.systems import build_systems
    from coulombfmu.cosim import load
    ssp = {p.stem: p for p in build_systems(ROOT, log=lambda *_: None)}["ElectrostaticDespin"]
    runs = []
    for threads in ("1", "2"):
        out = tmp_path / f"t{threads}.mcap"
        env = {**os.environ, "OPENBLAS_NUM_THREADS": threads, "OMP_NUM_THREADS": threads}
        res = subprocess.run([str(EXE), "run", str(ssp), "--stop", "2000", "--out", str(out)], capture_output=True,
                             text=True, env=env, timeout=300)
        assert res.returncode == 0, res.stderr
        runs.append(load(out))
    assert all(np.array_equal(runs[0][k], runs[1][k]) for k in runs[0])


@pytest.mark.parametrize("x2, ok", [(2.5, True), (1.9, False)])
def test_msm_refuses_touching_spheres_only(load, x2, ok):
    """Two 1 m spheres (one per body, MSM): 2.5 m apart they are valid, 1.9 m apart they overlap."""
    fmu = load("ElectrostaticForce", "msm2")
    fmu.initialize({"model": 2, "body[1].V": 1e4, "body[2].V": 1e4})
    fmu.set({"body[2].r[1]": x2})
    if ok:
        fmu.step(0.0, 1.0)
        assert fmu.get(["body[2].F[1]"])[0] > 0.0                     # like charges repel
    else:
        with pytest.raises(FMICallException) as info:
            fmu.step(0.0, 1.0)
        assert info.value.status == DISCARD and "overlap: their surfaces are -0.1 m apart" in fmu.messages(DISCARD)
