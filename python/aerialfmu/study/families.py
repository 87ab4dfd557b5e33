"""The study's case families and their seeded draws (common random numbers).

Case i of a family carries the same perturbation for every controller: its draws come from
``numpy.random.Generator(PCG64(SeedSequence([seed, family number, i])))``, which depends on
neither the controller, nor the number of cases, nor the order in which cases run. So the
comparisons between controllers are paired, and a study with more cases extends a smaller one.

Families (every draw uniform, independent per parameter):

* ``numerical``: the plant's initial position x0, y0, z0 and attitude phi0, theta0, psi0 each
  shifted by U(-1e-9, 1e-9) (m, rad): how far last-bit differences move each statistic.
* ``model``: the plant's true parameters, the controllers keeping their nominal ones: each arm
  link mass x U(0.8, 1.2), the UAV mass m_b x U(0.9, 1.1), the UAV inertia J_b_xx, J_b_yy,
  J_b_zz each x U(0.8, 1.2), each link's inertia tensor x one U(0.8, 1.2) (a positive factor
  on the whole tensor keeps it positive definite and its triangle inequalities), each link COM
  coordinate x U(0.8, 1.2). Every value stays inside the FMU's declared range (masses > 1e-9,
  inertias >= 0: checked by the masters against the modelDescription).
* ``sensor``: the Sensors FMU between plant and controller (plant -> Sensors -> controller)
  with the motion capture + IMU preset (SENSOR_PRESET, sources in the README) and the case's
  own noise seed.
* ``cosim``: the six master configurations (Gauss-Seidel and Jacobi, communication steps of
  0.5, 1 and 2 ms); case i runs configuration i mod 6 with the numerical family's perturbation
  of case i, so each configuration has a distribution and its cases are paired across
  controllers.

Optional families (run only when asked for, ``--families ...,solver``; the default study and
its output are unchanged):

* ``solver``: the plant hosted through its Model Exchange interface, integrated between
  communication points by FMPy's SUNDIALS CVode (aerialfmu.cosim.me, relative tolerance
  SOLVER_TOLERANCE) in place of its own RK4 (fmi2DoStep); case i carries the numerical
  family's perturbation of case i, so it pairs with that family. Always on the FMPy engine
  (CVode is FMPy's).

Each controller also runs the unperturbed ``nominal`` case (the single run of Table 3).
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass, field

import numpy as np

from aerialfmu.cosim.me import DEFAULT_RELATIVE_TOLERANCE
from aerialfmu.cosim.scenario import CONTROLLERS

#: The default families (the committed report's).
FAMILIES = ("numerical", "model", "sensor", "cosim")
#: Families run only when asked for.
OPTIONAL_FAMILIES = ("solver",)
ALL_FAMILIES = FAMILIES + OPTIONAL_FAMILIES
INITIAL_STATE = ("x0", "y0", "z0", "phi0", "theta0", "psi0")
NUMERICAL_PERTURBATION = 1e-9  # m, rad
LINKS = (1, 2, 3, 4)
INERTIA_ELEMENTS = ("I_xx", "I_yy", "I_zz", "I_xy", "I_xz", "I_yz")
COM_AXES = ("com_x", "com_y", "com_z")
LINK_MASS_SPREAD = 0.2
UAV_MASS_SPREAD = 0.1
INERTIA_SPREAD = 0.2
COM_SPREAD = 0.2
#: Motion capture (200 Hz) + IMU gyroscope (1 kHz): sensors::motion_capture_imu() of the
#: Sensors FMU, written out (docs/models.md, "The sensors": the sources of each figure).
SENSOR_PRESET = {
    "sigma_position": 5e-4,
    "sample_period_position": 5e-3,
    "sigma_attitude": 1e-3,
    "sample_period_attitude": 5e-3,
    "sigma_velocity": 1e-2,
    "sample_period_velocity": 5e-3,
    "sigma_rate": 2.6e-3,
    "sample_period_rate": 1e-3,
}
#: (algorithm, communication step in s) of the cosim family, in case order.
COSIM_CONFIGURATIONS = tuple((a, h) for a in ("gauss-seidel", "jacobi") for h in (0.5e-3, 1e-3, 2e-3))
NOMINAL_STEP = 1e-3
#: CVode's relative tolerance in the solver family (cosim.me's default).
SOLVER_TOLERANCE = DEFAULT_RELATIVE_TOLERANCE


@dataclass(frozen=True)
class Case:
    family: str  # one of FAMILIES, or "nominal"
    index: int  # i: the same perturbation for every controller
    controller: str
    algorithm: str = "gauss-seidel"
    step: float = NOMINAL_STEP
    plant: dict = field(default_factory=dict)  # plant parameters {NAME: value}
    sensors: dict | None = None  # Sensors parameters, or None: no Sensors FMU
    plant_interface: str = "cs"  # "me": the plant's Model Exchange interface under CVode
    me_tolerance: float | None = None  # CVode's relative tolerance (plant_interface "me")

    @property
    def configuration(self) -> str:
        """The master configuration, e.g. 'gauss-seidel 1 ms' (an ME plant: ', ME plant, CVode
        rtol 1e-08' appended)."""
        text = f"{self.algorithm} {self.step * 1e3:g} ms"
        if self.plant_interface == "me":
            text += f", ME plant, CVode rtol {self.me_tolerance:g}"
        return text

    @property
    def id(self) -> str:
        """A stable hash of everything that defines the case (floats in repr: exact)."""
        doc = {
            "family": self.family,
            "index": self.index,
            "controller": self.controller,
            "algorithm": self.algorithm,
            "step": repr(self.step),
            "plant": {k: repr(v) for k, v in sorted(self.plant.items())},
            "sensors": None if self.sensors is None else {k: repr(v) for k, v in sorted(self.sensors.items())},
        }
        if self.plant_interface != "cs":  # absent for CS cases: their ids stay
            doc["plant_interface"] = self.plant_interface
            doc["me_tolerance"] = repr(self.me_tolerance)
        return hashlib.sha256(json.dumps(doc, sort_keys=True).encode()).hexdigest()[:16]


def case_rng(seed: int, family: str, index: int) -> np.random.Generator:
    return np.random.Generator(np.random.PCG64(np.random.SeedSequence([seed, ALL_FAMILIES.index(family), index])))


def numerical_draw(rng: np.random.Generator) -> dict:
    return {name: float(rng.uniform(-NUMERICAL_PERTURBATION, NUMERICAL_PERTURBATION)) for name in INITIAL_STATE}


def model_draw(rng: np.random.Generator, nominal: dict[str, float]) -> dict:
    """The plant's true parameters, scaled from `nominal` (the plant's start values)."""

    def scaled(name: str, factor: float) -> float:
        return nominal[name] * factor

    out = {"m_b": scaled("m_b", rng.uniform(1 - UAV_MASS_SPREAD, 1 + UAV_MASS_SPREAD))}
    for axis in ("xx", "yy", "zz"):
        out[f"J_b_{axis}"] = scaled(f"J_b_{axis}", rng.uniform(1 - INERTIA_SPREAD, 1 + INERTIA_SPREAD))
    for j in LINKS:
        out[f"link{j}_mass"] = scaled(f"link{j}_mass", rng.uniform(1 - LINK_MASS_SPREAD, 1 + LINK_MASS_SPREAD))
        inertia_factor = rng.uniform(1 - INERTIA_SPREAD, 1 + INERTIA_SPREAD)
        for element in INERTIA_ELEMENTS:
            out[f"link{j}_{element}"] = scaled(f"link{j}_{element}", inertia_factor)
        for axis in COM_AXES:
            out[f"link{j}_{axis}"] = scaled(f"link{j}_{axis}", rng.uniform(1 - COM_SPREAD, 1 + COM_SPREAD))
    return {name: float(v) for name, v in out.items()}


def sensor_seed(rng: np.random.Generator) -> int:
    return int(rng.integers(0, 2**31 - 1))


def cases(
    n_cases: int,
    seed: int,
    families=FAMILIES,
    controllers=CONTROLLERS,
    nominal_plant: dict[str, float] | None = None,
    family_cases: dict[str, int] | None = None,
) -> list[Case]:
    """Every case of the study: the nominal case of each controller, then per family case i
    for each controller (case-major order, so a partial run has paired cases). A family's
    number of cases is n_cases unless family_cases names it."""
    out = [Case("nominal", 0, c) for c in controllers]
    for family in families:
        for i in range((family_cases or {}).get(family, n_cases)):
            rng = case_rng(seed, family, i)
            kw: dict = {}
            if family == "numerical":
                kw["plant"] = numerical_draw(rng)
            elif family == "model":
                if nominal_plant is None:
                    raise ValueError("the model family needs the plant's nominal parameters")
                kw["plant"] = model_draw(rng, nominal_plant)
            elif family == "sensor":
                kw["sensors"] = {**SENSOR_PRESET, "seed": sensor_seed(rng)}
            elif family == "cosim":
                kw["plant"] = numerical_draw(case_rng(seed, "numerical", i))
                kw["algorithm"], kw["step"] = COSIM_CONFIGURATIONS[i % len(COSIM_CONFIGURATIONS)]
            elif family == "solver":
                kw["plant"] = numerical_draw(case_rng(seed, "numerical", i))
                kw["plant_interface"], kw["me_tolerance"] = "me", SOLVER_TOLERANCE
            else:
                raise ValueError(f"unknown family {family!r}; expected one of {', '.join(ALL_FAMILIES)}")
            out += [Case(family, i, c, **kw) for c in controllers]
    return out
