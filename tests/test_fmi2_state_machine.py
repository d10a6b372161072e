"""Every FMI 2.0 Co-Simulation function called in every state a native FMU can be in, checked against the
standard's table.

Source: FMI 2.0.4, section 4.2.4 "State Machine of Calling Sequence from Master to Slave", the table
"allowed function calls" (an x where the function may be called). It is written here once, as data, from
the standard -- not from the glue's masks -- so that the two are independent. Columns the FMUs never enter
are left out: stepInProgress and stepCanceled (fmi2DoStep is synchronous, it never returns fmi2Pending)
and fatal (memory exhausted).

For every (state, function) pair a fresh instance (fmi2Reset) is driven into the state, the function is
called with valid arguments and its raw status read:
- allowed: not fmi2Error, except for the three functions the FMUs declare they do not provide
  (providesDirectionalDerivative, canInterpolateInputs and maxOutputDerivativeOrder are false/0 in
  modelDescription.xml), which return fmi2Error wherever they are called;
- not allowed: fmi2Error, a message saying the standard does not allow it there, and the instance
  unchanged (its serialized FMU state is byte for byte what it was before the call).
"""
from __future__ import annotations

import ctypes
import math

import pytest
from fmpy.fmi2 import (fmi2DoStepStatus, fmi2FMUstate, fmi2LastSuccessfulTime, fmi2PendingStatus, fmi2Real,
                       fmi2Terminated, fmi2True, fmi2False, fmi2ValueReference)

from conftest import DISCARD, ERROR
from test_native_fmus import CASES, FMI2_CS, NAMES

INSTANTIATED, INIT, STEP_COMPLETE, STEP_FAILED, TERMINATED, ERROR_STATE = (
    "instantiated", "initializationMode", "stepComplete", "stepFailed", "terminated", "error")
STATES = [INSTANTIATED, INIT, STEP_COMPLETE, STEP_FAILED, TERMINATED, ERROR_STATE]

#: FMI 2.0.4 §4.2.4, the Co-Simulation table: the states (of those above) in which each function may be called
ALL = set(STATES)
TABLE = {
    "fmi2SetDebugLogging": ALL,
    "fmi2SetupExperiment": {INSTANTIATED},
    "fmi2EnterInitializationMode": {INSTANTIATED},
    "fmi2ExitInitializationMode": {INIT},
    "fmi2Terminate": {STEP_COMPLETE, STEP_FAILED},
    "fmi2Reset": ALL,
    **{f"fmi2Get{t}": {INIT, STEP_COMPLETE, STEP_FAILED, TERMINATED, ERROR_STATE}
       for t in ("Real", "Integer", "Boolean", "String")},
    **{f"fmi2Set{t}": {INSTANTIATED, INIT, STEP_COMPLETE} for t in ("Real", "Integer", "Boolean", "String")},
    **{f: ALL for f in ("fmi2GetFMUstate", "fmi2SetFMUstate", "fmi2FreeFMUstate", "fmi2SerializedFMUstateSize",
                        "fmi2SerializeFMUstate", "fmi2DeSerializeFMUstate")},
    "fmi2GetDirectionalDerivative": {INIT, STEP_COMPLETE, STEP_FAILED, TERMINATED, ERROR_STATE},
    "fmi2SetRealInputDerivatives": {INSTANTIATED, INIT, STEP_COMPLETE},
    "fmi2GetRealOutputDerivatives": {STEP_COMPLETE, STEP_FAILED, TERMINATED, ERROR_STATE},
    "fmi2DoStep": {STEP_COMPLETE},
    "fmi2CancelStep": set(),               # stepInProgress only
    **{f"fmi2Get{t}Status": {STEP_COMPLETE, STEP_FAILED, TERMINATED}
       for t in ("", "Real", "Integer", "Boolean", "String")},
}
#: declared not provided in modelDescription.xml: fmi2Error wherever they are called
NOT_PROVIDED = {"fmi2GetDirectionalDerivative", "fmi2SetRealInputDerivatives", "fmi2GetRealOutputDerivatives"}
#: answered with fmi2Discard where allowed: no fmi2Integer status is defined (FMI 2.0 §4.2.3)
DISCARDED = {"fmi2GetIntegerStatus"}
#: called outside an instance (no state): fmi2Instantiate, fmi2FreeInstance, the two version queries
OUTSIDE = {"fmi2Instantiate", "fmi2FreeInstance", "fmi2GetTypesPlatform", "fmi2GetVersion"}


def test_the_table_covers_the_whole_api():
    assert set(TABLE) | OUTSIDE == FMI2_CS


def into(fmu, state: str) -> None:
    """A reset instance driven into `state` with the high-level (raising) calls."""
    fmu.slave.reset()
    params, inputs, h, _ = CASES[fmu.model]
    if state == INSTANTIATED:
        return
    fmu.slave.setupExperiment(startTime=0.0)
    fmu.slave.enterInitializationMode()
    fmu.set(params)
    if state == INIT:
        return
    if state == ERROR_STATE:                       # a parameter outside its range: the initialization fails
        fmu.set(fmu.bad_parameter)
        with pytest.raises(Exception):
            fmu.slave.exitInitializationMode()
        return
    fmu.slave.exitInitializationMode()
    fmu.set(inputs(0))
    fmu.step(0.0, h)
    if state == STEP_FAILED:                       # a non-finite input: the step is discarded
        fmu.set({fmu.real_input: math.nan})
        with pytest.raises(Exception) as info:
            fmu.step(h, h)
        assert info.value.status == DISCARD
    elif state == TERMINATED:
        fmu.slave.terminate()


def call(fmu, name: str) -> int:
    """`name` called through ctypes with valid arguments; its raw status."""
    f, c = fmu.slave._functions[name], fmu.slave.component
    vr1 = lambda ref: (fmi2ValueReference * 1)(ref)
    of = {t: [v for v in fmu.md.modelVariables if v.type == t] for t in ("Real", "Integer", "Boolean", "String")}
    out = fmu.real_output
    if name == "fmi2SetDebugLogging":
        return f(c, fmi2True, 0, None)
    if name == "fmi2SetupExperiment":
        return f(c, fmi2False, 0.0, 0.0, fmi2False, 0.0)
    if name in ("fmi2EnterInitializationMode", "fmi2ExitInitializationMode", "fmi2Terminate", "fmi2Reset",
                "fmi2CancelStep"):
        return f(c)
    if name.startswith(("fmi2Get", "fmi2Set")) and name[7:] in of:
        kind, setter = name[7:], name.startswith("fmi2Set")
        ctype = {"Real": ctypes.c_double, "Integer": ctypes.c_int, "Boolean": ctypes.c_int,
                 "String": ctypes.c_char_p}[kind]
        if setter:   # a Real input at its present value; of the other types none (nvr = 0, arrays given)
            if kind == "Real" and fmu.real_input:
                return f(c, vr1(fmu.real_input_ref), 1, (ctype * 1)(fmu.real_input_value))
            return f(c, vr1(0), 0, (ctype * 1)())
        ref = out if kind == "Real" else (of[kind][0].valueReference if of[kind] else 0)
        return f(c, vr1(ref), 1 if (kind == "Real" or of[kind]) else 0, (ctype * 1)())
    state = fmi2FMUstate()
    if name in ("fmi2GetFMUstate", "fmi2FreeFMUstate"):
        status = f(c, ctypes.byref(state))
        if name == "fmi2GetFMUstate" and status < ERROR:
            fmu.slave.freeFMUstate(state)
        return status
    if name in ("fmi2SetFMUstate", "fmi2SerializedFMUstateSize", "fmi2SerializeFMUstate", "fmi2DeSerializeFMUstate"):
        state = fmu.slave.getFMUstate()            # of the present state: setting it back changes nothing
        try:
            size = ctypes.c_size_t()
            if name == "fmi2SetFMUstate":
                return f(c, state)
            if name == "fmi2SerializedFMUstateSize":
                return f(c, state, ctypes.byref(size))
            data = fmu.slave.serializeFMUstate(state)
            if name == "fmi2SerializeFMUstate":
                return f(c, state, ctypes.create_string_buffer(len(data)), len(data))
            other = fmi2FMUstate()
            status = f(c, ctypes.create_string_buffer(bytes(data), len(data)), len(data), ctypes.byref(other))
            if status < ERROR:
                fmu.slave.freeFMUstate(other)
            return status
        finally:
            fmu.slave.freeFMUstate(state)
    if name == "fmi2GetDirectionalDerivative":
        return f(c, vr1(out), 1, vr1(fmu.real_input_ref), 1, (fmi2Real * 1)(1.0), (fmi2Real * 1)())
    if name in ("fmi2SetRealInputDerivatives", "fmi2GetRealOutputDerivatives"):
        ref = fmu.real_input_ref if name.startswith("fmi2Set") else out
        return f(c, vr1(ref), 1, (ctypes.c_int * 1)(1), (fmi2Real * 1)(0.0))
    if name == "fmi2DoStep":
        t = ctypes.c_double()
        fmu.slave._functions["fmi2GetRealStatus"](c, fmi2LastSuccessfulTime, ctypes.byref(t))
        return f(c, t.value, CASES[fmu.model][2], fmi2True)
    kinds = {"fmi2GetStatus": (fmi2DoStepStatus, ctypes.c_int), "fmi2GetRealStatus": (fmi2LastSuccessfulTime, fmi2Real),
             "fmi2GetIntegerStatus": (fmi2DoStepStatus, ctypes.c_int), "fmi2GetBooleanStatus": (fmi2Terminated, ctypes.c_int),
             "fmi2GetStringStatus": (fmi2PendingStatus, ctypes.c_char_p)}
    kind, ctype = kinds[name]
    value = ctype()
    return f(c, kind, ctypes.byref(value))


def snapshot(fmu) -> bytes:
    """The instance's serialized FMU state: everything that decides what it does next."""
    state = fmu.slave.getFMUstate()
    try:
        return bytes(fmu.slave.serializeFMUstate(state))
    finally:
        fmu.slave.freeFMUstate(state)


@pytest.mark.parametrize("name", NAMES)
def test_every_function_in_every_state_as_the_standard_table_says(load_native, name):
    fmu = load_native(name, "table")
    fmu.model = name
    reals = [v for v in fmu.md.modelVariables if v.type == "Real"]
    inputs = [v for v in reals if v.causality == "input"]
    fmu.real_input = inputs[0].name if inputs else None
    fmu.real_input_ref = inputs[0].valueReference if inputs else 0
    fmu.real_input_value = float(inputs[0].start or 0.0) if inputs else 0.0
    fmu.real_output = next(v.valueReference for v in reals if v.causality == "output")
    # a parameter outside its range: a Real one not finite, else an Integer one above its maximum
    real = next((v for v in reals if v.causality == "parameter"), None)
    integer = next((v for v in fmu.md.modelVariables if v.causality == "parameter" and v.type == "Integer" and v.max), None)
    fmu.bad_parameter = {real.name: math.nan} if real else {integer.name: int(integer.max) + 1}
    wrong = []
    for state in STATES:
        if state == STEP_FAILED and not inputs:
            continue                               # no input to make a step fail with
        for function, allowed_in in TABLE.items():
            into(fmu, state)
            fmu.log.clear()
            before = snapshot(fmu)
            status = call(fmu, function)
            if state in allowed_in:
                expected_error = function in NOT_PROVIDED
                ok = (status == ERROR) if expected_error else (status < ERROR and
                                                               (function not in DISCARDED or status == DISCARD))
            else:
                ok = (status == ERROR and "does not allow it there" in fmu.messages(ERROR)
                      and snapshot(fmu) == before)
            if not ok:
                wrong.append(f"{function} in {state}: status {status} ({'allowed' if state in allowed_in else 'not allowed'}"
                             f" by the table) {fmu.messages()[:300]}")
    assert not wrong, "\n".join(wrong)
