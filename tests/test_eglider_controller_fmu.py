"""EGliderController through FMPy: the seed 002 §3.1 law of ``coulombfmu.control.eglider``, its
inversion of Eq. 3.5 checked through the forward model, and its bad-input behaviour."""

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException

from coulombfmu.control import eglider as eg


def test_reproduces_the_control_function(load):
    fmu = load("EGliderController")
    fmu.initialize({"target[1]": 100.0, "target[2]": 20.0})
    inputs = {"s[1]": 103.0, "s[2]": 18.0, "s_dot[1]": -0.01, "s_dot[2]": 0.02, "theta": 0.3, "theta_dot": 0.001,
              "E[1]": 2.0, "E[2]": 0.5, "G[1,1]": -0.02, "G[1,2]": 0.01, "G[2,1]": 0.01, "G[2,2]": 0.01}
    fmu.set(inputs)
    fmu.step(0.0, 5.0)
    p = eg.EGliderParams(target=(100.0, 20.0, 0.0))
    integral = (103.0 - 100.0) * 5.0
    acc = eg.eglider_accelerations(np.array([3.0, -2.0, 0.3]), np.array([-0.01, 0.02, 0.001]),
                                   np.array([integral, 0.0, 0.0]), p)
    Q, q1, q2, _ = eg.eglider_charges(acc, np.array([103.0, 18.0]), 0.3, np.array([2.0, 0.5]),
                                      np.array([[-0.02, 0.01], [0.01, 0.01]]), p)
    assert fmu.get(["charge_cmd[1]", "charge_cmd[2]", "charge_cmd[3]"]) == pytest.approx([Q, q1, q2], rel=1e-12)


def test_charges_produce_the_wanted_accelerations():
    # Outside the dead band and below saturation, the charges of Eq. 3.7 reproduce the wanted
    # accelerations through the forward model of Eq. 3.5 with the dipole of Eq. 3.6.
    p = eg.EGliderParams(Q_max=1.0, q_max=1.0)
    E, G = np.array([2.0, 0.5]), np.array([[-0.02, 0.01], [0.01, 0.01]])
    acc = np.array([1e-6, -2e-6, 3e-5])
    Q, q1, q2, sat = eg.eglider_charges(acc, np.array([100.0, 20.0]), 0.4, E, G, p)
    S = eg.eglider_dipole(q1, q2, 0.4, p.arm)
    forward = np.concatenate(((Q * E + G @ S) / p.mass, [(S[1] * E[0] - S[0] * E[1]) / p.inertia]))
    assert not sat and np.allclose(forward, acc, rtol=1e-12)


def test_zero_field_is_a_discarded_step(load):
    fmu = load("EGliderController")
    fmu.initialize({})
    fmu.set({"E[1]": 0.0, "E[2]": 0.0})
    with pytest.raises(FMICallException) as info:
        fmu.step(0.0, 1.0)
    assert info.value.status == 2                      # fmi2Discard
    assert "non-zero local field" in fmu.messages()


def test_invalid_parameter_fails_initialization_naming_it(load):
    fmu = load("EGliderController")
    with pytest.raises(FMICallException):
        fmu.initialize({"mass": -1.0})
    assert "mass = -1.0 kg is invalid" in fmu.messages()
