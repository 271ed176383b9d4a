"""The public names of ``ccbook.lmi``, for lazy_loader and type checkers."""

from ._blocks import block, diag, he
from ._farkas import infeasibility_certificate
from ._inequality import Lmi, recheck
from ._inscribed import inscribed_ellipsoid
from ._necessary import zfree_margin
from ._program import LmiProgram
from ._record import Check, Design, Margin

__all__ = [
    "Check",
    "Design",
    "Lmi",
    "LmiProgram",
    "Margin",
    "block",
    "diag",
    "he",
    "infeasibility_certificate",
    "inscribed_ellipsoid",
    "recheck",
    "zfree_margin",
]
