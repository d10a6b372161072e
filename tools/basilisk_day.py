"""Basilisk's side of the comparisons in tools/bench_native.py and tools/bench_day.py (not a test).

Runs in its own environment with bsk 2.12.1 from PyPI (it imports nothing of coulombfmu):

    python3.12 -m venv /tmp/bsk && /tmp/bsk/bin/pip install bsk==2.12.1
    /tmp/bsk/bin/python tools/basilisk_day.py day            # prints "day_seconds <wall>"
    /tmp/bsk/bin/python tools/basilisk_day.py msm layout.json  # prints "msm_us_per_update <t>"

``day``: the comparable day of issue 21 -- two spacecraft at GEO 25 m apart along the radial, point-mass
Earth gravity, msmForceTorque with one 1 m sphere each at +13 kV and -13 kV applied through
extForceTorque, a 10 s task rate, one day; the wall time of ExecuteSimulation alone.
``msm``: msmForceTorque alone, two bodies of the sphere layout in the JSON file ({"positions": [[x, y, z],
...], "radii": [...]}, both bodies the same) 7 m, 7 m, 1 m apart at +20 kV and -10 kV, updated every task
step: the wall time per update.
"""

from __future__ import annotations

import json
import sys
import time

import numpy as np
from Basilisk.architecture import messaging
from Basilisk.simulation import extForceTorque, msmForceTorque, spacecraft
from Basilisk.utilities import SimulationBaseClass, macros, orbitalMotion, simHelpers, simIncludeGravBody


def day() -> float:
    sim = SimulationBaseClass.SimBaseClass()
    process = sim.CreateNewProcess("dyn", 1)
    process.addTask(sim.CreateNewTask("task", macros.sec2nano(10.0)))
    craft = [spacecraft.Spacecraft() for _ in range(2)]
    gravity = simIncludeGravBody.gravBodyFactory()
    earth = gravity.createEarth()
    earth.isCentralBody = True
    msm = msmForceTorque.MsmForceTorque()
    volts = [messaging.VoltMsg().write(messaging.VoltMsgPayload(voltage=v)) for v in (13e3, -13e3)]
    oe = orbitalMotion.ClassicElements()
    oe.a, oe.e, oe.i, oe.Omega, oe.omega, oe.f = 42164e3, 0.0, 0.0, 0.0, 0.0, 0.0
    r, v = orbitalMotion.elem2rv(earth.mu, oe)
    r, v = np.array(r), np.array(v)
    effectors = []
    for k, sc in enumerate(craft):
        sc.ModelTag = f"craft{k + 1}"
        sim.AddModelToTask("task", sc)
        gravity.addBodiesTo(sc)
        msm.addSpacecraftToModel(sc.scStateOutMsg, messaging.DoubleVector([1.0]),
                                 simHelpers.npList2EigenXdVector([[0.0, 0.0, 0.0]]))
        msm.voltInMsgs[k].subscribeTo(volts[k])
        offset = (k - 0.5) * 25.0 * r / np.linalg.norm(r)
        sc.hub.r_CN_NInit = (r + offset).tolist()
        sc.hub.v_CN_NInit = (v * (1.0 + offset @ r / (r @ r))).tolist()   # same angular rate
    sim.AddModelToTask("task", msm)
    for k, sc in enumerate(craft):
        ext = extForceTorque.ExtForceTorque()
        ext.ModelTag = f"eForce{k + 1}"
        ext.cmdForceInertialInMsg.subscribeTo(msm.eForceOutMsgs[k])
        sc.addDynamicEffector(ext)
        sim.AddModelToTask("task", ext)
        effectors.append(ext)
    sim.InitializeSimulation()
    sim.ConfigureStopTime(macros.sec2nano(86400.0))
    t0 = time.perf_counter()
    sim.ExecuteSimulation()
    return time.perf_counter() - t0


def msm_update(layout: dict, updates: int = 0) -> float:
    positions, radii = layout["positions"], layout["radii"]
    sim = SimulationBaseClass.SimBaseClass()
    process = sim.CreateNewProcess("p", 1)
    process.addTask(sim.CreateNewTask("t", macros.sec2nano(1.0)))
    msm = msmForceTorque.MsmForceTorque()
    rng = np.random.default_rng(0)
    states, volts = [], []
    for k, (pos, V) in enumerate(((np.zeros(3), 20e3), (np.array([7.0, 7.0, 1.0]), -10e3))):
        payload = messaging.SCStatesMsgPayload()
        payload.r_BN_N = pos.tolist()
        payload.sigma_BN = (rng.normal(size=3) * 0.3).tolist()        # a random attitude (MRPs)
        states.append(messaging.SCStatesMsg().write(payload))
        volts.append(messaging.VoltMsg().write(messaging.VoltMsgPayload(voltage=V)))
        msm.addSpacecraftToModel(states[k], messaging.DoubleVector(radii), simHelpers.npList2EigenXdVector(positions))
        msm.voltInMsgs[k].subscribeTo(volts[k])
    sim.AddModelToTask("t", msm)
    sim.InitializeSimulation()
    n = updates or (20000 if len(radii) <= 10 else 2000 if len(radii) <= 50 else 200)
    sim.ConfigureStopTime(macros.sec2nano(float(n)))
    t0 = time.perf_counter()
    sim.ExecuteSimulation()
    return (time.perf_counter() - t0) / n


def main() -> None:
    if len(sys.argv) >= 2 and sys.argv[1] == "day":
        print(f"day_seconds {day():.6f}")
    elif len(sys.argv) == 3 and sys.argv[1] == "msm":
        with open(sys.argv[2]) as f:
            print(f"msm_us_per_update {msm_update(json.load(f)) * 1e6:.6f}")
    else:
        sys.exit(__doc__)


if __name__ == "__main__":
    main()
