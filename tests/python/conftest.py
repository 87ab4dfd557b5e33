"""Shared fixtures for the tests on the packaged FMUs.

- `fmu_name`: every test that takes this argument is parametrized over the FMUs that
  `fmu-pack list` reports, so a newly registered FMU is covered without editing the tests.
- `master_bin`: the Rust master `fmu-master`, built in release (honours CARGO_TARGET_DIR).
- `dist`: a session-wide directory with all FMUs freshly built by
  `cargo run -p fmu-pack -- build --out <tmp>` (a build failure fails the tests), so the tests
  check what the packager writes now, not a stale dist/. Cargo honours CARGO_TARGET_DIR.
"""

from __future__ import annotations

import functools
import os
import pathlib
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]


@functools.cache
def registered_fmus() -> tuple[str, ...]:
    out = subprocess.run(
        ["cargo", "run", "--release", "-q", "-p", "fmu-pack", "--", "list"],
        cwd=REPO,
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    names = tuple(line.split()[0] for line in out.splitlines()[1:] if line.strip())
    assert names, f"`fmu-pack list` reported no FMUs:\n{out}"
    return names


def pytest_generate_tests(metafunc):
    if "fmu_name" in metafunc.fixturenames:
        metafunc.parametrize("fmu_name", registered_fmus())


@pytest.fixture(scope="session")
def dist(tmp_path_factory) -> pathlib.Path:
    out = tmp_path_factory.mktemp("dist")
    subprocess.run(
        ["cargo", "run", "--release", "-q", "-p", "fmu-pack", "--", "build", "--out", str(out)], cwd=REPO, check=True
    )
    for name in registered_fmus():
        assert (out / f"{name}.fmu").is_file(), f"fmu-pack build wrote no {name}.fmu"
    return out


@pytest.fixture(scope="session")
def fmu_names() -> tuple[str, ...]:
    """All registered modelIdentifiers, in `fmu-pack list` order."""
    return registered_fmus()


@pytest.fixture(scope="session")
def master_bin() -> pathlib.Path:
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    if not target.is_absolute():
        target = REPO / target
    proc = subprocess.run(
        ["cargo", "build", "--release", "-q", "-p", "fmu-master"], cwd=REPO, capture_output=True, text=True
    )
    assert proc.returncode == 0, f"cargo build -p fmu-master failed:\n{proc.stderr}"
    exe = target / "release" / "fmu-master"
    assert exe.is_file(), f"{exe} not found after cargo build (CARGO_TARGET_DIR={target})"
    return exe
