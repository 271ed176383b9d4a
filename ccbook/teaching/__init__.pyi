"""The public names of ``ccbook.teaching``, for lazy_loader and type checkers."""

from ._appendix import comparison_rows, fmt, heading_link, max_gap, missing_anchors

__all__ = [
    "comparison_rows",
    "fmt",
    "heading_link",
    "max_gap",
    "missing_anchors",
]
