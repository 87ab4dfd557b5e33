"""The closed loop in two other masters: fmpy.ssp (from the SSP archive of scripts/ssp_build.py)
and libcosim (scripts/libcosim_loop.py), against the FMPy master aerialfmu.cosim.

What the two masters do (read from fmpy/ssp/simulation.py, and measured here):

* fmpy.ssp (``simulate_ssp``) is Jacobi: every component steps with the connector values of
  the previous step, then the connections are applied. It differs from
  ``aerialfmu.cosim --algorithm jacobi`` in two ways: (1) no initial exchange: every connector
  starts at 0.0, so the first step runs with all inputs 0 (the master gives the units each
  other's initial outputs); (2) time is accumulated, ``t += h``, while the master uses
  ``t_k = k*h``: by 12 s the communication point has drifted by about 1e-12 s (not ulps).
  Its row i is labelled t_i but holds the outputs after the step, at t_{i+1}.
* libcosim's fixed-step algorithm is Jacobi too, with the same initial exchange as the master
  (rows 0..8 agree bit for bit). It passes t_k = (k * 10^6 ns) converted to double seconds,
  which is the double nearest k/1000 (not k*0.001), and h_k = t_{k+1} - t_k (the difference
  of those doubles, not 0.001): both differ from the master in the last bits.

So each comparison is made twice: bit for bit against an FMU2Slave Jacobi loop with exactly
that master's initialisation and time values (which shows that the SSP / the libcosim wiring
is the scenario's wiring and nothing else differs), and against aerialfmu.cosim itself, to a
tolerance. The loop amplifies last-bit differences of t and h, the sliding-mode controllers
most (their switching terms turn a 1e-16 change into a different chattering sequence). Which
master is hit depends on how the plant build uses t and h: with one build of the day fmpy.ssp
(accumulated t) was the one that drifted and libcosim agreed to 1e-8 until 10 s; with the next
build (rebuilt during this work) fmpy.ssp-PID became bit-identical to the master and libcosim
(varying h_k) drifted instead, FOFTSMC by up to 7.6e-4 rad in theta from 7 s on. Up to 5 s
both agree with the master within 1e-12 on every build; the tolerances below are per
controller and window, set from those measurements.
"""

from __future__ import annotations

import pathlib
import subprocess
import sys
import zipfile

import numpy as np
import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]

from aerialfmu.cosim import scenario
from aerialfmu.cosim.result import Result

sys.path.insert(0, str(REPO / "scripts"))  # the script scripts/ssp_build.py
import ssp_build  # noqa: E402

DIST = REPO / "dist"  # replaced by the freshly built `dist` fixture (conftest.py) below


@pytest.fixture(scope="module", autouse=True)
def _fresh_dist(dist):
    global DIST
    DIST = dist


PYTHON = sys.executable
T = 12.0  # s: the arm motion starts at 10 s
H = 1e-3
N = round(T / H)
COMMANDS = ["F", "tau_x", "tau_y", "tau_z"]
COLUMNS = scenario.PLANT_OUTPUTS + COMMANDS
STATES = ["x", "y", "z", "vx", "vy", "vz", "phi", "theta", "psi", "p", "q", "r"]
POSE = ["x", "y", "z", "phi", "theta", "psi"]  # m, rad
RATES = ["vx", "vy", "vz", "p", "q", "r"]  # m/s, rad/s
CONTROLLERS = ("Foftsmc", "Pid")


def _require_fmus():
    missing = [p for p in scenario.fmu_paths(DIST, scenario.CONTROLLERS).values() if not p.is_file()]
    if missing:
        pytest.fail(
            f"FMUs missing: {', '.join(map(str, missing))}; build them: cargo run --release -p fmu-pack -- build"
        )


# ---------------------------------------------------------------------------------------
# An independent Jacobi loop on FMU2Slave, with the initialisation and the (t_k, h_k) given
# ---------------------------------------------------------------------------------------


def jacobi_loop(
    controller: str,
    n: int,
    times,
    steps,
    init_exchange: bool,
    sensors: dict | None = None,
    dist: pathlib.Path | None = None,
    init_passes: int = 1,
) -> np.ndarray:
    """Rows k = 0..n-1: COLUMNS after step k (plant outputs at t_{k+1}, the command computed in
    step k). `times(k)`, `steps(k)`: the communication point and step size of step k.
    `init_exchange`: in Initialization Mode, read every unit's outputs and set every unit's
    inputs from them, `init_passes` times (aerialfmu.cosim: once; libcosim's fixed-step
    algorithm: once per unit, which matters for a chain of three, see section 4).

    `sensors` ({name: start value} of the Sensors FMU, {} for its defaults): three units,
    plant -> Sensors -> controller, wired here from the modelDescriptions (independently of
    aerialfmu.cosim.sensors): for each Sensors input NAME_true, plant.NAME -> sensors.NAME_true
    and sensors.NAME -> controller.NAME; the other controller inputs from the plant output of
    the same name; the rows then also hold the Sensors outputs (after COLUMNS)."""
    import fmpy
    from fmpy.fmi2 import FMU2Slave

    dist = DIST if dist is None else dist
    roles = [("controller", controller), ("plant", scenario.PLANT)]
    if sensors is not None:
        roles.insert(0, ("sensors", "Sensors"))
    units = {}
    for role, ident in roles:
        path = str(dist / f"{ident}.fmu")
        md = fmpy.read_model_description(path, validate=False)
        slave = FMU2Slave(guid=md.guid, unzipDirectory=fmpy.extract(path), modelIdentifier=ident, instanceName=role)
        var = {v.name: v for v in md.modelVariables}
        units[role] = {
            "s": slave,
            "var": var,
            "ins": [v.name for v in md.modelVariables if v.causality == "input" and v.type == "Real"],
            "outs": [v.name for v in md.modelVariables if v.causality == "output" and v.type == "Real"],
        }
    c, p = units["controller"], units["plant"]
    # wiring: per unit, the (source unit, source output) of each of its connected inputs
    measured = set()
    if sensors is not None:
        su = units["sensors"]
        su["ins"] = [x for x in su["ins"] if x.endswith("_true") and x[:-5] in p["outs"]]
        su["src"] = [("plant", x[:-5]) for x in su["ins"]]
        measured = {x[:-5] for x in su["ins"]}
    c["ins"] = [x for x in c["ins"] if x in p["outs"]]
    c["src"] = [("sensors" if x in measured else "plant", x) for x in c["ins"]]
    p["ins"] = [x for x in p["ins"] if x in c["outs"]]
    p["src"] = [("controller", x) for x in p["ins"]]
    for role, u in units.items():
        u["ivr"] = [u["var"][x].valueReference for x in u["ins"]]
        u["ovr"] = [u["var"][x].valueReference for x in u["outs"]]
        u["s"].instantiate()
        u["s"].setupExperiment(startTime=0.0)
        for name, value in (sensors or {}).items() if role == "sensors" else ():
            v = u["var"][name]
            if v.type == "Real":
                u["s"].setReal([v.valueReference], [float(value)])
            else:
                u["s"].setInteger([v.valueReference], [int(value)])
        u["s"].enterInitializationMode()

    def outputs(u):
        return dict(zip(u["outs"], u["s"].getReal(u["ovr"])))

    def set_inputs(out):
        for u in units.values():
            u["s"].setReal(u["ivr"], [out[r][x] for r, x in u["src"]])

    if init_exchange:  # as aerialfmu.cosim and libcosim: outputs -> inputs before exitInitializationMode
        for _ in range(init_passes):
            set_inputs({r: outputs(u) for r, u in units.items()})
    for u in units.values():
        u["s"].exitInitializationMode()
    if init_exchange:
        out = {r: outputs(u) for r, u in units.items()}
    else:  # as fmpy.ssp: every connector starts at 0.0
        out = {r: dict.fromkeys(u["outs"], 0.0) for r, u in units.items()}
    extra = units["sensors"]["outs"] if sensors is not None else []
    rows = np.empty((n, len(COLUMNS) + len(extra)))
    try:
        for k in range(n):
            set_inputs(out)
            t, h = times(k), steps(k)
            for u in units.values():
                u["s"].doStep(t, h)
            out = {r: outputs(u) for r, u in units.items()}
            rows[k] = (
                [out["plant"][x] for x in scenario.PLANT_OUTPUTS]
                + [out["controller"][x] for x in COMMANDS]
                + [out["sensors"][x] for x in extra]
            )
    finally:
        for u in units.values():
            u["s"].terminate()
            u["s"].freeInstance()
    return rows


def _accumulated(n: int, h: float) -> list[float]:
    t, out = 0.0, []
    for _ in range(n + 1):
        out.append(t)
        t += h
    return out


def _libcosim_time(k: int) -> float:
    """libcosim's double time of step k: k*10^6 ns as double seconds (nearest double to k/1000)."""
    return (k * 1_000_000) / 1e9


def assert_bit_identical(a: np.ndarray, b: np.ndarray, what: str, names=None) -> None:
    names = COLUMNS if names is None else names
    assert a.shape == b.shape, (what, a.shape, b.shape)
    diff = np.nonzero((a != b).any(axis=1))[0]
    if len(diff):
        k = int(diff[0])
        j = int(np.argmax(a[k] != b[k]))
        pytest.fail(f"{what}: first difference in row {k}, {names[j]}: {a[k, j]!r} vs {b[k, j]!r}")


def max_abs_diff(a: np.ndarray, b: np.ndarray, names, rows=slice(None)) -> dict[str, float]:
    return {n: float(np.max(np.abs(a[rows, COLUMNS.index(n)] - b[rows, COLUMNS.index(n)]))) for n in names}


def check_windows(a: np.ndarray, b: np.ndarray, windows, what: str) -> None:
    """Rows k at t_{k+1}; per window (lo, hi, pose tolerance, rates tolerance)."""
    t = (np.arange(len(a)) + 1) * H
    for lo, hi, tol_pose, tol_rates in windows:
        rows = (t > lo) & (t <= hi)
        for names, tol in ((POSE, tol_pose), (RATES, tol_rates)):
            d = max_abs_diff(a, b, names, rows)
            worst = max(d, key=d.get)
            assert d[worst] < tol, f"{what}, {lo}..{hi} s: {worst} differs by {d[worst]:.3g} (tolerance {tol:g})"


@pytest.fixture(scope="module")
def master_jacobi() -> dict[str, np.ndarray]:
    """aerialfmu.cosim, --algorithm jacobi, 12 s: rows 1..N (t_1..t_N), COLUMNS. Row k of the
    master holds the plant at t_k and the command held over [t_k, t_k+h), computed in step k-1."""
    _require_fmus()
    out = {}
    for c in CONTROLLERS:
        r = scenario.run(c, DIST, stop_time=T, settings=scenario.Settings(algorithm="jacobi"))
        out[c] = np.array([r[n][1 : N + 1] for n in COLUMNS]).T
    return out


# ---------------------------------------------------------------------------------------
# 1. The SSP archive
# ---------------------------------------------------------------------------------------


def test_ssp_archive_layout(tmp_path):
    _require_fmus()
    from fmpy.ssp.ssd import find_components, get_connections, read_ssd

    path = ssp_build.build_ssp("Foftsmc", DIST, tmp_path / "FoftsmcLoop.ssp")
    with zipfile.ZipFile(path) as zf:
        assert sorted(zf.namelist()) == [
            "SystemStructure.ssd",
            "resources/AerialManipulator.fmu",
            "resources/Foftsmc.fmu",
        ]
        assert zf.read("resources/Foftsmc.fmu") == (DIST / "Foftsmc.fmu").read_bytes()
        xml = zf.read("SystemStructure.ssd").decode()
    assert 'version="1.0"' in xml and 'stopTime="40.0"' in xml and 'baseStepSize="0.001"' in xml
    ssd = read_ssd(str(path))  # validates against the SSP 1.0 schema
    comps = find_components(ssd.system)
    assert [(c.name, c.source) for c in comps] == [
        ("controller", "resources/Foftsmc.fmu"),
        ("plant", "resources/AerialManipulator.fmu"),
    ]
    cons = {(a.parent.name, a.name, b.parent.name, b.name) for a, b in get_connections(ssd.system)}
    expected = {("plant", n, "controller", n) for n in STATES + [f"{k}_cd_{a}" for k in ("F", "tau") for a in "xyz"]}
    expected |= {("controller", n, "plant", n) for n in COMMANDS}
    assert cons == expected
    plant = next(c for c in comps if c.name == "plant")
    assert [x.name for x in plant.connectors if x.kind == "output"] == scenario.PLANT_OUTPUTS


def test_ssp_build_cli(tmp_path):
    out = tmp_path / "p.ssp"
    r = subprocess.run(
        [PYTHON, str(REPO / "scripts" / "ssp_build.py"), "Pid", "--dist", str(DIST), "--out", str(out)],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stderr
    assert out.is_file() and r.stdout.strip() == str(out)
    r = subprocess.run(
        [PYTHON, str(REPO / "scripts" / "ssp_build.py"), "Nope", "--out", str(out)], capture_output=True, text=True
    )
    assert r.returncode == 2 and "Nope" in r.stderr


# ---------------------------------------------------------------------------------------
# 2. fmpy.ssp
# ---------------------------------------------------------------------------------------

# fmpy.ssp vs aerialfmu.cosim (Jacobi), 12 s: max |difference| allowed per window. The cause is
# the accumulated time (drift ~1e-12 s by 12 s, amplified by the loop); the zero first-step
# inputs alone account for < 1e-9 (measured: replacing the accumulated time by k*h leaves
# 5e-11 m in x, 5e-10 rad in theta for FOFTSMC).
SSP_TOL = {
    # controller: [(t_from, t_to, tolerance on POSE, tolerance on RATES)], about 2.5x the
    # measured maxima. fmpy.ssp starts every connector at 0, while aerialfmu.cosim exchanges the
    # FMUs' Initialization Mode outputs (the plant's hover thrust and F_cd, the controllers'
    # first command), so the two differ by a take-off transient: measured up to 5 s PID pose
    # 9.9e-4 m, rates 9.8e-3; 5-12 s PID 3.0e-5 / 5.5e-5; FOFTSMC over 12 s 2.1e-3 / 4.6e-2
    # (the chattering decorrelates). Bit for bit, fmpy.ssp equals the reference Jacobi loop
    # with its own conventions (test_fmpy_ssp_is_jacobi_with_zero_start_and_accumulated_time).
    "Pid": [(0.0, 5.0, 2.5e-3, 2.5e-2), (5.0, T, 1e-4, 2e-4)],
    "Foftsmc": [(0.0, T, 5e-3, 0.12)],
}


@pytest.fixture(scope="module")
def ssp_runs(tmp_path_factory) -> dict[str, np.ndarray]:
    """fmpy.ssp.simulation.simulate_ssp(stop_time=12, step_size=1e-3): rows 0..N-1 (after step
    k, at t_{k+1}), COLUMNS."""
    _require_fmus()
    from fmpy.ssp.simulation import simulate_ssp

    d = tmp_path_factory.mktemp("ssp")
    out = {}
    for c in CONTROLLERS:
        path = ssp_build.build_ssp(c, DIST, d / f"{c}Loop.ssp")
        r = simulate_ssp(str(path), stop_time=T, step_size=H)
        # `while time < stop_time` with time accumulated: 12001 steps here (the last to 12.001).
        assert len(r) >= N
        out[c] = np.array([r[("plant." if n in scenario.PLANT_OUTPUTS else "controller.") + n][:N] for n in COLUMNS]).T
    return out


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_fmpy_ssp_is_jacobi_with_zero_start_and_accumulated_time(ssp_runs, controller):
    """Bit for bit: fmpy.ssp = a Jacobi loop with all inputs 0 on the first step and t += h."""
    ts = _accumulated(N, H)
    rows = jacobi_loop(controller, N, lambda k: ts[k], lambda k: H, init_exchange=False)
    assert_bit_identical(ssp_runs[controller], rows, f"fmpy.ssp vs the Jacobi loop ({controller})")


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_master_jacobi_is_the_same_loop_with_exchange_and_kh(master_jacobi, controller):
    """Bit for bit: aerialfmu.cosim --algorithm jacobi = that loop with the initial exchange and t_k = k*h."""
    rows = jacobi_loop(controller, N, lambda k: k * H, lambda k: H, init_exchange=True)
    assert_bit_identical(master_jacobi[controller], rows, f"aerialfmu.cosim jacobi vs the Jacobi loop ({controller})")


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_fmpy_ssp_agrees_with_master(ssp_runs, master_jacobi, controller):
    check_windows(
        ssp_runs[controller],
        master_jacobi[controller],
        SSP_TOL[controller],
        f"fmpy.ssp vs aerialfmu.cosim ({controller})",
    )


# ---------------------------------------------------------------------------------------
# 3. libcosim (in a subprocess: a crash in libcosim or an FMU cannot take pytest down)
# ---------------------------------------------------------------------------------------

# libcosim vs aerialfmu.cosim (Jacobi): max |difference| allowed on STATES per window.
LIBCOSIM_TOL = {
    # Measured on the same two FMU builds: up to 5 s pose <= 5.6e-13, rates <= 8.3e-12 for
    # both; over 12 s PID pose 4.0e-14 / 4.8e-7, rates 1.3e-13 / 2.0e-5; FOFTSMC theta 7.6e-4
    # rad, q 4.4e-2 rad/s (both builds: the chattering decorrelates, at 11 s or at 7 s).
    "Pid": [(0.0, 5.0, 1e-10, 1e-10), (0.0, T, 1e-5, 2e-4)],
    "Foftsmc": [(0.0, 5.0, 1e-10, 1e-10), (0.0, T, 5e-3, 0.2)],
}


@pytest.fixture(scope="module")
def libcosim_runs(tmp_path_factory) -> dict[str, np.ndarray]:
    """scripts/libcosim_loop.py, 12 s: rows 1..N (t_1..t_N), COLUMNS; also checks row 0."""
    _require_fmus()
    d = tmp_path_factory.mktemp("libcosim")
    out = {}
    for c in CONTROLLERS:
        csv = d / f"{c}.csv"
        cmd = [
            PYTHON,
            str(REPO / "scripts" / "libcosim_loop.py"),
            c,
            "--dist",
            str(DIST),
            "--stop-time",
            str(T),
            "--out",
            str(csv),
        ]
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
        assert proc.returncode == 0, (
            f"libcosim run failed with rc {proc.returncode} (negative = killed by signal)\n{proc.stderr[-3000:]}"
        )
        r = Result.read_csv(csv)
        assert len(r.time) == N + 1 and r.time[-1] == T
        out[c] = np.array([r[n][1:] for n in COLUMNS]).T
    return out


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_libcosim_is_jacobi_with_nanosecond_time(libcosim_runs, controller):
    """Bit for bit: libcosim = the Jacobi loop with the initial exchange, t_k = (k*10^6 ns)/1e9
    and h_k = t_{k+1} - t_k."""
    rows = jacobi_loop(
        controller,
        N,
        _libcosim_time,
        lambda k: _libcosim_time(k + 1) - _libcosim_time(k),
        init_exchange=True,
        init_passes=2,
    )  # (one pass gives the same numbers here)
    assert_bit_identical(libcosim_runs[controller], rows, f"libcosim vs the Jacobi loop ({controller})")


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_libcosim_agrees_with_master(libcosim_runs, master_jacobi, controller):
    a, b = libcosim_runs[controller], master_jacobi[controller]
    # The initial exchange and the first steps are the master's: identical up to t = 8 ms.
    assert np.array_equal(a[:8], b[:8])
    check_windows(a, b, LIBCOSIM_TOL[controller], f"libcosim vs aerialfmu.cosim ({controller})")


# ---------------------------------------------------------------------------------------
# 4. The Sensors FMU in the SSP (scripts/ssp_build.py --sensors): three components
# ---------------------------------------------------------------------------------------
#
# fmpy.ssp steps the three components Jacobi-style with every connector starting at 0. The
# controller then reads the Sensors outputs of the previous step, which the Sensors FMU
# computed from the plant outputs of the step before: even a transparent Sensors FMU (its
# defaults) delays x..r by one more step than the two-component SSP, while F_cd_*, tau_cd_*
# still come from the plant directly. So the three-component run is NOT the two-component
# one; the checks are (a) bit for bit the reference Jacobi loop above with that three-unit
# wiring and fmpy.ssp's conventions, and (b) the exact one-step delay through the transparent
# Sensors FMU: sensors.NAME after step k == plant.NAME after step k-1.

T_S = 4.0  # s (take-off; each fmpy.ssp run of the three components is about 0.6 s per simulated s)
N_S = round(T_S / H)
SENSORS_CONTROLLER = "Foftsmc"  # the sliding-mode chattering turns any difference into a large one
SENSORS_NOISE = {
    "sigma_position": 5e-4,
    "sample_period_position": 5e-3,
    "sigma_attitude": 1e-3,
    "sigma_rate": 2.6e-3,
    "sample_period_rate": 1e-3,
    "bias_velocity": 0.02,
    "seed": 7,
}


def _sensor_outputs() -> list[str]:
    import fmpy

    md = fmpy.read_model_description(str(DIST / "Sensors.fmu"), validate=False)
    return [v.name for v in md.modelVariables if v.causality == "output" and v.type == "Real"]


def _require_sensors():
    _require_fmus()
    if not (DIST / "Sensors.fmu").is_file():
        pytest.fail(f"{DIST / 'Sensors.fmu'} missing; build it: cargo run --release -p fmu-pack -- build")


def _fmpy_ssp_rows(path, n: int, **kwargs) -> np.ndarray:
    """simulate_ssp rows 0..n-1 (after step k): COLUMNS, then the Sensors outputs."""
    from fmpy.ssp.simulation import simulate_ssp

    r = simulate_ssp(str(path), stop_time=n * H, step_size=H, **kwargs)
    assert len(r) >= n
    cols = [("plant." if x in scenario.PLANT_OUTPUTS else "controller.") + x for x in COLUMNS]
    cols += [f"sensors.{x}" for x in _sensor_outputs()]
    return np.array([r[c][:n] for c in cols]).T


def test_ssp_with_sensors_archive(tmp_path):
    _require_sensors()
    from fmpy.ssp.ssd import find_components, get_connections, read_ssd, validate_tree
    from lxml import etree

    path = ssp_build.build_ssp(SENSORS_CONTROLLER, DIST, tmp_path / "s.ssp", sensors=True, sensors_values=SENSORS_NOISE)
    with zipfile.ZipFile(path) as zf:
        assert sorted(zf.namelist()) == [
            "SystemStructure.ssd",
            "resources/AerialManipulator.fmu",
            f"resources/{SENSORS_CONTROLLER}.fmu",
            "resources/Sensors.fmu",
        ]
        assert zf.read("resources/Sensors.fmu") == (DIST / "Sensors.fmu").read_bytes()
        xml = zf.read("SystemStructure.ssd")
    ssd = read_ssd(str(path))  # validates against the SSP 1.0 schema
    comps = find_components(ssd.system)
    assert [(c.name, c.source) for c in comps] == [
        ("sensors", "resources/Sensors.fmu"),
        ("controller", f"resources/{SENSORS_CONTROLLER}.fmu"),
        ("plant", "resources/AerialManipulator.fmu"),
    ]
    cons = {(a.parent.name, a.name, b.parent.name, b.name) for a, b in get_connections(ssd.system)}
    expected = {("plant", n, "sensors", f"{n}_true") for n in STATES}
    expected |= {("sensors", n, "controller", n) for n in STATES}
    expected |= {("plant", n, "controller", n) for n in (f"{k}_cd_{a}" for k in ("F", "tau") for a in "xyz")}
    expected |= {("controller", n, "plant", n) for n in COMMANDS}
    assert cons == expected
    # the inline binding, as fmpy.ssp's reader parses it (simulate_ssp does not apply it)
    sensors = comps[0]
    [binding] = sensors.parameterBindings
    [values] = binding.parameterValues
    assert {p.name: (p.type, float(p.value)) for p in values.parameters} == {
        k: ("Integer" if k == "seed" else "Real", float(v)) for k, v in SENSORS_NOISE.items()
    }
    assert [p.name for p in ssp_build.parameter_set(path).parameters] == [f"sensors.{k}" for k in SENSORS_NOISE]
    # The SSD schema (XML Schema 1.0) takes anything inside ParameterValues: a ParameterSet
    # without its required version passes it, the SSV schema check of validate_ssd does not.
    broken = xml.replace(b'<ssv:ParameterSet version="1.0" ', b"<ssv:ParameterSet ")
    assert broken != xml
    validate_tree(etree.fromstring(broken), "SystemStructureDescription.xsd")
    with pytest.raises(
        Exception,
        match=r"^Failed to validate SystemStructure\.ssd:\n.*ParameterSet': The attribute 'version' is required",
    ) as e:
        ssp_build.validate_ssd(broken)
    assert e.type is Exception  # fmpy's validate_tree raises a bare Exception: the message names the cause


def test_ssp_build_cli_sensors(tmp_path, capsys):
    _require_sensors()
    out = tmp_path / "s.ssp"
    assert ssp_build.main(["Pid", "--dist", str(DIST), "--sensors", "--set", "sensors.seed=3", "--out", str(out)]) == 0
    with zipfile.ZipFile(out) as zf:
        assert b'<ssv:Integer value="3" />' in zf.read("SystemStructure.ssd")
    with pytest.raises(SystemExit) as e:  # values without the Sensors FMU
        ssp_build.main(["Pid", "--dist", str(DIST), "--set", "sensors.seed=3", "--out", str(out)])
    assert e.value.code == 2 and "--sensors" in capsys.readouterr().err
    for bad, text in (
        ("sensors.sigma_position=-1", "below its min"),
        ("sensors.sigma_pos=1", "sigma_position"),
        ("sensors.seed=2.5", "expected an integer"),
    ):
        assert ssp_build.main(["Pid", "--dist", str(DIST), "--sensors", "--set", bad, "--out", str(out)]) == 2
        assert text in capsys.readouterr().err


def test_fmpy_ssp_with_sensors_is_the_jacobi_loop_through_sensors(tmp_path):
    """Sensors defaults: fmpy.ssp = the three-unit Jacobi loop (zero start, t += h) bit for bit;
    the Sensors outputs are the plant outputs one step late; the loop is not the two-unit one."""
    _require_sensors()
    path = ssp_build.build_ssp(SENSORS_CONTROLLER, DIST, tmp_path / "s.ssp", sensors=True)
    rows = _fmpy_ssp_rows(path, N_S)
    ts = _accumulated(N_S, H)
    ref = jacobi_loop(SENSORS_CONTROLLER, N_S, lambda k: ts[k], lambda k: H, init_exchange=False, sensors={})
    names = COLUMNS + [f"sensors.{x}" for x in _sensor_outputs()]
    assert_bit_identical(rows, ref, "fmpy.ssp (3 components) vs the Jacobi loop through Sensors", names)
    for x in STATES:  # transparent, one step late
        measured, true = rows[:, names.index(f"sensors.{x}")], rows[:, COLUMNS.index(x)]
        assert measured[0] == 0.0 and np.array_equal(measured[1:], true[:-1]), x
    two = jacobi_loop(SENSORS_CONTROLLER, N_S, lambda k: ts[k], lambda k: H, init_exchange=False)
    assert not np.array_equal(rows[:, : len(COLUMNS)], two)


def test_fmpy_ssp_applies_the_bindings_only_as_parameter_set(tmp_path):
    """fmpy.ssp ignores the SSD's ParameterBindings (the run is the defaults' loop); given as
    simulate_ssp(parameter_set=ssp_build.parameter_set(path)) they apply: the Jacobi loop with
    those Sensors start values, bit for bit."""
    _require_sensors()
    path = ssp_build.build_ssp(SENSORS_CONTROLLER, DIST, tmp_path / "s.ssp", sensors=True, sensors_values=SENSORS_NOISE)
    n = N_S // 2
    ts = _accumulated(n, H)
    names = COLUMNS + [f"sensors.{x}" for x in _sensor_outputs()]
    ignored = _fmpy_ssp_rows(path, n)
    defaults = jacobi_loop(SENSORS_CONTROLLER, n, lambda k: ts[k], lambda k: H, init_exchange=False, sensors={})
    assert_bit_identical(ignored, defaults, "fmpy.ssp without parameter_set vs the Sensors defaults", names)
    applied = _fmpy_ssp_rows(path, n, parameter_set=ssp_build.parameter_set(path))
    noisy = jacobi_loop(SENSORS_CONTROLLER, n, lambda k: ts[k], lambda k: H, init_exchange=False, sensors=SENSORS_NOISE)
    assert_bit_identical(applied, noisy, "fmpy.ssp with parameter_set vs the Jacobi loop with noise", names)
    assert not np.array_equal(applied, ignored)


def test_libcosim_runs_the_sensors_ssp_with_its_bindings(tmp_path):
    """libcosim's own SSP loader (scripts/libcosim_loop.py --ssp) reads the three Components,
    the Connections and the inline ParameterBinding: its run is the three-unit Jacobi loop with
    libcosim's nanosecond times and the Sensors start values, bit for bit, once the initial
    exchange is repeated three times. libcosim's fixed-step algorithm exchanges the values once
    per simulator in Initialization Mode (measured: with noise, 1, 2, 4 or 5 exchanges differ
    from libcosim from the first step on, 3 agree; with two units or the Sensors defaults every
    count agrees, the exchange is at its fixed point after one). aerialfmu.cosim and fmu-master
    exchange once, so with noise their first command differs from libcosim's."""
    _require_sensors()
    path = ssp_build.build_ssp(SENSORS_CONTROLLER, DIST, tmp_path / "s.ssp", sensors=True, sensors_values=SENSORS_NOISE)
    csv = tmp_path / "libcosim.csv"
    proc = subprocess.run(
        [
            PYTHON,
            str(REPO / "scripts" / "libcosim_loop.py"),
            "--ssp",
            str(path),
            "--stop-time",
            str(T_S),
            "--out",
            str(csv),
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, f"rc {proc.returncode}\n{proc.stderr[-3000:]}"
    r = Result.read_csv(csv)
    assert len(r.time) == N_S + 1
    cols = [("plant." if x in scenario.PLANT_OUTPUTS else "controller.") + x for x in COLUMNS]
    cols += [f"sensors.{x}" for x in _sensor_outputs()]
    rows = np.array([r[c][1:] for c in cols]).T
    ref = jacobi_loop(
        SENSORS_CONTROLLER,
        N_S,
        _libcosim_time,
        lambda k: _libcosim_time(k + 1) - _libcosim_time(k),
        init_exchange=True,
        sensors=SENSORS_NOISE,
        init_passes=3,
    )
    assert_bit_identical(rows, ref, "libcosim (SSP, 3 components) vs the Jacobi loop through Sensors", cols)
    assert np.any(r["sensors.x"] != r["plant.x"])  # the noise of the binding is there
