"""The macOS binaries of the FMUs, as far as a Linux machine can check them (none loads Mach-O).

- FMPy accepts the FMUs for macOS: `supported_platforms` lists darwin64, and FMPy's own loader
  code, given the values it computes on a Mac (FMI 2.0: binaries/darwin64 on both kinds of
  Mac; FMI 3.0: binaries/<arch>-darwin), asks for a library that is in the archive and holds
  that Mac's architecture.
- The static checks of scripts/check_macos.py (run on dist/ by scripts/test) find what they
  are meant to find: each check is shown failing on a library altered to break it.

- On a Mac only (skipped elsewhere; never run by the team, which has no Mac): FMPy simulates
  every FMU, and the paper's closed loop through tests/platforms/cosim_driver.c equals the
  committed Linux references (tests/reference/) bit for bit, on the FMUs of MACOS_FMUS (a
  folder of FMUs built on Linux, as CI's dist/) or else on those the fixture builds natively.

The Linux checks are skipped when the FMUs are built for the host only (FMU_PACK_PLATFORMS=host).
"""

from __future__ import annotations

import importlib.util
import os
import pathlib
import re
import struct
import subprocess
import sys
import zipfile

import fmpy
import fmpy.fmi1
import fmpy.fmi2
import fmpy.fmi3
import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
HOST_ONLY = os.environ.get("FMU_PACK_PLATFORMS", "").strip() == "host"
ON_MAC = sys.platform == "darwin"
cross_built = pytest.mark.skipif(
    HOST_ONLY or ON_MAC, reason="checks of the cross-built FMUs (not FMU_PACK_PLATFORMS=host, not on a Mac)"
)
on_a_mac = pytest.mark.skipif(not ON_MAC, reason="loads the macOS libraries: on a Mac only")

spec = importlib.util.spec_from_file_location("check_macos", REPO / "scripts" / "check_macos.py")
assert spec is not None and spec.loader is not None
check_macos = importlib.util.module_from_spec(spec)
sys.modules["check_macos"] = check_macos
spec.loader.exec_module(check_macos)


def fmu_path(dist: pathlib.Path, name: str, fmi: int) -> pathlib.Path:
    return dist / f"{name}.fmu" if fmi == 2 else dist / "fmi3" / f"{name}.fmu"


@cross_built
@pytest.mark.parametrize("fmi", [2, 3])
def test_fmpy_lists_darwin64(dist, fmu_names, fmi):
    for name in fmu_names:
        assert "darwin64" in fmpy.supported_platforms(str(fmu_path(dist, name, fmi))), name


class Asked(Exception):
    """Raised by the stand-in for ctypes' loader: the path FMPy asked for."""


@cross_built
@pytest.mark.parametrize("fmi, arch", [(2, "x86_64"), (2, "arm64"), (3, "x86_64"), (3, "arm64")])
def test_fmpy_on_a_mac_asks_for_a_library_of_that_mac(dist, fmu_names, fmi, arch, tmp_path, monkeypatch):
    """FMPy 0.3.32 computes, on a Mac, platform 'darwin64' (either kind), platform_tuple
    '<x86_64|aarch64>-darwin' and the suffix '.dylib'; with those values its loader
    (fmpy.fmi1._FMU, for FMI 2.0 and 3.0) must ask for a Mach-O of the Mac's architecture."""
    asked: list[str] = []

    class Loader:
        @staticmethod
        def LoadLibrary(path):  # noqa: N802 (ctypes' name)
            asked.append(path)
            raise Asked(path)

    tuple_arch = {"x86_64": "x86_64", "arm64": "aarch64"}[arch]
    monkeypatch.setattr(fmpy.fmi1, "platform", "darwin64")
    monkeypatch.setattr(fmpy.fmi1, "sharedLibraryExtension", ".dylib")
    monkeypatch.setattr(fmpy.fmi3, "platform_tuple", f"{tuple_arch}-darwin")
    monkeypatch.setattr(fmpy.fmi3, "sharedLibraryExtension", ".dylib")
    monkeypatch.setattr(fmpy.fmi1, "cdll", Loader)
    for name in fmu_names:
        path = fmu_path(dist, name, fmi)
        description = fmpy.read_model_description(str(path), validate=True)
        unzipped = tmp_path / f"{name}-{fmi}"
        with zipfile.ZipFile(path) as z:
            z.extractall(unzipped)
        slave = fmpy.fmi2.FMU2Slave if fmi == 2 else fmpy.fmi3.FMU3Slave
        identifier = description.coSimulation.modelIdentifier
        with pytest.raises(Exception, match="Failed to load shared library"):
            slave(guid=description.guid, unzipDirectory=str(unzipped), modelIdentifier=identifier)
        (library,) = asked[-1:]
        assert arch in check_macos.slices(pathlib.Path(library).read_bytes()), (name, library)


@pytest.fixture(scope="module")
def arm64_library(dist) -> bytes:
    """The arm64 library of the first FMI 3.0 FMU."""
    fmu = sorted((dist / "fmi3").glob("*.fmu"))[0]
    with zipfile.ZipFile(fmu) as z:
        name = next(n for n in z.namelist() if n.startswith("binaries/aarch64-darwin/"))
        return z.read(name)


@cross_built
def test_signature_check_recomputes_every_page(arm64_library):
    info = check_macos.load_commands(arm64_library)
    assert check_macos.signature_problems(arm64_library, info["signature"]) == []
    offset, _ = info["signature"]
    for at in (5, offset // 2, offset - 1):  # the header, a middle page, the last signed byte
        changed = bytearray(arm64_library)
        changed[at] ^= 0x01
        problems = check_macos.signature_problems(bytes(changed), info["signature"])
        assert problems == [f"page {at // 4096} (bytes {at // 4096 * 4096}..): hash differs"], at
    assert check_macos.signature_problems(arm64_library, None) == ["no LC_CODE_SIGNATURE"]


def build_version_offset(macho: bytes) -> int:
    """Where minos sits in LC_BUILD_VERSION."""
    ncmds = struct.unpack_from("<I", macho, 16)[0]
    at = 32
    for _ in range(ncmds):
        cmd, size = struct.unpack_from("<2I", macho, at)
        if cmd == check_macos.LC_BUILD_VERSION:
            return at + 12
        at += size
    raise AssertionError("no LC_BUILD_VERSION")


@cross_built
def test_library_checks_fail_on_altered_libraries(arm64_library, dist, tmp_path):
    sdk = REPO / "target" / "cross" / "macos-sdk" / "usr" / "lib" / "libSystem.tbd"
    provided = check_macos.libsystem_exports(sdk)["arm64"]
    exports = {n.removeprefix("_") for n in check_macos.export_trie(write(tmp_path, arm64_library))}
    assert check_macos.check_library(arm64_library, exports, provided, tmp_path) == []
    # An export the Linux library lacks, or one it has more.
    (problem,) = check_macos.check_library(arm64_library, exports - {"fmi2DoStep"}, provided, tmp_path)[:1]
    assert problem.startswith("exports differ from Linux: extra ['fmi2DoStep']")
    # An undefined symbol that libSystem does not provide.
    used = check_macos.nm(write(tmp_path, arm64_library), "--undefined-only")
    missing = sorted(used)[0]
    problems = check_macos.check_library(arm64_library, exports, provided - {missing}, tmp_path)
    assert problems == [f"undefined symbols that libSystem does not export: ['{missing}']"]
    # minos 12.0 (the signature then fails too: the header's page changed).
    changed = bytearray(arm64_library)
    struct.pack_into("<I", changed, build_version_offset(arm64_library), 12 << 16)
    problems = check_macos.check_library(bytes(changed), exports, provided, tmp_path)
    assert problems == ["platform 1 minos (12, 0), not macOS (11, 0)", "signature: page 0 (bytes 0..): hash differs"]


def write(tmp_path: pathlib.Path, data: bytes) -> pathlib.Path:
    path = tmp_path / "library.dylib"
    path.write_bytes(data)
    return path


@cross_built
def test_libsystem_stub_is_patched_for_arm64():
    """ld64.lld reads the stub only once the arm64e.x1 targets are gone and arm64 is named."""
    text = (REPO / "target" / "cross" / "macos-sdk" / "usr" / "lib" / "libSystem.tbd").read_text()
    assert ".x1-" not in text
    exports = check_macos.libsystem_exports(REPO / "target" / "cross" / "macos-sdk" / "usr" / "lib" / "libSystem.tbd")
    assert {"_malloc", "_pthread_key_create", "_write"} <= exports["arm64"]
    assert {"_malloc", "_pthread_key_create", "_write"} <= exports["x86_64"]


@pytest.fixture(scope="module")
def mac_fmus(request) -> pathlib.Path:
    """The FMUs a Mac tests: MACOS_FMUS (built on Linux) if set, else the fixture's own."""
    if os.environ.get("MACOS_FMUS"):
        return pathlib.Path(os.environ["MACOS_FMUS"]).resolve()
    return request.getfixturevalue("dist")


@on_a_mac
@pytest.mark.parametrize("fmi", [2, 3])
def test_fmpy_simulates_every_fmu_on_this_mac(mac_fmus, fmu_names, fmi):
    import numpy as np

    for name in fmu_names:
        result = fmpy.simulate_fmu(str(fmu_path(mac_fmus, name, fmi)), stop_time=1.0, output_interval=0.01)
        assert len(result) >= 100, name
        for column in result.dtype.names[1:]:
            assert np.all(np.isfinite(result[column].astype(float))), (name, column)


@on_a_mac
@pytest.mark.parametrize("controller", ["Foftsmc", "Ftsmc", "Pid"])
@pytest.mark.parametrize("fmi", [2, 3])
def test_closed_loop_on_this_mac_equals_the_linux_reference(mac_fmus, controller, fmi, tmp_path, monkeypatch):
    import platform as host

    import test_platforms

    folder = "darwin64" if fmi == 2 else {"arm64": "aarch64", "x86_64": "x86_64"}[host.machine()] + "-darwin"
    monkeypatch.setitem(test_platforms.PLATFORMS, folder, (fmi, ".dylib", "cc", []))
    driver = tmp_path / "cosim_driver"
    subprocess.run(["cc", "-std=c11", "-O2", "-Wall", "-o", str(driver), str(test_platforms.DRIVER_SOURCE)], check=True)
    out = test_platforms.run_loop(folder, mac_fmus, tmp_path, {folder: driver}, controller)
    test_platforms.rows_equal_reference(out, test_platforms.plant_output_names(mac_fmus), controller)


def test_the_mac_command_pins_what_the_project_pins():
    """docs/platforms.md's command for a Mac installs the pinned versions of requirements.txt,
    names crates and test targets that exist, and runs this file."""
    from helpers.docs import marked_block

    command = marked_block("docs/platforms.md", "mac")
    pins = set((REPO / "requirements.txt").read_text().split())
    for pin in re.findall(r"\b[\w.-]+==[\w.]+", command):
        assert pin in pins, f"{pin} is not what requirements.txt pins"
    for package in re.findall(r"-p (\S+)", command):
        for target in re.findall(r"--test (\S+)", command):
            assert (REPO / package / "tests" / f"{target}.rs").is_file(), (package, target)
    assert "tests/python/test_macos.py" in command and "MACOS_FMUS=" in command
