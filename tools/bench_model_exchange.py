"""Benchmark (not a test): coupling error and wall time of every system, co-simulated and by model exchange.

    .venv/bin/python tools/bench_model_exchange.py [--rounds 3]

For each system, against its monolithic reference (`reference()` in its cosim/systems/ module), all measured
in this run:
- the error of Gauss-Seidel with the zero-order hold and with the midpoint extrapolation at the system's
  communication step, and of the model-exchange master (LSODA) at rtol 1e-6 and 1e-10;
- the wall time of the zero-order hold and of model exchange at rtol 1e-10 (median of ``--rounds``), and
  their ratio.
The two targets of issue 30 are printed with their measured ratios: PeriodicInPlane over one period by
model exchange at rtol 1e-10 within 1e-3 m in at most 3x the zero-order hold's wall time at 60 s, and the
TwoCraftTether day within 1e-4 m in at most 5x the zero-order hold's at 10 s.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np

from coulombfmu.cosim import load
from coulombfmu.cosim.master import run_system
from coulombfmu.cosim.systems import SYSTEMS
from coulombfmu.packaging.fmus import build_all
from coulombfmu.packaging.systems import build_systems

ROOT = Path(__file__).resolve().parents[1]


def positions(res, comps):
    return np.array([[res.final[c][f"r[{i}]"] for i in (1, 2, 3)] for c in comps])


def despin(res):
    return np.array([res.final["att"][f"q[{i}]"] for i in (1, 2, 3, 4)])


def charging(ssp, **kw):
    with tempfile.TemporaryDirectory() as tmp:
        run_system(ssp, out=Path(tmp) / "c.mcap", progress=False, **kw)
        d = load(Path(tmp) / "c.mcap")
    return np.interp(CHARGING_TIMES, d["time"], d["chg.V"])


CHARGING_TIMES = np.array([0.005, 0.01, 0.02, 0.03])

#: system: (stop, step, overrides, what is compared, its unit, the reference of it)
CASES = {
    "TwoCraftTether": (86400.0, 10.0, [], lambda r: positions(r, ["craft1", "craft2"]), "m",
                       lambda: (lambda y: np.array([y[0:3], y[6:9]]))(SYSTEMS["TwoCraftTether"].reference(86400.0))),
    "ThreeCraftStatic": (7200.0, 10.0, ["craft1.r0[1]=10.001"], lambda r: positions(r, ["craft0", "craft1", "craft2"]),
                         "m", lambda: SYSTEMS["ThreeCraftStatic"].reference(7200.0, dx1=1e-3)),
    "PeriodicInPlane": (8640.0, 60.0, [], lambda r: positions(r, ["craft1", "craft2"]), "m",
                        lambda: SYSTEMS["PeriodicInPlane"].reference(8640.0)),
    "ElectrostaticDespin": (4000.0, 10.0, [], despin, "1", lambda: SYSTEMS["ElectrostaticDespin"].reference(4000.0)[:4]),
    "EGliderHover": (1800.0, 1.0, [], lambda r: np.array([r.final["glider"][f"r[{i}]"] for i in (1, 2)]), "m",
                     lambda: SYSTEMS["EGliderHover"].reference(np.array([0.0, 1800.0]))[-1][0:2]),
}


def timed(call, rounds: int):
    times, out = [], None
    for _ in range(rounds):
        t0 = time.perf_counter()
        out = call()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--rounds", type=int, default=3)
    args = ap.parse_args()
    build_all(log=lambda *_: None)
    ssp = {p.stem: p for p in build_systems(ROOT, log=lambda *_: None)}
    print(f"{'system':<20} {'zoh':>10} {'extrap.':>10} {'ME 1e-6':>10} {'ME 1e-10':>10}   wall zoh / ME 1e-10")
    ratios = {}
    for name, (stop, step, sets, measure, unit, reference) in CASES.items():
        ref = reference()

        def run(**kw):
            return run_system(ssp[name], stop=stop, step=step, overrides=sets, progress=False, **kw)
        wall_zoh, zoh = timed(lambda: run(), args.rounds)
        extrap = run(coupling="extrapolate")
        me6 = run(algorithm="model-exchange", rtol=1e-6)
        wall_me, me10 = timed(lambda: run(algorithm="model-exchange", rtol=1e-10), args.rounds)
        err = [float(np.abs(measure(r) - ref).max()) for r in (zoh, extrap, me6, me10)]
        ratios[name] = (wall_me / wall_zoh, err[3])
        print(f"{name:<20} " + " ".join(f"{e:10.2e}" for e in err) + f" {unit:<2} {wall_zoh:6.3f} s / {wall_me:6.3f} s"
              f" = {wall_me / wall_zoh:4.2f}x")
    # ChargingTransient: the potential at 5-30 ms (its communication step 1 ms: no coupling error, a constant
    # environment; the error is each integrator's)
    ref = SYSTEMS["ChargingTransient"].reference(CHARGING_TIMES)
    ct = ssp["ChargingTransient"]
    err = [float(np.abs(charging(ct, step=2.5e-4, **kw) - ref).max())
           for kw in ({}, {"coupling": "extrapolate"}, {"algorithm": "model-exchange", "rtol": 1e-6},
                      {"algorithm": "model-exchange", "rtol": 1e-10})]
    print(f"{'ChargingTransient':<20} " + " ".join(f"{e:10.2e}" for e in err) + " V  (recorded at 0.25 ms)")
    r, e = ratios["PeriodicInPlane"]
    print(f"\ntarget PeriodicInPlane period, ME rtol 1e-10: {e:.2e} m (<= 1e-3 m), wall {r:.2f}x zoh at 60 s (<= 3x)")
    r, e = ratios["TwoCraftTether"]
    print(f"target TwoCraftTether day, ME rtol 1e-10: {e:.2e} m (<= 1e-4 m), wall {r:.2f}x zoh at 10 s (<= 5x)")


if __name__ == "__main__":
    main()
