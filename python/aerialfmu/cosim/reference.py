"""The scenario's reference trajectory, defined here once: every run is scored against it
(cosim.metrics), whatever reference its controller generates or publishes.

The paper's scenario (section 4.1): from the plant's initial pose, a smooth take-off to hover
at ``target`` (NED; z = -1 m is 1 m altitude), along the 7th-order minimum-snap profile

    s(tau) = 35 tau^4 - 84 tau^5 + 70 tau^6 - 20 tau^7,   tau = (t - start) / duration,

clamped to [0, 1], whose velocity, acceleration and jerk vanish at both ends:

    p_r(t) = p_0 + s(tau) (target - p_0),   psi_r(t) = wrap(psi_0 + s(tau) wrap(target_yaw - psi_0)).

Each recorded row is scored against the reference at its own time, r(t_n).

The shipped controllers generate this reference themselves (their built-in take-off, the
parameters ``takeoff_*``), with the same arithmetic in the same order: their outputs x_r, y_r,
z_r, psi_r equal these columns bit for bit (tests/python/test_your_controller.py).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, replace

import numpy as np

from aerialfmu.errors import ConfigError, unknown_name_message

#: The reference's columns (the names the results, the CSVs and Table 3 use).
COLUMNS = ("x_r", "y_r", "z_r", "psi_r")
UNITS = {"x_r": "m", "y_r": "m", "z_r": "m", "psi_r": "rad"}

#: ``reference.NAME`` settings -> (field, the shipped controllers' parameter of the same meaning).
PARAMETERS = {
    "target_x": ("target_x", "takeoff_x"),
    "target_y": ("target_y", "takeoff_y"),
    "target_z": ("target_z", "takeoff_z"),
    "target_yaw": ("target_yaw", "takeoff_yaw"),
    "start": ("start", "takeoff_start"),
    "duration": ("duration", "takeoff_duration"),
}


def _wrap(a) -> np.ndarray:
    """wrap(a) to (-pi, pi], elementwise, as the controllers' wrap_angle."""
    a = np.asarray(a, dtype=float)
    inside = (-math.pi < a) & (a <= math.pi)
    if inside.all():
        return a
    two_pi = 2.0 * math.pi
    w = a - two_pi * np.floor((a + math.pi) / two_pi)
    w = np.where(w <= -math.pi, w + two_pi, w)
    return np.where(inside, a, w)


def min_snap(tau: np.ndarray) -> np.ndarray:
    """s(tau), clamped outside [0, 1] (the controllers' min_snap_profile, same operations)."""
    tau = np.asarray(tau, dtype=float)
    t2 = tau * tau
    t3 = t2 * tau
    t4 = t3 * tau
    s = t4 * (35.0 - 84.0 * tau + 70.0 * t2 - 20.0 * t3)
    return np.where(tau <= 0.0, 0.0, np.where(tau >= 1.0, 1.0, s))


@dataclass(frozen=True)
class TakeoffReference:
    """The scenario's take-off-and-hover reference; the start pose is the plant's initial one
    (taken from the run's first row unless given)."""

    target_x: float = 0.0
    target_y: float = 0.0
    target_z: float = -1.0
    target_yaw: float = 0.0
    start: float = 0.0
    duration: float = 5.0

    def __post_init__(self):
        for name in ("target_x", "target_y", "target_z", "target_yaw", "start"):
            if not math.isfinite(getattr(self, name)):
                raise ConfigError(f"reference.{name} must be finite, got {getattr(self, name)}")
        if not (self.duration > 0 and math.isfinite(self.duration)):
            raise ConfigError(f"reference.duration must be positive, got {self.duration}")

    def with_settings(self, values: Mapping[str, object]) -> TakeoffReference:
        """A copy with ``reference.NAME`` settings applied (ConfigError on unknown names)."""
        changes = {}
        for name, value in values.items():
            if name not in PARAMETERS:
                raise ConfigError(unknown_name_message("parameter", name, "reference", sorted(PARAMETERS)))
            try:
                changes[PARAMETERS[name][0]] = float(value)  # type: ignore[arg-type]
            except (TypeError, ValueError):
                raise ConfigError(f"reference.{name}: expected a number, got {value!r}") from None
        return replace(self, **changes)

    def controller_parameters(self) -> dict[str, float]:
        """{parameter: value} of the shipped controllers' built-in copy of this reference."""
        return {param: float(getattr(self, field_)) for field_, param in PARAMETERS.values()}

    def sample(self, t: np.ndarray, start_position, start_yaw: float) -> dict[str, np.ndarray]:
        """{x_r, y_r, z_r, psi_r} at times `t` (no hold)."""
        s = min_snap((np.asarray(t, dtype=float) - self.start) / self.duration)
        target = (self.target_x, self.target_y, self.target_z)
        out = {}
        for name, p0, goal in zip(COLUMNS[:3], start_position, target):
            p0 = float(p0)
            out[name] = p0 + s * (goal - p0)
        dyaw = float(_wrap(np.float64(self.target_yaw - float(start_yaw))))
        out["psi_r"] = _wrap(float(start_yaw) + s * dyaw)
        return out

    def columns(self, result) -> dict[str, np.ndarray]:
        """{x_r, y_r, z_r, psi_r} of a run (a Result, a CSV's columns, a dict) at its recorded
        times, from the plant's pose at the first recorded time."""
        try:
            time = np.asarray(result["time"], dtype=float)
            p0 = [float(np.asarray(result[a], dtype=float)[0]) for a in ("x", "y", "z")]
            yaw0 = float(np.asarray(result["psi"], dtype=float)[0])
        except KeyError as e:
            raise ConfigError(f"the run has no column {e}: the reference starts from the plant's pose") from None
        return self.sample(time, p0, yaw0)


class RecordedReference:
    """The reference a run recorded itself (its x_r, y_r, z_r, psi_r columns, e.g. what a
    controller published): for a comparison against that, or for synthetic signals."""

    def columns(self, result) -> dict[str, np.ndarray]:
        try:
            return {n: np.asarray(result[n], dtype=float) for n in COLUMNS}
        except KeyError as e:
            raise ConfigError(f"the run has no reference column {e} (x_r, y_r, z_r, psi_r)") from None


#: The paper's scenario.
PAPER = TakeoffReference()
#: The run's own reference columns.
RECORDED = RecordedReference()
#: What the metrics take a reference from.
Reference = TakeoffReference | RecordedReference
