"""Independent rigid-body check of the aerial-manipulator plant against Pinocchio.

The same system is built in Pinocchio: a free-flyer base (the UAV, mass m_b, inertia J_b at
its origin O) carrying 4 revolute joints placed by the modified DH table (Table 2) with the
link masses, COMs and inertias of Table 1. With the joint accelerations prescribed, the base
acceleration follows from the floating-base rows of M(q) vdot + b(q, v) = tau:
a_base = M_bb^-1 (tau_base - rnea(q, v, [0; qdd])_base).

Frames: Pinocchio's free-flyer velocity is (R^T pdot, omega_body) (local frame), and its
acceleration is the time derivative of that vector, so R^T pdd = a_lin + omega x v_local.
Our velocity and acceleration are world NED; gravity is +g e3 (NED).

The Rust side is the example `dynamics_dump` (built here with cargo; a build failure fails
the test). Run from the repository root:
    .venv/bin/python -m pytest tests/python/test_plant_pinocchio.py -q
"""

from __future__ import annotations

import os
import pathlib
import subprocess

import numpy as np
import pinocchio as pin
import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]

# ---- Paper parameters (kept independent of the Rust code on purpose) ----
M_B = 2.65
J_B = 0.05 * np.eye(3)
MASSES = [0.238, 0.123, 0.118, 0.224]
COMS = np.array([[-6.8, 0.3, -48.8], [107.1, -10.6, 0.5], [94.3, 0.0, 0.5], [60.5, 6.1, 0.0]]) * 1e-3
# Table 1 prints the same tensor for all four links (copy error in the paper; used as given).
I_LINK = np.array([[290.2, 0.3, 32.5], [0.3, 324.2, 2.1], [32.5, 2.1, 141.3]]) * 1e-6
ALPHA = [0.0, -np.pi / 2, 0.0, 0.0]
A_PREV = [0.012, 0.0, 0.13023, 0.124]
D = [0.0935, 0.0, 0.0, 0.0]
OFFSET = [0.0, -1.3855, 1.3855, 0.0]

REL_TOL = 1e-10  # relative to max(|reference|, 1) per 3-vector


def rot_x(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def build_model(gravity: float) -> pin.Model:
    model = pin.Model()
    parent = model.addJoint(0, pin.JointModelFreeFlyer(), pin.SE3.Identity(), "base")
    model.appendBodyToJoint(parent, pin.Inertia(M_B, np.zeros(3), J_B), pin.SE3.Identity())
    for i in range(4):
        # ^{i-1}T_i = RotX(alpha) TransX(a) RotZ(theta) TransZ(d)
        #           = [RotX(alpha) Trans(a, 0, d)] RotZ(theta)   (TransZ commutes with RotZ)
        r = rot_x(ALPHA[i])
        placement = pin.SE3(r, r @ np.array([A_PREV[i], 0.0, D[i]]))
        parent = model.addJoint(parent, pin.JointModelRZ(), placement, f"joint{i + 1}")
        model.appendBodyToJoint(parent, pin.Inertia(MASSES[i], COMS[i].copy(), I_LINK.copy()), pin.SE3.Identity())
    model.gravity = pin.Motion(np.array([0.0, 0.0, gravity]), np.zeros(3))
    return model


def pinocchio_reference(case: np.ndarray) -> dict[str, np.ndarray]:
    quat = case[0:4] / np.linalg.norm(case[0:4])  # w x y z
    omega, vel_world = case[4:7], case[7:10]
    q, qd, qdd = case[10:14], case[14:18], case[18:22]
    thrust, tau, g = case[22], case[23:26], case[26]
    model = build_model(g)
    data = model.createData()
    rot = pin.Quaternion(quat[0], quat[1], quat[2], quat[3]).toRotationMatrix()
    v_local = rot.T @ vel_world
    config = np.concatenate([np.zeros(3), [quat[1], quat[2], quat[3], quat[0]], q + OFFSET])
    vel = np.concatenate([v_local, omega, qd])
    mass = pin.crba(model, data, config)
    mass = np.triu(mass) + np.triu(mass, 1).T
    bias = pin.rnea(model, data, config, vel, np.concatenate([np.zeros(6), qdd]))
    tau_base = np.concatenate([[0.0, 0.0, -thrust], tau])
    a_base = np.linalg.solve(mass[:6, :6], tau_base - bias[:6])
    pdd_world = rot @ (a_base[:3] + np.cross(omega, v_local))
    omega_dot = a_base[3:]
    # Momentum: centroidal momentum (world axes, about the COM) moved to the world origin.
    pin.centerOfMass(model, data, config, vel)
    hg = pin.computeCentroidalMomentum(model, data, config, vel)
    com = data.com[0]
    linear = np.array(hg.linear)
    angular = np.array(hg.angular) + np.cross(com, linear)
    # Coupling terms from the reference accelerations, by definition of form (8).
    m_total = M_B + sum(MASSES)
    e3 = np.array([0.0, 0.0, 1.0])
    f_cd = m_total * pdd_world + thrust * rot @ e3 - m_total * g * e3
    tau_cd = J_B @ omega_dot - tau + np.cross(omega, J_B @ omega)
    return {
        "pdd_world": pdd_world,
        "omega_dot_body": omega_dot,
        "linear_momentum": linear,
        "angular_momentum": angular,
        "f_cd_world": f_cd,
        "tau_cd_body": tau_cd,
    }


FIELDS = [
    "pdd_world",
    "omega_dot_body",
    "linear_momentum",
    "angular_momentum",
    "f_cd_world",
    "tau_cd_body",
]


@pytest.fixture(scope="module")
def dump_binary() -> pathlib.Path:
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    if not target.is_absolute():
        target = REPO / target
    proc = subprocess.run(
        ["cargo", "build", "--release", "--example", "dynamics_dump", "-p", "aerial-manipulator"],
        cwd=REPO,
        capture_output=True,
        text=True,
    )
    if proc.returncode != 0:
        pytest.fail(f"cargo build of dynamics_dump failed:\n{proc.stderr[-4000:]}")
    exe = target / "release" / "examples" / "dynamics_dump"
    if not exe.is_file():
        pytest.fail(f"dynamics_dump not found at {exe}")
    return exe


def run_dump(exe: pathlib.Path, cases: np.ndarray) -> np.ndarray:
    text = "\n".join(" ".join(repr(float(x)) for x in row) for row in cases) + "\n"
    proc = subprocess.run([str(exe)], input=text, capture_output=True, text=True, check=False)
    assert proc.returncode == 0, proc.stderr
    out = np.array([[float(x) for x in line.split()] for line in proc.stdout.splitlines()])
    assert out.shape == (len(cases), 18)
    return out


def random_cases(n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    cases = []
    for k in range(n):
        quat = rng.normal(size=4)
        quat /= np.linalg.norm(quat)
        omega = rng.normal(size=3) * 2.0
        vel = rng.normal(size=3) * 3.0
        q = rng.uniform(-np.pi, np.pi, size=4)
        qd = rng.normal(size=4) * 2.0
        qdd = rng.normal(size=4) * 5.0
        thrust = rng.uniform(0.0, 60.0)
        tau = rng.normal(size=3)
        g = 0.0 if k % 5 == 0 else 9.81
        cases.append(np.concatenate([quat, omega, vel, q, qd, qdd, [thrust], tau, [g]]))
    return np.array(cases)


def eq26(t: float, t0: float = 10.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    amp = np.array([np.pi / 5, np.pi / 3, 0.0, 0.0])
    w = np.array([np.pi / 15, np.pi / 10, 0.0, 0.0])
    bias = np.array([0.0, 0.0, -np.pi / 2, 0.0])
    if t < t0:
        return bias, np.zeros(4), np.zeros(4)
    s = np.sin(w * (t - t0))
    c = np.cos(w * (t - t0))
    return bias + amp * s, amp * w * c, -amp * w * w * s


def trajectory_cases(seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    cases = []
    m_total = M_B + sum(MASSES)
    for t in np.linspace(0.0, 40.0, 41):
        q, qd, qdd = eq26(t)
        # Near hover: small tilt and rates, thrust about m g.
        euler = rng.normal(size=3) * 0.1
        quat = pin.Quaternion(pin.rpy.rpyToMatrix(*euler)).coeffs()  # x y z w
        quat = np.array([quat[3], quat[0], quat[1], quat[2]])
        omega = rng.normal(size=3) * 0.2
        vel = rng.normal(size=3) * 0.5
        thrust = m_total * 9.81 * (1.0 + 0.05 * rng.normal())
        tau = rng.normal(size=3) * 0.1
        cases.append(np.concatenate([quat, omega, vel, q, qd, qdd, [thrust], tau, [9.81]]))
    return np.array(cases)


def compare(exe: pathlib.Path, cases: np.ndarray) -> float:
    ours = run_dump(exe, cases)
    worst = 0.0
    for row, case in zip(ours, cases):
        ref = pinocchio_reference(case)
        for k, name in enumerate(FIELDS):
            got = row[3 * k : 3 * k + 3]
            want = ref[name]
            err = np.linalg.norm(got - want) / max(np.linalg.norm(want), 1.0)
            worst = max(worst, err)
            assert err <= REL_TOL, f"{name}: ours {got} vs Pinocchio {want} (rel {err:.2e})"
    return worst


def test_random_states_match_pinocchio(dump_binary: pathlib.Path) -> None:
    worst = compare(dump_binary, random_cases(50, seed=20240613))
    print(f"random states: worst relative error {worst:.2e}")


def test_eq26_trajectory_matches_pinocchio(dump_binary: pathlib.Path) -> None:
    worst = compare(dump_binary, trajectory_cases(seed=7))
    print(f"eq. (26) trajectory: worst relative error {worst:.2e}")


def test_reference_is_not_trivial(dump_binary: pathlib.Path) -> None:
    """Guards against a vacuous comparison: the arm coupling must matter."""
    cases = random_cases(5, seed=1)
    frozen = cases.copy()
    frozen[:, 14:22] = 0.0  # arm at rest
    moving = run_dump(dump_binary, cases)
    still = run_dump(dump_binary, frozen)
    assert np.max(np.abs(moving[:, 3:6] - still[:, 3:6])) > 1e-2
