"""The repository stands alone: no tracked file cites a file outside it (the team's notes
beside the repository are not what a user who clones it gets). Facts the code needs live in
docs/."""

from __future__ import annotations

import re
import subprocess

from helpers.docs import REPO

OUTSIDE = re.compile(r"DESIGN\.md|\.\./shared\b|\bDESIGN \d")


def test_no_file_cites_a_file_outside_the_repository():
    files = subprocess.run(["git", "ls-files"], cwd=REPO, capture_output=True, text=True, check=True).stdout.split()
    hits = []
    for name in files:
        path = REPO / name
        if name.endswith(".lock") or not path.is_file() or name == "tests/python/test_repository_stands_alone.py":
            continue
        try:
            text = path.read_text(encoding="utf-8")
        except UnicodeDecodeError:
            continue  # binary
        hits += [f"{name}:{i}" for i, line in enumerate(text.splitlines(), 1) if OUTSIDE.search(line)]
    assert not hits, f"files citing what a clone does not have: {hits}"
