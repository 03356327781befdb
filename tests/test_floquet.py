"""Floquet multipliers come out as theory says: an exact and a damped linear oscillator, and a
trained genome whose wave holds."""

from __future__ import annotations

import math

import numpy as np
import pytest
import torch

from selfrep_cli.analysis.floquet import cycle_stability, return_map_multipliers

PERIOD = 24
OMEGA = 2 * math.pi / PERIOD


def test_an_exact_sine_recurrence_has_both_multipliers_on_the_unit_circle():
    def sine(s):
        return torch.stack([2 * math.cos(OMEGA) * s[0] - s[1], s[0]])

    multipliers = return_map_multipliers(sine, np.array([0.3, 0.1]), PERIOD)
    np.testing.assert_allclose(np.abs(multipliers), [1.0, 1.0], atol=1e-9)


def test_a_damped_oscillator_has_multipliers_r_to_the_period():
    r = 0.99

    def damped(s):
        return torch.stack([2 * r * math.cos(OMEGA) * s[0] - r * r * s[1], s[0]])

    multipliers = return_map_multipliers(damped, np.array([0.3, 0.1]), PERIOD)
    np.testing.assert_allclose(np.abs(multipliers), [r**PERIOD] * 2, rtol=1e-9)


def test_a_held_trained_wave_is_an_attracting_cycle():
    from selfrep_cli.brain import FtdnnTopology, GenomeRecipe, TrainSettings, select_genome
    from selfrep_cli.signals import WaveSpec

    wave = WaveSpec(servos=2)  # the default travelling wave, which the FTDNN holds
    recipe = GenomeRecipe(wave, FtdnnTopology(2), TrainSettings(), 0, 0.2, 10.0, 60.0, 0.1, "t")
    genome, attempts = select_genome(recipe, 3)
    assert attempts[-1]["holds_the_trained_wave"]
    stability = cycle_stability(genome, genome.seed_window())
    assert stability.kind == "cycle" and stability.period_steps == PERIOD
    assert abs(stability.phase) == pytest.approx(1.0, abs=0.01)  # the phase multiplier
    assert stability.largest_other < 1 and stability.verdict == "attracting"
