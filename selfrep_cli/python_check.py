"""Which Pythons selfrep installs on, checked before `make setup` makes the venv.

Run as a plain script (`python3 selfrep_cli/python_check.py`): it imports nothing of the
package, so it runs before anything is installed. The range is what the dependencies
publish wheels for: pybullet 3.2.7's wheels stop at CPython 3.11 (on 3.12 or newer pip
falls back to compiling it from source, which needs a C++ compiler and takes minutes),
and the CPU wheel of torch==2.13.0 the Makefile installs first is for 3.11 too.
`ALLOW_SOURCE_BUILD=1` lets a newer Python through, for those who have the compiler.
"""

from __future__ import annotations

import os
import sys

SUPPORTED = ((3, 11), (3, 11))  # the oldest and the newest minor version with every wheel


def verdict(version: tuple[int, ...], allow_source_build: bool = False) -> tuple[int, str]:
    """(exit status, one line): 0 and nothing to say, or 2 and what to do."""
    (low, high), found = SUPPORTED, ".".join(str(v) for v in version[:3])
    newest = f"{high[0]}.{high[1]}"
    minor = tuple(version[:2])
    if minor < low:
        return (
            2,
            f"selfrep needs Python {newest}; python3 is {found} (make setup PYTHON=python3.11)",
        )
    if minor > high and not allow_source_build:
        return 2, (
            f"python3 is {found}, but pybullet 3.2.7 publishes wheels only up to CPython "
            f"{newest} (and the torch wheel make setup installs is for {newest}): pip would "
            "compile pybullet from source, which needs a C++ compiler and takes minutes. Use "
            "make setup PYTHON=python3.11, or ALLOW_SOURCE_BUILD=1 to compile it"
        )
    return 0, ""


def main() -> int:
    allow = os.environ.get("ALLOW_SOURCE_BUILD", "") not in ("", "0")
    status, line = verdict(sys.version_info, allow)
    if line:
        print(line, file=sys.stderr)
    return status


if __name__ == "__main__":
    sys.exit(main())
