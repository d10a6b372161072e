"""Every reader of outside bytes fuzzed with libFuzzer under AddressSanitizer and UBSan, for a bounded time.

The targets and their seeds: tests/fuzz_targets.py. Each target runs for COULOMBFMU_FUZZ_SECONDS (default
10 s) per ``./run test``; longer campaigns: ``tools/fuzz.py --seconds 600``. A crash, a sanitizer report,
a leak or an input that runs over 10 s fails the test, and the input it names (printed) belongs in
tests/fuzz/regressions/<target>/, where every later run replays it first. Without clang the module skips.
"""
from __future__ import annotations

import os

import pytest

import fuzz_targets
from coulombfmu.cosim.fmu import LoadedFmu
from test_native_fmus import CASES, NAMES, fly

CC = fuzz_targets.clang()
pytestmark = pytest.mark.skipif(CC is None, reason="needs clang with libFuzzer (Debian: apt-get install clang)")
SECONDS = float(os.environ.get("COULOMBFMU_FUZZ_SECONDS", "10"))


@pytest.fixture(scope="module")
def readers(tmp_path_factory):
    return {t.name: t for t in fuzz_targets.build_readers(CC, tmp_path_factory.mktemp("fuzz_readers"))}


def serialized_states(path, name: str) -> list[bytes]:
    """States of CASES[name] flown: just initialized, and after four steps."""
    params, inputs, h, _ = CASES[name]
    fmu = LoadedFmu(path, "seed")
    try:
        fmu.initialize(params)
        blobs = []
        for k in range(2):
            state = fmu.slave.getFMUstate()
            blobs.append(bytes(fmu.slave.serializeFMUstate(state)))
            fmu.slave.freeFMUstate(state)
            fly(fmu, inputs, h, range(4 * k, 4 * k + 4))
        return blobs
    finally:
        fmu.close()


def check(run: fuzz_targets.Run) -> None:
    print(f"fuzz {run.target}: {run.executions} executions in {run.seconds:g} s, {run.new_units} new corpus units")
    assert run.returncode == 0, f"{run.target} found a crash, a hang or a leak:\n{run.output}"
    assert run.executions > 0, run.output


@pytest.mark.parametrize("name", list(fuzz_targets.READERS))
def test_reader_survives_fuzzing(readers, tmp_path, name):
    check(fuzz_targets.run(readers[name], SECONDS, tmp_path))


@pytest.mark.parametrize("name", NAMES)
def test_fmu_state_deserialization_survives_fuzzing(fmu_paths, tmp_path, name):
    seeds = serialized_states(fmu_paths[name], name)
    target = fuzz_targets.build_state(CC, fmu_paths[name], seeds, tmp_path / "build")
    check(fuzz_targets.run(target, SECONDS, tmp_path))


def test_a_system_fmu_s_state_deserialization_survives_fuzzing(fmu_paths, tmp_path):
    """TwoCraftTether's system FMU: the container's reader of its nine components' states (counts, lengths)
    and each component's own checks behind it. Seeds: the state after initialization and after 3 steps."""
    from coulombfmu.packaging.system_fmu import build_system_fmus
    from coulombfmu.packaging.systems import build_systems
    build_systems(fuzz_targets.ROOT, log=lambda *_: None)
    fmu_path = {p.stem: p for p in build_system_fmus(fuzz_targets.ROOT, log=lambda *_: None)}["TwoCraftTether"]
    fmu = LoadedFmu(fmu_path, "seed")
    try:
        fmu.initialize({})
        seeds = []
        for k in range(2):
            state = fmu.slave.getFMUstate()
            seeds.append(bytes(fmu.slave.serializeFMUstate(state)))
            fmu.slave.freeFMUstate(state)
            for j in range(3):
                fmu.step(10.0 * (3 * k + j), 10.0)
    finally:
        fmu.close()
    target = fuzz_targets.build_state(CC, fmu_path, seeds, tmp_path / "build")
    check(fuzz_targets.run(target, SECONDS, tmp_path))
