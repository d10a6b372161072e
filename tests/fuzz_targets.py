"""libFuzzer targets for every reader of outside bytes in the native FMUs (tests/fuzz/*.c), built with clang.

Targets (each a ``tests/fuzz/fuzz_<name>.c``):

- readers, linked against the runtime's io/, numerics/ and physics/ layers: ``json`` (any data file's JSON),
  ``body_model``, ``environment``, ``gravity`` (spherical-harmonics coefficients), ``field_grid`` (sheath
  grids), ``resource_uri`` (fmi2Instantiate's fmuResourceLocation);
- ``state_<FMU>``: fmi2DeSerializeFMUstate of one FMU (linked against its sources/), then fmi2SetFMUstate
  and a short fmi2DoStep from what it accepted; also of a system FMU (its components' states inside).

Seeds come from the shipped data (python/coulombfmu/data) and, for the states, from serialized states of
the FMU flown through the CASES of test_native_fmus (the checksum stripped: the harness appends it).
Inputs that once crashed or hung a target are kept in ``tests/fuzz/regressions/<target>/`` and replayed
first. Used by tests/test_fuzz.py (a bounded run per target) and tools/fuzz.py (longer campaigns).
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import zipfile
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
HERE = ROOT / "tests" / "fuzz"
DATA = ROOT / "python" / "coulombfmu" / "data"
REGRESSIONS = HERE / "regressions"
READERS = {"json": [*sorted((DATA / "bodies").glob("*.json")), *sorted((DATA / "environments").glob("*.json")),
                    *sorted((DATA / "gravity").glob("*.json"))],
           "body_model": sorted((DATA / "bodies").glob("*.json")),
           "environment": sorted((DATA / "environments").glob("*.json")),
           "gravity": sorted((DATA / "gravity").glob("*.json")),
           "field_grid": sorted((DATA / "fields").glob("*.txt")),
           "resource_uri": []}
URI_SEEDS = [b"file:///tmp/fmu/resources", b"file:/tmp/fmu/resources/", b"file://localhost/tmp/a%20b/resources",
             b"FILE:///C:/Users/x/resources", b"/plain/path", b"http://example.com/resources", b""]
FLAGS = ["-g", "-O1", "-fno-omit-frame-pointer", "-fsanitize=address,undefined", "-fno-sanitize-recover=undefined"]


def clang() -> str | None:
    """clang if it can build a libFuzzer binary here (Debian's ``clang`` package), else None."""
    exe = shutil.which(os.environ.get("COULOMBFMU_CLANG", "clang"))
    if not exe:
        return None
    probe = subprocess.run([exe, "-fsanitize=fuzzer", "-x", "c", "-", "-o", os.devnull],
                           input="#include <stdint.h>\n#include <stddef.h>\n"
                                 "int LLVMFuzzerTestOneInput(const uint8_t *d, size_t n) { return 0; }\n",
                           capture_output=True, text=True)
    return exe if probe.returncode == 0 else None


@dataclass
class Target:
    name: str
    exe: Path
    seeds: Path
    env: dict


def _compile_objects(cc: str, sources: list[Path], include: Path, out: Path) -> list[Path]:
    """Each source compiled once (instrumented for the fuzzer, not linked to it), two at a time."""
    out.mkdir(parents=True, exist_ok=True)

    def one(src: Path) -> Path:
        obj = out / (src.relative_to(include).as_posix().replace("/", "__") + ".o")
        subprocess.run([cc, *FLAGS, "-fsanitize=fuzzer-no-link", "-std=c99", "-I", str(include), "-c", str(src),
                        "-o", str(obj)], check=True, capture_output=True, text=True)
        return obj

    with ThreadPoolExecutor(max_workers=os.cpu_count() or 2) as pool:
        return list(pool.map(one, sources))


def _link(cc: str, harness: Path, objects: list[Path], include: Path, exe: Path) -> Path:
    subprocess.run([cc, *FLAGS, "-fsanitize=fuzzer", "-std=c99", "-I", str(include), "-I", str(HERE), str(harness),
                    *map(str, objects), "-lm", "-o", str(exe)], check=True, capture_output=True, text=True)
    return exe


def build_readers(cc: str, out: Path) -> list[Target]:
    """The reader targets, over the runtime tree as an FMU's sources/ holds it."""
    import sys
    sys.path.insert(0, str(ROOT / "python"))
    from coulombfmu.packaging import native
    tree = out / "runtime"
    for rel, data in native.runtime_files(ROOT).items():
        (tree / rel).parent.mkdir(parents=True, exist_ok=True)
        (tree / rel).write_bytes(data)
    sources = sorted(p for p in tree.rglob("*.c") if p.parent.name in ("io", "numerics", "physics"))
    objects = _compile_objects(cc, sources, tree, out / "objects")
    targets = []
    for name, seeds in READERS.items():
        seed_dir = out / f"seeds_{name}"
        seed_dir.mkdir(exist_ok=True)
        for f in seeds:
            shutil.copy(f, seed_dir / f.name)
        if name == "resource_uri":
            for i, uri in enumerate(URI_SEEDS):
                (seed_dir / f"uri{i}").write_bytes(uri)
        exe = _link(cc, HERE / f"fuzz_{name}.c", objects, tree, out / f"fuzz_{name}")
        targets.append(Target(name, exe, seed_dir, {}))
    return targets


def build_state(cc: str, fmu: Path, seeds: list[bytes], out: Path) -> Target:
    """The FMU-state target of one built FMU: its sources/ and the harness; `seeds`: serialized states."""
    name = fmu.stem
    unzipped = out / f"fmu_{name}"
    with zipfile.ZipFile(fmu) as z:
        z.extractall(unzipped)
    sources = unzipped / "sources"
    # the files <SourceFiles> lists (a system FMU's components' model.c are compiled through their units)
    from lxml import etree
    listed = etree.parse(str(unzipped / "modelDescription.xml")).findall("CoSimulation/SourceFiles/File")
    files = sorted(sources / f.get("name") for f in listed) or sorted(sources.rglob("*.c"))
    objects = _compile_objects(cc, files, sources, out / f"objects_{name}")
    exe = _link(cc, HERE / "fuzz_fmu_state.c", objects, sources, out / f"fuzz_state_{name}")
    seed_dir = out / f"seeds_state_{name}"
    seed_dir.mkdir(exist_ok=True)
    for i, blob in enumerate(seeds):
        (seed_dir / f"state{i}").write_bytes(blob[:-8])      # without the checksum: the harness appends it
    return Target(f"state_{name}", exe, seed_dir,
                  {"COULOMBFMU_FUZZ_RESOURCES": (unzipped / "resources").as_uri()})


@dataclass
class Run:
    target: str
    returncode: int
    executions: int
    new_units: int
    seconds: float
    output: str


def run(target: Target, seconds: float, work: Path) -> Run:
    """libFuzzer on the target for `seconds`: the regressions and seeds first, then mutations. A crash, a
    sanitizer report, a leak or an input running over 10 s ends it with a non-zero return code."""
    corpus = work / f"corpus_{target.name}"
    corpus.mkdir(parents=True, exist_ok=True)
    dirs = [str(corpus), str(target.seeds)]
    regressions = REGRESSIONS / target.name
    if regressions.is_dir():
        dirs.append(str(regressions))
    env = {**os.environ, **target.env, "TMPDIR": str(work),
           "ASAN_OPTIONS": "detect_leaks=1:abort_on_error=0", "UBSAN_OPTIONS": "print_stacktrace=1"}
    res = subprocess.run([str(target.exe), *dirs, f"-max_total_time={int(seconds)}", "-timeout=10",
                          "-rss_limit_mb=2048", "-max_len=65536", "-print_final_stats=1",
                          f"-artifact_prefix={work}/{target.name}-"],
                         capture_output=True, text=True, env=env, timeout=seconds + 300)
    stat = lambda key: int(m.group(1)) if (m := re.search(rf"stat::{key}:\s*(\d+)", res.stderr)) else 0
    return Run(target.name, res.returncode, stat("number_of_executed_units"), stat("new_units_added"), seconds,
               res.stderr[-4000:])
