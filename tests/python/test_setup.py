"""scripts/find_libclang.py: scripts/setup installs libclang-dev exactly when bindgen would not find
libclang. Checked against fake library folders, including the image that broke CI: one with
libclang-cpp14 (libclang-cpp.so.14) but no libclang."""

from __future__ import annotations

import importlib.util
import pathlib
import subprocess
import sys

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
SCRIPT = REPO / "scripts" / "find_libclang.py"

spec = importlib.util.spec_from_file_location("find_libclang", SCRIPT)
find_libclang = importlib.util.module_from_spec(spec)
spec.loader.exec_module(find_libclang)

ELF64 = b"\x7fELF\x02\x01\x01" + bytes(57)
ELF32 = b"\x7fELF\x01\x01\x01" + bytes(57)


def library(root: pathlib.Path, relative: str, header: bytes = ELF64) -> pathlib.Path:
    path = root / relative
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(header)
    return path


def found(root: pathlib.Path, environ: dict[str, str] | None = None):
    return find_libclang.find_libclang(str(root), environ or {})[0]


def test_libclang_cpp_alone_is_not_libclang(tmp_path):
    library(tmp_path, "usr/lib/x86_64-linux-gnu/libclang-cpp.so.14")
    library(tmp_path, "usr/lib/llvm-14/lib/libclang-cpp.so.14")
    assert found(tmp_path) is None


@pytest.mark.parametrize(
    "relative",
    [
        "usr/lib/llvm-14/lib/libclang-14.0.6.so",  # Debian's libclang1-14
        "usr/lib/x86_64-linux-gnu/libclang-14.so.1",
        "usr/lib/libclang.so",
        "usr/local/llvm-17/lib/libclang.so.17",
    ],
)
def test_libclang_is_found_where_clang_sys_looks(tmp_path, relative):
    library(tmp_path, "usr/lib/x86_64-linux-gnu/libclang-cpp.so.14")
    assert found(tmp_path) is None
    library(tmp_path, relative)
    assert found(tmp_path) == tmp_path / relative


def test_only_64_bit_elf_files_count(tmp_path):
    library(tmp_path, "usr/lib/libclang.so", ELF32)
    library(tmp_path, "usr/lib/x86_64-linux-gnu/libclang.so.1", b"INPUT(-lclang)\n")  # a linker script
    assert found(tmp_path) is None


def test_directories_outside_the_search_do_not_count(tmp_path):
    library(tmp_path, "opt/clang/lib/libclang.so")
    assert found(tmp_path) is None
    lib = tmp_path / "opt/clang/lib"
    assert found(tmp_path, {"LD_LIBRARY_PATH": str(lib)}) == lib / "libclang.so"


def test_libclang_path_is_the_only_place_searched_when_set(tmp_path):
    library(tmp_path, "usr/lib/libclang.so")
    elsewhere = tmp_path / "empty"
    elsewhere.mkdir()
    assert found(tmp_path, {"LIBCLANG_PATH": str(elsewhere)}) is None
    chosen = library(tmp_path, "custom/libclang-15.so")
    assert found(tmp_path, {"LIBCLANG_PATH": str(chosen)}) == chosen
    assert found(tmp_path, {"LIBCLANG_PATH": str(chosen.parent)}) == chosen


def test_command_line_exit_codes(tmp_path):
    library(tmp_path, "usr/lib/x86_64-linux-gnu/libclang-cpp.so.14")
    missing = subprocess.run(
        [sys.executable, str(SCRIPT), "--root", str(tmp_path)],
        capture_output=True,
        text=True,
        env={"PATH": "/usr/bin:/bin"},
    )
    assert missing.returncode == 1 and "libclang not found" in missing.stderr
    lib = library(tmp_path, "usr/lib/llvm-14/lib/libclang-14.0.6.so")
    present = subprocess.run(
        [sys.executable, str(SCRIPT), "--root", str(tmp_path)],
        capture_output=True,
        text=True,
        env={"PATH": "/usr/bin:/bin"},
    )
    assert present.returncode == 0 and present.stdout.strip() == str(lib)
