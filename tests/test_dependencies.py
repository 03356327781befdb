"""Every third-party module the package imports is one its pyproject declares: a module
that only arrives as another package's dependency (Click did, through Typer, until Typer
vendored it) works in the test environment and fails on a user's fresh install."""

from __future__ import annotations

import ast
import importlib.metadata as metadata
import re
import sys
from pathlib import Path

from packaging.requirements import Requirement

PACKAGE = Path(__file__).resolve().parents[1] / "selfrep_cli"


def canonical(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


def imported_modules(path: Path) -> set[str]:
    names = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            names |= {alias.name.split(".")[0] for alias in node.names}
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            names.add(node.module.split(".")[0])
    return names


def test_every_imported_module_is_a_declared_dependency():
    declared = {canonical(Requirement(r).name) for r in metadata.requires("selfrep") or []}
    providers = metadata.packages_distributions()
    undeclared = []
    for path in sorted(PACKAGE.rglob("*.py")):
        for module in imported_modules(path):
            if module in sys.stdlib_module_names or module == "selfrep_cli":
                continue
            # An extra not installed here (ray without `make setup-ray`) provides no
            # module, so it is known by its distribution's name.
            given_by = providers.get(module, [module])
            if not {canonical(d) for d in given_by} & declared:
                undeclared.append(f"{path.relative_to(PACKAGE.parent)}: {module}")
    assert not undeclared, undeclared


def test_the_python_check_refuses_what_has_no_wheels_in_one_line():
    """make setup checks the Python before it makes the venv: 3.11 passes, an older one is
    refused, a newer one is refused with what to do (pip would compile pybullet), unless
    ALLOW_SOURCE_BUILD=1; the range is the one pyproject states."""
    import subprocess
    import tomllib

    from selfrep_cli import python_check

    assert python_check.verdict((3, 11, 7)) == (0, "")
    status, line = python_check.verdict((3, 10, 12))
    assert status == 2 and "3.11" in line and "\n" not in line
    for newer in ((3, 12, 1), (3, 13, 0)):
        status, line = python_check.verdict(newer)
        assert status == 2 and "pybullet" in line and "C++ compiler" in line
        assert "ALLOW_SOURCE_BUILD=1" in line and "\n" not in line
        assert python_check.verdict(newer, allow_source_build=True) == (0, "")
    root = Path(__file__).resolve().parents[1]
    project = tomllib.loads((root / "pyproject.toml").read_text())["project"]
    assert project["requires-python"].startswith(">=3.11,<3.12")
    fake = (  # the script as make setup runs it, on a faked 3.12
        "import sys; sys.version_info = (3, 12, 0, 'final', 0); "
        "sys.argv = ['python_check.py']; exec(open('selfrep_cli/python_check.py').read())"
    )
    result = subprocess.run(
        [sys.executable, "-c", fake], cwd=root, capture_output=True, text=True, env={}
    )
    assert result.returncode == 2 and result.stderr.count("\n") == 1
