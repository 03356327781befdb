"""Networks (torch for training, numpy for control), their training and the genome file."""

from selfrep_cli.brain.freerun import free_run
from selfrep_cli.brain.ftdnn import FocusedTDNN, FtdnnTopology, NumpyFtdnn
from selfrep_cli.brain.genome import Genome, load_genome
from selfrep_cli.brain.judge import JUDGE_PERIODS, FreeRunJudgement, judge_free_run, select_genome
from selfrep_cli.brain.lrn import LayeredRecurrent, LrnTopology, NumpyLrn
from selfrep_cli.brain.recipe import GenomeRecipe, train_genome, untrained_genome
from selfrep_cli.brain.scaling import MinMaxScaling
from selfrep_cli.brain.training import TrainSettings, train_network

__all__ = [
    "JUDGE_PERIODS",
    "FocusedTDNN",
    "FreeRunJudgement",
    "FtdnnTopology",
    "Genome",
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
    "select_genome",
    "train_genome",
    "train_network",
    "untrained_genome",
]
