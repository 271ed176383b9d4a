"""The command line: ``python -m ccbook cases|design|simulate|falsify|figures|bench`` (see the README).

Exit status: 0 success (for ``design``: certified); 2 bad input (unknown case, key or value, an
unusable solver, a request above a limit of :mod:`ccbook.limits`), one line on stderr; 3 infeasible
design, one line naming the case, the parameters and a hint; 4 solved but not certified (``design``: a
named hypothesis fails; ``falsify``: a violation was found). Never a traceback for these. With
``--json`` an error is also a JSON object on stdout (:meth:`ccbook.errors.CcbookError.to_dict`), and
every JSON output is strict (NaN and infinities are written as null).

The sub-commands come from one module per command group (:mod:`ccbook.cli._cases`,
:mod:`ccbook.cli._studies`, :mod:`ccbook.cli._teaching`), each a mapping of command name to (add its
sub-parser, its handler); :data:`ORDER` is the order ``--help`` lists them in.
"""

from __future__ import annotations

import argparse
import sys

from ccbook.cli import _cases as cases
from ccbook.cli import _studies as studies
from ccbook.cli import _teaching as teaching
from ccbook.cli._io import Parser, fail
from ccbook.errors import CcbookError

__all__ = ["main", "COMMANDS", "ORDER"]

#: every sub-command: name → (add its sub-parser, its handler)
COMMANDS = {**cases.COMMANDS, **studies.COMMANDS, **teaching.COMMANDS}
#: the order of the sub-commands in ``python -m ccbook --help``
ORDER = ("cases", "design", "simulate", "falsify", "figures", "course", "html", "sweep", "bench")


def _parser() -> argparse.ArgumentParser:
    parser = Parser(prog="python -m ccbook", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True, parser_class=Parser)
    for name in ORDER:
        add, _ = COMMANDS[name]
        add(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run the command line; returns the exit status.

    Parameters
    ----------
    argv : list of str, optional
        The arguments after the program name (``sys.argv[1:]`` when omitted).

    Returns
    -------
    int
        0 success, 2 bad input, 3 infeasible design, 4 not certified or a violation found (module notes).
    """
    argv = list(sys.argv[1:] if argv is None else argv)
    as_json = "--json" in argv
    try:
        args = _parser().parse_args(argv)
        _, handle = COMMANDS[args.command]
        return handle(args)
    except CcbookError as exc:
        return fail(exc, as_json)
