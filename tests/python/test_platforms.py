"""Every platform the FMUs ship computes the same bits.

The FMUs in dist/ carry binaries/linux64 and binaries/win64 (FMI 2.0), and x86_64-linux,
x86_64-windows and aarch64-linux (FMI 3.0). A small C driver (tests/platforms/cosim_driver.c),
compiled for each platform, runs the paper's 40 s closed loop (plant + controller, 1 ms,
Gauss-Seidel) on the binaries unpacked from the FMUs: natively on x86-64 Linux, under Wine for
Windows and under qemu-aarch64 for aarch64 Linux. Every plant output at every step must be
equal bit for bit (a hash over all of them, and the rows every 50 ms), and an FMU state
serialized on one platform must continue bit for bit on another.

The tests fail when a platform's binary is missing, unless the FMUs were built for the host
only (FMU_PACK_PLATFORMS=host), where they are skipped.
"""

from __future__ import annotations

import functools
import os
import pathlib
import shutil
import struct
import subprocess
import zipfile

import fmpy
import pytest
from fmpy import read_model_description

REPO = pathlib.Path(__file__).resolve().parents[2]
DRIVER_SOURCE = REPO / "tests" / "platforms" / "cosim_driver.c"
WINE_RUN = REPO / "scripts" / "wine-run"
CONTROLLERS = ("Foftsmc", "Ftsmc", "Pid")

# platform folder -> (FMI version, library suffix, C compiler, how to run an executable)
PLATFORMS = {
    "linux64": (2, ".so", "gcc", []),
    "win64": (2, ".dll", "x86_64-w64-mingw32-gcc", [str(WINE_RUN)]),
    "x86_64-linux": (3, ".so", "gcc", []),
    "x86_64-windows": (3, ".dll", "x86_64-w64-mingw32-gcc", [str(WINE_RUN)]),
    "aarch64-linux": (3, ".so", "aarch64-linux-gnu-gcc", ["qemu-aarch64", "-L", "/usr/aarch64-linux-gnu"]),
}
HOST = {2: "linux64", 3: "x86_64-linux"}
FOREIGN = [("win64", 2), ("x86_64-windows", 3), ("aarch64-linux", 3)]
HOST_ONLY = os.environ.get("FMU_PACK_PLATFORMS", "").strip() == "host"


def fmu_path(dist: pathlib.Path, name: str, fmi: int) -> pathlib.Path:
    return dist / f"{name}.fmu" if fmi == 2 else dist / "fmi3" / f"{name}.fmu"


def platform_path(platform: str, path: pathlib.Path) -> str:
    """A path as the driver on `platform` sees it (Wine maps / to drive Z:)."""
    return f"Z:{path}" if PLATFORMS[platform][1] == ".dll" else str(path)


@pytest.fixture(scope="session")
def drivers(tmp_path_factory) -> dict[str, pathlib.Path]:
    """The C driver compiled for each platform (one executable per compiler)."""
    out = tmp_path_factory.mktemp("drivers")
    built: dict[str, pathlib.Path] = {}
    for platform, (_, _, compiler, _) in PLATFORMS.items():
        exe = out / (compiler + (".exe" if "mingw" in compiler else ""))
        if not exe.exists():
            libs = [] if "mingw" in compiler else ["-ldl"]
            subprocess.run(
                [compiler, "-std=c11", "-O2", "-Wall", "-Werror", "-o", str(exe), str(DRIVER_SOURCE), *libs], check=True
            )
        built[platform] = exe
    return built


@functools.cache
def unpacked(fmu: pathlib.Path, root: pathlib.Path) -> pathlib.Path:
    target = root / f"{fmu.parent.name}-{fmu.stem}"
    if not target.exists():
        with zipfile.ZipFile(fmu) as z:
            z.extractall(target)
    return target


def binary(folder: pathlib.Path, platform: str, name: str) -> pathlib.Path:
    lib = folder / "binaries" / platform / (name + PLATFORMS[platform][1])
    if not lib.is_file():
        if HOST_ONLY:
            pytest.skip(f"FMUs built for the host only (FMU_PACK_PLATFORMS=host): no {platform} binary")
        raise AssertionError(f"{lib.relative_to(folder.parent)} is missing from the FMU")
    return lib


def run_loop(platform: str, dist, tmp, drivers, controller: str, stop=40.0, save=None, load=None) -> str:
    """Runs the closed loop on `platform`; returns the driver's output (rows and hash)."""
    fmi = PLATFORMS[platform][0]
    units = {}
    for role, name in (("plant", "AerialManipulator"), ("controller", controller)):
        folder = unpacked(fmu_path(dist, name, fmi), tmp)
        md = read_model_description(str(folder / "modelDescription.xml"))
        token = md.guid
        units[role] = (binary(folder, platform, name), token, folder, md)
    plant_md, ctrl_md = units["plant"][3], units["controller"][3]
    p_out = {v.name: v.valueReference for v in plant_md.modelVariables if v.causality == "output"}
    p_in = {v.name: v.valueReference for v in plant_md.modelVariables if v.causality == "input"}
    c_in = {v.name: v.valueReference for v in ctrl_md.modelVariables if v.causality == "input"}
    c_out = {v.name: v.valueReference for v in ctrl_md.modelVariables if v.causality == "output"}
    p2c = [(p_out[n], c_in[n]) for n in c_in if n in p_out]
    c2p = [(c_out[n], p_in[n]) for n in p_in if n in c_out]
    assert len(p2c) >= 18 and len(c2p) == 4, (p2c, c2p)
    lines = [f"fmi {fmi}", "step 0.001", f"stop {stop}", "print_every 50"]
    for role, (lib, token, folder, _) in units.items():
        resources = "file:///" + platform_path(platform, folder / "resources").lstrip("/")
        lines.append(f"{role} {platform_path(platform, lib)} {token} {resources}")
    lines.append(f"plant_to_controller {len(p2c)} " + " ".join(f"{a} {b}" for a, b in p2c))
    lines.append(f"controller_to_plant {len(c2p)} " + " ".join(f"{a} {b}" for a, b in c2p))
    lines.append(f"record {len(p_out)} " + " ".join(str(vr) for vr in p_out.values()))
    if save:
        lines.append(f"save_state {save[0]} {platform_path(platform, save[1])}")
    if load:
        lines.append(f"load_state {platform_path(platform, load)}")
    config = tmp / f"{platform}-{controller}-{os.getpid()}-{len(list(tmp.iterdir()))}.cfg"
    config.write_text("\n".join(lines) + "\n")
    runner = PLATFORMS[platform][3]
    proc = subprocess.run(
        [*runner, str(drivers[platform]), platform_path(platform, config)], capture_output=True, text=True, timeout=600
    )
    assert proc.returncode == 0, f"{platform}: driver failed ({proc.returncode}):\n{proc.stderr[-3000:]}"
    out = proc.stdout
    assert out.count("\nrow ") + out.startswith("row ") >= 1 and "hash " in out, out[-2000:]
    return out


def plant_output_names(dist) -> list[str]:
    md = read_model_description(str(dist / "AerialManipulator.fmu"))
    return [v.name for v in md.modelVariables if v.causality == "output"]


def rows_equal_reference(output: str, names: list[str], controller: str) -> None:
    """The driver's rows equal the committed reference (tests/reference/<controller>.csv, every
    50 ms, exact %.17g values) in every plant output the reference holds."""
    with open(REPO / "tests" / "reference" / f"{controller}.csv") as f:
        header = f.readline().strip().split(",")
        f.readline()  # units
        reference = {round(float(r[0]) * 1000): r for r in (line.strip().split(",") for line in f)}
    checked = 0
    for line in output.splitlines():
        if not line.startswith("row "):
            continue
        _, t, *values = line.split()
        ref = reference[round(float(t) * 1000)]
        for name, hex_bits in zip(names, values):
            if name in header:
                got = struct.unpack(">d", bytes.fromhex(hex_bits))[0]
                want = float(ref[header.index(name)])
                assert got == want, f"{controller} {name} at t = {t} s: {got!r} != reference {want!r}"
                checked += 1
    assert checked >= 800 * 20, checked


def first_difference(a: str, b: str) -> str:
    for la, lb in zip(a.splitlines(), b.splitlines()):
        if la != lb:
            return f"first differing line:\n  {la[:200]}\n  {lb[:200]}"
    return "outputs differ in length"


@pytest.fixture(scope="module")
def work(tmp_path_factory):
    return tmp_path_factory.mktemp("platforms")


@pytest.mark.parametrize("controller", CONTROLLERS)
@pytest.mark.parametrize("platform, fmi", FOREIGN, ids=[p for p, _ in FOREIGN])
def test_closed_loop_bit_identical_to_linux(dist, drivers, work, controller, platform, fmi):
    host = run_loop(HOST[fmi], dist, work, drivers, controller)
    foreign = run_loop(platform, dist, work, drivers, controller)
    assert len(host.splitlines()) == 40_000 // 50 + 2
    rows_equal_reference(host, plant_output_names(dist), controller)
    assert foreign == host, f"{platform} differs from {HOST[fmi]} for {controller}: {first_difference(foreign, host)}"


@pytest.mark.parametrize("fmi", [2, 3])
@pytest.mark.parametrize("direction", ["linux-to-windows", "windows-to-linux"])
def test_state_serialized_on_one_platform_continues_on_another(dist, drivers, work, fmi, direction):
    host, windows = HOST[fmi], {2: "win64", 3: "x86_64-windows"}[fmi]
    saver, loader = (host, windows) if direction == "linux-to-windows" else (windows, host)
    blob = work / f"state-{fmi}-{direction}.bin"
    reference = run_loop(saver, dist, work, drivers, "Foftsmc", stop=20.0, save=(10.0, blob))
    assert blob.stat().st_size > 1000  # the controller's fractional memory is in it
    restored = run_loop(loader, dist, work, drivers, "Foftsmc", stop=20.0, load=blob)
    tail = [line for line in reference.splitlines() if not line.startswith("row ") or float(line.split()[1]) > 10.0]
    assert restored.splitlines() == tail, first_difference("\n".join(restored.splitlines()), "\n".join(tail))


def test_corrupted_state_is_rejected_on_windows(dist, drivers, work):
    blob = work / "state-corrupt.bin"
    run_loop("x86_64-linux", dist, work, drivers, "Foftsmc", stop=2.0, save=(1.0, blob))
    data = bytearray(blob.read_bytes())
    data[-10] ^= 0xFF  # inside the controller's serialized state
    bad = work / "state-corrupt-flipped.bin"
    bad.write_bytes(bytes(data))
    with pytest.raises(AssertionError, match="DeserializeFMUState returned status 3"):
        run_loop("x86_64-windows", dist, work, drivers, "Foftsmc", stop=2.0, load=bad)


@pytest.mark.parametrize("fmi", [2, 3])
def test_every_fmu_carries_every_platform(dist, fmu_names, fmi):
    expected = ["linux64", "win64"] if fmi == 2 else ["x86_64-linux", "x86_64-windows", "aarch64-linux"]
    # The macOS libraries (checked statically: scripts/check_macos.py, test_macos.py).
    darwin = ["darwin64"] if fmi == 2 else ["x86_64-darwin", "aarch64-darwin"]
    if HOST_ONLY:
        pytest.skip("FMUs built for the host only (FMU_PACK_PLATFORMS=host)")
    for name in fmu_names:
        with zipfile.ZipFile(fmu_path(dist, name, fmi)) as z:
            binaries = sorted(n for n in z.namelist() if n.startswith("binaries/"))
        want = [f"binaries/{p}/{name}{PLATFORMS[p][1]}" for p in expected]
        want += [f"binaries/{p}/{name}.dylib" for p in darwin]
        assert binaries == sorted(want), name
        platforms = {"linux64", "win64", "darwin64"}
        assert set(fmpy.supported_platforms(str(fmu_path(dist, name, fmi)))) >= platforms, name


def test_tools_present():
    """The cross-platform tests need the toolchains scripts/setup installs."""
    if HOST_ONLY:
        pytest.skip("FMUs built for the host only (FMU_PACK_PLATFORMS=host)")
    for tool in ("gcc", "x86_64-w64-mingw32-gcc", "aarch64-linux-gnu-gcc", "wine", "qemu-aarch64"):
        assert shutil.which(tool), f"{tool} not found: run scripts/setup"


def pe_exports(dll: pathlib.Path) -> set[str]:
    """The names in a PE file's export table (objdump -p)."""
    out = subprocess.run(["x86_64-w64-mingw32-objdump", "-p", str(dll)], capture_output=True, text=True, check=True)
    names, in_table = set(), False
    for line in out.stdout.splitlines():
        if line.startswith("[Ordinal/Name Pointer] Table"):
            in_table = True
        elif in_table and line.strip().startswith("["):
            names.add(line.split()[-1])
        elif in_table and not line.strip():
            break
    return names


def pe_imports(dll: pathlib.Path) -> set[str]:
    out = subprocess.run(["x86_64-w64-mingw32-objdump", "-p", str(dll)], capture_output=True, text=True, check=True)
    return {line.split(":", 1)[1].strip().lower() for line in out.stdout.splitlines() if "DLL Name:" in line}


def elf_exports(so: pathlib.Path) -> set[str]:
    out = subprocess.run(["nm", "-D", "--defined-only", str(so)], capture_output=True, text=True, check=True)
    return {p[2].split("@")[0] for p in (line.split() for line in out.stdout.splitlines()) if p[1] not in ("w", "U")}


# Windows system DLLs a Windows 10 machine has; nothing else may be imported (no mingw runtime
# DLL that a user would have to install).
SYSTEM_DLLS = {
    "kernel32.dll",
    "ntdll.dll",
    "userenv.dll",
    "ws2_32.dll",
    "bcryptprimitives.dll",
    "advapi32.dll",
    "msvcrt.dll",
    "api-ms-win-core-synch-l1-2-0.dll",
    "bcrypt.dll",
    "shell32.dll",
    "ole32.dll",
}


@pytest.mark.parametrize("fmi", [2, 3])
def test_windows_binaries_export_what_linux_exports_and_import_only_system_dlls(dist, fmu_names, work, fmi):
    host, windows = HOST[fmi], {2: "win64", 3: "x86_64-windows"}[fmi]
    for name in fmu_names:
        folder = unpacked(fmu_path(dist, name, fmi), work)
        so, dll = binary(folder, host, name), binary(folder, windows, name)
        assert pe_exports(dll) == elf_exports(so), name
        assert pe_imports(dll) <= SYSTEM_DLLS, f"{name}: imports {sorted(pe_imports(dll) - SYSTEM_DLLS)}"
