"""Shared fixtures: run the real `selfrep` entry point in-process on tiny configs."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pytest

from selfrep_cli.cli.app import main


@pytest.fixture
def selfrep(capsys: pytest.CaptureFixture[str]) -> Callable[..., tuple[int, str, str]]:
    """Call `selfrep ARGS...` in-process; returns (exit status, stdout, stderr)."""

    def run(*args: str) -> tuple[int, str, str]:
        code = main(list(args))
        out, err = capsys.readouterr()
        return code, out, err

    return run


@pytest.fixture(scope="session")
def tiny_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """One tiny train-cpg run shared by the tests that only read its outputs."""
    out = tmp_path_factory.mktemp("tiny") / "run"
    assert main(["train-cpg", "--out", str(out), "--seed", "3", "debug=tiny"]) == 0
    return out
