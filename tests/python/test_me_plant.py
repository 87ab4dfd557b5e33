"""The plant FMU's Model Exchange interface against other integrators (issue 21, item 3).

- Open loop with the inputs at their start values (hover thrust, no torque): FMPy's CVode at
  a relative tolerance of 1e-10 integrates the ME FMU; the CS FMU steps its RK4 at 1 ms. Over
  the first second (uncontrolled, the arm's static gravity moment tips the UAV: theta reaches
  about -0.88 rad at 1 s), every state agrees within 1e-6 relative to max(1, |x|).
- The ME derivatives against the independent Pinocchio reference of test_plant_pinocchio.py,
  with the arm moving as in eq. (26) from its start at t0 = 10 s (after the time event).
- The time event at arm_t0 (paper start: the joint rates jump) is announced by
  fmi2NewDiscreteStates and handled by FMPy's event loop; the momentum-consistent start
  (arm_start_mode = 1) makes the states jump there as the CS step does; the blended start
  (arm_start_mode = 2) agrees too.
- The FMI 3.0 ME FMU gives the FMI 2.0 results bit for bit (same solver, same derivatives).
- A second ME importer nobody on the team wrote: rust-fmi's `fmi-sim` (explicit Euler), on
  both FMUs against the CS plant. `AERIALFMU_FMI_SIM=install` (set by scripts/test, so CI runs
  it) builds it from crates.io into target/fmi-sim, unoptimized and without debug info: about
  2 minutes on 2 cores, against about 7 for a release build (arrow included); its 100 000
  Euler steps then take about 4 s. Failing to install it then fails the test. Without that
  variable and without an installed fmi-sim, the test is skipped with that reason.
- `fmpy validate` and `fmpy simulate --interface-type ModelExchange` on both packaged FMUs.
"""

from __future__ import annotations

import os
import pathlib
import shutil
import subprocess
import sys
from ctypes import POINTER, c_double

import numpy as np
import pytest
import test_plant_pinocchio as pinocchio_check
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Model

REPO = pathlib.Path(__file__).resolve().parents[2]
STATES = [
    "state_x",
    "state_y",
    "state_z",
    "state_vx",
    "state_vy",
    "state_vz",
    "state_qw",
    "state_qx",
    "state_qy",
    "state_qz",
    "state_p",
    "state_q",
    "state_r",
]
H = 1e-3


@pytest.fixture(scope="module")
def plant(dist) -> pathlib.Path:
    return dist / "AerialManipulator.fmu"


def simulate(fmu: pathlib.Path, fmi_type: str, stop: float, start_values: dict | None = None, **kwargs):
    return simulate_fmu(
        str(fmu),
        fmi_type=fmi_type,
        stop_time=stop,
        output_interval=H,
        output=STATES + ["theta"],
        start_values=start_values or {},
        **kwargs,
    )


def worst_relative(a: np.ndarray, b: np.ndarray) -> tuple[float, str]:
    """Largest |a - b| / max(1, |b|) over all states and times, and the state it occurs in."""
    worst, where = 0.0, ""
    for name in STATES:
        err = np.max(np.abs(a[name] - b[name]) / np.maximum(1.0, np.abs(b[name])))
        if err > worst:
            worst, where = float(err), name
    return worst, where


def test_description_declares_model_exchange_with_13_states(plant):
    md = read_model_description(str(plant))
    assert md.modelExchange is not None and md.coSimulation is not None
    assert md.numberOfEventIndicators == 0
    assert [d.variable.derivative.name for d in md.derivatives] == STATES
    assert [d.variable.name for d in md.derivatives] == [f"der({s})" for s in STATES]


def test_open_loop_first_second_cvode_matches_the_cs_rk4(plant):
    me = simulate(plant, "ModelExchange", 1.0, solver="CVode", relative_tolerance=1e-10)
    cs = simulate(plant, "CoSimulation", 1.0)
    # Same output grid (FMPy's ME loop records the event at t = 0 twice: keep the last).
    me = me[np.concatenate([np.diff(me["time"]) > 0, [True]])]
    assert np.allclose(me["time"], cs["time"], atol=1e-12, rtol=0)
    worst, where = worst_relative(me, cs)
    print(f"open loop 1 s: ME (CVode, rtol 1e-10) vs CS (RK4, 1 ms): worst {worst:.2e} in {where}")
    assert worst <= 1e-6, f"ME vs CS: {worst:.2e} relative in {where}"
    assert me["theta"][-1] == pytest.approx(-0.88, abs=0.01), "the UAV tips over from the arm's gravity moment"


@pytest.mark.parametrize("start_mode", [0, 1, 2])
def test_across_the_arm_start_cvode_matches_the_cs_rk4(plant, start_mode):
    """The eq. (26) start moved to arm_t0 = 0.5 s: a time event in ME (paper start: the joint
    rates jump; 1, impulse start: the base velocity and rates jump too; 2, blended start), a
    step boundary in CS. Every arm_start_mode the plant accepts."""
    start = {"arm_t0": 0.5, "arm_start_mode": start_mode}
    cs = simulate(plant, "CoSimulation", 1.0, start_values=start)
    me = simulate(plant, "ModelExchange", 1.0, start_values=start, solver="CVode", relative_tolerance=1e-10)
    me = me[np.concatenate([np.diff(me["time"]) > 0, [True]])]
    assert np.allclose(me["time"], cs["time"], atol=1e-12, rtol=0)
    worst, where = worst_relative(me, cs)
    print(f"arm start mode {start_mode} at 0.5 s: ME vs CS worst {worst:.2e} in {where}")
    assert worst <= 1e-6, f"ME vs CS across arm_t0 (mode {start_mode}): {worst:.2e} in {where}"


def me_instance(plant: pathlib.Path, tmp_path: pathlib.Path) -> tuple[FMU2Model, dict[str, int]]:
    md = read_model_description(str(plant))
    unzipdir = extract(str(plant), unzipdir=str(tmp_path / "me"))
    fmu = FMU2Model(
        guid=md.guid,
        unzipDirectory=unzipdir,
        modelIdentifier=md.modelExchange.modelIdentifier,
        instanceName="pinocchio",
    )
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    vrs = {v.name: v.valueReference for v in md.modelVariables}
    return fmu, vrs


def test_derivatives_match_pinocchio_with_the_arm_moving_as_eq_26(plant, tmp_path):
    fmu, vrs = me_instance(plant, tmp_path)
    try:
        info = fmu.newDiscreteStates()
        assert info[4] and info[5] == pytest.approx(10.0), "the arm start is announced as a time event"
        fmu.enterContinuousTimeMode()
        # Reach the event at t0 = 10 s, handle it: the arm moves from now on.
        fmu.setTime(10.0)
        enter_event, _ = fmu.completedIntegratorStep()
        assert enter_event, "the passed time event asks for Event Mode"
        fmu.enterEventMode()
        info = fmu.newDiscreteStates()
        assert not info[4], "no further time event"
        fmu.enterContinuousTimeMode()
        worst = 0.0
        # trajectory_cases: one near-hover case per second of eq. (26), t = 0, 1, ..., 40 s.
        for k, case in enumerate(pinocchio_check.trajectory_cases(seed=21)):
            t = float(k)
            if t < 10.0:
                continue
            q, qd, qdd = pinocchio_check.eq26(t)
            assert np.allclose(case[10:14], q) and np.allclose(case[14:18], qd) and np.allclose(case[18:22], qdd)
            quat, omega, vel = case[0:4], case[4:7], case[7:10]
            x = np.ascontiguousarray(np.concatenate([[0.3, -0.2, -1.0], vel, quat, omega]))
            dx = np.zeros_like(x)
            fmu.setTime(t)
            fmu.setContinuousStates(x.ctypes.data_as(POINTER(c_double)), len(x))
            fmu.setReal([vrs["F"], vrs["tau_x"], vrs["tau_y"], vrs["tau_z"]], [case[22], *case[23:26]])
            fmu.getDerivatives(dx.ctypes.data_as(POINTER(c_double)), len(x))
            ref = pinocchio_check.pinocchio_reference(case)
            w, xq, yq, zq = quat
            p, qq, r = omega
            # qdot = 1/2 q (x) (0, omega)
            quat_rate = 0.5 * np.array(
                [
                    -xq * p - yq * qq - zq * r,
                    w * p + yq * r - zq * qq,
                    w * qq + zq * p - xq * r,
                    w * r + xq * qq - yq * p,
                ]
            )
            for got, want, what in [
                (dx[0:3], vel, "der(position) = velocity"),
                (dx[3:6], ref["pdd_world"], "der(velocity)"),
                (dx[6:10], quat_rate, "der(quaternion)"),
                (dx[10:13], ref["omega_dot_body"], "der(body rates)"),
            ]:
                err = np.linalg.norm(got - want) / max(np.linalg.norm(want), 1.0)
                worst = max(worst, err)
                assert err <= pinocchio_check.REL_TOL, f"t = {t}: {what}: ours {got} vs reference {want} ({err:.2e})"
        print(f"ME derivatives vs Pinocchio over eq. (26), t in [10, 40]: worst {worst:.2e}")
    finally:
        fmu.terminate()
        fmu.freeInstance()


def test_fmi3_model_exchange_gives_the_fmi2_results_bit_for_bit(plant, dist):
    """The same solver on the same derivatives: the FMI 3.0 ME FMU reproduces the FMI 2.0 one."""
    fmi3 = dist / "fmi3" / "AerialManipulator.fmu"
    md = read_model_description(str(fmi3))
    assert md.modelExchange is not None and len(md.derivatives) == len(STATES)
    me2 = simulate(plant, "ModelExchange", 1.0, solver="CVode", relative_tolerance=1e-10)
    me3 = simulate(fmi3, "ModelExchange", 1.0, solver="CVode", relative_tolerance=1e-10)
    for name in STATES + ["theta"]:
        assert np.array_equal(me2[name], me3[name]), name


@pytest.mark.parametrize("standard", ["fmi2", "fmi3"])
def test_fmpy_validate_and_simulate_model_exchange_on_the_command_line(dist, tmp_path, standard):
    plant = dist / "AerialManipulator.fmu" if standard == "fmi2" else dist / "fmi3" / "AerialManipulator.fmu"
    fmpy = shutil.which("fmpy", path=str(pathlib.Path(sys.executable).parent)) or "fmpy"
    validate = subprocess.run([fmpy, "validate", str(plant)], capture_output=True, text=True)
    assert validate.returncode == 0, validate.stdout + validate.stderr
    out = tmp_path / "me.csv"
    run = subprocess.run(
        [
            fmpy,
            "simulate",
            str(plant),
            "--interface-type",
            "ModelExchange",
            "--stop-time",
            "1",
            "--output-file",
            str(out),
        ],
        capture_output=True,
        text=True,
    )
    assert run.returncode == 0, run.stdout + run.stderr
    header = out.read_text().splitlines()[0]
    assert '"theta"' in header


FMI_SIM_ROOT = REPO / "target" / "fmi-sim"


@pytest.fixture(scope="module")
def fmi_sim() -> pathlib.Path:
    exe = FMI_SIM_ROOT / "bin" / "fmi-sim"
    if not exe.is_file() and os.environ.get("AERIALFMU_FMI_SIM") != "install":
        pytest.skip(
            "fmi-sim is not installed in target/fmi-sim; AERIALFMU_FMI_SIM=install builds it from crates.io "
            "(about 7 minutes of compiling)"
        )
    if not exe.is_file():
        # Unoptimized (--debug) and without debug info: the build is 3 times faster than release.
        env = {
            **os.environ,
            "CARGO_TARGET_DIR": str(REPO / "target" / "fmi-sim-build"),
            "CARGO_PROFILE_DEV_DEBUG": "0",
        }
        proc = subprocess.run(
            ["cargo", "install", "fmi-sim", "--version", "0.7.0", "--locked", "--debug", "--root", str(FMI_SIM_ROOT)],
            cwd=REPO,
            capture_output=True,
            text=True,
            env=env,
        )
        if proc.returncode != 0 or not exe.is_file():
            pytest.fail(f"AERIALFMU_FMI_SIM=install: fmi-sim 0.7.0 could not be installed: {proc.stderr[-800:]}")
    return exe


@pytest.mark.parametrize("standard", ["fmi2", "fmi3"])
def test_fmi_sim_runs_the_model_exchange_fmu(dist, fmi_sim, tmp_path, standard):
    """rust-fmi's fmi-sim integrates the ME FMU with explicit Euler (its only ME solver) at
    10 us for 1 s: first order, so it agrees with the CS RK4 to about h times the solution's
    second derivative (1e-4 relative is asserted; the figure is printed)."""
    plant = dist / "AerialManipulator.fmu" if standard == "fmi2" else dist / "fmi3" / "AerialManipulator.fmu"
    out = tmp_path / "fmi_sim.csv"
    run = subprocess.run(
        # fmi-sim 0.7's ME loop steps Euler at the output interval (its --step is not used there).
        [
            str(fmi_sim),
            "--model",
            str(plant),
            "-o",
            str(out),
            "model-exchange",
            "-f",
            "1.0",
            "--output-interval",
            "1e-5",
        ],
        capture_output=True,
        text=True,
    )
    assert run.returncode == 0, run.stdout[-2000:] + run.stderr[-2000:]
    me = np.genfromtxt(out, delimiter=",", names=True, deletechars="")
    cs = simulate_fmu(str(plant), fmi_type="CoSimulation", stop_time=1.0, output_interval=H)
    assert me["time"][-1] == pytest.approx(1.0, abs=1e-9)
    worst, where = 0.0, ""
    for name in ["x", "y", "z", "vx", "vy", "vz", "phi", "theta", "psi", "p", "q", "r"]:
        want = np.interp(me["time"], cs["time"], cs[name])
        err = float(np.max(np.abs(me[name] - want) / np.maximum(1.0, np.abs(want))))
        if err > worst:
            worst, where = err, name
    print(f"fmi-sim ({standard}, Euler 10 us) vs CS RK4 over 1 s: worst {worst:.2e} in {where}")
    assert worst <= 1e-4, f"fmi-sim ME vs CS: {worst:.2e} in {where}"
    assert me["theta"][-1] == pytest.approx(-0.88, abs=0.01)
