"""The public names of ``ccbook.cases.ip_example``, for lazy_loader and type checkers."""

from ._case import HANDOVER_STEPS, IpExample, inclusion_violations

__all__ = [
    "HANDOVER_STEPS",
    "IpExample",
    "inclusion_violations",
]
