"""The model-exchange master: a whole system of Model Exchange FMUs solved as one ODE.

Beside the co-simulation algorithms of :mod:`.master` (Gauss-Seidel, Jacobi: each FMU integrates itself
between communication points, and the coupling between them is held or extrapolated over a step, an error
of its own), this master instantiates every component as Model Exchange (FMI 2.0 §3) and integrates all
their continuous states together with one of scipy's integrators. The coupling is then exact at every
right-hand-side evaluation: the only error left is the integrator's, set by its tolerance.

- **One right-hand side.** The states of all components are one vector x (each component's block in the
  system's order). At every evaluation f(t, x) each component, in the dependency order of the connections
  (``Master._order``: the same graph as Gauss-Seidel's, edges into components whose outputs depend on
  inputs), gets fmi2SetTime, fmi2SetContinuousStates and its inputs from the outputs already evaluated, and
  gives its outputs; the components fed by one evaluated after them (a craft by the force on it) get their
  inputs once more; then every component with states gives fmi2GetDerivatives. Components without states
  (ElectrostaticForce, ChargeController, ...) are the algebraic part evaluated between. The calls go to the
  FMUs' own functions with buffers prepared once (the zero-order-hold loop's :class:`.master.Exchange`
  holds the outputs).
- **Integrator.** scipy.integrate's ``LSODA`` by default (Adams for non-stiff phases, BDF when it detects
  stiffness, as the charging loops make the TwoCraftTether system), or any of ``BDF``, ``Radau``, ``DOP853``,
  ``RK45``; relative tolerance ``rtol``, absolute tolerance ``rtol`` times each state's nominal value
  (fmi2GetNominalsOfContinuousStates, as FMPy and OMSimulator set CVODE's). The system's communication
  points (its step) are where the recorder samples, from the integrator's dense output: they do not stop it.
- **Events** (FMI 2.0 §3.1): *state events*, where an event indicator changes sign within a step, located by
  bisection on the dense output to a relative 1e-12 of the time, the event handled at the right end (the
  indicator's new sign); *time events*, the earliest ``nextEventTime`` of the components, where the
  integrator stops; *step events*, a component asking for one in fmi2CompletedIntegratorStep (called only
  for FMUs that need it). At an event: the system evaluated there, every component to event mode, then
  passes in dependency order of set inputs, fmi2NewDiscreteStates, get outputs until no component needs new
  discrete states and the outputs stand still (at most 100 passes); continuous time mode again, the states
  read back (an event may reset them: BouncingBall's bounce) and the integrator restarted there. A
  component's ``terminateSimulation`` ends the run at that time (:class:`.master.SimulationTerminated`).

The dependency order needs each output's dependencies on inputs (modelDescription.xml): an FMU whose
outputs depend on its inputs in Model Exchange but says otherwise for Co-Simulation would be evaluated with
its previous inputs. The coulombfmu FMUs' connected outputs depend on states and time only, except those of
the direct-feedthrough ones, which say so.
"""

from __future__ import annotations

import ctypes
import math
import time

import numpy as np
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import fmi2Boolean, fmi2EventInfo, fmi2Real, fmi2True
from fmpy.fmi3 import fmi3Boolean, fmi3Float64
from scipy import integrate

from .master import Exchange, Master, SimulationError, SimulationTerminated
from .ssd import SspError, System

#: the integrators a run may choose (scipy.integrate's OdeSolver classes)
METHODS = ("LSODA", "BDF", "Radau", "DOP853", "RK45")
#: the event iteration's limit on passes over the components at one event
MAX_EVENT_PASSES = 100
#: a state event's time is located to this fraction of max(1, |t|)
EVENT_TIME_RESOLUTION = 1e-12


class ComponentEquations:
    """One component's Model Exchange calls, on its own FMI functions with buffers prepared once: its block
    ``states`` of the system's state vector and ``indicators`` of its event indicators."""

    def __init__(self, master: "ModelExchangeMaster", name: str, states: slice, indicators: slice):
        rt = master.components[name]
        self.name, self.rt = name, rt
        self.states, self.indicators = states, indicators
        self.nx, self.nz = states.stop - states.start, indicators.stop - indicators.start
        slave = rt.fmu.slave
        lib = ctypes.CDLL(None, handle=slave.dll._handle)        # the FMU's library, FMPy's argtypes left alone
        self.fmi3 = rt.fmu.fmi3
        self.fn = {}
        for call in ("fmi2SetTime", "fmi2SetContinuousStates", "fmi2GetDerivatives", "fmi2GetEventIndicators",
                     "fmi2CompletedIntegratorStep", "fmi2GetContinuousStates", "fmi2EnterEventMode",
                     "fmi2NewDiscreteStates", "fmi2EnterContinuousTimeMode", "fmi2GetNominalsOfContinuousStates"):
            own = FMI3_CALLS[call] if self.fmi3 else call
            try:
                self.fn[call] = getattr(lib, own)
            except AttributeError:
                raise SspError(f"component {name!r}: its binary has no {own}, which FMI "
                               f"{'3.0' if self.fmi3 else '2.0'} Model Exchange requires") from None
            self.fn[call].restype = ctypes.c_int
        self.component = ctypes.c_void_p(slave.component)
        # the FMU reads and writes its blocks of the master's arrays in place
        self.x = (fmi2Real * self.nx).from_address(master.x.ctypes.data + 8 * states.start) if self.nx else None
        self.dx = (fmi2Real * self.nx).from_address(master.dx.ctypes.data + 8 * states.start) if self.nx else None
        self.z = (fmi2Real * self.nz).from_address(master.z.ctypes.data + 8 * indicators.start) if self.nz else None
        self.n_x, self.n_z = ctypes.c_size_t(self.nx), ctypes.c_size_t(self.nz)
        cap = rt.fmu.md.modelExchange
        self.event_info = fmi2EventInfo()
        if self.fmi3:
            self.completed_step_needed = bool(getattr(cap, "needsCompletedIntegratorStep", False))
            self.enter, self.terminate = fmi3Boolean(), fmi3Boolean()
            # fmi3UpdateDiscreteStates' six outputs, copied into event_info (FMI 2.0's fields, the same meanings)
            self._update = [fmi3Boolean() for _ in range(5)] + [fmi3Float64()]
            self._update_refs = [ctypes.byref(x) for x in self._update]
        else:
            self.completed_step_needed = not bool(getattr(cap, "completedIntegratorStepNotNeeded", False))
            self.enter, self.terminate = fmi2Boolean(), fmi2Boolean()

    def call(self, name: str, *args) -> None:
        """An FMI 2.0 Model Exchange call by its FMI 2.0 name; an FMI 3.0 FMU's own function in its place (the
        same arguments, but fmi3NewDiscreteStates' outputs, event_info, and a C bool for noSetFMUState...)."""
        if self.fmi3 and name == "fmi2NewDiscreteStates":
            status = self.fn[name](self.component, *self._update_refs)
            u, info = self._update, self.event_info
            info.newDiscreteStatesNeeded, info.terminateSimulation = int(u[0].value), int(u[1].value)
            info.nominalsOfContinuousStatesChanged, info.valuesOfContinuousStatesChanged = int(u[2].value), int(u[3].value)
            info.nextEventTimeDefined, info.nextEventTime = int(u[4].value), u[5].value
        elif self.fmi3 and name == "fmi2CompletedIntegratorStep":
            status = self.fn[name](self.component, fmi3Boolean(bool(args[0])), *args[1:])
        else:
            status = self.fn[name](self.component, *args)
        if status > 1:
            raise FMICallException(function=FMI3_CALLS[name] if self.fmi3 else name, status=status)


#: the FMI 3.0 function of each FMI 2.0 Model Exchange call the master makes
FMI3_CALLS = {"fmi2SetTime": "fmi3SetTime", "fmi2SetContinuousStates": "fmi3SetContinuousStates",
              "fmi2GetDerivatives": "fmi3GetContinuousStateDerivatives",
              "fmi2GetEventIndicators": "fmi3GetEventIndicators",
              "fmi2CompletedIntegratorStep": "fmi3CompletedIntegratorStep",
              "fmi2GetContinuousStates": "fmi3GetContinuousStates", "fmi2EnterEventMode": "fmi3EnterEventMode",
              "fmi2NewDiscreteStates": "fmi3UpdateDiscreteStates",
              "fmi2EnterContinuousTimeMode": "fmi3EnterContinuousTimeMode",
              "fmi2GetNominalsOfContinuousStates": "fmi3GetNominalsOfContinuousStates"}


class ModelExchangeMaster(Master):
    """A system run as one ODE (module docstring). ``rtol``: the integrator's relative tolerance; ``method``:
    one of :data:`METHODS`."""

    interface = "ModelExchange"
    direct = False

    def __init__(self, system: System, overrides: list[str] = (), rtol: float = 1e-8, method: str = "LSODA"):
        if not (isinstance(rtol, (int, float)) and math.isfinite(rtol) and 1e-14 <= rtol <= 1e-2):
            raise SspError(f"rtol = {rtol!r} is invalid: valid range is [1e-14, 1e-2]")
        if method not in METHODS:
            raise SspError(f"method {method!r} is invalid: valid values are {', '.join(METHODS)}")
        self.rtol, self.method = float(rtol), method
        super().__init__(system, "gauss-seidel", overrides)
        self.algorithm = "model-exchange"
        try:
            self._prepare()
        except Exception:
            self.close()               # the instances made so far are freed, whatever failed
            raise

    def _prepare(self) -> None:
        """The buffers and each component's prepared calls (its blocks of the states and indicators)."""
        system = self.system
        self.exchange = Exchange(self)
        self.stats = {"rhs_evaluations": 0, "steps": 0, "state_events": 0, "time_events": 0, "step_events": 0}
        n_x = n_z = 0
        blocks = []
        for name in self.order:
            md = self.components[name].fmu.md
            # FMPy counts an FMI 3.0 array's elements (FMI 2.0: one derivative each)
            nx, nz = int(md.numberOfContinuousStates or 0), int(md.numberOfEventIndicators or 0)
            blocks.append((name, slice(n_x, n_x + nx), slice(n_z, n_z + nz)))
            n_x, n_z = n_x + nx, n_z + nz
        self.x, self.dx, self.z = np.zeros(n_x), np.zeros(n_x), np.zeros(n_z)
        self.equations = [ComponentEquations(self, *b) for b in blocks]
        self.plans = [self.exchange.plans[name] for name in self.order]
        # components with an input from one evaluated after them (a stateful one fed by a force: its outputs
        # come first, from its states): their inputs again at the end of each evaluation, for their derivatives
        position = {name: i for i, name in enumerate(self.order)}
        self.late = [self.exchange.plans[name] for name in self.order
                     if any(position[src] > position[name] for items in self.components[name].inputs.values()
                            for _, src, _ in items)]
        self.time = system.start_time
        self.next_time_event = math.inf

    # -- the system's equations ---------------------------------------------------------------------------
    def _guard(self, eq: ComponentEquations, call, *args):
        try:
            return call(*args)
        except FMICallException as exc:
            if exc.status == 4:
                eq.rt.fmu.fatal = True
            raise SimulationError(self._failure(eq.name, self.time, exc.function, exc)) from None

    def evaluate(self, t: float, x: np.ndarray) -> None:
        """Every component at time t and states x, in dependency order: its outputs from its states and inputs."""
        self.time = t
        if x is not self.x:
            self.x[:] = x
        ex, c_t = self.exchange, ctypes.c_double(t)
        t0 = time.perf_counter()
        try:
            for eq, plan in zip(self.equations, self.plans):
                eq.call("fmi2SetTime", c_t)
                if eq.nx:
                    eq.call("fmi2SetContinuousStates", eq.x, eq.n_x)
                ex.set_inputs(plan)
                ex.get_outputs(plan)
            for plan in self.late:
                eq = plan["rt"]
                ex.set_inputs(plan)
                ex.get_outputs(plan)
        except FMICallException as exc:
            name = eq.name
            raise SimulationError(self._failure(name, t, exc.function, exc)) from None
        finally:
            self.fmu_time += time.perf_counter() - t0

    def derivatives(self, t: float, x: np.ndarray) -> np.ndarray:
        """f(t, x) of the whole system."""
        self.evaluate(t, x)
        self.stats["rhs_evaluations"] += 1
        t0 = time.perf_counter()
        for eq in self.equations:
            if eq.nx:
                self._guard(eq, eq.call, "fmi2GetDerivatives", eq.dx, eq.n_x)
        self.fmu_time += time.perf_counter() - t0
        return self.dx.copy()

    def indicators(self, t: float, x: np.ndarray) -> np.ndarray:
        """Every component's event indicators at time t and states x."""
        self.evaluate(t, x)
        for eq in self.equations:
            if eq.nz:
                self._guard(eq, eq.call, "fmi2GetEventIndicators", eq.z, eq.n_z)
        return self.z.copy()

    def _read_states(self) -> None:
        for eq in self.equations:
            if eq.nx:
                self._guard(eq, eq.call, "fmi2GetContinuousStates", eq.x, eq.n_x)

    def nominals(self) -> np.ndarray:
        out = np.ones(len(self.x))
        buf = (fmi2Real * max(len(self.x), 1))()
        for eq in self.equations:
            if eq.nx:
                self._guard(eq, eq.call, "fmi2GetNominalsOfContinuousStates", buf, eq.n_x)
                out[eq.states] = np.abs(np.frombuffer(buf, count=eq.nx))
        return np.where(out > 0, out, 1.0)

    # -- initialization and events ------------------------------------------------------------------------
    def initialize(self) -> None:
        """Parameters and start values (as the co-simulation masters), one exchange in dependency order in
        initialization mode, then the initial event iteration and continuous time mode."""
        super().initialize()           # ends in event mode (FMI 2.0 §3.2.3), with the initial exchange done
        self.time = self.system.start_time
        self._read_states()
        self._event_iteration(entered=True)

    def _event_iteration(self, entered: bool = False) -> None:
        """The event at self.time with states self.x (evaluated): event mode, the discrete changes of every
        component until they stand still, continuous time mode, the states read back."""
        if not entered:
            for eq in self.equations:
                self._guard(eq, eq.call, "fmi2EnterEventMode")
        ex, terminated, next_time = self.exchange, None, math.inf
        for _ in range(MAX_EVENT_PASSES):
            needed, before = False, ex.values.copy()
            next_time = math.inf
            for eq, plan in zip(self.equations, self.plans):
                try:
                    ex.set_inputs(plan)
                    eq.call("fmi2NewDiscreteStates", ctypes.byref(eq.event_info))
                    ex.get_outputs(plan)
                except FMICallException as exc:
                    raise SimulationError(self._failure(eq.name, self.time, exc.function, exc)) from None
                info = eq.event_info
                needed |= bool(info.newDiscreteStatesNeeded)
                if info.terminateSimulation and terminated is None:
                    terminated = eq.name
                if info.nextEventTimeDefined:
                    if not float(info.nextEventTime) > self.time:
                        raise SimulationError(f"component {eq.name!r} announced its next time event at t = "
                                              f"{float(info.nextEventTime)!r} s, not after the present "
                                              f"t = {self.time!r} s (FMI 2.0 §3.2.2)")
                    next_time = min(next_time, float(info.nextEventTime))
            if terminated is not None or (not needed and np.array_equal(before, ex.values)):
                break
        else:
            raise SimulationError(f"the event iteration at t = {self.time:.9g} s did not settle in "
                                  f"{MAX_EVENT_PASSES} passes (the components keep changing their discrete states)")
        for eq in self.equations:
            self._guard(eq, eq.call, "fmi2EnterContinuousTimeMode")
        self._read_states()
        self.next_time_event = next_time
        if terminated is not None:
            raise SimulationTerminated(terminated, self.time, completed=True)

    def _step_event(self) -> bool:
        """fmi2CompletedIntegratorStep of the components that need it (after an accepted step, evaluated at
        its end): True if one asks for an event there; a terminateSimulation ends the run."""
        wanted = False
        for eq in self.equations:
            if eq.completed_step_needed:
                self._guard(eq, eq.call, "fmi2CompletedIntegratorStep", fmi2True, ctypes.byref(eq.enter),
                            ctypes.byref(eq.terminate))
                wanted |= bool(eq.enter.value)
                if eq.terminate.value:
                    raise SimulationTerminated(eq.name, self.time, completed=True)
        return wanted

    @staticmethod
    def _crossed(z0: np.ndarray, z1: np.ndarray) -> bool:
        return bool(np.any((z0 > 0) != (z1 > 0)))

    def _locate(self, sol, t0: float, t1: float, z0: np.ndarray) -> float:
        """The earliest sign change of an indicator in (t0, t1] on the dense output: the right end of a
        bracket of relative width EVENT_TIME_RESOLUTION."""
        lo, hi = t0, t1
        while hi - lo > EVENT_TIME_RESOLUTION * max(1.0, abs(hi)):
            mid = 0.5 * (lo + hi)
            if self._crossed(z0, self.indicators(mid, sol(mid))):
                hi = mid
            else:
                lo = mid
        return hi

    # -- the run ------------------------------------------------------------------------------------------
    def run(self, h: float, n: int, sample, wanted=None) -> int:
        """Integrate from the start time to the n-th communication point t0 + n h, calling ``sample(k)`` with
        the system evaluated at each point k (1..n) that ``wanted(k)`` accepts (default: all; the last is
        always sampled). A point at an event's time is sampled after the event (the right limit, what a
        co-simulation step ending there gives). Returns the number of points reached."""
        t0 = self.system.start_time
        t_stop = t0 + n * h
        self.k = 1
        atol = self.rtol * self.nominals()

        def point(k: int) -> float:
            return t0 + k * h

        def at(t: float, k: int) -> bool:
            return abs(point(k) - t) <= 1e-9 * max(1.0, abs(t), h)

        def sample_before(t_end: float, sol) -> None:
            """The points in (last, t_end), and t_end itself if no event happens there, from ``sol``."""
            ks = []
            while self.k <= n and point(self.k) < t_end and not at(t_end, self.k):
                if wanted is None or self.k == n or wanted(self.k):
                    ks.append(self.k)
                self.k += 1
            if ks:
                times = t0 + np.array(ks, dtype=float) * h
                states = sol(times) if sol is not None else np.repeat(self.x[:, None], len(ks), axis=1)
                for j, kj in enumerate(ks):
                    self.evaluate(float(times[j]), states[:, j])
                    sample(kj)

        def sample_now() -> None:
            """The point at self.time (evaluated), if there is one."""
            if self.k <= n and at(self.time, self.k):
                if wanted is None or self.k == n or wanted(self.k):
                    sample(self.k)
                self.k += 1

        try:
            z = self.indicators(self.time, self.x)
            while self.k <= n:
                t_bound = min(t_stop, self.next_time_event)
                if len(self.x) == 0:
                    # no continuous state: from event to event, the outputs at the points between
                    sample_before(t_bound, None)
                    self.evaluate(t_bound, self.x)
                    event = "time" if self.next_time_event <= t_stop else None
                else:
                    event = self._integrate(t_bound, t_stop, atol, z, sample_before)
                if event is None:
                    sample_now()
                    break
                self.stats[f"{event}_events"] += 1
                try:
                    self._event_iteration()
                finally:
                    sample_now()
                z = self.indicators(self.time, self.x)
        finally:
            self.reached = self.k - 1
        return self.reached

    def _integrate(self, t_bound: float, t_stop: float, atol: np.ndarray, z: np.ndarray, sample_before) -> str | None:
        """From (self.time, self.x) toward t_bound, sampling the points passed; stops at the first event and
        evaluates the system there. Returns the event's kind ("state", "step", "time"), or None at t_stop."""
        solver = getattr(integrate, self.method)(self.derivatives, self.time, self.x.copy(), t_bound,
                                                 rtol=self.rtol, atol=atol)
        while True:
            t_prev = solver.t
            message = solver.step()
            if solver.status == "failed":
                raise SimulationError(f"the {self.method} integrator failed at t = {solver.t:.9g} s: {message}")
            self.stats["steps"] += 1
            sol = solver.dense_output()
            z_new = self.indicators(solver.t, solver.y)
            if len(z) and self._crossed(z, z_new):
                te = self._locate(sol, t_prev, solver.t, z)
                sample_before(te, sol)
                self.evaluate(te, sol(te))
                return "state"
            if self._step_event():
                sample_before(solver.t, sol)
                self.evaluate(solver.t, solver.y)
                return "step"
            z = z_new
            sample_before(solver.t, sol)
            if solver.status == "finished":
                self.evaluate(solver.t, solver.y)
                return "time" if self.next_time_event <= t_stop else None
