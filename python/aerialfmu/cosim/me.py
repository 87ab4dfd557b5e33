"""A Model Exchange unit in the fixed-step loop: an FMI 2.0 ME instance integrated between
communication points by FMPy's bundled SUNDIALS CVode (fmpy.sundials.CVodeSolver, the solver
fmpy.simulate_fmu(..., fmi_type='ModelExchange', solver='CVode') uses).

`Fmi2MeInstance` has the members of aerialfmu.fmu's Co-Simulation instances, so cosim.plan's
loop hosts it unchanged: its `do_step(component, t, h, noSetFMUStatePriorToCurrentPoint)`
integrates the FMU's continuous states over [t, t + h] and returns a status like fmi2DoStep.

One communication step [t, t + h] (the loop has set the inputs, held over the step):

1. fmi2SetTime(t); CVode restarts from the FMU's states at t (CVodeReInit; its absolute
   tolerances are the states' nominals x the relative tolerance, as FMPy's). The restart is
   what the held input asks for: the input jumps at t, so the right-hand side is only smooth
   inside the step. It also means the solver keeps no history between steps, so FMU state
   get/set (the batch runner's warm starts) restore everything there is.
2. CVode integrates to the next stop: t + h, or the FMU's nextEventTime when that comes first
   (CVodeSetStopTime: the solver never evaluates the right-hand side past a time event).
3. At a stop: fmi2SetTime, fmi2CompletedIntegratorStep (when the FMU needs it); at a time
   event, a state event (event indicators) or a step event: fmi2EnterEventMode,
   fmi2NewDiscreteStates until no new discrete states are needed (nextEventTime updated),
   fmi2EnterContinuousTimeMode, and CVode restarts from the states after the event.
4. After the step the loop reads the outputs (computed by the FMU from its states and time).

The right-hand side calls FMPy's typed fmi2SetTime / fmi2SetContinuousStates /
fmi2GetDerivatives pointers directly; a failed call (status above Warning) is kept and makes
`do_step` return it, since CVode's callbacks cannot raise.
"""

from __future__ import annotations

import ctypes
import math
from collections.abc import Mapping
from typing import Any

from aerialfmu import fmpy_logging
from aerialfmu.errors import ConfigError, CosimError
from aerialfmu.fmu import STATUS_NAMES, TERMINATE_SIMULATION, WARNING, Fmi2Instance, FmuFile, typed_functions

#: CVode's relative tolerance for an ME unit unless the set-up gives one (absolute: this x each
#: state's nominal). CVode restarts at every communication point (module doc), at order 1, so
#: its error per step is larger than its tolerance suggests: in the 40 s scenario with PID
#: (whose Table 3 figures do not move under last-bit perturbations) the figures are within
#: 1e-6 relative of the CS plant's from rtol 1e-12 on (1e-10: theta's RMS 9e-6 off, 1e-11:
#: 2e-6); scripts/me_table3.py prints them.
DEFAULT_RELATIVE_TOLERANCE = 1e-12
#: The most internal CVode steps in one call (one communication step or part of one).
MAX_NUM_STEPS = 5000
ERROR = 3  # fmi2Error


def supports_model_exchange(fmu: FmuFile) -> bool:
    return fmu.model_description.modelExchange is not None


def check_model_exchange(fmu: FmuFile, unit: str) -> None:
    """ConfigError unless `fmu` can be hosted as an ME unit here (FMI 2.0 with <ModelExchange>)."""
    md = fmu.model_description
    if md.modelExchange is None:
        raise ConfigError(f"{unit} ({fmu.model_identifier}): {fmu.path.name} declares no <ModelExchange> interface")
    if fmu.fmi_version != "2.0":
        raise ConfigError(
            f"{unit} ({fmu.model_identifier}): an ME unit must be an FMI 2.0 FMU here "
            f"(this one is FMI {fmu.fmi_version})"
        )


def _close(a: float, b: float) -> bool:
    """Two times the same event (FMPy's simulate_fmu compares with a relative tolerance too)."""
    return math.isclose(a, b, rel_tol=1e-12, abs_tol=1e-12)


class _NoInput:
    """CVodeSolver's `input`: the root function applies it; an ME unit's inputs are set by the loop."""

    def apply(self, time: float, **kwargs: Any) -> None:
        return None


class Fmi2MeInstance(Fmi2Instance):
    """One FMI 2.0 Model Exchange instance (FMPy's FMU2Model) with CVode between communication
    points (module doc). `relative_tolerance`: CVode's (default DEFAULT_RELATIVE_TOLERANCE)."""

    api = {
        **Fmi2Instance.api,
        "DoStep": "CVode over the ME unit (fmi2GetDerivatives)",
    }

    def __init__(self, name: str, fmu: FmuFile, log_lines: int = 50, relative_tolerance: float | None = None):
        super().__init__(name, fmu, log_lines)
        check_model_exchange(fmu, name)
        rtol = DEFAULT_RELATIVE_TOLERANCE if relative_tolerance is None else float(relative_tolerance)
        if not (0.0 < rtol < 1.0):
            raise ConfigError(f"{name}: the ME relative tolerance must be in (0, 1), got {rtol}")
        self.relative_tolerance = rtol
        md = fmu.model_description
        self.nx = int(md.numberOfContinuousStates)
        self.nz = int(md.numberOfEventIndicators)
        self.needs_completed_integrator_step = bool(md.modelExchange.needsCompletedIntegratorStep)
        self.solver: Any = None
        self.next_event_time: float | None = None
        self.continuous_time_mode = False
        self._start_time = 0.0
        #: (C function, status) of the first failed call inside the solver's callbacks.
        self._failed: tuple[str, int] | None = None
        #: Events handled in communication steps (time, state and step events).
        self.n_events = 0

    # ---- life cycle ----

    def instantiate(self, instance_name: str, logging_on: bool = False) -> None:
        from fmpy.fmi2 import FMU2Model

        md = self.file.model_description
        try:
            self.slave = FMU2Model(
                guid=md.guid,
                unzipDirectory=self.file.unzipdir,
                modelIdentifier=md.modelExchange.modelIdentifier,
                instanceName=instance_name,
            )
            fmpy_logging.register(instance_name, self.log_message)
            self.slave.instantiate(callbacks=fmpy_logging.callbacks(), loggingOn=logging_on)
        except Exception as e:  # noqa: BLE001
            raise CosimError(self.failure(f"cannot instantiate {self.file.path.name} (ModelExchange): {e}")) from e
        self.bind(self.slave)

    def bind(self, slave) -> None:
        """The per-step calls and the solver's callbacks on an instantiated FMU2Model (tests
        bind a stand-in with the same methods and typed functions)."""
        self.slave = slave
        self.component = component = slave.component
        f = typed_functions(slave)
        self.get_real = f["fmi2GetReal"]
        self.set_real = f["fmi2SetReal"]
        self.do_step = self._do_step
        self.solver = None
        self.continuous_time_mode = False
        failed = self._fail_inside
        set_time, set_x, get_x = f["fmi2SetTime"], f["fmi2SetContinuousStates"], f["fmi2GetContinuousStates"]
        get_dx, get_z, get_nominals = (
            f["fmi2GetDerivatives"],
            f["fmi2GetEventIndicators"],
            f["fmi2GetNominalsOfContinuousStates"],
        )

        # The solver's callbacks (CVodeSolver's signatures): FMPy's typed pointers, statuses kept.
        def cb_set_time(t):
            if (s := set_time(component, t)) > WARNING:
                failed("fmi2SetTime", s)

        def cb_set_x(x, nx):
            if (s := set_x(component, x, nx)) > WARNING:
                failed("fmi2SetContinuousStates", s)

        def cb_get_x(x, nx):
            if (s := get_x(component, x, nx)) > WARNING:
                failed("fmi2GetContinuousStates", s)

        def cb_get_dx(dx, nx):
            if (s := get_dx(component, dx, nx)) > WARNING:
                failed("fmi2GetDerivatives", s)

        def cb_get_z(z, nz):
            if nz and (s := get_z(component, z, nz)) > WARNING:
                failed("fmi2GetEventIndicators", s)

        def cb_get_nominals(x, nx):
            if (s := get_nominals(component, x, nx)) > WARNING:
                failed("fmi2GetNominalsOfContinuousStates", s)

        self._callbacks = (cb_get_x, cb_set_x, cb_get_dx, cb_get_z, cb_get_nominals, cb_set_time)

    def _fail_inside(self, fn: str, status: int) -> None:
        if self._failed is None:
            self._failed = (fn, status)

    def exit_initialization_mode(self) -> None:
        """fmi2ExitInitializationMode, the initial event iteration, Continuous-Time Mode; CVode
        is created at the start time."""
        super().exit_initialization_mode()
        self._event_iteration()
        self.call("fmi2EnterContinuousTimeMode", self.slave.enterContinuousTimeMode)
        self.continuous_time_mode = True
        self.solver = self._new_solver(self._start_time)

    def setup_experiment(self, start_time: float, stop_time: float | None) -> None:
        super().setup_experiment(start_time, stop_time)
        self._start_time = start_time

    def reset(self) -> None:
        super().reset()
        self.continuous_time_mode = False
        self.next_event_time = None

    def free(self) -> None:
        self.solver = None  # CVodeSolver frees its SUNDIALS memory when collected
        super().free()

    def set_fmu_state(self, state) -> None:
        """fmi2SetFMUstate, then one pass through Event Mode: the state was taken after a step,
        in Continuous-Time Mode, and the FMU tells its nextEventTime only from
        fmi2NewDiscreteStates (the restored state may lie before an event the instance has
        already passed). CVode keeps nothing between steps (module doc)."""
        super().set_fmu_state(state)
        self.call("fmi2EnterEventMode", self.slave.enterEventMode)
        self._event_iteration()
        self.call("fmi2EnterContinuousTimeMode", self.slave.enterContinuousTimeMode)
        self.continuous_time_mode = True

    def set_start_values(self, values: Mapping[str, object]) -> None:
        """Before initialization as for CS; in Continuous-Time Mode (a warm start's swept
        values) inside Event Mode, where FMI 2.0 ME allows setting tunable parameters."""
        if not self.continuous_time_mode or not values:
            super().set_start_values(values)
            return
        self.call("fmi2EnterEventMode", self.slave.enterEventMode)
        super().set_start_values(values)
        self._event_iteration()
        self.call("fmi2EnterContinuousTimeMode", self.slave.enterContinuousTimeMode)

    def _event_iteration(self) -> None:
        """fmi2NewDiscreteStates until newDiscreteStatesNeeded is false; keeps nextEventTime."""
        for _ in range(1000):
            needed, terminate, _nominals_changed, _values_changed, defined, t_next = self.call(
                "fmi2NewDiscreteStates", self.slave.newDiscreteStates
            )
            if terminate:
                raise CosimError(self.failure(f"{self.name}: fmi2NewDiscreteStates set terminateSimulation"))
            self.next_event_time = t_next if defined else None
            if not needed:
                return
        raise CosimError(self.failure(f"{self.name}: fmi2NewDiscreteStates did not converge in 1000 iterations"))

    def _new_solver(self, t: float):
        from fmpy.sundials import CVodeSolver

        get_x, set_x, get_dx, get_z, get_nominals, set_time = self._callbacks
        solver = CVodeSolver(
            nx=self.nx,
            nz=self.nz,
            get_x=get_x,
            set_x=set_x,
            get_dx=get_dx,
            get_z=get_z,
            get_nominals=get_nominals,
            set_time=set_time,
            input=_NoInput(),
            startTime=t,
            relativeTolerance=self.relative_tolerance,
            maxNumSteps=MAX_NUM_STEPS,
        )
        return solver

    # ---- one communication step ----

    def _do_step(self, c, t: float, h: float, no_set_prior: int) -> int:
        """Integrates [t, t + h] (module doc); the status as fmi2DoStep's, or
        TERMINATE_SIMULATION when the FMU asked to stop."""
        self._failed = None
        try:
            status = self._integrate(t, t + h, no_set_prior)
        except Exception as e:  # noqa: BLE001 - CVode's RuntimeError, an FMPy call's exception
            self.log.append(f"[{self.name}] CVode over [{t!r}, {t + h!r}]: {e}")
            return ERROR
        if self._failed is not None:
            fn, s = self._failed
            self.log.append(f"[{self.name}] {fn} returned {STATUS_NAMES.get(s, s)} inside CVode")
            return s
        return status

    def _integrate(self, t: float, t_end: float, no_set_prior: int) -> int:
        slave, solver = self.slave, self.solver
        slave.setTime(t)
        solver.reset(t)
        tc = t
        while not (tc >= t_end or _close(tc, t_end)):
            te = self.next_event_time
            t_next = t_end
            time_event = False
            # A time event inside (tc, t_end] ends this stretch; one at tc was handled before.
            if te is not None and te > tc and not _close(te, tc) and (te < t_end or _close(te, t_end)):
                time_event = True
                if te < t_end and not _close(te, t_end):
                    t_next = te
            if (s := _set_stop_time(solver.cvode_mem, t_next)) != 0:
                raise CosimError(f"CVodeSetStopTime({t_next!r}) returned {s}")
            _flag_positive, roots, tc = solver.step(tc, t_next)
            if self._failed is not None:
                return ERROR
            # CVodeSolver.step's first value is "flag > 0", which CV_TSTOP_RETURN also is: a
            # state event is a root found.
            state_event = bool(self.nz) and bool(roots.any())
            slave.setTime(tc)
            step_event = False
            if self.needs_completed_integrator_step:
                step_event, terminate = slave.completedIntegratorStep(no_set_prior)
                if terminate:
                    return TERMINATE_SIMULATION
            if (time_event and _close(tc, t_next)) or state_event or step_event:
                self.n_events += 1
                slave.enterEventMode()
                self._event_iteration()
                slave.enterContinuousTimeMode()
                solver.reset(tc)
        return 0


def _cvode_set_stop_time():
    """SUNDIALS' CVodeSetStopTime from the CVode library FMPy bundles (FMPy binds most of the
    API but not this one); CVode clears the stop time once reached, so it is set per stretch."""
    from fmpy.sundials import cvode

    fn = cvode.sundials_cvode.CVodeSetStopTime
    fn.argtypes = [ctypes.c_void_p, ctypes.c_double]
    fn.restype = ctypes.c_int
    return fn


_STOP_TIME_FN: Any = None


def _set_stop_time(cvode_mem, t: float) -> int:
    global _STOP_TIME_FN
    if _STOP_TIME_FN is None:
        _STOP_TIME_FN = _cvode_set_stop_time()
    return _STOP_TIME_FN(cvode_mem, t)


_MIXED: dict[type, type] = {}


def new_me_instance(name: str, fmu: FmuFile, *, mixin: type | None = None, **kwargs) -> Fmi2MeInstance:
    """An Fmi2MeInstance of `fmu` (as aerialfmu.fmu.new_instance: with `mixin`, of a class
    deriving from `mixin` first); kwargs: log_lines, relative_tolerance."""
    if mixin is None:
        return Fmi2MeInstance(name, fmu, **kwargs)
    if mixin not in _MIXED:
        _MIXED[mixin] = type(
            f"{mixin.__name__}[Fmi2MeInstance]", (mixin, Fmi2MeInstance), {"__module__": mixin.__module__}
        )
    return _MIXED[mixin](name, fmu, **kwargs)
