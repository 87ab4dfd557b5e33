"""Communication steps longer than a controller's sample period: each controller instance logs one
warning through the importer's logger (FMPy's, here), and none at the sample period."""

from __future__ import annotations

import pytest
from helpers.fmi_harness import Instance, LoadedFmu

CONTROLLERS = ("Foftsmc", "Ftsmc", "Pid")


def warnings_after_steps(
    dist, controller: str, step: float, n_steps: int, logging_on: bool = False, disable_warnings: bool = False
) -> list:
    inst = Instance(LoadedFmu.open(dist / f"{controller}.fmu"), f"{controller}-h{step}")
    try:
        if logging_on:
            inst.slave.setDebugLogging(True, [])
        if disable_warnings:
            inst.slave.setDebugLogging(False, ["logStatusWarning"])
        inst.initialize()
        for k in range(n_steps):
            inst.slave.doStep(k * step, step)
        assert not inst.log.errors(), inst.log.text()
        return [m for m in inst.log.messages if m[0] == 1]  # fmi2Warning
    finally:
        inst.free()


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_one_warning_for_10_ms_steps(dist, controller):
    warnings = warnings_after_steps(dist, controller, 0.01, 50)
    assert len(warnings) == 1, warnings
    status, category, message = warnings[0]
    assert category == "logStatusWarning"
    assert "10 samples" in message and "sample_period 0.001 s" in message and "stability" in message, message


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_no_warning_at_the_sample_period(dist, controller):
    """1 ms for 40 s: the instance's clock accumulates t += h, yet no step runs two samples."""
    assert warnings_after_steps(dist, controller, 0.001, 40_000, logging_on=True) == []


def test_the_warning_can_be_switched_off(dist):
    assert warnings_after_steps(dist, "Pid", 0.01, 5, disable_warnings=True) == []
