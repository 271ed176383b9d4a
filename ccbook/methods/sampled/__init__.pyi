"""The public names of ``ccbook.methods.sampled``, for lazy_loader and type checkers."""

from ._algorithm52 import largest_feasible
from ._box_data import SECTION54, box_data, box_problem
from ._lemma7 import Lemma7Design, Lemma7Problem
from ._lemma8 import Lemma8Check
from ._lemma9 import Lemma9Design, Lemma9Problem
from ._theorem3 import Theorem3Problem
from ._tracking_printed import printed_lemma7_checks, printed_lemma7_rounding
from ._trigger import Rule73, excursion_radius, thesis_epsilon, threshold_level
from ._zoh import c2d_check, sampled_check

__all__ = [
    "Lemma7Design",
    "Lemma7Problem",
    "Lemma8Check",
    "Lemma9Design",
    "Lemma9Problem",
    "Rule73",
    "SECTION54",
    "Theorem3Problem",
    "box_data",
    "box_problem",
    "c2d_check",
    "excursion_radius",
    "largest_feasible",
    "printed_lemma7_checks",
    "printed_lemma7_rounding",
    "sampled_check",
    "thesis_epsilon",
    "threshold_level",
]
