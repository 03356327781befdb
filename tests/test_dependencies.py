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
