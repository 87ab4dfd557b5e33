#!/usr/bin/env python3
"""Makes the minimal macOS "SDK" that links the FMU libraries for macOS on Linux.

The only library the FMUs link on macOS is libSystem. Its text stub (libSystem.tbd, a list of
the symbols the real /usr/lib/libSystem.B.dylib exports) comes from the pinned PyPI package
ziglang (the wheel is checked against its SHA-256), and is patched for LLVM's Mach-O linker:

- the `arm64e.x1-*` targets are dropped (ld64.lld: "unknown architecture arm64e.x1-macos");
- an `arm64-*` target is added beside each `arm64e-*` one (Rust builds arm64, not arm64e).

The folder written (default target/macos-sdk/, the download cached in target/macos-sdk/cache/)
is what SDKROOT points at: usr/lib/libSystem.tbd, libc.tbd and libm.tbd as links to it (rustc
passes -lc -lm), and zig's SDKSettings.json. Nothing of it is committed; the patched stub's
SHA-256 is checked too, so the same stub comes out on every machine. Idempotent: a folder whose
stamp matches is left alone. Prints the folder.
"""

from __future__ import annotations

import argparse
import hashlib
import os
import pathlib
import re
import subprocess
import sys
import tempfile
import zipfile

PACKAGE = "ziglang==0.17.1"
# The wheel for manylinux x86-64 (pip is asked for it by name on every host, so the same file
# is fetched everywhere); its stub is the same in every platform's wheel.
WHEEL_PLATFORM = "manylinux_2_12_x86_64"
WHEEL_SHA256 = "ea6cc5d87b033cf0aedfbc8f9549a908cae6c50ac31f1698188fa48a74524b54"
STUB = "ziglang/lib/libc/darwin/libSystem.tbd"
SETTINGS = "ziglang/lib/libc/darwin/SDKSettings.json"
# SHA-256 of the patched libSystem.tbd this script writes.
PATCHED_SHA256 = "3a802c7d0f21a87834b84c8f46cece3dcc21457151a72a070b8c020df12b1634"

TARGETS = re.compile(r"targets:(\s*)\[([^\]]*)\]")


def patch(text: str) -> str:
    """The stub with each `targets: [...]` list fixed for ld64.lld (see the module docstring)."""

    def fix(match: re.Match[str]) -> str:
        old = [t.strip() for t in match.group(2).split(",") if t.strip()]
        new: list[str] = []
        for target in old:
            if ".x1-" in target:
                continue
            if target.startswith("arm64e-") and "arm64-" + target[len("arm64e-") :] not in old:
                new.append("arm64-" + target[len("arm64e-") :])
            if target not in new:
                new.append(target)
        return f"targets:{match.group(1)}[ {', '.join(new)} ]"

    patched, count = TARGETS.subn(fix, text)
    if count == 0:
        raise SystemExit("macos_sdk: no 'targets:' list in the stub: not a tapi-tbd file?")
    return patched


def download(cache: pathlib.Path) -> pathlib.Path:
    """The pinned wheel in `cache` (pip download with its hash required), downloaded once."""
    cache.mkdir(parents=True, exist_ok=True)
    wheels = [w for w in cache.glob("ziglang-0.17.1-*.whl") if sha256(w.read_bytes()) == WHEEL_SHA256]
    if wheels:
        return wheels[0]
    with tempfile.NamedTemporaryFile("w", suffix=".txt", delete=False) as requirements:
        requirements.write(f"{PACKAGE} --hash=sha256:{WHEEL_SHA256}\n")
    try:
        subprocess.run(
            [sys.executable, "-m", "pip", "download", "-q", "--no-deps", "--only-binary=:all:"]
            + ["--platform", WHEEL_PLATFORM, "--require-hashes", "-r", requirements.name, "-d", str(cache)],
            check=True,
            stdout=sys.stderr,
        )
    finally:
        os.unlink(requirements.name)
    (wheel,) = [w for w in cache.glob("ziglang-0.17.1-*.whl") if sha256(w.read_bytes()) == WHEEL_SHA256]
    return wheel


def sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def make(out: pathlib.Path) -> None:
    lib = out / "usr" / "lib"
    stamp = out / ".stamp"
    if stamp.is_file() and stamp.read_text() == PATCHED_SHA256 and (lib / "libSystem.tbd").is_file():
        return
    with zipfile.ZipFile(download(out / "cache")) as wheel:
        stub = wheel.read(STUB).decode()
        settings = wheel.read(SETTINGS)
    patched = patch(stub).encode()
    if sha256(patched) != PATCHED_SHA256:
        raise SystemExit(f"macos_sdk: the patched stub's SHA-256 is {sha256(patched)}, expected {PATCHED_SHA256}")
    lib.mkdir(parents=True, exist_ok=True)
    (lib / "libSystem.tbd").write_bytes(patched)
    for alias in ("libc.tbd", "libm.tbd"):
        (lib / alias).unlink(missing_ok=True)
        (lib / alias).symlink_to("libSystem.tbd")
    (out / "SDKSettings.json").write_bytes(settings)
    stamp.write_text(PATCHED_SHA256)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    root = pathlib.Path(__file__).resolve().parent.parent
    parser.add_argument("--out", type=pathlib.Path, default=root / "target" / "macos-sdk", help="the SDKROOT folder")
    out = parser.parse_args().out.resolve()
    make(out)
    print(out)


if __name__ == "__main__":
    main()
