"""Benchmark (not a test): the co-simulation master on TwoCraftTether, one simulated day.

For communication steps of 1 s, 10 s and 60 s prints, from one run each: wall time of the
stepping loop, time inside FMU calls, the master's own overhead as a fraction of wall time
(recording included), MCAP bytes per step, and the final position error against the
monolithic reference (coulombfmu.cosim.systems.two_craft_tether.reference, rtol 1e-12).

    .venv/bin/python tools/bench_cosim.py [--steps 1 10 60] [--stop 86400] [--coupling zoh extrapolate]
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

import numpy as np

from coulombfmu.cosim.systems import two_craft_tether
from coulombfmu.cosim.master import run_system
from coulombfmu.packaging.fmus import build_all
from coulombfmu.packaging.systems import build_systems

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=float, nargs="*", default=[1.0, 10.0, 60.0])
    ap.add_argument("--stop", type=float, default=86400.0)
    ap.add_argument("--coupling", nargs="*", default=["zoh"], choices=["zoh", "extrapolate"])
    args = ap.parse_args()
    build_all(ROOT, log=lambda *_: None)
    ssp = {p.stem: p for p in build_systems(ROOT, log=lambda *_: None)}["TwoCraftTether"]
    ref = two_craft_tether.reference(args.stop)
    ref_r = np.concatenate((ref[0:3], ref[6:9]))
    print(f"TwoCraftTether, {args.stop:g} s simulated, Gauss-Seidel, every step recorded to MCAP")
    print(f"{'coupling':>11} {'step':>6} {'steps':>7} {'wall':>9} {'in FMUs':>9} {'overhead':>9} {'MCAP B/step':>12} "
          f"{'error vs reference':>19}")
    with tempfile.TemporaryDirectory() as tmp:
        for coupling, h in [(c, h) for c in args.coupling for h in args.steps]:
            out = Path(tmp) / f"h{h:g}.mcap"
            res = run_system(ssp, stop=args.stop, step=h, out=out, progress=False, coupling=coupling)
            r = np.concatenate([[res.final[f"craft{k}"][f"r[{i}]"] for i in (1, 2, 3)] for k in (1, 2)])
            err = float(np.linalg.norm(r - ref_r))
            overhead = 1.0 - res.fmu_time / res.wall_time
            print(f"{coupling:>11} {h:>5g}s {res.steps:>7d} {res.wall_time:>8.1f}s {res.fmu_time:>8.1f}s {100 * overhead:>8.1f}% "
                  f"{out.stat().st_size / res.steps:>12.0f} {err:>17.3e} m")


if __name__ == "__main__":
    main()
