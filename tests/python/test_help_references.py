"""Every page the command-line help names exists, and every section it names in quotes is a
heading of that page: `(docs/models.md, "The sensors")`, `docs/your-controller.md`."""

from __future__ import annotations

import re
import subprocess

import pytest
from helpers.docs import REPO

BIN = REPO / ".venv" / "bin"
COMMANDS = [
    ["aerialfmu-scenario", "run"],
    ["aerialfmu-scenario", "report"],
    ["aerialfmu-scenario", "reference"],
    ["aerialfmu-batch", "run"],
    ["aerialfmu-study", "run"],
    ["aerialfmu-compare"],
]
PAGE = re.compile(r"\b((?:docs/[\w./-]+\.md)|README(?:\.md)?)(?:, \"([^\"]+)\")?")


@pytest.mark.parametrize("command", COMMANDS, ids=" ".join)
def test_help_references_resolve(command):
    text = subprocess.run(
        [str(BIN / command[0]), *command[1:], "--help"], capture_output=True, text=True, check=True
    ).stdout
    text = re.sub(r"\s+", " ", text)  # argparse wraps lines anywhere
    for page, section in PAGE.findall(text):
        path = REPO / ("README.md" if page.startswith("README") else page)
        assert path.is_file(), f"{' '.join(command)} --help names {page}, which does not exist"
        if section:
            headings = [line.lstrip("#").strip() for line in path.read_text().splitlines() if line.startswith("#")]
            assert any(section in h for h in headings), f"{page} has no section {section!r}"
