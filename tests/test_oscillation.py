import numpy as np
import pytest

from selfrep_cli.signals.oscillation import (
    DECAYING,
    DIVERGED,
    FIXED_POINT,
    SUSTAINED,
    compare_to_target,
    measure_oscillation,
    tracking_error,
)

T = np.arange(2400)


def test_a_sine_is_sustained_with_its_period_and_lag():
    x = np.stack([0.4 * np.sin(2 * np.pi * T / 24), 0.4 * np.sin(2 * np.pi * (T - 6) / 24)], 1)
    rep = measure_oscillation(x)
    assert rep.verdict == SUSTAINED
    assert rep.period == pytest.approx(24, rel=0.01)
    assert rep.phase_lag[0] == pytest.approx(6, abs=0.1)
    assert rep.amplitude_late == pytest.approx([0.4, 0.4], abs=1e-3)
    assert rep.within_limit


def test_lag_sign_flips_when_the_second_servo_leads():
    x = np.stack([np.sin(2 * np.pi * T / 24), np.sin(2 * np.pi * (T + 6) / 24)], 1)
    assert measure_oscillation(x, servo_limit=1.0).phase_lag[0] == pytest.approx(-6, abs=0.1)


def test_a_damped_sine_is_a_fixed_point_at_its_rest_value():
    x = 0.1 + 0.4 * np.exp(-T / 150) * np.sin(2 * np.pi * T / 24)
    rep = measure_oscillation(x)
    assert rep.verdict == FIXED_POINT
    assert rep.fixed_point == pytest.approx([0.1], abs=1e-3)
    assert rep.period is None


def test_a_slowly_damped_sine_is_decaying():
    x = 0.4 * np.exp(-T / 1500) * np.sin(2 * np.pi * T / 24)
    assert measure_oscillation(x).verdict == DECAYING


def test_leaving_the_servo_range_and_diverging_are_reported():
    assert not measure_oscillation(0.7 * np.sin(2 * np.pi * T / 24)).within_limit
    bad = np.sin(T / 5.0)
    bad[-1] = np.nan
    assert measure_oscillation(bad).verdict == DIVERGED


def test_tracking_error_is_zero_on_the_target_and_sees_phase_drift():
    wave = np.sin(2 * np.pi * T / 24)[:, None]
    assert tracking_error(wave, wave, 48) == (0.0, 0.0)
    drifted = np.sin(2 * np.pi * T / 24.2)[:, None]
    early, late = tracking_error(drifted, wave, 48)
    assert early < 0.2 < late


def test_a_blow_up_is_diverged_and_another_cycle_does_not_match_the_target():
    assert measure_oscillation(1e6 * np.sin(T / 5.0)).verdict == DIVERGED
    target = measure_oscillation(0.4 * np.sin(2 * np.pi * T / 24))
    same = measure_oscillation(0.39 * np.sin(2 * np.pi * T / 24 + 1.0))
    other = measure_oscillation(0.4 * np.sin(2 * np.pi * T / 15))
    assert compare_to_target(same, target)["matches_target"]
    assert not compare_to_target(other, target)["matches_target"]


def test_a_wave_that_shrank_or_a_pulse_that_swings_is_not_the_trained_wave():
    wave = 0.4 * np.sin(2 * np.pi * T / 24)
    pulse = np.full_like(wave, -0.3)
    target = measure_oscillation(np.stack([pulse, wave, wave], axis=1))
    # Servo 0 keeps its pulse with a little jitter, which alone reads as "sustained" ...
    shrinking = 0.4 * np.exp(-T / T[-1] * 1.2) * np.sin(2 * np.pi * T / 24)
    jitter = -0.3 + 0.015 * np.sin(2 * np.pi * T / 24)
    shrank = measure_oscillation(np.stack([jitter, shrinking, shrinking], axis=1))
    assert shrank.verdict == "sustained"
    # ... but with the period and lags right, the third of the amplitude left is no match.
    assert not compare_to_target(shrank, target)["matches_target"]
    swinging = measure_oscillation(np.stack([-0.3 + wave / 2, wave, wave], axis=1))
    assert not compare_to_target(swinging, target)["matches_target"]
    held = measure_oscillation(np.stack([jitter, wave, wave], axis=1))
    assert compare_to_target(held, target)["matches_target"]
