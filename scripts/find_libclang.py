#!/usr/bin/env python3
"""Finds the libclang shared library exactly as bindgen's loader (clang-sys 1.9, `runtime`) does.

`scripts/setup` installs libclang-dev when this finds nothing. A loose test such as
`ls /usr/lib/x86_64-linux-gnu/libclang*.so*` is wrong: it matches `libclang-cpp.so.14` (the C++
library of package libclang-cpp14), which clang-sys skips, so the build then fails with
"couldn't find any valid shared libraries matching ...".

The search, from clang-sys's build/common.rs and build/dynamic.rs (Linux, 64-bit):
  1. if LIBCLANG_PATH is set: only that file or directory;
  2. otherwise `llvm-config --prefix`/{bin,lib,lib64}, every directory of LD_LIBRARY_PATH and
     LIBRARY_PATH, then the globs /usr/local/llvm*/lib*, /usr/local/lib*/*/*, /usr/local/lib*/*,
     /usr/local/lib*, /usr/lib*/*/*, /usr/lib*/*, /usr/lib*;
  3. file names libclang.so, libclang-*.so, libclang.so.*, libclang-*.so.*, except names that
     contain "-cpp." (libclang-cpp);
  4. a candidate is valid when it is a 64-bit ELF file.

Prints the first valid library and exits 0, or prints what it searched and exits 1.
`--root DIR` prefixes every system directory with DIR (the tests use fake library folders).
"""

from __future__ import annotations

import argparse
import fnmatch
import glob
import os
import pathlib
import shutil
import subprocess
import sys

FILE_PATTERNS = ("libclang.so", "libclang-*.so", "libclang.so.*", "libclang-*.so.*")
SYSTEM_DIRECTORY_GLOBS = (
    "/usr/local/llvm*/lib*",
    "/usr/local/lib*/*/*",
    "/usr/local/lib*/*",
    "/usr/local/lib*",
    "/usr/lib*/*/*",
    "/usr/lib*/*",
    "/usr/lib*",
)
ELF_MAGIC = b"\x7fELF"
ELF_CLASS_64 = 2


def is_libclang_name(filename: str) -> bool:
    return any(fnmatch.fnmatchcase(filename, p) for p in FILE_PATTERNS) and "-cpp." not in filename


def is_64bit_elf(path: pathlib.Path) -> bool:
    try:
        with open(path, "rb") as f:
            header = f.read(5)
    except OSError:
        return False
    return len(header) == 5 and header[:4] == ELF_MAGIC and header[4] == ELF_CLASS_64


def candidates_in(directory: pathlib.Path) -> list[pathlib.Path]:
    try:
        names = sorted(os.listdir(directory))
    except OSError:
        return []
    return [directory / n for n in names if is_libclang_name(n) and (directory / n).is_file()]


def search_directories(root: str, environ: dict[str, str]) -> list[pathlib.Path]:
    """The directories clang-sys searches, in its order (LIBCLANG_PATH handled by the caller)."""
    directories: list[pathlib.Path] = []
    llvm_config = shutil.which("llvm-config", path=environ.get("PATH"))
    if llvm_config and not root:
        out = subprocess.run([llvm_config, "--prefix"], capture_output=True, text=True)
        if out.returncode == 0 and out.stdout.strip():
            prefix = pathlib.Path(out.stdout.splitlines()[0])
            directories += [prefix / "bin", prefix / "lib", prefix / "lib64"]
    for variable in ("LD_LIBRARY_PATH", "LIBRARY_PATH"):
        directories += [pathlib.Path(d) for d in environ.get(variable, "").split(os.pathsep) if d]
    for pattern in SYSTEM_DIRECTORY_GLOBS:
        directories += [pathlib.Path(d) for d in sorted(glob.glob(root + pattern)) if os.path.isdir(d)]
    return directories


def find_libclang(root: str = "", environ: dict[str, str] | None = None) -> tuple[pathlib.Path | None, list[str]]:
    """Returns (the library bindgen would load, or None; the places searched)."""
    environ = dict(os.environ if environ is None else environ)
    explicit = environ.get("LIBCLANG_PATH")
    if explicit:
        path = pathlib.Path(explicit)
        found = [path] if path.is_file() and is_libclang_name(path.name) else candidates_in(path)
        valid = [p for p in found if is_64bit_elf(p)]
        return (valid[0] if valid else None), [f"LIBCLANG_PATH={explicit}"]
    searched = search_directories(root, environ)
    for directory in searched:
        for candidate in candidates_in(directory):
            if is_64bit_elf(candidate):
                return candidate, [str(d) for d in searched]
    return None, [str(d) for d in searched]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--root", default="", help="prefix for the system directories (tests)")
    args = parser.parse_args(argv)
    library, searched = find_libclang(args.root.rstrip("/"))
    if library is None:
        print(
            f"libclang not found (searched {len(searched)} directories for "
            f"{', '.join(FILE_PATTERNS)}, excluding libclang-cpp)",
            file=sys.stderr,
        )
        return 1
    print(library)
    return 0


if __name__ == "__main__":
    sys.exit(main())
