import numpy as np
import pytest

from selfrep_cli.errors import UserError
from selfrep_cli.signals import WaveSpec, fundamental_period, generate, tapped_delay_samples


def test_travelling_wave_lags_each_servo_in_dispatch_order():
    spec = WaveSpec(servos=3, amplitude=0.4, period=24, lag=6, order=(0, 2, 1))
    wave = generate(spec, 200)
    assert wave.shape == (200, 3)
    assert np.abs(wave).max() == pytest.approx(0.4, abs=1e-3)
    # servo 2 (index 2) is second in the order: it trails servo 0 by one lag.
    np.testing.assert_allclose(wave[6:, 2], wave[:-6, 0], atol=1e-12)
    np.testing.assert_allclose(wave[12:, 1], wave[:-12, 0], atol=1e-12)


def test_mixture_follows_eq_5_1_scaled_to_amplitude():
    spec = WaveSpec(servos=1, shape="mixture", amplitude=0.45, x_step=0.25, lag=0)
    wave = generate(spec, 480)[:, 0]
    x = np.arange(480) * 0.25
    raw = np.sin(2 * np.pi * x / 5) / 3 + 2 * np.cos(2 * np.pi * x / 12) / 3
    np.testing.assert_allclose(wave / wave.max(), raw / raw.max(), atol=1e-3)
    assert np.abs(wave).max() <= 0.45 + 1e-12
    assert fundamental_period(spec) == 240


def test_pulse_servo_is_constant_and_noise_is_bounded():
    spec = WaveSpec(servos=3, pulse_servos=(0,), pulse_level=0.3, noise=0.05, amplitude=0.4)
    wave = generate(spec, 300, seed=1)
    assert np.all(np.abs(wave[:, 0] - 0.3) <= 0.05)
    assert np.abs(wave).max() <= 0.5
    assert not np.array_equal(generate(spec, 300, seed=1), generate(spec, 300, seed=2))


def test_windowing_is_preparets_current_plus_past_in_next_out():
    traj = np.array([[0.0], [0.3], [0.6], [0.8], [0.9]])
    taps, targets = tapped_delay_samples(traj, delays=2)
    # The thesis's fig. 4.6 example: 0, 0.3 in the delay line, 0.6 current, 0.8 next.
    np.testing.assert_allclose(taps[0, 0], [0.6, 0.3, 0.0])
    np.testing.assert_allclose(targets[0], [0.8])
    assert taps.shape == (2, 1, 3) and targets.shape == (2, 1)


@pytest.mark.parametrize(
    "kwargs, word",
    [
        ({"amplitude": 0.6}, "amplitude"),
        ({"servos": 0}, "servos"),
        ({"order": (0, 0)}, "order"),
        ({"shape": "square"}, "shape"),
        ({"pulse_servos": (5,)}, "pulse_servos"),
    ],
)
def test_bad_wave_values_name_the_field(kwargs, word):
    with pytest.raises(UserError, match=word):
        WaveSpec(**kwargs).validate()
