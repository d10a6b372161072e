"""FMI 3.0 modelDescription.xml from the same variable table as the FMI 2.0 one (groundwork for issue 31).

The variable table (``coulombfmu.fmi.variables``) lists scalars; vectors and matrices are runs of structured
names, ``r[1]`` ... ``r[3]``, ``G_g[1,1]`` ... ``G_g[3,3]`` (row-major), with consecutive value references.
FMI 3.0 declares each run as one array variable (``<Float64 name="r"><Dimension start="3"/>``) whose value
reference is its first element's: the native glue keeps every value in arrays indexed by value reference,
so ``fmi3GetFloat64(vr, nValues = 3)`` is a copy of three consecutive values, and an array's elements are in
FMI 3.0's row-major order already. Integer becomes Int32, Real Float64; units, ranges, starts and
descriptions are the FMI 2.0 description's. FMI 3.0 requires one independent variable: ``time`` takes the
value reference after the table's; a Model Exchange model's event indicators, which FMI 3.0 declares as variables
(``<EventIndicator>`` references one), are the array ``event_indicators`` after it (runtime/fmi3_glue.c computes
them when they are read).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from datetime import datetime, timezone

from lxml import etree

from ..fmi.variables import Variable, xml_literal
from .model_description import LOG_CATEGORIES, _unit_definitions, interface_guid, unit_and_range

#: FMI 2.0 type -> FMI 3.0 element
TYPES = {"Real": "Float64", "Integer": "Int32", "Boolean": "Boolean", "String": "String"}

_ELEMENT = re.compile(r"^(?P<base>[^(]+)\[(?P<index>\d+(?:,\d+)*)\]$")
_DERIVATIVE = re.compile(r"^der\((?P<base>[^(]+)\[(?P<index>\d+(?:,\d+)*)\]\)$")


def _match(name: str):
    """(array name, index string) of an element ``base[i,j]`` or ``der(base[i])`` (as ``der(base)``), or None."""
    m = _ELEMENT.match(name)
    if m:
        return m["base"], m["index"]
    m = _DERIVATIVE.match(name)
    return (f"der({m['base']})", m["index"]) if m else None
_COMPONENT = re.compile(r", (component \d+|row \d+ column \d+)$")


@dataclass
class ArrayVariable:
    """One FMI 3.0 variable: a scalar of the table (``dims`` empty) or a run of its elements."""
    name: str
    value_reference: int
    dims: tuple[int, ...]
    elements: list[Variable]

    @property
    def first(self) -> Variable:
        return self.elements[0]


def _same_kind(a: Variable, b: Variable) -> bool:
    return (a.type, a.causality, a.unit, a.fmi_variability, a.fmi_initial, a.min, a.max, a.derivative is None) == \
           (b.type, b.causality, b.unit, b.fmi_variability, b.fmi_initial, b.min, b.max, b.derivative is None)


def array_variables(variables: list[Variable]) -> list[ArrayVariable]:
    """The table's runs of structured elements ``base[i]`` / ``base[i,j]`` (consecutive, complete, row-major,
    all of one kind) as arrays; every other variable as itself."""
    out: list[ArrayVariable] = []
    k = 0
    while k < len(variables):
        v = variables[k]
        m = _match(v.name)
        if not m:
            out.append(ArrayVariable(v.name, k, (), [v]))
            k += 1
            continue
        base, run = m[0], [v]
        while k + len(run) < len(variables):
            w = variables[k + len(run)]
            mw = _match(w.name)
            if not mw or mw[0] != base or not _same_kind(v, w):
                break
            run.append(w)
        indices = [tuple(int(i) for i in _match(e.name)[1].split(",")) for e in run]
        dims = tuple(max(ix[d] for ix in indices) for d in range(len(indices[0])))
        expected = _row_major(dims)
        if indices != expected:
            # not one array (OrbitalPropagator's X[1..6]: metres, then metres per second): scalars, as named
            # (an open point for FMI 3: such a run wants two arrays of their own names)
            out += [ArrayVariable(e.name, k + j, (), [e]) for j, e in enumerate(run)]
            k += len(run)
            continue
        out.append(ArrayVariable(base, k, dims, run))
        k += len(run)
    return out


def _row_major(dims: tuple[int, ...]) -> list[tuple[int, ...]]:
    out: list[tuple[int, ...]] = [()]
    for n in dims:
        out = [ix + (i,) for ix in out for i in range(1, n + 1)]
    return out


def _description(a: ArrayVariable) -> str:
    text = a.first.full_description
    return _COMPONENT.sub("", text) if a.dims else text


def _start(a: ArrayVariable) -> str | None:
    v = a.first
    if v.start is None or v.fmi_initial == "calculated" or v.type == "String":
        return None
    values = [e.start for e in a.elements]
    if v.type == "Real":
        return " ".join(xml_literal(float(x)) for x in values)
    if v.type == "Boolean":
        return " ".join("true" if x else "false" for x in values)
    return " ".join(str(int(x)) for x in values)


def model_description3_xml(model_name: str, summary: str, variables: list[Variable],
                           experiment: tuple[float, float, float], version: str, generation_tool: str,
                           model_exchange: bool, direct_feedthrough: bool = False,
                           event_indicators: int = 0) -> bytes:
    """The FMI 3.0 modelDescription.xml of a native FMU (Co-Simulation, and Model Exchange if it has it)."""
    arrays = array_variables(variables)
    root = etree.Element("fmiModelDescription", {
        "fmiVersion": "3.0", "modelName": model_name,
        "instantiationToken": interface_guid(model_name, variables, "native-fmi3"),
        "description": summary, "version": version, "generationTool": generation_tool,
        "generationDateAndTime": datetime.now(timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
        "variableNamingConvention": "structured"})
    common = {"modelIdentifier": model_name, "needsExecutionTool": "false",
              "canBeInstantiatedOnlyOncePerProcess": "false", "canGetAndSetFMUState": "true",
              "canSerializeFMUState": "true", "providesDirectionalDerivatives": "false"}
    if model_exchange:
        etree.SubElement(root, "ModelExchange", {**common, "needsCompletedIntegratorStep": "false"})
    etree.SubElement(root, "CoSimulation", {**common, "canHandleVariableCommunicationStepSize": "true",
                                            "providesIntermediateUpdate": "false", "canReturnEarlyAfterIntermediateUpdate": "false",
                                            "hasEventMode": "false"})
    _unit_definitions(root, variables)
    cats = etree.SubElement(root, "LogCategories")
    for name, text in LOG_CATEGORIES.items():
        etree.SubElement(cats, "Category", {"name": name, "description": text})
    start, stop, step = experiment
    etree.SubElement(root, "DefaultExperiment", {"startTime": repr(float(start)), "stopTime": repr(float(stop)),
                                                 "stepSize": repr(float(step))})
    mv = etree.SubElement(root, "ModelVariables")
    time_vr = len(variables)
    etree.SubElement(mv, "Float64", {"name": "time", "valueReference": str(time_vr), "causality": "independent",
                                     "variability": "continuous", "description": "simulation time"})
    vr_of = {a.name: a.value_reference for a in arrays}
    by_element = {e.name: a for a in arrays for e in a.elements}
    for a in arrays:
        v = a.first
        attrs = {"name": a.name, "valueReference": str(a.value_reference), "description": _description(a),
                 "causality": v.causality, "variability": v.fmi_variability}
        if v.fmi_initial is not None:
            attrs["initial"] = v.fmi_initial
        attrs.update(unit_and_range(v))
        s = _start(a)
        if s is not None:
            attrs["start"] = s
        if v.derivative:
            state = by_element[v.derivative]
            attrs["derivative"] = str(state.value_reference)
        el = etree.SubElement(mv, TYPES[v.type], attrs)
        if v.type == "String" and v.start is not None:
            etree.SubElement(el, "Start", {"value": str(v.start)})
        for n in a.dims:
            etree.SubElement(el, "Dimension", {"start": str(n)})
    indicators_vr = time_vr + 1
    if model_exchange and event_indicators:
        z = etree.SubElement(mv, "Float64", {"name": "event_indicators", "valueReference": str(indicators_vr),
                                             "description": "Model Exchange: the event indicators (an event is where "
                                             "one changes sign)", "causality": "local", "variability": "continuous"})
        etree.SubElement(z, "Dimension", {"start": str(int(event_indicators))})
    ms = etree.SubElement(root, "ModelStructure")
    real_inputs = [a for a in arrays if a.first.causality == "input" and a.first.type == "Real"]
    for a in arrays:
        if a.first.causality == "output":
            deps = {"dependencies": " ".join(str(i.value_reference) for i in real_inputs)} \
                if direct_feedthrough else {"dependencies": ""}
            etree.SubElement(ms, "Output", {"valueReference": str(a.value_reference), **deps})
    for a in arrays:
        if a.first.derivative:
            etree.SubElement(ms, "ContinuousStateDerivative", {"valueReference": str(a.value_reference)})
    states = {by_element[v.derivative].name for v in variables if v.derivative}
    for a in arrays:
        v = a.first
        if ((v.causality == "output" or (v.causality == "local" and a.name in states))
                and v.fmi_initial in ("approx", "calculated")) or v.causality == "calculatedParameter" or v.derivative:
            etree.SubElement(ms, "InitialUnknown", {"valueReference": str(a.value_reference)})
    if model_exchange and event_indicators:
        etree.SubElement(ms, "EventIndicator", {"valueReference": str(indicators_vr)})
    del vr_of
    return etree.tostring(root, pretty_print=True, xml_declaration=True, encoding="UTF-8")
