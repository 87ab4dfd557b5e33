"""The sweep file format as docs/batch.md ("The sweep file") shows it: each documented block
parses against the FMUs into the cases it says, and an unknown key is refused with the list of
the valid ones."""

from __future__ import annotations

import tomllib

import numpy as np
import pytest
from helpers.docs import marked_block

from aerialfmu.batch import sweep as sweep_mod
from aerialfmu.errors import ConfigError


def _sweep(block: str, dist) -> sweep_mod.Sweep:
    return sweep_mod.from_dict(tomllib.loads(block), dist=dist)


def test_values(dist):
    cases = _sweep(marked_block("docs/batch.md", "sweep-values"), dist).cases()
    assert [(c.controller, c.values["plant.arm_q1_amplitude"]) for c in cases] == [
        (c, v) for c in ("Foftsmc", "Pid") for v in (0.2, 0.5, 0.8)
    ]


def test_range_is_a_linspace_with_both_ends(dist):
    cases = _sweep(marked_block("docs/batch.md", "sweep-range"), dist).cases()
    assert [c.values["plant.arm_q2_omega"] for c in cases] == list(np.linspace(0.5, 2.0, 4))


def test_random_samples_are_seeded(dist):
    block = marked_block("docs/batch.md", "sweep-random")
    first, again = _sweep(block, dist).cases(), _sweep(block, dist).cases()
    assert len(first) == 20 and [c.values for c in first] == [c.values for c in again]
    masses = [c.values["plant.link4_mass"] for c in first]
    assert all(0.1 <= m <= 0.3 for m in masses) and len(set(masses)) == 20


def test_unknown_key_lists_the_valid_ones(dist):
    doc = tomllib.loads(marked_block("docs/batch.md", "sweep-range"))
    doc["parameters"]["plant.arm_q2_omega"] = {"range": [0.2, 0.8]}
    with pytest.raises(ConfigError, match=r"unknown key 'range' in a parameter table; valid: 'distribution', 'max'"):
        sweep_mod.from_dict(doc, dist=dist)
