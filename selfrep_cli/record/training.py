"""`/train/loss`: one message per training epoch."""

from __future__ import annotations

from collections.abc import Callable

from selfrep_cli.brain import EpochReport
from selfrep_cli.record.channels import TrainLoss
from selfrep_cli.record.writer import RunLog


def loss_logger(
    log: RunLog,
    advance: Callable[[int], None] | None = None,
    epoch_seconds: float = 1.0,
) -> Callable[[EpochReport], None]:
    """An epoch callback that logs `/train/loss` at log time epoch × `epoch_seconds`.

    train-cpg has no simulated time and spreads the epochs one second apart; a job that
    also simulates passes 0, so that training sits at the start and does not stretch the
    log's timeline (the epoch is in every message).
    """
    log.json_channel("/train/loss", TrainLoss)

    def on_epoch(rep: EpochReport) -> None:
        loss = TrainLoss(rep.epoch, rep.train_mse, rep.val_mse)
        log.log("/train/loss", loss, time_s=rep.epoch * epoch_seconds)
        if rep.epoch and advance is not None:
            advance(1)

    return on_epoch
