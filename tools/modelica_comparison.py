"""Print the Modelica-versus-FMU/SSP comparison table of models/README.md, measured in one run.

    .venv/bin/python tools/modelica_comparison.py

It runs the cases of tests/test_modelica.py (the same harnesses, tolerances and references) and
prints, for every component case, the largest difference relative to the tolerance band, and for every
example the differences to the monolithic reference and to the SSP co-simulation beside the
co-simulation's own coupling error.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

import test_modelica as tm  # noqa: E402  (the cases live with the tests that assert them)
from coulombfmu.cosim.fmu import LoadedFmu  # noqa: E402
from coulombfmu.packaging.fmus import build_all  # noqa: E402
from coulombfmu.packaging.systems import build_systems  # noqa: E402


def main() -> None:
    fmus = {p.stem: p for p in build_all(ROOT, log=lambda *_: None)}
    ssp_paths = {p.stem: p for p in build_systems(ROOT, log=lambda *_: None)}
    mo = tm.session()
    opened = []

    def load(name, instance="instance"):
        fmu = LoadedFmu(fmus[name], instance)
        opened.append(fmu)
        return fmu

    print("| component case | outputs | max abs difference | max difference / tolerance |")
    print("| --- | --- | --- | --- |")
    for label, component, params, inputs, h, n, bases, rtol, atol, solver in tm.COMPONENT_CASES:
        outputs = tm.outputs_of(component, *bases)
        expected = tm.fly_fmu(load, component, params, inputs, h, n, outputs)
        got = tm.fly_modelica_case(mo, component, {k: v for k, v in params.items() if not k.endswith("geometry")},
                                   inputs, h, n, outputs, f"{label}_table", solver,
                                   geometry=params.get("body[2].geometry"))
        err = np.abs(got - expected)
        bound = atol + rtol * np.abs(expected)
        print(f"| {component} `{label}` ({n} x {h:g} s) | {', '.join(bases)} | {err.max():.2e} | "
              f"{np.max(err / np.where(bound > 0, bound, np.inf)):.2g} (rtol {rtol:g}, atol {atol:g}) |")
    for fmu in opened:
        fmu.close()
    print()
    print("| example | quantity | Modelica - reference | Modelica - SSP | SSP - reference (coupling) | floor |")
    print("| --- | --- | --- | --- | --- | --- |")
    for name, run in tm.EXAMPLE_RUNS.items():
        quantity, got, ssp, ref, floor = run(mo, ssp_paths)
        print(f"| {name} | {quantity} | {np.abs(got - ref).max():.2e} | {np.abs(got - ssp).max():.2e} | "
              f"{np.abs(ssp - ref).max():.2e} | {floor:g} |")


if __name__ == "__main__":
    main()
