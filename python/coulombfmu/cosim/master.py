"""The co-simulation master: fixed-step Gauss-Seidel or Jacobi over FMPy's FMU2Slave.

:func:`run_system` combines three separate pieces, as libcosim does: the
system model (``ssd``), the stepping algorithm (:class:`Master`) and an
observer (:class:`recorder.McapRecorder`).

- Every component is an ``fmpy.fmi2.FMU2Slave`` (through
  :class:`coulombfmu.cosim.fmu.LoadedFmu`, which also captures the FMU log).
- Initialization: setupExperiment, enterInitializationMode, the parameter and
  start values of the .ssv files and ``--set`` overrides, exitInitializationMode;
  then one exchange of outputs to inputs in dependency order, so that the first
  step starts from consistent inputs (libcosim instead iterates initial values
  in initialization mode, which these FMUs support by computing provisional
  outputs there).
- Stepping with communication step h from the integer step count (t_k = t0 + k h):
  **Jacobi** sets every input from the outputs at t_k and steps every component
  (libcosim's fixed-step algorithm); **Gauss-Seidel** steps the components in
  topological order of the connections, each taking the newest outputs. Edges
  into components without direct feedthrough (their ModelStructure outputs
  depend on no input) do not constrain the order; a cycle among
  direct-feedthrough components is an algebraic loop and is reported.
- Coupling of Real inputs into components with state (no direct feedthrough):
  ``coupling="zoh"`` (default, what libcosim and most masters do) holds the
  source's latest output over the step, a first-order error in h;
  ``coupling="extrapolate"`` gives them the source's signal at the step's
  midpoint t_k + h/2, linearly extrapolated (or, for a source Gauss-Seidel has
  already stepped, interpolated) from its last two communication points, which
  makes the integral of the input over the step, and the global error, second
  order. Every output carries the time index it belongs to (a stateful
  component's last step end; a feedthrough component's oldest input), so the
  estimate is right for either algorithm. Direct-feedthrough components get
  every input brought to the time of their newest source, so that their
  outputs belong to one time (Jacobi hands them sources one step apart). The
  first step, with one point of history, is a zero-order hold.
- Per component and step: one batched setReal for its inputs and one batched
  getReal for its outputs (Integer/Boolean signals likewise, when connected).
  With the default zero-order-hold coupling the loop calls the FMUs' FMI functions
  directly with buffers prepared once (:class:`Exchange`): every numeric output lives
  in one flat array (each getReal writes its slice in place), each component's
  inputs are gathered from it with one ``numpy.take``, and the recorder reads the
  same array. The calls and their order are those of the general loop, so the
  results are the same bits; the general loop remains for ``coupling="extrapolate"``.
- Any FMU failure stops the run with the component, the simulation time and the
  FMU's own log message (:class:`SimulationError`); the recorder is closed in
  a ``finally`` so the MCAP written so far stays readable.
"""

from __future__ import annotations

import ctypes
import math
import re
import shutil
import sys
import tempfile
import time
from dataclasses import dataclass, field
from graphlib import CycleError, TopologicalSorter
from pathlib import Path

import numpy as np
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import fmi2Boolean, fmi2Integer, fmi2Real

from .fmu import LoadedFmu, UnsupportedFmu, unpack_root
from .recorder import MCAP_MAGIC, McapRecorder, Pose
from .ssd import SspError, System, UsageError, cast_value, open_system


class SimulationError(RuntimeError):
    """A failure during a run, naming the component, the time and the FMU's message."""


class SimulationTerminated(Exception):
    """A component ended the simulation (fmi2Discard with fmi2Terminated true, FMI 2.0 §4.2.3):
    the run stops there normally."""

    def __init__(self, component: str, t: float, completed: bool):
        super().__init__(f"component {component!r} terminated the simulation at t = {t:.9g} s")
        self.component, self.time, self.completed = component, t, completed


COUPLINGS = ("zoh", "extrapolate")


class Batch:
    """One prepared get or set of a base type (FMPy's ``efficient_loops`` pattern): the value
    reference array and the value buffer are built once; each step only fills or reads the buffer
    and calls the FMU's get/set of that type (:meth:`LoadedFmu.prepared`: fmi2Get/SetXXX, or FMI 3.0's
    over the arrays that hold the scalars), a status above Warning raised as FMPy's FMICallException."""

    CTYPES = {"Real": fmi2Real, "Integer": fmi2Integer, "Boolean": fmi2Boolean}

    def __init__(self, fmu, kind: str, vrs: list[int]):
        self.kind, self.fmu, self.slave, self.n = kind, fmu, fmu.slave, len(vrs)
        self.vrs_list = list(vrs)
        self.fast = kind in self.CTYPES
        if self.fast:
            self.buf = (self.CTYPES[kind] * self.n)()
            self._get, self._set = fmu.prepared(kind, "get", vrs, self.buf), fmu.prepared(kind, "set", vrs, self.buf)

    def _check(self, status: int, op: str) -> None:
        if status > 1:
            raise FMICallException(function=self.fmu.call_name(self.kind, op), status=status)

    def get(self) -> list:
        if not self.fast:
            if self.fmu.fmi3:
                out = [None] * self.n
                self._check(self.fmu.elements.get(self.kind, self.vrs_list, out), "get")
                return [x.decode() if isinstance(x, bytes) else x for x in out]
            return getattr(self.slave, f"get{self.kind}")(self.vrs_list)
        self._check(self._get[0](*self._get[1]), "get")
        return self.buf[:]

    def set(self, values) -> None:
        if not self.fast:
            if self.fmu.fmi3:
                return self._check(self.fmu.elements.set(self.kind, self.vrs_list, list(values)), "set")
            return getattr(self.slave, f"set{self.kind}")(self.vrs_list, values)
        self.buf[:] = values
        self._check(self._set[0](*self._set[1]), "set")


@dataclass
class ComponentRuntime:
    name: str
    fmu: LoadedFmu
    feedthrough: bool
    # FMI 2.0 value references are unique per base type only: every key below is (type, vr)
    inputs: dict[str, list[tuple[int, str, int]]] = field(default_factory=dict)   # type -> [(vr, src comp, src vr)]
    outputs: dict[str, list[int]] = field(default_factory=dict)                   # type -> output vrs to read
    output_names: dict[str, list[str]] = field(default_factory=dict)
    values: dict[tuple[str, int], object] = field(default_factory=dict)          # latest output values
    tag: int = 0                 # time index k of ``values`` (t_k = t0 + k h)
    next_tag: int = 0            # time index of the outputs the next read returns
    history: dict[int, dict[tuple[str, int], object]] = field(default_factory=dict)   # tag -> outputs then
    getters: list[tuple["Batch", list]] = field(default_factory=list)          # (batch, keys) per type
    setters: list[tuple[str, "Batch", list]] = field(default_factory=list)     # (type, batch, [(src, key)])
    snapshot_keys: list[tuple[str, tuple]] = field(default_factory=list)       # (name, key) of every output

    def output_name_of(self, kind: str, vr: int) -> str:
        return self.output_names[kind][self.outputs[kind].index(vr)]


class Exchange:
    """The zero-order-hold exchange on the FMUs' own FMI functions, with everything prepared once.

    ``values`` holds every numeric output of every component (each component's block: its Real outputs,
    then its Integer and Boolean outputs as doubles): getReal writes a component's Real block in place,
    and each component's Real inputs are one ``numpy.take`` from it into the buffer its setReal reads.
    A status above fmi2Warning is handed back to the master as FMPy's FMICallException, so failures read
    as in the general loop. Integer and Boolean inputs (rare: no system connects one today) go through
    the component's Batch setters.
    """

    def __init__(self, master: "Master"):
        self.master = master
        self.index: dict[str, dict[str, int]] = {}
        blocks, offset = {}, 0
        for name, rt in master.components.items():
            n_real = len(rt.outputs.get("Real", []))
            n_other = len(rt.outputs.get("Integer", [])) + len(rt.outputs.get("Boolean", []))
            names = rt.output_names["Real"] + rt.output_names["Integer"] + rt.output_names["Boolean"]
            self.index[name] = {n: offset + i for i, n in enumerate(names)}
            blocks[name] = (offset, n_real, n_other)
            offset += n_real + n_other
        self.values = np.zeros(offset)
        self.plans = {name: self._plan(rt, *blocks[name], self.index) for name, rt in master.components.items()}

    def _plan(self, rt: ComponentRuntime, offset: int, n_real: int, n_other: int, index) -> dict:
        fmu = rt.fmu
        fn = {}
        plan = {"rt": rt, "component": ctypes.c_void_p(fmu.slave.component), "fn": fn,
                "one": None, "step_extra": ()}
        if fmu.interface == "CoSimulation":      # a Model Exchange FMU need not have fmi2DoStep
            fn["do_step"], plan["one"], plan["step_extra"] = fmu.prepared_step()
        address = self.values.ctypes.data + 8 * offset
        out_real = rt.outputs.get("Real", [])
        # (function, its arguments): function(*arguments) is the call's status
        plan["get_real"] = fmu.prepared("Real", "get", out_real, (fmi2Real * n_real).from_address(address)) \
            if n_real else None
        others = []
        at = offset + n_real
        for kind, ctype in (("Integer", fmi2Integer), ("Boolean", fmi2Boolean)):
            vrs = rt.outputs.get(kind, [])
            if vrs:
                buf = (ctype * len(vrs))()
                others.append((*fmu.prepared(kind, "get", vrs, buf), buf, slice(at, at + len(vrs)),
                               fmu.call_name(kind, "get")))
                at += len(vrs)
        plan["get_other"] = others
        real_in = rt.inputs.get("Real", [])
        if real_in:
            src_index = np.array([index[src][self.master.components[src].output_name_of("Real", svr)]
                                  for _, src, svr in real_in], dtype=np.intp)
            buf = (fmi2Real * len(real_in))()
            in_vrs = [vr for vr, _, _ in real_in]
            # (function, arguments, where its inputs are in the values, the buffer as numpy)
            plan["set_real"] = (*fmu.prepared("Real", "set", in_vrs, buf), src_index,
                                np.frombuffer(buf, dtype=np.float64))
        else:
            plan["set_real"] = None
        plan["set_other"] = [(t, batch, pairs) for t, batch, pairs in rt.setters if t != "Real"]
        return plan

    # -- the calls ------------------------------------------------------------------------------------------
    @staticmethod
    def _raise(call: str, status: int):
        raise FMICallException(function=call, status=status)

    def set_inputs(self, plan: dict) -> None:
        sr = plan["set_real"]
        if sr is not None:
            fn, args, src_index, view = sr
            self.values.take(src_index, out=view)
            status = fn(*args)
            if status > 1:
                self._raise(plan["rt"].fmu.call_name("Real", "set"), status)
        for t, batch, pairs in plan["set_other"]:
            batch.set([src.values[key] for src, key in pairs])

    def get_outputs(self, plan: dict) -> None:
        gr = plan["get_real"]
        if gr is not None:
            status = gr[0](*gr[1])
            if status > 1:
                self._raise(plan["rt"].fmu.call_name("Real", "get"), status)
        for fn, args, buf, where, call in plan["get_other"]:
            status = fn(*args)
            if status > 1:
                self._raise(call, status)
            self.values[where] = buf

    def do_step(self, plan: dict, t: float, h: float) -> int:
        return plan["fn"]["do_step"](plan["component"], ctypes.c_double(t), ctypes.c_double(h), plan["one"],
                                     *plan["step_extra"])

    def sync(self) -> None:
        """Copy the flat array into each component's ``values`` (the general loop's and snapshot's view)."""
        for name, rt in self.master.components.items():
            at = self.index[name]
            for (n, key) in rt.snapshot_keys:
                rt.values[key] = float(self.values[at[n]]) if key[0] == "Real" else int(self.values[at[n]])


#: decimal prefixes an .ssv unit may put before the FMU's unit (``km`` for ``m``, ``kV`` for ``V``)
PREFIXES = {"p": 1e-12, "n": 1e-9, "u": 1e-6, "µ": 1e-6, "m": 1e-3, "c": 1e-2, "k": 1e3, "M": 1e6, "G": 1e9}


def fmu_unit(v) -> str | None:
    return v.unit or (v.declaredType.unit if getattr(v, "declaredType", None) is not None else None)


def unit_factor(given: str | None, declared: str | None, where: str) -> float:
    """The factor turning a value in the ``.ssv`` unit ``given`` into the FMU's unit ``declared``."""
    if not given or given == declared:
        return 1.0
    if declared and len(given) > len(declared) and given.endswith(declared) and given[:-len(declared)] in PREFIXES:
        return PREFIXES[given[:-len(declared)]]
    raise SspError(f"{where} has unit {given!r}, but the FMU variable's unit is {declared!r}: give it in "
                   f"{declared!r} (or a decimal prefix of it, e.g. k{declared})")


def parse_override(text: str) -> tuple[str, str, str]:
    if "=" not in text or "." not in text.split("=", 1)[0]:
        raise UsageError(f"--set {text!r}: expected component.variable=value")
    lhs, value = text.split("=", 1)
    comp, var = lhs.split(".", 1)
    return comp, var, value


class Master:
    #: run the zero-order-hold coupling on the FMUs' own functions (:class:`Exchange`); False runs the
    #: general loop (a test checks that both give the same bits)
    direct = True
    #: the FMI interface each component is instantiated with (the model-exchange master's is "ModelExchange")
    interface = "CoSimulation"

    def __init__(self, system: System, algorithm: str = "gauss-seidel", overrides: list[str] = (),
                 coupling: str = "zoh"):
        if algorithm not in ("gauss-seidel", "jacobi"):
            raise SspError(f"algorithm {algorithm!r} is invalid: valid values are gauss-seidel, jacobi")
        if coupling not in COUPLINGS:
            raise SspError(f"coupling {coupling!r} is invalid: valid values are {', '.join(COUPLINGS)}")
        self.coupling = coupling
        self.system = system
        self.algorithm = algorithm
        self.fmu_time = 0.0        # wall time spent inside FMU calls while stepping [s]
        self.terminated: SimulationTerminated | None = None
        self.components: dict[str, ComponentRuntime] = {}
        self.overrides = [parse_override(o) for o in overrides]
        try:
            self._load()
        except Exception:
            self.close()
            raise
        self.order = self._order()
        self._prepare_batches()
        self.exchange = Exchange(self) if coupling == "zoh" and self.direct else None

    # -- set-up -----------------------------------------------------------------------------------
    def _load(self) -> None:
        sysm = self.system
        for comp in sysm.components.values():
            path = sysm.fmu_path(comp)
            if not path.exists():
                raise SspError(f"system {sysm.name}: component {comp.name!r}: FMU {comp.source!r} not found ({path})")
            try:
                fmu = LoadedFmu(path, comp.name, interface=self.interface)
            except UnsupportedFmu as exc:
                if self.interface == "ModelExchange":
                    raise SspError(f"system {sysm.name}: component {comp.name!r}: {comp.source} has no Model "
                                   "Exchange interface; run the system with --algorithm gauss-seidel or jacobi") from None
                raise SspError(f"system {sysm.name}: component {comp.name!r}: cannot load {comp.source}: {exc}") from None
            except Exception as exc:
                raise SspError(f"system {sysm.name}: component {comp.name!r}: cannot load {comp.source}: {exc}") from None
            # FMI 2.0: an output without a dependencies attribute may depend on every input (FMPy: None)
            fed = [u for u in fmu.md.outputs if u.dependencies is None or u.dependencies]
            self.components[comp.name] = ComponentRuntime(comp.name, fmu, bool(fed))
            for cname, (kind, t) in comp.connectors.items():
                v = fmu.vars.get(cname)
                if v is None:
                    raise SspError(f"system {sysm.name}: connector {comp.name}.{cname} is not a variable of "
                                   f"{fmu.md.modelName}")
                if v.type != t:
                    raise SspError(f"system {sysm.name}: connector {comp.name}.{cname} is declared {t} but the "
                                   f"FMU variable is {v.type}")
                tunable = v.causality == "parameter" and v.variability == "tunable"
                if kind and v.causality != kind and not (kind == "input" and tunable):
                    raise SspError(f"system {sysm.name}: connector {comp.name}.{cname} has kind {kind!r} but the "
                                   f"FMU variable's causality is {v.causality!r}"
                                   + (f" ({v.variability}: it cannot change while the system runs)"
                                      if v.causality == "parameter" else ""))
        for conn in sysm.connections:
            src, dst = self.components[conn.start_element], self.components[conn.end_element]
            sv, dv = src.fmu.vars[conn.start_connector], dst.fmu.vars[conn.end_connector]
            dst.inputs.setdefault(dv.type, []).append((dv.valueReference, src.name, sv.valueReference))
            if sv.valueReference not in src.outputs.setdefault(sv.type, []):
                src.outputs[sv.type].append(sv.valueReference)
        # every Real, Integer and Boolean output is read each step (recorded, and available to
        # connections); String outputs only when connected
        for rt in self.components.values():
            for t in ("Real", "Integer", "Boolean"):
                outs = [v for v in rt.fmu.variables if v.causality == "output" and v.type == t]
                rt.outputs[t] = [v.valueReference for v in outs]
                rt.output_names[t] = [v.name for v in outs]
            vrs = rt.outputs.get("String", [])
            rt.output_names["String"] = [next(v.name for v in rt.fmu.variables if v.valueReference == vr
                                              and v.type == "String") for vr in vrs]

    def recorded_outputs(self) -> dict[str, list[str]]:
        """{component: names} of the numeric outputs the recorder can store (Integer and Boolean as doubles)."""
        return {name: rt.output_names["Real"] + rt.output_names["Integer"] + rt.output_names["Boolean"]
                for name, rt in self.components.items()}

    def _prepare_batches(self) -> None:
        """The per-step gets and sets, prepared once (value references, buffers, source keys)."""
        for rt in self.components.values():
            rt.getters = [(Batch(rt.fmu, t, vrs), [(t, vr) for vr in vrs]) for t, vrs in rt.outputs.items() if vrs]
            rt.setters = [(t, Batch(rt.fmu, t, [vr for vr, _, _ in items]),
                           [(self.components[src], (t, svr)) for _, src, svr in items])
                          for t, items in rt.inputs.items() if items]
            rt.snapshot_keys = [(n, (t, vr)) for t, names in rt.output_names.items()
                                for n, vr in zip(names, rt.outputs.get(t, []))]

    def _order(self) -> list[str]:
        graph = {name: set() for name in self.components}
        for conn in self.system.connections:
            if self.components[conn.end_element].feedthrough:
                graph[conn.end_element].add(conn.start_element)
        try:
            return list(TopologicalSorter(graph).static_order())
        except CycleError as exc:
            loop = " -> ".join(exc.args[1])
            raise SspError(f"system {self.system.name}: algebraic loop among direct-feedthrough components: "
                           f"{loop}") from None

    def _parameters(self) -> dict[str, dict[str, object]]:
        """Start values per component: the system's bindings (checked against the FMUs) and --set."""
        values = {name: self._bound_values(comp) for name, comp in self.system.components.items()}
        for comp, var, value in self.overrides:
            if comp not in self.components:
                raise SspError(f"--set {comp}.{var}: no component {comp!r} in system {self.system.name}")
            v = self.components[comp].fmu.vars.get(var)
            if v is None:
                raise SspError(f"--set {comp}.{var}: {comp} has no variable {var!r}")
            if v.causality not in ("parameter", "input"):
                raise SspError(f"--set {comp}.{var}: a {v.causality} cannot be set")
            values[comp][var] = cast_value(v.type, value, f"--set {comp}.{var}")
        return values

    def _bound_values(self, comp) -> dict[str, object]:
        """A component's .ssv values, refused where they would run wrongly: unknown variables, outputs,
        another type than the FMU's, or a unit that is neither the FMU's nor a decimal prefix of it."""
        fmu, out = self.components[comp.name].fmu, {}
        for var, (t, value) in comp.parameters.items():
            where = f"{comp.origins.get(var, self.system.name)}: parameter {comp.name}.{var}"
            v = fmu.vars.get(var)
            if v is None:
                raise SspError(f"{where} is not a variable of {fmu.md.modelName}")
            if v.causality not in ("parameter", "input"):
                raise SspError(f"{where}: {var} is an {v.causality} of {fmu.md.modelName}; only parameters and "
                               "inputs take start values")
            if t != v.type:
                raise SspError(f"{where} is given as ssv:{t} {value!r}, but the FMU variable is {v.type}")
            out[var] = value * unit_factor(comp.units.get(var), fmu_unit(v), where) if t == "Real" else value
        return out

    def check(self) -> None:
        """What :meth:`initialize` and the recorder would refuse, without instantiating anything more:
        the parameter bindings and --set values, and the declared poses."""
        self._parameters()
        declared_poses(self)

    def initialize(self) -> None:
        params = self._parameters()
        for name in self.order:
            rt = self.components[name]
            try:
                rt.fmu.initialize({var: cast_value(rt.fmu.vars[var].type, val, f"{name}.{var}")
                                   for var, val in params[name].items()},
                                  start_time=self.system.start_time)
            except FMICallException as exc:
                raise SimulationError(self._failure(name, self.system.start_time, "initialization", exc)) from None
        self.time_index = 0
        if self.exchange is not None:
            self._initial_exchange_direct()
        else:
            self._exchange(initial=True)

    # -- stepping ---------------------------------------------------------------------------------
    def _set_inputs(self, rt: ComponentRuntime, stepping: bool = True) -> None:
        if not rt.setters:
            return
        extrapolate = stepping and self.coupling == "extrapolate"
        if not extrapolate:
            when = None
        elif rt.feedthrough:
            # every input brought to the newest source's time
            when = max(src.tag for _, _, pairs in rt.setters for src, _ in pairs)
        else:
            when = self.time_index + 0.5                     # the step's midpoint
        for t, batch, pairs in rt.setters:
            if when is not None and t == "Real":
                vals = [self._at(src, key[1], when) for src, key in pairs]
            else:
                vals = [src.values[key] for src, key in pairs]
            t0 = time.perf_counter()
            batch.set(vals)
            self.fmu_time += time.perf_counter() - t0
        if rt.feedthrough:
            # the time of the outputs read next (Jacobi reads them after stepping everything, so the
            # tag changes with that read, not now): as old as the inputs
            rt.next_tag = when if when is not None else min(src.tag for _, _, pairs in rt.setters
                                                            for src, _ in pairs)

    @staticmethod
    def _at(src: ComponentRuntime, vr: int, when: float) -> float:
        """Source output ``vr`` at time index ``when``, linear through its last two points."""
        key = ("Real", vr)
        now, before = src.history.get(src.tag), src.history.get(src.tag - 1)
        if now is None or before is None:
            return src.values[key]
        return now[key] + (when - src.tag) * (now[key] - before[key])

    def _get_outputs(self, rt: ComponentRuntime) -> None:
        for batch, keys in rt.getters:
            t0 = time.perf_counter()
            got = batch.get()
            self.fmu_time += time.perf_counter() - t0
            rt.values.update(zip(keys, got))
        rt.tag = rt.next_tag
        if self.coupling == "extrapolate":
            rt.history[rt.tag] = dict(rt.values)
            rt.history.pop(rt.tag - 2, None)

    def _exchange(self, initial: bool = False) -> None:
        """Jacobi exchange (all outputs, then all inputs) or, initially, one pass in stepping order."""
        if initial:
            for name in self.order:
                self._get_outputs(self.components[name])
            # in dependency order: each component's inputs from outputs already made consistent
            for name in self.order:
                rt = self.components[name]
                self._set_inputs(rt, stepping=False)
                self._get_outputs(rt)
            return
        for rt in self.components.values():
            self._get_outputs(rt)

    # -- the zero-order-hold loop on the FMUs' own functions (Exchange) -------------------------------------
    def _guarded(self, rt: ComponentRuntime, call, *args) -> None:
        try:
            call(*args)
        except FMICallException as exc:
            if exc.status == 4:
                rt.fmu.fatal = True
            raise

    def _initial_exchange_direct(self) -> None:
        ex = self.exchange
        for name in self.order:
            self._guarded(self.components[name], ex.get_outputs, ex.plans[name])
        for name in self.order:
            plan = ex.plans[name]
            self._guarded(plan["rt"], ex.set_inputs, plan)
            self._guarded(plan["rt"], ex.get_outputs, plan)
        ex.sync()

    def _step_direct(self, h: float) -> None:
        t = self.system.start_time + self.time_index * h
        if self.algorithm != "jacobi":
            return self._step_gauss_seidel(t, h)
        ex, ended, clock = self.exchange, None, time.perf_counter
        plans = [ex.plans[name] for name in self.components]
        t0 = clock()
        for plan in plans:                      # Jacobi: every input from the outputs at t_k, then step all
            self._guarded(plan["rt"], ex.set_inputs, plan)
        for plan in plans:
            logged = len(plan["rt"].fmu.log)
            status = ex.do_step(plan, t, h)
            if status > 1:
                try:
                    self._step_failed(plan["rt"], t, h, FMICallException(function=plan["rt"].fmu.step_call, status=status),
                                      logged)
                except SimulationTerminated as end:
                    ended = ended or end
        for plan in plans:
            self._guarded(plan["rt"], ex.get_outputs, plan)
        self.fmu_time += clock() - t0
        self.time_index += 1
        if ended is not None:
            ex.sync()
            raise ended

    def _gauss_seidel_plan(self) -> list[tuple]:
        """Per component in stepping order, what one Gauss-Seidel step calls, unpacked for the hot loop."""
        rows = []
        for name in self.order:
            plan = self.exchange.plans[name]
            sr, gr = plan["set_real"], plan["get_real"]
            others = (dict(plan, set_real=None), dict(plan, get_real=None)) \
                if plan["set_other"] or plan["get_other"] else None
            rows.append((plan, plan["component"], plan["fn"]["do_step"], plan["one"], plan["step_extra"], sr, gr,
                         others, plan["rt"].fmu.log))
        return rows

    def _step_gauss_seidel(self, t: float, h: float) -> None:
        """One Gauss-Seidel step on the FMUs' own functions: the calls of :meth:`step`, written out."""
        ex = self.exchange
        rows = getattr(self, "_gs_rows", None) or self.__dict__.setdefault("_gs_rows", self._gauss_seidel_plan())
        values, clock, c_double = ex.values, time.perf_counter, ctypes.c_double
        ct, ch = c_double(t), c_double(h)
        ended = None
        t0 = clock()
        for plan, comp, do_step, one, extra, sr, gr, others, log in rows:
            if sr is not None:
                values.take(sr[2], out=sr[3])
                status = sr[0](*sr[1])
                if status > 1:
                    self._guarded(plan["rt"], ex._raise, plan["rt"].fmu.call_name("Real", "set"), status)
            if others is not None and plan["set_other"]:
                self._guarded(plan["rt"], ex.set_inputs, others[0])
            logged = len(log)
            status = do_step(comp, ct, ch, one, *extra)
            if status > 1:
                try:
                    self._step_failed(plan["rt"], t, h, FMICallException(function=plan["rt"].fmu.step_call, status=status),
                                      logged)
                except SimulationTerminated as end:      # its outputs are still read, as in step()
                    ended = ended or end
            if gr is not None:
                status = gr[0](*gr[1])
                if status > 1:
                    self._guarded(plan["rt"], ex._raise, plan["rt"].fmu.call_name("Real", "get"), status)
            if others is not None and plan["get_other"]:
                self._guarded(plan["rt"], ex.get_outputs, others[1])
        self.fmu_time += clock() - t0
        self.time_index += 1
        if ended is not None:
            ex.sync()
            raise ended

    def values(self) -> np.ndarray:
        """Every numeric output now, as one flat array laid out by :meth:`value_index` (the recorder's input)."""
        if self.exchange is not None:
            return self.exchange.values
        index = self.value_index()
        out = np.zeros(sum(len(v) for v in index.values()))
        for name, rt in self.components.items():
            at = index[name]
            for n, key in rt.snapshot_keys:
                out[at[n]] = rt.values[key]
        return out

    def value_index(self) -> dict[str, dict[str, int]]:
        """{component: {output: position in :meth:`values`}}."""
        if self.exchange is not None:
            return self.exchange.index
        if not hasattr(self, "_value_index"):
            self._value_index, offset = {}, 0
            for name, rt in self.components.items():
                names = rt.output_names["Real"] + rt.output_names["Integer"] + rt.output_names["Boolean"]
                self._value_index[name] = {n: offset + i for i, n in enumerate(names)}
                offset += len(names)
        return self._value_index

    def step(self, h: float) -> None:
        """One communication step. A component that terminates the simulation (FMI 2.0) still lets
        the others finish this step; :class:`SimulationTerminated` is raised after it."""
        if self.exchange is not None:
            return self._step_direct(h)
        k = self.time_index
        t = self.system.start_time + k * h
        ended = None
        if self.algorithm == "jacobi":
            for rt in self.components.values():
                self._set_inputs(rt)
        for name in (self.components if self.algorithm == "jacobi" else self.order):
            rt = self.components[name]
            if self.algorithm != "jacobi":
                self._set_inputs(rt)
            try:
                self._do_step(rt, t, h)
            except SimulationTerminated as end:
                ended = ended or end
            if self.algorithm != "jacobi":
                self._get_outputs(rt)
        if self.algorithm == "jacobi":
            for rt in self.components.values():
                self._get_outputs(rt)
        self.time_index = k + 1
        if ended is not None:
            raise ended

    def _do_step(self, rt: ComponentRuntime, t: float, h: float) -> None:
        t0 = time.perf_counter()
        logged = len(rt.fmu.log)
        try:
            rt.fmu.step(t, h)
        except FMICallException as exc:
            self.fmu_time += time.perf_counter() - t0
            self._step_failed(rt, t, h, exc, logged)
        self.fmu_time += time.perf_counter() - t0
        if not rt.feedthrough or not rt.inputs:
            rt.next_tag = self.time_index + 1

    def _step_failed(self, rt: ComponentRuntime, t: float, h: float, exc: FMICallException, logged: int) -> None:
        """A doStep that returned fmi2Discard or worse: :class:`SimulationTerminated` when the FMU ended the
        simulation, else :class:`SimulationError` with its message. ``logged``: the log's length before the
        call."""
        if exc.status == 4:
            rt.fmu.fatal = True
        # fmi2Discard with fmi2Terminated true ends the simulation, unless the FMU reported an
        # error with it: pythonfmu answers "terminated" after every discard, also for a bad input
        errors = [m for s, m in rt.fmu.log[logged:] if s >= 3]
        if exc.status == 2 and not errors and self._terminated(rt):
            last = self._last_successful_time(rt, t + h)
            raise SimulationTerminated(rt.name, last, completed=abs(last - (t + h)) <= 1e-9 * max(1.0, abs(t))) \
                from None
        raise SimulationError(self._failure(rt.name, t, f"doStep({t:.9g}, {h:.9g})", exc)) from None

    @staticmethod
    def _terminated(rt: ComponentRuntime) -> bool:
        """fmi2GetBooleanStatus(fmi2Terminated) after an fmi2Discard (FMI 3.0: fmi3DoStep's terminateSimulation);
        False where the FMU does not say."""
        return rt.fmu.terminated()

    @staticmethod
    def _last_successful_time(rt: ComponentRuntime, default: float) -> float:
        return rt.fmu.last_successful_time(default)

    def _failure(self, name: str, t: float, call: str, exc: FMICallException) -> str:
        msgs = self.components[name].fmu.messages(min_status=2) or "(the FMU logged no message)"
        return f"component {name!r} failed at t = {t:.9g} s in {call} with {exc}: {msgs}"

    def snapshot(self) -> dict[str, dict[str, float]]:
        if getattr(self, "exchange", None) is not None:
            self.exchange.sync()
        return {name: {n: rt.values[key] for n, key in rt.snapshot_keys} for name, rt in self.components.items()}

    def reset(self, overrides: list[str] = ()) -> None:
        """Back to the state after construction, for another run of the same system with other ``--set``
        overrides (a sweep's worker reuses its instances): every FMU through fmi2Reset, which returns it
        to its start values, and the logs and counters cleared. :meth:`initialize` follows."""
        self.overrides = [parse_override(o) for o in overrides]
        for rt in self.components.values():
            rt.fmu.reset()
            rt.fmu.log.clear()
            rt.history.clear()
            rt.tag = rt.next_tag = 0
        self.fmu_time, self.terminated, self.time_index = 0.0, None, 0

    def close(self) -> None:
        for rt in self.components.values():
            try:
                rt.fmu.close()
            except Exception:
                pass


def declared_poses(master: Master) -> list[Pose]:
    """The poses the system declares (``ssd.PoseSource``), checked against the components' outputs."""
    poses = []
    for src in master.system.poses:
        pose = Pose.from_source(src)
        for comp, var in pose.variables():
            rt = master.components.get(comp)
            if rt is None or var not in rt.output_names.get("Real", []):
                raise SspError(f"system {master.system.name}: pose {pose.frame!r} needs the Real output "
                               f"{comp}.{var}, which the system does not have")
        poses.append(pose)
    return poses


@dataclass
class RunResult:
    system: str
    steps: int
    wall_time: float      # stepping loop, including recording [s]
    fmu_time: float       # of which inside FMU calls (setReal, doStep, getReal) [s]
    out: Path | None
    final: dict[str, dict[str, float]]
    terminated: str = ""  # set when a component ended the simulation before the stop time


def select_outputs(outputs: dict[str, list[str]], patterns: list[str] | None) -> dict[str, list[str]]:
    """The recorded subset of ``outputs`` ({component: [variable]}): every output if ``patterns`` is empty.

    A pattern is a full name ``component.variable``; ``*`` and ``?`` are wildcards and
    brackets are literal, so ``craft1.r[1]`` names one element and ``craft*.r[*]`` all
    positions. Every pattern must match at least one output.
    """
    if not patterns:
        return outputs
    def regex(pattern: str) -> re.Pattern:
        return re.compile("".join(".*" if c == "*" else "." if c == "?" else re.escape(c) for c in pattern) + r"\Z")
    compiled = [(p, regex(p)) for p in patterns]
    used = set()
    selected = {}
    for comp, names in outputs.items():
        keep = []
        for name in names:
            hits = [p for p, rx in compiled if rx.match(f"{comp}.{name}")]
            if hits:
                keep.append(name)
                used.update(hits)
        if keep:
            selected[comp] = keep
    unused = [p for p in patterns if p not in used]
    if unused:
        example = next((f"{c}.{names[0]}" for c, names in outputs.items() if names), "component.variable")
        raise SspError(f"--record {unused[0]!r} matches no output: outputs are named component.variable "
                       f"(e.g. {example}); the components are {', '.join(outputs)}")
    return selected


def check_output_path(out: Path, inputs: list[Path], force: bool = False) -> None:
    """Refuse an ``--out`` that is a folder, one of the run's inputs, or an existing file that is not
    an MCAP recording (``force`` overwrites such a file, never an input)."""
    out = Path(out)
    if out.is_dir():
        raise UsageError(f"--out {out}: is a folder; give a file name such as {out / 'run.mcap'}")
    if out.exists() and any(out.resolve() == Path(p).resolve() for p in inputs):
        raise UsageError(f"--out {out}: is the system being run; choose another file")
    if out.exists() and not force:
        with open(out, "rb") as f:
            head = f.read(len(MCAP_MAGIC))
        if head != MCAP_MAGIC:
            raise UsageError(f"--out {out}: exists and is not an MCAP recording; refusing to overwrite it "
                           "(use --force to replace it)")


def experiment_steps(system: System, stop: float | None, step: float | None) -> tuple[float, int]:
    """(step h, number of steps n) of a run, refusing what would run wrongly."""
    h = float(step if step is not None else system.step_size)
    t_stop = float(stop if stop is not None else system.stop_time)
    if not (math.isfinite(h) and h > 0):
        raise UsageError(f"step = {h!r} s is invalid: valid range is (0, inf)")
    if h < 1e-9:
        raise UsageError(f"step = {h!r} s is invalid: recordings resolve 1 ns, so the step must be at least 1e-09 s")
    if not math.isfinite(t_stop) or t_stop < system.start_time:
        raise UsageError(f"stop = {t_stop!r} s is invalid: valid range is [{system.start_time!r}, inf) "
                       "(the start time), finite")
    span = t_stop - system.start_time
    n = int(round(span / h))
    if abs(n * h - span) > 1e-9 * max(span, h):
        lo, hi = system.start_time + math.floor(span / h) * h, system.start_time + math.ceil(span / h) * h
        raise UsageError(f"stop = {t_stop!r} s is not a whole number of {h!r} s steps from {system.start_time!r} s; "
                       f"use {lo:.12g} or {hi:.12g}")
    return h, n


def run_system(path: Path, stop: float | None = None, step: float | None = None, algorithm: str = "gauss-seidel",
               overrides: list[str] = (), out: Path | None = None, interval: int = 1,
               progress: bool | None = None, flush_seconds: float = 2.0,
               record: list[str] | None = None, coupling: str = "zoh", force: bool = False,
               rtol: float = 1e-8, method: str = "LSODA") -> RunResult:
    """Run an .ssp (or an .ssd beside its FMUs) and record its outputs to MCAP (if ``out``).

    ``algorithm``: "gauss-seidel" or "jacobi" (co-simulation, with ``coupling``), or "model-exchange"
    (:mod:`.model_exchange`: one ODE, integrated by ``method`` to ``rtol``; the step is then only where the
    outputs are sampled).

    ``record`` selects the recorded outputs (:func:`select_outputs`; default all), ``interval``
    records every N-th communication step. Craft poses (``/tf``) are recorded as the system
    declares them. Whatever fails, every FMU is terminated and freed and the run's unpack folder
    removed; the recording written so far stays readable.
    """
    if int(interval) != interval or interval < 1:
        raise UsageError(f"interval = {interval!r} is invalid: valid range is whole numbers >= 1")
    if out is not None:
        check_output_path(out, [path], force)
    workdir = Path(tempfile.mkdtemp(prefix="coulombfmu_run_", dir=unpack_root()))
    recorder = master = None
    try:
        system = open_system(Path(path), workdir)
        h, n = experiment_steps(system, stop, step)
        if algorithm == "model-exchange":
            from .model_exchange import ModelExchangeMaster
            master = ModelExchangeMaster(system, overrides, rtol=rtol, method=method)
            settings = {"rtol": master.rtol, "method": method}
        else:
            master = Master(system, algorithm, overrides, coupling=coupling)
            settings = {"coupling": coupling}
        master.initialize()
        if out is not None:
            recorder = McapRecorder(out, select_outputs(master.recorded_outputs(), record), declared_poses(master),
                                    system.start_time, h, interval, flush_seconds,
                                    {"system": system.name, "algorithm": algorithm, "step": h, **settings})
            recorder.bind(master.value_index())
            recorder.record(0, master.values())
        if algorithm == "model-exchange":
            wall = _model_exchange_loop(master, recorder, system.name, h, n, progress)
        else:
            wall = _step_loop(master, recorder, system.name, h, n, progress)
        return RunResult(system.name, master.time_index, wall, master.fmu_time, Path(out) if out else None,
                         master.snapshot(), str(master.terminated) if master.terminated else "")
    finally:
        _close_run(recorder, master, workdir)


def _progress(name: str, k: int, n: int, h: float) -> None:
    """The progress bar on standard error: k of n communication points done."""
    frac = k / n
    print(f"\r{name} [{'#' * int(30 * frac):<30}] {100 * frac:5.1f} % t = {k * h:.6g} s", end="",
          file=sys.stderr, flush=True)


def _step_loop(master: Master, recorder, name: str, h: float, n: int, progress: bool | None) -> float:
    show = sys.stderr.isatty() if progress is None else progress
    t0 = last = time.perf_counter()
    for k in range(n):
        try:
            master.step(h)
        except SimulationTerminated as end:
            master.terminated = end
            if end.completed:           # the step finished: its outputs are the last sample
                if recorder is not None:
                    recorder.record(k + 1, master.values(), force=True)
            break
        if recorder is not None and (k + 1) % recorder.interval == 0:
            recorder.record(k + 1, master.values())
        if show and time.perf_counter() - last > 0.5:
            last = time.perf_counter()
            _progress(name, k + 1, n, h)
    if show and n:
        print(file=sys.stderr)
    return time.perf_counter() - t0


def _model_exchange_loop(master, recorder, name: str, h: float, n: int, progress: bool | None) -> float:
    """:meth:`.model_exchange.ModelExchangeMaster.run`, recording every ``interval``-th communication point."""
    show = sys.stderr.isatty() if progress is None else progress
    t0 = time.perf_counter()
    last = [t0]

    def sample(k: int) -> None:
        master.time_index = k
        if recorder is not None and k % recorder.interval == 0:
            recorder.record(k, master.values())
        if show and time.perf_counter() - last[0] > 0.5:
            last[0] = time.perf_counter()
            _progress(name, k, n, h)
    # without a recording or a progress bar only the last point is evaluated (the run's final values)
    wanted = None if show else (lambda k: recorder is not None and k % recorder.interval == 0)
    try:
        master.run(h, n, sample, wanted)
    except SimulationTerminated as end:
        master.terminated = end
    master.time_index = master.reached
    if show and n:
        print(file=sys.stderr)
    return time.perf_counter() - t0


def _close_run(recorder, master, workdir: Path) -> None:
    """Close the recording, the FMUs and the unpack folder, each even if another failed."""
    problem = None
    if recorder is not None:
        try:
            recorder.close()
        except Exception as exc:                 # e.g. a full disk: the FMUs must still be released
            problem = SimulationError(f"the recording {recorder.path} could not be completed: "
                                      f"{type(exc).__name__}: {exc}")
    try:
        if master is not None:
            master.close()
    finally:
        shutil.rmtree(workdir, ignore_errors=True)
    if problem is not None and sys.exc_info()[0] is None:
        raise problem
