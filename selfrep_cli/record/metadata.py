"""What a run's log and summary say about how it was made: command, seed, version, git
revision, and the config, enough to run it again."""

from __future__ import annotations

import platform
import subprocess
import sys
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

from omegaconf import DictConfig, OmegaConf

from selfrep_cli import __version__


def git_revision() -> str:
    root = Path(__file__).resolve().parents[2]
    try:
        rev = subprocess.run(
            ["git", "-C", str(root), "rev-parse", "HEAD"],
            capture_output=True,
            text=True,
            timeout=5,
            check=True,
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "-C", str(root), "status", "--porcelain", "--untracked-files=no"],
            capture_output=True,
            text=True,
            timeout=5,
            check=True,
        ).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return rev + ("-dirty" if dirty else "")


# The packages the numbers depend on (the physics on PyBullet's, the brains on torch's).
PACKAGES = (
    "pybullet",
    "torch",
    "numpy",
    "mcap",
    "foxglove-sdk",
    "cma",
    "opencv-python-headless",
    "hydra-core",
)


def environment() -> dict[str, str]:
    """The platform, Python and the versions of the packages a run's numbers depend on."""
    versions = {}
    for name in PACKAGES:
        try:
            versions[name] = version(name)
        except PackageNotFoundError:
            versions[name] = "not installed"
    return {
        "selfrep": __version__,
        "python": sys.version.split()[0],
        "platform": platform.platform(),
        "machine": platform.machine(),
        **versions,
    }


def run_metadata(command: str, cfg: DictConfig, seed: int) -> dict[str, dict[str, str]]:
    """The MCAP metadata record of a run: enough to run it again."""
    return {
        "run": {
            "command": command,
            "seed": str(seed),
            "selfrep_version": __version__,
            "git_revision": git_revision(),
            "python": sys.version.split()[0],
        },
        "environment": environment(),
        "config": {"yaml": OmegaConf.to_yaml(cfg, resolve=True)},
    }
