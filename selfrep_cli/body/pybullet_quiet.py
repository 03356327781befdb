"""PyBullet, imported without its "pybullet build time" banner.

The banner is written by the C library straight to a file descriptor at import, so it
would stand before the one error line a bad command must print. Every room imports
pybullet from here.
"""

from __future__ import annotations

import os
import sys


def _import_quietly():
    sys.stdout.flush()
    sys.stderr.flush()
    saved = {fd: os.dup(fd) for fd in (1, 2)}
    try:
        with open(os.devnull, "wb") as null:
            for fd in saved:
                os.dup2(null.fileno(), fd)
            import pybullet
    finally:
        for fd, copy in saved.items():
            os.dup2(copy, fd)
            os.close(copy)
    return pybullet


pb = _import_quietly()
