"""The ME host (aerialfmu.cosim.me) on a stand-in FMI 2.0 ME unit written here, against closed
forms: x' = -u x with the input u held per communication step, a time event at T_EVENT
(announced through nextEventTime) where x doubles, output y = x. Checks the stops at time
events (CVode never evaluates past an unhandled event), FMU state restore, and that a failed
call inside CVode's callbacks becomes the step's status."""

from __future__ import annotations

import ctypes
import math
from pathlib import Path
from types import SimpleNamespace

import pytest

from aerialfmu.cosim.me import Fmi2MeInstance, check_model_exchange
from aerialfmu.errors import ConfigError
from aerialfmu.fmu import FmuFile

T_EVENT = 0.35
X0 = 1.5
H = 0.1
VR_U, VR_Y = 0, 1


def _fmu_file(me: bool = True, version: str = "2.0") -> FmuFile:
    md = SimpleNamespace(
        fmiVersion=version,
        guid="{stand-in}",
        coSimulation=SimpleNamespace(modelIdentifier="Decay"),
        modelExchange=SimpleNamespace(modelIdentifier="Decay", needsCompletedIntegratorStep=True) if me else None,
        numberOfContinuousStates=1,
        numberOfEventIndicators=0,
        modelVariables=[],
    )
    return FmuFile(Path("Decay.fmu"), "/nonexistent", md, {})


class DecayModel:
    """x' = -u x; at T_EVENT (a time event) x := 2 x. The fmi2* functions take ctypes
    arguments as FMPy's typed pointers do; the rest are FMU2Model's methods."""

    def __init__(self, fail_derivatives_after: float | None = None):
        self.component = object()
        self.t = 0.0
        self.x = X0
        self.u = 0.0
        self.event_done = False
        self.mode = "instantiated"
        self.latest_rhs_time_before_event = 0.0
        self.fail_after = fail_derivatives_after
        self.completed_steps = 0
        self._functions = {
            "fmi2GetReal": self._get_real,
            "fmi2SetReal": self._set_real,
            "fmi2SetTime": self._set_time,
            "fmi2SetContinuousStates": self._set_x,
            "fmi2GetContinuousStates": self._get_x,
            "fmi2GetDerivatives": self._get_dx,
            "fmi2GetEventIndicators": lambda c, z, nz: 0,
            "fmi2GetNominalsOfContinuousStates": self._nominals,
        }

    # typed C functions (status: 0 OK, 3 Error)
    def _get_real(self, c, vr, n, buf):
        for k in range(n):
            buf[k] = self.x if vr[k] == VR_Y else self.u
        return 0

    def _set_real(self, c, vr, n, buf):
        for k in range(n):
            if vr[k] == VR_U:
                self.u = buf[k]
        return 0

    def _set_time(self, c, t):
        self.t = float(t)
        return 0

    def _set_x(self, c, x, nx):
        self.x = x[0]
        return 0

    def _get_x(self, c, x, nx):
        x[0] = self.x
        return 0

    def _get_dx(self, c, dx, nx):
        if not self.event_done:
            self.latest_rhs_time_before_event = max(self.latest_rhs_time_before_event, self.t)
        if self.fail_after is not None and self.t > self.fail_after:
            return 3
        dx[0] = -self.u * self.x
        return 0

    def _nominals(self, c, x, nx):
        x[0] = 1.0
        return 0

    # FMU2Model's methods
    def setupExperiment(self, *args):
        pass

    def enterInitializationMode(self):
        self.mode = "init"

    def exitInitializationMode(self):
        self.mode = "event"

    def enterEventMode(self):
        self.mode = "event"

    def newDiscreteStates(self):
        assert self.mode == "event"
        if not self.event_done and self.t >= T_EVENT - 1e-12:
            self.x *= 2.0
            self.event_done = True
        defined = not self.event_done
        return False, False, False, self.event_done, defined, T_EVENT if defined else 0.0

    def enterContinuousTimeMode(self):
        self.mode = "continuous"

    def completedIntegratorStep(self, no_set_prior):
        assert self.mode == "continuous"
        self.completed_steps += 1
        return False, False

    def setTime(self, t):
        self.t = t

    def getFMUstate(self):
        return (self.t, self.x, self.u, self.event_done)

    def setFMUstate(self, state):
        self.t, self.x, self.u, self.event_done = state

    def terminate(self):
        pass

    def freeInstance(self):
        pass


def _host(model: DecayModel, rtol: float = 1e-10) -> Fmi2MeInstance:
    u = Fmi2MeInstance("decay", _fmu_file(), relative_tolerance=rtol)
    u.bind(model)
    u.setup_experiment(0.0, 1.0)
    u.enter_initialization_mode()
    u.exit_initialization_mode()
    return u


def _closed_form(inputs: list[float]) -> list[float]:
    """x at each communication point k h for the inputs u_k held on [k h, (k+1) h)."""
    xs, x = [X0], X0
    for k, u in enumerate(inputs):
        t0, t1 = k * H, (k + 1) * H
        if t0 < T_EVENT < t1:
            x = 2.0 * x * math.exp(-u * (T_EVENT - t0))
            x *= math.exp(-u * (t1 - T_EVENT))
        else:
            x *= math.exp(-u * H)
        xs.append(x)
    return xs


def _set_u(host: Fmi2MeInstance, u: float) -> None:
    vr, buf = (ctypes.c_uint * 1)(VR_U), (ctypes.c_double * 1)(u)
    assert host.set_real(host.component, vr, 1, buf) == 0


def test_held_inputs_and_a_time_event_match_the_closed_form():
    model = DecayModel()
    host = _host(model)
    inputs = [0.5, 2.0, 1.0, 3.0, 0.25, 1.5, 0.0, 4.0]
    xs = [model.x]
    for k, u in enumerate(inputs):
        _set_u(host, u)
        assert host.do_step(host.component, k * H, H, 1) == 0
        xs.append(model.x)
    expected = _closed_form(inputs)
    for k, (got, want) in enumerate(zip(xs, expected, strict=True)):
        assert got == pytest.approx(want, rel=1e-8), f"x at t = {k * H}"
    assert model.event_done and host.n_events == 1
    # CVode stopped at the event (CVodeSetStopTime): no derivative past it before it was handled.
    assert model.latest_rhs_time_before_event <= T_EVENT
    assert model.completed_steps >= len(inputs)


def test_fmu_state_restore_repeats_the_run_bit_for_bit():
    model = DecayModel()
    host = _host(model)
    inputs = [1.0, 0.5, 2.0, 1.0, 0.7, 0.2]
    for k in range(2):
        _set_u(host, inputs[k])
        assert host.do_step(host.component, k * H, H, 1) == 0
    state = model.getFMUstate()
    first = []
    for k in range(2, len(inputs)):
        _set_u(host, inputs[k])
        assert host.do_step(host.component, k * H, H, 0) == 0
        first.append(model.x)
    host.set_fmu_state(state)  # the instance's FMPy method is FMU2Model.setFMUstate
    again = []
    for k in range(2, len(inputs)):
        _set_u(host, inputs[k])
        assert host.do_step(host.component, k * H, H, 0) == 0
        again.append(model.x)
    assert first == again


def test_a_failed_derivative_call_is_the_step_status():
    model = DecayModel(fail_derivatives_after=0.15)
    host = _host(model)
    _set_u(host, 1.0)
    assert host.do_step(host.component, 0.0, H, 1) == 0
    assert host.do_step(host.component, H, H, 1) == 3
    assert any("fmi2GetDerivatives returned Error" in line for line in host.log)


def test_an_fmu_without_model_exchange_or_of_fmi3_is_refused():
    with pytest.raises(ConfigError, match="declares no <ModelExchange>"):
        check_model_exchange(_fmu_file(me=False), "plant")
    with pytest.raises(ConfigError, match="FMI 2.0"):
        check_model_exchange(_fmu_file(version="3.0"), "plant")
    with pytest.raises(ConfigError, match="relative tolerance"):
        Fmi2MeInstance("decay", _fmu_file(), relative_tolerance=2.0)
