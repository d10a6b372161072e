"""The system FMU against the master and against fmu-manipulation-toolbox's container, measured in one run
(no timing assertion anywhere).

    .venv/bin/python tools/bench_system_fmu.py [--draws 200] [--workers 2] [--repeat 3]

Prints, for TwoCraftTether (build/system-fmus/TwoCraftTether.fmu, Gauss-Seidel):
- the demo day (86 400 s at 10 s) stepped through FMPy's FMU2Slave: the system FMU's 8640 fmi2DoStep
  calls (and its instantiate + initialize), the master's day (`coulombfmu run` without a recording), and
  -- when fmu-manipulation-toolbox is installed (pip install fmu-manipulation-toolbox==2.0; not a
  dependency of the project) -- its container of the same components, built from a JSON description
  generated here from the SSD and the .ssv values (sequential mode: the master's Gauss-Seidel order), with
  its final craft positions checked against the system FMU's;
- ``--draws`` one-hour TwoCraftTether draws (tools/sweeps/tether_dispersion.toml's parameters and outputs)
  on ``--workers`` Dask workers through the system FMU (runner = "system-fmu") and through the master.
Times are the best of ``--repeat`` (wall clock, this machine's load included).
"""

from __future__ import annotations

import argparse
import json
import re
import shutil
import tempfile
import time
import zipfile
from pathlib import Path

from fmpy import read_model_description
from fmpy.fmi2 import FMU2Slave

from coulombfmu.cosim.master import Master, run_system
from coulombfmu.cosim.ssd import open_system
from coulombfmu.packaging.fmus import build_all
from coulombfmu.packaging.system_fmu import build_system_fmus
from coulombfmu.packaging.systems import build_systems
from coulombfmu.sweep.engine import run_sweep
from coulombfmu.sweep.spec import parse_spec

ROOT = Path(__file__).resolve().parents[1]
SSP = ROOT / "build" / "ssp" / "TwoCraftTether.ssp"
DAY, H = 86400.0, 10.0
POSITIONS = [f"craft{i}.r[{k}]" for i in (1, 2) for k in (1, 2, 3)]


def best(f, repeat: int) -> tuple[float, object]:
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - t0)
    return min(times), out


class Stepped:
    """An FMU unpacked once and driven through FMPy's FMU2Slave: instantiate + initialize, then the day."""

    def __init__(self, fmu: Path, work: Path):
        self.md = read_model_description(str(fmu))
        self.dir = work / fmu.stem
        with zipfile.ZipFile(fmu) as z:
            z.extractall(self.dir)
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}

    def start(self):
        s = FMU2Slave(guid=self.md.guid, unzipDirectory=str(self.dir), modelIdentifier=self.md.coSimulation.modelIdentifier,
                      instanceName="bench")
        s.instantiate()
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        s.exitInitializationMode()
        return s

    def day(self, s, names) -> list[float]:
        for k in range(int(DAY / H)):
            s.doStep(k * H, H)
        return s.getReal([self.vr[n] for n in names])


def toolbox_container(work: Path) -> Path | None:
    """fmu-manipulation-toolbox's container of TwoCraftTether (None if the toolbox is not installed)."""
    try:
        from fmu_manipulation_toolbox.assembly import Assembly
    except ImportError:
        return None
    import logging
    logging.getLogger("fmu_manipulation_toolbox").setLevel(logging.CRITICAL)
    folder = work / "toolbox"
    system = open_system(SSP, folder)
    master = Master(system)
    try:
        order, bound = list(master.order), master._parameters()
        outputs = {n: names for n, names in master.recorded_outputs().items()}
    finally:
        master.close()
    files = {c.name: f"{c.name}.fmu" for c in system.components.values()}
    for c in system.components.values():              # one file per instance (two crafts share one FMU)
        shutil.copy(system.fmu_path(c), folder / files[c.name])
    description = {
        "name": "TwoCraftTetherToolbox.fmu", "step_size": H, "sequential": True, "mt": False,
        "auto_link": False, "auto_input": False, "auto_output": False, "auto_parameter": False,
        "fmu": [files[n] for n in order],
        "link": [[files[c.start_element], c.start_connector, files[c.end_element], c.end_connector]
                 for c in system.connections],
        "output": [[files[n], var, f"{n}_{re.sub(r'[^A-Za-z0-9]', '_', var)}"] for n, vs in outputs.items()
                   for var in vs],
        "start": [[files[n], var, value] for n, values in bound.items() for var, value in values.items()],
    }
    (folder / "container.json").write_text(json.dumps(description, indent=1))
    assembly = Assembly("container.json", fmu_directory=folder)
    assembly.make_fmu()
    return folder / "TwoCraftTetherToolbox.fmu"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--draws", type=int, default=200)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    build_all(ROOT, log=lambda *_: None)
    build_systems(ROOT, log=lambda *_: None)
    fmu = {p.stem: p for p in build_system_fmus(ROOT, log=lambda *_: None)}["TwoCraftTether"]
    work = Path(tempfile.mkdtemp(prefix="bench_system_fmu_"))
    try:
        ours = Stepped(fmu, work)
        t_init, slave = best(ours.start, args.repeat)
        slave.freeInstance()
        slave = ours.start()
        t_day, final = best(lambda: (slave.reset(), slave.setupExperiment(startTime=0.0),
                                     slave.enterInitializationMode(), slave.exitInitializationMode(),
                                     ours.day(slave, POSITIONS))[-1], args.repeat)
        slave.freeInstance()
        t_master, res = best(lambda: run_system(SSP, stop=DAY, progress=False), 1)
        master_final = [res.final[n.split(".")[0]][n.split(".", 1)[1]] for n in POSITIONS]
        print(f"TwoCraftTether, the demo day ({int(DAY / H)} steps of {H:g} s), best of {args.repeat}:")
        print(f"  system FMU through FMPy      {t_day:8.3f} s   instantiate + initialize {1e3 * t_init:6.1f} ms"
              f"   final positions {'= the master' if final == master_final else '!= the master'}")
        print(f"  the master (coulombfmu run)  {t_master:8.3f} s   ({t_master / t_day:.1f}x the system FMU)")
        container = toolbox_container(work)
        if container is None:
            print("  toolbox container            (fmu-manipulation-toolbox is not installed)")
        else:
            theirs = Stepped(container, work)
            out_names = [f"{n.split('.')[0]}_{re.sub(r'[^A-Za-z0-9]', '_', n.split('.', 1)[1])}" for n in POSITIONS]
            t_tinit, ts = best(theirs.start, args.repeat)
            ts.freeInstance()
            ts = theirs.start()
            t_tday, tfinal = best(lambda: (ts.reset(), ts.setupExperiment(startTime=0.0), ts.enterInitializationMode(),
                                           ts.exitInitializationMode(), theirs.day(ts, out_names))[-1], args.repeat)
            ts.freeInstance()
            print(f"  toolbox container (sequential) {t_tday:6.3f} s   instantiate + initialize {1e3 * t_tinit:6.1f} ms"
                  f"   final positions {'= the master' if tfinal == master_final else '!= the master'}"
                  f"   ({t_tday / t_day:.2f}x the system FMU)")
        spec = (ROOT / "tools" / "sweeps" / "tether_dispersion.toml").read_text()
        spec = re.sub(r'(?m)^system = .*$', f'system = "{SSP}"', spec)
        spec = re.sub(r"(?m)^stop = .*$", "stop = 3600.0", spec)
        spec = re.sub(r"(?m)^runs = .*$", f"runs = {args.draws}", spec)
        walls = {}
        for runner in ("system-fmu", "master"):
            f = work / f"{runner}.toml"
            f.write_text(f'runner = "{runner}"\n' + spec)
            t0 = time.perf_counter()
            result = run_sweep(parse_spec(f), work / f"sweep-{runner}", workers=args.workers, log=lambda *_: None)
            walls[runner] = time.perf_counter() - t0
            if result.failed:
                raise SystemExit(f"{runner}: {result.failed} draws failed")
        print(f"{args.draws} one-hour TwoCraftTether draws on {args.workers} workers (Dask's start-up included):")
        print(f"  through the system FMU       {walls['system-fmu']:8.2f} s")
        print(f"  through the master           {walls['master']:8.2f} s   ({walls['master'] / walls['system-fmu']:.1f}x)")
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
