"""An FMI 3.0 FMU as the master sees every FMU: scalars of the FMI 2.0 base types.

The master connects, records and sets values one scalar at a time (``r[2]``, ``G_g[1,3]``: the names of
the FMI 2.0 convention, which SSP 1.0 connects and the recorder stores); FMI 3.0 declares a vector or matrix
as one array variable (``r``, dimension 3) and moves it whole: ``fmi3GetFloat64(vr, nValues)`` returns
every element of each array asked for. :class:`Elements` lists each element as a scalar of its own, with a
key of its own (its index in the list, FMI 2.0's place of a value reference) and the FMI 2.0 type name of its
array's type (Float64 -> Real, the integer types -> Integer), and turns a get or set of scalars into one call
on the arrays that hold them: a get reads the arrays and picks the elements, a set writes whole arrays (an
array of which only some elements are set is read first, so the others keep their values).

Element ``k`` of an array with dimensions ``(n1, n2)`` is named ``name[i,j]`` with ``k = (i-1) n2 + (j-1)``
(FMI 3.0 §2.4.7.6: arrays are serialized row-major), 1-based as FMI 2.0's structured names.
"""

from __future__ import annotations

import ctypes
from dataclasses import dataclass, field

import numpy as np
from fmpy.fmi3 import fmi3Boolean, fmi3Float64, fmi3Int32, fmi3ValueReference

#: FMI 3.0 type -> the FMI 2.0 base type its elements are in the master (and SSP 1.0 / the .ssv files)
BASE_TYPE = {"Float64": "Real", "Float32": "Real", "Int32": "Integer", "Int16": "Integer", "Int8": "Integer",
             "UInt32": "Integer", "UInt16": "Integer", "UInt8": "Integer", "Int64": "Integer", "UInt64": "Integer",
             "Boolean": "Boolean", "String": "String", "Enumeration": "Integer"}
#: the calls and ctypes the master's batched gets and sets use, per base type (FMI 3.0's own types)
CALLS = {"Real": ("fmi3GetFloat64", "fmi3SetFloat64", fmi3Float64),
         "Integer": ("fmi3GetInt32", "fmi3SetInt32", fmi3Int32),
         "Boolean": ("fmi3GetBoolean", "fmi3SetBoolean", fmi3Boolean),
         "String": ("fmi3GetString", "fmi3SetString", ctypes.c_char_p)}


@dataclass
class Element:
    """One scalar of an FMI 3.0 FMU as the master uses FMPy's FMI 2.0 ScalarVariable: name, base type, causality,
    variability, start, unit, description; ``valueReference`` is its key among the elements."""
    name: str
    type: str
    causality: str
    variability: str
    start: object
    unit: str | None
    description: str | None
    valueReference: int
    declaredType: object = None
    array_vr: int = 0              # the FMI 3.0 variable's value reference
    offset: int = 0                # row-major position in it
    size: int = 1                  # its number of elements


def _element_names(name: str, shape: tuple[int, ...]) -> list[str]:
    if not shape:
        return [name]
    return [f"{name}[{','.join(str(i + 1) for i in index)}]" for index in np.ndindex(*shape)]


def _starts(v, n: int) -> list:
    if v.start is None:
        return [None] * n
    text = v.start if isinstance(v.start, str) else " ".join(map(str, np.atleast_1d(v.start)))
    if v.type == "String":
        return [v.start] * n
    parts = text.split()
    return (parts + [parts[-1]] * n)[:n] if parts else [None] * n


def array_elements(md3) -> dict[str, tuple[str, tuple[int, ...], str, int, tuple[str, ...]]]:
    """Every element of an FMI 3.0 model description: name -> (its variable, the variable's dimensions and type,
    its row-major position, the variable's start values as texts) -- what an SSP 2.0 file of it needs."""
    out = {}
    for v in md3.modelVariables:
        if v.type not in BASE_TYPE or v.causality == "independent":
            continue
        shape = tuple(int(d.start) for d in v.dimensions) if v.dimensions else ()
        names = _element_names(v.name, shape)
        starts = tuple("" if x is None else (x if isinstance(x, str) else str(x)) for x in _starts(v, len(names)))
        for k, name in enumerate(names):
            out[name] = (v.name, shape, v.type, k, starts)
    return out


@dataclass
class Plan:
    """One prepared get or set of some elements: the arrays that hold them and where each element is."""
    vrs: object                    # fmi3ValueReference array of the arrays
    n_vrs: int
    buf: object                    # ctypes buffer of every element of those arrays
    n_values: int
    positions: np.ndarray          # where each asked-for element is in buf
    whole: bool                    # every element of the arrays is asked for (a set needs no read first)
    view: np.ndarray | None = field(default=None)    # buf as numpy (Real)


class Elements:
    """The scalars of an FMI 3.0 FMU (see the module's docstring) and its batched calls on them."""

    def __init__(self, md3, slave):
        self.slave = slave
        self.variables: list[Element] = []
        for v in md3.modelVariables:
            if v.type not in BASE_TYPE or v.causality == "independent":
                continue
            shape = tuple(int(d.start) for d in v.dimensions) if v.dimensions else ()
            names = _element_names(v.name, shape)
            for k, (name, start) in enumerate(zip(names, _starts(v, len(names)))):
                self.variables.append(Element(name, BASE_TYPE[v.type], v.causality, v.variability, start, v.unit,
                                              v.description, len(self.variables), v.declaredType, v.valueReference,
                                              k, len(names)))
        self._plans: dict[tuple, Plan] = {}

    def plan(self, kind: str, keys) -> Plan:
        key = (kind, tuple(keys))
        found = self._plans.get(key)
        if found is not None:
            return found
        ctype = CALLS[kind][2]
        arrays: dict[int, int] = {}                    # array vr -> its first position in buf
        sizes: dict[int, int] = {}
        total = 0
        for k in keys:
            e = self.variables[k]
            if e.array_vr not in arrays:
                arrays[e.array_vr], sizes[e.array_vr] = total, e.size
                total += e.size
        positions = np.array([arrays[self.variables[k].array_vr] + self.variables[k].offset for k in keys],
                             dtype=np.intp)
        whole = len(set(keys)) == total
        buf = (ctype * max(total, 1))()
        plan = Plan((fmi3ValueReference * max(len(arrays), 1))(*arrays), len(arrays), buf, total, positions, whole,
                    np.frombuffer(buf, dtype=np.float64) if kind == "Real" else None)
        self._plans[key] = plan
        return plan

    # -- the calls, with FMI 2.0's shape (instance, keys, n, buffer) -> status --------------------------------

    def _raw(self, name: str):
        """The FMU's own function without FMPy's argument conversion (every argument a prepared ctypes object:
        FMPy's argtypes cost fmi3DoStep's eight arguments 1.2 us a call, tools/bench_fmi3.py)."""
        f = getattr(ctypes.CDLL(None, handle=self.slave.dll._handle), name)
        f.restype = ctypes.c_int
        return f

    def prepared(self, kind: str, op: str, keys: list[int], buf) -> tuple:
        """(function, arguments) for the master's hot loop (``function(*arguments)`` -> status), the scalars
        `keys` from or into the ctypes array `buf`: when the arrays asked for hold exactly those elements, in
        order (every output; every input of an array), fmi3Get/SetXXX itself on `buf`; else a function that
        goes through the plan's buffer (Real: numpy; other types: :meth:`get` / :meth:`set`)."""
        keys = list(keys)
        p = self.plan(kind, keys)
        identity = len(keys) == p.n_values and bool(np.array_equal(p.positions, np.arange(len(keys))))
        if (kind != "Real" and not identity) or kind == "String":
            return (self.get if op == "get" else self.set), (kind, keys, buf)
        get, put = self._raw(CALLS[kind][0]), self._raw(CALLS[kind][1])
        args = (ctypes.c_void_p(self.slave.component), p.vrs, ctypes.c_size_t(p.n_vrs))
        nv = ctypes.c_size_t(p.n_values)
        if identity:
            return (get if op == "get" else put), (*args, buf, nv)
        pos, inner, outer = p.positions, p.view, np.ctypeslib.as_array(buf)

        def get_some():
            status = get(*args, p.buf, nv)
            if status <= 1:
                inner.take(pos, out=outer)
            return status

        def set_some():
            if not p.whole:
                status = get(*args, p.buf, nv)
                if status > 1:
                    return status
            inner[pos] = outer
            return put(*args, p.buf, nv)
        return (get_some if op == "get" else set_some), ()

    def prepared_step(self, flags, last) -> tuple:
        """(fmi3DoStep, noSetFMUStatePriorToCurrentPoint = true, (its output arguments)) as the master calls a
        step: ``f(instance, t, h, one, *extra)``, t and h ctypes doubles."""
        refs = tuple(ctypes.byref(x) for x in flags) + (ctypes.byref(last),)
        return self._raw("fmi3DoStep"), fmi3Boolean(True), refs

    def get(self, kind: str, keys: list[int], out) -> int:
        """The elements ``keys`` into ``out`` (a ctypes array or list of len(keys)); the FMI status."""
        p = self.plan(kind, keys)
        f = self.slave._functions[CALLS[kind][0]]
        status = f(self.slave.component, p.vrs, p.n_vrs, p.buf, p.n_values)
        if status > 1:
            return status
        if p.view is not None and isinstance(out, np.ndarray):
            p.view.take(p.positions, out=out)
        else:
            for i, at in enumerate(p.positions):
                out[i] = p.buf[at]
        return status

    def set(self, kind: str, keys: list[int], values) -> int:
        """The elements ``keys`` to ``values``, their arrays written whole (read first if not all of an array is
        set); the FMI status."""
        p = self.plan(kind, keys)
        get_name, set_name = CALLS[kind][0], CALLS[kind][1]
        c = self.slave.component
        if not p.whole:
            status = self.slave._functions[get_name](c, p.vrs, p.n_vrs, p.buf, p.n_values)
            if status > 1:
                return status
        if p.view is not None:
            p.view[p.positions] = values
        else:
            for at, value in zip(p.positions, values):
                p.buf[at] = value.encode() if kind == "String" and isinstance(value, str) else value
        return self.slave._functions[set_name](c, p.vrs, p.n_vrs, p.buf, p.n_values)
