"""Memory per FMU instantiate/free cycle through FMPy (issue 11's open item), from one run.

    .venv/bin/python tools/bench_memory.py [--cycles 500] [--fmu PlasmaEnvironment]

Prints the resident-set growth per cycle after a warm-up of 100 cycles, and how many slave classes
of that FMU are alive afterwards (pythonfmu 0.7.0 re-executes the slave module at every
instantiation and its native side keeps each class it made).
"""

from __future__ import annotations

import argparse
import gc
from pathlib import Path

from coulombfmu.cosim.fmu import LoadedFmu
from coulombfmu.packaging.fmus import build_all

ROOT = Path(__file__).resolve().parents[1]


def rss_mb() -> float:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * 4096 / 1e6


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--cycles", type=int, default=500)
    ap.add_argument("--fmu", default="PlasmaEnvironment")
    args = ap.parse_args()
    path = {p.stem: p for p in build_all(ROOT, log=lambda *_: None)}[args.fmu]
    def cycle(i):
        f = LoadedFmu(path, f"m{i}")
        f.initialize()
        f.step(0.0, 1.0)
        f.close()
    for i in range(100):
        cycle(i)
    gc.collect()
    before = rss_mb()
    for i in range(args.cycles):
        cycle(100 + i)
    gc.collect()
    after = rss_mb()
    alive = sum(1 for o in gc.get_objects() if isinstance(o, type) and o.__name__ == args.fmu)
    print(f"{args.fmu}: {args.cycles} instantiate/free cycles: {before:.1f} -> {after:.1f} MB, "
          f"{(after - before) * 1e3 / args.cycles:.1f} kB per cycle; {alive} slave classes alive")


if __name__ == "__main__":
    main()
