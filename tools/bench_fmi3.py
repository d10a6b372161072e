"""Benchmark (not a test): the FMI 3.0 flavor against the FMI 2.0 flavor of the same native FMU, through FMPy.

1. One communication step as a master makes it -- set the Real inputs, fmi*DoStep, get the Real outputs -- with
   the value-reference and value arrays prepared once (ctypes arrays, FMPy's fmi2SetReal / fmi3SetFloat64 ...
   wrappers), per FMU: microseconds per step in FMI 2.0 and FMI 3.0 and their ratio.
2. ElectrostaticForce with 8 bodies: its 66 Real inputs set and 80 Real outputs read, 146 scalars through
   FMPy's FMI 2.0 setReal/getReal against the same values as 58 FMI 3.0 variables (arrays) through
   setFloat64/getFloat64: one FMPy call per variable (a tool that wires signals one at a time), one FMPy call
   for all (lists in and out, as a user writes them), and one call for all with prepared ctypes arrays.

3. The ctypes floor: a C function that does nothing, with each standard's signature, called as FMPy declares
   it -- what the standards' argument lists cost before any FMU code runs.
4. This project's master on every system, SSP 1.0 with the FMI 2.0 FMUs against SSP 2.0 with the FMI 3.0 FMUs:
   microseconds per Gauss-Seidel step (its prepared calls: the FMUs' own functions, no FMPy wrapper).

All figures from one run, both flavors interleaved in the same process; ratios > 1 mean FMI 3.0 is faster.

    .venv/bin/python tools/bench_fmi3.py [--repeat 20000]
"""

from __future__ import annotations

import argparse
import ctypes
import tempfile
import time
from pathlib import Path

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave, fmi2Real, fmi2ValueReference
from fmpy.fmi3 import FMU3Slave, fmi3Boolean, fmi3Float64, fmi3ValueReference

from coulombfmu.packaging.fmus import build_all

ROOT = Path(__file__).resolve().parents[1]
NAMES = ["AirlessBody", "Attitude", "ChargeController", "EGliderController", "ElectrostaticForce", "FieldForce",
         "OrbitalPropagator", "PlasmaCharging", "PlasmaEnvironment"]


def open_fmu(path: Path, tmp: Path, parameters: dict[str, int] | None = None):
    md = read_model_description(str(path))
    d = tmp / f"{path.parent.name}-{path.stem}"
    extract(str(path), str(d))
    three = md.fmiVersion.startswith("3")
    cls = FMU3Slave if three else FMU2Slave
    kw = {"guid": md.instantiationToken if three else md.guid}
    fmu = cls(unzipDirectory=str(d), modelIdentifier=md.coSimulation.modelIdentifier, instanceName="bench", **kw)
    fmu.instantiate(logMessage=lambda *a: None) if three else fmu.instantiate()
    if three:
        fmu.enterInitializationMode(startTime=0.0)
    else:
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
    for name, value in (parameters or {}).items():
        v = next(v for v in md.modelVariables if v.name == name)
        (fmu.setInt32 if three else fmu.setInteger)([v.valueReference], [value])
    fmu.exitInitializationMode()
    return md, fmu, three


def reals(md, causality: str) -> list:
    return [v for v in md.modelVariables if v.causality == causality and v.type in ("Real", "Float64")]


def size(v) -> int:
    n = 1
    for d in getattr(v, "dimensions", []) or []:
        n *= int(d.start)
    return n


def step_loop(md, fmu, three: bool, n: int, h: float, start: int) -> float:
    """Seconds per step: set inputs, step, get outputs, the arrays prepared once; steps start .. start + n."""
    ins, outs = reals(md, "input"), reals(md, "output")
    n_in, n_out = sum(map(size, ins)), sum(map(size, outs))
    if three:
        vr_in = (fmi3ValueReference * len(ins))(*[v.valueReference for v in ins])
        vr_out = (fmi3ValueReference * len(outs))(*[v.valueReference for v in outs])
        u, y = (fmi3Float64 * max(n_in, 1))(), (fmi3Float64 * n_out)()
        fmu.fmi3GetFloat64(fmu.component, vr_in, len(ins), u, n_in)       # the start values
        flags = [fmi3Boolean() for _ in range(3)]
        last = fmi3Float64()
        refs = [ctypes.byref(f) for f in flags] + [ctypes.byref(last)]
        t0 = time.perf_counter()
        for k in range(n):
            if ins:
                fmu.fmi3SetFloat64(fmu.component, vr_in, len(ins), u, n_in)
            fmu.fmi3DoStep(fmu.component, (start + k) * h, h, True, *refs)
            fmu.fmi3GetFloat64(fmu.component, vr_out, len(outs), y, n_out)
        return (time.perf_counter() - t0) / n
    vr_in = (fmi2ValueReference * len(ins))(*[v.valueReference for v in ins])
    vr_out = (fmi2ValueReference * len(outs))(*[v.valueReference for v in outs])
    u, y = (fmi2Real * max(len(ins), 1))(), (fmi2Real * len(outs))()
    fmu.fmi2GetReal(fmu.component, vr_in, len(ins), u)
    t0 = time.perf_counter()
    for k in range(n):
        if ins:
            fmu.fmi2SetReal(fmu.component, vr_in, len(ins), u)
        fmu.fmi2DoStep(fmu.component, (start + k) * h, h, 1)
        fmu.fmi2GetReal(fmu.component, vr_out, len(outs), y)
    return (time.perf_counter() - t0) / n


def set_get_lists(md, fmu, three: bool, n: int) -> float:
    """Seconds per set of every Real input and get of every Real output, FMPy's list interface."""
    ins, outs = reals(md, "input"), reals(md, "output")
    vr_in, vr_out = [v.valueReference for v in ins], [v.valueReference for v in outs]
    n_in, n_out = sum(map(size, ins)), sum(map(size, outs))
    if three:                                     # nValues: the arrays' elements, not the references
        u = list(fmu.getFloat64(vr_in, n_in))
        t0 = time.perf_counter()
        for _ in range(n):
            fmu.setFloat64(vr_in, u)
            fmu.getFloat64(vr_out, n_out)
        return (time.perf_counter() - t0) / n
    u = list(fmu.getReal(vr_in))
    t0 = time.perf_counter()
    for _ in range(n):
        fmu.setReal(vr_in, u)
        fmu.getReal(vr_out)
    return (time.perf_counter() - t0) / n


def set_get_each(md, fmu, three: bool, n: int) -> float:
    """Seconds per set of every Real input and get of every Real output, one FMPy call per variable (a tool
    that wires signals one at a time): 146 calls as scalars, 58 as arrays."""
    ins, outs = reals(md, "input"), reals(md, "output")
    if three:
        u = [(v.valueReference, list(fmu.getFloat64([v.valueReference], size(v)))) for v in ins]
        y = [(v.valueReference, size(v)) for v in outs]
        t0 = time.perf_counter()
        for _ in range(n):
            for vr, value in u:
                fmu.setFloat64([vr], value)
            for vr, k in y:
                fmu.getFloat64([vr], k)
        return (time.perf_counter() - t0) / n
    u = [(v.valueReference, fmu.getReal([v.valueReference])) for v in ins]
    y = [v.valueReference for v in outs]
    t0 = time.perf_counter()
    for _ in range(n):
        for vr, value in u:
            fmu.setReal([vr], value)
        for vr in y:
            fmu.getReal([vr])
    return (time.perf_counter() - t0) / n


def set_get_prepared(md, fmu, three: bool, n: int) -> float:
    ins, outs = reals(md, "input"), reals(md, "output")
    n_in, n_out = sum(map(size, ins)), sum(map(size, outs))
    VR, F = (fmi3ValueReference, fmi3Float64) if three else (fmi2ValueReference, fmi2Real)
    vr_in = (VR * len(ins))(*[v.valueReference for v in ins])
    vr_out = (VR * len(outs))(*[v.valueReference for v in outs])
    u, y = (F * n_in)(), (F * n_out)()
    t0 = time.perf_counter()
    for _ in range(n):
        if three:
            fmu.fmi3GetFloat64(fmu.component, vr_in, len(ins), u, n_in)
            fmu.fmi3SetFloat64(fmu.component, vr_in, len(ins), u, n_in)
            fmu.fmi3GetFloat64(fmu.component, vr_out, len(outs), y, n_out)
        else:
            fmu.fmi2GetReal(fmu.component, vr_in, len(ins), u)
            fmu.fmi2SetReal(fmu.component, vr_in, len(ins), u)
            fmu.fmi2GetReal(fmu.component, vr_out, len(outs), y)
    return (time.perf_counter() - t0) / n


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=20000)
    args = ap.parse_args()
    build_all(ROOT, log=lambda *_: None)
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        print(f"one step (set inputs, DoStep, get outputs; arrays prepared), {args.repeat} steps each, "
              f"FMI 2.0 and FMI 3.0 interleaved")
        print(f"{'FMU':>20} {'FMI 2.0 us':>11} {'FMI 3.0 us':>11} {'2.0 / 3.0':>10}")
        for name in NAMES:
            md2, f2, _ = open_fmu(ROOT / "build" / "fmus" / f"{name}.fmu", tmp)
            md3, f3, _ = open_fmu(ROOT / "build" / "fmus-fmi3" / f"{name}.fmu", tmp)
            h = float(md2.defaultExperiment.stepSize)
            a = b = 0.0
            n = args.repeat // 5
            for r in range(5):                    # interleaved rounds: drift and warm-up hit both alike
                a += step_loop(md2, f2, False, n, h, r * n)
                b += step_loop(md3, f3, True, n, h, r * n)
            print(f"{name:>20} {1e6 * a / 5:>11.2f} {1e6 * b / 5:>11.2f} {a / b:>10.2f}")
            f2.terminate(); f2.freeInstance(); f3.terminate(); f3.freeInstance()
        print()
        print("ElectrostaticForce, 8 bodies: every Real input set (66) and every Real output read (80)")
        md2, f2, _ = open_fmu(ROOT / "build" / "fmus" / "ElectrostaticForce.fmu", tmp, {"n_bodies": 8})
        md3, f3, _ = open_fmu(ROOT / "build" / "fmus-fmi3" / "ElectrostaticForce.fmu", tmp, {"n_bodies": 8})
        print(f"  FMI 2.0: {len(reals(md2, 'input'))} + {len(reals(md2, 'output'))} scalars; FMI 3.0: "
              f"{len(reals(md3, 'input'))} + {len(reals(md3, 'output'))} variables (arrays)")
        print(f"{'':>22} {'146 scalars us':>15} {'arrays us':>10} {'ratio':>7}")
        for label, fn in (("one call per variable", set_get_each), ("FMPy lists, one call", set_get_lists),
                          ("prepared arrays", set_get_prepared)):
            a = b = 0.0
            for _ in range(5):
                a += fn(md2, f2, False, args.repeat // 5)
                b += fn(md3, f3, True, args.repeat // 5)
            print(f"{label:>22} {1e6 * a / 5:>15.2f} {1e6 * b / 5:>10.2f} {a / b:>7.2f}")
    ctypes_floor(args.repeat)
    bench_master(max(args.repeat // 10, 300))


def ctypes_floor(n: int) -> None:
    """What the standards' signatures cost in ctypes alone: a C function that does nothing, with fmi2DoStep's and
    fmi3DoStep's (and fmi2GetReal's and fmi3GetFloat64's) parameters, called as FMPy declares them."""
    import shutil
    import subprocess
    cc = shutil.which("cc") or shutil.which("gcc")
    if cc is None:
        print("\n(no C compiler: the ctypes floor is not measured)")
        return
    with tempfile.TemporaryDirectory() as tmp:
        src, lib = Path(tmp) / "noop.c", Path(tmp) / "noop.so"
        src.write_text("#include <stdbool.h>\n#include <stddef.h>\n"
                       "int step2(void *c, double t, double h, int n) { return 0; }\n"
                       "int step3(void *c, double t, double h, bool n, bool *a, bool *b, bool *e, double *l) "
                       "{ return 0; }\n"
                       "int get2(void *c, const unsigned *v, size_t n, double *x) { return 0; }\n"
                       "int get3(void *c, const unsigned *v, size_t n, double *x, size_t m) { return 0; }\n")
        subprocess.run([cc, "-O2", "-shared", "-fPIC", "-o", str(lib), str(src)], check=True, capture_output=True)
        so = ctypes.CDLL(str(lib))
        P, D, B = ctypes.POINTER, ctypes.c_double, ctypes.c_bool
        so.step2.argtypes = [ctypes.c_void_p, D, D, ctypes.c_int]
        so.step3.argtypes = [ctypes.c_void_p, D, D, B, P(B), P(B), P(B), P(D)]
        so.get2.argtypes = [ctypes.c_void_p, P(ctypes.c_uint), ctypes.c_size_t, P(D)]
        so.get3.argtypes = [ctypes.c_void_p, P(ctypes.c_uint), ctypes.c_size_t, P(D), ctypes.c_size_t]
        flags, last = [B() for _ in range(3)], D()
        refs = [ctypes.byref(f) for f in flags] + [ctypes.byref(last)]
        vr, x = (ctypes.c_uint * 3)(0, 1, 2), (D * 3)()

        def timed(f) -> float:
            t0 = time.perf_counter()
            f()
            return (time.perf_counter() - t0) / n

        def s2():
            for k in range(n):
                so.step2(None, k * 1.0, 1.0, 1)

        def s3():
            for k in range(n):
                so.step3(None, k * 1.0, 1.0, True, *refs)

        def g2():
            for _ in range(n):
                so.get2(None, vr, 3, x)

        def g3():
            for _ in range(n):
                so.get3(None, vr, 3, x, 3)
        print()
        print("the ctypes floor: a C function that does nothing, with each standard's parameters (argtypes as FMPy's)")
        a, b = timed(s2), timed(s3)
        print(f"{'DoStep':>20} {1e6 * a:>11.2f} {1e6 * b:>11.2f} {a / b:>10.2f}")
        a, b = timed(g2), timed(g3)
        print(f"{'GetReal / Float64':>20} {1e6 * a:>11.2f} {1e6 * b:>11.2f} {a / b:>10.2f}")


def master_steps(ssp: Path, n: int) -> float:
    from coulombfmu.cosim.master import Master
    from coulombfmu.cosim.ssd import open_system
    master = Master(open_system(ssp))
    try:
        master.initialize()
        h = master.system.step_size
        t0 = time.perf_counter()
        for _ in range(n):
            master.step(h)
        return (time.perf_counter() - t0) / n
    finally:
        master.close()


def bench_master(n: int) -> None:
    from coulombfmu.packaging.systems import build_systems
    build_systems(ROOT, log=lambda *_: None)
    print()
    print(f"the master, one Gauss-Seidel step ({n} steps, FMI 2.0 and FMI 3.0 runs interleaved)")
    print(f"{'system':>20} {'FMI 2.0 us':>11} {'FMI 3.0 us':>11} {'2.0 / 3.0':>10}")
    for name in ("ChargingTransient", "EGliderHover", "ElectrostaticDespin", "PeriodicInPlane", "ThreeCraftStatic",
                 "TwoCraftTether"):
        a = b = 0.0
        for _ in range(3):
            a += master_steps(ROOT / "build" / "ssp" / f"{name}.ssp", n // 3)
            b += master_steps(ROOT / "build" / "ssp-fmi3" / f"{name}.ssp", n // 3)
        print(f"{name:>20} {1e6 * a / 3:>11.2f} {1e6 * b / 3:>11.2f} {a / b:>10.2f}")


if __name__ == "__main__":
    main()
