"""Write ssp/<System>/SystemStructure.ssd and resources/*.ssv from coulombfmu.cosim.systems.

    .venv/bin/python tools/make_systems.py

The README.md of each system folder is kept by hand; this script only writes
the structure and parameter files (a test fails when they are stale).
"""

from __future__ import annotations

from pathlib import Path

from coulombfmu.cosim.ssd import write_ssd
from coulombfmu.cosim.systems import SYSTEMS, catalog_from_slaves
from coulombfmu.fmi.build import discover, load_slave_class

ROOT = Path(__file__).resolve().parents[1]


def generate(out_root: Path = ROOT / "ssp") -> list[Path]:
    catalog = catalog_from_slaves({s.name: load_slave_class(s) for s in discover(ROOT)})
    files = []
    for name, make in SYSTEMS.items():
        files += write_ssd(make(catalog), out_root / name)
    return files


if __name__ == "__main__":
    for f in generate():
        print(f.relative_to(ROOT) if f.is_relative_to(ROOT) else f)
