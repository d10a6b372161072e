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
- Any FMU failure stops the run with the component, the simulation time and the
  FMU's own log message (:class:`SimulationError`); the recorder is closed in
  a ``finally`` so the MCAP written so far stays readable.
"""

from __future__ import annotations

import re
import shutil
import sys
import tempfile
import time
from dataclasses import dataclass, field
from graphlib import CycleError, TopologicalSorter
from pathlib import Path

from fmpy.fmi1 import FMICallException

from .fmu import LoadedFmu
from .recorder import McapRecorder, Pose
from .ssd import SspError, System, cast_value, open_system


class SimulationError(RuntimeError):
    """A failure during a run, naming the component, the time and the FMU's message."""


COUPLINGS = ("zoh", "extrapolate")


@dataclass
class ComponentRuntime:
    name: str
    fmu: LoadedFmu
    feedthrough: bool
    inputs: dict[str, list[tuple[int, str, int]]] = field(default_factory=dict)   # type -> [(vr, src comp, src vr)]
    outputs: dict[str, list[int]] = field(default_factory=dict)                   # type -> output vrs to read
    output_names: dict[str, list[str]] = field(default_factory=dict)
    values: dict[int, float] = field(default_factory=dict)                        # latest output values by vr
    tag: int = 0                 # time index k of ``values`` (t_k = t0 + k h)
    next_tag: int = 0            # time index of the outputs the next read returns
    history: dict[int, dict[int, float]] = field(default_factory=dict)           # tag -> Real outputs then


def parse_override(text: str) -> tuple[str, str, str]:
    if "=" not in text or "." not in text.split("=", 1)[0]:
        raise SspError(f"--set {text!r}: expected component.variable=value")
    lhs, value = text.split("=", 1)
    comp, var = lhs.split(".", 1)
    return comp, var, value


class Master:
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
        self.components: dict[str, ComponentRuntime] = {}
        self.overrides = [parse_override(o) for o in overrides]
        try:
            self._load()
        except Exception:
            self.close()
            raise
        self.order = self._order()

    # -- set-up -----------------------------------------------------------------------------------
    def _load(self) -> None:
        sysm = self.system
        for comp in sysm.components.values():
            path = sysm.fmu_path(comp)
            if not path.exists():
                raise SspError(f"system {sysm.name}: component {comp.name!r}: FMU {comp.source!r} not found ({path})")
            try:
                fmu = LoadedFmu(path, comp.name)
            except Exception as exc:
                raise SspError(f"system {sysm.name}: component {comp.name!r}: cannot load {comp.source}: {exc}") from None
            fed = {u.variable.name for u in fmu.md.outputs if u.dependencies}
            self.components[comp.name] = ComponentRuntime(comp.name, fmu, bool(fed))
            for cname, (kind, t) in comp.connectors.items():
                v = fmu.vars.get(cname)
                if v is None:
                    raise SspError(f"system {sysm.name}: connector {comp.name}.{cname} is not a variable of "
                                   f"{fmu.md.modelName}")
                if v.type != t:
                    raise SspError(f"system {sysm.name}: connector {comp.name}.{cname} is declared {t} but the "
                                   f"FMU variable is {v.type}")
                if kind and v.causality != kind and not (kind == "input" and v.causality == "parameter"):
                    raise SspError(f"system {sysm.name}: connector {comp.name}.{cname} has kind {kind!r} but the "
                                   f"FMU variable's causality is {v.causality!r}")
        for conn in sysm.connections:
            src, dst = self.components[conn.start_element], self.components[conn.end_element]
            sv, dv = src.fmu.vars[conn.start_connector], dst.fmu.vars[conn.end_connector]
            dst.inputs.setdefault(dv.type, []).append((dv.valueReference, src.name, sv.valueReference))
            if sv.valueReference not in src.outputs.setdefault(sv.type, []):
                src.outputs[sv.type].append(sv.valueReference)
        # every Real output is read each step (recorded and available to connections)
        for rt in self.components.values():
            reals = [v for v in rt.fmu.md.modelVariables if v.causality == "output" and v.type == "Real"]
            rt.outputs["Real"] = [v.valueReference for v in reals]
            rt.output_names["Real"] = [v.name for v in reals]
            for t in ("Integer", "Boolean"):
                vrs = rt.outputs.get(t, [])
                rt.output_names[t] = [next(v.name for v in rt.fmu.md.modelVariables if v.valueReference == vr
                                           and v.type == t) for vr in vrs]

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
        values = {name: {var: v for var, (t, v) in comp.parameters.items()}
                  for name, comp in self.system.components.items()}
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

    def initialize(self) -> None:
        params = self._parameters()
        for name, values in params.items():
            fmu = self.components[name].fmu
            for var in values:
                if var not in fmu.vars:
                    raise SspError(f"system {self.system.name}: parameter {name}.{var} is not a variable of "
                                   f"{fmu.md.modelName}")
        for name in self.order:
            rt = self.components[name]
            try:
                rt.fmu.initialize({var: cast_value(rt.fmu.vars[var].type, val, f"{name}.{var}")
                                   for var, val in params[name].items()},
                                  start_time=self.system.start_time)
            except FMICallException as exc:
                raise SimulationError(self._failure(name, self.system.start_time, "initialization", exc)) from None
        self.time_index = 0
        self._exchange(initial=True)

    # -- stepping ---------------------------------------------------------------------------------
    def _set_inputs(self, rt: ComponentRuntime, stepping: bool = True) -> None:
        sources = [self.components[src].tag for items in rt.inputs.values() for _, src, _ in items]
        extrapolate = stepping and self.coupling == "extrapolate"
        if not extrapolate:
            when = None
        elif rt.feedthrough:
            when = max(sources, default=self.time_index)    # every input brought to the newest source's time
        else:
            when = self.time_index + 0.5                     # the step's midpoint
        for t, items in rt.inputs.items():
            vrs = [vr for vr, _, _ in items]
            if when is not None and t == "Real":
                vals = [self._at(self.components[src], svr, when) for _, src, svr in items]
            else:
                vals = [self.components[src].values[svr] for _, src, svr in items]
            t0 = time.perf_counter()
            getattr(rt.fmu.slave, f"set{t}")(vrs, vals)
            self.fmu_time += time.perf_counter() - t0
        if rt.feedthrough and rt.inputs:
            # the time of the outputs read next (Jacobi reads them after stepping everything, so the
            # tag changes with that read, not now): as old as the inputs
            rt.next_tag = when if when is not None else min(sources)

    @staticmethod
    def _at(src: ComponentRuntime, vr: int, when: float) -> float:
        """Source output ``vr`` at time index ``when``, linear through its last two points."""
        now, before = src.history.get(src.tag), src.history.get(src.tag - 1)
        if now is None or before is None:
            return src.values[vr]
        return now[vr] + (when - src.tag) * (now[vr] - before[vr])

    def _get_outputs(self, rt: ComponentRuntime) -> None:
        for t, vrs in rt.outputs.items():
            if vrs:
                t0 = time.perf_counter()
                got = getattr(rt.fmu.slave, f"get{t}")(vrs)
                self.fmu_time += time.perf_counter() - t0
                rt.values.update(zip(vrs, got))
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

    def step(self, h: float) -> None:
        k = self.time_index
        t = self.system.start_time + k * h
        if self.algorithm == "jacobi":
            for rt in self.components.values():
                self._set_inputs(rt)
            for name, rt in self.components.items():
                self._do_step(rt, t, h)
            for rt in self.components.values():
                self._get_outputs(rt)
        else:
            for name in self.order:
                rt = self.components[name]
                self._set_inputs(rt)
                self._do_step(rt, t, h)
                self._get_outputs(rt)
        self.time_index = k + 1

    def _do_step(self, rt: ComponentRuntime, t: float, h: float) -> None:
        t0 = time.perf_counter()
        try:
            rt.fmu.step(t, h)
        except FMICallException as exc:
            self.fmu_time += time.perf_counter() - t0
            raise SimulationError(self._failure(rt.name, t, f"doStep({t:.9g}, {h:.9g})", exc)) from None
        self.fmu_time += time.perf_counter() - t0
        if not rt.feedthrough or not rt.inputs:
            rt.next_tag = self.time_index + 1

    def _failure(self, name: str, t: float, call: str, exc: FMICallException) -> str:
        msgs = self.components[name].fmu.messages(min_status=2) or "(the FMU logged no message)"
        return f"component {name!r} failed at t = {t:.9g} s in {call} with {exc}: {msgs}"

    def snapshot(self) -> dict[str, dict[str, float]]:
        out = {}
        for name, rt in self.components.items():
            d = {}
            for t, names in rt.output_names.items():
                for n, vr in zip(names, rt.outputs.get(t, [])):
                    d[n] = rt.values[vr]
            out[name] = d
        return out

    def close(self) -> None:
        for rt in self.components.values():
            try:
                rt.fmu.close()
            except Exception:
                pass


def default_poses(master: Master) -> list[Pose]:
    """Poses from the ElectrostaticForce wiring: body positions and (if connected) attitudes."""
    poses = []
    sysm = master.system
    for comp in sysm.components.values():
        if comp.fmu_name != "ElectrostaticForce":
            continue
        for b in range(1, 9):
            src_r = [c for c in sysm.connections if c.end_element == comp.name and c.end_connector == f"body[{b}].r[1]"]
            if not src_r:
                continue
            s = src_r[0]
            base = s.start_connector.rsplit("[", 1)[0]
            src_q = [c for c in sysm.connections if c.end_element == comp.name and c.end_connector == f"body[{b}].q[1]"]
            att = None
            if src_q:
                qbase = src_q[0].start_connector.rsplit("[", 1)[0]
                att = (src_q[0].start_element, [f"{qbase}[{i}]" for i in (1, 2, 3, 4)])
            poses.append(Pose(s.start_element, (s.start_element, [f"{base}[{i}]" for i in (1, 2, 3)]), att))
    return poses


@dataclass
class RunResult:
    system: str
    steps: int
    wall_time: float      # stepping loop, including recording [s]
    fmu_time: float       # of which inside FMU calls (setReal, doStep, getReal) [s]
    out: Path | None
    final: dict[str, dict[str, float]]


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


def run_system(path: Path, stop: float | None = None, step: float | None = None, algorithm: str = "gauss-seidel",
               overrides: list[str] = (), out: Path | None = None, interval: int = 1,
               progress: bool | None = None, flush_seconds: float = 2.0,
               record: list[str] | None = None, coupling: str = "zoh") -> RunResult:
    """Run an .ssp (or an .ssd beside its FMUs) and record its outputs to MCAP (if ``out``).

    ``record`` selects the recorded outputs (:func:`select_outputs`; default all), ``interval``
    records every N-th communication step. Craft poses (``/tf``) are recorded either way.
    """
    workdir = Path(tempfile.mkdtemp(prefix="coulombfmu_run_"))
    recorder = None
    master = None
    try:
        system = open_system(Path(path), workdir)
        h = float(step if step is not None else system.step_size)
        t_stop = float(stop if stop is not None else system.stop_time)
        if not (h > 0):
            raise SspError(f"step = {h!r} s is invalid: valid range is (0, inf)")
        n = int(round((t_stop - system.start_time) / h))
        master = Master(system, algorithm, overrides, coupling=coupling)
        master.initialize()
        if out is not None:
            variables = select_outputs({name: rt.output_names["Real"] for name, rt in master.components.items()},
                                       record)
            recorder = McapRecorder(out, variables, default_poses(master), system.start_time, h, interval,
                                    flush_seconds, {"system": system.name, "algorithm": algorithm, "step": h,
                                                      "coupling": coupling})
            recorder.record(0, master.snapshot())
        show = sys.stderr.isatty() if progress is None else progress
        t0 = time.perf_counter()
        last = t0
        for k in range(n):
            master.step(h)
            if recorder is not None and (k + 1) % recorder.interval == 0:
                recorder.record(k + 1, master.snapshot())
            if show and time.perf_counter() - last > 0.5:
                last = time.perf_counter()
                frac = (k + 1) / n
                bar = "#" * int(30 * frac)
                print(f"\r{system.name} [{bar:<30}] {100 * frac:5.1f} % t = {(k + 1) * h:.6g} s", end="",
                      file=sys.stderr, flush=True)
        if show and n:
            print(file=sys.stderr)
        wall = time.perf_counter() - t0
        return RunResult(system.name, n, wall, master.fmu_time, Path(out) if out else None, master.snapshot())
    finally:
        if recorder is not None:
            recorder.close()
        if master is not None:
            master.close()
        shutil.rmtree(workdir, ignore_errors=True)
