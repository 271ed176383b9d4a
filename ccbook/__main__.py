"""``python -m ccbook``: see :mod:`ccbook.cli`."""

import sys

from .cli import main

sys.exit(main())
