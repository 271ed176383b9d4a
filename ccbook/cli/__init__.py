"""The command line, ``python -m ccbook`` (the ``ccbook`` console script): see :mod:`ccbook.cli._main`.

:mod:`~ccbook.cli._main` holds :func:`main` and the parser; one module per command group
(:mod:`~ccbook.cli._cases`: ``cases``, ``design``, ``simulate``; :mod:`~ccbook.cli._studies`: ``falsify``,
``figures``, ``sweep``, ``bench``; :mod:`~ccbook.cli._teaching`: ``html``, ``course``) adds its sub-commands
and handles them; :mod:`~ccbook.cli._io` is the input and output they share (``--set``, ``--out``, strict
JSON, the one error path and the exit statuses).
"""

import lazy_loader as _lazy

__getattr__, __dir__, __all__ = _lazy.attach_stub(__name__, __file__)
