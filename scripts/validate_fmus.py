"""Validates packaged FMUs with FMPy (modelDescription + XSD) and fmu-manipulation-toolbox
(`fmutool -check`): the FMI 2.0 ones in DIST_DIR and the FMI 3.0 ones in DIST_DIR/fmi3.
Usage: validate_fmus.py DIST_DIR. Exit 1 if any FMU has a problem."""

import pathlib
import subprocess
import sys

from fmpy.validation import validate_fmu


def main() -> int:
    dist = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "dist")
    fmus = sorted(dist.glob("*.fmu")) + sorted(dist.glob("fmi3/*.fmu"))
    if not fmus:
        print(f"validate: no FMUs in {dist}", file=sys.stderr)
        return 1
    fmutool = pathlib.Path(sys.executable).with_name("fmutool")
    failed = False
    for fmu in fmus:
        problems = validate_fmu(str(fmu))
        check = subprocess.run([str(fmutool), "-input", str(fmu), "-check"], capture_output=True, text=True)
        compliant = check.returncode == 0 and "No semantic error" in check.stdout + check.stderr
        status = "ok" if not problems and compliant else "FAILED"
        failed |= status != "ok"
        print(
            f"validate: {str(fmu.relative_to(dist)):29} FMPy: {len(problems)} problems, "
            f"fmutool: {'compliant' if compliant else 'NOT compliant'}  [{status}]"
        )
        for p in problems:
            print(f"    {p}")
        if not compliant:
            print(check.stdout[-2000:], check.stderr[-2000:])
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
