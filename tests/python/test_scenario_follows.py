"""Parameters that must agree (docs/your-controller.md, docs/models.md): the scenario derives
the shipped controllers' model of the plant (mass, gravity, inertia) and the plant's start
thrust from the plant's parameters when the user changes them, keeps a value the user set on
purpose with a one-line note naming both, and changes nothing by default."""

from __future__ import annotations

import math

from aerialfmu.cosim import metrics, scenario


def _values(dist, *sets: str) -> dict:
    paths = scenario.fmu_paths(dist, ["Foftsmc", "Pid"])
    return scenario.resolve_start_values(scenario.parse_set(list(sets)), paths)


def test_defaults_set_nothing(dist):
    runs = _values(dist)
    assert runs["Foftsmc"] == {"plant": {}, "controller": {}} and runs["Pid"] == runs["Foftsmc"]


def test_a_heavier_arm_moves_the_controllers_mass_and_the_start_thrust(dist, capsys):
    runs = _values(dist, "plant.link4_mass=0.5")
    m_uam = 2.65 + 0.238 + 0.123 + 0.118 + 0.5
    for c in ("Foftsmc", "Pid"):
        assert math.isclose(runs[c]["controller"]["mass"], m_uam, rel_tol=1e-15)
        assert math.isclose(runs[c]["plant"]["F"], m_uam * 9.81, rel_tol=1e-15)
    assert "Foftsmc follows the plant's parameters: mass = 3.629" in capsys.readouterr().err


def test_a_mismatch_on_purpose_is_kept_and_named(dist, capsys):
    runs = _values(dist, "plant.link4_mass=0.5", "controller.mass=3.353")
    assert runs["Foftsmc"]["controller"]["mass"] == 3.353
    assert "Foftsmc.mass = 3.353 differs from the plant's parameters (3.629): kept as set" in capsys.readouterr().err


def test_it_matters(dist):
    """FOFTSMC's altitude error over [10, 12] s with the heavier arm: micrometres when its mass
    follows the plant, millimetres with the nominal mass (the issue's 8.35e-3 m at 20 s)."""
    follows = scenario.run("Foftsmc", dist, stop_time=12.0, settings=scenario.parse_set(["plant.link4_mass=0.5"]))
    nominal = scenario.run(
        "Foftsmc", dist, stop_time=12.0, settings=scenario.parse_set(["plant.link4_mass=0.5", "controller.mass=3.353"])
    )
    z_follows = metrics.compute(follows)["10-12"]["z"]["rms"]
    z_nominal = metrics.compute(nominal)["10-12"]["z"]["rms"]
    assert z_follows < 1e-5 < 1e-3 < z_nominal, (z_follows, z_nominal)
