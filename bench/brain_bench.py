"""Training and forward-pass costs of the FTDNN on the default travelling wave."""

from __future__ import annotations

import time
from typing import Any

import numpy as np
import torch

from selfrep_cli.brain import (
    FocusedTDNN,
    FtdnnTopology,
    MinMaxScaling,
    TrainSettings,
    train_network,
)
from selfrep_cli.brain.genome import Genome
from selfrep_cli.signals import WaveSpec, generate, tapped_delay_samples


def _data() -> tuple[MinMaxScaling, torch.Tensor, torch.Tensor, np.ndarray]:
    wave = generate(WaveSpec(), 243)  # the train-cpg default: 10 periods of 24 steps + taps
    scaling = MinMaxScaling.fit(wave)
    taps, targets = tapped_delay_samples(wave, 2)
    x = torch.as_tensor(scaling.scale(taps, servo_axis=1))
    y = torch.as_tensor(scaling.scale(targets))
    return scaling, x, y, taps


def _train_seconds(method: str, x: torch.Tensor, y: torch.Tensor) -> tuple[float, float, int]:
    torch.manual_seed(0)
    model = FocusedTDNN(FtdnnTopology(servos=2)).double()
    start = time.perf_counter()
    history = train_network(model, (x, y), None, TrainSettings(method=method, epochs=200))
    return time.perf_counter() - start, history[-1].train_mse, history[-1].epoch


def _per_call_us(fn, arg, calls: int) -> float:
    fn(arg)
    start = time.perf_counter()
    for _ in range(calls):
        fn(arg)
    return (time.perf_counter() - start) / calls * 1e6


def run() -> list[dict[str, Any]]:
    torch.set_num_threads(1)
    scaling, x, y, taps = _data()
    _train_seconds("lm", x, y)  # warm-up: first use of torch.func and the solver
    lm_s, lm_mse, lm_epochs = _train_seconds("lm", x, y)
    adam_s, adam_mse, _ = _train_seconds("adam", x, y)

    torch.manual_seed(0)
    model = FocusedTDNN(FtdnnTopology(servos=2)).double()
    genome = Genome.from_model(model, scaling, 0.5, {}, {})
    brain = genome.numpy_brain()
    window = taps[0]
    scaled = torch.as_tensor(scaling.scale(window[None], servo_axis=1))

    def torch_call(t: torch.Tensor) -> np.ndarray:
        with torch.no_grad():
            return scaling.unscale(model(t).numpy()[0])

    numpy_us = _per_call_us(brain, window, 20000)
    torch_us = _per_call_us(torch_call, scaled, 5000)
    return [
        {
            "name": "lm_200_epochs_default_wave",
            "figures": {
                "lm_wall_s": lm_s,
                "lm_epochs_run": lm_epochs,
                "lm_final_mse": lm_mse,
                "adam_200_epochs_wall_s": adam_s,
                "adam_final_mse": adam_mse,
            },
            "ratio_name": "LM wall time / Adam wall time, same 200 epochs",
            "ratio": lm_s / adam_s,
        },
        {
            "name": "forward_pass_per_call",
            "figures": {"numpy_us": numpy_us, "torch_us": torch_us},
            "ratio_name": "torch µs / numpy µs per control-step call",
            "ratio": torch_us / numpy_us,
        },
    ]
