"""``coulombfmu build``: every ``fmus/<Name>/<Name>.py`` -> ``build/fmus/<Name>.fmu``.

An FMU bundles the **runtime** only (:data:`RUNTIME`: the constants, the data
library, ``physics/``, ``control/`` and the slave glue ``fmi/``), never the
CLI, the master, the recorder, the SSP tools or the reports; a test checks
that no runtime module imports anything outside it.

Steps for one FMU:

1. Fingerprint the slave file, its README, the runtime sources and the
   pythonfmu version; skip the FMU if the fingerprint is unchanged (so an edit
   of the CLI, the master or a report rebuilds nothing).
2. Stage a copy of the runtime as the package ``coulombfmu_<hash>`` and of the slave as
   ``<Name>.py`` with its ``coulombfmu`` imports pointed at that copy.
   Isolation: pythonfmu FMUs share the host's interpreter and module cache,
   so a plain ``coulombfmu`` in an FMU would resolve to whatever version the
   host (or another FMU) imported first. With a build-unique package name and
   a build-unique slave module name (``<Name>_<hash>``, set in
   ``resources/slavemodule.txt``), every FMU runs the physics it was built with.
   (Every import inside the package is relative; a test checks it.)
   The slave itself is ``resources/<Name>_<hash>_slave.py``; the module
   pythonfmu loads only imports its class (:func:`entry_module`), because
   pythonfmu 0.7.0 re-executes that file at every fmi2Instantiate and keeps
   every class the execution creates alive.
3. ``pythonfmu`` packages the staged slave with the package as project files.
4. Post-process the archive: our modelDescription.xml from the variable table
   (``model_description.py``), the renamed slave module,
   ``resources/requirements.txt`` (what the host Python must provide) and the
   FMU's README under ``documentation/``.
"""

from __future__ import annotations

import hashlib
import importlib.util
import re
import shutil
import sys
import tempfile
import zipfile
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path

from lxml import etree

from .. import __version__
from .model_description import model_description_xml

PACKAGE_DIR = Path(__file__).resolve().parents[1]
#: the runtime: what an FMU bundles, relative to the package (files and folders)
RUNTIME = ("__init__.py", "constants.py", "library.py", "data", "physics", "control", "fmi")
#: bumped when the build recipe itself changes, to invalidate old fingerprints
BUILD_RECIPE = "6"
#: what the host Python process must provide to run any of the FMUs
HOST_REQUIREMENTS = ["numpy>=1.26", "scipy>=1.11"]


@dataclass(frozen=True)
class SlaveSource:
    name: str
    path: Path

    @property
    def readme(self) -> Path:
        return self.path.parent / "README.md"


def project_root() -> Path:
    """The checkout: the current directory if it has ``fmus/``, else where the package sits."""
    cwd = Path.cwd()
    if (cwd / "fmus").is_dir():
        return cwd
    return PACKAGE_DIR.parents[1]


def discover(root: Path) -> list[SlaveSource]:
    out = []
    for folder in sorted((root / "fmus").iterdir()):
        script = folder / f"{folder.name}.py"
        if script.is_file():
            out.append(SlaveSource(folder.name, script))
    return out


def load_slave_class(src: SlaveSource):
    """Import a slave file (with the host's ``coulombfmu``) and return its class."""
    mod_name = f"_coulombfmu_slave_{src.name}"
    spec = importlib.util.spec_from_file_location(mod_name, src.path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[mod_name] = module
    spec.loader.exec_module(module)
    return getattr(module, src.name)


def runtime_files(package_dir: Path = PACKAGE_DIR) -> list[Path]:
    """The runtime's source and data files (what an FMU bundles and its fingerprint covers)."""
    out = []
    for entry in RUNTIME:
        path = package_dir / entry
        candidates = [path] if path.is_file() else path.rglob("*")
        out += [p for p in candidates if p.is_file() and "__pycache__" not in p.parts
                and p.suffix in (".py", ".json", ".txt")]
    return sorted(out)


def fingerprint(src: SlaveSource, package_dir: Path = PACKAGE_DIR) -> str:
    h = hashlib.sha256()
    h.update(f"recipe {BUILD_RECIPE} pythonfmu {metadata.version('pythonfmu')}\n".encode())
    h.update(src.path.read_bytes())
    if src.readme.exists():
        h.update(src.readme.read_bytes())
    for f in runtime_files(package_dir):
        h.update(str(f.relative_to(package_dir)).encode())
        h.update(f.read_bytes())
    return h.hexdigest()


def rewrite_imports(source: str, package: str) -> str:
    return re.sub(r"^(\s*)(from|import)(\s+)coulombfmu\b", rf"\1\2\3{package}", source, flags=re.M)


def build_fmu(src: SlaveSource, dest_dir: Path, package_dir: Path = PACKAGE_DIR, force: bool = False,
              log=print) -> Path:
    """Build one FMU into ``dest_dir/<Name>.fmu``; returns its path."""
    from pythonfmu.builder import FmuBuilder

    dest_dir.mkdir(parents=True, exist_ok=True)
    fmu_path = dest_dir / f"{src.name}.fmu"
    stamp = dest_dir / f".{src.name}.fingerprint"
    fp = fingerprint(src, package_dir)
    if not force and fmu_path.exists() and stamp.exists() and stamp.read_text() == fp:
        log(f"  {src.name}: up to date")
        return fmu_path
    tag = fp[:10]
    package = f"coulombfmu_{tag}"
    module = f"{src.name}_{tag}"
    with tempfile.TemporaryDirectory(prefix="coulombfmu_build_") as tmp:
        stage = Path(tmp)
        for f in runtime_files(package_dir):
            target = stage / package / f.relative_to(package_dir)
            target.parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(f, target)
        script = stage / f"{src.name}.py"
        script.write_text(rewrite_imports(src.path.read_text(), package))
        raw = stage / "raw"
        saved_path = list(sys.path)
        try:
            FmuBuilder.build_FMU(script, dest=raw / f"{src.name}.fmu", project_files=[stage / package],
                                 needsExecutionTool="false")
            # The staged slave class is the source of the table the XML is generated from.
            slave_cls = getattr(sys.modules[src.name], src.name)
        finally:
            # forget the staged modules so a later build in this process imports afresh
            sys.path[:] = saved_path
            for m in [m for m in sys.modules if m == src.name or m == package or m.startswith(package + ".")]:
                del sys.modules[m]
        xml = model_description_xml(
            slave_cls.model_name or src.name, slave_cls.summary, slave_cls.variables, slave_cls.experiment,
            version=__version__, generation_tool=f"coulombfmu {__version__} (pythonfmu "
                                                 f"{metadata.version('pythonfmu')}), build {tag}",
            direct_feedthrough=slave_cls.direct_feedthrough)
        _postprocess(raw / f"{src.name}.fmu", fmu_path, src, module, xml)
    stamp.write_text(fp)
    log(f"  {src.name}: built {fmu_path} (build {tag})")
    return fmu_path


def _postprocess(raw: Path, out: Path, src: SlaveSource, module: str, xml: bytes) -> None:
    skip = {"modelDescription.xml", f"resources/{src.name}.py", "resources/slavemodule.txt"}
    with zipfile.ZipFile(raw) as zin:
        _check_value_references(zin.read("modelDescription.xml"), xml, src.name)
        tmp = out.with_suffix(".fmu.part")
        with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as zout:
            zout.writestr("modelDescription.xml", xml)
            for item in zin.infolist():
                if item.filename in skip:
                    continue
                # keep all of pythonfmu: its 0.7.0 loader imports pythonfmu.builder to find the class
                zout.writestr(item, zin.read(item.filename))
            zout.writestr(f"resources/{module}_slave.py", zin.read(f"resources/{src.name}.py"))
            zout.writestr(f"resources/{module}.py", entry_module(src.name, module))
            zout.writestr("resources/slavemodule.txt", module)
            zout.writestr("resources/requirements.txt", "\n".join(HOST_REQUIREMENTS) + "\n")
            if src.readme.exists():
                zout.writestr("documentation/README.md", src.readme.read_bytes())
    tmp.replace(out)


def entry_module(name: str, module: str) -> str:
    """The file pythonfmu executes: an import of the slave class, nothing defined.

    pythonfmu 0.7.0's loader (``findClass`` in its PySlaveInstance.cpp)
    executes this file again at every fmi2Instantiate, with the module's
    namespace as globals, and

    - never releases the ``__mro__`` lists it inspects, so every class the file
      *defines* (with its methods and variable table) would live forever:
      13 kB per instantiate/free cycle of PlasmaEnvironment
      (``tools/bench_memory.py``); a re-executed import creates no class;
    - releases the module's namespace once more than it took it (a
      ``Py_DECREF`` of the borrowed ``PyModule_GetDict``), which a class's
      methods used to balance by referring to it; here each execution files
      one reference to the namespace instead (8 bytes per instantiation).
    """
    return f'''"""pythonfmu entry point of {name}: the slave is {module}_slave.py.

Why this file only imports: coulombfmu.packaging.fmus.entry_module.
"""

import {module}_slave as _slave
from {module}_slave import {name}  # noqa: F401

_slave.__dict__.setdefault("_pythonfmu_namespace_refs", []).append(globals())
'''


def _check_value_references(pythonfmu_xml: bytes, ours: bytes, name: str) -> None:
    """The value references pythonfmu registered must be the ones our XML declares."""
    def refs(data):
        root = etree.fromstring(data)
        return [(sv.get("name"), sv.get("valueReference")) for sv in root.iter("ScalarVariable")]
    a, b = refs(pythonfmu_xml), refs(ours)
    if a != b:
        raise RuntimeError(f"{name}: value references differ between pythonfmu and the variable table")


def build_all(root: Path | None = None, force: bool = False, only: list[str] | None = None, log=print,
              platforms: list[str] | None = None, out_dir: Path | None = None) -> list[Path]:
    """Every flavor of every FMU: ``build/fmus-python/<Name>.fmu`` (pythonfmu), ``build/fmus/<Name>.fmu``
    (native FMI 2.0, from ``fmus/<Name>/model.c``) and ``build/fmus-fmi3/<Name>.fmu`` (native FMI 3.0, the same
    model and table beside out_dir; the pythonfmu flavor in build/fmus/ where an FMU has no native model or the
    machine has no C compiler, said in one line). ``platforms`` (folder names, see packaging.platforms):
    the platforms to build native binaries for, with the cross compilers; None builds the host's alone,
    with the system compiler. ``out_dir`` replaces build/fmus/ for the native flavor. Returns the native flavor's paths."""
    from . import native

    root = root or project_root()
    out_dir = out_dir or root / "build" / "fmus"
    python_dir = root / "build" / "fmus-python"
    fmi3_dir = out_dir.parent / "fmus-fmi3"
    built = []
    no_compiler = None
    if platforms is None:
        try:
            native.compiler()
        except native.CompilerMissing as exc:
            no_compiler = str(exc)
            log(f"  {no_compiler}: build/fmus/ gets the pythonfmu flavor (set COULOMBFMU_CC to use another compiler)")
    plan = native.build_plan(platforms) if no_compiler is None else None
    runtime = native.RuntimeObjects(root, root / "build" / ".native") if plan else None
    for src in discover(root):
        if only and src.name not in only:
            continue
        python_fmu = build_fmu(src, python_dir, force=force, log=lambda m: log(m + " (pythonfmu)"))
        if plan and native.has_native_model(src.path.parent):
            built.append(native.build_native_fmu(root, src.path.parent, load_slave_class(src), out_dir, force, log,
                                                 plan=plan, runtime=runtime))
            native.build_native_fmu(root, src.path.parent, load_slave_class(src), fmi3_dir, force,
                                    log, plan=plan, runtime=runtime, standard=3)
        else:
            built.append(_copy_flavor(python_fmu, out_dir, log))
    return built


def _copy_flavor(fmu: Path, out_dir: Path, log) -> Path:
    """build/fmus/<Name>.fmu as a copy of the pythonfmu flavor (no native model or no compiler)."""
    out_dir.mkdir(parents=True, exist_ok=True)
    target, stamp = out_dir / fmu.name, out_dir / f".{fmu.stem}.fingerprint"
    want = "pythonfmu " + (fmu.parent / f".{fmu.stem}.fingerprint").read_text()
    if not (target.exists() and stamp.exists() and stamp.read_text() == want):
        shutil.copyfile(fmu, target)
        stamp.write_text(want)
        log(f"  {fmu.stem}: {target} is the pythonfmu flavor")
    return target
