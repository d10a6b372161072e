"""Sweep wall times and the engine's cost per run, measured in one run (no timing assertion anywhere).

    .venv/bin/python tools/bench_sweep.py [--workers 2] [--big 1000] [--scaling]

Prints, on ``--workers`` worker processes (default 2, Dask's LocalCluster started by the sweep and
counted in its wall time):
- the tether-dispersion sweep as shipped (tools/sweeps/tether_dispersion.toml: 40 six-hour
  TwoCraftTether runs, its outputs);
- ``--big`` one-hour TwoCraftTether runs with the same spec's outputs (default 1000);
- the engine's cost per run: the worker time a run costs besides its own simulation, from the sweep of
  near-empty runs (ChargingTransient for 3 ms): (workers x wall - sum of the runs' own wall times) / runs,
  the cluster's start-up included and, separately, without it (the marginal cost of 800 more runs).
``--scaling`` also times 8 one-hour runs on 1 and on 2 workers.
"""

from __future__ import annotations

import argparse
import re
import tempfile
import time
from pathlib import Path

from coulombfmu.packaging.fmus import build_all
from coulombfmu.packaging.systems import build_systems
from coulombfmu.sweep import load
from coulombfmu.sweep.engine import run_sweep
from coulombfmu.sweep.spec import parse_spec

ROOT = Path(__file__).resolve().parents[1]
DISPERSION = ROOT / "tools" / "sweeps" / "tether_dispersion.toml"


def variant(folder: Path, name: str, runs: int | None = None, stop: float | None = None, system: Path | None = None,
            text: str | None = None) -> Path:
    """A copy of the dispersion spec with other runs / stop / system (or the given text)."""
    spec = text if text is not None else DISPERSION.read_text()
    if runs is not None:
        spec = re.sub(r"(?m)^runs = .*$", f"runs = {runs}", spec)
    if stop is not None:
        spec = re.sub(r"(?m)^stop = .*$", f"stop = {stop}", spec)
    spec = re.sub(r'(?m)^system = .*$', f'system = "{system or ROOT / "build" / "ssp" / "TwoCraftTether.ssp"}"', spec)
    f = folder / f"{name}.toml"
    f.write_text(spec)
    return f


def timed(spec_path: Path, out: Path, workers: int) -> tuple[float, float, int]:
    """(sweep wall [s], sum of the runs' own wall times [s], runs)."""
    spec = parse_spec(spec_path)
    t0 = time.perf_counter()
    res = run_sweep(spec, out, workers=workers, log=lambda *_: None)
    wall = time.perf_counter() - t0
    if res.failed:
        raise SystemExit(f"{spec_path.name}: {res.failed} runs failed")
    return wall, sum(load(out).column("wall_s").to_pylist()), res.total


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--big", type=int, default=1000)
    ap.add_argument("--scaling", action="store_true")
    args = ap.parse_args()
    build_all(ROOT, log=lambda *_: None)
    ssp = {p.stem: p for p in build_systems(ROOT, log=lambda *_: None)}
    w = args.workers
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        wall, runs_s, n = timed(variant(tmp, "dispersion"), tmp / "d", w)
        print(f"tether dispersion ({n} six-hour TwoCraftTether runs) on {w} workers: {wall:.2f} s "
              f"({runs_s / n * 1e3:.0f} ms per run inside the runs)")
        wall, runs_s, n = timed(variant(tmp, "big", runs=args.big, stop=3600.0), tmp / "b", w)
        print(f"{n} one-hour TwoCraftTether runs (the dispersion spec's outputs) on {w} workers: {wall:.2f} s "
              f"({runs_s / n * 1e3:.1f} ms per run inside the runs)")
        empty = ('system = "x"\nstop = 0.003\nruns = 400\nseed = 1\n[vary]\n"chg.P_max" = {uniform = [0.1, 0.3]}\n'
                 '[outputs]\nfinal = ["chg.V"]\n')
        wall, runs_s, n = timed(variant(tmp, "empty", system=ssp["ChargingTransient"], text=empty), tmp / "e", w)
        print(f"engine cost per run: {(w * wall - runs_s) / n * 1e3:.1f} ms of worker time besides the simulation "
              f"({n} near-empty ChargingTransient runs on {w} workers in {wall:.2f} s, the cluster's start-up "
              "included)")
        # without the start-up (the cluster, the first extraction of the system per worker): the marginal
        # cost of 800 more runs, from a sweep of 1200 beside the one of 400
        more = empty.replace("runs = 400", "runs = 1200")
        wall3, runs_s3, n3 = timed(variant(tmp, "empty3", system=ssp["ChargingTransient"], text=more), tmp / "e3", w)
        marginal = (w * (wall3 - wall) - (runs_s3 - runs_s)) / (n3 - n)
        print(f"engine cost per run without the start-up: {marginal * 1e3:.1f} ms ({n3} runs in {wall3:.2f} s "
              f"against {n} in {wall:.2f} s)")
        if args.scaling:
            spec = variant(tmp, "scale", runs=8, stop=3600.0)
            w1, _, _ = timed(spec, tmp / "s1", 1)
            w2, _, _ = timed(spec, tmp / "s2", 2)
            print(f"8 one-hour runs: 1 worker {w1:.2f} s, 2 workers {w2:.2f} s, speed-up {w1 / w2:.2f}x")


if __name__ == "__main__":
    main()
