"""The slave base class shared by every FMU.

A slave declares ``variables`` (its table), ``model_name``, ``summary`` and an
``experiment`` (start, stop, step), and implements :meth:`Fmi2Slave.initialize` and
:meth:`Fmi2Slave.step`. This base registers the table with pythonfmu, checks
parameters and inputs against it, and turns every failure into a deliberate
FMI status with a message naming the variable, its value and its valid range.

Failure semantics under pythonfmu 0.7.0 (its C++ wrapper maps a Python
exception to fmi2Fatal with only the exception's repr, and a falsy
``do_step`` return to fmi2Discard; there is no path to fmi2Error):

- **Initialization** (``fmi2ExitInitializationMode``): invalid parameters
  raise :class:`FmuError`, whose repr is the plain message, so the host sees
  ``fmi2Fatal`` and a log line such as
  ``OrbitalPropagator 'craft1': mass = -1.0 kg is invalid: valid range is (0, inf)``.
  The instance cannot be used further; the host process is unaffected
  (see :mod:`.exit_guard` for the wrapper bug that otherwise made such hosts
  crash at exit).
- **Outputs in initialization mode**: a getReal after parameters (or inputs)
  were set in initialization mode computes provisional outputs from them
  (FMI 2.0 allows reading calculated outputs there), so masters that propagate
  initial values iteratively (libcosim) see the real initial state; problems
  are not reported then but at fmi2ExitInitializationMode.
- **Inputs at initialization** (direct-feedthrough slaves): masters differ in
  what the inputs hold at fmi2ExitInitializationMode (libcosim, for one, copies
  not-yet-initialized outputs into them), so input-dependent problems there are
  logged as warnings and the outputs stay zero until the inputs are valid; only
  parameters can fail initialization.
- **Step** (``fmi2DoStep``): a NaN/infinite input, an integrator failure or a
  non-finite result logs the message at fmi2Error level through the FMI
  logger and returns ``fmi2Discard``. The state and outputs stay at their
  last valid values (never NaN). Masters must treat fmi2Discard from these
  FMUs as a failed step (the coulombfmu master does).

The class is called ``Fmi2Slave`` on purpose: pythonfmu's loader finds the
model class in the slave file with the regular expression
``^class (\\w+)\\(\\s*Fmi2Slave\\s*\\)\\s*:``.
"""

from __future__ import annotations

import math
import traceback
from typing import Any, ClassVar

import numpy as np
from pythonfmu import Boolean, Fmi2Causality, Fmi2Variability, Integer, Real, String
from pythonfmu import Fmi2Slave as _PythonFmuSlave
from pythonfmu.default_experiment import DefaultExperiment
from pythonfmu.enums import Fmi2Initial, Fmi2Status

from ..physics.integrators import Dop853, IntegrationError
from .exit_guard import guard_library
from .variables import Variable

_PY_TYPES = {"Real": Real, "Integer": Integer, "Boolean": Boolean, "String": String}
_CAST = {"Real": float, "Integer": int, "Boolean": bool, "String": str}


class FmuError(Exception):
    """A failure with a message meant for the FMI log; its repr is the message itself."""

    def __repr__(self) -> str:  # pythonfmu logs repr(exception)
        return str(self)


class Fmi2Slave(_PythonFmuSlave):
    """Base of every coulombfmu slave; see the module docstring for the contract."""

    variables: ClassVar[list[Variable]] = []
    model_name: ClassVar[str] = ""
    summary: ClassVar[str] = ""
    experiment: ClassVar[tuple[float, float, float]] = (0.0, 86400.0, 10.0)  # start, stop, step [s]
    #: outputs are algebraic functions of the current inputs (no state): they are
    #: recomputed by :meth:`evaluate` whenever inputs changed and outputs are read,
    #: and modelDescription.xml declares the dependency on the inputs.
    direct_feedthrough: ClassVar[bool] = False
    #: the kinds of library data (coulombfmu/data/<kind>/) the native flavor's C code reads, shipped in
    #: its resources/ (the pythonfmu flavor bundles the whole runtime, data included)
    native_resources: ClassVar[tuple[str, ...]] = ()

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        guard_library(self.resources)
        cls = type(self)
        self.modelName = cls.model_name or cls.__name__
        self.description = cls.summary
        self.default_experiment = DefaultExperiment(*cls.experiment)
        self.values: dict[str, Any] = {}
        self._by_name: dict[str, Variable] = {}
        for var in cls.variables:
            self._register(var)
        self._parameters = [v for v in cls.variables if v.causality == "parameter"]
        self._real_inputs = [v.name for v in cls.variables if v.causality == "input" and v.type == "Real"]
        self._real_outputs = [v.name for v in cls.variables if v.causality == "output" and v.type == "Real"]
        self._outputs = [v.name for v in cls.variables if v.causality == "output"]
        self.state: np.ndarray | None = None
        self.start_time = 0.0
        self._initialized = False
        self._inputs_changed = False
        self._in_init = False
        self._provisional = False
        self._init_dirty = True
        self._held: list[str] = []
        self._terminated = False
        # value reference -> name per base type (FMI 2.0 scopes references per type), for bulk get/set
        self._names_by_kind = {k: {} for k in _CAST}
        for vr, var in self.vars.items():
            self._names_by_kind[type(var).__name__][vr] = var.name
        self._fixed_vrs = {vr for vr, var in self.vars.items()
                           if self._by_name[var.name].causality == "parameter"
                           and self._by_name[var.name].fmi_variability == "fixed"}
        self._next_time: float | None = None     # where the last step ended (FMI: the next must start there)

    # -- registration ---------------------------------------------------------
    def _register(self, var: Variable) -> None:
        start = var.start
        if start is None:
            start = {"Real": 0.0, "Integer": 0, "Boolean": False, "String": ""}[var.type]
        self.values[var.name] = _CAST[var.type](start)
        self._by_name[var.name] = var
        name = var.name
        cast = _CAST[var.type]
        kwargs = dict(
            causality=getattr(Fmi2Causality, var.causality),
            variability=getattr(Fmi2Variability, var.fmi_variability),
            description=var.full_description,
            getter=lambda: self.values[name],
            setter=lambda value: self.values.__setitem__(name, cast(value)),
        )
        if var.fmi_initial is not None:
            kwargs["initial"] = getattr(Fmi2Initial, var.fmi_initial)
        self.register_variable(_PY_TYPES[var.type](name, **kwargs), nested=False)

    # -- helpers for subclasses -------------------------------------------------
    @property
    def label(self) -> str:
        return f"{self.modelName} '{self.instance_name}'"

    def vec(self, name: str, n: int) -> np.ndarray:
        """Values of ``name[1..n]`` as an array."""
        v = self.values
        return np.array([v[f"{name}[{i}]"] for i in range(1, n + 1)], dtype=float)

    def mat(self, name: str, rows: int, cols: int) -> np.ndarray:
        v = self.values
        return np.array([[v[f"{name}[{i},{j}]"] for j in range(1, cols + 1)] for i in range(1, rows + 1)])

    def set_vec(self, name: str, values) -> None:
        for i, x in enumerate(values, start=1):
            self.values[f"{name}[{i}]"] = float(x)

    def set_mat(self, name: str, M) -> None:
        for i, row in enumerate(M, start=1):
            for j, x in enumerate(row, start=1):
                self.values[f"{name}[{i},{j}]"] = float(x)

    def integrate(self, rhs, t: float, h: float, y0, args: tuple, rtol: float, atol, max_steps: int = 0,
                  outside=None):
        """Integrate ``y' = rhs(t, y, *args)`` over [t, t + h] with DOP853 and error control.

        The one embedded Runge-Kutta used inside the FMUs (exact discretization where it exists,
        otherwise an error-controlled method inside each doStep, so that results do not depend on
        the communication step): :class:`~coulombfmu.physics.integrators.Dop853`, whose step size
        is carried from one communication step to the next (one integrator per instance); ``rhs``
        takes and returns lists of floats. ``max_steps``: the parameter max_internal_steps (more steps
        within one doStep fail it); ``outside``: the region check of ``Dop853.integrate``, whose
        :class:`~coulombfmu.physics.integrators.RegionLeft` the caller turns into its message.
        """
        key = (rtol, tuple(np.atleast_1d(atol).tolist()))
        if getattr(self, "_integrator_key", None) != key:
            self._integrator, self._integrator_key = Dop853(rtol, list(key[1])), key
        self._integrator.max_steps = int(max_steps)
        try:
            return self._integrator.integrate(rhs, t, y0, t + h, args, outside=outside)
        except IntegrationError as exc:
            self.fail(f"integrator failed: {exc}")

    def fail(self, message: str) -> None:
        """Abort the current call with ``message`` (used for cross-parameter checks)."""
        raise FmuError(f"{self.label}: {message}")

    def warn(self, message: str) -> None:
        """A warning, held back until the current call succeeds: pythonfmu 0.7.0 flushes its log queue
        when a call raises, which clears the pending error, and the host would see only "unknown
        error". A failing call puts its held warnings into its own message instead."""
        if not self._provisional:
            self._held.append(f"{self.label}: {message}")

    def _release_warnings(self) -> None:
        for message in self._held:
            self.log(message, Fmi2Status.warning)
        self._held.clear()

    def _fail_with_warnings(self, exc: FmuError) -> FmuError:
        held, self._held = self._held, []
        return FmuError(str(exc) + "".join(f" (earlier warning: {w})" for w in held)) if held else exc

    # -- to be implemented by subclasses ------------------------------------------
    def initialize(self) -> None:
        """Set up the state from validated parameters and compute the initial outputs
        (direct-feedthrough slaves: only set up; the base then calls :meth:`evaluate`)."""
        raise NotImplementedError

    def evaluate(self) -> None:
        """Direct-feedthrough slaves: compute the outputs from the current inputs."""
        raise NotImplementedError

    def step(self, t: float, h: float) -> None:
        """Advance from t (seconds since the experiment's start time) by h: update ``self.state`` and the outputs in ``self.values``."""
        raise NotImplementedError

    # -- FMI entry points ------------------------------------------------------------
    def setup_experiment(self, start_time: float, stop_time=None, tolerance=None):
        # pythonfmu's wrapper passes only the start time. Physics time is measured from it,
        # so that t = 0 in every equation is the start of the experiment.
        self.start_time = float(start_time)

    def exit_initialization_mode(self):
        try:
            self._initialize_checked()
        except FmuError as exc:
            raise self._fail_with_warnings(exc) from None
        self._release_warnings()

    def _initialize_checked(self) -> None:
        problems = [msg for v in self._parameters if (msg := v.check(self.values[v.name]))]
        if problems:
            raise FmuError(f"{self.label}: " + "; ".join(problems))
        # Inputs are checked at each step (fmi2Discard), not here: a non-finite start value of an input
        # is set aside for the initial outputs and reported, and the first step is discarded.
        bad = {n: self.values[n] for n in self._real_inputs if not math.isfinite(self.values[n])}
        for n in bad:
            self.values[n] = float(self._by_name[n].start or 0.0)
        try:
            self.initialize()
        except FmuError:
            raise
        except Exception as exc:  # a bug or an unforeseen numerical failure: say where
            raise FmuError(f"{self.label}: initialization failed: {type(exc).__name__}: {exc}\n"
                           f"{traceback.format_exc(limit=4)}") from exc
        finally:
            self.values.update(bad)
        if bad:
            self.warn("non-finite input start value " + ", ".join(f"{n} = {v!r}" for n, v in bad.items())
                      + " (valid range: finite): the initial outputs use the declared start, and every step is "
                      "discarded until the input is finite")
        self._initialized = True
        self._in_init = False
        if self.direct_feedthrough:
            self._refresh_outputs(Fmi2Status.warning, "at initialization")
        else:
            self._check_outputs("initialization")
            self._inputs_changed = False

    def enter_initialization_mode(self):
        self._in_init = True
        self._init_dirty = True

    def _changed(self):
        self._inputs_changed = True
        if self._in_init:
            self._init_dirty = True

    def _lookup(self, vrs, kind: str, call: str) -> list[str]:
        """The variable names of ``vrs`` (all of base type ``kind``), or an FmuError naming the bad one."""
        names = self._names_by_kind[kind]
        try:
            return [names[vr] for vr in vrs]
        except KeyError as exc:
            vr = exc.args[0]
            other = self.vars.get(vr)
            if other is None:
                raise FmuError(f"{self.label}: {call}{kind}: value reference {vr} is not a variable of this FMU "
                               f"(valid range: 0 to {len(self.vars) - 1}, see modelDescription.xml)") from None
            t = type(other).__name__
            a = lambda word: "an" if word[0] in "AEIOU" else "a"
            raise FmuError(f"{self.label}: {call}{kind}: value reference {vr} is {other.name}, {a(t)} {t} variable, "
                           f"not {a(kind)} {kind} (use the {t} functions)") from None

    def _set(self, vrs, values, kind: str) -> None:
        """Bulk write into ``self.values`` (pythonfmu would call one Python setter per variable), within
        what FMI 2.0 allows now: a fixed parameter only before fmi2ExitInitializationMode, nothing after
        fmi2Terminate; a refused value is reported at error level and left unchanged."""
        names = self._lookup(vrs, kind, "set")
        cast, target = _CAST[kind], self.values
        if self._terminated or (self._initialized and not self._fixed_vrs.isdisjoint(vrs)):
            for vr, name, value in zip(vrs, names, values):
                if self._terminated or vr in self._fixed_vrs:
                    why = "after fmi2Terminate" if self._terminated else \
                        "after initialization: a fixed parameter is set before fmi2ExitInitializationMode"
                    self.log(f"{self.label}: {name} is a fixed parameter (or the instance is terminated) and "
                             f"cannot be set {why}; the value {value!r} was ignored", Fmi2Status.error)
                else:
                    target[name] = cast(value)
        else:
            for name, value in zip(names, values):
                target[name] = cast(value)
        self._changed()

    def set_real(self, vrs, values):
        self._set(vrs, values, "Real")

    def set_integer(self, vrs, values):
        self._set(vrs, values, "Integer")

    def set_boolean(self, vrs, values):
        self._set(vrs, values, "Boolean")

    def set_string(self, vrs, values):
        self._set(vrs, values, "String")

    def _get(self, vrs, kind: str) -> list:
        values = self.values
        return [values[n] for n in self._lookup(vrs, kind, "get")]

    def get_integer(self, vrs):
        return self._get(vrs, "Integer")

    def get_boolean(self, vrs):
        return self._get(vrs, "Boolean")

    def get_string(self, vrs):
        return self._get(vrs, "String")

    def _provisional_outputs(self) -> None:
        """Initialization mode: outputs from the parameters and inputs set so far (errors come at exit)."""
        if not self._init_dirty:
            return
        self._init_dirty = False
        saved_values, saved_state = dict(self.values), self.state
        self._provisional = True
        try:
            if any(v.check(self.values[v.name]) for v in self._parameters):
                return
            self.initialize()
            if self.direct_feedthrough:
                self.evaluate()
            bad = [v for v in type(self).variables if v.causality == "output" and v.type == "Real"
                   and not math.isfinite(self.values[v.name])]
            if bad:
                raise FmuError("non-finite")
        except Exception:
            outputs = {v.name for v in type(self).variables if v.causality == "output"}
            self.values = {k: (saved_values[k] if k in outputs else v) for k, v in self.values.items()}
            self.state = saved_state
        finally:
            self._provisional = False

    def get_real(self, vrs):
        if self._in_init and not self._initialized:
            self._provisional_outputs()
        elif self.direct_feedthrough and self._initialized and self._inputs_changed:
            self._refresh_outputs()
        return self._get(vrs, "Real")

    def _refresh_outputs(self, level=Fmi2Status.error, when: str = "") -> bool:
        """Recompute algebraic outputs; on failure log it (at ``level``) and keep the last valid outputs."""
        bad = self._non_finite(self._real_inputs)
        saved = dict(self.values)
        try:
            if bad:
                raise FmuError(f"non-finite input: {', '.join(bad)} (valid range: finite)")
            self.evaluate()
            self._check_outputs("the evaluation")
        except Exception as exc:
            self.values = saved
            detail = str(exc) if isinstance(exc, FmuError) else f"{type(exc).__name__}: {exc}"
            self.log(f"{self.label}: outputs not updated{(' ' + when) if when else ''}: {detail}; "
                     "the last valid outputs are kept", level)
            return False
        self._inputs_changed = False
        return True

    def do_step(self, current_time: float, step_size: float) -> bool:
        ok = self._do_step(current_time, step_size)
        self._release_warnings()
        if ok:
            self._next_time = current_time + step_size
        return ok

    def _sequence_error(self, current_time: float) -> str | None:
        """What the FMI 2.0 state machine forbids about this fmi2DoStep, or None."""
        if self._terminated:
            return "fmi2DoStep called after fmi2Terminate"
        if not self._initialized:
            return "fmi2DoStep called before a successful initialization"
        if self._next_time is not None and abs(current_time - self._next_time) > 1e-9 * max(1.0, abs(self._next_time)):
            return (f"communication point {current_time:.9g} s is not where the last step ended "
                    f"({self._next_time:.9g} s): a step cannot jump back or skip time")
        return None

    def terminate(self):
        self._terminated = True

    def _do_step(self, current_time: float, step_size: float) -> bool:
        problem = self._sequence_error(current_time)
        if problem:
            self.log(f"{self.label}: {problem}", Fmi2Status.error)
            return False
        bad = self._non_finite(self._real_inputs)
        if bad:
            self.log(f"{self.label}: at t = {current_time:.9g} s, non-finite input: {', '.join(bad)} "
                     f"(valid range: finite); the step was rejected and the state kept", Fmi2Status.error)
            return False
        if not (math.isfinite(step_size) and step_size > 0.0):
            self.log(f"{self.label}: communication step size = {step_size!r} s is invalid: "
                     "valid range is (0, inf)", Fmi2Status.error)
            return False
        saved_state = None if self.state is None else self.state.copy()
        # a step changes the state and the outputs only (slaves write nothing else into values)
        values = self.values
        saved_outputs = [values[n] for n in self._outputs]
        try:
            self.step(current_time - self.start_time, step_size)
            self._check_outputs(f"the step from t = {current_time:.9g} s")
            self._inputs_changed = False  # outputs now match the inputs
        except Exception as exc:
            self.state = saved_state
            values.update(zip(self._outputs, saved_outputs))
            detail = str(exc) if isinstance(exc, FmuError) else f"{type(exc).__name__}: {exc}"
            self.log(f"{self.label}: step from t = {current_time:.9g} s by {step_size:.9g} s failed: "
                     f"{detail}; the state was kept at its last valid value", Fmi2Status.error)
            return False
        return True

    def _non_finite(self, names: list[str]) -> list[str]:
        """``name = value`` of the non-finite ones among ``names`` (one fast pass when all are finite)."""
        v = self.values
        if all(map(math.isfinite, [v[n] for n in names])):
            return []
        return [f"{n} = {v[n]!r}" for n in names if not math.isfinite(v[n])]

    def _check_outputs(self, where: str) -> None:
        bad = self._non_finite(self._real_outputs)
        if bad:
            raise FmuError(f"{self.label}: {where} produced non-finite outputs: {', '.join(bad)}")
