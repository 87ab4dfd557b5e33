"""The stability limits the docs state (README "Step size", docs/masters.md "Stability limit")
against docs/stability_limit.md, and the rows of that generated page that decide them against
a fresh run of its generator (scripts/stability_limit.py, through `fmu-master`).

Regenerated (CI time: 10 runs of 40 s): for each controller and ordering, the limit step and
the next longer one (Foftsmc 3 and 5 ms, Ftsmc 1 and 2 ms, Pid 10 ms): each row must equal the
committed page's row, character for character. The shorter steps' rows are not regenerated
(the page as a whole: `python scripts/stability_limit.py --out docs/stability_limit.md`).
"""

from __future__ import annotations

import pathlib
import re
import sys

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "scripts"))

import stability_limit  # noqa: E402

PAGE = REPO / "docs" / "stability_limit.md"
#: controller: (the limit in ms, the next longer step in ms; None: the longest tested)
LIMITS = {"Foftsmc": (3.0, 5.0), "Ftsmc": (1.0, 2.0), "Pid": (10.0, None)}


def page_rows() -> dict[tuple[str, str, float], str]:
    rows = {}
    for line in PAGE.read_text().splitlines():
        m = re.match(r"^\| (\w+) \| (gauss-seidel|jacobi) \| ([0-9.]+) \|", line)
        if m:
            rows[m[1], m[2], float(m[3])] = line
    return rows


def page_limits() -> dict[str, tuple[str, str]]:
    text = PAGE.read_text().split("Stability limit (longest stable step", 1)[1]
    return {m[1]: (m[2], m[3]) for m in re.finditer(r"^\| (\w+) \| (\S+ ms|none) \| (\S+ ms|none) \|$", text, re.M)}


def test_the_docs_state_the_pages_limits():
    limits = page_limits()
    assert set(limits) == set(LIMITS), limits
    for controller, (limit, _) in LIMITS.items():
        assert limits[controller] == (f"{limit:g} ms", f"{limit:g} ms"), (controller, limits[controller])
    masters = (REPO / "docs" / "masters.md").read_text()
    for controller, (limit, _) in LIMITS.items():
        assert f"| {controller} | {limit:g} ms | {limit:g} ms |" in masters, controller
    readme = " ".join((REPO / "README.md").read_text().split())
    assert "FOFTSMC 3 ms, FTSMC 1 ms (no margin), PID 10 ms" in readme
    # The divergence times masters.md quotes for FTSMC at 2 ms are the page's.
    rows = page_rows()
    for algorithm, name in (("gauss-seidel", "Gauss-Seidel"), ("jacobi", "Jacobi")):
        t = re.search(r"diverged \(t = ([0-9.]+) s\)", rows["Ftsmc", algorithm, 2.0])[1]
        assert f"t = {t} s {name}" in masters or f"{t} s {name}" in masters, (algorithm, t)


@pytest.fixture(scope="module")
def regenerated(master_bin, dist, tmp_path_factory) -> dict[tuple[str, str, float], str]:
    cases = []
    for controller, steps in LIMITS.items():
        for algorithm in stability_limit.ALGORITHMS:
            for step_ms in (s for s in steps if s is not None):
                d = tmp_path_factory.mktemp("runs")
                cases.append(stability_limit.run_case(master_bin, dist, controller, step_ms * 1e-3, algorithm, 40.0, d))
    lines = stability_limit.markdown(cases, 40.0, "x").splitlines()
    return {k: v for k, v in ((key_of(line), line) for line in lines) if k}


def key_of(line: str):
    m = re.match(r"^\| (\w+) \| (gauss-seidel|jacobi) \| ([0-9.]+) \|", line)
    return (m[1], m[2], float(m[3])) if m else None


@pytest.mark.parametrize("algorithm", stability_limit.ALGORITHMS)
@pytest.mark.parametrize("controller", list(LIMITS))
def test_the_rows_that_decide_the_limit_are_reproduced(regenerated, controller, algorithm):
    committed = page_rows()
    limit, beyond = LIMITS[controller]
    for step in (s for s in (limit, beyond) if s is not None):
        key = (controller, algorithm, step)
        assert regenerated[key] == committed[key], (
            f"docs/stability_limit.md is stale:\n{committed[key]}\nnow:\n{regenerated[key]}"
        )
    assert "| stable |" in regenerated[controller, algorithm, limit]
    if beyond is not None:
        assert "| stable |" not in regenerated[controller, algorithm, beyond]
