"""The co-simulation package's parts without FMUs: metrics on synthetic signals with closed
forms, the paper's Table 3 parser, the Markdown table, the figure, the CSV format, and the
parsing of --set / TOML / connections."""

from __future__ import annotations

import math
import pathlib

import numpy as np
import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]

from aerialfmu.cosim import metrics, report, scenario
from aerialfmu.cosim.reference import RECORDED
from aerialfmu.cosim.result import Result
from aerialfmu.cosim.values import Connection
from aerialfmu.errors import ConfigError


def synthetic(amplitude: float = 1e-3, T: float = 40.0, h: float = 1e-3, psi_offset: float = 0.0) -> Result:
    """e_axis = amplitude * (sin(2 pi t / 5) + 1/4) on every axis (theta: minus that), so the
    signed max is +1.25 amplitude (theta -1.25), the mean square 9/16 amplitude^2; references
    nonzero for x, y, z, psi, as columns (scored with reference=RECORDED)."""
    t = np.arange(0.0, T + h / 2, h)
    e = amplitude * (np.sin(2 * np.pi * t / 5.0) + 0.25)
    cols = {"time": t}
    for axis in ("x", "y", "z"):
        cols[f"{axis}_r"] = np.full_like(t, 0.5) if axis != "z" else -np.ones_like(t)
        cols[axis] = cols[f"{axis}_r"] + e
    cols["phi"] = e
    cols["theta"] = -e
    cols["psi_r"] = np.full_like(t, psi_offset)
    cols["psi"] = psi_offset + e
    names = list(cols)
    return Result(names, ["s"] + ["1"] * (len(names) - 1), np.column_stack([cols[n] for n in names]))


def test_metrics_closed_forms():
    a = 2e-3
    m = metrics.compute(synthetic(a), reference=RECORDED)
    assert set(m) == {"0-40", "10-40"}
    for w, duration in (("0-40", 40.0), ("10-40", 30.0)):
        for axis in metrics.AXES:
            got = m[w][axis]
            sign = -1.0 if axis == "theta" else 1.0
            assert got["max"] == pytest.approx(sign * 1.25 * a, rel=1e-9), (w, axis)
            assert got["t_max"] == pytest.approx(1.25 if w == "0-40" else 11.25), (w, axis)
            assert got["rms"] == pytest.approx(a * 0.75, rel=1e-4), (w, axis)
            assert got["l2"] == pytest.approx(a * 0.75 * math.sqrt(duration), rel=1e-6), (w, axis)


def test_psi_error_wraps():
    r = synthetic(1e-3, T=4.0, psi_offset=math.pi - 1e-4)
    # psi = pi - 1e-4 + e; reference pi - 1e-4: the difference is e whatever the wrapping.
    r.data[:, r.names.index("psi")] = (r["psi"] + math.pi) % (2 * math.pi) - math.pi
    e = metrics.errors(r, RECORDED)["psi"]
    assert np.max(np.abs(e)) == pytest.approx(1.25e-3, rel=1e-6)


def test_the_scenarios_reference_closed_forms():
    from aerialfmu.cosim.reference import PAPER, min_snap

    assert list(min_snap(np.array([-1.0, 0.0, 0.5, 1.0, 2.0]))) == [0.0, 0.0, 0.5, 1.0, 1.0]
    t = np.array([0.0, 2.5, 5.0, 7.0])
    run = {"time": t, "x": np.full(4, 0.2), "y": np.zeros(4), "z": np.zeros(4), "psi": np.full(4, 0.4)}
    ref = PAPER.columns(run)  # from the run's first pose (0.2, 0, 0), yaw 0.4, to (0, 0, -1), yaw 0
    assert list(ref["x_r"]) == [0.2, 0.1, 0.0, 0.0]
    assert list(ref["z_r"]) == [0.0, -0.5, -1.0, -1.0]
    assert list(ref["psi_r"]) == [0.4, 0.2, 0.0, 0.0]


def test_signed_max_keeps_sign():
    t = np.linspace(0, 1, 11)
    s = metrics.summarize(t, np.array([0, 1, -3, 2, 0, 0, 0, 0, 0, 0, 0.0]))
    assert s["max"] == -3.0 and s["t_max"] == pytest.approx(0.2)


def test_ordering():
    m = {
        c: metrics.compute(synthetic(a), reference=RECORDED)
        for c, a in (("Foftsmc", 1e-4), ("Ftsmc", 1e-3), ("Pid", 1e-2))
    }
    assert all(metrics.ordering(m, "10-40").values())
    m["Ftsmc"] = metrics.compute(synthetic(1e-5), reference=RECORDED)
    assert not any(metrics.ordering(m, "10-40").values())


def test_paper_table3_parsed():
    p = report.paper_table3()
    assert p["scale"] == {"x": -3, "y": -3, "z": 0, "phi": -3, "psi": -5, "theta": -3}
    assert p["rows"]["Pid"]["x"] == (8.46, 3.18)
    assert p["rows"]["Foftsmc"]["psi"] == (-0.067, 0.0079)
    assert p["rows"]["Ftsmc"]["theta"] == (-5.30, 0.81)
    # The self-inconsistent z column (docs/scenario.md): root > max in every row.
    assert all(p["rows"][c]["z"][1] > p["rows"][c]["z"][0] for c in p["rows"])


def test_table3_markdown_and_figure(tmp_path):
    results = {c: synthetic(a) for c, a in (("Foftsmc", 1e-4), ("Ftsmc", 1e-3), ("Pid", 1e-2))}
    m = metrics.compute_all(results, reference=RECORDED)
    md = report.table3_markdown(m, report.paper_table3(), list(results))
    assert "| x (10^-3 m) | PID | 8.46 | 3.18 | 12.5 | 7.5 |" in md  # 1e-2 m = 10 x 10^-3 m
    assert "| ψ (10^-5 rad) | FOFTSMC | -0.067 | 0.0079 | 12.5 | 7.5 |" in md
    assert "self-inconsistent" in md
    assert "| [10, 40] s | yes | yes | yes | yes | yes | yes |" in md
    png = tmp_path / "f.png"
    report.figure3(results, png, reference=RECORDED)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_csv_round_trip(tmp_path):
    r = synthetic(1e-3, T=1.0)
    r.units[1] = "m"
    p = tmp_path / "r.csv"
    r.write_csv(p)
    lines = p.read_text().splitlines()
    assert lines[0].startswith("time,") and lines[1].startswith("s,m,")
    back = Result.read_csv(p)
    assert back.names == r.names and back.units == r.units
    assert np.array_equal(back.data, r.data)  # %.17g round-trips doubles exactly
    sub = r.select(["x"], every=100)
    assert sub.names == ["time", "x"] and len(sub.time) == 11 and sub.time[-1] == 1.0


def test_parse_set_and_config(tmp_path):
    s = scenario.parse_set(["plant.arm_t0=12", "controller.h1_x = 0.05", "Pid.kp_x=4"])
    assert s.values == {"plant": {"arm_t0": "12"}, "controller": {"h1_x": "0.05"}, "Pid": {"kp_x": "4"}}
    for bad in ["arm_t0=12", "plant.arm_t0", "plant.=1", "plant.arm_t0="]:
        with pytest.raises(ConfigError):
            scenario.parse_set([bad])
    cfg = tmp_path / "c.toml"
    cfg.write_text('[plant]\narm_t0 = 12.0\n[master]\nstep = 2e-3\nconnections = ["controller.F->plant.F"]\n')
    s = scenario.load_config(cfg)
    assert s.values == {"plant": {"arm_t0": 12.0}} and s.master["step"] == 2e-3
    assert s.connections == ["controller.F->plant.F"]
    cfg.write_text("[master]\nstepsize = 1\n")
    with pytest.raises(ConfigError, match="'step'"):
        scenario.load_config(cfg)


def test_connection_parse():
    c = Connection.parse(" plant.x -> controller.x ")
    assert (c.src_unit, c.src_var, c.dst_unit, c.dst_var) == ("plant", "x", "controller", "x")
    assert str(c) == "plant.x->controller.x"
    for bad in ["plant.x", "plant->controller.x", "plant.x->controller.x->z", ".x->c.x"]:
        with pytest.raises(ConfigError):
            Connection.parse(bad)
