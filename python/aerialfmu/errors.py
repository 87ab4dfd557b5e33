"""Exceptions of the aerialfmu package and the exit codes its command-line tools map them to."""

from __future__ import annotations

import difflib
import sys
from collections.abc import Callable, Iterable


class CosimError(Exception):
    """A failure while running a co-simulation (FMU call failed, file missing): exit code 1."""

    exit_code = 1


class ConfigError(CosimError):
    """A bad request: unknown FMU or variable name, non-numeric value, bad mapping: exit code 2."""

    exit_code = 2


def close_matches(word: str, candidates: Iterable[str], n: int = 5) -> list[str]:
    """Up to `n` candidates close to `word` (difflib ratio >= 0.5; case-insensitive fallback)."""
    candidates = list(candidates)
    found = difflib.get_close_matches(word, candidates, n=n, cutoff=0.5)
    if not found:
        lower = {c.lower(): c for c in candidates}
        found = [lower[m] for m in difflib.get_close_matches(word.lower(), list(lower), n=n, cutoff=0.5)]
    if not found:
        found = [c for c in candidates if word.lower() in c.lower()][:n]
    return found


#: Up to this many candidates, an unknown name's message lists them all.
LIST_ALL_UP_TO = 12


def unknown_name_message(kind: str, name: str, where: str, candidates: Iterable[str]) -> str:
    """ "unknown variable 'h1_q' in controller (Foftsmc); close matches: 'h1_x', ...", or, for a
    short list such as the keys of a table, "unknown key 'range' in ...; valid: 'max', ..."."""
    candidates = list(candidates)
    matches = close_matches(name, candidates)
    if len(candidates) <= LIST_ALL_UP_TO:
        hint = "; valid: " + ", ".join(f"'{c}'" for c in candidates)
        if matches:
            hint += " (close: " + ", ".join(f"'{m}'" for m in matches) + ")"
    else:
        hint = "; close matches: " + ", ".join(f"'{m}'" for m in matches) if matches else "; no close match"
    return f"unknown {kind} '{name}' in {where}{hint}"


def read_toml(path, what: str) -> dict:
    """Parses the TOML file `path` (a `what`: "config file", "sweep file"); ConfigError with
    a clear message when it is missing or not valid TOML."""
    import tomllib
    from pathlib import Path

    path = Path(path)
    try:
        with open(path, "rb") as f:
            return tomllib.load(f)
    except FileNotFoundError:
        raise ConfigError(f"{what} not found: {path}") from None
    except tomllib.TOMLDecodeError as e:
        raise ConfigError(f"{path}: invalid TOML: {e}") from None


def run_command(prog: str, command: Callable[[], int], interrupted: str | None = None) -> int:
    """The exit code of a command-line tool's `command`: its own, or that of the error it
    raised (ConfigError 2, CosimError 1), printed as one line "PROG: error: ..."; 130 after
    Ctrl-C, printing `interrupted` (default "PROG: interrupted")."""
    try:
        return command()
    except CosimError as e:
        print(f"{prog}: error: {e}", file=sys.stderr)
        return e.exit_code
    except KeyboardInterrupt:
        print(interrupted or f"{prog}: interrupted", file=sys.stderr)
        return 130
