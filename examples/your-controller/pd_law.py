"""A cascaded PD hover controller for the aerial-manipulator plant: the law alone, in plain
Python, shared by the FMI 2.0 (PythonFMU) and FMI 3.0 (PythonFMU3) wrappers beside it.

Frames as the plant's: world NED (z down: hover at 1 m is z = -1 m), body FRD, thrust F along
-z_body. Position loop: a PD on the error to its own take-off reference (the paper's, built in:
a minimum-snap move from the first measured position to (0, 0, -1) m over 5 s) gives a desired
acceleration, hence the thrust and the desired roll and pitch; attitude loop: a PD per axis
gives the torques, minus the measured coupling torque tau_cd of the arm (model knowledge the
plant publishes).
"""

from __future__ import annotations

import math

GRAVITY = 9.81  # m/s^2
MASS = 3.353  # kg: the UAV (2.65) and the arm
INERTIA = (0.05, 0.05, 0.05)  # kg m^2: the UAV's J_b
POSITION_GAINS = (4.0, 4.0)  # (kp 1/s^2, kd 1/s): about 2 rad/s, critically damped
ATTITUDE_GAINS = (225.0, 30.0)  # (kp 1/s^2, kd 1/s): 15 rad/s
MAX_TILT = 0.3  # rad
TAKEOFF = ((0.0, 0.0, -1.0), 5.0)  # target (m, NED), duration (s)


def min_snap(tau: float) -> tuple[float, float]:
    """s(tau) and s'(tau) of the 7th-order minimum-snap profile, clamped."""
    if tau <= 0.0:
        return 0.0, 0.0
    if tau >= 1.0:
        return 1.0, 0.0
    return (
        tau**4 * (35 - 84 * tau + 70 * tau**2 - 20 * tau**3),
        tau**3 * (140 - 420 * tau + 420 * tau**2 - 140 * tau**3),
    )


class PdHoverLaw:
    """The law: `update(t, measurement)` -> (F, tau_x, tau_y, tau_z)."""

    def __init__(self) -> None:
        self.start: tuple[float, float, float] | None = None

    @staticmethod
    def hover() -> tuple[float, float, float, float]:
        """The command before the first step: the hover thrust, no torque."""
        return MASS * GRAVITY, 0.0, 0.0, 0.0

    def update(self, t: float, m: dict[str, float]) -> tuple[float, float, float, float]:
        p = (m["x"], m["y"], m["z"])
        if self.start is None:
            self.start = p
        target, duration = TAKEOFF
        s, ds = min_snap(t / duration)
        p_r = [p0 + s * (g - p0) for p0, g in zip(self.start, target)]
        v_r = [ds / duration * (g - p0) for p0, g in zip(self.start, target)]
        kp, kd = POSITION_GAINS
        a = [kp * (pr - pi) + kd * (vr - vi) for pr, pi, vr, vi in zip(p_r, p, v_r, (m["vx"], m["vy"], m["vz"]))]
        phi, theta, psi = m["phi"], m["theta"], m["psi"]
        # Thrust along -z_body: a = g e_z - (F / m) R e_z; small tilt, desired yaw 0.
        thrust = MASS * (GRAVITY - a[2]) / max(math.cos(phi) * math.cos(theta), 0.5)
        ax = math.cos(psi) * a[0] + math.sin(psi) * a[1]
        ay = -math.sin(psi) * a[0] + math.cos(psi) * a[1]
        theta_d = max(-MAX_TILT, min(MAX_TILT, -ax / GRAVITY))
        phi_d = max(-MAX_TILT, min(MAX_TILT, ay / GRAVITY))
        kpa, kda = ATTITUDE_GAINS
        tau = [
            inertia * (kpa * (desired - angle) - kda * rate) - coupling
            for inertia, desired, angle, rate, coupling in zip(
                INERTIA,
                (phi_d, theta_d, 0.0),
                (phi, theta, psi),
                (m["p"], m["q"], m["r"]),
                (m.get("tau_cd_x", 0.0), m.get("tau_cd_y", 0.0), m.get("tau_cd_z", 0.0)),
            )
        ]
        return thrust, tau[0], tau[1], tau[2]
