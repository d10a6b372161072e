"""Sweep scaling and engine overhead, measured in one run (no timing assertion anywhere).

    .venv/bin/python tools/bench_sweep.py [--runs 4] [--stop 3600]

Prints the wall time of the same TwoCraftTether sweep (``--runs`` one-hour runs) on 1 and on 2
worker processes and their ratio, and the engine's overhead per run: the sweep's wall time over
the sum of the runs' own wall times, both for a sweep of near-empty runs (ChargingTransient, 3 ms).
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from coulombfmu.packaging.fmus import build_all
from coulombfmu.packaging.systems import build_systems
from coulombfmu.sweep import load
from coulombfmu.sweep.engine import run_sweep
from coulombfmu.sweep.spec import parse_spec

ROOT = Path(__file__).resolve().parents[1]


def spec_file(folder: Path, system: Path, runs: int, stop: float) -> Path:
    f = folder / "spec.toml"
    f.write_text(f'system = "{system}"\nstop = {stop}\nruns = {runs}\nseed = 1\n[vary]\n'
                 '"craft2.r0[1]" = {normal = [12.6, 0.05]}\n[outputs]\nfinal = ["craft2.r[1]"]\n'
                 if "Tether" in system.name else
                 f'system = "{system}"\nstop = {stop}\nruns = {runs}\nseed = 1\n[vary]\n'
                 '"chg.P_max" = {uniform = [0.1, 0.3]}\n[outputs]\nfinal = ["chg.V"]\n')
    return f


def timed(spec, out: Path, workers: int) -> tuple[float, float]:
    t0 = time.perf_counter()
    run_sweep(spec, out, workers=workers, log=lambda *_: None)
    wall = time.perf_counter() - t0
    runs = sum(load(out).column("wall_s").to_pylist())
    return wall, runs


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--runs", type=int, default=4)
    ap.add_argument("--stop", type=float, default=3600.0)
    args = ap.parse_args()
    build_all(ROOT, log=lambda *_: None)
    ssp = {p.stem: p for p in build_systems(ROOT, log=lambda *_: None)}
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        spec = parse_spec(spec_file(tmp, ssp["TwoCraftTether"], args.runs, args.stop))
        w1, r1 = timed(spec, tmp / "w1", 1)
        w2, r2 = timed(spec, tmp / "w2", 2)
        print(f"TwoCraftTether, {args.runs} runs of {args.stop:g} s: 1 worker {w1:.1f} s, 2 workers {w2:.1f} s, "
              f"speed-up {w1 / w2:.2f}x (runs alone: {r1:.1f} s and {r2:.1f} s of worker time)")
        empty = parse_spec(spec_file(tmp, ssp["ChargingTransient"], 40, 0.003))
        w, r = timed(empty, tmp / "e", 2)
        print(f"engine overhead: 40 near-empty runs on 2 workers in {w:.2f} s wall, {r:.2f} s inside the runs: "
              f"{(w - r / 2) / 40 * 1e3:.0f} ms per run (cluster start-up included)")


if __name__ == "__main__":
    main()
