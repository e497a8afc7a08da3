"""The package version (one place: the package face, the history files and ``--version`` read it)."""

__version__ = "0.1.0"
