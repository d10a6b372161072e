"""Driving the project's C FMI 2.0 host (tests/native_host/fmi2_host.c) from the tests.

One helper for every place the host runs: natively (tests/test_native_host.py, tests/test_sanitizers.py)
and cross-built under wine or qemu (tests/test_platforms.py). A run is described in FMU terms (variable
names and start values); the host is given value references and every Real as its IEEE-754 bits
(``x3ff0000000000000``), so no C library's decimal conversion enters, and prints every output with its
bits, so the comparison is exact whatever the platform's printf does.
"""

from __future__ import annotations

import os
import struct
import subprocess
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

from fmpy import extract, read_model_description

from coulombfmu.cosim.fmi3 import array_elements

HERE = Path(__file__).parent
HOST_SOURCE = HERE / "native_host" / "fmi2_host.c"
HOST3_SOURCE = HERE / "native_host" / "fmi3_host.c"
SUFFIX = {"linux64": ".so", "aarch64-linux": ".so", "win64": ".dll", "darwin64": ".dylib"}
#: the FMI 3.0 platform tuple of each FMI 2.0 folder a host runs
TUPLE = {"linux64": "x86_64-linux", "aarch64-linux": "aarch64-linux", "win64": "x86_64-windows"}


def real_argument(x: float) -> str:
    return "x" + struct.pack(">d", float(x)).hex()


def real_from_bits(bits: str) -> float:
    return struct.unpack(">d", bytes.fromhex(bits))[0]


@dataclass(frozen=True)
class HostPlatform:
    """How a host binary of one platform is started and how it names this machine's files."""
    name: str                                         # the binaries/ folder whose library it loads
    launcher: tuple[str, ...] = ()                    # () natively, ("wine64",), ("qemu-aarch64", "-L", ...)
    path: Callable[[Path], str] = str                 # a file of this machine as the host sees it
    uri: Callable[[Path], str] = Path.as_uri          # a folder of this machine as a file: URI the FMU reads
    env: dict = field(default_factory=dict, hash=False)


NATIVE = HostPlatform("linux64")


@dataclass
class HostRun:
    returncode: int
    stdout: str
    stderr: str
    statuses: list[tuple[str, str]]                   # (function, status code) of every call
    reals: dict[int, float]                           # vr -> value after the last step
    again: dict[int, float]                           # vr -> value after the state round trip (--state)
    logs: list[str]                                   # "<status> <instance>: <message>"

    @property
    def finished(self) -> bool:
        return self.returncode == 0 and self.stdout.rstrip().endswith("done")

    def explain(self) -> str:
        return self.stdout[-3000:] + self.stderr[-3000:]


def parse_output(res: subprocess.CompletedProcess) -> HostRun:
    statuses, reals, again, logs = [], {}, {}, []
    for line in res.stdout.splitlines():
        word = line.split(" ", 1)[0]
        if word == "status":
            function, code = line[len("status "):].rsplit(" ", 1)
            statuses.append((function, code))
        elif word in ("real", "again"):
            _, vr, _, bits = line.split()
            (reals if word == "real" else again)[int(vr)] = real_from_bits(bits)
        elif word == "log":
            logs.append(line[4:])
    return HostRun(res.returncode, res.stdout, res.stderr, statuses, reals, again, logs)


def unzip(fmu: Path, tmp: Path) -> Path:
    folder = tmp / fmu.stem
    if not folder.exists():
        extract(str(fmu), str(folder))
    return folder


def set_argument(md, values: dict) -> str:
    variables = {v.name: v for v in md.modelVariables}
    items = []
    for name, x in values.items():
        v = variables[name]
        if v.type == "Integer":
            items.append(f"I{v.valueReference}={int(x)}")
        elif v.type == "Boolean":
            items.append(f"B{v.valueReference}={int(bool(x))}")
        else:
            items.append(f"{v.valueReference}={real_argument(x)}")
    return ",".join(items) or "-"


def element_vrs(md3) -> dict[str, int]:
    """An FMI 3.0 FMU's elements by FMI 2.0 name (r[2]) -> the value reference the host prints for them (the
    array's plus the element's row-major position: the native FMUs' FMI 2.0 value reference)."""
    first = {v.name: v.valueReference for v in md3.modelVariables}
    return {name: first[array] + k for name, (array, _, _, k, _) in array_elements(md3).items()}


def set_argument3(md3, values: dict) -> str:
    """fmi3_host.c's SET: every array a value touches, whole (the FMU's start values for the other elements)."""
    elements = array_elements(md3)
    first = {v.name: v for v in md3.modelVariables}
    arrays: dict[str, list] = {}
    for name, x in values.items():
        array, _, type3, k, starts = elements[name]
        if array not in arrays:
            arrays[array] = [type3, [float(s) if type3 == "Float64" else s for s in starts]]
        arrays[array][1][k] = x
    items = []
    for array, (type3, xs) in arrays.items():
        vr = first[array].valueReference
        if type3 == "Int32":
            items.append(f"I{vr}={int(xs[0])}")
        elif type3 == "Boolean":
            items.append(f"B{vr}={int(bool(xs[0]) and xs[0] not in ('false', '0'))}")
        else:
            items.append(f"{vr}={'/'.join(real_argument(x) for x in xs)}")
    return ",".join(items) or "-"


def run_host3(host: Path, fmu: Path, values: dict, h: float, steps: int, outputs: list[str], tmp: Path,
              platform: HostPlatform = NATIVE, state_at: int = 0, late: dict | None = None, env: dict | None = None,
              timeout: float = 900) -> tuple[HostRun, list[float | None]]:
    """fmi3_host.c on an FMI 3.0 FMU, as :func:`run_host` (names and values as FMI 2.0 scalars; every array an
    output is in read whole); the run's values keyed by the elements' value references (:func:`element_vrs`)."""
    md = read_model_description(str(fmu))
    folder = unzip(fmu, tmp)
    vrs = element_vrs(md)
    first = {v.name: v for v in md.modelVariables}
    elements = array_elements(md)
    gets = {}
    for name in outputs:
        array, dims, _, _, _ = elements[name]
        n = 1
        for d in dims:
            n *= d
        gets[first[array].valueReference] = n
    library = folder / "binaries" / TUPLE[platform.name] / f"{md.coSimulation.modelIdentifier}{SUFFIX[platform.name]}"
    resources = platform.path(folder / "resources") + ("\\" if platform.name == "win64" else "/")
    args = [platform.path(library), resources, md.instantiationToken, str(steps), real_argument(h),
            set_argument3(md, values), ",".join(f"{vr}:{n}" for vr, n in gets.items()) or "-"]
    options = (["--state", str(state_at)] if state_at else []) + (["--late", set_argument3(md, late)] if late else [])
    res = subprocess.run([*platform.launcher, platform.path(host) if platform.launcher else str(host),
                          *options, *args], capture_output=True, text=True, timeout=timeout,
                         env={**(os.environ if env is None else env), **platform.env})
    run = parse_output(res)
    return run, [run.reals.get(vrs[n]) for n in outputs]


def run_host(host: Path, fmu: Path, values: dict, h: float, steps: int, outputs: list[str], tmp: Path,
             platform: HostPlatform = NATIVE, cycles: int = 1, state_at: int = 0, late: dict | None = None,
             env: dict | None = None, timeout: float = 900,
             model_exchange: bool = False) -> tuple[HostRun, list[float | None]]:
    """Run one FMU in the host: start values set in initialization mode, `steps` steps of `h`, the Real
    outputs read after the last; returns the parsed run and the outputs' values (in the order asked).
    ``model_exchange``: the FMU's Model Exchange interface, integrated by the host (fixed-step RK4 at `h`)."""
    md = read_model_description(str(fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    folder = unzip(fmu, tmp)
    library = folder / "binaries" / platform.name / f"{md.coSimulation.modelIdentifier}{SUFFIX[platform.name]}"
    args = [platform.path(library), platform.uri(folder / "resources"), md.guid, str(steps), real_argument(h),
            set_argument(md, values), ",".join(str(vr[n]) for n in outputs) or "-"]
    options = []
    if cycles > 1:
        options += ["--cycles", str(cycles)]
    if state_at:
        options += ["--state", str(state_at)]
    if late:
        options += ["--late", set_argument(md, late)]
    if model_exchange:
        options += ["--me", str(len(md.derivatives)), str(md.numberOfEventIndicators or 0)]
    res = subprocess.run([*platform.launcher, platform.path(host) if platform.launcher else str(host),
                          *options, *args], capture_output=True, text=True, timeout=timeout,
                         env={**(os.environ if env is None else env), **platform.env})
    run = parse_output(res)
    return run, [run.reals.get(vr[n]) for n in outputs]
