"""ElectrostaticForce FMU through FMPy: it reproduces the physics functions and handles bad input."""

import math

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException

from coulombfmu.physics.body_models import load_body_model
from coulombfmu.physics.interaction import AfmModel, MsmModel, PointChargeModel
from coulombfmu.physics.relative_motion import hill_dcm_NH
from coulombfmu.physics.rotations import dcm_from_quaternion, quaternion_from_dcm, quaternion_multiply

from conftest import ERROR, DISCARD, go_back, init_failure, retry_point, sequence_failure

GEOMETRIES = ["sphere_r1m", "cylinder_3x1_vmsm3", "sphere_d1m", "box_panel_smsm"]


def scene(n, seed=3):
    rng = np.random.default_rng(seed)
    ang = np.linspace(0, 2 * np.pi, n, endpoint=False)
    r = np.column_stack((30 * np.cos(ang), 30 * np.sin(ang), rng.normal(size=n)))
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    V = rng.uniform(-20e3, 20e3, n)
    geo = [GEOMETRIES[i % len(GEOMETRIES)] for i in range(n)]
    return r, q, V, geo


def start(n, r, q, V, geo, **params):
    sv = {"n_bodies": n, "lambda_D": 180.0, **params}
    for b in range(n):
        sv[f"body[{b + 1}].geometry"] = geo[b]
        sv[f"body[{b + 1}].V"] = float(V[b])
        sv.update({f"body[{b + 1}].r[{i + 1}]": float(r[b, i]) for i in range(3)})
        sv.update({f"body[{b + 1}].q[{i + 1}]": float(q[b, i]) for i in range(4)})
    return sv


def outputs(fmu, n):
    names = lambda b, v, k: [f"body[{b}].{v}[{i}]" for i in range(1, k + 1)]
    F = np.array([fmu.get(names(b, "F", 3)) for b in range(1, n + 1)])
    L = np.array([fmu.get(names(b, "L", 3)) for b in range(1, n + 1)])
    Q = np.array(fmu.get([f"body[{b}].Q" for b in range(1, n + 1)]))
    return F, L, Q


CASES = [
    (1, {}, lambda m: PointChargeModel(m), {}),
    (1, {"mutual_capacitance": True, "point_law": 2}, lambda m: PointChargeModel(m, "king", True), {}),
    (2, {}, lambda m: MsmModel(m), {}),
    (2, {"msm_solver": 2}, lambda m: MsmModel(m), {"method": "block"}),
    (2, {"msm_solver": 3, "debye_shielding": False}, lambda m: MsmModel(m, shielding=False), {"exact": False}),
    (3, {"afm_order": 1}, lambda m: AfmModel(m, 1), {}),
    (3, {}, lambda m: AfmModel(m, 2), {}),
]


@pytest.mark.parametrize("n", [2, 3, 7])
@pytest.mark.parametrize("model, params, make, kw", CASES)
def test_fmu_reproduces_the_physics_functions(load, n, model, params, make, kw):
    r, q, V, geo = scene(n)
    fmu = load("ElectrostaticForce")
    fmu.initialize(start(n, r, q, V, geo, model=model, **params))
    fmu.step(0.0, 10.0)
    F, L, Q = outputs(fmu, n)
    dcms = [dcm_from_quaternion(x) for x in q]
    lam = 180.0 if params.get("debye_shielding", True) and model != 3 else math.inf
    ref = make([load_body_model(g) for g in geo]).evaluate(r, dcms, V, lam, **kw)
    assert np.allclose(F, ref.F_W, rtol=1e-12, atol=1e-15 * np.abs(ref.F_W).max())
    # torques to the round-off of their natural scale, force times body size (a body that is a sphere about
    # its CM has none: what is left there is that round-off, which the twins need not share)
    torque_scale = np.abs(ref.F_W).max() * max(load_body_model(g).bounding_radius for g in geo)
    assert np.allclose(L, ref.L_B, rtol=1e-12, atol=1e-13 * torque_scale)
    assert np.allclose(Q, ref.Q, rtol=1e-12)
    assert np.linalg.norm(F.sum(axis=0)) < 1e-14 * np.abs(F).max() * n


def test_outputs_follow_inputs_without_a_step(load):
    # Direct feedthrough: an algebraic component's outputs match the current inputs.
    r, q, V, geo = scene(2)
    fmu = load("ElectrostaticForce")
    fmu.initialize(start(2, r, q, V, geo))
    F_before = outputs(fmu, 2)[0]
    fmu.set({"body[2].r[1]": float(r[1, 0]) * 2})
    F_after = outputs(fmu, 2)[0]
    r2 = r.copy()
    r2[1, 0] *= 2
    ref = PointChargeModel([load_body_model(g) for g in geo]).evaluate(r2, None, V, 180.0)
    assert not np.allclose(F_before, F_after) and np.allclose(F_after, ref.F_W, rtol=1e-12)


def test_hill_frame_attitude_composition(load):
    # attitude_frame 2: quaternions N->B and positions in H at angle theta give
    # the same result as attitude_frame 1 fed with q_BH = q_BN (x) q_NH.
    r, q, V, geo = scene(2)
    geo = ["cylinder_3x1_vmsm3", "box_panel_smsm"]
    theta = 0.7
    q_NH = quaternion_from_dcm(hill_dcm_NH(theta))  # the quaternion of [NH]
    q_BH = np.array([quaternion_multiply(x, q_NH) for x in q])
    a, b = load("ElectrostaticForce", "N"), load("ElectrostaticForce", "H")
    a.initialize({**start(2, r, q, V, geo, model=2), "attitude_frame": 2, "theta": theta})
    b.initialize(start(2, r, q_BH, V, geo, model=2))
    La, Lb = outputs(a, 2)[1], outputs(b, 2)[1]
    assert np.allclose(La, Lb, rtol=1e-10, atol=1e-12 * np.abs(Lb).max())


DISCARD, FATAL, ERROR = 2, 4, 3


@pytest.mark.parametrize("inputs, message", [
    ({"body[2].r[1]": 0.0}, "bodies 1 and 2 are 0 m apart"),
    ({"body[2].r[1]": 1.5}, "valid only outside its bounding sphere"),
    ({"lambda_D": 0.0}, "lambda_D = 0.0 m is invalid: valid range is (0, inf)"),
    ({"body[1].V": math.nan}, "non-finite input: body[1].V = nan"),
    ({"body[2].q[1]": 0.0, "body[2].q[2]": 0.0, "body[2].q[3]": 0.0, "body[2].q[4]": 0.0},
     "body[2].q = [0.0, 0.0, 0.0, 0.0] is invalid"),
])
def test_bad_inputs_discard_the_step_with_a_clear_message(load, inputs, message):
    fmu = load("ElectrostaticForce")
    fmu.initialize({"body[1].V": 1e3, "body[2].V": 1e3})
    before = outputs(fmu, 2)
    fmu.set(inputs)
    if fmu.flavor == "native":             # the outputs cannot be computed: a get says fmi2Error
        with pytest.raises(FMICallException) as info:
            outputs(fmu, 2)
        assert info.value.status == ERROR and message in fmu.messages(ERROR), fmu.messages()
    else:                                  # pythonfmu 0.7.0 could only say fmi2Fatal: it logs, keeps the outputs
        after_get = outputs(fmu, 2)
        assert all(np.array_equal(x, y) for x, y in zip(before, after_get))
    with pytest.raises(FMICallException) as info:
        fmu.step(0.0, 1.0)
    assert info.value.status == DISCARD
    assert message in fmu.messages(DISCARD), fmu.messages()


@pytest.mark.parametrize("params, message", [
    ({"body[2].geometry": "nonexistent"}, "body[2].geometry = 'nonexistent' is invalid"),
    ({"n_bodies": 9}, "n_bodies = 9 is invalid: valid range is [2, 8]"),
    ({"model": 4}, "model = 4 is invalid"),
    ({"afm_order": 3}, "afm_order = 3 is invalid"),
])
def test_bad_parameters_fail_initialization(load, params, message):
    fmu = load("ElectrostaticForce")
    with pytest.raises(FMICallException) as info:
        fmu.initialize(params)
    assert info.value.status == init_failure(fmu) and message in fmu.messages()


def test_user_body_model_file_with_a_bad_radius(load, tmp_path):
    f = tmp_path / "bad.json"
    f.write_text('{"name": "bad", "spheres": [{"position": [0, 0, 0], "radius": 0}]}')
    fmu = load("ElectrostaticForce")
    with pytest.raises(FMICallException):
        fmu.initialize({"body[1].geometry": str(f)})
    assert "radius = 0.0 m is invalid: valid range is (0, inf)" in fmu.messages()


def test_two_point_charges_check_quaternions_and_separation_like_the_general_path(load):
    # the two-body point-charge path runs on floats; it must refuse what the general path refuses,
    # with the same messages (a zero quaternion, bodies inside each other's bounding spheres)
    fmu = load("ElectrostaticForce", "two")
    fmu.initialize({"body[2].r[1]": 15.0, "body[1].V": 1e4, "body[2].V": -1e4})
    fmu.step(0.0, 1.0)
    F = fmu.get(["body[2].F[1]"])[0]
    assert F < 0                                               # opposite charges attract
    good = retry_point(fmu)
    fmu.set({f"body[2].q[{i}]": 0.0 for i in (1, 2, 3, 4)})
    with pytest.raises(FMICallException):
        fmu.step(1.0, 1.0)
    assert "body[2].q = [0.0, 0.0, 0.0, 0.0] is invalid: valid range is any non-zero quaternion" in fmu.messages()
    go_back(fmu, good)
    fmu.set({"body[2].q[1]": 1.0, "body[2].r[1]": 1.5})
    with pytest.raises(FMICallException):
        fmu.step(1.0, 1.0)
    assert "bodies 1 and 2 are 1.5 m apart, which is not more than the sum of their bounding radii (2 m)" in fmu.messages()
    go_back(fmu, good)
    assert fmu.get(["body[2].F[1]"])[0] == F                   # the last valid outputs are kept


def test_an_msm_beyond_the_sphere_limit_is_refused_before_any_allocation(load, tmp_path):
    """Three bodies of 1700 spheres each (a body may have 2000): 5100 > MSM_MAX_SPHERES = 5000, refused at
    initialization with the limit named (it used to ask for the full system's memory, which Linux
    overcommit grants and the first touch of which can kill the host: 8 bodies of 2000 spheres asked for
    2 GB)."""
    import json
    grid = [[0.5 * i, 0.5 * j, 0.5 * k] for i in range(12) for j in range(12) for k in range(12)][:1700]
    body = tmp_path / "grid1700.json"
    body.write_text(json.dumps({"name": "grid1700", "spheres": [{"position": p, "radius": 0.1} for p in grid]}))
    fmu = load("ElectrostaticForce", "big")
    with pytest.raises(FMICallException) as info:
        fmu.initialize({"model": 2, "n_bodies": 3, **{f"body[{b}].geometry": str(body) for b in (1, 2, 3)},
                        "body[2].r[1]": 100.0, "body[3].r[1]": 200.0})
    assert info.value.status == init_failure(fmu)
    assert "the bodies have 5100 spheres together: the MSM solves at most 5000 (MSM_MAX_SPHERES" in fmu.messages()
