"""Networks (torch for training, numpy for control), their training and the genome file."""

from selfrep_cli.brain.freerun import free_run
from selfrep_cli.brain.ftdnn import FocusedTDNN, FtdnnTopology, NumpyFtdnn
from selfrep_cli.brain.genome import Genome, load_genome
from selfrep_cli.brain.lrn import LayeredRecurrent, LrnTopology, NumpyLrn
from selfrep_cli.brain.scaling import MinMaxScaling
from selfrep_cli.brain.training import TrainSettings, train_network

__all__ = [
    "FocusedTDNN",
    "FtdnnTopology",
    "Genome",
    "LayeredRecurrent",
    "LrnTopology",
    "MinMaxScaling",
    "NumpyFtdnn",
    "NumpyLrn",
    "TrainSettings",
    "free_run",
    "load_genome",
    "train_network",
]
