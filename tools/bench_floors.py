"""FMU step costs as multiples of the pythonfmu/FMPy call floor, and the demo day, from one run.

    .venv/bin/python tools/bench_floors.py [--day]

The floor is one setReal + doStep + getReal cycle of PlasmaEnvironment with a constant
environment (no physics). Every representative case (issue 12's list) is timed the same way
(median of 300 steps after 20 warm-up steps) and printed as a multiple of the floor measured in
this run (it replaces the earlier bench_fmus.py, whose absolute microseconds said nothing
about the pythonfmu/FMPy cost every FMU pays). ``--day`` also runs one simulated day of TwoCraftTether at 10 s steps recorded to MCAP
and prints its wall time, floors per FMU step and the master's share (wall time outside FMU calls).
``--rss`` runs the demo for 1 and for 10 days in fresh processes and prints their peak resident
memory (it must not grow with the length of a run).
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from coulombfmu.cosim.fmu import LoadedFmu
from coulombfmu.cosim.master import run_system
from coulombfmu.packaging.fmus import build_all
from coulombfmu.packaging.systems import build_systems

ROOT = Path(__file__).resolve().parents[1]
TETHER = {"body[1].r[1]": -12.5, "body[2].r[1]": 12.6}
CASES = [
    ("PlasmaEnvironment", "floor: constant environment", {}, 10.0, {}),
    ("OrbitalPropagator", "model 1 (CW)", {"model": 1, "r0[1]": 10.0}, 10.0, {"F[1]": 1e-6}),
    ("OrbitalPropagator", "model 2", {"model": 2, "r0[1]": 10.0, "v0[2]": -1.4584e-3}, 10.0, {"F[1]": 1e-6}),
    ("OrbitalPropagator", "model 3 (e = 0.1)", {"model": 3, "r0[1]": 10.0, "eccentricity": 0.1}, 10.0, {"F[1]": 1e-6}),
    ("OrbitalPropagator", "model 4", {"model": 4, "r0[1]": 10.0, "v0[2]": -1.4584e-3}, 10.0, {"F[1]": 1e-6}),
    ("Attitude", "at rest", {}, 10.0, {}),
    ("Attitude", "tumbling 0.02 rad/s", {"omega0[1]": 0.01, "omega0[2]": 0.02}, 10.0, {}),
    ("Attitude", "tumbling + gravity gradient", {"omega0[1]": 0.01, "omega0[2]": 0.02, "gravity_gradient": True},
     10.0, {}),
    ("PlasmaCharging", "hold +20 kV", {"V_cmd": 20e3}, 10.0, {}),
    ("PlasmaCharging", "hold -20 kV", {"V_cmd": -20e3}, 10.0, {}),
    ("ElectrostaticForce", "point charges", {"model": 1, "body[1].V": 1e4, "body[2].V": -1e4, **TETHER}, 10.0, {}),
    ("ElectrostaticForce", "MSM, 1 sphere per body", {"model": 2, "body[1].V": 1e4, "body[2].V": -1e4, **TETHER},
     10.0, {}),
    ("ChargeController", "law 1", {"law": 1, "V_const[1]": 1e4}, 10.0, {}),
    ("ChargeController", "law 3 (tether)", {"law": 3, **TETHER}, 10.0, {}),
    ("EGliderController", "2D PID", {"s[1]": 1.0, "s[2]": 2.0, "E[1]": 1.0, "E[2]": 0.1, "G[1,1]": -0.02,
                                     "G[1,2]": 0.01, "G[2,1]": 0.01, "G[2,2]": 0.01}, 1.0, {}),
]


def median_step(path, start, h, inputs, n=300) -> float:
    fmu = LoadedFmu(path, "bench")
    fmu.initialize(start)
    real_in = [v for v in fmu.md.modelVariables if v.causality == "input" and v.type == "Real"]
    vrs = [v.valueReference for v in real_in]
    vals = [float(inputs.get(v.name, start.get(v.name, v.start or 0.0))) for v in real_in]
    outs = [v.valueReference for v in fmu.md.modelVariables if v.causality == "output" and v.type == "Real"]
    samples = []
    for k in range(n + 20):
        t0 = time.perf_counter()
        fmu.slave.setReal(vrs, vals)
        fmu.slave.doStep(currentCommunicationPoint=k * h, communicationStepSize=h)
        fmu.slave.getReal(outs)
        samples.append(time.perf_counter() - t0)
    fmu.close()
    return statistics.median(samples[20:])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--day", action="store_true", help="also time one simulated day of the demo")
    ap.add_argument("--rss", action="store_true", help="peak memory of 1-day and 10-day demo runs")
    args = ap.parse_args()
    paths = {p.stem: p for p in build_all(ROOT, log=lambda *_: None)}
    floor = median_step(paths["PlasmaEnvironment"], {}, 10.0, {})
    print(f"floor (PlasmaEnvironment, constant environment): {floor * 1e6:.1f} us per set + doStep + get")
    print(f"{'FMU':<20} {'case':<30} {'median':>9} {'floors':>7}")
    for name, label, start, h, inputs in CASES[1:]:
        m = median_step(paths[name], start, h, inputs)
        print(f"{name:<20} {label:<30} {m * 1e6:>7.1f}us {m / floor:>7.1f}")
    if args.day:
        ssp = {p.stem: p for p in build_systems(ROOT, log=lambda *_: None)}["TwoCraftTether"]
        with tempfile.TemporaryDirectory() as tmp:
            res = run_system(ssp, stop=86400.0, out=Path(tmp) / "day.mcap", progress=False)
        fmu_steps = res.steps * 9
        print(f"TwoCraftTether, one day at 10 s recorded to MCAP: {res.wall_time:.2f} s wall, "
              f"{res.wall_time / fmu_steps / floor:.1f} floors per FMU step, master and recorder "
              f"{100 * (1 - res.fmu_time / res.wall_time):.0f} % of the wall time")
    if args.rss:
        ssp = {p.stem: p for p in build_systems(ROOT, log=lambda *_: None)}["TwoCraftTether"]
        for days in (1, 10):
            with tempfile.TemporaryDirectory() as tmp:
                code = ("import resource, sys; from pathlib import Path; from coulombfmu.cosim.master import run_system;"
                        f"run_system(Path(sys.argv[1]), stop={days * 86400.0}, out=Path(sys.argv[2]), progress=False);"
                        "print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)")
                out = subprocess.run([sys.executable, "-c", code, str(ssp), str(Path(tmp) / "r.mcap")],
                                     capture_output=True, text=True, check=True).stdout
            print(f"TwoCraftTether, {days:>2d} day(s) recorded: peak RSS {int(out.split()[-1]) / 1024:.0f} MB")


if __name__ == "__main__":
    main()
