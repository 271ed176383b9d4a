"""The public names of ``ccbook.core``, for lazy_loader and type checkers."""

from . import sets
from ._ellipsoid import Ellipsoid
from ._intervals import interval_product_bounds, neg, pos, product_bounds, require_metzler
from ._lpv import polytopic_model
from ._polytope import Polytope

__all__ = [
    "Ellipsoid",
    "Polytope",
    "interval_product_bounds",
    "neg",
    "polytopic_model",
    "pos",
    "product_bounds",
    "require_metzler",
    "sets",
]
