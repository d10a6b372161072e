"""Run one system in libcosim and in the coulombfmu master (Jacobi) and print the worst relative
difference of all Real outputs over N steps (used by tests/test_systems.py in a subprocess, so that
a native crash in either runtime cannot take the test process down)."""

import json
import sys
import tempfile
from pathlib import Path

from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimObserver import CosimObserver

from coulombfmu.cosim.master import Master
from coulombfmu.cosim.ssd import open_system


def compare(ssp: Path, steps: int) -> dict:
    ex = CosimExecution.from_ssp_file(ssp_path=str(ssp))
    obs = CosimObserver.create_last_value()
    ex.add_observer(observer=obs)
    infos = {s.name.decode(): s.index for s in ex.slave_infos()}
    outputs = {comp: [v for v in ex.slave_variables(idx) if v.causality == 2 and v.type == 0]   # Real outputs
               for comp, idx in infos.items()}
    system = open_system(ssp, Path(tempfile.mkdtemp()))
    master = Master(system, "jacobi")
    master.initialize()
    worst, where, count = 0.0, "", 0
    try:
        for _ in range(steps):
            ex.step(1)
            master.step(system.step_size)
            ours = master.snapshot()
            for comp, idx in infos.items():
                vals = obs.last_real_values(idx, [v.reference for v in outputs[comp]])
                for v, x in zip(outputs[comp], vals):
                    y = ours[comp][v.name.decode()]
                    d = abs(x - y) / abs(y) if abs(y) > 1e-12 else abs(x - y)
                    count += 1
                    if d > worst:
                        worst, where = d, f"{comp}.{v.name.decode()}"
    finally:
        master.close()
    return {"worst": worst, "where": where, "compared": count}




def compare_system_fmu(fmu: Path, ssp: Path, steps: int) -> dict:
    """The system FMU (in an SSP of its own) stepped by libcosim against the master's Gauss-Seidel run of
    the system it was made from: how many Real outputs differ in any bit, over every step."""
    from coulombfmu.packaging.system_fmu import single_fmu_ssp
    wrapped = single_fmu_ssp(fmu, Path(tempfile.mkdtemp()) / "wrapped.ssp")
    ex = CosimExecution.from_ssp_file(ssp_path=str(wrapped))
    obs = CosimObserver.create_last_value()
    ex.add_observer(observer=obs)
    (idx,) = [s.index for s in ex.slave_infos()]
    outputs = [v for v in ex.slave_variables(idx) if v.causality == 2 and v.type == 0]
    system = open_system(ssp, Path(tempfile.mkdtemp()))
    master = Master(system)
    master.initialize()
    differing, count = set(), 0
    try:
        for _ in range(steps):
            ex.step(1)
            master.step(system.step_size)
            ours = master.snapshot()
            vals = obs.last_real_values(idx, [v.reference for v in outputs])
            for v, x in zip(outputs, vals):
                comp, var = v.name.decode().split(".", 1)
                count += 1
                if x != float(ours[comp][var]):
                    differing.add(v.name.decode())
    finally:
        master.close()
    return {"differing": sorted(differing), "compared": count}


if __name__ == "__main__":
    if sys.argv[1] == "--system-fmu":
        print(json.dumps(compare_system_fmu(Path(sys.argv[2]), Path(sys.argv[3]), int(sys.argv[4]))))
    else:
        print(json.dumps(compare(Path(sys.argv[1]), int(sys.argv[2]))))
