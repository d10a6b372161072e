"""Instances of every native FMU stepped concurrently under ThreadSanitizer.

libcosim and OMSimulator (``--numProcs``) step the instances of a system in parallel threads: nothing in
an FMU may be shared between its instances (no static buffers, no global caches, no locale switching).
Every FMU is built again with ``-fsanitize=thread``; tests/native_host/threads_host.c (built with it too)
runs the case of test_native_host on one instance alone, then on THREADS instances at once, ROUNDS times,
each with an FMU-state round trip half-way, and compares every output of every step bit for bit.
ThreadSanitizer must report nothing (a report exits the host with 66).
"""
from __future__ import annotations

import os
import subprocess
from pathlib import Path

import pytest
from fmpy import read_model_description

import c_host
from coulombfmu.packaging import native
from test_native_host import CASES
from test_sanitizers import build_native_fmus_with

ROOT = Path(__file__).resolve().parents[1]
HOST = ROOT / "tests" / "native_host" / "threads_host.c"
TSAN = ["-fsanitize=thread", "-g"]
THREADS, ROUNDS = 4, 3


def _has_tsan() -> bool:
    try:
        cc = native.compiler()
    except native.CompilerMissing:
        return False
    res = subprocess.run([*cc, "-print-file-name=libtsan.so"], capture_output=True, text=True)
    return res.returncode == 0 and os.path.isabs(res.stdout.strip()) and Path(res.stdout.strip()).exists()


pytestmark = pytest.mark.skipif(not _has_tsan(), reason="the C compiler has no ThreadSanitizer runtime")


@pytest.fixture(scope="module")
def tsan_fmus(tmp_path_factory) -> Path:
    return build_native_fmus_with(tmp_path_factory.mktemp("tsan"), TSAN)


@pytest.fixture(scope="module")
def host(tmp_path_factory) -> Path:
    exe = tmp_path_factory.mktemp("tsan_host") / "threads_host"
    subprocess.run([*native.compiler(), "-Wall", "-Wextra", "-Werror", *TSAN, "-O1", "-pthread", "-o", str(exe), str(HOST),
                    "-ldl"], check=True, capture_output=True, text=True)
    return exe


@pytest.mark.parametrize("name", sorted(CASES))
def test_instances_stepped_in_parallel_threads_race_on_nothing_and_agree_bit_for_bit(tsan_fmus, host, name, tmp_path):
    values, h, steps = CASES[name]
    fmu = tsan_fmus / f"{name}.fmu"
    md = read_model_description(str(fmu))
    folder = c_host.unzip(fmu, tmp_path)
    library = folder / "binaries" / "linux64" / f"{md.coSimulation.modelIdentifier}.so"
    outputs = [str(v.valueReference) for v in md.modelVariables if v.causality == "output" and v.type == "Real"]
    env = {**os.environ, "TSAN_OPTIONS": "halt_on_error=1 exitcode=66 second_deadlock_stack=1"}
    res = subprocess.run([str(host), str(library), (folder / "resources").as_uri(), md.guid, str(max(steps, 4)),
                          c_host.real_argument(h), c_host.set_argument(md, values), ",".join(outputs),
                          str(THREADS), str(ROUNDS)], capture_output=True, text=True, timeout=600, env=env)
    assert "ThreadSanitizer" not in res.stderr, res.stderr[-6000:]
    assert res.returncode == 0, res.stdout + res.stderr[-3000:]
    assert f"threads {THREADS} rounds {ROUNDS} equal" in res.stdout
