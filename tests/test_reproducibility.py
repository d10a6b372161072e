"""The guard against CPU-dependent results: the generated files and the numeric tests again, under other
floating-point kernels of this machine (tests/kernel_guard.py: another OpenBLAS kernel, numpy without its
dispatched SIMD loops, glibc's libm without its FMA variants).

A committed file that comes out differently there would come out differently on a user's CPU, and a test
that fails there would fail on a user's first ``./run test``; both fail here instead.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

import kernel_guard

ROOT = Path(__file__).resolve().parents[1]
INNER = "COULOMBFMU_KERNEL_GUARD"     # set in the inner runs: the guard does not run itself again

#: the numeric tests run a second time: everything that compares computed numbers with a closed form, a
#: reference integration, a committed table or another implementation (the slow system convergence runs
#: and the Modelica, libcosim and CLI tests, whose numbers these cover, are left to the first run)
GUARDED = ["test_formations.py", "test_cw.py", "test_kepler.py", "test_integrators.py", "test_relative_motion.py",
           "test_rigid_body.py", "test_electrostatics.py", "test_plasma.py", "test_spherical_harmonics.py",
           "test_field_grid.py", "test_field_force.py", "test_orbital_propagator_fmu.py", "test_attitude_fmu.py",
           "test_electrostatic_force_fmu.py", "test_plasma_fmus.py", "test_charge_controller_fmu.py",
           "test_eglider_controller_fmu.py", "test_airless_body_fmu.py", "test_field_force_fmu.py", "test_systems.py"]

GENERATE = r"""
import hashlib, json, sys, tempfile
from pathlib import Path
from coulombfmu.packaging.systems import generate_systems
from coulombfmu.packaging.modelica import BODY_MODELS_FILE, body_models_package
from coulombfmu.packaging.docs_update import update_docs
root = Path(sys.argv[1])
differs = []
with tempfile.TemporaryDirectory() as tmp:
    for f in generate_systems(root, Path(tmp)):
        rel = f.relative_to(tmp)
        committed = root / "ssp" / rel
        if not committed.is_file() or committed.read_bytes() != f.read_bytes():
            differs.append(f"ssp/{rel}")
if BODY_MODELS_FILE.read_text() != body_models_package():
    differs.append(str(BODY_MODELS_FILE.relative_to(root)))
differs += [str(p.relative_to(root)) for p in update_docs(root, check=True)]
print(json.dumps(differs))
"""


def guard_environment() -> dict[str, str]:
    why = kernel_guard.applies()
    if why:
        pytest.skip(f"the kernel guard does not apply here: {why}")
    if os.environ.get(INNER):
        pytest.skip("this is the guard's own inner run")
    return {**os.environ, **kernel_guard.other_kernel_environment(), INNER: "1"}


def test_generated_files_are_the_same_under_other_floating_point_kernels():
    env = guard_environment()
    res = subprocess.run([sys.executable, "-c", GENERATE, str(ROOT)], capture_output=True, text=True, env=env,
                         cwd=ROOT, timeout=900)
    assert res.returncode == 0, res.stderr[-3000:]
    differs = json.loads(res.stdout.strip().splitlines()[-1])
    assert differs == [], (f"generated under {kernel_guard.other_kernel_environment()} these files differ from "
                           f"the committed ones, so they depend on the CPU: {differs}")


def test_the_numeric_tests_pass_under_other_floating_point_kernels():
    env = guard_environment()
    res = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-x",
                          *[str(ROOT / "tests" / t) for t in GUARDED]],
                         capture_output=True, text=True, env=env, cwd=ROOT, timeout=3600)
    assert res.returncode == 0, (f"under {kernel_guard.other_kernel_environment()}:\n" + res.stdout[-6000:]
                                 + res.stderr[-2000:])
