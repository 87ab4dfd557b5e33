"""Figures typed into the docs follow the generated pages they quote: every row of the Table 3
excerpt in docs/scenario.md, and its prose figures, against docs/table3.md (which scripts/run
writes). A regeneration that moves a figure fails here until the prose follows."""

from __future__ import annotations

import re

from helpers.docs import REPO


def _rows(path: str, min_cells: int) -> dict[tuple[str, str], dict[str, str]]:
    lines = (REPO / path).read_text(encoding="utf-8").splitlines()
    header = next(line for line in lines if line.startswith("| axis"))
    names = [c.strip() for c in header.strip().strip("|").split("|")]
    out = {}
    for line in lines:
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if line.startswith("| ") and len(cells) == len(names) >= min_cells and cells[0] != "axis (unit)":
            out[(cells[0], cells[1])] = dict(zip(names, cells))
    return out


def test_scenario_excerpt_equals_table3():
    table3 = _rows("docs/table3.md", 10)
    excerpt = _rows("docs/scenario.md", 6)
    assert len(excerpt) == 18, sorted(excerpt)  # six axes, three controllers
    for key, row in excerpt.items():
        full = table3[key]
        assert (row["paper max"], row["paper root"]) == (full["paper max"], full["paper root"]), key
        assert row["ours: max [10, 40] s"] == full["max [10, 40] s"], key
        assert row["ours: RMS [10, 40] s"] == full["RMS [10, 40] s"], key


def test_scenario_prose_figures_equal_table3():
    table3 = _rows("docs/table3.md", 10)
    prose = (REPO / "docs/scenario.md").read_text(encoding="utf-8")
    m = re.search(r"z, at ([\d.]+) against ([\d.]+) µm RMS", prose)
    assert m, "the z RMS sentence is gone: update this test"
    for controller, quoted in zip(("FOFTSMC", "FTSMC"), m.groups()):
        micrometres = float(table3[("z (m)", controller)]["RMS [10, 40] s"]) * 1e6
        assert f"{micrometres:.2f}" == quoted, (controller, micrometres, quoted)
    m = re.search(r"\(up to ([\d.]+) mrad\)", prose)
    assert m and float(m.group(1)) == abs(float(table3[("φ (10^-3 rad)", "FTSMC")]["max [10, 40] s"]))
    m = re.search(r"in x and y \((\d+) mm, (\d+) mm\)", prose)
    assert m
    pid_x, pid_y = (abs(float(table3[(f"{a} (10^-3 m)", "PID")]["max [10, 40] s"])) for a in ("x", "y"))
    assert (int(m.group(1)), int(m.group(2))) == (round(pid_x), round(pid_y))


def test_the_20_s_ranking_sentence(dist):
    """docs/scenario.md's figures for the run stopped at 20 s, rerun here (two 20 s runs)."""
    from aerialfmu.cosim import metrics, scenario

    prose = (REPO / "docs/scenario.md").read_text(encoding="utf-8")
    m = re.search(r"roll: ([\d.]+) against FOFTSMC's ([\d.]+) mrad", prose)
    assert m, "the 20 s sentence is gone: update this test"
    rms = {}
    for c in ("Ftsmc", "Foftsmc"):
        rms[c] = metrics.compute(scenario.run(c, dist, stop_time=20.0))["10-20"]
    assert (f"{rms['Ftsmc']['phi']['rms'] * 1e3:.3g}", f"{rms['Foftsmc']['phi']['rms'] * 1e3:.3g}") == m.groups()
    assert all(abs(rms["Ftsmc"][a]["rms"]) < abs(rms["Foftsmc"][a]["rms"]) for a in metrics.AXES)  # "every axis"
    table3 = _rows("docs/table3.md", 10)
    m = re.search(r"over \[10, 40\] s it has grown to ([\d.]+) against ([\d.]+) mrad", prose)
    assert m and m.groups() == (
        table3[("φ (10^-3 rad)", "FTSMC")]["RMS [10, 40] s"],
        table3[("φ (10^-3 rad)", "FOFTSMC")]["RMS [10, 40] s"],
    )
