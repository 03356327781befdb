"""Networks (torch for training, numpy for control), their training and the genome file.

Names that need torch (the torch networks, training) are imported on first use, so that a
command that only runs a genome (a replay, an evolve worker) never pays torch's import.
"""

from importlib import import_module
from typing import Any

from selfrep_cli.brain.compose import Brain, ComposedBrain, GenomeLibrary, plan_parts
from selfrep_cli.brain.freerun import free_run
from selfrep_cli.brain.ftdnn import FtdnnTopology, NumpyFtdnn
from selfrep_cli.brain.genome import Genome, load_genome
from selfrep_cli.brain.judge import JUDGE_PERIODS, FreeRunJudgement, judge_free_run
from selfrep_cli.brain.lrn import LrnTopology, NumpyLrn
from selfrep_cli.brain.recipe import EpochReport, GenomeRecipe, TrainSettings
from selfrep_cli.brain.scaling import MinMaxScaling

_NEEDS_TORCH = {
    "FocusedTDNN": "selfrep_cli.brain.ftdnn_torch",
    "LayeredRecurrent": "selfrep_cli.brain.lrn_torch",
    "train_network": "selfrep_cli.brain.training",
    "train_genome": "selfrep_cli.brain.make_genome",
    "untrained_genome": "selfrep_cli.brain.make_genome",
    "select_genome": "selfrep_cli.brain.make_genome",
    "select_next_genome": "selfrep_cli.brain.make_genome",
    "train_subnets": "selfrep_cli.brain.make_genome",
}


def __getattr__(name: str) -> Any:
    if name in _NEEDS_TORCH:
        return getattr(import_module(_NEEDS_TORCH[name]), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = [
    "JUDGE_PERIODS",
    "Brain",
    "ComposedBrain",
    "EpochReport",
    "FocusedTDNN",
    "FreeRunJudgement",
    "FtdnnTopology",
    "Genome",
    "GenomeLibrary",
    "GenomeRecipe",
    "LayeredRecurrent",
    "LrnTopology",
    "MinMaxScaling",
    "NumpyFtdnn",
    "NumpyLrn",
    "TrainSettings",
    "free_run",
    "judge_free_run",
    "load_genome",
    "plan_parts",
    "select_genome",
    "select_next_genome",
    "train_genome",
    "train_network",
    "train_subnets",
    "untrained_genome",
]
