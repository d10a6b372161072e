"""A system as one FMU: an SSP system's native components linked into one FMI 2.0 Co-Simulation FMU.

``export_system_fmu`` turns ``build/ssp/<System>.ssp`` (or any SSP system of this project's native FMUs)
into ``<System>.fmu`` whose model is the container of ``fmus/native/system/container.c``:

- **Interface.** The parameter ``step`` (the components' communication step inside the system) and
  every parameter of every component under its SSP name (``craft1.r0[1]``), starting at the value the
  system's ``.ssv`` files give (in the FMU variable's unit) or else the component's own start; every
  Real, Integer and Boolean output of every component under its SSP name (``craft1.r[1]``) -- what
  ``coulombfmu run`` records. Unconnected component inputs keep their start values, as in a run.
- **Stepping.** The master's own order (``Master._order``, the dependency order) and algorithm,
  compiled into ``system_table.c``; a doStep of n steps runs n of them.
- **Linking.** Each component model's files (its ``model.c``, its variable table and the glue,
  ``runtime/*.c``) are compiled through small wrapper files (``components/<Model>/unit_*.c``) that
  include ``components/<Model>/names.h`` first: ``FMI2_FUNCTION_PREFIX <Model>_`` (the official FMI 2.0.4
  header's mechanism, which renames the fmi2* functions and keeps them unexported) and a rename of
  every other external name those files define (``model_step`` -> ``OrbitalPropagator__model_step``),
  read from the symbol table of a host build of the same files. The kernels (numerics, physics, io, ...)
  are the same sources for every component and are compiled once.

The components must be this build's native FMUs (their GUIDs are checked): the container compiles the
components from the project's sources, so an FMU of another tool cannot be linked in.
"""

from __future__ import annotations

import hashlib
import re
import shutil
import tempfile
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

from lxml import etree

from .. import __version__
from ..cosim.fmu import unpack_root
from ..cosim.master import Master
from ..cosim.ssd import SspError, open_system
from ..fmi.variables import Variable
from . import native
from .fmus import discover, load_slave_class, project_root
from .model_description import interface_guid, model_description_xml

#: bump when the generated sources or the archive's layout change (rebuilds every system FMU)
SYSTEM_RECIPE = "1"

ALGORITHMS = ("gauss-seidel", "jacobi")

_KINDS = {"Real": "TYPE_REAL", "Integer": "TYPE_INTEGER", "Boolean": "TYPE_BOOLEAN", "String": "TYPE_STRING"}


@dataclass
class ComponentPlan:
    """One ssd:Component as the container sees it."""
    name: str
    model: str                    # the model identifier (fmus/<model>)
    variables: list[Variable]     # the component's variable table (value reference = index)
    parameters: list[tuple[int, int]] = field(default_factory=list)   # (component vr, system vr)
    real_inputs: list[tuple[int, int]] = field(default_factory=list)  # (component vr, system vr of the source)
    discrete_inputs: list[tuple[str, int, int]] = field(default_factory=list)  # (type, component vr, source vr)
    outputs: dict[str, tuple[list[int], int]] = field(default_factory=dict)   # type -> (component vrs, first vr)


# -- the system's interface ------------------------------------------------------------------------------

def _slave_classes(root: Path) -> dict[str, type]:
    return {s.name: load_slave_class(s) for s in discover(root) if native.has_native_model(s.path.parent)}


def _plan_system(master: Master, slaves: dict[str, type], step: float) -> tuple[list[Variable], list[ComponentPlan]]:
    """The system FMU's variables and, per component, what the container passes."""
    system = master.system
    bound = master._parameters()
    variables = [Variable("step", "parameter", unit="s", start=float(step), min=0.0, exclusive=True,
                          description="the components' communication step inside the system; a doStep of the "
                                      "system FMU takes a whole number of them")]
    plans: dict[str, ComponentPlan] = {}
    for name, rt in master.components.items():
        md = rt.fmu.md
        model = md.coSimulation.modelIdentifier
        cls = slaves.get(model)
        if cls is None:
            raise SspError(f"system {system.name}: component {name!r} is a {model} FMU, which is not a native model "
                           f"of this project (fmus/<Name>/model.c): a system FMU links its components from the "
                           f"project's sources")
        want = interface_guid(model, native.native_variables(cls), "native")
        if md.guid != want:
            raise SspError(f"system {system.name}: component {name!r}: {Path(system.fmu_path(system.components[name])).name} "
                           f"is not this build's native {model} (GUID {md.guid}, this build's {want}): rebuild the "
                           f"system with `coulombfmu build`")
        plan = ComponentPlan(name, model, list(cls.variables))
        for vr, v in enumerate(cls.variables):
            # every parameter; an input only where the system gives it a start value (as the master sets it)
            if not (v.causality == "parameter" or (v.causality == "input" and v.name in bound[name])):
                continue
            start = bound[name].get(v.name, v.start)
            origin = system.components[name].origins.get(v.name)
            note = f" (from {Path(origin).name})" if origin and v.name in system.components[name].parameters else ""
            what = v.description if v.causality == "parameter" else f"start value of the input: {v.description}"
            plan.parameters.append((vr, len(variables)))
            variables.append(Variable(f"{name}.{v.name}", "parameter", v.type, v.unit,
                                      f"{name}: {what}{note}", start=start, min=v.min, max=v.max,
                                      exclusive=v.exclusive, choices=dict(v.choices)))
        plans[name] = plan
    for name, rt in master.components.items():
        cls_vars = plans[name].variables
        for kind in ("Real", "Integer", "Boolean"):
            vrs = [vr for vr, v in enumerate(cls_vars) if v.causality == "output" and v.type == kind]
            plans[name].outputs[kind] = (vrs, len(variables))
            for vr in vrs:
                v = cls_vars[vr]
                variables.append(Variable(f"{name}.{v.name}", "output", v.type, v.unit, f"{name}: {v.description}"))
    index = {v.name: vr for vr, v in enumerate(variables)}
    for name, rt in master.components.items():
        for kind, items in rt.inputs.items():
            for dvr, src, svr in items:
                source = index[f"{src}.{plans[src].variables[svr].name}"]
                if kind == "Real":
                    plans[name].real_inputs.append((dvr, source))
                elif kind in ("Integer", "Boolean"):
                    plans[name].discrete_inputs.append((kind, dvr, source))
                else:
                    raise SspError(f"system {system.name}: {name} has a connected {kind} input: a system FMU passes "
                                   f"Real, Integer and Boolean signals")
    return variables, list(plans.values())


def _summary(system_name: str, algorithm: str, step: float, n: int) -> str:
    return (f"The SSP system {system_name} as one FMU: its {n} components linked in, run as `coulombfmu run` runs "
            f"them ({algorithm}, zero-order hold, step {step!r} s)")


# -- the generated C -------------------------------------------------------------------------------------

_FUNCTIONS = (("instantiate", "Instantiate"), ("free_instance", "FreeInstance"),
              ("setup_experiment", "SetupExperiment"), ("enter_initialization_mode", "EnterInitializationMode"),
              ("exit_initialization_mode", "ExitInitializationMode"), ("reset", "Reset"),
              ("set_real", "SetReal"), ("get_real", "GetReal"), ("set_integer", "SetInteger"),
              ("get_integer", "GetInteger"), ("set_boolean", "SetBoolean"), ("get_boolean", "GetBoolean"),
              ("set_string", "SetString"), ("do_step", "DoStep"), ("get_fmu_state", "GetFMUstate"),
              ("set_fmu_state", "SetFMUstate"), ("free_fmu_state", "FreeFMUstate"),
              ("serialized_fmu_state_size", "SerializedFMUstateSize"), ("serialize_fmu_state", "SerializeFMUstate"),
              ("deserialize_fmu_state", "DeSerializeFMUstate"))


def _array(ctype: str, name: str, values: list) -> tuple[str, str]:
    """(definition line, reference) of a static array; "0" for an empty one."""
    if not values:
        return "", "0"
    return f"static const {ctype} {name}[] = {{{', '.join(map(str, values))}}};", name


def system_table_source(system_name: str, plans: list[ComponentPlan], order: list[str], algorithm: str,
                        guids: dict[str, str], step_vr: int) -> str:
    out = [f"/* Generated by coulombfmu {__version__} export-fmu from the SSP system {system_name}: do not edit. */",
           '#include "numerics/numerics.h"', "", '#include "system/container.h"', ""]
    models = sorted({p.model for p in plans})
    for m in models:
        for _, fn in _FUNCTIONS:
            out.append(f"extern fmi2{fn}TYPE {m}_fmi2{fn};")
        out.append(f"static const ComponentModel MODEL_{m} = {{{native.c_string(m)}, {native.c_string(guids[m])},")
        out.append("    " + ", ".join(f"{m}_fmi2{fn}" for _, fn in _FUNCTIONS) + "};")
        out.append("")
    specs = []
    for k, p in enumerate(plans):
        lines = []
        par, par_ref = _array("Binding", f"parameters_{k}",
                              [f"{{{_KINDS[p.variables[cvr].type]}, {cvr}, {svr}}}" for cvr, svr in p.parameters])
        rin, rin_ref = _array("fmi2ValueReference", f"real_input_vrs_{k}", [c for c, _ in p.real_inputs])
        rsrc, rsrc_ref = _array("int", f"real_input_sources_{k}", [s for _, s in p.real_inputs])
        din, din_ref = _array("Binding", f"discrete_inputs_{k}",
                              [f"{{{_KINDS[t]}, {c}, {s}}}" for t, c, s in p.discrete_inputs])
        lines += [par, rin, rsrc, din]
        outs = {}
        for kind in ("Real", "Integer", "Boolean"):
            vrs, first = p.outputs[kind]
            line, ref = _array("fmi2ValueReference", f"{kind.lower()}_output_vrs_{k}", vrs)
            lines.append(line)
            outs[kind] = (len(vrs), first, ref)
        out += [x for x in lines if x]
        specs.append(f"    {{{native.c_string(p.name)}, &MODEL_{p.model}, {len(p.parameters)}, {par_ref}, "
                     f"{len(p.real_inputs)}, {rin_ref}, {rsrc_ref}, {len(p.discrete_inputs)}, {din_ref}, "
                     + ", ".join(f"{n}, {first}, {ref}" for n, first, ref in outs.values()) + "},")
    names = [p.name for p in plans]
    out += ["", "static const ComponentSpec components[] = {", *specs, "};",
            f"static const int order[] = {{{', '.join(str(names.index(n)) for n in order)}}};", "",
            f"const SystemSpec system_spec = {{{native.c_string(system_name)}, {len(plans)}, components, order, "
            f"{int(algorithm == 'jacobi')}, {step_vr}}};", ""]
    return "\n".join(out)


def _unit(include: str) -> bytes:
    return f'/* one translation unit of this component model, with its names renamed (names.h) */\n' \
           f'#include "names.h"\n#include "{include}"\n'.encode()


def _names_header(model: str, symbols: list[str]) -> bytes:
    lines = [f"/* Generated by coulombfmu {__version__}: the external names of {model}'s model and glue, renamed so",
             " * that several component models share one library. The fmi2* functions take the FMI 2.0 standard's",
             f" * prefix (fmi2Functions.h: FMI2_FUNCTION_PREFIX -> {model}_fmi2DoStep, not exported). */",
             f"#define FMI2_FUNCTION_PREFIX {model}_"]
    lines += [f"#define {s} {model}__{s}" for s in symbols]
    return ("\n".join(lines) + "\n").encode()


def defined_symbols(obj: Path) -> set[str]:
    """The external symbols an object file defines (ELF through pyelftools, else lief)."""
    data = obj.read_bytes()
    if data[:4] == b"\x7fELF":
        from elftools.elf.elffile import ELFFile
        with open(obj, "rb") as f:
            tab = ELFFile(f).get_section_by_name(".symtab")
            return {s.name for s in tab.iter_symbols()
                    if s["st_info"]["bind"] in ("STB_GLOBAL", "STB_WEAK") and s["st_shndx"] != "SHN_UNDEF" and s.name}
    import lief
    binary = lief.parse(str(obj))
    names = {s.name for s in binary.symbols if getattr(s, "is_external", False) or getattr(s, "external", False)}
    return {n[1:] if n.startswith("_") else n for n in names}


def stage_system_sources(root: Path, plans: list[ComponentPlan], variables: list[Variable], system_name: str,
                         guid: str, table: str, dest: Path, slaves: dict[str, type],
                         guids: dict[str, str]) -> list[str]:
    """sources/ of a system FMU (``guids``: each component model's FMU GUID); returns the .c files
    <SourceFiles> lists."""
    files = native.runtime_files(root)
    h, c = native.variables_sources(system_name, guid, variables, False, f"the SSP system {system_name}")
    c = c.replace("const ModelInfo model_info = {", '#include "system/container.h"\n\nconst ModelInfo model_info = {')
    c = c.replace("MODEL_DIRECT_FEEDTHROUGH, 0, 0};", "MODEL_DIRECT_FEEDTHROUGH, &container_owned, 0};")
    if "&container_owned" not in c:
        raise ValueError("variables_sources no longer ends model_info as system_fmu expects")
    top = {"variables.h": h.encode(), "variables.c": c.encode(), "system_table.c": table.encode()}
    container = "system/container.c"
    # staged: every file a translation unit includes; compiled directly: the system's own runtime and model,
    # and the kernels (the same for every component); the components' runtime and model through their units
    staged = {container, *native.include_closure(files, {**top, container: files[container]})}
    compiled = {r for r in staged if r.endswith(".c")}
    units: dict[str, list[str]] = {}
    for model in sorted({p.model for p in plans}):
        cls = slaves[model]
        entries = native.model_entries(root / "fmus" / model, model, guids[model], cls)
        closure = native.include_closure(files, entries)
        staged.update(closure)
        compiled.update(r for r in closure if r.endswith(".c") and not r.startswith("runtime/"))
        base = f"components/{model}"
        for rel, data in entries.items():
            (dest / base / rel).parent.mkdir(parents=True, exist_ok=True)
            (dest / base / rel).write_bytes(data)
        per_model = sorted([*(r for r in entries if r.endswith(".c")),
                            *(r for r in closure if r.startswith("runtime/") and r.endswith(".c"))])
        units[model] = []
        for rel in per_model:
            unit = f"{base}/unit_{Path(rel).stem}.c"
            (dest / unit).write_bytes(_unit(rel))
            units[model].append(unit)
    for rel in sorted(staged):
        (dest / rel).parent.mkdir(parents=True, exist_ok=True)
        (dest / rel).write_bytes(files[rel])
    for rel, data in top.items():
        (dest / rel).write_bytes(data)
    # the renames: what a host build of each model's units defines, but its prefixed fmi2* functions
    host = native.host_target()
    with tempfile.TemporaryDirectory(prefix="coulombfmu_names_") as tmp:
        for model, unit_files in units.items():
            (dest / f"components/{model}/names.h").write_bytes(_names_header(model, []))
            objs = native.compile_objects(host, dest, unit_files, Path(tmp) / model)
            symbols = set().union(*(defined_symbols(o) for o in objs.values()))
            # the sources' own names (not what a compiler adds: sanitizers' __odr_asan.x, __asan_*)
            symbols = sorted(s for s in symbols if re.fullmatch(r"[A-Za-z][A-Za-z0-9_]*", s)
                             and not s.startswith(f"{model}_fmi2"))
            (dest / f"components/{model}/names.h").write_bytes(_names_header(model, symbols))
    sources = sorted([*compiled, "variables.c", "system_table.c", *(u for us in units.values() for u in us)])
    return sources


# -- the documentation -------------------------------------------------------------------------------------

def system_readme(system, plans: list[ComponentPlan], variables: list[Variable], algorithm: str, step: float,
                  platforms_built: list[str]) -> str:
    n_par = sum(v.causality == "parameter" for v in variables)
    n_out = sum(v.causality == "output" for v in variables)
    lines = [f"# {system.name} as one FMU", "",
             f"The SSP system {system.name} as a single FMI 2.0 Co-Simulation FMU: its {len(plans)} components "
             f"linked in from their C sources and stepped as `coulombfmu run` steps them ({algorithm}, "
             f"zero-order hold), with the same results bit for bit. Binaries: {', '.join(platforms_built)}; "
             "sources in `sources/` (compile the files `<SourceFiles>` of modelDescription.xml lists, "
             "with `-Isources`).", "",
             "## Stepping", "",
             f"- `step` = {step!r} s: the components' communication step. A doStep of the system FMU must be a "
             "whole number of steps (it runs them all inside the call); any other size is refused with fmi2Discard.",
             f"- Default experiment: {system.start_time!r} s to {system.stop_time!r} s.",
             "- FMU state (get, set, serialize) covers the components' states; fmi2Reset makes a second run equal "
             "the first.", "",
             f"## Parameters ({n_par})", "",
             "Every component's parameters under their SSP names, `component.variable`, fixed (set them before "
             "fmi2ExitInitializationMode; `coulombfmu run --set component.variable=value` sets the same ones). "
             "The system's `.ssv` values are their start values:", "",
             "| parameter | start | unit |", "|---|---|---|"]
    for p in plans:
        comp = system.components[p.name]
        for var in comp.parameters:
            v = next(x for x in variables if x.name == f"{p.name}.{var}")
            lines.append(f"| `{v.name}` | {v.start!r} | {v.unit if v.type == 'Real' else v.type} |")
    lines += ["", f"## Outputs ({n_out})", "",
              "Every Real, Integer and Boolean output of every component under its SSP name (what `coulombfmu run` "
              "records):", "", "| component | model | outputs |", "|---|---|---|"]
    for p in plans:
        outs = [p.variables[vr].name for kind in ("Real", "Integer", "Boolean") for vr in p.outputs[kind][0]]
        shown = ", ".join(f"`{o}`" for o in outs[:8]) + (f", ... ({len(outs)})" if len(outs) > 8 else "")
        lines.append(f"| `{p.name}` | {p.model} | {shown} |")
    lines += ["", "Unconnected component inputs keep their start values, as in `coulombfmu run`.", ""]
    return "\n".join(lines)


# -- the archive --------------------------------------------------------------------------------------------

def _fingerprint(ssp: Path, algorithm: str, step: float | None, rt: native.RuntimeObjects, plan: native.BuildPlan,
                 root: Path) -> str:
    h = hashlib.sha256(f"system recipe {SYSTEM_RECIPE} {__version__} {algorithm} {step!r} {rt.digest}\n".encode())
    for plat, targets in sorted(plan.items()):
        h.update(f"{plat}: {' | '.join(rt.identity(t) for t in targets)}\n".encode())
    h.update(ssp.read_bytes())
    for f in sorted((root / "fmus").glob("*/model.c")):
        h.update(f.read_bytes())
    return h.hexdigest()


def export_system_fmu(ssp: Path, out: Path, algorithm: str = "gauss-seidel", step: float | None = None,
                      coupling: str = "zoh", platforms: list[str] | None = None, root: Path | None = None,
                      force: bool = False, log=print, runtime: native.RuntimeObjects | None = None) -> Path:
    """Write the system FMU of the SSP system ``ssp`` to ``out`` (binaries for ``platforms``, default the host's)."""
    if algorithm not in ALGORITHMS:
        raise SspError(f"algorithm {algorithm!r} is invalid: valid values are {', '.join(ALGORITHMS)}")
    if coupling != "zoh":
        raise SspError(f"coupling {coupling!r}: a system FMU couples its components with the zero-order hold "
                       "(coulombfmu run --coupling extrapolate runs the extrapolated coupling)")
    root = root or project_root()
    ssp, out = Path(ssp), Path(out)
    plan = native.build_plan(platforms)
    rt = runtime or native.RuntimeObjects(root, root / "build" / ".native")
    stamp = out.parent / f".{out.stem}.fingerprint"
    fp = _fingerprint(ssp, algorithm, step, rt, plan, root)
    if not force and out.exists() and stamp.exists() and stamp.read_text() == fp:
        log(f"  {out.name}: up to date")
        return out
    slaves = _slave_classes(root)
    work = Path(tempfile.mkdtemp(prefix="coulombfmu_export_", dir=unpack_root()))
    master = None
    try:
        system = open_system(ssp, work / "ssp")
        h = float(step if step is not None else system.step_size)
        master = Master(system, algorithm)
        variables, plans = _plan_system(master, slaves, h)
        order = list(master.order)
        name = system.name
        experiment = (system.start_time, system.stop_time, h)
        xml0 = model_description_xml(name, "", variables, experiment, __version__, "", flavor=f"system {algorithm}")
        guid = etree.fromstring(xml0).get("guid")
        src = work / "stage" / "sources"
        guids = {p.model: interface_guid(p.model, native.native_variables(slaves[p.model]), "native") for p in plans}
        table = system_table_source(name, plans, order, algorithm, guids, 0)
        sources = stage_system_sources(root, plans, variables, name, guid, table, src, slaves, guids)
        binaries = native.compile_fmu_binaries(rt, plan, src, sources, name, work / "out")
        xml = model_description_xml(name, _summary(name, algorithm, h, len(plans)), variables, experiment,
                                    __version__, f"coulombfmu {__version__} (system FMU, native C)",
                                    flavor=f"system {algorithm}")
        xml = native.with_native_capabilities(xml, sources)
        out.parent.mkdir(parents=True, exist_ok=True)
        part = out.with_suffix(".fmu.part")
        with zipfile.ZipFile(part, "w", zipfile.ZIP_DEFLATED) as z:
            native.write_native_archive(z, xml, binaries, name, src)
            for model in sorted({p.model for p in plans}):
                _copy_resources(system, model, master, z)
            z.writestr("documentation/README.md", system_readme(system, plans, variables, algorithm, h,
                                                                sorted(binaries)))
        part.replace(out)
        stamp.write_text(fp)
        log(f"  {out.name}: built {out} ({len(plans)} components, {algorithm}; native: {', '.join(sorted(binaries))})")
        return out
    finally:
        if master is not None:
            master.close()
        shutil.rmtree(work, ignore_errors=True)


def _copy_resources(system, model: str, master: Master, z: zipfile.ZipFile) -> None:
    """A component model's resources/ as resources/<Model>/ of the system FMU (each component instance is
    given that folder as its fmuResourceLocation)."""
    comp = next(c for c in system.components.values()
                if master.components[c.name].fmu.md.coSimulation.modelIdentifier == model)
    with zipfile.ZipFile(system.fmu_path(comp)) as fz:
        for info in fz.infolist():
            if info.filename.startswith("resources/") and not info.is_dir():
                z.writestr(f"resources/{model}/{info.filename[len('resources/'):]}", fz.read(info))


def build_system_fmus(root: Path | None = None, platforms: list[str] | None = None, force: bool = False,
                      log=print) -> list[Path]:
    """``build/system-fmus/<System>.fmu`` of every ``build/ssp/<System>.ssp`` (Gauss-Seidel)."""
    root = root or project_root()
    rt = native.RuntimeObjects(root, root / "build" / ".native")
    out = []
    for ssp in sorted((root / "build" / "ssp").glob("*.ssp")):
        out.append(export_system_fmu(ssp, root / "build" / "system-fmus" / f"{ssp.stem}.fmu", platforms=platforms,
                                     root=root, force=force, log=log, runtime=rt))
    return out


def single_fmu_ssp(fmu: Path, out: Path, step: float | None = None) -> Path:
    """An SSP system whose one component is the system FMU ``fmu`` (for SSP tools: OMSimulator, libcosim),
    with its default experiment and step."""
    from fmpy import read_model_description
    from ..cosim.ssd import Component, System, pack_ssp, write_ssd
    md = read_model_description(str(fmu))
    de = md.defaultExperiment
    name = md.coSimulation.modelIdentifier
    h = float(step if step is not None else de.stepSize)
    system = System(f"{name}System", {name: Component(name, f"resources/{Path(fmu).name}")}, [],
                    float(de.startTime), float(de.stopTime), h,
                    description=f"the system FMU {Path(fmu).name} as the one component of an SSP system")
    with tempfile.TemporaryDirectory(prefix="coulombfmu_ssp_") as tmp:
        write_ssd(system, Path(tmp))
        return pack_ssp(Path(tmp), Path(fmu).parent, Path(out))


def cached_system_fmu(ssp: Path, algorithm: str = "gauss-seidel", step: float | None = None, log=print) -> Path:
    """The host's system FMU of ``ssp``, exported once per content (the system, the algorithm, the step, the
    native sources and the compiler) into build/.system-fmus/ and reused after (a sweep's workers run it)."""
    root = project_root()
    rt = native.RuntimeObjects(root, root / "build" / ".native")
    fp = _fingerprint(Path(ssp), algorithm, step, rt, native.build_plan(None), root)
    out = root / "build" / ".system-fmus" / f"{Path(ssp).stem}-{fp[:16]}.fmu"
    return export_system_fmu(Path(ssp), out, algorithm, step, root=root, log=log, runtime=rt)
