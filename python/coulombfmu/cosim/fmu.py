"""Small helpers for loading built FMUs through FMPy as any user would.

Used by the CLI, the demo, the tests and the benchmarks, so that all of them
drive the FMUs the same way (``fmpy.fmi2.FMU2Slave``, batched get/set).
"""

from __future__ import annotations

import re
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import defaultCallbacks, fmi2Fatal

STATUS_NAMES = {0: "OK", 1: "Warning", 2: "Discard", 3: "Error", 4: "Fatal", 5: "Pending"}


@dataclass
class LoadedFmu:
    """One instance of an FMU, with value references by name and the log it produced."""

    path: Path
    instance_name: str = "instance"
    log: list[tuple[int, str]] = field(default_factory=list)

    def __post_init__(self):
        self.md = read_model_description(str(self.path))
        self._dir = tempfile.mkdtemp(prefix="coulombfmu_fmu_")
        extract(str(self.path), self._dir)
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.vr = {n: v.valueReference for n, v in self.vars.items()}
        self.slave = FMU2Slave(guid=self.md.guid, unzipDirectory=self._dir,
                               modelIdentifier=self.md.coSimulation.modelIdentifier,
                               instanceName=self.instance_name)
        def logger(env, instance, status, category, message):
            self.log.append((int(status), message.decode("utf-8", "replace") if message else ""))

        # keep references: ctypes callbacks must outlive the instance
        self._logger = fmi2CallbackLoggerTYPE(logger)
        self._callbacks = fmi2CallbackFunctions()
        self._callbacks.logger = self._logger
        self._callbacks.allocateMemory = defaultCallbacks.allocateMemory
        self._callbacks.freeMemory = defaultCallbacks.freeMemory
        self.slave.instantiate(loggingOn=True, callbacks=self._callbacks)

    def messages(self, min_status: int = 0) -> str:
        """The FMU's log, without pythonfmu's wrapper preamble ("Fatal py exception encountered: ...")."""
        def clean(m: str) -> str:
            return re.sub(r"^Fatal py exception encountered: \[\w+\] PyObject_CallMethod\n", "", m)
        return "\n".join(f"[{STATUS_NAMES.get(s, s)}] {clean(m)}" for s, m in self.log if s >= min_status)

    fatal: bool = False

    def _guard(self, call, *args, **kwargs):
        """Run one FMI call; remember an fmi2Fatal, after which FMI 2.0 allows no further call."""
        try:
            return call(*args, **kwargs)
        except FMICallException as exc:
            if exc.status == fmi2Fatal:
                self.fatal = True
            raise

    def initialize(self, start_values: dict | None = None, start_time: float = 0.0) -> None:
        self._guard(self.slave.setupExperiment, startTime=start_time)
        self._guard(self.slave.enterInitializationMode)
        if start_values:
            self.set(start_values)
        self._guard(self.slave.exitInitializationMode)

    def set(self, values: dict) -> None:
        by_type: dict[str, tuple[list, list]] = {}
        for name, value in values.items():
            if name not in self.vars:
                raise KeyError(f"{self.path.name} has no variable {name!r}")
            t = self.vars[name].type
            refs, vals = by_type.setdefault(t, ([], []))
            refs.append(self.vr[name])
            vals.append(value)
        for t, (refs, vals) in by_type.items():
            getattr(self.slave, f"set{t}")(refs, vals)

    def get(self, names: list[str]) -> list[float]:
        return self.slave.getReal([self.vr[n] for n in names])

    def step(self, t: float, h: float) -> None:
        self._guard(self.slave.doStep, currentCommunicationPoint=t, communicationStepSize=h)

    def close(self) -> None:
        if self.fatal:
            # FMI 2.0 forbids any call after fmi2Fatal, and pythonfmu 0.7.0 crashes the
            # process on fmi2Terminate then: leave the instance alone.
            return
        try:
            self.slave.terminate()
        finally:
            self.slave.freeInstance()
