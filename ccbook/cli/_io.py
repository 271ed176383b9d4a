"""The command line's input and output: ``--set`` pairs, ``--out`` folders, strict JSON, the error path.

:func:`fail` is the one way an error leaves the command line: one line on stderr and, with
``--json``, :meth:`ccbook.errors.CcbookError.to_dict` as a JSON object on stdout; it returns the exit
status of the error's kind (:data:`EXIT_CODES`). :func:`emit` prints every JSON output strictly (NaN
and infinities become null).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from ccbook.errors import CcbookError, InvalidInput, plain

__all__ = ["EXIT_CODES", "Parser", "emit", "fail", "overrides", "out_dir"]

EXIT_OK, EXIT_BAD_INPUT, EXIT_INFEASIBLE, EXIT_NOT_CERTIFIED = 0, 2, 3, 4
#: exit status of each error kind (``CcbookError.kind``)
EXIT_CODES = {"bad_input": EXIT_BAD_INPUT, "infeasible": EXIT_INFEASIBLE, "not_certified": EXIT_NOT_CERTIFIED}
EXIT_INTERNAL = 1


class Parser(argparse.ArgumentParser):
    """argparse with one-line errors and exit status 2."""

    def error(self, message):
        """Raise ``InvalidInput`` (exit status 2, one line) instead of printing usage and exiting."""
        raise InvalidInput("command line", self.prog, message, hint="see python -m ccbook --help")


def emit(record) -> None:
    """Print ``record`` as strict JSON (NaN and ±inf become null; numpy becomes plain numbers)."""
    print(json.dumps(plain(record), indent=2, allow_nan=False))


def fail(exc: CcbookError, as_json: bool) -> int:
    """The one error path: one line on stderr, the JSON object on stdout with ``--json``; the status."""
    record = exc.to_dict()
    print(f"ccbook: {record['kind'].replace('_', ' ')}: {' '.join(str(exc).split())}", file=sys.stderr)
    if as_json:
        emit(record)
    return EXIT_CODES.get(record["kind"], EXIT_INTERNAL)


def overrides(pairs: list[str]) -> dict[str, str]:
    """``--set KEY=VALUE`` pairs as a dict; a key given twice is an error (never "the last one wins")."""
    out = {}
    for pair in pairs:
        key, sep, value = pair.partition("=")
        key = key.strip()
        if not sep or not key:
            raise InvalidInput("--set", pair, "must be KEY=VALUE")
        if key in out:
            raise InvalidInput("--set", key, "is given twice", hint="give each key once")
        out[key] = value.strip()
    return out


def out_dir(text: str, option: str = "--out") -> Path:
    """The folder ``option`` (``--out``) names: made if missing (its parent must exist).

    An empty name, an existing file or a folder that cannot be written is an error naming ``option``.
    """
    if not text.strip():
        example = "figures" if option == "--out" else "course"
        raise InvalidInput(option, text, "must name a folder", hint=f"e.g. {option} {example}")
    out = Path(text)
    if out.exists() and not out.is_dir():
        raise InvalidInput(option, text, "exists and is not a folder", hint="name a new or existing folder")
    if not out.parent.is_dir():
        raise InvalidInput(option, text, f"needs an existing parent folder ({out.parent} does not exist)")
    try:
        out.mkdir(exist_ok=True)
        probe = out / ".ccbook-write-test"
        probe.touch()
        probe.unlink()
    except OSError as exc:
        raise InvalidInput(option, text, f"is not a writable folder ({exc.strerror or exc})") from None
    return out
