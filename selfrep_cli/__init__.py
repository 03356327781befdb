"""selfrep: an experiment pipeline for self-replicating modular robots (after Dutta, 2007)."""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("selfrep")
except PackageNotFoundError:  # running from a source tree that was never installed
    __version__ = "0.0.0+unknown"
