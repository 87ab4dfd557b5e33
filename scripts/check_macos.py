#!/usr/bin/env python3
"""Static checks of the macOS libraries in the FMUs of dist/ (nothing here can load Mach-O).

For every FMU, FMI 2.0 binaries/darwin64/<id>.dylib (universal: x86-64 and arm64) and FMI 3.0
binaries/x86_64-darwin/ and aarch64-darwin/<id>.dylib (thin), each architecture's library:
- is a Mach-O dylib (MH_DYLIB) of that architecture; the universal file's slices are the
  FMI 3.0 files byte for byte, and the file is what `llvm-lipo -create` makes of them;
- exports exactly what the FMU's Linux library exports (symbol table and export trie);
- links /usr/lib/libSystem.B.dylib and nothing else, and every undefined symbol is one that
  libSystem exports for that architecture (the stub scripts/macos_sdk.py makes);
- has minos 11.0 (LC_BUILD_VERSION, platform macOS) and an install name under @rpath;
- on arm64, carries a valid ad-hoc signature: every page hash of the CodeDirectory recomputed
  (SHA-256 of each 4 KiB page up to the signature) and equal; x86-64 needs none and has none.

The Mach-O structures are parsed here; symbols come from llvm-nm-22 and llvm-objdump-22
(Debian's llvm-22), the load commands are also read by llvm-otool-22 and compared.
Usage: check_macos.py [--dist DIR] [--sdk DIR]; exit 1 listing every failure.
"""

from __future__ import annotations

import argparse
import hashlib
import pathlib
import shutil
import struct
import subprocess
import sys
import tempfile
import zipfile

import yaml

ROOT = pathlib.Path(__file__).resolve().parent.parent
CPU = {0x0100_0007: "x86_64", 0x0100_000C: "arm64"}
# FMI 3.0 folder of each architecture; FMI 2.0's darwin64 holds both.
FMI3_FOLDERS = {"x86_64-darwin": "x86_64", "aarch64-darwin": "arm64"}
LINUX = {2: "linux64", 3: "x86_64-linux"}
MH_MAGIC_64, FAT_MAGIC, MH_DYLIB = 0xFEEDFACF, 0xCAFEBABE, 6
LC_ID_DYLIB, LC_CODE_SIGNATURE, LC_BUILD_VERSION, LC_VERSION_MIN_MACOSX = 0xD, 0x1D, 0x32, 0x24
# Every load command that makes dyld load another library.
LOAD_DYLIB = {0xC: "LC_LOAD_DYLIB", 0x80000018: "LC_LOAD_WEAK_DYLIB", 0x8000001F: "LC_REEXPORT_DYLIB"}
LOAD_DYLIB |= {0x20: "LC_LAZY_LOAD_DYLIB", 0x80000023: "LC_LOAD_UPWARD_DYLIB"}
CS_SUPERBLOB, CS_CODEDIRECTORY, CS_ADHOC, CS_HASHTYPE_SHA256 = 0xFADE0CC0, 0xFADE0C02, 0x2, 2
LIBSYSTEM = "/usr/lib/libSystem.B.dylib"
MINOS = (11, 0)


def tool(name: str) -> str:
    """LLVM tool `name`: Debian's versioned one, else an unversioned one on the PATH."""
    for candidate in (f"{name}-22", name):
        if shutil.which(candidate):
            return candidate
    raise SystemExit(f"check_macos: {name}-22 not found (Debian package llvm-22; scripts/setup installs it)")


def slices(data: bytes) -> dict[str, bytes]:
    """The thin Mach-O files in `data` (a universal file or one thin file), by architecture."""
    if struct.unpack_from(">I", data)[0] == FAT_MAGIC:
        (count,) = struct.unpack_from(">I", data, 4)
        out = {}
        for i in range(count):
            cputype, _, offset, size, _ = struct.unpack_from(">5I", data, 8 + 20 * i)
            out[CPU.get(cputype, hex(cputype))] = data[offset : offset + size]
        return out
    magic, cputype = struct.unpack_from("<2I", data)
    if magic != MH_MAGIC_64:
        raise ValueError("not a Mach-O file")
    return {CPU.get(cputype, hex(cputype)): data}


def c_string(data: bytes, at: int) -> str:
    return data[at : data.index(b"\0", at)].decode()


def load_commands(macho: bytes) -> dict:
    """What the checks need from a thin 64-bit Mach-O's header and load commands."""
    magic, cputype, _, filetype, ncmds, _, _, _ = struct.unpack_from("<8I", macho)
    if magic != MH_MAGIC_64:
        raise ValueError("not a thin 64-bit Mach-O file")
    info: dict = {"arch": CPU.get(cputype, hex(cputype)), "filetype": filetype, "dylibs": [], "id": None}
    info |= {"minos": None, "platform": None, "signature": None}
    at = 32
    for _ in range(ncmds):
        cmd, size = struct.unpack_from("<2I", macho, at)
        if cmd == LC_ID_DYLIB:
            info["id"] = c_string(macho, at + struct.unpack_from("<I", macho, at + 8)[0])
        elif cmd in LOAD_DYLIB:
            name = c_string(macho, at + struct.unpack_from("<I", macho, at + 8)[0])
            info["dylibs"].append(f"{LOAD_DYLIB[cmd]} {name}")
        elif cmd == LC_BUILD_VERSION:
            info["platform"], minos = struct.unpack_from("<2I", macho, at + 8)
            info["minos"] = (minos >> 16, (minos >> 8) & 0xFF)
        elif cmd == LC_VERSION_MIN_MACOSX:
            minos = struct.unpack_from("<I", macho, at + 8)[0]
            info["platform"], info["minos"] = 1, (minos >> 16, (minos >> 8) & 0xFF)
        elif cmd == LC_CODE_SIGNATURE:
            info["signature"] = struct.unpack_from("<2I", macho, at + 8)
        at += size
    return info


def signature_problems(macho: bytes, signature: tuple[int, int] | None) -> list[str]:
    """Why the ad-hoc code signature of `macho` is not valid (empty: valid). Recomputes the
    SHA-256 of every page and of every special slot whose blob is present."""
    if signature is None:
        return ["no LC_CODE_SIGNATURE"]
    offset, size = signature
    blob = macho[offset : offset + size]
    magic, _, count = struct.unpack_from(">3I", blob)
    if magic != CS_SUPERBLOB:
        return [f"signature magic {magic:#x}, not a SuperBlob"]
    blobs = dict(struct.unpack_from(">2I", blob, 12 + 8 * i) for i in range(count))
    if 0 not in blobs:
        return ["no CodeDirectory"]
    cd = blob[blobs[0] :]
    magic, length, _, flags, hash_offset, _, n_special, n_code, code_limit = struct.unpack_from(">9I", cd)
    hash_size, hash_type, _, page_log = struct.unpack_from(">4B", cd, 36)
    problems = []
    if magic != CS_CODEDIRECTORY:
        return [f"CodeDirectory magic {magic:#x}"]
    if not flags & CS_ADHOC:
        problems.append(f"CodeDirectory flags {flags:#x}: not ad-hoc")
    if (hash_type, hash_size) != (CS_HASHTYPE_SHA256, 32):
        return problems + [f"hash type {hash_type} of {hash_size} bytes, not SHA-256"]
    if code_limit != offset:
        problems.append(f"code limit {code_limit} is not the signature's offset {offset}")
    page = 1 << page_log if page_log else code_limit
    if n_code != -(-code_limit // page):
        problems.append(f"{n_code} code slots for {code_limit} bytes in pages of {page}")
    for i in range(n_code):
        want = cd[hash_offset + 32 * i : hash_offset + 32 * (i + 1)]
        got = hashlib.sha256(macho[i * page : min((i + 1) * page, code_limit)]).digest()
        if got != want:
            problems.append(f"page {i} (bytes {i * page}..): hash differs")
    for slot in range(1, n_special + 1):
        want = cd[hash_offset - 32 * slot : hash_offset - 32 * (slot - 1)]
        if slot in blobs:
            start = blobs[slot]
            end = start + struct.unpack_from(">I", blob, start + 4)[0]
            if hashlib.sha256(blob[start:end]).digest() != want:
                problems.append(f"special slot {slot}: hash differs")
        elif want != bytes(32):
            problems.append(f"special slot {slot}: hash of an absent blob")
    if length > len(cd):
        problems.append("CodeDirectory runs past the signature")
    return problems


def nm(path: pathlib.Path, *flags: str) -> set[str]:
    """Symbol names that llvm-nm prints for `path` with `flags`."""
    out = subprocess.run([tool("llvm-nm"), "--just-symbol-name", *flags, str(path)], capture_output=True, text=True)
    if out.returncode != 0:
        raise RuntimeError(f"llvm-nm {' '.join(flags)} {path}: {out.stderr.strip()}")
    return {line.strip() for line in out.stdout.splitlines() if line.strip()}


def export_trie(path: pathlib.Path) -> set[str]:
    """The names in the export trie (what dyld resolves) of a thin Mach-O file."""
    out = subprocess.run(
        [tool("llvm-objdump"), "--macho", "--exports-trie", str(path)], capture_output=True, text=True, check=True
    )
    return {line.split()[-1] for line in out.stdout.splitlines() if line.startswith("0x")}


def otool_dylibs(path: pathlib.Path) -> list[str]:
    """llvm-otool -L: the library's own install name first, then the libraries it loads."""
    out = subprocess.run([tool("llvm-otool"), "-L", str(path)], capture_output=True, text=True, check=True)
    return [line.split(" (compatibility")[0].strip() for line in out.stdout.splitlines()[1:]]


def libsystem_exports(stub: pathlib.Path) -> dict[str, set[str]]:
    """The symbols the libSystem stub (all its re-exported libraries) exports, by architecture."""
    loader = yaml.SafeLoader
    loader.add_constructor("!tapi-tbd", lambda loader, node: loader.construct_mapping(node, deep=True))
    exports: dict[str, set[str]] = {arch: set() for arch in CPU.values()}
    for document in yaml.load_all(stub.read_text(), Loader=loader):  # noqa: S506 (SafeLoader)
        for section in ("exports", "reexports"):
            for item in document.get(section, []):
                names = set(item.get("symbols", [])) | set(item.get("weak-symbols", []))
                names |= set(item.get("thread-local-symbols", []))
                names |= {f"_OBJC_CLASS_$_{c}" for c in item.get("objc-classes", [])}
                for arch in exports:
                    if f"{arch}-macos" in item["targets"]:
                        exports[arch] |= names
    return exports


def check_library(macho: bytes, linux_exports: set[str], provided: set[str], work: pathlib.Path) -> list[str]:
    """Every check of one thin macOS library (see the module docstring); the problems found."""
    info = load_commands(macho)
    arch, problems = info["arch"], []
    path = work / f"lib-{arch}.dylib"
    path.write_bytes(macho)
    if info["filetype"] != MH_DYLIB:
        problems.append(f"file type {info['filetype']}, not MH_DYLIB")
    exports = {name.removeprefix("_") for name in nm(path, "--extern-only", "--defined-only")}
    if exports != linux_exports:
        problems.append(
            f"exports differ from Linux: extra {sorted(exports - linux_exports)[:5]}, "
            f"missing {sorted(linux_exports - exports)[:5]}"
        )
    trie = {name.removeprefix("_") for name in export_trie(path)}
    if trie != linux_exports:
        problems.append(f"export trie differs from Linux: extra {sorted(trie - linux_exports)[:5]}")
    if info["dylibs"] != [f"LC_LOAD_DYLIB {LIBSYSTEM}"]:
        problems.append(f"links {info['dylibs']}, not only {LIBSYSTEM}")
    if otool_dylibs(path) != [info["id"], LIBSYSTEM]:
        problems.append(f"llvm-otool -L says {otool_dylibs(path)}")
    missing = nm(path, "--undefined-only") - provided
    if missing:
        problems.append(f"undefined symbols that libSystem does not export: {sorted(missing)[:8]}")
    if (info["platform"], info["minos"]) != (1, MINOS):
        problems.append(f"platform {info['platform']} minos {info['minos']}, not macOS {MINOS}")
    if not (info["id"] or "").startswith("@rpath/"):
        problems.append(f"install name {info['id']!r} is not under @rpath")
    # arm64 macOS loads signed code only; x86-64 needs no signature, but one present must hold.
    if arch == "arm64" or info["signature"] is not None:
        problems += [f"signature: {p}" for p in signature_problems(macho, info["signature"])]
    return problems


def universal_problems(universal: bytes, work: pathlib.Path) -> list[str]:
    """The universal file must be what `llvm-lipo -create` makes of its two slices."""
    thin = slices(universal)
    paths = []
    for arch, macho in sorted(thin.items()):
        paths.append(work / f"thin-{arch}.dylib")
        paths[-1].write_bytes(macho)
    out = work / "lipo.dylib"
    subprocess.run([tool("llvm-lipo"), "-create", *map(str, paths), "-output", str(out)], check=True)
    return [] if out.read_bytes() == universal else ["differs from what llvm-lipo -create makes of its slices"]


def check_fmu(
    fmu: pathlib.Path, fmi: int, provided: dict[str, set[str]], work: pathlib.Path
) -> tuple[list[str], list[str]]:
    """The checks of one FMU's macOS binaries: (summary lines, problems)."""
    with zipfile.ZipFile(fmu) as z:
        ids = {n.split("/")[-1].rsplit(".", 1)[0] for n in z.namelist() if n.startswith(f"binaries/{LINUX[fmi]}/")}
        (model,) = ids
        linux = work / "linux.so"
        linux.write_bytes(z.read(f"binaries/{LINUX[fmi]}/{model}.so"))
        linux_exports = nm(linux, "--dynamic", "--extern-only", "--defined-only")
        if fmi == 2:
            universal = z.read(f"binaries/darwin64/{model}.dylib")
            folders = {"darwin64": slices(universal)}
            expected = {"darwin64": {"x86_64", "arm64"}}
        else:
            folders = {f: slices(z.read(f"binaries/{f}/{model}.dylib")) for f in FMI3_FOLDERS}
            expected = {f: {a} for f, a in FMI3_FOLDERS.items()}
    lines, problems = [], []
    if fmi == 2:
        problems += [f"{fmu.name} darwin64: {p}" for p in universal_problems(universal, work)]
    for folder, thin in folders.items():
        if set(thin) != expected[folder]:
            problems.append(f"{fmu.name} {folder}: architectures {sorted(thin)}, expected {sorted(expected[folder])}")
        for arch, macho in thin.items():
            found = check_library(macho, linux_exports, provided.get(arch, set()), work)
            problems += [f"{fmu.name} {folder} {arch}: {p}" for p in found]
            signed = "ad-hoc signed" if load_commands(macho)["signature"] else "unsigned"
            lines.append(
                f"{fmu.name:<14} {folder:<15} {arch:<7} {len(macho):>9} B  "
                f"{len(linux_exports)} exports  {signed}  {'ok' if not found else 'FAILED'}"
            )
    return lines, problems


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--dist", type=pathlib.Path, default=ROOT / "dist")
    parser.add_argument("--sdk", type=pathlib.Path, default=ROOT / "target" / "cross" / "macos-sdk")
    args = parser.parse_args()
    provided = libsystem_exports(args.sdk / "usr" / "lib" / "libSystem.tbd")
    fmus = [(p, 2) for p in sorted(args.dist.glob("*.fmu"))] + [
        (p, 3) for p in sorted((args.dist / "fmi3").glob("*.fmu"))
    ]
    if not fmus:
        raise SystemExit(f"check_macos: no FMU in {args.dist}")
    problems: list[str] = []
    thin_fmi3: dict[str, dict[str, bytes]] = {}
    with tempfile.TemporaryDirectory() as tmp:
        for fmu, fmi in fmus:
            lines, found = check_fmu(fmu, fmi, provided, pathlib.Path(tmp))
            print("\n".join(lines))
            problems += found
            with zipfile.ZipFile(fmu) as z:
                for name in z.namelist():
                    if name.endswith(".dylib"):
                        thin_fmi3.setdefault(name.split("/")[-1], {}).update(
                            {f"{fmi}:{name.split('/')[1]}:{a}": m for a, m in slices(z.read(name)).items()}
                        )
    # The universal FMI 2.0 file is made of the FMI 3.0 files, byte for byte.
    for name, files in thin_fmi3.items():
        for arch, folder in (("x86_64", "x86_64-darwin"), ("arm64", "aarch64-darwin")):
            two, three = files.get(f"2:darwin64:{arch}"), files.get(f"3:{folder}:{arch}")
            if two is not None and three is not None and two != three:
                problems.append(f"{name}: the {arch} slice of darwin64 differs from {folder}")
    if problems:
        print("\n".join(["check_macos: FAILED"] + problems), file=sys.stderr)
        raise SystemExit(1)
    print(f"check_macos: {len(fmus)} FMUs, every macOS library passed the static checks (not loaded: no Mac here)")


if __name__ == "__main__":
    main()
