"""FMPy's FMI 2 logger proxy holds one process-global Python callback (aerialfmu.fmpy_logging).

Regression: an FMPy harness instance registered its own logger, was freed, and a later
`simulate_fmu` of a controller (which logs a warning at a 0.01 s communication step) crashed
the process with SIGSEGV inside fmi2DoStep: the proxy called the freed callback. The FMU only
called the logger it was given; the dangling pointer was the host's. Each case runs in a fresh
process, so a crash is reported as this test's failure instead of killing the session.
"""

from __future__ import annotations

import pathlib
import subprocess
import sys

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
HELPERS = REPO / "tests" / "python" / "helpers"

WARNING = "communicationStepSize 0.01 s is longer than sample_period 0.001 s"

SCRIPT = """
import gc, sys, tempfile
sys.path.insert(0, {helpers!r})
from fmi_harness import Instance, LoadedFmu
from fmpy import extract, simulate_fmu

fmu_path = {fmu!r}
unzip = tempfile.mkdtemp()
extract(fmu_path, unzip)
fmu = LoadedFmu.open(fmu_path, unzip)

# Two live instances with the same name: each message goes to its own instance's log.
a, b = Instance(fmu, "same"), Instance(fmu, "same")
a.initialize(); b.initialize()
a.slave.doStep(0.0, 0.01)
b.slave.doStep(0.0, 0.001)
assert any({warning!r} in m[2] for m in a.log.messages), a.log.text()
assert not b.log.messages, b.log.text()

# Free them and let Python collect their callbacks, then let FMPy log through its defaults.
a.free(); b.free()
del a, b
gc.collect()
simulate_fmu(fmu_path, stop_time=0.1, output_interval=0.01)
print("survived")
"""


@pytest.mark.parametrize("controller", ["Foftsmc", "Pid"])
def test_freed_harness_loggers_do_not_crash_a_later_simulate_fmu(dist, controller):
    fmu = str(dist / f"{controller}.fmu")
    code = SCRIPT.format(helpers=str(HELPERS), fmu=fmu, warning=WARNING)
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, f"exit {proc.returncode}\nstdout:\n{proc.stdout}\nstderr:\n{proc.stderr[-3000:]}"
    assert "survived" in proc.stdout
    # simulate_fmu's own instance is nobody's: its warning is printed as FMPy's default logger does.
    assert f"[WARNING] {WARNING}" in proc.stdout, proc.stdout
