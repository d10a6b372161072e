"""The SSP stage of ``coulombfmu build``: write ``ssp/<System>/`` from the system specs
(``cosim.systems``) and pack each into ``build/ssp/<System>.ssp`` with its FMUs.

Staleness follows the rule the FMUs follow: a fingerprint of the inputs (the
system folder's files and the FMUs packed with it), not file times.
"""

from __future__ import annotations

import hashlib
import tempfile
from pathlib import Path

from ..cosim.ssd import pack_ssp, read_ssd, write_ssd
from ..cosim.systems import SYSTEMS, catalog_from_slaves
from .fmus import discover, load_slave_class, project_root


def generate_systems(root: Path | None = None, out_root: Path | None = None) -> list[Path]:
    """Write SystemStructure.ssd and resources/*.ssv of every system (README.md files are kept by hand)."""
    root = root or project_root()
    out_root = out_root or root / "ssp"
    catalog = catalog_from_slaves({s.name: load_slave_class(s) for s in discover(root)})
    files = []
    for name, module in SYSTEMS.items():
        files += write_ssd(module.system(catalog), out_root / name)
    return files


def generate_systems_fmi3(root: Path, out_root: Path, fmu_dir: Path) -> list[Path]:
    """The same systems as SSP 2.0 for the FMI 3.0 FMUs of ``fmu_dir`` (build/fmus-fmi3): array connectors,
    arrays connected whole where the specs connect every element in order, array parameter values."""
    from fmpy import read_model_description

    from ..cosim.fmi3 import array_elements
    from ..cosim.ssd import ArrayElement
    catalog = catalog_from_slaves({s.name: load_slave_class(s) for s in discover(root)})
    tables: dict[str, dict] = {}
    files = []
    for name, module in SYSTEMS.items():
        system = module.system(catalog)
        arrays = {}
        for comp in system.components.values():
            fmu = comp.fmu_name
            if fmu not in tables:
                md3 = read_model_description(str(fmu_dir / f"{fmu}.fmu"))
                tables[fmu] = {k: ArrayElement(*v) for k, v in array_elements(md3).items()}
            arrays[comp.name] = tables[fmu]
        files += write_ssd(system, out_root / name, arrays)
    return files


def stale_system_files(root: Path | None = None) -> list[str]:
    """The generated files under ``ssp/`` that differ from what the specs give (relative paths)."""
    root = root or project_root()
    with tempfile.TemporaryDirectory() as tmp:
        fresh = generate_systems(root, Path(tmp))
        return [str(f.relative_to(tmp)) for f in fresh
                if not (root / "ssp" / f.relative_to(tmp)).is_file()
                or (root / "ssp" / f.relative_to(tmp)).read_bytes() != f.read_bytes()]


def _system_fingerprint(folder: Path, fmu_dir: Path) -> str:
    h = hashlib.sha256()
    for f in sorted(p for p in folder.rglob("*") if p.is_file()):
        h.update(str(f.relative_to(folder)).encode())
        h.update(f.read_bytes())
    for source in sorted({c.source for c in read_ssd(folder / "SystemStructure.ssd").components.values()}):
        fmu = fmu_dir / Path(source).name
        h.update(source.encode())
        h.update(fmu.read_bytes() if fmu.exists() else b"missing")
    return h.hexdigest()


def build_systems(root: Path | None = None, log=print, generate: bool = True) -> list[Path]:
    """Regenerate ``ssp/`` from the specs (unless ``generate`` is false) and pack every
    ``ssp/<System>`` whose fingerprint changed into ``build/ssp/<System>.ssp`` with the FMUs of
    ``build/fmus/`` (native), and into ``build/ssp-python/`` with those of ``build/fmus-python/``
    (the same files, the other flavor: what the twin comparisons run). Returns the build/ssp paths."""
    root = root or project_root()
    if generate:
        generate_systems(root)
    python_fmus = root / "build" / "fmus-python"
    if python_fmus.is_dir():
        _pack_all(root, python_fmus, root / "build" / "ssp-python", lambda m: log(m + " (pythonfmu)"))
    fmi3_fmus = root / "build" / "fmus-fmi3"
    if fmi3_fmus.is_dir() and all((fmi3_fmus / f"{s.name}.fmu").exists() for s in discover(root)):
        # SSP 2.0 of the FMI 3.0 FMUs: written into build/ (from the same specs; ssp/ holds the SSP 1.0 files)
        ssd_root = root / "build" / "ssp-fmi3" / "ssd"
        generate_systems_fmi3(root, ssd_root, fmi3_fmus)
        _pack_all(root, fmi3_fmus, root / "build" / "ssp-fmi3", lambda m: log(m + " (SSP 2.0, FMI 3.0)"), ssd_root)
    return _pack_all(root, root / "build" / "fmus", root / "build" / "ssp", log)


def _pack_all(root: Path, fmu_dir: Path, out_dir: Path, log, systems_dir: Path | None = None) -> list[Path]:
    out = []
    systems_dir = systems_dir or root / "ssp"
    for folder in sorted(systems_dir.iterdir()) if systems_dir.is_dir() else []:
        if not (folder / "SystemStructure.ssd").is_file():
            continue
        target = out_dir / f"{folder.name}.ssp"
        stamp = out_dir / f".{folder.name}.fingerprint"
        fp = _system_fingerprint(folder, fmu_dir)
        if target.exists() and stamp.exists() and stamp.read_text() == fp:
            log(f"  {folder.name}.ssp: up to date")
        else:
            pack_ssp(folder, fmu_dir, target)
            stamp.write_text(fp)
            log(f"  {folder.name}.ssp: packed {target}")
        out.append(target)
    return out
