"""The public names of ``ccbook.methods.interval``, for lazy_loader and type checkers."""

from ._certificate import invariance_checks
from ._certified import CertifiedIntervalDesign, CertifiedIntervalProblem
from ._controller import feedback_law
from ._feedback import IntervalFeedbackDesign, IntervalFeedbackProblem
from ._mpc import IntervalMPC
from ._safe_set import interval_faces

__all__ = [
    "CertifiedIntervalDesign",
    "CertifiedIntervalProblem",
    "IntervalFeedbackDesign",
    "IntervalFeedbackProblem",
    "IntervalMPC",
    "feedback_law",
    "interval_faces",
    "invariance_checks",
]
