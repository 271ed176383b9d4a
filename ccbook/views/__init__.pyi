"""The views module the top level re-exports (``ccbook.plotting``), loaded on first use."""

from . import plotting

__all__ = ["plotting"]
