"""Benchmark (not a test): the cost of driving each FMU through FMPy.

Prints, for each FMU, the median wall time of one doStep with inputs set and
outputs read (one batched setReal/getReal, as a master does), and for
OrbitalPropagator model 1 the wall time to simulate one day at 1 s, 10 s and
60 s communication steps. All figures are measured in this one run.

    .venv/bin/python tools/bench_fmus.py
"""

from __future__ import annotations

import statistics
import time
from pathlib import Path

from coulombfmu.packaging.fmus import build_all
from coulombfmu.cosim.fmu import LoadedFmu

ROOT = Path(__file__).resolve().parents[1]

CASES = {
    # name: list of (label, start values, step [s])
    "OrbitalPropagator": [(f"model {m}", {"model": m, "r0[1]": 10.0, "v0[2]": -1.4584e-3,
                                          "eccentricity": 0.1 if m == 3 else 0.0}, 10.0)
                          for m in (1, 2, 3, 4)],
    "ElectrostaticForce": [("point charges", {"model": 1, "body[1].V": 1e4, "body[2].V": 1e4}, 10.0),
                           ("MSM 156+1 spheres", {"model": 2, "body[2].geometry": "cylinder_3x1_smsm",
                                                  "body[2].r[1]": 15.0, "body[1].V": 1e4, "body[2].V": 1e4}, 10.0),
                           ("AFM order 2", {"model": 3, "body[2].geometry": "cylinder_3x1_smsm",
                                            "body[2].r[1]": 15.0, "body[1].V": 1e4, "body[2].V": 1e4}, 10.0)],
    "PlasmaEnvironment": [("local-time Debye model", {"debye_model": 1}, 60.0)],
    "PlasmaCharging": [("hold +20 kV", {"V_cmd": 20e3}, 10.0), ("hold -20 kV", {"V_cmd": -20e3}, 600.0)],
    "Attitude": [("torque-free", {"omega0[1]": 0.01, "omega0[2]": 0.02}, 10.0),
                 ("gravity gradient", {"omega0[1]": 0.01, "gravity_gradient": True}, 10.0)],
}


def time_steps(path, start, h, n_steps):
    fmu = LoadedFmu(path, "bench")
    fmu.initialize(start)
    real_inputs = [v for v in fmu.md.modelVariables if v.causality == "input" and v.type == "Real"]
    inputs = [v.valueReference for v in real_inputs]
    values = [float(v.start) for v in real_inputs]  # e.g. R_N must stay non-zero for gravity gradient
    outputs = [v.valueReference for v in fmu.md.modelVariables if v.causality == "output" and v.type == "Real"]
    samples = []
    for k in range(n_steps):
        t0 = time.perf_counter()
        fmu.slave.setReal(inputs, values)
        fmu.slave.doStep(currentCommunicationPoint=k * h, communicationStepSize=h)
        fmu.slave.getReal(outputs)
        samples.append(time.perf_counter() - t0)
    fmu.close()
    return samples


def main() -> None:
    paths = {p.stem: p for p in build_all(ROOT, log=lambda *_: None)}
    print("Median wall time of one doStep (setReal inputs + doStep + getReal outputs), 300 steps each")
    print(f"{'FMU':<20} {'case':<18} {'step':>7} {'median':>11} {'p90':>11}")
    for name, cases in CASES.items():
        for label, start, h in cases:
            s = time_steps(paths[name], start, h, 300)
            p90 = sorted(s)[int(0.9 * len(s))]
            print(f"{name:<20} {label:<18} {h:>6g}s {statistics.median(s) * 1e6:>9.1f}us {p90 * 1e6:>9.1f}us")
    print()
    print("OrbitalPropagator model 1 (exact CW): wall time for one simulated day")
    base = None
    for h in (1.0, 10.0, 60.0):
        n = int(86400 / h)
        t0 = time.perf_counter()
        time_steps(paths["OrbitalPropagator"], {"model": 1, "r0[1]": 10.0}, h, n)
        wall = time.perf_counter() - t0
        base = base or wall
        print(f"  step {h:>4g} s: {n:>6d} steps, {wall:7.3f} s wall, {wall / n * 1e6:6.1f} us/step, "
              f"{base / wall:6.1f}x faster than 1 s steps")


if __name__ == "__main__":
    main()
