"""README.md and docs/: links, anchors, tested command blocks, and the README's examples.

- Every relative link and image in README.md and docs/**/*.md resolves to a file or folder of
  the repository, and every #anchor to a heading of its target page (GitHub's anchor rules,
  `helpers.docs.slug`).
- Every block marked `<!-- tested: NAME -->` is read by some test under tests/ through
  `marked_block(PAGE, NAME)` (two string literals), and every such call names a marked block:
  calls found in the syntax tree of each test module (inside a function that pytest collects,
  a test or a fixture), so a call in a comment, a string or unused code does not count.
  Unmarked blocks are not checked.
- The README's FMPy and Python API blocks, and the generic master's of docs/masters.md, run as
  written (in a folder whose dist/ is a fresh `fmu-pack build` and whose examples/ is the
  repository's).
"""

from __future__ import annotations

import ast
import csv
import os
import pathlib
import re
import subprocess
import sys

import pytest
from helpers.docs import REPO, anchors, blocks, links, marked_block, pages, slug

TESTS = REPO / "tests"
README_MAX_LINES = 250


def relative(page: pathlib.Path) -> str:
    return page.relative_to(REPO).as_posix()


@pytest.mark.parametrize(
    "heading, anchor",
    [
        ("FMI 2.0 (`fmi2`)", "fmi-20-fmi2"),
        ("The plant: `AerialManipulator`", "the-plant-aerialmanipulator"),
        ("The controllers: `Foftsmc`, `Ftsmc`, `Pid`", "the-controllers-foftsmc-ftsmc-pid"),
        ("`scripts/bench`", "scriptsbench"),
        ("Checking a run from another tool: `aerialfmu-compare`", "checking-a-run-from-another-tool-aerialfmu-compare"),
        ("Table 3 as a distribution: the Monte Carlo study", "table-3-as-a-distribution-the-monte-carlo-study"),
        ("The paper's comparison", "the-papers-comparison"),
        ("A [linked](x.md) *emphasis* snake_case", "a-linked-emphasis-snake_case"),
        ("Errors — über µs", "errors--über-µs"),
    ],
)
def test_slug_follows_github(heading, anchor):
    assert slug(heading) == anchor


def test_pages_are_found():
    names = {relative(p) for p in pages()}
    assert {"README.md", "docs/models.md", "docs/masters.md", "docs/batch.md", "docs/study/README.md"} <= names


def link_problems(page: pathlib.Path, root: pathlib.Path = REPO) -> list[str]:
    """The relative links of `page` that do not resolve inside `root`, and the anchors that name
    no heading of their target page."""
    problems = []
    for target in links(page):
        if re.match(r"^[a-z][a-z0-9+.-]*:", target):  # https:, mailto:, ...
            continue
        path, _, anchor = target.partition("#")
        resolved = (page.parent / path).resolve() if path else page
        if root not in resolved.parents and resolved != root:
            problems.append(f"{target}: outside the repository")
        elif not resolved.exists():
            problems.append(f"{target}: no such file")
        elif anchor and resolved.suffix != ".md":
            problems.append(f"{target}: an anchor into a file that is not Markdown")
        elif anchor and anchor not in anchors(resolved):
            problems.append(f"{target}: no heading '#{anchor}' in {resolved.relative_to(root)}")
    return problems


@pytest.mark.parametrize("page", pages(), ids=relative)
def test_relative_links_and_anchors_resolve(page):
    problems = link_problems(page)
    assert not problems, f"{relative(page)}:\n" + "\n".join(problems)


def test_broken_links_and_anchors_are_found(tmp_path):
    (tmp_path / "docs").mkdir()
    (tmp_path / "docs" / "other.md").write_text("# The plant: `AerialManipulator`\n\n## Twice\n\n## Twice\n")
    page = tmp_path / "docs" / "page.md"
    page.write_text(
        "# Here\n\n[ok](other.md#the-plant-aerialmanipulator) [ok](other.md#twice-1) [ok](#here) "
        "[web](https://example.org/x) ![img](../docs) `[code](nowhere.md)`\n\n"
        "[a](missing.md) [b](other.md#nope) [c](#there) [d](../../outside.md)\n\n"
        "```sh\n[in a block](nowhere.md)\n```\n"
    )
    assert link_problems(page, root=tmp_path) == [
        "missing.md: no such file",
        "other.md#nope: no heading '#nope' in docs/other.md",
        "#there: no heading '#there' in docs/page.md",
        "../../outside.md: outside the repository",
    ]


def marked_block_calls_in(source: str) -> set[tuple[str, str]]:
    """(page, name) of the marked_block(PAGE, NAME) calls with two string literals in `source`,
    from its syntax tree, inside functions named test_* or decorated (fixtures, parametrized
    tests) and the helpers they call by name in the same module."""
    tree = ast.parse(source)
    functions = {f.name: f for f in ast.walk(tree) if isinstance(f, ast.FunctionDef)}
    reached, todo = set(), [n for n, f in functions.items() if n.startswith("test_") or f.decorator_list]
    while todo:
        name = todo.pop()
        if name in reached:
            continue
        reached.add(name)
        for node in ast.walk(functions[name]):
            if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id in functions:
                todo.append(node.func.id)
    calls = set()
    for name in reached:
        for node in ast.walk(functions[name]):
            if (
                isinstance(node, ast.Call)
                and isinstance(node.func, ast.Name)
                and node.func.id == "marked_block"
                and len(node.args) == 2
                and all(isinstance(a, ast.Constant) and isinstance(a.value, str) for a in node.args)
            ):
                calls.add((node.args[0].value, node.args[1].value))
    return calls


def marked_block_calls() -> set[tuple[str, str]]:
    """(page, name) of every marked_block(PAGE, NAME) call of the tests (marked_block_calls_in)."""
    calls = set()
    for path in TESTS.rglob("*.py"):
        if path.name == "docs.py" and path.parent.name == "helpers":
            continue
        calls.update(marked_block_calls_in(path.read_text()))
    return calls


def test_a_call_in_a_comment_or_unused_code_does_not_count():
    source = (
        "# marked_block('README.md', 'in-a-comment')\n"
        "TEXT = \"marked_block('README.md', 'in-a-string')\"\n"
        "def unused():\n    return marked_block('README.md', 'unused')\n"
        "def helper():\n    return marked_block('README.md', 'helper')\n"
        "def test_x():\n    helper()\n    marked_block('docs/batch.md', 'direct')\n"
    )
    assert marked_block_calls_in(source) == {("README.md", "helper"), ("docs/batch.md", "direct")}


def marked_blocks() -> set[tuple[str, str]]:
    marked = set()
    for page in pages():
        names = [b.tested for b in blocks(page) if b.tested]
        assert len(names) == len(set(names)), f"{relative(page)}: a tested marker is used twice: {names}"
        marked.update((relative(page), name) for name in names)
    return marked


def test_every_marked_block_is_read_by_a_test():
    marked, calls = marked_blocks(), marked_block_calls()
    assert ("docs/batch.md", "cluster") in marked  # the cluster commands of test_batch.py
    unread = sorted(marked - calls)
    assert not unread, f"blocks marked as tested that no test reads with marked_block(): {unread}"
    missing = sorted(calls - marked)
    assert not missing, f"marked_block() calls without a marked block: {missing}"


def test_an_unmarked_block_is_not_a_tested_one(tmp_path):
    page = tmp_path / "page.md"
    page.write_text("text\n\n```sh\necho unmarked\n```\n\n<!-- tested: x -->\n```sh\necho marked\n```\n")
    assert [(b.tested, b.text) for b in blocks(page)] == [(None, "echo unmarked\n"), ("x", "echo marked\n")]


def test_readme_stays_short():
    lines = (REPO / "README.md").read_text().splitlines()
    assert len(lines) <= README_MAX_LINES, f"README.md has {len(lines)} lines; move detail into docs/"


@pytest.fixture
def user_folder(tmp_path, dist):
    """A working directory as a user's repository root: dist/ freshly built, examples/."""
    (tmp_path / "dist").symlink_to(dist, target_is_directory=True)
    (tmp_path / "examples").symlink_to(REPO / "examples", target_is_directory=True)
    return tmp_path


def run_python(code: str, cwd: pathlib.Path) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}  # as a user's shell
    return subprocess.run([sys.executable, "-c", code], cwd=cwd, env=env, capture_output=True, text=True, timeout=300)


def test_readme_fmpy_example_runs(user_folder):
    r = run_python(marked_block("README.md", "fmpy"), user_folder)
    assert r.returncode == 0, r.stderr
    assert "Step Size          0.001" in r.stdout and "F_cd_z" in r.stdout  # fmpy.dump's experiment and outputs
    t, z, theta = (float(v) for v in r.stdout.strip().splitlines()[-1].split())
    assert t == 2.0 and z > 0.0 and theta != 0.0  # open loop: it falls (NED z > 0) and tips


def test_readme_python_api_example_runs(user_folder):
    r = run_python(marked_block("README.md", "python-api"), user_folder)
    assert r.returncode == 0, r.stderr
    unit_line, rms_line, sweep_line = r.stdout.strip().splitlines()[-3:]
    assert unit_line.split()[0] == "rad" and 0.0 < float(rms_line) < 0.01
    assert sweep_line.split()[:2] == ["12", "0"]
    with open(user_folder / "out" / "api" / "Foftsmc.csv", newline="") as f:
        rows = list(csv.reader(f))
    assert rows[0][0] == "time" and rows[1][0] == "s" and float(rows[-1][0]) == 12.0
    with open(user_folder / "out" / "api" / "sweep" / "results.csv", newline="") as f:
        assert {r["status"] for r in csv.DictReader(f)} == {"ok"}


def test_generic_master_example_runs(user_folder):
    r = run_python(marked_block("docs/masters.md", "cosimulation"), user_folder)
    assert r.returncode == 0, r.stderr
    rows, z, unit = r.stdout.split()
    assert int(rows) == 2001 and -1.1 < float(z) < -0.9 and unit == "m"  # 20 s every 10 ms; hover at 1 m (NED)
