"""SSP 1.0 and 2.0 system structure: the in-memory model, the reader, the writer and the packer.

SSP 2.0 (the systems of FMI 3.0 FMUs, ``build/ssp-fmi3/``) adds array connectors (``ssc:Dimension``) and
connections of whole arrays or of elements (``startIndices`` / ``endIndices``, read as 1-based, one index
per dimension, as FMI 3.0's structured names count), FMI 3.0's type names (``ssc:Float64``, ``ssc:Int32``)
and array parameter values (row-major lists). The in-memory model is the same for both: scalars named
``r[2]``, ``J[1,3]`` (an FMI 3.0 FMU's elements as :mod:`coulombfmu.cosim.fmi3` names them), so the
master runs either the same way.

Only the part of SSP 1.0 these systems use is supported, and anything else is
rejected with the file, the element and the reason: one ``ssd:System`` of
``ssd:Component`` elements (FMUs, ``application/x-fmu-sharedlibrary``) with
typed ``ssd:Connector`` lists, ``ssd:ParameterBindings`` to ``.ssv`` files or
inline ``ssd:ParameterValues``, ``ssd:Connections`` (no transformations), and
a ``ssd:DefaultExperiment`` whose step size comes from the OSP annotation
``osp:FixedStepAlgorithm baseStepSize`` (also what libcosim requires).

Files are written with the literal ``ssd:``, ``ssc:``, ``ssv:`` prefixes,
``.ssv`` files under ``resources/`` and a typed connector on every used port,
which libcosim needs; they validate against the SSP 1.0 schema shipped with FMPy.
"""

from __future__ import annotations

import math
import shutil
import tempfile
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

from lxml import etree

from ..fmi.variables import TYPES, xml_literal

NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
    "osp": "https://opensimulationplatform.com/SSP/OSPAnnotations",
    "oms": "https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd",
    "cf": "https://coulombfmu.org/SSP/Annotations",
}
#: annotation types: OSP's step (libcosim), OMSimulator's (which refuses files without it), ours (poses)
OSP_ANNOTATION, OMS_ANNOTATION, POSE_ANNOTATION = "com.opensimulationplatform", "org.openmodelica", "org.coulombfmu.poses"
#: limits on an .ssp archive: total unpacked size [bytes], and the ratio of a large member's size to its
#: compressed size (real FMUs and SSD files compress 3-10x; a zip bomb 1000x)
MAX_UNPACKED_BYTES = 2 * 1024**3
MAX_COMPRESSION_RATIO = 200


#: SSP 2.0 / FMI 3.0 type elements -> the base type of the in-memory model, and back (the types these FMUs use)
SSP2_TYPES = {"Float64": "Real", "Float32": "Real", "Int32": "Integer", "Int8": "Integer", "UInt8": "Integer",
              "Int16": "Integer", "UInt16": "Integer", "UInt32": "Integer", "Int64": "Integer", "UInt64": "Integer",
              "Boolean": "Boolean", "String": "String", "Real": "Real", "Integer": "Integer"}
SSP2_NAME = {"Real": "Float64", "Integer": "Int32", "Boolean": "Boolean", "String": "String"}


def element_names(name: str, dims: tuple[int, ...]) -> list[str]:
    """``r`` with dimensions (3,) -> r[1], r[2], r[3]; (2, 2) -> J[1,1], J[1,2], J[2,1], J[2,2] (row-major)."""
    if not dims:
        return [name]
    out = [""]
    for n in dims:
        out = [f"{prefix},{i}" if prefix else str(i) for prefix in out for i in range(1, n + 1)]
    return [f"{name}[{ix}]" for ix in out]


def _dimensions(node, where: str) -> tuple[int, ...]:
    dims = []
    for d in node.findall("ssc:Dimension", NS):
        size = d.get("size")
        if size is None or not size.isdigit() or int(size) < 1:
            raise SspError(f"{where}: ssc:Dimension needs a fixed size of at least 1 (size={size!r}; structural "
                           "sizes are not supported)")
        dims.append(int(size))
    return tuple(dims)


class SspError(ValueError):
    """A malformed or unsupported system structure: the message names file, element and problem."""


class UsageError(SspError):
    """A run argument (stop, step, interval, --out, --set) that is invalid: the command line's fault."""


@dataclass
class Component:
    name: str
    source: str                                   # path relative to the .ssd, e.g. resources/X.fmu
    connectors: dict[str, tuple[str, str]] = field(default_factory=dict)   # name -> (kind, type)
    parameters: dict[str, tuple[str, object]] = field(default_factory=dict)  # name -> (type, value)
    units: dict[str, str] = field(default_factory=dict)          # parameter -> unit given in the .ssv
    origins: dict[str, str] = field(default_factory=dict)        # parameter -> the file that set it

    @property
    def fmu_name(self) -> str:
        return Path(self.source).stem


@dataclass(frozen=True)
class Connection:
    start_element: str
    start_connector: str
    end_element: str
    end_connector: str


@dataclass(frozen=True)
class PoseSource:
    """Where a craft's pose on ``/tf`` comes from, declared by the system (``org.coulombfmu.poses``):
    ``position`` the H-frame position output (``craft1.r`` for r[1..3]), ``angle`` the H-frame angle
    about N z (``craft1.theta``; none: H and N coincide), ``attitude`` the N->B quaternion
    (``att1.q``; none: the body axes are taken as H's)."""
    frame: str
    position: str
    angle: str | None = None
    attitude: str | None = None


@dataclass
class System:
    name: str
    components: dict[str, Component]
    connections: list[Connection]
    start_time: float = 0.0
    stop_time: float = 1.0
    step_size: float = 1.0
    description: str = ""
    base_dir: Path | None = None                 # where relative sources resolve
    poses: list[PoseSource] = field(default_factory=list)

    def fmu_path(self, comp: Component) -> Path:
        return (self.base_dir or Path(".")) / comp.source


# -- reading -----------------------------------------------------------------------------------

def cast_value(type_: str, value, where: str):
    """A value (text from a file or the command line, or already typed) as the FMI type, or an SspError."""
    try:
        if type_ == "Real":
            return float(value)
        if type_ == "Integer":
            return int(value)
        if type_ == "Boolean":
            if isinstance(value, bool):
                return value
            if str(value).lower() not in ("true", "false", "1", "0"):
                raise ValueError(value)
            return str(value).lower() in ("true", "1")
        return str(value)
    except ValueError:
        raise SspError(f"{where}: value {value!r} is not a valid {type_}") from None


def _parameter_set(node, where: str, units: dict | None = None) -> dict[str, tuple[str, object]]:
    """An ssv:ParameterSet's values by scalar name; SSP 2.0 array parameters (ssc:Dimension, a row-major list)
    as their elements."""
    params = {}
    ps = node.find("ssv:Parameters", NS)
    if ps is None:
        raise SspError(f"{where}: ssv:ParameterSet has no ssv:Parameters element")
    version2 = node.get("version") == "2.0"
    kinds = SSP2_TYPES if version2 else {t: t for t in TYPES}
    for p in ps.findall("ssv:Parameter", NS):
        name = p.get("name")
        typed = [c for c in p if etree.QName(c).localname in kinds]
        if not name or len(typed) != 1:
            raise SspError(f"{where}: ssv:Parameter {name!r} needs a name and exactly one of {tuple(kinds)}")
        t = kinds[etree.QName(typed[0]).localname]
        dims = _dimensions(p, f"{where}: parameter {name!r}") if version2 else ()
        names = element_names(name, dims)
        texts = typed[0].get("value", "").split() if dims and t != "String" else [typed[0].get("value", "")]
        if len(texts) != len(names):
            raise SspError(f"{where}: parameter {name!r} has {len(texts)} values for its dimensions {dims}")
        for element, text in zip(names, texts):
            params[element] = (t, cast_value(t, text, f"{where}: parameter {element!r}"))
            if units is not None and typed[0].get("unit"):
                units[element] = typed[0].get("unit")
    return params


def read_ssd(path: Path) -> System:
    """The system of an .ssd file (with its .ssv bindings), checked for what this master supports."""
    path = Path(path)
    try:
        root = etree.parse(str(path)).getroot()
    except (OSError, etree.XMLSyntaxError) as exc:
        raise SspError(f"{path}: cannot read the system structure: {exc}") from None
    where = str(path)
    if etree.QName(root).localname != "SystemStructureDescription":
        raise SspError(f"{where}: root element is {root.tag!r}, expected ssd:SystemStructureDescription")
    systems = root.findall("ssd:System", NS)
    if len(systems) != 1:
        raise SspError(f"{where}: expected one ssd:System, found {len(systems)}")
    sysel = systems[0]
    comps: dict[str, Component] = {}
    arrays: dict[tuple[str, str], list[str]] = {}    # SSP 2.0: (component, array connector) -> its elements
    if root.get("version") not in ("1.0", "2.0"):
        raise SspError(f"{where}: SSP version {root.get('version')!r} is not supported (1.0 and 2.0 are)")
    elements = sysel.find("ssd:Elements", NS)
    for el in (list(elements) if elements is not None else []):
        comp = _read_component(el, path, arrays if root.get("version") == "2.0" else None)
        if comp.name in comps:
            raise SspError(f"{where}: two components are named {comp.name!r}")
        comps[comp.name] = comp
    cel = sysel.find("ssd:Connections", NS)
    conns = [conn for c in (cel.findall("ssd:Connection", NS) if cel is not None else [])
             for conn in _read_connections(c, comps, where, arrays)]
    fed: dict[tuple[str, str], Connection] = {}
    for c in conns:
        first = fed.setdefault((c.end_element, c.end_connector), c)
        if first is not c:
            raise SspError(f"{where}: input {c.end_element}.{c.end_connector} has two connections, from "
                           f"{first.start_element}.{first.start_connector} and {c.start_element}.{c.start_connector}: "
                           "an input takes one source")
    start, stop, step = _read_experiment(root, where)
    return System(sysel.get("name") or root.get("name"), comps, conns, start, stop, step,
                  sysel.get("description", ""), path.parent, _read_poses(sysel, comps, where))


def _read_poses(sysel, comps: dict[str, Component], where: str) -> list[PoseSource]:
    poses = []
    for ann in sysel.findall(f"ssd:Annotations/ssc:Annotation[@type='{POSE_ANNOTATION}']", NS):
        for p in ann.findall("cf:Poses/cf:Pose", NS):
            pose = PoseSource(p.get("frame", ""), p.get("position", ""), p.get("angle"), p.get("attitude"))
            for what in (pose.position, pose.angle, pose.attitude):
                if what is not None and what.split(".", 1)[0] not in comps:
                    raise SspError(f"{where}: pose {pose.frame!r}: {what!r} names no component of the system")
            poses.append(pose)
    return poses


def _read_component(el, path: Path, arrays: dict | None = None) -> Component:
    """One ssd:Component; ``arrays`` (SSP 2.0) receives its array connectors' element names."""
    where = str(path)
    tag = etree.QName(el).localname
    if tag != "Component":
        raise SspError(f"{where}: element ssd:{tag} {el.get('name')!r} is not supported (only FMU components)")
    name, source = el.get("name"), el.get("source")
    if not name or not source:
        raise SspError(f"{where}: ssd:Component needs name and source attributes")
    if el.get("type", "application/x-fmu-sharedlibrary") != "application/x-fmu-sharedlibrary":
        raise SspError(f"{where}: component {name!r} has type {el.get('type')!r}: only FMUs are supported")
    comp = Component(name, source)
    cons = el.find("ssd:Connectors", NS)
    kinds = SSP2_TYPES if arrays is not None else {t: t for t in TYPES}
    for c in (cons.findall("ssd:Connector", NS) if cons is not None else []):
        typed = [t for t in c if etree.QName(t).localname in kinds]
        if len(typed) != 1:
            raise SspError(f"{where}: connector {name}.{c.get('name')} needs exactly one ssc type element "
                           f"({', '.join('ssc:' + t for t in kinds)})")
        t = kinds[etree.QName(typed[0]).localname]
        dims = _dimensions(c, f"{where}: connector {name}.{c.get('name')}") if arrays is not None else ()
        names = element_names(c.get("name"), dims)
        if arrays is not None:
            arrays[(name, c.get("name"))] = names
        for element in names:
            comp.connectors[element] = (c.get("kind"), t)
    pb = el.find("ssd:ParameterBindings", NS)
    for binding in (pb.findall("ssd:ParameterBinding", NS) if pb is not None else []):
        values, origin = _read_binding(binding, name, path, comp.units)
        comp.parameters.update(values)
        comp.origins.update({k: origin for k in values})
    return comp


def _read_binding(binding, component: str, path: Path, units: dict) -> tuple[dict, str]:
    """(parameters, the file they come from) of one ssd:ParameterBinding."""
    where = str(path)
    src = binding.get("source")
    if src:
        ssv = path.parent / src
        try:
            ssv_root = etree.parse(str(ssv), etree.XMLParser(resolve_entities=False, no_network=True)).getroot()
        except (OSError, etree.XMLSyntaxError) as exc:
            raise SspError(f"{where}: component {component!r} parameter binding {src!r}: {exc}") from None
        return _parameter_set(ssv_root, str(ssv), units), str(ssv)
    pv = binding.find("ssd:ParameterValues/ssv:ParameterSet", NS)
    if pv is None:
        raise SspError(f"{where}: component {component!r}: ssd:ParameterBinding without source or values")
    return _parameter_set(pv, f"{where}: component {component!r}", units), where


def _read_connections(c, comps: dict[str, Component], where: str, arrays: dict) -> list[Connection]:
    """One ssd:Connection as the scalar connections it makes: SSP 2.0 connects whole arrays element by element,
    or the elements startIndices / endIndices name (1-based, one index per dimension)."""
    ends = []
    for role in ("start", "end"):
        elem, con, indices = c.get(f"{role}Element"), c.get(f"{role}Connector"), c.get(f"{role}Indices")
        names = arrays.get((elem, con))
        if names is None:
            if indices:
                raise SspError(f"{where}: connection {role} {elem}.{con} gives {role}Indices, but it is no array "
                               "connector")
            ends.append((elem, [con]))
        elif indices:
            element = f"{con}[{','.join(indices.split())}]"
            if element not in names:
                raise SspError(f"{where}: connection {role} {elem}.{con} {role}Indices {indices!r}: no such element "
                               f"(the connector has {len(names)})")
            ends.append((elem, [element]))
        else:
            ends.append((elem, names))
    (se, starts), (ee, stops) = ends
    if len(starts) != len(stops):
        raise SspError(f"{where}: connection {se}.{c.get('startConnector')} -> {ee}.{c.get('endConnector')} joins "
                       f"{len(starts)} elements to {len(stops)}")
    return [_read_connection(c, comps, where, (se, a, ee, b)) for a, b in zip(starts, stops)]


def _read_connection(c, comps: dict[str, Component], where: str, ends: tuple | None = None) -> Connection:
    if len(c):
        raise SspError(f"{where}: connection {c.get('startElement')}.{c.get('startConnector')} -> "
                       f"{c.get('endElement')}.{c.get('endConnector')}: transformations are not supported")
    conn = Connection(*(ends or (c.get("startElement"), c.get("startConnector"), c.get("endElement"),
                                 c.get("endConnector"))))
    for elem, con, role in ((conn.start_element, conn.start_connector, "start"),
                            (conn.end_element, conn.end_connector, "end")):
        if elem not in comps:
            raise SspError(f"{where}: connection {role} element {elem!r} is not a component of the system")
        if con not in comps[elem].connectors:
            raise SspError(f"{where}: connection {role} connector {elem}.{con} is not declared in ssd:Connectors")
    ks, ts = comps[conn.start_element].connectors[conn.start_connector]
    ke, te = comps[conn.end_element].connectors[conn.end_connector]
    label = f"{conn.start_element}.{conn.start_connector} -> {conn.end_element}.{conn.end_connector}"
    if ts != te:
        raise SspError(f"{where}: connection {conn.start_element}.{conn.start_connector} ({ts}) -> "
                       f"{conn.end_element}.{conn.end_connector} ({te}): type mismatch")
    if ks not in ("output",) or ke not in ("input",):
        raise SspError(f"{where}: connection {label} must go from an output to an input (kinds {ks!r} -> {ke!r})")
    return conn


def _time(text, what: str, where: str) -> float:
    try:
        value = float(text)
    except (TypeError, ValueError):
        raise SspError(f"{where}: {what} = {text!r} is not a number") from None
    if not math.isfinite(value):
        raise SspError(f"{where}: {what} = {text!r} is invalid: valid range is finite")
    return value


def _read_experiment(root, where: str) -> tuple[float, float, float]:
    start, stop, step = 0.0, 1.0, None
    de = root.find("ssd:DefaultExperiment", NS)
    if de is not None:
        start = _time(de.get("startTime", "0"), "ssd:DefaultExperiment startTime", where)
        stop = _time(de.get("stopTime", "1"), "ssd:DefaultExperiment stopTime", where)
        fsa = de.find("ssd:Annotations/ssc:Annotation/osp:Algorithm/osp:FixedStepAlgorithm", NS)
        if fsa is not None and fsa.get("baseStepSize") is not None:
            step = _time(fsa.get("baseStepSize"), "osp:FixedStepAlgorithm baseStepSize", where)
            if not step > 0:
                raise SspError(f"{where}: osp:FixedStepAlgorithm baseStepSize = {step!r} s is invalid: valid "
                               "range is (0, inf)")
    if step is None:
        raise SspError(f"{where}: ssd:DefaultExperiment needs an osp:FixedStepAlgorithm baseStepSize annotation "
                       "(the communication step)")
    if start < 0:
        raise SspError(f"{where}: ssd:DefaultExperiment startTime = {start!r} s is invalid: valid range is [0, inf) "
                       "(recordings count time in unsigned nanoseconds from 0)")
    if stop < start:
        raise SspError(f"{where}: ssd:DefaultExperiment stopTime = {stop!r} s is before startTime = {start!r} s")
    return start, stop, step


def open_system(path: Path, workdir: Path | None = None) -> System:
    """An .ssp archive (extracted into ``workdir`` or a temporary folder) or an .ssd beside its resources."""
    path = Path(path)
    if not path.exists():
        raise SspError(f"{path}: no such file")
    if path.suffix == ".ssp":
        target = Path(workdir or tempfile.mkdtemp(prefix="coulombfmu_ssp_"))
        try:
            with zipfile.ZipFile(path) as z:
                _check_archive(z, path)
                z.extractall(target)
        except zipfile.BadZipFile as exc:
            raise SspError(f"{path}: not an SSP archive ({exc})") from None
        ssd = target / "SystemStructure.ssd"
        if not ssd.exists():
            raise SspError(f"{path}: the archive has no SystemStructure.ssd at its root")
        return read_ssd(ssd)
    return read_ssd(path)


def _check_archive(z: zipfile.ZipFile, path: Path) -> None:
    """Refuse an archive that would unpack to more than MAX_UNPACKED_BYTES or holds a member
    compressed more than MAX_COMPRESSION_RATIO times (a zip bomb), before unpacking anything."""
    total = 0
    for info in z.infolist():
        total += info.file_size
        if info.file_size > 1024**2 and info.file_size > MAX_COMPRESSION_RATIO * max(info.compress_size, 1):
            raise SspError(f"{path}: member {info.filename!r} unpacks to {info.file_size} bytes from "
                           f"{info.compress_size}: a compression ratio over {MAX_COMPRESSION_RATIO} is refused")
    if total > MAX_UNPACKED_BYTES:
        raise SspError(f"{path}: unpacks to {total} bytes, more than the {MAX_UNPACKED_BYTES} this master accepts")


#: the SSP 2.0 schemas (modelica/ssp-standard v2.0, BSD 2-Clause: data/ssp-2.0/LICENSE.txt)
SSP2_SCHEMA_DIR = Path(__file__).resolve().parents[1] / "data" / "ssp-2.0"


def validate_schema(path: Path, schema_file: str = "SystemStructureDescription.xsd") -> list[str]:
    """Problems found by the schema of the file's SSP version (empty when valid): SSP 1.0's as FMPy ships it,
    SSP 2.0's from modelica/ssp-standard v2.0 (``schema_file``: the .ssv schema for a parameter file)."""
    import fmpy
    doc = etree.parse(str(path))
    version2 = doc.getroot().get("version") == "2.0"
    schema_dir = SSP2_SCHEMA_DIR if version2 else Path(fmpy.__file__).parent / "ssp" / "schema"
    schema = etree.XMLSchema(etree.parse(str(schema_dir / schema_file)))
    return [] if schema.validate(doc) else [str(e) for e in schema.error_log]


# -- writing -----------------------------------------------------------------------------------

def _q(prefix: str, tag: str) -> str:
    return f"{{{NS[prefix]}}}{tag}"


def _system_annotations(sysel, system: System) -> None:
    """OMSimulator's fixed-step master (without it OMSimulator 3.0 refuses the file: "Unable to add
    System"), and the craft poses the recorder draws on /tf."""
    anns = etree.SubElement(sysel, _q("ssd", "Annotations"))
    oms = etree.SubElement(etree.SubElement(anns, _q("ssc", "Annotation"), type=OMS_ANNOTATION),
                           _q("oms", "Annotations"), nsmap={"oms": NS["oms"]})
    etree.SubElement(etree.SubElement(oms, _q("oms", "SimulationInformation")), _q("oms", "FixedStepMaster"),
                     description="oms-ma", stepSize=xml_literal(float(system.step_size)), relativeTolerance="1e-6")
    if system.poses:
        ann = etree.SubElement(anns, _q("ssc", "Annotation"), type=POSE_ANNOTATION)
        poses = etree.SubElement(ann, _q("cf", "Poses"), nsmap={"cf": NS["cf"]})   # an annotation holds one element
        for p in system.poses:
            attrs = {"frame": p.frame, "position": p.position, **({"angle": p.angle} if p.angle else {}),
                     **({"attitude": p.attitude} if p.attitude else {})}
            etree.SubElement(poses, _q("cf", "Pose"), attrs)


@dataclass(frozen=True)
class ArrayElement:
    """Where a scalar of the in-memory model is in an FMI 3.0 FMU (SSP 2.0 writing): its array, the array's
    dimensions and FMI 3.0 type, its row-major position, and the array's start values (row-major texts)."""
    array: str
    dims: tuple[int, ...]
    type3: str
    index: int
    starts: tuple[str, ...]


def _connections2(cel, system: System, arrays: dict[str, dict[str, ArrayElement]]) -> None:
    """The scalar connections as SSP 2.0 connections: a run that joins every element of one array to every
    element of another, in order, is one connection of the two arrays; any other element is connected alone,
    with its 1-based indices."""
    conns, k = system.connections, 0
    while k < len(conns):
        c = conns[k]
        a, b = arrays[c.start_element][c.start_connector], arrays[c.end_element][c.end_connector]
        n = len(element_names("x", a.dims))
        run = conns[k:k + n]
        whole = (a.dims and a.dims == b.dims and a.index == 0 and b.index == 0 and len(run) == n and all(
            r.start_element == c.start_element and r.end_element == c.end_element
            and arrays[r.start_element][r.start_connector] == ArrayElement(a.array, a.dims, a.type3, i, a.starts)
            and arrays[r.end_element][r.end_connector] == ArrayElement(b.array, b.dims, b.type3, i, b.starts)
            for i, r in enumerate(run)))
        attrs = {"startElement": c.start_element, "startConnector": a.array, "endElement": c.end_element,
                 "endConnector": b.array}
        if not whole:
            for role, e, name in (("start", a, c.start_connector), ("end", b, c.end_connector)):
                if e.dims:
                    attrs[f"{role}Indices"] = " ".join(name[name.rindex("[") + 1:-1].split(","))
        etree.SubElement(cel, _q("ssd", "Connection"), attrs)
        k += n if whole else 1


def _parameters2(comp: Component, table: dict[str, ArrayElement]) -> list[tuple[str, str, tuple[int, ...], str]]:
    """(name, FMI 3.0 type, dims, value list text) per array or scalar a component's parameters touch: an array
    of which only some elements are given gets the FMU's start values for the others."""
    out: dict[str, list] = {}
    for pname, (t, v) in comp.parameters.items():
        e = table[pname]
        if e.array not in out:
            out[e.array] = [e.type3, e.dims, list(e.starts)]
        out[e.array][2][e.index] = xml_literal(v)
    return [(name, t3, dims, " ".join(values)) for name, (t3, dims, values) in out.items()]


def write_ssd(system: System, folder: Path, arrays: dict[str, dict[str, ArrayElement]] | None = None) -> list[Path]:
    """Write SystemStructure.ssd and resources/<component>.ssv into ``folder``; returns the files. ``arrays``
    (per component: each scalar's :class:`ArrayElement` in its FMI 3.0 FMU) writes SSP 2.0: array connectors,
    connections of whole arrays where the scalars make them, array parameter values."""
    folder = Path(folder)
    (folder / "resources").mkdir(parents=True, exist_ok=True)
    version = "2.0" if arrays is not None else "1.0"
    nsmap = {k: NS[k] for k in ("ssd", "ssc", "ssv", "osp")}
    root = etree.Element(_q("ssd", "SystemStructureDescription"), nsmap=nsmap, version=version, name=system.name)
    sysel = etree.SubElement(root, _q("ssd", "System"), name=system.name)
    if system.description:
        sysel.set("description", system.description)
    elements = etree.SubElement(sysel, _q("ssd", "Elements"))
    files = [folder / "SystemStructure.ssd"]
    for comp in system.components.values():
        el = etree.SubElement(elements, _q("ssd", "Component"), name=comp.name, source=comp.source,
                              type="application/x-fmu-sharedlibrary")
        cons = etree.SubElement(el, _q("ssd", "Connectors"))
        table = arrays[comp.name] if arrays is not None else None
        written = set()
        for cname, (kind, t) in comp.connectors.items():
            if table is None:
                c = etree.SubElement(cons, _q("ssd", "Connector"), name=cname, kind=kind)
                etree.SubElement(c, _q("ssc", t))
                continue
            e = table[cname]
            if e.array in written:
                continue
            written.add(e.array)
            c = etree.SubElement(cons, _q("ssd", "Connector"), name=e.array, kind=kind)
            etree.SubElement(c, _q("ssc", e.type3))
            for n in e.dims:
                etree.SubElement(c, _q("ssc", "Dimension"), size=str(n))
        if comp.parameters:
            pb = etree.SubElement(el, _q("ssd", "ParameterBindings"))
            ssv_name = f"resources/{comp.name}.ssv"
            etree.SubElement(pb, _q("ssd", "ParameterBinding"), source=ssv_name)
            ps = etree.Element(_q("ssv", "ParameterSet"), nsmap={"ssv": NS["ssv"], "ssc": NS["ssc"]},
                               version=version, name=f"{comp.name} parameters")
            params = etree.SubElement(ps, _q("ssv", "Parameters"))
            if table is None:
                for pname, (t, v) in comp.parameters.items():
                    p = etree.SubElement(params, _q("ssv", "Parameter"), name=pname)
                    etree.SubElement(p, _q("ssv", t), value=xml_literal(v))
            else:
                for pname, t3, dims, value in _parameters2(comp, table):
                    p = etree.SubElement(params, _q("ssv", "Parameter"), name=pname)
                    etree.SubElement(p, _q("ssv", t3), value=value)
                    for n in dims:
                        etree.SubElement(p, _q("ssc", "Dimension"), size=str(n))
            ssv_path = folder / ssv_name
            ssv_path.write_bytes(etree.tostring(ps, pretty_print=True, xml_declaration=True, encoding="UTF-8"))
            files.append(ssv_path)
    if system.connections:
        cel = etree.SubElement(sysel, _q("ssd", "Connections"))
        if arrays is not None:
            _connections2(cel, system, arrays)
        for c in system.connections if arrays is None else []:
            etree.SubElement(cel, _q("ssd", "Connection"), startElement=c.start_element,
                             startConnector=c.start_connector, endElement=c.end_element, endConnector=c.end_connector)
    _system_annotations(sysel, system)
    de = etree.SubElement(root, _q("ssd", "DefaultExperiment"), startTime=xml_literal(float(system.start_time)),
                          stopTime=xml_literal(float(system.stop_time)))
    ann = etree.SubElement(etree.SubElement(de, _q("ssd", "Annotations")), _q("ssc", "Annotation"),
                           type=OSP_ANNOTATION)
    etree.SubElement(etree.SubElement(ann, _q("osp", "Algorithm")), _q("osp", "FixedStepAlgorithm"),
                     baseStepSize=xml_literal(float(system.step_size)))
    files[0].write_bytes(etree.tostring(root, pretty_print=True, xml_declaration=True, encoding="UTF-8"))
    return files


def pack_ssp(system_dir: Path, fmu_dir: Path, out: Path) -> Path:
    """Zip an ssp/<System> folder and the FMUs its components use into ``out`` (SSP 1.0 layout)."""
    system = read_ssd(Path(system_dir) / "SystemStructure.ssd")
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_suffix(".ssp.part")
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
        for f in sorted(Path(system_dir).rglob("*")):
            if f.is_file() and f.suffix in (".ssd", ".ssv", ".md"):
                z.write(f, f.relative_to(system_dir))
        for source in sorted({c.source for c in system.components.values()}):
            fmu = Path(fmu_dir) / Path(source).name
            if not fmu.exists():
                raise SspError(f"{system_dir}: component source {source!r} needs {fmu}, which was not built")
            z.write(fmu, source)
    tmp.replace(out)
    return out
