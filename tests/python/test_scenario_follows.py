"""Parameters that must agree (docs/your-controller.md, docs/models.md): the scenario derives
the shipped controllers' model of the plant (mass, gravity, inertia) and the plant's start
thrust from the plant's parameters when the user changes them, keeps a value the user set on
purpose with a one-line note naming both, and changes nothing by default."""

from __future__ import annotations

import math
import re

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


def test_it_matters_as_docs_models_says(dist):
    """FOFTSMC's altitude RMS over [10, 20] s with link4_mass = 0.5: the figures of
    docs/models.md ("Parameters that must follow the plant"), rerun here."""
    from helpers.docs import REPO

    text = " ".join((REPO / "docs/models.md").read_text(encoding="utf-8").split())
    m = re.search(
        r"over \[10, 20\] s is ([\d.e-]+) m at the nominal 3.353 kg, ([\d.e-]+) m with the plant's 3.629 kg", text
    )
    assert m, "the sentence is gone from docs/models.md: update this test"
    runs = {
        "nominal": ["plant.link4_mass=0.5", "controller.mass=3.353"],
        "follows": ["plant.link4_mass=0.5"],
    }
    z = {
        k: metrics.compute(scenario.run("Foftsmc", dist, stop_time=20.0, settings=scenario.parse_set(v)))["10-20"]["z"][
            "rms"
        ]
        for k, v in runs.items()
    }
    assert [float(f"{z[k]:.3g}") for k in ("nominal", "follows")] == [float(g) for g in m.groups()]
    assert z["follows"] < 1e-3 * z["nominal"]
