"""Bad input through FMPy: a clear message naming variable, value and range; a deliberate
status; the host (this test process) survives and can go on using other instances."""

import math

import pytest
from fmpy.fmi1 import FMICallException

from conftest import go_back, init_failure, retry_point, sequence_failure

FATAL, DISCARD, ERROR = 4, 2, 3


@pytest.mark.parametrize("name, params, expected", [
    ("OrbitalPropagator", {"mass": -1.0}, "mass = -1.0 kg is invalid: valid range is (0, inf)"),
    ("OrbitalPropagator", {"mean_motion": 0.0}, "mean_motion = 0.0 rad/s is invalid: valid range is (0, 1)"),
    ("OrbitalPropagator", {"model": 3, "eccentricity": 1.0}, "eccentricity = 1.0 is invalid: valid range is [0, 0.99]"),
    ("OrbitalPropagator", {"model": 7}, "model = 7 is invalid: valid range is {1, 2, 3, 4, 5}"),
    ("OrbitalPropagator", {"model": 2, "eccentricity": 0.2}, "only models 3 and 5 have an eccentric chief"),
    ("Attitude", {f"J[{i},{j}]": 0.0 for i in (1, 2, 3) for j in (1, 2, 3)}, "the inertia tensor is zero"),
    ("Attitude", {"J[1,2]": 5.0}, "the inertia tensor is not symmetric"),
    ("Attitude", {"q0[1]": 0.0}, "q0 = [0.0, 0.0, 0.0, 0.0] is invalid"),
    ("EGliderController", {"inertia": 0.0}, "inertia = 0.0 kg.m2 is invalid: valid range is (0, inf)"),
    ("FieldForce", {"geometry": "no_such_body"}, "geometry = 'no_such_body' is invalid"),
    ("FieldForce", {"method": 3}, "method = 3 is invalid: valid range is {1, 2}"),
    ("AirlessBody", {"mu": 0.0}, "mu = 0.0 m3/s2 is invalid: valid range is (0, inf)"),
    ("AirlessBody", {"orbit_eccentricity": 1.0}, "orbit_eccentricity = 1.0 is invalid: valid range is [0, 0.99]"),
    ("AirlessBody", {"field_model": 1, "field_file": "no_such_field"}, "field_file = 'no_such_field' is invalid"),
    ("ChargeController", {"body[2].radius": -1.0}, "body[2].radius = -1.0 m is invalid: valid range is (0, inf)"),
])
def test_bad_parameters_fail_initialization_with_a_clear_message(load, name, params, expected):
    fmu = load(name, "bad")
    with pytest.raises(FMICallException) as info:
        fmu.initialize(params)
    assert info.value.status == init_failure(fmu)
    messages = fmu.messages()
    assert expected in messages and "'bad'" in messages, messages
    # the host survives: a fresh instance of the same FMU works
    good = load(name, "good")
    good.initialize()
    good.step(0.0, 1.0)


@pytest.mark.parametrize("name, inputs", [
    ("OrbitalPropagator", {"F[2]": math.nan}),
    ("Attitude", {"L[3]": math.inf}),
    ("EGliderController", {"s[2]": math.nan}),
    ("AirlessBody", {"r[3]": math.nan}),
    ("FieldForce", {"E[1]": math.nan}),
])
def test_non_finite_input_discards_the_step_and_keeps_the_state(load, name, inputs):
    fmu = load(name, "nan")
    fmu.initialize()
    fmu.step(0.0, 10.0)
    outputs = [v.name for v in fmu.md.modelVariables if v.causality == "output" and v.type == "Real"]
    before = fmu.get(outputs)
    good = retry_point(fmu)
    fmu.set(inputs)
    with pytest.raises(FMICallException) as info:
        fmu.step(10.0, 10.0)
    assert info.value.status == DISCARD
    var = next(iter(inputs))
    assert f"non-finite input: {var} = {inputs[var]!r}" in fmu.messages(DISCARD)
    assert fmu.get(outputs) == before  # nothing NaN, nothing lost
    # with a valid input the same instance continues (native: from the state before the discarded step)
    go_back(fmu, good)
    fmu.set({var: 0.0})
    fmu.step(10.0, 10.0)
    assert all(math.isfinite(x) for x in fmu.get(outputs))
