"""The command line, ``python -m ccbook`` (the ``ccbook`` console script): see :mod:`ccbook.cli.main`.

:mod:`~ccbook.cli.main` holds :func:`main` and the parser; one module per command group
(:mod:`~ccbook.cli.cases`: ``cases``, ``design``, ``simulate``; :mod:`~ccbook.cli.studies`: ``falsify``,
``figures``, ``sweep``, ``bench``; :mod:`~ccbook.cli.teaching`: ``html``, ``course``) adds its sub-commands
and handles them; :mod:`~ccbook.cli.io` is the input and output they share (``--set``, ``--out``, strict
JSON, the one error path and the exit statuses).
"""

from ccbook.cli.io import EXIT_CODES, emit, fail
from ccbook.cli.main import main

__all__ = ["main", "emit", "fail", "EXIT_CODES"]
