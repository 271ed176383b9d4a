"""The public names of ``ccbook.methods.ism``, for lazy_loader and type checkers."""

from ._law import IsmController, IsmGain, extended_system, projector, sliding_matrix
from ._lemma11 import Lemma11Design, Lemma11Problem, a_max, error_polytope
from ._printed_point import (
    design_zfree_margin,
    printed_lemma11_checks,
    printed_lemma11_full,
    printed_lemma11_rounding,
)
from ._theorem1 import IsmDesign, Theorem1Problem
from ._theorem4 import Theorem4Design, Theorem4Problem
from ._unit_vector import TrackingIsm, UnitVectorGain

__all__ = [
    "IsmController",
    "IsmDesign",
    "IsmGain",
    "Lemma11Design",
    "Lemma11Problem",
    "Theorem1Problem",
    "Theorem4Design",
    "Theorem4Problem",
    "TrackingIsm",
    "UnitVectorGain",
    "a_max",
    "design_zfree_margin",
    "error_polytope",
    "extended_system",
    "printed_lemma11_checks",
    "printed_lemma11_full",
    "printed_lemma11_rounding",
    "projector",
    "sliding_matrix",
]
