"""Shared fixtures: the built FMUs, loaded through FMPy exactly as a user would."""

from __future__ import annotations

from pathlib import Path

import pytest

from coulombfmu.packaging.fmus import build_all
from coulombfmu.cosim.fmu import LoadedFmu

ROOT = Path(__file__).resolve().parents[1]
FMU_DIR = ROOT / "build" / "fmus"


@pytest.fixture(scope="session")
def fmu_paths() -> dict[str, Path]:
    """Build (incrementally: a no-op after `./run test`'s build) and return {name: path}."""
    paths = build_all(ROOT, log=lambda *_: None)
    return {p.stem: p for p in paths}


@pytest.fixture
def load(fmu_paths):
    """Factory: load(name, instance_name) -> LoadedFmu; every instance is closed afterwards."""
    opened: list[LoadedFmu] = []

    def _load(name: str, instance: str = "instance") -> LoadedFmu:
        fmu = LoadedFmu(fmu_paths[name], instance)
        opened.append(fmu)
        return fmu

    yield _load
    for fmu in opened:
        try:
            fmu.close()
        except Exception:
            pass  # an instance that failed fatally cannot be terminated cleanly
