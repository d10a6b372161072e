"""The FMUs in a host that is not a Python program (README "Using a built FMU in another tool").

tests/native_host/fmi2_host.c is a minimal C FMI 2.0 master. With only libpython
preloaded (what the README tells users of C/C++ masters to do), every FMU must
run the same calling sequence to the same numbers as under FMPy in this
process: same code, same inputs, so the outputs must agree bit for bit. A bad
parameter must come back as fmi2Fatal with the usual message, and the host
must exit normally afterwards without having freed the instance.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import sysconfig
from pathlib import Path

import pytest
from fmpy import extract, read_model_description

from coulombfmu.cosim.fmu import LoadedFmu

HERE = Path(__file__).parent
CC = shutil.which("cc") or shutil.which("gcc")
LIBPYTHON = Path(sysconfig.get_config_var("LIBDIR") or "") / (sysconfig.get_config_var("INSTSONAME") or "")

pytestmark = pytest.mark.skipif(CC is None or not LIBPYTHON.is_file(),
                                reason="needs a C compiler and a shared libpython")

# Per FMU: start values that make the outputs non-trivial, the step size and the number of steps.
CASES = {
    "FieldForce": ({"E[1]": 0.003, "G_e[1,1]": 2e-5, "G_e[2,2]": -1e-5, "G_e[3,3]": -1e-5, "V": -2000.0,
                    "q[1]": 0.9, "q[4]": 0.3}, 1.0, 3),
    "AirlessBody": ({"r[1]": -1300.0, "r[2]": 500.0, "orbit_eccentricity": 0.1}, 3600.0, 3),
    "OrbitalPropagator": ({"model": 2, "r0[1]": 100.0, "r0[2]": -40.0, "v0[2]": -0.02, "F[1]": 1e-3}, 10.0, 5),
    "Attitude": ({"omega0[1]": 0.01, "omega0[3]": 0.002, "J[1,1]": 100.0, "J[1,2]": 3.0, "J[2,1]": 3.0,
                  "L[2]": 1e-4}, 10.0, 5),
    "ElectrostaticForce": ({"body[2].r[1]": 15.0, "body[2].r[2]": 2.0, "body[1].V": 2e4, "body[2].V": -5e3}, 10.0, 2),
    "PlasmaEnvironment": ({"Kp": 4.0}, 60.0, 5),
    "PlasmaCharging": ({"V_cmd": 1e4}, 1.0, 5),
    "ChargeController": ({"law": 1, "V_const[1]": 1e4, "V_const[2]": -5e3, "body[2].r[1]": 12.0}, 10.0, 3),
    "EGliderController": ({"target[1]": 100.0, "s[1]": 103.0, "s[2]": 18.0, "E[1]": 2.0, "E[2]": 0.5,
                           "G[1,1]": -0.02, "G[2,2]": 0.01}, 5.0, 3),
}


@pytest.fixture(scope="module")
def host(tmp_path_factory) -> Path:
    exe = tmp_path_factory.mktemp("native") / "fmi2_host"
    subprocess.run([CC, "-O1", "-Wall", "-o", str(exe), str(HERE / "native_host" / "fmi2_host.c"), "-ldl"],
                   check=True, capture_output=True, text=True)
    return exe


def run_native(host: Path, fmu: Path, values: dict, h: float, steps: int, outputs: list[str], tmp: Path):
    md = read_model_description(str(fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    types = {v.name: v.type for v in md.modelVariables}
    unzipped = tmp / fmu.stem
    extract(str(fmu), str(unzipped))
    library = unzipped / "binaries" / "linux64" / f"{md.coSimulation.modelIdentifier}.so"
    sets = ",".join(f"I{vr[n]}={int(x)}" if types[n] == "Integer" else f"{vr[n]}={float(x)!r}"
                    for n, x in values.items()) or "-"
    gets = ",".join(str(vr[n]) for n in outputs) or "-"
    env = {k: v for k, v in os.environ.items() if not k.startswith("PYTHON")}
    env.update(LD_PRELOAD=str(LIBPYTHON), PYTHONHOME=sys.base_prefix,
               PYTHONPATH=os.pathsep.join(sysconfig.get_paths()[k] for k in ("purelib", "platlib")))
    res = subprocess.run([str(host), str(library), unzipped.joinpath("resources").as_uri(), md.guid,
                          str(steps), repr(h), sets, gets], capture_output=True, text=True, env=env, timeout=300)
    statuses = [tuple(line.split()[1:]) for line in res.stdout.splitlines() if line.startswith("status ")]
    got = {int(line.split()[1]): float(line.split()[2]) for line in res.stdout.splitlines() if line.startswith("real ")}
    return res, statuses, [got.get(vr[n]) for n in outputs]


@pytest.mark.parametrize("name", sorted(CASES))
def test_native_host_reproduces_fmpy_bit_for_bit(host, fmu_paths, name, tmp_path):
    values, h, steps = CASES[name]
    fmu_path = fmu_paths[name]
    reference = LoadedFmu(fmu_path, "native")
    try:
        outputs = [v.name for v in reference.md.modelVariables if v.causality == "output" and v.type == "Real"]
        reference.initialize(values)
        for k in range(steps):
            reference.step(k * h, h)
        expected = reference.get(outputs)
    finally:
        reference.close()
    res, statuses, got = run_native(host, fmu_path, values, h, steps, outputs, tmp_path)
    assert res.returncode == 0 and res.stdout.rstrip().endswith("done"), res.stdout[-2000:] + res.stderr[-2000:]
    assert all(code == "0" for _, code in statuses), statuses
    assert got == list(expected)
    assert any(x != 0.0 for x in got), "a case with all-zero outputs proves little"


def test_native_host_gets_fatal_with_the_message_and_exits_normally(host, fmu_paths, tmp_path):
    res, statuses, _ = run_native(host, fmu_paths["PlasmaCharging"], {"radius": 0.0}, 1.0, 1, [], tmp_path)
    assert statuses[-1] == ("fmi2ExitInitializationMode", "4"), statuses
    assert "radius = 0.0 m is invalid: valid range is (0, inf)" in res.stdout
    assert res.returncode == 0, res.stdout[-2000:] + res.stderr[-2000:]
