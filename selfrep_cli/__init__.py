"""selfrep: an experiment pipeline for self-replicating modular robots (after Dutta, 2007)."""

import sys
from importlib.metadata import PackageNotFoundError, version

if sys.version_info < (3, 11):  # noqa: UP036 (what an older Python meets first)
    raise SystemExit(
        f"selfrep needs Python 3.11 or newer; this is {sys.version.split()[0]} ({sys.executable})"
    )

try:
    __version__ = version("selfrep")
except PackageNotFoundError:  # running from a source tree that was never installed
    __version__ = "0.0.0+unknown"
