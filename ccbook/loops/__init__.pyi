"""The public names of ``ccbook.loops``, for lazy_loader and type checkers."""

from ._model import BatchModel
from ._simulate import compiled_path, simulate

__all__ = [
    "BatchModel",
    "compiled_path",
    "simulate",
]
