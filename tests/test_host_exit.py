"""The host survives its own exit after an FMU failed (pythonfmu 0.7.0 wrapper bug).

CI once saw ``coulombfmu run ... --set chg.radius=0`` report the fmi2Fatal
correctly and then die with SIGABRT ("corrupted double-linked list") at exit:
the wrapper's ELF destructor released a ``shared_ptr`` the C++ static
destructors had already destroyed. coulombfmu.fmi.exit_guard releases it from
Python's exit handlers instead. Whether the stale release crashes depends on
the state of malloc, so the first test checks the mechanism deterministically
and the second checks the whole process with valgrind where it is installed.
"""

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from coulombfmu.packaging.systems import build_systems

HERE = Path(__file__).parent
ROOT = HERE.parent


def test_exit_handlers_release_the_wrapper_state(python_fmu_paths):
    res = subprocess.run([sys.executable, str(HERE / "host_exit_probe.py"), str(python_fmu_paths["PlasmaCharging"]),
                          "radius", "0"], capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    probe = json.loads(res.stdout.strip().splitlines()[-1])
    assert probe["fatal"]
    assert all(probe["before"]), probe   # the wrapper holds its PyState while the process runs ...
    assert probe["after"] == [0, 0], probe   # ... and nothing is left for its late destructor


@pytest.mark.skipif(shutil.which("valgrind") is None, reason="valgrind is not installed")
def test_no_invalid_memory_access_in_the_wrapper_at_exit(fmu_paths, tmp_path):
    """Whole process under memcheck: the CLI run that crashed in CI, errors in FMU libraries only.

    (ld.so's SSE strncmp over rpath strings is a known memcheck false positive and is not counted.)
    """
    ssp = {p.stem: p for p in build_systems(ROOT, log=lambda *_: None)}["ChargingTransient"]
    exe = Path(sys.executable).parent / "coulombfmu"
    res = subprocess.run(["valgrind", "--num-callers=4", str(exe), "run", str(ssp), "--set", "chg.radius=0"],
                         capture_output=True, text=True, timeout=900, env={**os.environ, "PYTHONMALLOC": "malloc"})
    assert res.returncode == 1 and "radius = 0.0 m is invalid" in res.stderr
    reports = res.stderr.split("==\n")
    in_fmus = [r for r in reports if "Invalid" in r and "binaries/linux64" in r]
    assert not in_fmus, in_fmus[0]
