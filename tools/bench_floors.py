"""FMU step costs as multiples of the pythonfmu/FMPy call floor, and the demo day, from one run.

    .venv/bin/python tools/bench_floors.py [--day] [--rss] [--rounds N]

The floor is one setReal + doStep + getReal cycle of PlasmaEnvironment with a constant
environment (no physics). Every representative case (issue 12's list) is timed the same way
(median of 300 steps, each instance warmed up by 20) between two floor measurements, and printed
as a multiple of the floor around it: the floor drifts on this machine by up to 50 % within a
minute, which a single floor for the whole run turned into ratios off by as much. Each case is
measured in N rounds (default 3); the median ratio and its range are printed. ``--day`` also runs one simulated day of TwoCraftTether at 10 s steps recorded to MCAP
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
    ("AirlessBody", "point mass + grid field", {"r[1]": -1500.0, "r[2]": 200.0, "field_model": 1}, 1.0, {}),
    ("FieldForce", "moments (method 1)", {"E[1]": 0.005, "G_e[1,1]": 2e-5, "V": -2000.0}, 1.0, {}),
    ("FieldForce", "part by part (method 2)", {"method": 2, "V": -2000.0}, 1.0, {}),
]


class Stepper:
    """One open FMU instance stepped with constant inputs; :meth:`median` times the next n cycles."""

    def __init__(self, path, start, h, inputs):
        self.fmu = LoadedFmu(path, "bench")
        self.fmu.initialize(start)
        md = self.fmu.md
        real_in = [v for v in md.modelVariables if v.causality == "input" and v.type == "Real"]
        self.vrs = [v.valueReference for v in real_in]
        self.vals = [float(inputs.get(v.name, start.get(v.name, v.start or 0.0))) for v in real_in]
        self.outs = [v.valueReference for v in md.modelVariables if v.causality == "output" and v.type == "Real"]
        self.h, self.k = h, 0
        self.median(20)                                   # warm-up

    def median(self, n=300) -> float:
        slave, samples = self.fmu.slave, []
        for _ in range(n):
            t0 = time.perf_counter()
            slave.setReal(self.vrs, self.vals)
            slave.doStep(currentCommunicationPoint=self.k * self.h, communicationStepSize=self.h)
            slave.getReal(self.outs)
            samples.append(time.perf_counter() - t0)
            self.k += 1
        return statistics.median(samples)


def measure(paths, rounds: int) -> tuple[list[float], list[list[tuple[float, float]]]]:
    """Per round, every case between two floor measurements (the floor drifts on this machine, by up to
    50 % within a minute): returns the floors and, per case, (median step [s], floors) of every round."""
    floor = Stepper(paths["PlasmaEnvironment"], {}, 10.0, {})
    steppers = [Stepper(paths[name], start, h, inputs) for name, _, start, h, inputs in CASES[1:]]
    floors, results = [], [[] for _ in steppers]
    for _ in range(rounds):
        for i, st in enumerate(steppers):
            before, m, after = floor.median(), st.median(), floor.median()
            results[i].append((m, m / (0.5 * (before + after))))
            floors.append(0.5 * (before + after))
    for st in steppers + [floor]:
        st.fmu.close()
    return floors, results


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--day", action="store_true", help="also time one simulated day of the demo")
    ap.add_argument("--rss", action="store_true", help="peak memory of 1-day and 10-day demo runs")
    ap.add_argument("--rounds", type=int, default=3, help="rounds over all cases (default 3); the median is printed")
    args = ap.parse_args()
    paths = {p.stem: p for p in build_all(ROOT, log=lambda *_: None)}
    floors, results = measure(paths, max(1, args.rounds))
    floor = statistics.median(floors)
    print(f"floor (PlasmaEnvironment, constant environment): {floor * 1e6:.1f} us per set + doStep + get "
          f"(median of {len(floors)} measurements, {min(floors) * 1e6:.1f} to {max(floors) * 1e6:.1f} us)")
    print(f"{'FMU':<20} {'case':<30} {'median':>9} {'floors':>7}  (range over {args.rounds} rounds)")
    for (name, label, *_), res in zip(CASES[1:], results):
        m, ratio = statistics.median(r[0] for r in res), statistics.median(r[1] for r in res)
        lo, hi = min(r[1] for r in res), max(r[1] for r in res)
        print(f"{name:<20} {label:<30} {m * 1e6:>7.1f}us {ratio:>7.1f}  ({lo:.1f} to {hi:.1f})")
    if args.day:
        ssp = {p.stem: p for p in build_systems(ROOT, log=lambda *_: None)}["TwoCraftTether"]
        day_floor = Stepper(paths["PlasmaEnvironment"], {}, 10.0, {})
        before = day_floor.median()
        with tempfile.TemporaryDirectory() as tmp:
            res = run_system(ssp, stop=86400.0, out=Path(tmp) / "day.mcap", progress=False)
        f = 0.5 * (before + day_floor.median())
        day_floor.fmu.close()
        fmu_steps = res.steps * 9
        print(f"TwoCraftTether, one day at 10 s recorded to MCAP: {res.wall_time:.2f} s wall, "
              f"{res.wall_time / fmu_steps / f:.1f} floors per FMU step (floor {f * 1e6:.1f} us around it), "
              f"master and recorder {100 * (1 - res.fmu_time / res.wall_time):.0f} % of the wall time")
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
